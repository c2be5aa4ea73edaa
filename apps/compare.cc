#include "apps/compare.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

#include "apps/common.h"
#include "apps/options.h"
#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "core/error.h"
#include "eval/evaluator.h"
#include "core/prep/gps_prep.h"
#include "core/io/output.h"
#include "core/io/output_tables.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/io/run_record.h"
#include "core/prep/speed_model.h"
#include "core/io/study.h"
#include "core/io/time_parse.h"
#include "graph/smoother.h"

namespace reckon::app {
namespace fs = std::filesystem;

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
  if (tracks != "none" && tracks != "table" && tracks != "all") return fail("--tracks must be none, table or all");
  if (smoother_prior != "displacement" && smoother_prior != "regression") {
    return fail("--smoother-prior must be displacement or regression");
  }
  std::string why;
  if (smoother && !smoother_options.IsValid(&why)) return fail("smoother options: " + why);
  if (make_figures && !figures.IsValid(&why)) return fail("figure options: " + why);
  return true;
}

namespace {

// Methods in table order. The "+outliers" variants run on the same fixes with some displaced.
struct MethodSpec {
  std::string name;
  bool smoother = false;
  bool selfcal = false;
  bool outliers = false;
};

std::vector<MethodSpec> Methods(const CompareOptions& o) {
  std::vector<MethodSpec> m = {{"gps"}, {"dr"}, {"dcdr"}};
  if (o.smoother) {
    m.push_back({"smoother", true, false, false});
    m.push_back({"smoother_selfcal", true, true, false});
  }
  if (o.outlier_fraction > 0.0) {
    m.push_back({"gps_outliers", false, false, true});
    m.push_back({"dcdr_outliers", false, false, true});
    if (o.smoother) m.push_back({"smoother_outliers", true, false, true});
  }
  return m;
}

struct Trial {
  PreparedDeployment data;
  std::vector<TrackPoint> truth;  // The 1 Hz GPS as track points.
  std::string individual, trial;
  bool scored = true;     // False for a training trial (when the individual has others).
  SpeedModel model;       // Speed model DR and DCDR use for it (the paper's regression on its training trial).
  SpeedModel smoother_prior;  // The trained smoother's prior on m, c (CompareOptions::smoother_prior).
  SpeedModel own_fit;     // Fit on its own 1 Hz GPS (the self-calibration reference); n = 0 if none.
  // What its training trial taught the trained smoother (graph/smoother.h ApplyTraining): the DR noise level, and
  // the speed model's spread pooled over the study's individuals (PooledSpread). Empty without a training trial.
  SmootherTraining training;
  std::string training_trial;
  std::string path;       // As the study lists it: names the deployment when reading it failed.
  std::string failure;    // Why this deployment left the study ("" = it did not); see Failure.
};

// One deployment (or one deployment at one rate) that could not be used, and why: reported, and the study goes on
// without it.
struct Failure {
  std::string deployment;  // Its id, or its path when it could not be read.
  std::string stage;       // "reading", "training" or "scoring".
  double fixes_per_hour = kNaN;  // The rate, for a scoring failure.
  std::string reason;
};

// The message of whatever was thrown: bad input and bugs alike leave one deployment out, not the study.
std::string ReasonOf(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr || dynamic_cast<const fs::filesystem_error*>(&e) != nullptr) {
    return e.what();
  }
  return std::string("internal error: ") + e.what() + " (please report it with the command line)";
}

struct MethodOutcome {
  bool scored = false;
  TrackScore vs_gps, vs_true;
  Track track;  // Kept only when it will be written or drawn.
  double m = kNaN, c = kNaN;  // The smoother's estimate.
  std::size_t outliers_flagged = 0, outliers_injected = 0, outliers_caught = 0;
  // Reference seconds scored, and those inside the track's 2DRMS circle (radius 2·sigma_m, sigma_m being the DRMS)
  // and inside its 95 % circle (radius k95·sigma_m), against the 1 Hz GPS and against the true path.
  std::size_t seconds_gps = 0, seconds_true = 0;
  std::size_t in_2drms_gps = 0, in_2drms_true = 0, in_95_gps = 0, in_95_true = 0;
};

