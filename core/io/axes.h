// Sensor-to-collar axis mapping: a signed permutation declared per deployment (docs/formats.md "The collar frame"),
// so that no stage assumes one tag's axes.
#pragma once

#include <array>
#include <string>

#include "core/types.h"

namespace reckon {

/// Collar axis i (0 = x forward, 1 = y right, 2 = z down) = sign[i] · sensor axis source[i].
struct AxisMapping {
  std::array<int, 3> source = {0, 1, 2};  ///< Sensor axis index (0 = x, 1 = y, 2 = z) for each collar axis.
  std::array<int, 3> sign = {1, 1, 1};    ///< +1 or −1 for each collar axis.

  bool IsIdentity() const { return source == std::array<int, 3>{0, 1, 2} && sign == std::array<int, 3>{1, 1, 1}; }
  bool operator==(const AxisMapping& o) const { return source == o.source && sign == o.sign; }
};

/// Parses "+y,+x,-z" (three comma-separated signed axis names; the sign may be left out for +; blanks allowed;
/// X/Y/Z in any case). A TOML array ["+y","+x","-z"] is passed joined with commas. Throws InputError prefixed by
/// `where` (e.g. "dog.toml: [accel] axes") when the spec is not a signed permutation of x, y, z.
AxisMapping ParseAxisMapping(const std::string& spec, const std::string& where);

/// The spec form of a mapping, "+y,+x,-z".
std::string ToString(const AxisMapping& mapping);

/// A sensor-frame vector in the collar frame.
Vec3 ApplyAxisMapping(const AxisMapping& mapping, const Vec3& sensor);

/// Maps a whole stream in place (the identity costs nothing).
void ApplyAxisMapping(const AxisMapping& mapping, Vec3Series* series);

}  // namespace reckon
