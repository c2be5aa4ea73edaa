// Tracks in the formats the rest of the toolchain opens: GeoJSON (RFC 7946) for R (sf, move2), Python and QGIS,
// GPX 1.1 for GPS software and Google Earth, KML 2.2 for Google Earth, a Movebank CSV for Movebank and move2. Each names its animal, deployment and method,
// and is in WGS 84 longitude/latitude (EPSG:4326), the only coordinate system all three formats define. The CSV and
// netCDF layouts are in output_tables.h and netcdf_tables.h; docs/formats.md describes every one.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/local_frame.h"
#include "core/types.h"

namespace reckon {

/// The formats a track can be written in (`run --format`, `batch --format`).
enum class TrackFormat {
  kCsv,      ///< track.csv (output_tables.h)
  kNetcdf,   ///< track.nc (netcdf_tables.h)
  kGeoJson,  ///< track.geojson
  kGpx,      ///< track.gpx
  kKml,      ///< track.kml
  kMovebank, ///< track_movebank.csv: Movebank's attribute names, for Movebank import and move2::mt_read
};

/// "csv", "netcdf", "geojson", "gpx", "kml", "movebank".
std::string_view ToString(TrackFormat format);
/// The inverse of ToString; throws InputError naming `context` and the accepted words otherwise.
TrackFormat ParseTrackFormat(std::string_view word, const std::string& context);
/// The comma-separated list of a --format option ("csv,geojson"), in the order given, each format once. Throws
/// InputError on an unknown or repeated word or an empty list.
std::vector<TrackFormat> ParseTrackFormats(std::string_view list, const std::string& context);
/// The file a format is written to in a run's output folder: track.csv, track.nc, track.geojson, ...
std::string TrackFileName(TrackFormat format);

/// Whose track it is: every exported track carries these.
struct TrackLabel {
  std::string individual;  ///< The animal (the description's `individual`; the deployment id where none).
  std::string deployment;  ///< The deployment id.
  std::string method;      ///< gps, dr, dcdr or smoother.
};

/// A fix shown beside the track, with what the method made of it.
struct ExportFix {
  double t_s = kNaN;       ///< Unix time, seconds.
  double lat_deg = kNaN;   ///< WGS 84.
  double lon_deg = kNaN;
  double h_acc_m = kNaN;   ///< The module's horizontal accuracy estimate, metres; NaN where it gave none.
  std::string status;      ///< "used", "outlier" (flagged, kept) or "rejected" (left out by the method).
};

/// Writes the track (and the fixes) in one of the exchange formats (kGeoJson, kGpx, kKml) to `path`, atomically
/// (core/io/output.h). Positions are converted from the track's local frame to WGS 84 with `frame`, printed to
/// 1e-8 degrees (about a millimetre). Points whose position is not finite are left out of the line (a gap in DR is
/// not a place); times are ISO 8601 UTC. GeoJSON: a FeatureCollection of one LineString feature whose properties
/// hold the label, the times and each point's 1-σ (sigma_m) and 1-σ ellipse (sigma_major_m, sigma_minor_m,
/// ellipse_azimuth_deg; core/ellipse.h), null where unknown, then one Point feature per fix.
/// GPX: the fixes as waypoints, then one track of one segment. KML: a LineString placemark and a folder of fix
/// placemarks. Movebank: a CSV with Movebank's attribute names, one row per point: `timestamp` (yyyy-MM-dd
/// HH:mm:ss.SSS, UTC), `location-long`, `location-lat`, `individual-local-identifier`, `location-error-numerical`
/// (the point's 1-σ DRMS in metres, empty where unknown), `reckon:method`, `reckon:deployment`, and the 1-σ ellipse
/// in `reckon:sigma-major-m`, `reckon:sigma-minor-m`, `reckon:ellipse-azimuth-deg` (empty where unknown: Movebank's
/// dictionary has ellipse attributes only for Argos and ATLAS locations). Throws InputError for kCsv or kNetcdf (written by their own writers) and on any write failure.
void WriteTrackExport(const std::string& path, TrackFormat format, const Track& track, const LocalFrame& frame,
                      const TrackLabel& label, const std::vector<ExportFix>& fixes);

}  // namespace reckon
