// Tests of the time parsers against epoch values known independently (published constants, hand arithmetic) and
// of the calendar against a brute-force day count.
#include "core/io/time_parse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>

#include "core/error.h"
#include "core/types.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::ErrorOf;
using test::Contains;

// Doubles near 1.7e9 s carry about 2.4e-7 s of resolution; parsed fractions must land within that.
constexpr double kParsedTimeTolerance_s = 1e-6;

double Iso(const std::string& text) {
  double t = kNaN;
  EXPECT_TRUE(ParseIso8601(text, &t)) << text;
  return t;
}

TEST(TimeParseTest, KnownEpochValues) {
  EXPECT_EQ(Iso("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_EQ(Iso("2000-01-01T00:00:00Z"), 946684800.0);   // The widely published Y2K Unix time.
  EXPECT_EQ(Iso("2023-11-14T22:13:20Z"), 1700000000.0);  // The "1.7 billion seconds" moment.
  EXPECT_EQ(Iso("1969-12-31T23:59:59Z"), -1.0);
  // Fur seal start (rawdata.csv), by hand: 39 years 1970..2008 with 10 leap days = 14245 days; Jan..Jun 2009 =
  // 181 days; 21 more days to 22 July = 14447 days = 1248220800 s; 01:18:55 = 4735 s. (GNU date agrees.)
  EXPECT_EQ(Iso("2009-07-22 01:18:55"), 1248225535.0);
}

TEST(TimeParseTest, Iso8601Variants) {
  const double base = 1700000000.0;
  EXPECT_NEAR(Iso("2023-11-14T22:13:20.02Z"), base + 0.02, kParsedTimeTolerance_s);
  EXPECT_NEAR(Iso("2023-11-14 22:13:20.02"), base + 0.02, kParsedTimeTolerance_s);
  EXPECT_NEAR(Iso("2023-11-14T22:13:20.123456789+00:00"), base + 0.123456789, kParsedTimeTolerance_s);
  EXPECT_NEAR(Iso("2023-11-14T22:13:20.5+0000"), base + 0.5, kParsedTimeTolerance_s);
  double t;
  EXPECT_FALSE(ParseIso8601("2023-11-14T22:13:20+25:00", &t));  // No zone is 25 hours from UTC.
  EXPECT_FALSE(ParseIso8601("2023-11-14T22:13:20+2", &t));
  EXPECT_FALSE(ParseIso8601("2023-11-14T22:13:20 Z", &t));
  EXPECT_FALSE(ParseIso8601("2023-13-14T22:13:20Z", &t));
  EXPECT_FALSE(ParseIso8601("2023-11-14T24:00:00Z", &t));
  EXPECT_FALSE(ParseIso8601("2023-11-14T22:13:20.Z", &t));
  EXPECT_FALSE(ParseIso8601("2023-11-14", &t));
  EXPECT_FALSE(ParseIso8601("1700000000", &t));
}

TEST(TimeParseTest, LeapYears) {
  double t;
  EXPECT_TRUE(ParseIso8601("2000-02-29T00:00:00Z", &t));   // Divisible by 400: leap.
  EXPECT_FALSE(ParseIso8601("1900-02-29T00:00:00Z", &t));  // Divisible by 100 only: not leap.
  EXPECT_FALSE(ParseIso8601("2023-02-29T00:00:00Z", &t));
  EXPECT_EQ(Iso("2024-03-01T00:00:00Z") - Iso("2024-02-28T00:00:00Z"), 2 * 86400.0);
  EXPECT_EQ(Iso("2023-03-01T00:00:00Z") - Iso("2023-02-28T00:00:00Z"), 1 * 86400.0);
  EXPECT_EQ(DaysInMonth(2100, 2), 28);
  EXPECT_EQ(DaysInMonth(2400, 2), 29);
}

TEST(TimeParseTest, DaysFromCivilMatchesABruteForceDayCount) {
  // Oracle: walk forward from 1900-01-01 one month at a time, adding month lengths.
  std::int64_t days = DaysFromCivil(1900, 1, 1);
  EXPECT_EQ(days, -25567);  // 70 years with 17 leap days: -(70*365 + 17).
  for (std::int64_t year = 1900; year < 2101; ++year) {
    for (int month = 1; month <= 12; ++month) {
      ASSERT_EQ(DaysFromCivil(year, month, 1), days) << year << "-" << month;
      std::int64_t y;
      int m, d;
      CivilFromDays(days + 14, &y, &m, &d);
      ASSERT_EQ(y, year);
      ASSERT_EQ(m, month);
      ASSERT_EQ(d, 15);
      days += DaysInMonth(year, month);
    }
  }
}

TEST(TimeParseTest, DeclaredFormat) {
  TimeFormat furseal("%d-%b-%Y %H:%M:%S", "test: ");
  double t = kNaN;
  ASSERT_TRUE(furseal.Parse("22-Jul-2009 01:18:55", &t));
  EXPECT_EQ(t, 1248225535.0);
  ASSERT_TRUE(furseal.Parse("21-jul-2009 09:30:00", &t));
  EXPECT_EQ(t, 1248225535.0 - (86400.0 - 9.5 * 3600 + 3600 + 18 * 60 + 55));  // 15h48m55s earlier.
  EXPECT_FALSE(furseal.Parse("22-Jux-2009 01:18:55", &t));
  EXPECT_FALSE(furseal.Parse("22-Jul-2009 01:18:55 extra", &t));
  EXPECT_FALSE(furseal.Parse("31-Jun-2009 01:18:55", &t));

  TimeFormat slashes("%Y/%m/%d %H:%M:%S", "test: ");
  ASSERT_TRUE(slashes.Parse("2023/11/14 22:13:20.25", &t));
  EXPECT_NEAR(t, 1700000000.25, kParsedTimeTolerance_s);
  ASSERT_TRUE(slashes.Parse("2000/1/1 0:0:0", &t));  // One-digit fields as strptime accepts them.
  EXPECT_EQ(t, 946684800.0);

  EXPECT_NE(ErrorOf([] { TimeFormat f("%Y-%m-%d %q", "x.toml: "); }).find("unknown conversion %q"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { TimeFormat f("%H:%M:%S", "x.toml: "); }).find("must give the date"), std::string::npos);
}

// The buffer form writes its digits by hand; printf of the same fields is the reference, over 1900-2100 and beyond
// four-digit years (where it falls back to printf itself).
TEST(TimeParseTest, FormatIso8601AgreesWithPrintf) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> t(-2.3e9, 4.2e9);
  for (int i = 0; i < 20000; ++i) {
    const double t_s = i == 0 ? 253402300800.0 : i == 1 ? -62167219201.0 : t(rng);
    const std::int64_t total_ms = std::llround(t_s * 1000.0);
    const std::int64_t ms_of_day = ((total_ms % 86400000) + 86400000) % 86400000;
    const std::time_t whole = static_cast<std::time_t>((total_ms - ms_of_day) / 1000);
    std::tm tm{};
    gmtime_r(&whole, &tm);
    char want[64];
    std::snprintf(want, sizeof want, "%04lld-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900LL, tm.tm_mon + 1,
                  tm.tm_mday, static_cast<int>(ms_of_day / 3600000), static_cast<int>(ms_of_day / 60000 % 60),
                  static_cast<int>(ms_of_day / 1000 % 60), static_cast<int>(ms_of_day % 1000));
    char got[kMaxIso8601Chars];
    EXPECT_EQ(std::string(got, FormatIso8601(t_s, got)), want) << t_s;
  }
  char nan[kMaxIso8601Chars];
  EXPECT_EQ(std::string(nan, FormatIso8601(kNaN, nan)), "NaN");
}

TEST(TimeParseTest, FormatIso8601RoundsToMilliseconds) {
  EXPECT_EQ(FormatIso8601(946684800.0), "2000-01-01T00:00:00.000Z");
  EXPECT_EQ(FormatIso8601(1700000000.0204), "2023-11-14T22:13:20.020Z");
  EXPECT_EQ(FormatIso8601(1700000000.9996), "2023-11-14T22:13:21.000Z");
  EXPECT_EQ(FormatIso8601(-0.5), "1969-12-31T23:59:59.500Z");
  // Round trip through the parser.
  EXPECT_NEAR(Iso(FormatIso8601(1248225535.125)), 1248225535.125, kParsedTimeTolerance_s);
}

TEST(TimeParseTest, ColumnParserDetectsKindAndRejectsMixing) {
  TimeColumnParser unix_first;
  EXPECT_EQ(unix_first.Parse("1700000000.5", "f.csv", 2), 1700000000.5);
  EXPECT_EQ(unix_first.kind(), TimeColumnParser::Kind::kUnixSeconds);
  EXPECT_TRUE(std::isnan(unix_first.Parse("", "f.csv", 3)));
  const std::string mixed = ErrorOf([&] { unix_first.Parse("2023-11-14T22:13:20Z", "f.csv", 4); });
  EXPECT_NE(mixed.find("f.csv:4:"), std::string::npos) << mixed;
  EXPECT_NE(mixed.find("may not mix"), std::string::npos) << mixed;

  TimeColumnParser iso_first;
  EXPECT_EQ(iso_first.Parse("2023-11-14T22:13:20Z", "g.csv", 2), 1700000000.0);
  EXPECT_NE(ErrorOf([&] { iso_first.Parse("1700000001", "g.csv", 3); }).find("g.csv:3:"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { iso_first.Parse("2023-11-14T25:13:20Z", "g.csv", 4); }).find("cannot read time"),
            std::string::npos);

  TimeColumnParser declared("%d-%b-%Y %H:%M:%S", "d.toml: ");
  EXPECT_EQ(declared.Parse("22-Jul-2009 01:18:55", "r.csv", 2), 1248225535.0);
  EXPECT_NE(ErrorOf([&] { declared.Parse("2009-07-22 01:18:55", "r.csv", 3); }).find("declared format"),
            std::string::npos);
}

TEST(TimeParseTest, StampsOutsideTheValidRangeNameTheLine) {
  TimeColumnParser unix_seconds;
  EXPECT_EQ(unix_seconds.Parse("4102444799", "f.csv", 2), 4102444799.0);  // 2099-12-31T23:59:59Z: the last second.
  const std::string far = ErrorOf([&] { unix_seconds.Parse("4102444800", "f.csv", 3); });
  EXPECT_TRUE(Contains(far, "f.csv:3: time '4102444800' is outside 1970-01-01 to 2099-12-31")) << far;
  EXPECT_TRUE(Contains(ErrorOf([&] { unix_seconds.Parse("1e20", "f.csv", 4); }), "f.csv:4:"));
  EXPECT_TRUE(Contains(ErrorOf([&] { unix_seconds.Parse("-1", "f.csv", 5); }), "f.csv:5:"));
  TimeColumnParser iso;
  EXPECT_TRUE(Contains(ErrorOf([&] { iso.Parse("9999-01-01T00:00:00Z", "g.csv", 2); }), "g.csv:2:"));
  // A huge field is quoted short.
  TimeColumnParser garbage;
  const std::string huge = ErrorOf([&] { garbage.Parse(std::string(100000, '7') + "x", "h.csv", 2); });
  EXPECT_LT(huge.size(), 400u);
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

// 1700000000 is 2023-11-14T22:13:20Z; 2021-07-01T10:00:00Z is 18809 days (2021-01-01 is day 18628, plus the 181
// days of January to June) and 10 hours: 1625133600.
constexpr double kReference_s = 1700000000.0;
constexpr double kSummer_s = 1625133600.0;

TEST(TimeZones, Iso8601OffsetsAreSubtracted) {
  double t = 0;
  bool zoned = false;
  ASSERT_TRUE(ParseIso8601("2023-11-15T00:13:20+02:00", &t, &zoned));
  EXPECT_DOUBLE_EQ(t, kReference_s);
  EXPECT_TRUE(zoned);
  ASSERT_TRUE(ParseIso8601("2023-11-14T16:43:20.5-0530", &t));
  EXPECT_DOUBLE_EQ(t, kReference_s + 0.5);
  ASSERT_TRUE(ParseIso8601("2023-11-15T03:13:20+05", &t));
  EXPECT_DOUBLE_EQ(t, kReference_s);
  ASSERT_TRUE(ParseIso8601("2023-11-14T22:13:20", &t, &zoned));
  EXPECT_FALSE(zoned);
}

TEST(TimeZones, DeclaredFormatsTakeTwelveHourClocksAndZones) {
  double t = 0;
  const TimeFormat us("%m/%d/%Y %I:%M:%S %p", "");
  ASSERT_TRUE(us.Parse("11/14/2023 10:13:20 PM", &t));
  EXPECT_DOUBLE_EQ(t, kReference_s);
  ASSERT_TRUE(us.Parse("11/15/2023 12:13:20 am", &t));  // 12 AM: just after midnight.
  EXPECT_DOUBLE_EQ(t, kReference_s + 2 * 3600);
  ASSERT_TRUE(us.Parse("11/14/2023 12:13:20 PM", &t));  // 12 PM: noon.
  EXPECT_DOUBLE_EQ(t, kReference_s - 10 * 3600);
  EXPECT_FALSE(us.Parse("11/14/2023 13:13:20 PM", &t));
  EXPECT_FALSE(us.Parse("11/14/2023 10:13:20", &t));
  EXPECT_THROW(TimeFormat("%Y-%m-%d %I:%M", ""), InputError);  // %I without %p.
  bool zoned = false;
  const TimeFormat z("%Y-%m-%d %H:%M:%S %z", "");
  ASSERT_TRUE(z.Parse("2023-11-14 23:13:20 +01:00", &t, &zoned));
  EXPECT_DOUBLE_EQ(t, kReference_s);
  EXPECT_TRUE(zoned);
}

TEST(TimeZones, AClockInAnIanaZoneFollowsItsDaylightSaving) {
  TimeColumnParser berlin("", "", ClockZone("Europe/Berlin", ""));
  EXPECT_DOUBLE_EQ(berlin.Parse("2021-07-01 12:00:00", "f.csv", 2), kSummer_s);          // CEST, UTC+2.
  EXPECT_DOUBLE_EQ(berlin.Parse("2021-07-01T11:00:00+01:00", "f.csv", 3), kSummer_s);   // Its own offset wins.
  TimeColumnParser winter("", "", ClockZone("Europe/Berlin", ""));
  EXPECT_DOUBLE_EQ(winter.Parse("2023-11-14 23:13:20", "f.csv", 2), kReference_s);      // CET, UTC+1.
  // 2021-03-28: 02:00 becomes 03:00; 02:30 never happens.
  TimeColumnParser spring("", "", ClockZone("Europe/Berlin", ""));
  try {
    spring.Parse("2021-03-28 02:30:00", "f.csv", 7);
    FAIL() << "a local time that does not exist was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist in Europe/Berlin"), std::string::npos) << e.what();
  }
  // 2021-10-31: 03:00 CEST becomes 02:00 CET; the clock runs on through the repeated hour.
  TimeColumnParser autumn("", "", ClockZone("Europe/Berlin", ""));
  const double first = autumn.Parse("2021-10-31 02:59:59", "f.csv", 2);   // Still CEST: 00:59:59 UTC.
  const double second = autumn.Parse("2021-10-31 02:00:00", "f.csv", 3);  // Now CET: 01:00:00 UTC.
  EXPECT_DOUBLE_EQ(second - first, 1.0);
}

