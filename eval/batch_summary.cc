// The batch summary: one CSV row per deployment and method, written the same whether the batch ran in one process
// or in shards, and the table printed at the end.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "eval/batch.h"
#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/output.h"

namespace reckon {
namespace {

const std::vector<std::string_view> kColumns = {"index", "id",     "method", "status", "epochs",
                                                "fixes", "points", "rms_m",  "dp",     "cv_rms_m", "reason"};

// A field as CSV text: quoted when it holds a comma or a quote (CsvReader reads it back unquoted).
std::string Quoted(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string q = "\"";
  for (char ch : text) {
    if (ch == '"') q.push_back('"');
    q.push_back(ch);
  }
  return q + "\"";
}

std::size_t Count(const CsvReader& csv, std::size_t column) {
  const double v = csv.Number(column);
  if (!(v >= 0.0) || v != std::floor(v)) {
    throw InputError(csv.Where("column '" + std::string(kColumns[column]) + "' must be a count"));
  }
  return static_cast<std::size_t>(v);
}

std::string Cell(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

void WriteSummary(const std::string& path, const std::string& header_comment, const std::string& extra_comment,
                  const std::vector<BatchRow>& rows) {
  AtomicFile file(path);
  CsvWriter csv(&file);
  csv.Comment(header_comment);
  if (!extra_comment.empty()) csv.Comment(extra_comment);
  csv.Header(kColumns);
  for (const BatchRow& r : rows) {
    csv.Int(static_cast<std::int64_t>(r.index)).Text(Quoted(r.id)).Text(r.method).Text(r.status);
    csv.Int(static_cast<std::int64_t>(r.epochs)).Int(static_cast<std::int64_t>(r.fixes));
    csv.Int(static_cast<std::int64_t>(r.points));
    csv.Fixed(r.rms_m, 3).Fixed(r.dp, 4).Fixed(r.cv_rms_m, 3).Text(Quoted(r.reason));
    csv.EndRow();
  }
  csv.Flush();
  file.Commit();
}

std::vector<BatchRow> ReadSummary(const std::string& path, std::string* header_comment, std::string* extra_comment) {
  header_comment->clear();
  extra_comment->clear();
  {
    // The leading comments describe the batch; CsvReader skips comments, so they are read here.
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line) && line.rfind("# ", 0) == 0) {
      (header_comment->empty() ? *header_comment : *extra_comment) = line.substr(2);
    }
  }
  CsvReader csv(path);
  if (header_comment->empty() || csv.header().size() != kColumns.size()) {
    throw InputError(At(path, 0, "not a summary written by reckon batch (no description, or other columns)"));
  }
  std::vector<std::size_t> col;
  for (std::string_view name : kColumns) col.push_back(csv.RequireColumn(name));
  std::vector<BatchRow> rows;
  while (csv.NextRow()) {
    BatchRow r;
    r.index = Count(csv, col[0]);
    r.id = csv.Field(col[1]);
    r.method = csv.Field(col[2]);
    r.status = csv.Field(col[3]);
    r.epochs = Count(csv, col[4]);
    r.fixes = Count(csv, col[5]);
    r.points = Count(csv, col[6]);
    r.rms_m = csv.Number(col[7]);
    r.dp = csv.Number(col[8]);
    r.cv_rms_m = csv.Number(col[9]);
    r.reason = csv.Field(col[10]);
    rows.push_back(r);
  }
  return rows;
}

void PrintSummaryTable(std::ostream& out, const std::vector<BatchRow>& rows) {
  std::size_t id_width = 10;
  for (const BatchRow& r : rows) id_width = std::max(id_width, r.id.size());
  char buf[512];
  std::snprintf(buf, sizeof buf, "%5s  %-*s  %-8s  %-7s  %9s  %7s  %9s  %8s  %8s  %7s  %8s\n", "#",
                static_cast<int>(id_width), "deployment", "method", "status", "epochs", "fixes", "points", "time_s",
                "rms_m", "D_p", "cv_rms_m");
  out << buf;
  std::size_t failed = 0, skipped = 0;
  for (const BatchRow& r : rows) {
    const std::string status = r.status == "ok" && r.skipped ? "skipped" : r.status;
    std::snprintf(buf, sizeof buf, "%5zu  %-*s  %-8s  %-7s  %9zu  %7zu  %9zu  %8s  %8s  %7s  %8s\n", r.index,
                  static_cast<int>(id_width), r.id.c_str(), r.method.c_str(), status.c_str(), r.epochs, r.fixes,
                  r.points, Cell(r.wall_s, 2).c_str(), Cell(r.rms_m, 2).c_str(), Cell(r.dp, 3).c_str(),
                  Cell(r.cv_rms_m, 1).c_str());
    out << buf;
    failed += r.status != "ok" ? 1 : 0;
    skipped += r.skipped ? 1 : 0;
  }
  out << rows.size() << " run(s): " << rows.size() - failed << " ok (" << skipped << " up to date, skipped), "
      << failed << " failed\n";
  for (const BatchRow& r : rows) {
    if (r.status != "ok") out << "  failed: " << r.id << " " << r.method << ": " << r.reason << "\n";
  }
}

}  // namespace reckon
