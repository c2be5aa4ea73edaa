// Problem preparation (graph/internal/preparation.h).
#include "graph/internal/preparation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "graph/internal/context.h"
#include "graph/internal/noise_scale.h"
#include "graph/internal/odometry.h"

namespace reckon::graph_internal {

namespace {


std::string Num(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

// The fixes inside the epochs' span [t0, t1] (prep.used, prep.fix_times_s); the others are counted.
void ChooseFixes(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes, Preparation* prep) {
  const double t0 = SpanStart(epochs), t1 = SpanEnd(epochs);
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    if (fixes[i].t_s >= t0 && fixes[i].t_s <= t1) {
      prep->used.push_back(i);
      prep->fix_times_s.push_back(fixes[i].t_s);
    } else {
      ++prep->outside;
    }
  }
  if (prep->used.empty()) {
    throw InputError("smoother: none of the " + std::to_string(fixes.size()) + " fixes lies within the epochs (" +
                     Num(t0) + " to " + Num(t1) + " s): check that GPS and sensors share one clock (Unix seconds)");
  }
  if (prep->self_calibrated && prep->used.size() < 2) {
    throw InputError("smoother: self-calibration needs at least 2 fixes within the epochs (found " +
                     std::to_string(prep->used.size()) +
                     "): give a prior speed model from a training trial, or more fixes");
  }
}

// The median VeDBA of the moving epochs, 0 when none moves.
double TypicalVedba(const std::vector<Epoch>& epochs) {
  std::vector<double> moving;
  for (const Epoch& e : epochs) {
    if (!e.stationary) moving.push_back(e.vedba_g);
  }
  if (moving.empty()) return 0.0;
  std::nth_element(moving.begin(), moving.begin() + moving.size() / 2, moving.end());
  return moving[moving.size() / 2];
}

// The segments collapsed at the initial guess with the error's shape fitted to their closures
// (EstimateAcrossTrackScale), which *prep records: the level is estimated on these.
std::vector<OdometrySums> SegmentsWithFittedShape(const SmootherContext& ctx, const WeightingModel& at_init,
                                                  Preparation* prep) {
  const SmootherOptions& options = ctx.options;
  std::vector<OdometrySums> segments =
      CollapseSegments(ctx.epochs, prep->fix_times_s, at_init, options, ctx.num_threads);
  if (!options.estimate_across_track_scale) return segments;
  WeightingModel along_only = at_init;
  along_only.across_track_scale = 0.0;
  const AcrossTrackShape shape = EstimateAcrossTrackScale(
      ctx, segments,
      [&] {
        prep->shape_along_segments =
            CollapseSegments(ctx.epochs, prep->fix_times_s, along_only, options, ctx.num_threads);
        return prep->shape_along_segments;
      },
      std::vector<double>(prep->used.size(), prep->init.bias_rad), prep->init.m_mps_per_g, prep->init.c_mps);
  prep->across_track_scale = shape.scale;
  prep->across_track_source = shape.source;
  prep->across_track_fitted = shape.fitted;
  // The passes refit the shape on these same closures (RefitAcrossTrackScale); elsewhere they are not kept.
  if (shape.fitted) {
    prep->shape_full_segments = segments;
  } else {
    prep->shape_along_segments.clear();
  }
  if (shape.scale == options.across_track_scale) return segments;
  WeightingModel shaped = at_init;
  shaped.across_track_scale = shape.scale;
  return CollapseSegments(ctx.epochs, prep->fix_times_s, shaped, options, ctx.num_threads);
}

// The closed-form initial guess from two fixes on, and the variance factor of the odometry at it; with one fix the
// prior (or default) speed model and the prior bias.
void InitialGuessAndNoiseScale(const SmootherContext& ctx, Preparation* prep) {
  const std::size_t k = prep->used.size();
  const SmootherOptions& options = ctx.options;
  prep->across_track_scale = options.across_track_scale;
  if (k < 2) {
    prep->init.m_mps_per_g = prep->reference.m_mps_per_g;
    prep->init.c_mps = prep->reference.c_mps;
    prep->init.bias_rad = options.bias_prior_mean_rad;
    prep->init.note = "one fix: prior speed model and prior bias";
    return;
  }
  const WeightingModel w{prep->reference.m_mps_per_g, prep->reference.c_mps, 1.0, options.across_track_scale};
  const std::vector<OdometrySums> segs =
      CollapseSegments(ctx.epochs, prep->fix_times_s, w, options, ctx.num_threads);
  std::vector<Eigen::Vector2d> disp(k - 1);
  std::vector<double> var(k - 1);
  for (std::size_t i = 0; i + 1 < k; ++i) {
    const LocalFix& a = ctx.fixes[prep->used[i]];
    const LocalFix& b = ctx.fixes[prep->used[i + 1]];
    disp[i] = Eigen::Vector2d(b.east_m - a.east_m, b.north_m - a.north_m);
    var[i] = std::pow(FixSigma(a, options), 2) + std::pow(FixSigma(b, options), 2);
  }
  prep->init = InitialiseFromSegments(segs, disp, var, prep->reference, prep->typical_vedba_g);
  const WeightingModel at_init{prep->init.m_mps_per_g, prep->init.c_mps, 1.0, options.across_track_scale};
  // The error's shape first (across against along track), then its level with that shape.
  const std::vector<OdometrySums> segments = SegmentsWithFittedShape(ctx, at_init, prep);
  const NoiseScales scales = EstimateNoiseScale(ctx, segments, std::vector<double>(k, prep->init.bias_rad),
                                                prep->init.m_mps_per_g, prep->init.c_mps);
  prep->noise_scale = scales.odometry;
  prep->redundancy_noise_scale_cap = scales.redundancy_cap;
  prep->noise_source = scales.source;
  prep->noise_from_short_closures = scales.from_short_closures;
}

// The priors on log m and c: weak and centred on the data's own closed-form fit when self-calibrating, else the
// training fit's with the configured widths.
void SetSpeedModelPriors(const SmootherOptions& options, const SpeedModel* prior, Preparation* prep) {
  if (prep->self_calibrated) {
    prep->log_m_mean = std::log(prep->init.m_mps_per_g);
    prep->log_m_sigma = options.selfcal_m_sigma_log;
    prep->c_mean = prep->init.c_mps;
    prep->c_sigma = options.selfcal_c_sigma_mps;
  } else {
    prep->log_m_mean = std::log(prior->m_mps_per_g);
    prep->log_m_sigma = options.m_prior_sigma_log;
    prep->c_mean = prior->c_mps;
    prep->c_sigma = options.c_prior_sigma_mps;
  }
}

}  // namespace

void CheckSmootherInput(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                        const SmootherOptions& options, const SpeedModel* prior) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw InputError("smoother options: " + error + "; correct the option (defaults in graph/smoother_options.h)");
  }
  if (epochs.empty()) {
    throw InputError(
        "smoother: no epochs: dead reckoning needs 2 s epochs; build them from the accelerometer and magnetometer "
        "(reckon epochs) or supply epochs.csv");
  }
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    const Epoch& e = epochs[i];
    // Built only when a check fails: formatting it for every epoch cost about 0.7 µs each (a tenth of a month's run).
    const auto at = [&] { return "smoother: epoch " + std::to_string(i) + " (t = " + Num(e.t_s) + " s)"; };
    if (!std::isfinite(e.t_s) || !(std::isfinite(e.dt_s) && e.dt_s > 0.0)) {
      throw InputError(at() + ": time or length is not finite and positive; rebuild the epochs");
    }
    if (!std::isfinite(e.vedba_g) || e.vedba_g < 0.0 || !std::isfinite(e.heading_rad)) {
      throw InputError(at() +
                       ": VeDBA or heading is missing (NaN) or VeDBA is negative; drop such epochs (a sensor "
                       "gap) before smoothing");
    }
    if (i > 0) {
      const Epoch& p = epochs[i - 1];
      if (e.t_s < p.t_s + p.dt_s - kEpochOverlapTolerance_s) {
        throw InputError(at() + ": starts before epoch " + std::to_string(i - 1) + " ends (" + Num(p.t_s + p.dt_s) +
                         " s): epochs must be sorted by time and must not overlap; sort them and drop duplicates");
      }
    }
  }
  if (fixes.empty()) {
    throw InputError(
        "smoother: no GPS fixes: positions are unobservable from dead reckoning alone; supply at least one fix "
        "(two for self-calibration), or lower the accuracy filter (--max-h-acc-m) if all were dropped");
  }
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const LocalFix& f = fixes[i];
    const auto at = [&] { return "smoother: fix " + std::to_string(i) + " (t = " + Num(f.t_s) + " s)"; };
    if (!std::isfinite(f.t_s) || !std::isfinite(f.east_m) || !std::isfinite(f.north_m)) {
      throw InputError(at() + ": time or position is not finite; drop the fix");
    }
    // 0 is a module's report (the readers take [0, 10000] m): FixSigma floors it at fix_sigma_floor_m.
    if (!(std::isnan(f.h_acc_m) || f.h_acc_m >= 0.0)) {
      throw InputError(at() + ": h_acc_m must be >= 0 or missing (NaN); fix or drop the accuracy column");
    }
    if (i > 0 && !(f.t_s > fixes[i - 1].t_s)) {
      throw InputError(at() + ": fixes must be strictly increasing in time (fix " + std::to_string(i - 1) + " is at " +
                       Num(fixes[i - 1].t_s) + " s); sort them and drop duplicates");
    }
  }
  if (prior != nullptr &&
      !(std::isfinite(prior->m_mps_per_g) && prior->m_mps_per_g > 0.0 && std::isfinite(prior->c_mps))) {
    throw InputError("smoother: the prior speed model has m = " + Num(prior->m_mps_per_g) +
                     ", c = " + Num(prior->c_mps) +
                     ": m must be > 0 and c finite; refit the training trial or self-calibrate "
                     "(no prior)");
  }
}

