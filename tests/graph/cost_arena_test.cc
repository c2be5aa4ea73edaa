// The cost functions kept in blocks (graph/internal/cost_arena.h): the same bits as Ceres' own AutoDiffCostFunction,
// every one destroyed with the arena, each at its alignment, and a problem that does not own them solved as one that
// does.
#include "graph/internal/cost_arena.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "graph/internal/residuals.h"
#include "graph/internal/smoother_problem.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

// Residual and Jacobians of `cost` at `params`, as raw doubles.
std::vector<double> EvaluateAll(const ceres::CostFunction& cost, const std::vector<double*>& params) {
  const int nr = cost.num_residuals();
  std::vector<std::vector<double>> jac;
  std::vector<double*> jac_ptrs;
  for (const int size : cost.parameter_block_sizes()) {
    jac.emplace_back(static_cast<std::size_t>(nr * size));
    jac_ptrs.push_back(jac.back().data());
  }
  std::vector<double> out(static_cast<std::size_t>(nr));
  EXPECT_TRUE(cost.Evaluate(params.data(), out.data(), jac_ptrs.data()));
  for (const auto& j : jac) out.insert(out.end(), j.begin(), j.end());
  return out;
}

TEST(InlineAutoDiffCost, SameBitsAsCeresAutoDiffCostFunction) {
  const OdometryResidual functor(Eigen::Vector2d(31.7, -4.2), Eigen::Vector2d(297.5, 12.25),
                                 (Eigen::Matrix2d() << 0.31, 0.02, 0.0, 0.27).finished());
  const OdometryResidual::Cost inline_cost(functor);
  const ceres::AutoDiffCostFunction<OdometryResidual, 2, 2, 2, 1, 1, 1> ceres_cost(new OdometryResidual(functor));
  double p0[2] = {12.5, -3.75}, p1[2] = {101.0, 27.5}, bias = 0.137, log_m = 1.61, c = -0.21;
  const std::vector<double*> params = {p0, p1, &bias, &log_m, &c};
  const std::vector<double> a = EvaluateAll(inline_cost, params), b = EvaluateAll(ceres_cost, params);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
  // Without Jacobians the residuals alone, the same again.
  double ra[2], rb[2];
  ASSERT_TRUE(inline_cost.Evaluate(params.data(), ra, nullptr));
  ASSERT_TRUE(ceres_cost.Evaluate(params.data(), rb, nullptr));
  EXPECT_EQ(0, std::memcmp(ra, rb, sizeof ra));
  EXPECT_EQ(0, std::memcmp(ra, a.data(), sizeof ra));
}

// A functor that counts the copies of it alive, so that the arena's destruction can be seen.
struct Counted {
  explicit Counted(int* alive) : alive_(alive) { ++*alive_; }
  Counted(const Counted& o) : alive_(o.alive_) { ++*alive_; }
  ~Counted() { --*alive_; }
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0];
    return true;
  }
  int* alive_;
};

TEST(CostArena, DestroysEveryCostItMadeAcrossBlocks) {
  int alive = 0;
  using Cost = InlineAutoDiffCost<Counted, 1, 1>;
  // Enough to fill several of the arena's 1 MiB blocks.
  const std::size_t n = 3 * (std::size_t{1} << 20) / sizeof(Cost) + 7;
  {
    CostArena arena;
    arena.Reserve(n);
    std::vector<Cost*> made;
    for (std::size_t i = 0; i < n; ++i) made.push_back(arena.Make<Cost>(Counted(&alive)));
    EXPECT_EQ(alive, static_cast<int>(n));
    for (const Cost* c : made) EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c) % alignof(Cost), 0u);
    double x = 2.5, r = 0.0;
    const double* params[] = {&x};
    ASSERT_TRUE(made.back()->Evaluate(params, &r, nullptr));
    EXPECT_EQ(r, 2.5);
  }
  EXPECT_EQ(alive, 0);
}

