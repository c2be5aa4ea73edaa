// Tests of the stream readers: each row rule of readers.h on small files written here, the phyphox folder (both
// header styles, with and without meta/time.csv), and the real recordings in data/fixtures/ against facts counted
// independently of reckon (Python's csv module, the recordings' READMEs, hand arithmetic).
#include "core/io/readers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/io/axes.h"
#include "core/io/time_parse.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::ErrorOf;
using test::Contains;

// Times near 1.2e9 s as doubles: 2.4e-7 s resolution; 1/16 s steps are exact binary fractions anyway.
constexpr double kToleranceTime_s = 1e-6;
// m/s² to g is one multiplication: the result is within a few ulps.
constexpr double kToleranceUnits = 1e-12;

std::string Tmp(const std::string& name) { return std::string(RECKON_TEST_TMP) + "/readers_" + name; }

std::string WriteTmp(const std::string& name, const std::string& text) {
  return test::WriteTestFile(Tmp(name), text);
}

Vec3ReadOptions Accel(const std::string& units = "g") {
  Vec3ReadOptions o;
  o.units = units;
  return o;
}

TEST(ReadersTest, GpsCsvAllColumns) {
  const std::string path = WriteTmp("gps_all.csv",
                                     "time,lat_deg,lon_deg,h_acc_m,speed_mps,speed_acc_mps,course_deg,course_acc_deg\n"
                                     "2023-11-14T22:13:20Z,43.5,1.39,4.5,1.25,0.5,90,10\n"
                                     "2023-11-14T22:13:21.5Z,43.6,1.40,,,,-90,\n");
  ReadReport report;
  const std::vector<GpsFix> fixes = ReadGpsCsv(path, &report);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_EQ(fixes[0].t_s, 1700000000.0);
  EXPECT_NEAR(fixes[1].t_s, 1700000001.5, kToleranceTime_s);
  EXPECT_EQ(fixes[0].lat_deg, 43.5);
  EXPECT_EQ(fixes[0].h_acc_m, 4.5);
  EXPECT_EQ(fixes[0].speed_mps, 1.25);
  EXPECT_NEAR(fixes[0].course_rad, kPi / 2, kToleranceUnits);
  EXPECT_NEAR(fixes[0].course_acc_rad, kPi / 18, kToleranceUnits);
  EXPECT_TRUE(std::isnan(fixes[1].h_acc_m));  // Optional and empty: missing, row kept.
  EXPECT_NEAR(fixes[1].course_rad, 1.5 * kPi, kToleranceUnits);  // −90° wrapped to 270°.
  EXPECT_EQ(report.rows_read, 2u);
  EXPECT_EQ(report.nan_rows_dropped, 0u);
}

TEST(ReadersTest, GpsOutOfRangeLatitudeIsAnError) {
  const std::string path = WriteTmp("gps_swapped.csv", "time,lat_deg,lon_deg\n0,1.39,143.5\n1,143.5,1.39\n");
  ReadReport report;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadGpsCsv(path, &report); }), "swapped"));
}

TEST(ReadersTest, AccelInMetresPerSecondSquaredBecomesG) {
  const std::string path = WriteTmp("accel_mps2.csv",
                                     "time,x,y,z\n0,0,0,9.80665\n0.02,9.80665,0,0\n0.04,0,-9.80665,0\n");
  ReadReport report;
  const Vec3Series s = ReadVec3Csv(path, Accel("m/s2"), &report);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s.z[0], 1.0, kToleranceUnits);
  EXPECT_NEAR(s.x[1], 1.0, kToleranceUnits);
  EXPECT_NEAR(s.y[2], -1.0, kToleranceUnits);
  EXPECT_NEAR(s.t_s[2], 0.04, kToleranceTime_s);
}

