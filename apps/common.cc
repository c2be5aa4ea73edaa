#include "apps/common.h"

#include "core/progress.h"

#include <cmath>
#include <cstdio>

namespace reckon::app {

std::vector<std::string>& CommandLine() {
  static std::vector<std::string> argv;
  return argv;
}

RunRecord StartRunRecord(const std::string& command, std::uint64_t seed) {
  RunRecord record;
  record.command = command;
  record.argv = CommandLine();
  record.seed = seed;
  return record;
}

namespace {
std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
}  // namespace

void PrintPrepareSummary(std::ostream& out, const PreparedDeployment& p) {
  const PrepareSummary& s = p.summary;
  out << "deployment " << p.id << " (individual " << p.individual << ", trial " << p.trial << ") from " << p.source
      << "\n";
  out << "  duration           " << Num(s.duration_s / 60.0, 1) << " min\n";
  out << "  rates              accel " << Num(s.accel_rate_hz, 1) << " Hz, mag " << Num(s.mag_rate_hz, 1) << " Hz, GPS ";
  if (s.gps_rate_hz >= 0.5) {
    out << Num(s.gps_rate_hz, 2) << " Hz\n";
  } else {
    out << Num(s.gps_rate_hz * 3600.0, 1) << " fixes/h (median interval)\n";
  }
  out << "  GPS fixes          kept " << s.gps_filter.kept << ", dropped " << s.gps_filter.dropped_accuracy
      << " (accuracy > " << Num(p.settings.max_h_acc_m, 1) << " m)";
  if (s.gps_filter.missing_accuracy > 0) out << ", " << s.gps_filter.missing_accuracy << " without accuracy (kept)";
  out << "\n";
  if (s.gps_rate_hz > 1.5) {
    out << "  ground truth       " << s.truth_seconds << " s at 1 Hz (low-passed at 0.5 Hz and decimated)";
    if (s.truth_seconds_unfiltered > 0) {
      out << ", " << s.truth_seconds_unfiltered << " s left out (an isolated fix between gaps cannot be low-passed)";
    }
    out << "\n";
  } else {
    out << "  ground truth       " << s.truth_seconds << " fixes as they are (not faster than 1 Hz)\n";
  }
  out << "  mag calibration    from " << ToString(s.magcal_source) << ": " << s.magcal_method << ", residual RMS "
      << Num(s.magcal_residual * 100.0, 2) << " % of field\n";
  out << "  epochs             " << s.epochs.epochs << " of " << Num(p.settings.epoch_s, 1) << " s ("
      << s.epochs.windows_skipped << " window(s) skipped for gaps, " << s.stationary_epochs << " stationary, "
      << s.epochs_with_gps_speed << " with GPS speed)\n";
  if (s.true_path_seconds > 0) out << "  true path          " << s.true_path_seconds << " s (simulated)\n";
  for (const std::string& note : p.read_report.notes) out << "  note: " << note << "\n";
}

PreparedDeployment ReadAndPrepare(const std::string& path, const ReadOverrides& overrides) {
  Progress progress("reading " + path, 2);
  const Deployment deployment = ReadDeployment(path, overrides);
  progress.Advance("read; calibrating and making epochs");
  PreparedDeployment prepared = Prepare(deployment);
  progress.Advance("prepared");
  return prepared;
}

}  // namespace reckon::app
