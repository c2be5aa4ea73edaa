// The dead-reckoning noise level measured on a deployment with dense GPS (a training trial, the paper's protocol),
// not taken from the simulator: how far DR drifts from the 1 Hz GPS over spans from a minute to an hour, against
// what the smoother's noise model predicts (docs/smoother.md, "Noise levels from the data").
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "graph/smoother_options.h"

namespace reckon {

/// The odometry's variance factor (SmootherOptions, WeightingModel::noise_scale) measured at several spans.
struct NoiseScaleCurve {
  std::vector<double> span_s;  ///< Increasing, seconds.
  std::vector<double> factor;  ///< The variance factor at each span (1 = the noise model as configured).
  std::vector<std::size_t> windows;  ///< Closures each factor was estimated from.

  bool empty() const { return span_s.empty(); }
  /// The factor at span_s, interpolated linearly in log span and held at the measured ends; 1 when empty.
  double At(double span_s) const;
};

/// The spans measured by default, seconds: from a minute to an hour, near the segment lengths of the paper's fix
/// rates (720 to 2 per hour: 5 s to 30 min; below a minute the 1 Hz GPS's own error dominates a closure).
inline const std::vector<double> kNoiseCalibrationSpans_s = {60, 120, 300, 600, 900, 1200, 1800, 2700, 3600};

/// Fewest closures a span's factor is estimated from (a span the trial holds fewer times is not measured).
inline constexpr std::size_t kMinCalibrationWindows = 3;

/// What the smoother found on a deployment with dense GPS, that its closures are measured against: the speed model,
/// and the heading bias series (bias_rad[i] in force from bias_t_s[i], increasing, to the next).
struct DenseFit {
  SpeedModel model;
  std::vector<double> bias_t_s;
  std::vector<double> bias_rad;
};

/// Measures the curve on a deployment with dense GPS: for every span of `spans_s`, windows of that length every half
/// span along the 1 Hz GPS (`dense`, increasing), each window's closure being the GPS displacement rotated into the
/// magnetic frame by the heading bias at its start (fit.bias_rad, the smoother's estimate on the same data) minus the
/// DR displacement m·A + c·B (fit.model). Spans held fewer than kMinCalibrationWindows times are left out, so a trial
/// shorter than two minutes gives an empty curve (the factor stays 1). Throws InputError (with `context`) when the
/// epochs, the fixes or the bias are missing.
NoiseScaleCurve MeasureNoiseScale(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& dense,
                                  const DenseFit& fit, const SmootherOptions& options,
                                  const std::vector<double>& spans_s, const std::string& context);

}  // namespace reckon
