// ChainInformation (graph/internal/smoother_problem.h), the passes' information matrix summed straight into the
// chain's blocks, against its oracle: Ceres' evaluation of the whole problem into a sparse Jacobian and the sparse
// product JᵀJ (InformationMatrix), cut into blocks (ReadChainBlocks). The two must agree bit for bit: the passes'
// outlier tests and every 1-σ of the track come from these blocks.
#include <gtest/gtest.h>

#include <cstring>
#include <utility>
#include <vector>

#include "graph/internal/chain_marginals.h"
#include "graph/internal/fix_blocks.h"
#include "graph/internal/smoother_problem.h"
#include "sim/synthetic.h"
#include "tests/graph/problem_test_support.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Two hours at 1 fix a minute (correlated fix errors, module speed and course), five fixes thrown 150 m off so that
// the robust loss bends their residuals (Ceres' corrector is in both forms), solved, then evaluated at the solution.
TinyProblem SolvedProblem() {
  sim::SyntheticOptions so;
  so.epochs = 3600;
  so.fix_interval_s = 60.0;
  so.fix_error_correlation_s = 120.0;
  so.speed_and_course = true;
  so.seed = 17;
  sim::SyntheticTrial trial = sim::MakeTrial(so);
  for (std::size_t i = 10; i < trial.fixes.size(); i += 23) trial.fixes[i].east_m += 150.0;
  TinyProblem t = MakeProblemOf(std::move(trial), SmootherOptions{});
  SolveProblem(t.spec, &t.state, t.options);
  return t;
}

TEST(ChainInformation, IsTheSparseProductsBlocksBitForBit) {
  TinyProblem t = SolvedProblem();
  const std::size_t n = t.spec.num_nodes;
  ASSERT_GT(n, 100u);
  ASSERT_FALSE(t.spec.speeds.empty());
  ASSERT_FALSE(t.spec.courses.empty());
  // The displaced fixes are far outside the loss's scale: their weights are well below 1.
  std::vector<Eigen::Vector2d> at;
  for (std::size_t i = 0; i < n; ++i) at.emplace_back(t.state.positions[2 * i], t.state.positions[2 * i + 1]);
  const std::vector<double> weights = FixBlockWeights(t.prep, t.spec, at);
  std::size_t bent = 0;
  for (double w : weights) bent += w < 0.5 ? 1 : 0;
  ASSERT_GE(bent, 4u);

  CeresProblem built;
  ceres::Problem& problem = built.problem;
  BuildCeresProblem(t.spec, &t.state, &built);
  ChainBlocks direct;
  ASSERT_TRUE(ChainInformation(t.spec, t.state, problem, &direct));
  ChainBlocks oracle;
  ASSERT_TRUE(ReadChainBlocks(InformationMatrix(t.spec, &t.state, &problem), n, &oracle));
  EXPECT_TRUE(SameBits(direct.diag, oracle.diag));
  EXPECT_TRUE(SameBits(direct.upper, oracle.upper));
  EXPECT_TRUE(SameBits(direct.border, oracle.border));
  EXPECT_EQ(std::memcmp(direct.corner.data(), oracle.corner.data(), sizeof(double) * 4), 0);
  EXPECT_GT(direct.corner.norm(), 0.0);

  // And so the marginals the passes use.
  ChainMarginals from_direct, from_oracle;
  ASSERT_TRUE(ComputeChainMarginals(direct, n, &from_direct));
  ASSERT_TRUE(ComputeChainMarginals(InformationMatrix(t.spec, &t.state, &problem), n, &from_oracle));
  EXPECT_TRUE(SameBits(from_direct.node, from_oracle.node));
  EXPECT_TRUE(SameBits(from_direct.next2, from_oracle.next2));
}

TEST(ChainInformation, RefusesWhatIsNotAChain) {
  TinyProblem t = SolvedProblem();
  ChainBlocks blocks;
  {
    // A link from node 0 to node 2 couples blocks two apart: outside the pattern the inversion assumes.
    ProblemSpec skip = t.spec;
    skip.links.push_back(skip.links.front());
    skip.links.back().to = 2;
    ProblemState state = t.state;
    CeresProblem built;
    ceres::Problem& problem = built.problem;
    BuildCeresProblem(skip, &state, &built);
    EXPECT_FALSE(ChainInformation(skip, state, problem, &blocks));
    ChainBlocks oracle;
    EXPECT_FALSE(ReadChainBlocks(InformationMatrix(skip, &state, &problem), skip.num_nodes, &oracle));
  }
  {
    // Biases shared by two nodes each: the blocks would not be (east, north, bias) of one node.
    ProblemSpec shared = t.spec;
    shared.num_biases = shared.num_nodes / 2;
    for (OdometryLink& l : shared.links) l.bias /= 2;
    for (CourseObservation& c : shared.courses) c.bias /= 2;
    shared.walks.clear();
    ProblemState state = t.state;
    state.bias.resize(shared.num_biases);
    CeresProblem built;
    ceres::Problem& problem = built.problem;
    BuildCeresProblem(shared, &state, &built);
    EXPECT_FALSE(ChainInformation(shared, state, problem, &blocks));
  }
}

}  // namespace
}  // namespace reckon
