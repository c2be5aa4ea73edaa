// Tests of a description's `layout = "movebank"` streams (core/io/movebank.h) through ReadDeployment: the GPS keys
// (uere_m for gps:hdop, min_satellites), the e-obs accelerometer's calibration keys, and the keys a preset layout
// refuses.
#include "core/io/movebank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/io/deployment.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

std::string WriteExport(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/movebank_" + name, text);
}

// A level, still collar for 0.2 s (reckon's layout) and an e-obs export of one animal with three fixes.
void WriteStreams(const std::string& folder) {
  std::string accel = "time,x,y,z\n";
  for (int i = 0; i < 20; ++i) accel += "1619863200." + std::to_string(i / 10) + std::to_string(i % 10) + ",0,0,-1\n";
  WriteExport(folder + "/accel.csv", accel);
  WriteExport(folder + "/mag.csv", accel);
  WriteExport(folder + "/export.csv",
            "timestamp,location-long,location-lat,sensor-type,individual-local-identifier,"
            "eobs:horizontal-accuracy-estimate,gps:hdop,gps:satellite-count\n"
            "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,3.5,9.0,8\n"
            "2021-05-01 10:00:01.000,8.11,47.71,gps,Anna,,1.5,7\n"
            "2021-05-01 10:00:02.000,8.12,47.72,gps,Anna,,0.8,3\n");
}

std::string Description(const std::string& folder, const std::string& gps_keys) {
  return WriteExport(folder + "/deployment.toml",
                   "id = \"anna\"\nindividual = \"Anna\"\n[files]\naccel = \"accel.csv\"\nmag = \"mag.csv\"\n"
                   "[mag]\ncalibration = \"none\"\n[gps]\nfile = \"export.csv\"\nlayout = \"movebank\"\n" +
                       gps_keys);
}

TEST(MovebankTest, GpsUereAndMinimumSatellitesAreReadFromTheDescription) {
  WriteStreams("keys");
  const Deployment d = ReadDeployment(Description("keys", "uere_m = 5.0\n"));
  ASSERT_EQ(d.gps.size(), 3u);
  EXPECT_DOUBLE_EQ(d.gps[0].h_acc_m, 3.5);
  EXPECT_DOUBLE_EQ(d.gps[1].h_acc_m, 1.5 * 5.0);
  EXPECT_DOUBLE_EQ(d.gps[2].h_acc_m, 0.8 * 5.0);
  const Deployment strict = ReadDeployment(Description("keys", "uere_m = 5.0\nmin_satellites = 4\n"));
  ASSERT_EQ(strict.gps.size(), 2u);
  EXPECT_DOUBLE_EQ(strict.gps[1].lat_deg, 47.71);
}

TEST(MovebankTest, GpsKeysAreCheckedAtTheirLines) {
  WriteStreams("bad");
  const std::string none = Description("bad", "");
  const std::string e = ErrorOf([&] { ReadDeployment(none); });
  EXPECT_TRUE(Contains(e, "export.csv:3: the fix has gps:hdop 1.5")) << e;
  const std::string zero = Description("bad", "uere_m = 0\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(zero); }), "deployment.toml:11: [gps] uere_m"));
  const std::string half = Description("bad", "uere_m = 5\nmin_satellites = 4.5\n");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ReadDeployment(half); }), "deployment.toml:12: [gps] min_satellites must be a whole"));
  // A preset layout names its own columns: a declared column is a key it refuses, naming the valid ones.
  const std::string declared = Description("bad", "lat_column = \"lat\"\n");
  const std::string m = ErrorOf([&] { ReadDeployment(declared); });
  EXPECT_TRUE(Contains(m, "deployment.toml:11: unknown key 'lat_column' in [gps] (layout = \"movebank\")")) << m;
  EXPECT_TRUE(Contains(m, "uere_m, min_satellites")) << m;
}

