// MeasureCoverage against hand-counted streams: gap-free, bursts, a single sample.
#include "core/prep/duty_cycle.h"

#include <cmath>

#include <gtest/gtest.h>

namespace reckon {
namespace {

// Sums of steps of 0.1 s are exact to a few ulps.
constexpr double kTolerance_s = 1e-9;

TEST(DutyCycle, AGapFreeStreamIsOneBurstRecordingAllTheTime) {
  std::vector<double> t;
  for (int i = 0; i <= 100; ++i) t.push_back(1000.0 + 0.1 * i);
  const StreamCoverage c = MeasureCoverage(t, 5.0);
  EXPECT_EQ(c.rows, 101u);
  EXPECT_EQ(c.bursts, 1u);
  EXPECT_NEAR(c.span_s, 10.0, kTolerance_s);
  EXPECT_NEAR(c.duty_cycle, 1.0, kTolerance_s);
  EXPECT_NEAR(c.mean_rate_hz, 10.0, 1e-6);
  EXPECT_TRUE(std::isnan(c.median_period_s));
}

TEST(DutyCycle, BurstsOfTwoSecondsEveryTwentyAreATenthOfTheTime) {
  // Three bursts of 21 samples at 10 Hz (2 s each) starting at 0, 20 and 40 s: 6 s recorded over a 42 s span.
  std::vector<double> t;
  for (int b = 0; b < 3; ++b) {
    for (int i = 0; i <= 20; ++i) t.push_back(20.0 * b + 0.1 * i);
  }
  const StreamCoverage c = MeasureCoverage(t, 5.0);
  EXPECT_EQ(c.bursts, 3u);
  EXPECT_NEAR(c.recording_s, 6.0, kTolerance_s);
  EXPECT_NEAR(c.span_s, 42.0, kTolerance_s);
  EXPECT_NEAR(c.duty_cycle, 6.0 / 42.0, kTolerance_s);
  EXPECT_NEAR(c.median_burst_s, 2.0, kTolerance_s);
  EXPECT_NEAR(c.median_period_s, 20.0, kTolerance_s);
  EXPECT_NEAR(c.mean_rate_hz, 10.0, 1e-6);
  // A gap threshold above the 18 s pause makes it one burst again.
  EXPECT_EQ(MeasureCoverage(t, 30.0).bursts, 1u);
}

TEST(DutyCycle, OneSampleHasNoSpan) {
  const StreamCoverage c = MeasureCoverage({5.0}, 5.0);
  EXPECT_EQ(c.rows, 1u);
  EXPECT_EQ(c.bursts, 0u);
  EXPECT_TRUE(std::isnan(c.duty_cycle));
}

}  // namespace
}  // namespace reckon
