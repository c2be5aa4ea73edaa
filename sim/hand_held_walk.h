// Hand-held phone walks for the smoother's tests (tests/graph/smoother_shape_test.cc) and bench/hand_held_walks.cc:
// a person walking along streets with a phone in the hand, its compass erring as a phone's does, and exact fixes at
// a chosen interval, as the real walks of issue 9 were scored (fixes drawn from the same 1 Hz GNSS that is the
// reference). Already in epochs (2 s), like sim/synthetic.h: what it exercises is the smoother's DR error model, not
// the sensors' processing. Every error is a physical mechanism with its size written beside it; none is measured on
// the real walks (which reckon never sees), so the sizes are plausible, not fitted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace reckon::sim {

struct HandHeldWalkOptions {
  double min_minutes = 5.0;  ///< The walk's length is uniform in [min_minutes, max_minutes].
  double max_minutes = 10.0;
  double fix_interval_s = 30.0;  ///< Exact fixes this far apart, from 1 s into the walk.
  double fix_h_acc_m = 1.5;      ///< The h_acc the fixes report (a phone's GNSS in the open: about 1.5 m).
  /// A compass deviation that goes once round with the heading (residual hard iron after calibration): amplitude
  /// uniform in [0, this], radians. 0.25 rad (14°) is a poorly calibrated phone compass.
  double max_compass_deviation_rad = 0.25;
  /// The phone held off the walking direction by a constant uniform in ± this, radians.
  double max_holding_offset_rad = 0.2;
  double sway_rad = 0.1;  ///< The hand's sway: white heading noise per 2 s epoch, radians.
  /// Local magnetic disturbances (parked cars, steel): expected number per second; each shifts the heading by a
  /// normal offset of disturbance_sigma_rad for 5–30 s. 0 = none.
  double disturbances_per_s = 0.0;
  double disturbance_sigma_rad = 0.5;
  /// The speed model the walk is given (as if trained on other walks) has its slope off by a factor uniform in
  /// 1 ± this.
  double speed_model_error = 0.1;
  /// The hand's part in VeDBA: how the phone is carried and how much the arm swings change as one walks, so the
  /// VeDBA of a given pace wanders. A relative error of VeDBA, AR(1) with this SD (0 = none) and correlation time
  /// speed_noise_tau_s. 0.2 / 30 s is plausible for a phone in the hand, not measured.
  double speed_noise_sd = 0.0;
  double speed_noise_tau_s = 30.0;
  /// Stops (a crossing, a look round): expected number per second, each 10–40 s standing still while the hand
  /// still moves the phone: a VeDBA uniform in [0, 2·stop_vedba_g] for the stop, so that some stops fall below
  /// reckon's stationary threshold (DeploymentSettings::stationary_vedba_g, 0.02 g: DR stands still) and the others do
  /// not (DR, with its intercept, creeps on at about c). 0 = none.
  double stops_per_s = 0.0;
  double stop_vedba_g = 0.02;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct HandHeldWalk {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;    ///< Exact positions of the truth at their times.
  std::vector<TrackPoint> truth;  ///< At every epoch boundary (epochs.size() + 1 points).
  SpeedModel given;               ///< The speed model to give DR, DCDR and the smoother.
};

/// One walk: 1.2–1.4 m/s with 0.1 m/s of step-to-step variation, turning by 30–100° every 20–90 s along streets that
/// wander by 0.05 rad per epoch. The walker's own speed model is v = 4·VeDBA + 0.3. The same options give the same
/// walk. Throws std::invalid_argument for options that are not valid.
HandHeldWalk MakeHandHeldWalk(const HandHeldWalkOptions& options);

}  // namespace reckon::sim
