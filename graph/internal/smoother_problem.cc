// Building and solving the smoother's Ceres problem from a ProblemSpec (graph/internal/smoother_problem.h).
#include "graph/internal/smoother_problem.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "graph/internal/residuals.h"

namespace reckon::graph_internal {

double ProblemState::m() const { return std::exp(log_m); }

Eigen::Matrix2d WhiteningOf(const Eigen::Matrix2d& q) {
  // q = L·Lᵀ, so W = L⁻¹ gives Wᵀ·W = L⁻ᵀ·L⁻¹ = q⁻¹.
  const Eigen::LLT<Eigen::Matrix2d> llt(q);
  const Eigen::Matrix2d l = llt.matrixL();
  return l.inverse();
}

namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

double RobustWeight(RobustLoss loss, double scale, double squared_norm) {
  const double a2 = scale * scale;
  switch (loss) {
    case RobustLoss::kHuber:
      return squared_norm <= a2 ? 1.0 : scale / std::sqrt(squared_norm);
    case RobustLoss::kCauchy:
      return 1.0 / (1.0 + squared_norm / a2);
    case RobustLoss::kNone:
      break;
  }
  return 1.0;
}

void AddParameterBlocks(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem) {
  double* pos = state->positions.data();
  double* bias = state->bias.data();
  for (std::size_t i = 0; i < spec.num_nodes; ++i) problem->AddParameterBlock(pos + 2 * i, 2);
  for (std::size_t i = 0; i < spec.num_biases; ++i) problem->AddParameterBlock(bias + i, 1);
  problem->AddParameterBlock(&state->log_m, 1);
  problem->AddParameterBlock(&state->c_mps, 1);
}

void BuildCeresProblem(const ProblemSpec& spec, ProblemState* state, CeresProblem* out) {
  ceres::Problem* problem = &out->problem;
  CostArena& costs = out->costs;
  // One robust loss for every residual that has one: one object a residual would cost about 80 bytes each, 23 MB on
  // a year of fixes. Made at its first use.
  ceres::LossFunction* shared_loss = nullptr;
  const auto loss = [&]() {
    if (!shared_loss) shared_loss = costs.Keep(MakeLoss(spec.loss, spec.loss_scale));
    return shared_loss;
  };
  double* pos = state->positions.data();
  double* bias = state->bias.data();
  AddParameterBlocks(spec, state, problem);
  costs.Reserve(spec.links.size() + spec.fixes.size() + spec.speeds.size() + spec.courses.size() + spec.walks.size() +
                4);

  for (const OdometryLink& l : spec.links) {
    // Five parameter blocks: Ceres' list form (its variadic form builds the same list).
    const std::vector<double*> blocks = {pos + 2 * l.from, pos + 2 * l.to, bias + l.bias, &state->log_m,
                                         &state->c_mps};
    problem->AddResidualBlock(
        costs.Make<OdometryResidual::Cost>(OdometryResidual(l.sums.a, l.sums.b, l.whitening)), nullptr, blocks);
  }
  for (std::size_t i = 0; i < spec.fixes.size(); ++i) {
    const FixObservation& f = spec.fixes[i];
    if (f.rho > 0.0 && i > 0) {
      const FixObservation& g = spec.fixes[i - 1];
      const FixPoint previous{g.east_m, g.north_m, g.sigma_m}, fix{f.east_m, f.north_m, f.sigma_m};
      problem->AddResidualBlock(costs.Make<CorrelatedFixResidual::Cost>(CorrelatedFixResidual(previous, fix, f.rho)),
                                loss(), pos + 2 * g.node, pos + 2 * f.node);
    } else {
      problem->AddResidualBlock(
          costs.Make<FixPositionResidual::Cost>(FixPositionResidual(f.east_m, f.north_m, f.sigma_m)), loss(),
          pos + 2 * f.node);
    }
  }
  for (const SpeedObservation& s : spec.speeds) {
    problem->AddResidualBlock(
        costs.Make<FixSpeedResidual::Cost>(FixSpeedResidual(s.vedba_g, s.speed_mps, s.sigma_mps)), loss(),
        &state->log_m, &state->c_mps);
  }
  for (const CourseObservation& c : spec.courses) {
    problem->AddResidualBlock(
        costs.Make<FixCourseResidual::Cost>(FixCourseResidual(c.heading_rad, c.course_rad, c.sigma_rad)), loss(),
        bias + c.bias);
  }
  for (const BiasWalk& w : spec.walks) {
    problem->AddResidualBlock(costs.Make<BiasWalkResidual::Cost>(BiasWalkResidual(w.sigma_rad)), nullptr,
                              bias + w.from, bias + w.to);
  }
  using Prior = ScalarPriorResidual;
  if (spec.num_biases > 0) {
    problem->AddResidualBlock(
        costs.Make<Prior::Cost>(Prior(spec.bias_prior_mean_rad, spec.bias_prior_sigma_rad, true)), nullptr, bias);
  }
  problem->AddResidualBlock(costs.Make<PositiveSpeedResidual::Cost>(
                                PositiveSpeedResidual(spec.typical_vedba_g, spec.positive_speed_sigma_mps)),
                            nullptr, &state->log_m, &state->c_mps);
  problem->AddResidualBlock(costs.Make<Prior::Cost>(Prior(spec.log_m_mean, spec.log_m_sigma, false)), nullptr,
                            &state->log_m);
  problem->AddResidualBlock(costs.Make<Prior::Cost>(Prior(spec.c_mean_mps, spec.c_sigma_mps, false)), nullptr,
                            &state->c_mps);
}

ceres::Solver::Summary SolveProblem(const ProblemSpec& spec, ProblemState* state, const SmootherOptions& options,
                                    bool screening) {
  CeresProblem built;
  BuildCeresProblem(spec, state, &built);
  return SolveBuiltProblem(&built.problem, options, screening);
}

ceres::Solver::Summary SolveBuiltProblem(ceres::Problem* problem, const SmootherOptions& options, bool screening) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = screening ? options.screening_function_tolerance : options.function_tolerance;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  // Ceres adds per-thread partial costs and gradients in arrival order; one thread keeps the bytes identical.
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  return summary;
}

