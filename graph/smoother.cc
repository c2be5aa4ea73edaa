// The collapsed smoother (graph/smoother.h): one node (position, bias) per fix, one odometry link per segment.
#include "graph/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <utility>

#include "core/error.h"
#include "core/pages.h"
#include "core/time.h"
#include "graph/internal/chain_marginals.h"
#include "graph/internal/context.h"
#include "graph/internal/odometry.h"
#include "graph/internal/passes.h"
#include "graph/internal/preparation.h"
#include "graph/internal/recovery.h"
#include "graph/internal/shape_choice.h"
#include "graph/internal/smoother_problem.h"
#include "graph/internal/solution.h"

namespace reckon {

using graph_internal::ChainMarginals;
using graph_internal::CollapsedSolution;
using graph_internal::CollapseSegments;
using graph_internal::FixNodeView;
using graph_internal::Formulation;
using graph_internal::OdometrySums;
using graph_internal::PassState;
using graph_internal::Preparation;
using graph_internal::ProblemSpec;
using graph_internal::ProblemState;
using graph_internal::SmootherContext;
using graph_internal::WeightingModel;

namespace {

// Trust-region iterations per pass when training on a whole 1 Hz trial (TrainSpeedModelByDisplacement).
constexpr int kTrainingMaxIterations = 1000;

// A fix whose segments on both sides the initialiser weights below this starts on the DR path, not on itself.
constexpr double kInitOutlierWeight = 0.1;

// The epochs that carry odometry. An epoch whose VeDBA or heading is undefined (the collar's x axis vertical, a
// sensor fault) carries none: it becomes a gap, as dead reckoning holds over it, rather than stopping the whole
// deployment. Returns all_epochs itself when every epoch has both, else *kept filled with the others.
const std::vector<Epoch>& EpochsWithOdometry(const std::vector<Epoch>& all_epochs, std::vector<Epoch>* kept) {
  const auto no_odometry = [](const Epoch& e) {
    return std::isfinite(e.t_s) && (!std::isfinite(e.vedba_g) || !std::isfinite(e.heading_rad));
  };
  if (!std::any_of(all_epochs.begin(), all_epochs.end(), no_odometry)) return all_epochs;
  std::copy_if(all_epochs.begin(), all_epochs.end(), std::back_inserter(*kept),
               [&](const Epoch& e) { return !no_odometry(e); });
  return *kept;
}

// The collapsed layout: node k and bias k belong to used fix k, link s is the odometry of segment s (fix s to
// s + 1), and the fix nodes' covariances come from the selected inversion of the chain (ChainMarginals).
class Collapsed : public Formulation {
 public:
  // segments: at the initial guess's noise model; pass 0 uses them as they are.
  Collapsed(const SmootherContext& ctx, std::vector<OdometrySums> segments, SmootherSummary* summary)
      : ctx_(ctx), segments_(std::move(segments)), summary_(summary) {}

  void AddLinks(const WeightingModel& weighting, int pass, ProblemSpec* spec) override {
    // The pass before's marginals are not read once a pass begins (its view holds what the tests use): given back
    // now, their 260 bytes a fix are not held through this pass's solve, which sets the run's peak on a year.
    marginals_ = ChainMarginals{};
    have_marginals_ = false;
    if (pass > 0) {
      segments_ = CollapseSegments(ctx_.epochs, ctx_.prep.fix_times_s, weighting, ctx_.options, ctx_.num_threads);
    }
    const std::size_t k = ctx_.prep.used.size();
    spec->num_nodes = k;
    spec->links.reserve(k);  // At its size: grown by doubling it would hold two copies at once.
    for (std::size_t s = 0; s + 1 < k; ++s) {
      spec->links.push_back({s, s + 1, s, segments_[s], graph_internal::WhiteningOf(segments_[s].q)});
    }
  }

  bool FixCovariances(const ProblemSpec& spec, ProblemState* state, ceres::Problem* problem,
                      FixNodeView* view) override {
    const std::size_t k = ctx_.prep.used.size();
    const auto t_unc = std::chrono::steady_clock::now();
    graph_internal::ChainBlocks information;
    have_marginals_ = graph_internal::ChainInformation(spec, *state, *problem, &information) &&
                      graph_internal::ComputeChainMarginals(information, k, &marginals_);
    summary_->time_uncertainty_s += Seconds(t_unc);
    if (!have_marginals_) return false;
    for (std::size_t i = 0; i < k; ++i) {
      view->covariance.push_back(marginals_.node[i].block<2, 2>(0, 0));
      if (i + 1 < k) view->cross_next.push_back(marginals_.next[i].block<2, 2>(0, 0));
      if (i + 2 < k) view->cross_next2.push_back(marginals_.next2[i].block<2, 2>(0, 0));
    }
    return true;
  }