// One e-obs burst of Anna (3 samples at 10 Hz, axes ZYX) in an export that also holds her fixes.
std::string AccelDescription(const std::string& folder, const std::string& accel_keys) {
  WriteStreams(folder);
  WriteExport(folder + "/bursts.csv",
            "timestamp,sensor-type,individual-local-identifier,eobs:acceleration-axes,"
            "eobs:acceleration-sampling-frequency-per-axis,eobs:accelerations-raw\n"
            "2021-05-01 10:00:00.000,acceleration,Anna,ZYX,10,1048 2048 2148 1048 2048 1948 1048 2048 2148\n");
  return WriteExport(folder + "/deployment.toml",
                   "id = \"anna\"\nindividual = \"Anna\"\n[files]\nmag = \"mag.csv\"\n[accel]\nfile = \"bursts.csv\"\n"
                   "layout = \"movebank\"\naxes = [\"+y\", \"+x\", \"-z\"]\n" + accel_keys +
                       "[mag]\ncalibration = \"none\"\n[gps]\nfile = \"export.csv\"\nlayout = \"movebank\"\n"
                       "uere_m = 5\n");
}

TEST(MovebankTest, EobsBurstsAreConvertedWithTheTagsCalibrationAndMappedToTheCollar) {
  const Deployment d =
      ReadDeployment(AccelDescription("accel", "zero_count = [2048, 2048, 2048]\nslope_g_per_count = 0.001\n"));
  ASSERT_EQ(d.accel_g.size(), 3u);
  EXPECT_NEAR(d.accel_g.t_s[2] - d.accel_g.t_s[0], 0.2, 1e-6);  // Unix seconds near 1.6e9 resolve 2.4e-7 s.
  // Sensor (X, Y, Z) = (+0.1, 0, -1) g; collar (x, y, z) = (+Y, +X, -Z) = (0, +0.1, +1).
  EXPECT_NEAR(d.accel_g.x[0], 0.0, 1e-12);
  EXPECT_NEAR(d.accel_g.y[0], 0.1, 1e-12);
  EXPECT_NEAR(d.accel_g.z[0], 1.0, 1e-12);
  EXPECT_NEAR(d.accel_g.y[1], -0.1, 1e-12);
  EXPECT_EQ(d.gps.size(), 3u);  // The fixes come from the other export, as before.
}

TEST(MovebankTest, EobsCalibrationKeysAreRequiredAndChecked) {
  const std::string none = AccelDescription("uncalibrated", "slope_g_per_count = 0.001\n");
  const std::string e = ErrorOf([&] { ReadDeployment(none); });
  EXPECT_TRUE(Contains(e, "deployment.toml:7: [accel] layout = \"movebank\" reads e-obs raw counts")) << e;
  EXPECT_TRUE(Contains(e, "add [accel] zero_count = ... (one number, or [X, Y, Z]) from e-obs's documentation")) << e;
  const std::string pair = AccelDescription("pair", "zero_count = [2048, 2048]\nslope_g_per_count = 0.001\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(pair); }),
                       "deployment.toml:9: [accel] zero_count must be a number or an array of three numbers"));
  const std::string range = AccelDescription("range", "zero_count = 2048\nslope_g_per_count = [0.001, 0.5, 0.001]\n");
  const std::string r = ErrorOf([&] { ReadDeployment(range); });
  EXPECT_TRUE(Contains(r, "deployment.toml:10: [accel] slope_g_per_count (Y): value 0.5 is outside")) << r;
  const std::string units = AccelDescription("units", "zero_count = 2048\nslope_g_per_count = 0.001\nunits = \"g\"\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(units); }),
                       "deployment.toml:11: unknown key 'units' in [accel] (layout = \"movebank\")"));
  ReadOverrides o;
  o.accel_units = "m/s2";
  const std::string ok = AccelDescription("override", "zero_count = 2048\nslope_g_per_count = 0.001\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(ok, o); }), "--accel-units m/s2: "));
}

}  // namespace
}  // namespace reckon
