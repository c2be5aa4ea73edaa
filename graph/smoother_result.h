// What one run of the smoother returns: the track with its 1-σ, the estimated speed model and heading bias, what
// it made of each fix, and a summary of the solve (Ceres-style: iterations, cost, termination, timings).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// The smoother's verdict on one input fix.
struct FixResidual {
  std::size_t fix_index = 0;  ///< Index into the input fixes.
  double t_s = kNaN;
  double east_m = kNaN;  ///< Fix minus smoothed position at the fix time, metres.
  double north_m = kNaN;
  double sigma_m = kNaN;     ///< Per-axis 1-σ the fix was weighted with, metres.
  double normalized = kNaN;  ///< |residual| / sigma_m.
  /// The robust loss's weight on the fix's residual block at the solution (1 = trusted, → 0 = ignored; 0 if
  /// rejected). With correlated errors the block is the pair-whitened one, so a clean fix right after a jump
  /// shares the jump's low weight.
  double weight = 1.0;
  double innovation = kNaN;  ///< Leave-one-out: the fix against its neighbours' prediction, σ units.
  /// innovation > SmootherOptions::outlier_threshold_sigma, and no neighbour sharing its error has a larger one.
  bool outlier = false;
  bool rejected = false;     ///< Left out of the final solve as an outlier (SmootherOptions::reject_outliers).
  bool used = true;          ///< False when the fix lies outside the epochs' time span (not in the problem).
};

/// The heading bias at one fix time: true course = magnetic heading + bias_rad.
struct BiasSample {
  double t_s = kNaN;
  double bias_rad = kNaN;   ///< Wrapped to (−π, π].
  double sigma_rad = kNaN;  ///< 1-σ, NaN without uncertainty.
};

/// The error's shapes the choice by held-out fixes judges (SmootherOptions::choose_shape_by_held_out_fixes), in the
/// order of SmootherSummary::shape_held_out_rms_m; SmootherSummary::shape_choice is one of them when one was chosen.
inline constexpr const char* kShapeCandidateNames[3] = {"refitted", "first fit", "configured"};
/// The speed models the same choice judges (SmootherOptions::choose_speed_by_held_out_fixes), in the order of
/// SmootherSummary::speed_held_out_rms_m: m and c fitted to the fixes within the prior's widths, or held as given.
inline constexpr const char* kSpeedCandidateNames[2] = {"fitted", "as given"};

