// The method comparison behind `reckon compare`: every deployment of a study, every fix rate, every method, scored
// by the one evaluator against the same ground truth (DESIGN.md, "Evaluation protocol").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/io/deployment.h"
#include "core/prep/pipeline.h"
#include "eval/report.h"
#include "core/types.h"
#include "graph/smoother_options.h"

namespace reckon::app {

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
  /// "displacement" (default): the smoother self-calibrated on the trial's 1 Hz GPS (graph/smoother.h
  /// TrainSpeedModelByDisplacement), free of the biases of a fit of GPS speed on VeDBA;
  /// "regression": the paper's fit, the same line DR and DCDR use. --speed-model sets both.
  std::string smoother_prior = "displacement";
  /// Fraction of each trial's fixes displaced by outliers in the "+outliers" variants; 0 = none.
  double outlier_fraction = 0.0;
  double outlier_min_m = 50.0;   ///< Smallest outlier displacement, metres.
  double outlier_max_m = 500.0;  ///< Largest outlier displacement, metres.
  /// Worker threads across trials (0 = all cores). Results do not depend on it.
  unsigned threads = 0;
  /// Which tracks to write: "none", "table" (at the Table 1 rate) or "all".
  std::string tracks = "table";
  FigureOptions figures;
  bool make_figures = true;
  ReadOverrides overrides;

  bool IsValid(std::string* error) const;
};

/// What one comparison did.
struct CompareOutcome {
  std::size_t trials_scored = 0;
  /// Deployments (or deployment-rate pairs) left out with their reason (summary.json "failures"): one that cannot be
  /// read, trained on or scored never stops the study.
  std::size_t failures = 0;
};

/// Runs the comparison on `study_path` and writes every output into `out_dir` (created if missing). Prints Table 1,
/// the sweep and a summary to standard output, and what was left out to standard error. Throws InputError only for
/// what stops the whole study (invalid options, an unreadable manifest, duplicate ids, no readable deployment).
CompareOutcome RunCompare(const std::string& study_path, const std::string& out_dir, const CompareOptions& options);

}  // namespace reckon::app