// The 95 % circle of a round 2-D Gaussian in units of its DRMS: radius² / (2 s²) = −ln 0.05 with DRMS = s·√2, so
// radius = sqrt(−ln 0.05)·DRMS. (The 2DRMS circle holds 98.2 % of a round Gaussian, 95.4 % of a flat one.)
const double kCircle95PerDrms = std::sqrt(-std::log(0.05));

// Counts the reference seconds in [t0, t1] inside the track's 2DRMS and 95 % circles (interpolated in time).
void CountCoverage(const Track& track, const std::vector<TrackPoint>& reference, double t0, double t1,
                   std::size_t* in_2drms, std::size_t* in_95, std::size_t* seconds) {
  for (const TrackPoint& r : reference) {
    if (r.t_s < t0 || r.t_s > t1) continue;
    const TrackPoint p = InterpolateTrack(track.points, r.t_s);
    if (!std::isfinite(p.sigma_m)) continue;
    ++*seconds;
    const double error_m = std::hypot(p.east_m - r.east_m, p.north_m - r.north_m);
    *in_2drms += error_m <= 2.0 * p.sigma_m ? 1 : 0;
    *in_95 += error_m <= kCircle95PerDrms * p.sigma_m ? 1 : 0;
  }
}

struct Item {
  std::size_t trial = 0, rate = 0;
  std::vector<MethodOutcome> methods;
  // The 1 Hz GPS reference itself against the true path over the same interval (simulated trials only): how far the
  // paper's ground truth is from the truth, and so how far "vs GPS" and "vs true" can disagree.
  TrackScore reference_vs_true;  // n_seconds = 0 where there is no true path.
  std::vector<LocalFix> fixes;  // Kept when tracks are kept.
  std::string failure;  // Why a method could not run here; then no method is scored, so all score the same trials.
};

std::uint64_t Mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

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
                           Mix(Mix(o.seed, item->trial), item->rate), &injected);
  }
  const double t0 = fixes.front().t_s, t1 = fixes.back().t_s;
  if (!t.data.true_path.empty()) {
    item->reference_vs_true = ScoreTrack(Track{"gps_1hz", t.truth}, t.data.true_path, t0, t1);
  }
  const std::string context = t.data.id + " at " + RateKey(rate) + " fixes/h";
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const MethodSpec& spec = methods[k];
    const std::vector<LocalFix>& use = spec.outliers ? noisy : fixes;
    MethodOutcome& out = item->methods[k];
    try {
      if (spec.smoother) {
        // The trained smoother also takes its DR noise level from the training trial, at this rate's fix spacing,
        // where its own few closures cannot set it; the self-calibrated one learns from its own fixes only.
        SmootherOptions so = o.smoother_options;
        if (!spec.selfcal) ApplyTraining(t.training, 3600.0 / rate, &so);
        const SmootherResult r = Smooth(t.data.epochs, use, so, spec.selfcal ? nullptr : &t.smoother_prior);
        out.track = r.track;
        out.m = r.speed_model.m_mps_per_g;
        out.c = r.speed_model.c_mps;
        out.outliers_flagged = r.summary.outliers;
        if (spec.outliers) {
          for (std::size_t i = 0; i < r.fixes.size() && i < injected.size(); ++i) {
            out.outliers_caught += (injected[i] && r.fixes[i].outlier) ? 1 : 0;
          }
        }
      } else if (spec.name.rfind("gps", 0) == 0) {
        out.track = GpsAlone(use);
      } else if (spec.name == "dr") {
        out.track = DeadReckon(t.data.epochs, t.model, use.front());
      } else {
        DcdrSummary summary;
        out.track = Dcdr(t.data.epochs, t.model, use, &summary, t.data.id);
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
    if (spec.smoother) {
      CountCoverage(out.track, t.truth, t0, t1, &out.in_2drms_gps, &out.in_95_gps, &out.seconds_gps);
      CountCoverage(out.track, t.data.true_path, t0, t1, &out.in_2drms_true, &out.in_95_true, &out.seconds_true);
    }
    if (!keep_tracks) out.track.points.clear();
  }
  if (keep_tracks) item->fixes = fixes;
}