TEST(ReadersTest, NanRowsAreDroppedAndCounted) {
  const std::string path =
      WriteTmp("accel_nan.csv", "time,x,y,z\n0,0,0,1\n1,NaN,0,1\n2,0,,1\n,0,0,1\n3,0,NA,1\n4,0,0,1\n");
  ReadReport report;
  const Vec3Series s = ReadVec3Csv(path, Accel(), &report);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.t_s[1], 4.0);
  EXPECT_EQ(report.rows_read, 6u);
  EXPECT_EQ(report.nan_rows_dropped, 4u);
  ASSERT_FALSE(report.notes.empty());
  EXPECT_TRUE(Contains(report.notes[0], path));
  EXPECT_TRUE(Contains(report.notes[0], "dropped 4"));
}

TEST(ReadersTest, UnsortedTimeIsAnErrorNamingTheLine) {
  const std::string path = WriteTmp("accel_unsorted.csv", "time,x,y,z\n0,0,0,1\n2,0,0,1\n1,0,0,1\n");
  ReadReport report;
  const std::string message = ErrorOf([&] { ReadVec3Csv(path, Accel(), &report); });
  EXPECT_TRUE(Contains(message, path + ":4:")) << message;
  EXPECT_TRUE(Contains(message, "sort the file by time")) << message;
  EXPECT_TRUE(Contains(message, "line 3")) << message;
}

TEST(ReadersTest, DuplicateTimeKeepsTheFirstRow) {
  const std::string path = WriteTmp("accel_dup.csv", "time,x,y,z\n0,0.1,0,1\n1,0.2,0,1\n1,0.3,0,1\n2,0.4,0,1\n");
  ReadReport report;
  const Vec3Series s = ReadVec3Csv(path, Accel(), &report);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.x[1], 0.2);
  EXPECT_EQ(s.x[2], 0.4);
  EXPECT_EQ(report.duplicate_rows_dropped, 1u);
}

TEST(ReadersTest, GapIsCountedWithTheLongestAndDataKept) {
  const std::string path =
      WriteTmp("accel_gap.csv", "time,x,y,z\n0,0,0,1\n1,0,0,1\n7.5,0,0,1\n8,0,0,1\n20,0,0,1\n21,0,0,1\n");
  ReadReport report;
  Vec3ReadOptions o = Accel();
  o.gap_s = 5.0;
  const Vec3Series s = ReadVec3Csv(path, o, &report);
  EXPECT_EQ(s.size(), 6u);
  EXPECT_EQ(report.gaps, 2u);  // 6.5 s and 12 s; the 1 s steps are not gaps.
  EXPECT_EQ(report.longest_gap_s, 12.0);
}

TEST(ReadersTest, EmptyAndHeaderOnlyFilesAreErrors) {
  ReadReport report;
  const std::string empty = WriteTmp("accel_empty.csv", "");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(empty, Accel(), &report); }), "empty"));
  const std::string header = WriteTmp("accel_header.csv", "time,x,y,z\n");
  const std::string message = ErrorOf([&] { ReadVec3Csv(header, Accel(), &report); });
  EXPECT_TRUE(Contains(message, header)) << message;
  EXPECT_TRUE(Contains(message, "no data rows")) << message;
}

TEST(ReadersTest, MissingFileAndMissingColumn) {
  ReadReport report;
  const std::string absent = Tmp("no_such_accel.csv");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(absent, Accel(), &report); }), absent));
  const std::string path = WriteTmp("accel_no_z.csv", "time,x,y,w\n0,0,0,1\n");
  const std::string message = ErrorOf([&] { ReadVec3Csv(path, Accel(), &report); });
  EXPECT_TRUE(Contains(message, "no column 'z'")) << message;
  EXPECT_TRUE(Contains(message, "'time', 'x', 'y', 'w'")) << message;
}

TEST(ReadersTest, UnparsableNumber) {
  ReadReport report;
  const std::string path = WriteTmp("accel_bad_number.csv", "time,x,y,z\n0,0,0,1\n1,0,abc,1\n");
  const std::string message = ErrorOf([&] { ReadVec3Csv(path, Accel(), &report); });
  EXPECT_TRUE(Contains(message, path + ":3: column 'y': cannot read 'abc' as a number")) << message;
}

