#include "core/io/section_keys.h"

#include <cmath>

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

}  // namespace reckon
