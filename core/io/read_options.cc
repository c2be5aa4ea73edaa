// The stream readers' options and their checks (core/io/readers.h), apart from the readers so that each file keeps
// one concern.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/ranges.h"
#include "core/io/readers.h"

namespace reckon {
namespace {

std::string Shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

bool Vec3ReadOptions::IsValid(std::string* error) const {
  if (time_columns.empty()) {
    *error = stream + ": time_columns is empty; name at least one column holding the time";
    return false;
  }
  for (const std::string& c : value_columns) {
    if (c.empty()) {
      *error = stream + ": a value column name is empty; name the x, y and z columns";
      return false;
    }
  }
  if (!(units.empty() || units == "g" || units == "m/s2")) {
    *error = stream + ": units '" + units + "' is not \"g\" or \"m/s2\"";
    return false;
  }
  if (!(rate_hz >= 0.0) || (rate_hz > 0.0 && (rate_hz != std::floor(rate_hz) || rate_hz > 100000.0))) {
    *error = stream + ": rate_hz must be 0 (times as written) or a whole number of samples per second, not " +
             Shown(rate_hz);
    return false;
  }
  if (!(gap_s > 0.0)) {
    *error = stream + ": gap_s must be > 0 s";
    return false;
  }
  if (!depth_column.empty() && !(std::isfinite(depth_m_per_unit) && depth_m_per_unit > 0.0)) {
    *error = stream + ": depth_m_per_unit must be a finite number of metres > 0, not " + Shown(depth_m_per_unit);
    return false;
  }
  return true;
}

bool GpsReadOptions::IsValid(std::string* error) const {
  if (time_columns.empty()) {
    *error = "gps: time_columns is empty; name at least one column holding the time";
    return false;
  }
  if (lat_column.empty() || lon_column.empty()) {
    *error = "gps: the latitude and longitude columns must be named";
    return false;
  }
  const bool uere_needed = require_named_columns && !hdop_column.empty();
  if ((uere_needed || !std::isnan(uere_m)) && !kUereRange_m.Contains(uere_m)) {
    *error = "gps: hdop_column needs uere_m in " + kUereRange_m.Text() + " m";
    return false;
  }
  if (!kSatelliteCountRange.Contains(min_satellites)) {
    *error = "gps: min_satellites must be in " + kSatelliteCountRange.Text();
    return false;
  }
  return true;
}

}  // namespace reckon
