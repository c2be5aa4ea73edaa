// The depth rate of each epoch, for a diving animal: the speed from VeDBA is the speed through the water along the
// body, and only its horizontal part moves the animal on the map (docs/formats.md, "Depth of a diving animal").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// What AttachDepthRates did, for the printed summary and the run record.
struct DepthRateSummary {
  bool declared = false;           ///< The description declared a depth column; everything else is 0 otherwise.
  std::string column;              ///< The file's column the depth came from.
  std::size_t samples = 0;         ///< Depth samples read.
  double window_s = 0.0;           ///< The slope's window actually used (at least the epoch), seconds.
  std::size_t epochs_with_rate = 0;     ///< Epochs given a depth rate.
  std::size_t epochs_without_rate = 0;  ///< Epochs with too few depth samples around them: taken as level (NaN).
  double median_abs_rate_mps = kNaN;    ///< Median |depth rate| over the epochs that have one, m/s.
  double max_abs_rate_mps = kNaN;       ///< Largest |depth rate|, m/s.
  double min_depth_m = kNaN, max_depth_m = kNaN;  ///< Range of the samples, metres.
};

/// Sets each epoch's depth_rate_mps to the least-squares slope of the depth samples whose times lie within
/// max(depth.rate_window_s, epoch length) centred on the epoch's middle. Fewer than 2 samples there, or samples
/// spanning less than half the window (the logger's depth stops, or the epoch sits at the edge of the record),
/// leave NaN: that epoch's speed is taken as horizontal, and counted. One pass over the epochs and the samples
/// (both sorted by time). Without a declared depth the epochs are left as they are. Throws InputError for a
/// window that is not a finite number of seconds > 0.
DepthRateSummary AttachDepthRates(const DepthSeries& depth, std::vector<Epoch>* epochs);

}  // namespace reckon
