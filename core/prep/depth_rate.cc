// Epoch depth rates from a depth series (core/prep/depth_rate.h).
#include "core/prep/depth_rate.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace reckon {
namespace {

// Least-squares slope of depth against time over samples [lo, hi), m/s; NaN below 2 samples or a zero spread.
double Slope(const DepthSeries& depth, std::size_t lo, std::size_t hi) {
  if (hi < lo + 2) return kNaN;
  // Times relative to the first sample keep the sums well conditioned (Unix seconds are ~1.7e9).
  const double t0 = depth.t_s[lo];
  double st = 0.0, sz = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    st += depth.t_s[i] - t0;
    sz += depth.depth_m[i];
  }
  const double n = static_cast<double>(hi - lo);
  const double mean_t = st / n, mean_z = sz / n;
  double stt = 0.0, stz = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    const double dt = depth.t_s[i] - t0 - mean_t;
    stt += dt * dt;
    stz += dt * (depth.depth_m[i] - mean_z);
  }
  return stt > 0.0 ? stz / stt : kNaN;
}

// The upper of the two middle values for an even count (gps_prep.cc's Median averages them): a printed summary.
double UpperMedian(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

DepthRateSummary AttachDepthRates(const DepthSeries& depth, std::vector<Epoch>* epochs) {
  DepthRateSummary s;
  if (!depth.declared()) return s;
  if (!(depth.rate_window_s > 0.0 && std::isfinite(depth.rate_window_s))) {
    throw InputError("depth column '" + depth.column + "': the depth rate's window must be a finite number of "
                     "seconds > 0 ([accel] depth_rate_window_s)");
  }
  s.declared = true;
  s.column = depth.column;
  s.samples = depth.size();
  if (!depth.depth_m.empty()) {
    const auto [lo, hi] = std::minmax_element(depth.depth_m.begin(), depth.depth_m.end());
    s.min_depth_m = *lo;
    s.max_depth_m = *hi;
  }
  std::vector<double> rates;
  rates.reserve(epochs->size());
  std::size_t lo = 0, hi = 0;  // Samples [lo, hi) lie inside the current window; both only move forward.
  for (Epoch& e : *epochs) {
    const double window_s = std::max(depth.rate_window_s, static_cast<double>(e.dt_s));
    s.window_s = std::max(s.window_s, window_s);
    const double mid_s = e.t_s + 0.5 * e.dt_s;
    const double begin_s = mid_s - 0.5 * window_s, end_s = mid_s + 0.5 * window_s;
    while (lo < depth.size() && depth.t_s[lo] < begin_s) ++lo;
    hi = std::max(hi, lo);
    while (hi < depth.size() && depth.t_s[hi] <= end_s) ++hi;
    const bool spans = hi >= lo + 2 && depth.t_s[hi - 1] - depth.t_s[lo] >= 0.5 * window_s;
    e.depth_rate_mps = spans ? Slope(depth, lo, hi) : kNaN;
    if (std::isfinite(e.depth_rate_mps)) {
      ++s.epochs_with_rate;
      rates.push_back(std::fabs(e.depth_rate_mps));
    } else {
      e.depth_rate_mps = kNaN;
      ++s.epochs_without_rate;
    }
  }
  s.median_abs_rate_mps = UpperMedian(rates);
  if (!rates.empty()) s.max_abs_rate_mps = *std::max_element(rates.begin(), rates.end());
  return s;
}

}  // namespace reckon
