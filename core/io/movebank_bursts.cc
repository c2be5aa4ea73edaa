// Bursts into timed samples (core/io/movebank_bursts.h). Not through readers.cc's ReadTable: there one row is one
// time, here one row is a burst of many.
#include "core/io/movebank_bursts.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/row_filters.h"
#include "core/io/time_parse.h"

namespace reckon {
namespace {

// Tags sample at a few to tens of Hz per axis; the bounds are beyond any of them and keep one cell's span of time
// finite and short.
constexpr ValueRange kBurstFrequencyRange_hz{0.1, 1000.0};

// What the read counted, for the report.
struct BurstCounts {
  std::size_t rows = 0, skipped = 0, filtered = 0, missing = 0, duplicates = 0, bursts = 0, gaps = 0;
  std::size_t min_samples = std::numeric_limits<std::size_t>::max(), max_samples = 0;
  double min_hz = INFINITY, max_hz = 0.0, longest_gap_s = 0.0;
};

// One read: the file, the kind of burst and where the columns are.
struct BurstRead {
  const MovebankBurstKind& kind;
  CsvReader& csv;
  std::string fix;  // "correct the row, or list its line in [accel] skip_lines"
};

// The row's sampling frequency: a missing or impossible one stops the read, since the samples cannot be timed.
double BurstFrequency_hz(const BurstRead& r, std::size_t column) {
  const double f = r.csv.Number(column);
  if (std::isnan(f)) {
    throw InputError(r.csv.Where(std::string(r.kind.frequency) + " is missing: a burst's samples cannot be timed "
                                 "without it; export that column from Movebank with the bursts, or list its line in [" +
                                 r.kind.stream + "] skip_lines"));
  }
  if (!kBurstFrequencyRange_hz.Contains(f)) {
    throw InputError(r.csv.Where(std::string(r.kind.frequency) + ": " +
                                 OutOfRangeText(f, kBurstFrequencyRange_hz, "Hz") + "; " + r.fix));
  }
  return f;
}

// Where the previous burst ended, so that the next one is checked against it.
struct BurstOrder {
  double t0_s = -INFINITY;  // The previous kept burst's start.
  std::size_t line = 0;     // Its line.
};

// Checks a burst starting at t0_s against the previous one; false for a duplicate (same start, dropped).
bool BurstInOrder(const BurstRead& r, double t0_s, const Vec3Series& out, BurstOrder* order, BurstCounts* n) {
  if (t0_s < order->t0_s) {
    throw InputError(r.csv.Where("burst at " + FormatIso8601(t0_s) + " is earlier than the burst on line " +
                                 std::to_string(order->line) + " (" + FormatIso8601(order->t0_s) +
                                 "); sort the file by animal and time (as Movebank exports it), or " + r.fix));
  }
  if (t0_s == order->t0_s) {
    ++n->duplicates;
    return false;
  }
  if (!out.empty() && t0_s <= out.t_s.back()) {
    throw InputError(r.csv.Where("burst at " + FormatIso8601(t0_s) + " starts before the burst on line " +
                                 std::to_string(order->line) + " ends (" + FormatIso8601(out.t_s.back()) +
                                 "); check " + r.kind.frequency + " of both rows, or " + r.fix));
  }
  order->t0_s = t0_s;
  order->line = r.csv.line();
  return true;
}

// The burst's samples in the sensor's axes, appended to *out: sample i at t0_s + i / f_hz.
void AppendBurstSamples(const MovebankBurst& burst, double t0_s, double f_hz, Vec3Series* out) {
  const std::size_t n = burst.samples_per_axis();
  std::array<double, 3> a{};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c) a[burst.axis_of_column[c]] = burst.values[3 * i + c];
    out->push_back(t0_s + static_cast<double>(i) / f_hz, a[0], a[1], a[2]);
  }
}

