// The odometry's variance factor (graph/internal/noise_scale.h).
#include "graph/internal/noise_scale.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>


namespace reckon::graph_internal {

namespace {

// Fewer segments than this give too noisy a median for a variance factor: the configured model is kept.
constexpr std::size_t kMinSegmentsForNoiseScale = 5;

}  // namespace

double MedianChiSquareScale(const std::vector<Eigen::Vector2d>& e, const std::vector<Eigen::Matrix2d>& q,
                            const std::vector<double>& r2, const SmootherOptions& options) {
  const std::size_t n = e.size();
  if (n == 0) return 1.0;  // Nothing measured: the noise model as configured.
  const double target = 2.0 * std::log(2.0);
  std::vector<double> z(n);
  const auto median_at = [&](double f) {
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Matrix2d s = f * q[k] + r2[k] * Eigen::Matrix2d::Identity();
      z[k] = e[k].dot(s.ldlt().solve(e[k]));
    }
    std::nth_element(z.begin(), z.begin() + static_cast<long>(n / 2), z.end());
    return z[n / 2];
  };
  // The median falls as f grows: bisect on log f.
  double lo = std::log(options.noise_scale_min), hi = std::log(options.noise_scale_max);
  if (median_at(std::exp(lo)) <= target) return options.noise_scale_min;
  if (median_at(std::exp(hi)) >= target) return options.noise_scale_max;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (median_at(std::exp(mid)) > target ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

double EstimateNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                          const std::vector<double>& bias_rad, double m, double c) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  if (!options.estimate_noise_scale) return 1.0;
  // Closures over spans at least fix_error_correlation_s long, so that the fixes at the two ends err independently
  // (consecutive dense fixes share their error, and their closures would understate DR's). Segments add up exactly.
  std::vector<Eigen::Vector2d> e;
  std::vector<double> r2;
  std::vector<Eigen::Matrix2d> q;
  std::size_t start = 0;
  OdometrySums span;
  for (std::size_t k = 0; k < segments_unscaled.size(); ++k) {
    OdometrySums rotated = segments_unscaled[k];  // Into the start's magnetic frame: the bias differs per segment.
    const Eigen::Matrix2d turn = Rotation(bias_rad[start]).transpose() * Rotation(bias_rad[k]);
    rotated.a = turn * rotated.a;
    rotated.b = turn * rotated.b;
    rotated.q = turn * rotated.q * turn.transpose();
    span.Add(rotated);
    if (prep.fix_times_s[k + 1] - prep.fix_times_s[start] < options.fix_error_correlation_s) continue;
    const LocalFix& a = ctx.fixes[prep.used[start]];
    const LocalFix& b = ctx.fixes[prep.used[k + 1]];
    const Eigen::Vector2d d(b.east_m - a.east_m, b.north_m - a.north_m);
    e.push_back(Rotation(bias_rad[start]).transpose() * d - span.Mean(m, c));
    r2.push_back(std::pow(FixSigma(a, options), 2) + std::pow(FixSigma(b, options), 2));
    q.push_back(span.q);
    start = k + 1;
    span = OdometrySums{};
  }
  const std::size_t n = e.size();
  // Too few closures to say: the level measured elsewhere for this individual (a training trial), or 1.
  if (n < kMinSegmentsForNoiseScale) return options.fallback_noise_scale;
  const double f = MedianChiSquareScale(e, q, r2, options);
  const double dof = 2.0 * static_cast<double>(n);
  return std::clamp(f * dof / (dof - 4.0), options.noise_scale_min, options.noise_scale_max);
}

double UpdateNoiseScale(double f, const std::vector<double>& innovations, const std::vector<bool>& rejected,
                        const std::vector<double>& fix_times_s, const SmootherOptions& options) {
  // A fix's neighbours closer than the fixes' error correlation time share its error and predict it: the
  // innovations then understate DR's error, and the closure estimate over longer spans stands.
  if (fix_times_s.size() >= 2) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < fix_times_s.size(); ++i) gaps.push_back(fix_times_s[i] - fix_times_s[i - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    if (gaps[gaps.size() / 2] < options.fix_error_correlation_s) return f;
  }
  std::vector<double> z2;
  for (std::size_t i = 0; i < innovations.size(); ++i) {
    if (!rejected[i]) z2.push_back(innovations[i] * innovations[i]);
  }
  if (!options.estimate_noise_scale || z2.size() < kMinSegmentsForNoiseScale) return f;
  std::nth_element(z2.begin(), z2.begin() + z2.size() / 2, z2.end());
  const double ratio = z2[z2.size() / 2] / (2.0 * std::log(2.0));
  return std::clamp(f * ratio, options.noise_scale_min, options.noise_scale_max);
}

}  // namespace reckon::graph_internal
