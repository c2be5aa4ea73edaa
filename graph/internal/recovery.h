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

/// The track's points at every epoch boundary (starts, and the end of an epoch that no epoch follows at once), with
/// only t_s set: the times RecoverTrack makes its points at, for RecoverPositions where another layout is wanted.
std::vector<TrackPoint> PointsAtEpochBoundaries(const std::vector<Epoch>& epochs);

/// What the positions are recovered from. The references must outlive it.
struct CollapsedSolution {
  const ProblemState& state;                  ///< One node and one bias per used fix.
  const std::vector<OdometrySums>& segments;  ///< The odometry between consecutive fixes at `weighting`.
  WeightingModel weighting;                   ///< The final pass's noise model.
  const ChainMarginals* marginals = nullptr;  ///< nullptr: no 1-σ (sigma_m NaN).
};

/// Conditional mean (and, with marginals, 1-σ) of the position at the time t_s of every point of *points (sorted;
/// the rest of each point is written here) given the collapsed solution: dead reckoning from the first fix
/// backwards and from the last forwards, and between two fixes its conditional mean given both. Segments are
/// shared among ctx.num_threads threads (each point is written by one). With `ellipses` (and marginals), also each
/// point's 1-σ ellipse from its whole 2×2 covariance, one per point; without marginals *ellipses is left empty.
void RecoverPositions(const SmootherContext& ctx, const CollapsedSolution& solution, std::vector<TrackPoint>* points,
                      std::vector<EllipseShape>* ellipses = nullptr);

/// The smoother's track: RecoverPositions at PointsAtEpochBoundaries' times (the same points, bit for bit, and
/// with marginals their ellipses), but each point made whole as the recovery walks the epochs, so that no page of
/// the track is touched before its point is made. The segments are shared among ctx.num_threads threads, each
/// making its own stretch of the track, walked forward from walkers found before it starts; the stretches are
/// joined in order at the end, and the track does not depend on the thread count.
/// With give_back_epochs the caller has given ctx.epochs up: each thread gives their pages back behind its walk
/// (ReleaseBehind, core/pages.h), so that the epochs and the track are never resident whole together, and
/// ctx.epochs read as zeros afterwards (docs/performance.md, "The smoother's epochs given up").
void RecoverTrack(const SmootherContext& ctx, const CollapsedSolution& solution, bool give_back_epochs,
                  Track* track);

}  // namespace reckon::graph_internal
