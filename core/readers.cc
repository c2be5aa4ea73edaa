// The stream readers. All of them go through ReadTable(), which applies the row rules of readers.h once, so that
// every stream and every format is handled the same way.
#include "core/readers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/csv.h"
#include "core/error.h"
#include "core/time_parse.h"

namespace reckon {
namespace {

struct ColumnSpec {
  std::string name;
  bool required = true;
};

// How ReadTable treats rows.
struct RowRules {
  std::string stream;                  // For notes.
  double rate_hz = 0.0;                // Whole-second spreading; 0 = off.
  double gap_s = 0.0;                  // <= 0: gaps are not counted.
  bool require_named_columns = true;   // Optional columns that are named must exist.
  std::vector<std::size_t> skip_lines; // Any order.
};

// Columns of numbers with their times, after the row rules.
struct Table {
  std::vector<double> t_s;
  std::vector<std::vector<double>> values;  // One vector per ColumnSpec, NaN where an optional value is missing.
};

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

Table ReadTable(const std::string& path, const std::vector<std::string>& time_columns,
                const std::string& time_format, const std::vector<ColumnSpec>& columns, const RowRules& rules,
                ReadReport* report) {
  CsvReader csv(path);
  std::vector<std::size_t> time_index;
  for (const std::string& c : time_columns) time_index.push_back(csv.RequireColumn(c));
  std::vector<int> index;
  for (const ColumnSpec& c : columns) {
    if (c.name.empty()) {
      index.push_back(-1);
    } else if (c.required || rules.require_named_columns) {
      index.push_back(static_cast<int>(csv.RequireColumn(c.name)));
    } else {
      index.push_back(csv.FindColumn(c.name));
    }
  }

  TimeColumnParser time_parser(time_format, path + ": ");
  std::vector<std::size_t> skip = rules.skip_lines;
  std::sort(skip.begin(), skip.end());
  std::size_t next_skip = 0, skipped = 0;

  Table table;
  table.values.resize(columns.size());
  // A rough row count from the file size keeps the vectors from regrowing on a long file.
  const std::size_t guess = csv.bytes() / 32 + 16;
  table.t_s.reserve(guess);
  AdviseHugePages(table.t_s.data(), guess * sizeof(double));
  for (auto& v : table.values) {
    v.reserve(guess);
    AdviseHugePages(v.data(), guess * sizeof(double));
  }

  std::size_t rows = 0, missing_time = 0;
  double previous_raw_t = -INFINITY;
  std::size_t previous_line = 0;
  // Whole-second spreading state.
  const int rate = static_cast<int>(std::lround(rules.rate_hz));
  double group_stamp = kNaN;
  std::size_t group_begin = 0;
  int group_count = 0;
  bool group_starts_run = false;
  std::size_t shifted_seconds = 0;
  auto close_group = [&] {
    if (group_starts_run && group_count < rate) {
      const double shift = static_cast<double>(rate - group_count) / rate;
      for (std::size_t i = group_begin; i < table.t_s.size(); ++i) table.t_s[i] += shift;
      ++shifted_seconds;
    }
  };

  std::string joined;
  while (csv.NextRow()) {
    if (next_skip < skip.size()) {
      while (next_skip < skip.size() && skip[next_skip] < csv.line()) ++next_skip;
      if (next_skip < skip.size() && skip[next_skip] == csv.line()) {
        ++skipped;
        continue;
      }
    }
    ++rows;
    double t;
    if (time_index.size() == 1) {
      t = time_parser.Parse(csv.Field(time_index[0]), path, csv.line());
    } else {
      joined.clear();
      for (std::size_t k = 0; k < time_index.size(); ++k) {
        if (k > 0) joined.push_back(' ');
        joined.append(csv.Field(time_index[k]));
      }
      t = time_parser.Parse(joined, path, csv.line());
    }
    if (std::isnan(t)) {
      ++missing_time;
      continue;
    }
    if (t < previous_raw_t) {
      throw InputError(csv.Where("time " + Fmt("%.6f", t) + " (" + FormatIso8601(t) + ") is earlier than " +
                                 Fmt("%.6f", previous_raw_t) + " (" + FormatIso8601(previous_raw_t) +
                                 ") on line " + std::to_string(previous_line) +
                                 "; sort the file by time (or, for a single corrupt row, list its line in "
                                 "skip_lines)"));
    }
    previous_raw_t = t;
    previous_line = csv.line();
    if (rate > 0) {
      if (t != std::floor(t)) {
        throw InputError(csv.Where("time " + Fmt("%.6f", t) + " has a fraction of a second, but rate_hz = " +
                                   std::to_string(rate) +
                                   " says the stamps are whole seconds; remove rate_hz for this stream"));
      }
      if (!(t == group_stamp)) {
        if (!std::isnan(group_stamp)) close_group();
        group_starts_run = std::isnan(group_stamp) || t != group_stamp + 1.0;
        group_stamp = t;
        group_begin = table.t_s.size();
        group_count = 0;
      }
      if (group_count == rate) {
        throw InputError(csv.Where("more than " + std::to_string(rate) + " rows share the time stamp " +
                                   FormatIso8601(t) + ", but rate_hz = " + std::to_string(rate) +
                                   " allows at most that many per second; check rate_hz"));
      }
      t += static_cast<double>(group_count) / rate;
      ++group_count;
    }
    table.t_s.push_back(t);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      table.values[c].push_back(index[c] < 0 ? kNaN : csv.Number(static_cast<std::size_t>(index[c])));
    }
  }
  if (rate > 0 && !std::isnan(group_stamp)) close_group();
  if (rows == 0) {
    throw InputError(At(path, 0, "the file has a header but no data rows; add rows or remove the file from the "
                                 "description"));
  }

