// Tracks in GeoJSON, GPX and KML (core/io/track_export.h).
#include "core/io/track_export.h"

#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "core/choice.h"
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
std::string Degrees(double deg) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.8f", deg);
  return buf;
}

std::string Metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", m);
  return buf;
}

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

// A track point in WGS 84 (only points whose position is finite are kept).
struct GeoPoint {
  double t_s, lat_deg, lon_deg, sigma_m;
};

std::vector<GeoPoint> ToGeo(const Track& track, const LocalFrame& frame) {
  std::vector<GeoPoint> out;
  out.reserve(track.points.size());
  for (const TrackPoint& p : track.points) {
    if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m) || !std::isfinite(p.t_s)) continue;
    GeoPoint g{p.t_s, kNaN, kNaN, p.sigma_m};
    frame.Reverse(p.east_m, p.north_m, &g.lat_deg, &g.lon_deg);
    out.push_back(g);
  }
  return out;
}

std::string Title(const TrackLabel& label) {
  return label.individual + " / " + label.deployment + " / " + label.method;
}

void WriteGeoJson(BufferedText& out, const std::vector<GeoPoint>& points, const TrackLabel& label,
                  const std::vector<ExportFix>& fixes) {
  out << "{\"type\":\"FeatureCollection\",\"features\":[\n";
  out << "{\"type\":\"Feature\",\"properties\":{\"kind\":\"track\",\"individual\":" << JsonString(label.individual)
      << ",\"deployment\":" << JsonString(label.deployment) << ",\"method\":" << JsonString(label.method)
      << ",\"crs\":\"EPSG:4326\",\"generator\":" << JsonString(std::string("reckon ") + kVersion) << ",\"times\":[";
  for (std::size_t i = 0; i < points.size(); ++i) out << (i ? "," : "") << JsonString(FormatIso8601(points[i].t_s));
  out << "],\"sigma_m\":[";
  for (std::size_t i = 0; i < points.size(); ++i) {
    out << (i ? "," : "") << (std::isfinite(points[i].sigma_m) ? Metres(points[i].sigma_m) : "null");
  }
  out << "]},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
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

void WriteGpx(BufferedText& out, const std::vector<GeoPoint>& points, const TrackLabel& label,
              const std::vector<ExportFix>& fixes) {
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
  for (const GeoPoint& p : points) {
    out << "<trkpt lat=\"" << Degrees(p.lat_deg) << "\" lon=\"" << Degrees(p.lon_deg) << "\"><time>"
        << FormatIso8601(p.t_s) << "</time></trkpt>\n";
  }
  out << "</trkseg></trk>\n</gpx>\n";
}

void WriteKml(BufferedText& out, const std::vector<GeoPoint>& points, const TrackLabel& label,
              const std::vector<ExportFix>& fixes) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document><name>"
      << Xml(Title(label)) << "</name>\n<Placemark><name>" << Xml(label.method) << " track</name><ExtendedData>"
      << "<Data name=\"individual\"><value>" << Xml(label.individual) << "</value></Data>"
      << "<Data name=\"deployment\"><value>" << Xml(label.deployment) << "</value></Data>"
      << "<Data name=\"method\"><value>" << Xml(label.method) << "</value></Data></ExtendedData>";
  if (!points.empty()) {
    out << "<TimeSpan><begin>" << FormatIso8601(points.front().t_s) << "</begin><end>"
        << FormatIso8601(points.back().t_s) << "</end></TimeSpan>";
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

void WriteMovebank(BufferedText& out, const std::vector<GeoPoint>& points, const TrackLabel& label) {
  out << "timestamp,location-long,location-lat,individual-local-identifier,location-error-numerical,"
         "reckon:method,reckon:deployment\n";
  const std::string tail =
      "," + CsvField(label.method) + "," + CsvField(label.deployment) + "\n";
  const std::string who = CsvField(label.individual);
  for (const GeoPoint& p : points) {
    out << MovebankTime(p.t_s) << "," << Degrees(p.lon_deg) << "," << Degrees(p.lat_deg) << "," << who << ","
        << (std::isfinite(p.sigma_m) ? Metres(p.sigma_m) : "") << tail;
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
  const std::vector<GeoPoint> points = ToGeo(track, frame);
  AtomicFile file(path);
  BufferedText out(&file);
  if (format == TrackFormat::kGeoJson) WriteGeoJson(out, points, label, fixes);
  if (format == TrackFormat::kGpx) WriteGpx(out, points, label, fixes);
  if (format == TrackFormat::kKml) WriteKml(out, points, label, fixes);
  if (format == TrackFormat::kMovebank) WriteMovebank(out, points, label);
  out.Flush();
  file.Commit();
}

}  // namespace reckon
