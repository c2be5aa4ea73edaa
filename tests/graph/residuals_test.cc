// Every smoother residual: zero at the true state, and its automatic Jacobian against central differences.
#include "graph/internal/residuals.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <memory>
#include <vector>

#include "graph/internal/odometry.h"
#include "graph/internal/recovery.h"
#include "graph/internal/smoother_problem.h"
#include "sim/synthetic.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

// Residuals at the true state are exact up to rounding of O(1) quantities.
constexpr double kZeroTolerance = 1e-12;
// Central differences with Ceres' default relative step (1e-6) are good to ~1e-9 on these smooth functions; allow
// a margin for the exp() in log m.
constexpr double kJacobianTolerance = 1e-7;

// Compares the Jacobians of an autodiff cost function and a central-difference one at the given parameters.
void ExpectJacobiansAgree(ceres::CostFunction* analytic, ceres::CostFunction* numeric,
                          const std::vector<double*>& params) {
  std::unique_ptr<ceres::CostFunction> a(analytic), n(numeric);
  const int nr = a->num_residuals();
  ASSERT_EQ(nr, n->num_residuals());
  const auto& sizes = a->parameter_block_sizes();
  std::vector<std::vector<double>> ja(sizes.size()), jn(sizes.size());
  std::vector<double*> pa, pn;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    ja[i].resize(nr * sizes[i]);
    jn[i].resize(nr * sizes[i]);
    pa.push_back(ja[i].data());
    pn.push_back(jn[i].data());
  }
  std::vector<double> ra(nr), rn(nr);
  ASSERT_TRUE(a->Evaluate(params.data(), ra.data(), pa.data()));
  ASSERT_TRUE(n->Evaluate(params.data(), rn.data(), pn.data()));
  for (int r = 0; r < nr; ++r) EXPECT_NEAR(ra[r], rn[r], kZeroTolerance * (1.0 + std::abs(ra[r])));
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    for (std::size_t j = 0; j < ja[i].size(); ++j) {
      EXPECT_NEAR(ja[i][j], jn[i][j], kJacobianTolerance * (1.0 + std::abs(ja[i][j])))
          << "block " << i << " entry " << j;
    }
  }
}

double ResidualNorm(ceres::CostFunction* f, const std::vector<double*>& params) {
  std::unique_ptr<ceres::CostFunction> cf(f);
  std::vector<double> r(cf->num_residuals());
  EXPECT_TRUE(cf->Evaluate(params.data(), r.data(), nullptr));
  double s = 0.0;
  for (double x : r) s += x * x;
  return std::sqrt(s);
}

TEST(OdometryResidual, ZeroAtTrueStateAndJacobian) {
  // A segment of three epochs; the end position is built by rotating each epoch's move by the bias, epoch by epoch
  // (not through the collapsed sums), so the zero residual checks the collapsing identity u(φ + b) = R(b)·u(φ).
  const double m = 4.3, c = 0.35, bias = 0.7;
  const std::vector<double> vedba = {0.2, 0.45, 0.31}, heading = {0.3, 2.9, 5.1};
  const double dt = 2.0;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double p0[2] = {10.0, -4.0}, p1[2] = {10.0, -4.0};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d u(std::sin(heading[i]), std::cos(heading[i]));
    a += vedba[i] * dt * u;
    b += dt * u;
    const double v = m * vedba[i] + c;
    p1[0] += v * dt * std::sin(heading[i] + bias);
    p1[1] += v * dt * std::cos(heading[i] + bias);
  }
  Eigen::Matrix2d q;
  q << 2.0, 0.3, 0.3, 1.0;
  const Eigen::Matrix2d w = WhiteningOf(q);
  double bias_p = bias, log_m = std::log(m), c_p = c;
  const std::vector<double*> params = {p0, p1, &bias_p, &log_m, &c_p};
  EXPECT_LT(ResidualNorm(OdometryResidual::Create(a, b, w), params), kZeroTolerance * 100.0);
  // Away from the truth.
  double p1b[2] = {p1[0] + 3.0, p1[1] - 1.0}, bias_b = bias + 0.4, log_mb = log_m - 0.2, c_b = c + 0.1;
  const std::vector<double*> off = {p0, p1b, &bias_b, &log_mb, &c_b};
  ExpectJacobiansAgree(OdometryResidual::Create(a, b, w),
                       new ceres::NumericDiffCostFunction<OdometryResidual, ceres::CENTRAL, 2, 2, 2, 1, 1, 1>(
                           new OdometryResidual(a, b, w)),
                       off);
}

