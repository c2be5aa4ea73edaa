// The method comparison behind `reckon compare`: every deployment of a study, every fix rate, every method, scored
// by the one evaluator against the same ground truth (docs/evaluation.md). CompareStudy computes, the writers below
// put it into files, and the command line (apps/compare.cc) prints it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/deployment.h"
#include "core/prep/pipeline.h"
#include "core/types.h"
#include "eval/evaluator.h"
#include "eval/figures.h"
#include "eval/method.h"
#include "eval/report.h"
#include "graph/smoother.h"
#include "graph/smoother_options.h"

namespace reckon {

/// Which reconstructed tracks a comparison keeps and writes (tracks/<deployment>/<method>_<rate>.csv).
enum class TrackSelection {
  kNone,   ///< None.
  kTable,  ///< Those at the Table 1 rate.
  kAll,    ///< Every rate.
};
std::string ToString(TrackSelection tracks);  // "none", "table", "all"
bool ParseTrackSelection(const std::string& text, TrackSelection* tracks);

struct CompareOptions {
  /// Fix rates of the sweep, fixes per hour (the paper's nine by default).
  std::vector<double> fixes_per_hour = {720, 360, 240, 120, 60, 12, 6, 4, 2};
  /// The rate Table 1 is drawn at (paper: 12 per hour); must be one of fixes_per_hour.
  double table_fixes_per_hour = 12.0;
  /// Seed of the training-trial choice and of outlier injection; printed with the results.
  std::uint64_t seed = 2016;
  /// Speed model set from outside (--speed-model M,C): no trial is held out for training.
  bool fixed_speed_model = false;
  SpeedModel speed_model;
  /// A deployment whose 1 Hz GPS trains the speed model for every individual (--train-on).
  std::string train_on;
  /// Run the smoother (trained, and self-calibrated) beside the baselines.
  bool smoother = true;
  SmootherOptions smoother_options;
  /// How the trained smoother's prior on m, c is fitted on the training trial (--smoother-prior):
  /// displacement (default): the smoother self-calibrated on the trial's 1 Hz GPS (graph/smoother.h
  /// TrainSpeedModelByDisplacement), free of the biases of a fit of GPS speed on VeDBA;
  /// regression: the paper's fit, the same line DR and DCDR use. --speed-model sets both.
  SmootherPriorFit smoother_prior = SmootherPriorFit::kDisplacement;
  /// Fraction of each trial's fixes displaced by outliers in the "+outliers" variants; 0 = none.
  double outlier_fraction = 0.0;
  double outlier_min_m = 50.0;   ///< Smallest outlier displacement, metres.
  double outlier_max_m = 500.0;  ///< Largest outlier displacement, metres.
  /// Worker threads across trials (0 = all cores). Results do not depend on it.
  unsigned threads = 0;
  /// Which tracks to write.
  TrackSelection tracks = TrackSelection::kTable;
  FigureOptions figures;
  bool make_figures = true;
  ReadOverrides overrides;

  bool IsValid(std::string* error) const;
};

// Methods in table order. The "+outliers" variants run on the same fixes with some displaced.
struct MethodSpec {
  std::string name;  ///< As summary.json, the tables and the track files name it.
  Method method = Method::kGps;
  bool selfcal = false;   ///< The smoother without a trained prior.
  bool outliers = false;  ///< On the fixes with outliers injected.
};

/// The methods a comparison with options `o` runs, in table order.
std::vector<MethodSpec> ComparedMethods(const CompareOptions& o);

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

struct MethodOutcome {
  bool scored = false;
  TrackScore vs_gps, vs_true;
  Track track;  // Kept only when it will be written or drawn.
  double m = kNaN, c = kNaN;  // The smoother's estimate.
  std::size_t outliers_flagged = 0, outliers_injected = 0, outliers_caught = 0;
  double noise_scale = kNaN;               // The smoother's DR variance factor (SmootherSummary::noise_scale).
  bool noise_from_short_closures = false;  // Set from fewer than 5 closures of 120 s (docs/smoother.md).
  double across_track_scale = kNaN;        // The smoother's across-track variance factor (SmootherSummary).
  std::string shape_choice;  // The shape chosen by held-out fixes (SmootherSummary::shape_choice); "" where none was.
  std::string speed_choice;  // The speed model chosen by them (SmootherSummary::speed_choice); "" where none was.
  Coverage coverage_gps, coverage_true;  // Against the 1 Hz GPS and against the true path.
};

struct Item {
  std::size_t trial = 0, rate = 0;
  std::vector<MethodOutcome> methods;
  // The 1 Hz GPS reference itself against the true path over the same interval (simulated trials only): how far the
  // paper's ground truth is from the truth, and so how far "vs GPS" and "vs true" can disagree.
  TrackScore reference_vs_true;  // n_seconds = 0 where there is no true path.
  std::vector<LocalFix> fixes;  // Kept when tracks are kept.
  std::string failure;  // Why a method could not run here; then no method is scored, so all score the same trials.
};

// Everything one comparison carries from stage to stage.
struct Comparison {
  explicit Comparison(const CompareOptions& options) : o(options), methods(ComparedMethods(options)) {}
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
  std::vector<std::string> inputs;  // Every file read (the run record's inputs).

  // Index of a method in `methods` and in every Item::methods; methods.size() when it is not run.
  std::size_t MethodIndex(const std::string& name) const {
    for (std::size_t k = 0; k < methods.size(); ++k) {
      if (methods[k].name == name) return k;
    }
    return methods.size();
  }
};

/// Everything one comparison found: what the writers put into files and the command line prints.
struct CompareResult {
  explicit CompareResult(const CompareOptions& options) : c(options) {}
  Comparison c;
  std::string study_name;
  unsigned threads = 1;  ///< Worker threads used.
  std::size_t scored = 0;  ///< Trials scored.
  std::size_t unscorable = 0;  ///< (trial, rate) pairs with fewer than two fixes.
  /// Why no (trial, rate) pair at all was scored, naming the real cause (no deployment with dense GPS to score
  /// against, with each one's fixes); empty when something was scored. summary.json "nothing_scored".
  std::string nothing_scored;
  std::vector<MethodRateResult> results;  ///< Pooled per individual, one per method and rate.
  std::string table_md, table_true_md;  ///< Table 1 against the 1 Hz GPS and (simulated studies) the true path.
  nlohmann::json summary;  ///< summary.json.
};

/// Runs the comparison on `study_path` (a manifest, a folder of deployments or one deployment): reads and prepares
/// every deployment, trains the speed models, scores every method at every rate and pools the scores. Prints
/// nothing but progress lines on a terminal. Throws InputError only for what stops the whole study (invalid
/// options, an unreadable manifest, duplicate ids, no readable deployment); a deployment that cannot be read,
/// trained on or scored is left out and listed in the result's failures.
CompareResult CompareStudy(const std::string& study_path, const CompareOptions& options);

/// What WriteComparison put into the output folder.
struct ComparisonFiles {
  std::vector<std::string> written;       ///< Names in writing order; a folder ends in '/' ("figures/", "tracks/").
  std::vector<std::string> figure_notes;  ///< Figures not drawn, and why.
};

/// Writes table1.{md,csv} (and table1_vs_true.* with a true path), summary.json, sweep.csv, the figures and the
/// tracks into `out_dir`, which must exist. Figures and tracks need scores: with none, they are left out and said so
/// in figure_notes (never an error after the tables are written).
ComparisonFiles WriteComparison(const CompareResult& result, const std::string& out_dir);

}  // namespace reckon
