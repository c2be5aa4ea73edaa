// One simulated dog: its preferred speeds per gait, stride mechanics, collar fit and sensor hardware, drawn from
// population ranges (docs/simulator.md gives each range and its source).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace reckon::sim {

/// One degree in radians (π as core/types.h's kPi).
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

enum class Gait { kRest = 0, kWalk = 1, kTrot = 2, kGallop = 3 };
inline constexpr int kGaits = 4;

/// "rest", "walk", "trot", "gallop".
const char* GaitName(Gait gait);

struct Individual {
  std::string id;
  double mass_kg = 25.0;               ///< Body mass (paper: 17.5–38 kg).
  double walk_speed_mps = 1.3;         ///< Preferred walking speed.
  double trot_speed_mps = 2.7;         ///< Preferred trotting speed.
  double walk_speed_sd_mps = 0.15;     ///< Spread of speed within a walk bout.
  double trot_speed_sd_mps = 0.3;      ///< Spread of speed within a trot bout.
  double gallop_peak_mps = 10.0;       ///< Top speed of this individual's gallop bursts.
  double stride_scale = 1.0;           ///< Stride-frequency factor for body size, (mass/25 kg)^−0.14.
  /// Vertical neck displacement amplitude of one step cycle at the preferred speed of walk, trot and at 8 m/s gallop,
  /// metres; acceleration amplitude = (2π f)²·amplitude.
  double walk_amp_m = 0.0045, trot_amp_m = 0.0055, gallop_amp_m = 0.045;
  double slop = 0.35;                  ///< Collar slop: broadband acceleration SD as a fraction of the stride amplitude.
  double head_move_rate_hz = 0.03;     ///< Rate of non-locomotor head movements (sniffing, shaking) when slow.
  double neck_pitch_rad = 0.45;        ///< Neck angle above horizontal when walking, radians.
  double neck_taper_rad = 0.17;        ///< Half-angle of the neck's taper: tilts the collar's x from the neck axis.
  double mount_yaw_rad = 0.0;          ///< Misalignment of the board in the housing, radians.
  double collar_roll_sd_rad = 0.35;    ///< Slow rotation of the collar around the neck: SD, radians.
  double range_m = 25.0;               ///< How far the dog ranges around its walker, metres.
  double rest_bias = 1.0;              ///< > 1 rests more, < 1 less (temperament).

  // Sensor hardware of this individual's collar.
  Eigen::Vector3d hard_iron_ut = Eigen::Vector3d::Zero();       ///< Magnetometer bias, sensor frame, µT.
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();      ///< Symmetric soft-iron/scale matrix, sensor frame.
  Eigen::Vector3d accel_bias_g = Eigen::Vector3d::Zero();       ///< Accelerometer zero-g offset, sensor frame, g.
};

/// Draws an individual from the population ranges, deterministically from `seed`.
Individual DrawIndividual(const std::string& id, std::uint64_t seed);

}  // namespace reckon::sim
