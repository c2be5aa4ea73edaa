// Tracks in GeoJSON, GPX and KML (core/io/track_export.h). The GeoJSON is read back with a JSON parser and its
// coordinates mapped into the local frame again (the independent check: LocalFrame::Forward against the Reverse the
// writer used); the XML formats are checked for their structure here and parsed by GDAL and Python's XML reader
// through the real binary in tests/apps/track_formats.cmake.
#include "core/io/track_export.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace reckon {
namespace {

// 1e-8 degrees printed: a round trip through the text is good to about a millimetre.
constexpr double kRoundTrip_m = 0.005;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/track_export_" + std::to_string(::getpid()) + "_" + name;
}

Track ThreePoints() {
  Track t;
  t.method = "smoother";
  t.points = {{1.7e9, 0.0, 0.0, 2.5}, {1.7e9 + 2, 10.0, 5.0, kNaN}, {1.7e9 + 4, kNaN, kNaN, kNaN},
              {1.7e9 + 6, 30.0, -20.0, 4.0}};
  // Ellipses: 2 × 1.5 m at 30° (2² + 1.5² = 2.5²), none where sigma_m is NaN, a line 4 m long east-west.
  t.ellipses = {{1.5f, 30.0f}, {}, {}, {0.0f, 90.0f}};
  return t;
}

TEST(TrackFormat, ParsesListsAndNamesWhatIsWrong) {
  const std::vector<TrackFormat> f = ParseTrackFormats("csv,geojson,kml", "--format");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0], TrackFormat::kCsv);
  EXPECT_EQ(f[1], TrackFormat::kGeoJson);
  EXPECT_EQ(f[2], TrackFormat::kKml);
  for (TrackFormat each : {TrackFormat::kCsv, TrackFormat::kNetcdf, TrackFormat::kGeoJson, TrackFormat::kGpx,
                           TrackFormat::kKml, TrackFormat::kMovebank}) {
    EXPECT_EQ(ParseTrackFormat(ToString(each), "x"), each);
  }
  try {
    ParseTrackFormats("csv,shp", "--format");
    FAIL() << "shp accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'shp'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("geojson"), std::string::npos);
  }
  EXPECT_THROW(ParseTrackFormats("gpx,gpx", "--format"), InputError);
  EXPECT_THROW(ParseTrackFormats("", "--format"), InputError);
  EXPECT_THROW(ParseTrackFormats("csv,", "--format"), InputError);
  EXPECT_EQ(TrackFileName(TrackFormat::kGeoJson), "track.geojson");
}

