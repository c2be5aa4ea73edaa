// Walker route and dog movement (docs/simulator.md, "Movement", gives each constant's reason).
#include "sim/motion.h"

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace reckon::sim {
namespace {

constexpr double kWalkerSpeedMin_mps = 0.95;  // leisure walking pace of a person
constexpr double kWalkerSpeedMax_mps = 1.25;
constexpr double kWalkerStopEvery_s = 240.0;  // mean interval between stops (talking, waiting, gates)
constexpr double kWalkerStopMean_s = 120.0;    // mean stop length
constexpr int kRoutePoints = 720;

// Bout lengths (means of exponential durations), s: a trial alternates short gallops, trot and walk bouts, rests.
constexpr double kBoutMean_s[kGaits] = {60.0, 40.0, 15.0, 6.0};
constexpr double kHomeRestMean_s = 900.0;  // resting bouts at home (long deployments)
constexpr double kMinBout_s = 2.0;

// Steering gain towards the goal (1/s) and SD of the turning-rate noise (rad/s) per gait: a sniffing walk wanders,
// a trot travels, a gallop runs straight.
constexpr double kSteer_ps[kGaits] = {0.0, 0.25, 0.45, 0.9};
constexpr double kTurnNoise_radps[kGaits] = {0.15, 0.55, 0.30, 0.12};
constexpr double kTurnNoiseTau_s = 1.0;
constexpr double kMaxLateral_mps2 = 7.0;  // ~0.7 g: a dog's cornering limit at speed

constexpr double kAccelMax_mps2 = 4.0;    // speed changes limited by what a medium dog can do
constexpr double kDecelMax_mps2 = 5.0;
constexpr double kSpeedTau_s = 6.0;       // within-bout speed fluctuation time scale
constexpr double kGoalReached_m = 3.0;

}  // namespace

Walker::Walker(double start_east_m, double start_north_m, double duration_s, Rng* rng) {
  speed_mps_ = rng->Uniform(kWalkerSpeedMin_mps, kWalkerSpeedMax_mps);
  // Perimeter matched to the walk: the walker's mean pace including stops.
  const double mean_pace = speed_mps_ * kWalkerStopEvery_s / (kWalkerStopEvery_s + kWalkerStopMean_s);
  const double perimeter_target = mean_pace * duration_s;
  // A wobbly loop: radius modulated by a few low harmonics (paths round fields and woods).
  double a[6] = {0, 0, 0, 0, 0, 0}, ph[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 2; k < 6; ++k) {
    a[k] = rng->Uniform(0.0, 0.22 / (k - 1));
    ph[k] = rng->Uniform(0.0, 2.0 * kPi);
  }
  const double dir = rng->Bernoulli(0.5) ? 1.0 : -1.0;
  const double start = rng->Uniform(0.0, 2.0 * kPi);
  std::vector<double> ue(kRoutePoints + 1), un(kRoutePoints + 1);
  for (int i = 0; i <= kRoutePoints; ++i) {
    const double th = start + dir * 2.0 * kPi * i / kRoutePoints;
    double r = 1.0;
    for (int k = 2; k < 6; ++k) r += a[k] * std::cos(k * th + ph[k]);
    ue[i] = r * std::sin(th);
    un[i] = r * std::cos(th);
  }
  double unit_perimeter = 0.0;
  for (int i = 1; i <= kRoutePoints; ++i) unit_perimeter += std::hypot(ue[i] - ue[i - 1], un[i] - un[i - 1]);
  const double scale = perimeter_target / unit_perimeter;
  route_e_.resize(kRoutePoints + 1);
  route_n_.resize(kRoutePoints + 1);
  route_s_.resize(kRoutePoints + 1);
  for (int i = 0; i <= kRoutePoints; ++i) {
    // The route starts and ends at its first point (home, the car park), placed at the start given.
    route_e_[i] = start_east_m + scale * (ue[i] - ue[0]);
    route_n_[i] = start_north_m + scale * (un[i] - un[0]);
    route_s_[i] = i == 0 ? 0.0 : route_s_[i - 1] + std::hypot(route_e_[i] - route_e_[i - 1], route_n_[i] - route_n_[i - 1]);
  }
  perimeter_m_ = route_s_.back();
  PositionAt(0.0, &east_m_, &north_m_);
}

void Walker::PositionAt(double s_m, double* e, double* n) const {
  s_m = std::fmod(s_m, perimeter_m_);
  if (s_m < 0.0) s_m += perimeter_m_;
  const auto it = std::upper_bound(route_s_.begin(), route_s_.end(), s_m);
  const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - route_s_.begin(), 1), route_s_.size() - 1);
  const double seg = route_s_[i] - route_s_[i - 1];
  const double f = seg > 0.0 ? (s_m - route_s_[i - 1]) / seg : 0.0;
  *e = route_e_[i - 1] + f * (route_e_[i] - route_e_[i - 1]);
  *n = route_n_[i - 1] + f * (route_n_[i] - route_n_[i - 1]);
}

