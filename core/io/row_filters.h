// Rows of one animal or one sensor in a file that holds several (a Movebank export), for the readers
// (core/io/readers.cc): which rows a stream keeps, and the errors that keep one track from mixing two animals.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/io/csv.h"

namespace reckon {

/// A row whose field in `column` is not `value` is left out. With `value` empty every row is kept, but the file
/// must hold one value there: a second one is an InputError naming both and how to choose.
struct RowFilter {
  std::string column;
  std::string value;
  std::string what;        ///< "animal", "sensor" (for messages)
  std::string choose_key;  ///< How the user chooses, e.g. "individual = \"...\" in the description".
  std::string fallback_column;  ///< Filtered on instead when the file lacks `column` ("" = none); messages name it.
};

/// The filters of one read, bound to a file's header (a filter whose column the file lacks keeps every row).
class RowFilters {
 public:
  RowFilters(const CsvReader& csv, const std::vector<RowFilter>& filters);

  /// Whether the current row of `csv` is kept. Throws InputError (file:line) at a second value in a column whose
  /// filter chooses none.
  bool Keep(const CsvReader& csv) { return filters_.empty() || KeepFiltered(csv); }

  /// After a read that kept no row but left `left_out` out: throws InputError naming the choice that emptied it
  /// (the last filter first: the animal, then the sensor) and the first value the file held instead.
  void ThrowNothingKept(const std::string& path, std::size_t left_out) const;

 private:
  bool KeepFiltered(const CsvReader& csv);  // Every row of every stream passes here: the empty case stays inline.

  std::vector<RowFilter> filters_;
  std::vector<int> index_;               // The column of each filter; -1 where the file lacks it.
  std::vector<std::string> seen_value_;  // Per filter: the value kept (no choice), or the first other value.
};

}  // namespace reckon
