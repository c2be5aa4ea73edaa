// The smoother's least-squares problem as plain data (nodes, odometry links, fixes, priors) and its Ceres solve.
// Both formulations fill the same ProblemSpec: the collapsed one with one node per fix and one link per segment, the
// per-epoch oracle with a node at every epoch boundary and one link per piece. Tests read the spec to build their
// own dense oracle.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <vector>

#include "graph/internal/chain_marginals.h"
#include "graph/internal/cost_arena.h"
#include "graph/internal/odometry.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// Odometry between two position nodes, rotated by one bias block (graph/internal/residuals.h OdometryResidual).
struct OdometryLink {
  std::size_t from = 0, to = 0, bias = 0;
  OdometrySums sums;          ///< a, b in the magnetic frame; q gives the whitening.
  Eigen::Matrix2d whitening;  ///< W with Wᵀ·W = q⁻¹.
};

struct FixObservation {
  std::size_t node = 0;       ///< Position node at the fix time.
  std::size_t fix_index = 0;  ///< Index into the caller's fixes.
  double east_m = 0.0, north_m = 0.0, sigma_m = 1.0;
  /// Error correlation with the previous observation in spec.fixes: this fix's expected error is
  /// rho·(σ/σ_previous) times that fix's error (a unit AR(1) scaled by each fix's σ); 0 = independent. With
  /// rho > 0 the residual is CorrelatedFixResidual on both nodes.
  double rho = 0.0;
};

struct SpeedObservation {
  std::size_t fix_index = 0;
  double vedba_g = 0.0, speed_mps = 0.0, sigma_mps = 1.0;
};

struct CourseObservation {
  std::size_t fix_index = 0;
  std::size_t bias = 0;
  double heading_rad = 0.0, course_rad = 0.0, sigma_rad = 1.0;
};

/// Random walk between two bias blocks with the 1-σ of their difference.
struct BiasWalk {
  std::size_t from = 0, to = 0;
  double sigma_rad = 1.0;
};

struct ProblemSpec {
  std::size_t num_nodes = 0;
  std::size_t num_biases = 0;
  std::vector<OdometryLink> links;
  std::vector<FixObservation> fixes;
  std::vector<SpeedObservation> speeds;
  std::vector<CourseObservation> courses;
  std::vector<BiasWalk> walks;
  double bias_prior_mean_rad = 0.0, bias_prior_sigma_rad = 1.0;  ///< On bias block 0.
  double log_m_mean = 0.0, log_m_sigma = 1.0;
  double c_mean_mps = 0.0, c_sigma_mps = 1.0;
  double typical_vedba_g = 0.0;           ///< Median moving VeDBA: the speed there is kept ≥ 0 ...
  double positive_speed_sigma_mps = 0.1;  ///< ... by a one-sided prior with this σ.
  RobustLoss loss = RobustLoss::kCauchy;
  double loss_scale = 3.0;  ///< In σ units of the whitened residual.
};

/// The unknowns: positions (east, north per node, metres), biases (radians), log m and c (m/s).
struct ProblemState {
  std::vector<double> positions;  ///< 2·num_nodes.
  std::vector<double> bias;       ///< num_biases.
  double log_m = 0.0;
  double c_mps = 0.0;
  double m() const;
};

/// W such that Wᵀ·W = q⁻¹ (q symmetric positive definite), for whitening a 2-vector.
Eigen::Matrix2d WhiteningOf(const Eigen::Matrix2d& q);

/// A Ceres problem and the cost functions it is made of, which it does not own (CostArena). Members are destroyed in
/// reverse order, the problem before the costs it refers to.
struct CeresProblem {
  CostArena costs;
  ceres::Problem problem{CostArena::ProblemOptions()};
};

/// Adds the parameter blocks of *state to problem, in the order the columns are numbered (InformationMatrix): the
/// nodes, the biases, log m, c.
void AddParameterBlocks(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem);

/// Adds every residual of spec to out->problem, its cost functions to out->costs, on the blocks of *state (which
/// must outlive the problem). `out` is empty.
void BuildCeresProblem(const ProblemSpec& spec, ProblemState* state, CeresProblem* out);

/// Solves in place with SPARSE_NORMAL_CHOLESKY on SuiteSparse, one Ceres thread (so that sums are done in one order),
/// to options.function_tolerance, or to options.screening_function_tolerance where screening (a pass before the
/// last: SmootherOptions).
ceres::Solver::Summary SolveProblem(const ProblemSpec& spec, ProblemState* state, const SmootherOptions& options,
                                    bool screening = false);
/// SolveProblem on a problem already built (BuildCeresProblem), which stays for InformationMatrix at the solution:
/// the passes build each pass's problem once (a year's 97,000 fixes take about 0.3 s to build and free).
ceres::Solver::Summary SolveBuiltProblem(ceres::Problem* problem, const SmootherOptions& options,
                                         bool screening = false);

/// The robust loss's weight ρ'(s) at a whitened squared norm s: 1 inside, falling outside.
double RobustWeight(RobustLoss loss, double scale, double squared_norm);

/// Gauss-Newton information H = JᵀJ at state, the robust loss applied as Ceres applies it. Columns: node 0 east,
/// north, node 1, ..., then the biases, then log m, c.
Eigen::SparseMatrix<double> InformationMatrix(const ProblemSpec& spec, const ProblemState& state);
/// The same of `problem`, built on *state by BuildCeresProblem from `spec`, at the state's present values: the
/// same bits as the form above, without building the problem again. The tests' oracle for ChainInformation.
Eigen::SparseMatrix<double> InformationMatrix(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem);

/// The same H of `problem` (built on `state` from `spec`) summed straight into the chain's blocks, as the passes use
/// it: each residual's Jacobian from Ceres with the loss applied (Problem::EvaluateResidualBlock), its products added
/// in the residuals' order, the order JᵀJ's sparse product adds them in, so the blocks are ReadChainBlocks' of
/// InformationMatrix bit for bit. Ceres' evaluation of the whole problem into a sparse matrix, and that product, took
/// 0.3 s a pass on a year of fixes, most of it setting the evaluation up. False where spec's biases are not one per
/// node, a residual couples nodes more than one apart, or a residual cannot be evaluated.
bool ChainInformation(const ProblemSpec& spec, const ProblemState& state, const ceres::Problem& problem,
                      ChainBlocks* blocks);

}  // namespace reckon::graph_internal