TEST(TimeZones, FixedOffsetsUnknownZonesAndUnixSeconds) {
  TimeColumnParser plus_one("", "", ClockZone("+01:00", ""));
  EXPECT_DOUBLE_EQ(plus_one.Parse("2023-11-14 23:13:20", "f.csv", 2), kReference_s);
  TimeColumnParser declared("%d.%m.%Y %H:%M:%S", "", ClockZone("-0530", ""));
  EXPECT_DOUBLE_EQ(declared.Parse("14.11.2023 16:43:20", "f.csv", 2), kReference_s);
  EXPECT_THROW(ClockZone("Mars/Olympus_Mons", "d.toml: "), InputError);
  EXPECT_THROW(ClockZone("+19:00", "d.toml: "), InputError);
  TimeColumnParser unix_zoned("", "", ClockZone("Europe/Berlin", ""));
  EXPECT_THROW(unix_zoned.Parse("1700000000", "f.csv", 2), InputError);
  TimeColumnParser unix_utc("", "", ClockZone("UTC", ""));
  EXPECT_DOUBLE_EQ(unix_utc.Parse("1700000000", "f.csv", 2), kReference_s);
}

TEST(DecimalComma, AFractionOfASecondAfterACommaInADecimalCommaFile) {
  // 2023-11-14T22:13:20Z is kReference_s; the vendor writes 22:13:20,25 as it writes 1,5.
  double t = 0.0;
  const TimeFormat comma("%d.%m.%Y %H:%M:%S", "", /*decimal_comma=*/true);
  ASSERT_TRUE(comma.Parse("14.11.2023 22:13:20,25", &t));
  EXPECT_NEAR(t, kReference_s + 0.25, kParsedTimeTolerance_s);
  ASSERT_TRUE(comma.Parse("14.11.2023 22:13:20.25", &t));  // A point is still read.
  EXPECT_NEAR(t, kReference_s + 0.25, kParsedTimeTolerance_s);
  ASSERT_TRUE(comma.Parse("14.11.2023 22:13:20", &t));
  EXPECT_DOUBLE_EQ(t, kReference_s);
  EXPECT_FALSE(comma.Parse("14.11.2023 22:13:20,", &t));  // A comma without digits is no fraction.
  // Without the dialect the comma is not a decimal mark: the stamp does not match.
  EXPECT_FALSE(TimeFormat("%d.%m.%Y %H:%M:%S", "").Parse("14.11.2023 22:13:20,25", &t));
  // A literal comma after the seconds still works where no digit follows it.
  const TimeFormat literal("%d.%m.%Y %H:%M:%S,Z", "", true);
  ASSERT_TRUE(literal.Parse("14.11.2023 22:13:20,Z", &t));
  EXPECT_DOUBLE_EQ(t, kReference_s);

  ASSERT_TRUE(ParseIso8601("2023-11-14T22:13:20,125Z", &t, nullptr, true));
  EXPECT_NEAR(t, kReference_s + 0.125, kParsedTimeTolerance_s);
  EXPECT_FALSE(ParseIso8601("2023-11-14T22:13:20,125Z", &t));
}

