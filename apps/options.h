// The command line's numbers, checked in one place. Every numeric option of every subcommand is added through
// these helpers, which refuse NaN, infinities, a sign or fraction where a count is meant, and a value outside the
// option's range, naming the option: a usage error, exit status 2, before any work. The deployment settings'
// options (--epoch-s, ...) use the ranges of core/io/ranges.h, the same ones their TOML keys are held to.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/io/deployment.h"
#include "core/io/ranges.h"
#include "core/types.h"

namespace reckon::app {

/// A finite number, bounded only by what the options struct's IsValid() decides (simulate's physical settings).
inline constexpr ValueRange kAnyFinite{-1.0e300, 1.0e300};

/// Adds a number option: a decimal that is finite and inside `range` (`unit` for messages).
CLI::Option* AddNumberOption(CLI::App* command, const std::string& name, double* value, const ValueRange& range,
                             const std::string& unit, const std::string& help);
/// As AddNumberOption for a comma-separated list; every element is checked.
CLI::Option* AddNumberListOption(CLI::App* command, const std::string& name, std::vector<double>* values,
                                 const ValueRange& range, const std::string& unit, const std::string& help);

/// The check behind AddCountOption: digits only, inside [min, max].
CLI::Validator CountValidator(std::uint64_t min, std::uint64_t max);

/// Adds a whole-number option: digits only (no sign, fraction or exponent: "-1" must not wrap to 2^64 - 1), in
/// [min, max].
template <typename Int>
CLI::Option* AddCountOption(CLI::App* command, const std::string& name, Int* value, std::uint64_t min,
                            std::uint64_t max, const std::string& help) {
  static_assert(std::is_integral_v<Int>, "counts are integers");
  const std::uint64_t type_max = static_cast<std::uint64_t>(std::numeric_limits<Int>::max());
  return command->add_option(name, *value, help)
      ->check(CountValidator(min, max < type_max ? max : type_max))
      ->capture_default_str();
}

/// Adds --accel-axes, --mag-axes, --accel-units, --mag-calibration, --epoch-s, --max-h-acc-m, --gap-s and
/// --stationary-vedba-g: the description keys as options, used when a phyphox folder is given in place of a TOML
/// file (they override a TOML's values too), each checked as its key is.
void AddReadOverrideOptions(CLI::App* command, ReadOverrides* overrides);

}  // namespace reckon::app
