// The weighting passes, one loop for both formulations: each pass lays out the odometry at the latest speed model,
// variance factor and error shape, adds the fix blocks, solves, reads the fix nodes' posterior, computes every fix's
// leave-one-out innovation and, before the next pass, rejects outliers, refits the error's shape on the fixes kept
// and refines the variance factor. A formulation (Formulation) says only how it lays out its nodes and links and how
// it gets the fix nodes' covariances.
#pragma once

#include "graph/internal/context.h"
#include "graph/internal/odometry.h"
#include "graph/internal/smoother_problem.h"
#include "graph/smoother_result.h"

namespace reckon::graph_internal {

/// How one formulation lays out its problem: the collapsed smoother (graph/smoother.cc) or the per-epoch oracle.
class Formulation {
 public:
  virtual ~Formulation() = default;
  /// The odometry links (and spec->num_nodes) of pass `pass` (0, 1, ...) at the noise model `weighting`.
  virtual void AddLinks(const WeightingModel& weighting, int pass, ProblemSpec* spec) = 0;
  /// The fix nodes' posterior covariances at the solution *state of `spec` into view (covariance, cross_next,
  /// cross_next2); false when they cannot be had, and then no fix is tested. `problem` is the pass's Ceres problem,
  /// built on *state and solved, for a formulation that evaluates it rather than build it again.
  virtual bool FixCovariances(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem,
                              FixNodeView* view) = 0;
};

/// The pass state before the first pass: every fix in, the preparation's variance factor, the noise model at the
/// initial guess. The caller lays out state and fix_nodes.
PassState StartPasses(const Preparation& prep);

/// Runs options.weight_passes passes on *pass, recording each solve and the variance factor in *summary.
void RunPasses(const SmootherContext& ctx, Formulation* formulation, PassState* pass, SmootherSummary* summary);

/// Between passes: the fixes to leave out of the next one (RejectOutliers, when options.reject_outliers; where the
/// shape is refitted, those left out before stay out), the error's shape on the fixes kept (RefitAcrossTrackScale)
/// and the refined variance factor (UpdateNoiseScale), from this pass's solution and innovations.
void PrepareNextPass(const SmootherContext& ctx, const FixNodeView& view, PassState* pass);

}  // namespace reckon::graph_internal