TEST(ReadersTest, WrongUnitsGuard) {
  ReadReport report;
  const std::string mps2 = WriteTmp("accel_really_mps2.csv", "time,x,y,z\n0,0.1,0.2,9.7\n1,0.3,-0.1,9.9\n2,0,0,9.8\n");
  const std::string as_g = ErrorOf([&] { ReadVec3Csv(mps2, Accel("g"), &report); });
  EXPECT_TRUE(Contains(as_g, "looks like m/s²")) << as_g;
  EXPECT_TRUE(Contains(as_g, "[accel] units")) << as_g;
  EXPECT_TRUE(Contains(as_g, "\"m/s2\"")) << as_g;
  const std::string g = WriteTmp("accel_really_g.csv", "time,x,y,z\n0,0.01,0.02,-0.99\n1,0.03,-0.01,-1.01\n");
  const std::string as_mps2 = ErrorOf([&] { ReadVec3Csv(g, Accel("m/s2"), &report); });
  EXPECT_TRUE(Contains(as_mps2, "looks like g")) << as_mps2;
  // A magnetometer (no units declared) is never checked: 9.8 µT is a plausible field.
  Vec3ReadOptions mag;
  mag.stream = "mag";
  EXPECT_EQ(ReadVec3Csv(mps2, mag, &report).size(), 3u);
}

TEST(ReadersTest, WholeSecondStampsAreSpreadByTheDocumentedRule) {
  // Rate 4 Hz. Second 100 has 3 rows (first of the file: end-aligned, 100.25, 100.5, 100.75); second 101 is full
  // (101, 101.25, 101.5, 101.75); second 102 has 2 rows inside a run (start-aligned: 102, 102.25); then a jump to
  // 110 with 2 rows (first of a new run: end-aligned, 110.5, 110.75); then 111 with 1 row (111).
  std::string text = "time,x,y,z\n";
  const int counts[][2] = {{100, 3}, {101, 4}, {102, 2}, {110, 2}, {111, 1}};
  for (const auto& c : counts) {
    for (int j = 0; j < c[1]; ++j) text += std::to_string(c[0]) + ",0,0,1\n";
  }
  const std::string path = WriteTmp("accel_whole_seconds.csv", text);
  Vec3ReadOptions o = Accel();
  o.rate_hz = 4;
  ReadReport report;
  const Vec3Series s = ReadVec3Csv(path, o, &report);
  const double expected[] = {100.25, 100.5, 100.75, 101, 101.25, 101.5, 101.75, 102, 102.25, 110.5, 110.75, 111};
  ASSERT_EQ(s.size(), std::size(expected));
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s.t_s[i], expected[i]) << i;
  EXPECT_EQ(report.duplicate_rows_dropped, 0u);
  EXPECT_EQ(report.gaps, 1u);  // 102.25 -> 110.5.
}

TEST(ReadersTest, WholeSecondOverflowAndFractionAreErrors) {
  Vec3ReadOptions o = Accel();
  o.rate_hz = 2;
  ReadReport report;
  const std::string path = WriteTmp("accel_overflow.csv", "time,x,y,z\n5,0,0,1\n5,0,0,1\n5,0,0,1\n");
  const std::string message = ErrorOf([&] { ReadVec3Csv(path, o, &report); });
  EXPECT_TRUE(Contains(message, path + ":4:")) << message;
  EXPECT_TRUE(Contains(message, "rate_hz = 2")) << message;
  const std::string fraction = WriteTmp("accel_fraction.csv", "time,x,y,z\n5.5,0,0,1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(fraction, o, &report); }), "whole seconds"));
  Vec3ReadOptions bad_rate = Accel();
  bad_rate.rate_hz = 12.5;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(fraction, bad_rate, &report); }), "whole number"));
}

TEST(ReadersTest, SkipLinesIgnoresDeclaredRows) {
  const std::string path = WriteTmp("accel_skip.csv", "time,x,y,z\n0,0,0,1\n99,0,0,1\n1,0,0,1\n");
  Vec3ReadOptions o = Accel();
  ReadReport report;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(path, o, &report); }), "sort the file by time"));
  o.skip_lines = {3};
  const Vec3Series s = ReadVec3Csv(path, o, &report);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.t_s[1], 1.0);
}

