// What the smoother's tests share (tests/graph/smoother_test.cc and smoother_noise_test.cc): the white-noise
// options the synthetic trials are drawn to, errors against the known truth, coverage of the 2·sigma_m circle, and
// a small trial with everything the collapsing must handle.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "graph/smoother.h"
#include "sim/synthetic.h"

namespace reckon::smoother_test {

using sim::MakeTrial;
using sim::SyntheticOptions;
using sim::SyntheticTrial;


// The synthetic trials draw white speed and heading noise (sim/synthetic.h): the smoother is told so.
inline SmootherOptions White() {
  SmootherOptions o;
  o.speed_error_correlation_s = 0.0;
  o.heading_error_correlation_s = 0.0;
  return o;
}

// 2D-RMS of a track against the truth at epoch boundaries between the first and last fix, metres.
inline double Rms(const Track& track, const SyntheticTrial& trial) {
  double s = 0.0;
  std::size_t n = 0;
  const double t0 = trial.fixes.front().t_s, t1 = trial.fixes.back().t_s;
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    if (p.t_s < t0 || p.t_s > t1) continue;
    const TrackPoint& q = trial.truth[i];
    s += std::pow(p.east_m - q.east_m, 2) + std::pow(p.north_m - q.north_m, 2);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

// 2D-RMS of any track against the truth at epoch boundaries between the first and last fix, the track interpolated
// linearly in time (docs/evaluation.md, "The scores"), metres.
inline double RmsInterpolated(const Track& track, const SyntheticTrial& trial) {
  const auto& pts = track.points;
  double s = 0.0;
  std::size_t n = 0, j = 0;
  for (const TrackPoint& q : trial.truth) {
    if (q.t_s < trial.fixes.front().t_s || q.t_s > trial.fixes.back().t_s) continue;
    while (j + 2 < pts.size() && pts[j + 1].t_s <= q.t_s) ++j;
    const double f = std::clamp((q.t_s - pts[j].t_s) / (pts[j + 1].t_s - pts[j].t_s), 0.0, 1.0);
    const double e = pts[j].east_m + f * (pts[j + 1].east_m - pts[j].east_m);
    const double nn = pts[j].north_m + f * (pts[j + 1].north_m - pts[j].north_m);
    s += std::pow(e - q.east_m, 2) + std::pow(nn - q.north_m, 2);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

// Fraction of truth points (between the first and last fix) inside the circle of radius 2·sigma_m.
inline void CountCoverage(const SmootherResult& r, const SyntheticTrial& trial, std::size_t* inside, std::size_t* total) {
  for (std::size_t i = 0; i < r.track.points.size(); ++i) {
    const TrackPoint& p = r.track.points[i];
    if (p.t_s < trial.fixes.front().t_s || p.t_s > trial.fixes.back().t_s) continue;
    const TrackPoint& q = trial.truth[i];
    ++*total;
    if (std::hypot(p.east_m - q.east_m, p.north_m - q.north_m) <= 2.0 * p.sigma_m) ++*inside;
  }
}

// A trial with everything the collapsing must handle: fixes inside epochs, stationary bouts, a sensor gap, module
// speed and course at the fixes, and one outlier.
inline SyntheticTrial RichSmallTrial() {
  SyntheticOptions so;
  so.epochs = 420;
  so.fix_interval_s = 97.3;
  so.stationary_probability = 0.01;
  so.speed_and_course = true;
  so.seed = 7;
  SyntheticTrial trial = MakeTrial(so);
  trial.epochs.erase(trial.epochs.begin() + 200, trial.epochs.begin() + 203);  // A 6 s gap.
  trial.fixes[4].east_m += 180.0;
  return trial;
}

}  // namespace reckon::smoother_test
