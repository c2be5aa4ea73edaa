// Outlier tests between passes: every fix's leave-one-out innovation against the rest of the solution, the local
// maxima among them, the redundancy a rejection needs (the neighbours agreeing with each other through dead
// reckoning), and the fixes left out of the next pass. docs/smoother.md, "Outliers".
#pragma once

#include <vector>

#include "graph/internal/context.h"
#include "graph/internal/smoother_problem.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// Leave-one-out innovation of every used fix, σ units (a χ with 2 degrees of freedom for a clean fix). The fix's
/// residual blocks are taken out of the joint posterior of its node and its neighbours' (Gaussian, at the solution,
/// with the weights the other blocks carry), and where its error is correlated with its neighbours' their run is
/// bridged (the AR(1) correlation across it is the product of the two). What remains predicts the fix: the node's
/// position plus the error that the neighbouring fixes' errors imply for it (the AR(1) bridge); the fix against that
/// prediction, normalised by the prediction's covariance plus the fix's own error variance given its neighbours'.
/// With independent errors this is the fix against the position the rest of the problem predicts, normalised by
/// that prediction's covariance plus σ². A rejected fix (not in spec) has nothing to take out: it is predicted from
/// its node's posterior and, through the AR(1) bridge, from the errors of its neighbours that are in the problem
/// (correlations from FixErrorCorrelation), with σ² times the bridge's conditional variance.
std::vector<double> FixInnovations(const SmootherContext& ctx, const ProblemSpec& spec, const FixNodeView& view,
                                   const std::vector<double>& weights);

/// A conservative version of FixInnovations for rejecting fixes: only the fix's own plain information
/// (weight/σ²) is taken out of its node's posterior, as if its error were independent; where it is correlated with
/// its neighbours' their blocks still carry part of it, so the prediction leans towards the fix and a fix whose
/// error its neighbours share is less readily called an outlier (about 3× less at 1 fix per 5 s). Identical to
/// FixInnovations for independent errors.
std::vector<double> OwnBlockInnovations(const SmootherContext& ctx, const FixNodeView& view,
                                        const std::vector<double>& weights);

/// The outliers: fixes whose leave-one-out innovation exceeds options.outlier_threshold_sigma and that no neighbour
/// sharing their error in the problem (both in it, `rejected` being the pass's rejections, and
/// FixErrorCorrelation > 0) beats in innovation (a tie goes to the earlier fix). This is a local maximum: of a
/// burst of bad fixes the worst is flagged, and the next once the worst is rejected (RejectOutliers).
std::vector<bool> OutlierFlags(const Preparation& prep, const std::vector<double>& innovations,
                               const std::vector<bool>& rejected, const SmootherOptions& options);

/// The redundancy behind a rejection: for every used fix with a fix in the problem on each side (the nearest not
/// `rejected`), the closure of dead reckoning between those two neighbours, skipping the fix, against their own
/// positions, σ units (eᵀ(Q + R)⁻¹e with e = R(−b_a)·(F_c − F_a) − (m·A + c·B) over [t_a, t_c], Q the odometry
/// covariance at `weighting`, R the two fixes' variances); NaN for the first and last fix, or where no neighbour
/// is left on a side, and for every fix that is not one of `candidates` (the work is two segments' epochs a fix).
/// Small: the neighbours agree through DR, so a fix that disagrees with both is the fault.
std::vector<double> BridgeClosures(const SmootherContext& ctx, const ProblemState& state,
                                   const WeightingModel& weighting,
                                   const std::vector<bool>& rejected, const std::vector<bool>& candidates);

/// The outliers to leave out of the next pass: those `flags` (OutlierFlags) whose OwnBlockInnovations also exceeds the
/// threshold (the two agree at sparse fixes; at dense, correlated fixes only a gross outlier is rejected, because
/// a good fix wrongly rejected where dead reckoning erred costs far more than a kept multipath fix, which the robust
/// loss on its whitened block already down-weights: docs/smoother.md, "Outliers among correlated fixes") and whose
/// neighbours agree with each other (BridgeClosures within the threshold: with few fixes and dead reckoning tens of
/// metres off, a fix that disagrees with DR is usually DR's fault, and a fix at the ends has only one side to be
/// judged by); and every fix of `kept_out` (left out before and to stay out: the passes' refit of the error's
/// shape, docs/smoother.md, "Refitted between passes"). Only kept_out when all that would be more than half of them
/// (then the odometry, not the fixes, is what is wrong) or with fewer than 5 fixes.
std::vector<bool> RejectOutliers(const std::vector<bool>& flags, const std::vector<double>& own_block,
                                 const std::vector<double>& bridge, const std::vector<bool>& kept_out,
                                 const SmootherOptions& options);

}  // namespace reckon::graph_internal
