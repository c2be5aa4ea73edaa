// Keys of a declared-columns description's stream sections that need more than one line to read: a stream's CSV
// dialect (`delimiter`, `decimal`) and the GPS's HDOP column with its range error (`hdop_column`, `uere_m`);
// docs/formats.md, "format = \"columns\"". Kept out of deployment.cc so that the description's reader stays small.
#pragma once

#include <string>

#include "core/io/csv.h"
#include "core/io/readers.h"
#include "core/io/toml_file.h"

namespace reckon {

/// The dialect `section` declares (defaults: ',' and '.'). Throws InputError at the key's line for a word that is
/// not one of the allowed ones.
CsvDialect StreamDialect(const TomlSection& section, const std::string& path);

/// [gps] hdop_column and uere_m into *options: both or neither (HDOP is geometry only; the range error that turns
/// it into metres belongs to the receiver and must be stated). Throws InputError at the key's line otherwise.
void ReadHdopKeys(const TomlSection& gps, const std::string& path, GpsReadOptions* options);

}  // namespace reckon
