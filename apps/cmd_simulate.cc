// reckon simulate: simulated collar deployments with ground truth (one trial, a study with its manifest, or long
// deployments of epoch summaries), deterministic from a seed. The model is described in docs/simulator.md.
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/run_record.h"
#include "sim/simulate.h"

namespace reckon::app {
namespace {

struct SimulateArgs {
  std::string out;
  bool study = false;
  double minutes = 0.0;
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

void RunSimulate(SimulateArgs args) {
  sim::SimulationOptions& o = args.options;
  if (args.minutes > 0.0) o.min_trial_min = o.max_trial_min = args.minutes;
  if (args.no_multipath) o.multipath = false;
  if (args.no_outages) o.outages = false;
  o.start_unix_s = static_cast<double>(args.start_unix_s);
  std::string error;
  if (!o.IsValid(&error)) throw InputError("simulate: " + error);

  RunRecord record = StartRunRecord("simulate", o.seed);
  record.options = OptionsJson(o, args.study);
  std::printf("reckon simulate: seed %llu\n", static_cast<unsigned long long>(o.seed));

  sim::Summary summary;
  if (args.study) {
    Progress progress("simulate", sim::PlanStudy(o).size());
    summary = sim::SimulateStudy(o, args.out, [&](const sim::DeploymentSummary& d) { progress.Advance(d.id); });
    progress.Finish();
  } else {
    summary = sim::SimulateOne(o, args.out);
  }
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
  record.results = {{"deployments", deployments}, {"manifest", summary.manifest_path}};
  WriteRunRecord(record, args.out + "/run.json");
  std::cout << "wrote " << args.out << "/run.json\n";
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
  cmd->add_option("--seed", o.seed, "Seed of every random choice")->capture_default_str();
  cmd->add_flag("--study", args->study, "Write a study (individuals x trials) and its manifest study.toml");
  cmd->add_option("--individuals", o.individuals, "Individuals in a study")->capture_default_str();
  cmd->add_option("--min-trials", o.min_trials, "Fewest trials per individual")->capture_default_str();
  cmd->add_option("--max-trials", o.max_trials, "Most trials per individual")->capture_default_str();
  cmd->add_option("--minutes", args->minutes, "Every trial this long, minutes (else uniform in min..max)");
  cmd->add_option("--min-minutes", o.min_trial_min, "Shortest trial, minutes")->capture_default_str();
  cmd->add_option("--max-minutes", o.max_trial_min, "Longest trial, minutes")->capture_default_str();
  cmd->add_option("--long-days", o.long_days,
                  "Long deployments of this many days: epochs.csv (2 s summaries) + gps.csv, no raw streams");
  cmd->add_option("--fixes-per-hour", o.fixes_per_hour, "Fix schedule of long deployments")->capture_default_str();
  cmd->add_option("--walks-per-day", o.walks_per_day, "Walks per day in long deployments")->capture_default_str();
  cmd->add_option("--collar-turn-deg", o.collar_turn_deg,
                  "Sudden rotation of the collar round the neck halfway through each trial, degrees")
      ->capture_default_str();
  cmd->add_option("--outlier-fraction", o.outlier_fraction,
                  "Share of GPS fixes replaced by gross outliers (robustness tests)")->capture_default_str();
  cmd->add_option("--outlier-min-m", o.outlier_min_m, "Smallest outlier displacement, m")->capture_default_str();
  cmd->add_option("--outlier-max-m", o.outlier_max_m, "Largest outlier displacement, m")->capture_default_str();
  cmd->add_flag("--no-multipath", args->no_multipath, "No multipath episodes in the GPS");
  cmd->add_flag("--no-outages", args->no_outages, "No GPS outages");
  cmd->add_option("--lat", o.origin_lat_deg, "Site latitude, degrees")->capture_default_str();
  cmd->add_option("--lon", o.origin_lon_deg, "Site longitude, degrees")->capture_default_str();
  cmd->add_option("--declination-deg", o.declination_deg, "Magnetic declination, degrees east")
      ->capture_default_str();
  cmd->add_option("--inclination-deg", o.inclination_deg, "Magnetic inclination, degrees")->capture_default_str();
  cmd->add_option("--field-ut", o.field_ut, "Field strength, microtesla")->capture_default_str();
  cmd->add_option("--start", args->start_unix_s, "Start of the first trial, Unix seconds (whole)")
      ->capture_default_str();
  cmd->callback([args]() { RunSimulate(*args); });
}

}  // namespace reckon::app
