// The smoother against the paper's method on studies it was not tuned on (docs/protocol.md): simulates the default
// study for each seed of a panel, runs the comparison on it (every method, every rate, the paper's protocol), and
// prints per seed and rate the ratio of the smoother's median 2D-RMS to DCDR's, against the simulated true path
// and the 1 Hz GPS, then the median and range over the panel, the smoother's D_p against the true path and the
// coverage of its 95 % circle, and whether each target of docs/protocol.md holds.
//   build/bench/bench_seed_panel                 the reporting panel, seeds 101-110
//   build/bench/bench_seed_panel --tuning        the tuning seeds 1-3
//   build/bench/bench_seed_panel --seeds 5,7     any seeds
//   ... [--set FIELD=VALUE ...]                  a smoother option changed (a tuning experiment; see --help)
//   ... [--set fit_vedba_curve=1]                the speed curve on (docs/smoother.md, "The speed curve")
//   ... [--set estimate_across_track_scale=0]    the error's shape held at the configured one ("The error's shape")
//   ... [--set refit_across_track_scale=0]       the shape's first fit kept through the passes (the same section)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/time.h"
#include "eval/compare.h"
#include "eval/evaluator.h"
#include "eval/report.h"
#include "sim/simulate.h"

namespace {
namespace fs = std::filesystem;
using reckon::Seconds;

// The seeds docs/protocol.md names: choices are made on the tuning seeds only, and reported on the others.
const std::vector<std::uint64_t> kTuningSeeds = {1, 2, 3};
const std::vector<std::uint64_t> kReportingSeeds = {101, 102, 103, 104, 105, 106, 107, 108, 109, 110};


// The smoother options a tuning experiment may change with --set, by their field names in smoother_options.h.
std::map<std::string, double*> SettableFields(reckon::SmootherOptions* o) {
  return {{"bias_prior_sigma_rad", &o->bias_prior_sigma_rad},
          {"m_prior_sigma_log", &o->m_prior_sigma_log},
          {"c_prior_sigma_mps", &o->c_prior_sigma_mps},
          {"speed_sigma_mps", &o->speed_sigma_mps},
          {"speed_sigma_fraction", &o->speed_sigma_fraction},
          {"heading_sigma_rad", &o->heading_sigma_rad},
          {"speed_error_correlation_s", &o->speed_error_correlation_s},
          {"heading_error_correlation_s", &o->heading_error_correlation_s},
          {"across_track_scale", &o->across_track_scale},
          {"noise_scale_min", &o->noise_scale_min},
          {"outlier_threshold_sigma", &o->outlier_threshold_sigma},
          {"fix_error_correlation_s", &o->fix_error_correlation_s},
          {"bias_random_walk_rad_per_sqrt_s", &o->bias_random_walk_rad_per_sqrt_s},
          {"screening_function_tolerance", &o->screening_function_tolerance}};
}

std::vector<std::uint64_t> ParseSeeds(const std::string& list) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) seeds.push_back(std::stoull(item));
  return seeds;
}

double MedianOf(std::vector<double> v) {
  if (v.empty()) return reckon::kNaN;
  return reckon::ComputeQuartiles(v).median;
}

double At(const nlohmann::json& summary, const char* table, const char* method, const std::string& rate,
          const char* what) {
  const nlohmann::json* v = &summary;
  for (const std::string& key : {std::string(table), std::string(method), rate, std::string(what)}) {
    if (!v->contains(key)) return reckon::kNaN;
    v = &(*v)[key];
  }
  return v->contains("median") && (*v)["median"].is_number() ? (*v)["median"].get<double>() : reckon::kNaN;
}

}  // namespace

