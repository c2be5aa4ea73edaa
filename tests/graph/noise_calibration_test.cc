// The DR noise level measured on dense GPS (graph/noise_calibration.h), against trials whose DR noise is drawn from
// the smoother's own model at a known scale (sim/synthetic.h): the measured factor must be that scale.
#include "graph/noise_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graph/smoother.h"
#include "sim/synthetic.h"

namespace reckon {
namespace {

using sim::MakeTrial;
using sim::SyntheticOptions;
using sim::SyntheticTrial;

// A median over tens of closures per span: good to about ±40 %, as the smoother's own factor
// (smoother_test.cc, LearnsTheOdometryNoiseLevel).
constexpr double kFactorTolerance = 1.6;

SmootherOptions White() {  // The synthetic DR noise is white from epoch to epoch.
  SmootherOptions o;
  o.speed_error_correlation_s = 0.0;
  o.heading_error_correlation_s = 0.0;
  return o;
}

// The factor at every measured span of a 6-hour trial with fixes every second, DR noise `scale` times the
// configured σ, measured with the true speed model and bias (so that only the noise is left in the closures).
NoiseScaleCurve MeasureOn(double sigma_scale, std::uint64_t seed) {
  SyntheticOptions so;
  so.epochs = 10800;
  so.fix_interval_s = 1.0;
  so.h_acc_m = 0.5;
  so.speed_sigma_mps *= sigma_scale;
  so.speed_sigma_fraction *= sigma_scale;
  so.heading_sigma_rad *= sigma_scale;
  so.seed = seed;
  const SyntheticTrial trial = MakeTrial(so);
  SpeedModel model;
  model.m_mps_per_g = so.m_mps_per_g;
  model.c_mps = so.c_mps;
  return MeasureNoiseScale(trial.epochs, trial.fixes, DenseFit{model, {trial.fixes.front().t_s}, {so.bias_rad}},
                           White(), {120, 600, 1800}, "synthetic");
}

TEST(NoiseCalibration, FindsTheScaleOfTheDeadReckoningNoise) {
  // Up to 1.4× the configured σ (a factor of 2): beyond that the synthetic speed's clipping at zero (v = max(0, ·))
  // adds a bias that grows with span, as a systematic error would, and the factor rightly grows with it.
  for (double sigma_scale : {1.0, 1.4}) {
    const double true_factor = sigma_scale * sigma_scale;
    const NoiseScaleCurve curve = MeasureOn(sigma_scale, 7);
    ASSERT_EQ(curve.span_s.size(), 3u);
    for (std::size_t i = 0; i < curve.span_s.size(); ++i) {
      EXPECT_GT(curve.factor[i], true_factor / kFactorTolerance) << curve.span_s[i] << " s, σ ×" << sigma_scale;
      EXPECT_LT(curve.factor[i], true_factor * kFactorTolerance) << curve.span_s[i] << " s, σ ×" << sigma_scale;
      EXPECT_GE(curve.windows[i], kMinCalibrationWindows);
    }
  }
}

TEST(NoiseCalibration, ATrialTooShortForASpanLeavesItOut) {
  SyntheticOptions so;
  so.epochs = 300;  // 10 minutes: a 120 s span fits 9 times (every 60 s), a 600 s span once.
  so.fix_interval_s = 1.0;
  const SyntheticTrial trial = MakeTrial(so);
  SpeedModel model;
  model.m_mps_per_g = so.m_mps_per_g;
  model.c_mps = so.c_mps;
  const NoiseScaleCurve curve = MeasureNoiseScale(
      trial.epochs, trial.fixes, DenseFit{model, {trial.fixes.front().t_s}, {so.bias_rad}}, White(), {120, 600}, "short");
  ASSERT_EQ(curve.span_s.size(), 1u);
  EXPECT_EQ(curve.span_s[0], 120.0);
}

TEST(NoiseScaleCurve, InterpolatesInLogSpanAndHoldsTheEnds) {
  NoiseScaleCurve c;
  EXPECT_EQ(c.At(300.0), 1.0);  // Nothing measured: the noise model as configured.
  c.span_s = {100.0, 1000.0};
  c.factor = {0.5, 2.0};
  c.windows = {10, 3};
  EXPECT_DOUBLE_EQ(c.At(10.0), 0.5);
  EXPECT_DOUBLE_EQ(c.At(5000.0), 2.0);
  // Halfway in log span (316 s) is halfway in log factor: sqrt(0.5 · 2) = 1.
  EXPECT_NEAR(c.At(std::sqrt(1e5)), 1.0, 1e-12);
}

}  // namespace
}  // namespace reckon