  const std::vector<OdometrySums>& segments() const { return segments_; }
  /// The last pass's marginals; nullptr when they could not be computed.
  const ChainMarginals* marginals() const { return have_marginals_ ? &marginals_ : nullptr; }

 private:
  const SmootherContext& ctx_;
  std::vector<OdometrySums> segments_;
  SmootherSummary* summary_;
  ChainMarginals marginals_;
  bool have_marginals_ = false;
};

// The initial state: each node on its fix (or, for a fix the initialiser found suspicious on both sides, on the DR
// path from the previous node), the initial guess's bias everywhere and its speed model. Node k is fix k.
void InitialState(const SmootherContext& ctx, const std::vector<OdometrySums>& segments, PassState* pass) {
  const Preparation& prep = ctx.prep;
  const std::size_t k = prep.used.size();
  ProblemState& state = pass->state;
  state.positions.resize(2 * k);
  state.bias.assign(k, prep.init.bias_rad);
  state.log_m = std::log(prep.init.m_mps_per_g);
  state.c_mps = prep.init.c_mps;
  pass->fix_nodes.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    pass->fix_nodes[i] = i;
    const LocalFix& f = ctx.fixes[prep.used[i]];
    state.positions[2 * i] = f.east_m;
    state.positions[2 * i + 1] = f.north_m;
    const auto& w = prep.init.segment_weight;
    const bool suspicious =
        i > 0 && i - 1 < w.size() && w[i - 1] < kInitOutlierWeight && (i >= w.size() || w[i] < kInitOutlierWeight);
    if (suspicious) {
      const Eigen::Vector2d p = Eigen::Vector2d(state.positions[2 * i - 2], state.positions[2 * i - 1]) +
                                graph_internal::Rotation(prep.init.bias_rad) *
                                    segments[i - 1].Mean(state.m(), state.c_mps);
      state.positions[2 * i] = p.x();
      state.positions[2 * i + 1] = p.y();
    }
  }
}

// The track, the verdicts on the fixes and the speed model from the last pass. With give_back_epochs the recovery
// gives ctx.epochs' pages back as it passes them: nothing reads them afterwards.
void Finish(const SmootherContext& ctx, const PassState& pass, const Collapsed& collapsed, bool give_back_epochs,
            SmootherResult* result) {
  const ChainMarginals* marginals = collapsed.marginals();
  const CollapsedSolution solution{pass.state, collapsed.segments(), pass.weighting,
                                   ctx.options.compute_uncertainty ? marginals : nullptr};
  graph_internal::RecoverTrack(ctx, solution, give_back_epochs, &result->track);
  graph_internal::Uncertainty uncertainty;
  if (marginals) {
    for (const auto& n : marginals->node) uncertainty.bias_sigma_rad.push_back(std::sqrt(std::max(0.0, n(2, 2))));
    uncertainty.speed_model = &marginals->speed_model;
  }
  graph_internal::FillSolution(ctx, pass, uncertainty, result);
  result->speed_model.n = ctx.epochs.size();
}

// One run: the preparation, the passes and the track, with the shape as the options say. epochs_given_up: the
// caller frees all_epochs once Smooth returns.
SmootherResult SmoothOnce(const std::vector<Epoch>& all_epochs, const std::vector<LocalFix>& fixes,
                          const SmootherOptions& options, const SpeedModel* prior, bool epochs_given_up) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Epoch> kept, on_scale;
  // A trained speed curve bends the VeDBA before anything reads it (graph/vedba_curve.h).
  const std::vector<Epoch>& epochs = EpochsWithOdometry(
      options.vedba_curve.IsIdentity() ? all_epochs : (on_scale = OnCurveScale(all_epochs, options.vedba_curve)),
      &kept);
  SmootherResult result;
  result.summary.epochs_without_odometry = all_epochs.size() - epochs.size();
  result.track.method = "smoother";
  SmootherSummary& sum = result.summary;
  sum.formulation = "collapsed";

  const Preparation prep = graph_internal::PrepareProblem(epochs, fixes, options, prior, options.num_threads);
  graph_internal::SummarizePreparation(prep, epochs.size(), &sum);
  const SmootherContext ctx{epochs, fixes, options, prep, options.num_threads};
  // The passes start from the error's shape the preparation found (PassState::shape).
  PassState pass = graph_internal::StartPasses(prep);
  Collapsed collapsed(ctx, CollapseSegments(epochs, prep.fix_times_s, pass.weighting, options, options.num_threads),
                      &sum);
  InitialState(ctx, collapsed.segments(), &pass);
  sum.time_prepare_s = Seconds(t_start);