TEST(ReadersTest, CollarEpochs) {
  const std::string path = WriteTmp("epochs.csv",
                                     "time,vedba_g,acc_x_g,acc_y_g,acc_z_g,mag_x,mag_y,mag_z\n"
                                     "0,0.1,0.01,0.02,-0.99,20,0,-40\n"
                                     "2,0.2,0.03,0.04,-0.98,21,1,-41\n"
                                     "10,NaN,0,0,-1,0,0,0\n"
                                     "12,0.3,0,0,-1,22,2,-42\n");
  ReadReport report;
  const std::vector<CollarEpoch> e = ReadCollarEpochsCsv(path, &report, 5.0);
  ASSERT_EQ(e.size(), 3u);
  // Stored as floats (core/types.h): the float nearest the double read.
  EXPECT_EQ(e[1].vedba_g, static_cast<float>(0.2));
  EXPECT_EQ(e[1].mean_acc_g.y, static_cast<float>(0.04));
  EXPECT_EQ(e[2].mean_mag.z, -42.0);
  EXPECT_EQ(report.nan_rows_dropped, 1u);
  EXPECT_EQ(report.gaps, 1u);
  EXPECT_EQ(report.longest_gap_s, 10.0);
}

TEST(ReadersTest, PhyphoxNewerHeadersWithMetaTimeAndAPause) {
  namespace fs = std::filesystem;
  const std::string dir = Tmp("phyphox_new");
  fs::create_directories(dir + "/meta");
  WriteTmp("phyphox_new/Accelerometer.csv",
            "\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\"\n"
            "0.0,0,0,9.80665\n1.0,0,0,9.80665\n2.0,NaN,NaN,NaN\n3.0,0,0,9.80665\n");
  WriteTmp("phyphox_new/Magnetometer.csv",
            "\"Time (s)\",\"Magnetic field x (µT)\",\"Magnetic field y (µT)\",\"Magnetic field z (µT)\"\n"
            "0.5,20,0,-40\n2.5,21,0,-41\n");
  WriteTmp("phyphox_new/Location.csv",
            "\"Time (s)\",\"Latitude (°)\",\"Longitude (°)\",\"Height (m)\",\"Velocity (m/s)\",\"Direction (°)\","
            "\"Horizontal Accuracy (m)\",\"Vertical Accuracy (m)\"\n"
            "0.5,43.5,1.39,150,-1,-1,5,5\n2.5,43.6,1.40,150,1.5,45,4,4\n");
  // Recorded 0–2 s from 1700000000, paused, restarted 100 s later at experiment time 2 s.
  WriteTmp("phyphox_new/meta/time.csv",
            "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
            "\"START\",0.0,1700000000.0,\"2023-11-14 22:13:20 UTC\"\n"
            "\"PAUSE\",2.0,1700000002.0,\"2023-11-14 22:13:22 UTC\"\n"
            "\"START\",2.0,1700000102.0,\"2023-11-14 22:15:02 UTC\"\n");
  ReadReport report;
  const PhyphoxRecording rec = ReadPhyphoxFolder(dir, 5.0, &report);
  EXPECT_TRUE(rec.absolute_time);
  ASSERT_EQ(rec.accel_g.size(), 3u);
  EXPECT_EQ(rec.accel_g.t_s[0], 1700000000.0);
  EXPECT_EQ(rec.accel_g.t_s[2], 1700000103.0);  // Experiment time 3 s = 1 s after the second START.
  EXPECT_NEAR(rec.accel_g.z[0], 1.0, kToleranceUnits);
  ASSERT_EQ(rec.mag.size(), 2u);
  EXPECT_EQ(rec.mag.x[1], 21.0);
  EXPECT_EQ(rec.mag.t_s[1], 1700000102.5);
  ASSERT_EQ(rec.gps.size(), 2u);
  EXPECT_TRUE(std::isnan(rec.gps[0].speed_mps));  // −1 = missing.
  EXPECT_TRUE(std::isnan(rec.gps[0].course_rad));
  EXPECT_EQ(rec.gps[1].speed_mps, 1.5);
  EXPECT_NEAR(rec.gps[1].course_rad, kPi / 4, kToleranceUnits);
  EXPECT_EQ(rec.gps[1].h_acc_m, 4.0);
  EXPECT_EQ(report.nan_rows_dropped, 1u);
}

