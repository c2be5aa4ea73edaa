// The odometry's variance factor f (SmootherOptions::estimate_noise_scale, WeightingModel::noise_scale): estimated
// from the fixes' closures at the initial guess, refined from each pass's leave-one-out innovations, and the median
// χ² estimator both share with the training trial's calibration (graph/noise_calibration.h).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "graph/internal/context.h"
#include "graph/internal/odometry.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// The variance factor f that makes the median of eᵀ·(f·Q + R·I)⁻¹·e over the closures equal 2·ln 2 (the median of a
/// χ² with 2 degrees of freedom), clamped to [options.noise_scale_min, options.noise_scale_max]. closures e (metres,
/// magnetic frame), q their odometry covariances at scale 1 (m²), r2 the summed per-axis fix variances at the two
/// ends (m²). Robust: a few closures spoilt by a gross fix error move the median little. The shared estimator of
/// the smoother's own closures (EstimateNoiseScale) and of a training trial's (MeasureNoiseScale). 1 without
/// closures.
double MedianChiSquareScale(const std::vector<Eigen::Vector2d>& e, const std::vector<Eigen::Matrix2d>& q,
                            const std::vector<double>& r2, const SmootherOptions& options);

/// The odometry's variance factor and the cap on the one the redundancy test (BridgeClosures) is scaled by.
struct NoiseScales {
  double odometry = 1.0;  ///< Multiplies every segment's odometry covariance in the first pass.
  /// The bridge test's factor is at most this: a level estimated from the few closures that test judges would let
  /// DR's own disagreement with a fix make the fix's neighbours "agree" (docs/smoother.md, "Noise levels from the
  /// data"). Infinite (no cap) where the level comes from enough closures of 120 s or more.
  double redundancy_cap = std::numeric_limits<double>::infinity();
  std::string source;  ///< What set it, for the run's summary (SmootherSummary::noise_source).
  bool from_short_closures = false;  ///< Fewer than 5 long closures: the short ones, pooled with the fallback.
};

/// The odometry's variance factor f: the median over segments of eᵀ·(f·Q + R)⁻¹·e equals 2·ln 2 (the median of χ²
/// with 2 degrees of freedom), e = R(−b)·(F_{k+1} − F_k) − (m·A + c·B) the closure against the fixes over spans of at
/// least fix_error_correlation_s, Q its odometry covariance at scale 1 (segments_unscaled), R the two fixes'
/// variances. Evaluated at the initial guess (one constant bias, 4 parameters fitted to the 2·n closure coordinates,
/// hence a factor 2n/(2n − 4)): the per-fix biases of a solution would absorb part of each closure and bias f low.
/// With fewer than 5 such closures but at least 5 between consecutive fixes, those (their shared error taken out of
/// R) pooled in log with options.fallback_noise_scale counted as 5 closures, and the redundancy test capped at the
/// fallback; with fewer than 5 closures of any span, the fallback. Clamped to the options' bounds; 1 (no cap) when
/// estimate_noise_scale is off. Reads ctx.prep's fixes used and their times only.
NoiseScales EstimateNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                               const std::vector<double>& bias_rad, double m, double c);

/// The across-track factor κ fitted to the closures between consecutive fixes where there are fewer than 5
/// closures of fix_error_correlation_s and at least 3 between consecutive fixes (a short deployment with dense
/// fixes, or one with 4-5 fixes in all); elsewhere the configured factor. Each closure e (its ends counted as
/// independent) is taken as a bivariate Student t (ν = 4: a disturbed closure or a bad fix weighs little) with
/// scale f·(Q_along + κ·Q_across) + R, R its fixes' variance, and (log f, log κ) maximise its likelihood times a
/// weak normal prior on log κ about the configured factor (SD 1). Only κ is kept: the level is then estimated as
/// before with the new shape. full: the segments collapsed (unscaled); collapse_along_only collapses them with the
/// across-track term off, called only where the fit runs. estimate_across_track_scale off: the configured factor.
/// Reads ctx.prep's fixes used and their times only.
AcrossTrackShape EstimateAcrossTrackScale(const SmootherContext& ctx, const std::vector<OdometrySums>& full,
                                          const std::function<std::vector<OdometrySums>()>& collapse_along_only,
                                          const std::vector<double>& bias_rad, double m, double c);

/// The shape refitted between passes where the preparation fitted it (current.fitted; else current as it is, and
/// also with options.refit_across_track_scale off): the same fit at the same initial guess (one bias and speed
/// model: a solution's per-fix biases would absorb part of each closure), on the closures between consecutive
/// fixes not `rejected` (the segments across a rejected fix added up), with a prior on log κ as wide as κ can
/// physically be (SD 3 about the configured factor, grid ± 8). The first fit's narrow prior is what keeps a bad fix
/// from reading as across-track DR error while no fix is judged; once a pass has judged them, the closures of the
/// fixes it kept set the shape. current with fewer than 3 such closures. Reads ctx.prep's fixes, initial guess
/// and the segments the first fit was made on (Preparation::shape_full_segments, shape_along_segments): no
/// epoch is walked again.
AcrossTrackShape RefitAcrossTrackScale(const SmootherContext& ctx, const std::vector<bool>& rejected,
                                       const AcrossTrackShape& current);

/// The variance factor refined from a solution: f·median(z²)/(2·ln 2) over the fixes not rejected, z their
/// leave-one-out innovations (which, unlike raw closures, account for the bias walk and every parameter's
/// uncertainty). Kept as f with fewer than 5 such fixes or estimate_noise_scale off; clamped to the bounds.
double UpdateNoiseScale(double f, const std::vector<double>& innovations, const std::vector<bool>& rejected,
                        const std::vector<double>& fix_times_s, const SmootherOptions& options);

}  // namespace reckon::graph_internal
