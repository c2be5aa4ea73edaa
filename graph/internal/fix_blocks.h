// Fix blocks: the fixes (and the module's speed and course at them), the bias walk and the priors added to a
// problem whose odometry links a formulation has laid out, and each fix's whitened block read back from the problem
// (its robust weight, and the factor the outlier tests take out of the posterior).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "graph/internal/context.h"
#include "graph/internal/preparation.h"
#include "graph/internal/smoother_problem.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// The error correlation between used fixes k − 1 and k, exp(−Δt/fix_error_correlation_s) (0 for k = 0, with
/// correlate_fix_errors off, or below 10⁻³).
double FixErrorCorrelation(const Preparation& prep, std::size_t k, const SmootherOptions& options);

/// Adds fix, speed, course, bias-walk and prior residuals; fix k (of prep.used) sits on node fix_nodes[k] and owns
/// bias block k. A rejected fix adds no fix, speed or course residual.
void AddObservations(const SmootherContext& ctx, const std::vector<std::size_t>& fix_nodes,
                     const std::vector<bool>& rejected, ProblemSpec* spec);

/// What fix k's residual blocks look like in the problem: its observation in spec (npos when rejected) and the AR(1)
/// correlations linking it to the previous and the next used fix (0 where the run starts or ends there).
struct FixLinks {
  std::size_t obs = static_cast<std::size_t>(-1);
  double rho_prev = 0.0, rho_next = 0.0;
};

/// FixLinks of every used fix (index k = the k-th used fix).
std::vector<FixLinks> LinksOf(const Preparation& prep, const ProblemSpec& spec);

/// One whitened linear fix factor r = Σ_i coeff_i·x_{node_i} − b per axis, on up to two fix nodes (indices k).
struct FixFactor {
  std::size_t node[2] = {0, 0};
  double coeff[2] = {0.0, 0.0};
  int n = 0;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

/// Fix k's whitened block as BuildCeresProblem adds it (graph/internal/residuals.h): plain (p − f)/σ, or paired with
/// fix k_prev at correlation rho. Built from the spec's observations (fix k must be in the problem, and k_prev too if
/// rho > 0).
FixFactor FixBlock(const ProblemSpec& spec, const std::vector<FixLinks>& links, std::size_t k_prev, std::size_t k,
                   double rho);

/// The factor's residual at fix-node positions `position` (index k).
Eigen::Vector2d FactorResidual(const FixFactor& f, const std::vector<Eigen::Vector2d>& position);

/// The robust loss's weight on each used fix's residual block as Ceres sees it (the pair-whitened residual when the
/// fix's error is correlated with the previous fix's), at fix-node positions `position`; 0 for a fix not in spec
/// (rejected). Index k = the k-th used fix.
std::vector<double> FixBlockWeights(const Preparation& prep, const ProblemSpec& spec,
                                    const std::vector<Eigen::Vector2d>& position);

}  // namespace reckon::graph_internal
