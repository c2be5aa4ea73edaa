// A long deployment: the dog's days (walks at fixed times, resting at home in between) at the epoch rate, streamed
// as on-collar 2 s summaries plus a regular fix schedule; no 50 Hz data is ever held.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/io/output.h"
#include "core/local_frame.h"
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


// The walks: walks_per_day a day at fixed hours after the start, each of a random length.
class WalkPlan {
 public:
  WalkPlan(const SimulationOptions& options, Rng* rng) : options_(options), rng_(rng) {}
  double start_s() const { return start_s_; }
  double end_s() const { return end_s_; }

  // Plans the next walk that ends after t_rel (seconds since the start of the deployment).
  void Next(double t_rel) {
    while (true) {
      const int day = static_cast<int>(std::floor(t_rel / 86400.0));
      if (day != day_) {
        day_ = day;
        index_ = 0;
      }
      if (index_ >= options_.walks_per_day) {
        t_rel = (day + 1) * 86400.0;
        continue;
      }
      const double ws = day * 86400.0 + (kFirstWalk_h + kWalkSpacing_h * index_) * 3600.0;
      const double len = rng_->Uniform(options_.min_trial_min, options_.max_trial_min) * 60.0;
      ++index_;
      if (ws + len <= t_rel) continue;
      start_s_ = ws;
      end_s_ = ws + len;
      return;
    }
  }

 private:
  const SimulationOptions& options_;
  Rng* rng_;
  double start_s_ = -1.0, end_s_ = -1.0;
  int day_ = -1, index_ = 0;
};

// The output files of a long deployment, written row by row.
struct LongFiles {
  explicit LongFiles(const std::string& d, bool write_truth)
      : epochs_file(d + "/epochs.csv"), epochs(&epochs_file), gps_file(d + "/gps.csv"),
        gps(&gps_file, std::size_t{1} << 20) {
    epochs.Header({"time", "vedba_g", "acc_x_g", "acc_y_g", "acc_z_g", "mag_x", "mag_y", "mag_z"});
    if (write_truth) {
      truth_file = std::make_unique<AtomicFile>(d + "/truth.csv");
      truth = std::make_unique<CsvWriter>(truth_file.get());
      truth->Header({"time", "lat_deg", "lon_deg", "east_m", "north_m", "speed_mps", "gait"});
    }
    gps.Header({"time", "lat_deg", "lon_deg", "h_acc_m", "speed_mps", "speed_acc_mps", "course_deg",
                "course_acc_deg"});
  }

  // Flushes and puts every file in place, counting rows and bytes into *s.
  void Commit(DeploymentSummary* s) {
    epochs.Flush();
    gps.Flush();
    s->epoch_rows = epochs.rows();
    s->gps_rows = gps.rows();
    s->bytes += epochs_file.bytes_written() + gps_file.bytes_written();
    epochs_file.Commit();
    gps_file.Commit();
    if (truth) {
      truth->Flush();
      s->truth_rows = truth->rows();
      s->bytes += truth_file->bytes_written();
      truth_file->Commit();
    }
  }

  AtomicFile epochs_file;
  CsvWriter epochs;
  std::unique_ptr<AtomicFile> truth_file;
  std::unique_ptr<CsvWriter> truth;
  AtomicFile gps_file;
  CsvWriter gps;
};

// One epoch's row of epochs.csv (the mean raw field as the collar stores it: sensor distortions, then into the
// collar frame, with the noise of its average) and of truth.csv.
void WriteEpochRow(const Individual& ind, const Eigen::Vector3d& field, const EpochValues& e, double t, Rng* rng,
                   CsvWriter* epochs) {
  const Eigen::Vector3d sensor = ind.soft_iron * CollarToMagSensor(e.world_from_collar.transpose() * field) +
                                 ind.hard_iron_ut;
  const Eigen::Vector3d collar_counts(-sensor.x(), -sensor.y(), sensor.z());  // kMagAxes mapping
  const double noise = kMagNoise_counts / std::sqrt(kEpoch_s * kMagRate_hz);
  epochs->Fixed(t, 1).Fixed(e.vedba_g, 4).Fixed(e.mean_acc_g.x(), 4).Fixed(e.mean_acc_g.y(), 4)
      .Fixed(e.mean_acc_g.z(), 4);
  for (int i = 0; i < 3; ++i) epochs->Fixed(collar_counts[i] * kMagCountsPerUt + noise * rng->Normal(), 2);
  epochs->EndRow();
}

