#include "core/prep/pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

#include "core/error.h"
#include "core/io/time_parse.h"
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

// Why one stream left windows short, from its coverage: clumped or jittery stamps (its median step promises a rate
// it does not keep), bursts shorter than an epoch, or plain gaps. "" when it left none short.
std::string StreamCause(const char* stream, double median_rate_hz, const StreamCoverage& c, std::size_t short_windows,
                        std::size_t windows_skipped, const DeploymentSettings& settings) {
  if (short_windows == 0) return "";
  char buffer[700];
  if (c.mean_rate_hz < 0.5 * median_rate_hz) {
    std::snprintf(buffer, sizeof buffer,
                  " The %s's time stamps are irregular: its median step gives %.4g Hz, but where it records it "
                  "averages %.3g Hz (%zu rows in %.3g min), so a %g s window expects about %.0f samples and holds "
                  "about %.0f (%zu windows short). Its stamps come in clumps or jitter (a clock logged in batches, "
                  "or rounded): check its time column; for rows sharing whole-second stamps give its rate_hz.",
                  stream, median_rate_hz, c.mean_rate_hz, c.rows, c.span_s / 60.0, settings.epoch_s,
                  settings.epoch_s * median_rate_hz, settings.epoch_s * c.mean_rate_hz, short_windows);
  } else if (c.duty_cycle < kMostlyGapsDutyCycle && c.median_burst_s < settings.epoch_s) {
    std::snprintf(buffer, sizeof buffer,
                  " The %s records in bursts of %.3g s every %.3g s (%.1f %% of the time), shorter than one %g s "
                  "epoch: set epoch_s to at most the burst length.",
                  stream, c.median_burst_s, c.median_period_s, 100.0 * c.duty_cycle, settings.epoch_s);
  } else if (10 * short_windows < windows_skipped) {
    return "";  // A window or two at the ends: not the cause.
  } else {
    std::snprintf(buffer, sizeof buffer,
                  " %zu window(s) held too few %s samples (below 80 %% of %g s at %.4g Hz) or a step longer than "
                  "gap_s (%g s).",
                  short_windows, stream, settings.epoch_s, median_rate_hz, settings.gap_s);
  }
  return buffer;
}

// Why a deployment gave no epoch at all: each stream's cause where one is found, else the rates detected and the
// settings a window needs.
std::string NoEpochsMessage(const Deployment& d, const EpochSummary& e) {
  std::string causes = StreamCause("accelerometer", e.accel_rate_hz, e.accel_coverage, e.windows_short_accel,
                                   e.windows_skipped, d.settings) +
                       StreamCause("magnetometer", e.mag_rate_hz, e.mag_coverage, e.windows_short_mag,
                                   e.windows_skipped, d.settings);
  char buffer[400];
  std::snprintf(buffer, sizeof buffer,
                "no complete epoch of %g s: %zu window(s) skipped (detected rates: accelerometer %.3g Hz, "
                "magnetometer %.3g Hz).",
                d.settings.epoch_s, e.windows_skipped, e.accel_rate_hz, e.mag_rate_hz);
  if (causes.empty()) {
    char need[200];
    std::snprintf(need, sizeof need,
                  " A window needs both streams to cover it without a step longer than gap_s (%g s); check gap_s, "
                  "epoch_s and the streams' rate_hz",
                  d.settings.gap_s);
    causes = need;
  }
  return "deployment " + d.id + " (" + d.source + "): " + buffer + causes;
}

// A stream recording less than kMostlyGapsDutyCycle of its span: the warning with its figure. Between its bursts no
// epoch exists, so DR holds the position there (baselines/dead_reckoning.h) and the fixes take up the displacement.
void WarnIfMostlyGaps(const char* stream, const StreamCoverage& c, const EpochSummary& e,
                      std::vector<std::string>* warnings) {
  if (!(c.duty_cycle < kMostlyGapsDutyCycle)) return;
  char buffer[480];
  std::snprintf(buffer, sizeof buffer,
                "the %s records only %.1f %% of the time (%zu bursts, median %.3g s every %.3g s): %zu of %zu "
                "windows skipped; epochs exist only inside its bursts, the speed model is fitted on those, and DR "
                "holds the position between them (the fixes take up the displacement)",
                stream, 100.0 * c.duty_cycle, c.bursts, c.median_burst_s, c.median_period_s, e.windows_skipped,
                e.windows_skipped + e.epochs);
  warnings->push_back(buffer);
}

