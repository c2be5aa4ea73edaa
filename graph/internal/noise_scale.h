// The odometry's variance factor f (SmootherOptions::estimate_noise_scale, WeightingModel::noise_scale): estimated
// from the fixes' closures at the initial guess, refined from each pass's leave-one-out innovations, and the median
// χ² estimator both share with the training trial's calibration (graph/noise_calibration.h).
#pragma once

#include <Eigen/Core>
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

/// The odometry's variance factor f: the median over segments of eᵀ·(f·Q + R)⁻¹·e equals 2·ln 2 (the median of χ²
/// with 2 degrees of freedom), e = R(−b)·(F_{k+1} − F_k) − (m·A + c·B) the segment's closure against its fixes, Q its
/// odometry covariance at scale 1 (segments_unscaled), R the two fixes' variances. Evaluated at the initial guess
/// (one constant bias, 4 parameters fitted to the 2·n closure coordinates, hence a factor 2n/(2n − 4)): the per-fix
/// biases of a solution would absorb part of each closure and bias f low. Clamped to the options' bounds; 1 when
/// estimate_noise_scale is off or there are fewer than 5 segments. Reads ctx.prep's fixes used and their times only.
double EstimateNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                          const std::vector<double>& bias_rad, double m, double c);

/// The variance factor refined from a solution: f·median(z²)/(2·ln 2) over the fixes not rejected, z their
/// leave-one-out innovations (which, unlike raw closures, account for the bias walk and every parameter's
/// uncertainty). Kept as f with fewer than 5 such fixes or estimate_noise_scale off; clamped to the bounds.
double UpdateNoiseScale(double f, const std::vector<double>& innovations, const std::vector<bool>& rejected,
                        const std::vector<double>& fix_times_s, const SmootherOptions& options);

}  // namespace reckon::graph_internal
