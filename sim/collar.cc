// Collar attitude and sensor physics (docs/simulator.md, "Collar and sensors", gives each constant's reason).
#include "sim/collar.h"

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace reckon::sim {
namespace {

constexpr double kG = kStandardGravity_mps2;

// Head yaw relative to the direction of travel (looking around, sniffing), SD per gait (rest, walk, trot, gallop).
constexpr double kYawSd_rad[kGaits] = {35 * kDeg, 15 * kDeg, 6 * kDeg, 4 * kDeg};
// Time scales per gait: a resting dog lies still and lifts or turns its head now and then; a walking one looks about.
constexpr double kYawTau_s[kGaits] = {60.0, 4.0, 4.0, 4.0};
// Neck pitch: offset from the individual's walking neck angle, and its spread (head down sniffing, head up).
constexpr double kPitchOffset_rad[kGaits] = {-5 * kDeg, 0.0, -8 * kDeg, -15 * kDeg};
constexpr double kPitchSd_rad[kGaits] = {20 * kDeg, 12 * kDeg, 5 * kDeg, 4 * kDeg};
constexpr double kPitchTau_s[kGaits] = {60.0, 5.0, 5.0, 5.0};
constexpr double kGaitSmoothTau_s = 1.0;  // the head settles into a new gait's posture over about a second
constexpr double kRollTau_s = 600.0;      // the collar creeps round the neck over minutes
// Step-to-step amplitude variation (terrain, effort) and collar slop level variation.
constexpr double kTerrainSd = 0.1, kTerrainTau_s = 15.0;
constexpr double kSlopLevelSd = 0.3, kSlopLevelTau_s = 20.0;
constexpr double kSlopTau_s = 0.04;  // impacts of a loose collar: broadband, a few samples long
constexpr double kStrideSd = 0.12;   // cycle-to-cycle amplitude variation
// Stride-cyclic attitude wobble (pitch at the step frequency, roll and yaw at the stride frequency), radians.
constexpr double kPitchOsc_rad[kGaits] = {0.0, 2 * kDeg, 1.5 * kDeg, 5 * kDeg};
constexpr double kRollOsc_rad[kGaits] = {0.0, 3 * kDeg, 4 * kDeg, 2 * kDeg};
constexpr double kYawOsc_rad[kGaits] = {0.0, 3 * kDeg, 2 * kDeg, 2 * kDeg};
// Surge and lateral acceleration amplitudes relative to the vertical one.
constexpr double kSurge[kGaits] = {0.0, 0.5, 0.4, 0.7};
constexpr double kLateral[kGaits] = {0.0, 0.35, 0.3, 0.2};
constexpr double kSecondHarmonic = 0.25;
constexpr double kNoise_g = 0.0015;  // MMA8652FC: ~0.6 mg RMS noise at 50 Hz plus board vibration

Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return r;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

// Three independent N(0, 1) draws as a vector, drawn z, y, x: the order GCC happened to evaluate the constructor's
// arguments in when data/sample was made (an argument order is unspecified, and clang's differs), now written out so
// that every compiler gives the same bytes for a seed.
Eigen::Vector3d NormalVector(Rng* rng) {
  const double z = rng->Normal();
  const double y = rng->Normal();
  const double x = rng->Normal();
  return Eigen::Vector3d(x, y, z);
}

}  // namespace

Eigen::Vector3d EarthFieldNed(const SimulationOptions& o) {
  const double inc = o.inclination_deg * kDeg, dec = o.declination_deg * kDeg;
  return o.field_ut * Eigen::Vector3d(std::cos(inc) * std::cos(dec), std::cos(inc) * std::sin(dec), std::sin(inc));
}

Collar::Collar(const Individual& individual, double dt_s, Rng* rng) : ind_(individual), dt_s_(dt_s) {
  // The board lies on the neck's tapering surface: its x axis is the neck axis tilted by the taper, here pitched up
  // (the housing hangs under the neck); a rotation round the neck carries that tilt sideways.
  // Ry(θ) with θ > 0 lifts the x axis (north-east-down axes: x → (cos θ, 0, −sin θ)), i.e. nose up.
  mount_ = Ry(individual.neck_taper_rad) * Rz(individual.mount_yaw_rad);
  for (int g = 0; g < kGaits; ++g) {
    yaw_a_[g] = std::exp(-dt_s / kYawTau_s[g]);
    pitch_a_[g] = std::exp(-dt_s / kPitchTau_s[g]);
  }
  roll_ = Ou(dt_s, kRollTau_s, individual.collar_roll_sd_rad);
  terrain_ = Ou(dt_s, kTerrainTau_s, kTerrainSd);
  slop_level_ = Ou(dt_s, kSlopLevelTau_s, kSlopLevelSd);
  slop_x_ = Ou(dt_s, kSlopTau_s, 1.0);
  slop_y_ = Ou(dt_s, kSlopTau_s, 1.0);
  slop_z_ = Ou(dt_s, kSlopTau_s, 1.0);
  yaw_x_ = rng->Normal();
  pitch_x_ = rng->Normal();
  roll_.Start(individual.collar_roll_sd_rad, rng);
  terrain_.Start(kTerrainSd, rng);
  slop_level_.Start(kSlopLevelSd, rng);
  smooth_a_ = std::exp(-dt_s / kGaitSmoothTau_s);
  pitch_base_ = individual.neck_pitch_rad;
  phase_rad_ = rng->Uniform(0.0, 2.0 * kPi);
}

Eigen::Matrix3d Collar::Attitude(double yaw, double pitch, double roll) const {
  // Body (forward, right, down) to north-east-down: yaw about down, then pitch (nose up > 0), then roll.
  return Rz(yaw) * Ry(pitch) * Rx(roll) * mount_;
}

void Collar::StepSlow(const MotionSample& m, Rng* rng) {
  const int g = static_cast<int>(m.gait);
  yaw_x_ = yaw_a_[g] * yaw_x_ + std::sqrt(1.0 - yaw_a_[g] * yaw_a_[g]) * rng->Normal();
  pitch_x_ = pitch_a_[g] * pitch_x_ + std::sqrt(1.0 - pitch_a_[g] * pitch_a_[g]) * rng->Normal();
  roll_.Step(rng);
  terrain_.Step(rng);
  slop_level_.Step(rng);
  yaw_sd_ = smooth_a_ * yaw_sd_ + (1.0 - smooth_a_) * kYawSd_rad[g];
  pitch_sd_ = smooth_a_ * pitch_sd_ + (1.0 - smooth_a_) * kPitchSd_rad[g];
  pitch_base_ = smooth_a_ * pitch_base_ + (1.0 - smooth_a_) * (ind_.neck_pitch_rad + kPitchOffset_rad[g]);
}

double Collar::VerticalAmplitude_mps2(const MotionSample& m, double* stride_hz, int* harmonic) const {
  const double v = std::max(m.speed_mps, 0.2);
  double f = 0.0, h = 0.0;
  int n = 2;
  switch (m.gait) {
    case Gait::kRest: *stride_hz = 0.0; *harmonic = 2; return 0.0;
    case Gait::kWalk: f = 0.55 + 0.6 * v; h = ind_.walk_amp_m * std::pow(v / ind_.walk_speed_mps, 0.7); break;
    case Gait::kTrot: f = 1.45 + 0.25 * v; h = ind_.trot_amp_m * std::pow(v / ind_.trot_speed_mps, 0.7); break;
    case Gait::kGallop: f = 2.3 + 0.06 * v; h = ind_.gallop_amp_m * std::pow(v / 8.0, 0.3); n = 1; break;
  }
  f *= ind_.stride_scale;
  *stride_hz = f;
  *harmonic = n;
  const double w = 2.0 * kPi * n * f;
  return w * w * h * std::exp(terrain_.value());
}

void Collar::Step(const MotionSample& m, Rng* rng) {
  StepSlow(m, rng);
  const int g = static_cast<int>(m.gait);
  double stride_hz = 0.0;
  int n = 2;
  const double av = VerticalAmplitude_mps2(m, &stride_hz, &n) * stride_factor_;
  phase_rad_ += 2.0 * kPi * stride_hz * dt_s_;
  if (phase_rad_ >= 2.0 * kPi) {
    phase_rad_ -= 2.0 * kPi;
    stride_factor_ = std::exp(kStrideSd * rng->Normal());
  }
  const double ph = phase_rad_, nph = n * phase_rad_;

  const double yaw = m.course_rad + yaw_sd_ * yaw_x_ + kYawOsc_rad[g] * std::sin(ph + 1.0);
  const double pitch = pitch_base_ + pitch_sd_ * pitch_x_ + kPitchOsc_rad[g] * std::cos(nph);
  const double roll = roll_.value() + turn_rad_ + kRollOsc_rad[g] * std::sin(ph);
  world_from_collar_ = Attitude(yaw, pitch, roll);

  // Acceleration of the collar in the travel frame (forward, right, down), m/s².
  const double a_f = m.accel_mps2 + kSurge[g] * av * std::sin(nph + 1.2);
  const double a_r = m.speed_mps * m.turn_rate_radps + kLateral[g] * av * std::sin(ph + 0.4);
  const double a_d = av * (std::sin(nph) + kSecondHarmonic * std::sin(2.0 * nph + 0.8));
  const double c = std::cos(m.course_rad), s = std::sin(m.course_rad);
  const Eigen::Vector3d a_ned(a_f * c - a_r * s, a_f * s + a_r * c, a_d);
  force_g_ = world_from_collar_.transpose() * (a_ned - Eigen::Vector3d(0.0, 0.0, kG)) / kG;

  // Collar slop: the loose collar knocks about on the neck in proportion to the stride's vigour.
  const double slop = ind_.slop * av * std::exp(slop_level_.value()) / kG;
  // Drawn z, y, x, as NormalVector (GCC's order for the constructor's arguments when data/sample was made).
  const double slop_z = slop_z_.Step(rng);
  const double slop_y = slop_y_.Step(rng);
  const double slop_x = slop_x_.Step(rng);
  force_g_ += slop * Eigen::Vector3d(slop_x, slop_y, slop_z);

  // Non-locomotor head movements (sniffing, shaking) when resting or walking.
  if (burst_left_s_ > 0.0) {
    burst_left_s_ -= dt_s_;
    burst_t_s_ += dt_s_;
    force_g_ += burst_g_ * std::sin(2.0 * kPi * burst_hz_ * burst_t_s_) * burst_dir_;
  } else if ((m.gait == Gait::kRest || m.gait == Gait::kWalk) && rng->Bernoulli(ind_.head_move_rate_hz * dt_s_)) {
    burst_left_s_ = rng->Uniform(0.5, 3.0);
    burst_hz_ = rng->Uniform(3.0, 7.0);
    burst_g_ = rng->Uniform(0.1, 0.6);
    burst_t_s_ = 0.0;
    burst_dir_ = NormalVector(rng).normalized();
  }
  force_g_ += kNoise_g * NormalVector(rng);
}

EpochValues Collar::StepEpoch(const MotionSample& m, Rng* rng) {
  StepSlow(m, rng);
  const int g = static_cast<int>(m.gait);
  double stride_hz = 0.0;
  int n = 2;
  const double av = VerticalAmplitude_mps2(m, &stride_hz, &n);
  EpochValues e;
  const double yaw = m.course_rad + yaw_sd_ * yaw_x_;
  const double pitch = pitch_base_ + pitch_sd_ * pitch_x_;
  const double roll = roll_.value() + turn_rad_;
  e.world_from_collar = Attitude(yaw, pitch, roll);
  // Mean over the window: gravity through the mean attitude (the wobble averages out) plus the mean manoeuvre.
  const double a_f = m.accel_mps2, a_r = m.speed_mps * m.turn_rate_radps;
  const double c = std::cos(m.course_rad), s = std::sin(m.course_rad);
  const Eigen::Vector3d a_ned(a_f * c - a_r * s, a_f * s + a_r * c, 0.0);
  e.mean_acc_g = e.world_from_collar.transpose() * (a_ned - Eigen::Vector3d(0.0, 0.0, kG)) / kG;
  e.mean_acc_g += (kNoise_g / 10.0) * NormalVector(rng);
  // VeDBA² = mean square of the dynamic part: each sinusoid contributes amplitude²/2 (the 50 Hz model's terms),
  // the stride's cycle-to-cycle variation E[factor²], slop 3·SD², the gravity wobble g²·θ²/2, noise 3σ².
  const double stride2 = std::exp(2.0 * kStrideSd * kStrideSd);
  double ms = av * av * stride2 * 0.5 * (1.0 + kSecondHarmonic * kSecondHarmonic + kSurge[g] * kSurge[g] +
                                         kLateral[g] * kLateral[g]);
  const double slop = ind_.slop * av * std::exp(slop_level_.value());
  ms += 3.0 * slop * slop * stride2;
  const double wobble = kG * kG * 0.5 * (kPitchOsc_rad[g] * kPitchOsc_rad[g] + kRollOsc_rad[g] * kRollOsc_rad[g]);
  ms += wobble;
  double vedba = std::sqrt(ms) / kG;
  if ((m.gait == Gait::kRest || m.gait == Gait::kWalk) && rng->Bernoulli(ind_.head_move_rate_hz * dt_s_)) {
    // Part of a burst in the window; the two draws in a written-out order (the operands of * have none).
    const double peak_g = rng->Uniform(0.1, 0.6);
    const double b = peak_g * std::sqrt(rng->Uniform(0.25, 1.0));
    vedba = std::sqrt(vedba * vedba + 0.5 * b * b);
  }
  // A 2 s window holds a few stride cycles: the estimate scatters by several per cent around its expectation.
  vedba *= std::max(0.5, 1.0 + 0.08 * rng->Normal());
  e.vedba_g = std::sqrt(vedba * vedba + 3.0 * kNoise_g * kNoise_g);
  return e;
}

}  // namespace reckon::sim
