// Movebank layouts and their description keys (core/io/movebank.h).
#include "core/io/movebank.h"

#include <array>
#include <cmath>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/io/row_filters.h"

namespace reckon {
namespace {

// The Attribute Dictionary's magnetometer attributes, as an export's header names them.
constexpr const char* kMagRawX = "mag:magnetic-field-raw-x";
constexpr const char* kMagRawY = "mag:magnetic-field-raw-y";
constexpr const char* kMagRawZ = "mag:magnetic-field-raw-z";
constexpr const char* kMagBursts = "mag:magnetic-fields-raw";

// The magnetometer's bursts, laid out as e-obs's accelerations (core/io/movebank_bursts.h) under the dictionary's
// mag: names; the values are raw, in the tag's own units, so any number in the field's valid range is taken.
constexpr MovebankBurstKind kMagnetometerBursts{
    "magnetometer", kMagBursts, "mag:magnetic-field-axes", "mag:magnetic-field-sampling-frequency-per-axis", "mag",
    "magnetometer burst", "value", "a burst of fewer axes gives no heading", /*whole_values=*/false, kMagneticRange,
    "a number in the magnetic field's valid range [-1e7, 1e7]", /*per_row_column=*/kMagRawX};

// One number for every axis, or one per sensor axis X, Y, Z; NaN where the key is absent.
std::array<double, 3> PerAxis(const TomlSection& section, const char* key) {
  const toml::node* node = section.Get(key);
  if (node == nullptr) return {kNaN, kNaN, kNaN};
  if (node->is_number()) {
    const double v = *node->value<double>();
    return {v, v, v};
  }
  const toml::array* list = node->as_array();
  if (list == nullptr || list->size() != 3) section.TypeError(*node, key, "a number or an array of three numbers");
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(*list)[k].is_number()) section.TypeError((*list)[k], key, "a number or an array of three numbers");
    out[k] = *(*list)[k].value<double>();
  }
  return out;
}

}  // namespace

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

std::vector<std::string> MovebankAccelKeys() {
  return {"file", "layout", "axes", "skip_lines", "zero_count", "slope_g_per_count"};
}

EobsReadOptions MovebankAccelOptions(const TomlSection& accel, const std::string& individual, double gap_s,
                                     const std::string& accel_units) {
  const std::string& path = accel.file();
  if (!accel_units.empty()) {
    throw InputError("--accel-units " + accel_units + ": " + path + " reads e-obs bursts ([accel] layout = "
                     "\"movebank\"), whose raw counts become g through slope_g_per_count; drop the option");
  }
  EobsReadOptions o;
  o.individual = individual;
  o.gap_s = gap_s;
  o.skip_lines = accel.Lines("skip_lines");
  o.zero_count = PerAxis(accel, "zero_count");
  o.slope_g_per_count = PerAxis(accel, "slope_g_per_count");
  for (const char* key : {"zero_count", "slope_g_per_count"}) {
    if (accel.Get(key) == nullptr) {
      // No universal constant: each e-obs tag's converter has its own zero point and slope.
      throw InputError(At(path, accel.Line("layout"),
                          "[accel] layout = \"movebank\" reads e-obs raw counts, which become g as (raw - "
                          "zero_count) x slope_g_per_count with the tag's own calibration: add [accel] " +
                              std::string(key) + " = ... (one number, or [X, Y, Z]) from e-obs's documentation "
                              "of the tag (docs/formats.md, \"e-obs bursts\")"));
    }
  }
  std::string error;
  if (!o.IsValid(&error)) {
    const char* key = error.rfind("zero_count", 0) == 0 ? "zero_count" : "slope_g_per_count";
    throw InputError(At(path, accel.Line(key), "[accel] " + error));
  }
  return o;
}

std::vector<std::string> MovebankMagKeys() { return {"file", "layout", "axes", "calibration", "skip_lines"}; }

Vec3ReadOptions MovebankMagOptions(const TomlSection& mag, const std::string& individual, double gap_s) {
  Vec3ReadOptions o;
  o.stream = "mag";
  o.time_columns = {"timestamp"};
  o.time_format = "%Y-%m-%d %H:%M:%S";  // Movebank's timestamps are UTC: time_zone does not apply.
  o.value_columns = {kMagRawX, kMagRawY, kMagRawZ};
  o.gap_s = gap_s;
  o.skip_lines = mag.Lines("skip_lines");
  o.filters = {{"sensor-type", "magnetometer", "sensor", "the file's sensor-type column (Movebank writes "
                                                          "magnetometer for its rows)", ""},
               {"individual-local-identifier", individual, "animal",
                "individual = \"...\" in the description (one description per animal)", "tag-local-identifier"}};
  return o;
}

bool HoldsMagnetometerBursts(const std::string& path, const Vec3ReadOptions& options) {
  CsvReader csv(path);
  const int bursts = csv.FindColumn(kMagBursts);
  if (bursts < 0) return false;
  RowFilters filters(csv, options.filters);
  while (csv.NextRow()) {
    if (filters.Keep(csv) && !IsMissingField(csv.Field(static_cast<std::size_t>(bursts)))) return true;
  }
  return false;
}

Vec3Series ReadMagnetometerBursts(const std::string& path, const MovebankBurstOptions& options, ReadReport* report) {
  MovebankBurstOptions o = options;
  o.conversion = "raw values kept in the tag's own units (the calibration scales them)";
  return ReadMovebankBursts(path, kMagnetometerBursts, o, report);
}

}  // namespace reckon
