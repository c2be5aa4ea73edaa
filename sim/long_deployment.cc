// A long deployment: the dog's days (walks at fixed times, resting at home in between) at the epoch rate, streamed
// as on-collar 2 s summaries plus a regular fix schedule; no 50 Hz data is ever held.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/local_frame.h"
#include "core/io/output.h"
#include "sim/collar.h"
#include "sim/files.h"
#include "sim/gps_model.h"
#include "sim/motion.h"
#include "sim/simulate.h"

namespace reckon::sim {
namespace {
constexpr double kEpoch_s = 2.0;
constexpr double kFirstWalk_h = 1.0;   // after the start (09:00 UTC by default)
constexpr double kWalkSpacing_h = 8.0; // walks spread over the day from the first
constexpr double kMagNoise_counts = 2.0;
}  // namespace

DeploymentSummary SimulateLongDeployment(const SimulationOptions& options, const Individual& ind,
                                         const std::string& trial, const std::string& dir, bool write_truth) {
  DeploymentSummary s;
  s.individual = ind.id;
  s.trial = trial;
  s.id = ind.id + "-" + trial;
  s.duration_s = options.long_days * 86400.0;
  const std::string d = dir.empty() ? "." : dir;
  Rng rng(MixSeed(options.seed, "long/" + s.id));
  Rng gps_rng(MixSeed(options.seed, "longgps/" + s.id));
  Rng cal_rng(MixSeed(options.seed, "magcal/" + s.id));
  Rng route_rng(MixSeed(options.seed, "route/" + ind.id));
  const double r0 = route_rng.Uniform(0.0, 300.0), a0 = route_rng.Uniform(0.0, 2.0 * kPi);
  const double home_e = r0 * std::sin(a0), home_n = r0 * std::cos(a0);
  const LocalFrame frame(options.origin_lat_deg, options.origin_lon_deg);
  const Eigen::Vector3d field = EarthFieldNed(options);

  auto walker = std::make_unique<Walker>(home_e, home_n, 3600.0, &rng);
  walker->SetHome(true);
  Dog dog(ind, home_e, home_n, &rng);
  Collar collar(ind, kEpoch_s, &rng);
  const double fix_interval_s = 3600.0 / options.fixes_per_hour;
  GpsModel gps(options, fix_interval_s, &gps_rng);

  // Today's walks: start offsets (s since the start of the deployment) and lengths.
  const double start = options.start_unix_s;
  double walk_start = -1.0, walk_end = -1.0;
  int walk_day = -1, walk_index = 0;
  auto plan_walk = [&](double t_rel) {
    // The next walk that ends after t_rel.
    while (true) {
      const int day = static_cast<int>(std::floor(t_rel / 86400.0));
      if (day != walk_day) {
        walk_day = day;
        walk_index = 0;
      }
      if (walk_index >= options.walks_per_day) {
        t_rel = (day + 1) * 86400.0;
        continue;
      }
      const double ws = day * 86400.0 + (kFirstWalk_h + kWalkSpacing_h * walk_index) * 3600.0;
      const double len = rng.Uniform(options.min_trial_min, options.max_trial_min) * 60.0;
      ++walk_index;
      if (ws + len <= t_rel) continue;
      walk_start = ws;
      walk_end = ws + len;
      return;
    }
  };
  if (options.walks_per_day > 0) plan_walk(0.0);

  AtomicFile epochs_file(d + "/epochs.csv");
  CsvWriter epochs(&epochs_file);
  epochs.Header({"time", "vedba_g", "acc_x_g", "acc_y_g", "acc_z_g", "mag_x", "mag_y", "mag_z"});
  std::unique_ptr<AtomicFile> truth_file;
  std::unique_ptr<CsvWriter> truth;
  if (write_truth) {
    truth_file = std::make_unique<AtomicFile>(d + "/truth.csv");
    truth = std::make_unique<CsvWriter>(truth_file.get());
    truth->Header({"time", "lat_deg", "lon_deg", "east_m", "north_m", "speed_mps", "gait"});
  }
  AtomicFile gps_file(d + "/gps.csv");
  CsvWriter gps_csv(&gps_file, std::size_t{1} << 20);
  gps_csv.Header({"time", "lat_deg", "lon_deg", "h_acc_m", "speed_mps", "speed_acc_mps", "course_deg",
                  "course_acc_deg"});

  const long n = static_cast<long>(std::llround(s.duration_s / kEpoch_s));
  long next_fix = 0;
  double prev_e = home_e, prev_n = home_n;
  bool walking = false;
  for (long k = 0; k < n; ++k) {
    const double t_rel = k * kEpoch_s;
    if (options.walks_per_day > 0) {
      if (!walking && t_rel >= walk_start && t_rel < walk_end) {
        walker = std::make_unique<Walker>(home_e, home_n, walk_end - walk_start, &rng);
        walking = true;
      } else if (walking && t_rel >= walk_end) {
        walker = std::make_unique<Walker>(home_e, home_n, 3600.0, &rng);
        walker->SetHome(true);
        walking = false;
        plan_walk(t_rel);
      }
    }
    if (k > 0) {
      walker->Step(kEpoch_s, &rng);
      dog.Step(kEpoch_s, *walker, !walking, &rng);
    }
    const MotionSample& m = dog.state();
    const EpochValues e = collar.StepEpoch(m, &rng);
    // Mean raw field over the window, as the collar stores it: sensor distortions, then into the collar frame.
    const Eigen::Vector3d sensor = ind.soft_iron * CollarToMagSensor(e.world_from_collar.transpose() * field) +
                                   ind.hard_iron_ut;
    const Eigen::Vector3d collar_counts(-sensor.x(), -sensor.y(), sensor.z());  // kMagAxes mapping
    const double noise = kMagNoise_counts / std::sqrt(kEpoch_s * kMagRate_hz);
    const double t = start + t_rel;
    epochs.Fixed(t, 1).Fixed(e.vedba_g, 4).Fixed(e.mean_acc_g.x(), 4).Fixed(e.mean_acc_g.y(), 4)
        .Fixed(e.mean_acc_g.z(), 4);
    for (int i = 0; i < 3; ++i) epochs.Fixed(collar_counts[i] * kMagCountsPerUt + noise * rng.Normal(), 2);
    epochs.EndRow();
    if (truth) {
      double lat = 0.0, lon = 0.0;
      frame.Reverse(m.east_m, m.north_m, &lat, &lon);
      truth->Fixed(t, 1).Fixed(lat, 8).Fixed(lon, 8).Fixed(m.east_m, 3).Fixed(m.north_m, 3).Fixed(m.speed_mps, 3)
          .Text(GaitName(m.gait));
      truth->EndRow();
    }
    // Fixes on the regular schedule, positions interpolated within the epoch step.
    while (next_fix * fix_interval_s <= t_rel) {
      const double tf = next_fix * fix_interval_s;
      const double f = k == 0 ? 1.0 : 1.0 - (t_rel - tf) / kEpoch_s;
      const double fe = prev_e + f * (m.east_m - prev_e), fn = prev_n + f * (m.north_m - prev_n);
      const GpsReading r = gps.Step(m.speed_mps, &gps_rng);
      ++next_fix;
      if (!r.valid) continue;
      double lat = 0.0, lon = 0.0;
      frame.Reverse(fe + r.east_err_m, fn + r.north_err_m, &lat, &lon);
      const double ve = m.speed_mps * std::sin(m.course_rad) + r.ve_err_mps;
      const double vn = m.speed_mps * std::cos(m.course_rad) + r.vn_err_mps;
      const double sp = std::hypot(ve, vn);
      gps_csv.Fixed(start + tf, 1).Fixed(lat, 8).Fixed(lon, 8).Fixed(r.h_acc_m, 2).Fixed(sp, 2)
          .Fixed(r.speed_acc_mps, 2).Fixed(WrapTwoPi(std::atan2(ve, vn)) * 180.0 / kPi, 1)
          .Fixed(std::min(kPi, r.speed_acc_mps / std::max(sp, 0.01)) * 180.0 / kPi, 1);
      gps_csv.EndRow();
      s.multipath_fixes += r.multipath;
      s.outlier_fixes += r.outlier;
    }
    if (k > 0) s.distance_m += std::hypot(m.east_m - prev_e, m.north_m - prev_n);
    s.gait_fraction[static_cast<int>(m.gait)] += 1.0;
    prev_e = m.east_m;
    prev_n = m.north_m;
  }
  epochs.Flush();
  gps_csv.Flush();
  s.epoch_rows = epochs.rows();
  s.gps_rows = gps_csv.rows();
  s.bytes += epochs_file.bytes_written() + gps_file.bytes_written();
  epochs_file.Commit();
  gps_file.Commit();
  if (truth) {
    truth->Flush();
    s.truth_rows = truth->rows();
    s.bytes += truth_file->bytes_written();
    truth_file->Commit();
  }
  const Vec3Series cal = SimulateMagCalibration(options, ind, start - 600.0, &cal_rng);
  s.bytes += WriteVec3(cal, 4, 0, d + "/mag_cal.csv", true);
  s.mag_cal_rows = cal.size();
  for (double& f : s.gait_fraction) f /= std::max<long>(n, 1);
  s.mean_speed_mps = s.duration_s > 0 ? s.distance_m / s.duration_s : 0.0;
  std::ostringstream note;
  note << "Long deployment of " << options.long_days << " days: on-collar 2 s epochs and " << options.fixes_per_hour
       << " fixes/h.";
  const std::string toml = DeploymentToml(s.id, s.individual, s.trial, false, write_truth, note.str());
  WriteFileAtomically(d + "/deployment.toml", toml);
  s.toml_path = d + "/deployment.toml";
  return s;
}

}  // namespace reckon::sim