// Magnetic headings turned to true north: heading + declination (east positive), wrapped to [0, 2π).
void ApplyDeclination(double declination_deg, std::vector<Epoch>* epochs) {
  if (declination_deg == 0.0) return;
  const double declination_rad = declination_deg * kPi / 180.0;
  for (Epoch& e : *epochs) {
    if (std::isfinite(e.heading_rad)) e.heading_rad = StoredHeading(WrapTwoPi(e.heading_rad + declination_rad));
  }
}

}  // namespace

std::vector<TrackPoint> AsTrackPoints(const std::vector<LocalFix>& fixes) {
  std::vector<TrackPoint> points;
  points.reserve(fixes.size());
  for (const LocalFix& f : fixes) points.push_back({f.t_s, f.east_m, f.north_m, f.h_acc_m});
  return points;
}

namespace {

// The median of every k-th value of `values` (at most about 100,000 of them): enough for a plausibility check.
double SampledMedian(std::size_t n, const std::function<double(std::size_t)>& value) {
  std::vector<double> sample;
  const std::size_t step = std::max<std::size_t>(1, n / 100000);
  for (std::size_t i = 0; i < n; i += step) {
    const double v = value(i);
    if (std::isfinite(v)) sample.push_back(v);
  }
  if (sample.empty()) return kNaN;
  std::nth_element(sample.begin(), sample.begin() + static_cast<long>(sample.size() / 2), sample.end());
  return sample[sample.size() / 2];
}

// Sensor data that passes every check of its own but does not read as a collar on an animal (each a silent wrong
// answer before a review on 22 December 2026): warnings that say what to check.
// The collar frame is z down: at rest the accelerometer reads (0, 0, -1) g (docs/conventions.md).
void WarnIfUpsideDown(const Deployment& d, std::vector<std::string>* warnings) {
  const double z_g =
      !d.accel_g.empty()
          ? SampledMedian(d.accel_g.size(), [&](std::size_t i) { return d.accel_g.z[i]; })
          : SampledMedian(d.collar_epochs.size(), [&](std::size_t i) { return d.collar_epochs[i].mean_acc_g.z; });
  if (!(z_g > 0.5)) return;
  warnings->push_back("the accelerometer's collar z reads " + Formatted("%+.2f", z_g) +
                      " g (median), where a collar at rest reads -1 g (z down): the axes are most likely upside down, "
                      "which turns every heading; check [accel] axes (docs/formats.md)");
}

// A magnetometer stuck at one reading gives about one heading throughout (the tilt compensation still moves it by a
// few degrees: 7.6° on the sample's trial with its magnetometer held at one reading, against 116° as recorded). An
// animal that moves for 20 minutes or more turns further than 10° of circular SD, which a straight swim's or walk's
// yaw and course alone exceed; a false warning says what to check, nothing more.
void WarnIfHeadingStuck(const std::vector<Epoch>& epochs, std::vector<std::string>* warnings) {
  constexpr std::size_t kMinMovingEpochs = 600;
  constexpr double kStuckCircularSdDeg = 10.0;
  // Every k-th epoch, at most about 200,000: a year's 15.8 M cosines and sines would cost half a second.
  const std::size_t step = std::max<std::size_t>(1, epochs.size() / 200000);
  double c = 0.0, sn = 0.0;
  std::size_t moving = 0;
  for (std::size_t i = 0; i < epochs.size(); i += step) {
    const Epoch& e = epochs[i];
    if (e.stationary || !std::isfinite(e.heading_rad)) continue;
    c += std::cos(e.heading_rad);
    sn += std::sin(e.heading_rad);
    ++moving;
  }
  if (moving * step < kMinMovingEpochs || moving == 0) return;
  const double resultant = std::hypot(c, sn) / static_cast<double>(moving);
  const double sd_deg = std::sqrt(-2.0 * std::log(std::max(resultant, 1e-300))) * 180.0 / kPi;
  if (!(sd_deg < kStuckCircularSdDeg)) return;
  warnings->push_back("the heading hardly changes over " + std::to_string(moving * step) +
                      " moving epochs (circular SD " +
                      Formatted("%.1f", sd_deg) + "°): a magnetometer stuck at one reading reads so; check the "
                      "magnetometer file");
}

// A true path that shares no time with the epochs would score every method against nothing (NaN, or clamped to one
// end): an error naming the file, with both spans.
void CheckTruthOverlapsEpochs(const std::string& path, const std::vector<TrackPoint>& truth,
                              const std::vector<Epoch>& epochs) {
  if (truth.empty() || epochs.empty()) return;
  const double start_s = epochs.front().t_s, end_s = epochs.back().t_s + epochs.back().dt_s;
  if (truth.back().t_s >= start_s && truth.front().t_s <= end_s) return;
  throw InputError(path + ": the true path (" + FormatIso8601(truth.front().t_s) + " to " +
                   FormatIso8601(truth.back().t_s) + ") shares no time with the sensor data's epochs (" +
                   FormatIso8601(start_s) + " to " + FormatIso8601(end_s) +
                   "); check that it belongs to this deployment and that both clocks are UTC");
}

// Prepare, with `consumed` (the deployment's own collar_epochs, when the caller gives the deployment up) calibrated
// in place of a copy: their memory goes back as the calibrated epochs fill.
PreparedDeployment PrepareDeployment(const Deployment& d, std::vector<CollarEpoch>* consumed, unsigned threads) {
  PreparedDeployment p;
  p.id = d.id;
  p.individual = d.individual;
  p.trial = d.trial;
  p.source = d.source;
  p.settings = d.settings;
  p.read_report = d.report;
  PrepareSummary& s = p.summary;
  s.warnings.insert(s.warnings.end(), d.report.warnings.begin(), d.report.warnings.end());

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
  WarnIfUpsideDown(d, &s.warnings);  // Before the on-collar epochs are consumed.
  if (!d.accel_g.empty()) {
    if (d.mag.empty()) {
      throw InputError("deployment " + d.id + " (" + d.source +
                       "): an accelerometer stream but no magnetometer stream; heading needs [files] mag");
    }
    p.epochs = ComputeEpochs(d.accel_g, d.mag, p.magcal, eo, &s.epochs);
    s.duration_s = d.accel_g.t_s.back() - d.accel_g.t_s.front();
  } else {
    s.duration_s = d.collar_epochs.back().t_s + d.settings.epoch_s - d.collar_epochs.front().t_s;
    try {
      p.epochs = consumed != nullptr ? EpochsFromCollar(std::move(*consumed), p.magcal, eo, &s.epochs, threads)
                                     : EpochsFromCollar(d.collar_epochs, p.magcal, eo, &s.epochs);
    } catch (const InputError& e) {
      throw InputError("deployment " + d.id + " (" + d.source + "): " + e.what());  // It does not know the file.
    }
  }
  s.accel_rate_hz = s.epochs.accel_rate_hz;
  s.mag_rate_hz = s.epochs.mag_rate_hz;
  if (p.epochs.empty()) throw InputError(NoEpochsMessage(d, s.epochs));
  WarnIfHeadingStuck(p.epochs, &s.warnings);
  WarnIfMostlyGaps("accelerometer", s.epochs.accel_coverage, s.epochs, &s.warnings);
  WarnIfMostlyGaps("magnetometer", s.epochs.mag_coverage, s.epochs, &s.warnings);
  ApplyDeclination(d.settings.declination_deg, &p.epochs);
  s.depth = AttachDepthRates(d.depth, &p.epochs);
  AttachGpsMeanSpeed(p.fixes, &p.epochs);
  for (const Epoch& e : p.epochs) {
    s.stationary_epochs += e.stationary ? 1 : 0;
    s.epochs_with_gps_speed += std::isfinite(e.gps_speed_mps) ? 1 : 0;
  }

  if (!d.truth_file.empty()) {
    p.true_path = ReadTruePath(d.truth_file, *p.frame);
    s.true_path_seconds = p.true_path.size();
    CheckTruthOverlapsEpochs(d.truth_file, p.true_path, p.epochs);
  }
  return p;
}

}  // namespace

PreparedDeployment Prepare(const Deployment& deployment) { return PrepareDeployment(deployment, nullptr, 1); }

PreparedDeployment Prepare(Deployment&& deployment, unsigned threads) {
  return PrepareDeployment(deployment, &deployment.collar_epochs, threads);
}

}  // namespace reckon
