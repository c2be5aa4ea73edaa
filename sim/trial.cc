// One trial at full rate: walker and dog at 50 Hz, the collar's accelerometer at 50 Hz, magnetometer at 15 Hz, GPS
// at 5 Hz, truth at 1 Hz; and its files in reckon's CSV layout.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/io/output.h"
#include "core/local_frame.h"
#include "sim/collar.h"
#include "sim/files.h"
#include "sim/gps_model.h"
#include "sim/motion.h"
#include "sim/random.h"
#include "sim/simulate.h"

namespace reckon::sim {
namespace {

constexpr double kCalAngularSd_radps = 1.5;  // a person turning a collar by hand
constexpr double kCalAngularTau_s = 2.0;
constexpr double kCalLead_s = 600.0;  // the calibration recording ends 10 minutes before the trial

double Quantize(double v, double counts_per_unit, double range) {
  return std::clamp(std::round(v * counts_per_unit) / counts_per_unit, -range, range - 1.0 / counts_per_unit);
}

}  // namespace

Eigen::Vector3d MagCounts(const Individual& ind, const Eigen::Vector3d& field_collar_ut, Rng* rng) {
  const Eigen::Vector3d s = ind.soft_iron * CollarToMagSensor(field_collar_ut) + ind.hard_iron_ut;
  Eigen::Vector3d c;
  for (int i = 0; i < 3; ++i) c[i] = std::round(s[i] * kMagCountsPerUt + kMagNoise_counts * rng->Normal());
  return c;
}

Eigen::Vector3d CollarToAccelSensor(const Eigen::Vector3d& c) {
  // Declared ["+y", "-x", "+z"]: collar x = sensor y, collar y = −sensor x, collar z = sensor z.
  return Eigen::Vector3d(-c.y(), c.x(), c.z());
}

Eigen::Vector3d CollarToMagSensor(const Eigen::Vector3d& c) {
  // Declared ["-x", "-y", "+z"]: collar x = −sensor x, collar y = −sensor y, collar z = sensor z.
  return Eigen::Vector3d(-c.x(), -c.y(), c.z());
}

Vec3Series SimulateMagCalibration(const SimulationOptions& options, const Individual& ind, double end_s,
                                  Rng* rng) {
  const Eigen::Vector3d field = EarthFieldNed(options);
  const double dt = 1.0 / kMagRate_hz;
  const int n = static_cast<int>(kMagCalibrationDuration_s * kMagRate_hz);
  Vec3Series out;
  out.reserve(n);
  // A uniformly random starting attitude (Shoemake's method on our own draws; Eigen's UnitRandom uses std::rand).
  const double u1 = rng->Uniform(), u2 = rng->Uniform(), u3 = rng->Uniform();
  const double qa = std::sqrt(1 - u1), qb = std::sqrt(u1);
  Eigen::Quaterniond q(qa * std::sin(2 * kPi * u2), qa * std::cos(2 * kPi * u2), qb * std::sin(2 * kPi * u3),
                       qb * std::cos(2 * kPi * u3));
  Ou wx(dt, kCalAngularTau_s, kCalAngularSd_radps), wy(dt, kCalAngularTau_s, kCalAngularSd_radps),
      wz(dt, kCalAngularTau_s, kCalAngularSd_radps);
  wx.Start(kCalAngularSd_radps, rng);
  wy.Start(kCalAngularSd_radps, rng);
  wz.Start(kCalAngularSd_radps, rng);
  for (int k = 0; k < n; ++k) {
    // Drawn z, y, x: GCC's order for the constructor's arguments when data/sample was made (the order is
    // unspecified and clang's differs), written out so that every compiler gives the same bytes for a seed.
    const double w_z = wz.Step(rng);
    const double w_y = wy.Step(rng);
    const double w_x = wx.Step(rng);
    const Eigen::Vector3d w(w_x, w_y, w_z);
    const double angle = w.norm() * dt;
    if (angle > 0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / w.norm()))).normalized();
    const Eigen::Vector3d c = MagCounts(ind, q.toRotationMatrix().transpose() * field, rng);
    out.push_back(end_s - kMagCalibrationDuration_s + k * dt, c.x(), c.y(), c.z());
  }
  return out;
}

