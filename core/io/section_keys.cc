#include "core/io/section_keys.h"

#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/io/ranges.h"

namespace reckon {

CsvDialect StreamDialect(const TomlSection& section, const std::string& path) {
  CsvDialect dialect;
  std::string error;
  if (!ParseCsvDialect(section.String("delimiter").value_or(","), section.String("decimal").value_or("."), &dialect,
                       &error)) {
    const char* key = section.String("decimal").has_value() && !section.String("delimiter").has_value()
                          ? "decimal"
                          : "delimiter";
    throw InputError(At(path, section.Line(key), section.Key(key) + ": " + error));
  }
  return dialect;
}

void ReadHdopKeys(const TomlSection& gps, const std::string& path, GpsReadOptions* options) {
  options->hdop_column = gps.String("hdop_column").value_or("");
  options->uere_m = gps.Number("uere_m", kUereRange_m, "m").value_or(kNaN);
  if (options->hdop_column.empty() != std::isnan(options->uere_m)) {
    const char* given = options->hdop_column.empty() ? "uere_m" : "hdop_column";
    throw InputError(At(path, gps.Line(given),
                        gps.Key(given) + ": hdop_column and uere_m go together: h_acc = HDOP x UERE needs the "
                                         "receiver's range error (1-sigma, metres; docs/formats.md, \"HDOP\")"));
  }
}

void ReadDepthKeys(const TomlSection& accel, const std::string& path, Vec3ReadOptions* options,
                   double* rate_window_s) {
  const std::optional<std::string> depth = accel.String("depth_m_column");
  const std::optional<std::string> pressure = accel.String("pressure_dbar_column");
  if (depth && pressure) {
    throw InputError(At(path, accel.Line("pressure_dbar_column"),
                        accel.Key("pressure_dbar_column") + " and depth_m_column both name a column; give the one "
                                                            "the file has (depth in metres, or pressure in dbar)"));
  }
  const char* key = depth ? "depth_m_column" : "pressure_dbar_column";
  if (const std::optional<std::string>& name = depth ? depth : pressure) {
    if (name->empty()) {
      throw InputError(At(path, accel.Line(key), accel.Key(key) + ": the column name is empty; name the column, or "
                                                                  "remove the key"));
    }
    options->depth_column = *name;
    options->depth_is_pressure = !depth;
    options->depth_m_per_unit = depth ? 1.0 : kMetresPerDecibar;
  }
  const std::optional<double> window = accel.Number("depth_rate_window_s", kDepthRateWindowRange_s, "s");
  if (window && options->depth_column.empty()) {
    throw InputError(At(path, accel.Line("depth_rate_window_s"),
                        accel.Key("depth_rate_window_s") + " without a depth column; add depth_m_column or "
                                                           "pressure_dbar_column, or remove the key"));
  }
  if (window) *rate_window_s = *window;
}

}  // namespace reckon