// Everything one comparison carries from stage to stage.
struct Comparison {
  explicit Comparison(const CompareOptions& options) : o(options), methods(Methods(options)) {}
  const CompareOptions& o;
  std::vector<MethodSpec> methods;
  std::vector<Trial> trials;
  std::map<std::string, std::vector<std::string>> by_individual;  // Individual → its trials, sorted by individual.
  std::map<std::string, std::string> training;                    // Individual → training trial (paper protocol).
  std::string model_source;
  std::vector<Item> items;
  std::size_t figure_trial = 0;  // The trial drawn in the Figure-5-style path plot.
  bool has_truth = false;        // Some trial has a simulated true path.
  std::vector<Failure> failures;  // In study order, then by rate: the same whatever the thread count.
  nlohmann::json speed_models = nlohmann::json::object();  // Per training set: the regression and the smoother prior.
  nlohmann::json prior_spread;  // The trained smoother's prior widths (PooledSpread), null with a fixed model.

  // Index of a method in `methods` and in every Item::methods; methods.size() when it is not run.
  std::size_t MethodIndex(const std::string& name) const {
    for (std::size_t k = 0; k < methods.size(); ++k) {
      if (methods[k].name == name) return k;
    }
    return methods.size();
  }
};

// 1. Read and prepare every deployment (in parallel: reading dominates).
void ReadTrials(const Study& study, unsigned threads, Comparison* c, RunRecord* record) {
  c->trials.resize(study.entries.size());
  Progress progress("reading", c->trials.size());
  ParallelFor(c->trials.size(), threads, &progress, [&](std::size_t i) {
    const StudyEntry& e = study.entries[i];
    Trial& t = c->trials[i];
    t.path = e.path;
    try {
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
    const std::string folder = fs::is_directory(e.path) ? e.path : fs::path(e.path).parent_path().string();
    for (const std::string& f : FilesUnder(folder)) record->inputs.push_back(f);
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

// The trained smoother's prior widths on log m and c: the root mean square of the individuals' split-half spreads
// (one degree of freedom each, so pooled over the study rather than taken one by one; ApplyTraining floors them);
// NaN (the options' defaults) where no training trial was long enough to split.
std::pair<double, double> PooledSpread(const std::vector<SmootherTraining>& trainings) {
  double sm = 0.0, sc = 0.0;
  std::size_t n = 0;
  for (const SmootherTraining& t : trainings) {
    if (!std::isfinite(t.m_sigma_log) || !std::isfinite(t.c_sigma_mps)) continue;
    sm += t.m_sigma_log * t.m_sigma_log;
    sc += t.c_sigma_mps * t.c_sigma_mps;
    ++n;
  }
  if (n == 0) return {kNaN, kNaN};
  return {std::sqrt(sm / n), std::sqrt(sc / n)};
}

// The trained smoother's prior from a training deployment: the regression `model` itself, or the smoother's own fit
// to the training deployment's 1 Hz GPS; and what else the training taught (*training). The speed models are
// recorded per training set in *models.
SpeedModel SmootherPrior(const CompareOptions& o, const PreparedDeployment& train, const SpeedModel& regression,
                         const std::string& name, SmootherTraining* training, nlohmann::json* models) {
  SpeedModel prior = regression;
  const bool by_displacement = o.smoother && o.smoother_prior == "displacement";
  if (o.smoother) {
    *training = TrainSmoother(train.epochs, train.truth_1hz, o.smoother_options, "training deployment " + train.id);
    if (by_displacement) prior = training->speed_model;
  }
  (*models)[name] = {{"training_deployment", train.id},
                     {"regression", {{"m_mps_per_g", regression.m_mps_per_g},
                                     {"c_mps", regression.c_mps},
                                     {"r2", regression.r2}}},
                     {"smoother_prior", {{"m_mps_per_g", prior.m_mps_per_g},
                                         {"c_mps", prior.c_mps},
                                         {"method", by_displacement ? "displacement" : "regression"}}},
                     {"noise_scale_by_span", NoiseCurveJson(training->noise)},
                     {"split_half_spread", {{"m_sigma_log", training->m_sigma_log},
                                            {"c_sigma_mps", training->c_sigma_mps}}}};
  return prior;
}

// 2. Speed models: the paper's one random training trial per individual (not scored unless it is the only one),
// or one model from outside for every trial; and the trained smoother's prior from the same training data.
void AssignSpeedModels(unsigned threads, Comparison* c, RunRecord* record) {
  const CompareOptions& o = c->o;
  if (o.fixed_speed_model) {
    for (Trial& t : c->trials) t.model = t.smoother_prior = o.speed_model;
    c->model_source = "set with --speed-model";
    return;
  }
  if (!o.train_on.empty()) {
    const PreparedDeployment other = Prepare(ReadDeployment(o.train_on, o.overrides));
    const SpeedModel model = FitSpeedModel(other.epochs, other.id + " (--train-on)");
    SmootherTraining training;
    const SpeedModel prior = SmootherPrior(o, other, model, "all", &training, &c->speed_models);
    for (Trial& t : c->trials) {
      t.model = model;
      t.smoother_prior = prior;
      t.training = training;
    }
    c->model_source = "trained on " + o.train_on;
    const std::string folder = fs::is_directory(o.train_on) ? o.train_on : fs::path(o.train_on).parent_path().string();
    for (const std::string& f : FilesUnder(folder)) record->inputs.push_back(f);
    return;
  }
  c->training = ChooseTrainingTrials(c->by_individual, o.seed);
  // Fit every individual's models in parallel (the smoother's prior runs the smoother on a whole 1 Hz trial); each
  // lands at its index and the record is written in order afterwards.
  const std::vector<std::pair<std::string, std::string>> sets(c->training.begin(), c->training.end());
  std::vector<SpeedModel> models(sets.size()), priors(sets.size());
  std::vector<SmootherTraining> trainings(sets.size());
  std::vector<nlohmann::json> records(sets.size(), nlohmann::json::object());
  std::vector<std::string> failures(sets.size());
  Progress progress("training", sets.size());
  ParallelFor(sets.size(), threads, &progress, [&](std::size_t i) {
    const Trial* train = nullptr;
    for (const Trial& t : c->trials) {
      if (t.failure.empty() && t.individual == sets[i].first && t.trial == sets[i].second) train = &t;
    }
    try {
      models[i] = FitSpeedModel(train->data.epochs, "training trial " + train->data.id);
      priors[i] = SmootherPrior(o, train->data, models[i], sets[i].first, &trainings[i], &records[i]);
    } catch (const std::exception& error) {
      failures[i] = "training deployment " + train->data.id + ": " + ReasonOf(error);
    }
  });
  std::vector<SmootherTraining> trained;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (failures[i].empty()) trained.push_back(trainings[i]);
  }
  const auto [m_sigma, c_sigma] = PooledSpread(trained);
  c->prior_spread = {{"m_sigma_log", m_sigma}, {"c_sigma_mps", c_sigma}, {"individuals", trained.size()}};
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto& [individual, trial] = sets[i];
    if (!failures[i].empty()) {
      // Without its speed model no trial of this individual can be scored by the trained methods; the individual
      // leaves the study, reported once per deployment.
      for (Trial& t : c->trials) {
        if (!t.failure.empty() || t.individual != individual) continue;
        t.failure = failures[i];
        t.scored = false;
        c->failures.push_back({t.data.id, "training", kNaN, failures[i]});
      }
      c->by_individual.erase(individual);
      continue;
    }
    const SpeedModel& model = models[i];
    const SpeedModel& prior = priors[i];
    c->speed_models[individual] = records[i][individual];
    for (Trial& t : c->trials) {
      if (t.individual != individual) continue;
      t.model = model;
      t.smoother_prior = prior;
      t.training = trainings[i];
      t.training.m_sigma_log = m_sigma;  // The study's pooled spread, not the one degree of freedom of this trial.
      t.training.c_sigma_mps = c_sigma;
      t.training_trial = trial;
      t.scored = t.trial != trial || c->by_individual[individual].size() == 1;
    }
  }
  c->model_source = "one trial per individual, chosen with seed " + std::to_string(o.seed);
}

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
    if (o.tracks == "all" || (o.tracks == "table" && rate == o.table_fixes_per_hour)) return true;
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
        if (c.methods[k].name.rfind("gps", 0) != 0 && !c.methods[k].selfcal && trained != c.training.end()) {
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

nlohmann::json QuartilesJson(const std::vector<double>& values) {
  const Quartiles q = ComputeQuartiles(values);
  return {{"p25", q.p25}, {"median", q.median}, {"p75", q.p75}};
}

// The smoother's own diagnostics for summary.json: self-calibration against a fit on the 1 Hz GPS, the 2-σ
// coverage, and what it made of injected outliers.
void AddSmootherDiagnostics(const Comparison& c, nlohmann::json* summary) {
  const CompareOptions& o = c.o;
  const std::size_t k_trained = c.MethodIndex("smoother"), k_self = c.MethodIndex("smoother_selfcal");
  const std::size_t k_outliers = c.MethodIndex("smoother_outliers");
  if (k_trained == c.methods.size()) return;
  nlohmann::json selfcal, coverage;
  for (std::size_t r = 0; r < o.fixes_per_hour.size(); ++r) {
    // Self-calibration: how far the smoother's own m, c land from a fit on the trial's 1 Hz GPS.
    std::vector<double> dm, dc;
    // Calibration of the 1-σ: the share of reference seconds inside the 95 % circle (95 % if it is right) and inside
    // the 2DRMS circle (95.4-98.2 %), against the true path where there is one and against the 1 Hz GPS always.
    std::size_t n_gps = 0, n_true = 0, in2_gps = 0, in2_true = 0, in95_gps = 0, in95_true = 0;
    for (const Item& it : c.items) {
      if (it.rate != r || it.methods.empty()) continue;
      const Trial& t = c.trials[it.trial];
      const MethodOutcome& self = it.methods[k_self];
      if (self.scored && t.own_fit.n > 0) {
        dm.push_back(self.m - t.own_fit.m_mps_per_g);
        dc.push_back(self.c - t.own_fit.c_mps);
      }
      const MethodOutcome& trained = it.methods[k_trained];
      n_gps += trained.seconds_gps;
      n_true += trained.seconds_true;
      in2_gps += trained.in_2drms_gps;
      in2_true += trained.in_2drms_true;
      in95_gps += trained.in_95_gps;
      in95_true += trained.in_95_true;
    }
    const std::string key = RateKey(o.fixes_per_hour[r]);
    if (!dm.empty()) {
      selfcal[key] = {{"m_minus_fit", QuartilesJson(dm)}, {"c_minus_fit", QuartilesJson(dc)}, {"trials", dm.size()}};
    }
    if (n_gps > 0) {
      coverage[key] = {{"circle95_vs_gps", static_cast<double>(in95_gps) / n_gps},
                       {"circle2drms_vs_gps", static_cast<double>(in2_gps) / n_gps},
                       {"seconds_vs_gps", n_gps}};
      if (n_true > 0) {
        coverage[key]["circle95_vs_true"] = static_cast<double>(in95_true) / n_true;
        coverage[key]["circle2drms_vs_true"] = static_cast<double>(in2_true) / n_true;
        coverage[key]["seconds_vs_true"] = n_true;
      }
    }
  }
  (*summary)["smoother_selfcal_vs_1hz_fit"] = selfcal;
  (*summary)["smoother_coverage"] = coverage;
  if (k_outliers < c.methods.size()) {
    std::size_t injected = 0, caught = 0, flagged = 0;
    for (const Item& it : c.items) {
      if (it.methods.empty()) continue;
      injected += it.methods[k_outliers].outliers_injected;
      caught += it.methods[k_outliers].outliers_caught;
      flagged += it.methods[k_outliers].outliers_flagged;
    }
    (*summary)["outliers"] = {{"fraction", o.outlier_fraction}, {"min_m", o.outlier_min_m},
                              {"max_m", o.outlier_max_m},        {"injected", injected},
                              {"flagged_by_smoother", flagged},  {"injected_and_flagged", caught}};
  }
}

// The 1 Hz GPS reference against the true path, pooled per individual like every method (simulated studies only).
// A track's D_p can be within ±2 % of both references only where the reference's own D_p is within about ±4 %.
void AddReferenceDiagnostics(const Comparison& c, nlohmann::json* summary) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t r = 0; r < c.o.fixes_per_hour.size(); ++r) {
    std::vector<double> rms, dp;
    for (const auto& [individual, names] : c.by_individual) {
      std::vector<TrackScore> scores;
      for (const Item& it : c.items) {
        if (it.rate == r && it.reference_vs_true.n_seconds > 0 && c.trials[it.trial].individual == individual &&
            !it.methods.empty() && it.methods.front().scored) {
          scores.push_back(it.reference_vs_true);
        }
      }
      if (scores.empty()) continue;
      const TrackScore pooled = Pool(scores);
      rms.push_back(pooled.rms_m);
      dp.push_back(pooled.dp);
    }
    if (rms.empty()) continue;
    out[RateKey(c.o.fixes_per_hour[r])] = {
        {"rms_m", QuartilesJson(rms)}, {"dp", QuartilesJson(dp)}, {"n_individuals", rms.size()}};
  }
  if (!out.empty()) (*summary)["reference_vs_true"] = out;
}

void PrintReference(const Comparison& c, const nlohmann::json& summary) {
  const auto it = summary.find("reference_vs_true");
  if (it == summary.end()) return;
  const std::string key = RateKey(c.o.table_fixes_per_hour);
  if (!it->contains(key)) return;
  const nlohmann::json& e = (*it)[key];
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "1 Hz GPS reference against the true path (at %s fixes/h): median 2D-RMS %.2f m, D_p %.3f", key.c_str(),
                e["rms_m"]["median"].get<double>(), e["dp"]["median"].get<double>());
  std::cout << buf << "\n";
}

