// Measuring the odometry's variance factor on dense GPS (graph/noise_calibration.h).
#include "graph/noise_calibration.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.h"
#include "graph/internal/noise_scale.h"
#include "graph/internal/odometry.h"
#include "graph/internal/preparation.h"

namespace reckon {

using graph_internal::FixSigma;
using graph_internal::MedianChiSquareScale;
using graph_internal::OdometrySums;
using graph_internal::PieceWalker;
using graph_internal::Rotation;
using graph_internal::SpanEnd;
using graph_internal::SpanStart;
using graph_internal::WeightingModel;

double NoiseScaleCurve::At(double span) const {
  if (span_s.empty()) return 1.0;
  if (!(span > span_s.front())) return factor.front();
  if (!(span < span_s.back())) return factor.back();
  std::size_t i = 1;
  while (span_s[i] < span) ++i;
  const double w = std::log(span / span_s[i - 1]) / std::log(span_s[i] / span_s[i - 1]);
  return std::exp((1.0 - w) * std::log(factor[i - 1]) + w * std::log(factor[i]));
}

namespace {

// The bias in force at t: the estimate at the latest bias time not after t (the first before them all).
double BiasAt(const std::vector<double>& t_s, const std::vector<double>& bias_rad, double t) {
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  return bias_rad[it == t_s.begin() ? 0 : static_cast<std::size_t>(it - t_s.begin()) - 1];
}

}  // namespace

NoiseScaleCurve MeasureNoiseScale(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& dense,
                                  const DenseFit& fit, const SmootherOptions& options,
                                  const std::vector<double>& spans_s, const std::string& context) {
  const SpeedModel& model = fit.model;
  const std::vector<double>& bias_t_s = fit.bias_t_s;
  const std::vector<double>& bias_rad = fit.bias_rad;
  NoiseScaleCurve curve;
  if (epochs.empty() || dense.size() < 2 || bias_t_s.empty() || bias_t_s.size() != bias_rad.size()) {
    throw InputError(context + ": cannot measure the dead-reckoning noise level: it needs epochs, dense GPS and "
                     "the heading bias estimated on them");
  }
  // The noise model at the measured speed model, unscaled: the factor is what multiplies it.
  const WeightingModel weighting{model.m_mps_per_g, model.c_mps, 1.0, options.across_track_scale};
  const double t_begin = std::max(SpanStart(epochs), dense.front().t_s);
  const double t_end = std::min(SpanEnd(epochs), dense.back().t_s);
  std::vector<double> times(dense.size());
  for (std::size_t i = 0; i < dense.size(); ++i) times[i] = dense[i].t_s;
  // The dense fix nearest to t, if within a second (the 1 Hz GPS has outages: a window must end on a fix).
  const auto fix_near = [&](double t) -> const LocalFix* {
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    const LocalFix* best = nullptr;
    for (auto c : {it, it == times.begin() ? it : it - 1}) {
      if (c == times.end()) continue;
      const LocalFix& f = dense[static_cast<std::size_t>(c - times.begin())];
      if (std::fabs(f.t_s - t) <= 1.0 && (best == nullptr || std::fabs(f.t_s - t) < std::fabs(best->t_s - t))) {
        best = &f;
      }
    }
    return best;
  };
  for (double span : spans_s) {
    std::vector<Eigen::Vector2d> e;
    std::vector<Eigen::Matrix2d> q;
    std::vector<double> r2;
    for (double t0 = t_begin; t0 + span <= t_end; t0 += 0.5 * span) {
      const LocalFix* a = fix_near(t0);
      const LocalFix* b = fix_near(t0 + span);
      if (a == nullptr || b == nullptr || !(b->t_s > a->t_s) || a->t_s < t_begin || b->t_s > t_end) continue;
      PieceWalker walker(epochs, a->t_s);
      const OdometrySums sums = walker.SumTo(b->t_s, weighting, options);
      const Eigen::Vector2d d(b->east_m - a->east_m, b->north_m - a->north_m);
      e.push_back(Rotation(BiasAt(bias_t_s, bias_rad, a->t_s)).transpose() * d -
                  sums.Mean(model.m_mps_per_g, model.c_mps));
      q.push_back(sums.q);
      r2.push_back(std::pow(FixSigma(*a, options), 2) + std::pow(FixSigma(*b, options), 2));
    }
    if (e.size() < kMinCalibrationWindows) continue;
    curve.span_s.push_back(span);
    curve.factor.push_back(MedianChiSquareScale(e, q, r2, options));
    curve.windows.push_back(e.size());
  }
  return curve;
}

}  // namespace reckon
