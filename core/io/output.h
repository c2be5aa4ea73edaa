// Writing output files safely and fast: AtomicFile never leaves a half-written file under its final name, and
// CsvWriter formats numbers with fixed decimals into a large buffer that goes to disk in big chunks.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <future>
#include <string>
#include <string_view>
#include <vector>

#include "core/parallel.h"

namespace reckon {

/// A file written under a temporary name (`PATH.tmp.<pid>`) and renamed onto PATH by Commit(). Destroyed without
/// Commit() (an exception, an early return), it removes the temporary file, so a reader never sees a partial output.
/// Every failure throws InputError naming the path and what to do.
class AtomicFile {
 public:
  /// Opens `PATH.tmp.<pid>` for writing (truncating it). Throws InputError if it cannot be created (missing or
  /// unwritable directory), or if PATH is not a regular file or is an input of this run (CheckOutputFilePath).
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes. Throws InputError on a write error (disk full, I/O error).
  void Write(std::string_view bytes);
  /// Closes the temporary file, checking every error, and renames it onto the final path (replacing any file there).
  /// After Commit() the object holds nothing; a second Commit() is a programmer error.
  void Commit();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_path_; }
  /// Bytes written so far.
  std::uint64_t bytes_written() const { return bytes_written_; }

 private:
  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
  std::uint64_t bytes_written_ = 0;
};

/// Writes `content` to `path` atomically (AtomicFile, then Commit()).
void WriteFileAtomically(const std::string& path, std::string_view content);

/// A CSV writer on top of an AtomicFile. Numbers are formatted with a fixed number of decimals per call (rounded to
/// nearest), so the same values give the same bytes on every machine; rows accumulate in a buffer of
/// `buffer_bytes` that is written out whenever it fills. Usage:
///   AtomicFile file(path); CsvWriter csv(&file);
///   csv.Header({"time", "x"}); csv.Fixed(t, 2).Fixed(x, 4).EndRow(); ... csv.Flush(); file.Commit();
class CsvWriter {
 public:
  explicit CsvWriter(AtomicFile* file, std::size_t buffer_bytes = std::size_t{1} << 22);
  /// Into memory: what would go to a file is appended to *sink (a block of rows formatted on a worker thread,
  /// WriteRowsInParallel).
  explicit CsvWriter(std::vector<char>* sink, std::size_t buffer_bytes = std::size_t{1} << 16);
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Writes the header row (column names, comma separated).
  void Header(const std::vector<std::string_view>& columns);
  /// A `#` comment line (written as "# text").
  void Comment(std::string_view text);

  /// Appends `value` with exactly `decimals` digits after the point (0 ≤ decimals ≤ 9), rounded to nearest (half
  /// away from zero). NaN and ±inf are written as an empty field (reckon's "missing"). Negative zero prints "0".
  CsvWriter& Fixed(double value, int decimals);
  /// Appends an integer.
  CsvWriter& Int(std::int64_t value);
  /// Appends text as it is (the caller keeps it free of commas, quotes and newlines).
  CsvWriter& Text(std::string_view text);
  /// Ends the row (newline) and writes the buffer out if it is nearly full.
  void EndRow();
  /// Writes whatever is buffered to the file.
  void Flush();

  /// Rows ended through this writer (WriteRowsInParallel's blocks, formatted by writers of their own, are not counted).
  std::uint64_t rows() const { return rows_; }

 private:
  void Separator();
  void Reserve(std::size_t n);
  void Emit(std::string_view bytes);

  AtomicFile* file_ = nullptr;
  std::vector<char>* sink_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  bool row_started_ = false;
  std::uint64_t rows_ = 0;
};

/// Writes rows [0, n) into *file through row(i, CsvWriter&), formatted a block of rows at a time on `threads`
/// workers and written in block order: the bytes are those of one loop over the rows, whatever the thread count.
/// Anything before the rows (the header) goes through `csv`, which is flushed first. A year's track is 15.8 M rows;
/// formatting them (the local frame's reverse projection, the digits) is most of its writing time and needs no
/// order, the file does. A batch of blocks is written to the file on a thread of its own while the workers format
/// the next, so that the kernel's copy of 1.3–1.6 GB into the page cache is not added to the formatting's time
/// (docs/performance.md, "The track written beside its formatting"). At most two batches of 2 blocks per thread are
/// held in memory at once (about 3 MB a block).
template <typename Row>
void WriteRowsInParallel(CsvWriter* csv, AtomicFile* file, std::size_t n, unsigned threads, Row row) {
  constexpr std::size_t kBlockRows = std::size_t{1} << 15;
  if (threads <= 1 || n < 2 * kBlockRows) {
    for (std::size_t i = 0; i < n; ++i) row(i, *csv);
    csv->Flush();
    return;
  }
  csv->Flush();
  const std::size_t blocks = (n + kBlockRows - 1) / kBlockRows;
  const std::size_t per_batch = 2 * static_cast<std::size_t>(threads);
  // Two sets of blocks: one being written while the other is formatted. `text` outlives `writing`, whose
  // destructor waits for a write still running when a row throws.
  std::vector<std::vector<char>> text[2] = {std::vector<std::vector<char>>(per_batch),
                                            std::vector<std::vector<char>>(per_batch)};
  std::future<void> writing;
  for (std::size_t first = 0, batch = 0; first < blocks; first += per_batch, ++batch) {
    std::vector<std::vector<char>>& formatted = text[batch % 2];
    const std::size_t count = std::min(per_batch, blocks - first);
    ParallelFor(count, threads, nullptr, [&](std::size_t k) {
      formatted[k].clear();
      CsvWriter block(&formatted[k]);
      const std::size_t lo = (first + k) * kBlockRows, hi = std::min(n, lo + kBlockRows);
      for (std::size_t i = lo; i < hi; ++i) row(i, block);
      block.Flush();
    });
    if (writing.valid()) writing.get();  // The batch before is in the file (its error, if any, thrown here).
    writing = std::async(std::launch::async, [file, &formatted, count] {
      for (std::size_t k = 0; k < count; ++k) {
        file->Write(std::string_view(formatted[k].data(), formatted[k].size()));
      }
    });
  }
  if (writing.valid()) writing.get();
}

/// The most characters FormatFixed writes (the largest double printed in full with 9 decimals).
inline constexpr std::size_t kMaxFixedChars = 352;

/// Formats `value` with `decimals` fixed decimals into `out` (room for kMaxFixedChars); returns the characters written.
/// The formatting CsvWriter::Fixed uses, exposed so that tests can check it against an independent formatter.
std::size_t FormatFixed(double value, int decimals, char* out);

/// FormatFixed's digits as a string (empty for NaN or ±inf): for numbers written outside a CsvWriter's rows, such as
/// a GeoJSON coordinate or a netCDF attribute, so that every file prints a number the same way.
std::string FixedText(double value, int decimals);

}  // namespace reckon