TEST(DecimalComma, TheColumnParserTakesCommasInCalendarStampsAndUnixSeconds) {
  TimeColumnParser iso("", "", ClockZone{}, /*decimal_comma=*/true);
  EXPECT_NEAR(iso.Parse("2023-11-14 22:13:20,5", "s.csv", 2), kReference_s + 0.5, kParsedTimeTolerance_s);
  TimeColumnParser unix_seconds("", "", ClockZone{}, true);
  EXPECT_NEAR(unix_seconds.Parse("1700000000,25", "s.csv", 2), 1700000000.25, kParsedTimeTolerance_s);
  EXPECT_NEAR(unix_seconds.Parse("1700000001.5", "s.csv", 3), 1700000001.5, kParsedTimeTolerance_s);
  TimeColumnParser declared("%H:%M:%S %d/%m/%Y", "", ClockZone{}, true);
  EXPECT_NEAR(declared.Parse("12:30:05,250 22/07/2009", "s.csv", 2), 1248265805.25, kParsedTimeTolerance_s);
  // A file without a decimal comma names the line of such a stamp.
  TimeColumnParser point("", "", ClockZone{});
  const std::string m = ErrorOf([&] { point.Parse("1700000000,25", "s.csv", 7); });
  EXPECT_TRUE(Contains(m, "s.csv:7: cannot read time '1700000000,25'")) << m;
}

}  // namespace
}  // namespace reckon
