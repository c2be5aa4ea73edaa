// Recovery: the track at the output times from the collapsed solution (one node and bias per fix), the conditional
// mean of dead reckoning between the fixes given both ends, with its 1-σ from the chain marginals.
#pragma once

#include <vector>

#include "core/types.h"
#include "graph/internal/chain_marginals.h"
#include "graph/internal/context.h"
#include "graph/internal/odometry.h"
#include "graph/internal/smoother_problem.h"

namespace reckon::graph_internal {

/// The output times: every epoch boundary (starts, and the end of an epoch that no epoch follows at once).
std::vector<double> EpochBoundaryTimes(const std::vector<Epoch>& epochs);

/// What the positions are recovered from. The references must outlive it.
struct CollapsedSolution {
  const ProblemState& state;                  ///< One node and one bias per used fix.
  const std::vector<OdometrySums>& segments;  ///< The odometry between consecutive fixes at `weighting`.
  WeightingModel weighting;                   ///< The final pass's noise model.
  const ChainMarginals* marginals = nullptr;  ///< nullptr: no 1-σ (sigma_m NaN).
};

/// Conditional mean (and, with marginals, 1-σ) of the position at every time in times_s (sorted) given the collapsed
/// solution: dead reckoning from the first fix backwards and from the last forwards, and between two fixes its
/// conditional mean given both. Segments are shared among ctx.num_threads threads (each point is written by one).
/// With `ellipses` (and marginals), also each point's 1-σ ellipse from its whole 2×2 covariance, one per point;
/// without marginals *ellipses is left empty.
void RecoverPositions(const SmootherContext& ctx, const CollapsedSolution& solution, const std::vector<double>& times_s,
                      std::vector<TrackPoint>* points, std::vector<EllipseShape>* ellipses = nullptr);

}  // namespace reckon::graph_internal
