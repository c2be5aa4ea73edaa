// A fast CSV reader for the collar files: the whole file is read at once and rows are handed out as string_views
// into that buffer, so that a day of 50 Hz data parses without a copy or an iostream per field.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace reckon {

/// Parses one numeric field. Returns true and sets *value on success; an empty field, `NaN` or `NA` (any case,
/// surrounding blanks allowed) is "missing" and gives NaN. A leading `+` is accepted. Returns false for anything
/// else, including infinities (a sensor value is never infinite).
bool ParseCsvNumber(std::string_view field, double* value);

/// True if the field is empty, `NaN` or `NA` (the spellings of "missing" in reckon's formats and phyphox/R exports).
bool IsMissingField(std::string_view field);

/// Asks the kernel to back [p, p + bytes) with huge pages where it can (Linux transparent huge pages in "madvise"
/// mode); a no-op elsewhere. Filling a fresh 160 MB buffer otherwise costs ~40,000 page faults, which on a
/// virtual machine take longer than parsing the data.
void AdviseHugePages(const void* p, std::size_t bytes);

/// How a vendor's CSV separates fields and writes decimals (docs/formats.md, "format = \"columns\""): Excel in a
/// German or French locale writes `;` between fields and `1,5` for one and a half; some loggers write tabs.
struct CsvDialect {
  char delimiter = ',';        ///< ',', ';' or '\t'.
  bool decimal_comma = false;  ///< Numbers are written 1,5 (only with a ';' or tab delimiter).

  /// True for one of the combinations above; otherwise *error says what is allowed.
  bool IsValid(std::string* error) const;
};

/// The dialect a description's words give: delimiter "," ";" "\t" or "tab", decimal "." or ",". Returns false with
/// *error naming what is allowed for anything else.
bool ParseCsvDialect(const std::string& delimiter, const std::string& decimal, CsvDialect* dialect,
                     std::string* error);

/// A CSV file in memory, read row by row.
///
/// Rules (docs/formats.md): comma separated (or the dialect's delimiter); the first non-comment, non-blank line is
/// the header; lines starting with `#` and blank lines are skipped everywhere; a field may be double-quoted (a
/// doubled `""` inside is one quote, a comma inside is data); a quoted field does not span lines; `\r\n` line ends
/// are accepted. Columns are looked up by their exact (case-sensitive) header name.
class CsvReader {
 public:
  /// Reads the file in one read. Throws InputError naming the path if it cannot be opened, is empty, or has no
  /// header line.
  explicit CsvReader(std::string path, CsvDialect dialect = {});

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }

  /// Index of the column named exactly `name`, or -1.
  int FindColumn(std::string_view name) const;
  /// Index of the first header (in the order of `candidates`) that matches one of the names, or -1. Used where
  /// one quantity has several spellings (phyphox's older and newer headers).
  int FindAnyColumn(const std::vector<std::string>& candidates) const;
  /// As FindColumn, but throws InputError "FILE: no column 'x' (columns found: ...)" when it is absent.
  std::size_t RequireColumn(std::string_view name) const;
  /// As FindAnyColumn, but throws InputError listing the candidates and the columns found.
  std::size_t RequireAnyColumn(const std::vector<std::string>& candidates) const;
  /// The header names joined for messages: "'a', 'b', 'c'".
  std::string ColumnList() const;

  /// Advances to the next data row; false at the end of the file. Comment and blank lines are skipped.
  bool NextRow();
  /// 1-based line number of the current row (of the header before the first NextRow()).
  std::size_t line() const { return line_; }
  /// Number of fields of the current row.
  std::size_t size() const { return fields_.size(); }
  /// Field `column` of the current row, unquoted. Throws InputError naming file:line if the row is too short.
  std::string_view Field(std::size_t column) const;
  /// Field `column` as a number (NaN when missing). Throws InputError "FILE:LINE: column 'x': cannot read 'abc'
  /// as a number; ..." when it is neither a number nor missing.
  double Number(std::size_t column) const;

  /// "FILE:LINE: what" for the current row.
  std::string Where(const std::string& what) const;

  /// Size of the file in bytes.
  std::size_t bytes() const { return data_.size(); }

 private:
  // Splits the line [begin, end) into fields_; returns false for a comment or blank line.
  bool SplitLine(std::size_t begin, std::size_t end);

  std::string path_;
  CsvDialect dialect_;
  std::unique_ptr<char[]> buffer_;  // The file's bytes (not zero-filled first: a day of data is ~160 MB).
  std::string_view data_;           // View of buffer_.
  std::size_t pos_ = 0;   // Offset of the next unread line.
  std::size_t line_ = 0;  // 1-based number of the current line.
  std::vector<std::string> header_;
  std::vector<std::string_view> fields_;
  std::deque<std::string> unescaped_;  // Storage for quoted fields that contained "" (rare); stable addresses.
};

}  // namespace reckon
