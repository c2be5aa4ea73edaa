#include "eval/compare.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>

#include "core/choice.h"
#include "core/error.h"
#include "core/io/deployment.h"
#include "core/io/output.h"
#include "core/io/ranges.h"
#include "core/io/run_record.h"
#include "core/io/study.h"
#include "core/parallel.h"
#include "core/prep/speed_model.h"
#include "core/progress.h"
#include "eval/battery.h"
#include "eval/compare_stages.h"

namespace reckon {
namespace fs = std::filesystem;

std::string ToString(TrackSelection tracks) {
  switch (tracks) {
    case TrackSelection::kNone: return "none";
    case TrackSelection::kTable: return "table";
    case TrackSelection::kAll: return "all";
  }
  return "?";
}

bool ParseTrackSelection(const std::string& text, TrackSelection* tracks) {
  return ParseChoice(text, {TrackSelection::kNone, TrackSelection::kTable, TrackSelection::kAll}, tracks);
}

bool CompareOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (fixes_per_hour.empty()) return fail("--fixes-per-hour needs at least one rate");
  for (double r : fixes_per_hour) {
    if (!kFixRateRange_per_h.Contains(r)) return fail("fix rates must be in " + kFixRateRange_per_h.Text() + " per hour");
  }
  if (std::find(fixes_per_hour.begin(), fixes_per_hour.end(), table_fixes_per_hour) == fixes_per_hour.end()) {
    return fail("--table-fixes-per-hour must be one of --fixes-per-hour");
  }
  if (fixed_speed_model && !train_on.empty()) return fail("give --speed-model or --train-on, not both");
  if (fixed_speed_model && !(kSpeedSlopeRange_mps_per_g.Contains(speed_model.m_mps_per_g) &&
                             kSpeedInterceptRange_mps.Contains(speed_model.c_mps))) {
    return fail("--speed-model M,C needs M in " + kSpeedSlopeRange_mps_per_g.Text() + " and C in " +
                kSpeedInterceptRange_mps.Text());
  }
  if (!kFractionRange.Contains(outlier_fraction)) return fail("--outlier-fraction must be in [0, 1]");
  if (!(kOutlierDisplacementRange_m.Contains(outlier_min_m) && kOutlierDisplacementRange_m.Contains(outlier_max_m) &&
        outlier_min_m <= outlier_max_m)) {
    return fail("need 0 <= --outlier-min-m <= --outlier-max-m <= 100000 m");
  }
  std::string why;
  if (smoother && !smoother_options.IsValid(&why)) return fail("smoother options: " + why);
  if (make_figures && !figures.IsValid(&why)) return fail("figure options: " + why);
  return true;
}

std::vector<MethodSpec> ComparedMethods(const CompareOptions& o) {
  std::vector<MethodSpec> m = {{"gps", Method::kGps}, {"dr", Method::kDr}, {"dcdr", Method::kDcdr}};
  if (o.smoother) {
    m.push_back({"smoother", Method::kSmoother, false, false});
    m.push_back({"smoother_selfcal", Method::kSmoother, true, false});
  }
  if (o.outlier_fraction > 0.0) {
    m.push_back({"gps_outliers", Method::kGps, false, true});
    m.push_back({"dcdr_outliers", Method::kDcdr, false, true});
    if (o.smoother) m.push_back({"smoother_outliers", Method::kSmoother, false, true});
  }
  return m;
}

namespace compare_stages {

std::string ReasonOf(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr || dynamic_cast<const fs::filesystem_error*>(&e) != nullptr) {
    return e.what();
  }
  return std::string("internal error: ") + e.what() + " (please report it with the command line)";
}

