// The error's shape chosen by held-out fixes (graph/internal/shape_choice.h).
#include "graph/internal/shape_choice.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
#include "core/track.h"

namespace reckon::graph_internal {
namespace {

// The interior fixes the run kept (used, not rejected, neither the first nor the last used fix), as input indices.
std::vector<std::size_t> KeptInteriorFixes(const SmootherResult& run) {
  std::vector<std::size_t> used;
  for (const FixResidual& f : run.fixes) {
    if (f.used) used.push_back(f.fix_index);
  }
  std::vector<std::size_t> out;
  for (std::size_t j = 1; j + 1 < used.size(); ++j) {
    if (!run.fixes[used[j]].rejected) out.push_back(used[j]);
  }
  return out;
}

// At most kMaxShapeFolds of them, evenly spread (all where there are no more).
std::vector<std::size_t> Folds(const std::vector<std::size_t>& kept) {
  if (kept.size() <= kMaxShapeFolds) return kept;
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < kMaxShapeFolds; ++j) out.push_back(kept[j * kept.size() / kMaxShapeFolds]);
  return out;
}

// A candidate at the held-out fixes: its RMS error, metres, and each fold's squared error over the track's 1-σ
// there, e²/sigma_m² (NaN where the runs gave no 1-σ).
struct HeldOut {
  double rms_m = kNaN;
  std::vector<double> error2_per_sigma2;
};

// Each held-out fix left out, the rest's track interpolated at its time. The folds share candidate.num_threads
// workers, each solve on one thread; each fold's error goes to its own slot and the slots are summed in order, so
// the result does not depend on the thread count.
HeldOut AtHeldOutFixes(const std::vector<LocalFix>& fixes, const std::vector<std::size_t>& folds,
                       const SmootherOptions& candidate, const ShapeSolver& solve) {
  SmootherOptions one_thread = candidate;
  one_thread.num_threads = 1;
  std::vector<double> error2(folds.size());
  HeldOut out;
  out.error2_per_sigma2.assign(folds.size(), kNaN);
  ParallelFor(folds.size(), static_cast<unsigned>(std::max(1, candidate.num_threads)), nullptr, [&](std::size_t i) {
    const std::size_t k = folds[i];
    std::vector<LocalFix> rest = fixes;
    rest.erase(rest.begin() + static_cast<long>(k));
    const TrackPoint p = InterpolateTrack(solve(rest, one_thread).track.points, fixes[k].t_s);
    error2[i] = std::pow(p.east_m - fixes[k].east_m, 2) + std::pow(p.north_m - fixes[k].north_m, 2);
    if (p.sigma_m > 0.0) out.error2_per_sigma2[i] = error2[i] / (p.sigma_m * p.sigma_m);
  });
  double sum2 = 0.0;
  for (double e2 : error2) sum2 += e2;
  out.rms_m = std::sqrt(sum2 / static_cast<double>(folds.size()));
  return out;
}

// The factor on the 1-σ that makes the held-out errors' median e²/sigma_m² that of a round Gaussian (ln 2); 1 where
// a fold has no 1-σ.
double SigmaScale(std::vector<double> error2_per_sigma2) {
  for (double q : error2_per_sigma2) {
    if (!std::isfinite(q)) return 1.0;
  }
  const std::size_t n = error2_per_sigma2.size(), mid = n / 2;
  std::nth_element(error2_per_sigma2.begin(), error2_per_sigma2.begin() + static_cast<long>(mid),
                   error2_per_sigma2.end());
  double median = error2_per_sigma2[mid];
  if (n % 2 == 0) {
    median = 0.5 * (median + *std::max_element(error2_per_sigma2.begin(), error2_per_sigma2.begin() + mid));
  }
  return median > 0.0 ? std::sqrt(median / std::log(2.0)) : 1.0;
}

// Every 1-σ of the track (sigma_m, and the ellipses' minor axes: their major follows from sigma_m) times `scale`.
void ScaleSigma(double scale, Track* track) {
  for (TrackPoint& p : track->points) p.sigma_m *= scale;
  for (EllipseShape& e : track->ellipses) e.minor_m = static_cast<float>(e.minor_m * scale);
}

}  // namespace