namespace {

// What the command line chose: the seeds, the panel's name and the smoother options changed (FIELD=VALUE).
struct Panel {
  std::vector<std::uint64_t> seeds = kReportingSeeds;
  std::string name = "reporting";
  std::vector<std::string> changed;
};

// The per-seed figures, by rate: ratio[reference][rate], and the smoother's D_p and 95 % coverage vs the truth.
struct PanelFigures {
  std::map<std::string, std::map<std::string, std::vector<double>>> ratio;
  std::map<std::string, std::vector<double>> dp_true, coverage;
};

// Parses the arguments into *panel and *o; false (with the reason on standard error) for a bad one.
bool ParseArguments(int argc, char** argv, Panel* panel, reckon::CompareOptions* o) {
  std::map<std::string, double*> fields = SettableFields(&o->smoother_options);
  // The switches that are not numbers, each with the one value an experiment sets.
  std::map<std::string, std::pair<bool*, bool>> switches = {
      {"fit_vedba_curve=1", {&o->smoother_options.fit_vedba_curve, true}},
      {"estimate_across_track_scale=0", {&o->smoother_options.estimate_across_track_scale, false}},
      {"refit_across_track_scale=0", {&o->smoother_options.refit_across_track_scale, false}},
      {"choose_speed_by_held_out_fixes=0", {&o->smoother_options.choose_speed_by_held_out_fixes, false}}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--tuning") {
      panel->seeds = kTuningSeeds;
      panel->name = "tuning";
    } else if (arg == "--seeds" && i + 1 < argc) {
      panel->seeds = ParseSeeds(argv[++i]);
      panel->name = "chosen";
    } else if (arg == "--set" && i + 1 < argc && switches.count(argv[i + 1]) > 0) {
      *switches[argv[i + 1]].first = switches[argv[i + 1]].second;
      panel->changed.push_back(argv[++i]);
    } else if (arg == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos || fields.count(kv.substr(0, eq)) == 0) {
        std::fprintf(stderr, "--set %s: expected FIELD=VALUE with FIELD one of:", kv.c_str());
        for (const auto& [name, ptr] : fields) std::fprintf(stderr, " %s", name.c_str());
        std::fprintf(stderr, "\n");
        return false;
      }
      *fields[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      panel->changed.push_back(kv);
    } else {
      std::fprintf(stderr, "usage: bench_seed_panel [--tuning | --seeds S1,S2,...] [--set FIELD=VALUE ...]\n");
      return false;
    }
  }
  return true;
}

// Simulates and compares the study of every seed in `dir`, printing a row per seed; returns the figures.
PanelFigures RunPanel(const Panel& panel, const reckon::CompareOptions& o, const std::vector<std::string>& rates,
                      const fs::path& dir) {
  PanelFigures figures;
  auto& ratio = figures.ratio;
  auto& dp_true = figures.dp_true;
  auto& coverage = figures.coverage;
  for (std::uint64_t seed : panel.seeds) {
    const auto t0 = std::chrono::steady_clock::now();
    fs::remove_all(dir);
    reckon::sim::SimulationOptions sim;
    sim.seed = seed;
    reckon::sim::SimulateStudy(sim, (dir / "study").string());
    std::size_t failures = 0;
    nlohmann::json summary;
    try {
      const reckon::CompareResult result = reckon::CompareStudy((dir / "study").string(), o);
      failures = result.c.failures.size();
      summary = result.summary;
    } catch (const std::exception& e) {
      std::printf("%-6llu compare failed: %s\n", static_cast<unsigned long long>(seed), e.what());
      continue;
    }
    std::printf("%-6llu", static_cast<unsigned long long>(seed));
    for (const std::string& r : rates) {
      const double vs_true = At(summary, "methods_vs_true", "smoother", r, "rms_m") /
                             At(summary, "methods_vs_true", "dcdr", r, "rms_m");
      const double vs_gps =
          At(summary, "methods", "smoother", r, "rms_m") / At(summary, "methods", "dcdr", r, "rms_m");
      ratio["true"][r].push_back(vs_true);
      ratio["gps"][r].push_back(vs_gps);
      dp_true[r].push_back(At(summary, "methods_vs_true", "smoother", r, "dp"));
      const auto& cov = summary["smoother_coverage"];
      if (cov.contains(r) && cov[r].contains("circle95_vs_true")) {
        coverage[r].push_back(cov[r]["circle95_vs_true"].get<double>());
      }
      char cell[32];
      std::snprintf(cell, sizeof cell, "%.2f (%.2f)", vs_true, vs_gps);
      std::printf(" %13s", cell);
    }
    std::printf("  %8zu  %4.0f s\n", failures, Seconds(t0));
  }
  return figures;
}

