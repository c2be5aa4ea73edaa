// GPS preparation: rate detection, the 1 Hz ground truth (0.5 Hz anti-alias low-pass, then whole seconds), the
// regular drift-correction fix schedule, and the per-epoch GPS speed that trains the speed model (paper, Methods).
#pragma once

#include <vector>

#include "core/types.h"

namespace reckon {

/// Sampling rate of a time series from its median interval, Hz (robust to gaps and the odd duplicate). NaN for
/// fewer than two samples or a zero median interval. t_s in seconds, increasing.
double DetectRateHz(const std::vector<double>& t_s);
/// The same rate from the intervals themselves, seconds (where the times are not a vector of their own). NaN when
/// empty or for a zero median.
double RateOfIntervalsHz(std::vector<double> intervals_s);

/// Ground truth at 1 Hz (paper, Methods "Ground truth position data": 5 Hz -> 1 Hz with a 0.5 Hz anti-aliasing
/// filter). Fixes faster than kGroundTruthFilterAboveHz are split into runs at gaps > kGroundTruthMaxGap_s; in each
/// run east, north and speed are low-passed at 0.5 Hz with a zero-phase FIR (a Blackman-windowed sinc, ±4 s, its
/// weights renormalised where it overhangs a run's ends), then interpolated linearly at the whole seconds inside
/// the run; accuracy and course are taken from the nearest fix. No sample is invented in a gap. A second whose
/// filtered position is undefined (a run of a single fix between two gaps carries less than a quarter of the
/// filter's weight) is not ground truth and is left out, counted in *unfiltered_seconds when given. Slower data
/// (~1 Hz or less) are returned unchanged. The filter runs on sample index, so it assumes near-regular sampling
/// within a run (as a GPS module's); fixes: increasing times.
std::vector<LocalFix> GroundTruth1Hz(const std::vector<LocalFix>& fixes, std::size_t* unfiltered_seconds = nullptr);

/// Rates above this are filtered and resampled by GroundTruth1Hz, Hz.
inline constexpr double kGroundTruthFilterAboveHz = 1.5;
/// A larger interval between fixes splits the data into separately filtered runs, seconds.
inline constexpr double kGroundTruthMaxGap_s = 2.0;

/// Drift-correction fixes (paper: ground truth down-sampled to N fixes per hour): the scheduled times
/// t0 + k·3600/N from the first ground-truth sample t0 to the last, each taking the ground-truth sample nearest
/// to it if one lies within kScheduleMatch_s; a scheduled time with none (an outage) gives no fix, it is not moved.
/// fixes_per_hour > 0; truth_1hz increasing in time.
std::vector<LocalFix> RegularFixSchedule(const std::vector<LocalFix>& truth_1hz, double fixes_per_hour);

/// The fixes inside the epochs' span, [first epoch start, last epoch end]: only those can correct dead reckoning (a
/// GPS file often spans a whole trip, the sensors only part of it). Every method of `reckon run` and `reckon compare`
/// gets the same clipped fixes, so they are scored over the same interval. Empty when epochs is empty.
std::vector<LocalFix> FixesInsideEpochs(const std::vector<LocalFix>& fixes, const std::vector<Epoch>& epochs);

/// How far a scheduled fix time may be from the ground-truth sample it takes, seconds.
inline constexpr double kScheduleMatch_s = 0.5;

/// Sets each epoch's gps_speed_mps, the speed model's training target (paper: "the average GPS speed value in
/// each 2 s window"), over [t, t + dt):
///  - when any fix carries the module's speed: the mean speed_mps of the fixes inside the window with a finite
///    speed; NaN when there are none;
///  - otherwise: the path length through the window divided by dt: the positions at t and t + dt interpolated
///    between their neighbouring fixes, joined through the fixes inside; NaN unless both edges are bracketed by
///    fixes at most kGroundTruthMaxGap_s apart and no interval inside the window is longer.
/// gps and epochs increasing in time; O(n + m).
void AttachGpsMeanSpeed(const std::vector<LocalFix>& gps, std::vector<Epoch>* epochs);

}  // namespace reckon
