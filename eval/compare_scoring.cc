#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
#include "core/prep/gps_prep.h"
#include "core/progress.h"
#include "core/splitmix.h"
#include "core/track.h"
#include "eval/compare_stages.h"

namespace reckon::compare_stages {
namespace {

void RunItem(const std::vector<Trial>& trials, const CompareOptions& o, const std::vector<MethodSpec>& methods,
             bool keep_tracks, Item* item) {
  const Trial& t = trials[item->trial];
  const double rate = o.fixes_per_hour[item->rate];
  const std::vector<LocalFix> fixes = FixesInsideEpochs(RegularFixSchedule(t.data.truth_1hz, rate), t.data.epochs);
  item->methods.resize(methods.size());
  if (fixes.size() < 2) return;  // Nothing between a first and a last fix to score.
  std::vector<LocalFix> noisy;
  std::vector<bool> injected;
  if (o.outlier_fraction > 0.0) {
    noisy = InjectOutliers(fixes, o.outlier_fraction, o.outlier_min_m, o.outlier_max_m,
                           MixSeeds(MixSeeds(o.seed, item->trial), item->rate), &injected);
  }
  const double t0 = fixes.front().t_s, t1 = fixes.back().t_s;
  if (!t.data.true_path.empty()) {
    item->reference_vs_true = ScoreTrack(Track{"gps_1hz", t.truth, {}}, t.data.true_path, t0, t1);
  }
  const std::string context = t.data.id + " at " + RateKey(rate) + " fixes/h";
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const MethodSpec& spec = methods[k];
    const std::vector<LocalFix>& use = spec.outliers ? noisy : fixes;
    MethodOutcome& out = item->methods[k];
    try {
      // The trained smoother also takes its DR noise level from the training trial, at this rate's fix spacing,
      // where its own few closures cannot set it; the self-calibrated one learns from its own fixes only. DR and
      // DCDR use the trial's regression; the trained smoother takes its prior.
      const bool smoother = spec.method == Method::kSmoother;
      SmootherOptions so = o.smoother_options;
      if (smoother && !spec.selfcal) ApplyTraining(t.training, 3600.0 / rate, &so);
      const SpeedModel* model = !smoother ? &t.model : spec.selfcal ? nullptr : &t.smoother_prior;
      SmootherResult r;
      out.track = RunMethod(spec.method, t.data, use, model, so, &r);
      if (smoother) {
        out.m = r.speed_model.m_mps_per_g;
        out.c = r.speed_model.c_mps;
        out.outliers_flagged = r.summary.outliers;
        out.noise_scale = r.summary.noise_scale;
        out.noise_from_short_closures = r.summary.noise_from_short_closures;
        out.across_track_scale = r.summary.across_track_scale;
        if (r.summary.shape_folds > 0) out.shape_choice = r.summary.shape_choice;
        if (std::isfinite(r.summary.speed_held_out_rms_m[1])) out.speed_choice = r.summary.speed_choice;
        if (spec.outliers) {
          for (std::size_t i = 0; i < r.fixes.size() && i < injected.size(); ++i) {
            out.outliers_caught += (injected[i] && r.fixes[i].outlier) ? 1 : 0;
          }
        }
      }
    } catch (const InputError& e) {
      throw InputError(context + ": " + spec.name + ": " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(context + ": " + spec.name + ": " + e.what());
    }
    out.track.method = spec.name;
    if (spec.outliers) out.outliers_injected = std::count(injected.begin(), injected.end(), true);
    out.vs_gps = ScoreTrack(out.track, t.truth, t0, t1);
    if (!t.data.true_path.empty()) out.vs_true = ScoreTrack(out.track, t.data.true_path, t0, t1);
    out.scored = out.vs_gps.n_seconds > 0;
    if (spec.method == Method::kSmoother) {
      CountCoverage(out.track, t.truth, t0, t1, &out.coverage_gps);
      CountCoverage(out.track, t.data.true_path, t0, t1, &out.coverage_true);
    }
    if (!keep_tracks) {
      out.track.points.clear();
      out.track.ellipses.clear();
    }
  }
  if (keep_tracks) item->fixes = fixes;
}

}  // namespace

// 3. Every (scored trial, rate) pair, all methods, in parallel; results land at their index, so the outcome does
// not depend on the thread count.
void ScoreAll(unsigned threads, Comparison* c) {
  const CompareOptions& o = c->o;
  for (std::size_t i = 0; i < c->trials.size(); ++i) {
    if (!c->trials[i].scored || !c->trials[i].failure.empty()) continue;
    for (std::size_t r = 0; r < o.fixes_per_hour.size(); ++r) {
      Item item;
      item.trial = i;
      item.rate = r;
      c->items.push_back(std::move(item));
    }
  }
  c->figure_trial = c->items.empty() ? 0 : c->items.front().trial;
  auto keep = [&](const Item& it) {
    const double rate = o.fixes_per_hour[it.rate];
    if (o.tracks == TrackSelection::kAll || (o.tracks == TrackSelection::kTable && rate == o.table_fixes_per_hour)) {
      return true;
    }
    return o.make_figures && it.trial == c->figure_trial && (rate == 2.0 || rate == 12.0);
  };
  Progress progress("scoring", c->items.size());
  ParallelFor(c->items.size(), threads, &progress, [&](std::size_t i) {
    Item& item = c->items[i];
    try {
      RunItem(c->trials, o, c->methods, keep(item), &item);
    } catch (const std::exception& error) {
      item.failure = ReasonOf(error);
      item.methods.assign(c->methods.size(), MethodOutcome{});  // None scored: every method keeps the same trials.
    }
  });
  for (const Item& item : c->items) {
    if (item.failure.empty()) continue;
    c->failures.push_back({c->trials[item.trial].data.id, "scoring", o.fixes_per_hour[item.rate], item.failure});
  }
}

// 4. Pool per individual (in the individuals' sorted order), one result per method and rate. Every method scores
// the same trials, so d_t agrees across a table row.
std::vector<MethodRateResult> PoolResults(const Comparison& c) {
  std::vector<MethodRateResult> results;
  for (std::size_t r = 0; r < c.o.fixes_per_hour.size(); ++r) {
    for (std::size_t k = 0; k < c.methods.size(); ++k) {
      MethodRateResult result;
      result.method = c.methods[k].name;
      result.fixes_per_hour = c.o.fixes_per_hour[r];
      for (const auto& [individual, names] : c.by_individual) {
        IndividualScore score;
        score.individual = individual;
        const auto trained = c.training.find(individual);
        score.trained_and_scored = trained != c.training.end() && names.size() == 1;
        if (c.methods[k].method != Method::kGps && !c.methods[k].selfcal && trained != c.training.end()) {
          score.training_trial = trained->second;
        }
        std::vector<TrackScore> vs_gps, vs_true;
        bool all_true = true;
        for (const Item& it : c.items) {
          const Trial& t = c.trials[it.trial];
          if (it.rate != r || t.individual != individual || !it.methods[k].scored) continue;
          score.trials_scored.push_back(t.trial);
          vs_gps.push_back(it.methods[k].vs_gps);
          vs_true.push_back(it.methods[k].vs_true);
          all_true = all_true && !t.data.true_path.empty();
        }
        if (vs_gps.empty()) continue;
        score.vs_gps = Pool(vs_gps);
        score.has_vs_true = all_true;
        if (all_true) score.vs_true = Pool(vs_true);
        result.individuals.push_back(score);
      }
      results.push_back(result);
    }
  }
  return results;
}

}  // namespace reckon::compare_stages
