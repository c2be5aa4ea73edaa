#include "core/io/ranges.h"

#include <cstdio>

namespace reckon {

std::string ValueRange::Text() const {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%s%.10g, %.10g]", min_open ? "(" : "[", min, max);
  return buffer;
}

std::string OutOfRangeText(double value, const ValueRange& range, const std::string& unit) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return std::string("value ") + buffer + " is outside the valid range " + range.Text() +
         (unit.empty() ? "" : " " + unit);
}

}  // namespace reckon
