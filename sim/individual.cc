// Population ranges for simulated dogs (docs/simulator.md, "Individuals", gives each range's source).
#include "sim/individual.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "sim/random.h"

namespace reckon::sim {

const char* GaitName(Gait gait) {
  switch (gait) {
    case Gait::kRest: return "rest";
    case Gait::kWalk: return "walk";
    case Gait::kTrot: return "trot";
    case Gait::kGallop: return "gallop";
  }
  return "?";
}

namespace {
double Clamped(Rng* rng, double mean, double sd, double lo, double hi) {
  return std::clamp(rng->Normal(mean, sd), lo, hi);
}
}  // namespace

Individual DrawIndividual(const std::string& id, std::uint64_t seed) {
  Rng rng(MixSeed(seed, "individual/" + id));
  Individual d;
  d.id = id;
  d.mass_kg = rng.Uniform(17.5, 38.0);
  d.stride_scale = std::pow(d.mass_kg / 25.0, -0.14);
  // Larger dogs walk and trot a little faster at the same relative effort.
  const double size = std::pow(d.mass_kg / 25.0, 0.17);
  d.walk_speed_mps = Clamped(&rng, 1.25 * size, 0.08, 1.0, 1.6);
  d.trot_speed_mps = Clamped(&rng, 2.6 * size, 0.2, 2.0, 3.5);
  d.walk_speed_sd_mps = rng.Uniform(0.12, 0.2);
  d.trot_speed_sd_mps = rng.Uniform(0.25, 0.4);
  d.gallop_peak_mps = rng.Uniform(9.0, 15.0);
  if (rng.Bernoulli(0.15)) d.gallop_peak_mps = rng.Uniform(15.0, 18.0);  // a sighthound among them (paper: lurcher)
  const double amp = rng.Uniform(0.85, 1.15);  // gait style and collar position change all amplitudes together
  d.walk_amp_m = 0.008 * amp * rng.Uniform(0.9, 1.1);
  d.trot_amp_m = 0.0066 * amp * rng.Uniform(0.9, 1.1);
  d.gallop_amp_m = 0.044 * amp * rng.Uniform(0.9, 1.1);
  d.slop = rng.Uniform(0.15, 0.45);
  d.head_move_rate_hz = rng.Uniform(0.005, 0.03);
  d.neck_pitch_rad = rng.Uniform(20.0, 35.0) * kDeg;
  d.neck_taper_rad = rng.Uniform(6.0, 14.0) * kDeg;
  d.mount_yaw_rad = rng.Normal(0.0, 3.0) * kDeg;
  d.collar_roll_sd_rad = rng.Uniform(10.0, 30.0) * kDeg;
  d.range_m = rng.Uniform(15.0, 40.0);
  d.rest_bias = rng.Uniform(0.7, 1.4);

  // Collar electronics: battery and steel parts give a hard-iron offset of tens of µT and a soft-iron matrix a few
  // per cent from the identity (kept symmetric: the ellipsoid fit then recovers it up to scale).
  for (int i = 0; i < 3; ++i) d.hard_iron_ut[i] = rng.Normal(0.0, 20.0);
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    e(i, i) = rng.Normal(0.0, 0.04);
    for (int j = i + 1; j < 3; ++j) e(i, j) = e(j, i) = rng.Normal(0.0, 0.02);
  }
  d.soft_iron = Eigen::Matrix3d::Identity() + e;
  for (int i = 0; i < 3; ++i) d.accel_bias_g[i] = rng.Normal(0.0, 0.01);  // MMA8652: ±40 mg zero-g offset spec
  return d;
}

}  // namespace reckon::sim
