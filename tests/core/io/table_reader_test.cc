// The read in pieces (threads parsing runs of whole lines apart, joined in file order) against the serial read, its
// oracle: on-collar epoch files read with pieces of a few bytes, so that a piece boundary falls on every line and
// inside every field, with a fault on every line in turn. Both must give the same epochs, the same counts and notes,
// or the same error (message, file and line).
#include "core/io/table_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/io/readers.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

const char kEpochsHeader[] = "time,vedba_g,acc_x_g,acc_y_g,acc_z_g,mag_x,mag_y,mag_z";

// The data lines of a good file: a duplicate time, a missing VeDBA, a gap, a quoted field, a comment and a blank.
std::vector<std::string> GoodLines(bool iso) {
  std::vector<std::string> times = {"1700000000", "1700000002", "1700000004", "1700000004", "1700000006",
                                    "1700000008", "1700000020", "1700000022", "1700000024", "1700000026"};
  if (iso) {
    times = {"2023-11-14T22:13:20Z", "2023-11-14T22:13:22Z", "2023-11-14T22:13:24Z", "2023-11-14T22:13:24Z",
             "2023-11-14T22:13:26Z", "2023-11-14T22:13:28Z", "2023-11-14T22:13:40Z", "2023-11-14T22:13:42Z",
             "2023-11-14T22:13:44Z", "2023-11-14T22:13:46Z"};
  }
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string vedba = k == 5 ? "NaN" : "0.0" + std::to_string(k + 1);
    lines.push_back(times[k] + "," + vedba + ",0.01,0.02,-0.99," + std::to_string(20 + k) + ".5,1.25,-40");
  }
  lines[7] = times[7] + ",\"0.5\",0.01, \"0.02\" ,-0.99,21,2,-41";
  lines.insert(lines.begin() + 3, "# a comment between rows");
  lines.insert(lines.begin() + 6, "   ");
  return lines;
}

// The file's text: the header and `lines`, each ended by `eol`, the last one too unless !final_newline.
std::string FileText(const std::vector<std::string>& lines, const std::string& eol, bool final_newline) {
  std::string text = std::string(kEpochsHeader) + eol;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    text += lines[i];
    if (final_newline || i + 1 < lines.size()) text += eol;
  }
  return text;
}

// The line with field `k` (0-based) replaced by `value`.
std::string WithField(const std::string& line, std::size_t k, const std::string& value) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
    fields.push_back(line.substr(start, comma - start));
  }
  fields.push_back(line.substr(start));
  if (k < fields.size()) fields[k] = value;
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i > 0 ? "," : "") + fields[i];
  return out;
}

