// Movebank exports (docs/formats.md, "Movebank"): the attribute names of the Movebank Attribute Dictionary
// (http://vocab.nerc.ac.uk/collection/MVB/current/) as reckon reads them, and the description keys of a stream
// read with `layout = "movebank"`. Kept out of deployment.cc so that the description's reader stays small.
#pragma once

#include <string>
#include <vector>

#include "core/io/eobs_reader.h"
#include "core/io/movebank_bursts.h"
#include "core/io/readers.h"
#include "core/io/toml_file.h"

namespace reckon {

/// The GPS layout of a Movebank CSV: `timestamp` (yyyy-MM-dd HH:mm:ss.SSS, UTC), `location-lat`, `location-long`,
/// and where present `eobs:horizontal-accuracy-estimate` (metres), `gps:hdop` (converted with a stated UERE,
/// core/io/gps_quality.h), `gps:satellite-count`, `ground-speed` (m/s) and `heading` (degrees); rows of
/// `sensor-type` "gps" only, one animal by `individual-local-identifier` (or `tag-local-identifier`).
GpsReadOptions MovebankGpsLayout(const std::string& individual);

/// A stream section's `layout`: "" (none) or "movebank". Throws InputError at the key's line for another word;
/// `usual_file` names the stream's file in reckon's layout for the message ("gps.csv").
std::string StreamLayout(const TomlSection& section, const std::string& path, const std::string& usual_file);

/// The keys a `layout = "movebank"` section may hold, whatever the description's format.
std::vector<std::string> MovebankGpsKeys();

/// [gps] of a Movebank layout: MovebankGpsLayout for `individual` with the section's skip_lines, uere_m (for
/// gps:hdop) and min_satellites, each checked at its line.
GpsReadOptions MovebankGpsOptions(const TomlSection& gps, const std::string& individual);

/// The keys of an `[accel]` with `layout = "movebank"`: e-obs bursts (core/io/eobs_reader.h).
std::vector<std::string> MovebankAccelKeys();

/// [accel] of a Movebank layout: the bursts of `individual`, converted with the section's zero_count and
/// slope_g_per_count (each one number for every axis, or an array of three for the tag's X, Y, Z), both required
/// (an InputError at the section saying where a user finds them); `accel_units` (the --accel-units option) must be
/// empty, since the tag's counts are turned into g by the slope.
EobsReadOptions MovebankAccelOptions(const TomlSection& accel, const std::string& individual, double gap_s,
                                     const std::string& accel_units);

/// The keys of a `[mag]` with `layout = "movebank"`: the export's magnetometer rows.
std::vector<std::string> MovebankMagKeys();

/// [mag] of a Movebank layout: rows of `sensor-type` "magnetometer" of `individual` (as the GPS's), one sample
/// each, `timestamp` and the Attribute Dictionary's `mag:magnetic-field-raw-x`, `-y`, `-z` (the tag's raw values,
/// in its own units: the calibration scales them away), with the section's skip_lines.
Vec3ReadOptions MovebankMagOptions(const TomlSection& mag, const std::string& individual, double gap_s);

/// Whether the export's magnetometer rows of the animal (options.filters, as MovebankMagOptions makes them) hold
/// bursts (`mag:magnetic-fields-raw`, many values in one cell) rather than one sample each: looks only where the
/// header has that column, and stops at the first such row.
bool HoldsMagnetometerBursts(const std::string& path, const Vec3ReadOptions& options);

/// The magnetometer's bursts (docs/formats.md, "Magnetometer rows"), read as the e-obs accelerations are
/// (core/io/movebank_bursts.h): rows of `sensor-type` "magnetometer" of options.individual, `timestamp` (the first
/// sample), `mag:magnetic-fields-raw` (the raw values separated by spaces, interleaved by axis),
/// `mag:magnetic-field-axes` ("XYZ") and `mag:magnetic-field-sampling-frequency-per-axis` (Hz). The values are kept
/// as read, in the tag's own units. A row of the animal holding one sample (mag:magnetic-field-raw-x) and no burst
/// stops the read at its line.
Vec3Series ReadMagnetometerBursts(const std::string& path, const MovebankBurstOptions& options, ReadReport* report);

}  // namespace reckon
