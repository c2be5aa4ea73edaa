// The per-epoch smoother, the oracle for the collapsed one (graph/internal/per_epoch_smoother.h).
#include "graph/internal/per_epoch_smoother.h"

#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "graph/internal/smoother_problem.h"
#include "graph/internal/smoother_stages.h"

namespace reckon::graph_internal {

namespace {

// A fix this close to an epoch boundary shares its node, seconds.
constexpr double kSameNode_s = 1e-9;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SmootherResult SmoothPerEpoch(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                              const SmootherOptions& options, const SpeedModel* prior) {
  const auto t_start = std::chrono::steady_clock::now();
  SmootherResult result;
  result.track.method = "smoother";
  SmootherSummary& sum = result.summary;
  sum.formulation = "per-epoch";
  const Preparation prep = Prepare(epochs, fixes, options, prior, 1);
  const std::size_t k = prep.used.size();
  SummarizePreparation(prep, epochs.size(), &sum);

  // Nodes: every epoch boundary and every fix time, merged.
  const std::vector<double> out_times = EpochBoundaryTimes(epochs);
  std::vector<double> node_times;
  std::vector<std::size_t> out_nodes(out_times.size()), fix_nodes(k);
  {
    std::size_t i = 0, j = 0;
    while (i < out_times.size() || j < k) {
      const bool take_out = j >= k || (i < out_times.size() && out_times[i] <= prep.fix_times_s[j] + kSameNode_s);
      const double t = take_out ? out_times[i] : prep.fix_times_s[j];
      if (node_times.empty() || t > node_times.back() + kSameNode_s) node_times.push_back(t);
      if (take_out) {
        out_nodes[i++] = node_times.size() - 1;
      } else {
        fix_nodes[j++] = node_times.size() - 1;
      }
    }
  }
  const std::size_t n = node_times.size();

  // Initial state: the collapsed initial guess, with the positions in between from its conditional mean.
  ProblemState init_fix_state;
  init_fix_state.positions.resize(2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    init_fix_state.positions[2 * i] = fixes[prep.used[i]].east_m;
    init_fix_state.positions[2 * i + 1] = fixes[prep.used[i]].north_m;
  }
  init_fix_state.bias.assign(k, prep.init.bias_rad);
  init_fix_state.log_m = std::log(prep.init.m_mps_per_g);
  init_fix_state.c_mps = prep.init.c_mps;
  double noise_scale = prep.noise_scale;
  WeightingModel weighting{prep.init.m_mps_per_g, prep.init.c_mps, noise_scale};
  {
    const std::vector<OdometrySums> segs = CollapseSegments(epochs, prep.fix_times_s, weighting, options, 1);
    std::vector<TrackPoint> pts;
    RecoverPositions(epochs, prep.fix_times_s, init_fix_state, segs, weighting, options, nullptr, node_times, 1, &pts);
    init_fix_state.positions.resize(2 * n);
    for (std::size_t j = 0; j < n; ++j) {
      init_fix_state.positions[2 * j] = pts[j].east_m;
      init_fix_state.positions[2 * j + 1] = pts[j].north_m;
    }
  }
  ProblemState state = std::move(init_fix_state);
  sum.time_prepare_s = Seconds(t_start);

  const auto t_solve = std::chrono::steady_clock::now();
  ProblemSpec spec;
  std::vector<bool> rejected(k, false);
  std::vector<double> innovations(k, 0.0), weights(k, 0.0);
  for (int pass = 0; pass < options.weight_passes; ++pass) {
    weighting = WeightingModel{state.m(), state.c_mps, noise_scale};
    sum.noise_scale = noise_scale;
    spec = ProblemSpec{};
    spec.num_nodes = n;
    PieceWalker walker(epochs, node_times.front());
    std::size_t seg = 0;  // Bias block of the segment a link lies in (the head uses the first fix's).
    for (std::size_t j = 0; j + 1 < n; ++j) {
      while (seg + 1 < k && node_times[j] >= prep.fix_times_s[seg + 1] - kSameNode_s) ++seg;
      const OdometrySums s = walker.SumTo(node_times[j + 1], weighting, options);
      spec.links.push_back({j, j + 1, seg, s, WhiteningOf(s.q)});
    }
    AddObservations(prep, epochs, fixes, options, fix_nodes, rejected, &spec);
    const ceres::Solver::Summary cs = SolveProblem(spec, &state, options);
    RecordSolverPass(cs, pass, &sum);

    // The outlier test on the fix nodes, with their covariance from ceres::Covariance.
    ProblemState copy = state;
    ceres::Problem problem;
    BuildCeresProblem(spec, &copy, &problem);
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks;
    const auto fix_block = [&](std::size_t i) { return &copy.positions[2 * fix_nodes[i]]; };
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i; j < std::min(k, i + 3); ++j) blocks.emplace_back(fix_block(i), fix_block(j));
    }
    FixNodeView view;
    for (std::size_t i = 0; i < k; ++i) view.position.emplace_back(fix_block(i)[0], fix_block(i)[1]);
    weights = FixBlockWeights(prep, spec, view.position);
    if (covariance.Compute(blocks, &problem)) {
      const auto block = [&](std::size_t i, std::size_t j) {
        Eigen::Matrix<double, 2, 2, Eigen::RowMajor> c;
        covariance.GetCovarianceBlock(fix_block(i), fix_block(j), c.data());
        return Eigen::Matrix2d(c);
      };
      for (std::size_t i = 0; i < k; ++i) {
        view.covariance.push_back(block(i, i));
        if (i + 1 < k) view.cross_next.push_back(block(i, i + 1));
        if (i + 2 < k) view.cross_next2.push_back(block(i, i + 2));
      }
      innovations = FixInnovations(prep, fixes, options, spec, view, weights);
      if (pass + 1 < options.weight_passes) {
        PrepareNextPass(prep, epochs, fixes, options, state, view, weights, innovations, &rejected, &noise_scale);
      }
    }
  }
  sum.speed_residuals = spec.speeds.size();
  sum.course_residuals = spec.courses.size();
  sum.time_solve_s = Seconds(t_solve);