// Figures 3A/B and 4A/B (sweeps) and a Figure-5-style path plot; returns what went wrong, if anything.
std::vector<std::string> WriteFigures(const Comparison& c, const std::vector<MethodRateResult>& results,
                                      const std::string& out_dir) {
  std::vector<std::string> notes;
  if (!c.o.make_figures || c.items.empty()) return notes;
  const fs::path fig_dir = fs::path(out_dir) / "figures";
  fs::create_directories(fig_dir);
  FigureOptions fo = c.o.figures;
  std::vector<MethodRateResult> main_methods;
  for (const MethodRateResult& r : results) {
    if (r.method.find("outliers") == std::string::npos) main_methods.push_back(r);
  }
  auto note = [&notes](const FigureSummary& f) {
    if (!f.ok) notes.push_back(f.message);
  };
  note(WriteSweepFigures(main_methods, fig_dir.string(), "sweep_vs_gps", fo));
  if (c.has_truth) {
    fo.reference = Reference::kTruePath;
    note(WriteSweepFigures(main_methods, fig_dir.string(), "sweep_vs_true", fo));
    fo.reference = Reference::kGps1Hz;
  }
  // Figure 5: one trial, ground truth, GPS at 12 per hour, DR, DCDR at 2 and 12 per hour, fixes marked.
  const Trial& ft = c.trials[c.figure_trial];
  const std::size_t k_gps = c.MethodIndex("gps"), k_dr = c.MethodIndex("dr"), k_dcdr = c.MethodIndex("dcdr");
  const std::size_t k_smoother = c.MethodIndex("smoother");
  std::vector<PathSeries> series;
  series.push_back({"Ground truth GPS (1 Hz)", ft.truth, PathStyle::kLine});
  for (const Item& it : c.items) {
    if (it.trial != c.figure_trial || it.methods.empty() || !it.methods[k_gps].scored) continue;
    const double rate = c.o.fixes_per_hour[it.rate];
    if (rate != 12.0 && rate != 2.0) continue;
    const std::string tag = " (" + RateKey(rate) + " fixes/h)";
    if (rate == 12.0) {
      series.push_back({"GPS" + tag, it.methods[k_gps].track.points, PathStyle::kLinePoints});
      series.push_back({"DR", it.methods[k_dr].track.points, PathStyle::kLine});
      if (k_smoother < c.methods.size()) {
        series.push_back({"Smoother" + tag, it.methods[k_smoother].track.points, PathStyle::kLine});
      }
      series.push_back({"Drift-correction fixes" + tag, AsTrackPoints(it.fixes), PathStyle::kMarkers});
    }
    series.push_back({"DCDR" + tag, it.methods[k_dcdr].track.points, PathStyle::kLine});
  }
  if (series.size() > 1) {
    note(WritePathFigure("Trial " + ft.data.id, series, fig_dir.string(), "path_" + ft.data.id, fo));
  }
  return notes;
}

