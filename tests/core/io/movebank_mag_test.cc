// The magnetometer rows of a Movebank export ([mag] layout = "movebank"; core/io/movebank.h): one animal's
// samples in their order, read beside GPS rows and another animal's, a second animal without `individual`; and
// the magnetometer's bursts, timed and interleaved as e-obs's accelerations, each malformed cell stopping the read
// at its line.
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
// With burst_columns, every row ends with the three burst attributes, empty.
std::string Export(bool burst_columns = false) {
  std::string text = std::string(kMagHeader) +
                     "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,,,\n"
                     "2021-05-01 10:00:00.000,,,magnetometer,Anna,-120.5,33,410\n"
                     "2021-05-01 10:00:00.100,,,magnetometer,Anna,-121.0,34,409\n"
                     "2021-05-01 10:00:00.200,,,magnetometer,Anna,-119.5,35,411\n"
                     "2021-05-01 10:00:00.300,,,magnetometer,Anna,-120.0,33,410\n"
                     "2021-05-01 10:00:00.000,,,magnetometer,Bert,1,2,3\n";
  if (!burst_columns) return text;
  std::string out;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    out += text.substr(begin, end - begin) +
           (begin == 0 ? ",mag:magnetic-field-axes,mag:magnetic-field-sampling-frequency-per-axis,"
                         "mag:magnetic-fields-raw\n"
                       : ",,,\n");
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

TEST(MovebankMagnetometer, AnAnimalsRowsAreReadInOneLayout) {
  // One burst cell among Anna's one-sample rows: her rows are bursts, and her first one-sample row (line 3) stops
  // the read rather than being dropped as a row without a burst.
  std::string text = Export(true);
  const std::string row = "magnetometer,Anna,-121.0,34,409,,,\n";
  text.replace(text.find(row), row.size(), "magnetometer,Anna,,,,XYZ,10,-121 34 409 -120 33 410\n");
  const std::string csv = WriteMagFile("burst/export.csv", text);
  const std::string m = ErrorOf([&] { ReadDeployment(MagDescription("burst", "individual = \"Anna\"\n")); });
  EXPECT_TRUE(Contains(m, csv + ":3: this magnetometer row holds one sample (mag:magnetic-field-raw-x, ...) where "
                                "the animal's other rows hold bursts (mag:magnetic-fields-raw)"))
      << m;
  // Another animal's burst is not this deployment's business.
  std::string other = Export(true);
  const std::string bert = "magnetometer,Bert,1,2,3,,,\n";
  other.replace(other.find(bert), bert.size(), "magnetometer,Bert,,,,XYZ,10,1 2 3\n");
  WriteMagFile("bert/export.csv", other);
  EXPECT_EQ(ReadDeployment(MagDescription("bert", "individual = \"Anna\"\n")).mag.size(), 4u);
}

const char kMagBurstHeader[] =
    "timestamp,location-long,location-lat,sensor-type,individual-local-identifier,mag:magnetic-field-axes,"
    "mag:magnetic-field-sampling-frequency-per-axis,mag:magnetic-fields-raw\n";

TEST(MovebankMagnetometer, BurstsAreTimedAndInterleavedByTheirAxes) {
  // Worked by hand: Anna's first burst starts at 2021-05-01 10:00:00 UTC (1619863200 s) at 4 Hz with axes YZX, so
  // "1 2 3 4 5 6" is (Y, Z, X) = (1, 2, 3) at t0 and (4, 5, 6) at t0 + 0.25 s; her second, 1 s later at 2 Hz in XYZ,
  // is (-120.5, 33, 410) at t0 + 1 s and (-121, 34, 409.5) at t0 + 1.5 s. Her fix and Bert's burst are left out.
  const std::string csv = WriteMagFile("bursts/export.csv", std::string(kMagBurstHeader) +
                                                                "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,,,\n"
                                                                "2021-05-01 10:00:00.000,,,magnetometer,Anna,YZX,4,"
                                                                "1 2 3 4 5 6\n"
                                                                "2021-05-01 10:00:01.000,,,magnetometer,Anna,XYZ,2,"
                                                                "-120.5 33 410  -121 34 409.5\n"
                                                                "2021-05-01 10:00:00.000,,,magnetometer,Bert,XYZ,4,"
                                                                "7 8 9\n");
  ReadReport report;
  const Vec3Series s = ReadMagnetometerBursts(csv, {"Anna", 5.0, {}, ""}, &report);
  ASSERT_EQ(s.size(), 4u);
  const double t0_s = 1619863200.0;
  const std::vector<double> t = {t0_s, t0_s + 0.25, t0_s + 1.0, t0_s + 1.5};
  const std::vector<double> x = {3, 6, -120.5, -121}, y = {1, 4, 33, 34}, z = {2, 5, 410, 409.5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.t_s[i], t[i]) << i;  // Exact: t0 + i/f with f a power of two.
    EXPECT_EQ(s.x[i], x[i]) << i;
    EXPECT_EQ(s.y[i], y[i]) << i;
    EXPECT_EQ(s.z[i], z[i]) << i;
  }
  bool noted = false;
  for (const std::string& note : report.notes) noted = noted || Contains(note, "2 magnetometer burst(s) of 2 samples");
  EXPECT_TRUE(noted);
}

TEST(MovebankMagnetometer, AMalformedBurstStopsTheReadAtItsLine) {
  const std::string good = "2021-05-01 10:00:00.000,,,magnetometer,Anna,XYZ,4,1 2 3 4 5 6\n";
  const struct {
    const char* name;
    const char* row;
    const char* message;
  } cases[] = {
      {"token", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XYZ,4,1 2 3 4 5 x6\n",
       "mag:magnetic-fields-raw: value 6, 'x6', is not a number"},
      {"nan", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XYZ,4,1 NaN 3\n", "value 2, 'NaN', is not a number"},
      {"range", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XYZ,4,1 2 3e9\n", "value 3, '3e9', is not a number"},
      {"cut", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XYZ,4,1 2 3 4\n",
       "holds 4 values, not a multiple of the 3 axes 'XYZ'"},
      {"axes", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XY,4,1 2 3\n",
       "mag:magnetic-field-axes 'XY': reckon needs the three axes X, Y and Z once each (a burst of fewer axes gives "
       "no heading)"},
      {"frequency", "2021-05-01 10:00:10.000,,,magnetometer,Anna,XYZ,,1 2 3\n",
       "mag:magnetic-field-sampling-frequency-per-axis is missing"},
      {"earlier", "2021-05-01 09:59:59.000,,,magnetometer,Anna,XYZ,4,1 2 3\n", "is earlier than the burst on line 2"},
      {"overlap", "2021-05-01 10:00:00.100,,,magnetometer,Anna,XYZ,4,1 2 3\n", "starts before the burst on line 2"},
  };
  for (const auto& c : cases) {
    const std::string csv =
        WriteMagFile(std::string("bad_") + c.name + ".csv", std::string(kMagBurstHeader) + good + c.row);
    ReadReport report;
    const std::string m = ErrorOf([&] { ReadMagnetometerBursts(csv, {"Anna", 5.0, {}, ""}, &report); });
    EXPECT_TRUE(Contains(m, csv + ":3: ")) << c.name << ": " << m;
    EXPECT_TRUE(Contains(m, c.message)) << c.name << ": " << m;
    EXPECT_TRUE(Contains(m, "[mag] skip_lines")) << c.name << ": " << m;
  }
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
