// The GPS module's errors (docs/simulator.md, "GPS"): smooth time-correlated position errors whose size drifts with
// sky conditions, an accuracy estimate that tracks them imperfectly, multipath episodes, outages, Doppler speed
// and course errors, and optional gross outliers for robustness tests.
#pragma once

#include "sim/options.h"
#include "sim/random.h"

namespace reckon::sim {

/// What the module reports at one fix, as errors on the true state.
struct GpsReading {
  bool valid = true;             ///< False during an outage: no fix is written.
  double east_err_m = 0.0, north_err_m = 0.0;
  double h_acc_m = 0.0;          ///< Reported horizontal accuracy (1-σ radial, DRMS), metres.
  double ve_err_mps = 0.0, vn_err_mps = 0.0;
  double speed_acc_mps = 0.0;    ///< Reported speed accuracy (1-σ), m/s.
  bool multipath = false;        ///< Inside a multipath episode.
  bool outlier = false;          ///< Replaced by a gross outlier (SimulationOptions::outlier_fraction).
};

class GpsModel {
 public:
  /// `dt_s`: the fix interval the model will be stepped by (0.2 s at 5 Hz; 300 s at 12 fixes/h).
  GpsModel(const SimulationOptions& options, double dt_s, Rng* rng);
  /// The reading at the next fix, for a dog moving at `speed_mps`.
  GpsReading Step(double speed_mps, Rng* rng);

 private:
  struct Axis {
    double e = 0.0, de = 0.0;  // unit-variance second-order Gauss–Markov state (error, its rate)
  };
  void StepAxis(Axis* a, Rng* rng) const;

  const SimulationOptions& options_;
  double dt_s_;
  bool sparse_;          // fixes far apart: events drawn independently per fix
  double sigma_axis_m_;  // this trial's typical per-axis error
  double phi_[2][2];     // exact transition over dt
  double chol_[2][2];    // Cholesky factor of its process noise
  Axis east_, north_;
  Ou scale_, estimate_, speed_acc_, vel_e_, vel_n_;
  double multipath_left_s_ = 0.0, outage_left_s_ = 0.0;
  double mp_e_m_ = 0.0, mp_n_m_ = 0.0, mp_inflate_ = 1.0, mp_age_s_ = 0.0;
};

}  // namespace reckon::sim