  const auto t_unc = std::chrono::steady_clock::now();
  std::vector<double> sigma(out_times.size(), kNaN), bias_sigma;
  Eigen::Matrix2d speed_cov = Eigen::Matrix2d::Zero();
  bool have_cov = false;
  if (options.compute_uncertainty) {
    ProblemState copy = state;
    ceres::Problem problem;
    BuildCeresProblem(spec, &copy, &problem);
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks;
    for (std::size_t j = 0; j < n; ++j) blocks.emplace_back(&copy.positions[2 * j], &copy.positions[2 * j]);
    for (std::size_t i = 0; i < k; ++i) blocks.emplace_back(&copy.bias[i], &copy.bias[i]);
    blocks.emplace_back(&copy.log_m, &copy.log_m);
    blocks.emplace_back(&copy.c_mps, &copy.c_mps);
    blocks.emplace_back(&copy.log_m, &copy.c_mps);
    if (covariance.Compute(blocks, &problem)) {
      have_cov = true;
      for (std::size_t i = 0; i < out_times.size(); ++i) {
        double c[4];
        covariance.GetCovarianceBlock(&copy.positions[2 * out_nodes[i]], &copy.positions[2 * out_nodes[i]], c);
        sigma[i] = std::sqrt(std::max(0.0, c[0] + c[3]));
      }
      for (std::size_t i = 0; i < k; ++i) {
        double c;
        covariance.GetCovarianceBlock(&copy.bias[i], &copy.bias[i], &c);
        bias_sigma.push_back(std::sqrt(std::max(0.0, c)));
      }
      covariance.GetCovarianceBlock(&copy.log_m, &copy.log_m, &speed_cov(0, 0));
      covariance.GetCovarianceBlock(&copy.c_mps, &copy.c_mps, &speed_cov(1, 1));
      covariance.GetCovarianceBlock(&copy.log_m, &copy.c_mps, &speed_cov(0, 1));
      speed_cov(1, 0) = speed_cov(0, 1);
    }
  }
  sum.time_uncertainty_s = Seconds(t_unc);

  const auto t_rec = std::chrono::steady_clock::now();
  result.track.points.resize(out_times.size());
  for (std::size_t i = 0; i < out_times.size(); ++i) {
    TrackPoint& p = result.track.points[i];
    p.t_s = out_times[i];
    p.east_m = state.positions[2 * out_nodes[i]];
    p.north_m = state.positions[2 * out_nodes[i] + 1];
    p.sigma_m = sigma[i];
  }
  FillSolution(prep, fixes, options, fix_nodes, state, innovations, weights, rejected, bias_sigma,
               have_cov ? &speed_cov : nullptr, &result);
  result.speed_model.n = epochs.size();
  sum.time_recover_s = Seconds(t_rec);
  sum.time_total_s = Seconds(t_start);
  return result;
}

}  // namespace reckon::graph_internal