void Walker::Step(double dt_s, Rng* rng) {
  double v = 0.0;
  if (!home_) {
    if (stop_left_s_ > 0.0) {
      stop_left_s_ -= dt_s;
    } else if (rng->Bernoulli(1.0 - std::exp(-dt_s / kWalkerStopEvery_s))) {
      stop_left_s_ = rng->Exponential(kWalkerStopMean_s);
    } else {
      v = speed_mps_;
    }
  }
  const double e0 = east_m_, n0 = north_m_;
  s_m_ += v * dt_s;
  PositionAt(s_m_, &east_m_, &north_m_);
  ve_ = (east_m_ - e0) / dt_s;
  vn_ = (north_m_ - n0) / dt_s;
}

Dog::Dog(const Individual& individual, double east_m, double north_m, Rng* rng) : ind_(individual) {
  state_.east_m = east_m;
  state_.north_m = north_m;
  state_.course_rad = rng->Uniform(0.0, 2.0 * kPi);
  goal_e_ = east_m;
  goal_n_ = north_m;
  SetGait(Gait::kWalk, rng->Exponential(kBoutMean_s[1]), rng);
}

void Dog::SetGait(Gait gait, double duration_s, Rng* rng) {
  state_.gait = gait;
  gait_left_s_ = std::max(kMinBout_s, duration_s);
  if (gait == Gait::kGallop) burst_mps_ = ind_.gallop_peak_mps * rng->Uniform(0.45, 1.0);
}

void Dog::NewGoal(const Walker& walker, bool home, Rng* rng) {
  // Somewhere within the dog's range around where the walker will be in ~20 s.
  const double lead_s = home ? 0.0 : 20.0;
  const double r = (home ? 0.5 : 1.0) * ind_.range_m * std::sqrt(rng->Uniform());
  const double a = rng->Uniform(0.0, 2.0 * kPi);
  goal_e_ = walker.east_m() + walker.ve_mps() * lead_s + r * std::sin(a);
  goal_n_ = walker.north_m() + walker.vn_mps() * lead_s + r * std::cos(a);
  goal_left_s_ = rng->Uniform(20.0, 90.0);
}

void Dog::NextGait(const Walker& walker, bool home, Rng* rng) {
  const Gait g = state_.gait;
  // Relative weights of the next gait given the current one (rest, walk, trot, gallop).
  double w[kGaits] = {0, 0, 0, 0};
  const double rest = ind_.rest_bias * (walker.stopped() ? 2.5 : 1.0);
  switch (g) {
    case Gait::kRest: w[1] = 0.75; w[2] = 0.2; w[3] = 0.05; break;
    case Gait::kWalk: w[0] = 0.45 * rest; w[2] = 0.35; w[3] = 0.03; break;
    case Gait::kTrot: w[0] = 0.1 * rest; w[1] = 0.6; w[3] = 0.08; break;
    case Gait::kGallop: w[1] = 0.4; w[2] = 0.6; break;
  }
  if (home) {  // at home: mostly resting, a little pottering about, hardly any running
    w[0] = g == Gait::kRest ? 0.0 : 3.0;
    w[2] *= 0.3;
    w[3] *= 0.1;
  }
  double total = 0.0;
  for (double x : w) total += x;
  double u = rng->Uniform() * total;
  int next = 0;
  for (; next < kGaits - 1; ++next) {
    if (u < w[next]) break;
    u -= w[next];
  }
  const Gait ng = static_cast<Gait>(next);
  double mean = kBoutMean_s[next];
  if (ng == Gait::kRest) mean *= home ? kHomeRestMean_s / kBoutMean_s[0] : (walker.stopped() ? 2.0 : 1.0);
  SetGait(ng, rng->Exponential(mean), rng);
}

