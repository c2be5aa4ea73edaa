// Tests of the Movebank GPS layout (movebank.h MovebankGpsLayout): one animal of an export with several, the rows of
// other sensors left out, two animals without a choice refused, and tag-local-identifier as the key.
#include "core/io/readers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/io/movebank.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

std::string WriteFile(const std::string& name, const std::string& text) {
  return test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/readers_" + name, text);
}

// A Movebank export as Movebank writes one: sorted by animal, then time; accelerometer rows among the GPS rows.
constexpr const char* kTwoAnimals =
    "event-id,timestamp,location-long,location-lat,sensor-type,individual-local-identifier,ground-speed,heading,"
    "eobs:horizontal-accuracy-estimate\n"
    "1,2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,1.2,90,4.5\n"
    "2,2021-05-01 10:00:30.000,,,acceleration,Anna,,,\n"
    "3,2021-05-01 10:05:00.000,8.11,47.71,gps,Anna,1.0,80,5.0\n"
    "4,2021-05-01 09:58:00.000,8.20,47.80,gps,\"Bert, the second\",0.5,10,3.1\n"
    "5,2021-05-01 10:03:00.000,8.21,47.81,gps,\"Bert, the second\",0.6,20,3.2\n";

TEST(ReadersTest, MovebankGpsReadsOneAnimalAndLeavesOutTheOtherRows) {
  const std::string path = WriteFile("movebank_two.csv", kTwoAnimals);
  ReadReport report;
  const std::vector<GpsFix> fixes = ReadGpsCsv(path, MovebankGpsLayout("Bert, the second"), &report);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(fixes[0].lat_deg, 47.80);
  EXPECT_DOUBLE_EQ(fixes[0].lon_deg, 8.20);
  EXPECT_DOUBLE_EQ(fixes[0].t_s, 1619863080.0);  // 2021-05-01 09:58:00 UTC
  EXPECT_DOUBLE_EQ(fixes[1].h_acc_m, 3.2);
  EXPECT_DOUBLE_EQ(fixes[1].speed_mps, 0.6);
  EXPECT_NEAR(fixes[1].course_rad, 20.0 * kPi / 180.0, 1e-12);
  bool noted = false;
  for (const std::string& n : report.notes) noted = noted || Contains(n, "left out 3 row(s)");
  EXPECT_TRUE(noted);
  const std::vector<GpsFix> anna = ReadGpsCsv(path, MovebankGpsLayout("Anna"), &report);
  ASSERT_EQ(anna.size(), 2u);  // Its accelerometer row is not a fix.
  EXPECT_DOUBLE_EQ(anna[1].lat_deg, 47.71);
}

TEST(ReadersTest, MovebankGpsWithTwoAnimalsAndNoChoiceIsAnErrorNamingBoth) {
  const std::string path = WriteFile("movebank_two_unchosen.csv", kTwoAnimals);
  ReadReport report;
  const std::string e = ErrorOf([&] { ReadGpsCsv(path, MovebankGpsLayout(""), &report); });
  EXPECT_TRUE(Contains(e, "movebank_two_unchosen.csv:5")) << e;  // The first row of the second animal.
  EXPECT_TRUE(Contains(e, "Anna")) << e;
  EXPECT_TRUE(Contains(e, "Bert, the second")) << e;
  EXPECT_TRUE(Contains(e, "individual = ")) << e;
  // An animal the file does not hold: said so, with the first one it does.
  const std::string absent = ErrorOf([&] { ReadGpsCsv(path, MovebankGpsLayout("Carl"), &report); });
  EXPECT_TRUE(Contains(absent, "no row of animal 'Carl'")) << absent;
  EXPECT_TRUE(Contains(absent, "'Anna'")) << absent;
  // One animal in the file: no choice is needed.
  const std::string one = WriteFile("movebank_one.csv",
                                    "timestamp,location-long,location-lat,sensor-type,individual-local-identifier\n"
                                    "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna\n"
                                    "2021-05-01 10:05:00.500,8.11,47.71,gps,Anna\n");
  const std::vector<GpsFix> fixes = ReadGpsCsv(one, MovebankGpsLayout(""), &report);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(fixes[1].t_s - fixes[0].t_s, 300.5);
  EXPECT_TRUE(std::isnan(fixes[0].h_acc_m));  // Columns the export lacks are missing, not an error.
}

