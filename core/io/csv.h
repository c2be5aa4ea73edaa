// A fast CSV reader for the collar files: the file is read in blocks into one bounded buffer and rows are handed
// out as string_views into it, so that a day of 50 Hz data parses without a copy or an iostream per field, and a
// year of epochs (1 GB of text) never has its whole text in memory.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reckon {

/// Parses one numeric field. Returns true and sets *value on success; an empty field, `NaN` or `NA` (any case,
/// surrounding blanks allowed) is "missing" and gives NaN. A leading `+` is accepted. Returns false for anything
/// else, including infinities (a sensor value is never infinite).
bool ParseCsvNumber(std::string_view field, double* value);

/// True if the field is empty, `NaN` or `NA` (the spellings of "missing" in reckon's formats and phyphox/R exports).
bool IsMissingField(std::string_view field);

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

/// One row of a CSV file split into its fields, with what names it in messages (file, line, header): the splitting
/// and field rules that CsvReader applies to each line of a file, and CsvLineRows to each line of a piece of one
/// that threads parse apart (core/io/table_reader.cc), so that both give the same fields and the same errors.
class CsvRow {
 public:
  /// `header` (may be null until the header is read) must outlive the row.
  CsvRow(std::string path, CsvDialect dialect, const std::vector<std::string>* header)
      : path_(std::move(path)), dialect_(dialect), header_(header) {}

  /// Splits one line (without its '\n'; a final '\r' is dropped) as the file's line `line`. Returns false for a
  /// blank or comment line. Throws InputError "FILE:LINE: ..." for a quoted field without its closing quote or
  /// with text after it. The fields are views into `text` (or into the row, for a quoted field with "" inside),
  /// valid until the next Split.
  /// A data row with more fields than the header's columns is refused unless the extra fields are empty (trailing
  /// separators).
  bool Split(std::string_view text, std::size_t line);
  /// Leaves the row without fields (the end of the file).
  void Clear() { fields_.clear(); }

  const std::string& path() const { return path_; }
  const CsvDialect& dialect() const { return dialect_; }
  const std::vector<std::string>& header() const;
  /// 1-based line number of the row.
  std::size_t line() const { return line_; }
  /// Number of fields of the row.
  std::size_t size() const { return fields_.size(); }
  /// All fields (for the header).
  const std::vector<std::string_view>& fields() const { return fields_; }
  /// Field `column`, unquoted. Throws InputError naming file:line if the row is too short.
  std::string_view Field(std::size_t column) const;
  /// Field `column` as a number (NaN when missing). Throws InputError "FILE:LINE: column 'x': cannot read 'abc'
  /// as a number; ..." when it is neither a number nor missing.
  double Number(std::size_t column) const;
  /// "FILE:LINE: what" for the row.
  std::string Where(const std::string& what) const;

 private:
  void CheckExtraFieldsEmpty() const;
  std::string path_;
  CsvDialect dialect_;
  const std::vector<std::string>* header_;
  std::size_t line_ = 0;
  std::vector<std::string_view> fields_;
  std::deque<std::string> unescaped_;  // Storage for quoted fields that contained "" (rare); stable addresses.
};

/// A run of whole lines of a CSV file in memory, and the file's number of its first line.
struct CsvLines {
  std::string_view text;       ///< Whole lines, each ending in '\n' but perhaps the file's last.
  std::size_t first_line = 0;  ///< 1-based file line of text's first line.
};

/// The rows of a CsvLines, as CsvReader gives a file's (same fields, line numbers and errors), for a thread that
/// parses a piece of a file while others parse the rest.
class CsvLineRows {
 public:
  /// `prototype` gives the file's path, dialect and header (it must outlive this).
  CsvLineRows(const CsvRow& prototype, CsvLines lines)
      : row_(prototype.path(), prototype.dialect(), &prototype.header()), lines_(lines) {}

  /// Advances to the next data row; false at the end of the lines. Comment and blank lines are skipped.
  bool NextRow();
  const std::string& path() const { return row_.path(); }
  const std::vector<std::string>& header() const { return row_.header(); }
  std::size_t line() const { return row_.line(); }
  std::size_t size() const { return row_.size(); }
  std::string_view Field(std::size_t column) const { return row_.Field(column); }
  double Number(std::size_t column) const { return row_.Number(column); }
  std::string Where(const std::string& what) const { return row_.Where(what); }