// Each reconstructed track as CSV: tracks/<deployment>/<method>_<rate>.csv.
void WriteTracks(const Comparison& c, const std::string& out_dir) {
  for (const Item& it : c.items) {
    const double rate = c.o.fixes_per_hour[it.rate];
    if (c.o.tracks == "none" || (c.o.tracks == "table" && rate != c.o.table_fixes_per_hour)) continue;
    if (it.methods.empty() || !it.methods[0].scored) continue;
    const Trial& t = c.trials[it.trial];
    const fs::path dir = fs::path(out_dir) / "tracks" / t.data.id;
    fs::create_directories(dir);
    for (const MethodOutcome& m : it.methods) {
      WriteTrackCsv((dir / (m.track.method + "_" + RateKey(rate) + ".csv")).string(), m.track, *t.data.frame);
    }
  }
}

nlohmann::json FailuresJson(const std::vector<Failure>& failures) {
  nlohmann::json out = nlohmann::json::array();
  for (const Failure& f : failures) {
    nlohmann::json e = {{"deployment", f.deployment}, {"stage", f.stage}, {"reason", f.reason}};
    if (std::isfinite(f.fixes_per_hour)) e["fixes_per_hour"] = f.fixes_per_hour;
    out.push_back(e);
  }
  return out;
}

