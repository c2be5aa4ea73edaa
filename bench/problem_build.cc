// What building and destroying one pass's Ceres problem costs on a year of fixes, with the cost functions in a
// CostArena (graph/internal/cost_arena.h, as BuildCeresProblem makes them) beside the same residuals allocated one by
// one and owned by Ceres (as before 22 December 2026), alternately in one run. The spec is shaped like the year's
// (`reckon simulate --long-days 365 --fixes-per-hour 12`: 96,807 fixes, one node, bias and link per fix, most fixes
// paired with the one before); its values are made up, since only the building is timed. Prints the median wall
// time of each form's build and destroy, and the heap the built problem holds (glibc's mallinfo2).
// Usage: bench_problem_build [fixes=96807] [repeats=5]
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/time.h"
#include "graph/internal/residuals.h"
#include "graph/internal/smoother_problem.h"

namespace {

using namespace reckon::graph_internal;

ProblemSpec YearShapedSpec(std::size_t fixes) {
  ProblemSpec spec;
  spec.num_nodes = spec.num_biases = fixes;
  for (std::size_t i = 0; i + 1 < fixes; ++i) {
    OdometryLink l{i, i + 1, i, {}, Eigen::Matrix2d::Identity()};
    l.sums.a = Eigen::Vector2d(30.0 + 0.001 * static_cast<double>(i % 97), 4.0);
    l.sums.b = Eigen::Vector2d(300.0, -2.0);
    spec.links.push_back(l);
    spec.walks.push_back({i, i + 1, 0.01});
  }
  for (std::size_t i = 0; i < fixes; ++i) {
    // One run in 20 starts afresh (a rejected fix or a long gap before it), the rest are paired.
    spec.fixes.push_back({i, i, 10.0 * static_cast<double>(i), 0.0, 3.0, i % 20 == 0 ? 0.0 : 0.4});
  }
  return spec;
}

ProblemState StateOf(const ProblemSpec& spec) {
  ProblemState state;
  state.positions.assign(2 * spec.num_nodes, 0.0);
  state.bias.assign(spec.num_biases, 0.0);
  return state;
}

// The residuals of BuildCeresProblem that a year is made of, allocated one by one and owned by the problem.
void BuildOneByOne(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem) {
  double* pos = state->positions.data();
  double* bias = state->bias.data();
  AddParameterBlocks(spec, state, problem);
  ceres::LossFunction* loss = new ceres::CauchyLoss(spec.loss_scale);
  for (const OdometryLink& l : spec.links) {
    const std::vector<double*> blocks = {pos + 2 * l.from, pos + 2 * l.to, bias + l.bias, &state->log_m,
                                         &state->c_mps};
    problem->AddResidualBlock(OdometryResidual::Create(l.sums.a, l.sums.b, l.whitening), nullptr, blocks);
  }
  for (std::size_t i = 0; i < spec.fixes.size(); ++i) {
    const FixObservation& f = spec.fixes[i];
    if (f.rho > 0.0 && i > 0) {
      const FixObservation& g = spec.fixes[i - 1];
      problem->AddResidualBlock(CorrelatedFixResidual::Create({g.east_m, g.north_m, g.sigma_m},
                                                              {f.east_m, f.north_m, f.sigma_m}, f.rho),
                                loss, pos + 2 * g.node, pos + 2 * f.node);
    } else {
      problem->AddResidualBlock(FixPositionResidual::Create(f.east_m, f.north_m, f.sigma_m), loss, pos + 2 * f.node);
    }
  }
  for (const BiasWalk& w : spec.walks) {
    problem->AddResidualBlock(BiasWalkResidual::Create(w.sigma_rad), nullptr, bias + w.from, bias + w.to);
  }
}

double HeapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

struct Figures {
  std::vector<double> build_s, destroy_s, heap_mb;
  static double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
};

template <class Built, class Build>
void TimeOnce(const ProblemSpec& spec, Build build, Figures* out) {
  ProblemState state = StateOf(spec);
  const double heap_before = HeapBytes();
  auto start = std::chrono::steady_clock::now();
  auto built = std::make_unique<Built>();
  build(spec, &state, built.get());
  out->build_s.push_back(reckon::Seconds(start));
  out->heap_mb.push_back((HeapBytes() - heap_before) / 1e6);
  start = std::chrono::steady_clock::now();
  built.reset();
  out->destroy_s.push_back(reckon::Seconds(start));
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t fixes = argc > 1 ? static_cast<std::size_t>(std::atol(argv[1])) : 96807;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  if (fixes < 2 || repeats < 1) {
    std::fprintf(stderr, "usage: bench_problem_build [fixes>=2] [repeats>=1]\n");
    return 2;
  }
  const ProblemSpec spec = YearShapedSpec(fixes);
  std::printf("one pass's Ceres problem: %zu fixes, %zu odometry links, %zu bias walks; median of %d, alternately\n",
              fixes, spec.links.size(), spec.walks.size(), repeats);
  Figures one_by_one, arena;
  for (int r = 0; r < repeats; ++r) {
    TimeOnce<ceres::Problem>(spec, BuildOneByOne, &one_by_one);
    TimeOnce<CeresProblem>(spec, BuildCeresProblem, &arena);
  }
  std::printf("%-34s %9s %9s %9s\n", "cost functions", "build s", "destroy s", "heap MB");
  const auto row = [](const char* name, const Figures& f) {
    std::printf("%-34s %9.3f %9.3f %9.1f\n", name, Figures::Median(f.build_s), Figures::Median(f.destroy_s),
                Figures::Median(f.heap_mb));
  };
  row("one by one, owned by Ceres", one_by_one);
  row("in a CostArena (BuildCeresProblem)", arena);
  return 0;
}
