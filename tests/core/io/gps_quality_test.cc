// Tests of a fix's accuracy from its quality columns (core/io/gps_quality.h): the precedence of the receiver's own
// estimate over HDOP x UERE, the refusal of an HDOP without a range error, and the satellite count's handling.
#include "core/io/gps_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::Contains;
using test::ErrorOf;

FixQualityRules Rules(double uere_m, int min_satellites) {
  FixQualityRules r;
  r.path = "export.csv";
  r.h_acc_column = "eobs:horizontal-accuracy-estimate";
  r.hdop_column = "gps:hdop";
  r.satellite_column = "gps:satellite-count";
  r.uere_m = uere_m;
  r.min_satellites = min_satellites;
  return r;
}

TEST(GpsQualityTest, HdopTimesUereIsTheOneConversion) {
  EXPECT_DOUBLE_EQ(HdopToHorizontalAccuracy_m(1.5, 4.0), 6.0);
  EXPECT_TRUE(std::isnan(HdopToHorizontalAccuracy_m(kNaN, 4.0)));
}

TEST(GpsQualityTest, TheReceiversOwnEstimateWinsThenHdopThenNothing) {
  FixQualityJudge judge(Rules(4.0, 0));
  EXPECT_DOUBLE_EQ(judge.Accuracy_m({3.0, 9.0, 7.0}, 2), 3.0);  // Not 9 x 4 = 36.
  EXPECT_DOUBLE_EQ(judge.Accuracy_m({kNaN, 1.5, 7.0}, 3), 6.0);
  EXPECT_TRUE(std::isnan(judge.Accuracy_m({kNaN, kNaN, 7.0}, 4)));
  ReadReport report;
  judge.Report(&report);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_TRUE(Contains(report.notes[0],
                       "1 fix(es) without eobs:horizontal-accuracy-estimate took h_acc = gps:hdop x 4 m"))
      << report.notes[0];
}

TEST(GpsQualityTest, AnHdopThatMustBeUsedWithoutARangeErrorStopsAtItsLine) {
  FixQualityJudge judge(Rules(kNaN, 0));
  EXPECT_DOUBLE_EQ(judge.Accuracy_m({3.0, 9.0, kNaN}, 2), 3.0);  // Not needed: the own estimate is there.
  EXPECT_TRUE(std::isnan(judge.Accuracy_m({kNaN, kNaN, kNaN}, 3)));
  const std::string e = ErrorOf([&] { judge.Accuracy_m({kNaN, 1.2, kNaN}, 17); });
  EXPECT_TRUE(Contains(e, "export.csv:17: the fix has gps:hdop 1.2 but no eobs:horizontal-accuracy-estimate")) << e;
  EXPECT_TRUE(Contains(e, "[gps] uere_m")) << e;
}

TEST(GpsQualityTest, FixesFromFewSatellitesAreCountedAndKeptUnlessAMinimumIsSet) {
  FixQualityJudge keep_all(Rules(4.0, 0));
  EXPECT_TRUE(keep_all.Keep({kNaN, kNaN, 3.0}, 2));
  EXPECT_TRUE(keep_all.Keep({kNaN, kNaN, 8.0}, 3));
  EXPECT_TRUE(keep_all.Keep({kNaN, kNaN, kNaN}, 4));  // No count: kept.
  ReadReport report;
  keep_all.Report(&report);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_TRUE(Contains(report.notes[0], "1 fix(es) from fewer than 4 satellites (gps:satellite-count; 2-D fixes"))
      << report.notes[0];
  EXPECT_TRUE(Contains(report.notes[0], "1 kept; [gps] min_satellites = 4 drops them")) << report.notes[0];

  FixQualityJudge strict(Rules(4.0, 5));
  EXPECT_FALSE(strict.Keep({kNaN, kNaN, 3.0}, 2));
  EXPECT_FALSE(strict.Keep({kNaN, kNaN, 4.0}, 3));
  EXPECT_TRUE(strict.Keep({kNaN, kNaN, 5.0}, 4));
  ReadReport strict_report;
  strict.Report(&strict_report);
  ASSERT_EQ(strict_report.notes.size(), 2u);
  EXPECT_TRUE(Contains(strict_report.notes[0], "1 fix(es) from fewer than 4 satellites")) << strict_report.notes[0];
  EXPECT_TRUE(Contains(strict_report.notes[0], "0 kept")) << strict_report.notes[0];
  EXPECT_TRUE(Contains(strict_report.notes[1], "dropped 2 fix(es) from fewer than 5 satellites"))
      << strict_report.notes[1];

  const std::string e = ErrorOf([&] { strict.Keep({kNaN, kNaN, 4.5}, 9); });
  EXPECT_TRUE(Contains(e, "export.csv:9: column 'gps:satellite-count': 4.5 is not a whole number")) << e;
}

}  // namespace
}  // namespace reckon
