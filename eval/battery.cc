// The collar battery model: average current and life per fix rate.
#include "eval/battery.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace reckon {

bool BatteryModel::IsValid(std::string* error) const {
  std::ostringstream os;
  if (!(std::isfinite(capacity_mah) && capacity_mah > 0.0)) {
    os << "battery capacity_mah = " << capacity_mah << " must be a positive number of mAh";
  } else if (!(std::isfinite(sleep_current_ma) && sleep_current_ma >= 0.0)) {
    os << "battery sleep_current_ma = " << sleep_current_ma << " must be ≥ 0 mA";
  } else if (!(std::isfinite(charge_per_fix_mah) && charge_per_fix_mah >= 0.0)) {
    os << "battery charge_per_fix_mah = " << charge_per_fix_mah << " must be ≥ 0 mAh";
  } else if (!(std::isfinite(imu_logging_current_ma) && imu_logging_current_ma >= 0.0)) {
    os << "battery imu_logging_current_ma = " << imu_logging_current_ma << " must be ≥ 0 mA";
  } else if (sleep_current_ma + imu_logging_current_ma <= 0.0 && charge_per_fix_mah <= 0.0) {
    os << "battery model draws no current at all; give at least a sleep current or a charge per fix";
  }
  if (os.str().empty()) return true;
  if (error != nullptr) *error = os.str();
  return false;
}

double AverageCurrentMa(const BatteryModel& model, double fixes_per_hour, bool logs_imu) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!(std::isfinite(fixes_per_hour) && fixes_per_hour >= 0.0)) {
    std::ostringstream os;
    os << "fix rate " << fixes_per_hour << " per hour must be a finite number ≥ 0";
    throw InputError(os.str());
  }
  // charge per fix (mAh) × fixes per hour = mA.
  return model.sleep_current_ma + model.charge_per_fix_mah * fixes_per_hour +
         (logs_imu ? model.imu_logging_current_ma : 0.0);
}

double BatteryLifeDays(const BatteryModel& model, double fixes_per_hour, bool logs_imu) {
  const double current_ma = AverageCurrentMa(model, fixes_per_hour, logs_imu);
  if (!(current_ma > 0.0)) {
    throw InputError("battery model draws no current at this setting: its life would be unbounded; give a sleep "
                     "current");
  }
  return model.capacity_mah / current_ma / 24.0;
}

bool MethodLogsImu(const std::string& method) { return method != "gps" && method.rfind("gps_", 0) != 0; }

}  // namespace reckon