// Steps longer than gap_s (the pauses between bursts), counted as readers.cc counts any stream's gaps: the data
// are kept and no epoch spans a gap.
void CountBurstGaps(const Vec3Series& s, double gap_s, BurstCounts* n) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double step_s = s.t_s[i] - s.t_s[i - 1];
    if (step_s > gap_s) {
      ++n->gaps;
      n->longest_gap_s = std::max(n->longest_gap_s, step_s);
    }
  }
}

void ReportBursts(const std::string& path, const MovebankBurstKind& kind, const MovebankBurstOptions& o,
            const BurstCounts& n, std::size_t samples, ReadReport* report) {
  report->rows_read += n.rows;
  report->nan_rows_dropped += n.missing;
  report->duplicate_rows_dropped += n.duplicates;
  report->gaps += n.gaps;
  report->longest_gap_s = std::max(report->longest_gap_s, n.longest_gap_s);
  const std::string name = path + " (" + kind.stream + ")";
  const auto range = [](double lo, double hi, const char* format) {
    return lo == hi ? Formatted(format, lo) : Formatted(format, lo) + "-" + Formatted(format, hi);
  };
  report->notes.push_back(name + ": " + std::to_string(n.bursts) + " " + kind.burst_name + "(s) of " +
                          range(n.min_samples, n.max_samples, "%.0f") + " samples per axis at " +
                          range(n.min_hz, n.max_hz, "%g") + " Hz, " + std::to_string(samples) + " samples; " +
                          o.conversion);
  const auto note = [&](std::size_t count, const std::string& what) {
    if (count > 0) report->notes.push_back(name + ": " + std::to_string(count) + " " + what);
  };
  note(n.filtered, "row(s) of other animals or sensors left out");
  note(n.skipped, "line(s) listed in skip_lines skipped");
  note(n.missing, std::string("row(s) without a time or raw ") + kind.value_name + "s dropped");
  note(n.duplicates, "burst(s) repeating the previous burst's timestamp dropped");
  if (n.gaps > 0) {
    report->notes.push_back(name + ": " + std::to_string(n.gaps) + " gap(s) longer than " + ShownNumber(o.gap_s) +
                            " s between bursts (longest " + Formatted("%.1f", n.longest_gap_s) +
                            " s); data kept, no epoch spans a gap");
  }
}

// One token of a cell as a value of the kind; false where it is not one.
bool ParseBurstValue(std::string_view token, const MovebankBurstKind& kind, double* value) {
  if (kind.whole_values) {
    long long whole = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), whole);
    if (ec != std::errc() || ptr != token.data() + token.size()) return false;
    *value = static_cast<double>(whole);
  } else if (!ParseCsvNumber(token, value) || std::isnan(*value)) {  // NaN, NA: no value inside a burst.
    return false;
  }
  return kind.value_range.Contains(*value);
}

// The row of the sensor's one-sample layout among bursts: the animal's rows are read in one layout.
[[noreturn]] void ThrowMixedLayouts(const BurstRead& r) {
  throw InputError(r.csv.Where(std::string("this ") + r.kind.sensor_type + " row holds one sample (" +
                               r.kind.per_row_column + ", ...) where the animal's other rows hold bursts (" +
                               r.kind.raw + "): reckon reads an animal's rows in one layout; export them all as "
                               "bursts or all one sample per row, or " + r.fix));
}

}  // namespace

bool ParseMovebankBurst(std::string_view raw, std::string_view axes, const MovebankBurstKind& kind,
                        MovebankBurst* burst, std::string* error) {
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
    *error = std::string(kind.axes) + " '" + ShownText(axes) + "': reckon needs the three axes X, Y and Z once "
             "each (" + kind.needs_axes + "); record or export all three";
    return false;
  }
  burst->values.clear();
  std::size_t begin = 0;
  while (begin < raw.size()) {
    if (raw[begin] == ' ' || raw[begin] == '\t') {
      ++begin;
      continue;
    }
    std::size_t end = begin;
    while (end < raw.size() && raw[end] != ' ' && raw[end] != '\t') ++end;
    double value = kNaN;
    if (!ParseBurstValue(raw.substr(begin, end - begin), kind, &value)) {
      *error = std::string(kind.raw) + ": value " + std::to_string(burst->values.size() + 1) + ", '" +
               ShownText(raw.substr(begin, end - begin)) + "', is not " + kind.value_range_text;
      return false;
    }
    burst->values.push_back(value);
    begin = end;
  }
  if (burst->values.size() % 3 != 0) {
    *error = std::string(kind.raw) + " holds " + std::to_string(burst->values.size()) + " " + kind.value_name +
             "s, not a multiple of the 3 axes '" + ShownText(axes) + "': the cell is cut short or corrupt";
    return false;
  }
  return true;
}

