// Prepare() on the real fur seal recording and on deployments missing what dead reckoning needs.
#include "core/prep/pipeline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/io/deployment.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

const std::string kSampleTrial = std::string(RECKON_DATA_DIR) + "/sample/d01/t1/deployment.toml";
const std::string kFurSeal = std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/deployment.toml";

Deployment Minimal() {
  Deployment d;
  d.id = "dog9";
  d.source = "dog9.toml";
  GpsFix f;
  f.t_s = 1000.0;
  f.lat_deg = 51.76;
  f.lon_deg = -0.24;
  f.h_acc_m = 3.0;
  d.gps.push_back(f);
  return d;
}

TEST(PipelineTest, FurSealEpochsCoverTheRecordingAndTheFrameStartsAtTheFirstFix) {
  const PreparedDeployment p = Prepare(ReadDeployment(kFurSeal));
  // 8318 s of sensor data (README of the recording) in 2 s windows: 4159, less any window a gap leaves short.
  EXPECT_NEAR(static_cast<double>(p.epochs.size()), 4159.0, 5.0);
  EXPECT_EQ(p.summary.gps_filter.kept, 276u);  // No accuracy column: every fix is kept (and counted as unknown).
  EXPECT_EQ(p.summary.gps_filter.missing_accuracy, 276u);
  // Local frame at the first good fix: that fix is the origin.
  ASSERT_FALSE(p.fixes.empty());
  EXPECT_NEAR(p.fixes.front().east_m, 0.0, 1e-6);
  EXPECT_NEAR(p.fixes.front().north_m, 0.0, 1e-6);
  for (const Epoch& e : p.epochs) {
    ASSERT_GE(e.heading_rad, 0.0);
    ASSERT_LT(e.heading_rad, 2.0 * kPi);
  }
  EXPECT_EQ(p.summary.magcal_source, MagCalibrationSource::kDeployment);
  EXPECT_TRUE(p.true_path.empty());
}

TEST(PipelineTest, MissingPiecesAreErrorsThatNameTheDeploymentAndTheRemedy) {
  Deployment no_gps = Minimal();
  no_gps.gps.clear();
  EXPECT_TRUE(Contains(ErrorOf([&] { Prepare(no_gps); }), "dog9"));
  EXPECT_TRUE(Contains(ErrorOf([&] { Prepare(no_gps); }), "[files] gps"));

  const Deployment no_sensors = Minimal();
  EXPECT_TRUE(Contains(ErrorOf([&] { Prepare(no_sensors); }), "[files] accel"));

  Deployment no_recording = Minimal();
  no_recording.accel_g.push_back(1000.0, 0.0, 0.0, -1.0);
  no_recording.mag.push_back(1000.0, 1.0, 0.0, 1.0);
  no_recording.settings.mag_calibration = MagCalibrationSource::kSeparateRecording;
  EXPECT_TRUE(Contains(ErrorOf([&] { Prepare(no_recording); }), "mag_calibration"));

  Deployment bad_fixes = Minimal();
  bad_fixes.gps[0].h_acc_m = 40.0;
  EXPECT_TRUE(Contains(ErrorOf([&] { Prepare(bad_fixes); }), "max_h_acc_m"));
}

// The samples of `s` whose time is within the first `on_s` of each `period_s` from its first sample: a duty-cycled
// stream made from a continuous one.
Vec3Series Bursts(const Vec3Series& s, double on_s, double period_s) {
  Vec3Series out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::fmod(s.t_s[i] - s.t_s.front(), period_s) < on_s) out.push_back(s.t_s[i], s.x[i], s.y[i], s.z[i]);
  }
  return out;
}

