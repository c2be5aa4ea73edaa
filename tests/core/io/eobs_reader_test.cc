// Tests of e-obs bursts from a Movebank export (core/io/eobs_reader.h): a burst's cell parsed and interleaved by its
// axes, each sample timed at t0 + i/f and converted by the tag's zero point and slope, and every malformed cell
// refused at its file and line with what to do.
#include "core/io/eobs_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

std::string WriteEobs(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/eobs_" + name, text);
}

// zero_count 2048 and 0.001 g per count on every axis: 2148 is +0.1 g, 1948 is -0.1 g, 1048 is -1 g.
EobsReadOptions Options() {
  EobsReadOptions o;
  o.zero_count = {2048, 2048, 2048};
  o.slope_g_per_count = {0.001, 0.001, 0.001};
  return o;
}

const MovebankBurstKind& kEobsKind = kEobsAccelerationBursts;  // The cell parser is every Movebank burst's.

constexpr const char* kHeader =
    "event-id,timestamp,location-long,location-lat,sensor-type,individual-local-identifier,eobs:acceleration-axes,"
    "eobs:acceleration-sampling-frequency-per-axis,eobs:accelerations-raw\n";

TEST(EobsReaderTest, ACellIsInterleavedByItsAxes) {
  MovebankBurst burst;
  std::string error;
  ASSERT_TRUE(ParseMovebankBurst("2034 2377 1980 2035  2378 1981", "XYZ", kEobsKind, &burst, &error)) << error;
  EXPECT_EQ(burst.samples_per_axis(), 2u);
  EXPECT_EQ(burst.values[3], 2035);
  EXPECT_EQ(burst.axis_of_column, (std::array<int, 3>{0, 1, 2}));
  ASSERT_TRUE(ParseMovebankBurst("1 2 3", "zxy", kEobsKind, &burst, &error)) << error;
  EXPECT_EQ(burst.axis_of_column, (std::array<int, 3>{2, 0, 1}));  // Column 0 is Z, 1 is X, 2 is Y.
}

TEST(EobsReaderTest, AMalformedCellSaysWhatIsWrong) {
  MovebankBurst burst;
  std::string e;
  EXPECT_FALSE(ParseMovebankBurst("2034 20x7 1980", "XYZ", kEobsKind, &burst, &e));
  EXPECT_TRUE(Contains(e, "value 2, '20x7', is not a whole count in [0, 4095]")) << e;
  EXPECT_FALSE(ParseMovebankBurst("2034 2377.5 1980", "XYZ", kEobsKind, &burst, &e));
  EXPECT_TRUE(Contains(e, "'2377.5'")) << e;
  EXPECT_FALSE(ParseMovebankBurst("2034 4096 1980", "XYZ", kEobsKind, &burst, &e));  // Beyond 12 bits.
  EXPECT_FALSE(ParseMovebankBurst("2034 -3 1980", "XYZ", kEobsKind, &burst, &e));
  EXPECT_FALSE(ParseMovebankBurst("2034 2377 1980 2035", "XYZ", kEobsKind, &burst, &e));
  EXPECT_TRUE(Contains(e, "holds 4 counts, not a multiple of the 3 axes 'XYZ'")) << e;
  EXPECT_FALSE(ParseMovebankBurst("2034 2377", "XY", kEobsKind, &burst, &e));
  EXPECT_TRUE(Contains(e, "eobs:acceleration-axes 'XY': reckon needs the three axes X, Y and Z once each")) << e;
  EXPECT_FALSE(ParseMovebankBurst("1 2 3", "XXZ", kEobsKind, &burst, &e));
}

TEST(EobsReaderTest, BurstsBecomeTimedSamplesInG) {
  // Two bursts of one animal at 10 Hz, 60 s apart, among a GPS row and another animal's burst.
  const std::string path = WriteEobs(
      "two_bursts.csv",
      std::string(kHeader) +
          "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,10,2148 2048 1048 1948 2048 1048 2148 2048 1048\n"
          "2,2021-05-01 10:00:30.000,8.1,47.7,gps,Anna,,,\n"
          "3,2021-05-01 10:01:00.000,,,acceleration,Anna,ZYX,10,1048 2048 1948 1048 2048 2148\n"
          "4,2021-05-01 10:00:00.000,,,acceleration,Bert,XYZ,10,2048 2048 1048\n");
  EobsReadOptions o = Options();
  o.individual = "Anna";
  ReadReport report;
  const Vec3Series a = ReadEobsAccelerations(path, o, &report);
  ASSERT_EQ(a.size(), 5u);
  const double t0 = 1619863200.0;  // 2021-05-01 10:00:00 UTC
  EXPECT_DOUBLE_EQ(a.t_s[0], t0);
  EXPECT_DOUBLE_EQ(a.t_s[1], t0 + 0.1);
  EXPECT_DOUBLE_EQ(a.t_s[2], t0 + 0.2);
  EXPECT_DOUBLE_EQ(a.t_s[3], t0 + 60.0);
  EXPECT_DOUBLE_EQ(a.t_s[4], t0 + 60.1);
  EXPECT_NEAR(a.x[0], 0.1, 1e-12);
  EXPECT_NEAR(a.x[1], -0.1, 1e-12);
  EXPECT_NEAR(a.y[0], 0.0, 1e-12);
  EXPECT_NEAR(a.z[0], -1.0, 1e-12);
  EXPECT_NEAR(a.x[3], -0.1, 1e-12);  // ZYX: the third column is X.
  EXPECT_NEAR(a.x[4], 0.1, 1e-12);
  EXPECT_NEAR(a.z[4], -1.0, 1e-12);
  std::string notes;
  for (const std::string& n : report.notes) notes += n + "\n";
  EXPECT_TRUE(Contains(notes, "2 e-obs burst(s) of 2-3 samples per axis at 10 Hz, 5 samples")) << notes;
  EXPECT_TRUE(Contains(notes, "(accel): 2 row(s) of other animals or sensors left out")) << notes;
  EXPECT_TRUE(Contains(notes, "1 gap(s) longer than 5 s between bursts (longest 59.8 s)")) << notes;
}

