// SimulationOptions::IsValid.
#include "sim/options.h"

#include <cmath>

namespace reckon::sim {

bool SimulationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(origin_lat_deg >= -89.0 && origin_lat_deg <= 89.0)) return fail("origin_lat_deg must be in [-89, 89]");
  if (!std::isfinite(origin_lon_deg)) return fail("origin_lon_deg must be finite");
  if (!(declination_deg >= -180.0 && declination_deg <= 180.0)) return fail("declination_deg must be in [-180, 180]");
  if (!(inclination_deg > -90.0 && inclination_deg < 90.0)) return fail("inclination_deg must be in (-90, 90)");
  if (!(field_ut > 1.0 && field_ut < 150.0)) return fail("field_ut must be in (1, 150) µT (the Earth: 22-67 µT)");
  if (!std::isfinite(start_unix_s) || start_unix_s < 0.0) return fail("start_unix_s must be a Unix time >= 0");
  if (individuals < 1 || individuals > 99) return fail("individuals must be in [1, 99]");
  if (min_trials < 1 || max_trials < min_trials || max_trials > 99) {
    return fail("trials per individual: need 1 <= min_trials <= max_trials <= 99");
  }
  if (!(min_trial_min >= 1.0 && max_trial_min >= min_trial_min && max_trial_min <= 24 * 60.0)) {
    return fail("trial length: need 1 <= min minutes <= max minutes <= 1440");
  }
  if (!(std::abs(collar_turn_deg) <= 180.0)) return fail("collar_turn_deg must be in [-180, 180]");
  if (!(outlier_fraction >= 0.0 && outlier_fraction <= 1.0)) return fail("outlier_fraction must be in [0, 1]");
  if (!(outlier_min_m >= 0.0 && outlier_max_m >= outlier_min_m)) return fail("need 0 <= outlier_min_m <= outlier_max_m");
  if (!(long_days >= 0.0 && long_days <= 3660.0)) return fail("long_days must be in [0, 3660]");
  if (!(fixes_per_hour > 0.0 && fixes_per_hour <= 3600.0)) return fail("fixes_per_hour must be in (0, 3600]");
  if (walks_per_day < 0 || walks_per_day > 6) return fail("walks_per_day must be in [0, 6]");
  return true;
}

}  // namespace reckon::sim
