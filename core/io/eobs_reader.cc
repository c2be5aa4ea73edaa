// e-obs bursts into timed samples (core/io/eobs_reader.h). Not through readers.cc's ReadTable: there one row is one
// time, here one row is a burst of many.
#include "core/io/eobs_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/io/row_filters.h"
#include "core/io/time_parse.h"

namespace reckon {
namespace {

// e-obs tags sample at a few to tens of Hz per axis; the bounds are beyond any of them and keep one cell's span of
// time finite and short.
constexpr ValueRange kEobsFrequencyRange_hz{0.1, 1000.0};
constexpr ValueRange kZeroCountRange{0.0, kEobsMaxCount};
// A 12-bit count over the widest range a collar accelerometer has (±16 g) is 0.008 g; 0.1 g per count is no tag's.
constexpr ValueRange kSlopeRange_g_per_count{0.0, 0.1, /*min_open=*/true};
// The converted stream's median |a| must be about 1 g (gravity): outside this a zero point or slope is wrong.
constexpr double kMinMedian_g = 0.5, kMaxMedian_g = 2.0;

constexpr const char* kRaw = "eobs:accelerations-raw";
constexpr const char* kAxes = "eobs:acceleration-axes";
constexpr const char* kFrequency = "eobs:acceleration-sampling-frequency-per-axis";
constexpr const char* kFix = "correct the row, or list its line in [accel] skip_lines";

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// What the read counted, for the report.
struct BurstCounts {
  std::size_t rows = 0, skipped = 0, filtered = 0, missing = 0, duplicates = 0, bursts = 0, gaps = 0;
  std::size_t min_samples = std::numeric_limits<std::size_t>::max(), max_samples = 0;
  double min_hz = INFINITY, max_hz = 0.0, longest_gap_s = 0.0;
};

// The row's sampling frequency: a missing or impossible one stops the read, since the samples cannot be timed.
double RowFrequency_hz(const CsvReader& csv, std::size_t column) {
  const double f = csv.Number(column);
  if (std::isnan(f)) {
    throw InputError(csv.Where(std::string(kFrequency) + " is missing: a burst's samples cannot be timed without "
                               "it; export that column from Movebank with the bursts, or list its line in [accel] "
                               "skip_lines"));
  }
  if (!kEobsFrequencyRange_hz.Contains(f)) {
    throw InputError(csv.Where(std::string(kFrequency) + ": " + OutOfRangeText(f, kEobsFrequencyRange_hz, "Hz") +
                               "; " + kFix));
  }
  return f;
}

// Where the previous burst ended, so that the next one is checked against it.
struct BurstOrder {
  double t0_s = -INFINITY;  // The previous kept burst's start.
  std::size_t line = 0;     // Its line.
};

// Checks a burst starting at t0_s against the previous one; false for a duplicate (same start, dropped).
bool InOrder(const CsvReader& csv, double t0_s, const Vec3Series& out, BurstOrder* order, BurstCounts* n) {
  if (t0_s < order->t0_s) {
    throw InputError(csv.Where("burst at " + FormatIso8601(t0_s) + " is earlier than the burst on line " +
                               std::to_string(order->line) + " (" + FormatIso8601(order->t0_s) +
                               "); sort the file by animal and time (as Movebank exports it), or " + kFix));
  }
  if (t0_s == order->t0_s) {
    ++n->duplicates;
    return false;
  }
  if (!out.empty() && t0_s <= out.t_s.back()) {
    throw InputError(csv.Where("burst at " + FormatIso8601(t0_s) + " starts before the burst on line " +
                               std::to_string(order->line) + " ends (" + FormatIso8601(out.t_s.back()) + "); check " +
                               kFrequency + " of both rows, or " + kFix));
  }
  order->t0_s = t0_s;
  order->line = csv.line();
  return true;
}

// The burst's samples in g, appended to *out: sample i at t0_s + i / f_hz.
void AppendBurst(const EobsBurst& burst, double t0_s, double f_hz, const EobsReadOptions& o, Vec3Series* out) {
  const std::size_t n = burst.samples_per_axis();
  std::array<double, 3> a{};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      const int axis = burst.axis_of_column[c];
      a[axis] = (burst.counts[3 * i + c] - o.zero_count[axis]) * o.slope_g_per_count[axis];
    }
    out->push_back(t0_s + static_cast<double>(i) / f_hz, a[0], a[1], a[2]);
  }
}