std::string Exact(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

// Everything a read gives, exactly (hexadecimal floats), or its error.
std::string Outcome(const std::string& path, const ParallelRead& parallel) {
  try {
    ReadReport report;
    const std::vector<CollarEpoch> epochs = ReadCollarEpochsCsv(path, &report, 5.0, parallel);
    std::string s;
    for (const CollarEpoch& e : epochs) {
      s += Exact(e.t_s) + " ";
      for (float v : {e.vedba_g, e.mean_acc_g.x, e.mean_acc_g.y, e.mean_acc_g.z, e.mean_mag.x, e.mean_mag.y,
                      e.mean_mag.z}) {
        s += Exact(v) + " ";
      }
      s += "\n";
    }
    s += "rows " + std::to_string(report.rows_read) + " nan " + std::to_string(report.nan_rows_dropped) + " dup " +
         std::to_string(report.duplicate_rows_dropped) + " gaps " + std::to_string(report.gaps) + " longest " +
         Exact(report.longest_gap_s) + "\n";
    for (const std::string& note : report.notes) s += note + "\n";
    return s;
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

// Pieces of 1 byte up to more than the file: a boundary on every line and inside every field, and runs of
// several pieces (two per thread) one after the other.
const std::size_t kPieceBytes[] = {1, 2, 3, 5, 8, 13, 29, 64, 150, std::size_t{2} << 20};

// Expects the read in pieces to give what the serial read gives, for every piece size and 2 or 3 threads.
// Returns the serial outcome.
std::string ExpectAsSerial(const std::string& name, const std::string& text) {
  const std::string path = test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/pieces_" + name + ".csv", text);
  const std::string serial = Outcome(path, ParallelRead{1});
  for (unsigned threads : {2u, 3u}) {
    for (std::size_t piece_bytes : kPieceBytes) {
      EXPECT_EQ(Outcome(path, ParallelRead{threads, piece_bytes}), serial)
          << name << ", " << threads << " threads, pieces of " << piece_bytes << " bytes";
    }
  }
  return serial;
}

TEST(TableReaderTest, GoodFilesReadInPiecesAreTheSerialRead) {
  for (bool iso : {false, true}) {
    for (const char* eol : {"\n", "\r\n"}) {
      for (bool final_newline : {true, false}) {
        const std::string name = std::string(iso ? "iso" : "unix") + (eol[0] == '\r' ? "_crlf" : "_lf") +
                                 (final_newline ? "" : "_no_final_newline");
        const std::string serial = ExpectAsSerial(name, FileText(GoodLines(iso), eol, final_newline));
        EXPECT_EQ(serial.find("error"), std::string::npos) << serial;  // The oracle read them.
        EXPECT_NE(serial.find("rows 10 nan 1 dup 1 gaps 1"), std::string::npos) << serial;
      }
    }
  }
}

TEST(TableReaderTest, AFaultOnAnyLineGivesTheSerialReadsError) {
  // Each fault on each line in turn; where a fault is no error (a missing time), the rows must agree instead.
  const std::vector<std::pair<std::string, std::function<std::string(const std::string&)>>> faults = {
      {"bad_time", [](const std::string& l) { return WithField(l, 0, "17000x0000"); }},
      {"bad_number", [](const std::string& l) { return WithField(l, 1, "0.0.1"); }},
      {"bad_last_number", [](const std::string& l) { return WithField(l, 7, "abc"); }},
      {"out_of_range", [](const std::string& l) { return WithField(l, 5, "1e300"); }},
      {"time_back", [](const std::string& l) { return WithField(l, 0, "1600000000"); }},
      {"time_back_a_little", [](const std::string& l) { return WithField(l, 0, "1700000003"); }},
      {"iso_among_unix", [](const std::string& l) { return WithField(l, 0, "2023-11-14T22:13:30Z"); }},
      {"missing_time", [](const std::string& l) { return WithField(l, 0, ""); }},
      {"missing_time_and_bad_value", [](const std::string& l) { return WithField(WithField(l, 0, "NA"), 2, "x"); }},
      {"missing_field", [](const std::string& l) { return l.substr(0, l.rfind(',')); }},
      {"unclosed_quote", [](const std::string& l) { return "\"" + l; }},
      {"text_after_quote", [](const std::string& l) { return WithField(l, 3, "\"0.1\"x"); }},
      {"crlf", [](const std::string& l) { return l + "\r"; }},
      {"comment", [](const std::string& l) { return "#" + l; }},
      {"blank", [](const std::string&) { return std::string(); }},
  };
  std::size_t errors = 0;
  for (const auto& [fault, apply] : faults) {
    const std::vector<std::string> good = GoodLines(false);
    for (std::size_t i = 0; i < good.size(); ++i) {
      std::vector<std::string> lines = good;
      lines[i] = apply(lines[i]);
      for (bool final_newline : {true, false}) {
        const std::string name = fault + "_line" + std::to_string(i + 2) + (final_newline ? "" : "_no_newline");
        const std::string serial = ExpectAsSerial(name, FileText(lines, "\n", final_newline));
        errors += serial.rfind("error: ", 0) == 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(errors, 100u);  // Most faults are errors: the comparison covered error messages, not only values.
}

TEST(TableReaderTest, TwoFaultsReportTheEarlierLine) {
  // A fault late in the file is found by a piece that finishes first; the earlier one must still be the error.
  std::vector<std::string> lines = GoodLines(false);
  lines[9] = WithField(lines[9], 1, "late");
  lines[2] = WithField(lines[2], 0, "1600000000");
  const std::string serial = ExpectAsSerial("two_faults", FileText(lines, "\n", true));
  EXPECT_TRUE(test::Contains(serial, "pieces_two_faults.csv:4: time 1600000000.000000")) << serial;
}

TEST(TableReaderTest, StampsOfTheOtherKindAfterMissingTimesNameTheFilesFirstStamp) {
  // The file's first stamp is on line 4 (two missing times before it); a piece that starts with ISO 8601 later
  // is of the other kind, which the serial read reports naming line 4.
  std::vector<std::string> lines = GoodLines(false);
  lines[0] = WithField(lines[0], 0, "");
  lines[1] = WithField(lines[1], 0, "NaN");
  lines[8] = WithField(lines[8], 0, "2023-11-14T22:13:40Z");
  const std::string serial = ExpectAsSerial("kind_after_missing", FileText(lines, "\n", true));
  EXPECT_TRUE(test::Contains(serial, ":10: time '2023-11-14T22:13:40Z' is ISO 8601 but line 4 is Unix seconds"))
      << serial;
}

TEST(TableReaderTest, FilesWithoutRowsGiveTheSerialReadsError) {
  const std::string header_only = ExpectAsSerial("header_only", std::string(kEpochsHeader) + "\n");
  EXPECT_TRUE(test::Contains(header_only, "no data rows")) << header_only;
  ExpectAsSerial("comments_only", std::string(kEpochsHeader) + "\n# one\n\n# two");
  const std::string no_times = ExpectAsSerial("no_times", std::string(kEpochsHeader) + "\n,0.1,0,0,-1,1,1,1\n");
  EXPECT_TRUE(test::Contains(no_times, "no usable rows")) << no_times;
}

// A file of more rows than kRunRows, with missing required values, gaps, and about half the rows repeating the
// time before them in a pattern of period 15: pieces' boundaries fall between a row and its duplicate, so that
// compaction must carry from one run to the next.
std::string LongFileText(std::size_t rows) {
  std::string text = "time,a,b\n";
  double t = 1.7e9;
  for (std::size_t i = 0; i < rows; ++i) {
    const bool missing = i % 9973 == 5;
    const bool repeat = i % 3 == 1 || i % 5 == 2;
    if (!repeat) t += i % 30011 == 3 ? 60.0 : 2.0;
    text += Formatted("%.1f", t) + "," + (missing ? std::string("NaN") : Formatted("%.3f", 0.001 * (i % 1000))) +
            "," + (i % 3 == 0 ? std::string("") : std::to_string(i % 17)) + "\n";
  }
  return text;
}

// The table that ReadTableInRuns' runs make, joined, and the size of each run.
table_reader::Table JoinedRuns(const std::string& path, const std::vector<table_reader::ColumnSpec>& columns,
                               const table_reader::RowRules& rules, ReadReport* report,
                               std::vector<std::size_t>* run_sizes) {
  table_reader::Table joined;
  joined.values.resize(columns.size());
  table_reader::ReadTableInRuns(path, {{"time"}, "", columns}, rules, report, [&](const table_reader::RowsView& rows) {
    run_sizes->push_back(rows.size);
    joined.t_s.insert(joined.t_s.end(), rows.t_s, rows.t_s + rows.size);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      joined.values[c].insert(joined.values[c].end(), rows.values[c], rows.values[c] + rows.size);
    }
  });
  return joined;
}

TEST(TableReaderTest, RowsHandedOnInRunsAreReadTablesRows) {
  // The oracle is ReadTable's serial read, the whole table at once; the runs are read serially and in pieces of
  // 64 KiB.
  const std::string path = test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/runs_long.csv", LongFileText(150000));
  const std::vector<table_reader::ColumnSpec> columns = {{"a", true, ValueRange{0.0, 1.0}, ""},
                                                         {"b", false, ValueRange{0.0, 100.0}, ""}};
  for (unsigned threads : {1u, 2u}) {
    table_reader::RowRules rules;
    rules.stream = "test";
    rules.gap_s = 5.0;
    rules.parallel = ParallelRead{threads, std::size_t{64} << 10};
    table_reader::RowRules serial = rules;
    serial.parallel = ParallelRead{1};
    ReadReport whole_report, runs_report;
    const table_reader::Table whole = table_reader::ReadTable(path, {{"time"}, "", columns}, serial, &whole_report);
    std::vector<std::size_t> run_sizes;
    const table_reader::Table joined = JoinedRuns(path, columns, rules, &runs_report, &run_sizes);
    ASSERT_EQ(joined.t_s.size(), whole.t_s.size()) << threads << " thread(s)";
    EXPECT_LT(whole.t_s.size(), 150000u);  // Rows were dropped: compaction ran.
    EXPECT_TRUE(joined.t_s == whole.t_s) << threads << " thread(s)";
    EXPECT_TRUE(std::equal(joined.values[0].begin(), joined.values[0].end(), whole.values[0].begin()));
    for (std::size_t i = 0; i < whole.t_s.size(); ++i) {  // NaN where b is missing: compared as bits.
      ASSERT_EQ(std::isnan(joined.values[1][i]), std::isnan(whole.values[1][i])) << i;
      if (!std::isnan(whole.values[1][i])) {
        ASSERT_EQ(joined.values[1][i], whole.values[1][i]) << i;
      }
    }
    EXPECT_EQ(runs_report.notes, whole_report.notes);
    EXPECT_EQ(runs_report.duplicate_rows_dropped, whole_report.duplicate_rows_dropped);
    EXPECT_EQ(runs_report.gaps, whole_report.gaps);
    // Never the whole table at once: the serial read in runs of kRunRows rows read (fewer once compacted: 150,000
    // rows make three), the read in pieces a piece at a time.
    EXPECT_GT(run_sizes.size(), 1u) << threads << " thread(s)";
    for (std::size_t n : run_sizes) EXPECT_LE(n, table_reader::kRunRows);
    if (threads == 1) {
      EXPECT_EQ(run_sizes.size(), (150000 + table_reader::kRunRows - 1) / table_reader::kRunRows);
    }
  }
}

TEST(TableReaderTest, TimeGoingBackAfterTheFirstRunsNamesItsLine) {
  // The serial read hands its rows on kRunRows at a time: a fault two runs in still stops the read, naming the file
  // and the line, and the line before it.
  std::string text = LongFileText(150000);
  const std::size_t row = 140000;  // Line row + 2, past two runs of 65,536 rows.
  std::size_t at = 0;
  for (std::size_t line = 0; line < row + 1; ++line) at = text.find('\n', at) + 1;
  text.replace(at, text.find(',', at) - at, "1600000000.0");
  const std::string path = test::WriteTestFile(std::string(RECKON_TEST_TMP) + "/runs_back.csv", text);
  const std::vector<table_reader::ColumnSpec> columns = {{"a", true, ValueRange{0.0, 1.0}, ""}};
  table_reader::RowRules rules;
  rules.stream = "test";
  rules.parallel = ParallelRead{1};
  ReadReport report;
  std::vector<std::size_t> run_sizes;
  try {
    JoinedRuns(path, columns, rules, &report, &run_sizes);
    FAIL() << "a time going back was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":" + std::to_string(row + 2) + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("on line " + std::to_string(row + 1)), std::string::npos) << what;
    EXPECT_NE(what.find("sort the file by time"), std::string::npos) << what;
  }
  EXPECT_EQ(run_sizes.size(), 2u);  // Two runs went on before the fault: the read stopped at it.
}

}  // namespace
}  // namespace reckon
