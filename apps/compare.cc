#include "apps/compare.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/common.h"
#include "core/error.h"
#include "core/io/run_record.h"
#include "eval/battery.h"
#include "eval/report.h"

namespace reckon::app {
namespace fs = std::filesystem;
namespace {

void PrintReference(const Comparison& c, const nlohmann::json& summary) {
  const auto it = summary.find("reference_vs_true");
  if (it == summary.end()) return;
  const std::string key = RateKey(c.o.table_fixes_per_hour);
  if (!it->contains(key)) return;
  const nlohmann::json& e = (*it)[key];
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "1 Hz GPS reference against the true path (at %s fixes/h): median 2D-RMS %.2f m, D_p %.3f", key.c_str(),
                e["rms_m"]["median"].get<double>(), e["dp"]["median"].get<double>());
  std::cout << buf << "\n";
}

// On standard error, so that a piped table stays clean; summary.json has the same list.
void PrintFailures(const std::vector<Failure>& failures) {
  if (failures.empty()) return;
  std::cerr << "reckon compare: " << failures.size()
            << " deployment(s) or (deployment, rate) pairs left out of the study (the rest were scored):\n";
  for (const Failure& f : failures) {
    std::cerr << "  " << f.deployment << " (" << f.stage;
    if (std::isfinite(f.fixes_per_hour)) std::cerr << " at " << RateKey(f.fixes_per_hour) << " fixes/h";
    std::cerr << "): " << f.reason << "\n";
  }
}

void PrintCoverage(const Comparison& c, const nlohmann::json& summary) {
  if (!summary.contains("smoother_coverage") || !summary["smoother_coverage"].is_object()) return;
  const nlohmann::json& all = summary["smoother_coverage"];
  const std::string suffix = c.has_truth ? "_vs_true" : "_vs_gps";
  std::cout << "smoother uncertainty, share of " << (c.has_truth ? "true-path" : "1 Hz GPS")
            << " seconds inside its 95 % circle (0.95 if calibrated) / its 2DRMS circle (0.954-0.982):\n ";
  for (double rate : c.o.fixes_per_hour) {
    if (!all.contains(RateKey(rate))) continue;
    const nlohmann::json& entry = all[RateKey(rate)];
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s/h %.3f/%.3f", RateKey(rate).c_str(),
                  entry["circle95" + suffix].get<double>(), entry["circle2drms" + suffix].get<double>());
    std::cout << buf;
  }
  std::cout << "\n";
}

// What the comparison found, on standard output (and its failures on standard error).
void PrintComparison(const CompareResult& r, const ComparisonFiles& files) {
  const Comparison& c = r.c;
  std::cout << "study " << r.study_name << ": " << c.trials.size() << " deployments, " << c.by_individual.size()
            << " individuals, " << r.scored << " trials scored; speed model " << c.model_source << "\n\n";
  std::cout << r.table_md << "\n";
  if (c.has_truth) std::cout << r.table_true_md << "\n";
  std::cout << SweepText(r.results, BatteryModel()) << "\n";
  PrintCoverage(c, r.summary);
  PrintReference(c, r.summary);
  // NaN widths are not printed as "nan": with --no-smoother nothing was trained, and where no training trial was long
  // enough to split the smoother keeps its options' default widths; summary.json has them as null.
  if (c.prior_spread.is_object() && c.prior_spread["m_sigma_log"].is_number() &&
      std::isfinite(c.prior_spread["m_sigma_log"].get<double>()) &&
      c.prior_spread["individuals"].get<std::size_t>() > 0) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "trained smoother: prior widths from %zu training trials' split-half spread: %.3f in log m, "
                  "%.3f m/s in c; DR noise level per individual in summary.json (speed_models)",
                  c.prior_spread["individuals"].get<std::size_t>(), c.prior_spread["m_sigma_log"].get<double>(),
                  c.prior_spread["c_sigma_mps"].get<double>());
    std::cout << buf << "\n";
  }
  for (const std::string& n : files.figure_notes) std::cout << "figures: " << n << "\n";
  if (!r.nothing_scored.empty()) {
    std::cout << r.nothing_scored << "\n";
  } else if (r.unscorable > 0) {
    std::cout << "note: " << r.unscorable
              << " (trial, rate) pairs had fewer than two fixes inside the sensor data (a trial shorter than the fix "
                 "interval) and were not scored\n";
  }
  PrintFailures(c.failures);
  // out_dir may be the command line's staging folder (core/io/output_folder.h); the command says where it lands.
  std::cout << "wrote {";
  for (const std::string& f : files.written) std::cout << f << ",";
  std::cout << "run.json}\n";
}

}  // namespace

CompareOutcome RunCompare(const std::string& study_path, const std::string& out_dir, const CompareOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("reckon compare: " + why);
  RunRecord record = StartRunRecord("compare", o.seed);
  const CompareResult r = CompareStudy(study_path, o);
  const Comparison& c = r.c;
  fs::create_directories(out_dir);
  PrintComparison(r, WriteComparison(r, out_dir));
  record.inputs = c.inputs;
  nlohmann::json opts = {{"fixes_per_hour", o.fixes_per_hour},
                         {"table_fixes_per_hour", o.table_fixes_per_hour},
                         {"seed", o.seed},
                         {"speed_model_source", c.model_source},
                         {"smoother", o.smoother},
                         {"smoother_prior", ToString(o.smoother_prior)},
                         {"smoother_speed_curve", o.smoother_options.fit_vedba_curve},
                         {"outlier_fraction", o.outlier_fraction},
                         {"outlier_min_m", o.outlier_min_m},
                         {"outlier_max_m", o.outlier_max_m},
                         {"threads", r.threads},
                         {"tracks", ToString(o.tracks)}};
  if (o.fixed_speed_model) opts["speed_model"] = {o.speed_model.m_mps_per_g, o.speed_model.c_mps};
  record.options = opts;
  record.results = {{"trials_scored", r.scored}, {"deployments", c.trials.size()}, {"failures", c.failures.size()},
                    // What the training trials taught the trained smoother (per individual in summary.json).
                    {"smoother_prior_spread", c.prior_spread}};
  // Every output with its checksum, so that a reader (or a test) can tell a complete set from a mixed one.
  record.results["outputs"] = ListOutputs(out_dir, /*with_sha256=*/true);
  WriteRunRecord(record, (fs::path(out_dir) / "run.json").string());
  CompareOutcome outcome;
  outcome.trials_scored = r.scored;
  outcome.failures = c.failures.size();
  outcome.nothing_scored = !r.nothing_scored.empty();
  return outcome;
}

}  // namespace reckon::app