TEST(TrackExport, GeoJsonHoldsTheTrackItsLabelAndTheFixes) {
  const LocalFrame frame(51.76, -0.24);
  const Track track = ThreePoints();
  ExportFix fix;
  fix.t_s = 1.7e9 + 1;
  frame.Reverse(3.0, 4.0, &fix.lat_deg, &fix.lon_deg);
  fix.h_acc_m = 3.2;
  fix.status = "rejected";
  const std::string path = TempPath("a.geojson");
  WriteTrackExport(path, TrackFormat::kGeoJson, track, frame, {"dog \"7\"", "d07-t1", "smoother"}, {fix});
  const nlohmann::json j = nlohmann::json::parse(ReadAll(path));
  std::remove(path.c_str());
  EXPECT_EQ(j["type"], "FeatureCollection");
  ASSERT_EQ(j["features"].size(), 2u);
  const nlohmann::json& line = j["features"][0];
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  EXPECT_EQ(line["properties"]["individual"], "dog \"7\"");  // Escaped on the way out, intact on the way in.
  EXPECT_EQ(line["properties"]["deployment"], "d07-t1");
  EXPECT_EQ(line["properties"]["method"], "smoother");
  // The point without a position is left out; the others come back where they were.
  const nlohmann::json& coords = line["geometry"]["coordinates"];
  ASSERT_EQ(coords.size(), 3u);
  const int kept[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    const TrackPoint& p = track.points[kept[i]];
    double e = 0, n = 0;
    frame.Forward(coords[i][1].get<double>(), coords[i][0].get<double>(), &e, &n);  // [lon, lat] (RFC 7946)
    EXPECT_NEAR(e, p.east_m, kRoundTrip_m) << i;
    EXPECT_NEAR(n, p.north_m, kRoundTrip_m) << i;
  }
  EXPECT_EQ(line["properties"]["times"].size(), 3u);
  EXPECT_EQ(line["properties"]["times"][1], "2023-11-14T22:13:22.000Z");
  EXPECT_DOUBLE_EQ(line["properties"]["sigma_m"][0].get<double>(), 2.5);
  EXPECT_TRUE(line["properties"]["sigma_m"][1].is_null());
  // The ellipse, per vertex: the third vertex is the track's fourth point (the third has no position).
  const nlohmann::json& props = line["properties"];
  EXPECT_DOUBLE_EQ(props["sigma_major_m"][0].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(props["sigma_minor_m"][0].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(props["ellipse_azimuth_deg"][0].get<double>(), 30.0);
  for (const char* key : {"sigma_major_m", "sigma_minor_m", "ellipse_azimuth_deg"}) {
    ASSERT_EQ(props[key].size(), 3u) << key;
    EXPECT_TRUE(props[key][1].is_null()) << key;
  }
  EXPECT_DOUBLE_EQ(props["sigma_major_m"][2].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(props["ellipse_azimuth_deg"][2].get<double>(), 90.0);
  const nlohmann::json& point = j["features"][1];
  EXPECT_EQ(point["geometry"]["type"], "Point");
  EXPECT_EQ(point["properties"]["status"], "rejected");
  EXPECT_DOUBLE_EQ(point["properties"]["h_acc_m"].get<double>(), 3.2);
}

TEST(TrackExport, GpxAndKmlEscapeTheLabelAndListEveryPoint) {
  const LocalFrame frame(-43.5, 172.6);
  const Track track = ThreePoints();
  for (TrackFormat format : {TrackFormat::kGpx, TrackFormat::kKml}) {
    const std::string path = TempPath(std::string("b.") + std::string(ToString(format)));
    WriteTrackExport(path, format, track, frame, {"a<b>&c", "d1", "dcdr"}, {});
    const std::string text = ReadAll(path);
    std::remove(path.c_str());
    EXPECT_NE(text.find("a&lt;b&gt;&amp;c"), std::string::npos) << ToString(format);
    EXPECT_EQ(text.find("a<b>"), std::string::npos) << ToString(format);
    double lat = 0, lon = 0;
    frame.Reverse(30.0, -20.0, &lat, &lon);
    char last[64];
    if (format == TrackFormat::kGpx) {
      std::snprintf(last, sizeof last, "<trkpt lat=\"%.8f\" lon=\"%.8f\">", lat, lon);
      std::size_t count = 0;
      for (std::size_t at = text.find("<trkpt"); at != std::string::npos; at = text.find("<trkpt", at + 1)) ++count;
      EXPECT_EQ(count, 3u);
    } else {
      std::snprintf(last, sizeof last, "%.8f,%.8f\n", lon, lat);  // KML: longitude first.
    }
    EXPECT_NE(text.find(last), std::string::npos) << ToString(format) << ": " << last;
  }
}

TEST(TrackExport, MovebankCsvHasMovebanksNamesAndTime) {
  const LocalFrame frame(51.76, -0.24);
  const std::string path = TempPath("m.csv");
  WriteTrackExport(path, TrackFormat::kMovebank, ThreePoints(), frame, {"Rex, the dog", "d1-t1", "smoother"}, {});
  std::ifstream in(path);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  std::remove(path.c_str());
  EXPECT_EQ(header,
            "timestamp,location-long,location-lat,individual-local-identifier,location-error-numerical,"
            "reckon:method,reckon:deployment,reckon:sigma-major-m,reckon:sigma-minor-m,reckon:ellipse-azimuth-deg");
  double lat = 0, lon = 0;
  frame.Reverse(0.0, 0.0, &lat, &lon);
  char expect[160];
  std::snprintf(expect, sizeof expect,
                "2023-11-14 22:13:20.000,%.8f,%.8f,\"Rex, the dog\",2.500,smoother,d1-t1,2.000,1.500,30.000", lon, lat);
  EXPECT_EQ(first, expect);
  EXPECT_NE(second.find(",\"Rex, the dog\",,smoother,d1-t1,,,"), std::string::npos) << second;  // No σ: empty.
}

TEST(TrackExport, CsvAndNetcdfAreNotItsToWrite) {
  const LocalFrame frame(0, 0);
  EXPECT_THROW(WriteTrackExport(TempPath("c"), TrackFormat::kCsv, ThreePoints(), frame, {}, {}), InputError);
  EXPECT_THROW(WriteTrackExport(TempPath("c"), TrackFormat::kNetcdf, ThreePoints(), frame, {}, {}), InputError);
}

}  // namespace
}  // namespace reckon
