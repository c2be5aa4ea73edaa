// The collapsed least-squares problem on a tiny trial against an independent dense solve: the test writes the
// residuals again in plain Eigen, differentiates them by central differences and runs Gauss-Newton on the dense
// normal equations. Also the selected inversion of the information matrix against a dense inverse.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "graph/internal/chain_marginals.h"
#include "graph/internal/context.h"
#include "graph/internal/fix_blocks.h"
#include "graph/internal/outlier_tests.h"
#include "graph/internal/preparation.h"
#include "graph/internal/smoother_problem.h"
#include "sim/synthetic.h"
#include "tests/graph/problem_test_support.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

// Both solvers converge to machine-level gradients; states agree far below these.
constexpr double kStateTolerance = 1e-6;
constexpr double kInformationTolerance = 1e-5;  // Relative, central differences of the residuals.
constexpr double kCovarianceTolerance = 1e-9;   // Relative, exact algebra in double.

// The unknowns in one vector: positions (2 per node), biases, log m, c.
Eigen::VectorXd Pack(const ProblemState& s) {
  Eigen::VectorXd x(s.positions.size() + s.bias.size() + 2);
  std::size_t i = 0;
  for (double v : s.positions) x(i++) = v;
  for (double v : s.bias) x(i++) = v;
  x(i++) = s.log_m;
  x(i++) = s.c_mps;
  return x;
}

// The residual vector written from the spec's definition (docs/smoother.md), independently of graph/internal/residuals.h.
Eigen::VectorXd Residuals(const ProblemSpec& spec, const Eigen::VectorXd& x) {
  const std::size_t nb = 2 * spec.num_nodes;
  const double log_m = x(nb + spec.num_biases), c = x(nb + spec.num_biases + 1);
  std::vector<double> r;
  for (const OdometryLink& l : spec.links) {
    const Eigen::Vector2d d = x.segment<2>(2 * l.to) - x.segment<2>(2 * l.from);
    const double b = x(nb + l.bias);
    // Rotate the observed move back by the bias (counter-clockwise by b in east/north).
    const Eigen::Vector2d back(std::cos(b) * d.x() - std::sin(b) * d.y(), std::sin(b) * d.x() + std::cos(b) * d.y());
    const Eigen::Vector2d e = l.whitening * (back - (std::exp(log_m) * l.sums.a + c * l.sums.b));
    r.push_back(e.x());
    r.push_back(e.y());
  }
  // Fixes: each run of correlated fixes (rho > 0 links a fix to the one before) has per-axis error covariance
  // Σ_jk = σ_j·σ_k·Π rho over the links between them (a first-order Gauss–Markov error), built here from that
  // definition and whitened with Σ's Cholesky factor rather than by the pairwise formula of graph/internal/residuals.h.
  for (std::size_t start = 0; start < spec.fixes.size();) {
    std::size_t end = start + 1;
    while (end < spec.fixes.size() && spec.fixes[end].rho > 0.0) ++end;
    const Eigen::Index n = static_cast<Eigen::Index>(end - start);
    Eigen::MatrixXd cov(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      double corr = 1.0;
      for (Eigen::Index k = j; k < n; ++k) {
        if (k > j) corr *= spec.fixes[start + k].rho;
        cov(j, k) = cov(k, j) = corr * spec.fixes[start + j].sigma_m * spec.fixes[start + k].sigma_m;
      }
    }
    const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(cov).matrixL();
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::VectorXd e(n);
      for (Eigen::Index j = 0; j < n; ++j) {
        const FixObservation& f = spec.fixes[start + j];
        e(j) = x(2 * f.node + axis) - (axis == 0 ? f.east_m : f.north_m);
      }
      const Eigen::VectorXd w = l.triangularView<Eigen::Lower>().solve(e);
      for (Eigen::Index j = 0; j < n; ++j) r.push_back(w(j));
    }
    start = end;
  }
  for (const BiasWalk& w : spec.walks) r.push_back((x(nb + w.to) - x(nb + w.from)) / w.sigma_rad);
  r.push_back(WrapPi(x(nb) - spec.bias_prior_mean_rad) / spec.bias_prior_sigma_rad);
  r.push_back(std::min(0.0, std::exp(log_m) * spec.typical_vedba_g + c) / spec.positive_speed_sigma_mps);
  r.push_back((log_m - spec.log_m_mean) / spec.log_m_sigma);
  r.push_back((c - spec.c_mean_mps) / spec.c_sigma_mps);
  return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

