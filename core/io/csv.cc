// The CSV reader: blocks read into one buffer, then a scan of each line with memchr-speed splitting.
#include "core/io/csv.h"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/io/input_file.h"
#include "core/pages.h"
#include "core/types.h"

namespace reckon {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char ca = a[i], cb = b[i];
    if (ca >= 'A' && ca <= 'Z') ca = static_cast<char>(ca - 'A' + 'a');
    if (cb >= 'A' && cb <= 'Z') cb = static_cast<char>(cb - 'A' + 'a');
    if (ca != cb) return false;
  }
  return true;
}

// 10^k, k = 0..22: each exactly a double (5^22 < 2^53).
constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                  1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// A field of the form [-]digits[.digits] with at most 15 digits in all, as sensor logs write their readings: its
// digits m and decimals k make m/10^k, both exact doubles (m < 10^15 < 2^53), so one IEEE division gives the
// correctly rounded value, the one std::from_chars must give too (Clinger's fast path). False for anything else (an
// exponent, a blank, more digits, "1." or ".5"), which from_chars then reads. A year's epochs are 126 M numbers, and
// from_chars' general path was a third of reading them (docs/performance.md, "Plain decimals read directly").
bool ParsePlainDecimal(const char* first, const char* last, double* value) {
  const bool negative = first != last && *first == '-';
  if (negative) ++first;
  std::uint64_t m = 0;
  int digits = 0, decimals = 0;
  const char* p = first;
  for (; p != last && *p >= '0' && *p <= '9'; ++p, ++digits) m = m * 10 + static_cast<std::uint64_t>(*p - '0');
  if (p == first) return false;  // No digit before the point.
  if (p != last) {
    if (*p != '.') return false;
    const char* fraction = ++p;
    for (; p != last && *p >= '0' && *p <= '9'; ++p, ++digits) m = m * 10 + static_cast<std::uint64_t>(*p - '0');
    decimals = static_cast<int>(p - fraction);
    if (p != last || decimals == 0) return false;
  }
  if (digits > 15) return false;  // m might not be exact; 15 digits always are, and decimals ≤ 15 < 22.
  const double v = static_cast<double>(m) / kExactPow10[decimals];
  *value = negative ? -v : v;
  return true;
}

}  // namespace

bool IsMissingField(std::string_view field) {
  field = Trim(field);
  return field.empty() || EqualsIgnoreCase(field, "nan") || EqualsIgnoreCase(field, "na");
}

bool ParseCsvNumber(std::string_view field, double* value) {
  // Fast path first: the common field is a plain number without blanks.
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return false;
  }
  double v = 0.0;
  if (ParsePlainDecimal(first, last, &v)) {
    *value = v;
    return true;
  }
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc() && ptr == last && first != last) {
    if (std::isfinite(v)) {
      *value = v;
      return true;
    }
    if (std::isnan(v)) {
      *value = kNaN;
      return true;
    }
    return false;  // An infinity.
  }
  // Out of range (|v| > 1.8e308 or below the smallest subnormal) is not a sensor reading: unreadable.
  if (ec == std::errc::result_out_of_range) return false;
  const std::string_view trimmed = Trim(field);
  if (trimmed.size() != field.size()) return ParseCsvNumber(trimmed, value);
  if (IsMissingField(field)) {
    *value = kNaN;
    return true;
  }
  return false;
}

bool CsvDialect::IsValid(std::string* error) const {
  if (delimiter != ',' && delimiter != ';' && delimiter != '\t') {
    *error = "delimiter must be \",\", \";\" or \"\\t\" (tab)";
    return false;
  }
  if (decimal_comma && delimiter == ',') {
    *error = "decimal = \",\" needs a delimiter other than \",\" (a comma cannot separate both fields and decimals)";
    return false;
  }
  return true;
}

bool ParseCsvDialect(const std::string& delimiter, const std::string& decimal, CsvDialect* dialect,
                     std::string* error) {
  CsvDialect d;
  if (delimiter == "tab" || delimiter == "\t") {
    d.delimiter = '\t';
  } else if (delimiter.size() == 1) {
    d.delimiter = delimiter[0];
  } else {
    d.delimiter = '?';  // Refused below.
  }
  if (decimal != "." && decimal != ",") {
    *error = "decimal must be \".\" or \",\"";
    return false;
  }
  d.decimal_comma = decimal == ",";
  if (!d.IsValid(error)) return false;
  *dialect = d;
  return true;
}

CsvReader::~CsvReader() {
  // The buffer may stay with the allocator when it goes (a run of pieces makes it several MiB): given back here,
  // its pages are not resident through the rest of the run.
  ReleasePages(buffer_.get(), capacity_);
}

