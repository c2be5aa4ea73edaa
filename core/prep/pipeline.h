// The shared front half of every method: a read Deployment becomes local fixes, 1 Hz ground truth and calibrated
// 2 s epochs (docs/architecture.md, "Data flow"). Every method and the evaluator start from a PreparedDeployment.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/prep/depth_rate.h"
#include "core/prep/epochs.h"
#include "core/prep/geodesy.h"
#include "core/prep/magcal.h"
#include "core/types.h"

namespace reckon {

/// What Prepare() did, for the run's printed summary and its run record.
struct PrepareSummary {
  double duration_s = 0.0;       ///< From the first to the last sensor sample (or epoch), seconds.
  double accel_rate_hz = kNaN;   ///< Detected accelerometer rate; NaN with on-collar epochs.
  double mag_rate_hz = kNaN;     ///< Detected magnetometer rate; NaN with on-collar epochs.
  double gps_rate_hz = kNaN;     ///< Detected rate of the kept fixes.
  GpsFilterSummary gps_filter;   ///< Fixes kept and dropped by the accuracy threshold.
  std::size_t truth_seconds = 0; ///< Samples in the 1 Hz ground truth.
  /// Whole seconds left out of the ground truth because the fixes around them were too few to low-pass (an
  /// isolated fix between two gaps).
  std::size_t truth_seconds_unfiltered = 0;
  EpochSummary epochs;           ///< Epochs made and windows skipped.
  std::size_t stationary_epochs = 0;
  std::size_t epochs_with_gps_speed = 0;
  MagCalibrationSource magcal_source = MagCalibrationSource::kSeparateRecording;  ///< Where it came from.
  std::string magcal_method;     ///< What the fit did (MagCalibration::method).
  double magcal_residual = kNaN; ///< RMS of |H_cal| − 1 over the calibration data.
  std::size_t true_path_seconds = 0;  ///< Samples of the simulated true path, 0 if none.
  DepthRateSummary depth;        ///< The epochs' depth rates, where a depth column is declared (declared = false).
  /// What the reader of the summary must not miss, one line each: a sensor stream that is mostly gaps (duty-cycled
  /// bursts), with its figure. Printed as "warning:" lines and kept in the run record.
  std::vector<std::string> warnings;
};

/// A deployment ready for the methods: local fixes, ground truth, epochs. Positions are in the frame whose origin is
/// the first fix that passes the accuracy threshold (geodesy.h).
struct PreparedDeployment {
  std::string id, individual, trial, source;
  DeploymentSettings settings;
  std::optional<LocalFrame> frame;      ///< Always set after Prepare(); optional only because it has no default.
  std::vector<LocalFix> fixes;          ///< Every fix that passed the filter, at the module's rate.
  std::vector<LocalFix> truth_1hz;      ///< The paper's ground truth: the fixes low-passed and decimated to 1 Hz.
  std::vector<TrackPoint> true_path;    ///< The simulator's true path at 1 Hz; empty for real recordings.
  std::vector<Epoch> epochs;            ///< Calibrated 2 s epochs with the GPS mean speed where GPS covers them.
  MagCalibration magcal;                ///< The calibration applied to the magnetometer.
  PrepareSummary summary;
  ReadReport read_report;               ///< What the readers did (carried over from the Deployment).
};

/// Runs geodesy, the GPS quality filter, the 1 Hz ground truth, the magnetometer calibration and the epochs; adds
/// settings.declination_deg to every epoch's heading (magnetic → true north) and, where the deployment has a depth
/// series, each epoch's depth rate (core/prep/depth_rate.h).
/// Throws InputError (naming the deployment) when positions are unobservable (no good fix) or when there is neither
/// raw accelerometer+magnetometer nor on-collar epochs.
PreparedDeployment Prepare(const Deployment& deployment);
/// As above, giving the deployment up: its on-collar epochs are calibrated in place of a copy and left empty, so
/// that a year's 1 GB of them is not resident beside the calibrated epochs (`reckon run`, `batch`, `compare`).
/// `threads` calibrate the on-collar epochs (the same epochs for any count).
PreparedDeployment Prepare(Deployment&& deployment, unsigned threads = 1);

/// The 1 Hz ground truth as track points (the evaluator's reference in the paper's protocol).
std::vector<TrackPoint> AsTrackPoints(const std::vector<LocalFix>& fixes);

}  // namespace reckon