Eigen::MatrixXd NumericJacobian(const ProblemSpec& spec, const Eigen::VectorXd& x) {
  const Eigen::VectorXd r0 = Residuals(spec, x);
  Eigen::MatrixXd j(r0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * (1.0 + std::abs(x(i)));
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    j.col(i) = (Residuals(spec, xp) - Residuals(spec, xm)) / (2.0 * h);
  }
  return j;
}

// Four fixes over 10 minutes, built with the smoother's own stages, plain least squares (no robust loss, no module
// speed or course), so that the normal equations are exactly Gauss-Newton's.
TinyProblem MakeTiny() {
  sim::SyntheticOptions so;
  so.epochs = 300;
  so.fix_interval_s = 170.0;
  so.seed = 3;
  SmootherOptions options;
  options.robust_loss = RobustLoss::kNone;
  return MakeProblemOf(sim::MakeTrial(so), options);
}

TEST(Problem, CeresSolutionMatchesDenseGaussNewton) {
  TinyProblem t = MakeTiny();
  ASSERT_EQ(t.spec.num_nodes, 4u);
  ASSERT_TRUE(t.spec.speeds.empty());
  // Fixes 170 s apart with the default 120 s error correlation: the correlated fix residuals are exercised too.
  ASSERT_NEAR(t.spec.fixes[1].rho, std::exp(-170.0 / SmootherOptions{}.fix_error_correlation_s), 1e-12);
  Eigen::VectorXd x = Pack(t.state);
  for (int it = 0; it < 50; ++it) {
    const Eigen::MatrixXd j = NumericJacobian(t.spec, x);
    const Eigen::VectorXd r = Residuals(t.spec, x);
    const Eigen::VectorXd step = (j.transpose() * j).ldlt().solve(-j.transpose() * r);
    x += step;
    if (step.norm() < 1e-12) break;
  }
  ProblemState solved = t.state;
  SmootherOptions options;
  // Solved to a relative cost change of 1e-12, tighter than the default's 1e-9 (which leaves the state about 1e-5
  // from the optimum here): this compares Ceres' problem with the dense one, not the stopping rule.
  options.function_tolerance = 1e-12;
  const ceres::Solver::Summary summary = SolveProblem(t.spec, &solved, options);
  EXPECT_EQ(summary.termination_type, ceres::CONVERGENCE);
  EXPECT_EQ(summary.linear_solver_type_used, ceres::SPARSE_NORMAL_CHOLESKY);
  const Eigen::VectorXd y = Pack(solved);
  for (Eigen::Index i = 0; i < x.size(); ++i) EXPECT_NEAR(y(i), x(i), kStateTolerance * (1.0 + std::abs(x(i))));
  // Same cost (Ceres reports ½·Σr²).
  EXPECT_NEAR(summary.final_cost, 0.5 * Residuals(t.spec, x).squaredNorm(), 1e-9 * (1.0 + summary.final_cost));
}

TEST(Problem, FixErrorCorrelationFollowsTheGapAndARejectedFixEndsTheRun) {
  sim::SyntheticOptions so;
  so.epochs = 300;
  so.fix_interval_s = 50.0;
  const sim::SyntheticTrial trial = sim::MakeTrial(so);
  SmootherOptions options;
  const Preparation prep = PrepareProblem(trial.epochs, trial.fixes, options, nullptr, 1);
  const std::size_t k = prep.used.size();
  ASSERT_GE(k, 5u);
  std::vector<std::size_t> nodes(k);
  for (std::size_t i = 0; i < k; ++i) nodes[i] = i;
  std::vector<bool> rejected(k, false);
  rejected[2] = true;
  ProblemSpec spec;
  AddObservations(SmootherContext{trial.epochs, trial.fixes, options, prep}, nodes, rejected, &spec);
  ASSERT_EQ(spec.fixes.size(), k - 1);
  const double rho = std::exp(-50.0 / options.fix_error_correlation_s);
  EXPECT_EQ(spec.fixes[0].rho, 0.0);      // The first fix starts a run.
  EXPECT_NEAR(spec.fixes[1].rho, rho, 1e-12);
  EXPECT_EQ(spec.fixes[2].node, 3u);      // Fix 2 is rejected: fix 3 follows fix 1 ...
  EXPECT_EQ(spec.fixes[2].rho, 0.0);      // ... and starts a new run rather than linking nodes two apart.
  EXPECT_NEAR(spec.fixes[3].rho, rho, 1e-12);
  options.correlate_fix_errors = false;
  ProblemSpec independent;
  AddObservations(SmootherContext{trial.epochs, trial.fixes, options, prep}, nodes, rejected, &independent);
  for (const FixObservation& f : independent.fixes) EXPECT_EQ(f.rho, 0.0);
}