  // Compaction: drop rows missing a required value and exact duplicates; count gaps.
  std::size_t kept = 0, missing_value = 0, duplicates = 0, gaps = 0;
  double longest_gap = 0.0;
  for (std::size_t i = 0; i < table.t_s.size(); ++i) {
    bool complete = true;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].required && std::isnan(table.values[c][i])) complete = false;
    }
    if (!complete) {
      ++missing_value;
      continue;
    }
    if (kept > 0) {
      const double step = table.t_s[i] - table.t_s[kept - 1];
      if (step == 0.0) {
        ++duplicates;
        continue;
      }
      if (rules.gap_s > 0.0 && step > rules.gap_s) {
        ++gaps;
        longest_gap = std::max(longest_gap, step);
      }
    }
    table.t_s[kept] = table.t_s[i];
    for (auto& v : table.values) v[kept] = v[i];
    ++kept;
  }
  table.t_s.resize(kept);
  for (auto& v : table.values) v.resize(kept);

  report->rows_read += rows;
  const std::size_t dropped_nan = missing_time + missing_value;
  report->nan_rows_dropped += dropped_nan;
  report->duplicate_rows_dropped += duplicates;
  report->gaps += gaps;
  report->longest_gap_s = std::max(report->longest_gap_s, longest_gap);
  const std::string name = path + " (" + rules.stream + ")";
  if (skipped > 0) {
    report->notes.push_back(name + ": skipped " + std::to_string(skipped) + " line(s) listed in skip_lines");
  }
  if (dropped_nan > 0) {
    report->notes.push_back(name + ": dropped " + std::to_string(dropped_nan) +
                            " row(s) with a missing time or required value");
  }
  if (duplicates > 0) {
    report->notes.push_back(name + ": dropped " + std::to_string(duplicates) +
                            " row(s) repeating the previous row's time");
  }
  if (gaps > 0) {
    report->notes.push_back(name + ": " + std::to_string(gaps) + " gap(s) longer than " + Fmt("%g", rules.gap_s) +
                            " s (longest " + Fmt("%.1f", longest_gap) + " s); data kept, no epoch spans a gap");
  }
  if (rate > 0) {
    report->notes.push_back(name + ": whole-second stamps spread at " + std::to_string(rate) + " Hz" +
                            (shifted_seconds > 0 ? "; " + std::to_string(shifted_seconds) +
                                                       " partial first second(s) of a run aligned to end"
                                                 : ""));
  }
  if (kept == 0) {
    throw InputError(At(path, 0, "no usable rows: every row lacks a time or a required value"));
  }
  return table;
}

// Median of |v| over (up to ~200k evenly strided) samples: enough to tell g from m/s².
double MedianNorm(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z) {
  const std::size_t stride = std::max<std::size_t>(1, x.size() / 200000);
  std::vector<double> norms;
  norms.reserve(x.size() / stride + 1);
  for (std::size_t i = 0; i < x.size(); i += stride) norms.push_back(std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]));
  if (norms.empty()) return kNaN;
  std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
  return norms[norms.size() / 2];
}

std::string NotesName(const std::string& path, const std::string& stream) { return path + " (" + stream + ")"; }

}  // namespace

