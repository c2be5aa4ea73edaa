// The direction of the smoother's 1-σ ellipse on a walk whose along- and across-track errors are known to differ:
// a straight walk east, fixes every 10 minutes on the true path, and a noise model that makes one of the two
// dominate between fixes. The odometry's covariance is diagonal in (along, across) (graph/internal/odometry.cc:
// along σ = speed_sigma + fraction·v, across² = speed_sigma² + v²·heading_sigma²), and the bridge between two fixes
// keeps that shape, so the major axis lies along the walk (east, 90°) or across it (north, 0°).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/ellipse.h"
#include "graph/smoother.h"
#include "tests/graph/smoother_test_support.h"

namespace reckon {
namespace {

// The walk: 1 h at VeDBA 0.3 g with the speed model v = 5·VeDBA + 0.2 (1.7 m/s), heading east, no bias.
struct EastWalk {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
  SpeedModel model;
};

EastWalk MakeEastWalk() {
  constexpr std::size_t kEastWalkEpochs = 1800;
  constexpr double kEastWalkFixInterval_s = 600.0, kEastWalkVedba_g = 0.3, kEastWalkT0_s = 1.7e9;
  EastWalk w;
  w.model.m_mps_per_g = 5.0;
  w.model.c_mps = 0.2;
  const double v = w.model.Speed(kEastWalkVedba_g);
  for (std::size_t i = 0; i < kEastWalkEpochs; ++i) {
    Epoch e;
    e.t_s = kEastWalkT0_s + 2.0 * static_cast<double>(i);
    e.dt_s = 2.0;
    e.vedba_g = kEastWalkVedba_g;
    e.heading_rad = kPi / 2.0;
    w.epochs.push_back(e);
  }
  for (double t = 0.7; t < 2.0 * kEastWalkEpochs; t += kEastWalkFixInterval_s) {
    LocalFix f;
    f.t_s = kEastWalkT0_s + t;
    f.east_m = v * t;
    f.north_m = 0.0;
    f.h_acc_m = 3.0;
    w.fixes.push_back(f);
  }
  return w;
}

// Every point at least kAwayFromFix_s from the nearest fix (where the fix's round error no longer dominates) has an
// elongated ellipse whose major axis is within kAzimuthTolerance_deg of want_deg.
void ExpectMajorAxis(const SmootherResult& r, const EastWalk& w, double want_deg) {
  constexpr double kAwayFromFix_s = 120.0;
  constexpr double kAzimuthTolerance_deg = 2.0;
  constexpr double kMinAxisRatio = 2.0;
  ASSERT_EQ(r.track.ellipses.size(), r.track.points.size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < r.track.points.size(); ++i) {
    const double t = r.track.points[i].t_s;
    if (t < w.fixes.front().t_s || t > w.fixes.back().t_s) continue;
    double nearest_s = INFINITY;
    for (const LocalFix& f : w.fixes) nearest_s = std::min(nearest_s, std::fabs(f.t_s - t));
    if (nearest_s < kAwayFromFix_s) continue;
    const ErrorEllipse e = PointEllipse(r.track, i);
    const double d = std::fmod(std::fabs(e.azimuth_deg - want_deg), 180.0);
    EXPECT_LT(std::min(d, 180.0 - d), kAzimuthTolerance_deg) << "point " << i << " azimuth " << e.azimuth_deg;
    EXPECT_GT(e.major_m, kMinAxisRatio * e.minor_m) << "point " << i;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

// The walk smoothed with per-epoch along-track 1-σ speed_sigma + fraction·v and across-track
// sqrt(speed_sigma² + v²·heading_sigma²), speed_sigma 0.05 m/s.
SmootherResult SmoothEastWalk(const EastWalk& w, double speed_sigma_fraction, double heading_sigma_rad) {
  SmootherOptions o = smoother_test::White();  // By its namespace: noise_calibration_test.cc has its own.
  o.speed_sigma_mps = 0.05;
  o.speed_sigma_fraction = speed_sigma_fraction;
  o.heading_sigma_rad = heading_sigma_rad;
  return Smooth(w.epochs, w.fixes, o, &w.model);
}

TEST(SmootherEllipse, AlongTrackSpeedErrorPointsTheMajorAxisAlongTheWalk) {
  const EastWalk w = MakeEastWalk();
  ExpectMajorAxis(SmoothEastWalk(w, 0.3, 0.01), w, 90.0);  // Along 0.56 m/s per epoch, across 0.05 m/s.
}

TEST(SmootherEllipse, HeadingErrorPointsTheMajorAxisAcrossTheWalk) {
  const EastWalk w = MakeEastWalk();
  ExpectMajorAxis(SmoothEastWalk(w, 0.0, 0.3), w, 0.0);  // Along 0.05 m/s per epoch, across 0.51 m/s.
}

TEST(SmootherEllipse, NoneWithoutUncertainty) {
  const EastWalk w = MakeEastWalk();
  SmootherOptions o = smoother_test::White();  // By its namespace: noise_calibration_test.cc has its own.
  o.compute_uncertainty = false;
  EXPECT_TRUE(Smooth(w.epochs, w.fixes, o, &w.model).track.ellipses.empty());
}

}  // namespace
}  // namespace reckon