// The passes build each pass's problem once, solve it and evaluate it at the solution: the solution and the
// information matrix must be the bits of a problem built afresh for each (SolveProblem, then InformationMatrix on
// a copy), the form the oracle tests above check against dense Gauss-Newton.
TEST(Problem, AProblemBuiltOnceSolvesAndEvaluatesAsProblemsBuiltAfresh) {
  TinyProblem t = MakeTiny();
  SmootherOptions options;
  ProblemState afresh = t.state;
  const ceres::Solver::Summary s1 = SolveProblem(t.spec, &afresh, options);
  const Eigen::MatrixXd h_afresh = Eigen::MatrixXd(InformationMatrix(t.spec, afresh));

  ProblemState once = t.state;
  CeresProblem built;
  ceres::Problem& problem = built.problem;
  BuildCeresProblem(t.spec, &once, &built);
  const ceres::Solver::Summary s2 = SolveBuiltProblem(&problem, options);
  const Eigen::MatrixXd h_once = Eigen::MatrixXd(InformationMatrix(t.spec, &once, &problem));

  EXPECT_EQ(s1.iterations.size(), s2.iterations.size());
  const Eigen::VectorXd x1 = Pack(afresh), x2 = Pack(once);
  ASSERT_EQ(x1.size(), x2.size());
  for (Eigen::Index i = 0; i < x1.size(); ++i) EXPECT_EQ(x1(i), x2(i)) << i;
  ASSERT_EQ(h_once.rows(), h_afresh.rows());
  ASSERT_EQ(h_once.cols(), h_afresh.cols());
  EXPECT_TRUE(h_once == h_afresh);
  EXPECT_GT(h_once.norm(), 0.0);
}

// The chain's node, next and next-but-one 3×3 blocks against a dense inverse; col(block, slot) is the dense column.
template <typename Col>
void ExpectChainBlocksMatch(const ChainMarginals& m, const Eigen::MatrixXd& cov, std::size_t n, Col col) {
  const double scale = cov.norm();
  for (std::size_t b = 0; b < n; ++b) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m.node[b](r, c), cov(col(b, r), col(b, c)), kCovarianceTolerance * scale);
        if (b + 1 < n) {
          EXPECT_NEAR(m.next[b](r, c), cov(col(b, r), col(b + 1, c)), kCovarianceTolerance * scale);
        }
        if (b + 2 < n) {
          EXPECT_NEAR(m.next2[b](r, c), cov(col(b, r), col(b + 2, c)), kCovarianceTolerance * scale);
        }
      }
    }
  }
}

TEST(Problem, InformationMatrixAndChainMarginalsMatchDenseInverse) {
  TinyProblem t = MakeTiny();
  SmootherOptions options;
  SolveProblem(t.spec, &t.state, options);
  const Eigen::MatrixXd j = NumericJacobian(t.spec, Pack(t.state));
  const Eigen::MatrixXd h_dense = j.transpose() * j;
  const Eigen::MatrixXd h = Eigen::MatrixXd(InformationMatrix(t.spec, t.state));
  ASSERT_EQ(h.rows(), h_dense.rows());
  EXPECT_LT((h - h_dense).norm(), kInformationTolerance * h_dense.norm());

  const std::size_t n = t.spec.num_nodes;
  ChainMarginals m;
  ASSERT_TRUE(ComputeChainMarginals(InformationMatrix(t.spec, t.state), n, &m));
  const Eigen::MatrixXd cov = h.inverse();
  const auto idx = [n](std::size_t node, int slot) { return slot < 2 ? 2 * node + slot : 2 * n + node; };
  const double scale = cov.norm();
  ExpectChainBlocksMatch(m, cov, n, idx);
  for (std::size_t a = 0; a < n; ++a) {
    for (int r = 0; r < 3; ++r) {
      for (int g = 0; g < 2; ++g) {
        EXPECT_NEAR(m.global[a](r, g), cov(idx(a, r), 3 * n + g), kCovarianceTolerance * scale);
      }
    }
  }
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      EXPECT_NEAR(m.speed_model(r, c), cov(3 * n + r, 3 * n + c), kCovarianceTolerance * scale);
    }
  }
}

