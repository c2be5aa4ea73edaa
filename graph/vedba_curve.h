// The trained smoother's speed model bent to an individual's gaits: a piecewise-linear map of VeDBA onto the
// scale on which the line v = m·VeDBA + c holds, measured on the training trial's 1 Hz GPS and chosen against the
// line by split-half cross-validation (docs/smoother.md, "The speed curve").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"
#include "graph/smoother_result.h"

namespace reckon {

/// The curve h maps an individual's gait level, x̄ (the mean VeDBA of the moving epochs within
/// kVedbaCurveHalfWidthEpochs either side, GaitLevels), onto the scale on which its trained line m·w + c is the
/// speed the training trial measured at that level. An epoch's VeDBA x becomes w = x − x̄ + h(x̄): its own
/// fluctuation about the gait level keeps the line's slope, and only the level is bent. Bending each epoch's own
/// VeDBA instead (w = h(x)) turned the steep parts of h (the walk–trot transition) into amplifiers of the 2 s
/// VeDBA's noise: on the reckon simulator's tuning seed 1 it cost 13 % at 720 fixes/h (3.81 → 4.31 m) while
/// gaining 13 % at 12/h. h is piecewise linear between knots and continues with slope 1 (the line's own slope)
/// beyond the outer knots, where the training trial says nothing. Empty = the identity (the plain line).
struct VedbaCurve {
  std::vector<double> knots_g;   ///< Increasing gait levels (VeDBA), g.
  std::vector<double> values_g;  ///< h at each knot, g (on the line's scale).

  bool IsIdentity() const { return knots_g.empty(); }
  /// h at a gait level x̄, g (NaN stays NaN).
  double Apply(double level_g) const;
  /// At least two strictly increasing finite knots and as many finite values, or empty.
  bool IsValid(std::string* error) const;
};

/// Epochs either side over which an epoch's gait level is averaged: 7, so that the level is that of a 30 s
/// stretch of 2 s epochs, the window the curve is fitted on (kVedbaCurveWindowEpochs).
inline constexpr std::size_t kVedbaCurveHalfWidthEpochs = 7;

/// Per epoch, the mean VeDBA of the moving epochs with a VeDBA within kVedbaCurveHalfWidthEpochs either side that
/// touch it without a gap (NaN for an epoch with none, e.g. inside a rest bout).
std::vector<double> GaitLevels(const std::vector<Epoch>& epochs);

/// The epochs with every moving epoch's VeDBA replaced by w = max(0, x − x̄ + h(x̄)) (above); stationary epochs and
/// epochs without a gait level keep theirs. The smoother's input where a curve is set (SmootherOptions::
/// vedba_curve): a copy of the epochs, 32 bytes each, made only then.
std::vector<Epoch> OnCurveScale(const std::vector<Epoch>& epochs, const VedbaCurve& curve);

/// What the cross-validation saw for one candidate.
struct VedbaCurveCandidate {
  int bins = 1;                 ///< 1 = the line.
  double cv_rms_m = kNaN;       ///< Root mean square split-half prediction error of a window's displacement, m.
};

/// The fit of a curve to a training trial.
struct VedbaCurveFit {
  VedbaCurve curve;             ///< Identity where the line predicts best.
  /// The line fitted to the same along-track speeds, on whose scale the curve is expressed: the measured speed at
  /// VeDBA x is line.Speed(curve.Apply(x)). Unset (n = 0) where the line was kept.
  SpeedModel line;
  int bins = 1;                 ///< The chosen candidate.
  std::size_t windows = 0;      ///< Windows of kVedbaCurveWindowEpochs with GPS at both ends.
  std::vector<VedbaCurveCandidate> candidates;
};

/// Bin counts tried against the line (1); knots at equal-probability quantiles of the moving epochs' VeDBA.
inline constexpr int kVedbaCurveBins[] = {1, 2, 3, 4, 6, 8};

/// Epochs per window (30 s of 2 s epochs): the curve is fitted to the GPS displacement across windows, as the
/// smoother's own fit is, because the speed of one epoch regressed on its own VeDBA is flattened by the VeDBA's
/// noise and by the GPS's lag behind the collar (on the reckon simulator such a per-epoch fit gave slopes of 1–2
/// (m/s)/g where the displacement fit gave 4–6). Long against an epoch, short against a trial.
inline constexpr std::size_t kVedbaCurveWindowEpochs = 15;

/// Fewest windows per parameter in each half of the trial for a bin count to be tried.
inline constexpr std::size_t kMinWindowsPerCurveParameter = 5;

/// Fits the curve to a training deployment with dense (1 Hz) fixes. The trial is cut into windows of
/// kVedbaCurveWindowEpochs consecutive epochs; each window's GPS displacement (positions interpolated between fixes
/// at most `max_fix_gap_s` apart), rotated back by the heading bias, is Σ (m_l·(x_i − x̄_i) + s(x̄_i))·τ_i·u(φ_i)
/// with s the speed curve of the gait level and m_l the line's slope on the same windows: linear in the speeds at
/// the knots, so least squares, as the smoother's segments are (GPS noise stays
/// zero-mean in a displacement, unlike in the GPS speed magnitude). Each candidate bin count is fitted on one half
/// of the trial (in time) and scored on the other, both ways; the smallest error wins (ties to fewer bins). The
/// chosen curve is refitted on the whole trial and expressed on the scale of the line fitted to the same windows.
/// bias: the training solve's heading bias at its fixes (SmootherResult::bias).
VedbaCurveFit FitVedbaCurve(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                            const std::vector<BiasSample>& bias, double max_fix_gap_s = 1.5);

}  // namespace reckon