TEST(PipelineTest, ADutyCycledAccelerometerIsMeasuredAndWarnedAbout) {
  const Deployment continuous = ReadDeployment(kSampleTrial);
  EXPECT_TRUE(Prepare(continuous).summary.warnings.empty());
  EXPECT_NEAR(Prepare(continuous).summary.epochs.accel_coverage.duty_cycle, 1.0, 1e-9);
  Deployment d = continuous;
  d.accel_g = Bursts(continuous.accel_g, 4.0, 60.0);
  const PreparedDeployment p = Prepare(d);
  const StreamCoverage& c = p.summary.epochs.accel_coverage;
  // The oracle from the kept samples themselves: every burst holds its samples 0.02 s apart (50 Hz), so its length
  // is (samples − 1) · 0.02 s, and the span is the first to the last sample.
  const std::size_t bursts = static_cast<std::size_t>(std::ceil((d.accel_g.t_s.back() - d.accel_g.t_s.front()) / 60.0));
  EXPECT_EQ(c.bursts, bursts);
  const double recording_s = static_cast<double>(d.accel_g.size() - bursts) * 0.02;
  EXPECT_NEAR(c.duty_cycle, recording_s / (d.accel_g.t_s.back() - d.accel_g.t_s.front()), 1e-6);
  EXPECT_NEAR(c.median_period_s, 60.0, 1e-6);
  EXPECT_NEAR(c.median_burst_s, 3.98, 1e-6);
  ASSERT_EQ(p.summary.warnings.size(), 1u);
  EXPECT_TRUE(Contains(p.summary.warnings[0], "accelerometer records only 6.9 % of the time")) << p.summary.warnings[0];
  // Epochs only inside the bursts: at most two 2 s windows in each 4 s burst.
  EXPECT_LE(p.epochs.size(), 2 * bursts);
  EXPECT_GE(p.epochs.size(), bursts);
}

TEST(PipelineTest, ClumpedMagnetometerStampsAreNamedAsTheCauseOfNoEpochs) {
  // The magnetometer's rows stamped in clumps of four, 1 ms apart from the clump's first stamp (what awk made of
  // data/sample/d01/t1/mag.csv in issue 11): the median step says 1000 Hz, the stream holds 15 Hz, so every window
  // looks 98 % empty. The message must say that, not blame the clocks' time zones.
  Deployment d = ReadDeployment(kSampleTrial);
  for (std::size_t i = 0; i < d.mag.size(); ++i) d.mag.t_s[i] = d.mag.t_s[i - i % 4] + 0.001 * static_cast<double>(i % 4);
  const std::string m = ErrorOf([&] { Prepare(d); });
  EXPECT_TRUE(Contains(m, "no complete epoch")) << m;
  EXPECT_TRUE(Contains(m, "magnetometer's time stamps are irregular")) << m;
  EXPECT_TRUE(Contains(m, "1000 Hz")) << m;
  EXPECT_FALSE(Contains(m, "time zone")) << m;
  EXPECT_FALSE(Contains(m, "accelerometer samples")) << m;  // The accelerometer is not to blame.
}

TEST(PipelineTest, DeclinationTurnsEveryHeadingByItsAngle) {
  Deployment d = ReadDeployment(kSampleTrial);
  const PreparedDeployment magnetic = Prepare(d);
  d.settings.declination_deg = 12.5;
  const PreparedDeployment east = Prepare(d);
  d.settings.declination_deg = -170.0;
  const PreparedDeployment west = Prepare(d);
  ASSERT_EQ(magnetic.epochs.size(), east.epochs.size());
  ASSERT_EQ(magnetic.epochs.size(), west.epochs.size());
  constexpr double kRad = kPi / 180.0;
  // The turned heading is stored as a float again (core/types.h): within half a float's step at 2π.
  const double tolerance_rad = 1e-12 + test::FloatStorage(2.0 * kPi);
  for (std::size_t k = 0; k < magnetic.epochs.size(); ++k) {
    EXPECT_NEAR(WrapPi(east.epochs[k].heading_rad - magnetic.epochs[k].heading_rad), 12.5 * kRad, tolerance_rad);
    EXPECT_NEAR(WrapPi(west.epochs[k].heading_rad - magnetic.epochs[k].heading_rad), -170.0 * kRad, tolerance_rad);
    EXPECT_GE(west.epochs[k].heading_rad, 0.0);
    EXPECT_LT(west.epochs[k].heading_rad, 2.0 * kPi);
    EXPECT_EQ(east.epochs[k].vedba_g, magnetic.epochs[k].vedba_g);  // Speed is untouched.
  }
}

}  // namespace
}  // namespace reckon