Vec3Series ReadMovebankBursts(const std::string& path, const MovebankBurstKind& kind,
                              const MovebankBurstOptions& options, ReadReport* report) {
  CsvReader csv(path);
  const BurstRead r{kind, csv, "correct the row, or list its line in [" + std::string(kind.stream) + "] skip_lines"};
  const std::size_t time = csv.RequireColumn("timestamp"), raw = csv.RequireColumn(kind.raw);
  const std::size_t axes = csv.RequireColumn(kind.axes), frequency = csv.RequireColumn(kind.frequency);
  const int per_row = *kind.per_row_column ? csv.FindColumn(kind.per_row_column) : -1;
  RowFilters filters(csv, {{"sensor-type", kind.sensor_type, "sensor", "the file's sensor-type column", ""},
                           {"individual-local-identifier", options.individual, "animal",
                            "individual = \"...\" in the description (one description per animal)",
                            "tag-local-identifier"}});
  TimeColumnParser time_parser("%Y-%m-%d %H:%M:%S", path + ": ");  // Movebank's timestamps are UTC.
  std::vector<std::size_t> skip = options.skip_lines;
  std::sort(skip.begin(), skip.end());
  BurstCounts n;
  BurstOrder order;
  MovebankBurst burst;
  Vec3Series out;
  std::string error;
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
    if (IsMissingField(csv.Field(raw))) {
      if (per_row >= 0 && !IsMissingField(csv.Field(static_cast<std::size_t>(per_row)))) ThrowMixedLayouts(r);
      ++n.missing;
      continue;
    }
    if (std::isnan(t0_s)) {
      ++n.missing;
      continue;
    }
    const double f_hz = BurstFrequency_hz(r, frequency);
    if (!ParseMovebankBurst(csv.Field(raw), csv.Field(axes), kind, &burst, &error)) {
      throw InputError(csv.Where(error + "; " + r.fix));
    }
    if (burst.values.empty()) {
      ++n.missing;
      continue;
    }
    const double end_s = t0_s + static_cast<double>(burst.samples_per_axis() - 1) / f_hz;
    if (!kTimeRange.Contains(end_s)) {
      throw InputError(csv.Where("the burst's last sample falls after 2099 (" + Formatted("%.0f", end_s) +
                                 " s); check " + kind.frequency + ", or " + r.fix));
    }
    if (!BurstInOrder(r, t0_s, out, &order, &n)) continue;
    ++n.bursts;
    n.min_samples = std::min(n.min_samples, burst.samples_per_axis());
    n.max_samples = std::max(n.max_samples, burst.samples_per_axis());
    n.min_hz = std::min(n.min_hz, f_hz);
    n.max_hz = std::max(n.max_hz, f_hz);
    AppendBurstSamples(burst, t0_s, f_hz, &out);
  }
  if (n.rows == 0 && n.filtered > 0) filters.ThrowNothingKept(path, n.filtered);
  if (out.empty()) {
    throw InputError(At(path, 0, std::string("no ") + kind.burst_name + " with raw " + kind.value_name + "s (" +
                                     kind.raw + "); is this the " + kind.sensor_type + " export of the tag?"));
  }
  CountBurstGaps(out, options.gap_s, &n);
  ReportBursts(path, kind, options, n, out.size(), report);
  return out;
}

}  // namespace reckon