TEST(CostArena, EigenMembersKeepTheirAlignment) {
  CostArena arena;
  std::vector<const OdometryResidual::Cost*> made;
  for (int i = 0; i < 1000; ++i) {
    // A cost of 104 bytes between (8 past a multiple of 16), so that packing them end to end would misalign the next.
    static_assert(sizeof(CorrelatedFixResidual::Cost) % alignof(OdometryResidual::Cost) != 0, "a misaligning size");
    arena.Make<CorrelatedFixResidual::Cost>(CorrelatedFixResidual({1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}, 0.5));
    made.push_back(arena.Make<OdometryResidual::Cost>(
        OdometryResidual(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0), Eigen::Matrix2d::Identity())));
  }
  for (const auto* c : made) EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c) % alignof(OdometryResidual::Cost), 0u);
}

// A functor larger than one of the arena's blocks.
struct Huge {
  std::array<char, (std::size_t{1} << 20) + 64> bytes{};
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0];
    return true;
  }
};

TEST(CostArena, RefusesACostLargerThanABlock) {
  using HugeCost = InlineAutoDiffCost<Huge, 1, 1>;
  CostArena arena;
  const auto huge = std::make_unique<Huge>();
  EXPECT_THROW(arena.Make<HugeCost>(*huge), std::length_error);
}

TEST(CostArena, KeepsTheLossItIsGiven) {
  CostArena arena;
  EXPECT_EQ(arena.Keep(nullptr), nullptr);
  auto loss = std::make_unique<ceres::CauchyLoss>(3.0);
  const ceres::LossFunction* raw = loss.get();
  EXPECT_EQ(arena.Keep(std::move(loss)), raw);
}

// The same residuals in a problem that owns them (Ceres' default) and in an arena's: the same solution, bit for bit.
TEST(CostArena, ProblemSolvesAsOneThatOwnsItsCosts) {
  const auto fill = [](auto make, ceres::LossFunction* loss, ceres::Problem* problem, double* x) {
    problem->AddResidualBlock(make(FixPositionResidual(1.0, 2.0, 0.5)), loss, x);
    problem->AddResidualBlock(make(FixPositionResidual(40.0, 9.0, 0.5)), nullptr, x + 2);
    problem->AddResidualBlock(make(CorrelatedFixResidual({1.0, 2.0, 0.5}, {40.0, 9.0, 0.5}, 0.4)), loss, x, x + 2);
    problem->AddResidualBlock(make(BiasWalkResidual(0.1)), nullptr, x + 4, x + 5);
    problem->AddResidualBlock(make(ScalarPriorResidual(0.3, 0.05, true)), nullptr, x + 4);
  };
  double owned[6] = {0, 0, 0, 0, 0, 0}, in_arena[6] = {0, 0, 0, 0, 0, 0};
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s1, s2;
  {
    ceres::Problem problem;  // Owns its cost functions and the loss.
    const auto make = [](auto f) -> ceres::CostFunction* { return new typename decltype(f)::Cost(f); };
    fill(make, new ceres::CauchyLoss(3.0), &problem, owned);
    ceres::Solve(options, &problem, &s1);
  }
  {
    CeresProblem built;
    const ceres::Problem::Options po = CostArena::ProblemOptions();
    EXPECT_EQ(po.cost_function_ownership, ceres::DO_NOT_TAKE_OWNERSHIP);
    EXPECT_EQ(po.loss_function_ownership, ceres::DO_NOT_TAKE_OWNERSHIP);
    const auto make = [&](auto f) -> ceres::CostFunction* { return built.costs.Make<typename decltype(f)::Cost>(f); };
    fill(make, built.costs.Keep(std::make_unique<ceres::CauchyLoss>(3.0)), &built.problem, in_arena);
    ceres::Solve(options, &built.problem, &s2);
  }
  EXPECT_EQ(s1.iterations.size(), s2.iterations.size());
  EXPECT_EQ(0, std::memcmp(owned, in_arena, sizeof owned));
  EXPECT_NE(owned[0], 0.0);
}

}  // namespace
}  // namespace reckon
