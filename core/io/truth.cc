#include "core/io/truth.h"

#include <cmath>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/io/time_parse.h"

namespace reckon {

std::vector<TrackPoint> ReadTruePath(const std::string& path, const LocalFrame& frame) {
  CsvReader csv(path);
  const std::size_t time_col = csv.RequireColumn("time");
  const std::size_t lat_col = csv.RequireColumn("lat_deg");
  const std::size_t lon_col = csv.RequireColumn("lon_deg");
  TimeColumnParser times;
  std::vector<TrackPoint> points;
  while (csv.NextRow()) {
    const double t = times.Parse(csv.Field(time_col), path, csv.line());
    const double lat = csv.Number(lat_col);
    const double lon = csv.Number(lon_col);
    if (!std::isfinite(t) || !std::isfinite(lat) || !std::isfinite(lon)) {
      throw InputError(csv.Where("the true path has a missing value; regenerate it with `reckon simulate`"));
    }
    if (!kLatitudeRange.Contains(lat) || !kLongitudeRange.Contains(lon)) {
      throw InputError(csv.Where("latitude " + ShownText(csv.Field(lat_col)) + ", longitude " +
                                 ShownText(csv.Field(lon_col)) +
                                 " is outside [-90, 90] x [-180, 180] degrees; regenerate it with `reckon simulate`"));
    }
    if (!points.empty() && t <= points.back().t_s) {
      throw InputError(csv.Where("time does not increase; the true path must be sorted by time"));
    }
    TrackPoint p;
    p.t_s = t;
    frame.Forward(lat, lon, &p.east_m, &p.north_m);
    points.push_back(p);
  }
  if (points.empty()) throw InputError(At(path, 0, "the true path has no rows"));
  return points;
}

}  // namespace reckon