// Gauss-Newton on the test's own residuals (Residuals() above) from x; returns the solution.
Eigen::VectorXd DenseSolve(const ProblemSpec& spec, Eigen::VectorXd x) {
  for (int it = 0; it < 50; ++it) {
    const Eigen::MatrixXd j = NumericJacobian(spec, x);
    const Eigen::VectorXd step = (j.transpose() * j).ldlt().solve(-j.transpose() * Residuals(spec, x));
    x += step;
    if (step.norm() < 1e-12) break;
  }
  return x;
}

// A fix predicted from a solution y (covariance cy) of a problem it is not in: its node plus σ·E[ε | ε_prev, ε_next],
// the conditional mean of a stationary AR(1) with correlations ra (previous → this) and rb (this → next), found by
// plain Gaussian conditioning on the 3×3 correlation matrix; against the fix, normalised by the prediction's
// covariance plus σ² times the conditional variance. Nodes: fix k on node k. σ units.
struct ObsAt {
  std::size_t node;
  double east_m, north_m, sigma_m;
};
// The fixes either side of the one left out (nullptr: none) and their error correlations with it.
struct Neighbours {
  const ObsAt* prev = nullptr;
  const ObsAt* next = nullptr;
  double ra = 0.0, rb = 0.0;
};
double ExactLeaveOneOut(const Neighbours& around, const ObsAt& self, const Eigen::VectorXd& y,
                        const Eigen::MatrixXd& cy) {
  const ObsAt* prev = around.prev;
  const ObsAt* next = around.next;
  const double ra = prev ? around.ra : 0.0;
  const double rb = next ? around.rb : 0.0;
  Eigen::Matrix3d corr;  // (ε_prev, ε, ε_next)
  corr << 1.0, ra, ra * rb, ra, 1.0, rb, ra * rb, rb, 1.0;
  const Eigen::RowVector2d cross(corr(1, 0), corr(1, 2));
  Eigen::Matrix2d others;
  others << corr(0, 0), corr(0, 2), corr(2, 0), corr(2, 2);
  const Eigen::RowVector2d coeff = cross * others.inverse();  // (α, β)
  const double var = 1.0 - coeff.dot(cross);
  const double s = self.sigma_m;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2, y.size());
  Eigen::Vector2d pred = y.segment<2>(2 * self.node);
  g.block<2, 2>(0, 2 * self.node) = Eigen::Matrix2d::Identity();
  const auto add = [&](const ObsAt* o, double k) {
    if (!o || k == 0.0) return;
    const double c = s * k / o->sigma_m;
    pred += c * (Eigen::Vector2d(o->east_m, o->north_m) - y.segment<2>(2 * o->node));
    g.block<2, 2>(0, 2 * o->node) = -c * Eigen::Matrix2d::Identity();
  };
  add(prev, coeff(0));
  add(next, coeff(1));
  const Eigen::Vector2d d = Eigen::Vector2d(self.east_m, self.north_m) - pred;
  const Eigen::Matrix2d c = g * cy * g.transpose() + s * s * var * Eigen::Matrix2d::Identity();
  return std::sqrt(d.dot(c.ldlt().solve(d)));
}

// The same for fix k of spec (all fixes in it, fix k on node k), from a solution of the problem without it.
double ExactLeaveOneOut(const ProblemSpec& spec, std::size_t k, const Eigen::VectorXd& y, const Eigen::MatrixXd& cy) {
  const auto at = [&](std::size_t j) {
    const FixObservation& f = spec.fixes[j];
    return ObsAt{f.node, f.east_m, f.north_m, f.sigma_m};
  };
  const ObsAt self = at(k);
  const double ra = spec.fixes[k].rho, rb = k + 1 < spec.fixes.size() ? spec.fixes[k + 1].rho : 0.0;
  const ObsAt prev = k > 0 ? at(k - 1) : self, next = k + 1 < spec.fixes.size() ? at(k + 1) : self;
  return ExactLeaveOneOut({ra > 0.0 ? &prev : nullptr, rb > 0.0 ? &next : nullptr, ra, rb}, self, y, cy);
}

