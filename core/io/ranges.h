// The valid range of every number reckon reads: each column of each format, the time stamps and the deployment
// settings (docs/formats.md "Valid ranges" is this table in prose). Readers check each value once, where it is
// read, so that an impossible value stops with its file and line instead of turning into a silent wrong answer.
#pragma once

#include <cmath>
#include <string>

namespace reckon {

/// A closed interval [min, max] of finite values, or half-open at min when `min_open` (e.g. "> 0").
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;

  /// True for a finite value inside the range. NaN is never inside (callers treat "missing" before checking).
  bool Contains(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && v <= max;
  }
  /// "[0, 150]" or "(0, 3600]".
  std::string Text() const;
};

/// "value V is outside RANGE UNIT" with a short form of V, for messages.
std::string OutOfRangeText(double value, const ValueRange& range, const std::string& unit);

// Time stamps: 1970-01-01T00:00:00Z up to (not including) 2100-01-01T00:00:00Z. An unset collar clock (1970,
// 2000) is still inside; what lies beyond is a corrupt field, and bounding time keeps every window index and
// second count an input can produce small enough to compute with exactly.
inline constexpr double kMinTime_s = 0.0;
inline constexpr double kMaxTime_s = 4102444799.999;
inline constexpr ValueRange kTimeRange{kMinTime_s, kMaxTime_s};

// GPS columns (reckon's gps.csv names; declared columns and phyphox's Location.csv are held to the same ranges).
inline constexpr ValueRange kLatitudeRange{-90.0, 90.0};           // degrees
inline constexpr ValueRange kLongitudeRange{-180.0, 180.0};        // degrees
inline constexpr ValueRange kHorizontalAccuracyRange{0.0, 1.0e4};  // m, 1-σ
inline constexpr ValueRange kGroundSpeedRange{0.0, 150.0};         // m/s (a stooping falcon: ~90 m/s)
inline constexpr ValueRange kSpeedAccuracyRange{0.0, 150.0};       // m/s, 1-σ
inline constexpr ValueRange kCourseRange{-360.0, 360.0};           // degrees; wrapped into [0, 360) on reading
inline constexpr ValueRange kCourseAccuracyRange{0.0, 360.0};      // degrees, 1-σ

// Sensor values. Acceleration in g (a stream in m/s² is held to the same range converted: ±4903 m/s²); collar
// accelerometers saturate at ±2..±400 g. The magnetometer may be in any consistent unit (µT, nT, mG, counts), so
// its bound only rules out what no unit gives: the Earth's field is 65 µT = 65000 nT at most, counts are 16-bit.
inline constexpr ValueRange kAccelerationRange_g{-500.0, 500.0};
inline constexpr ValueRange kVedbaRange_g{0.0, 500.0};
inline constexpr ValueRange kMagneticRange{-1.0e7, 1.0e7};
// A diving animal's depth, metres positive down: the deepest ocean is 11 km; a gauge at the surface may read a few
// metres negative (its zero drifts, or the column is absolute pressure less a guessed atmosphere). Pressure, dbar:
// 11 km of seawater is about 11,100 dbar, and an absolute gauge reads about 10 dbar at the surface.
inline constexpr ValueRange kDepthRange_m{-50.0, 11000.0};
inline constexpr ValueRange kPressureRange_dbar{-50.0, 12000.0};
// The window of the depth rate's least-squares slope ([accel] depth_rate_window_s), seconds.
inline constexpr ValueRange kDepthRateWindowRange_s{0.0, 600.0, /*min_open=*/true};

// Deployment settings (TOML keys and the --epoch-s, --max-h-acc-m, --gap-s, --stationary-vedba-g options).
inline constexpr ValueRange kEpochRange_s{0.01, 3600.0};
inline constexpr ValueRange kMaxHorizontalAccuracyRange_m{0.0, 1.0e4, /*min_open=*/true};
inline constexpr ValueRange kStationaryVedbaRange_g{0.0, 500.0};
inline constexpr ValueRange kGapRange_s{0.01, 1.0e7};
// A receiver's user equivalent range error (1-σ), metres: a few metres for today's receivers; 100 m is a broken one.
inline constexpr ValueRange kUereRange_m{0.0, 100.0, true};
// HDOP as receivers write it (NMEA's field holds 0.5-99.9); a number without dimension.
inline constexpr ValueRange kHdopRange{0.0, 100.0};
// Satellites in a fix (Movebank's gps:satellite-count; also [gps] min_satellites): a receiver tracking GPS, GLONASS,
// Galileo and BeiDou together sees a few dozen; a byte's worth is a generous bound.
inline constexpr ValueRange kSatelliteCountRange{0.0, 255.0};
// Magnetic declination, degrees east of true north: the Earth's reaches about ±180° only beside the magnetic poles.
inline constexpr ValueRange kDeclinationRange_deg{-180.0, 180.0};

// Ranges of run and study options that are not deployment settings, shared by `run`, `batch` and `compare`
// (eval/compare.h checks its options against them too).
inline constexpr ValueRange kFixRateRange_per_h{0.0, 3600.0, /*min_open=*/true};  // At most one fix a second.
inline constexpr ValueRange kSpeedSlopeRange_mps_per_g{0.0, 100.0, /*min_open=*/true};
inline constexpr ValueRange kSpeedInterceptRange_mps{-10.0, 10.0};
inline constexpr ValueRange kFractionRange{0.0, 1.0};
inline constexpr ValueRange kOutlierDisplacementRange_m{0.0, 1.0e5};  // 100 km: beyond it a "fix" is no outlier.

/// "" if `text` is a finite decimal (an optional leading '+') inside `range`, then in *value (may be null); else
/// what is wrong, without the option's name (the caller names it).
std::string CheckNumber(const std::string& text, const ValueRange& range, const std::string& unit,
                        double* value = nullptr);

}  // namespace reckon
