// The odometry's variance factor (graph/internal/noise_scale.h).
#include "graph/internal/noise_scale.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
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

// A deployment's closures against its fixes: e = R(−b)·(F_b − F_a) − (m·A + c·B) (metres, in the magnetic frame of
// the span's first fix), q its odometry covariance at scale 1 (m²), r2 the two fixes' summed per-axis variances (m²).
struct Closures {
  std::vector<Eigen::Vector2d> e;
  std::vector<Eigen::Matrix2d> q;
  std::vector<double> r2;
};

// The heading bias of every segment and the speed model (m, c) that closures are evaluated at.
struct ClosureModel {
  const std::vector<double>& bias_rad;
  double m, c;
};

// Closures over runs of whole segments, each from a fix to the first fix after it where end_here(from, to) holds,
// the next run starting there (the first at fix `first`; a remainder at the end where it never holds is left out).
// The segments are added up in the magnetic frame of the run's first fix (the bias differs per segment); the two
// fixes' errors count as independent.
template <class EndHere>
Closures RunClosures(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                     const ClosureModel& model, std::size_t first, EndHere end_here) {
  const std::vector<double>& bias_rad = model.bias_rad;
  const double m = model.m, c = model.c;
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  Closures out;
  std::size_t start = first;
  OdometrySums span;
  for (std::size_t k = first; k < segments_unscaled.size(); ++k) {
    OdometrySums rotated = segments_unscaled[k];
    const Eigen::Matrix2d turn = Rotation(bias_rad[start]).transpose() * Rotation(bias_rad[k]);
    rotated.a = turn * rotated.a;
    rotated.b = turn * rotated.b;
    rotated.q = turn * rotated.q * turn.transpose();
    span.Add(rotated);
    if (!end_here(start, k + 1)) continue;
    const LocalFix& a = ctx.fixes[prep.used[start]];
    const LocalFix& b = ctx.fixes[prep.used[k + 1]];
    const Eigen::Vector2d d(b.east_m - a.east_m, b.north_m - a.north_m);
    out.e.push_back(Rotation(bias_rad[start]).transpose() * d - span.Mean(m, c));
    out.r2.push_back(std::pow(FixSigma(a, options), 2) + std::pow(FixSigma(b, options), 2));
    out.q.push_back(span.q);
    start = k + 1;
    span = OdometrySums{};
  }
  return out;
}

// Closures over spans at least fix_error_correlation_s long, so that the fixes at the two ends err independently
// (consecutive dense fixes share their error, and their closures would understate DR's). Segments add up exactly.
Closures LongClosures(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                      const std::vector<double>& bias_rad, double m, double c) {
  const std::vector<double>& t = ctx.prep.fix_times_s;
  const double min_span_s = ctx.options.fix_error_correlation_s;
  return RunClosures(ctx, segments_unscaled, ClosureModel{bias_rad, m, c}, 0,
                     [&](std::size_t from, std::size_t to) { return t[to] - t[from] >= min_span_s; });
}

// Closures between consecutive fixes, whatever their span. With shared_error_out, the fixes' shared error is taken
// out of each closure's fix variance (per axis σa² + σb² − 2ρ·σa·σb, ρ the correlation the problem gives the
// pair), so that short closures do not understate DR's error; without, the ends count as independent.
Closures ConsecutiveClosures(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                             const std::vector<double>& bias_rad, double m, double c, bool shared_error_out) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  Closures out;
  for (std::size_t k = 0; k < segments_unscaled.size(); ++k) {
    const LocalFix& a = ctx.fixes[prep.used[k]];
    const LocalFix& b = ctx.fixes[prep.used[k + 1]];
    const Eigen::Vector2d d(b.east_m - a.east_m, b.north_m - a.north_m);
    out.e.push_back(Rotation(bias_rad[k]).transpose() * d - segments_unscaled[k].Mean(m, c));
    const double sa = FixSigma(a, options), sb = FixSigma(b, options);
    const double rho = shared_error_out ? FixErrorCorrelation(prep, k + 1, options) : 0.0;
    out.r2.push_back(sa * sa + sb * sb - 2.0 * rho * sa * sb);
    out.q.push_back(segments_unscaled[k].q);
  }
  return out;
}

