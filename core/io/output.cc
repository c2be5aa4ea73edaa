// AtomicFile (temporary name + rename) and CsvWriter (fixed-decimal numbers into a big buffer).
#include "core/io/output.h"

#include <fcntl.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/io/output_folder.h"

namespace reckon {
namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
// Below this magnitude a scaled value is an exact integer in a double and fits an int64 comfortably.
constexpr double kMaxScaled = 9.0e15;

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  CheckOutputFilePath(path_);  // Not over a device, FIFO, link or folder, nor over an input of this run.
  temp_path_ = path_ + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw InputError(At(path_, 0, "cannot create output file (" + ErrnoText() +
                                      "); check that the directory exists and is writable"));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(temp_path_.c_str());
}

void AtomicFile::Write(std::string_view bytes) {
  assert(!committed_ && fd_ >= 0);
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(At(path_, 0, "write failed (" + ErrnoText() + "); check free disk space"));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    bytes_written_ += static_cast<std::uint64_t>(n);
  }
}

void AtomicFile::Commit() {
  assert(!committed_ && fd_ >= 0);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    throw InputError(At(path_, 0, "closing the output failed (" + ErrnoText() + "); check free disk space"));
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(At(path_, 0, "cannot rename " + temp_path_ + " onto it (" + ErrnoText() +
                                      "); check permissions of the directory"));
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  AtomicFile file(path);
  file.Write(content);
  file.Commit();
}

std::size_t FormatFixed(double value, int decimals, char* out) {
  assert(decimals >= 0 && decimals <= 9);
  if (!std::isfinite(value)) return 0;
  const double scaled = value * kPow10[decimals];
  if (std::fabs(scaled) < kMaxScaled) {
    // Integer path: round once, print digits, insert the point. Much faster than a general float formatter and
    // identical on every IEEE-754 machine.
    long long q = std::llround(scaled);
    // The product value·10^d is rounded once more than the decimal value; fma gives that rounding's exact error, so
    // the result is the nearest decimal to the double itself (as printf), except for exact ties (half away from 0).
    const double residual = (scaled - static_cast<double>(q)) + std::fma(value, kPow10[decimals], -scaled);
    if (residual > 0.5) ++q;
    if (residual < -0.5) --q;
    char* p = out;
    if (q < 0) {
      *p++ = '-';
      q = -q;
    }
    char digits[24];
    const auto res = std::to_chars(digits, digits + sizeof(digits), q);
    std::size_t n = static_cast<std::size_t>(res.ptr - digits);
    const std::size_t d = static_cast<std::size_t>(decimals);
    if (n <= d) {  // pad with leading zeros so that there is one digit before the point
      std::memmove(digits + (d + 1 - n), digits, n);
      std::memset(digits, '0', d + 1 - n);
      n = d + 1;
    }
    const std::size_t int_digits = n - d;
    std::memcpy(p, digits, int_digits);
    p += int_digits;
    if (d > 0) {
      *p++ = '.';
      std::memcpy(p, digits + int_digits, d);
      p += d;
    }
    return static_cast<std::size_t>(p - out);
  }
  const auto res = std::to_chars(out, out + kMaxFixedChars, value, std::chars_format::fixed, decimals);
  return static_cast<std::size_t>(res.ptr - out);
}

std::string FixedText(double value, int decimals) {
  char digits[kMaxFixedChars];
  return std::string(digits, FormatFixed(value, decimals, digits));
}

CsvWriter::CsvWriter(AtomicFile* file, std::size_t buffer_bytes)
    : file_(file), buffer_(std::max<std::size_t>(buffer_bytes, 4 * kMaxFixedChars)) {}

CsvWriter::CsvWriter(std::vector<char>* sink, std::size_t buffer_bytes)
    : sink_(sink), buffer_(std::max<std::size_t>(buffer_bytes, 4 * kMaxFixedChars)) {}

void CsvWriter::Emit(std::string_view bytes) {
  if (sink_) {
    sink_->insert(sink_->end(), bytes.begin(), bytes.end());
  } else {
    file_->Write(bytes);
  }
}

void CsvWriter::Reserve(std::size_t n) {
  if (used_ + n > buffer_.size()) Flush();
}

void CsvWriter::Separator() {
  if (row_started_) {
    buffer_[used_++] = ',';
  }
  row_started_ = true;
}

void CsvWriter::Header(const std::vector<std::string_view>& columns) {
  for (const auto& c : columns) Text(c);
  EndRow();
  --rows_;  // rows() counts data rows
}

void CsvWriter::Comment(std::string_view text) {
  assert(!row_started_);
  Reserve(text.size() + 3);
  if (text.size() + 3 > buffer_.size()) {
    Emit("# ");
    Emit(text);
    Emit("\n");
    return;
  }
  buffer_[used_++] = '#';
  buffer_[used_++] = ' ';
  std::memcpy(buffer_.data() + used_, text.data(), text.size());
  used_ += text.size();
  buffer_[used_++] = '\n';
}

CsvWriter& CsvWriter::Fixed(double value, int decimals) {
  Reserve(kMaxFixedChars + 1);
  Separator();
  used_ += FormatFixed(value, decimals, buffer_.data() + used_);
  return *this;
}

CsvWriter& CsvWriter::Int(std::int64_t value) {
  Reserve(24);
  Separator();
  const auto res = std::to_chars(buffer_.data() + used_, buffer_.data() + used_ + 24, value);
  used_ = static_cast<std::size_t>(res.ptr - buffer_.data());
  return *this;
}

CsvWriter& CsvWriter::Text(std::string_view text) {
  if (text.size() + 2 > buffer_.size()) {
    Flush();
    if (row_started_) Emit(",");
    row_started_ = true;
    Emit(text);
    return *this;
  }
  Reserve(text.size() + 1);
  Separator();
  std::memcpy(buffer_.data() + used_, text.data(), text.size());
  used_ += text.size();
  return *this;
}

void CsvWriter::EndRow() {
  Reserve(1);
  buffer_[used_++] = '\n';
  row_started_ = false;
  ++rows_;
  if (used_ + 2 * kMaxFixedChars > buffer_.size()) Flush();
}

void CsvWriter::Flush() {
  if (used_ == 0) return;
  Emit(std::string_view(buffer_.data(), used_));
  used_ = 0;
}

}  // namespace reckon
