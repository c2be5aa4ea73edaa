// A diving animal's depth column in a description ([accel] depth_m_column, pressure_dbar_column,
// depth_rate_window_s; docs/formats.md "Depth of a diving animal"): the fur seal's gauge, a small file with rows
// without depth, pressure in dbar, and each bad key or value with its file and line.
#include <gtest/gtest.h>

#include <string>

#include "core/io/deployment.h"
#include "core/io/readers.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

const std::string kDepthFixtures = std::string(RECKON_DATA_DIR) + "/fixtures";

std::string WriteDepthFile(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/depth_" + name, text);
}

// Accelerometer, magnetometer and depth in one file; line 3 has no depth (NA), line 5 an empty one.
const char kSensors[] =
    "time,x,y,z,D\n"
    "1700000000.0,0.1,0.2,-1.0,4.0\n"
    "1700000000.5,0.1,0.2,-1.0,NA\n"
    "1700000001.0,0.1,0.2,-1.0,4.5\n"
    "1700000001.5,0.1,0.2,-1.0,\n"
    "1700000002.0,0.1,0.2,-1.0,5.5\n";

std::string Description(const std::string& depth_keys) {
  return "id = \"d\"\nformat = \"columns\"\n"
         "[accel]\nfile = \"sensors.csv\"\ncolumns = [\"x\", \"y\", \"z\"]\n" + depth_keys +
         "[mag]\nfile = \"sensors.csv\"\ncolumns = [\"x\", \"y\", \"z\"]\ncalibration = \"none\"\n";
}

TEST(DeploymentDepth, TheFurSealsGaugeIsReadWithItsRows) {
  const Deployment d = ReadDeployment(kDepthFixtures + "/furseal-trackreconstruction/deployment-depth.toml");
  EXPECT_EQ(d.depth.column, "Depth");
  EXPECT_DOUBLE_EQ(d.depth.rate_window_s, 6.0);
  ASSERT_EQ(d.depth.size(), 8319u);  // awk: rows of rawdata.csv whose Depth is not NA.
  EXPECT_EQ(d.accel_g.size(), 133100u);  // Rows without depth stay accelerometer rows.
  // The first depth is on line 10, row 8 of the first full second 01:18:55: half-way into it.
  EXPECT_EQ(d.depth.t_s.front(), 1248225535.5);
  EXPECT_EQ(d.depth.depth_m.front(), 2.5);
  // Without the key the same file has no depth.
  EXPECT_FALSE(ReadDeployment(kDepthFixtures + "/furseal-trackreconstruction/deployment.toml").depth.declared());
}

TEST(DeploymentDepth, RowsWithoutDepthKeepTheirSensorValues) {
  WriteDepthFile("rows/sensors.csv", kSensors);
  const Deployment d = ReadDeployment(WriteDepthFile("rows/d.toml", Description("depth_m_column = \"D\"\n")));
  EXPECT_EQ(d.accel_g.size(), 5u);
  ASSERT_EQ(d.depth.size(), 3u);
  EXPECT_EQ(d.depth.t_s[1], 1700000001.0);
  EXPECT_EQ(d.depth.depth_m[2], 5.5);
}

TEST(DeploymentDepth, PressureInDecibarsBecomesMetresOfSeawater) {
  WriteDepthFile("pressure/sensors.csv", kSensors);
  const Deployment d = ReadDeployment(
      WriteDepthFile("pressure/d.toml", Description("pressure_dbar_column = \"D\"\ndepth_rate_window_s = 10\n")));
  ASSERT_EQ(d.depth.size(), 3u);
  // 1 dbar = 10^4 Pa; seawater at 1025 kg/m^3 under 9.80665 m/s^2: 0.99485 m per dbar.
  EXPECT_NEAR(d.depth.depth_m[0], 3.97938, 1e-5);  // 4 dbar
  EXPECT_DOUBLE_EQ(d.depth.rate_window_s, 10.0);
}

TEST(DeploymentDepth, AnImpossibleDepthStopsAtItsLine) {
  const std::string csv = WriteDepthFile("range/sensors.csv", "time,x,y,z,D\n1700000000.0,0.1,0.2,-1.0,4.0\n"
                                                         "1700000000.5,0.1,0.2,-1.0,-60\n");
  const std::string toml = WriteDepthFile("range/d.toml", Description("depth_m_column = \"D\"\n"));
  const std::string m = ErrorOf([&] { ReadDeployment(toml); });
  EXPECT_TRUE(Contains(m, csv + ":3: column 'D': value -60 is outside the valid range [-50, 11000] m")) << m;
  EXPECT_TRUE(Contains(m, "skip_lines")) << m;
  const std::string dbar = WriteDepthFile("range/p.toml", Description("pressure_dbar_column = \"D\"\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(dbar); }), "[-50, 12000] dbar"));
}

TEST(DeploymentDepth, BadKeysStopAtTheirLine) {
  WriteDepthFile("keys/sensors.csv", kSensors);
  const std::string both =
      WriteDepthFile("keys/both.toml", Description("depth_m_column = \"D\"\npressure_dbar_column = \"D\"\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(both); }), both + ":7: [accel] pressure_dbar_column"));
  const std::string alone = WriteDepthFile("keys/alone.toml", Description("depth_rate_window_s = 4\n"));
  const std::string m = ErrorOf([&] { ReadDeployment(alone); });
  EXPECT_TRUE(Contains(m, alone + ":6: [accel] depth_rate_window_s without a depth column")) << m;
  const std::string zero =
      WriteDepthFile("keys/zero.toml", Description("depth_m_column = \"D\"\ndepth_rate_window_s = 0\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(zero); }), zero + ":7: [accel] depth_rate_window_s"));
  const std::string absent = WriteDepthFile("keys/absent.toml", Description("depth_m_column = \"Depth\"\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(absent); }), "Depth"));
  const std::string empty = WriteDepthFile("keys/empty.toml", Description("depth_m_column = \"\"\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(empty); }), empty + ":6: [accel] depth_m_column"));
}

TEST(DeploymentDepth, AColumnWithFewerThanTwoDepthsIsRefused) {
  WriteDepthFile("few/sensors.csv", "time,x,y,z,D\n1700000000.0,0.1,0.2,-1.0,4.0\n1700000000.5,0.1,0.2,-1.0,NA\n");
  const std::string toml = WriteDepthFile("few/d.toml", Description("depth_m_column = \"D\"\n"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadDeployment(toml); }), "holds 1 value(s)"));
}

}  // namespace
}  // namespace reckon
