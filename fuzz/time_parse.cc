// The time parsers on arbitrary text: ISO 8601, Unix seconds, declared formats (the first line of the input is the
// format), and the formatter on what they return. Refusals are InputErrors or false; anything else is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/time_parse.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reckon;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const std::string_view format = fuzz::SplitAt(&rest, "\n");
  double t = 0.0;
  if (ParseIso8601(rest, &t)) {
    // A parsed stamp prints and parses back to within the formatter's millisecond.
    double back = 0.0;
    if (std::fabs(t) < 1e12 && (!ParseIso8601(FormatIso8601(t), &back) || std::fabs(back - t) > 0.0006)) std::abort();
  }
  try {
    TimeColumnParser detected;
    detected.Parse(rest, "f.csv", 2);
    detected.Parse(format, "f.csv", 3);
  } catch (const InputError&) {
  }
  // A decimal-comma file's stamps ("12:30:05,250", "1700000000,25"): the same refusals, and a stamp that parses
  // with a point parses to the same time with a comma.
  if (ParseIso8601(rest, &t, nullptr, true) && !std::isfinite(t)) std::abort();
  double dotted = 0.0, commaed = 0.0;
  if (ParseIso8601(rest, &dotted) && rest.find('.') != std::string_view::npos) {
    std::string comma(rest);
    comma[comma.find('.')] = ',';
    if (ParseIso8601(comma, &commaed, nullptr, true) && commaed != dotted) std::abort();
  }
  try {
    TimeColumnParser comma_file("", "fuzz: ", ClockZone{}, /*decimal_comma=*/true);
    comma_file.Parse(rest, "c.csv", 2);
    TimeColumnParser comma_declared{std::string(format), "fuzz: ", ClockZone{}, /*decimal_comma=*/true};
    comma_declared.Parse(rest, "c.csv", 2);
  } catch (const InputError&) {
  }
  try {
    const TimeFormat declared{std::string(format), "fuzz: "};
    if (declared.Parse(rest, &t) && !std::isfinite(t)) std::abort();
    TimeColumnParser column{std::string(format), "fuzz: "};
    column.Parse(rest, "g.csv", 2);
  } catch (const InputError&) {
  }
  if (std::isfinite(t) && std::fabs(t) < 1e15) FormatIso8601(t);
  return 0;
}
