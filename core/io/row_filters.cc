// Rows of one animal or one sensor (core/io/row_filters.h).
#include "core/io/row_filters.h"

#include "core/error.h"

namespace reckon {

RowFilters::RowFilters(const CsvReader& csv, const std::vector<RowFilter>& filters)
    : filters_(filters), seen_value_(filters.size()) {
  for (RowFilter& f : filters_) {
    index_.push_back(csv.FindColumn(f.column));
    if (index_.back() < 0 && !f.fallback_column.empty()) {
      index_.back() = csv.FindColumn(f.fallback_column);
      if (index_.back() >= 0) f.column = f.fallback_column;  // What the messages then name.
    }
  }
}

bool RowFilters::KeepFiltered(const CsvReader& csv) {
  for (std::size_t k = 0; k < filters_.size(); ++k) {
    if (index_[k] < 0) continue;
    const RowFilter& f = filters_[k];
    const std::string_view field = csv.Field(static_cast<std::size_t>(index_[k]));
    if (!f.value.empty()) {
      if (field == f.value) continue;
      if (seen_value_[k].empty()) seen_value_[k] = std::string(field);
      return false;
    }
    if (seen_value_[k].empty()) {
      seen_value_[k] = std::string(field);
    } else if (field != seen_value_[k]) {
      throw InputError(csv.Where("column '" + f.column + "' names a second " + f.what + ", '" +
                                 ShownText(std::string(field)) + "', after '" + ShownText(seen_value_[k]) +
                                 "': one deployment is one " + f.what + "; choose it with " + f.choose_key));
    }
  }
  return true;
}

void RowFilters::ThrowNothingKept(const std::string& path, std::size_t left_out) const {
  for (std::size_t k = filters_.size(); k-- > 0;) {
    const RowFilter& f = filters_[k];
    if (f.value.empty() || index_[k] < 0 || seen_value_[k].empty()) continue;
    throw InputError(At(path, 0, "no row of " + f.what + " '" + ShownText(f.value) + "' in column '" + f.column +
                                     "' (" + std::to_string(left_out) + " rows of others, the first '" +
                                     ShownText(seen_value_[k]) + "'); check " + f.choose_key));
  }
}

}  // namespace reckon
