// ReadTable (core/io/table_reader.h): the serial read of a file row by row, and the read in pieces that threads
// parse apart and a join puts back in file order.
#include "core/io/table_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <system_error>
#include <utility>

#include "core/error.h"
#include "core/pages.h"
#include "core/parallel.h"
#include "core/io/second_spreader.h"
#include "core/io/time_parse.h"

namespace reckon::table_reader {

namespace {

// One value of the current row: NaN when missing (or negative where the format writes -1 for missing). A value
// outside the column's valid range stops the read with the file, the line and what to do. `Rows` is a CsvReader
// (the serial read) or a CsvLineRows (a piece read by a thread): one rule for both.
template <typename Rows>
double ReadValue(const Rows& csv, int index, const ColumnSpec& spec, std::size_t* negatives) {
  if (index < 0) return kNaN;
  const double v = csv.Number(static_cast<std::size_t>(index));
  if (std::isnan(v)) return v;
  if (spec.negative_means_missing && v < 0.0) {
    ++*negatives;
    return kNaN;
  }
  if (!spec.range.Contains(v)) {
    throw InputError(csv.Where("column '" + ShownText(csv.header()[static_cast<std::size_t>(index)]) + "': " +
                               OutOfRangeText(v, spec.range, spec.unit) + "; " + spec.hint));
  }
  return v;
}

// What the reading and compaction of a table counted, for the read report.
struct TableCounts {
  std::size_t rows = 0, skipped = 0, missing_time = 0, negatives = 0, shifted_seconds = 0, filtered = 0;
  std::size_t kept = 0, missing_value = 0, duplicates = 0, gaps = 0;
  double longest_gap_s = 0.0;
};

// The column of each spec in the header (-1: not named, or optional and absent).
std::vector<int> ColumnIndices(CsvReader& csv, const std::vector<ColumnSpec>& columns, const RowRules& rules) {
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
  return index;
}

// Where a row's values are: its time column(s), and each spec's column (-1: none).
struct RowLayout {
  std::vector<std::size_t> time_index;
  const std::vector<ColumnSpec>* columns = nullptr;
  std::vector<int> index;
};

// A row's time and line, for the check that time does not go back.
struct TimeMark {
  double t_s = -INFINITY;
  std::size_t line = 0;  // 0: no row yet.
};

// The values of the current row onto the ends of *values (one vector per spec).
template <typename Rows>
void PushValues(const Rows& csv, const RowLayout& layout, std::size_t* negatives,
                std::vector<std::vector<double>>* values) {
  const std::vector<ColumnSpec>& columns = *layout.columns;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    (*values)[c].push_back(ReadValue(csv, layout.index[c], columns[c], negatives));
  }
}

// The time of the current row from its time column(s), joined by spaces when there are several.
template <typename Rows>
double RowTime(const Rows& csv, const std::vector<std::size_t>& time_index, TimeColumnParser& parser,
               const std::string& path, std::string* joined) {
  if (time_index.size() == 1) return parser.Parse(csv.Field(time_index[0]), path, csv.line());
  joined->clear();
  for (std::size_t k = 0; k < time_index.size(); ++k) {
    if (k > 0) joined->push_back(' ');
    joined->append(csv.Field(time_index[k]));
  }
  return parser.Parse(*joined, path, csv.line());
}

// Throws InputError for a row whose time t is earlier than the previous row's.
template <typename Rows>
void CheckTimeOrder(const Rows& csv, double t, const TimeMark& previous) {
  if (t < previous.t_s) {
    throw InputError(csv.Where("time " + Formatted("%.6f", t) + " (" + FormatIso8601(t) + ") is earlier than " +
                               Formatted("%.6f", previous.t_s) + " (" + FormatIso8601(previous.t_s) + ") on line " +
                               std::to_string(previous.line) +
                               "; sort the file by time (or, for a single corrupt row, list its line in "
                               "skip_lines)"));
  }
}

// The rows of one piece of a file, read apart from the pieces around it (ReadRowsInPieces), and what the join
// needs to check them against the pieces before.
struct PieceRows {
  std::optional<TimeColumnParser> parser;  // The piece's own (its kind is that of its first stamp).
  Table table;                              // Its rows with a time; no lines (a piece is read without keep_lines).
  std::size_t rows = 0, missing_time = 0, negatives = 0;
  TimeMark first;            // The first row with a time (line 0: none).
  TimeMark last;             // The last row with a time (or the one given before the piece, if none).
  std::exception_ptr error;  // The piece's first error, when reading it alone failed.
};

// Reads the rows of `lines` as ReadRows reads them when no rule ties rows together but the order of time (one
// parser, no spreading, skip_lines or filters), the first row's time checked against `previous`. Throws the first
// error, as ReadRows would at that row.
void ReadPiece(const CsvRow& prototype, const CsvLines& lines, const RowLayout& layout, TimeColumnParser& parser,
               TimeMark previous, PieceRows* out) {
  CsvLineRows csv(prototype, lines);
  out->table.t_s.clear();
  out->table.values.resize(layout.columns->size());
  for (std::vector<double>& v : out->table.values) v.clear();
  out->rows = out->missing_time = out->negatives = 0;
  out->first = TimeMark{kNaN, 0};
  std::string joined;
  while (csv.NextRow()) {
    ++out->rows;
    const double t = RowTime(csv, layout.time_index, parser, csv.path(), &joined);
    if (std::isnan(t)) {
      ++out->missing_time;
      continue;
    }
    CheckTimeOrder(csv, t, previous);
    previous = TimeMark{t, csv.line()};
    if (out->first.line == 0) out->first = previous;
    out->table.t_s.push_back(t);
    PushValues(csv, layout, &out->negatives, &out->table.values);
  }
  out->last = previous;
}

// Receives a file's rows with a time, in file order, in runs: a piece read by a thread (`owned` false: the reader
// reuses its vectors) or the whole file read row by row (`owned` true: the receiver may take the vectors).
using DeliverRows = std::function<void(Table& rows, bool owned)>;

// ReadRows for rules whose rows depend on each other only through the order of time: runs of whole lines are cut
// into pieces that threads read apart (ReadPiece), and the pieces are delivered in file order. At the join a piece
// that failed, whose first stamp is of another kind than the file's (Unix seconds or ISO 8601), or whose first
// time is earlier than the last before it is read again from the state the pieces before it left, as the serial
// read meets it: the error is then the serial read's, at the earliest line.
void ReadRowsInPieces(CsvReader& csv, const RowLayout& layout, const TimeColumnParser& fresh_parser,
                      const ParallelRead& parallel, const DeliverRows& deliver, TableCounts* counts) {
  TimeColumnParser file_parser = fresh_parser;  // The serial read's: its kind is set by the file's first stamp.
  TimeMark previous;
  const unsigned threads = std::max(1u, parallel.threads);
  std::vector<CsvLines> lines;
  std::vector<PieceRows> pieces(2 * static_cast<std::size_t>(threads));  // Two per thread even out their speeds.
  // The pieces' columns are reserved here, on this thread, for rows of 32 bytes or more (as ReadRows guesses): a
  // worker thread that grew them would leave their memory cached in its own heap arena after it ends, resident
  // through the rest of the run. Untouched, the reserve costs nothing.
  const std::size_t rows_guess = parallel.piece_bytes / 32 + 16;
  for (PieceRows& p : pieces) {
    p.table.t_s.reserve(rows_guess);
    p.table.values.resize(layout.columns->size());
    for (std::vector<double>& v : p.table.values) v.reserve(rows_guess);
  }
  while (true) {
    csv.TakeLines(pieces.size(), parallel.piece_bytes, &lines);
    if (lines.empty()) break;
    ParallelFor(lines.size(), threads, nullptr, [&](std::size_t i) {
      PieceRows& p = pieces[i];
      p.parser = fresh_parser;
      p.error = nullptr;
      try {
        ReadPiece(csv.row(), lines[i], layout, *p.parser, TimeMark{}, &p);
      } catch (...) {
        p.error = std::current_exception();
      }
    });
    for (std::size_t i = 0; i < lines.size(); ++i) {
      PieceRows& p = pieces[i];
      const TimeColumnParser::Kind kind = p.parser->kind();
      const bool kind_agrees = kind == TimeColumnParser::Kind::kUnknown ||
                               file_parser.kind() == TimeColumnParser::Kind::kUnknown || kind == file_parser.kind();
      const bool in_order = p.first.line == 0 || !(p.first.t_s < previous.t_s);
      if (p.error || !kind_agrees || !in_order) {
        ReadPiece(csv.row(), lines[i], layout, file_parser, previous, &p);
      } else if (file_parser.kind() == TimeColumnParser::Kind::kUnknown) {
        file_parser = *p.parser;  // The file's first stamp was in this piece.
      }
      if (p.first.line != 0) previous = p.last;
      counts->rows += p.rows;
      counts->missing_time += p.missing_time;
      counts->negatives += p.negatives;
      deliver(p.table, false);
    }
  }
  // The pieces' memory may stay with the allocator when they go (whose threshold for giving large blocks back to
  // the system rises as large blocks are freed): given back here, it is not resident through the rest of the run.
  for (PieceRows& p : pieces) {
    ReleasePages(p.table.t_s.data(), p.table.t_s.capacity() * sizeof(double));
    for (const std::vector<double>& v : p.table.values) ReleasePages(v.data(), v.capacity() * sizeof(double));
  }
}

// A table's vectors reserved for `rows` rows and advised into 2 MB pages: a long file's vectors then neither regrow
// nor fault in 4 KB pages. Untouched, the reserve costs nothing.
void ReserveRows(std::size_t columns, std::size_t rows, Table* table) {
  table->values.resize(columns);
  ReserveInHugePages(&table->t_s, rows);
  for (auto& v : table->values) ReserveInHugePages(&v, rows);
}

// The rows of `csv` one by one, as ReadRows describes, to `deliver`, counted in *n. Where no rule ties a row to those
// after it (no spreading of whole seconds, no line numbers kept), a long file goes in runs of kRunRows, so that its
// whole table of doubles (64 bytes a row of a year's epochs.csv, 1 GB) is never resident at once, as the read in
// pieces does; otherwise, and for a file of one run, the whole table, which the receiver may take.
void ReadRowsOneByOne(CsvReader& csv, const RowLayout& layout, TimeColumnParser& time_parser, const RowRules& rules,
                      const DeliverRows& deliver, TableCounts* n) {
  const std::string& path = csv.path();
  const bool in_runs = std::lround(rules.rate_hz) == 0 && !rules.keep_lines;
  Table table;
  ReserveRows(layout.columns->size(), in_runs ? std::min(kRunRows, RowsGuess(path)) : RowsGuess(path), &table);
  bool delivered = false;
  std::vector<std::size_t> skip = rules.skip_lines;
  std::sort(skip.begin(), skip.end());
  std::size_t next_skip = 0;
  RowFilters filters(csv, rules.filters);
  TimeMark previous;
  SecondSpreader spreader(static_cast<int>(std::lround(rules.rate_hz)));
  std::string joined;
  while (csv.NextRow()) {
    if (next_skip < skip.size()) {
      while (next_skip < skip.size() && skip[next_skip] < csv.line()) ++next_skip;
      if (next_skip < skip.size() && skip[next_skip] == csv.line()) {
        ++n->skipped;
        continue;
      }
    }
    if (!filters.Keep(csv)) {
      ++n->filtered;
      continue;
    }
    ++n->rows;
    double t = RowTime(csv, layout.time_index, time_parser, path, &joined);
    if (std::isnan(t)) {
      ++n->missing_time;
      continue;
    }
    CheckTimeOrder(csv, t, previous);
    previous = TimeMark{t, csv.line()};
    if (spreader.on()) t = spreader.Place(t, csv, &table.t_s);
    table.t_s.push_back(t);
    if (rules.keep_lines) table.line.push_back(csv.line());
    PushValues(csv, layout, &n->negatives, &table.values);
    if (in_runs && table.t_s.size() == kRunRows) {
      deliver(table, false);
      table.t_s.clear();
      for (std::vector<double>& v : table.values) v.clear();
      delivered = true;
    }
  }
  spreader.Finish(&table.t_s);
  n->shifted_seconds = spreader.shifted_seconds();
  if (n->rows == 0 && n->filtered > 0) filters.ThrowNothingKept(path, n->filtered);
  if (!delivered || !table.t_s.empty()) deliver(table, !delivered);
}

// Every row of `csv` with a time, with `wanted`'s columns, to `deliver` (times in file order, spread when
// rules.rate_hz is set), the rows of rules.skip_lines left out; adds what it counted to *counts. Throws InputError
// for time that goes back, for bad whole-second stamps, for a value out of range, and for a file without data rows.
void ReadRows(CsvReader& csv, const TableColumns& wanted, const RowRules& rules, const DeliverRows& deliver,
              TableCounts* counts) {
  const std::string& path = csv.path();
  const std::vector<ColumnSpec>& columns = wanted.values;
  RowLayout layout;
  for (const std::string& c : wanted.time) layout.time_index.push_back(csv.RequireColumn(c));
  layout.columns = &columns;
  layout.index = ColumnIndices(csv, columns, rules);
  TimeColumnParser time_parser(wanted.time_format, path + ": ", ClockZone(rules.time_zone, path + ": "),
                               rules.dialect.decimal_comma);

  // Only the order of time ties rows together when no rule spreads, skips, filters or keeps lines, nor a clock
  // zone carries one stamp's mapping to the next: such a file can be read in pieces.
  const bool in_pieces = rules.parallel.threads > 1 && std::lround(rules.rate_hz) == 0 && rules.skip_lines.empty() &&
                         rules.filters.empty() && !rules.keep_lines && ClockZone(rules.time_zone, path + ": ").is_utc();
  if (in_pieces) {
    ReadRowsInPieces(csv, layout, time_parser, rules.parallel, deliver, counts);
  } else {
    ReadRowsOneByOne(csv, layout, time_parser, rules, deliver, counts);
  }
  if (counts->rows == 0) {
    throw InputError(At(path, 0, "the file has a header but no data rows; add rows or remove the file from the "
                                 "description"));
  }
}

// What compaction carries from one run of rows to the next.
struct CompactState {
  std::size_t kept = 0;      // Rows kept so far, over every run.
  double last_t_s = kNaN;    // The time of the last row kept.
};

// Compaction of one run of rows, in place: drops rows missing a required value and exact duplicates of the previous
// kept row's time (in this run or the one before); counts gaps.
void CompactRows(const std::vector<ColumnSpec>& columns, const RowRules& rules, Table* rows, CompactState* state,
                 TableCounts* n) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < rows->t_s.size(); ++i) {
    bool complete = true;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].required && std::isnan(rows->values[c][i])) complete = false;
    }
    if (!complete) {
      ++n->missing_value;
      continue;
    }
    if (state->kept > 0) {
      const double step = rows->t_s[i] - state->last_t_s;
      if (step == 0.0) {
        ++n->duplicates;
        continue;
      }
      if (rules.gap_s > 0.0 && step > rules.gap_s) {
        ++n->gaps;
        n->longest_gap_s = std::max(n->longest_gap_s, step);
      }
    }
    state->last_t_s = rows->t_s[i];
    ++state->kept;
    rows->t_s[kept] = rows->t_s[i];
    for (auto& v : rows->values) v[kept] = v[i];
    if (!rows->line.empty()) rows->line[kept] = rows->line[i];
    ++kept;
  }
  rows->t_s.resize(kept);
  if (!rows->line.empty()) rows->line.resize(kept);
  for (auto& v : rows->values) v.resize(kept);
  n->kept = state->kept;
}