void CsvReader::File::Close() {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

CsvReader::CsvReader(std::string path, CsvDialect dialect, std::size_t block_bytes)
    : path_(std::move(path)), dialect_(dialect), row_(path_, dialect_, &header_) {
  file_.fd = OpenInputFile(path_);  // Refuses a FIFO or device before a read could block.
  struct stat info;
  if (::fstat(file_.fd, &info) != 0) {
    throw InputError(At(path_, 0, "cannot read the file's size: " + std::string(std::strerror(errno))));
  }
  file_bytes_ = static_cast<std::size_t>(info.st_size);
  capacity_ = std::max<std::size_t>(block_bytes, 1);
  buffer_.reset(new char[capacity_]);
  // Excel's "CSV UTF-8" starts with a byte order mark, which would otherwise become part of the first column name.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  while (end_ < kByteOrderMark.size() && Refill()) {
  }
  if (std::string_view(buffer_.get(), end_).substr(0, 3) == kByteOrderMark) pos_ = kByteOrderMark.size();
  if (pos_ == end_ && !Refill()) {
    throw InputError(At(path_, 0, "the file is empty; expected a header line and data rows"));
  }

  // The header is the first line that is not blank or a comment.
  if (!NextRow()) {
    throw InputError(At(path_, 0, "no header line (the file has only blank or comment lines)"));
  }
  header_.reserve(row_.size());
  for (std::string_view f : row_.fields()) header_.emplace_back(Trim(f));
}

