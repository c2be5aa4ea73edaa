// Keys of a declared-columns description's stream sections that need more than one line to read: a stream's CSV
// dialect (`delimiter`, `decimal`), the GPS's HDOP column with its range error (`hdop_column`, `uere_m`) and a
// diving animal's depth column (`depth_m_column`, `pressure_dbar_column`, `depth_rate_window_s`);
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

/// [accel] depth_m_column or pressure_dbar_column (not both; docs/formats.md, "Depth of a diving animal") into
/// *options, and depth_rate_window_s into *rate_window_s (left as it is when absent). Throws InputError at the
/// key's line for both columns at once, an empty name, or a window outside its range.
void ReadDepthKeys(const TomlSection& accel, const std::string& path, Vec3ReadOptions* options,
                   double* rate_window_s);

/// The keys ReadDepthKeys reads (a stream section lists them among its valid keys).
inline const char* const kDepthKeys[] = {"depth_m_column", "pressure_dbar_column", "depth_rate_window_s"};

}  // namespace reckon
