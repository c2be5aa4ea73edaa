#include "core/io/ranges.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.h"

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

std::string CheckNumber(const std::string& text, const ValueRange& range, const std::string& unit,
                        double* value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || first == last || !std::isfinite(v)) {
    return "'" + ShownText(text) + "' is not a finite decimal number";
  }
  if (!range.Contains(v)) return OutOfRangeText(v, range, unit);
  if (value != nullptr) *value = v;
  return "";
}


}  // namespace reckon