double FixSigma(const LocalFix& fix, const SmootherOptions& options) {
  // h_acc is the radial 1-σ (DRMS, sqrt(σ_e² + σ_n²)); a round error has per-axis σ = h_acc/√2.
  const double s = std::isfinite(fix.h_acc_m) ? fix.h_acc_m / std::sqrt(2.0) : options.fix_sigma_missing_m;
  return std::max(s, options.fix_sigma_floor_m);
}

Preparation PrepareProblem(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                           const SmootherOptions& options, const SpeedModel* prior, int num_threads) {
  CheckSmootherInput(epochs, fixes, options, prior);
  Preparation prep;
  prep.self_calibrated = prior == nullptr;
  ChooseFixes(epochs, fixes, &prep);
  prep.typical_vedba_g = TypicalVedba(epochs);
  prep.reference = prior ? *prior : SpeedModel{options.default_m_mps_per_g, options.default_c_mps, kNaN, 0};
  // The stages read the preparation through a context; what they read of it (the fixes used) is set by now.
  const SmootherContext ctx{epochs, fixes, options, prep, num_threads};
  InitialGuessAndNoiseScale(ctx, &prep);
  SetSpeedModelPriors(options, prior, &prep);
  return prep;
}

void SummarizePreparation(const Preparation& prep, std::size_t epochs, SmootherSummary* summary) {
  summary->epochs = epochs;
  summary->fixes_used = prep.used.size();
  summary->fixes_outside = prep.outside;
  summary->self_calibrated = prep.self_calibrated;
  summary->initialiser = prep.init.note;
  summary->init_m_mps_per_g = prep.init.m_mps_per_g;
  summary->init_c_mps = prep.init.c_mps;
  summary->init_bias_rad = prep.init.bias_rad;
  summary->noise_source = prep.noise_source;
  summary->noise_from_short_closures = prep.noise_from_short_closures;
  summary->across_track_scale = prep.across_track_scale;
  summary->across_track_source = prep.across_track_source;
  summary->across_track_fitted = prep.across_track_fitted;
}

}  // namespace reckon::graph_internal
