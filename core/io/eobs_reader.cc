// e-obs burst accelerations (core/io/eobs_reader.h): the bursts are read as every Movebank burst is
// (core/io/movebank_bursts.h); here is what is e-obs's own: whole 12-bit counts, and the tag's calibration from
// counts to g with its check against gravity.
#include "core/io/eobs_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/io/ranges.h"

namespace reckon {
namespace {

constexpr ValueRange kZeroCountRange{0.0, kEobsMaxCount};
// A 12-bit count over the widest range a collar accelerometer has (±16 g) is 0.008 g; 0.1 g per count is no tag's.
constexpr ValueRange kSlopeRange_g_per_count{0.0, 0.1, /*min_open=*/true};
// The converted stream's median |a| must be about 1 g (gravity): outside this a zero point or slope is wrong.
constexpr double kMinMedian_g = 0.5, kMaxMedian_g = 2.0;

// Median |a| over the samples, g.
double MedianNorm_g(const Vec3Series& s) {
  std::vector<double> norms(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) norms[i] = std::sqrt(s.x[i] * s.x[i] + s.y[i] * s.y[i] + s.z[i] * s.z[i]);
  std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
  return norms[norms.size() / 2];
}

}  // namespace

// The Attribute Dictionary's e-obs acceleration attributes, as an export's header names them.
const MovebankBurstKind kEobsAccelerationBursts{
    "acceleration", "eobs:accelerations-raw", "eobs:acceleration-axes",
    "eobs:acceleration-sampling-frequency-per-axis", "accel", "e-obs burst", "count",
    "a burst of fewer axes gives no tilt", /*whole_values=*/true, ValueRange{0.0, kEobsMaxCount},
    "a whole count in [0, 4095] (12-bit)", /*per_row_column=*/""};

bool EobsReadOptions::IsValid(std::string* error) const {
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = std::string(1, static_cast<char>('X' + axis));
    if (!kZeroCountRange.Contains(zero_count[axis])) {
      *error = "zero_count (" + name + "): " + OutOfRangeText(zero_count[axis], kZeroCountRange, "counts");
      return false;
    }
    if (!kSlopeRange_g_per_count.Contains(slope_g_per_count[axis])) {
      *error = "slope_g_per_count (" + name + "): " +
               OutOfRangeText(slope_g_per_count[axis], kSlopeRange_g_per_count, "g per count");
      return false;
    }
  }
  if (!(gap_s > 0.0)) {
    *error = "gap_s must be > 0 s";
    return false;
  }
  return true;
}

Vec3Series ReadEobsAccelerations(const std::string& path, const EobsReadOptions& options, ReadReport* report) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(At(path, 0, "[accel] " + error));
  const auto& z = options.zero_count;
  const auto& k = options.slope_g_per_count;
  MovebankBurstOptions bursts{options.individual, options.gap_s, options.skip_lines,
                              "raw counts to g by (raw - zero_count) x slope_g_per_count, X " + ShownNumber(z[0]) +
                                  " / " + ShownNumber(k[0]) + ", Y " + ShownNumber(z[1]) + " / " +
                                  ShownNumber(k[1]) + ", Z " + ShownNumber(z[2]) + " / " + ShownNumber(k[2])};
  Vec3Series out = ReadMovebankBursts(path, kEobsAccelerationBursts, bursts, report);
  // Counts to g on each sensor axis, in place: a year of bursts is not held twice.
  for (std::size_t i = 0; i < out.size(); ++i) {
    out.x[i] = (out.x[i] - z[0]) * k[0];
    out.y[i] = (out.y[i] - z[1]) * k[1];
    out.z[i] = (out.z[i] - z[2]) * k[2];
  }
  const double median_g = MedianNorm_g(out);
  if (!(median_g > kMinMedian_g && median_g < kMaxMedian_g)) {
    throw InputError(At(path, 0,
                        "the converted accelerations have a median |a| of " + Formatted("%.3f", median_g) +
                            " g, but a collar at rest or walking reads about 1 g (gravity): check [accel] "
                            "zero_count and slope_g_per_count against the tag's documentation"));
  }
  return out;
}

}  // namespace reckon