// Median |a| over the samples, g.
double MedianNorm_g(const Vec3Series& s) {
  std::vector<double> norms(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) norms[i] = std::sqrt(s.x[i] * s.x[i] + s.y[i] * s.y[i] + s.z[i] * s.z[i]);
  std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
  return norms[norms.size() / 2];
}

// Steps longer than gap_s (the pauses between bursts), counted as readers.cc counts any stream's gaps: the data
// are kept and no epoch spans a gap.
void CountGaps(const Vec3Series& s, double gap_s, BurstCounts* n) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double step_s = s.t_s[i] - s.t_s[i - 1];
    if (step_s > gap_s) {
      ++n->gaps;
      n->longest_gap_s = std::max(n->longest_gap_s, step_s);
    }
  }
}

void Report(const std::string& path, const EobsReadOptions& o, const BurstCounts& n, std::size_t samples,
            ReadReport* report) {
  report->rows_read += n.rows;
  report->nan_rows_dropped += n.missing;
  report->duplicate_rows_dropped += n.duplicates;
  report->gaps += n.gaps;
  report->longest_gap_s = std::max(report->longest_gap_s, n.longest_gap_s);
  const std::string name = path + " (accel)";
  const auto range = [](double lo, double hi, const char* format) {
    return lo == hi ? Fmt(format, lo) : Fmt(format, lo) + "-" + Fmt(format, hi);
  };
  report->notes.push_back(name + ": " + std::to_string(n.bursts) + " e-obs burst(s) of " +
                          range(n.min_samples, n.max_samples, "%.0f") + " samples per axis at " +
                          range(n.min_hz, n.max_hz, "%g") + " Hz, " + std::to_string(samples) +
                          " samples; raw counts to g by (raw - zero_count) x slope_g_per_count, X " +
                          Fmt("%g", o.zero_count[0]) + " / " + Fmt("%g", o.slope_g_per_count[0]) + ", Y " +
                          Fmt("%g", o.zero_count[1]) + " / " + Fmt("%g", o.slope_g_per_count[1]) + ", Z " +
                          Fmt("%g", o.zero_count[2]) + " / " + Fmt("%g", o.slope_g_per_count[2]));
  const auto note = [&](std::size_t count, const char* what) {
    if (count > 0) report->notes.push_back(name + ": " + std::to_string(count) + " " + what);
  };
  note(n.filtered, "row(s) of other animals or sensors left out");
  note(n.skipped, "line(s) listed in skip_lines skipped");
  note(n.missing, "row(s) without a time or raw counts dropped");
  note(n.duplicates, "burst(s) repeating the previous burst's timestamp dropped");
  if (n.gaps > 0) {
    report->notes.push_back(name + ": " + std::to_string(n.gaps) + " gap(s) longer than " + Fmt("%g", o.gap_s) +
                            " s between bursts (longest " + Fmt("%.1f", n.longest_gap_s) +
                            " s); data kept, no epoch spans a gap");
  }
}

}  // namespace

bool EobsReadOptions::IsValid(std::string* error) const {
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = std::string(1, static_cast<char>('X' + axis));
    if (!kZeroCountRange.Contains(zero_count[axis])) {
      *error = "zero_count (" + name + "): " + OutOfRangeText(zero_count[axis], kZeroCountRange, "counts");
      return false;
    }
    if (!kSlopeRange_g_per_count.Contains(slope_g_per_count[axis])) {
      *error = "slope_g_per_count (" + name + "): " +
               OutOfRangeText(slope_g_per_count[axis], kSlopeRange_g_per_count, "g per count");
      return false;
    }
  }
  if (!(gap_s > 0.0)) {
    *error = "gap_s must be > 0 s";
    return false;
  }
  return true;
}

