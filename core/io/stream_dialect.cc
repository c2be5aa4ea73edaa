#include "core/io/stream_dialect.h"

#include "core/error.h"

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

}  // namespace reckon
