// Tests for the battery model: the paper's four battery figures, monotonicity, closed form and bad input.
#include "eval/battery.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.h"

namespace reckon {
namespace {

// The paper gives its figures as "about" (Results, Discussion); the defaults must land within 10 % of each.
constexpr double kPaperTolerance = 0.10;

double Months(double days) { return days / kDaysPerMonth; }

TEST(Battery, DefaultsReproduceThePapersFigures) {
  const BatteryModel model;
  // Results: GPS alone, 2 and 12 fixes per hour: "between 28 and 14 months" (Fig. 3E).
  EXPECT_NEAR(Months(BatteryLifeDays(model, 2.0, false)), 28.0, 28.0 * kPaperTolerance);
  EXPECT_NEAR(Months(BatteryLifeDays(model, 12.0, false)), 14.0, 14.0 * kPaperTolerance);
  // Discussion: GPS alone at 12 fixes per minute: "approximately 11 days".
  EXPECT_NEAR(BatteryLifeDays(model, 720.0, false), 11.0, 11.0 * kPaperTolerance);
  // Results: DCDR at 12 fixes per hour: "approximately 10 months" (Fig. 4D).
  EXPECT_NEAR(Months(BatteryLifeDays(model, 12.0, true)), 10.0, 10.0 * kPaperTolerance);
}

TEST(Battery, MatchesTheClosedForm) {
  BatteryModel model;
  model.capacity_mah = 2400.0;
  model.sleep_current_ma = 0.5;
  model.charge_per_fix_mah = 0.25;
  model.imu_logging_current_ma = 1.5;
  // 0.5 + 0.25·6 + 1.5 = 3.5 mA; 2400 mAh / 3.5 mA = 685.714… h.
  EXPECT_NEAR(AverageCurrentMa(model, 6.0, true), 3.5, 1e-12);
  EXPECT_NEAR(BatteryLifeDays(model, 6.0, true), 2400.0 / 3.5 / 24.0, 1e-9);
  EXPECT_NEAR(AverageCurrentMa(model, 6.0, false), 2.0, 1e-12);
}

TEST(Battery, LifeFallsWithFixRateAndWithImuLogging) {
  const BatteryModel model;
  double previous = BatteryLifeDays(model, 0.0, false);
  for (double rate : {0.5, 1.0, 2.0, 4.0, 6.0, 12.0, 60.0, 120.0, 240.0, 360.0, 720.0, 3600.0}) {
    const double life = BatteryLifeDays(model, rate, false);
    EXPECT_LT(life, previous) << rate;
    EXPECT_LT(BatteryLifeDays(model, rate, true), life) << rate;
    previous = life;
  }
}

TEST(Battery, MethodsThatLogTheImu) {
  EXPECT_FALSE(MethodLogsImu("gps"));
  EXPECT_FALSE(MethodLogsImu("gps_outliers"));  // GPS alone on corrupted fixes still logs no IMU
  EXPECT_TRUE(MethodLogsImu("dr"));
  EXPECT_TRUE(MethodLogsImu("dcdr"));
  EXPECT_TRUE(MethodLogsImu("smoother"));
}

TEST(Battery, RefusesInvalidModelsAndRates) {
  std::string error;
  EXPECT_TRUE(BatteryModel{}.IsValid(&error));
  BatteryModel bad;
  bad.capacity_mah = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("capacity_mah"), std::string::npos) << error;
  EXPECT_THROW(BatteryLifeDays(bad, 12.0, false), InputError);
  bad = BatteryModel{};
  bad.sleep_current_ma = -1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("sleep_current_ma"), std::string::npos) << error;
  bad = BatteryModel{};
  bad.charge_per_fix_mah = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid(&error));
  bad = BatteryModel{};
  bad.imu_logging_current_ma = -0.1;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THROW(BatteryLifeDays(BatteryModel{}, -1.0, false), InputError);
  BatteryModel none;
  none.sleep_current_ma = 0.0;
  none.charge_per_fix_mah = 0.0;
  none.imu_logging_current_ma = 0.0;
  EXPECT_FALSE(none.IsValid(&error));
  BatteryModel fixes_only;
  fixes_only.sleep_current_ma = 0.0;
  fixes_only.imu_logging_current_ma = 0.0;
  EXPECT_THROW(BatteryLifeDays(fixes_only, 0.0, false), InputError);  // no current at all: unbounded life
}

}  // namespace
}  // namespace reckon