// On standard error, so that a piped table stays clean; summary.json has the same list.
void PrintFailures(const std::vector<Failure>& failures) {
  if (failures.empty()) return;
  std::cerr << "reckon compare: " << failures.size()
            << " deployment(s) or (deployment, rate) pairs left out of the study (the rest were scored):\n";
  for (const Failure& f : failures) {
    std::cerr << "  " << f.deployment << " (" << f.stage;
    if (std::isfinite(f.fixes_per_hour)) std::cerr << " at " << RateKey(f.fixes_per_hour) << " fixes/h";
    std::cerr << "): " << f.reason << "\n";
  }
}

void PrintCoverage(const Comparison& c, const nlohmann::json& summary) {
  if (!summary.contains("smoother_coverage")) return;
  const nlohmann::json& all = summary["smoother_coverage"];
  const std::string suffix = c.has_truth ? "_vs_true" : "_vs_gps";
  std::cout << "smoother uncertainty, share of " << (c.has_truth ? "true-path" : "1 Hz GPS")
            << " seconds inside its 95 % circle (0.95 if calibrated) / its 2DRMS circle (0.954-0.982):\n ";
  for (double rate : c.o.fixes_per_hour) {
    if (!all.contains(RateKey(rate))) continue;
    const nlohmann::json& entry = all[RateKey(rate)];
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s/h %.3f/%.3f", RateKey(rate).c_str(),
                  entry["circle95" + suffix].get<double>(), entry["circle2drms" + suffix].get<double>());
    std::cout << buf;
  }
  std::cout << "\n";
}

}  // namespace