// The panel's median [min, max] per rate, and the targets of docs/protocol.md.
void PrintPanel(const PanelFigures& figures, const std::vector<std::string>& rates) {
  auto ratio = figures.ratio;
  auto dp_true = figures.dp_true;
  const auto& coverage = figures.coverage;
  std::printf("\nover the panel: median [min, max]\n%-22s", "");
  for (const std::string& r : rates) std::printf(" %17s", (r + "/h").c_str());
  auto row = [&](const char* name, const std::map<std::string, std::vector<double>>& by_rate, const char* fmt) {
    std::printf("\n%-22s", name);
    for (const std::string& r : rates) {
      const auto it = by_rate.find(r);
      if (it == by_rate.end() || it->second.empty()) {
        std::printf(" %17s", "-");
        continue;
      }
      const auto [lo, hi] = std::minmax_element(it->second.begin(), it->second.end());
      char cell[48];
      std::snprintf(cell, sizeof cell, fmt, MedianOf(it->second), *lo, *hi);
      std::printf(" %17s", cell);
    }
  };
  row("ratio vs true", ratio["true"], "%.2f [%.2f,%.2f]");
  row("ratio vs 1 Hz GPS", ratio["gps"], "%.2f [%.2f,%.2f]");
  row("smoother D_p vs true", dp_true, "%.3f [%.2f,%.2f]");
  row("95% circle coverage", coverage, "%.3f [%.2f,%.2f]");
  std::printf("\n\ntargets (docs/protocol.md):\n");
  bool no_worse = true;
  for (const std::string& r : rates) {
    for (double v : ratio["true"][r]) no_worse = no_worse && !(v > 1.0);
  }
  std::printf("  smoother no worse than DCDR vs true at every rate on every seed: %s\n", no_worse ? "yes" : "NO");
  std::printf("  median ratio at 12/h <= 0.6: %.3f (%s)\n", MedianOf(ratio["true"]["12"]),
              MedianOf(ratio["true"]["12"]) <= 0.6 ? "yes" : "NO");
  const double dp12 = MedianOf(dp_true["12"]);
  std::printf("  median D_p vs true at 12/h in [0.97, 1.03]: %.3f (%s)\n", dp12,
              dp12 >= 0.97 && dp12 <= 1.03 ? "yes" : "NO");
}

}  // namespace

int main(int argc, char** argv) {
  Panel panel;
  reckon::CompareOptions o;
  o.make_figures = false;
  o.tracks = reckon::TrackSelection::kNone;
  if (!ParseArguments(argc, argv, &panel, &o)) return 2;
  std::string why;
  if (!o.IsValid(&why)) {
    std::fprintf(stderr, "invalid options: %s\n", why.c_str());
    return 2;
  }
  // One folder per process: two panels may run side by side.
  const fs::path dir = fs::temp_directory_path() / ("reckon-bench-seed-panel-" + std::to_string(getpid()));
  std::printf("panel: %s seeds", panel.name.c_str());
  for (std::uint64_t s : panel.seeds) std::printf(" %llu", static_cast<unsigned long long>(s));
  std::printf("; smoother options changed: %s\n", panel.changed.empty() ? "none (the defaults)" : "");
  for (const std::string& c : panel.changed) std::printf("  %s\n", c.c_str());

  std::vector<std::string> rates;
  for (double r : o.fixes_per_hour) rates.push_back(reckon::RateKey(r));
  std::printf("\nper seed: smoother / DCDR median 2D-RMS vs the true path (vs the 1 Hz GPS)\n%-6s", "seed");
  for (const std::string& r : rates) std::printf(" %13s", (r + "/h").c_str());
  std::printf("  failures  time\n");
  const PanelFigures figures = RunPanel(panel, o, rates, dir);
  fs::remove_all(dir);
  PrintPanel(figures, rates);
  return 0;
}
