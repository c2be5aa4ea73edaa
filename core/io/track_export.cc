// Tracks in GeoJSON, GPX and KML (core/io/track_export.h).
#include "core/io/track_export.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "core/choice.h"
#include "core/ellipse.h"
#include "core/error.h"
#include "core/io/output.h"
#include "core/io/time_parse.h"
#include "core/version.h"

namespace reckon {

namespace {

constexpr std::initializer_list<TrackFormat> kAllFormats = {TrackFormat::kCsv, TrackFormat::kNetcdf,
                                                            TrackFormat::kGeoJson, TrackFormat::kGpx,
                                                            TrackFormat::kKml, TrackFormat::kMovebank};

// Text into an AtomicFile through a buffer of about a megabyte: a year's track is millions of points, and one string
// of it all would double the memory the track itself takes.
class BufferedText {
 public:
  explicit BufferedText(AtomicFile* file) : file_(file) { buffer_.reserve(kChunk + 4096); }
  BufferedText& operator<<(std::string_view s) {
    buffer_.append(s);
    if (buffer_.size() >= kChunk) Flush();
    return *this;
  }
  void Flush() {
    file_->Write(buffer_);
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kChunk = 1 << 20;
  AtomicFile* file_;
  std::string buffer_;
};

// Degrees to 1e-8 (about a millimetre on the ground).
std::string Degrees(double deg) { return FixedText(deg, 8); }

std::string Metres(double m) { return FixedText(m, 3); }

// A JSON string literal (quotes and escapes included).
std::string JsonString(const std::string& s) { return nlohmann::json(s).dump(); }

// Text for XML element content and attribute values.
std::string Xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// A track point in WGS 84 (only points whose position is finite are kept). The rest of the point (time, 1-σ,
// ellipse) is read from the track by index rather than copied: this list lives beside a year's track.
struct GeoPoint {
  std::size_t index;  // Into track.points (and track.ellipses).
  double lat_deg, lon_deg;
};

std::vector<GeoPoint> ToGeo(const Track& track, const LocalFrame& frame) {
  std::vector<GeoPoint> out;
  out.reserve(track.points.size());
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m) || !std::isfinite(p.t_s)) continue;
    GeoPoint g{i, kNaN, kNaN};
    frame.Reverse(p.east_m, p.north_m, &g.lat_deg, &g.lon_deg);
    out.push_back(g);
  }
  return out;
}

// A value in metres or degrees to 1e-3 (a millimetre, a thousandth of a degree), or `missing` where it is not finite.
std::string ThreeDecimalsOr(double v, const char* missing) { return std::isfinite(v) ? Metres(v) : missing; }

// The points' track, with their times and 1-σ ellipses, as the writers read it.
struct GeoTrack {
  const Track& track;
  std::vector<GeoPoint> points;
  double t_s(std::size_t k) const { return track.points[points[k].index].t_s; }
  double sigma_m(std::size_t k) const { return track.points[points[k].index].sigma_m; }
  ErrorEllipse ellipse(std::size_t k) const { return PointEllipse(track, points[k].index); }
};

// One per-vertex property of the GeoJSON line: ,"name":[v0,v1,...] with null where a value is unknown.
template <typename Value>
void JsonColumn(BufferedText& out, const char* name, std::size_t n, Value value) {
  out << ",\"" << name << "\":[";
  for (std::size_t k = 0; k < n; ++k) out << (k ? "," : "") << ThreeDecimalsOr(value(k), "null");
  out << "]";
}

std::string Title(const TrackLabel& label) {
  return label.individual + " / " + label.deployment + " / " + label.method;
}

