// Solution: what a run returns besides the track, filled in from the last pass (the per-fix verdicts, the bias
// series, the speed model with its 1-σ) and each Ceres solve recorded in the summary.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <vector>

#include "graph/internal/context.h"
#include "graph/smoother_result.h"

namespace reckon::graph_internal {

/// The posterior 1-σ a formulation found for what FillSolution reports.
struct Uncertainty {
  std::vector<double> bias_sigma_rad;           ///< Per used fix; empty (NaN reported) without covariances.
  const Eigen::Matrix2d* speed_model = nullptr;  ///< Cov of (log m, c); nullptr without.
};

/// Fills the per-fix verdicts, the bias series and the speed model of result from the last pass.
void FillSolution(const SmootherContext& ctx, const PassState& pass, const Uncertainty& uncertainty,
                  SmootherResult* result);

/// Adds one Ceres solve (pass 0, 1, ...) to the summary: the first pass's initial cost, the last final cost,
/// iterations, termination, and Ceres' names for its linear solver and sparse library.
void RecordSolverPass(const ceres::Solver::Summary& s, int pass, SmootherSummary* out);

}  // namespace reckon::graph_internal
