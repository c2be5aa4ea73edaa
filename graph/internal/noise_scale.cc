// The odometry's variance factor (graph/internal/noise_scale.h).
#include "graph/internal/noise_scale.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "graph/internal/fix_blocks.h"
#include "graph/internal/rotation.h"

namespace reckon::graph_internal {

namespace {

// Fewer segments than this give too noisy a median for a variance factor: the configured model is kept.
constexpr std::size_t kMinSegmentsForNoiseScale = 5;

// The median-χ² factor of n closures corrected for the 4 parameters fitted to their 2·n coordinates (one constant
// bias, m, c: docs/smoother.md, "Noise model and defaults"); f itself when too few closures to correct.
double DegreesOfFreedomCorrected(double f, std::size_t n) {
  const double dof = 2.0 * static_cast<double>(n);
  return dof > 4.0 ? f * dof / (dof - 4.0) : f;
}

// A deployment with fewer than kMinSegmentsForNoiseScale closures of at least fix_error_correlation_s but at least
// as many between consecutive fixes: those closures, whatever their span, with the fixes' shared error taken out of
// each closure's fix variance (per axis σa² + σb² − 2ρ·σa·σb, ρ the correlation the problem gives the pair), so
// that short closures do not understate DR's error. Their factor and the level measured elsewhere (the training
// trial's curve at this spacing, or 1: options.fallback_noise_scale) are combined in log, the latter counting as
// kMinSegmentsForNoiseScale closures: a handful of the deployment's own closures moves the level, a single odd one
// cannot set it.
double FewClosuresNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                             const std::vector<double>& bias_rad, double m, double c) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  std::vector<Eigen::Vector2d> e;
  std::vector<double> r2;
  std::vector<Eigen::Matrix2d> q;
  for (std::size_t k = 0; k < segments_unscaled.size(); ++k) {
    const LocalFix& a = ctx.fixes[prep.used[k]];
    const LocalFix& b = ctx.fixes[prep.used[k + 1]];
    const Eigen::Vector2d d(b.east_m - a.east_m, b.north_m - a.north_m);
    e.push_back(Rotation(bias_rad[k]).transpose() * d - segments_unscaled[k].Mean(m, c));
    const double sa = FixSigma(a, options), sb = FixSigma(b, options);
    const double rho = FixErrorCorrelation(prep, k + 1, options);
    r2.push_back(sa * sa + sb * sb - 2.0 * rho * sa * sb);
    q.push_back(segments_unscaled[k].q);
  }
  const double fallback = options.fallback_noise_scale;
  if (e.empty()) return fallback;
  const double own = DegreesOfFreedomCorrected(MedianChiSquareScale(e, q, r2, options), e.size());
  const double n_own = static_cast<double>(e.size());
  const double n_fallback = static_cast<double>(kMinSegmentsForNoiseScale);
  const double log_f = (n_own * std::log(own) + n_fallback * std::log(fallback)) / (n_own + n_fallback);
  return std::clamp(std::exp(log_f), options.noise_scale_min, options.noise_scale_max);
}

// One number for the summary's noise_source, with a printf format.
std::string Formatted(const char* format, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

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

NoiseScales EstimateNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                               const std::vector<double>& bias_rad, double m, double c) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  if (!options.estimate_noise_scale) {
    return NoiseScales{1.0, std::numeric_limits<double>::infinity(), "configured (not estimated)"};
  }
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
  if (n >= kMinSegmentsForNoiseScale) {
    const double f = MedianChiSquareScale(e, q, r2, options);
    const std::string source =
        std::to_string(n) + " closures of " + Formatted("%.0f s", options.fix_error_correlation_s) + " or more";
    return NoiseScales{std::clamp(DegreesOfFreedomCorrected(f, n), options.noise_scale_min, options.noise_scale_max),
                       std::numeric_limits<double>::infinity(), source};
  }
  const double fallback = options.fallback_noise_scale;
  const std::string elsewhere =
      "the level " + Formatted("%.3g", fallback) + " measured elsewhere (the training trial, or 1 without one)";
  if (segments_unscaled.size() < kMinSegmentsForNoiseScale) {
    // Fewer than 5 closures of any span: too few for a median, and a level set from them would also scale the
    // redundancy test that judges them (docs/smoother.md, "Noise levels from the data").
    return NoiseScales{fallback, std::numeric_limits<double>::infinity(),
                       "fewer than 5 closures: " + elsewhere};
  }
  // Too few long closures, but enough short ones: those, with the level measured elsewhere for this individual.
  NoiseScales out;
  out.odometry = FewClosuresNoiseScale(ctx, segments_unscaled, bias_rad, m, c);
  out.redundancy_cap = fallback;
  out.from_short_closures = true;
  out.source =
      std::to_string(segments_unscaled.size()) + " closures between consecutive fixes, pooled with " + elsewhere;
  return out;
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