void WriteGeoJson(BufferedText& out, const GeoTrack& geo, const TrackLabel& label,
                  const std::vector<ExportFix>& fixes) {
  const std::vector<GeoPoint>& points = geo.points;
  out << "{\"type\":\"FeatureCollection\",\"features\":[\n";
  out << "{\"type\":\"Feature\",\"properties\":{\"kind\":\"track\",\"individual\":" << JsonString(label.individual)
      << ",\"deployment\":" << JsonString(label.deployment) << ",\"method\":" << JsonString(label.method)
      << ",\"crs\":\"EPSG:4326\",\"generator\":" << JsonString(std::string("reckon ") + kVersion) << ",\"times\":[";
  for (std::size_t i = 0; i < points.size(); ++i) out << (i ? "," : "") << JsonString(FormatIso8601(geo.t_s(i)));
  out << "]";
  const std::size_t n = points.size();
  JsonColumn(out, "sigma_m", n, [&](std::size_t k) { return geo.sigma_m(k); });
  // The ellipse is computed once per column rather than stored: three short passes over the track cost less than
  // a second copy of it.
  JsonColumn(out, "sigma_major_m", n, [&](std::size_t k) { return geo.ellipse(k).major_m; });
  JsonColumn(out, "sigma_minor_m", n, [&](std::size_t k) { return geo.ellipse(k).minor_m; });
  JsonColumn(out, "ellipse_azimuth_deg", n, [&](std::size_t k) { return geo.ellipse(k).azimuth_deg; });
  out << "},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
  for (std::size_t i = 0; i < points.size(); ++i) {
    out << (i ? "," : "") << "[" << Degrees(points[i].lon_deg) << "," << Degrees(points[i].lat_deg) << "]";
  }
  out << "]}}";
  for (const ExportFix& f : fixes) {
    out << ",\n{\"type\":\"Feature\",\"properties\":{\"kind\":\"fix\",\"individual\":" << JsonString(label.individual)
        << ",\"time\":" << JsonString(FormatIso8601(f.t_s)) << ",\"status\":" << JsonString(f.status)
        << ",\"h_acc_m\":" << (std::isfinite(f.h_acc_m) ? Metres(f.h_acc_m) : "null")
        << "},\"geometry\":{\"type\":\"Point\",\"coordinates\":[" << Degrees(f.lon_deg) << "," << Degrees(f.lat_deg)
        << "]}}";
  }
  out << "\n]}\n";
}

void WriteGpx(BufferedText& out, const GeoTrack& geo, const TrackLabel& label, const std::vector<ExportFix>& fixes) {
  const std::vector<GeoPoint>& points = geo.points;
  // GPX 1.1 orders a file's parts: metadata, waypoints, routes, tracks.
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<gpx version=\"1.1\" creator=\"reckon " << kVersion << "\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
      << "<metadata><name>" << Xml(Title(label)) << "</name></metadata>\n";
  for (const ExportFix& f : fixes) {
    out << "<wpt lat=\"" << Degrees(f.lat_deg) << "\" lon=\"" << Degrees(f.lon_deg) << "\"><time>"
        << FormatIso8601(f.t_s) << "</time><name>fix " << Xml(f.status) << "</name><type>" << Xml(f.status)
        << "</type></wpt>\n";
  }
  out << "<trk><name>" << Xml(Title(label)) << "</name><type>" << Xml(label.method) << "</type><trkseg>\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    out << "<trkpt lat=\"" << Degrees(points[k].lat_deg) << "\" lon=\"" << Degrees(points[k].lon_deg) << "\"><time>"
        << FormatIso8601(geo.t_s(k)) << "</time></trkpt>\n";
  }
  out << "</trkseg></trk>\n</gpx>\n";
}

void WriteKml(BufferedText& out, const GeoTrack& geo, const TrackLabel& label, const std::vector<ExportFix>& fixes) {
  const std::vector<GeoPoint>& points = geo.points;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document><name>"
      << Xml(Title(label)) << "</name>\n<Placemark><name>" << Xml(label.method) << " track</name><ExtendedData>"
      << "<Data name=\"individual\"><value>" << Xml(label.individual) << "</value></Data>"
      << "<Data name=\"deployment\"><value>" << Xml(label.deployment) << "</value></Data>"
      << "<Data name=\"method\"><value>" << Xml(label.method) << "</value></Data></ExtendedData>";
  if (!points.empty()) {
    out << "<TimeSpan><begin>" << FormatIso8601(geo.t_s(0)) << "</begin><end>"
        << FormatIso8601(geo.t_s(points.size() - 1)) << "</end></TimeSpan>";
  }
  out << "<LineString><tessellate>1</tessellate><coordinates>\n";
  for (const GeoPoint& p : points) out << Degrees(p.lon_deg) << "," << Degrees(p.lat_deg) << "\n";
  out << "</coordinates></LineString></Placemark>\n<Folder><name>fixes</name>\n";
  for (const ExportFix& f : fixes) {
    out << "<Placemark><name>fix " << Xml(f.status) << "</name><TimeStamp><when>" << FormatIso8601(f.t_s)
        << "</when></TimeStamp><Point><coordinates>" << Degrees(f.lon_deg) << "," << Degrees(f.lat_deg)
        << "</coordinates></Point></Placemark>\n";
  }
  out << "</Folder>\n</Document>\n</kml>\n";
}