TEST(ReadersTest, MovebankTagIdentifiesTheAnimalWhenNoIndividualIsNamed) {
  // An export of tags whose animals were never named: tag-local-identifier is the key, with the same rules.
  const std::string path = WriteFile("movebank_tags.csv",
                                     "timestamp,location-long,location-lat,sensor-type,tag-local-identifier\n"
                                     "2021-05-01 10:00:00.000,8.10,47.70,gps,4711\n"
                                     "2021-05-01 10:05:00.000,8.11,47.71,gps,4711\n"
                                     "2021-05-01 09:00:00.000,8.20,47.80,gps,4712\n");
  ReadReport report;
  const std::vector<GpsFix> fixes = ReadGpsCsv(path, MovebankGpsLayout("4711"), &report);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(fixes[1].lat_deg, 47.71);
  ASSERT_EQ(ReadGpsCsv(path, MovebankGpsLayout("4712"), &report).size(), 1u);
  const std::string e = ErrorOf([&] { ReadGpsCsv(path, MovebankGpsLayout(""), &report); });
  EXPECT_TRUE(Contains(e, "movebank_tags.csv:4")) << e;
  EXPECT_TRUE(Contains(e, "column 'tag-local-identifier' names a second animal, '4712'")) << e;
  // With both columns the individual wins: two tags on one animal (a collar replaced) are one animal.
  const std::string both = WriteFile("movebank_both.csv",
                                     "timestamp,location-long,location-lat,tag-local-identifier,individual-local-identifier\n"
                                     "2021-05-01 10:00:00.000,8.10,47.70,4711,Anna\n"
                                     "2021-05-01 10:05:00.000,8.11,47.71,4712,Anna\n");
  EXPECT_EQ(ReadGpsCsv(both, MovebankGpsLayout("Anna"), &report).size(), 2u);
}

// An e-obs export's accuracy attributes. Row by row: the receiver's estimate and an HDOP (the estimate wins), an
// HDOP alone (HDOP x uere_m), nothing (no accuracy: kept as such), a 3-satellite fix (counted, kept by default).
constexpr const char* kAccuracies =
    "timestamp,location-long,location-lat,sensor-type,individual-local-identifier,eobs:horizontal-accuracy-estimate,"
    "gps:hdop,gps:satellite-count\n"
    "2021-05-01 10:00:00.000,8.10,47.70,gps,Anna,3.5,9.0,8\n"
    "2021-05-01 10:05:00.000,8.11,47.71,gps,Anna,,1.5,7\n"
    "2021-05-01 10:10:00.000,8.12,47.72,gps,Anna,,,\n"
    "2021-05-01 10:15:00.000,8.13,47.73,gps,Anna,12.0,,3\n";

TEST(ReadersTest, MovebankAccuracyIsTheEstimateThenHdopTimesUere) {
  const std::string path = WriteFile("movebank_accuracy.csv", kAccuracies);
  GpsReadOptions o = MovebankGpsLayout("Anna");
  o.uere_m = 4.0;
  ReadReport report;
  const std::vector<GpsFix> fixes = ReadGpsCsv(path, o, &report);
  ASSERT_EQ(fixes.size(), 4u);
  EXPECT_DOUBLE_EQ(fixes[0].h_acc_m, 3.5);  // eobs:horizontal-accuracy-estimate wins over 9.0 x 4 m
  EXPECT_DOUBLE_EQ(fixes[1].h_acc_m, 6.0);  // gps:hdop 1.5 x uere_m 4 m
  EXPECT_TRUE(std::isnan(fixes[2].h_acc_m));
  EXPECT_DOUBLE_EQ(fixes[3].h_acc_m, 12.0);
  std::string notes;
  for (const std::string& n : report.notes) notes += n + "\n";
  EXPECT_TRUE(Contains(notes, "1 fix(es) without eobs:horizontal-accuracy-estimate took h_acc = gps:hdop x 4 m"))
      << notes;
  EXPECT_TRUE(Contains(notes, "1 fix(es) from fewer than 4 satellites")) << notes;
  o.min_satellites = 4;
  EXPECT_EQ(ReadGpsCsv(path, o, &report).size(), 3u);
}

TEST(ReadersTest, MovebankHdopWithoutARangeErrorIsRefusedAtTheFixThatNeedsIt) {
  const std::string path = WriteFile("movebank_hdop_alone.csv", kAccuracies);
  ReadReport report;
  const std::string e = ErrorOf([&] { ReadGpsCsv(path, MovebankGpsLayout("Anna"), &report); });
  EXPECT_TRUE(Contains(e, "movebank_hdop_alone.csv:3: the fix has gps:hdop 1.5")) << e;
  EXPECT_TRUE(Contains(e, "uere_m")) << e;
  // A range error out of its range is refused before the file is read.
  GpsReadOptions o = MovebankGpsLayout("Anna");
  o.uere_m = 0.0;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadGpsCsv(path, o, &report); }), "uere_m in (0, 100] m"));
}

}  // namespace
}  // namespace reckon