bool CsvReader::Refill() {
  if (at_end_) return false;
  const std::size_t unread = end_ - pos_;
  if (pos_ > 0) {
    std::memmove(buffer_.get(), buffer_.get() + pos_, unread);
    pos_ = 0;
    end_ = unread;
  }
  if (end_ == capacity_) {  // One line longer than the buffer: make room for the rest of it.
    std::unique_ptr<char[]> bigger(new char[2 * capacity_]);
    std::memcpy(bigger.get(), buffer_.get(), end_);
    buffer_ = std::move(bigger);
    capacity_ *= 2;
  }
  while (true) {
    const ssize_t n = ::read(file_.fd, buffer_.get() + end_, capacity_ - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(At(path_, 0, "read error: " + std::string(std::strerror(errno))));
    if (n == 0) {
      at_end_ = true;
      file_.Close();
      return false;
    }
    end_ += static_cast<std::size_t>(n);
    return true;
  }
}

const std::vector<std::string>& CsvRow::header() const {
  static const std::vector<std::string> kNone;
  return header_ != nullptr ? *header_ : kNone;
}

bool CsvRow::Split(std::string_view text, std::size_t line) {
  line_ = line;
  fields_.clear();
  unescaped_.clear();
  const char* base = text.data();
  std::size_t end = text.size();
  if (end > 0 && base[end - 1] == '\r') --end;
  // Blank or comment line?
  std::size_t first = 0;
  while (first < end && (base[first] == ' ' || base[first] == '\t')) ++first;
  if (first == end || base[first] == '#') return false;

  const char delimiter = dialect_.delimiter;
  // Blanks around a quoted field are skipped; a tab is no blank where it separates fields.
  const auto blank = [delimiter](char c) { return c == ' ' || (c == '\t' && delimiter != '\t'); };
  std::size_t i = 0;
  while (true) {
    // Skip blanks before a possible opening quote.
    std::size_t j = i;
    while (j < end && blank(base[j])) ++j;
    if (j < end && base[j] == '"') {
      // Quoted field: up to the closing quote; "" is an escaped quote.
      std::size_t k = j + 1;
      bool escaped = false;
      while (true) {
        const void* q = std::memchr(base + k, '"', end - k);
        if (q == nullptr) {
          throw InputError(Where("a quoted field has no closing quote (quoted fields may not span lines)"));
        }
        k = static_cast<const char*>(q) - base;
        if (k + 1 < end && base[k + 1] == '"') {
          escaped = true;
          k += 2;
          continue;
        }
        break;
      }
      std::string_view inside(base + j + 1, k - j - 1);
      if (escaped) {
        std::string& s = unescaped_.emplace_back();
        s.reserve(inside.size());
        for (std::size_t m = 0; m < inside.size(); ++m) {
          s.push_back(inside[m]);
          if (inside[m] == '"') ++m;  // Skip the second quote of a pair.
        }
        inside = s;
      }
      fields_.push_back(inside);
      // After the closing quote only blanks may come before the separator.
      std::size_t m = k + 1;
      while (m < end && blank(base[m])) ++m;
      if (m == end) break;
      if (base[m] != delimiter) throw InputError(Where("unexpected text after a closing quote"));
      i = m + 1;
    } else {
      const void* c = std::memchr(base + i, delimiter, end - i);
      const std::size_t stop = c == nullptr ? end : static_cast<std::size_t>(static_cast<const char*>(c) - base);
      fields_.emplace_back(base + i, stop - i);
      if (c == nullptr) break;
      i = stop + 1;
    }
  }
  // (The header itself is split before header_ is filled.)
  if (header_ != nullptr && !header_->empty() && fields_.size() > header_->size()) CheckExtraFieldsEmpty();
  return true;
}

void CsvRow::CheckExtraFieldsEmpty() const {
  // Empty fields past the header's columns are trailing separators, which some loggers write on every row. A value
  // there has no column: most likely a separator too many earlier in the row, which shifts every value after it.
  for (std::size_t k = header_->size(); k < fields_.size(); ++k) {
    if (Trim(fields_[k]).empty()) continue;
    throw InputError(Where("the row has " + std::to_string(fields_.size()) + " fields, the header " +
                           std::to_string(header_->size()) + " columns, and field " + std::to_string(k + 1) + " ('" +
                           ShownText(fields_[k]) +
                           "') has no column: a separator too many would shift the values after it; fix the row"));
  }
}

std::string_view CsvRow::Field(std::size_t column) const {
  if (column >= fields_.size()) {
    const std::vector<std::string>& names = header();
    const std::string name = column < names.size() ? names[column] : std::to_string(column + 1);
    throw InputError(Where("the row has " + std::to_string(fields_.size()) + " fields but column '" + name +
                           "' is field " + std::to_string(column + 1) + "; is the line truncated?"));
  }
  return fields_[column];
}

double CsvRow::Number(std::size_t column) const {
  std::string_view f = Field(column);
  std::string dotted;  // Only a decimal-comma file pays for the copy.
  if (dialect_.decimal_comma && f.find(',') != std::string_view::npos) {
    dotted.assign(f);
    std::replace(dotted.begin(), dotted.end(), ',', '.');
    f = dotted;
  }
  double v;
  if (ParseCsvNumber(f, &v)) return v;
  const std::vector<std::string>& names = header();
  const std::string name = column < names.size() ? names[column] : std::to_string(column + 1);
  throw InputError(Where("column '" + name + "': cannot read '" + ShownText(f) +
                         "' as a number; write a decimal number, or leave the field empty (or NaN) for missing"));
}

std::string CsvRow::Where(const std::string& what) const { return At(path_, line_, what); }

bool CsvLineRows::NextRow() {
  const std::string_view text = lines_.text;
  while (pos_ < text.size()) {
    const void* nl = std::memchr(text.data() + pos_, '\n', text.size() - pos_);
    const std::size_t begin = pos_;
    const std::size_t end =
        nl == nullptr ? text.size() : static_cast<std::size_t>(static_cast<const char*>(nl) - text.data());
    pos_ = nl == nullptr ? text.size() : end + 1;
    if (row_.Split(text.substr(begin, end - begin), lines_.first_line + next_line_++)) return true;
  }
  row_.Clear();
  return false;
}

bool CsvReader::NextRow() {
  while (true) {
    const char* base = buffer_.get();
    const void* nl = std::memchr(base + pos_, '\n', end_ - pos_);
    // A line is split only when it is whole: its newline is in the buffer, or the file ends without one.
    if (nl == nullptr && Refill()) continue;
    if (nl == nullptr && pos_ == end_) break;
    const std::size_t begin = pos_;
    const std::size_t end = nl == nullptr ? end_ : static_cast<std::size_t>(static_cast<const char*>(nl) - base);
    pos_ = nl == nullptr ? end_ : end + 1;
    if (row_.Split(std::string_view(base + begin, end - begin), ++line_)) return true;
  }
  row_.Clear();
  return false;
}

void CsvReader::TakeLines(std::size_t pieces, std::size_t piece_bytes, std::vector<CsvLines>* out) {
  out->clear();
  row_.Clear();  // Its views would point into text that moves.
  pieces = std::max<std::size_t>(pieces, 1);
  piece_bytes = std::max<std::size_t>(piece_bytes, 1);
  const std::size_t want = pieces * piece_bytes;
  if (capacity_ < want + 1) {
    // Room for the run and the start of the next line, so that its end is seen without another grow.
    const std::size_t unread = end_ - pos_;
    const std::size_t capacity = std::max(want + 1, capacity_);
    std::unique_ptr<char[]> bigger(new char[capacity]);
    std::memcpy(bigger.get(), buffer_.get() + pos_, unread);
    buffer_ = std::move(bigger);
    capacity_ = capacity;
    pos_ = 0;
    end_ = unread;
  }
  while (end_ - pos_ < want + 1 && Refill()) {
  }
  // The run ends after the last newline within `want` bytes, or after the first one beyond (a long line), or at
  // the end of the file.
  const char* base = buffer_.get();
  std::size_t cut = 0;
  while (true) {
    base = buffer_.get();
    const std::size_t limit = std::min(end_, pos_ + want);
    const void* last = limit > pos_ ? memrchr(base + pos_, '\n', limit - pos_) : nullptr;
    if (last != nullptr) {
      cut = static_cast<std::size_t>(static_cast<const char*>(last) - base) + 1;
      break;
    }
    const void* next = std::memchr(base + limit, '\n', end_ - limit);
    if (next != nullptr) {
      cut = static_cast<std::size_t>(static_cast<const char*>(next) - base) + 1;
      break;
    }
    if (!Refill()) {
      cut = end_;  // The file's last line, without a newline (or nothing left).
      break;
    }
  }
  base = buffer_.get();
  for (std::size_t start = pos_; start < cut;) {
    std::size_t stop = cut;
    if (cut - start > piece_bytes) {
      const void* nl = std::memchr(base + start + piece_bytes - 1, '\n', cut - (start + piece_bytes - 1));
      if (nl != nullptr) stop = static_cast<std::size_t>(static_cast<const char*>(nl) - base) + 1;
    }
    const std::string_view text(base + start, stop - start);
    out->push_back({text, line_ + 1});
    line_ += static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + (text.back() != '\n' ? 1 : 0);
    start = stop;
  }
  pos_ = cut;
}

int CsvReader::FindColumn(std::string_view name) const {
  int found = -1;
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] != name) continue;
    // A column reckon reads, named twice: either could be meant, and taking the first would be a silent guess.
    if (found >= 0) {
      throw InputError(At(path_, 1, "column '" + ShownText(name) + "' appears twice in the header (fields " +
                                        std::to_string(found + 1) + " and " + std::to_string(i + 1) +
                                        "); rename or remove one"));
    }
    found = static_cast<int>(i);
  }
  return found;
}