// Gauss-Newton covariance of the dense problem at x, and the view of it the smoother builds (fix k on node k).
Eigen::MatrixXd DenseCovariance(const ProblemSpec& spec, const Eigen::VectorXd& x) {
  const Eigen::MatrixXd j = NumericJacobian(spec, x);
  return (j.transpose() * j).inverse();
}
FixNodeView DenseView(const Eigen::VectorXd& x, const Eigen::MatrixXd& cov, std::size_t n) {
  FixNodeView view;
  for (std::size_t a = 0; a < n; ++a) {
    view.position.emplace_back(x(2 * a), x(2 * a + 1));
    view.covariance.push_back(cov.block<2, 2>(2 * a, 2 * a));
    if (a + 1 < n) view.cross_next.push_back(cov.block<2, 2>(2 * a, 2 * a + 2));
    if (a + 2 < n) view.cross_next2.push_back(cov.block<2, 2>(2 * a, 2 * a + 4));
  }
  return view;
}

TEST(Problem, LeaveOneOutInnovationsMatchSolvingWithoutTheFix) {
  // Every fix of the tiny problem (correlated errors, ρ = 0.24) is left out in turn and the dense problem solved
  // again without it: its AR(1) run is bridged (the next fix's correlation becomes the product across the gap, which
  // is the exact marginal of the remaining fixes' errors). The fix is then predicted from that solution, its node
  // plus the error its neighbours' errors imply, and normalised by the covariance of the prediction. FixInnovations
  // does the same from the full solution by downdating the local posterior. Linearised at the full solution (one
  // Gauss-Newton step without the fix, its Jacobian there) the two are the same algebra done two ways and agree to
  // rounding; solved to convergence they differ by the problem's non-linearity (bias, log m) over the change, which
  // with only four fixes reaches about 1 %.
  constexpr double kLinearisedTolerance = 1e-6;  // Relative; central differences in the Jacobian.
  constexpr double kNonLinearTolerance = 0.03;
  TinyProblem t = MakeTiny();
  const ProblemSpec& spec = t.spec;
  const std::size_t n = spec.num_nodes;
  const Eigen::VectorXd x = DenseSolve(spec, Pack(t.state));
  // The view the smoother builds, from the dense inverse at the full solution.
  const FixNodeView view = DenseView(x, DenseCovariance(spec, x), n);
  const sim::SyntheticTrial& trial = t.trial;
  const SmootherOptions& plain = t.options;  // No robust loss.
  const Preparation& prep = t.prep;
  ASSERT_EQ(prep.used.size(), n);
  const SmootherContext ctx{trial.epochs, trial.fixes, plain, prep};
  const std::vector<double> weights = FixBlockWeights(prep, spec, view.position);
  for (double w : weights) EXPECT_EQ(w, 1.0);  // No robust loss.
  const std::vector<double> z = FixInnovations(ctx, spec, view, weights);

  for (std::size_t k = 0; k < n; ++k) {
    SCOPED_TRACE(k);
    ProblemSpec without = spec;
    without.fixes.erase(without.fixes.begin() + static_cast<long>(k));
    const double ra = spec.fixes[k].rho, rb = k + 1 < n ? spec.fixes[k + 1].rho : 0.0;
    if (k + 1 < n) without.fixes[k].rho = ra * rb;  // Bridge the run across the gap (0 if it started at k).
    const Eigen::MatrixXd jx = NumericJacobian(without, x);
    const Eigen::VectorXd y_lin = x + (jx.transpose() * jx).ldlt().solve(-jx.transpose() * Residuals(without, x));
    EXPECT_NEAR(z[k], ExactLeaveOneOut(spec, k, y_lin, (jx.transpose() * jx).inverse()),
                kLinearisedTolerance * z[k]);
    const Eigen::VectorXd y = DenseSolve(without, x);
    EXPECT_NEAR(z[k], ExactLeaveOneOut(spec, k, y, DenseCovariance(without, y)), kNonLinearTolerance * z[k]);
  }

  // A rejected fix is not in the problem: it is tested against that problem's own solution, predicted through the
  // AR(1) bridge from its neighbours in it (exact, nothing to downdate).
  const std::size_t r = 1;
  std::vector<std::size_t> nodes(n);
  for (std::size_t i = 0; i < n; ++i) nodes[i] = i;
  std::vector<bool> rejected(n, false);
  rejected[r] = true;
  ProblemSpec rspec;
  rspec.num_nodes = n;
  rspec.links = spec.links;
  AddObservations(ctx, nodes, rejected, &rspec);
  const Eigen::VectorXd yr = DenseSolve(rspec, x);
  const Eigen::MatrixXd cr = DenseCovariance(rspec, yr);
  const FixNodeView rview = DenseView(yr, cr, n);
  const std::vector<double> rw = FixBlockWeights(prep, rspec, rview.position);
  EXPECT_EQ(rw[r], 0.0);
  const std::vector<double> zr = FixInnovations(ctx, rspec, rview, rw);
  const auto obs = [&](std::size_t fix) {
    const LocalFix& f = trial.fixes[prep.used[fix]];
    return ObsAt{fix, f.east_m, f.north_m, FixSigma(f, plain)};
  };
  const ObsAt prev = obs(r - 1), self = obs(r), next = obs(r + 1);
  const Neighbours around{&prev, &next, FixErrorCorrelation(prep, r, plain), FixErrorCorrelation(prep, r + 1, plain)};
  const double z_rejected = ExactLeaveOneOut(around, self, yr, cr);
  EXPECT_NEAR(zr[r], z_rejected, kLinearisedTolerance * z_rejected);
}

