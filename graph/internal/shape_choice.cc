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

// The candidate's RMS error at the held-out fixes, metres: each left out, the rest's track interpolated at its time.
// The folds share candidate.num_threads workers, each solve on one thread; each fold's error goes to its own slot
// and the slots are summed in order, so the result does not depend on the thread count.
double HeldOutRms(const std::vector<LocalFix>& fixes, const std::vector<std::size_t>& folds,
                  const SmootherOptions& candidate, const ShapeSolver& solve) {
  SmootherOptions one_thread = candidate;
  one_thread.num_threads = 1;
  std::vector<double> error2(folds.size());
  ParallelFor(folds.size(), static_cast<unsigned>(std::max(1, candidate.num_threads)), nullptr, [&](std::size_t i) {
    const std::size_t k = folds[i];
    std::vector<LocalFix> rest = fixes;
    rest.erase(rest.begin() + static_cast<long>(k));
    const TrackPoint p = InterpolateTrack(solve(rest, one_thread).track.points, fixes[k].t_s);
    error2[i] = std::pow(p.east_m - fixes[k].east_m, 2) + std::pow(p.north_m - fixes[k].north_m, 2);
  });
  double sum2 = 0.0;
  for (double e2 : error2) sum2 += e2;
  return std::sqrt(sum2 / static_cast<double>(folds.size()));
}

}  // namespace

SmootherOptions CandidateOptions(const SmootherOptions& options, ShapeCandidate c) {
  SmootherOptions o = options;
  o.choose_shape_by_held_out_fixes = false;
  o.estimate_across_track_scale = c != kConfigured;
  o.refit_across_track_scale = c == kRefitted;
  return o;
}

SmootherResult ChooseShapeByHeldOutFixes(const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                                         SmootherResult run, const ShapeSolver& solve) {
  SmootherSummary& sum = run.summary;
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
  double rms[3] = {kNaN, kNaN, kNaN};
  ShapeCandidate best = ran;
  try {
    for (ShapeCandidate c : {ran, kRefitted, kFirstFit, kConfigured}) {
      if (!std::isnan(rms[c]) || (c == kRefitted && ran != kRefitted)) continue;
      SmootherOptions candidate = CandidateOptions(options, c);
      candidate.compute_uncertainty = false;  // Only the positions at the held-out times are read.
      rms[c] = HeldOutRms(fixes, folds, candidate, solve);
      if (rms[c] < rms[best]) best = c;  // Strictly: a tie keeps the run already made.
    }
  } catch (const InputError& e) {
    sum.shape_choice = std::string("not chosen (a held-out run failed: ") + e.what() + ")";
    return run;
  }
  SmootherResult out = best == ran ? std::move(run) : solve(fixes, CandidateOptions(options, best));
  out.summary.shape_choice = kShapeCandidateNames[best];
  for (int c = 0; c < 3; ++c) out.summary.shape_held_out_rms_m[c] = rms[c];
  out.summary.shape_folds = folds.size();
  out.summary.time_shape_choice_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace reckon::graph_internal
