// What Prepare() found, as `run` prints it and as a run record keeps it (eval/run.h).
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "core/error.h"
#include "core/io/run_record.h"
#include "eval/run.h"

namespace reckon {

namespace {

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A stream's share of its span with data, and its bursts when it has gaps: "6.7 % of the time (28 bursts, median
// 4.0 s every 60.0 s)".
std::string CoverageText(const StreamCoverage& c) {
  std::string text = Num(100.0 * c.duty_cycle, 1) + " % of the time";
  if (c.bursts > 1) {
    text += " (" + std::to_string(c.bursts) + " bursts, median " + Num(c.median_burst_s, 1) + " s every " +
            Num(c.median_period_s, 1) + " s)";
  }
  return text;
}

// A diving animal's depth rates in the run record (only where a depth column is declared, so that the records of
// other deployments stay as they were).
nlohmann::json DepthJson(const DepthRateSummary& d) {
  return {{"column", d.column},
          {"samples", d.samples},
          {"min_depth_m", NumberOrNull(d.min_depth_m)},
          {"max_depth_m", NumberOrNull(d.max_depth_m)},
          {"rate_window_s", d.window_s},
          {"epochs_with_rate", d.epochs_with_rate},
          {"epochs_without_rate", d.epochs_without_rate},
          {"median_abs_rate_mps", NumberOrNull(d.median_abs_rate_mps)},
          {"max_abs_rate_mps", NumberOrNull(d.max_abs_rate_mps)},
          {"speed", "horizontal: sign(v) sqrt(max(0, v^2 - depth_rate^2))"}};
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
  if (s.epochs.accel_coverage.rows > 0) {
    out << "  recording          accel " << CoverageText(s.epochs.accel_coverage);
    if (s.epochs.mag_coverage.rows > 0) out << ", mag " << CoverageText(s.epochs.mag_coverage);
    out << "\n";
  }
  if (p.settings.declination_deg != 0.0) {
    out << "  heading            true north: declination " << Formatted("%+.2f", p.settings.declination_deg)
        << " deg (east positive) added to the magnetic heading\n";
  } else {
    out << "  heading            magnetic north (no declination_deg given)\n";
  }
  if (s.depth.declared) {
    out << "  depth              " << s.depth.samples << " samples from column '" << s.depth.column << "' ("
        << Num(s.depth.min_depth_m, 1) << " to " << Num(s.depth.max_depth_m, 1) << " m); rate over "
        << Num(s.depth.window_s, 1) << " s in " << s.depth.epochs_with_rate << " epochs (median |rate| "
        << Num(s.depth.median_abs_rate_mps, 3) << " m/s, max " << Num(s.depth.max_abs_rate_mps, 3) << " m/s), "
        << s.depth.epochs_without_rate << " without (taken as level); speed projected on the horizontal\n";
  }
  if (s.true_path_seconds > 0) out << "  true path          " << s.true_path_seconds << " s (simulated)\n";
  for (const std::string& note : p.read_report.notes) out << "  note: " << note << "\n";
  for (const std::string& warning : s.warnings) out << "  warning: " << warning << "\n";
}

nlohmann::json PrepareSummaryJson(const PreparedDeployment& p) {
  const PrepareSummary& s = p.summary;
  const auto coverage = [](const StreamCoverage& c) {
    return nlohmann::json{{"duty_cycle", std::isfinite(c.duty_cycle) ? nlohmann::json(c.duty_cycle) : nullptr},
                          {"bursts", c.bursts},
                          {"median_burst_s", std::isfinite(c.median_burst_s) ? nlohmann::json(c.median_burst_s) : nullptr},
                          {"median_period_s",
                           std::isfinite(c.median_period_s) ? nlohmann::json(c.median_period_s) : nullptr}};
  };
  nlohmann::json out = {{"declination_deg", p.settings.declination_deg},
                        {"heading_reference", p.settings.declination_deg != 0.0 ? "true north" : "magnetic north"},
                        {"epochs", s.epochs.epochs},
                        {"windows_skipped", s.epochs.windows_skipped},
                        {"warnings", s.warnings}};
  if (s.epochs.accel_coverage.rows > 0) out["accel_recording"] = coverage(s.epochs.accel_coverage);
  if (s.depth.declared) out["depth"] = DepthJson(s.depth);
  if (s.epochs.mag_coverage.rows > 0) out["mag_recording"] = coverage(s.epochs.mag_coverage);
  return out;
}

}  // namespace reckon
