// The per-epoch smoother, the oracle for the collapsed one (tests/graph/per_epoch_smoother.h). Built into the
// graph tests only: it shares every stage with Smooth() (graph/internal/), and differs in the layout alone.
#include "tests/graph/per_epoch_smoother.h"

#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "core/ellipse.h"
#include "core/time.h"
#include "graph/internal/context.h"
#include "graph/internal/passes.h"
#include "graph/internal/preparation.h"
#include "graph/internal/recovery.h"
#include "graph/internal/smoother_problem.h"
#include "graph/internal/solution.h"

namespace reckon::smoother_test {

using namespace graph_internal;  // The oracle is built from the smoother's own stages.

namespace {

// A fix this close to an epoch boundary shares its node, seconds.
constexpr double kSameNode_s = 1e-9;

// The nodes: every epoch boundary (the output times) and every fix time, merged.
struct NodeLayout {
  std::vector<double> out_times;
  std::vector<double> node_times;
  std::vector<std::size_t> out_nodes;  ///< The node of each output time.
  std::vector<std::size_t> fix_nodes;  ///< The node of each used fix.
};

NodeLayout LayOutNodes(const std::vector<Epoch>& epochs, const Preparation& prep) {
  NodeLayout l;
  const std::size_t k = prep.used.size();
  for (const TrackPoint& p : PointsAtEpochBoundaries(epochs)) l.out_times.push_back(p.t_s);
  l.out_nodes.resize(l.out_times.size());
  l.fix_nodes.resize(k);
  std::size_t i = 0, j = 0;
  while (i < l.out_times.size() || j < k) {
    const bool take_out = j >= k || (i < l.out_times.size() && l.out_times[i] <= prep.fix_times_s[j] + kSameNode_s);
    const double t = take_out ? l.out_times[i] : prep.fix_times_s[j];
    if (l.node_times.empty() || t > l.node_times.back() + kSameNode_s) l.node_times.push_back(t);
    if (take_out) {
      l.out_nodes[i++] = l.node_times.size() - 1;
    } else {
      l.fix_nodes[j++] = l.node_times.size() - 1;
    }
  }
  return l;
}

// Initial state: the collapsed initial guess, with the positions in between from its conditional mean.
ProblemState InitialState(const SmootherContext& ctx, const WeightingModel& weighting,
                          const std::vector<double>& node_times) {
  const Preparation& prep = ctx.prep;
  const std::size_t k = prep.used.size();
  ProblemState init_fix_state;
  init_fix_state.positions.resize(2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    init_fix_state.positions[2 * i] = ctx.fixes[prep.used[i]].east_m;
    init_fix_state.positions[2 * i + 1] = ctx.fixes[prep.used[i]].north_m;
  }
  init_fix_state.bias.assign(k, prep.init.bias_rad);
  init_fix_state.log_m = std::log(prep.init.m_mps_per_g);
  init_fix_state.c_mps = prep.init.c_mps;
  const std::vector<OdometrySums> segs = CollapseSegments(ctx.epochs, prep.fix_times_s, weighting, ctx.options, 1);
  std::vector<TrackPoint> pts(node_times.size());
  for (std::size_t j = 0; j < pts.size(); ++j) pts[j].t_s = node_times[j];
  RecoverPositions(ctx, CollapsedSolution{init_fix_state, segs, weighting, nullptr}, &pts);
  const std::size_t n = node_times.size();
  init_fix_state.positions.resize(2 * n);
  for (std::size_t j = 0; j < n; ++j) {
    init_fix_state.positions[2 * j] = pts[j].east_m;
    init_fix_state.positions[2 * j + 1] = pts[j].north_m;
  }
  return init_fix_state;
}

// The per-epoch layout: one link per piece between consecutive nodes, rotated by the bias of the segment it lies in
// (the head uses the first fix's), and the fix nodes' covariances from ceres::Covariance.
class PerEpoch : public Formulation {
 public:
  PerEpoch(const SmootherContext& ctx, const NodeLayout& layout) : ctx_(ctx), layout_(layout) {}

  void AddLinks(const WeightingModel& weighting, int /*pass*/, ProblemSpec* spec) override {
    const std::vector<double>& node_times = layout_.node_times;
    const std::size_t n = node_times.size(), k = ctx_.prep.used.size();
    spec->num_nodes = n;
    PieceWalker walker(ctx_.epochs, node_times.front());
    std::size_t seg = 0;  // Bias block of the segment a link lies in.
    for (std::size_t j = 0; j + 1 < n; ++j) {
      while (seg + 1 < k && node_times[j] >= ctx_.prep.fix_times_s[seg + 1] - kSameNode_s) ++seg;
      const OdometrySums s = walker.SumTo(node_times[j + 1], weighting, ctx_.options);
      spec->links.push_back({j, j + 1, seg, s, WhiteningOf(s.q)});
    }
  }

  bool FixCovariances(const ProblemSpec& spec, ProblemState* state, ceres::Problem* /*problem*/,
                      FixNodeView* view) override {
    const std::size_t k = ctx_.prep.used.size();
    ProblemState copy = *state;  // A problem of its own: the oracle shares nothing with the pass's.
    CeresProblem built;
    ceres::Problem& problem = built.problem;
    BuildCeresProblem(spec, &copy, &built);
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks;
    const auto fix_block = [&](std::size_t i) { return &copy.positions[2 * layout_.fix_nodes[i]]; };
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i; j < std::min(k, i + 3); ++j) blocks.emplace_back(fix_block(i), fix_block(j));
    }
    if (!covariance.Compute(blocks, &problem)) return false;
    const auto block = [&](std::size_t i, std::size_t j) {
      Eigen::Matrix<double, 2, 2, Eigen::RowMajor> c;
      covariance.GetCovarianceBlock(fix_block(i), fix_block(j), c.data());
      return Eigen::Matrix2d(c);
    };
    for (std::size_t i = 0; i < k; ++i) {
      view->covariance.push_back(block(i, i));
      if (i + 1 < k) view->cross_next.push_back(block(i, i + 1));
      if (i + 2 < k) view->cross_next2.push_back(block(i, i + 2));
    }
    return true;
  }

