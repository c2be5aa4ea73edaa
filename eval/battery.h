// A collar battery model: average current from sleep, GPS fixes and accelerometer+magnetometer logging, and the
// battery life it gives, so that accuracy can be weighed against collar life per fix rate (paper, Figs 3C–E, 4C–D).
// The arithmetic behind the defaults is in docs/battery.md.
#pragma once

#include <string>

namespace reckon {

/// Month length used to turn days into months (and back) for the paper's figures: a mean Julian month.
inline constexpr double kDaysPerMonth = 365.25 / 12.0;

/// Average current I = I_sleep + Q_fix·f (+ I_imu when the accelerometer and magnetometer are logged);
/// life = capacity / I. The defaults are solved from the paper's battery figures (docs/battery.md): GPS alone at
/// 2 fixes/h → 28 months and 720 fixes/h → 11 days exactly; they then give 13.6 months at 12 fixes/h (paper: 14)
/// and, with IMU logging, 10.0 months for DCDR at 12 fixes/h (paper: 10). Only the ratios to the capacity are
/// fixed by the paper; the capacity is a plausible single D-size lithium cell.
struct BatteryModel {
  double capacity_mah = 19000.0;       ///< Usable battery capacity, mAh (> 0).
  double sleep_current_ma = 0.731;     ///< Current with GPS off and no IMU logging (MCU, radio, regulators), mA (≥ 0).
  double charge_per_fix_mah = 0.0989;  ///< Charge one GPS fix draws (acquisition + tracking), mAh (≥ 0).
  double imu_logging_current_ma = 0.683;  ///< Extra current to sample, process and store accelerometer and
                                          ///< magnetometer epochs (DR-based methods), mA (≥ 0).

  bool IsValid(std::string* error) const;
};

/// Average current drawn at `fixes_per_hour` (≥ 0), mA. Throws InputError for an invalid model or rate.
double AverageCurrentMa(const BatteryModel& model, double fixes_per_hour, bool logs_imu);

/// Battery life at `fixes_per_hour`, days: capacity / AverageCurrentMa / 24. Throws InputError for an invalid
/// model or a negative or non-finite rate.
double BatteryLifeDays(const BatteryModel& model, double fixes_per_hour, bool logs_imu);

/// Whether a method needs the accelerometer and magnetometer logged: false for GPS alone ("gps" and its variants
/// "gps_*", e.g. "gps_outliers"), true for the dead-reckoning methods ("dr", "dcdr", "smoother", and anything else).
bool MethodLogsImu(const std::string& method);

}  // namespace reckon
