// How a simulated dog moves: a walker follows a closed route with stops, and the dog ranges around the walker in
// bouts of rest, walk, trot and gallop, steering towards goals with a correlated random walk whose turning depends
// on the gait (docs/simulator.md, "Movement").
#pragma once

#include <cstdint>
#include <vector>

#include "sim/individual.h"
#include "sim/random.h"

namespace reckon::sim {

/// The dog's kinematic state after a step (local metres east/north of the site origin).
struct MotionSample {
  double east_m = 0.0, north_m = 0.0;
  double speed_mps = 0.0;
  double course_rad = 0.0;       ///< Direction of travel, radians clockwise from true north.
  double turn_rate_radps = 0.0;  ///< dcourse/dt, radians/s (clockwise positive).
  double accel_mps2 = 0.0;       ///< dspeed/dt along the course, m/s².
  Gait gait = Gait::kRest;
};

/// A person walking a closed route (a loop of perimeter matched to the trial length) at walking pace with stops; or
/// standing at home (long deployments, between walks).
class Walker {
 public:
  /// A loop starting and ending at (start_east_m, start_north_m) whose perimeter the walker covers in about
  /// `duration_s` at their mean pace (stops included).
  Walker(double start_east_m, double start_north_m, double duration_s, Rng* rng);
  void Step(double dt_s, Rng* rng);
  /// true: stays where they are (at home) until set false.
  void SetHome(bool home) { home_ = home; }
  double east_m() const { return east_m_; }
  double north_m() const { return north_m_; }
  double ve_mps() const { return ve_; }
  double vn_mps() const { return vn_; }
  bool stopped() const { return home_ || stop_left_s_ > 0.0; }

 private:
  void PositionAt(double s_m, double* e, double* n) const;

  std::vector<double> route_e_, route_n_, route_s_;  // polyline with cumulative arc length
  double perimeter_m_ = 0.0;
  double s_m_ = 0.0;
  double speed_mps_ = 1.15;
  double stop_left_s_ = 0.0;
  double east_m_ = 0.0, north_m_ = 0.0, ve_ = 0.0, vn_ = 0.0;
  bool home_ = false;
};

/// The dog (docs/simulator.md: gait bouts, speeds, steering, catching up with the walker).
class Dog {
 public:
  Dog(const Individual& individual, double east_m, double north_m, Rng* rng);
  /// Advances by dt_s (any step: the random processes are discretised exactly). `home` selects the long-deployment
  /// behaviour between walks (mostly resting near the walker).
  void Step(double dt_s, const Walker& walker, bool home, Rng* rng);
  const MotionSample& state() const { return state_; }

 private:
  void NextGait(const Walker& walker, bool home, Rng* rng);
  void NewGoal(const Walker& walker, bool home, Rng* rng);
  void SetGait(Gait gait, double duration_s, Rng* rng);

  const Individual& ind_;
  MotionSample state_;
  double gait_left_s_ = 0.0;
  double goal_e_ = 0.0, goal_n_ = 0.0, goal_left_s_ = 0.0;
  double speed_dev_ = 0.0;   // OU deviation from the gait's preferred speed, in SDs
  double burst_mps_ = 0.0;   // target speed of the current gallop burst
  double turn_noise_ = 0.0;  // OU turning-rate noise, rad/s
  double cached_dt_s_ = -1.0, speed_a_ = 0.0, turn_a_ = 0.0;
};

}  // namespace reckon::sim