TEST(ReadersTest, PhyphoxFolderErrors) {
  ReadReport report;
  const std::string not_dir = Tmp("phyphox_missing");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPhyphoxFolder(not_dir, 5.0, &report); }), "not a folder"));
  std::filesystem::create_directories(Tmp("phyphox_empty"));
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ReadPhyphoxFolder(Tmp("phyphox_empty"), 5.0, &report); }), "no Accelerometer.csv"));
  WriteTmp("phyphox_wrong/Accelerometer.csv", "\"Time (s)\",\"A\",\"B\",\"C\"\n0,0,0,9.8\n");
  const std::string message = ErrorOf([&] { ReadPhyphoxFolder(Tmp("phyphox_wrong"), 5.0, &report); });
  EXPECT_TRUE(Contains(message, "'X (m/s^2)' or 'Acceleration x (m/s^2)'")) << message;
}

// The real phyphox walk (data/fixtures/phyphox-walk-toulouse), older header style, no meta/time.csv.
TEST(ReadersTest, RealPhyphoxWalk) {
  ReadReport report;
  const PhyphoxRecording rec =
      ReadPhyphoxFolder(std::string(RECKON_DATA_DIR) + "/fixtures/phyphox-walk-toulouse", 5.0, &report);
  // Row counts by Python's csv module (data/fixtures/README.md): no NaN, no duplicate, sorted.
  EXPECT_EQ(rec.accel_g.size(), 10577u);
  EXPECT_EQ(rec.mag.size(), 10575u);
  EXPECT_EQ(rec.gps.size(), 35u);
  EXPECT_FALSE(rec.absolute_time);
  EXPECT_EQ(report.nan_rows_dropped, 0u);
  EXPECT_EQ(report.duplicate_rows_dropped, 0u);
  // First and last rows as written in the files.
  EXPECT_EQ(rec.accel_g.t_s.front(), 3.446083327E-3);
  EXPECT_EQ(rec.accel_g.t_s.back(), 1.050516481E2);
  EXPECT_EQ(rec.gps.front().lat_deg, 4.356515300E1);
  EXPECT_EQ(rec.gps.front().h_acc_m, 6.693864595E2);
  // Velocity is −1 in the first 18 rows (network fixes) and Direction in all 35: both read as missing.
  std::size_t speeds = 0, courses = 0;
  for (const GpsFix& f : rec.gps) {
    speeds += std::isnan(f.speed_mps) ? 0 : 1;
    courses += std::isnan(f.course_rad) ? 0 : 1;
  }
  EXPECT_EQ(speeds, 35u - 18u);
  EXPECT_EQ(courses, 0u);
}

// The real fur seal recording (data/fixtures/furseal-trackreconstruction) through the declared-columns reader.
Vec3ReadOptions FurSealAccel() {
  Vec3ReadOptions o;
  o.time_columns = {"Date", "Time"};
  o.time_format = "%d-%b-%Y %H:%M:%S";
  o.value_columns = {"AccSurge", "AccSway", "AccHeave"};
  o.units = "m/s2";
  o.rate_hz = 16;
  return o;
}