// Closures between consecutive fixes that are not `left_out`, the segments across a left-out fix added up.
Closures ClosuresBetweenKeptFixes(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                                  const std::vector<double>& bias_rad, double m, double c,
                                  const std::vector<bool>& left_out) {
  const auto first = static_cast<std::size_t>(std::find(left_out.begin(), left_out.end(), false) - left_out.begin());
  return RunClosures(ctx, segments_unscaled, ClosureModel{bias_rad, m, c}, first,
                     [&](std::size_t, std::size_t to) { return !left_out[to]; });
}

// A deployment with fewer than kMinSegmentsForNoiseScale closures of at least fix_error_correlation_s but at least
// as many between consecutive fixes: those closures (ConsecutiveClosures). Their factor and the level measured
// elsewhere (the training trial's curve at this spacing, or 1: options.fallback_noise_scale) are combined in log,
// the latter counting as kMinSegmentsForNoiseScale closures: a handful of the deployment's own closures moves the
// level, a single odd one cannot set it.
double FewClosuresNoiseScale(const SmootherContext& ctx, const std::vector<OdometrySums>& segments_unscaled,
                             const std::vector<double>& bias_rad, double m, double c) {
  const SmootherOptions& options = ctx.options;
  const Closures closures = ConsecutiveClosures(ctx, segments_unscaled, bias_rad, m, c, true);
  const double fallback = options.fallback_noise_scale;
  if (closures.e.empty()) return fallback;
  const double own =
      DegreesOfFreedomCorrected(MedianChiSquareScale(closures.e, closures.q, closures.r2, options), closures.e.size());
  const double n_own = static_cast<double>(closures.e.size());
  const double n_fallback = static_cast<double>(kMinSegmentsForNoiseScale);
  const double log_f = (n_own * std::log(own) + n_fallback * std::log(fallback)) / (n_own + n_fallback);
  return std::clamp(std::exp(log_f), options.noise_scale_min, options.noise_scale_max);
}

// Fewer closures than this leave the shape as configured: the fit has two parameters (f and κ), and the prior on
// log κ, not a median as for the level, keeps a fit from a few closures moderate. On hand-held walks with 3-4
// closures (a fix every 2 minutes) it took the smoother from 1.23 to 1.11 × DCDR on the choosing walks
// (`bench_hand_held_walks 40 1`; 1.02 to 1.00 on the reporting walks, `bench_hand_held_walks`).
constexpr std::size_t kMinClosuresForShape = 3;

// At most this many closures enter the shape's fit, evenly spread: it is a grid search (81 × 42 passes over them,
// 161 × 42 in the refit), and a few thousand closures pin two parameters as well as more would. With the defaults
// a deployment with fewer than 5 closures of 120 s has at most a few hundred; more only where
// fix_error_correlation_s is set longer than the deployment.
constexpr std::size_t kMaxShapeClosures = 4000;

// The normal prior on log κ of a shape fit: its SD, and the grid searched, log κ₀ ± half_width_log.
struct ShapePrior {
  double sd_log = 1.0;
  double half_width_log = 4.0;
};

// The prior of the fit before any fix is judged (EstimateAcrossTrackScale): a factor e either way. With a handful of
// closures it is also what keeps a bad fix from reading as across-track DR error (docs/smoother.md, "The error's
// shape").
constexpr ShapePrior kShapePriorUnjudged{1.0, 4.0};

// The prior of the refit between passes (RefitAcrossTrackScale), on closures whose fixes the pass has judged: as wide
// as κ can physically be, about e^-5 (a collar heading good to 0.02 rad, its speed to 30 %) to e^9 (a phone compass
// 0.5 rad off, systematically, its speed good to 5 %) about the configured 1.
constexpr ShapePrior kShapePriorJudged{3.0, 8.0};

