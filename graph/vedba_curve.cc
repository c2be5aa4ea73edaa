// The speed curve of a training trial (graph/vedba_curve.h).
#include "graph/vedba_curve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace reckon {
namespace {

// One epoch of a window: its VeDBA, its gait level and its movement direction times its length, τ·u(φ), s (zero
// if stationary).
struct EpochTerm {
  double vedba_g = 0.0;
  double level_g = 0.0;
  Eigen::Vector2d tau_u = Eigen::Vector2d::Zero();
};

// A window of consecutive epochs: the GPS displacement across it in the magnetic frame (rotated back by the bias),
// and its epochs [begin, end) in the terms.
struct Window {
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();
  std::size_t begin = 0, end = 0;
};

struct Windows {
  std::vector<EpochTerm> terms;
  std::vector<Window> windows;
};

// Position at t_s, linear between the two fixes around it; false where they are more than max_gap_s apart.
bool PositionAt(const std::vector<LocalFix>& fixes, double t_s, double max_gap_s, Eigen::Vector2d* p) {
  auto it = std::lower_bound(fixes.begin(), fixes.end(), t_s, [](const LocalFix& f, double t) { return f.t_s < t; });
  if (it == fixes.end() || it == fixes.begin()) {
    if (it == fixes.end() || it->t_s != t_s) return false;
    *p = {it->east_m, it->north_m};
    return true;
  }
  const LocalFix& b = *it;
  const LocalFix& a = *(it - 1);
  if (b.t_s - a.t_s > max_gap_s) return false;
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  *p = {a.east_m + w * (b.east_m - a.east_m), a.north_m + w * (b.north_m - a.north_m)};
  return std::isfinite(p->x()) && std::isfinite(p->y());
}

// The heading bias in force at t_s: that of the segment starting at the last bias sample at or before it.
double BiasAt(const std::vector<BiasSample>& bias, double t_s) {
  if (bias.empty()) return 0.0;
  auto it = std::upper_bound(bias.begin(), bias.end(), t_s, [](double t, const BiasSample& b) { return t < b.t_s; });
  const BiasSample& b = it == bias.begin() ? *it : *(it - 1);
  return std::isfinite(b.bias_rad) ? b.bias_rad : 0.0;
}

bool Moving(const Epoch& e) { return !e.stationary && std::isfinite(e.vedba_g) && std::isfinite(e.heading_rad); }

bool Usable(const Epoch& e) { return (e.stationary || Moving(e)) && e.dt_s > 0.0; }

bool Touch(const Epoch& a, const Epoch& b) { return std::fabs(b.t_s - a.t_s - a.dt_s) <= kEpochOverlapTolerance_s; }

// Consecutive runs of kVedbaCurveWindowEpochs touching, usable epochs with GPS at both ends of the run.
Windows MakeWindows(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                    const std::vector<BiasSample>& bias, double max_gap_s) {
  Windows w;
  const std::vector<double> levels = GaitLevels(epochs);
  std::size_t i = 0;
  while (i + kVedbaCurveWindowEpochs <= epochs.size()) {
    std::size_t j = i;
    while (j < i + kVedbaCurveWindowEpochs && Usable(epochs[j]) && (j == i || Touch(epochs[j - 1], epochs[j]))) {
      ++j;
    }
    if (j < i + kVedbaCurveWindowEpochs) {  // Broken by a gap or an unusable epoch: start again after it.
      i = std::max(j, i + 1);
      continue;
    }
    const double t0 = epochs[i].t_s, t1 = epochs[j - 1].t_s + epochs[j - 1].dt_s;
    Eigen::Vector2d p0, p1;
    if (PositionAt(fixes, t0, max_gap_s, &p0) && PositionAt(fixes, t1, max_gap_s, &p1)) {
      const double b = BiasAt(bias, t0);
      const Eigen::Vector2d d = p1 - p0;  // R(−b)·d: back into the magnetic frame.
      Window win;
      win.displacement_m = {std::cos(b) * d.x() - std::sin(b) * d.y(), std::sin(b) * d.x() + std::cos(b) * d.y()};
      win.begin = w.terms.size();
      for (std::size_t k = i; k < j; ++k) {
        const Epoch& e = epochs[k];
        EpochTerm t;
        if (!e.stationary) {
          t.vedba_g = e.vedba_g;
          t.level_g = levels[k];
          const double heading_rad = e.heading_rad;  // Widened: std::sin of a float would be a float's sine.
          t.tau_u = e.dt_s * Eigen::Vector2d(std::sin(heading_rad), std::cos(heading_rad));
        }
        w.terms.push_back(t);
      }
      win.end = w.terms.size();
      w.windows.push_back(win);
    }
    i = j;
  }
  return w;
}

double Quantile(std::vector<double> v, double p) {
  const std::size_t k = static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// Knots at equal-probability quantiles of the moving epochs' gait levels between the 1st and 99th percentile;
// empty if two coincide.
std::vector<double> Knots(const Windows& w, int bins) {
  std::vector<double> x;
  for (const EpochTerm& t : w.terms) {
    if (t.tau_u.squaredNorm() > 0.0) x.push_back(t.level_g);
  }
  std::vector<double> knots;
  if (x.empty()) return knots;
  for (int j = 0; j <= bins; ++j) knots.push_back(Quantile(x, 0.01 + 0.98 * j / bins));
  for (std::size_t j = 1; j < knots.size(); ++j) {
    if (!(knots[j] > knots[j - 1])) return {};
  }
  return knots;
}

// Hat-function weights of x (clamped into the knots): x lies between knots j and j + 1 with weight w on j + 1.
// Returns how far x lies beyond the outer knots, g.
double Hats(const std::vector<double>& knots, double x, std::size_t* j, double* w) {
  const double xc = std::clamp(x, knots.front(), knots.back());
  auto it = std::upper_bound(knots.begin(), knots.end(), xc);
  *j = std::min<std::size_t>(static_cast<std::size_t>(it - knots.begin()), knots.size() - 1) - 1;
  *w = (xc - knots[*j]) / (knots[*j + 1] - knots[*j]);
  return x - xc;
}

// A window's regressors (2 × parameters) for the line (columns m, c) or, with knots, the speeds at the knots of
// the gait level; and in *fixed the part of the displacement the line's slope accounts for (each epoch's VeDBA
// about its level, and the level beyond the outer knots).
Eigen::MatrixXd Regressors(const Windows& w, const Window& win, const std::vector<double>& knots,
                           double outer_slope, Eigen::Vector2d* fixed) {
  const long k = knots.empty() ? 2 : static_cast<long>(knots.size());
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2, k);
  fixed->setZero();
  for (std::size_t i = win.begin; i < win.end; ++i) {
    const EpochTerm& t = w.terms[i];
    if (knots.empty()) {
      x.col(0) += t.vedba_g * t.tau_u;
      x.col(1) += t.tau_u;
      continue;
    }
    std::size_t j = 0;
    double wt = 0.0;
    const double beyond = Hats(knots, t.level_g, &j, &wt);
    *fixed += outer_slope * (t.vedba_g - t.level_g + beyond) * t.tau_u;
    x.col(static_cast<long>(j)) += (1.0 - wt) * t.tau_u;
    x.col(static_cast<long>(j) + 1) += wt * t.tau_u;
  }
  return x;
}

// Least-squares parameters on windows [begin, end): the line's (m, c), or with knots the speeds at them.
Eigen::VectorXd Fit(const Windows& w, std::size_t begin, std::size_t end, const std::vector<double>& knots,
                    double outer_slope) {
  const long k = knots.empty() ? 2 : static_cast<long>(knots.size());
  Eigen::MatrixXd n = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(k);
  for (std::size_t i = begin; i < end; ++i) {
    Eigen::Vector2d fixed;
    const Eigen::MatrixXd x = Regressors(w, w.windows[i], knots, outer_slope, &fixed);
    n += x.transpose() * x;
    r += x.transpose() * (w.windows[i].displacement_m - fixed);
  }
  return n.ldlt().solve(r);
}

// Sum of squared displacement errors, m², of a fit on windows [fb, fe) predicting [pb, pe).
double HeldOutSquares(const Windows& w, const std::vector<double>& knots, std::size_t fb, std::size_t fe,
                      std::size_t pb, std::size_t pe) {
  const double slope = knots.empty() ? 0.0 : Fit(w, fb, fe, {}, 0.0)(0);
  const Eigen::VectorXd theta = Fit(w, fb, fe, knots, slope);
  double sum = 0.0;
  for (std::size_t i = pb; i < pe; ++i) {
    Eigen::Vector2d fixed;
    const Eigen::MatrixXd x = Regressors(w, w.windows[i], knots, slope, &fixed);
    sum += (x * theta + fixed - w.windows[i].displacement_m).squaredNorm();
  }
  return sum;
}

}  // namespace