TEST(Problem, FixErrorCorrelationUsesTheGapBeforeTheFix) {
  Preparation prep;
  prep.fix_times_s = {0.0, 10.0, 40.0, 1000.0};  // Gaps 10, 30 and 960 s.
  SmootherOptions options;
  const double tau = options.fix_error_correlation_s;
  EXPECT_EQ(FixErrorCorrelation(prep, 0, options), 0.0);  // The first fix has none before it.
  EXPECT_NEAR(FixErrorCorrelation(prep, 1, options), std::exp(-10.0 / tau), 1e-15);
  EXPECT_NEAR(FixErrorCorrelation(prep, 2, options), std::exp(-30.0 / tau), 1e-15);
  EXPECT_EQ(FixErrorCorrelation(prep, 3, options), 0.0);  // exp(−960/120) = 3.4e-4, below the 1e-3 cut.
  options.correlate_fix_errors = false;
  EXPECT_EQ(FixErrorCorrelation(prep, 1, options), 0.0);
}

TEST(ChainMarginals, RandomChainWithBorderAgainstDenseInverse) {
  // A random symmetric positive definite block-tridiagonal matrix (3×3 blocks) with a 2-column border.
  sim::SyntheticRng rng(5);
  constexpr std::size_t n = 9;
  const int dim = static_cast<int>(3 * n + 2);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(4 * dim, dim);
  int row = 0;
  // Each "residual" touches two neighbouring blocks and the border, like a segment.
  const auto col = [](std::size_t b, int s) { return static_cast<int>(s < 2 ? 2 * b + s : 2 * n + b); };
  for (std::size_t b = 0; b < n; ++b) {
    for (int rep = 0; rep < 3; ++rep, ++row) {
      for (int s = 0; s < 3; ++s) {
        j(row, col(b, s)) = rng.Normal();
        if (b + 1 < n) j(row, col(b + 1, s)) = rng.Normal();
      }
      j(row, 3 * n) = rng.Normal();
      j(row, 3 * n + 1) = rng.Normal();
    }
  }
  for (int i = 0; i < dim; ++i, ++row) j(row, i) = 0.1;  // Keeps it definite.
  const Eigen::MatrixXd h = j.topRows(row).transpose() * j.topRows(row);
  ChainMarginals m;
  ASSERT_TRUE(ComputeChainMarginals(h.sparseView(), n, &m));
  const Eigen::MatrixXd cov = h.inverse();
  ExpectChainBlocksMatch(m, cov, n, col);
  // An entry two blocks away breaks the chain: refused, not silently wrong.
  Eigen::MatrixXd bad = h;
  bad(col(0, 0), col(2, 0)) = bad(col(2, 0), col(0, 0)) = 0.5;
  EXPECT_FALSE(ComputeChainMarginals(bad.sparseView(), n, &m));
}

}  // namespace
}  // namespace reckon