TEST(OdometryResidual, WhiteningGivesInverseCovariance) {
  Eigen::Matrix2d q;
  q << 3.0, -0.8, -0.8, 0.7;
  const Eigen::Matrix2d w = WhiteningOf(q);
  EXPECT_TRUE((w.transpose() * w).isApprox(q.inverse(), 1e-12));
}

TEST(FixPositionResidual, ZeroAtTrueStateAndJacobian) {
  double p[2] = {12.5, -3.25};
  EXPECT_LT(ResidualNorm(FixPositionResidual::Create(12.5, -3.25, 4.0), {p}), kZeroTolerance);
  double q[2] = {15.0, 1.0};
  ExpectJacobiansAgree(FixPositionResidual::Create(12.5, -3.25, 4.0),
                       new ceres::NumericDiffCostFunction<FixPositionResidual, ceres::CENTRAL, 2, 2>(
                           new FixPositionResidual(12.5, -3.25, 4.0)),
                       {q});
}

TEST(CorrelatedFixResidual, ZeroAtTrueStateJacobianAndWhitening) {
  // Errors e0 = (2, −1) at the previous fix (σ0 = 3) and e = ρ·(σ/σ0)·e0 at this one (σ = 4): the expected error
  // given e0 under a unit-variance AR(1) scaled by each fix's σ, so the residual is zero.
  const double rho = 0.7, s0 = 3.0, s = 4.0;
  double p0[2] = {10.0, 20.0}, p[2] = {30.0, -5.0};
  const double e0[2] = {2.0, -1.0}, e[2] = {rho * s / s0 * 2.0, rho * s / s0 * -1.0};
  const auto make = [&](double r) {
    return CorrelatedFixResidual::Create(FixPoint{p0[0] + e0[0], p0[1] + e0[1], s0},
                                         FixPoint{p[0] + e[0], p[1] + e[1], s}, r);
  };
  EXPECT_LT(ResidualNorm(make(rho), {p0, p}), kZeroTolerance);
  double q0[2] = {11.0, 18.5}, q[2] = {33.0, -2.0};
  ExpectJacobiansAgree(make(rho),
                       new ceres::NumericDiffCostFunction<CorrelatedFixResidual, ceres::CENTRAL, 2, 2, 2>(
                           new CorrelatedFixResidual(FixPoint{p0[0] + e0[0], p0[1] + e0[1], s0},
                                                     FixPoint{p[0] + e[0], p[1] + e[1], s}, rho)),
                       {q0, q});
  // With ρ = 0 it is the plain fix residual of this fix.
  const double plain = ResidualNorm(FixPositionResidual::Create(p[0] + e[0], p[1] + e[1], s), {q});
  EXPECT_NEAR(ResidualNorm(make(0.0), {q0, q}), plain, kZeroTolerance * (1.0 + plain));
  // Whitening: the first fix's plain residual plus this one give eᵀ·Σ⁻¹·e for the pair's 2×2 covariance per axis
  // Σ = [[σ0², ρσ0σ], [ρσ0σ, σ²]] (an independent closed form).
  Eigen::Matrix2d cov;
  cov << s0 * s0, rho * s0 * s, rho * s0 * s, s * s;
  double quad = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector2d err(q0[axis] - (p0[axis] + e0[axis]), q[axis] - (p[axis] + e[axis]));
    quad += err.dot(cov.inverse() * err);
  }
  const double first = ResidualNorm(FixPositionResidual::Create(p0[0] + e0[0], p0[1] + e0[1], s0), {q0});
  const double second = ResidualNorm(make(rho), {q0, q});
  EXPECT_NEAR(first * first + second * second, quad, 1e-10 * quad);
}

TEST(BiasWalkResidual, ZeroAtTrueStateAndJacobian) {
  double b0 = 0.4, b1 = 0.4;
  EXPECT_LT(ResidualNorm(BiasWalkResidual::Create(0.05), {&b0, &b1}), kZeroTolerance);
  double c1 = 0.55;
  ExpectJacobiansAgree(
      BiasWalkResidual::Create(0.05),
      new ceres::NumericDiffCostFunction<BiasWalkResidual, ceres::CENTRAL, 1, 1, 1>(new BiasWalkResidual(0.05)),
      {&b0, &c1});
}

