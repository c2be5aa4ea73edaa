// Movebank layouts and their description keys (core/io/movebank.h).
#include "core/io/movebank.h"

#include <cmath>

#include "core/error.h"
#include "core/io/ranges.h"

namespace reckon {
GpsReadOptions MovebankGpsLayout(const std::string& individual) {
  GpsReadOptions o;
  o.time_columns = {"timestamp"};
  o.time_format = "%Y-%m-%d %H:%M:%S";
  o.lat_column = "location-lat";
  o.lon_column = "location-long";
  // Precedence (gps_quality.h): the e-obs receiver's own estimate in metres, then HDOP x uere_m.
  o.h_acc_column = "eobs:horizontal-accuracy-estimate";
  o.hdop_column = "gps:hdop";
  o.satellite_count_column = "gps:satellite-count";
  o.speed_column = "ground-speed";
  o.speed_acc_column = "";
  o.course_column = "heading";
  o.course_acc_column = "";
  o.require_named_columns = false;  // A Movebank export holds the attributes its study recorded.
  o.individual_column = "individual-local-identifier";
  o.individual_fallback_column = "tag-local-identifier";
  o.individual = individual;
  o.sensor_type_column = "sensor-type";
  o.sensor_type = "gps";
  return o;
}

std::string StreamLayout(const TomlSection& section, const std::string& path, const std::string& usual_file) {
  const std::string layout = section.String("layout").value_or("");
  if (layout.empty() || layout == "movebank") return layout;
  throw InputError(At(path, section.Line("layout"),
                      section.Key("layout") + " '" + ShownText(layout) + "' is not \"movebank\" (the only preset "
                      "layout); leave it out for reckon's " + usual_file + ", or declare the columns with format = "
                      "\"columns\""));
}

std::vector<std::string> MovebankGpsKeys() { return {"file", "layout", "skip_lines", "uere_m", "min_satellites"}; }

GpsReadOptions MovebankGpsOptions(const TomlSection& gps, const std::string& individual) {
  GpsReadOptions o = MovebankGpsLayout(individual);
  o.skip_lines = gps.Lines("skip_lines");
  o.uere_m = gps.Number("uere_m", kUereRange_m, "m").value_or(kNaN);
  const double min_satellites = gps.Number("min_satellites", kSatelliteCountRange, "satellites").value_or(0.0);
  if (min_satellites != std::floor(min_satellites)) {
    throw InputError(At(gps.file(), gps.Line("min_satellites"),
                        gps.Key("min_satellites") + " must be a whole number of satellites, e.g. 4"));
  }
  o.min_satellites = static_cast<int>(min_satellites);
  return o;  // Movebank's timestamps are UTC by definition: time_zone does not apply.
}

}  // namespace reckon
