// Tests of a description's `layout = "movebank"` streams (core/io/movebank.h) through ReadDeployment: the GPS keys
// (uere_m for gps:hdop, min_satellites) and the keys a preset layout refuses.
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

std::string WriteFile(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/movebank_" + name, text);
}

// A level, still collar for 0.2 s (reckon's layout) and an e-obs export of one animal with three fixes.
void WriteStreams(const std::string& folder) {
  std::string accel = "time,x,y,z\n";
  for (int i = 0; i < 20; ++i) accel += "1619863200." + std::to_string(i / 10) + std::to_string(i % 10) + ",0,0,-1\n";
  WriteFile(folder + "/accel.csv", accel);
  WriteFile(folder + "/mag.csv", accel);
  WriteFile(folder + "/export.csv",
            "timestamp,location-long,location-lat,sensor-type,individual-local-identifier,"
            "eobs:horizontal-accuracy-estimate,gps:hdop,gps:satellite-count\n"
            "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,3.5,9.0,8\n"
            "2021-05-01 10:00:01.000,8.11,47.71,gps,Anna,,1.5,7\n"
            "2021-05-01 10:00:02.000,8.12,47.72,gps,Anna,,0.8,3\n");
}

std::string Description(const std::string& folder, const std::string& gps_keys) {
  return WriteFile(folder + "/deployment.toml",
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
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(half); }), "deployment.toml:12: [gps] min_satellites must be a whole"));
  // A preset layout names its own columns: a declared column is a key it refuses, naming the valid ones.
  const std::string declared = Description("bad", "lat_column = \"lat\"\n");
  const std::string m = ErrorOf([&] { ReadDeployment(declared); });
  EXPECT_TRUE(Contains(m, "deployment.toml:11: unknown key 'lat_column' in [gps] (layout = \"movebank\")")) << m;
  EXPECT_TRUE(Contains(m, "uere_m, min_satellites")) << m;
}

}  // namespace
}  // namespace reckon
