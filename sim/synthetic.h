// Synthetic trials for the smoother's tests and benchmark (bench/smoother.cc): a known path from a known speed
// model and heading bias, epochs with speed and heading noise drawn to the smoother's noise model, and fixes with
// Gaussian noise. Its own Box-Muller on the raw mt19937_64 output (not sim/random.h's Rng, whose draws differ), so
// that a seed gives the same trial with every standard library and the tests' tolerances keep the draws they were
// set on.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/types.h"

namespace reckon::sim {

class SyntheticRng {
 public:
  explicit SyntheticRng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in (0, 1): 53 random bits, never exactly 0.
  double Uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  double Normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = Uniform(), u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

struct SyntheticOptions {
  std::size_t epochs = 1800;  ///< 2 s each: 1 hour.
  double dt_s = 2.0;
  double t0_s = 1.7e9;
  double m_mps_per_g = 5.0;
  double c_mps = 0.2;
  double bias_rad = 0.3;       ///< Constant bias: true course = magnetic heading + bias.
  double bias_jump_rad = 0.0;  ///< Added from jump_fraction of the trial on (a collar turning on the neck).
  double jump_fraction = 0.5;
  double speed_sigma_mps = 0.2;  ///< As SmootherOptions: along σ = speed_sigma + fraction·v, per epoch.
  double speed_sigma_fraction = 0.15;
  double heading_sigma_rad = 0.15;
  double stationary_probability = 0.002;  ///< Per epoch, chance to start a rest bout of ~30 epochs.
  double fix_interval_s = 300.0;          ///< 12 per hour.
  double fix_offset_s = 0.7;              ///< First fix this far into the trial (fix times fall inside epochs).
  double h_acc_m = 3.0;                   ///< Per-axis 1-σ of the fix noise; h_acc reports its DRMS, √2 times it.
  double fix_error_correlation_s = 0.0;   ///< Fix errors first-order Gauss–Markov with this time constant; 0 = white.
  bool speed_and_course = false;          ///< Fill the fixes' module speed and course (noisy).
  std::uint64_t seed = 1;
};

struct SyntheticTrial {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
  std::vector<TrackPoint> truth;      ///< True position at every epoch boundary (epochs.size() + 1 points).
  std::vector<double> true_bias_rad;  ///< Per epoch.
};

inline SyntheticTrial MakeTrial(const SyntheticOptions& o) {
  SyntheticRng rng(o.seed);
  SyntheticTrial trial;
  double e = 0.0, n = 0.0, course = 2.0 * kPi * rng.Uniform();
  int gait = 1;  // 0 rest, 1 walk, 2 trot.
  int rest_left = 0;
  double vedba = 0.2;
  std::vector<double> true_speed(o.epochs), true_course(o.epochs);
  trial.truth.push_back({o.t0_s, e, n, 0.0});
  for (std::size_t i = 0; i < o.epochs; ++i) {
    Epoch ep;
    ep.t_s = o.t0_s + static_cast<double>(i) * o.dt_s;
    ep.dt_s = o.dt_s;
    if (rest_left > 0) {
      --rest_left;
      gait = rest_left == 0 ? 1 : 0;
    } else if (rng.Uniform() < o.stationary_probability) {
      rest_left = 30;
      gait = 0;
    } else if (rng.Uniform() < 0.02) {
      gait = gait == 1 ? 2 : 1;
    }
    const double bias = o.bias_rad + (static_cast<double>(i) >= o.jump_fraction * o.epochs ? o.bias_jump_rad : 0.0);
    trial.true_bias_rad.push_back(bias);
    double v = 0.0;
    if (gait == 0) {
      ep.vedba_g = 0.005 + 0.005 * rng.Uniform();
      ep.stationary = true;
    } else {
      const double mean = gait == 1 ? 0.2 : 0.5;
      vedba = mean + 0.8 * (vedba - mean) + 0.04 * rng.Normal();
      vedba = std::max(0.03, vedba);
      ep.vedba_g = vedba;
      const double model = o.m_mps_per_g * vedba + o.c_mps;
      v = std::max(0.0, model + (o.speed_sigma_mps + o.speed_sigma_fraction * model) * rng.Normal());
      course = WrapTwoPi(course + 0.12 * rng.Normal());
    }
    // The magnetometer sees course − bias, with noise.
    ep.heading_rad = StoredHeading(WrapTwoPi(course - bias + o.heading_sigma_rad * rng.Normal()));
    ep.gps_speed_mps = v;
    true_speed[i] = v;
    true_course[i] = course;
    // The collar's heading is not exactly the direction of travel: a sideways slip, isotropic with the speed floor.
    const double slip_m = gait == 0 ? 0.0 : o.speed_sigma_mps * o.dt_s * rng.Normal();
    e += v * o.dt_s * std::sin(course) + slip_m * std::cos(course);
    n += v * o.dt_s * std::cos(course) - slip_m * std::sin(course);
    trial.epochs.push_back(ep);
    trial.truth.push_back({ep.t_s + o.dt_s, e, n, 0.0});
  }
  const double t_end = o.t0_s + static_cast<double>(o.epochs) * o.dt_s;
  // Per-axis fix error: e ← ρ·e + sqrt(1 − ρ²)·σ·N keeps it stationary with SD σ; ρ = 0 (white) draws as before.
  const double rho = o.fix_error_correlation_s > 0.0 ? std::exp(-o.fix_interval_s / o.fix_error_correlation_s) : 0.0;
  double err_e = 0.0, err_n = 0.0;
  bool first_fix = true;
  for (double t = o.t0_s + o.fix_offset_s; t <= t_end; t += o.fix_interval_s) {
    const std::size_t i = std::min<std::size_t>(o.epochs - 1, static_cast<std::size_t>((t - o.t0_s) / o.dt_s));
    const double f = (t - trial.truth[i].t_s) / o.dt_s;
    LocalFix fix;
    fix.t_s = t;
    const double keep = first_fix ? 0.0 : rho, fresh = std::sqrt(1.0 - keep * keep) * o.h_acc_m;
    first_fix = false;
    err_e = keep * err_e + fresh * rng.Normal();
    fix.east_m = trial.truth[i].east_m + f * (trial.truth[i + 1].east_m - trial.truth[i].east_m) + err_e;
    err_n = keep * err_n + fresh * rng.Normal();
    fix.north_m = trial.truth[i].north_m + f * (trial.truth[i + 1].north_m - trial.truth[i].north_m) + err_n;
    fix.h_acc_m = std::sqrt(2.0) * o.h_acc_m;  // Radial 1-σ (DRMS), as GPS modules and the simulator report it.
    if (o.speed_and_course) {
      fix.speed_mps = std::max(0.0, true_speed[i] + 0.3 * rng.Normal());
      fix.speed_acc_mps = 0.3;
      fix.course_rad = WrapTwoPi(true_course[i] + 0.1 * rng.Normal());
      fix.course_acc_rad = 0.1;
    }
    trial.fixes.push_back(fix);
  }
  return trial;
}

/// True position at time t (linear between epoch boundaries).
inline TrackPoint TruthAt(const SyntheticTrial& trial, double t) {
  const auto& tr = trial.truth;
  std::size_t i = 0;
  while (i + 2 < tr.size() && tr[i + 1].t_s <= t) ++i;
  const double f = (t - tr[i].t_s) / (tr[i + 1].t_s - tr[i].t_s);
  return {t, tr[i].east_m + f * (tr[i + 1].east_m - tr[i].east_m),
          tr[i].north_m + f * (tr[i + 1].north_m - tr[i].north_m), 0.0};
}

}  // namespace reckon::sim
