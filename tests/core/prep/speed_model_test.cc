// Tests for the speed model fit against the normal equations solved by hand and against pooled concatenation.
#include "core/prep/speed_model.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kFitTolerance = 1e-12;

std::vector<Epoch> Epochs(const std::vector<double>& vedba, const std::vector<double>& speed) {
  std::vector<Epoch> epochs(vedba.size());
  for (std::size_t i = 0; i < vedba.size(); ++i) {
    epochs[i].t_s = 2.0 * i;
    epochs[i].vedba_g = vedba[i];
    epochs[i].gps_speed_mps = speed[i];
  }
  return epochs;
}

// The values below are binary fractions, which an epoch's floats (core/types.h) hold exactly, so that the fit is
// checked against the hand's arithmetic to the double's precision.
TEST(SpeedModelTest, MatchesNormalEquationsByHand) {
  // x = (1/8, 1/4, 1/2), y = (1/2, 9/8, 15/8): n = 3, Σx = 7/8, Σy = 7/2, Σx² = 21/64, Σxy = 41/32, so
  // m = (3·41/32 − 7/8·7/2) / (3·21/64 − 49/64) = (25/32) / (14/64) = 25/7 and c = (7/2 − m·7/8) / 3 = 1/8.
  // Residuals −1/14, 3/28, −1/28: SS_res = 14/784; SS_tot = Σy² − (Σy)²/n = 161/32 − 49/12.
  const SpeedModel model = FitSpeedModel(Epochs({0.125, 0.25, 0.5}, {0.5, 1.125, 1.875}), "dog1-t1");
  EXPECT_NEAR(model.m_mps_per_g, 25.0 / 7.0, kFitTolerance);
  EXPECT_NEAR(model.c_mps, 0.125, kFitTolerance);
  EXPECT_NEAR(model.r2, 1.0 - (14.0 / 784.0) / (161.0 / 32.0 - 49.0 / 12.0), kFitTolerance);
  EXPECT_EQ(model.n, 3u);
  EXPECT_NEAR(model.Speed(0.3), 0.125 + 0.3 * 25.0 / 7.0, kFitTolerance);
}

TEST(SpeedModelTest, PerfectDataHaveRSquaredOneAndSkipNonFinite) {
  std::vector<double> vedba, speed;
  for (int i = 0; i < 50; ++i) {
    vedba.push_back(i / 64.0);
    speed.push_back(0.375 + 7.5 * i / 64.0);
  }
  vedba[3] = kNaN;
  speed[10] = kNaN;
  const SpeedModel model = FitSpeedModel(Epochs(vedba, speed), "x");
  EXPECT_EQ(model.n, 48u);
  EXPECT_NEAR(model.m_mps_per_g, 7.5, kFitTolerance);
  EXPECT_NEAR(model.c_mps, 0.375, kFitTolerance);
  EXPECT_NEAR(model.r2, 1.0, kFitTolerance);
}

TEST(SpeedModelTest, PooledEqualsTheFitOnConcatenatedTrials) {
  const std::vector<Epoch> a = Epochs({0.1, 0.3, 0.5, 0.2}, {1.0, 2.1, 3.3, 1.2});
  const std::vector<Epoch> b = Epochs({0.05, 0.6, 0.45}, {0.4, 3.9, 2.7});
  std::vector<Epoch> both = a;
  both.insert(both.end(), b.begin(), b.end());
  const SpeedModel pooled = FitSpeedModelPooled({&a, nullptr, &b}, "dog2");
  const SpeedModel direct = FitSpeedModel(both, "dog2");
  EXPECT_EQ(pooled.n, 7u);
  EXPECT_NEAR(pooled.m_mps_per_g, direct.m_mps_per_g, kFitTolerance);
  EXPECT_NEAR(pooled.c_mps, direct.c_mps, kFitTolerance);
  EXPECT_NEAR(pooled.r2, direct.r2, kFitTolerance);
  EXPECT_GT(std::fabs(pooled.m_mps_per_g - FitSpeedModel(a, "a").m_mps_per_g), 1e-3);
}

void ExpectFitError(const std::vector<Epoch>& epochs, const std::string& needle) {
  try {
    FitSpeedModel(epochs, "dog5-t2");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("dog5-t2"), std::string::npos) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_NE(message.find("--speed-model M,C"), std::string::npos) << message;
    EXPECT_NE(message.find("--train-on"), std::string::npos) << message;
  }
}

TEST(SpeedModelTest, TooFewOrConstantVedbaIsAnError) {
  ExpectFitError(Epochs({0.1, 0.2}, {1.0, 2.0}), "only 2 epochs");
  ExpectFitError(Epochs({0.1, 0.2, 0.3}, {1.0, kNaN, 2.0}), "only 2 epochs");
  ExpectFitError({}, "only 0 epochs");
  ExpectFitError(Epochs({0.2, 0.2, 0.2, 0.2}, {1.0, 1.5, 0.7, 1.1}), "VeDBA is the same");
}

TEST(SpeedModelTest, ConstantSpeedHasUndefinedRSquared) {
  const SpeedModel model = FitSpeedModel(Epochs({0.125, 0.25, 0.375}, {1.25, 1.25, 1.25}), "x");
  EXPECT_NEAR(model.m_mps_per_g, 0.0, kFitTolerance);
  EXPECT_NEAR(model.c_mps, 1.25, kFitTolerance);
  EXPECT_TRUE(std::isnan(model.r2));
}

}  // namespace
}  // namespace reckon