int CsvReader::FindAnyColumn(const std::vector<std::string>& candidates) const {
  for (const std::string& c : candidates) {
    const int i = FindColumn(c);
    if (i >= 0) return i;
  }
  return -1;
}

std::string CsvReader::ColumnList() const {
  // A file that is not CSV at all (a binary, another program's file) has one huge or unprintable "column"; a
  // message quotes a short, sanitised form of the first few only.
  constexpr std::size_t kMaxColumnsShown = 12;
  // A first line without a comma is no CSV header (a system file, another program's format): quoting it would
  // only print someone else's data.
  if (header_.size() < 2) {
    // A vendor's file in another dialect: say which key reads it (format = "columns" declares it per stream).
    const std::string& first = header_.empty() ? std::string() : header_.front();
    for (const auto& [c, word] : {std::pair<char, const char*>{';', ";"}, {'\t', "\\t"}, {',', ","}}) {
      if (c != dialect_.delimiter && first.find(c) != std::string::npos) {
        return std::string("one: the header is separated by '") + word + "', not '" +
               (dialect_.delimiter == '\t' ? "\\t" : std::string(1, dialect_.delimiter)) +
               "'; declare delimiter = \"" + word + "\" in the stream's section (format = \"columns\")";
      }
    }
    return "none: the first line has no " + std::string(dialect_.delimiter == ',' ? "comma" : "delimiter") +
           ", so this is not a CSV file; is it the right file?";
  }
  std::size_t shown = 0;
  std::string s;
  for (const std::string& h : header_) {
    if (!s.empty()) s += ", ";
    if (++shown > kMaxColumnsShown) {
      s += ", ... (" + std::to_string(header_.size()) + " columns)";
      break;
    }
    s += "'" + ShownText(h) + "'";
  }
  return s;
}

std::size_t CsvReader::RequireColumn(std::string_view name) const {
  const int i = FindColumn(name);
  if (i < 0) {
    throw InputError(At(path_, 0, "no column '" + std::string(name) + "' (columns found: " + ColumnList() +
                                      "); rename the header or declare the column in the description"));
  }
  return static_cast<std::size_t>(i);
}

std::size_t CsvReader::RequireAnyColumn(const std::vector<std::string>& candidates) const {
  const int i = FindAnyColumn(candidates);
  if (i < 0) {
    std::string wanted;
    for (const std::string& c : candidates) wanted += (wanted.empty() ? "'" : " or '") + c + "'";
    throw InputError(At(path_, 0, "no column " + wanted + " (columns found: " + ColumnList() + ")"));
  }
  return static_cast<std::size_t>(i);
}

}  // namespace reckon