CompareOutcome RunCompare(const std::string& study_path, const std::string& out_dir, const CompareOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("reckon compare: " + why);
  RunRecord record = StartRunRecord("compare", o.seed);
  const unsigned threads = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());

  const Study study = LoadStudy(study_path);
  Comparison c(o);
  ReadTrials(study, threads, &c, &record);
  AssignSpeedModels(threads, &c, &record);
  ScoreAll(threads, &c);
  const std::vector<MethodRateResult> results = PoolResults(c);

  // Outputs: tables, summary, sweep, figures, tracks, run record.
  fs::create_directories(out_dir);
  const BatteryModel battery;
  Table1Options table;
  table.fixes_per_hour = o.table_fixes_per_hour;
  table.seed = o.seed;
  const std::string table_md = Table1Markdown(results, table);
  WriteFileAtomically((fs::path(out_dir) / "table1.md").string(), table_md);
  WriteFileAtomically((fs::path(out_dir) / "table1.csv").string(), Table1Csv(results, table));
  std::string table_true_md;
  if (c.has_truth) {
    table.reference = Reference::kTruePath;
    table_true_md = Table1Markdown(results, table);
    WriteFileAtomically((fs::path(out_dir) / "table1_vs_true.md").string(), table_true_md);
    WriteFileAtomically((fs::path(out_dir) / "table1_vs_true.csv").string(), Table1Csv(results, table));
  }
  nlohmann::json summary = SummaryJson(results, o.seed, battery);
  summary["speed_model_source"] = c.model_source;
  summary["training_trials"] = c.training;
  summary["speed_models"] = c.speed_models;
  summary["smoother_prior_spread"] = c.prior_spread;
  std::size_t unscorable = 0;
  for (const Item& it : c.items) unscorable += it.methods.empty() || !it.methods[0].scored ? 1 : 0;
  summary["trial_rates_unscorable"] = unscorable;
  AddSmootherDiagnostics(c, &summary);
  AddReferenceDiagnostics(c, &summary);
  summary["failures"] = FailuresJson(c.failures);
  WriteFileAtomically((fs::path(out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  WriteFileAtomically((fs::path(out_dir) / "sweep.csv").string(), SweepCsv(results, battery));
  const std::vector<std::string> figure_notes = WriteFigures(c, results, out_dir);
  WriteTracks(c, out_dir);

  std::size_t scored = 0;
  for (const Trial& t : c.trials) scored += t.scored ? 1 : 0;
  std::cout << "study " << study.name << ": " << c.trials.size() << " deployments, " << c.by_individual.size()
            << " individuals, " << scored << " trials scored; speed model " << c.model_source << "\n\n";
  std::cout << table_md << "\n";
  if (c.has_truth) std::cout << table_true_md << "\n";
  std::cout << SweepText(results, battery) << "\n";
  PrintCoverage(c, summary);
  PrintReference(c, summary);
  if (c.prior_spread.is_object() && c.prior_spread["m_sigma_log"].is_number()) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "trained smoother: prior widths from %zu training trials' split-half spread: %.3f in log m, "
                  "%.3f m/s in c; DR noise level per individual in summary.json (speed_models)",
                  c.prior_spread["individuals"].get<std::size_t>(), c.prior_spread["m_sigma_log"].get<double>(),
                  c.prior_spread["c_sigma_mps"].get<double>());
    std::cout << buf << "\n";
  }
  for (const std::string& n : figure_notes) std::cout << "figures: " << n << "\n";
  if (unscorable > 0) {
    std::cout << "note: " << unscorable
              << " (trial, rate) pairs had fewer than two fixes (trial shorter than the fix interval) and were not "
                 "scored\n";
  }
  PrintFailures(c.failures);
  // out_dir may be the command line's staging folder (core/io/output_folder.h); the command says where it lands.
  std::cout << "wrote {table1.md,table1.csv,summary.json,sweep.csv,run.json"
            << (o.make_figures ? ",figures/" : "") << (o.tracks != "none" ? ",tracks/" : "") << "}\n";

  std::sort(record.inputs.begin(), record.inputs.end());
  record.inputs.erase(std::unique(record.inputs.begin(), record.inputs.end()), record.inputs.end());
  nlohmann::json opts = {{"fixes_per_hour", o.fixes_per_hour},
                         {"table_fixes_per_hour", o.table_fixes_per_hour},
                         {"seed", o.seed},
                         {"speed_model_source", c.model_source},
                         {"smoother", o.smoother},
                         {"outlier_fraction", o.outlier_fraction},
                         {"outlier_min_m", o.outlier_min_m},
                         {"outlier_max_m", o.outlier_max_m},
                         {"threads", threads},
                         {"tracks", o.tracks}};
  if (o.fixed_speed_model) opts["speed_model"] = {o.speed_model.m_mps_per_g, o.speed_model.c_mps};
  record.options = opts;
  record.results = {{"trials_scored", scored}, {"deployments", c.trials.size()}, {"failures", c.failures.size()},
                    // What the training trials taught the trained smoother (per individual in summary.json).
                    {"smoother_prior_spread", c.prior_spread}};
  WriteRunRecord(record, (fs::path(out_dir) / "run.json").string());
  CompareOutcome outcome;
  outcome.trials_scored = scored;
  outcome.failures = c.failures.size();
  return outcome;
}

}  // namespace reckon::app
