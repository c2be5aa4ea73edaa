// GPS error processes (docs/simulator.md, "GPS", gives each constant's reason).
#include "sim/gps_model.h"

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace reckon::sim {
namespace {

constexpr double kHaccMedianMin_m = 2.0;  // NEO-M8N in open country on a collar: accuracy estimate of 2–3.5 m
constexpr double kHaccMedianMax_m = 3.5;
constexpr double kGmTau_s = 40.0;         // correlation time of the position error (multipath, atmosphere)
constexpr double kJitter_m = 0.15;        // white position jitter per axis at 5 Hz
constexpr double kScaleSd = 0.35, kScaleTau_s = 600.0;   // sky conditions (canopy, satellite geometry)
constexpr double kEstimateSd = 0.2, kEstimateTau_s = 60.0;  // the accuracy estimate's own error
constexpr double kMultipathEvery_s = 600.0, kMultipathMin_s = 3.0, kMultipathMax_s = 20.0;
constexpr double kMultipathMedian_m = 12.0, kMultipathLogSd = 0.6;
constexpr double kOutageEvery_s = 1200.0, kOutageMin_s = 5.0, kOutageMax_s = 60.0;
constexpr double kSparseAccuracyFactor = 1.5;  // duty-cycled fixes (hot starts) are less accurate
constexpr double kSpeedAccBase_mps = 0.6, kSpeedAccPerSpeed = 0.1;  // paper Fig. 2C / S2B: median ~0.9 m/s
constexpr double kSpeedAccSd = 0.25, kSpeedAccTau_s = 30.0;
constexpr double kSpeedErrorRatio = 0.5;  // u-blox speed accuracy estimates are conservative
constexpr double kVelTau_s = 0.5;

}  // namespace

GpsModel::GpsModel(const SimulationOptions& options, double dt_s, Rng* rng)
    : options_(options), dt_s_(dt_s), sparse_(dt_s >= 30.0) {
  sigma_axis_m_ = rng->Uniform(kHaccMedianMin_m, kHaccMedianMax_m) / std::sqrt(2.0);
  if (sparse_) sigma_axis_m_ *= kSparseAccuracyFactor;
  // Critically damped second-order Gauss–Markov, unit variance: e'' = −2ω e' − ω² e + w. Smooth (no random-walk
  // steps between 1 Hz samples), so that the 1 Hz ground truth is not lengthened by noise. Exact transition
  // Φ = e^{−ωt}[[1+ωt, t], [−ω²t, 1−ωt]], process noise Q = P∞ − Φ P∞ Φᵀ with P∞ = diag(1, ω²).
  const double w = 1.0 / kGmTau_s, t = dt_s, ex = std::exp(-w * t);
  phi_[0][0] = ex * (1 + w * t);
  phi_[0][1] = ex * t;
  phi_[1][0] = -ex * w * w * t;
  phi_[1][1] = ex * (1 - w * t);
  const double p0 = 1.0, p1 = w * w;
  const double q00 = p0 - (phi_[0][0] * phi_[0][0] * p0 + phi_[0][1] * phi_[0][1] * p1);
  const double q01 = -(phi_[0][0] * phi_[1][0] * p0 + phi_[0][1] * phi_[1][1] * p1);
  const double q11 = p1 - (phi_[1][0] * phi_[1][0] * p0 + phi_[1][1] * phi_[1][1] * p1);
  chol_[0][0] = std::sqrt(std::max(q00, 0.0));
  chol_[0][1] = 0.0;
  chol_[1][0] = chol_[0][0] > 0 ? q01 / chol_[0][0] : 0.0;
  chol_[1][1] = std::sqrt(std::max(q11 - chol_[1][0] * chol_[1][0], 0.0));
  east_ = {rng->Normal(), w * rng->Normal()};
  north_ = {rng->Normal(), w * rng->Normal()};
  scale_ = Ou(dt_s, kScaleTau_s, kScaleSd);
  estimate_ = Ou(dt_s, kEstimateTau_s, kEstimateSd);
  speed_acc_ = Ou(dt_s, kSpeedAccTau_s, kSpeedAccSd);
  vel_e_ = Ou(dt_s, kVelTau_s, 1.0);
  vel_n_ = Ou(dt_s, kVelTau_s, 1.0);
  scale_.Start(kScaleSd, rng);
  estimate_.Start(kEstimateSd, rng);
  speed_acc_.Start(kSpeedAccSd, rng);
  vel_e_.Start(1.0, rng);
  vel_n_.Start(1.0, rng);
}

void GpsModel::StepAxis(Axis* a, Rng* rng) const {
  const double n0 = rng->Normal(), n1 = rng->Normal();
  const double e = phi_[0][0] * a->e + phi_[0][1] * a->de + chol_[0][0] * n0;
  const double de = phi_[1][0] * a->e + phi_[1][1] * a->de + chol_[1][0] * n0 + chol_[1][1] * n1;
  a->e = e;
  a->de = de;
}

GpsReading GpsModel::Step(double speed_mps, Rng* rng) {
  StepAxis(&east_, rng);
  StepAxis(&north_, rng);
  scale_.Step(rng);
  estimate_.Step(rng);
  speed_acc_.Step(rng);
  vel_e_.Step(rng);
  vel_n_.Step(rng);

  GpsReading r;
  const double sigma = sigma_axis_m_ * std::exp(scale_.value());
  const double jitter = sparse_ ? 0.0 : kJitter_m;
  r.east_err_m = sigma * east_.e + jitter * rng->Normal();
  r.north_err_m = sigma * north_.e + jitter * rng->Normal();
  r.h_acc_m = std::sqrt(2.0) * std::hypot(sigma, jitter) * std::exp(estimate_.value());

  // Multipath: a reflected signal pulls the fix aside for seconds; the module notices only part of it.
  bool start_mp = false;
  if (sparse_) {
    const double p = (0.5 * (kMultipathMin_s + kMultipathMax_s)) / kMultipathEvery_s;
    start_mp = options_.multipath && rng->Bernoulli(p);
    multipath_left_s_ = 0.0;
  } else if (multipath_left_s_ > 0.0) {
    multipath_left_s_ -= dt_s_;
    mp_age_s_ += dt_s_;
    r.multipath = true;
  } else if (options_.multipath && rng->Bernoulli(dt_s_ / kMultipathEvery_s)) {
    start_mp = true;
    multipath_left_s_ = rng->Uniform(kMultipathMin_s, kMultipathMax_s);
  }
  if (start_mp) {
    const double mag = kMultipathMedian_m * std::exp(kMultipathLogSd * rng->Normal());
    const double a = rng->Uniform(0.0, 2.0 * kPi);
    mp_e_m_ = mag * std::sin(a);
    mp_n_m_ = mag * std::cos(a);
    mp_inflate_ = 1.0 + rng->Uniform(0.5, 2.0);
    mp_age_s_ = 0.0;
    r.multipath = true;
  }
  if (r.multipath) {
    const double ramp = sparse_ ? 1.0 : std::min(1.0, (mp_age_s_ + dt_s_) / 1.0);  // onset over about a second
    r.east_err_m += ramp * mp_e_m_;
    r.north_err_m += ramp * mp_n_m_;
    r.h_acc_m *= 1.0 + ramp * (mp_inflate_ - 1.0);
  }

  // Outages: canopy or the dog's body blocking the sky.
  if (sparse_) {
    const double p = (0.5 * (kOutageMin_s + kOutageMax_s)) / kOutageEvery_s;
    if (options_.outages && rng->Bernoulli(p)) r.valid = false;
  } else if (outage_left_s_ > 0.0) {
    outage_left_s_ -= dt_s_;
    r.valid = false;
  } else if (options_.outages && rng->Bernoulli(dt_s_ / kOutageEvery_s)) {
    outage_left_s_ = rng->Uniform(kOutageMin_s, kOutageMax_s);
    r.valid = false;
  }

  // Doppler velocity.
  r.speed_acc_mps = (kSpeedAccBase_mps + kSpeedAccPerSpeed * speed_mps) * std::exp(speed_acc_.value());
  const double vel_sd = kSpeedErrorRatio * r.speed_acc_mps / std::sqrt(2.0);
  r.ve_err_mps = vel_sd * vel_e_.value();
  r.vn_err_mps = vel_sd * vel_n_.value();

  if (options_.outlier_fraction > 0.0 && rng->Bernoulli(options_.outlier_fraction)) {
    const double d = rng->Uniform(options_.outlier_min_m, options_.outlier_max_m);
    const double a = rng->Uniform(0.0, 2.0 * kPi);
    r.east_err_m += d * std::sin(a);
    r.north_err_m += d * std::cos(a);
    r.outlier = true;
  }
  return r;
}

}  // namespace reckon::sim
