#include "core/track.h"

#include <algorithm>

#include "core/error.h"

namespace reckon {

TrackPoint InterpolateTrack(const std::vector<TrackPoint>& points, double t_s) {
  return InterpolateTrack(points, t_s, 0);
}

TrackPoint InterpolateTrack(const std::vector<TrackPoint>& points, double t_s, std::size_t first) {
  if (points.empty()) throw InputError("cannot interpolate an empty track: the method produced no positions");
  const auto begin = points.begin() + static_cast<std::ptrdiff_t>(std::min(first, points.size() - 1));
  if (t_s <= begin->t_s) return *begin;
  if (t_s >= points.back().t_s) return points.back();
  // First point strictly after t_s; its predecessor is at or before t_s.
  auto hi = std::upper_bound(begin, points.end(), t_s, [](double t, const TrackPoint& p) { return t < p.t_s; });
  auto lo = hi - 1;
  const double span = hi->t_s - lo->t_s;
  if (!(span > 0.0)) return *lo;
  const double f = (t_s - lo->t_s) / span;
  TrackPoint p;
  p.t_s = t_s;
  p.east_m = lo->east_m + f * (hi->east_m - lo->east_m);
  p.north_m = lo->north_m + f * (hi->north_m - lo->north_m);
  p.sigma_m = lo->sigma_m + f * (hi->sigma_m - lo->sigma_m);
  return p;
}

}  // namespace reckon
