// The simulator's true path (truth.csv, docs/formats.md) read into the deployment's local frame, so that every
// figure can also be scored against the truth rather than against the noisy 1 Hz GPS.
#pragma once

#include <string>
#include <vector>

#include "core/local_frame.h"
#include "core/types.h"

namespace reckon {

/// Reads truth.csv (columns time, lat_deg, lon_deg; others ignored) and returns its points in `frame`'s east/north
/// metres (sigma_m NaN). The simulator's own east/north columns are not used: their origin is not the first good
/// fix. Throws InputError naming file:line for a missing column, an unparsable or missing value, or time that does
/// not increase.
std::vector<TrackPoint> ReadTruePath(const std::string& path, const LocalFrame& frame);

}  // namespace reckon
