#include "core/io/output_tables.h"

#include "core/ellipse.h"
#include "core/io/output.h"
#include "core/io/time_parse.h"

namespace reckon {

void WriteTrackCsv(const std::string& path, const Track& track, const LocalFrame& frame, unsigned threads) {
  AtomicFile file(path);
  CsvWriter csv(&file);
  csv.Header({"time", "t_s", "lat_deg", "lon_deg", "east_m", "north_m", "sigma_m", "sigma_major_m", "sigma_minor_m",
              "ellipse_azimuth_deg"});
  WriteRowsInParallel(&csv, &file, track.points.size(), threads, [&](std::size_t i, CsvWriter& row) {
    const TrackPoint& p = track.points[i];
    double lat, lon;
    frame.Reverse(p.east_m, p.north_m, &lat, &lon);
    char iso[kMaxIso8601Chars];
    row.Text(std::string_view(iso, FormatIso8601(p.t_s, iso))).Fixed(p.t_s, 3).Fixed(lat, 8).Fixed(lon, 8);
    row.Fixed(p.east_m, 3).Fixed(p.north_m, 3).Fixed(p.sigma_m, 3);
    const ErrorEllipse e = PointEllipse(track, i);  // All NaN (empty cells) for a method without one.
    row.Fixed(e.major_m, 3).Fixed(e.minor_m, 3).Fixed(e.azimuth_deg, 3);
    row.EndRow();
  });
  file.Commit();
}

void WriteEpochsCsv(const std::vector<Epoch>& epochs, AtomicFile* file, bool with_depth_rate, unsigned threads) {
  CsvWriter csv(file);
  std::vector<std::string_view> columns = {"time", "t_s", "dt_s", "vedba_g", "heading_deg", "stationary",
                                           "gps_speed_mps"};
  if (with_depth_rate) columns.push_back("depth_rate_mps");
  csv.Header(columns);
  WriteRowsInParallel(&csv, file, epochs.size(), threads, [&](std::size_t i, CsvWriter& row) {
    const Epoch& e = epochs[i];
    char iso[kMaxIso8601Chars];
    row.Text(std::string_view(iso, FormatIso8601(e.t_s, iso)))
        .Fixed(e.t_s, 3)
        .Fixed(e.dt_s, 3)
        .Fixed(e.vedba_g, 5)
        .Fixed(e.heading_rad * 180.0 / kPi, 3)
        .Int(e.stationary ? 1 : 0)
        .Fixed(e.gps_speed_mps, 4);
    if (with_depth_rate) row.Fixed(e.depth_rate_mps, 4);
    row.EndRow();
  });
}

}  // namespace reckon