TEST(ScalarPriorResidual, ZeroAtTrueStateWrapsAnglesAndJacobian) {
  double x = 0.3;
  EXPECT_LT(ResidualNorm(ScalarPriorResidual::Create(0.3, 0.1, false), {&x}), kZeroTolerance);
  // An angle one turn away is the same angle.
  double y = 0.3 + 2.0 * kPi;
  EXPECT_LT(ResidualNorm(ScalarPriorResidual::Create(0.3, 0.1, true), {&y}), 1e-9);
  // ... but not a plain scalar.
  EXPECT_GT(ResidualNorm(ScalarPriorResidual::Create(0.3, 0.1, false), {&y}), 10.0);
  double z = 3.0;  // Near the wrap: the difference to −3.0 is 2π − 6 ≈ 0.283, not 6.
  EXPECT_NEAR(ResidualNorm(ScalarPriorResidual::Create(-3.0, 1.0, true), {&z}), 2.0 * kPi - 6.0, 1e-12);
  ExpectJacobiansAgree(ScalarPriorResidual::Create(-3.0, 1.0, true),
                       new ceres::NumericDiffCostFunction<ScalarPriorResidual, ceres::CENTRAL, 1, 1>(
                           new ScalarPriorResidual(-3.0, 1.0, true)),
                       {&z});
}

TEST(FixSpeedResidual, ZeroAtTrueStateAndJacobian) {
  const double m = 5.5, c = 0.1, vedba = 0.37;
  double log_m = std::log(m), cc = c;
  EXPECT_LT(ResidualNorm(FixSpeedResidual::Create(vedba, m * vedba + c, 0.5), {&log_m, &cc}), kZeroTolerance);
  double lm2 = std::log(4.0), c2 = 0.5;
  ExpectJacobiansAgree(FixSpeedResidual::Create(vedba, 2.0, 0.5),
                       new ceres::NumericDiffCostFunction<FixSpeedResidual, ceres::CENTRAL, 1, 1, 1>(
                           new FixSpeedResidual(vedba, 2.0, 0.5)),
                       {&lm2, &c2});
}

TEST(PositiveSpeedResidual, ZeroForForwardSpeedAndJacobianWhenBackward) {
  double log_m = std::log(5.0), c = -0.5;  // 5·0.3 − 0.5 = 1 m/s forward: no cost.
  EXPECT_EQ(ResidualNorm(PositiveSpeedResidual::Create(0.3, 0.01), {&log_m, &c}), 0.0);
  double c_back = -2.5;  // −1 m/s: 100 σ.
  EXPECT_NEAR(ResidualNorm(PositiveSpeedResidual::Create(0.3, 0.01), {&log_m, &c_back}), 100.0, 1e-9);
  ExpectJacobiansAgree(PositiveSpeedResidual::Create(0.3, 0.01),
                       new ceres::NumericDiffCostFunction<PositiveSpeedResidual, ceres::CENTRAL, 1, 1, 1>(
                           new PositiveSpeedResidual(0.3, 0.01)),
                       {&log_m, &c_back});
}

TEST(FixCourseResidual, ZeroAtTrueStateAcrossTheWrapAndJacobian) {
  // Heading 6.1 rad plus bias 0.5 is a course of 0.3168 rad after wrapping.
  double bias = 0.5;
  EXPECT_LT(ResidualNorm(FixCourseResidual::Create(6.1, WrapTwoPi(6.6), 0.3), {&bias}), 1e-12);
  double b2 = 0.9;
  ExpectJacobiansAgree(
      FixCourseResidual::Create(6.1, 0.2, 0.3),
      new ceres::NumericDiffCostFunction<FixCourseResidual, ceres::CENTRAL, 1, 1>(new FixCourseResidual(6.1, 0.2, 0.3)),
      {&b2});
}

// The collapsed sums: splitting an epoch at a fix keeps the totals (white noise in time), and the sums are the closed
// form VeDBA·dt·u(φ), dt·u(φ) of whole epochs.
TEST(Odometry, SplittingAnEpochKeepsTheTotals) {
  sim::SyntheticOptions so;
  so.epochs = 50;
  const sim::SyntheticTrial trial = sim::MakeTrial(so);
  SmootherOptions options;
  const WeightingModel w{5.0, 0.2};
  const double t0 = trial.epochs.front().t_s, t1 = SpanEnd(trial.epochs);
  const std::vector<OdometrySums> whole = CollapseSegments(trial.epochs, {t0, t1}, w, options, 1);
  const std::vector<OdometrySums> cut = CollapseSegments(trial.epochs, {t0, t0 + 13.3, t0 + 13.9, t1}, w, options, 1);
  ASSERT_EQ(whole.size(), 1u);
  ASSERT_EQ(cut.size(), 3u);
  OdometrySums sum;
  for (const auto& s : cut) sum.Add(s);
  constexpr double kSumTolerance = 1e-9;
  EXPECT_NEAR((sum.a - whole[0].a).norm(), 0.0, kSumTolerance);
  EXPECT_NEAR((sum.b - whole[0].b).norm(), 0.0, kSumTolerance);
  EXPECT_NEAR((sum.q - whole[0].q).norm(), 0.0, kSumTolerance);
  EXPECT_NEAR(sum.duration_s, t1 - t0, kSumTolerance);
  // Closed form of the whole span.
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  for (const Epoch& e : trial.epochs) {
    if (e.stationary) continue;
    const double heading_rad = e.heading_rad, vedba_g = e.vedba_g, dt_s = e.dt_s;  // In double, as the sums are.
    const Eigen::Vector2d u(std::sin(heading_rad), std::cos(heading_rad));
    a += vedba_g * dt_s * u;
    b += dt_s * u;
  }
  EXPECT_NEAR((a - whole[0].a).norm(), 0.0, kSumTolerance);
  EXPECT_NEAR((b - whole[0].b).norm(), 0.0, kSumTolerance);
}