// Adds what was counted to the read report, with a note for each kind of row dropped or changed.
void ReportCounts(const std::string& path, const RowRules& rules, const TableCounts& n, ReadReport* report) {
  report->rows_read += n.rows;
  const std::size_t dropped_nan = n.missing_time + n.missing_value;
  report->nan_rows_dropped += dropped_nan;
  report->duplicate_rows_dropped += n.duplicates;
  report->gaps += n.gaps;
  report->longest_gap_s = std::max(report->longest_gap_s, n.longest_gap_s);
  const std::string name = path + " (" + rules.stream + ")";
  if (n.filtered > 0) {
    report->notes.push_back(path + ": left out " + std::to_string(n.filtered) + " row(s) of other " +
                            (rules.filters.size() == 1 ? rules.filters[0].what + "s" : std::string("animals or sensors")));
  }
  if (n.skipped > 0) {
    report->notes.push_back(name + ": skipped " + std::to_string(n.skipped) + " line(s) listed in skip_lines");
  }
  if (dropped_nan > 0) {
    report->notes.push_back(name + ": dropped " + std::to_string(dropped_nan) +
                            " row(s) with a missing time or required value");
  }
  if (n.duplicates > 0) {
    std::string note = name + ": dropped " + std::to_string(n.duplicates) + " row(s) repeating the previous row's time";
    // Most rows sharing a stamp is a logger that stamps whole seconds, not a few repeated rows: dropping them leaves
    // one sample a second of a faster stream.
    if (rules.rate_hz <= 0.0 && 2 * n.duplicates > n.rows) {
      note += " (" + Formatted("%.0f", 100.0 * static_cast<double>(n.duplicates) / static_cast<double>(n.rows)) +
              " % of its rows: a logger that stamps whole seconds writes that; give its rate_hz in the stream's "
              "section, docs/formats.md, so that each second's rows are spread across it)";
      report->warnings.push_back(note);
    } else {
      report->notes.push_back(note);
    }
  }
  if (n.gaps > 0) {
    report->notes.push_back(name + ": " + std::to_string(n.gaps) + " gap(s) longer than " +
                            Formatted("%g", rules.gap_s) + " s (longest " + Formatted("%.1f", n.longest_gap_s) +
                            " s); data kept, no epoch spans a gap");
  }
  if (n.negatives > 0) {
    report->notes.push_back(name + ": " + std::to_string(n.negatives) +
                            " negative speed/course/accuracy value(s) read as missing (this format writes -1)");
  }
  const int rate = static_cast<int>(std::lround(rules.rate_hz));
  if (rate > 0) {
    report->notes.push_back(name + ": whole-second stamps spread at " + std::to_string(rate) + " Hz" +
                            (n.shifted_seconds > 0 ? "; " + std::to_string(n.shifted_seconds) +
                                                         " partial first second(s) of a run aligned to end"
                                                   : ""));
  }
}