double VedbaCurve::Apply(double level_g) const {
  if (knots_g.empty() || !std::isfinite(level_g)) return level_g;
  if (level_g <= knots_g.front()) return values_g.front() + (level_g - knots_g.front());
  if (level_g >= knots_g.back()) return values_g.back() + (level_g - knots_g.back());
  auto it = std::upper_bound(knots_g.begin(), knots_g.end(), level_g);
  const std::size_t j = static_cast<std::size_t>(it - knots_g.begin()) - 1;
  const double w = (level_g - knots_g[j]) / (knots_g[j + 1] - knots_g[j]);
  return (1.0 - w) * values_g[j] + w * values_g[j + 1];
}

std::vector<double> GaitLevels(const std::vector<Epoch>& epochs) {
  const std::size_t n = epochs.size(), h = kVedbaCurveHalfWidthEpochs;
  std::vector<double> levels(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t lo = i, hi = i;
    while (lo > 0 && i - lo < h && Touch(epochs[lo - 1], epochs[lo])) --lo;
    while (hi + 1 < n && hi - i < h && Touch(epochs[hi], epochs[hi + 1])) ++hi;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      if (!Moving(epochs[j])) continue;
      sum += epochs[j].vedba_g;
      ++count;
    }
    if (count > 0) levels[i] = sum / static_cast<double>(count);
  }
  return levels;
}