// 1. Read and prepare every deployment (in parallel: reading dominates).
void ReadTrials(const Study& study, unsigned threads, Comparison* c) {
  c->trials.resize(study.entries.size());
  Progress progress("reading", c->trials.size());
  ParallelFor(c->trials.size(), threads, &progress, [&](std::size_t i) {
    const StudyEntry& e = study.entries[i];
    Trial& t = c->trials[i];
    t.path = e.path;
    try {
      if (!e.problem.empty()) throw InputError(e.problem);
      t.data = Prepare(ReadDeployment(e.path, c->o.overrides));
    } catch (const std::exception& error) {
      t.failure = ReasonOf(error);
      t.scored = false;
      return;
    }
    t.individual = !e.individual.empty() ? e.individual : t.data.individual;
    t.trial = !e.trial.empty() ? e.trial : (!t.data.trial.empty() ? t.data.trial : t.data.id);
    t.truth = AsTrackPoints(t.data.truth_1hz);
    try {
      t.own_fit = FitSpeedModel(t.data.epochs, t.data.id);
    } catch (const InputError&) {
      t.own_fit = SpeedModel{};  // No dense GPS speed: no self-calibration reference for this trial.
    }
  });
  for (const StudyEntry& e : study.entries) {
    for (const std::string& f : DeploymentFiles(e.path)) c->inputs.push_back(f);
  }
  std::set<std::pair<std::string, std::string>> seen;
  std::set<std::string> ids;
  for (const Trial& t : c->trials) {
    if (!t.failure.empty()) {
      c->failures.push_back({t.path, "reading", kNaN, t.failure});
      continue;
    }
    // A duplicate id or trial is the manifest's fault, not one deployment's: it stops the study.
    if (!ids.insert(t.data.id).second) {
      throw InputError("study " + study.source + ": two deployments have the id '" + t.data.id +
                       "' (their outputs would overwrite each other); give each a distinct `id`");
    }
    if (!seen.insert({t.individual, t.trial}).second) {
      throw InputError("study " + study.source + ": individual " + t.individual + " has two deployments with trial '" +
                       t.trial + "'; give each trial a distinct `trial`");
    }
    c->by_individual[t.individual].push_back(t.trial);
    c->has_truth = c->has_truth || !t.data.true_path.empty();
  }
  if (c->by_individual.empty()) {
    std::string reasons;
    for (const Failure& f : c->failures) reasons += "\n  " + f.deployment + ": " + f.reason;
    throw InputError("study " + study.source + ": no deployment could be read:" + reasons);
  }
}

}  // namespace compare_stages

using namespace compare_stages;

CompareResult CompareStudy(const std::string& study_path, const CompareOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("reckon compare: " + why);
  CompareResult r(o);
  r.threads = WorkerThreads(o.threads);
  const Study study = LoadStudy(study_path);
  r.study_name = study.name;
  Comparison& c = r.c;
  ReadTrials(study, r.threads, &c);
  AssignSpeedModels(r.threads, &c);
  ScoreAll(r.threads, &c);
  r.results = PoolResults(c);

  const BatteryModel battery;
  Table1Options table;
  table.fixes_per_hour = o.table_fixes_per_hour;
  table.seed = o.seed;
  r.table_md = Table1Markdown(r.results, table);
  if (c.has_truth) {
    table.reference = Reference::kTruePath;
    r.table_true_md = Table1Markdown(r.results, table);
  }
  nlohmann::json& summary = r.summary;
  summary = SummaryJson(r.results, o.seed, battery);
  summary["speed_model_source"] = c.model_source;
  summary["training_trials"] = c.training;
  summary["speed_models"] = c.speed_models;
  summary["smoother_prior_spread"] = c.prior_spread;
  for (const Item& it : c.items) r.unscorable += it.methods.empty() || !it.methods[0].scored ? 1 : 0;
  summary["trial_rates_unscorable"] = r.unscorable;
  r.nothing_scored = NothingScoredReason(c);
  summary["nothing_scored"] = r.nothing_scored.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.nothing_scored);
  AddSmootherDiagnostics(c, &summary);
  AddReferenceDiagnostics(c, &summary);
  summary["failures"] = FailuresJson(c.failures);
  for (const Trial& t : c.trials) r.scored += t.scored && r.nothing_scored.empty() ? 1 : 0;
  std::sort(c.inputs.begin(), c.inputs.end());
  c.inputs.erase(std::unique(c.inputs.begin(), c.inputs.end()), c.inputs.end());
  return r;
}

}  // namespace reckon