bool Vec3ReadOptions::IsValid(std::string* error) const {
  if (time_columns.empty()) {
    *error = stream + ": time_columns is empty; name at least one column holding the time";
    return false;
  }
  for (const std::string& c : value_columns) {
    if (c.empty()) {
      *error = stream + ": a value column name is empty; name the x, y and z columns";
      return false;
    }
  }
  if (!(units.empty() || units == "g" || units == "m/s2")) {
    *error = stream + ": units '" + units + "' is not \"g\" or \"m/s2\"";
    return false;
  }
  if (!(rate_hz >= 0.0) || (rate_hz > 0.0 && (rate_hz != std::floor(rate_hz) || rate_hz > 100000.0))) {
    *error = stream + ": rate_hz must be 0 (times as written) or a whole number of samples per second, not " +
             Fmt("%g", rate_hz);
    return false;
  }
  if (!(gap_s > 0.0)) {
    *error = stream + ": gap_s must be > 0 s";
    return false;
  }
  return true;
}

bool GpsReadOptions::IsValid(std::string* error) const {
  if (time_columns.empty()) {
    *error = "gps: time_columns is empty; name at least one column holding the time";
    return false;
  }
  if (lat_column.empty() || lon_column.empty()) {
    *error = "gps: the latitude and longitude columns must be named";
    return false;
  }
  return true;
}

std::vector<GpsFix> ReadGpsCsv(const std::string& path, ReadReport* report) {
  return ReadGpsCsv(path, GpsReadOptions{}, report);
}

std::vector<GpsFix> ReadGpsCsv(const std::string& path, const GpsReadOptions& options, ReadReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, error));
  const std::vector<ColumnSpec> columns = {
      {options.lat_column, true},        {options.lon_column, true},    {options.h_acc_column, false},
      {options.speed_column, false},     {options.speed_acc_column, false}, {options.course_column, false},
      {options.course_acc_column, false}};
  RowRules rules;
  rules.stream = "gps";
  rules.gap_s = 0.0;
  rules.require_named_columns = options.require_named_columns;
  rules.skip_lines = options.skip_lines;
  Table table = ReadTable(path, options.time_columns, options.time_format, columns, rules, report);

  constexpr double kDegToRad = kPi / 180.0;
  std::vector<GpsFix> fixes(table.t_s.size());
  std::size_t negatives = 0;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    GpsFix& f = fixes[i];
    f.t_s = table.t_s[i];
    f.lat_deg = table.values[0][i];
    f.lon_deg = table.values[1][i];
    if (std::abs(f.lat_deg) > 90.0 || std::abs(f.lon_deg) > 180.0) {
      throw InputError(At(path, 0, "fix at " + FormatIso8601(f.t_s) + " has latitude " + Fmt("%g", f.lat_deg) +
                                       ", longitude " + Fmt("%g", f.lon_deg) +
                                       ": out of range; are the latitude and longitude columns swapped or "
                                       "not in degrees?"));
    }
    double* optional[5] = {&f.h_acc_m, &f.speed_mps, &f.speed_acc_mps, &f.course_rad, &f.course_acc_rad};
    for (int k = 0; k < 5; ++k) {
      double v = table.values[2 + k][i];
      if (options.negative_means_missing && v < 0.0) {
        v = kNaN;
        ++negatives;
      }
      *optional[k] = v;
    }
    if (!std::isnan(f.course_rad)) f.course_rad = WrapTwoPi(f.course_rad * kDegToRad);
    f.course_acc_rad *= kDegToRad;
  }
  if (negatives > 0) {
    report->notes.push_back(NotesName(path, "gps") + ": " + std::to_string(negatives) +
                            " negative speed/course/accuracy value(s) read as missing");
  }
  return fixes;
}

