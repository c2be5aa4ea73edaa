// reckon simulate: simulated collar deployments with ground truth (one trial, a study with its manifest, or long
// deployments of epoch summaries), deterministic from a seed. The model is described in docs/simulator.md.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/options.h"
#include "core/error.h"
#include "core/io/output_folder.h"
#include "core/io/run_record.h"
#include "core/progress.h"
#include "sim/simulate.h"

namespace reckon::app {
namespace {

// A trial of a minute to a day (SimulationOptions::IsValid holds the same bounds).
constexpr ValueRange kTrialMinutesRange{1.0, 24 * 60.0};

struct SimulateArgs {
  std::string out;
  bool study = false;
  double minutes = kNaN;  // Not given: trial lengths drawn in [min_trial_min, max_trial_min].
  sim::SimulationOptions options;
  bool no_multipath = false, no_outages = false;
  long long start_unix_s = static_cast<long long>(sim::SimulationOptions().start_unix_s);
};

nlohmann::json OptionsJson(const sim::SimulationOptions& o, bool study) {
  return {{"seed", o.seed},
          {"study", study},
          {"origin_lat_deg", o.origin_lat_deg},
          {"origin_lon_deg", o.origin_lon_deg},
          {"declination_deg", o.declination_deg},
          {"inclination_deg", o.inclination_deg},
          {"field_ut", o.field_ut},
          {"start_unix_s", o.start_unix_s},
          {"individuals", o.individuals},
          {"min_trials", o.min_trials},
          {"max_trials", o.max_trials},
          {"min_trial_min", o.min_trial_min},
          {"max_trial_min", o.max_trial_min},
          {"collar_turn_deg", o.collar_turn_deg},
          {"outlier_fraction", o.outlier_fraction},
          {"outlier_min_m", o.outlier_min_m},
          {"outlier_max_m", o.outlier_max_m},
          {"multipath", o.multipath},
          {"outages", o.outages},
          {"long_days", o.long_days},
          {"fixes_per_hour", o.fixes_per_hour},
          {"walks_per_day", o.walks_per_day}};
}

// The command that shows what the tool is for. A simulated collar logs GPS at 5 Hz: a plain `run` corrects with
// every fix, so each method reproduces the GPS. A collar that must last months gets a fix every few minutes, and
// --fixes-per-hour draws such a schedule from the 5 Hz GPS and scores the track against all of it.
std::string NextStep(const SimulateArgs& args, const sim::Summary& summary) {
  if (!summary.manifest_path.empty()) {
    return "next: reckon compare " + summary.manifest_path + " --out " + args.out +
           "-compare   (every method at every fix rate, Table 1 and the sweep)\n";
  }
  if (summary.deployments.empty()) return "";
  const std::string& toml = summary.deployments.front().toml_path;
  if (args.options.long_days > 0.0) {
    return "next: reckon run " + toml + " --method smoother --out " + args.out + "-run\n";
  }
  return "next: reckon run " + toml + " --method dcdr --fixes-per-hour 12 --out " + args.out +
         "-run\n"
         "  (the simulated GPS logs 5 Hz: without --fixes-per-hour every fix corrects the path and every method\n"
         "  reproduces the GPS; with 12 fixes per hour, a fix every 5 minutes as on a collar that must last months,\n"
         "  DR fills the 5 minutes between fixes and the track is scored against the whole GPS at 1 Hz)\n";
}

void RunSimulate(SimulateArgs args) {
  sim::SimulationOptions& o = args.options;
  if (!std::isnan(args.minutes)) o.min_trial_min = o.max_trial_min = args.minutes;
  if (args.no_multipath) o.multipath = false;
  if (args.no_outages) o.outages = false;
  o.start_unix_s = static_cast<double>(args.start_unix_s);
  std::string error;
  if (!o.IsValid(&error)) throw InputError("simulate: " + error);

  OutputFolder out(args.out, "simulate", {}, std::cout);
  RunRecord record = StartRunRecord("simulate", o.seed);
  record.options = OptionsJson(o, args.study);
  std::printf("reckon simulate: seed %llu\n", static_cast<unsigned long long>(o.seed));

  sim::Summary summary;
  if (args.study) {
    Progress progress("simulate", sim::PlanStudy(o).size());
    summary = sim::SimulateStudy(o, out.path(), [&](const sim::DeploymentSummary& d) { progress.Advance(d.id); });
    progress.Finish();
  } else {
    summary = sim::SimulateOne(o, out.path());
  }
  // The summary names files by where they were written; report them where they will be.
  const auto final_name = [&](std::string* path) {
    if (path->rfind(out.path(), 0) == 0) *path = args.out + path->substr(out.path().size());
  };
  final_name(&summary.manifest_path);
  for (sim::DeploymentSummary& d : summary.deployments) final_name(&d.toml_path);
  std::cout << summary.BriefReport();
  nlohmann::json deployments = nlohmann::json::array();
  for (const sim::DeploymentSummary& d : summary.deployments) {
    deployments.push_back({{"id", d.id},
                           {"toml", d.toml_path},
                           {"duration_s", d.duration_s},
                           {"distance_m", d.distance_m},
                           {"gps_rows", d.gps_rows},
                           {"accel_rows", d.accel_rows},
                           {"epoch_rows", d.epoch_rows}});
  }
  record.results = {{"deployments", deployments}, {"manifest", summary.manifest_path}, {"outputs", ListOutputs(out.path())}};
  WriteRunRecord(record, out.path() + "/run.json");
  out.Commit();
  std::cout << "wrote " << args.out << "/run.json\n" << NextStep(args, summary);
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  sim::SimulationOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate collar deployments with ground truth (docs/simulator.md): dogs walking with a person, their\n"
      "collar's 50 Hz accelerometer and 15 Hz magnetometer in the sensor frame, 5 Hz GPS with its errors and the\n"
      "true path at 1 Hz, written in reckon's CSV layout with a deployment.toml each. The same seed gives the same\n"
      "bytes. Examples:\n"
      "  reckon simulate --out sim1 --seed 7                     one trial of 20-60 min\n"
      "  reckon simulate --out study --seed 1 --study            9 dogs x 3-8 trials, study.toml manifest\n"
      "  reckon simulate --out year --long-days 365 --fixes-per-hour 12   on-collar 2 s epochs + fixes");
  cmd->add_option("--out", args->out, "Output folder (created if missing)")->required();
  // Ranges of the physical settings are SimulationOptions::IsValid's; here every number is checked to be one.
  AddCountOption(cmd, "--seed", &o.seed, 0, UINT64_MAX, "Seed of every random choice");
  cmd->add_flag("--study", args->study, "Write a study (individuals x trials) and its manifest study.toml");
  AddCountOption(cmd, "--individuals", &o.individuals, 1, 99, "Individuals in a study");
  AddCountOption(cmd, "--min-trials", &o.min_trials, 1, 99, "Fewest trials per individual");
  AddCountOption(cmd, "--max-trials", &o.max_trials, 1, 99, "Most trials per individual");
  AddNumberOption(cmd, "--minutes", &args->minutes, kTrialMinutesRange, "min",
                  "Every trial this long, minutes (else uniform in min..max)");
  AddNumberOption(cmd, "--min-minutes", &o.min_trial_min, kTrialMinutesRange, "min", "Shortest trial, minutes")
      ->capture_default_str();
  AddNumberOption(cmd, "--max-minutes", &o.max_trial_min, kTrialMinutesRange, "min", "Longest trial, minutes")
      ->capture_default_str();
  AddNumberOption(cmd, "--long-days", &o.long_days, kAnyFinite, "days",
                  "Long deployments of this many days: epochs.csv (2 s summaries) + gps.csv, no raw streams");
  AddNumberOption(cmd, "--fixes-per-hour", &o.fixes_per_hour, kFixRateRange_per_h, "fixes/h",
                  "Fix schedule of long deployments")
      ->capture_default_str();
  AddCountOption(cmd, "--walks-per-day", &o.walks_per_day, 0, 6, "Walks per day in long deployments");
  AddNumberOption(cmd, "--collar-turn-deg", &o.collar_turn_deg, kAnyFinite, "degrees",
                  "Sudden rotation of the collar round the neck halfway through each trial, degrees")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-fraction", &o.outlier_fraction, kFractionRange, "",
                  "Share of GPS fixes replaced by gross outliers (robustness tests)")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-min-m", &o.outlier_min_m, kOutlierDisplacementRange_m, "m",
                  "Smallest outlier displacement, m")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-max-m", &o.outlier_max_m, kOutlierDisplacementRange_m, "m",
                  "Largest outlier displacement, m")
      ->capture_default_str();
  cmd->add_flag("--no-multipath", args->no_multipath, "No multipath episodes in the GPS");
  cmd->add_flag("--no-outages", args->no_outages, "No GPS outages");
  AddNumberOption(cmd, "--lat", &o.origin_lat_deg, kAnyFinite, "degrees", "Site latitude, degrees")
      ->capture_default_str();
  AddNumberOption(cmd, "--lon", &o.origin_lon_deg, kAnyFinite, "degrees", "Site longitude, degrees")
      ->capture_default_str();
  AddNumberOption(cmd, "--declination-deg", &o.declination_deg, kAnyFinite, "degrees",
                  "Magnetic declination, degrees east")
      ->capture_default_str();
  AddNumberOption(cmd, "--inclination-deg", &o.inclination_deg, kAnyFinite, "degrees", "Magnetic inclination, degrees")
      ->capture_default_str();
  AddNumberOption(cmd, "--field-ut", &o.field_ut, kAnyFinite, "uT", "Field strength, microtesla")
      ->capture_default_str();
  AddCountOption(cmd, "--start", &args->start_unix_s, 0, static_cast<std::uint64_t>(kMaxTime_s),
                 "Start of the first trial, Unix seconds (whole)");
  cmd->callback([args]() { RunSimulate(*args); });
}

}  // namespace reckon::app
