// Reading a phyphox export folder (docs/formats.md "phyphox"): the sensor files through the stream readers, and
// times made absolute through the START events of meta/time.csv.
#include <cmath>
#include <filesystem>
#include <utility>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/io/readers.h"

namespace reckon {
namespace {

// The START events of phyphox's meta/time.csv: (experiment time, Unix system time) pairs.
std::vector<std::pair<double, double>> ReadPhyphoxStarts(const std::string& path) {
  CsvReader csv(path);
  const std::size_t event = csv.RequireColumn("event");
  const std::size_t experiment = csv.RequireColumn("experiment time");
  const std::size_t system = csv.RequireColumn("system time");
  std::vector<std::pair<double, double>> starts;
  std::size_t previous_line = 0;
  while (csv.NextRow()) {
    if (csv.Field(event) != "START") continue;
    const double e = csv.Number(experiment), s = csv.Number(system);
    if (std::isnan(e) || std::isnan(s)) throw InputError(csv.Where("START event without its times"));
    if (!kTimeRange.Contains(e) || !kTimeRange.Contains(s)) {
      throw InputError(csv.Where("START times must lie in 1970-01-01 to 2099-12-31 (experiment time >= 0); "
                                 "the file is corrupt, export the experiment again"));
    }
    // A later START must come later in both clocks, and the system clock must have run at least as long as the
    // experiment (a pause only adds system time): otherwise the phone's clock was set back during the recording
    // and the absolute times would run backwards.
    if (!starts.empty() && (e < starts.back().first || s - starts.back().second < e - starts.back().first)) {
      throw InputError(csv.Where("this START's system time is earlier than the previous START's (line " +
                                 std::to_string(previous_line) + ") allows; the phone's clock was changed during "
                                 "the recording: remove meta/time.csv to use times since the start"));
    }
    starts.emplace_back(e, s);
    previous_line = csv.line();
  }
  if (starts.empty()) throw InputError(At(path, 0, "no START event; the recording's start time is unknown"));
  return starts;
}

// Experiment time to Unix time: the last START at or before t sets the offset.
double PhyphoxUnixTime(const std::vector<std::pair<double, double>>& starts, double t) {
  std::size_t k = 0;
  while (k + 1 < starts.size() && starts[k + 1].first <= t) ++k;
  return starts[k].second + (t - starts[k].first);
}

// A three-axis phyphox file's layout: "Time (s)" and the x, y, z columns, found among `candidates` (per axis, older
// phyphox's header first, newer second).
Vec3ReadOptions PhyphoxStream(const std::string& stream, const std::string& path,
                              const std::vector<std::vector<std::string>>& candidates, double gap_s) {
  const CsvReader csv(path);
  Vec3ReadOptions o;
  o.stream = stream;
  o.time_columns = {"Time (s)"};
  for (int i = 0; i < 3; ++i) o.value_columns[i] = csv.header()[csv.RequireAnyColumn(candidates[i])];
  o.gap_s = gap_s;
  return o;
}

}  // namespace

PhyphoxRecording ReadPhyphoxFolder(const std::string& folder, double gap_s, ReadReport* report) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(folder)) {
    throw InputError(At(folder, 0, "not a folder; a phyphox export is a folder holding Accelerometer.csv"));
  }
  const fs::path dir(folder);
  const std::string accel_path = (dir / "Accelerometer.csv").string();
  if (!fs::exists(accel_path)) {
    throw InputError(At(folder, 0, "no Accelerometer.csv: not a phyphox export, or the accelerometer was not "
                                   "recorded; export the experiment with the accelerometer"));
  }

  PhyphoxRecording rec;
  Vec3ReadOptions accel = PhyphoxStream("accel", accel_path, {{"X (m/s^2)", "Acceleration x (m/s^2)"},
                                                              {"Y (m/s^2)", "Acceleration y (m/s^2)"},
                                                              {"Z (m/s^2)", "Acceleration z (m/s^2)"}}, gap_s);
  accel.units = "m/s2";
  accel.units_key = "--accel-units (phyphox writes m/s², is this Linear Acceleration.csv renamed?)";
  rec.accel_g = ReadVec3Csv(accel_path, accel, report);

  const std::string mag_path = (dir / "Magnetometer.csv").string();
  if (fs::exists(mag_path)) {
    const Vec3ReadOptions mag = PhyphoxStream("mag", mag_path, {{"X (µT)", "Magnetic field x (µT)"},
                                                                {"Y (µT)", "Magnetic field y (µT)"},
                                                                {"Z (µT)", "Magnetic field z (µT)"}}, gap_s);
    rec.mag = ReadVec3Csv(mag_path, mag, report);
  } else {
    report->notes.push_back(folder + ": no Magnetometer.csv (no heading from this recording)");
  }

  const std::string location_path = (dir / "Location.csv").string();
  if (fs::exists(location_path)) {
    GpsReadOptions gps;
    gps.time_columns = {"Time (s)"};
    gps.lat_column = "Latitude (°)";
    gps.lon_column = "Longitude (°)";
    gps.h_acc_column = "Horizontal Accuracy (m)";
    gps.speed_column = "Velocity (m/s)";
    gps.speed_acc_column = "";
    gps.course_column = "Direction (°)";
    gps.course_acc_column = "";
    gps.require_named_columns = false;
    gps.negative_means_missing = true;
    rec.gps = ReadGpsCsv(location_path, gps, report);
  } else {
    report->notes.push_back(folder + ": no Location.csv (no GPS fixes)");
  }

  const std::string time_path = (dir / "meta" / "time.csv").string();
  if (fs::exists(time_path)) {
    const auto starts = ReadPhyphoxStarts(time_path);
    for (std::vector<double>* t : {&rec.accel_g.t_s, &rec.mag.t_s}) {
      for (double& v : *t) v = PhyphoxUnixTime(starts, v);
    }
    for (GpsFix& f : rec.gps) f.t_s = PhyphoxUnixTime(starts, f.t_s);
    // Each part was in range, but START time + experiment time can leave it: the readers' promise holds for the
    // sums too. The times are increasing, so each stream's last one is enough.
    const auto check_last = [&](double last) {
      if (!kTimeRange.Contains(last)) {
        throw InputError(At(time_path, 0, "START time plus experiment time gives " + std::to_string(last) +
                                              " s, outside the valid time range " + kTimeRange.Text() +
                                              " (Unix seconds); check the START rows' system times"));
      }
    };
    if (!rec.accel_g.t_s.empty()) check_last(rec.accel_g.t_s.back());
    if (!rec.mag.t_s.empty()) check_last(rec.mag.t_s.back());
    if (!rec.gps.empty()) check_last(rec.gps.back().t_s);
    rec.absolute_time = true;
    if (starts.size() > 1) {
      report->notes.push_back(time_path + ": " + std::to_string(starts.size()) +
                              " START events (paused recording); each START's system time sets the clock after it");
    }
  } else {
    report->notes.push_back(folder + ": no meta/time.csv, so times are seconds since the recording started "
                                     "(absolute start unknown; times start near 0)");
  }
  return rec;
}

}  // namespace reckon
