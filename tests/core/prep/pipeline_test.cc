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

}  // namespace
}  // namespace reckon
