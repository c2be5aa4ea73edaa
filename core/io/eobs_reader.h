// e-obs burst accelerations from a Movebank export (docs/formats.md, "e-obs bursts"). An e-obs tag records the
// accelerometer in bursts and Movebank keeps each burst as one row: `timestamp` (the burst's first sample),
// `eobs:acceleration-axes` (e.g. "XYZ"), `eobs:acceleration-sampling-frequency-per-axis` (Hz) and
// `eobs:accelerations-raw`, the burst's raw counts separated by spaces, interleaved by axis ("X Y Z X Y Z ...").
// Each burst becomes timed samples in g (the reading is core/io/movebank_bursts.h's, shared with the magnetometer's
// bursts); the pauses between bursts stay gaps (core/prep/duty_cycle.h).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/io/movebank_bursts.h"
#include "core/types.h"

namespace reckon {

/// The most a raw e-obs count can be: the tag's converter gives 12 bits, 0 to 4095.
inline constexpr int kEobsMaxCount = 4095;

/// How one tag's bursts are read and converted. a_g = (raw − zero_count) · slope_g_per_count per sensor axis: both
/// belong to the tag (e-obs's documentation of each tag gives them) and have no default.
struct EobsReadOptions {
  /// The animal (individual-local-identifier, or tag-local-identifier where the export lacks it); "" = the file
  /// must hold one (a second is an InputError, as for the GPS).
  std::string individual;
  std::array<double, 3> zero_count = {kNaN, kNaN, kNaN};         ///< Per sensor axis X, Y, Z: the count at 0 g.
  std::array<double, 3> slope_g_per_count = {kNaN, kNaN, kNaN};  ///< Per sensor axis X, Y, Z: g per count.
  double gap_s = 5.0;                     ///< A step between samples longer than this is counted as a gap, s.
  std::vector<std::size_t> skip_lines;    ///< 1-based file lines to ignore (a known corrupt burst), counted.

  /// zero_count in [0, 4095] and slope_g_per_count in (0, 0.1] g per count on every axis, gap_s > 0.
  bool IsValid(std::string* error) const;
};

/// The e-obs accelerations as a kind of Movebank burst (core/io/movebank_bursts.h): whole 12-bit counts under the
/// Attribute Dictionary's eobs: names.
extern const MovebankBurstKind kEobsAccelerationBursts;

/// Reads the acceleration rows (`sensor-type` "acceleration", where the file has that column) of one animal:
/// sample i of a burst starting at t0 with frequency f is at t0 + i/f, in the sensor's axes, in g. Rows without
/// raw counts are dropped and counted; a burst repeating the previous one's timestamp is dropped and counted.
/// Throws InputError naming file:line and what to do for a malformed cell, a missing frequency or axes, a burst
/// earlier than the previous one or overlapping it, a conversion that does not give about 1 g at the median (the
/// zero point or slope is wrong), and a file without bursts of the animal.
Vec3Series ReadEobsAccelerations(const std::string& path, const EobsReadOptions& options, ReadReport* report);

}  // namespace reckon
