// The epochs' depth rates against closed forms: a straight descent gives its rate exactly, a gauge's 0.5 m steps are
// smoothed, epochs without depth around them are left level and counted, and nothing changes without a depth.
#include "core/prep/depth_rate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kT0_s = 1.7e9;
// An epoch keeps its depth rate as a float (core/types.h: 7 significant digits, 0.8 stored to 1.2e-8), so a rate
// computed exactly is compared at the float's resolution, not the double's.
constexpr double kStoredDepthRateTolerance_mps = 1e-6;

std::vector<Epoch> Epochs(std::size_t n, double dt_s) {
  std::vector<Epoch> epochs(n);
  for (std::size_t k = 0; k < n; ++k) {
    epochs[k].t_s = kT0_s + dt_s * static_cast<double>(k);
    epochs[k].dt_s = dt_s;
  }
  return epochs;
}

// Depth at 1 Hz from depth_at(t − kT0_s), over [from_s, to_s] relative to kT0_s.
template <class F>
DepthSeries Sampled(double from_s, double to_s, F depth_at) {
  DepthSeries d;
  d.column = "Depth";
  for (double t = from_s; t <= to_s; t += 1.0) {
    d.t_s.push_back(kT0_s + t);
    d.depth_m.push_back(depth_at(t));
  }
  return d;
}

TEST(DepthRate, AStraightDescentGivesItsRateInEveryEpoch) {
  std::vector<Epoch> epochs = Epochs(30, 2.0);
  const DepthSeries depth = Sampled(-10.0, 70.0, [](double t) { return 3.0 + 0.8 * t; });
  const DepthRateSummary s = AttachDepthRates(depth, &epochs);
  EXPECT_TRUE(s.declared);
  EXPECT_EQ(s.column, "Depth");
  EXPECT_EQ(s.samples, depth.size());
  EXPECT_EQ(s.epochs_with_rate, 30u);
  EXPECT_EQ(s.epochs_without_rate, 0u);
  EXPECT_DOUBLE_EQ(s.window_s, 6.0);
  for (const Epoch& e : epochs) EXPECT_NEAR(e.depth_rate_mps, 0.8, kStoredDepthRateTolerance_mps);
  EXPECT_NEAR(s.median_abs_rate_mps, 0.8, kStoredDepthRateTolerance_mps);
  EXPECT_NEAR(s.min_depth_m, 3.0 - 8.0, 1e-12);
  EXPECT_NEAR(s.max_depth_m, 3.0 + 56.0, 1e-12);
}

TEST(DepthRate, AscentIsNegativeAndTheWindowIsNeverShorterThanTheEpoch) {
  std::vector<Epoch> epochs = Epochs(5, 10.0);
  DepthSeries depth = Sampled(0.0, 50.0, [](double t) { return 40.0 - 0.5 * t; });
  depth.rate_window_s = 1.0;  // Shorter than a 10 s epoch: the epoch's own length is used.
  const DepthRateSummary s = AttachDepthRates(depth, &epochs);
  EXPECT_DOUBLE_EQ(s.window_s, 10.0);
  for (const Epoch& e : epochs) EXPECT_NEAR(e.depth_rate_mps, -0.5, kStoredDepthRateTolerance_mps);
}

TEST(DepthRate, AGaugesStepsAreSmoothedOverTheWindow) {
  // A descent at 0.3 m/s read by a gauge with 0.5 m steps: over one 2 s epoch the difference of two readings is
  // 0, 0.5 or 1 m (rates 0 to 0.5 m/s); the 6 s slope stays within 0.05 m/s of the true rate.
  std::vector<Epoch> epochs = Epochs(100, 2.0);
  const DepthSeries depth = Sampled(-5.0, 205.0, [](double t) { return 0.5 * std::round((10.0 + 0.3 * t) / 0.5); });
  AttachDepthRates(depth, &epochs);
  double worst = 0.0;
  for (const Epoch& e : epochs) worst = std::max(worst, std::fabs(e.depth_rate_mps - 0.3));
  EXPECT_LT(worst, 0.05);  // The difference of two readings 2 s apart is off by up to 0.2 m/s.
}

TEST(DepthRate, EpochsWithoutDepthAroundThemAreLeftLevelAndCounted) {
  // Depth for the first 20 s only: epochs whose window holds fewer than 2 samples, or samples spanning less than
  // half the window, get NaN.
  std::vector<Epoch> epochs = Epochs(20, 2.0);
  const DepthSeries depth = Sampled(0.0, 20.0, [](double t) { return 1.0 + 0.2 * t; });
  const DepthRateSummary s = AttachDepthRates(depth, &epochs);
  EXPECT_EQ(s.epochs_with_rate + s.epochs_without_rate, 20u);
  EXPECT_GT(s.epochs_without_rate, 0u);
  EXPECT_TRUE(std::isnan(epochs.back().depth_rate_mps));
  EXPECT_NEAR(epochs.front().depth_rate_mps, 0.2, kStoredDepthRateTolerance_mps);
  // Epoch 10 = [20, 22) s, window [18, 24]: samples at 18, 19, 20 span 2 s < 3 s.
  EXPECT_TRUE(std::isnan(epochs[10].depth_rate_mps));
  EXPECT_NEAR(epochs[9].depth_rate_mps, 0.2, kStoredDepthRateTolerance_mps);  // [18, 20): window [16, 22], samples 16-20 span 4 s.
}

TEST(DepthRate, WithoutADeclaredDepthTheEpochsAreUntouched) {
  std::vector<Epoch> epochs = Epochs(4, 2.0);
  const DepthRateSummary s = AttachDepthRates(DepthSeries{}, &epochs);
  EXPECT_FALSE(s.declared);
  for (const Epoch& e : epochs) EXPECT_TRUE(std::isnan(e.depth_rate_mps));
}

TEST(DepthRate, AWindowThatIsNoDurationIsRefused) {
  std::vector<Epoch> epochs = Epochs(3, 2.0);
  DepthSeries depth = Sampled(0.0, 6.0, [](double t) { return t; });
  for (double window_s : {0.0, -1.0, kNaN}) {
    depth.rate_window_s = window_s;
    EXPECT_THROW(AttachDepthRates(depth, &epochs), InputError) << window_s;
  }
}

TEST(HorizontalSpeed, IsTheSideOfTheRightTriangle) {
  EXPECT_DOUBLE_EQ(HorizontalSpeed(2.5, 1.5), 2.0);   // 3-4-5 halved
  EXPECT_DOUBLE_EQ(HorizontalSpeed(2.5, -1.5), 2.0);  // ascent as descent
  EXPECT_DOUBLE_EQ(HorizontalSpeed(1.0, 2.0), 0.0);   // faster down than along the body: no horizontal motion
  EXPECT_DOUBLE_EQ(HorizontalSpeed(-2.5, 1.5), -2.0); // the paper's DR keeps a negative model speed's sign
  EXPECT_DOUBLE_EQ(HorizontalSpeed(1.7, kNaN), 1.7);  // no depth: unchanged
  EXPECT_DOUBLE_EQ(HorizontalFraction(2.5, 1.5), 0.8);
  EXPECT_DOUBLE_EQ(HorizontalFraction(1.7, kNaN), 1.0);
  EXPECT_DOUBLE_EQ(HorizontalFraction(0.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(HorizontalFraction(0.0, 0.3), 0.0);
}

}  // namespace
}  // namespace reckon