bool ParseEobsBurst(std::string_view raw, std::string_view axes, EobsBurst* burst, std::string* error) {
  std::array<bool, 3> seen{};
  bool axes_ok = axes.size() == 3;
  for (std::size_t c = 0; axes_ok && c < 3; ++c) {
    const char a = static_cast<char>(axes[c] & ~0x20);  // Upper case.
    axes_ok = a >= 'X' && a <= 'Z' && !seen[a - 'X'];
    if (!axes_ok) break;
    seen[a - 'X'] = true;
    burst->axis_of_column[c] = a - 'X';
  }
  if (!axes_ok) {
    *error = std::string(kAxes) + " '" + ShownText(axes) + "': reckon needs the three axes X, Y and Z once each "
             "(a burst of fewer axes gives no tilt); record or export all three";
    return false;
  }
  burst->counts.clear();
  std::size_t begin = 0;
  while (begin < raw.size()) {
    if (raw[begin] == ' ' || raw[begin] == '\t') {
      ++begin;
      continue;
    }
    std::size_t end = begin;
    while (end < raw.size() && raw[end] != ' ' && raw[end] != '\t') ++end;
    int count = -1;
    const auto [ptr, ec] = std::from_chars(raw.data() + begin, raw.data() + end, count);
    if (ec != std::errc() || ptr != raw.data() + end || count < 0 || count > kEobsMaxCount) {
      *error = std::string(kRaw) + ": value " + std::to_string(burst->counts.size() + 1) + ", '" +
               ShownText(raw.substr(begin, end - begin)) + "', is not a whole count in [0, " +
               std::to_string(kEobsMaxCount) + "] (12-bit)";
      return false;
    }
    burst->counts.push_back(count);
    begin = end;
  }
  if (burst->counts.size() % 3 != 0) {
    *error = std::string(kRaw) + " holds " + std::to_string(burst->counts.size()) +
             " counts, not a multiple of the 3 axes '" + ShownText(axes) + "': the cell is cut short or corrupt";
    return false;
  }
  return true;
}

Vec3Series ReadEobsAccelerations(const std::string& path, const EobsReadOptions& options, ReadReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, "[accel] " + error));
  CsvReader csv(path);
  const std::size_t time = csv.RequireColumn("timestamp"), raw = csv.RequireColumn(kRaw);
  const std::size_t axes = csv.RequireColumn(kAxes), frequency = csv.RequireColumn(kFrequency);
  RowFilters filters(csv, {{"sensor-type", "acceleration", "sensor", "the file's sensor-type column", ""},
                           {"individual-local-identifier", options.individual, "animal",
                            "individual = \"...\" in the description (one description per animal)",
                            "tag-local-identifier"}});
  TimeColumnParser time_parser("%Y-%m-%d %H:%M:%S", path + ": ");  // Movebank's timestamps are UTC.
  std::vector<std::size_t> skip = options.skip_lines;
  std::sort(skip.begin(), skip.end());
  BurstCounts n;
  BurstOrder order;
  EobsBurst burst;
  Vec3Series out;
  while (csv.NextRow()) {
    if (std::binary_search(skip.begin(), skip.end(), csv.line())) {
      ++n.skipped;
      continue;
    }
    if (!filters.Keep(csv)) {
      ++n.filtered;
      continue;
    }
    ++n.rows;
    const double t0_s = time_parser.Parse(csv.Field(time), path, csv.line());
    if (std::isnan(t0_s) || IsMissingField(csv.Field(raw))) {
      ++n.missing;
      continue;
    }
    const double f_hz = RowFrequency_hz(csv, frequency);
    if (!ParseEobsBurst(csv.Field(raw), csv.Field(axes), &burst, &error)) {
      throw InputError(csv.Where(error + "; " + kFix));
    }
    if (burst.counts.empty()) {
      ++n.missing;
      continue;
    }
    const double end_s = t0_s + static_cast<double>(burst.samples_per_axis() - 1) / f_hz;
    if (!kTimeRange.Contains(end_s)) {
      throw InputError(csv.Where("the burst's last sample falls after 2099 (" + Fmt("%.0f", end_s) + " s); check " +
                                 kFrequency + ", or " + kFix));
    }
    if (!InOrder(csv, t0_s, out, &order, &n)) continue;
    ++n.bursts;
    n.min_samples = std::min(n.min_samples, burst.samples_per_axis());
    n.max_samples = std::max(n.max_samples, burst.samples_per_axis());
    n.min_hz = std::min(n.min_hz, f_hz);
    n.max_hz = std::max(n.max_hz, f_hz);
    AppendBurst(burst, t0_s, f_hz, options, &out);
  }
  if (n.rows == 0 && n.filtered > 0) filters.ThrowNothingKept(path, n.filtered);
  if (out.empty()) {
    throw InputError(At(path, 0, "no e-obs burst with raw counts (" + std::string(kRaw) + "); is this the "
                                 "acceleration export of the tag?"));
  }
  CountGaps(out, options.gap_s, &n);
  Report(path, options, n, out.size(), report);
  const double median_g = MedianNorm_g(out);
  if (!(median_g > kMinMedian_g && median_g < kMaxMedian_g)) {
    throw InputError(At(path, 0, "the converted accelerations have a median |a| of " + Fmt("%.3f", median_g) +
                                     " g, but a collar at rest or walking reads about 1 g (gravity): check [accel] "
                                     "zero_count and slope_g_per_count against the tag's documentation"));
  }
  return out;
}

}  // namespace reckon
