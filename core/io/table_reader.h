// The row rules of readers.h applied once for every stream reader (readers.cc): a CSV file's rows into columns of
// numbers with their times, checked (time order, valid ranges), compacted (missing values, duplicates) and
// counted. A file whose rows depend on each other only through the order of their times is read in pieces by
// threads (RowRules::parallel), with the rows and errors of the serial read.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/io/readers.h"
#include "core/io/row_filters.h"

namespace reckon::table_reader {

// One value column of a table, as the stream readers declare it.
struct ColumnSpec {
  std::string name;
  bool required = true;
  ValueRange range;  // Valid values in the file's own units (core/io/ranges.h).
  std::string unit;  // For messages.
  std::string hint = "correct the row, or list its line in the stream's skip_lines";
  bool negative_means_missing = false;  // phyphox writes -1 for "no value".
};

// How ReadTable treats rows.
struct RowRules {
  std::string stream;                  // For notes.
  double rate_hz = 0.0;                // Whole-second spreading; 0 = off.
  double gap_s = 0.0;                  // <= 0: gaps are not counted.
  bool require_named_columns = true;   // Optional columns that are named must exist.
  std::vector<std::size_t> skip_lines; // Any order.
  std::vector<RowFilter> filters;      // A filter whose column the file lacks keeps every row.
  std::string time_zone;               // The clock's zone for calendar stamps (ClockZone); "" = UTC.
  CsvDialect dialect;                  // Delimiter and decimal mark.
  bool keep_lines = false;             // Table::line is filled, so that a later check can name a row's line.
  ParallelRead parallel;               // Threads for the rows that do not depend on each other (ReadRowsInPieces).
};


// Columns of numbers with their times, after the row rules.
struct Table {
  std::vector<double> t_s;
  std::vector<std::vector<double>> values;  // One vector per ColumnSpec, NaN where an optional value is missing.
  std::vector<std::size_t> line;            // Each row's file line, when RowRules::keep_lines (GPS: few rows).
};

// The columns a reader asks of a file.
struct TableColumns {
  std::vector<std::string> time;   // The time column(s), joined by spaces when there are several.
  std::string time_format;         // "" detects Unix seconds or ISO 8601.
  std::vector<ColumnSpec> values;  // The value columns, in the order of Table::values.
};

/// A rough upper bound of the rows of the file at `path` from its size (rows of 32 bytes or more; 16 where the size
/// cannot be had), for a vector reserved before a read fills it: untouched, the reserve costs nothing, and a file of
/// shorter rows makes the vector regrow.
std::size_t RowsGuess(const std::string& path);

/// Every row of `path`, the `wanted` columns, after `rules`, compacted, with what was dropped or changed added to
/// *report. Throws InputError naming the file and line for a row that cannot be read, time that goes back, a value
/// out of range, and for a file without usable rows.
Table ReadTable(const std::string& path, const TableColumns& wanted, const RowRules& rules, ReadReport* report);

// A run of consecutive rows of a table after the row rules, in file order: pointers into the reader's own
// vectors, valid only during the sink's call.
struct RowsView {
  const double* t_s = nullptr;
  std::vector<const double*> values;  // One per ColumnSpec.
  std::size_t size = 0;
};

// Rows per run where a file read row by row is handed on (ReadTableInRuns): 512 KiB of each column.
constexpr std::size_t kRunRows = std::size_t{1} << 16;

/// ReadTable without the whole table: the same rows, checks, notes and errors, handed to `sink` a run at a time (a
/// piece read by a thread, or kRunRows of a file read row by row). A reader that turns rows into its own records
/// then never holds the file's columns beside them: for a year of on-collar epochs that is 1 GB of columns not
/// filled, copied and given back (docs/performance.md, "The epochs read in runs"). The sink may be called before
/// a later row's error is thrown.
void ReadTableInRuns(const std::string& path, const TableColumns& wanted, const RowRules& rules, ReadReport* report,
                     const std::function<void(const RowsView&)>& sink);

}  // namespace reckon::table_reader
