// The common evaluator: every method's track is scored here against the same ground truth, the way the paper
// scored its Table 1 and Figures 3–4 (docs/evaluation.md), plus cross-validation and the helpers that
// make a study reproducible (training-trial choice, outlier injection), all deterministic for a given seed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/track.h"
#include "core/types.h"

namespace reckon {

/// One track scored against ground truth over [t_first_fix_s, t_last_fix_s] (paper, Methods: 2D-RMS and D_p).
struct TrackScore {
  double rms_m = kNaN;         ///< 2D-RMS position error sqrt(Σ(ΔE² + ΔN²)/N) over the truth seconds, metres.
  double d_a_m = 0.0;          ///< Apparent distance: straight-line steps of the estimate at its own rate, metres.
  double d_t_m = 0.0;          ///< True distance: straight-line steps of the 1 Hz truth, metres.
  double dp = kNaN;            ///< Proportional accuracy D_p = d_a / d_t (paper, Methods); NaN when d_t = 0.
  std::size_t n_seconds = 0;   ///< Truth samples scored (N in the 2D-RMS formula).
  double sum_sq_m2 = 0.0;      ///< Σ(ΔE² + ΔN²) over those samples, m²; kept so that scores pool exactly.
  double max_error_m = 0.0;    ///< Largest single position error, metres.
  std::size_t n_clamped = 0;   ///< Truth samples outside the estimate's time span (scored against its held end).
};

/// Scores `estimate` against the 1 Hz truth between the first and the last fix (inclusive, 1e-6 s slack):
/// - 2D-RMS at every truth sample in the interval, the estimate interpolated linearly in time (InterpolateTrack);
/// - d_t: the truth samples in the interval joined by straight lines;
/// - d_a: the estimate at its own rate, clipped to the interval (interpolated end points at the two fix times);
/// - D_p = d_a / d_t.
/// With no truth sample in the interval the score has n_seconds = 0 and rms_m = NaN (it pools as nothing).
/// Throws InputError when the estimate is empty, the truth is not in increasing time order, or the interval is
/// reversed or not finite.
TrackScore ScoreTrack(const Track& estimate, const std::vector<TrackPoint>& truth_1hz, double t_first_fix_s,
                      double t_last_fix_s);

/// Pools scores (e.g. one individual's trials, as the paper's Table 1 does): RMS over all seconds together
/// (sqrt(Σ sum_sq / Σ n)), distances summed, D_p = Σ d_a / Σ d_t. An empty list gives the default (NaN) score.
TrackScore Pool(const std::vector<TrackScore>& scores);

/// Reference seconds scored against a track's own uncertainty, and those inside its 2DRMS circle (radius
/// 2·sigma_m, sigma_m being the DRMS) and inside its 95 % circle (radius kCircle95PerDrms·sigma_m).
struct Coverage {
  std::size_t seconds = 0, in_2drms = 0, in_95 = 0;
};

/// The 95 % circle of a round 2-D Gaussian in units of its DRMS: radius² / (2 s²) = −ln 0.05 with DRMS = s·√2, so
/// radius = sqrt(−ln 0.05)·DRMS = 1.7308·DRMS. (The 2DRMS circle holds 98.2 % of a round Gaussian, 95.4 % of a flat
/// one.)
extern const double kCircle95PerDrms;

/// Adds to *coverage the reference seconds in [t0_s, t1_s] where the track (interpolated in time) has a finite
/// sigma_m, and those of them inside its 2DRMS and 95 % circles.
void CountCoverage(const Track& track, const std::vector<TrackPoint>& reference, double t0_s, double t1_s,
                   Coverage* coverage);

/// The p-th percentile (0 ≤ p ≤ 100) as MATLAB's prctile computes it (the paper used MATLAB 2015a): the sorted
/// values x_1..x_n sit at percentages 100·(i − 0.5)/n, linear interpolation between them, x_1 below the first and
/// x_n above the last. NaNs are ignored (as prctile does); no finite value gives NaN. Throws InputError for p
/// outside [0, 100].
double Percentile(std::vector<double> values, double p);

/// 25th, 50th and 75th percentiles (Table 1's rows), Percentile's definition.
struct Quartiles {
  double p25 = kNaN;
  double median = kNaN;
  double p75 = kNaN;
};
Quartiles ComputeQuartiles(const std::vector<double>& values);

/// Scores at held-out fixes (docs/evaluation.md: deployments without dense ground truth).
struct CrossValidationScore {
  std::size_t k = 0;                 ///< Every k-th fix was held out.
  std::size_t n_kept = 0;            ///< Fixes handed to the correction.
  std::size_t n_held_out = 0;        ///< Fixes scored.
  double rms_m = kNaN;               ///< 2D-RMS of the track at the held-out fixes, metres.
  double median_m = kNaN;            ///< Median error at the held-out fixes (Percentile's definition), metres.
  double max_m = kNaN;               ///< Largest error, metres.
  std::vector<double> errors_m;      ///< Error at each held-out fix, in time order, metres.
  std::vector<std::size_t> held_out; ///< Indices (into the input fixes) of the held-out fixes.
};

/// A correction method under test: takes the kept fixes (time order) and returns the corrected track.
using CorrectionFunction = std::function<Track(const std::vector<LocalFix>& kept_fixes)>;

/// Holds out fixes k, 2k, 3k, … (0-based indices; the first and the last fix are always kept so that every held-out
/// fix lies inside the corrected span and nothing is scored on extrapolation), runs `correct` on the rest and
/// scores the returned track at the held-out fixes' times and positions. Throws InputError when k < 2, when fewer
/// than three fixes are given (nothing can be held out between first and last) or when `correct` returns an
/// empty track.
CrossValidationScore CrossValidate(const std::vector<LocalFix>& fixes, std::size_t k,
                                   const CorrectionFunction& correct);

/// The paper's speed-model training choice (Methods: "one randomly selected trial for each individual"): for each
/// individual, one of its trials chosen uniformly at random. Deterministic across platforms and standard libraries:
/// each individual's draw comes from its own std::mt19937_64 seeded with `seed` mixed with a 64-bit FNV-1a hash of
/// the individual's name, on the raw engine output (no <random> distribution), and from its trials sorted by name,
/// so that neither the input order nor adding another individual changes anyone's choice. An individual with one
/// trial gets that trial (trained and scored on it). Throws InputError for an individual with no trials.
/// Returns individual → training trial.
std::map<std::string, std::string> ChooseTrainingTrials(
    const std::map<std::string, std::vector<std::string>>& trials_by_individual, std::uint64_t seed);

/// Robustness studies: displaces round(fraction·n) fixes, chosen without replacement, each by a distance uniform
/// in [min_m, max_m] metres in a uniformly random direction. Times and the other fields are left as they are.
/// `injected` (optional) receives, per fix, whether it was displaced. Deterministic for a seed on every platform
/// (raw std::mt19937_64 output). Throws InputError for fraction outside [0, 1] or not 0 ≤ min_m ≤ max_m.
std::vector<LocalFix> InjectOutliers(std::vector<LocalFix> fixes, double fraction, double min_m, double max_m,
                                     std::uint64_t seed, std::vector<bool>* injected);

}  // namespace reckon