Eigen::SparseMatrix<double> InformationMatrix(const ProblemSpec& spec, const ProblemState& state) {
  ProblemState copy = state;
  CeresProblem built;
  BuildCeresProblem(spec, &copy, &built);
  return InformationMatrix(spec, &copy, &built.problem);
}

Eigen::SparseMatrix<double> InformationMatrix(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem) {
  ceres::Problem::EvaluateOptions eo;
  for (std::size_t i = 0; i < spec.num_nodes; ++i) eo.parameter_blocks.push_back(state->positions.data() + 2 * i);
  for (std::size_t i = 0; i < spec.num_biases; ++i) eo.parameter_blocks.push_back(state->bias.data() + i);
  eo.parameter_blocks.push_back(&state->log_m);
  eo.parameter_blocks.push_back(&state->c_mps);
  eo.apply_loss_function = true;
  eo.num_threads = 1;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  problem->Evaluate(eo, &cost, nullptr, nullptr, &crs);
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> j(
      crs.num_rows, crs.num_cols, static_cast<int>(crs.values.size()), crs.rows.data(), crs.cols.data(),
      crs.values.data());
  const Eigen::SparseMatrix<double> jc = j;
  return jc.transpose() * jc;
}

namespace {

// Where one column of a residual's Jacobian falls in H: its node's block (east, north, bias: slots 0-2), or the
// speed model's (block -1, slots log m, c).
struct Column {
  long block = -1;
  int slot = 0;
};

// The columns of a parameter block of the problem BuildCeresProblem makes: 2 for a node, 1 for a bias or log m, c.
int ColumnsOf(const ProblemSpec& spec, const ProblemState& state, const double* values, Column* out) {
  const std::less<const double*> before;  // A total order over pointers into different arrays.
  const double* pos = state.positions.data();
  const double* bias = state.bias.data();
  const long n = static_cast<long>(spec.num_nodes);
  if (!before(values, pos) && before(values, pos + 2 * n)) {
    const long node = (values - pos) / 2;
    out[0] = {node, 0};
    out[1] = {node, 1};
    return 2;
  }
  if (!before(values, bias) && before(values, bias + n)) {
    out[0] = {values - bias, 2};
    return 1;
  }
  out[0] = {-1, values == &state.log_m ? 0 : 1};
  return 1;
}

// Adds one residual's products J(r, a)·J(r, b), rows in order, to the blocks they fall in (the upper triangle of the
// chain, both of each diagonal block's, the border's rows). False where two columns' nodes are more than one apart.
bool AddProducts(const Column* col, int num_columns, const double* jac, int num_residuals, ChainBlocks* h) {
  for (int a = 0; a < num_columns; ++a) {
    for (int b = 0; b < num_columns; ++b) {
      const Column ca = col[a], cb = col[b];
      double* entry = nullptr;
      if (ca.block >= 0 && cb.block == ca.block) {
        entry = &h->diag[ca.block](ca.slot, cb.slot);
      } else if (ca.block >= 0 && cb.block == ca.block + 1) {
        entry = &h->upper[ca.block](ca.slot, cb.slot);
      } else if (ca.block >= 0 && cb.block < 0) {
        entry = &h->border[ca.block](ca.slot, cb.slot);
      } else if (ca.block < 0 && cb.block < 0) {
        entry = &h->corner(ca.slot, cb.slot);
      } else if (ca.block >= 0 && cb.block >= 0 && ca.block != cb.block + 1) {
        for (int r = 0; r < num_residuals; ++r) {
          if (jac[r * num_columns + a] * jac[r * num_columns + b] != 0.0) return false;
        }
      }
      // Otherwise the lower triangle or the border's transpose: the blocks hold the other half.
      if (!entry) continue;
      for (int r = 0; r < num_residuals; ++r) *entry += jac[r * num_columns + a] * jac[r * num_columns + b];
    }
  }
  return true;
}

}  // namespace

