// The stream readers. All of them go through ReadTable() (core/io/table_reader.h), which applies the row rules of
// readers.h once, so that every stream and every format is handled the same way.
#include "core/io/readers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/error.h"
#include "core/pages.h"
#include "core/io/csv.h"
#include "core/io/gps_quality.h"
#include "core/io/ranges.h"
#include "core/io/row_filters.h"
#include "core/io/table_reader.h"
#include "core/io/time_parse.h"

namespace reckon {
namespace {

using table_reader::ColumnSpec;
using table_reader::ReadTable;
using table_reader::ReadTableInRuns;
using table_reader::RowsView;
using table_reader::RowRules;
using table_reader::Table;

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

// The fixes of a GPS table (columns in ReadGpsCsv's order), each with its accuracy by the precedence of
// core/io/gps_quality.h; fixes from too few satellites are left out. Course and its accuracy become radians.
std::vector<GpsFix> FixesFromTable(const std::string& path, const GpsReadOptions& options, const Table& table,
                                   ReadReport* report) {
  FixQualityRules quality;
  quality.path = path;
  quality.h_acc_column = options.h_acc_column;
  quality.hdop_column = options.hdop_column;
  quality.satellite_column = options.satellite_count_column;
  quality.uere_m = options.uere_m;
  quality.min_satellites = options.min_satellites;
  FixQualityJudge judge(quality);
  constexpr double kDegToRad = kPi / 180.0;
  std::vector<GpsFix> fixes;
  fixes.reserve(table.t_s.size());
  for (std::size_t i = 0; i < table.t_s.size(); ++i) {
    const FixQuality q{table.values[2][i], table.values[7][i], table.values[8][i]};
    if (!judge.Keep(q, table.line[i])) continue;
    GpsFix f;
    f.h_acc_m = judge.Accuracy_m(q, table.line[i]);
    f.t_s = table.t_s[i];
    f.lat_deg = table.values[0][i];
    f.lon_deg = table.values[1][i];
    f.speed_mps = table.values[3][i];
    f.speed_acc_mps = table.values[4][i];
    if (!std::isnan(table.values[5][i])) f.course_rad = WrapTwoPi(table.values[5][i] * kDegToRad);
    f.course_acc_rad = table.values[6][i] * kDegToRad;
    fixes.push_back(f);
  }
  judge.Report(report);
  if (fixes.empty()) {
    throw InputError(At(path, 0, "no fix has at least " + std::to_string(options.min_satellites) +
                                     " satellites; lower [gps] min_satellites"));
  }
  return fixes;
}

// The depth column of a stream's table (the fourth) into *depth: the rows that have one, in metres.
void TakeDepths(const std::string& path, const Vec3ReadOptions& options, const Table& table, DepthSeries* depth,
                ReadReport* report) {
  depth->column = options.depth_column;
  depth->t_s.clear();
  depth->depth_m.clear();
  for (std::size_t i = 0; i < table.t_s.size(); ++i) {
    const double v = table.values[3][i];
    if (std::isnan(v)) continue;
    depth->t_s.push_back(table.t_s[i]);
    depth->depth_m.push_back(v * options.depth_m_per_unit);
  }
  if (depth->t_s.size() < 2) {
    throw InputError(At(path, 0, "column '" + ShownText(options.depth_column) + "' holds " +
                                     std::to_string(depth->t_s.size()) +
                                     " value(s); a depth rate needs at least two: check the column, or remove the "
                                     "depth key from [" + options.stream + "]"));
  }
  report->notes.push_back(path + " (" + options.stream + "): " + std::to_string(depth->t_s.size()) +
                          " depth sample(s) from column '" + options.depth_column + "'" +
                          (options.depth_is_pressure
                               ? " (pressure, dbar, x " + Formatted("%.5f", options.depth_m_per_unit) + " m/dbar)"
                               : " (m)"));
}

// Below this median |a| a stream holds no gravity: all zeros, or linear acceleration with gravity removed.
constexpr double kMinGravity_g = 0.1;

}  // namespace

std::vector<GpsFix> ReadGpsCsv(const std::string& path, ReadReport* report) {
  return ReadGpsCsv(path, GpsReadOptions{}, report);
}

std::vector<GpsFix> ReadGpsCsv(const std::string& path, const GpsReadOptions& options, ReadReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, error));
  const std::string swapped = "are the latitude and longitude columns swapped, or not in degrees?";
  std::vector<ColumnSpec> columns = {
      {options.lat_column, true, kLatitudeRange, "degrees", swapped},
      {options.lon_column, true, kLongitudeRange, "degrees", swapped},
      {options.h_acc_column, false, kHorizontalAccuracyRange, "m"},
      {options.speed_column, false, kGroundSpeedRange, "m/s"},
      {options.speed_acc_column, false, kSpeedAccuracyRange, "m/s"},
      {options.course_column, false, kCourseRange, "degrees"},
      {options.course_acc_column, false, kCourseAccuracyRange, "degrees"},
      {options.hdop_column, false, kHdopRange, ""},
      {options.satellite_count_column, false, kSatelliteCountRange, "satellites"}};
  for (std::size_t k = 2; k < columns.size(); ++k) columns[k].negative_means_missing = options.negative_means_missing;
  RowRules rules;
  rules.stream = "gps";
  rules.dialect = options.dialect;
  rules.time_zone = options.time_zone;
  rules.gap_s = 0.0;
  rules.require_named_columns = options.require_named_columns;
  rules.skip_lines = options.skip_lines;
  rules.keep_lines = true;
  if (!options.sensor_type_column.empty()) {
    rules.filters.push_back({options.sensor_type_column, options.sensor_type, "sensor",
                             "the file's sensor-type column (Movebank writes gps for a fix)", ""});
  }
  if (!options.individual_column.empty()) {
    rules.filters.push_back({options.individual_column, options.individual, "animal",
                             "individual = \"...\" in the description (one description per animal)",
                             options.individual_fallback_column});
  }
  Table table = ReadTable(path, {options.time_columns, options.time_format, columns}, rules, report);

  return FixesFromTable(path, options, table, report);
}