// The across-track factor κ of EstimateAcrossTrackScale: (log f, log κ) maximising the closures' bivariate t
// likelihood (ν = 4) with scale f·(Q_along + κ·Q_across) + R times the prior on log κ about the configured factor
// κ₀, on a grid of log κ₀ ± prior.half_width_log in steps of 0.1, f by golden section on log f for each. along
// holds the closures' along-track covariances, full the whole ones collapsed at the factor full_scale, with the
// same e and r2.
double FitAcrossTrackFactor(const Closures& full, const Closures& along, double full_scale, const ShapePrior& prior,
                            const SmootherOptions& options) {
  const std::size_t stride = (full.e.size() + kMaxShapeClosures - 1) / kMaxShapeClosures;
  std::vector<Eigen::Vector2d> e;
  std::vector<Eigen::Matrix2d> q_along, q_across;
  std::vector<double> r2;
  for (std::size_t i = 0; i < full.e.size(); i += stride) {
    e.push_back(full.e[i]);
    q_along.push_back(along.q[i]);
    q_across.push_back((full.q[i] - along.q[i]) / full_scale);  // At κ = 1.
    r2.push_back(std::max(0.0, full.r2[i]));
  }
  // Negative log posterior of (log f, log κ): bivariate t with ν = 4, ½·log|S| + ((ν + 2)/2)·log(1 + eᵀS⁻¹e/ν), S =
  // f·(Q_along + κ·Q_across) + R·I, plus the prior ½·((log κ − log κ₀)/SD)².
  constexpr double kNu = 4.0;
  const double log_k0 = std::log(options.across_track_scale);
  const auto cost = [&](double log_f, double log_k) {
    const double f = std::exp(log_f), kappa = std::exp(log_k);
    double total = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const Eigen::Matrix2d s = f * (q_along[i] + kappa * q_across[i]) + r2[i] * Eigen::Matrix2d::Identity();
      const double det = s.determinant();
      if (!(det > 0.0)) return std::numeric_limits<double>::infinity();
      const Eigen::Matrix2d inv = (Eigen::Matrix2d() << s(1, 1), -s(0, 1), -s(1, 0), s(0, 0)).finished() / det;
      total += 0.5 * std::log(det) + 0.5 * (kNu + 2.0) * std::log1p(e[i].dot(inv * e[i]) / kNu);
    }
    return total + 0.5 * std::pow((log_k - log_k0) / prior.sd_log, 2);
  };
  // For each κ on the grid (steps of 0.1), the least cost over f by golden section on log f; then the best κ.
  const auto least_cost_at = [&](double log_k) {
    double lo = std::log(options.noise_scale_min) - 2.0, hi = std::log(options.noise_scale_max);
    constexpr double kGolden = 0.6180339887498949;
    double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
    double c1 = cost(x1, log_k), c2 = cost(x2, log_k);
    for (int it = 0; it < 40; ++it) {
      if (c1 < c2) {
        hi = x2, x2 = x1, c2 = c1;
        x1 = hi - kGolden * (hi - lo);
        c1 = cost(x1, log_k);
      } else {
        lo = x1, x1 = x2, c1 = c2;
        x2 = lo + kGolden * (hi - lo);
        c2 = cost(x2, log_k);
      }
    }
    return std::min(c1, c2);
  };
  double best = std::numeric_limits<double>::infinity(), best_log_k = log_k0;
  const int steps = static_cast<int>(std::lround(prior.half_width_log / 0.1));
  for (int j = -steps; j <= steps; ++j) {
    const double log_k = log_k0 + 0.1 * j;
    const double value = least_cost_at(log_k);
    if (value < best) best = value, best_log_k = log_k;
  }
  return std::exp(best_log_k);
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
  const SmootherOptions& options = ctx.options;
  if (!options.estimate_noise_scale) {
    return NoiseScales{1.0, std::numeric_limits<double>::infinity(), "configured (not estimated)"};
  }
  const Closures long_closures = LongClosures(ctx, segments_unscaled, bias_rad, m, c);
  const std::size_t n = long_closures.e.size();
  if (n >= kMinSegmentsForNoiseScale) {
    const double f = MedianChiSquareScale(long_closures.e, long_closures.q, long_closures.r2, options);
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

AcrossTrackShape EstimateAcrossTrackScale(const SmootherContext& ctx, const std::vector<OdometrySums>& full,
                                          const std::function<std::vector<OdometrySums>()>& collapse_along_only,
                                          const std::vector<double>& bias_rad, double m, double c) {
  const SmootherOptions& options = ctx.options;
  AcrossTrackShape out;
  out.scale = options.across_track_scale;
  out.source = "configured";
  if (!options.estimate_across_track_scale) return out;
  // Only with fewer than 5 closures of fix_error_correlation_s (so that the level does not come from long ones),
  // from the closures between consecutive fixes: a short deployment with dense fixes, where over a short, nearly
  // straight span along and across track part cleanly, or one with 4-5 fixes in all. Over long winding spans they
  // do not (both covariances nearly round): on trials whose error had exactly the model's shape, 71 closures of 5
  // minutes gave κ = 1.2-3.0, and at 5 s between dense fixes the fixes' jitter reads as DR's shape
  // (docs/smoother.md, "The error's shape"). The ends count as independent, not less their shared error as for the
  // level: a closure its fixes can explain then leaves the shape where it was. Both collapses have the same means,
  // so the closures e are the same and only the covariances differ.
  if (LongClosures(ctx, full, bias_rad, m, c).e.size() >= kMinSegmentsForNoiseScale) {
    out.source = "configured (the level comes from closures of " +
                 Formatted("%.0f s", options.fix_error_correlation_s) + " or more)";
    return out;
  }
  const Closures closures = ConsecutiveClosures(ctx, full, bias_rad, m, c, false);
  if (closures.e.size() < kMinClosuresForShape) {
    out.source = "configured (fewer than " + std::to_string(kMinClosuresForShape) + " closures)";
    return out;
  }
  const Closures along = ConsecutiveClosures(ctx, collapse_along_only(), bias_rad, m, c, false);
  out.scale = FitAcrossTrackFactor(closures, along, options.across_track_scale, kShapePriorUnjudged, options);
  out.source = std::to_string(closures.e.size()) + " closures between consecutive fixes";
  out.fitted = true;
  return out;
}

AcrossTrackShape RefitAcrossTrackScale(const SmootherContext& ctx, const std::vector<bool>& rejected,
                                       const AcrossTrackShape& current) {
  if (!current.fitted || !ctx.options.refit_across_track_scale) return current;
  const std::size_t kept = static_cast<std::size_t>(std::count(rejected.begin(), rejected.end(), false));
  if (kept < kMinClosuresForShape + 1) return current;
  // The first fit's segments, at the initial guess: a solution's per-fix biases would absorb part of each closure.
  const Preparation& prep = ctx.prep;
  const InitialGuess& init = prep.init;
  const std::vector<double> bias(rejected.size(), init.bias_rad);
  const Closures closures =
      ClosuresBetweenKeptFixes(ctx, prep.shape_full_segments, bias, init.m_mps_per_g, init.c_mps, rejected);
  const Closures along =
      ClosuresBetweenKeptFixes(ctx, prep.shape_along_segments, bias, init.m_mps_per_g, init.c_mps, rejected);
  AcrossTrackShape out;
  out.scale = FitAcrossTrackFactor(closures, along, ctx.options.across_track_scale, kShapePriorJudged, ctx.options);
  out.source = std::to_string(closures.e.size()) +
               " closures between consecutive fixes kept by the outlier test (refitted between passes)";
  out.fitted = true;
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