void Dog::Step(double dt_s, const Walker& walker, bool home, Rng* rng) {
  const double de = state_.east_m - walker.east_m(), dn = state_.north_m - walker.north_m();
  const double d_walker = std::hypot(de, dn);
  gait_left_s_ -= dt_s;
  goal_left_s_ -= dt_s;
  // Catching up: a dog left behind trots or gallops back to its walker (the mechanism that keeps it in range).
  const double catch_up = (home ? 1.0 : 2.5) * ind_.range_m;
  if (d_walker > catch_up && (state_.gait == Gait::kRest || state_.gait == Gait::kWalk)) {
    SetGait(d_walker > 2.0 * catch_up && !home ? Gait::kGallop : Gait::kTrot, rng->Exponential(15.0), rng);
    goal_e_ = walker.east_m();
    goal_n_ = walker.north_m();
    goal_left_s_ = 15.0;
  } else if (gait_left_s_ <= 0.0) {
    NextGait(walker, home, rng);
  }
  if (goal_left_s_ <= 0.0 || std::hypot(state_.east_m - goal_e_, state_.north_m - goal_n_) < kGoalReached_m) {
    NewGoal(walker, home, rng);
  }

  // Speed: the gait's preferred speed with a slow fluctuation, approached at limited acceleration.
  if (dt_s != cached_dt_s_) {  // exact OU coefficients, recomputed only when the step changes
    cached_dt_s_ = dt_s;
    speed_a_ = std::exp(-dt_s / kSpeedTau_s);
    turn_a_ = std::exp(-dt_s / kTurnNoiseTau_s);
  }
  speed_dev_ = speed_a_ * speed_dev_ + std::sqrt(1.0 - speed_a_ * speed_a_) * rng->Normal();
  double target = 0.0;
  switch (state_.gait) {
    case Gait::kRest: target = 0.0; break;
    case Gait::kWalk: target = ind_.walk_speed_mps + ind_.walk_speed_sd_mps * speed_dev_; break;
    case Gait::kTrot: target = ind_.trot_speed_mps + ind_.trot_speed_sd_mps * speed_dev_; break;
    case Gait::kGallop: target = burst_mps_ * (1.0 + 0.05 * speed_dev_); break;
  }
  target = std::max(0.0, target);
  const double v0 = state_.speed_mps;
  const double dv = std::clamp(target - v0, -kDecelMax_mps2 * dt_s, kAccelMax_mps2 * dt_s);
  const double v = v0 + dv;

  // Course: steer towards the goal plus a smooth (OU) turning-rate noise.
  const int gi = static_cast<int>(state_.gait);
  turn_noise_ = turn_a_ * turn_noise_ + kTurnNoise_radps[gi] * std::sqrt(1.0 - turn_a_ * turn_a_) * rng->Normal();
  const double bearing = std::atan2(goal_e_ - state_.east_m, goal_n_ - state_.north_m);
  double omega = kSteer_ps[gi] * WrapPi(bearing - state_.course_rad) + turn_noise_;
  const double omega_max = std::min(3.0, kMaxLateral_mps2 / std::max(v, 0.5));
  omega = std::clamp(omega, -omega_max, omega_max);
  if (std::abs(omega) * dt_s > 1.0) omega = std::copysign(1.0 / dt_s, omega);  // long steps: no full turns per step

  const double course = WrapTwoPi(state_.course_rad + omega * dt_s);
  // Midpoint course for the displacement: exact for constant turning to second order.
  const double mid = state_.course_rad + 0.5 * omega * dt_s;
  const double step = 0.5 * (v0 + v) * dt_s;
  state_.east_m += step * std::sin(mid);
  state_.north_m += step * std::cos(mid);
  state_.speed_mps = v;
  state_.course_rad = course;
  state_.turn_rate_radps = omega;
  state_.accel_mps2 = dv / dt_s;
}

}  // namespace reckon::sim