TEST(EobsReaderTest, PerAxisCalibrationAppliesToTheSensorAxes) {
  const std::string path = WriteEobs("per_axis.csv", std::string(kHeader) +
                                                         "1,2021-05-01 10:00:00.000,,,acceleration,Anna,YXZ,20,"
                                                         "2000 2100 1100\n");
  EobsReadOptions o = Options();
  o.zero_count = {2100, 2000, 2100};       // X, Y, Z
  o.slope_g_per_count = {0.01, 0.002, 0.001};
  ReadReport report;
  const Vec3Series a = ReadEobsAccelerations(path, o, &report);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a.x[0], 0.0, 1e-12);   // Column 2 is X: (2100 - 2100) x 0.01
  EXPECT_NEAR(a.y[0], 0.0, 1e-12);   // Column 1 is Y: (2000 - 2000) x 0.002
  EXPECT_NEAR(a.z[0], -1.0, 1e-12);  // (1100 - 2100) x 0.001
}

// The file's line 2 holds `row`; the read stops there with `expected` in the message and the way out.
void ExpectRowError(const std::string& name, const std::string& row, const std::string& expected) {
  const std::string path = WriteEobs(name, std::string(kHeader) + row);
  ReadReport report;
  const std::string e = ErrorOf([&] { ReadEobsAccelerations(path, Options(), &report); });
  EXPECT_TRUE(Contains(e, path + ":2: ")) << e;
  EXPECT_TRUE(Contains(e, expected)) << e;
  EXPECT_TRUE(Contains(e, "skip_lines")) << e;
}

TEST(EobsReaderTest, MalformedRowsStopAtTheirLine) {
  ExpectRowError("token.csv", "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,10,2148 2048 1O48\n",
                 "value 3, '1O48', is not a whole count");
  ExpectRowError("count.csv", "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,10,2148 2048 1048 2148\n",
                 "holds 4 counts, not a multiple of the 3 axes");
  ExpectRowError("frequency.csv", "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,,2148 2048 1048\n",
                 "eobs:acceleration-sampling-frequency-per-axis is missing");
  ExpectRowError("zero_frequency.csv", "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,0,2148 2048 1048\n",
                 "outside the valid range [0.1, 1000] Hz");
  ExpectRowError("late.csv", "1,2099-12-31 23:59:59.000,,,acceleration,Anna,XYZ,0.1,2148 2048 1048 1948 2048 1048\n",
                 "the burst's last sample falls after 2099");
  ExpectRowError("axes.csv", "1,2021-05-01 10:00:00.000,,,acceleration,Anna,,10,2148 2048 1048\n",
                 "eobs:acceleration-axes ''");
}

TEST(EobsReaderTest, BurstsOutOfOrderOrOverlappingAreRefusedAndRepeatsDropped) {
  const std::string row = ",,,acceleration,Anna,XYZ,10,2148 2048 1048 1948 2048 1048\n";
  const std::string back = WriteEobs("back.csv", std::string(kHeader) + "1,2021-05-01 10:01:00.000" + row +
                                                     "2,2021-05-01 10:00:00.000" + row);
  ReadReport report;
  const std::string e = ErrorOf([&] { ReadEobsAccelerations(back, Options(), &report); });
  EXPECT_TRUE(Contains(e, back + ":3: burst at 2021-05-01T10:00:00.000Z is earlier than the burst on line 2")) << e;
  EXPECT_TRUE(Contains(e, "sort the file")) << e;
  // The first burst's two samples end at 10:00:00.1; one starting at 10:00:00.05 overlaps it.
  const std::string overlap = WriteEobs("overlap.csv", std::string(kHeader) + "1,2021-05-01 10:00:00.000" + row +
                                                           "2,2021-05-01 10:00:00.050" + row);
  const std::string o = ErrorOf([&] { ReadEobsAccelerations(overlap, Options(), &report); });
  EXPECT_TRUE(Contains(o, overlap + ":3: burst at 2021-05-01T10:00:00.050Z starts before the burst on line 2 ends"))
      << o;
  const std::string repeat = WriteEobs("repeat.csv", std::string(kHeader) + "1,2021-05-01 10:00:00.000" + row +
                                                         "2,2021-05-01 10:00:00.000" + row);
  ReadReport repeat_report;
  EXPECT_EQ(ReadEobsAccelerations(repeat, Options(), &repeat_report).size(), 2u);
  EXPECT_EQ(repeat_report.duplicate_rows_dropped, 1u);
}

TEST(EobsReaderTest, AConversionThatGivesNoGravityIsRefused) {
  const std::string path = WriteEobs("slope.csv", std::string(kHeader) +
                                                      "1,2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,10,"
                                                      "2148 2048 1048 1948 2048 1048\n");
  EobsReadOptions o = Options();
  o.slope_g_per_count = {0.01, 0.01, 0.01};  // Ten times too large: |a| = 10 g at rest.
  ReadReport report;
  const std::string e = ErrorOf([&] { ReadEobsAccelerations(path, o, &report); });
  EXPECT_TRUE(Contains(e, "median |a| of 10.050 g")) << e;
  EXPECT_TRUE(Contains(e, "zero_count and slope_g_per_count")) << e;
  o.slope_g_per_count = {kNaN, 0.001, 0.001};
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadEobsAccelerations(path, o, &report); }), "slope_g_per_count (X)"));
}

}  // namespace
}  // namespace reckon
