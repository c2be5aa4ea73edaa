// The simulator's entry points: one trial in memory (for tests and benchmarks), written in reckon's CSV layout with
// its deployment.toml; a long deployment of on-collar epoch summaries plus a fix schedule; a whole study with its
// manifest. docs/simulator.md describes the model; docs/formats.md the files. One face, its parts one file each (so
// there is no simulate.cc): sim/trial.cc (SimulateTrial, WriteTrial, the sensor mappings), sim/long_deployment.cc
// (SimulateLongDeployment) and sim/study.cc (SimulateOne, SimulateStudy).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "sim/individual.h"
#include "sim/options.h"

namespace reckon::sim {

/// Sensor axes as declared in deployment.toml ("collar x, y, z = these sensor axes"). Deliberately not the
/// identity, so that every reader's axis mapping is exercised: the accelerometer is turned 90° and the
/// magnetometer 180° about z on the board.
inline constexpr const char* kAccelAxes[3] = {"+y", "-x", "+z"};
inline constexpr const char* kMagAxes[3] = {"-x", "-y", "+z"};
/// Collar frame -> accelerometer / magnetometer sensor frame (the inverse of the declared mappings).
Eigen::Vector3d CollarToAccelSensor(const Eigen::Vector3d& collar);
Eigen::Vector3d CollarToMagSensor(const Eigen::Vector3d& collar);
/// HMC5883L at its default ±1.3 Ga range: 1090 counts per gauss = 10.9 counts per µT.
inline constexpr double kMagCountsPerUt = 10.9;
/// Its noise: ~2 mG noise floor = 0.2 µT ≈ 2 counts.
inline constexpr double kMagNoise_counts = 2.0;
/// MMA8652FC at ±8 g, 12 bits: 256 counts per g.
inline constexpr double kAccelCountsPerG = 256.0;
inline constexpr double kAccelRate_hz = 50.0, kMagRate_hz = 15.0, kGpsRate_hz = 5.0;
inline constexpr double kMagCalibrationDuration_s = 180.0;  // paper: 3 minutes turned through many orientations

/// The true path at 1 Hz.
struct TruthSample {
  double t_s = 0.0;
  double east_m = 0.0, north_m = 0.0;  ///< Metres east/north of the site origin (SimulationOptions).
  double speed_mps = 0.0;
  Gait gait = Gait::kRest;
};

/// One simulated trial in memory. Sensor streams are in the SENSOR frames (as the files), in g and counts.
struct SimulatedTrial {
  std::string id, individual, trial;
  double start_s = 0.0, duration_s = 0.0;
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0;  ///< Site origin of the truth's east/north.
  std::vector<TruthSample> truth;  ///< 1 Hz.
  std::vector<GpsFix> gps;         ///< 5 Hz, outages left out.
  std::vector<bool> gps_multipath; ///< Per fix: inside a multipath episode.
  std::vector<bool> gps_outlier;   ///< Per fix: replaced by a gross outlier.
  Vec3Series accel_g;              ///< 50 Hz, accelerometer sensor frame, g (12-bit, ±8 g).
  Vec3Series mag;                  ///< 15 Hz, magnetometer sensor frame, counts.
  Vec3Series mag_cal;              ///< 3 min at 15 Hz before the trial, sensor frame, counts.
};

/// What one written deployment holds.
struct DeploymentSummary {
  std::string id, individual, trial;
  std::string toml_path;          ///< The deployment description written.
  double duration_s = 0.0;
  std::size_t accel_rows = 0, mag_rows = 0, mag_cal_rows = 0, gps_rows = 0, truth_rows = 0, epoch_rows = 0;
  std::size_t multipath_fixes = 0, outlier_fixes = 0;
  double distance_m = 0.0;         ///< True path length.
  double mean_speed_mps = 0.0;     ///< distance / duration.
  double gait_fraction[kGaits] = {0, 0, 0, 0};  ///< Time share of rest, walk, trot, gallop.
  std::uint64_t bytes = 0;         ///< Bytes written.
};

struct Summary {
  std::uint64_t seed = 0;
  std::vector<DeploymentSummary> deployments;
  std::string manifest_path;  ///< The study manifest, when a study was written.
  double seconds = 0.0;       ///< Wall time.
  /// A few lines: deployments, rows, distances, gait shares, time.
  std::string BriefReport() const;
};

/// Simulates one trial of `duration_s` seconds starting at `start_s` (Unix), deterministically from options.seed
/// and the individual's and trial's names.
SimulatedTrial SimulateTrial(const SimulationOptions& options, const Individual& individual, const std::string& trial,
                             double start_s, double duration_s);

/// Writes gps.csv, accel.csv, mag.csv, mag_cal.csv, truth.csv and deployment.toml into `dir` (which must exist),
/// each file atomically. Throws InputError when a file cannot be written.
DeploymentSummary WriteTrial(const SimulatedTrial& trial, const std::string& dir);

/// A long deployment of options.long_days days: epochs.csv (on-collar 2 s summaries, collar frame), gps.csv at
/// options.fixes_per_hour, mag_cal.csv and deployment.toml, streamed to `dir` without holding the deployment in
/// memory. With `write_truth` also truth.csv at the epoch rate (2 s).
DeploymentSummary SimulateLongDeployment(const SimulationOptions& options, const Individual& individual,
                                         const std::string& trial, const std::string& dir, bool write_truth);

/// One deployment into `out_dir` (individual "d01", trial "t1"; a trial, or a long deployment when
/// options.long_days > 0). The trial lasts options.min_trial_min minutes (or uniform up to max_trial_min).
Summary SimulateOne(const SimulationOptions& options, const std::string& out_dir);

/// A study into `out_dir`: options.individuals individuals "d01".., each with min..max trials (or one long
/// deployment) in out_dir/<individual>/<trial>/, and the manifest out_dir/study.toml (docs/formats.md, "Study
/// manifest"). `on_deployment` (optional) is called after each deployment is written (for a progress line).
/// Throws InputError when options are invalid or files cannot be written.
Summary SimulateStudy(const SimulationOptions& options, const std::string& out_dir,
                      const std::function<void(const DeploymentSummary&)>& on_deployment = {});
/// One deployment of a study's plan.
struct PlannedDeployment {
  Individual individual;
  std::string trial;         ///< "t1", "t2", ... or "long".
  double start_s = 0.0;      ///< Unix seconds.
  double duration_s = 0.0;   ///< Trial length (long deployments: options.long_days days).
};
/// The deployments SimulateStudy writes, in its order: individuals "d01".. with min..max trials each on successive
/// days (or one long deployment each), trial lengths uniform in [min_trial_min, max_trial_min] minutes.
std::vector<PlannedDeployment> PlanStudy(const SimulationOptions& options);

}  // namespace reckon::sim
