// Shared helpers for the baseline tests: epochs generated exactly from a known piecewise-linear path, so that dead
// reckoning has no drift and the true positions are the oracle.
#pragma once

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/types.h"

namespace reckon::testing {

/// A smooth, winding reference path (metres) as a function of time (seconds): a Lissajous-like loop.
inline void ReferencePath(double t_s, double* east_m, double* north_m) {
  *east_m = 80.0 * std::sin(0.010 * t_s) + 15.0 * std::sin(0.071 * t_s);
  *north_m = 60.0 * std::cos(0.013 * t_s) + 10.0 * std::cos(0.053 * t_s + 0.4);
}

/// Epochs of length dt_s from t0_s whose speed and heading reproduce ReferencePath exactly at every boundary
/// (heading = direction of the chord, speed = chord length / dt), with VeDBA chosen so that model.Speed(VeDBA)
/// is that speed.
inline std::vector<Epoch> ExactEpochs(double t0_s, double dt_s, std::size_t n, const SpeedModel& model) {
  std::vector<Epoch> epochs;
  for (std::size_t k = 0; k < n; ++k) {
    const double ta = t0_s + static_cast<double>(k) * dt_s;
    double xa, ya, xb, yb;
    ReferencePath(ta, &xa, &ya);
    ReferencePath(ta + dt_s, &xb, &yb);
    Epoch e;
    e.t_s = ta;
    e.dt_s = dt_s;
    const double speed = std::hypot(xb - xa, yb - ya) / dt_s;
    e.vedba_g = (speed - model.c_mps) / model.m_mps_per_g;
    e.heading_rad = WrapTwoPi(std::atan2(xb - xa, yb - ya));
    epochs.push_back(e);
  }
  return epochs;
}

/// How far DR through ExactEpochs can be from ReferencePath at time t_s, metres: an epoch stores its heading and
/// VeDBA as floats (core/types.h), so its chord is the path's to about 1e-7 of its length, not exactly. The bound is
/// the sum over the epochs that start before t_s of |stored chord − path's chord| (the triangle inequality; an
/// epoch that t_s cuts counts whole), plus 1e-9 m for the double arithmetic.
inline double StoredChordsDrift_m(const std::vector<Epoch>& epochs, const SpeedModel& model, double t_s) {
  double drift_m = 1e-9;
  for (const Epoch& e : epochs) {
    if (!(e.t_s < t_s)) break;
    double xa, ya, xb, yb;
    ReferencePath(e.t_s, &xa, &ya);
    ReferencePath(e.t_s + e.dt_s, &xb, &yb);
    const double heading_rad = e.heading_rad, length_m = model.Speed(e.vedba_g) * e.dt_s;
    drift_m += std::hypot(length_m * std::sin(heading_rad) - (xb - xa), length_m * std::cos(heading_rad) - (yb - ya));
  }
  return drift_m;
}

inline LocalFix FixAt(double t_s, double east_m, double north_m) {
  LocalFix f;
  f.t_s = t_s;
  f.east_m = east_m;
  f.north_m = north_m;
  return f;
}

/// Expects the two tracks' points equal bit for bit (time, east, north), stopping at the first that differs.
inline void ExpectSamePoints(const Track& actual, const Track& expected) {
  ASSERT_EQ(actual.points.size(), expected.points.size());
  for (std::size_t i = 0; i < expected.points.size(); ++i) {
    ASSERT_EQ(actual.points[i].t_s, expected.points[i].t_s) << i;
    ASSERT_EQ(actual.points[i].east_m, expected.points[i].east_m) << i;
    ASSERT_EQ(actual.points[i].north_m, expected.points[i].north_m) << i;
  }
}

/// One epoch of `dt_s` seconds starting at t_s with the given VeDBA (g) and heading (rad clockwise from north).
inline Epoch MakeEpoch(double t_s, double vedba_g, double heading_rad, double dt_s = 2.0) {
  Epoch e;
  e.t_s = t_s;
  e.dt_s = dt_s;
  e.vedba_g = vedba_g;
  e.heading_rad = heading_rad;
  return e;
}

}  // namespace reckon::testing
