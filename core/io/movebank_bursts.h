// Bursts of a three-axis sensor from a Movebank export (docs/formats.md, "e-obs bursts" and "Magnetometer rows").
// A tag that records in bursts (say 8 s every minute) is kept by Movebank as one row per burst: `timestamp` (the
// burst's first sample), the burst's raw values in one cell separated by spaces and interleaved by axis ("X Y Z X Y
// Z ..."), the order of the axes ("XYZ") and the sampling frequency per axis (Hz). e-obs accelerations
// (core/io/eobs_reader.h) and magnetometer bursts (core/io/movebank.h) are read by this one reader; a
// MovebankBurstKind says what differs (the attribute names, what a value may be). The pauses between bursts stay
// gaps (core/prep/duty_cycle.h).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/ranges.h"
#include "core/types.h"

namespace reckon {

/// What one kind of burst is called in an export and what its values may be.
struct MovebankBurstKind {
  const char* sensor_type;  ///< The rows' `sensor-type`: "acceleration", "magnetometer".
  const char* raw;          ///< The cell of values, e.g. "eobs:accelerations-raw".
  const char* axes;         ///< How the values are interleaved, e.g. "eobs:acceleration-axes" ("XYZ").
  const char* frequency;    ///< Samples per second per axis, Hz, e.g. "eobs:acceleration-sampling-frequency-per-axis".
  const char* stream;       ///< "accel", "mag": the description's section in messages and the notes' label.
  const char* burst_name;   ///< How messages and notes name one burst: "e-obs burst", "magnetometer burst".
  const char* value_name;   ///< How they name one value: "count", "value".
  const char* needs_axes;   ///< Why all three axes, for the message: "a burst of fewer axes gives no tilt".
  /// Values are whole numbers (e-obs's counts) rather than any decimal number.
  bool whole_values;
  ValueRange value_range;        ///< Where a value must lie.
  const char* value_range_text;  ///< How a message states it: "a whole count in [0, 4095] (12-bit)".
  /// The sensor's one-sample-per-row column ("" = none): where the header has it, a row that holds it but no burst
  /// stops the read, since an animal's rows are read in one layout.
  const char* per_row_column;
};

/// One burst's cell parsed: `values` in file order, interleaved as `axes` says.
struct MovebankBurst {
  std::array<int, 3> axis_of_column = {0, 1, 2};  ///< Sensor axis (0 = X, 1 = Y, 2 = Z) of each interleaved column.
  std::vector<double> values;
  std::size_t samples_per_axis() const { return values.size() / 3; }
};

/// Parses one cell; false with *error saying what is wrong (a token that is not a value of the kind, a count of
/// values that is not a multiple of the three axes, axes that are not X, Y and Z once each).
bool ParseMovebankBurst(std::string_view raw, std::string_view axes, const MovebankBurstKind& kind,
                        MovebankBurst* burst, std::string* error);

/// How one animal's bursts are read.
struct MovebankBurstOptions {
  /// The animal (individual-local-identifier, or tag-local-identifier where the export lacks it); "" = the file
  /// must hold one (a second is an InputError, as for the GPS).
  std::string individual;
  double gap_s = 5.0;                   ///< A step between samples longer than this is counted as a gap, s.
  std::vector<std::size_t> skip_lines;  ///< 1-based file lines to ignore (a known corrupt burst), counted.
  std::string conversion;               ///< What becomes of the values, for the read's note.
};

/// Reads the rows of `kind.sensor_type` (where the file has that column) of one animal: sample i of a burst
/// starting at t0 with frequency f is at t0 + i/f, its values as read, in the sensor's axes. Rows without values are
/// dropped and counted; a burst repeating the previous one's timestamp is dropped and counted. Throws InputError
/// naming file:line and what to do for a malformed cell, a missing or impossible frequency, a burst earlier than the
/// previous one or overlapping it, a row of the sensor's one-sample layout among the bursts, and a file without
/// bursts of the animal. The notes say how many bursts, of how many samples, at what rate.
Vec3Series ReadMovebankBursts(const std::string& path, const MovebankBurstKind& kind,
                              const MovebankBurstOptions& options, ReadReport* report);

}  // namespace reckon