 private:
  const SmootherContext& ctx_;
  const NodeLayout& layout_;
};

// The 1-σ of the output positions, the biases and the speed model from ceres::Covariance at the solution.
struct FinalCovariance {
  std::vector<double> sigma_m;  ///< Per output time; NaN without.
  std::vector<EllipseShape> ellipses;  ///< Per output time from its whole 2×2 block; empty without.
  std::vector<double> bias_sigma_rad;
  Eigen::Matrix2d speed_model = Eigen::Matrix2d::Zero();
  bool ok = false;
};

FinalCovariance ComputeFinalCovariance(const PassState& pass, const NodeLayout& layout) {
  FinalCovariance out;
  out.sigma_m.assign(layout.out_times.size(), kNaN);
  const std::size_t n = layout.node_times.size(), k = layout.fix_nodes.size();
  ProblemState copy = pass.state;
  CeresProblem built;
  ceres::Problem& problem = built.problem;
  BuildCeresProblem(pass.spec, &copy, &built);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t j = 0; j < n; ++j) blocks.emplace_back(&copy.positions[2 * j], &copy.positions[2 * j]);
  for (std::size_t i = 0; i < k; ++i) blocks.emplace_back(&copy.bias[i], &copy.bias[i]);
  blocks.emplace_back(&copy.log_m, &copy.log_m);
  blocks.emplace_back(&copy.c_mps, &copy.c_mps);
  blocks.emplace_back(&copy.log_m, &copy.c_mps);
  if (!covariance.Compute(blocks, &problem)) return out;
  out.ok = true;
  for (std::size_t i = 0; i < layout.out_times.size(); ++i) {
    double c[4];
    const double* node = &copy.positions[2 * layout.out_nodes[i]];
    covariance.GetCovarianceBlock(node, node, c);
    out.sigma_m[i] = std::sqrt(std::max(0.0, c[0] + c[3]));
    out.ellipses.push_back(ShapeOfCovariance(HorizontalCovariance{c[0], c[1], c[3]}));
  }
  for (std::size_t i = 0; i < k; ++i) {
    double c;
    covariance.GetCovarianceBlock(&copy.bias[i], &copy.bias[i], &c);
    out.bias_sigma_rad.push_back(std::sqrt(std::max(0.0, c)));
  }
  covariance.GetCovarianceBlock(&copy.log_m, &copy.log_m, &out.speed_model(0, 0));
  covariance.GetCovarianceBlock(&copy.c_mps, &copy.c_mps, &out.speed_model(1, 1));
  covariance.GetCovarianceBlock(&copy.log_m, &copy.c_mps, &out.speed_model(0, 1));
  out.speed_model(1, 0) = out.speed_model(0, 1);
  return out;
}

}  // namespace

SmootherResult SmoothPerEpoch(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                              const SmootherOptions& options, const SpeedModel* prior) {
  const auto t_start = std::chrono::steady_clock::now();
  SmootherResult result;
  result.track.method = "smoother";
  SmootherSummary& sum = result.summary;
  sum.formulation = "per-epoch";
  const Preparation prep = PrepareProblem(epochs, fixes, options, prior, 1);
  SummarizePreparation(prep, epochs.size(), &sum);
  const SmootherContext ctx{epochs, fixes, options, prep, 1};
  const NodeLayout layout = LayOutNodes(epochs, prep);
  PassState pass = StartPasses(prep);
  pass.fix_nodes = layout.fix_nodes;
  pass.state = InitialState(ctx, pass.weighting, layout.node_times);
  sum.time_prepare_s = Seconds(t_start);

  const auto t_solve = std::chrono::steady_clock::now();
  PerEpoch per_epoch(ctx, layout);
  RunPasses(ctx, &per_epoch, &pass, &sum);
  sum.speed_residuals = pass.spec.speeds.size();
  sum.course_residuals = pass.spec.courses.size();
  sum.time_solve_s = Seconds(t_solve);

  const auto t_unc = std::chrono::steady_clock::now();
  FinalCovariance cov;
  cov.sigma_m.assign(layout.out_times.size(), kNaN);
  if (options.compute_uncertainty) cov = ComputeFinalCovariance(pass, layout);
  sum.time_uncertainty_s = Seconds(t_unc);

  const auto t_rec = std::chrono::steady_clock::now();
  result.track.points.resize(layout.out_times.size());
  for (std::size_t i = 0; i < layout.out_times.size(); ++i) {
    TrackPoint& p = result.track.points[i];
    p.t_s = layout.out_times[i];
    p.east_m = pass.state.positions[2 * layout.out_nodes[i]];
    p.north_m = pass.state.positions[2 * layout.out_nodes[i] + 1];
    p.sigma_m = cov.sigma_m[i];
  }
  result.track.ellipses = std::move(cov.ellipses);
  FillSolution(ctx, pass, Uncertainty{cov.bias_sigma_rad, cov.ok ? &cov.speed_model : nullptr}, &result);
  result.speed_model.n = epochs.size();
  sum.time_recover_s = Seconds(t_rec);
  sum.time_total_s = Seconds(t_start);
  return result;
}

}  // namespace reckon::smoother_test
