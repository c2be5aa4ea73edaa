// How much of its span a sensor stream records: its bursts (runs of samples without a step longer than gap_s), the
// share of the span they cover (the duty cycle) and the rate where it records. A duty-cycled accelerometer (say
// 4 s of data every 60 s) gives epochs in its bursts only; this is what the printed summary and the run record
// state about it, and what the message of a deployment without epochs reasons from.
#pragma once

#include <cstddef>
#include <vector>

#include "core/types.h"

namespace reckon {

/// A stream's coverage of its own span. For a stream of fewer than two samples everything but `rows` is 0 or NaN.
struct StreamCoverage {
  std::size_t rows = 0;
  std::size_t bursts = 0;        ///< Runs of samples with no step longer than gap_s (1 for a gap-free stream).
  double span_s = 0.0;           ///< First to last sample, seconds.
  double recording_s = 0.0;      ///< Sum of the steps not longer than gap_s: the time inside bursts, seconds.
  double duty_cycle = kNaN;      ///< recording_s / span_s, in [0, 1]; NaN for a span of 0.
  double mean_rate_hz = kNaN;    ///< Steps inside bursts per second of recording_s: the rate where it records.
  double median_burst_s = kNaN;  ///< Median burst length (first to last sample of a run), seconds.
  double median_period_s = kNaN; ///< Median start-to-start time of consecutive bursts; NaN with one burst.
};

/// Measures t_s (seconds, increasing) against gap_s (> 0, seconds).
StreamCoverage MeasureCoverage(const std::vector<double>& t_s, double gap_s);

/// A stream recording less than this share of its span is "mostly gaps": a warning with the figure, never silent.
inline constexpr double kMostlyGapsDutyCycle = 0.5;

}  // namespace reckon