SmootherOptions CandidateOptions(const SmootherOptions& options, ShapeCandidate c) {
  SmootherOptions o = options;
  o.choose_shape_by_held_out_fixes = false;
  o.estimate_across_track_scale = c != kConfigured;
  o.refit_across_track_scale = c == kRefitted;
  return o;
}

SmootherOptions HeldSpeedOptions(const SmootherOptions& options) {
  SmootherOptions o = options;
  o.m_prior_sigma_log = kHeldSpeedModelSigma;
  o.c_prior_sigma_mps = kHeldSpeedModelSigma;
  return o;
}

SmootherResult ChooseShapeByHeldOutFixes(const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                                         SmootherResult run, const ShapeSolver& solve, bool speed_model_given) {
  SmootherSummary& sum = run.summary;
  // What every return without a choice says of the speed model; a choice made below says what it chose.
  sum.speed_choice = "not chosen (the shape is not chosen)";
  if (!sum.across_track_fitted) {
    sum.shape_choice = "not chosen (the shape is not fitted)";
    return run;
  }
  const std::vector<std::size_t> kept = KeptInteriorFixes(run);
  if (kept.size() < kMinShapeFolds) {
    sum.shape_choice = "not chosen (" + std::to_string(kept.size()) + " interior fixes kept, fewer than " +
                       std::to_string(kMinShapeFolds) + ")";
    return run;
  }
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<std::size_t> folds = Folds(kept);
  const ShapeCandidate ran = options.refit_across_track_scale ? kRefitted : kFirstFit;
  const bool calibrate = options.calibrate_sigma_by_held_out_fixes && options.compute_uncertainty;
  HeldOut held_out[3], held_speed;
  double rms[3] = {kNaN, kNaN, kNaN};
  ShapeCandidate best = ran;
  const bool judge_speed = options.choose_speed_by_held_out_fixes && speed_model_given;
  bool hold_speed = false;
  try {
    for (ShapeCandidate c : {ran, kRefitted, kFirstFit, kConfigured}) {
      if (!std::isnan(rms[c]) || (c == kRefitted && ran != kRefitted)) continue;
      SmootherOptions candidate = CandidateOptions(options, c);
      candidate.compute_uncertainty = calibrate;  // Without the calibration only the positions are read.
      held_out[c] = AtHeldOutFixes(fixes, folds, candidate, solve);
      rms[c] = held_out[c].rms_m;
      if (rms[c] < rms[best]) best = c;  // Strictly: a tie keeps the run already made.
    }
    if (judge_speed) {
      SmootherOptions candidate = HeldSpeedOptions(CandidateOptions(options, best));
      candidate.compute_uncertainty = calibrate;
      held_speed = AtHeldOutFixes(fixes, folds, candidate, solve);
      hold_speed = held_speed.rms_m < rms[best];  // Strictly, as above: a tie keeps the fitted model.
    }
  } catch (const InputError& e) {
    sum.shape_choice = std::string("not chosen (a held-out run failed: ") + e.what() + ")";
    return run;
  }
  SmootherOptions chosen = CandidateOptions(options, best);
  if (hold_speed) chosen = HeldSpeedOptions(chosen);
  SmootherResult out = best == ran && !hold_speed ? std::move(run) : solve(fixes, chosen);
  out.summary.shape_choice = kShapeCandidateNames[best];
  for (int c = 0; c < 3; ++c) out.summary.shape_held_out_rms_m[c] = rms[c];
  out.summary.shape_folds = folds.size();
  if (judge_speed) {
    out.summary.speed_choice = kSpeedCandidateNames[hold_speed ? 1 : 0];
    out.summary.speed_held_out_rms_m[0] = rms[best];
    out.summary.speed_held_out_rms_m[1] = held_speed.rms_m;
  } else {
    out.summary.speed_choice = speed_model_given ? "not chosen (off)" : "not chosen (no speed model given)";
  }
  if (calibrate) {
    const HeldOut& ran_held_out = hold_speed ? held_speed : held_out[best];
    out.summary.sigma_scale = SigmaScale(ran_held_out.error2_per_sigma2);
    ScaleSigma(out.summary.sigma_scale, &out.track);
  }
  out.summary.time_shape_choice_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace reckon::graph_internal
