// Wall-clock helpers for the times that runs and benchmarks report.
#pragma once

#include <chrono>

namespace reckon {

/// Seconds from `from` to `to` (default: now) on the steady clock.
inline double Seconds(std::chrono::steady_clock::time_point from,
                      std::chrono::steady_clock::time_point to = std::chrono::steady_clock::now()) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace reckon