/// How the run went.
struct SmootherSummary {
  int passes = 0;              ///< Solves run (SmootherOptions::weight_passes).
  int iterations = 0;          ///< Ceres iterations, all passes.
  double initial_cost = 0.0;   ///< Ceres cost at the initialiser's state (first pass).
  double final_cost = 0.0;     ///< Ceres cost at the solution (last pass).
  bool converged = false;      ///< Ceres reported CONVERGENCE on the last pass.
  std::string termination;     ///< Ceres' termination type and message of the last pass.
  std::string linear_solver;   ///< Linear solver Ceres used, e.g. "SPARSE_NORMAL_CHOLESKY".
  std::string sparse_backend;  ///< Sparse library, e.g. "SUITE_SPARSE".
  std::string formulation;     ///< "collapsed" (production) or "per-epoch" (the test oracle).
  std::size_t epochs = 0;
  std::size_t epochs_without_odometry = 0;  ///< Epochs with a NaN VeDBA or heading, treated as gaps.
  std::size_t fixes_used = 0;        ///< Fixes inside the epochs' span (parameter blocks).
  std::size_t fixes_outside = 0;     ///< Fixes before the first or after the last epoch: ignored.
  std::size_t outliers = 0;          ///< Fixes flagged as outliers.
  std::size_t rejected = 0;          ///< Fixes left out of the final solve.
  std::size_t speed_residuals = 0;   ///< Module speed measurements used.
  std::size_t course_residuals = 0;  ///< Module course measurements used.
  bool self_calibrated = false;      ///< No prior speed model was given.
  std::string initialiser;           ///< What the initialiser did ("closed form", or the fallback and why).
  double init_m_mps_per_g = 0.0;     ///< The initialiser's speed model and bias.
  double init_c_mps = 0.0;
  double init_bias_rad = 0.0;
  double noise_scale = 1.0;  ///< The odometry's estimated variance factor (last pass).
  /// Where the variance factor's first estimate came from, e.g. "7 closures of 120 s or more", "19 closures
  /// between consecutive fixes, pooled with the fallback level 1" (docs/smoother.md, "Noise levels from the data").
  std::string noise_source;
  bool noise_from_short_closures = false;  ///< Fewer than 5 closures of 120 s: the short ones set it, pooled.
  /// The across-track variance factor used (SmootherOptions::across_track_scale, estimated or configured) and
  /// what set it, e.g. "19 closures between consecutive fixes" (docs/smoother.md, "The error's shape").
  double across_track_scale = 1.0;
  std::string across_track_source;
  bool across_track_fitted = false;  ///< The shape was fitted to the closures (not the configured factor).
  /// The shape's choice by held-out fixes (SmootherOptions::choose_shape_by_held_out_fixes): which candidate ran
  /// (kShapeCandidateNames), or why none was chosen; each candidate's RMS error at the held-out fixes, metres, in
  /// that order (NaN where not run); how many fixes were held out.
  std::string shape_choice = "not chosen (off)";
  double shape_held_out_rms_m[3] = {kNaN, kNaN, kNaN};
  std::size_t shape_folds = 0;
  /// The speed model's choice by the same held-out fixes (SmootherOptions::choose_speed_by_held_out_fixes): which
  /// ran (kSpeedCandidateNames), or why none was chosen; each one's RMS error at the held-out fixes, metres, with
  /// the chosen shape (NaN where not run).
  std::string speed_choice = "not chosen (off)";
  double speed_held_out_rms_m[2] = {kNaN, kNaN};
  /// What the track's 1-σ was multiplied by to match the held-out fixes' errors
  /// (SmootherOptions::calibrate_sigma_by_held_out_fixes); 1 where it was not.
  double sigma_scale = 1.0;
  // Wall-clock seconds per stage.
  double time_prepare_s = 0.0;      ///< Input checks, collapsing the segments, initialisation.
  double time_solve_s = 0.0;        ///< Ceres, all passes.
  double time_uncertainty_s = 0.0;  ///< Marginal covariances of the fix blocks.
  double time_recover_s = 0.0;      ///< Per-epoch positions and 1-σ.
  double time_shape_choice_s = 0.0;  ///< The held-out runs of the shape's choice (0 where none ran).
  double time_total_s = 0.0;

  /// One line: formulation, sizes, cost, iterations, termination, timings.
  std::string BriefReport() const;
  /// The shape's choice in one line: "first fit (18 held-out fixes: refitted 1.02 m, first fit 0.91 m, configured
  /// 1.30 m RMS); the track's 1-sigma x 0.21 to match their errors", or why none was chosen.
  std::string ShapeChoiceLine() const;
  /// The speed model's choice in one line: "as given (held-out RMS: fitted 1.20 m, as given 0.95 m)", or why none
  /// was chosen.
  std::string SpeedChoiceLine() const;
};

/// Everything a run returns.
struct SmootherResult {
  Track track;             ///< method "smoother"; a point at every epoch boundary, sigma_m = 1-σ (DRMS).
  SpeedModel speed_model;  ///< Estimated m, c (r2 NaN, n = epochs).
  double m_sigma_mps_per_g = kNaN;
  double c_sigma_mps = kNaN;
  std::vector<BiasSample> bias;    ///< Heading bias at every fix used.
  std::vector<FixResidual> fixes;  ///< One per input fix, in input order.
  SmootherSummary summary;
};

}  // namespace reckon