SimulatedTrial SimulateTrial(const SimulationOptions& options, const Individual& ind, const std::string& trial,
                             double start_s, double duration_s) {
  SimulatedTrial out;
  out.individual = ind.id;
  out.trial = trial;
  out.id = ind.id + "-" + trial;
  out.start_s = start_s;
  out.duration_s = duration_s;
  out.origin_lat_deg = options.origin_lat_deg;
  out.origin_lon_deg = options.origin_lon_deg;
  Rng rng(MixSeed(options.seed, "trial/" + out.id));
  Rng gps_rng(MixSeed(options.seed, "gps/" + out.id));
  Rng cal_rng(MixSeed(options.seed, "magcal/" + out.id));

  const double dt = 1.0 / kAccelRate_hz;
  const long n = static_cast<long>(std::llround(duration_s * kAccelRate_hz));
  const LocalFrame frame(options.origin_lat_deg, options.origin_lon_deg);
  const Eigen::Vector3d field = EarthFieldNed(options);

  // The route starts within a few hundred metres of the site origin (each dog's familiar route).
  Rng route_rng(MixSeed(options.seed, "route/" + ind.id));
  const double r0 = route_rng.Uniform(0.0, 300.0), a0 = route_rng.Uniform(0.0, 2.0 * kPi);
  Walker walker(r0 * std::sin(a0), r0 * std::cos(a0), duration_s, &rng);
  Dog dog(ind, walker.east_m(), walker.north_m(), &rng);
  Collar collar(ind, dt, &rng);
  GpsModel gps(options, 1.0 / kGpsRate_hz, &gps_rng);

  out.accel_g.reserve(n);
  out.mag.reserve(static_cast<std::size_t>(duration_s * kMagRate_hz) + 1);
  out.gps.reserve(static_cast<std::size_t>(duration_s * kGpsRate_hz) + 1);
  out.truth.reserve(static_cast<std::size_t>(duration_s) + 1);
  const long gps_every = static_cast<long>(kAccelRate_hz / kGpsRate_hz);
  const long truth_every = static_cast<long>(kAccelRate_hz);
  long mag_k = 0;
  for (long i = 0; i < n; ++i) {
    const double t = start_s + static_cast<double>(i) * dt;
    if (i > 0) {
      walker.Step(dt, &rng);
      dog.Step(dt, walker, false, &rng);
    }
    if (options.collar_turn_deg != 0.0 && i == n / 2) collar.set_turn_rad(options.collar_turn_deg * kPi / 180.0);
    const MotionSample& m = dog.state();
    collar.Step(m, &rng);

    const Eigen::Vector3d a = CollarToAccelSensor(collar.specific_force_g()) + ind.accel_bias_g;
    out.accel_g.push_back(t, Quantize(a.x(), kAccelCountsPerG, 8.0), Quantize(a.y(), kAccelCountsPerG, 8.0),
                          Quantize(a.z(), kAccelCountsPerG, 8.0));
    // Magnetometer samples at k/15 s, taken at the nearest 50 Hz attitude.
    while (static_cast<double>(mag_k) * kAccelRate_hz / kMagRate_hz < static_cast<double>(i) + 0.5) {
      const Eigen::Vector3d c = MagCounts(ind, collar.world_from_collar().transpose() * field, &rng);
      out.mag.push_back(start_s + static_cast<double>(mag_k) / kMagRate_hz, c.x(), c.y(), c.z());
      ++mag_k;
    }
    if (i % truth_every == 0) {
      out.truth.push_back({t, m.east_m, m.north_m, m.speed_mps, m.gait});
    }
    if (i % gps_every == 0) {
      const GpsReading r = gps.Step(m.speed_mps, &gps_rng);
      if (!r.valid) continue;
      GpsFix f;
      f.t_s = t;
      frame.Reverse(m.east_m + r.east_err_m, m.north_m + r.north_err_m, &f.lat_deg, &f.lon_deg);
      f.h_acc_m = r.h_acc_m;
      const double ve = m.speed_mps * std::sin(m.course_rad) + r.ve_err_mps;
      const double vn = m.speed_mps * std::cos(m.course_rad) + r.vn_err_mps;
      f.speed_mps = std::hypot(ve, vn);
      f.speed_acc_mps = r.speed_acc_mps;
      f.course_rad = WrapTwoPi(std::atan2(ve, vn));
      f.course_acc_rad = std::min(kPi, r.speed_acc_mps / std::max(f.speed_mps, 0.01));
      out.gps.push_back(f);
      out.gps_multipath.push_back(r.multipath);
      out.gps_outlier.push_back(r.outlier);
    }
  }
  out.mag_cal = SimulateMagCalibration(options, ind, start_s - kCalLead_s, &cal_rng);
  return out;
}