std::vector<Epoch> OnCurveScale(const std::vector<Epoch>& epochs, const VedbaCurve& curve) {
  std::vector<Epoch> out = epochs;
  if (curve.IsIdentity()) return out;
  const std::vector<double> levels = GaitLevels(epochs);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!Moving(out[i]) || !std::isfinite(levels[i])) continue;
    // Not below 0, the smallest VeDBA the line (and the smoother's input check) knows: there the line's own
    // intercept is the floor, which the displacement fit puts near 0 m/s.
    out[i].vedba_g = std::max(0.0, out[i].vedba_g - levels[i] + curve.Apply(levels[i]));
  }
  return out;
}

bool VedbaCurve::IsValid(std::string* error) const {
  if (knots_g.empty() && values_g.empty()) return true;
  if (knots_g.size() < 2 || knots_g.size() != values_g.size()) {
    *error = "vedba_curve: needs at least 2 knots and one value per knot";
    return false;
  }
  for (std::size_t j = 0; j < knots_g.size(); ++j) {
    if (!std::isfinite(knots_g[j]) || !std::isfinite(values_g[j]) || (j > 0 && !(knots_g[j] > knots_g[j - 1]))) {
      *error = "vedba_curve: knots must be finite and strictly increasing, values finite";
      return false;
    }
  }
  return true;
}

VedbaCurveFit FitVedbaCurve(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                            const std::vector<BiasSample>& bias, double max_fix_gap_s) {
  VedbaCurveFit fit;
  const Windows w = MakeWindows(epochs, fixes, bias, max_fix_gap_s);
  fit.windows = w.windows.size();
  const std::size_t half = w.windows.size() / 2;
  double best = kNaN;
  std::vector<double> best_knots;
  for (int bins : kVedbaCurveBins) {
    // Each half must hold more windows (two equations each) than the candidate has parameters, by a margin.
    if (half < kMinWindowsPerCurveParameter * static_cast<std::size_t>(bins + 1)) break;
    const std::vector<double> knots = bins == 1 ? std::vector<double>{} : Knots(w, bins);
    if (bins > 1 && knots.empty()) continue;
    const std::size_t n = w.windows.size();
    const double squares = HeldOutSquares(w, knots, 0, half, half, n) + HeldOutSquares(w, knots, half, n, 0, half);
    const double rms = std::sqrt(squares / static_cast<double>(w.windows.size()));
    fit.candidates.push_back({bins, rms});
    if (std::isfinite(rms) && !(rms >= best)) {
      best = rms;
      fit.bins = bins;
      best_knots = knots;
    }
  }
  if (fit.bins == 1) return fit;
  const Eigen::VectorXd line = Fit(w, 0, w.windows.size(), {}, 0.0);
  if (!(line(0) > 0.0)) {  // No line to express the curve on: keep the line.
    fit.bins = 1;
    return fit;
  }
  const Eigen::VectorXd speeds = Fit(w, 0, w.windows.size(), best_knots, line(0));
  fit.line = {line(0), line(1), kNaN, w.terms.size()};
  fit.curve.knots_g = best_knots;
  for (long j = 0; j < speeds.size(); ++j) fit.curve.values_g.push_back((speeds(j) - line(1)) / line(0));
  return fit;
}

}  // namespace reckon
