// The magnetometer rows of a Movebank export ([mag] layout = "movebank"; core/io/movebank.h): one animal's
// samples in their order, read beside GPS rows and another animal's, a second animal without `individual`, and
// the burst cells reckon refuses at their line.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/io/deployment.h"
#include "core/io/movebank.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

std::string WriteMagFile(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/movebank_mag_" + name, text);
}

const char kMagHeader[] =
    "timestamp,location-long,location-lat,sensor-type,individual-local-identifier,mag:magnetic-field-raw-x,"
    "mag:magnetic-field-raw-y,mag:magnetic-field-raw-z\n";

// Anna's fix and four magnetometer samples at 10 Hz, then Bert's sample (Movebank sorts by animal, then time).
// With burst_column, every row ends with an empty mag:magnetic-fields-raw.
std::string Export(bool burst_column = false) {
  std::string text = std::string(kMagHeader) +
                     "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,,,\n"
                     "2021-05-01 10:00:00.000,,,magnetometer,Anna,-120.5,33,410\n"
                     "2021-05-01 10:00:00.100,,,magnetometer,Anna,-121.0,34,409\n"
                     "2021-05-01 10:00:00.200,,,magnetometer,Anna,-119.5,35,411\n"
                     "2021-05-01 10:00:00.300,,,magnetometer,Anna,-120.0,33,410\n"
                     "2021-05-01 10:00:00.000,,,magnetometer,Bert,1,2,3\n";
  if (!burst_column) return text;
  std::string out;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    out += text.substr(begin, end - begin) + (begin == 0 ? ",mag:magnetic-fields-raw\n" : ",\n");
  }
  return out;
}

// A still collar in reckon's layout for the accelerometer; the magnetometer and the GPS from the export.
std::string MagDescription(const std::string& folder, const std::string& individual) {
  std::string accel = "time,x,y,z\n";
  for (int i = 0; i < 4; ++i) accel += "1619863200." + std::to_string(i) + ",0,0,-1\n";
  WriteMagFile(folder + "/accel.csv", accel);
  return WriteMagFile(folder + "/deployment.toml",
                      "id = \"a\"\n" + individual + "[files]\naccel = \"accel.csv\"\n[mag]\nfile = \"export.csv\"\n"
                      "layout = \"movebank\"\ncalibration = \"none\"\n[gps]\nfile = \"export.csv\"\n"
                      "layout = \"movebank\"\n");
}

TEST(MovebankMagnetometer, OneAnimalsSamplesAreReadInOrder) {
  WriteMagFile("anna/export.csv", Export());
  const Deployment d = ReadDeployment(MagDescription("anna", "individual = \"Anna\"\n"));
  ASSERT_EQ(d.mag.size(), 4u);
  EXPECT_DOUBLE_EQ(d.mag.t_s[0], 1619863200.0);  // 2021-05-01 10:00:00 UTC
  EXPECT_NEAR(d.mag.t_s[3] - d.mag.t_s[0], 0.3, 1e-6);
  EXPECT_DOUBLE_EQ(d.mag.x[1], -121.0);
  EXPECT_DOUBLE_EQ(d.mag.z[2], 411.0);
  ASSERT_EQ(d.gps.size(), 1u);
}

TEST(MovebankMagnetometer, ASecondAnimalWithoutIndividualIsAnError) {
  WriteMagFile("two/export.csv", Export());
  const std::string m = ErrorOf([&] { ReadDeployment(MagDescription("two", "")); });
  EXPECT_TRUE(Contains(m, "Bert")) << m;
  EXPECT_TRUE(Contains(m, "Anna")) << m;
}

TEST(MovebankMagnetometer, BurstCellsAreRefusedAtTheirLine) {
  std::string text = Export(true);
  const std::string row = "magnetometer,Anna,-121.0,34,409,\n";
  text.replace(text.find(row), row.size(), "magnetometer,Anna,,,,-121 34 409 -120 33 410\n");
  const std::string csv = WriteMagFile("burst/export.csv", text);
  const std::string m = ErrorOf([&] { ReadDeployment(MagDescription("burst", "individual = \"Anna\"\n")); });
  EXPECT_TRUE(Contains(m, csv + ":4: this magnetometer row holds magnetometer bursts (mag:magnetic-fields-raw"))
      << m;
  // Another animal's burst is not this deployment's business.
  std::string other = Export(true);
  const std::string bert = "magnetometer,Bert,1,2,3,\n";
  other.replace(other.find(bert), bert.size(), "magnetometer,Bert,,,,1 2 3\n");
  WriteMagFile("bert/export.csv", other);
  EXPECT_EQ(ReadDeployment(MagDescription("bert", "individual = \"Anna\"\n")).mag.size(), 4u);
}

TEST(MovebankMagnetometer, TheLayoutsKeysAreItsOwn) {
  EXPECT_EQ(MovebankMagKeys(), (std::vector<std::string>{"file", "layout", "axes", "calibration", "skip_lines"}));
  WriteMagFile("keys/export.csv", Export());
  const std::string toml = MagDescription("keys", "individual = \"Anna\"\n");
  WriteMagFile("keys/deployment.toml",
            "id = \"a\"\nindividual = \"Anna\"\n[files]\naccel = \"accel.csv\"\n[mag]\nfile = \"export.csv\"\n"
            "layout = \"movebank\"\nrate_hz = 10\n[gps]\nfile = \"export.csv\"\nlayout = \"movebank\"\n");
  const std::string m = ErrorOf([&] { ReadDeployment(toml); });
  EXPECT_TRUE(Contains(m, toml + ":8: unknown key 'rate_hz'")) << m;
}

}  // namespace
}  // namespace reckon
