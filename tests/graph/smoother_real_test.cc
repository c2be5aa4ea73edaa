// The smoother on a real recording with bad GPS: the phyphox walk of data/fixtures (MIT; a phone's accelerometer
// and magnetometer, 35 fixes whose accuracy estimates are 22-670 m). With every fix admitted, the smoother must
// neither fail nor follow the fixes' wander: it weights them by their accuracy and keeps to a walking path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "baselines/gps_alone.h"
#include "core/io/deployment.h"
#include "core/prep/gps_prep.h"
#include "core/prep/pipeline.h"
#include "graph/smoother.h"

namespace reckon {
namespace {

// Fastest plausible walk, m/s (a brisk walk is under 2 m/s; running would show in VeDBA).
constexpr double kMaxWalkingSpeed_mps = 3.0;

double PathLength(const Track& t) {
  double d = 0.0;
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    d += std::hypot(t.points[i].east_m - t.points[i - 1].east_m, t.points[i].north_m - t.points[i - 1].north_m);
  }
  return d;
}

TEST(SmootherOnRealData, APhoneWalkWithBadGpsNeitherFailsNorFollowsTheFixes) {
  ReadOverrides o;
  o.accel_axes = "+y,+x,-z";  // phyphox: x right, y up the screen, z out of it (README, "collar frame")
  o.max_h_acc_m = 1000.0;     // admit every fix, 22-670 m
  const PreparedDeployment p =
      Prepare(ReadDeployment(std::string(RECKON_DATA_DIR) + "/fixtures/phyphox-walk-toulouse", o));
  const std::vector<LocalFix> fixes = FixesInsideEpochs(p.fixes, p.epochs);
  ASSERT_GE(fixes.size(), 30u);
  const SpeedModel walking{1.5, 0.3, kNaN, 0};  // the same given model as the CLI test of this walk
  const SmootherResult r = Smooth(p.epochs, fixes, SmootherOptions{}, &walking);
  const Track gps = GpsAlone(fixes);
  ASSERT_GE(r.track.points.size(), 2u);
  double fastest = 0.0;
  for (std::size_t i = 1; i < r.track.points.size(); ++i) {
    const TrackPoint& a = r.track.points[i - 1];
    const TrackPoint& b = r.track.points[i];
    ASSERT_TRUE(std::isfinite(b.east_m) && std::isfinite(b.north_m) && std::isfinite(b.sigma_m));
    fastest = std::max(fastest, std::hypot(b.east_m - a.east_m, b.north_m - a.north_m) / (b.t_s - a.t_s));
  }
  std::printf("phyphox walk: smoother path %.0f m (fastest step %.2f m/s), GPS alone %.0f m over %zu fixes\n",
              PathLength(r.track), fastest, PathLength(gps), fixes.size());
  EXPECT_LT(fastest, kMaxWalkingSpeed_mps);
  EXPECT_LT(PathLength(r.track), PathLength(gps));  // it does not chase the fixes' wander
  // Issue 9: no fix the recording's own accuracy column calls better than its median is left out.
  std::vector<double> h_acc;
  for (const LocalFix& f : fixes) h_acc.push_back(f.h_acc_m);
  std::nth_element(h_acc.begin(), h_acc.begin() + static_cast<long>(h_acc.size() / 2), h_acc.end());
  for (const FixResidual& f : r.fixes) {
    if (fixes[f.fix_index].h_acc_m <= h_acc[h_acc.size() / 2]) {
      EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
    }
  }
}

TEST(SmootherOnRealData, NoFastlocFixOfTheFurSealIsRejected) {
  // The fur seal's six Fastloc fixes inside the sensor window (data/fixtures/furseal-trackreconstruction) carry no
  // accuracy estimate, so none is known to be bad; DR between them is kilometres long and uncertain, and the
  // smoother must not blame a fix for it (issue 9).
  const PreparedDeployment p =
      Prepare(ReadDeployment(std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/deployment.toml"));
  const std::vector<LocalFix> fixes = FixesInsideEpochs(p.fixes, p.epochs);
  ASSERT_EQ(fixes.size(), 6u);  // counted outside reckon (data/fixtures/README.md)
  const SpeedModel given{1.5, 0.5, kNaN, 0};  // the CLI test's speed model
  const SmootherResult r = Smooth(p.epochs, fixes, SmootherOptions{}, &given);
  EXPECT_EQ(r.summary.rejected, 0u);
  for (const FixResidual& f : r.fixes) EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
}

}  // namespace
}  // namespace reckon