void WriteTruthRow(const LocalFrame& frame, const MotionSample& m, double t, CsvWriter* truth) {
  double lat = 0.0, lon = 0.0;
  frame.Reverse(m.east_m, m.north_m, &lat, &lon);
  truth->Fixed(t, 1).Fixed(lat, 8).Fixed(lon, 8).Fixed(m.east_m, 3).Fixed(m.north_m, 3).Fixed(m.speed_mps, 3)
      .Text(GaitName(m.gait));
  truth->EndRow();
}

// The GPS side: fixes on the regular schedule, positions interpolated within the epoch step.
class FixSchedule {
 public:
  // Rows go to *csv, counts of multipath and outlier fixes to *s.
  FixSchedule(const SimulationOptions& options, const LocalFrame& frame, Rng* rng, CsvWriter* csv,
              DeploymentSummary* s)
      : interval_s_(3600.0 / options.fixes_per_hour), start_(options.start_unix_s), frame_(frame), rng_(rng),
        gps_(options, interval_s_, rng), csv_(csv), s_(s) {}

  // The fixes due by epoch k (at t_rel), between the previous position (prev_e, prev_n) and m.
  void Write(long k, double t_rel, const MotionSample& m, double prev_e, double prev_n) {
    CsvWriter* csv = csv_;
    DeploymentSummary* s = s_;
    while (next_fix_ * interval_s_ <= t_rel) {
      const double tf = next_fix_ * interval_s_;
      const double f = k == 0 ? 1.0 : 1.0 - (t_rel - tf) / kEpoch_s;
      const double fe = prev_e + f * (m.east_m - prev_e), fn = prev_n + f * (m.north_m - prev_n);
      const GpsReading r = gps_.Step(m.speed_mps, rng_);
      ++next_fix_;
      if (!r.valid) continue;
      double lat = 0.0, lon = 0.0;
      frame_.Reverse(fe + r.east_err_m, fn + r.north_err_m, &lat, &lon);
      const double ve = m.speed_mps * std::sin(m.course_rad) + r.ve_err_mps;
      const double vn = m.speed_mps * std::cos(m.course_rad) + r.vn_err_mps;
      const double sp = std::hypot(ve, vn);
      csv->Fixed(start_ + tf, 1).Fixed(lat, 8).Fixed(lon, 8).Fixed(r.h_acc_m, 2).Fixed(sp, 2)
          .Fixed(r.speed_acc_mps, 2).Fixed(WrapTwoPi(std::atan2(ve, vn)) * 180.0 / kPi, 1)
          .Fixed(std::min(kPi, r.speed_acc_mps / std::max(sp, 0.01)) * 180.0 / kPi, 1);
      csv->EndRow();
      s->multipath_fixes += r.multipath;
      s->outlier_fixes += r.outlier;
    }
  }

 private:
  double interval_s_;
  double start_;
  const LocalFrame& frame_;
  Rng* rng_;
  GpsModel gps_;
  CsvWriter* csv_;
  DeploymentSummary* s_;
  long next_fix_ = 0;
};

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
  WalkPlan walks(options, &rng);
  if (options.walks_per_day > 0) walks.Next(0.0);
  LongFiles files(d, write_truth);
  FixSchedule fixes(options, frame, &gps_rng, &files.gps, &s);

  const double start = options.start_unix_s;
  const long n = static_cast<long>(std::llround(s.duration_s / kEpoch_s));
  double prev_e = home_e, prev_n = home_n;
  bool walking = false;
  for (long k = 0; k < n; ++k) {
    const double t_rel = k * kEpoch_s;
    if (options.walks_per_day > 0) {
      if (!walking && t_rel >= walks.start_s() && t_rel < walks.end_s()) {
        walker = std::make_unique<Walker>(home_e, home_n, walks.end_s() - walks.start_s(), &rng);
        walking = true;
      } else if (walking && t_rel >= walks.end_s()) {
        walker = std::make_unique<Walker>(home_e, home_n, 3600.0, &rng);
        walker->SetHome(true);
        walking = false;
        walks.Next(t_rel);
      }
    }
    if (k > 0) {
      walker->Step(kEpoch_s, &rng);
      dog.Step(kEpoch_s, *walker, !walking, &rng);
    }
    const MotionSample& m = dog.state();
    const EpochValues e = collar.StepEpoch(m, &rng);
    const double t = start + t_rel;
    WriteEpochRow(ind, field, e, t, &rng, &files.epochs);
    if (files.truth) WriteTruthRow(frame, m, t, files.truth.get());
    fixes.Write(k, t_rel, m, prev_e, prev_n);
    if (k > 0) s.distance_m += std::hypot(m.east_m - prev_e, m.north_m - prev_n);
    s.gait_fraction[static_cast<int>(m.gait)] += 1.0;
    prev_e = m.east_m;
    prev_n = m.north_m;
  }
  files.Commit(&s);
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
