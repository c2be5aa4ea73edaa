// What the stages after the preparation share: one context (the input, the options and the preparation, read by
// every stage and changed by none) and one pass state (the unknowns, the problem and the verdicts on the fixes,
// carried from one weighting pass to the next). Both formulations run the same passes on them (graph/internal/
// passes.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/types.h"
#include "graph/internal/odometry.h"
#include "graph/internal/preparation.h"
#include "graph/internal/smoother_problem.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// One smoother run's fixed inputs. The references must outlive the context.
struct SmootherContext {
  const std::vector<Epoch>& epochs;  ///< Sorted, non-overlapping, every epoch with VeDBA and heading.
  const std::vector<LocalFix>& fixes;
  const SmootherOptions& options;
  const Preparation& prep;
  int num_threads = 1;  ///< For the stages that share work among threads (results do not depend on it).
};

/// The solution as seen at the fixes (index k = the k-th used fix, prep.used[k]): the position of each fix node, its
/// 2×2 posterior covariance, and its cross-covariance with the next two fix nodes (position blocks).
struct FixNodeView {
  std::vector<Eigen::Vector2d> position;
  std::vector<Eigen::Matrix2d> covariance;
  std::vector<Eigen::Matrix2d> cross_next;   ///< Cov(node k, node k + 1); one fewer than the fixes.
  std::vector<Eigen::Matrix2d> cross_next2;  ///< Cov(node k, node k + 2); two fewer than the fixes.
};

/// What one weighting pass hands to the next, and the last pass to the solution. Index k = the k-th used fix.
struct PassState {
  ProblemState state;                  ///< The unknowns, from the initial guess on.
  ProblemSpec spec;                    ///< The last pass's problem.
  std::vector<std::size_t> fix_nodes;  ///< The position node fix k sits on.
  std::vector<bool> rejected;          ///< Fixes left out of the problem (RejectOutliers).
  std::vector<double> innovations;     ///< Leave-one-out innovations at the last solution, σ units.
  std::vector<double> weights;         ///< The robust loss's weight on each fix's block at the last solution.
  double noise_scale = 1.0;            ///< The odometry's variance factor for the next pass.
  AcrossTrackShape shape;              ///< The error's shape for the next pass (WeightingModel::across_track_scale).
  WeightingModel weighting;            ///< The noise model of the last pass (the initial guess's before any).
};

}  // namespace reckon::graph_internal
