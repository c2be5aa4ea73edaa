// The error's shape chosen by the deployment's own held-out fixes (SmootherOptions::choose_shape_by_held_out_fixes):
// where the shape is fitted, the refitted shape, its first fit and the configured one are each judged by how well
// the track of the other fixes predicts every held-out fix. docs/smoother.md, "The shape chosen by held-out fixes".
#pragma once

#include <functional>
#include <vector>

#include "core/types.h"
#include "graph/smoother_options.h"
#include "graph/smoother_result.h"

namespace reckon::graph_internal {

/// One run of the smoother on these fixes with these options (the same epochs and prior throughout).
using ShapeSolver = std::function<SmootherResult(const std::vector<LocalFix>&, const SmootherOptions&)>;

/// The shape candidates, in SmootherSummary::shape_held_out_rms_m's order (kShapeCandidateNames).
enum ShapeCandidate { kRefitted = 0, kFirstFit = 1, kConfigured = 2 };

/// The options that run candidate c: options with the shape's estimate and refit set for it, the choice itself off.
SmootherOptions CandidateOptions(const SmootherOptions& options, ShapeCandidate c);

/// `run` is the smoother's run with `options` on every fix. Where its shape was fitted and at least kMinShapeFolds
/// interior fixes (neither the first nor the last used fix) were kept: up to kMaxShapeFolds of them, evenly
/// spread, are each left out in turn and predicted by the track (interpolated at its time) of a run on the other
/// fixes, for every candidate (the refitted shape only where options.refit_across_track_scale is on). The
/// candidate with the least RMS error at the held-out fixes is returned, run on every fix (`run` itself where it
/// is the one; a tie keeps it), with its summary's shape_choice, shape_held_out_rms_m and shape_folds filled in,
/// and, with options.calibrate_sigma_by_held_out_fixes and compute_uncertainty, its track's 1-σ scaled to the
/// chosen candidate's errors at the held-out fixes (SmootherSummary::sigma_scale).
/// The held-out runs share options.num_threads threads, one run a thread, with the same choice for every count.
/// Where speed_model_given (solve runs with a prior) and options.choose_speed_by_held_out_fixes, the chosen shape
/// with the prior held (HeldSpeedOptions) is judged by the same folds, and run instead where its RMS is lower
/// (speed_choice, speed_held_out_rms_m; the 1-σ then scaled to its errors).
/// Elsewhere `run`, its shape_choice saying why. A held-out run's InputError stops the choice (run is returned,
/// with the error in shape_choice): it is a check, not the result.
SmootherResult ChooseShapeByHeldOutFixes(const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                                         SmootherResult run, const ShapeSolver& solve, bool speed_model_given);

/// options with the prior on m and c held where it is given: both widths kHeldSpeedModelSigma.
SmootherOptions HeldSpeedOptions(const SmootherOptions& options);

}  // namespace reckon::graph_internal
