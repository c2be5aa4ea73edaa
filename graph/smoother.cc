// The collapsed smoother (graph/smoother.h): one node (position, bias) per fix, one odometry link per segment.
#include "graph/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>

#include "core/error.h"
#include "graph/internal/chain_marginals.h"
#include "graph/internal/smoother_problem.h"
#include "graph/internal/smoother_stages.h"

namespace reckon {

using graph_internal::AddObservations;
using graph_internal::ChainMarginals;
using graph_internal::CollapseSegments;
using graph_internal::ComputeChainMarginals;
using graph_internal::EpochBoundaryTimes;
using graph_internal::FillSolution;
using graph_internal::FixBlockWeights;
using graph_internal::FixInnovations;
using graph_internal::FixNodeView;
using graph_internal::InformationMatrix;
using graph_internal::OdometrySums;
using graph_internal::Preparation;
using graph_internal::PrepareNextPass;
using graph_internal::ProblemSpec;
using graph_internal::ProblemState;
using graph_internal::RecordSolverPass;
using graph_internal::RecoverPositions;
using graph_internal::Rotation;
using graph_internal::SolveProblem;
using graph_internal::SummarizePreparation;
using graph_internal::WeightingModel;
using graph_internal::WhiteningOf;

namespace {

// Trust-region iterations per pass when training on a whole 1 Hz trial (TrainSpeedModelByDisplacement).
constexpr int kTrainingMaxIterations = 1000;

// A fix whose segments on both sides the initialiser weights below this starts on the DR path, not on itself.
constexpr double kInitOutlierWeight = 0.1;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SmootherResult Smooth(const std::vector<Epoch>& all_epochs, const std::vector<LocalFix>& fixes,
                      const SmootherOptions& options, const SpeedModel* prior) {
  const auto t_start = std::chrono::steady_clock::now();
  // An epoch whose VeDBA or heading is undefined (the collar's x axis vertical, a sensor fault) carries no odometry:
  // it becomes a gap, as dead reckoning holds over it, rather than stopping the whole deployment.
  const auto no_odometry = [](const Epoch& e) {
    return std::isfinite(e.t_s) && (!std::isfinite(e.vedba_g) || !std::isfinite(e.heading_rad));
  };
  std::vector<Epoch> kept;
  const bool drop = std::any_of(all_epochs.begin(), all_epochs.end(), no_odometry);
  if (drop) {
    std::copy_if(all_epochs.begin(), all_epochs.end(), std::back_inserter(kept),
                 [&](const Epoch& e) { return !no_odometry(e); });
  }
  const std::vector<Epoch>& epochs = drop ? kept : all_epochs;
  SmootherResult result;
  result.summary.epochs_without_odometry = all_epochs.size() - epochs.size();
  result.track.method = "smoother";
  SmootherSummary& sum = result.summary;
  sum.formulation = "collapsed";

  const Preparation prep = graph_internal::Prepare(epochs, fixes, options, prior, options.num_threads);
  const std::size_t k = prep.used.size();
  SummarizePreparation(prep, epochs.size(), &sum);

  ProblemState state;
  state.positions.resize(2 * k);
  state.bias.assign(k, prep.init.bias_rad);
  state.log_m = std::log(prep.init.m_mps_per_g);
  state.c_mps = prep.init.c_mps;
  std::vector<std::size_t> fix_nodes(k);
  double noise_scale = prep.noise_scale;
  WeightingModel weighting{prep.init.m_mps_per_g, prep.init.c_mps, noise_scale};
  std::vector<OdometrySums> segments =
      CollapseSegments(epochs, prep.fix_times_s, weighting, options, options.num_threads);
  for (std::size_t i = 0; i < k; ++i) {
    fix_nodes[i] = i;
    const LocalFix& f = fixes[prep.used[i]];
    state.positions[2 * i] = f.east_m;
    state.positions[2 * i + 1] = f.north_m;
    const auto& w = prep.init.segment_weight;
    const bool suspicious =
        i > 0 && i - 1 < w.size() && w[i - 1] < kInitOutlierWeight && (i >= w.size() || w[i] < kInitOutlierWeight);
    if (suspicious) {
      const Eigen::Vector2d p = Eigen::Vector2d(state.positions[2 * i - 2], state.positions[2 * i - 1]) +
                                Rotation(prep.init.bias_rad) * segments[i - 1].Mean(state.m(), state.c_mps);
      state.positions[2 * i] = p.x();
      state.positions[2 * i + 1] = p.y();
    }
  }
  sum.time_prepare_s = Seconds(t_start);

  const auto t_solve = std::chrono::steady_clock::now();
  ProblemSpec spec;
  std::vector<bool> rejected(k, false);
  std::vector<double> innovations(k, 0.0), weights(k, 0.0);
  ChainMarginals marginals;
  bool have_marginals = false;
  for (int pass = 0; pass < options.weight_passes; ++pass) {
    // The noise model at the latest speed model, with the variance factor found at the start.
    weighting = WeightingModel{state.m(), state.c_mps, noise_scale};
    if (pass > 0) segments = CollapseSegments(epochs, prep.fix_times_s, weighting, options, options.num_threads);
    spec = ProblemSpec{};
    spec.num_nodes = k;
    for (std::size_t s = 0; s + 1 < k; ++s) {
      spec.links.push_back({s, s + 1, s, segments[s], WhiteningOf(segments[s].q)});
    }
    AddObservations(prep, epochs, fixes, options, fix_nodes, rejected, &spec);
    const ceres::Solver::Summary cs = SolveProblem(spec, &state, options);
    sum.noise_scale = noise_scale;
    RecordSolverPass(cs, pass, &sum);

    const auto t_unc = std::chrono::steady_clock::now();
    have_marginals = ComputeChainMarginals(InformationMatrix(spec, state), k, &marginals);
    sum.time_uncertainty_s += Seconds(t_unc);
    FixNodeView view;
    for (std::size_t i = 0; i < k; ++i) view.position.emplace_back(state.positions[2 * i], state.positions[2 * i + 1]);
    weights = FixBlockWeights(prep, spec, view.position);
    if (have_marginals) {
      for (std::size_t i = 0; i < k; ++i) {
        view.covariance.push_back(marginals.node[i].block<2, 2>(0, 0));
        if (i + 1 < k) view.cross_next.push_back(marginals.next[i].block<2, 2>(0, 0));
        if (i + 2 < k) view.cross_next2.push_back(marginals.next2[i].block<2, 2>(0, 0));
      }
      innovations = FixInnovations(prep, fixes, options, spec, view, weights);
    }
    if (pass + 1 < options.weight_passes && have_marginals) {
      PrepareNextPass(prep, epochs, fixes, options, state, view, weights, innovations, &rejected, &noise_scale);
    }
  }
  sum.speed_residuals = spec.speeds.size();
  sum.course_residuals = spec.courses.size();
  sum.time_solve_s = Seconds(t_solve) - sum.time_uncertainty_s;

  const auto t_rec = std::chrono::steady_clock::now();
  const std::vector<double> times = EpochBoundaryTimes(epochs);
  RecoverPositions(epochs, prep.fix_times_s, state, segments, weighting, options,
                   have_marginals && options.compute_uncertainty ? &marginals : nullptr, times, options.num_threads,
                   &result.track.points);
  std::vector<double> bias_sigma;
  if (have_marginals) {
    for (const auto& n : marginals.node) bias_sigma.push_back(std::sqrt(std::max(0.0, n(2, 2))));
  }
  FillSolution(prep, fixes, options, fix_nodes, state, innovations, weights, rejected, bias_sigma,
               have_marginals ? &marginals.speed_model : nullptr, &result);
  result.speed_model.n = epochs.size();
  sum.time_recover_s = Seconds(t_rec);
  sum.time_total_s = Seconds(t_start);
  return result;
}

namespace {

// The self-calibrated solve on a training deployment's dense fixes that both training functions start from.
SmootherResult SolveOnDenseFixes(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                                 const SmootherOptions& options, const std::string& context) {
  SmootherOptions o = options;
  o.compute_uncertainty = false;  // Only m, c and the bias are wanted.
  // The module's speed is a magnitude too: as a speed residual it would bring back the bias this fit avoids.
  o.use_fix_speed = false;
  // A whole trial of 1 Hz fixes whose errors correlate at ρ ≈ 0.99 is badly conditioned, and the multipath episodes
  // among them make the robust loss bend: the trust region needs more steps than at sparse rates (up to 260 over
  // the three passes on the default study's training trials).
  o.max_iterations = std::max(o.max_iterations, kTrainingMaxIterations);
  SmootherResult r;
  try {
    r = Smooth(epochs, fixes, o, nullptr);
  } catch (const InputError& e) {
    throw InputError(context + ": cannot train the smoother's speed model: " + e.what());
  }
  if (!r.summary.converged) {
    throw InputError(context + ": the smoother's speed-model fit did not converge (" + r.summary.termination +
                     "); train with the paper's regression instead (reckon compare/run --smoother-prior regression)");
  }
  return r;
}

SpeedModel SpeedModelOf(const SmootherResult& r) {
  SpeedModel model;
  model.m_mps_per_g = r.speed_model.m_mps_per_g;
  model.c_mps = r.speed_model.c_mps;
  model.n = r.speed_model.n;  // The epochs the smoother used (those with VeDBA and heading).
  return model;
}

}  // namespace

SpeedModel TrainSpeedModelByDisplacement(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                                         const SmootherOptions& options, const std::string& context) {
  return SpeedModelOf(SolveOnDenseFixes(epochs, fixes, options, context));
}

void ApplyTraining(const SmootherTraining& training, double fix_spacing_s, SmootherOptions* options) {
  if (std::isfinite(fix_spacing_s)) options->fallback_noise_scale = training.noise.At(fix_spacing_s);
  if (std::isfinite(training.m_sigma_log) && std::isfinite(training.c_sigma_mps)) {
    options->m_prior_sigma_log = std::max(kMinSpeedModelSpread, training.m_sigma_log);
    options->c_prior_sigma_mps = std::max(kMinSpeedModelSpread, training.c_sigma_mps);
  }
}

SmootherTraining TrainSmoother(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                               const SmootherOptions& options, const std::string& context) {
  const SmootherResult r = SolveOnDenseFixes(epochs, fixes, options, context);
  SmootherTraining training;
  training.speed_model = SpeedModelOf(r);
  std::vector<double> bias_t, bias;
  for (const BiasSample& b : r.bias) {
    bias_t.push_back(b.t_s);
    bias.push_back(b.bias_rad);
  }
  training.noise = MeasureNoiseScale(epochs, fixes, training.speed_model, bias_t, bias, options,
                                     kNoiseCalibrationSpans_s, context);
  // The speed model's own variability: the same fit on each half of the trial.
  const std::size_t half = fixes.size() / 2;
  if (half >= kMinFixesPerHalf) {
    const std::vector<LocalFix> first(fixes.begin(), fixes.begin() + static_cast<long>(half));
    const std::vector<LocalFix> second(fixes.begin() + static_cast<long>(half), fixes.end());
    try {
      const SpeedModel a = SpeedModelOf(SolveOnDenseFixes(epochs, first, options, context + " (first half)"));
      const SpeedModel b = SpeedModelOf(SolveOnDenseFixes(epochs, second, options, context + " (second half)"));
      training.m_sigma_log = std::fabs(std::log(a.m_mps_per_g / b.m_mps_per_g)) / std::sqrt(2.0);
      training.c_sigma_mps = std::fabs(a.c_mps - b.c_mps) / std::sqrt(2.0);
    } catch (const InputError&) {
      // A half the smoother cannot fit leaves the spread unmeasured (NaN): the defaults stand.
    }
  }
  return training;
}

}  // namespace reckon