std::uint64_t WriteVec3(const Vec3Series& s, int time_decimals, int value_decimals, const std::string& path,
                        bool ints) {
  AtomicFile file(path);
  CsvWriter csv(&file);
  csv.Header({"time", "x", "y", "z"});
  for (std::size_t i = 0; i < s.size(); ++i) {
    csv.Fixed(s.t_s[i], time_decimals);
    if (ints) {
      csv.Int(static_cast<std::int64_t>(s.x[i])).Int(static_cast<std::int64_t>(s.y[i]))
          .Int(static_cast<std::int64_t>(s.z[i]));
    } else {
      csv.Fixed(s.x[i], value_decimals).Fixed(s.y[i], value_decimals).Fixed(s.z[i], value_decimals);
    }
    csv.EndRow();
  }
  csv.Flush();
  const std::uint64_t bytes = file.bytes_written();
  file.Commit();
  return bytes;
}

namespace {

std::string AxesToml(const char* const axes[3]) {
  return std::string("[\"") + axes[0] + "\", \"" + axes[1] + "\", \"" + axes[2] + "\"]";
}

}  // namespace

void WriteGpsCsv(const std::vector<GpsFix>& gps, const std::string& path, std::uint64_t* bytes) {
  AtomicFile file(path);
  CsvWriter csv(&file);
  csv.Header({"time", "lat_deg", "lon_deg", "h_acc_m", "speed_mps", "speed_acc_mps", "course_deg", "course_acc_deg"});
  for (const GpsFix& f : gps) {
    csv.Fixed(f.t_s, 1).Fixed(f.lat_deg, 8).Fixed(f.lon_deg, 8).Fixed(f.h_acc_m, 2).Fixed(f.speed_mps, 2)
        .Fixed(f.speed_acc_mps, 2).Fixed(f.course_rad * 180.0 / kPi, 1).Fixed(f.course_acc_rad * 180.0 / kPi, 1);
    csv.EndRow();
  }
  csv.Flush();
  *bytes += file.bytes_written();
  file.Commit();
}

void WriteTruthCsv(const std::vector<TruthSample>& truth, const LocalFrame& frame, const std::string& path,
                   std::uint64_t* bytes) {
  AtomicFile file(path);
  CsvWriter csv(&file);
  csv.Header({"time", "lat_deg", "lon_deg", "east_m", "north_m", "speed_mps", "gait"});
  for (const TruthSample& s : truth) {
    double lat = 0.0, lon = 0.0;
    frame.Reverse(s.east_m, s.north_m, &lat, &lon);
    csv.Fixed(s.t_s, 1).Fixed(lat, 8).Fixed(lon, 8).Fixed(s.east_m, 3).Fixed(s.north_m, 3).Fixed(s.speed_mps, 3)
        .Text(GaitName(s.gait));
    csv.EndRow();
  }
  csv.Flush();
  *bytes += file.bytes_written();
  file.Commit();
}