bool ChainInformation(const ProblemSpec& spec, const ProblemState& state, const ceres::Problem& problem,
                      ChainBlocks* blocks) {
  // The largest residual BuildCeresProblem adds: 2 rows, 5 blocks of at most 2 (the odometry's nodes, bias, log m, c).
  constexpr int kMaxRows = 2, kMaxBlocks = 5, kMaxColumns = 2 * kMaxBlocks;
  const std::size_t n = spec.num_nodes;
  if (n == 0 || spec.num_biases != n) return false;
  blocks->Clear(n);
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::vector<double*> parameters;
  double residuals[kMaxRows];
  double block_jacobians[kMaxBlocks][kMaxRows * 2];
  double jac[kMaxRows * kMaxColumns];
  Column columns[kMaxColumns];
  for (const ceres::ResidualBlockId id : ids) {
    problem.GetParameterBlocksForResidualBlock(id, &parameters);
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
    const int rows = cost->num_residuals();
    const std::vector<int32_t>& sizes = cost->parameter_block_sizes();
    if (rows > kMaxRows || parameters.size() > static_cast<std::size_t>(kMaxBlocks)) return false;
    double* jacobians[kMaxBlocks];
    int num_columns = 0;
    for (std::size_t p = 0; p < parameters.size(); ++p) {
      if (sizes[p] > 2) return false;
      jacobians[p] = block_jacobians[p];
      num_columns += ColumnsOf(spec, state, parameters[p], columns + num_columns);
    }
    double cost_value = 0.0;
    if (!problem.EvaluateResidualBlock(id, true, &cost_value, residuals, jacobians)) return false;
    // One row-major Jacobian over the residual's columns, in its parameter blocks' order.
    for (int r = 0, c0 = 0; r < rows; ++r, c0 = 0) {
      for (std::size_t p = 0; p < parameters.size(); ++p) {
        for (int c = 0; c < sizes[p]; ++c) jac[r * num_columns + c0 + c] = block_jacobians[p][r * sizes[p] + c];
        c0 += sizes[p];
      }
    }
    if (!AddProducts(columns, num_columns, jac, rows, blocks)) return false;
  }
  return true;
}

}  // namespace reckon::graph_internal
