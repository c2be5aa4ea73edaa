// The collar on the dog's neck: its attitude (course, head yaw, neck pitch, stride wobble, rotation around the neck,
// the neck's taper), the specific force its accelerometer feels (gravity, stride-cyclic acceleration, collar slop,
// head movements) and the Earth's field it sees (docs/simulator.md, "Collar and sensors").
#pragma once

#include <Eigen/Core>

#include "sim/individual.h"
#include "sim/motion.h"
#include "sim/options.h"
#include "sim/random.h"

namespace reckon::sim {

/// The Earth's field at the site in north-east-down axes, µT, from declination, inclination and strength.
Eigen::Vector3d EarthFieldNed(const SimulationOptions& options);

/// On-collar summary of one 2 s window, collar frame (what a long deployment stores).
struct EpochValues {
  double vedba_g = 0.0;
  Eigen::Vector3d mean_acc_g = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_from_collar = Eigen::Matrix3d::Identity();  ///< Attitude at the window's middle.
};

class Collar {
 public:
  /// `dt_s` is the step the collar will be advanced by (50 Hz raw: 0.02 s; long deployments: 2 s).
  Collar(const Individual& individual, double dt_s, Rng* rng);

  /// Extra rotation of the collar around the neck (a sudden turn), radians.
  void set_turn_rad(double turn_rad) { turn_rad_ = turn_rad; }

  /// Advances by one step at 50 Hz: slow attitude states, stride phase, slop and head movements; then
  /// specific_force_g() and world_from_collar() hold the values at the new time.
  void Step(const MotionSample& m, Rng* rng);
  const Eigen::Vector3d& specific_force_g() const { return force_g_; }
  const Eigen::Matrix3d& world_from_collar() const { return world_from_collar_; }

  /// Long deployments: advances the slow states by one step (dt = the epoch) and returns the window's summary from
  /// the same mechanisms in closed form (mean square of each periodic component, slop and noise).
  EpochValues StepEpoch(const MotionSample& m, Rng* rng);

 private:
  void StepSlow(const MotionSample& m, Rng* rng);
  double VerticalAmplitude_mps2(const MotionSample& m, double* stride_hz, int* harmonic) const;
  Eigen::Matrix3d Attitude(double yaw, double pitch, double roll) const;

  const Individual& ind_;
  double dt_s_;
  Eigen::Matrix3d mount_;  // Ry(taper)·Rz(mount yaw): collar x relative to the neck axis
  // Slow states (unit-variance OU processes, scaled per gait) and their smoothed per-gait targets.
  double yaw_x_ = 0.0, pitch_x_ = 0.0;                 // unit-variance head yaw and pitch deviations
  double yaw_a_[kGaits] = {}, pitch_a_[kGaits] = {};   // their exact OU coefficients per gait
  Ou roll_, terrain_, slop_level_;
  double yaw_sd_ = 0.3, pitch_base_ = 0.4, pitch_sd_ = 0.2, smooth_a_ = 0.0;
  double turn_rad_ = 0.0;
  // Stride.
  double phase_rad_ = 0.0, stride_factor_ = 1.0;
  Ou slop_x_, slop_y_, slop_z_;
  // Head movement burst.
  double burst_left_s_ = 0.0, burst_hz_ = 0.0, burst_g_ = 0.0, burst_t_s_ = 0.0;
  Eigen::Vector3d burst_dir_ = Eigen::Vector3d::UnitX();

  Eigen::Vector3d force_g_ = Eigen::Vector3d(0, 0, -1);
  Eigen::Matrix3d world_from_collar_ = Eigen::Matrix3d::Identity();
};

}  // namespace reckon::sim
