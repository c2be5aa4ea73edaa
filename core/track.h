// Track interpolation: the one way every method and the evaluator read a track between its points.
#pragma once

#include <cstddef>
#include <vector>

#include "core/types.h"

namespace reckon {

/// Position of a track at time t_s, linear in time between its neighbouring points (a track's points are
/// straight-line steps, so this is exact for GPS alone and for dead reckoning). Outside the track's time span the
/// nearest end point is held (no extrapolation). sigma_m is interpolated the same way. Points must be in
/// non-decreasing time order. Throws InputError for an empty track.
TrackPoint InterpolateTrack(const std::vector<TrackPoint>& points, double t_s);

/// The same over points[first, end): equal to the above wherever first == 0 or points[first].t_s < t_s, and it
/// reads no point before `first` (a caller that gives the points before it back to the system, DCDR, relies on it).
TrackPoint InterpolateTrack(const std::vector<TrackPoint>& points, double t_s, std::size_t first);

}  // namespace reckon
