#include "apps/options.h"

#include <charconv>
#include <cmath>

#include "core/error.h"

namespace reckon::app {
namespace {

CLI::Validator NumberValidator(const ValueRange& range, const std::string& unit) {
  return CLI::Validator([range, unit](std::string& text) { return CheckNumber(text, range, unit); },
                        "NUMBER in " + range.Text(), "");
}

}  // namespace

CLI::Validator CountValidator(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
          return "'" + ShownText(text) + "' is not a whole number of at most 20 digits (no sign)";
        }
        if (v < min || v > max) {
          return std::to_string(v) + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]";
        }
        return "";
      },
      "COUNT in [" + std::to_string(min) + ", " + std::to_string(max) + "]", "");
}

CLI::Option* AddNumberOption(CLI::App* command, const std::string& name, double* value, const ValueRange& range,
                             const std::string& unit, const std::string& help) {
  return command->add_option(name, *value, help)->check(NumberValidator(range, unit));
}

CLI::Option* AddNumberListOption(CLI::App* command, const std::string& name, std::vector<double>* values,
                                 const ValueRange& range, const std::string& unit, const std::string& help) {
  return command->add_option(name, *values, help)->delimiter(',')->check(NumberValidator(range, unit));
}

void AddReadOverrideOptions(CLI::App* command, ReadOverrides* o) {
  command->add_option("--accel-axes", o->accel_axes,
                      "collar x,y,z = these accelerometer axes, e.g. +y,+x,-z for a phone held flat, top forward");
  command->add_option("--mag-axes", o->mag_axes, "collar x,y,z = these magnetometer axes (default: as --accel-axes)");
  command->add_option("--accel-units", o->accel_units, "accelerometer units: g or m/s2")
      ->check(CLI::IsMember({"g", "m/s2"}));
  // Parsed here, once: the check has already refused any other name.
  command
      ->add_option_function<std::string>(
          "--mag-calibration",
          [o](const std::string& text) { o->mag_calibration = ParseMagCalibrationSource(text, "--mag-calibration"); },
          "where the magnetometer calibration comes from: recording, deployment or none")
      ->check(CLI::IsMember({"recording", "deployment", "none"}));
  AddNumberOption(command, "--epoch-s", &o->epoch_s, kEpochRange_s, "s", "epoch length, seconds (default 2)");
  AddNumberOption(command, "--max-h-acc-m", &o->max_h_acc_m, kMaxHorizontalAccuracyRange_m, "m",
                  "drop fixes whose horizontal accuracy estimate exceeds this, metres (default 10)");
  AddNumberOption(command, "--gap-s", &o->gap_s, kGapRange_s, "s",
                  "a sensor gap longer than this is counted and no epoch spans it (default 5)");
  AddNumberOption(command, "--stationary-vedba-g", &o->stationary_vedba_g, kStationaryVedbaRange_g, "g",
                  "epochs with VeDBA below this are flagged stationary, g (default 0.02)");
}

}  // namespace reckon::app
