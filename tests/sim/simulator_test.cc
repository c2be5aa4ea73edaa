// The simulator against the statistics issue 3 asks for (speeds per gait, the VeDBA–speed relation, the field after
// calibration, GPS errors against the accuracy estimate), its determinism, and its files read back by reckon's own
// readers. Oracles: the paper's reported ranges, closed-form Rayleigh coverage, the site's declared field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/io/deployment.h"
#include "core/io/study.h"
#include "core/prep/geodesy.h"
#include "core/prep/heading.h"
#include "core/prep/magcal.h"
#include "core/prep/pipeline.h"
#include "sim/collar.h"
#include "sim/simulate.h"

namespace reckon::sim {
namespace {

namespace fs = std::filesystem;

std::string TmpDir(const std::string& name) {
  const std::string dir = std::string(RECKON_TEST_TMP) + "/sim_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A reduced study: 9 individuals × 2 trials of 30 min each, in memory (a few seconds).
struct Pool {
  std::vector<std::vector<SimulatedTrial>> trials;  // per individual
};
const Pool& StudyPool() {
  static const Pool* pool = [] {
    auto* p = new Pool;
    SimulationOptions o;
    o.seed = 11;
    for (int i = 0; i < 9; ++i) {
      const Individual ind = DrawIndividual("d0" + std::to_string(i + 1), o.seed);
      std::vector<SimulatedTrial> v;
      for (int k = 0; k < 2; ++k) {
        v.push_back(SimulateTrial(o, ind, "t" + std::to_string(k + 1), o.start_unix_s + k * 86400.0, 1800.0));
      }
      p->trials.push_back(std::move(v));
    }
    return p;
  }();
  return *pool;
}

// 2 s windows: VeDBA (docs/conventions.md) and the mean GPS speed over the window.
void VedbaAndSpeed(const SimulatedTrial& t, std::vector<double>* vedba, std::vector<double>* speed) {
  const std::size_t w = 100;
  const std::size_t nw = t.accel_g.size() / w;
  std::vector<double> sum(nw, 0.0), count(nw, 0.0);
  for (const GpsFix& f : t.gps) {
    const auto j = static_cast<std::size_t>((f.t_s - t.start_s) / 2.0);
    if (j < nw) {
      sum[j] += f.speed_mps;
      count[j] += 1.0;
    }
  }
  const Vec3Series& a = t.accel_g;
  for (std::size_t j = 0; j < nw; ++j) {
    if (count[j] < 8) continue;  // the window must be covered by GPS (outages leave windows out)
    double m[3] = {0, 0, 0}, s[3] = {0, 0, 0};
    for (std::size_t q = j * w; q < (j + 1) * w; ++q) {
      m[0] += a.x[q]; m[1] += a.y[q]; m[2] += a.z[q];
    }
    for (double& v : m) v /= w;
    for (std::size_t q = j * w; q < (j + 1) * w; ++q) {
      s[0] += (a.x[q] - m[0]) * (a.x[q] - m[0]);
      s[1] += (a.y[q] - m[1]) * (a.y[q] - m[1]);
      s[2] += (a.z[q] - m[2]) * (a.z[q] - m[2]);
    }
    vedba->push_back(std::sqrt((s[0] + s[1] + s[2]) / w));
    speed->push_back(sum[j] / count[j]);
  }
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? kNaN : v[v.size() / 2];
}

TEST(SimulatorTest, SameSeedSameBytesDifferentSeedDifferentBytes) {
  SimulationOptions o;
  o.min_trial_min = o.max_trial_min = 3.0;
  o.seed = 5;
  const std::string a = TmpDir("det_a"), b = TmpDir("det_b"), c = TmpDir("det_c");
  SimulateOne(o, a);
  SimulateOne(o, b);
  o.seed = 6;
  SimulateOne(o, c);
  for (const char* f : {"gps.csv", "accel.csv", "mag.csv", "mag_cal.csv", "truth.csv", "deployment.toml"}) {
    const std::string x = Slurp(a + "/" + f), y = Slurp(b + "/" + f), z = Slurp(c + "/" + f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, y) << f << " differs between two runs with the same seed";
    if (std::string(f) != "deployment.toml") {
      EXPECT_NE(x, z) << f << " is the same for seeds 5 and 6";
    }
  }
}

TEST(SimulatorTest, SpeedsPerGaitAreThePapersAndTheDistributionIsBimodal) {
  std::vector<double> by_gait[kGaits];
  double distance = 0.0, duration = 0.0, top = 0.0;
  for (const auto& ind : StudyPool().trials) {
    for (const SimulatedTrial& t : ind) {
      for (std::size_t i = 0; i < t.truth.size(); ++i) {
        by_gait[static_cast<int>(t.truth[i].gait)].push_back(t.truth[i].speed_mps);
        top = std::max(top, t.truth[i].speed_mps);
        if (i > 0) distance += std::hypot(t.truth[i].east_m - t.truth[i - 1].east_m,
                                          t.truth[i].north_m - t.truth[i - 1].north_m);
      }
      duration += t.duration_s;
    }
  }
  // Paper (Methods, Results): walk about 1–1.6 m/s, trot about 2–3.5 m/s, gallop to 15–18 m/s; Table 1: 16.4 km
  // over ~250 min, about 1.1 m/s.
  EXPECT_GT(Median(by_gait[1]), 1.0);
  EXPECT_LT(Median(by_gait[1]), 1.6);
  EXPECT_GT(Median(by_gait[2]), 2.0);
  EXPECT_LT(Median(by_gait[2]), 3.5);
  EXPECT_GT(Median(by_gait[3]), 4.0);
  EXPECT_GT(top, 9.0);
  EXPECT_LE(top, 18.0 + 1e-9);
  const double mean = distance / duration;
  constexpr double kMeanSpeedTolerance_mps = 0.25;
  EXPECT_NEAR(mean, 1.1, kMeanSpeedTolerance_mps);
  // Bimodal: among moving seconds, the histogram has a trough between the walk and trot peaks.
  int walk_peak = 0, trough = 0, trot_peak = 0;
  for (int g = 1; g < kGaits; ++g) {
    for (double v : by_gait[g]) {
      walk_peak += v >= 1.1 && v < 1.4;
      trough += v >= 1.8 && v < 2.1;
      trot_peak += v >= 2.4 && v < 2.7;
    }
  }
  EXPECT_LT(trough, walk_peak);
  EXPECT_LT(trough, trot_peak);
}

TEST(SimulatorTest, VedbaExplainsGpsSpeedAsInThePaperWithItsBias) {
  // Paper: per-dog linear fits of 2 s mean GPS speed on VeDBA have r² from 0.56 to 0.80; the fit overestimates
  // walking speeds (0.4–1.6 m/s) and underestimates faster ones (> 1.6 m/s) (Fig. 2A). Asserted: both signs
  // of the mean residual (GPS − fit), pooled over the individuals.
  // The paper's range widened for the sampling spread of only 2 × 30 min per individual (with 4 trials of 20–60 min
  // the simulated r² spans about 0.53–0.79).
  constexpr double kR2Low = 0.45, kR2High = 0.9;
  double fast_residual = 0.0, walk_residual = 0.0;
  std::size_t n_fast = 0, n_walk = 0;
  for (const auto& ind : StudyPool().trials) {
    std::vector<double> x, y;
    for (const SimulatedTrial& t : ind) VedbaAndSpeed(t, &x, &y);
    ASSERT_GT(x.size(), 1000u);
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    const double n = static_cast<double>(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      sx += x[i]; sy += y[i]; sxx += x[i] * x[i]; sxy += x[i] * y[i]; syy += y[i] * y[i];
    }
    const double m = (n * sxy - sx * sy) / (n * sxx - sx * sx), c = (sy - m * sx) / n;
    const double r = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
    EXPECT_GT(r * r, kR2Low) << ind[0].individual;
    EXPECT_LT(r * r, kR2High) << ind[0].individual;
    EXPECT_GT(m, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double res = y[i] - (m * x[i] + c);
      if (y[i] >= 0.4 && y[i] < 1.6) { walk_residual += res; ++n_walk; }
      if (y[i] >= 1.6) { fast_residual += res; ++n_fast; }
    }
  }
  EXPECT_GT(fast_residual / n_fast, 0.2) << "a linear fit must underestimate trotting and running";
  EXPECT_LT(walk_residual / n_walk, 0.0) << "a linear fit must overestimate walking speeds";
}

Eigen::Vector3d AccelSensorToCollar(double x, double y, double z) { return Eigen::Vector3d(y, -x, z); }
Eigen::Vector3d MagSensorToCollar(double x, double y, double z) { return Eigen::Vector3d(-x, -y, z); }

TEST(SimulatorTest, FieldStrengthInclinationAndHeadingAfterCalibration) {
  const SimulatedTrial& t = StudyPool().trials[0][0];
  SimulationOptions site;  // the defaults the pool used
  const MagCalibration cal = FitEllipsoid(t.mag_cal, MagCalOptions(), "mag_cal");
  // Field strength: the fitted radii in counts over the HMC5883L's 10.9 counts/µT, against the site's 49 µT (soft
  // iron scales a few per cent).
  constexpr double kFieldTolerance = 0.08;
  const double radius = std::cbrt(cal.radii.x() * cal.radii.y() * cal.radii.z());
  EXPECT_NEAR(radius / kMagCountsPerUt / site.field_ut, 1.0, kFieldTolerance);
  // Inclination: angle between the calibrated field and the down direction (−mean acceleration) over quiet 2 s
  // windows; heading against the true course minus declination while trotting.
  std::vector<double> incl, heading_err;
  const std::size_t nw = t.mag.size() / 30;
  for (std::size_t j = 0; j < nw; ++j) {
    Eigen::Vector3d h = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    for (std::size_t q = j * 30; q < (j + 1) * 30; ++q) {
      const Eigen::Vector3d raw(t.mag.x[q], t.mag.y[q], t.mag.z[q]);
      h += MagSensorToCollar(cal.Apply(raw).x(), cal.Apply(raw).y(), cal.Apply(raw).z());
    }
    for (std::size_t q = j * 100; q < (j + 1) * 100 && q < t.accel_g.size(); ++q) {
      a += AccelSensorToCollar(t.accel_g.x[q], t.accel_g.y[q], t.accel_g.z[q]);
    }
    a /= 100.0;
    const Eigen::Vector3d down = -a.normalized();
    incl.push_back(std::asin(std::clamp(h.normalized().dot(down), -1.0, 1.0)) * 180.0 / kPi);
    const std::size_t ts = 2 * j + 1;
    if (ts < t.truth.size() && t.truth[ts].gait == Gait::kTrot) {
      // True course over the window from the truth path.
      const double course = std::atan2(t.truth[ts + 1 < t.truth.size() ? ts + 1 : ts].east_m - t.truth[ts - 1].east_m,
                                       t.truth[ts + 1 < t.truth.size() ? ts + 1 : ts].north_m - t.truth[ts - 1].north_m);
      const double mag_heading = TiltCompensatedHeading(a, h);
      heading_err.push_back(std::abs(WrapPi(mag_heading - (course - site.declination_deg * kPi / 180.0))));
    }
  }
  constexpr double kInclinationTolerance_deg = 2.0;
  EXPECT_NEAR(Median(incl), site.inclination_deg, kInclinationTolerance_deg);
  ASSERT_GT(heading_err.size(), 20u);
  constexpr double kMedianTrotHeadingError_rad = 20.0 * kPi / 180.0;  // head yaw, taper and collar roll
  EXPECT_LT(Median(heading_err), kMedianTrotHeadingError_rad);
}

TEST(SimulatorTest, CollarTurnShiftsTheHeadingAsTheNecksTaperPredicts) {
  // A collar turned by ρ round a neck that tapers by α swings the board's x axis sideways. Oracle (geometry of
  // the model, independent of the code path): x = Ry(θ)·Rx(ρ)·Ry(α)·e_x in level axes, heading offset
  // atan2(sin α sin ρ, cos θ cos α − sin θ sin α cos ρ), evaluated for ρ = 0 → 30° at the walking neck pitch θ.
  // Everything before the turn must be byte-identical: the turn changes nothing else.
  constexpr double kTurnDeg = 30.0;
  // The oracle assumes the collar starts at ρ = 0, so the slow roll round the neck is switched off here; what is
  // left is the gaits' pitch offsets (trot −8°, gallop −15°) and the stride wobble.
  constexpr double kShiftTolerance_deg = 1.5;
  SimulationOptions plain, turned;
  turned.collar_turn_deg = kTurnDeg;
  double predicted = 0.0, measured = 0.0;
  const int kDogs = 4;
  for (int i = 0; i < kDogs; ++i) {
    Individual ind = DrawIndividual("d0" + std::to_string(i + 1), plain.seed);
    ind.collar_roll_sd_rad = 0.0;
    const SimulatedTrial a = SimulateTrial(plain, ind, "t1", plain.start_unix_s, 1200.0);
    const SimulatedTrial b = SimulateTrial(turned, ind, "t1", plain.start_unix_s, 1200.0);
    const std::size_t half = a.accel_g.size() / 2;
    for (std::size_t q = 0; q < half; ++q) {
      ASSERT_EQ(a.accel_g.x[q], b.accel_g.x[q]) << "sample " << q << " before the turn";
    }
    const MagCalibration cal = FitEllipsoid(a.mag_cal, MagCalOptions(), "mag_cal");
    std::vector<double> shift;
    for (std::size_t j = a.mag.size() / 30 / 2 + 1; j + 1 < a.mag.size() / 30; ++j) {
      if (a.truth[2 * j].gait == Gait::kRest) continue;
      double h[2] = {0, 0};
      const SimulatedTrial* runs[2] = {&a, &b};
      for (int r = 0; r < 2; ++r) {
        const SimulatedTrial& t = *runs[r];
        Eigen::Vector3d field = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
        for (std::size_t q = j * 30; q < (j + 1) * 30; ++q) {
          const Eigen::Vector3d c = cal.Apply(Eigen::Vector3d(t.mag.x[q], t.mag.y[q], t.mag.z[q]));
          field += MagSensorToCollar(c.x(), c.y(), c.z());
        }
        for (std::size_t q = j * 100; q < (j + 1) * 100; ++q) {
          acc += AccelSensorToCollar(t.accel_g.x[q], t.accel_g.y[q], t.accel_g.z[q]);
        }
        h[r] = TiltCompensatedHeading(acc, field);
      }
      shift.push_back(WrapPi(h[1] - h[0]) * 180.0 / kPi);
    }
    ASSERT_GT(shift.size(), 50u);
    const double al = ind.neck_taper_rad, th = ind.neck_pitch_rad, rho = kTurnDeg * kPi / 180.0;
    predicted += std::atan2(std::sin(al) * std::sin(rho), std::cos(th) * std::cos(al) -
                            std::sin(th) * std::sin(al) * std::cos(rho)) * 180.0 / kPi;
    measured += Median(shift);
  }
  EXPECT_NEAR(measured / kDogs, predicted / kDogs, kShiftTolerance_deg);
  EXPECT_GT(measured / kDogs, 1.0) << "a 30° turn must move the heading";
}

TEST(SimulatorTest, GpsErrorsMatchTheAccuracyEstimate) {
  // h_acc is the 1-σ radial (DRMS) estimate: for Gaussian errors a Rayleigh law puts 1 − e^−1 = 63 % of fixes
  // within h_acc and 1 − e^−4 = 98 % within 2·h_acc. Multipath and the estimate's own error thin the tails.
  std::size_t n = 0, in1 = 0, in2 = 0;
  for (const auto& ind : StudyPool().trials) {
    for (const SimulatedTrial& t : ind) {
      const LocalFrame frame(t.origin_lat_deg, t.origin_lon_deg);
      for (const GpsFix& f : t.gps) {
        const double rel = f.t_s - t.start_s;
        const auto j = static_cast<std::size_t>(std::llround(rel));
        if (std::abs(rel - static_cast<double>(j)) > 1e-6 || j >= t.truth.size()) continue;
        double e = 0, nn = 0;
        frame.Forward(f.lat_deg, f.lon_deg, &e, &nn);
        const double r = std::hypot(e - t.truth[j].east_m, nn - t.truth[j].north_m);
        ++n;
        in1 += r <= f.h_acc_m;
        in2 += r <= 2.0 * f.h_acc_m;
      }
    }
  }
  const double f1 = static_cast<double>(in1) / n, f2 = static_cast<double>(in2) / n;
  constexpr double kCoverageTolerance1 = 0.1, kCoverageTolerance2 = 0.06;
  EXPECT_NEAR(f1, 1.0 - std::exp(-1.0), kCoverageTolerance1);
  EXPECT_NEAR(f2, 1.0 - std::exp(-4.0), kCoverageTolerance2);
}

TEST(SimulatorTest, StudyFilesReadBackThroughReckonsReaders) {
  SimulationOptions o;
  o.seed = 3;
  o.individuals = 2;
  o.min_trials = 1;
  o.max_trials = 2;
  o.min_trial_min = o.max_trial_min = 2.0;
  const std::string dir = TmpDir("study");
  const Summary s = SimulateStudy(o, dir);
  const Study study = LoadStudy(s.manifest_path);
  ASSERT_EQ(study.entries.size(), s.deployments.size());
  for (std::size_t i = 0; i < s.deployments.size(); ++i) {
    EXPECT_EQ(study.entries[i].individual, s.deployments[i].individual);
    const Deployment d = ReadDeployment(study.entries[i].path);
    EXPECT_EQ(d.id, s.deployments[i].id);
    EXPECT_EQ(d.gps.size(), s.deployments[i].gps_rows);
    EXPECT_EQ(d.accel_g.size(), s.deployments[i].accel_rows);
    EXPECT_EQ(d.mag.size(), s.deployments[i].mag_rows);
    EXPECT_EQ(d.mag_calibration.size(), s.deployments[i].mag_cal_rows);
    // After the declared axis mapping gravity lies in the collar's x–z plane: the collar sits under a neck raised
    // 20–35° plus the neck's taper, so x (forward) reads +sin(pitch) and z (down) −cos(pitch); y holds the collar's roll round the neck.
    double mx = 0.0, my = 0.0, mz = 0.0;
    for (std::size_t k = 0; k < d.accel_g.size(); ++k) {
      mx += d.accel_g.x[k];
      my += d.accel_g.y[k];
      mz += d.accel_g.z[k];
    }
    mx /= d.accel_g.size();
    my /= d.accel_g.size();
    mz /= d.accel_g.size();
    EXPECT_GT(mx, 0.3) << "the axis mapping did not bring the neck's pitch onto collar x";
    EXPECT_LT(mz, -0.3) << "the axis mapping did not bring gravity onto collar z";
    EXPECT_NEAR(std::sqrt(mx * mx + my * my + mz * mz), 1.0, 0.1) << "gravity is 1 g in any frame";
  }
}

TEST(SimulatorTest, LongDeploymentWritesEpochsAndTheFixSchedule) {
  SimulationOptions o;
  o.seed = 4;
  o.long_days = 1.0;
  o.fixes_per_hour = 12.0;
  o.outages = false;
  const std::string dir = TmpDir("long");
  const Summary s = SimulateOne(o, dir);
  ASSERT_EQ(s.deployments.size(), 1u);
  EXPECT_EQ(s.deployments[0].epoch_rows, 43200u);
  EXPECT_EQ(s.deployments[0].gps_rows, 288u);
  const Deployment d = ReadDeployment(s.deployments[0].toml_path);
  ASSERT_EQ(d.collar_epochs.size(), 43200u);
  EXPECT_EQ(d.gps.size(), 288u);
  // Gravity in the epoch means: |mean acceleration| ≈ 1 g; a day is mostly rest.
  double norm = 0.0;
  for (const CollarEpoch& e : d.collar_epochs) norm += std::hypot(e.mean_acc_g.x, e.mean_acc_g.y, e.mean_acc_g.z);
  EXPECT_NEAR(norm / d.collar_epochs.size(), 1.0, 0.05);
  EXPECT_GT(s.deployments[0].gait_fraction[0], 0.6);
}

TEST(SimulatorTest, LongDeploymentHeadingsFollowTheCourseThroughThePipeline) {
  // The epoch summaries carry the same attitude physics as the raw streams: through reckon's own pipeline
  // (ReadDeployment, Prepare: calibration from mag_cal.csv, tilt-compensated heading) the heading of trotting epochs
  // follows the true course minus the declination.
  SimulationOptions o;
  o.seed = 8;
  o.long_days = 0.25;  // 6 h: one walk (an hour after the start)
  const std::string dir = TmpDir("long_pipeline");
  const Summary s = SimulateOne(o, dir);
  const PreparedDeployment p = Prepare(ReadDeployment(s.deployments[0].toml_path));
  ASSERT_EQ(p.epochs.size(), 10800u);
  ASSERT_FALSE(p.true_path.empty());
  std::vector<double> err;
  for (std::size_t k = 1; k + 1 < p.epochs.size() && k + 1 < p.true_path.size(); ++k) {
    const TrackPoint& a = p.true_path[k - 1];
    const TrackPoint& b = p.true_path[k + 1];
    const double step = std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
    if (step < 2.0 * 2.0 * 2.0) continue;  // moving at more than 2 m/s over the 4 s around the epoch
    const double course = std::atan2(b.east_m - a.east_m, b.north_m - a.north_m);
    err.push_back(std::abs(WrapPi(p.epochs[k].heading_rad - (course - o.declination_deg * kPi / 180.0))));
  }
  ASSERT_GT(err.size(), 100u);
  constexpr double kMedianHeadingError_rad = 20.0 * kPi / 180.0;
  EXPECT_LT(Median(err), kMedianHeadingError_rad);
}

TEST(SimulatorTest, UnwritableOutputIsAnInputErrorNamingThePath) {
  SimulationOptions o;
  o.min_trial_min = o.max_trial_min = 1.0;
  const std::string file = TmpDir("unwritable") + "/a_file";
  std::ofstream(file) << "x";
  try {
    SimulateOne(o, file + "/out");  // a folder inside a regular file cannot exist
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file + "/out"), std::string::npos) << e.what();
  }
}

TEST(SimulatorTest, OutlierOptionDisplacesTheRequestedShare) {
  SimulationOptions o;
  o.outlier_fraction = 0.1;
  const Individual ind = DrawIndividual("d01", o.seed);
  const SimulatedTrial t = SimulateTrial(o, ind, "t1", o.start_unix_s, 600.0);
  std::size_t n = 0;
  for (bool b : t.gps_outlier) n += b;
  const double share = static_cast<double>(n) / t.gps.size();
  constexpr double kShareTolerance = 0.03;  // binomial SD for ~3000 fixes is 0.005
  EXPECT_NEAR(share, 0.1, kShareTolerance);
}

TEST(SimulatorTest, InvalidOptionsAreInputErrorsNamingTheOption) {
  SimulationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.outlier_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("outlier_fraction"), std::string::npos);
  o = SimulationOptions();
  o.min_trials = 4;
  o.max_trials = 2;
  EXPECT_FALSE(o.IsValid(&error));
  try {
    SimulateStudy(o, TmpDir("bad"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_trials"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reckon::sim