  const auto t_solve = std::chrono::steady_clock::now();
  graph_internal::RunPasses(ctx, &collapsed, &pass, &sum);
  sum.speed_residuals = pass.spec.speeds.size();
  sum.course_residuals = pass.spec.courses.size();
  sum.time_solve_s = Seconds(t_solve) - sum.time_uncertainty_s;

  const auto t_rec = std::chrono::steady_clock::now();
  // The solve's small allocations are freed by now; the track about to be allocated is the run's largest vector.
  ReturnFreedHeap();
  // The epochs walked can be given back where nothing reads them after this run: a copy of this run's own, or the
  // caller's given up where the shape's choice will not run the smoother on them again (it runs only where the
  // shape was fitted: ChooseShapeByHeldOutFixes).
  const bool own_copy = &epochs != &all_epochs;
  const bool last_run = !options.choose_shape_by_held_out_fixes || !prep.across_track_fitted;
  Finish(ctx, pass, collapsed, own_copy || (epochs_given_up && last_run), &result);
  sum.time_recover_s = Seconds(t_rec);
  sum.time_total_s = Seconds(t_start);
  return result;
}

// Smooth on epochs kept or given up.
SmootherResult SmoothOn(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                        const SmootherOptions& options, const SpeedModel* prior, bool epochs_given_up) {
  const auto t_start = std::chrono::steady_clock::now();
  SmootherResult run = SmoothOnce(epochs, fixes, options, prior, epochs_given_up);
  if (!options.choose_shape_by_held_out_fixes) {
    run.summary.speed_choice = "not chosen (the shape's choice is off)";
    return run;
  }
  const graph_internal::ShapeSolver solve = [&](const std::vector<LocalFix>& f, const SmootherOptions& o) {
    return SmoothOnce(epochs, f, o, prior, false);
  };
  SmootherResult out =
      graph_internal::ChooseShapeByHeldOutFixes(fixes, options, std::move(run), solve, prior != nullptr);
  out.summary.time_total_s = Seconds(t_start);
  return out;
}

}  // namespace

SmootherResult Smooth(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                      const SmootherOptions& options, const SpeedModel* prior) {
  return SmoothOn(epochs, fixes, options, prior, false);
}

SmootherResult Smooth(std::vector<Epoch>&& epochs, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                      const SpeedModel* prior) {
  const std::vector<Epoch> given_up = std::move(epochs);  // Freed on return, whatever happens.
  return SmoothOn(given_up, fixes, options, prior, true);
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
  options->vedba_curve = training.curve.curve;
  if (std::isfinite(fix_spacing_s)) options->fallback_noise_scale = training.noise.At(fix_spacing_s);
  if (std::isfinite(training.m_sigma_log) && std::isfinite(training.c_sigma_mps)) {
    options->m_prior_sigma_log = std::max(kMinSpeedModelSpread, training.m_sigma_log);
    options->c_prior_sigma_mps = std::max(kMinSpeedModelSpread, training.c_sigma_mps);
  }
}

SmootherTraining TrainSmoother(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                               const SmootherOptions& given, const std::string& context) {
  SmootherTraining training;
  SmootherOptions options = given;
  options.vedba_curve = VedbaCurve{};
  SmootherResult r = SolveOnDenseFixes(epochs, fixes, options, context);
  // The curve needs the heading bias, which the first solve (on the plain line) gives; everything after is
  // measured on the curve's scale, where the trained smoother will use it.
  if (given.fit_vedba_curve) training.curve = FitVedbaCurve(epochs, fixes, r.bias);
  options.vedba_curve = training.curve.curve;
  if (!options.vedba_curve.IsIdentity()) r = SolveOnDenseFixes(epochs, fixes, options, context);
  training.speed_model = SpeedModelOf(r);
  DenseFit fit;
  fit.model = training.speed_model;
  for (const BiasSample& b : r.bias) {
    fit.bias_t_s.push_back(b.t_s);
    fit.bias_rad.push_back(b.bias_rad);
  }
  // The noise level on the curve's scale, where the smoother will run (Smooth bends the epochs itself).
  SmootherOptions unbent = options;
  unbent.vedba_curve = VedbaCurve{};
  const std::vector<Epoch> bent = options.vedba_curve.IsIdentity() ? std::vector<Epoch>{}
                                                                  : OnCurveScale(epochs, options.vedba_curve);
  training.noise = MeasureNoiseScale(bent.empty() ? epochs : bent, fixes, fit, unbent, kNoiseCalibrationSpans_s,
                                     context);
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
