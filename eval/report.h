// The writers behind `reckon compare`: the paper's Table 1 (Markdown and CSV), summary.json, the fix-rate sweep as
// CSV, and figures in the manner of the paper's Figures 3A/B, 4A/B (accuracy against fix rate) and 5 (paths),
// drawn by gnuplot. docs/evaluation.md describes what the numbers mean.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.h"
#include "eval/battery.h"
#include "eval/evaluator.h"
#include "graph/noise_calibration.h"
#include "graph/vedba_curve.h"

namespace reckon {

/// One method's scores for one individual at one fix rate: one row of Table 1 for that method. The orchestration
/// fills it by scoring each trial (ScoreTrack) and pooling the scored trials (Pool).
struct IndividualScore {
  std::string individual;                  ///< Individual id ("dog3").
  std::vector<std::string> trials_scored;  ///< Trials pooled into the scores below (ids as in the study).
  std::string training_trial;  ///< Trial the speed model was trained on; "" when the method needs no training
                               ///< (GPS alone) or the model was set from outside (--speed-model, --train-on).
  bool trained_and_scored = false;  ///< The individual had a single trial: trained and scored on it (marked).
  TrackScore vs_gps;                ///< Pooled score against the 1 Hz GPS ground truth (the paper's protocol).
  bool has_vs_true = false;         ///< A true path exists (simulated data) and vs_true is filled.
  TrackScore vs_true;               ///< Pooled score against the true path, same trials and intervals.
};

/// All individuals' scores for one method at one fix rate: one method block of Table 1, one point of the sweep.
struct MethodRateResult {
  std::string method;           ///< "gps", "dr", "dcdr", "smoother", …
  double fixes_per_hour = kNaN;  ///< Drift-correction (or GPS) fix rate, fixes per hour.
  std::vector<IndividualScore> individuals;  ///< In the order the table should list them.
};

/// Which of a result's two score sets a writer reads.
enum class Reference {
  kGps1Hz,     ///< Against the 1 Hz GPS ground truth (IndividualScore::vs_gps), as the paper.
  kTruePath,   ///< Against the simulated true path (IndividualScore::vs_true); individuals without one skipped.
};

/// "12" for 12 fixes per hour, "0.5" for 0.5: integers without a decimal point, other rates in the shortest form
/// that reads back exactly. summary.json's rate keys and file names use it.
std::string RateKey(double fixes_per_hour);

/// Display name of a method in tables and figures ("gps" → "GPS", "dr" → "DR", "dcdr" → "DCDR", "smoother" →
/// "Smoother", "smoother_selfcal" → "Smoother self-cal.", "*_outliers" → "… +outliers"; others as given).
std::string MethodLabel(const std::string& method);

struct Table1Options {
  double fixes_per_hour = 12.0;      ///< The rate the table is drawn at (paper: 12 per hour).
  std::vector<std::string> methods;  ///< Method blocks, left to right; empty = every method at that rate, in the
                                     ///< order of the results.
  Reference reference = Reference::kGps1Hz;  ///< Which scores to show.
  std::uint64_t seed = 0;            ///< Training-choice seed, printed in the caption.
  bool IsValid(std::string* error) const;
};

/// Table 1 in the paper's layout, as Markdown: one row per individual (training trial, d_t in km, then per method
/// 2D-RMS (m), d_a (km), d_t − d_a (km), % difference 100·(d_t − d_a)/d_t, D_p), then the 25th percentile, median
/// and 75th percentile rows, each column's percentile taken on its own (Percentile, MATLAB's definition), as the
/// paper's table does. A caption says the rate, the reference and the seed; footnotes mark individuals trained and
/// scored on their only trial, and individuals whose d_t differs between methods (they scored different trials).
/// Throws InputError when no result has the requested rate or a requested method is missing.
std::string Table1Markdown(const std::vector<MethodRateResult>& results, const Table1Options& options);

/// The same table as CSV (one header row; numbers with 4 decimals; the percentile rows have individual = "p25",
/// "median", "p75"). Columns: individual, training_trial, trained_and_scored, trials_scored, d_t_km, and per method
/// M: M_rms_m, M_d_a_km, M_diff_km, M_diff_pct, M_dp.
std::string Table1Csv(const std::vector<MethodRateResult>& results, const Table1Options& options);

/// summary.json, in a fixed shape so that other programs can read it (tests/apps/compare_simulated.cmake holds it):
///   {"methods": {"gps": {"12": {"rms_m": {"p25", "median", "p75"}, "dp": {…}, "distance_km": {…},
///                                "n_individuals": n, "battery_life_days": d, "mean_current_ma": i}, …}, …},
///    "methods_vs_true": {… the same, against the true path; present only when some individual has one …},
///    "trials_scored": N, "seed": S, "battery_model": {…}}
/// Percentiles are across individuals (pooled per individual); distance_km is d_a. trials_scored counts distinct
/// (individual, trial) pairs scored by any method. NaN becomes null.
nlohmann::json SummaryJson(const std::vector<MethodRateResult>& results, std::uint64_t seed,
                           const BatteryModel& battery);

/// {"p25", "median", "p75"} of `values` (ComputeQuartiles), as summary.json gives every spread; NaN becomes null.
nlohmann::json QuartilesJson(const std::vector<double>& values);

/// The DR noise level against span as summary.json and run.json record it: [{span_s, factor, windows}, ...].
nlohmann::json NoiseCurveJson(const NoiseScaleCurve& curve);

/// The speed curve of a training trial as summary.json and run.json record it: {bins, windows, knots_g, values_g,
/// line: {m_mps_per_g, c_mps} (null where the line was kept), candidates: [{bins, cv_rms_m}, ...]}
/// (graph/vedba_curve.h); null where no curve was fitted.
nlohmann::json VedbaCurveJson(const VedbaCurveFit& fit);

/// The sweep as CSV, one row per (reference, method, rate) in the results' order: reference ("gps_1hz" or
/// "true_path"), method, fixes_per_hour, n_individuals, rms_p25_m, rms_median_m, rms_p75_m, dp_p25, dp_median,
/// dp_p75, distance_median_km, battery_life_days.
std::string SweepCsv(const std::vector<MethodRateResult>& results, const BatteryModel& battery);

/// A short sweep table for the terminal (fixed-width text): per method and rate, median 2D-RMS with quartiles,
/// median D_p and battery life.
std::string SweepText(const std::vector<MethodRateResult>& results, const BatteryModel& battery);

}  // namespace reckon
