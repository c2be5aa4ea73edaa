// Hand-held phone walks (sim/hand_held_walk.h).
#include "sim/hand_held_walk.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/synthetic.h"

namespace reckon::sim {

bool HandHeldWalkOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(min_minutes > 0.0 && max_minutes >= min_minutes && max_minutes <= 1440.0)) {
    return fail("walk length: 0 < min_minutes <= max_minutes <= 1440");
  }
  if (!(fix_interval_s > 0.0 && fix_interval_s <= 3600.0)) return fail("fix_interval_s must be in (0, 3600]");
  if (!(fix_h_acc_m > 0.0 && std::isfinite(fix_h_acc_m))) return fail("fix_h_acc_m must be finite and > 0");
  for (double v :
       {max_compass_deviation_rad, max_holding_offset_rad, sway_rad, disturbances_per_s, disturbance_sigma_rad}) {
    if (!(v >= 0.0 && std::isfinite(v))) return fail("compass errors and the disturbance rate must be finite and >= 0");
  }
  if (!(speed_model_error >= 0.0 && speed_model_error < 1.0)) return fail("speed_model_error must be in [0, 1)");
  if (!(speed_noise_sd >= 0.0 && speed_noise_sd < 1.0)) return fail("speed_noise_sd must be in [0, 1)");
  if (!(speed_noise_tau_s > 0.0 && std::isfinite(speed_noise_tau_s))) return fail("speed_noise_tau_s must be > 0");
  if (!(stops_per_s >= 0.0 && stops_per_s <= 0.1)) return fail("stops_per_s must be in [0, 0.1]");
  if (!(stop_vedba_g >= 0.0 && stop_vedba_g <= 1.0)) return fail("stop_vedba_g must be in [0, 1] g");
  return true;
}

HandHeldWalk MakeHandHeldWalk(const HandHeldWalkOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("hand-held walk options: " + error);
  constexpr double kT0 = 1.7e9, kDt = 2.0, kM = 4.0, kC = 0.3;  // The walker's own speed model.
  SyntheticRng rng(o.seed);
  HandHeldWalk w;
  const double minutes = o.min_minutes + (o.max_minutes - o.min_minutes) * rng.Uniform();
  const int epochs = std::max(1, static_cast<int>(minutes * 60.0 / kDt));
  w.given = SpeedModel{kM * (1.0 + o.speed_model_error * (2.0 * rng.Uniform() - 1.0)), kC, kNaN, 0};
  const double pace = 1.2 + 0.2 * rng.Uniform();
  const double offset = o.max_holding_offset_rad * (2.0 * rng.Uniform() - 1.0);
  const double deviation = o.max_compass_deviation_rad * rng.Uniform(), phase = 2.0 * kPi * rng.Uniform();
  double course = 2.0 * kPi * rng.Uniform(), east = 0.0, north = 0.0, next_turn_s = 20.0 + 70.0 * rng.Uniform();
  double disturbance = 0.0, disturbance_left_s = 0.0;
  // The speed mechanisms draw from their own stream, so that walks without them are the walks they always were.
  SyntheticRng speed_rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
  const double speed_rho = std::exp(-kDt / o.speed_noise_tau_s);
  double speed_noise = o.speed_noise_sd * speed_rng.Normal(), stop_left_s = 0.0, stop_vedba_g = 0.0;
  // Flagged as a deployment's epochs are flagged by default.
  const double stationary_vedba_g = DeploymentSettings{}.stationary_vedba_g;
  w.truth.push_back({kT0, 0.0, 0.0, 0.0});
  for (int i = 0; i < epochs; ++i) {
    const double t = kDt * i;
    if (t >= next_turn_s) {
      course += (rng.Uniform() < 0.5 ? -1.0 : 1.0) * (0.5 + 1.2 * rng.Uniform());
      next_turn_s = t + 20.0 + 70.0 * rng.Uniform();
    }
    course += 0.05 * rng.Normal();
    if (disturbance_left_s <= 0.0 && rng.Uniform() < o.disturbances_per_s * kDt) {
      disturbance = o.disturbance_sigma_rad * rng.Normal();
      disturbance_left_s = 5.0 + 25.0 * rng.Uniform();
    }
    const double magnetic = disturbance_left_s > 0.0 ? disturbance : 0.0;
    disturbance_left_s -= kDt;
    double v = std::max(0.0, pace + 0.1 * rng.Normal());
    if (o.speed_noise_sd > 0.0) {
      const double innovation_sd = o.speed_noise_sd * std::sqrt(1.0 - speed_rho * speed_rho);
      speed_noise = speed_rho * speed_noise + innovation_sd * speed_rng.Normal();
    }
    if (stop_left_s <= 0.0 && o.stops_per_s > 0.0 && speed_rng.Uniform() < o.stops_per_s * kDt) {
      stop_left_s = 10.0 + 30.0 * speed_rng.Uniform();
      stop_vedba_g = 2.0 * o.stop_vedba_g * speed_rng.Uniform();
    }
    const bool stopped = stop_left_s > 0.0;
    stop_left_s -= kDt;
    if (stopped) v = 0.0;
    Epoch e;
    e.t_s = kT0 + t;
    e.dt_s = kDt;
    e.vedba_g = stopped ? stop_vedba_g : std::max(0.0, (v - kC) / kM * (1.0 + speed_noise));
    e.stationary = e.vedba_g < stationary_vedba_g;
    e.heading_rad = StoredHeading(
        WrapTwoPi(course + offset + deviation * std::sin(course + phase) + magnetic + o.sway_rad * rng.Normal()));
    east += kDt * v * std::sin(course);
    north += kDt * v * std::cos(course);
    w.epochs.push_back(e);
    w.truth.push_back({kT0 + t + kDt, east, north, 0.0});
  }
  for (double t = 1.0; t < kDt * epochs; t += o.fix_interval_s) {
    const auto i = static_cast<std::size_t>(t / kDt);
    const double f = (t - kDt * static_cast<double>(i)) / kDt;
    LocalFix fix;
    fix.t_s = kT0 + t;
    fix.east_m = w.truth[i].east_m + f * (w.truth[i + 1].east_m - w.truth[i].east_m);
    fix.north_m = w.truth[i].north_m + f * (w.truth[i + 1].north_m - w.truth[i].north_m);
    fix.h_acc_m = o.fix_h_acc_m;
    w.fixes.push_back(fix);
  }
  return w;
}

}  // namespace reckon::sim
