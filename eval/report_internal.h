// Helpers shared by the report formatters (eval/report.cc) and the figure writers (eval/figures.cc).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eval/report.h"

namespace reckon::report_internal {

/// The score of `s` against `reference`; nullptr when it has none.
const TrackScore* Pick(const IndividualScore& s, Reference reference);
/// "gps_1hz" or "true_path".
const char* ReferenceName(Reference reference);
/// `value` with `decimals` decimals; "" for NaN or infinity.
std::string Fixed(double value, int decimals);
/// `s` with every character other than letters, digits, '-', '_' and '.' replaced by '_' (never empty).
std::string SafeName(const std::string& s);
/// The methods in order of first appearance.
std::vector<std::string> MethodsInOrder(const std::vector<MethodRateResult>& results);

// Per-individual values of one score set: pooled RMS, D_p, d_a (km).
struct Columns {
  std::vector<double> rms_m, dp, d_a_km;
  std::size_t n = 0;         ///< Individuals with a score against the reference (the percentiles' values).
  std::size_t n_scored = 0;  ///< Of those, with a finite 2D-RMS: the n the tables report (the percentiles skip NaN).
};

/// The per-individual values of `r` against `reference`.
Columns Collect(const MethodRateResult& r, Reference reference);

}  // namespace reckon::report_internal
