#include <cmath>
#include <filesystem>
#include <utility>

#include "core/io/deployment.h"
#include "core/io/output.h"
#include "core/io/run_record.h"
#include "core/parallel.h"
#include "core/prep/speed_model.h"
#include "core/progress.h"
#include "eval/compare_stages.h"
#include "eval/report.h"

namespace reckon::compare_stages {
namespace fs = std::filesystem;
namespace {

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
  const bool by_displacement = o.smoother && o.smoother_prior == SmootherPriorFit::kDisplacement;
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
                     {"speed_curve", VedbaCurveJson(training->curve)},
                     {"split_half_spread", {{"m_sigma_log", training->m_sigma_log},
                                            {"c_sigma_mps", training->c_sigma_mps}}}};
  return prior;
}

}  // namespace

// 2. Speed models: the paper's one random training trial per individual (not scored unless it is the only one),
// or one model from outside for every trial; and the trained smoother's prior from the same training data.
void AssignSpeedModels(unsigned threads, Comparison* c) {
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
    for (const std::string& f : DeploymentFiles(o.train_on)) c->inputs.push_back(f);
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

}  // namespace reckon::compare_stages
