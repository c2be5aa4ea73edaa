// What the tests of the collapsed problem share (tests/graph/problem_test.cc, chain_information_test.cc): the problem
// of a synthetic trial built with the smoother's own stages, at its initial guess, every fix in it.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "graph/internal/context.h"
#include "graph/internal/fix_blocks.h"
#include "graph/internal/preparation.h"
#include "graph/internal/smoother_problem.h"
#include "sim/synthetic.h"

namespace reckon::graph_internal {

struct TinyProblem {
  ProblemSpec spec;
  ProblemState state;
  sim::SyntheticTrial trial;  // What it was built from, with the smoother's preparation of it and its options.
  Preparation prep;
  SmootherOptions options;
};

// One node per used fix on its fix, the odometry at the initial guess's speed model, no fix left out.
inline TinyProblem MakeProblemOf(sim::SyntheticTrial trial, const SmootherOptions& options) {
  TinyProblem t;
  t.trial = std::move(trial);
  t.options = options;
  t.prep = PrepareProblem(t.trial.epochs, t.trial.fixes, t.options, nullptr, 1);
  const Preparation& prep = t.prep;
  const std::size_t k = prep.used.size();
  const WeightingModel w{prep.init.m_mps_per_g, prep.init.c_mps};
  const std::vector<OdometrySums> segs = CollapseSegments(t.trial.epochs, prep.fix_times_s, w, t.options, 1);
  t.spec.num_nodes = k;
  for (std::size_t s = 0; s + 1 < k; ++s) t.spec.links.push_back({s, s + 1, s, segs[s], WhiteningOf(segs[s].q)});
  std::vector<std::size_t> nodes(k);
  for (std::size_t i = 0; i < k; ++i) nodes[i] = i;
  AddObservations(SmootherContext{t.trial.epochs, t.trial.fixes, t.options, prep}, nodes, std::vector<bool>(k, false),
                  &t.spec);
  for (std::size_t i = 0; i < k; ++i) {
    t.state.positions.push_back(t.trial.fixes[prep.used[i]].east_m);
    t.state.positions.push_back(t.trial.fixes[prep.used[i]].north_m);
  }
  t.state.bias.assign(k, prep.init.bias_rad);
  t.state.log_m = std::log(prep.init.m_mps_per_g);
  t.state.c_mps = prep.init.c_mps;
  return t;
}

}  // namespace reckon::graph_internal