// Reads `path` after the rules and hands each run of compacted rows to `take`, then reports what was counted.
void ReadCompacted(const std::string& path, const TableColumns& wanted, const RowRules& rules, ReadReport* report,
                   const DeliverRows& take) {
  CsvReader csv(path, rules.dialect);
  TableCounts counts;
  CompactState state;
  ReadRows(csv, wanted, rules,
           [&](Table& rows, bool owned) {
             CompactRows(wanted.values, rules, &rows, &state, &counts);
             take(rows, owned);
           },
           &counts);
  ReportCounts(path, rules, counts, report);
  if (counts.kept == 0) {
    throw InputError(At(path, 0, "no usable rows: every row lacks a time or a required value"));
  }
}

}  // namespace

std::size_t RowsGuess(const std::string& path) {
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  return static_cast<std::size_t>((error ? 0 : bytes) / 32 + 16);
}

Table ReadTable(const std::string& path, const TableColumns& wanted, const RowRules& rules, ReadReport* report) {
  Table table;
  bool reserved = false;
  ReadCompacted(path, wanted, rules, report, [&](Table& rows, bool owned) {
    if (owned) {
      table = std::move(rows);  // The whole file, read row by row (and reserved as it was read): nothing to join.
      return;
    }
    if (!reserved) {  // The first piece.
      ReserveRows(wanted.values.size(), RowsGuess(path), &table);
      reserved = true;
    }
    table.t_s.insert(table.t_s.end(), rows.t_s.begin(), rows.t_s.end());
    for (std::size_t c = 0; c < rows.values.size(); ++c) {
      table.values[c].insert(table.values[c].end(), rows.values[c].begin(), rows.values[c].end());
    }
  });
  return table;
}

void ReadTableInRuns(const std::string& path, const TableColumns& wanted, const RowRules& rules, ReadReport* report,
                     const std::function<void(const RowsView&)>& sink) {
  ReadCompacted(path, wanted, rules, report, [&](Table& rows, bool owned) {
    // The whole file read row by row is handed on a slab at a time, each slab given back as soon as the sink has
    // it, so that the rows and what the sink makes of them are not resident together.
    const std::size_t n = rows.t_s.size();
    const std::size_t step = owned ? kRunRows : std::max<std::size_t>(n, 1);
    for (std::size_t lo = 0; lo < n; lo += step) {
      const std::size_t hi = std::min(n, lo + step);
      RowsView view;
      view.t_s = rows.t_s.data() + lo;
      view.size = hi - lo;
      for (const std::vector<double>& v : rows.values) view.values.push_back(v.data() + lo);
      sink(view);
      if (owned) {
        ReleasePages(rows.t_s.data() + lo, view.size * sizeof(double));
        for (const std::vector<double>& v : rows.values) ReleasePages(v.data() + lo, view.size * sizeof(double));
      }
    }
  });
}

}  // namespace reckon::table_reader