Vec3Series ReadVec3Csv(const std::string& path, const Vec3ReadOptions& options, ReadReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, error));
  std::vector<ColumnSpec> columns;
  for (const std::string& c : options.value_columns) columns.push_back({c, true});
  RowRules rules;
  rules.stream = options.stream;
  rules.rate_hz = options.rate_hz;
  rules.gap_s = options.gap_s;
  rules.skip_lines = options.skip_lines;
  Table table = ReadTable(path, options.time_columns, options.time_format, columns, rules, report);

  Vec3Series series;
  series.t_s = std::move(table.t_s);
  series.x = std::move(table.values[0]);
  series.y = std::move(table.values[1]);
  series.z = std::move(table.values[2]);

  if (!options.units.empty()) {
    // Wrong-units guard: gravity alone makes the median |a| about 1 g = 9.8 m/s² for any animal that is not in
    // free fall most of the time, so the two unit choices are a factor 9.8 apart and cannot be confused.
    const double median = MedianNorm(series.x, series.y, series.z);
    const bool looks_like_mps2 = median > 5.0 && median < 20.0;
    const bool looks_like_g = median > 0.5 && median < 2.0;
    if (options.units == "g" && looks_like_mps2) {
      throw InputError(At(path, 0, "accelerometer declared in g, but the median |a| is " + Fmt("%.2f", median) +
                                       ", which looks like m/s² (gravity = 9.81); set " + options.units_key +
                                       " to \"m/s2\""));
    }
    if (options.units == "m/s2" && looks_like_g) {
      throw InputError(At(path, 0, "accelerometer declared in m/s², but the median |a| is " + Fmt("%.2f", median) +
                                       ", which looks like g (gravity = 1); set " + options.units_key +
                                       " to \"g\""));
    }
    if (options.units == "m/s2") {
      constexpr double kInvG = 1.0 / kStandardGravity_mps2;
      for (std::vector<double>* v : {&series.x, &series.y, &series.z}) {
        for (double& a : *v) a *= kInvG;
      }
    }
  }
  return series;
}

std::vector<CollarEpoch> ReadCollarEpochsCsv(const std::string& path, ReadReport* report, double gap_s) {
  const std::vector<ColumnSpec> columns = {{"vedba_g"}, {"acc_x_g"}, {"acc_y_g"}, {"acc_z_g"},
                                           {"mag_x"},   {"mag_y"},   {"mag_z"}};
  RowRules rules;
  rules.stream = "epochs";
  rules.gap_s = gap_s;
  Table table = ReadTable(path, {"time"}, "", columns, rules, report);
  std::vector<CollarEpoch> epochs(table.t_s.size());
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    CollarEpoch& e = epochs[i];
    e.t_s = table.t_s[i];
    e.vedba_g = table.values[0][i];
    e.mean_acc_g = {table.values[1][i], table.values[2][i], table.values[3][i]};
    e.mean_mag = {table.values[4][i], table.values[5][i], table.values[6][i]};
  }
  return epochs;
}

namespace {

// The START events of phyphox's meta/time.csv: (experiment time, Unix system time) pairs.
std::vector<std::pair<double, double>> ReadPhyphoxStarts(const std::string& path) {
  CsvReader csv(path);
  const std::size_t event = csv.RequireColumn("event");
  const std::size_t experiment = csv.RequireColumn("experiment time");
  const std::size_t system = csv.RequireColumn("system time");
  std::vector<std::pair<double, double>> starts;
  while (csv.NextRow()) {
    if (csv.Field(event) != "START") continue;
    const double e = csv.Number(experiment), s = csv.Number(system);
    if (std::isnan(e) || std::isnan(s)) throw InputError(csv.Where("START event without its times"));
    starts.emplace_back(e, s);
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

  // Header candidates: older phyphox first, newer second.
  auto find_columns = [](const std::string& path, const std::vector<std::vector<std::string>>& candidates) {
    CsvReader csv(path);
    std::array<std::string, 3> names;
    for (int i = 0; i < 3; ++i) names[i] = csv.header()[csv.RequireAnyColumn(candidates[i])];
    return names;
  };

  PhyphoxRecording rec;
  Vec3ReadOptions accel;
  accel.stream = "accel";
  accel.time_columns = {"Time (s)"};
  accel.value_columns = find_columns(accel_path, {{"X (m/s^2)", "Acceleration x (m/s^2)"},
                                                  {"Y (m/s^2)", "Acceleration y (m/s^2)"},
                                                  {"Z (m/s^2)", "Acceleration z (m/s^2)"}});
  accel.units = "m/s2";
  accel.gap_s = gap_s;
  accel.units_key = "--accel-units (phyphox writes m/s², is this Linear Acceleration.csv renamed?)";
  rec.accel_g = ReadVec3Csv(accel_path, accel, report);

  const std::string mag_path = (dir / "Magnetometer.csv").string();
  if (fs::exists(mag_path)) {
    Vec3ReadOptions mag;
    mag.stream = "mag";
    mag.time_columns = {"Time (s)"};
    mag.value_columns = find_columns(mag_path, {{"X (µT)", "Magnetic field x (µT)"},
                                                {"Y (µT)", "Magnetic field y (µT)"},
                                                {"Z (µT)", "Magnetic field z (µT)"}});
    mag.gap_s = gap_s;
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
