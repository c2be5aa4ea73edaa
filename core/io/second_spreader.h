// Whole-second time stamps spread over their second (a logger that stamps every row of a second with the same
// whole second, readers.h "Row rules": rate_hz), for the readers in core/io/readers.cc.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/time_parse.h"
#include "core/types.h"

namespace reckon {

// Whole-second stamps (rate_hz): the rows of one second are spread over it at 1/rate steps, and a run's partial
// first second is aligned to end where the next second begins.
// t with six decimals, for messages.
inline std::string SixDecimals(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", t);
  return buffer;
}

class SecondSpreader {
 public:
  explicit SecondSpreader(int rate) : rate_(rate) {}
  bool on() const { return rate_ > 0; }
  std::size_t shifted_seconds() const { return shifted_seconds_; }

  // The spread time of a row stamped t, the next to be appended to *t_s.
  double Place(double t, const CsvReader& csv, std::vector<double>* t_s) {
    if (t != std::floor(t)) {
      throw InputError(csv.Where("time " + SixDecimals(t) + " has a fraction of a second, but rate_hz = " +
                                 std::to_string(rate_) +
                                 " says the stamps are whole seconds; remove rate_hz for this stream"));
    }
    if (!(t == group_stamp_)) {
      if (!std::isnan(group_stamp_)) Close(t_s);
      group_starts_run_ = std::isnan(group_stamp_) || t != group_stamp_ + 1.0;
      group_stamp_ = t;
      group_begin_ = t_s->size();
      group_count_ = 0;
    }
    if (group_count_ == rate_) {
      throw InputError(csv.Where("more than " + std::to_string(rate_) + " rows share the time stamp " +
                                 FormatIso8601(t) + ", but rate_hz = " + std::to_string(rate_) +
                                 " allows at most that many per second; check rate_hz"));
    }
    t += static_cast<double>(group_count_) / rate_;
    ++group_count_;
    return t;
  }

  // Closes the last second after the final row.
  void Finish(std::vector<double>* t_s) {
    if (on() && !std::isnan(group_stamp_)) Close(t_s);
  }

 private:
  void Close(std::vector<double>* t_s) {
    if (group_starts_run_ && group_count_ < rate_) {
      const double shift = static_cast<double>(rate_ - group_count_) / rate_;
      for (std::size_t i = group_begin_; i < t_s->size(); ++i) (*t_s)[i] += shift;
      ++shifted_seconds_;
    }
  }

  int rate_;
  double group_stamp_ = kNaN;
  std::size_t group_begin_ = 0;
  int group_count_ = 0;
  bool group_starts_run_ = false;
  std::size_t shifted_seconds_ = 0;
};

}  // namespace reckon
