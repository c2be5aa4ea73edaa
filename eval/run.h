// One method on one prepared deployment, with its outputs written: the work of `reckon run`, shared with
// `reckon batch` so that a batch's outputs are exactly those of `run` on each deployment.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/deployment.h"
#include "core/io/track_export.h"
#include "core/prep/pipeline.h"
#include "core/types.h"
#include "eval/method.h"
#include "graph/smoother.h"

namespace reckon {

/// What `run` does to a deployment. Defaults are run's.
struct RunOptions {
  Method method = Method::kSmoother;
  /// The speed model v = M·VeDBA + C as "M,C" in (m/s)/g and m/s; empty = not given.
  std::string speed_model;
  /// A deployment whose GPS trains the speed model; empty = none.
  std::string train_on;
  /// With train_on, how the smoother's prior on m, c is fitted (CompareOptions::smoother_prior).
  SmootherPriorFit smoother_prior = SmootherPriorFit::kDisplacement;
  /// With train_on and the displacement prior, fit the speed curve too (SmootherOptions::fit_vedba_curve).
  bool speed_curve = false;
  /// Correct with a regular schedule drawn from dense GPS at this rate, fixes per hour; 0 = every kept fix.
  double fixes_per_hour = 0.0;
  /// Hold out every K-th fix and score there; 0 = no cross-validation.
  std::size_t cross_validate = 0;
  /// The track's formats, each its own file (core/io/track_export.h TrackFileName: track.csv, track.nc,
  /// track.geojson, track.gpx, track.kml, track_movebank.csv). The smoother's small per-fix files stay CSV.
  std::vector<TrackFormat> formats = {TrackFormat::kCsv};
  /// Also draw figure/track.png (eval/run_figure.h): `run` does unless --no-figure; `batch` does not.
  bool figure = false;
  /// Worker threads for the smoother's passes over the epochs and for formatting track.csv; 0 = every core. The
  /// outputs do not depend on it (docs/smoother.md, "Determinism"). 1 in `batch`, which runs deployments in parallel.
  unsigned threads = 1;
  ReadOverrides overrides;

  /// True when every choice is one of the known ones; otherwise *error says which option is wrong.
  bool IsValid(std::string* error) const;
  /// The options as the run record stores them (with `deployment`), so that a rerun can compare them.
  nlohmann::json ToJson(const std::string& deployment) const;
};

/// A speed model set from outside the deployment being run (--speed-model, or trained by --train-on).
struct GivenModel {
  bool set = false;
  SpeedModel model;
  std::string source;  ///< How it was obtained, for the printed summary and the run record.
  /// With --train-on for the smoother: what the training deployment's dense GPS taught it (the DR noise level
  /// against span and the split-half spread of the speed model; graph/smoother.h TrainSmoother). Empty otherwise.
  SmootherTraining training;
};

/// Parses --speed-model "M,C" (v = M·VeDBA + C): M in kSpeedSlopeRange_mps_per_g, C in kSpeedInterceptRange_mps.
/// Throws InputError naming the option otherwise.
SpeedModel ParseSpeedModelOption(const std::string& text);

/// The speed model options.speed_model or options.train_on give (reading the training deployment); unset when
/// neither is given. It does not depend on the deployment run, so `batch` finds it once for all of them.
/// Throws InputError for a malformed --speed-model or an unreadable training deployment.
GivenModel ChooseGivenModel(const RunOptions& options);

/// What RunPrepared produced.
struct RunOutcome {
  nlohmann::json results;            ///< method, fixes, points, speed_model_given, vs_gps, cross_validation.
  std::string model_source;          ///< Where the speed model came from ("" for gps).
  std::vector<std::string> outputs;  ///< File names written into the output folder, in writing order.
  nlohmann::json stage_s;            ///< Wall time of each stage, seconds: method, write (not cross-validation).
};

/// Runs options.method on `p` with the model `given` (or the deployment's own fit, or the smoother's
/// self-calibration when unset) and writes the track in options.formats (and for the smoother fixes.csv and bias.csv) into `out_dir`,
/// created if missing. Prints what it did to `log`; shows a progress line while the method runs if `progress`.
/// Throws InputError when no fix lies inside the sensor data or the method cannot run.
RunOutcome RunPrepared(const RunOptions& options, const GivenModel& given, const PreparedDeployment& p,
                       const std::string& out_dir, std::ostream& log, bool progress);
/// As above, giving the deployment up (`reckon run`): where nothing reads the epochs after the method (no
/// cross-validation), DR and DCDR are given them and hand their pages back as they pass them, so that the epochs are
/// not resident whole beside the track (docs/performance.md, "The epochs given up"). The same outputs; p.epochs may
/// be left empty.
RunOutcome RunPrepared(const RunOptions& options, const GivenModel& given, PreparedDeployment&& p,
                       const std::string& out_dir, std::ostream& log, bool progress);

/// Prints what Prepare() found: duration, rates, fixes kept and dropped, calibration, epochs, read handling (what
/// `run` shows, and `batch` keeps in each run record).
void PrintPrepareSummary(std::ostream& out, const PreparedDeployment& p);

/// What Prepare() found that a run record keeps: the declination applied (and so whether headings are magnetic or
/// true), each raw stream's duty cycle and bursts (core/prep/duty_cycle.h), the epochs and the warnings.
nlohmann::json PrepareSummaryJson(const PreparedDeployment& p);

/// The input files of a run, to be checksummed: the files `deployment` and options.train_on are read from
/// (core/io/deployment.h DeploymentFiles), each once, from whatever folder the run is started.
std::vector<std::string> RunInputs(const RunOptions& options, const std::string& deployment);

}  // namespace reckon