TEST(Odometry, EpochVarianceFollowsTheNoiseModel) {
  std::vector<Epoch> epochs(1);
  // Heading north: along = north, across = east. 0.375 g is a float exactly (core/types.h).
  epochs[0] = Epoch{100.0, 2.0F, 0.375F, 0.0F, false};
  SmootherOptions options;
  const WeightingModel w{5.0, 0.2};
  const OdometrySums s = PieceSums(Piece{100.0, 102.0, 0, false}, epochs, w, options);
  const double v = 5.0 * 0.375 + 0.2;
  // White part times the long-run gain 1 + 2τ/dt of a correlated error.
  const double along = (options.speed_sigma_mps + options.speed_sigma_fraction * v) * 2.0 *
                       std::sqrt(1.0 + options.speed_error_correlation_s);
  const double across2 = (std::pow(options.speed_sigma_mps, 2) + std::pow(v * options.heading_sigma_rad, 2)) * 4.0 *
                         (1.0 + options.heading_error_correlation_s);
  EXPECT_NEAR(s.q(1, 1), along * along, 1e-12);
  EXPECT_NEAR(s.q(0, 0), across2, 1e-12);
  EXPECT_NEAR(s.q(0, 1), 0.0, 1e-12);
  // Stationary: no displacement, isotropic zero-velocity variance.
  epochs[0].stationary = true;
  const OdometrySums st = PieceSums(Piece{100.0, 101.0, 0, false}, epochs, w, options);
  EXPECT_EQ(st.a.norm() + st.b.norm(), 0.0);
  EXPECT_NEAR(st.q(0, 0), std::pow(options.stationary_sigma_mps, 2) * 2.0 * 1.0, 1e-15);
}

TEST(Recovery, AnEpochLengthNoFloatHoldsEndsNoWindowAlone) {
  // 0.7 s epochs: the float an epoch keeps its length in (core/types.h) is 1.2e-8 s short of the 0.7 s between
  // the starts. Within kEpochOverlapTolerance_s the next epoch starts where one ends, so the track has a point at
  // each start and one more only at the real gap (epoch 50 left out) and after the last.
  std::vector<Epoch> epochs;
  for (int k = 0; k < 100; ++k) {
    if (k == 50) continue;
    Epoch e;
    e.t_s = 1000.0 + 0.7 * k;
    e.dt_s = 0.7F;
    epochs.push_back(e);
  }
  ASSERT_LT(static_cast<double>(epochs[0].dt_s), 0.7);
  const std::vector<TrackPoint> points = PointsAtEpochBoundaries(epochs);
  ASSERT_EQ(points.size(), epochs.size() + 2);
  EXPECT_EQ(points[50].t_s, epochs[49].t_s + epochs[49].dt_s);  // The end before the gap.
  EXPECT_EQ(points.back().t_s, epochs.back().t_s + epochs.back().dt_s);
}

TEST(Odometry, GapsBetweenEpochsBecomeGapPieces) {
  std::vector<Epoch> epochs = {Epoch{0.0, 2.0, 0.3, 1.0, false}, Epoch{10.0, 2.0, 0.3, 1.0, false}};
  PieceWalker walker(epochs, 0.0);
  std::vector<Piece> pieces;
  walker.AdvanceTo(12.0, [&](const Piece& p) { pieces.push_back(p); });
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_FALSE(pieces[0].gap);
  EXPECT_TRUE(pieces[1].gap);
  EXPECT_DOUBLE_EQ(pieces[1].t0_s, 2.0);
  EXPECT_DOUBLE_EQ(pieces[1].t1_s, 10.0);
  EXPECT_FALSE(pieces[2].gap);
  EXPECT_EQ(pieces[2].epoch, 1u);
}

}  // namespace
}  // namespace reckon