// Movebank's timestamp: "2023-11-16 09:00:00.000" (UTC, a space between date and time, milliseconds).
std::string MovebankTime(double t_s) {
  std::string iso = FormatIso8601(t_s);  // 2023-11-16T09:00:00.000Z
  if (iso.size() > 11 && iso[10] == 'T') iso[10] = ' ';
  if (!iso.empty() && iso.back() == 'Z') iso.pop_back();
  return iso;
}

// A CSV field: quoted (with doubled quotes) where it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Movebank's dictionary has error-ellipse attributes only for particular systems (argos:semi-major, -minor and
// orientation for an Argos Kalman-filter location, atlas:varx/vary/varxy for ATLAS), none for a location in
// general: the DRMS stays location-error-numerical and the ellipse goes into reckon's own columns beside it
// (docs/formats.md).
void WriteMovebank(BufferedText& out, const GeoTrack& geo, const TrackLabel& label) {
  out << "timestamp,location-long,location-lat,individual-local-identifier,location-error-numerical,"
         "reckon:method,reckon:deployment,reckon:sigma-major-m,reckon:sigma-minor-m,reckon:ellipse-azimuth-deg\n";
  const std::string label_cells = "," + CsvField(label.method) + "," + CsvField(label.deployment) + ",";
  const std::string who = CsvField(label.individual);
  for (std::size_t k = 0; k < geo.points.size(); ++k) {
    const GeoPoint& p = geo.points[k];
    const ErrorEllipse e = geo.ellipse(k);
    out << MovebankTime(geo.t_s(k)) << "," << Degrees(p.lon_deg) << "," << Degrees(p.lat_deg) << "," << who << ","
        << ThreeDecimalsOr(geo.sigma_m(k), "") << label_cells << ThreeDecimalsOr(e.major_m, "") << ","
        << ThreeDecimalsOr(e.minor_m, "") << "," << ThreeDecimalsOr(e.azimuth_deg, "") << "\n";
  }
}

}  // namespace

std::string_view ToString(TrackFormat format) {
  switch (format) {
    case TrackFormat::kCsv: return "csv";
    case TrackFormat::kNetcdf: return "netcdf";
    case TrackFormat::kGeoJson: return "geojson";
    case TrackFormat::kGpx: return "gpx";
    case TrackFormat::kKml: return "kml";
    case TrackFormat::kMovebank: return "movebank";
  }
  return "?";
}

TrackFormat ParseTrackFormat(std::string_view word, const std::string& context) {
  TrackFormat f = TrackFormat::kCsv;
  if (!ParseChoice(std::string(word), kAllFormats, &f)) {
    throw InputError(context + ": unknown track format '" + std::string(word) +
                     "': use csv, netcdf, geojson, gpx, kml or movebank (several separated by commas)");
  }
  return f;
}

std::vector<TrackFormat> ParseTrackFormats(std::string_view list, const std::string& context) {
  std::vector<TrackFormat> out;
  std::set<TrackFormat> seen;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string_view word = list.substr(start, comma == std::string_view::npos ? list.npos : comma - start);
    const TrackFormat f = ParseTrackFormat(word, context);
    if (!seen.insert(f).second) {
      throw InputError(context + ": track format '" + std::string(word) + "' is given twice: name each once");
    }
    out.push_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string TrackFileName(TrackFormat format) {
  switch (format) {
    case TrackFormat::kCsv: return "track.csv";
    case TrackFormat::kNetcdf: return "track.nc";
    case TrackFormat::kGeoJson: return "track.geojson";
    case TrackFormat::kGpx: return "track.gpx";
    case TrackFormat::kKml: return "track.kml";
    case TrackFormat::kMovebank: return "track_movebank.csv";
  }
  return "track";
}

void WriteTrackExport(const std::string& path, TrackFormat format, const Track& track, const LocalFrame& frame,
                      const TrackLabel& label, const std::vector<ExportFix>& fixes) {
  if (format == TrackFormat::kCsv || format == TrackFormat::kNetcdf) {
    throw InputError(path + ": " + std::string(ToString(format)) +
                     " tracks are written by WriteTrackCsv / the netCDF writer, not WriteTrackExport");
  }
  const GeoTrack geo{track, ToGeo(track, frame)};
  AtomicFile file(path);
  BufferedText out(&file);
  if (format == TrackFormat::kGeoJson) WriteGeoJson(out, geo, label, fixes);
  if (format == TrackFormat::kGpx) WriteGpx(out, geo, label, fixes);
  if (format == TrackFormat::kKml) WriteKml(out, geo, label, fixes);
  if (format == TrackFormat::kMovebank) WriteMovebank(out, geo, label);
  out.Flush();
  file.Commit();
}

}  // namespace reckon