 private:
  CsvRow row_;
  CsvLines lines_;
  std::size_t pos_ = 0;        // Offset of the next unsplit line in lines_.text.
  std::size_t next_line_ = 0;  // Lines of lines_ passed.
};

/// A CSV file read row by row, a block at a time.
///
/// Rules (docs/formats.md): comma separated (or the dialect's delimiter); the first non-comment, non-blank line is
/// the header; lines starting with `#` and blank lines are skipped everywhere; a field may be double-quoted (a
/// doubled `""` inside is one quote, a comma inside is data); a quoted field does not span lines; `\r\n` line ends
/// are accepted. Columns are looked up by their exact (case-sensitive) header name.
///
/// The buffer holds `block_bytes` (more only while one line is longer than that): a row is always whole in it,
/// because the unread tail of a block moves to the front before the next block is read after it. The views that
/// Field() returns are valid until the next NextRow().
class CsvReader {
 public:
  /// 1 MiB: read() calls are then too few to matter (a thousand per GB), and the buffer stays in the caches.
  static constexpr std::size_t kDefaultBlockBytes = std::size_t{1} << 20;

  /// Opens the file and reads up to its header. Throws InputError naming the path if it cannot be opened, is
  /// empty, or has no header line. `block_bytes` is the read size (tests use a few bytes to put every boundary
  /// inside a row).
  explicit CsvReader(std::string path, CsvDialect dialect = {}, std::size_t block_bytes = kDefaultBlockBytes);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  /// The current row (its path, dialect and header are what a CsvLineRows of this file needs).
  const CsvRow& row() const { return row_; }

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
  std::size_t line() const { return row_.line(); }
  /// Number of fields of the current row.
  std::size_t size() const { return row_.size(); }
  /// Field `column` of the current row, unquoted. Throws InputError naming file:line if the row is too short.
  std::string_view Field(std::size_t column) const { return row_.Field(column); }
  /// Field `column` as a number (NaN when missing). Throws InputError "FILE:LINE: column 'x': cannot read 'abc'
  /// as a number; ..." when it is neither a number nor missing.
  double Number(std::size_t column) const { return row_.Number(column); }

  /// "FILE:LINE: what" for the current row.
  std::string Where(const std::string& what) const { return row_.Where(what); }

  /// The next run of whole lines, cut into `pieces` pieces of about `piece_bytes` each (each ends at a line's end;
  /// fewer pieces at the end of the file, none after it), for threads to parse apart (CsvLineRows) instead of
  /// NextRow(). The views are valid until the next TakeLines() or NextRow(); the current row is left empty.
  /// The buffer grows to hold the run (pieces * piece_bytes, or more for a line longer than that).
  void TakeLines(std::size_t pieces, std::size_t piece_bytes, std::vector<CsvLines>* out);

  /// Size of the file in bytes when it was opened (what a reader sizes its columns from).
  std::size_t bytes() const { return file_bytes_; }

 private:
  // The open file, closed at its end or when the reader goes (also when the constructor throws).
  struct File {
    int fd = -1;
    File() = default;
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    ~File() { Close(); }
    void Close();
  };

  // Moves the unread bytes to the front of the buffer (doubling it when they fill it) and reads after them.
  // Returns false at the end of the file, when nothing more was read.
  bool Refill();

  std::string path_;
  CsvDialect dialect_;
  File file_;
  std::size_t file_bytes_ = 0;
  std::unique_ptr<char[]> buffer_;  // Not zero-filled: read() fills what is used.
  std::size_t capacity_ = 0;        // Bytes of buffer_.
  std::size_t end_ = 0;             // Bytes of buffer_ holding data; [pos_, end_) is unread.
  bool at_end_ = false;             // read() returned 0: end_ is the end of the file.
  std::size_t pos_ = 0;   // Offset of the next unread line in buffer_.
  std::size_t line_ = 0;  // 1-based number of the last line split or handed out.
  std::vector<std::string> header_;
  CsvRow row_;
};

}  // namespace reckon
