// The solution's verdicts and summary (graph/internal/solution.h).
#include "graph/internal/solution.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "graph/internal/outlier_tests.h"

namespace reckon::graph_internal {

void FillSolution(const SmootherContext& ctx, const PassState& pass, const Uncertainty& uncertainty,
                  SmootherResult* result) {
  const Preparation& prep = ctx.prep;
  const std::vector<LocalFix>& fixes = ctx.fixes;
  const SmootherOptions& options = ctx.options;
  const ProblemState& state = pass.state;
  const std::vector<double>& innovations = pass.innovations;
  const std::vector<double>& weights = pass.weights;
  const std::vector<bool>& rejected = pass.rejected;
  const std::vector<double>& bias_sigma_rad = uncertainty.bias_sigma_rad;
  const Eigen::Matrix2d* speed_cov = uncertainty.speed_model;
  result->fixes.assign(fixes.size(), FixResidual{});
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    result->fixes[i].fix_index = i;
    result->fixes[i].t_s = fixes[i].t_s;
    result->fixes[i].sigma_m = FixSigma(fixes[i], options);
    result->fixes[i].used = false;
  }
  std::size_t outliers = 0;
  result->bias.clear();
  const std::vector<bool> flags = OutlierFlags(prep, innovations, rejected, options);
  for (std::size_t k = 0; k < prep.used.size(); ++k) {
    const LocalFix& f = fixes[prep.used[k]];
    FixResidual& fr = result->fixes[prep.used[k]];
    fr.used = true;
    fr.east_m = f.east_m - state.positions[2 * pass.fix_nodes[k]];
    fr.north_m = f.north_m - state.positions[2 * pass.fix_nodes[k] + 1];
    fr.normalized = std::hypot(fr.east_m, fr.north_m) / fr.sigma_m;
    fr.rejected = rejected[k];
    fr.weight = fr.rejected || k >= weights.size() ? 0.0 : weights[k];
    fr.innovation = innovations[k];
    fr.outlier = flags[k];
    if (fr.outlier) ++outliers;
    if (fr.rejected) ++result->summary.rejected;
    result->bias.push_back({f.t_s, WrapPi(state.bias[k]), k < bias_sigma_rad.size() ? bias_sigma_rad[k] : kNaN});
  }
  result->summary.outliers = outliers;
  result->speed_model.m_mps_per_g = state.m();
  result->speed_model.c_mps = state.c_mps;
  result->speed_model.r2 = kNaN;
  if (speed_cov) {
    result->m_sigma_mps_per_g = state.m() * std::sqrt(std::max(0.0, (*speed_cov)(0, 0)));
    result->c_sigma_mps = std::sqrt(std::max(0.0, (*speed_cov)(1, 1)));
  }
}

void RecordSolverPass(const ceres::Solver::Summary& s, int pass, SmootherSummary* out) {
  if (pass == 0) out->initial_cost = s.initial_cost;
  out->final_cost = s.final_cost;
  out->iterations += static_cast<int>(s.iterations.size()) - 1;
  ++out->passes;
  out->linear_solver = ceres::LinearSolverTypeToString(s.linear_solver_type_used);
  out->sparse_backend = ceres::SparseLinearAlgebraLibraryTypeToString(s.sparse_linear_algebra_library_type);
  out->termination = std::string(ceres::TerminationTypeToString(s.termination_type)) + ": " + s.message;
  out->converged = s.termination_type == ceres::CONVERGENCE;
}

}  // namespace reckon::graph_internal