Vec3Series ReadVec3Csv(const std::string& path, const Vec3ReadOptions& options, ReadReport* report,
                       DepthSeries* depth) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, error));
  // Values are checked in the file's units: an m/s² stream against the acceleration range times g.
  const bool accelerometer = !options.units.empty();
  const double scale = options.units == "m/s2" ? kStandardGravity_mps2 : 1.0;
  const ValueRange range = accelerometer ? ValueRange{kAccelerationRange_g.min * scale, kAccelerationRange_g.max * scale}
                                         : kMagneticRange;
  std::vector<ColumnSpec> columns;
  for (const std::string& c : options.value_columns) {
    columns.push_back({c, true, range, accelerometer ? options.units : "(any unit)"});
  }
  if (!options.depth_column.empty()) {
    columns.push_back({options.depth_column, false, options.depth_is_pressure ? kPressureRange_dbar : kDepthRange_m,
                       options.depth_is_pressure ? "dbar" : "m"});
  }
  RowRules rules;
  rules.stream = options.stream;
  rules.dialect = options.dialect;
  rules.time_zone = options.time_zone;
  rules.rate_hz = options.rate_hz;
  rules.gap_s = options.gap_s;
  rules.skip_lines = options.skip_lines;
  rules.filters = options.filters;
  Table table = ReadTable(path, {options.time_columns, options.time_format, columns}, rules, report);

  if (!options.depth_column.empty() && depth != nullptr) TakeDepths(path, options, table, depth, report);
  Vec3Series series;
  series.t_s = std::move(table.t_s);
  series.x = std::move(table.values[0]);
  series.y = std::move(table.values[1]);
  series.z = std::move(table.values[2]);

  const double median = MedianNorm(series.x, series.y, series.z);
  if (median == 0.0) {
    throw InputError(At(path, 0, "at least half the rows read 0 on every axis: the " + options.stream +
                                     " sensor was not recording; check the file, or leave the stream out"));
  }
  if (accelerometer) {
    // Wrong-units guard: gravity alone makes the median |a| about 1 g = 9.8 m/s² for any animal that is not in
    // free fall most of the time, so the two unit choices are a factor 9.8 apart and cannot be confused.
    const bool looks_like_mps2 = median > 5.0 && median < 20.0;
    const bool looks_like_g = median > 0.5 && median < 2.0;
    if (options.units == "g" && looks_like_mps2) {
      throw InputError(At(path, 0,
                          "accelerometer declared in g, but the median |a| is " + Formatted("%.2f", median) +
                              ", which looks like m/s² (gravity = 9.81); set " + options.units_key + " to \"m/s2\""));
    }
    if (options.units == "m/s2" && looks_like_g) {
      throw InputError(At(path, 0,
                          "accelerometer declared in m/s², but the median |a| is " + Formatted("%.2f", median) +
                              ", which looks like g (gravity = 1); set " + options.units_key + " to \"g\""));
    }
    if (median / scale < kMinGravity_g) {
      throw InputError(At(path, 0,
                          "the median |a| is " + Formatted("%.3f", median / scale) +
                              " g, but an accelerometer on a collar reads about 1 g (gravity): without "
                              "gravity there is no tilt; export the raw accelerometer, not linear "
                              "acceleration"));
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

std::vector<CollarEpoch> ReadCollarEpochsCsv(const std::string& path, ReadReport* report, double gap_s,
                                             const ParallelRead& parallel) {
  const std::vector<ColumnSpec> columns = {
      {"vedba_g", true, kVedbaRange_g, "g"},         {"acc_x_g", true, kAccelerationRange_g, "g"},
      {"acc_y_g", true, kAccelerationRange_g, "g"},  {"acc_z_g", true, kAccelerationRange_g, "g"},
      {"mag_x", true, kMagneticRange, "(any unit)"}, {"mag_y", true, kMagneticRange, "(any unit)"},
      {"mag_z", true, kMagneticRange, "(any unit)"}};
  RowRules rules;
  rules.stream = "epochs";
  rules.gap_s = gap_s;
  rules.parallel = parallel;
  // The rows go straight into the epochs, a run at a time: the file's columns are never held whole beside them
  // (docs/performance.md, "The epochs read in runs"). The epochs are reserved from the file's size (RowsGuess)
  // and advised into 2 MB pages: 1 GB of them in 4 KB pages cost the year's DCDR run about 3 s ("Huge pages for the
  // tracks and the on-collar epochs").
  std::vector<CollarEpoch> epochs;
  const std::size_t guess = table_reader::RowsGuess(path);
  ReserveInHugePages(&epochs, guess);
  PagesAhead ahead(epochs.data(), guess * sizeof(CollarEpoch), parallel.threads > 1);
  ReadTableInRuns(path, {{"time"}, "", columns}, rules, report, [&epochs, &ahead](const RowsView& rows) {
    for (std::size_t i = 0; i < rows.size; ++i) {
      CollarEpoch& e = epochs.emplace_back();
      e.t_s = rows.t_s[i];
      e.vedba_g = static_cast<float>(rows.values[0][i]);
      e.mean_acc_g = StoredVec3(rows.values[1][i], rows.values[2][i], rows.values[3][i]);
      e.mean_mag = StoredVec3(rows.values[4][i], rows.values[5][i], rows.values[6][i]);
    }
    ahead.FilledTo(epochs.data() + epochs.size());
  });
  return epochs;
}

}  // namespace reckon