TEST(ReadersTest, RealFurSealRawData) {
  ReadReport report;
  const Vec3Series s =
      ReadVec3Csv(std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/rawdata.csv",
                  FurSealAccel(), &report);
  EXPECT_EQ(s.size(), 133100u);  // The package's documentation and the README: 133,100 rows.
  EXPECT_EQ(report.nan_rows_dropped, 0u);
  EXPECT_EQ(report.duplicate_rows_dropped, 0u);
  EXPECT_EQ(report.gaps, 0u);
  // 22-Jul-2009 01:18:55 UTC = 1248225535 (time_parse_test.cc, by hand); its second holds 16 rows, so it is full
  // and starts at the stamp.
  constexpr double kStart_s = 1248225535.0;
  EXPECT_EQ(s.t_s[0], kStart_s);
  EXPECT_NEAR(s.t_s[1] - s.t_s[0], 1.0 / 16, kToleranceTime_s);
  EXPECT_EQ(s.t_s[16], kStart_s + 1.0);
  // Last second 03:37:33 holds 12 rows (counted with uniq -c), start-aligned: the last row is at +11/16 s.
  const double last_stamp = kStart_s + (3 * 3600 + 37 * 60 + 33) - (1 * 3600 + 18 * 60 + 55);
  EXPECT_NEAR(s.t_s.back(), last_stamp + 11.0 / 16, kToleranceTime_s);
  // First row: AccSurge -0.428, AccHeave 9.095 m/s².
  EXPECT_NEAR(s.x[0], -0.428 / kStandardGravity_mps2, kToleranceUnits);
  EXPECT_NEAR(s.z[0], 9.095 / kStandardGravity_mps2, kToleranceUnits);
}

TEST(ReadersTest, RealFurSealGapFileHasACorruptRow) {
  // rawdatagap.csv line 10803 is stamped 08:22:23 between 01:32:23 and 01:33:00 (seen by eye in the file): the
  // next line goes back in time.
  const std::string path = std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/rawdatagap.csv";
  ReadReport report;
  const std::string message = ErrorOf([&] { ReadVec3Csv(path, FurSealAccel(), &report); });
  EXPECT_TRUE(Contains(message, path + ":10804:")) << message;
  EXPECT_TRUE(Contains(message, "line 10803")) << message;
  // Skipping it leaves 13,737 rows and one gap: 01:32:23 has one row (start-aligned, .0) and 01:33:00 opens a new
  // run with 8 rows (end-aligned, first at .5): 37.5 s.
  Vec3ReadOptions o = FurSealAccel();
  o.skip_lines = {10803};
  ReadReport skipped;
  const Vec3Series s = ReadVec3Csv(path, o, &skipped);
  EXPECT_EQ(s.size(), 13737u);
  EXPECT_EQ(skipped.gaps, 1u);
  EXPECT_NEAR(skipped.longest_gap_s, 37.5, kToleranceTime_s);
  // 19-Jul-2009 01:21:08 UTC is 3 days less 2 min 13 s before 22-Jul 01:18:55; by hand: 1248225535 − 3·86400
  // + (2·60 + 13) = 1247966468 (GNU date agrees).
  EXPECT_EQ(s.t_s[0], 1247966468.0);
}