std::string DeploymentToml(const std::string& id, const std::string& individual, const std::string& trial,
                           bool raw, bool truth, const std::string& comment) {
  std::ostringstream t;
  t << "# Simulated by reckon simulate. " << comment << "\n";
  t << "id = \"" << id << "\"\nindividual = \"" << individual << "\"\ntrial = \"" << trial << "\"\n";
  t << "format = \"reckon\"\nepoch_s = 2.0\nmax_h_acc_m = 10.0\n\n[files]\ngps = \"gps.csv\"\n";
  if (raw) t << "accel = \"accel.csv\"\nmag = \"mag.csv\"\n";
  else t << "epochs = \"epochs.csv\"\n";
  t << "mag_calibration = \"mag_cal.csv\"\n";
  if (truth) t << "truth = \"truth.csv\"\n";
  t << "\n[accel]\nunits = \"g\"\naxes = " << AxesToml(kAccelAxes) << "\n";
  t << "\n[mag]\naxes = " << AxesToml(kMagAxes) << "\ncalibration = \"recording\"\n";
  return t.str();
}

DeploymentSummary WriteTrial(const SimulatedTrial& trial, const std::string& dir) {
  DeploymentSummary s;
  s.id = trial.id;
  s.individual = trial.individual;
  s.trial = trial.trial;
  s.duration_s = trial.duration_s;
  const std::string d = dir.empty() ? "." : dir;
  {
    AtomicFile file(d + "/accel.csv");
    CsvWriter csv(&file);
    csv.Header({"time", "x", "y", "z"});
    const Vec3Series& a = trial.accel_g;
    for (std::size_t i = 0; i < a.size(); ++i) csv.Fixed(a.t_s[i], 2).Fixed(a.x[i], 4).Fixed(a.y[i], 4).Fixed(a.z[i], 4).EndRow();
    csv.Flush();
    s.bytes += file.bytes_written();
    file.Commit();
  }
  s.bytes += WriteVec3(trial.mag, 4, 0, d + "/mag.csv", true);
  s.bytes += WriteVec3(trial.mag_cal, 4, 0, d + "/mag_cal.csv", true);
  WriteGpsCsv(trial.gps, d + "/gps.csv", &s.bytes);
  WriteTruthCsv(trial.truth, LocalFrame(trial.origin_lat_deg, trial.origin_lon_deg), d + "/truth.csv", &s.bytes);
  std::ostringstream note;
  note << "Trial of " << trial.duration_s / 60.0 << " min; truth.csv east/north are metres from "
       << trial.origin_lat_deg << " N, " << trial.origin_lon_deg << " E.";
  const std::string toml = DeploymentToml(trial.id, trial.individual, trial.trial, true, true, note.str());
  WriteFileAtomically(d + "/deployment.toml", toml);
  s.bytes += toml.size();
  s.accel_rows = trial.accel_g.size();
  s.mag_rows = trial.mag.size();
  s.mag_cal_rows = trial.mag_cal.size();
  s.gps_rows = trial.gps.size();
  s.truth_rows = trial.truth.size();
  for (std::size_t i = 0; i < trial.gps.size(); ++i) {
    s.multipath_fixes += trial.gps_multipath[i];
    s.outlier_fixes += trial.gps_outlier[i];
  }
  for (std::size_t i = 1; i < trial.truth.size(); ++i) {
    s.distance_m += std::hypot(trial.truth[i].east_m - trial.truth[i - 1].east_m,
                               trial.truth[i].north_m - trial.truth[i - 1].north_m);
  }
  for (const TruthSample& t : trial.truth) s.gait_fraction[static_cast<int>(t.gait)] += 1.0;
  for (double& f : s.gait_fraction) f /= std::max<std::size_t>(trial.truth.size(), 1);
  s.mean_speed_mps = trial.duration_s > 0 ? s.distance_m / trial.duration_s : 0.0;
  s.toml_path = d + "/deployment.toml";
  return s;
}

}  // namespace reckon::sim
