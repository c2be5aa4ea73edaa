// Whole runs: one deployment or a study of individuals × trials with its manifest.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/io/output.h"
#include "core/time.h"
#include "sim/random.h"
#include "sim/simulate.h"

namespace reckon::sim {
namespace {

constexpr double kDay_s = 86400.0;

void MakeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(At(dir, 0, "cannot create output directory (" + ec.message() + "); check the path"));
}

void CheckOptions(const SimulationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("simulate: invalid option: " + error);
}

std::string IndividualId(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "d%02d", i + 1);
  return buf;
}

double TrialLength_s(const SimulationOptions& o, Rng* rng) {
  return std::round(rng->Uniform(o.min_trial_min, o.max_trial_min) * 60.0);
}

}  // namespace

std::string Summary::BriefReport() const {
  std::ostringstream r;
  std::size_t accel = 0, mag = 0, gps = 0, epochs = 0;
  double distance = 0.0, duration = 0.0, gait[kGaits] = {0, 0, 0, 0};
  std::uint64_t bytes = 0;
  for (const DeploymentSummary& d : deployments) {
    accel += d.accel_rows;
    mag += d.mag_rows;
    gps += d.gps_rows;
    epochs += d.epoch_rows;
    distance += d.distance_m;
    duration += d.duration_s;
    bytes += d.bytes;
    for (int g = 0; g < kGaits; ++g) gait[g] += d.gait_fraction[g] * d.duration_s;
  }
  r << "seed " << seed << ": " << deployments.size() << " deployment(s), " << duration / 60.0 << " min, "
    << distance / 1000.0 << " km true path (mean " << (duration > 0 ? distance / duration : 0.0) << " m/s)\n";
  r << "time share rest/walk/trot/gallop:";
  for (int g = 0; g < kGaits; ++g) r << " " << (duration > 0 ? gait[g] / duration : 0.0);
  r << "\nrows: accel " << accel << ", mag " << mag << ", gps " << gps << ", epochs " << epochs << "; "
    << bytes / 1e6 << " MB in " << seconds << " s\n";
  if (!manifest_path.empty()) r << "manifest: " << manifest_path << "\n";
  return r.str();
}

Summary SimulateOne(const SimulationOptions& options, const std::string& out_dir) {
  CheckOptions(options);
  const auto t0 = std::chrono::steady_clock::now();
  MakeDirs(out_dir);
  Summary summary;
  summary.seed = options.seed;
  const Individual ind = DrawIndividual(IndividualId(0), options.seed);
  if (options.long_days > 0.0) {
    summary.deployments.push_back(SimulateLongDeployment(options, ind, "long", out_dir, options.long_days <= 7.0));
  } else {
    Rng rng(MixSeed(options.seed, "schedule/" + ind.id));
    const double len = TrialLength_s(options, &rng);
    const SimulatedTrial trial = SimulateTrial(options, ind, "t1", options.start_unix_s, len);
    summary.deployments.push_back(WriteTrial(trial, out_dir));
  }
  summary.seconds = Seconds(t0);
  return summary;
}

std::vector<PlannedDeployment> PlanStudy(const SimulationOptions& options) {
  std::vector<PlannedDeployment> plan;
  for (int i = 0; i < options.individuals; ++i) {
    const Individual ind = DrawIndividual(IndividualId(i), options.seed);
    Rng rng(MixSeed(options.seed, "schedule/" + ind.id));
    const int span = options.max_trials - options.min_trials + 1;
    const int trials = options.long_days > 0.0 ? 1 : options.min_trials + static_cast<int>(rng.Next() % span);
    for (int k = 0; k < trials; ++k) {
      PlannedDeployment p;
      p.individual = ind;
      if (options.long_days > 0.0) {
        p.trial = "long";
        p.start_s = options.start_unix_s;
        p.duration_s = options.long_days * kDay_s;
      } else {
        // Trials on different days, each individual at its own hour of the morning.
        p.trial = "t" + std::to_string(k + 1);
        p.start_s = options.start_unix_s + k * kDay_s + i * 900.0;
        p.duration_s = TrialLength_s(options, &rng);
      }
      plan.push_back(std::move(p));
    }
  }
  return plan;
}

Summary SimulateStudy(const SimulationOptions& options, const std::string& out_dir,
                      const std::function<void(const DeploymentSummary&)>& on_deployment) {
  CheckOptions(options);
  const auto t0 = std::chrono::steady_clock::now();
  MakeDirs(out_dir);
  Summary summary;
  summary.seed = options.seed;
  std::ostringstream manifest;
  manifest << "# Study manifest (docs/formats.md, \"Study manifest\"), written by reckon simulate, seed "
           << options.seed << ".\n";
  manifest << "name = \"simulated\"\n";
  for (const PlannedDeployment& p : PlanStudy(options)) {
    const std::string rel = p.individual.id + "/" + p.trial;
    const std::string dir = out_dir + "/" + rel;
    MakeDirs(dir);
    if (options.long_days > 0.0) {
      summary.deployments.push_back(SimulateLongDeployment(options, p.individual, p.trial, dir, options.long_days <= 7.0));
    } else {
      const SimulatedTrial t = SimulateTrial(options, p.individual, p.trial, p.start_s, p.duration_s);
      summary.deployments.push_back(WriteTrial(t, dir));
    }
    if (on_deployment) on_deployment(summary.deployments.back());
    manifest << "\n[[deployment]]\nindividual = \"" << p.individual.id << "\"\ntrial = \"" << p.trial
             << "\"\npath = \"" << rel << "/deployment.toml\"\n";
  }
  summary.manifest_path = out_dir + "/study.toml";
  WriteFileAtomically(summary.manifest_path, manifest.str());
  summary.seconds = Seconds(t0);
  return summary;
}

}  // namespace reckon::sim