TEST(ReadersTest, RealFurSealGps) {
  GpsReadOptions o;
  o.time_columns = {"DateTime"};
  o.time_format = "%d-%b-%Y %H:%M:%S";
  o.lat_column = "Latitude";
  o.lon_column = "Longitude";
  o.h_acc_column = o.speed_column = o.speed_acc_column = o.course_column = o.course_acc_column = "";
  o.require_named_columns = true;
  ReadReport report;
  const std::vector<GpsFix> fixes =
      ReadGpsCsv(std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/gpsdata02.csv", o, &report);
  EXPECT_EQ(fixes.size(), 276u);  // README: 276 Fastloc fixes.
  // First fix 21-Jul-2009 09:30:00 = 1248225535 − (15 h 48 min 55 s) = 1248168600 (by hand; GNU date agrees).
  EXPECT_EQ(fixes.front().t_s, 1248168600.0);
  EXPECT_EQ(fixes.front().lat_deg, 53.931114);
  EXPECT_EQ(fixes.front().lon_deg, -168.034883);
  EXPECT_TRUE(std::isnan(fixes.front().h_acc_m));
}

TEST(ReadersTest, ValuesOutsideTheirColumnsRangeStopAtTheirLine) {
  ReadReport report;
  const std::string gps = WriteTmp("range_gps.csv", "time,lat_deg,lon_deg,speed_mps\n1,10,20,1\n2,10,200,1\n");
  const std::string lon = ErrorOf([&] { ReadGpsCsv(gps, &report); });
  EXPECT_TRUE(Contains(lon, "range_gps.csv:3: column 'lon_deg': value 200 is outside the valid range")) << lon;
  EXPECT_TRUE(Contains(lon, "swapped")) << lon;
  const std::string speed = WriteTmp("range_speed.csv", "time,lat_deg,lon_deg,speed_mps\n1,10,20,-0.5\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadGpsCsv(speed, &report); }), "range_speed.csv:2: column 'speed_mps'"));
  // An m/s² stream is held to the range in its own unit: 1000 m/s² (102 g) passes, 1e6 does not.
  const std::string accel = WriteTmp("range_accel.csv", "time,x,y,z\n1,0,0,9.8\n2,0,0,1000\n3,0,0,9.8\n");
  EXPECT_EQ(ReadVec3Csv(accel, Accel("m/s2"), &report).size(), 3u);
  const std::string shock = WriteTmp("range_shock.csv", "time,x,y,z\n1,0,0,9.8\n2,0,0,1e6\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(shock, Accel("m/s2"), &report); }), "range_shock.csv:3:"));
}

TEST(ReadersTest, StreamsWithoutSignalAreRefused) {
  ReadReport report;
  const std::string zeros = WriteTmp("zeros.csv", "time,x,y,z\n1,0,0,0\n2,0,0,0\n3,0,0,0.1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(zeros, Vec3ReadOptions{}, &report); }), "not recording"));
  const std::string linear = WriteTmp("linear.csv", "time,x,y,z\n1,0.01,0,0\n2,0,0.02,0\n3,0,0,0.01\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadVec3Csv(linear, Accel("g"), &report); }), "without gravity"));
}

TEST(ReadersTest, AByteOrderMarkIsNotPartOfTheFirstColumn) {
  ReadReport report;
  const std::string path = WriteTmp("bom.csv", "\xEF\xBB\xBFtime,x,y,z\n1,0,0,-1\n2,0,0,-1\n");
  EXPECT_EQ(ReadVec3Csv(path, Accel("g"), &report).size(), 2u);
}

TEST(ReadersTest, APhyphoxStartBackInTimeIsRefused) {
  const std::string dir = Tmp("phyphox_back");
  WriteTmp("phyphox_back/Accelerometer.csv", "\"Time (s)\",\"X (m/s^2)\",\"Y (m/s^2)\",\"Z (m/s^2)\"\n"
                                             "0,0,0,9.8\n1,0,0,9.8\n3,0,0,9.8\n");
  // The second START's system time runs 1 s for 2 s of experiment: the clock was set back.
  WriteTmp("phyphox_back/meta/time.csv",
            "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
            "\"START\",0.0,1700000000.0,\"x\"\n\"START\",2.0,1700000001.0,\"x\"\n");
  ReadReport report;
  const std::string error = ErrorOf([&] { ReadPhyphoxFolder(dir, 5.0, &report); });
  EXPECT_TRUE(Contains(error, "time.csv:3: this START's system time is earlier")) << error;
}

TEST(ReadersTest, APhyphoxStartPlusExperimentTimeOutOfRangeIsRefused) {
  // Each part is in range (START in 2099, experiment time 4e9 s), but their sum lies past 2099.
  const std::string dir = Tmp("phyphox_sum");
  WriteTmp("phyphox_sum/Accelerometer.csv", "\"Time (s)\",\"X (m/s^2)\",\"Y (m/s^2)\",\"Z (m/s^2)\"\n"
                                            "0,0,0,9.8\n4000000000,0,0,9.8\n");
  WriteTmp("phyphox_sum/meta/time.csv",
            "\"event\",\"experiment time\",\"system time\",\"system time text\"\n"
            "\"START\",0.0,4000000000.0,\"x\"\n");
  ReadReport report;
  const std::string error = ErrorOf([&] { ReadPhyphoxFolder(dir, 5.0, &report); });
  EXPECT_TRUE(Contains(error, "time.csv: START time plus experiment time gives")) << error;
}

}  // namespace
}  // namespace reckon
