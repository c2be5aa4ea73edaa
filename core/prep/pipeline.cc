#include "core/prep/pipeline.h"

#include <algorithm>
#include <cstdio>

#include "core/error.h"
#include "core/io/truth.h"
#include "core/prep/gps_prep.h"

namespace reckon {
namespace {

// The magnetometer data the calibration is fitted on: the paper's separate recording, or the deployment's own
// stream (its epoch means when only summaries exist).
MagCalibration Calibrate(const Deployment& d) {
  MagCalOptions options;
  switch (d.settings.mag_calibration) {
    case MagCalibrationSource::kNone: {
      MagCalibration none;
      none.method = "none";
      return none;
    }
    case MagCalibrationSource::kSeparateRecording:
      if (d.mag_calibration.empty()) {
        throw InputError("deployment " + d.id + " (" + d.source +
                         "): [mag] calibration = \"recording\" but no calibration recording was read; add "
                         "[files] mag_calibration, or set [mag] calibration = \"deployment\" to fit on the "
                         "deployment's own magnetometer data");
      }
      return FitEllipsoid(d.mag_calibration, options, d.id + " calibration recording");
    case MagCalibrationSource::kDeployment:
      if (!d.mag.empty()) return FitEllipsoid(d.mag, options, d.id + " magnetometer stream");
      return FitEllipsoid(CollarEpochMeansAsSeries(d.collar_epochs), options, d.id + " epoch mean fields");
  }
  return MagCalibration{};
}

// Why a deployment gave no epoch at all, with what to check: the rates detected and the settings a window needs.
std::string NoEpochsMessage(const Deployment& d, const EpochSummary& e) {
  char buffer[400];
  std::snprintf(buffer, sizeof buffer,
                "no complete epoch of %g s: %zu window(s) skipped (detected rates: accelerometer %.3g Hz, "
                "magnetometer %.3g Hz). A window needs both streams to cover it without a step longer than gap_s "
                "(%g s); check gap_s, epoch_s and the streams' rate_hz, and that the magnetometer's stamps are "
                "regular",
                d.settings.epoch_s, e.windows_skipped, e.accel_rate_hz, e.mag_rate_hz, d.settings.gap_s);
  return "deployment " + d.id + " (" + d.source + "): " + buffer;
}

}  // namespace

std::vector<TrackPoint> AsTrackPoints(const std::vector<LocalFix>& fixes) {
  std::vector<TrackPoint> points;
  points.reserve(fixes.size());
  for (const LocalFix& f : fixes) points.push_back({f.t_s, f.east_m, f.north_m, f.h_acc_m});
  return points;
}

PreparedDeployment Prepare(const Deployment& d) {
  PreparedDeployment p;
  p.id = d.id;
  p.individual = d.individual;
  p.trial = d.trial;
  p.source = d.source;
  p.settings = d.settings;
  p.read_report = d.report;
  PrepareSummary& s = p.summary;

  if (d.gps.empty()) {
    throw InputError("deployment " + d.id + " (" + d.source +
                     "): no GPS fixes at all; dead reckoning needs at least one fix to place the path. Add a GPS "
                     "file ([files] gps) or check that it has rows");
  }
  p.frame = FrameAtFirstGoodFix(d.gps, d.settings.max_h_acc_m, d.id);
  p.fixes = ToLocalFixes(d.gps, *p.frame, d.settings.max_h_acc_m, &s.gps_filter);
  std::vector<double> fix_times;
  fix_times.reserve(p.fixes.size());
  for (const LocalFix& f : p.fixes) fix_times.push_back(f.t_s);
  s.gps_rate_hz = fix_times.size() >= 2 ? DetectRateHz(fix_times) : kNaN;
  p.truth_1hz = GroundTruth1Hz(p.fixes, &s.truth_seconds_unfiltered);
  s.truth_seconds = p.truth_1hz.size();

  if (d.accel_g.empty() && d.collar_epochs.empty()) {
    throw InputError("deployment " + d.id + " (" + d.source +
                     "): neither accelerometer+magnetometer streams nor on-collar epochs were read; add "
                     "[files] accel and mag, or [files] epochs");
  }
  p.magcal = Calibrate(d);
  s.magcal_source = d.settings.mag_calibration;
  s.magcal_method = p.magcal.method;
  s.magcal_residual = p.magcal.residual_rms;

  EpochOptions eo;
  eo.epoch_s = d.settings.epoch_s;
  eo.stationary_vedba_g = d.settings.stationary_vedba_g;
  eo.gap_s = d.settings.gap_s;
  std::string why;
  if (!eo.IsValid(&why)) throw InputError("deployment " + d.id + ": " + why);
  if (!d.accel_g.empty()) {
    if (d.mag.empty()) {
      throw InputError("deployment " + d.id + " (" + d.source +
                       "): an accelerometer stream but no magnetometer stream; heading needs [files] mag");
    }
    p.epochs = ComputeEpochs(d.accel_g, d.mag, p.magcal, eo, &s.epochs);
    s.duration_s = d.accel_g.t_s.back() - d.accel_g.t_s.front();
  } else {
    try {
      p.epochs = EpochsFromCollar(d.collar_epochs, p.magcal, eo, &s.epochs);
    } catch (const InputError& e) {
      throw InputError("deployment " + d.id + " (" + d.source + "): " + e.what());  // It does not know the file.
    }
    s.duration_s = d.collar_epochs.back().t_s + d.settings.epoch_s - d.collar_epochs.front().t_s;
  }
  s.accel_rate_hz = s.epochs.accel_rate_hz;
  s.mag_rate_hz = s.epochs.mag_rate_hz;
  if (p.epochs.empty()) throw InputError(NoEpochsMessage(d, s.epochs));
  AttachGpsMeanSpeed(p.fixes, &p.epochs);
  for (const Epoch& e : p.epochs) {
    s.stationary_epochs += e.stationary ? 1 : 0;
    s.epochs_with_gps_speed += std::isfinite(e.gps_speed_mps) ? 1 : 0;
  }

  if (!d.truth_file.empty()) {
    p.true_path = ReadTruePath(d.truth_file, *p.frame);
    s.true_path_seconds = p.true_path.size();
  }
  return p;
}

}  // namespace reckon
