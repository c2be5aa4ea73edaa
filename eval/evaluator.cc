// The common evaluator: scoring against ground truth, pooling, MATLAB-style percentiles, cross-validation and the
// deterministic random choices of a study.
#include "eval/evaluator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

// Fix times and truth times are the same GPS clock; a microsecond absorbs decimal round-off of the stamps.
constexpr double kTimeSlack_s = 1e-6;

double Hypot(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

// Uniform integer in [0, n) from raw 64-bit output by rejection, so that no <random> distribution (whose output
// differs between standard libraries) is involved.
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return r % n;
}

// Uniform double in [0, 1) from the top 53 bits.
double UniformUnit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::uint64_t Fnv1a64(const std::string& s) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

TrackScore ScoreTrack(const Track& estimate, const std::vector<TrackPoint>& truth_1hz, double t_first_fix_s,
                      double t_last_fix_s) {
  const std::string what = "scoring track '" + estimate.method + "'";
  if (estimate.points.empty()) {
    throw InputError(what + ": the track has no points; the method produced nothing to score");
  }
  if (!std::isfinite(t_first_fix_s) || !std::isfinite(t_last_fix_s) || t_last_fix_s < t_first_fix_s) {
    std::ostringstream os;
    os << what << ": the scoring interval [" << t_first_fix_s << ", " << t_last_fix_s
       << "] s is reversed or not finite; pass the first and the last fix time";
    throw InputError(os.str());
  }
  for (std::size_t i = 1; i < truth_1hz.size(); ++i) {
    if (!(truth_1hz[i].t_s > truth_1hz[i - 1].t_s)) {
      throw InputError(what + ": ground truth sample " + std::to_string(i) +
                       " is not later than the one before; the truth must be in strictly increasing time order");
    }
  }
  const double lo = t_first_fix_s - kTimeSlack_s;
  const double hi = t_last_fix_s + kTimeSlack_s;
  const double est_begin = estimate.points.front().t_s;
  const double est_end = estimate.points.back().t_s;

  TrackScore s;
  const TrackPoint* prev = nullptr;
  for (const TrackPoint& truth : truth_1hz) {
    if (truth.t_s < lo || truth.t_s > hi) continue;
    const TrackPoint e = InterpolateTrack(estimate.points, truth.t_s);
    const double de = e.east_m - truth.east_m;
    const double dn = e.north_m - truth.north_m;
    const double sq = de * de + dn * dn;
    s.sum_sq_m2 += sq;
    s.max_error_m = std::max(s.max_error_m, std::sqrt(sq));
    ++s.n_seconds;
    if (truth.t_s < est_begin - kTimeSlack_s || truth.t_s > est_end + kTimeSlack_s) ++s.n_clamped;
    if (prev != nullptr) s.d_t_m += Hypot(truth.east_m - prev->east_m, truth.north_m - prev->north_m);
    prev = &truth;
  }
  if (s.n_seconds > 0) s.rms_m = std::sqrt(s.sum_sq_m2 / static_cast<double>(s.n_seconds));

  // d_a at the estimate's own rate, clipped to the interval: interpolated ends, the estimate's points between.
  TrackPoint last = InterpolateTrack(estimate.points, t_first_fix_s);
  for (const TrackPoint& p : estimate.points) {
    if (p.t_s <= t_first_fix_s || p.t_s >= t_last_fix_s) continue;
    s.d_a_m += Hypot(p.east_m - last.east_m, p.north_m - last.north_m);
    last = p;
  }
  const TrackPoint end = InterpolateTrack(estimate.points, t_last_fix_s);
  s.d_a_m += Hypot(end.east_m - last.east_m, end.north_m - last.north_m);

  if (s.d_t_m > 0.0) s.dp = s.d_a_m / s.d_t_m;
  return s;
}

const double kCircle95PerDrms = std::sqrt(-std::log(0.05));

void CountCoverage(const Track& track, const std::vector<TrackPoint>& reference, double t0_s, double t1_s,
                   Coverage* coverage) {
  for (const TrackPoint& r : reference) {
    if (r.t_s < t0_s || r.t_s > t1_s) continue;
    const TrackPoint p = InterpolateTrack(track.points, r.t_s);
    if (!std::isfinite(p.sigma_m)) continue;
    ++coverage->seconds;
    const double error_m = std::hypot(p.east_m - r.east_m, p.north_m - r.north_m);
    coverage->in_2drms += error_m <= 2.0 * p.sigma_m ? 1 : 0;
    coverage->in_95 += error_m <= kCircle95PerDrms * p.sigma_m ? 1 : 0;
  }
}

TrackScore Pool(const std::vector<TrackScore>& scores) {
  TrackScore pooled;
  for (const TrackScore& s : scores) {
    pooled.n_seconds += s.n_seconds;
    pooled.sum_sq_m2 += s.sum_sq_m2;
    pooled.d_a_m += s.d_a_m;
    pooled.d_t_m += s.d_t_m;
    pooled.max_error_m = std::max(pooled.max_error_m, s.max_error_m);
    pooled.n_clamped += s.n_clamped;
  }
  if (pooled.n_seconds > 0) pooled.rms_m = std::sqrt(pooled.sum_sq_m2 / static_cast<double>(pooled.n_seconds));
  if (pooled.d_t_m > 0.0) pooled.dp = pooled.d_a_m / pooled.d_t_m;
  return pooled;
}

double Percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) {
    std::ostringstream os;
    os << "percentile " << p << " is outside [0, 100]; ask for e.g. 25, 50 or 75";
    throw InputError(os.str());
  }
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  // x_i (1-based) sits at 100·(i − 0.5)/n, so p sits at the 1-based position p·n/100 + 0.5.
  const double pos = p * n / 100.0 + 0.5;
  if (pos <= 1.0) return values.front();
  if (pos >= n) return values.back();
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));  // 1-based lower neighbour
  const double f = pos - static_cast<double>(i);
  return values[i - 1] + f * (values[i] - values[i - 1]);
}

Quartiles ComputeQuartiles(const std::vector<double>& values) {
  return Quartiles{Percentile(values, 25.0), Percentile(values, 50.0), Percentile(values, 75.0)};
}

CrossValidationScore CrossValidate(const std::vector<LocalFix>& fixes, std::size_t k,
                                   const CorrectionFunction& correct) {
  if (k < 2) {
    throw InputError("cross-validation: k = " + std::to_string(k) +
                     " would hold out every fix; choose k ≥ 2 (every k-th fix is held out)");
  }
  if (fixes.size() < 3) {
    throw InputError("cross-validation: " + std::to_string(fixes.size()) +
                     " fixes leave none to hold out between the first and the last; it needs at least 3");
  }
  CrossValidationScore score;
  score.k = k;
  std::vector<LocalFix> kept;
  kept.reserve(fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const bool interior = i > 0 && i + 1 < fixes.size();
    if (interior && i % k == 0) {
      score.held_out.push_back(i);
    } else {
      kept.push_back(fixes[i]);
    }
  }
  score.n_kept = kept.size();
  score.n_held_out = score.held_out.size();
  const Track track = correct(kept);
  if (track.points.empty()) {
    throw InputError("cross-validation: the correction '" + track.method + "' returned an empty track");
  }
  double sum_sq = 0.0;
  for (std::size_t i : score.held_out) {
    const TrackPoint p = InterpolateTrack(track.points, fixes[i].t_s);
    const double e = Hypot(p.east_m - fixes[i].east_m, p.north_m - fixes[i].north_m);
    score.errors_m.push_back(e);
    sum_sq += e * e;
  }
  if (!score.errors_m.empty()) {
    score.rms_m = std::sqrt(sum_sq / static_cast<double>(score.errors_m.size()));
    score.median_m = Percentile(score.errors_m, 50.0);
    score.max_m = *std::max_element(score.errors_m.begin(), score.errors_m.end());
  }
  return score;
}

std::map<std::string, std::string> ChooseTrainingTrials(
    const std::map<std::string, std::vector<std::string>>& trials_by_individual, std::uint64_t seed) {
  std::map<std::string, std::string> chosen;
  for (const auto& [individual, trials] : trials_by_individual) {
    if (trials.empty()) {
      throw InputError("individual '" + individual +
                       "' has no trials: a speed model cannot be trained for it; remove it from the study");
    }
    std::vector<std::string> sorted = trials;
    std::sort(sorted.begin(), sorted.end());
    std::mt19937_64 rng(seed ^ Fnv1a64(individual));
    chosen[individual] = sorted[UniformIndex(rng, sorted.size())];
  }
  return chosen;
}

std::vector<LocalFix> InjectOutliers(std::vector<LocalFix> fixes, double fraction, double min_m, double max_m,
                                     std::uint64_t seed, std::vector<bool>* injected) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    std::ostringstream os;
    os << "outlier fraction " << fraction << " is outside [0, 1]; give the share of fixes to displace";
    throw InputError(os.str());
  }
  if (!(min_m >= 0.0 && max_m >= min_m && std::isfinite(max_m))) {
    std::ostringstream os;
    os << "outlier distances [" << min_m << ", " << max_m << "] m are invalid; need 0 ≤ min ≤ max (finite)";
    throw InputError(os.str());
  }
  const std::size_t n = fixes.size();
  const std::size_t count = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  std::mt19937_64 rng(seed);
  // Partial Fisher–Yates: the first `count` entries of `order` are a uniform sample without replacement.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(UniformIndex(rng, n - i));
    std::swap(order[i], order[j]);
  }
  std::vector<bool> flags(n, false);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t idx = order[i];
    const double distance_m = min_m + (max_m - min_m) * UniformUnit(rng);
    const double bearing_rad = 2.0 * kPi * UniformUnit(rng);
    fixes[idx].east_m += distance_m * std::sin(bearing_rad);
    fixes[idx].north_m += distance_m * std::cos(bearing_rad);
    flags[idx] = true;
  }
  if (injected != nullptr) *injected = std::move(flags);
  return fixes;
}

}  // namespace reckon
