// Stages shared by both smoother formulations (graph/internal/smoother_stages.h).
#include "graph/internal/smoother_stages.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "graph/noise_calibration.h"

namespace reckon::graph_internal {

namespace {

// Epochs may touch with rounding: a start this much before the previous end still counts as "after" it, seconds.
constexpr double kEpochOverlapTolerance_s = 1e-6;
// Fewer segments than this give too noisy a median for a variance factor: the configured model is kept.
constexpr std::size_t kMinSegmentsForNoiseScale = 5;
// Fewer fixes than this: a leave-one-out prediction has too little support to call any fix an outlier.
constexpr std::size_t kMinFixesForRejection = 5;
// A node whose information is almost all its own fix's has no prediction to test the fix against (relative).
constexpr double kMinPredictionInformation = 1e-6;
// Fix error correlations below this are treated as none (fixes more than ~7 correlation times apart): the
// difference is far below any fix's accuracy, and a plain fix residual keeps such problems as they were.
constexpr double kMinFixErrorCorrelation = 1e-3;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

// The generator of R: dR(b)/db = K·R(b).
Eigen::Matrix2d RotationGenerator() {
  Eigen::Matrix2d k;
  k << 0.0, 1.0, -1.0, 0.0;
  return k;
}

// Index of the epoch covering t (a fix time inside the span), or npos when t is in a gap.
std::size_t EpochAt(const std::vector<Epoch>& epochs, double t) {
  auto it = std::upper_bound(epochs.begin(), epochs.end(), t, [](double x, const Epoch& e) { return x < e.t_s; });
  if (it == epochs.begin()) return static_cast<std::size_t>(-1);
  const std::size_t i = static_cast<std::size_t>(it - epochs.begin()) - 1;
  const double end = epochs[i].t_s + epochs[i].dt_s;
  if (t < end || (i + 1 == epochs.size() && t <= end)) return i;
  return static_cast<std::size_t>(-1);
}

}  // namespace

void CheckSmootherInput(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                        const SmootherOptions& options, const SpeedModel* prior) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw InputError("smoother options: " + error + "; correct the option (defaults in graph/smoother_options.h)");
  }
  if (epochs.empty()) {
    throw InputError(
        "smoother: no epochs: dead reckoning needs 2 s epochs; build them from the accelerometer and magnetometer "
        "(reckon epochs) or supply epochs.csv");
  }
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    const Epoch& e = epochs[i];
    const std::string at = "smoother: epoch " + std::to_string(i) + " (t = " + Num(e.t_s) + " s)";
    if (!std::isfinite(e.t_s) || !(std::isfinite(e.dt_s) && e.dt_s > 0.0)) {
      throw InputError(at + ": time or length is not finite and positive; rebuild the epochs");
    }
    if (!std::isfinite(e.vedba_g) || e.vedba_g < 0.0 || !std::isfinite(e.heading_rad)) {
      throw InputError(at +
                       ": VeDBA or heading is missing (NaN) or VeDBA is negative; drop such epochs (a sensor "
                       "gap) before smoothing");
    }
    if (i > 0) {
      const Epoch& p = epochs[i - 1];
      if (e.t_s < p.t_s + p.dt_s - kEpochOverlapTolerance_s) {
        throw InputError(at + ": starts before epoch " + std::to_string(i - 1) + " ends (" + Num(p.t_s + p.dt_s) +
                         " s): epochs must be sorted by time and must not overlap; sort them and drop duplicates");
      }
    }
  }
  if (fixes.empty()) {
    throw InputError(
        "smoother: no GPS fixes: positions are unobservable from dead reckoning alone; supply at least one fix "
        "(two for self-calibration), or lower the accuracy filter (--max-h-acc-m) if all were dropped");
  }
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const LocalFix& f = fixes[i];
    const std::string at = "smoother: fix " + std::to_string(i) + " (t = " + Num(f.t_s) + " s)";
    if (!std::isfinite(f.t_s) || !std::isfinite(f.east_m) || !std::isfinite(f.north_m)) {
      throw InputError(at + ": time or position is not finite; drop the fix");
    }
    if (!(std::isnan(f.h_acc_m) || f.h_acc_m > 0.0)) {
      throw InputError(at + ": h_acc_m must be > 0 or missing (NaN); fix or drop the accuracy column");
    }
    if (i > 0 && !(f.t_s > fixes[i - 1].t_s)) {
      throw InputError(at + ": fixes must be strictly increasing in time (fix " + std::to_string(i - 1) + " is at " +
                       Num(fixes[i - 1].t_s) + " s); sort them and drop duplicates");
    }
  }
  if (prior != nullptr &&
      !(std::isfinite(prior->m_mps_per_g) && prior->m_mps_per_g > 0.0 && std::isfinite(prior->c_mps))) {
    throw InputError("smoother: the prior speed model has m = " + Num(prior->m_mps_per_g) +
                     ", c = " + Num(prior->c_mps) +
                     ": m must be > 0 and c finite; refit the training trial or self-calibrate "
                     "(no prior)");
  }
}

double FixSigma(const LocalFix& fix, const SmootherOptions& options) {
  // h_acc is the radial 1-σ (DRMS, sqrt(σ_e² + σ_n²)); a round error has per-axis σ = h_acc/√2.
  const double s = std::isfinite(fix.h_acc_m) ? fix.h_acc_m / std::sqrt(2.0) : options.fix_sigma_missing_m;
  return std::max(s, options.fix_sigma_floor_m);
}

Preparation Prepare(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                    const SmootherOptions& options, const SpeedModel* prior, int num_threads) {
  CheckSmootherInput(epochs, fixes, options, prior);
  Preparation prep;
  const double t0 = SpanStart(epochs), t1 = SpanEnd(epochs);
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    if (fixes[i].t_s >= t0 && fixes[i].t_s <= t1) {
      prep.used.push_back(i);
      prep.fix_times_s.push_back(fixes[i].t_s);
    } else {
      ++prep.outside;
    }
  }
  prep.self_calibrated = prior == nullptr;
  if (prep.used.empty()) {
    throw InputError("smoother: none of the " + std::to_string(fixes.size()) + " fixes lies within the epochs (" +
                     Num(t0) + " to " + Num(t1) + " s): check that GPS and sensors share one clock (Unix seconds)");
  }
  if (prep.self_calibrated && prep.used.size() < 2) {
    throw InputError("smoother: self-calibration needs at least 2 fixes within the epochs (found " +
                     std::to_string(prep.used.size()) +
                     "): give a prior speed model from a training trial, or more fixes");
  }
  {
    std::vector<double> moving;
    for (const Epoch& e : epochs) {
      if (!e.stationary) moving.push_back(e.vedba_g);
    }
    if (!moving.empty()) {
      std::nth_element(moving.begin(), moving.begin() + moving.size() / 2, moving.end());
      prep.typical_vedba_g = moving[moving.size() / 2];
    }
  }
  prep.reference = prior ? *prior : SpeedModel{options.default_m_mps_per_g, options.default_c_mps, kNaN, 0};

  const std::size_t k = prep.used.size();
  if (k >= 2) {
    const WeightingModel w{prep.reference.m_mps_per_g, prep.reference.c_mps};
    const std::vector<OdometrySums> segs = CollapseSegments(epochs, prep.fix_times_s, w, options, num_threads);
    std::vector<Eigen::Vector2d> disp(k - 1);
    std::vector<double> var(k - 1);
    for (std::size_t i = 0; i + 1 < k; ++i) {
      const LocalFix& a = fixes[prep.used[i]];
      const LocalFix& b = fixes[prep.used[i + 1]];
      disp[i] = Eigen::Vector2d(b.east_m - a.east_m, b.north_m - a.north_m);
      var[i] = std::pow(FixSigma(a, options), 2) + std::pow(FixSigma(b, options), 2);
    }
    prep.init = InitialiseFromSegments(segs, disp, var, prep.reference, prep.typical_vedba_g);
    const WeightingModel at_init{prep.init.m_mps_per_g, prep.init.c_mps, 1.0};
    prep.noise_scale = EstimateNoiseScale(
        prep, fixes, options, CollapseSegments(epochs, prep.fix_times_s, at_init, options, num_threads),
        std::vector<double>(k, prep.init.bias_rad), prep.init.m_mps_per_g, prep.init.c_mps);
  } else {
    prep.init.m_mps_per_g = prep.reference.m_mps_per_g;
    prep.init.c_mps = prep.reference.c_mps;
    prep.init.bias_rad = options.bias_prior_mean_rad;
    prep.init.note = "one fix: prior speed model and prior bias";
  }
  if (prep.self_calibrated) {
    // Weak priors centred on the data's own closed-form fit.
    prep.log_m_mean = std::log(prep.init.m_mps_per_g);
    prep.log_m_sigma = options.selfcal_m_sigma_log;
    prep.c_mean = prep.init.c_mps;
    prep.c_sigma = options.selfcal_c_sigma_mps;
  } else {
    prep.log_m_mean = std::log(prior->m_mps_per_g);
    prep.log_m_sigma = options.m_prior_sigma_log;
    prep.c_mean = prior->c_mps;
    prep.c_sigma = options.c_prior_sigma_mps;
  }
  return prep;
}

double FixErrorCorrelation(const Preparation& prep, std::size_t k, const SmootherOptions& options) {
  if (k == 0 || k >= prep.fix_times_s.size() || !options.correlate_fix_errors ||
      !(options.fix_error_correlation_s > 0.0)) {
    return 0.0;
  }
  const double rho = std::exp(-(prep.fix_times_s[k] - prep.fix_times_s[k - 1]) / options.fix_error_correlation_s);
  return rho < kMinFixErrorCorrelation ? 0.0 : rho;
}

void AddObservations(const Preparation& prep, const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                     const SmootherOptions& options, const std::vector<std::size_t>& fix_nodes,
                     const std::vector<bool>& rejected, ProblemSpec* spec) {
  const std::size_t k = prep.used.size();
  spec->num_biases = k;
  for (std::size_t i = 0; i < k; ++i) {
    const LocalFix& f = fixes[prep.used[i]];
    if (i + 1 < k) {
      const double dt = prep.fix_times_s[i + 1] - prep.fix_times_s[i];
      spec->walks.push_back({i, i + 1, options.bias_random_walk_rad_per_sqrt_s * std::sqrt(dt)});
    }
    if (rejected[i]) continue;
    // The error is shared with the previous fix when that one is in the problem too; after a rejected fix the run
    // starts afresh (an AR(1) link across it would couple nodes two apart and leave the chain).
    const double rho = i > 0 && !rejected[i - 1] ? FixErrorCorrelation(prep, i, options) : 0.0;
    spec->fixes.push_back({fix_nodes[i], prep.used[i], f.east_m, f.north_m, FixSigma(f, options), rho});
    const std::size_t e = EpochAt(epochs, f.t_s);
    const bool moving = e != static_cast<std::size_t>(-1) && !epochs[e].stationary;
    if (options.use_fix_speed && moving && std::isfinite(f.speed_mps) && f.speed_mps >= 0.0) {
      const double acc = std::isfinite(f.speed_acc_mps) ? f.speed_acc_mps : 0.0;
      spec->speeds.push_back(
          {prep.used[i], epochs[e].vedba_g, f.speed_mps, std::hypot(acc, options.fix_speed_sigma_floor_mps)});
    }
    if (options.use_fix_course && moving && std::isfinite(f.course_rad) && std::isfinite(f.speed_mps) &&
        f.speed_mps >= options.fix_course_min_speed_mps) {
      const double acc = std::isfinite(f.course_acc_rad) ? f.course_acc_rad : 0.0;
      spec->courses.push_back(
          {prep.used[i], i, epochs[e].heading_rad, f.course_rad, std::hypot(acc, options.fix_course_sigma_floor_rad)});
    }
  }
  spec->bias_prior_mean_rad = options.bias_prior_mean_rad;
  spec->bias_prior_sigma_rad = options.bias_prior_sigma_rad;
  spec->log_m_mean = prep.log_m_mean;
  spec->log_m_sigma = prep.log_m_sigma;
  spec->c_mean_mps = prep.c_mean;
  spec->c_sigma_mps = prep.c_sigma;
  spec->typical_vedba_g = prep.typical_vedba_g;
  spec->loss = options.robust_loss;
  spec->loss_scale = options.robust_scale_sigma;
}

std::vector<double> EpochBoundaryTimes(const std::vector<Epoch>& epochs) {
  std::vector<double> t;
  t.reserve(epochs.size() + 1);
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    t.push_back(epochs[i].t_s);
    const double end = epochs[i].t_s + epochs[i].dt_s;
    if (i + 1 == epochs.size() || epochs[i + 1].t_s > end) t.push_back(end);
  }
  return t;
}

void RecoverPositions(const std::vector<Epoch>& epochs, const std::vector<double>& fix_times_s,
                      const ProblemState& state, const std::vector<OdometrySums>& segments,
                      const WeightingModel& weighting, const SmootherOptions& options, const ChainMarginals* marginals,
                      const std::vector<double>& times_s, int num_threads, std::vector<TrackPoint>* points) {
  const std::size_t k = fix_times_s.size();
  const double m = state.m();
  const double c = state.c_mps;
  const Eigen::Matrix2d kgen = RotationGenerator();
  points->resize(times_s.size());
  const auto pos = [&](std::size_t node) {
    return Eigen::Vector2d(state.positions[2 * node], state.positions[2 * node + 1]);
  };
  const auto write = [&](std::size_t j, const Eigen::Vector2d& x, double var_trace) {
    TrackPoint& p = (*points)[j];
    p.t_s = times_s[j];
    p.east_m = x.x();
    p.north_m = x.y();
    p.sigma_m = marginals ? std::sqrt(std::max(0.0, var_trace)) : kNaN;
  };

  // An open end (before the first fix or after the last): X = P + R(b)·sign·(m·a + c·b) from the fix node.
  const auto open_end = [&](std::size_t node, double sign, const OdometrySums& s, std::size_t j) {
    const Eigen::Matrix2d r = Rotation(state.bias[node]);
    const Eigen::Vector2d d = sign * s.Mean(m, c);
    const Eigen::Vector2d x = pos(node) + r * d;
    double var = 0.0;
    if (marginals) {
      Eigen::Matrix<double, 2, 5> jac;
      jac.block<2, 2>(0, 0).setIdentity();
      jac.col(2) = kgen * r * d;
      jac.col(3) = sign * r * s.a * m;
      jac.col(4) = sign * r * s.b;
      Eigen::Matrix<double, 5, 5> cov;
      cov.block<3, 3>(0, 0) = marginals->node[node];
      cov.block<3, 2>(0, 3) = marginals->global[node];
      cov.block<2, 3>(3, 0) = marginals->global[node].transpose();
      cov.block<2, 2>(3, 3) = marginals->speed_model;
      var = (jac * cov * jac.transpose()).trace() + s.q.trace();  // Rotation keeps the trace.
    }
    write(j, x, var);
  };

  const auto first_at_or_after = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(times_s.begin(), times_s.end(), t) - times_s.begin());
  };

  // Head: times before the first fix, DR backwards from it.
  {
    const std::size_t end = first_at_or_after(fix_times_s.front());
    if (end > 0) {
      PieceWalker walker(epochs, times_s.front());
      const OdometrySums head = PieceWalker(epochs, times_s.front()).SumTo(fix_times_s.front(), weighting, options);
      OdometrySums cum;
      for (std::size_t j = 0; j < end; ++j) {
        cum.Add(walker.SumTo(times_s[j], weighting, options));
        OdometrySums rest;
        rest.a = head.a - cum.a;
        rest.b = head.b - cum.b;
        rest.q = head.q - cum.q;
        open_end(0, -1.0, rest, j);
      }
    }
  }
  // Tail: times at or after the last fix.
  {
    const std::size_t begin = first_at_or_after(fix_times_s.back());
    PieceWalker walker(epochs, fix_times_s.back());
    OdometrySums cum;
    for (std::size_t j = begin; j < times_s.size(); ++j) {
      cum.Add(walker.SumTo(times_s[j], weighting, options));
      open_end(k - 1, 1.0, cum, j);
    }
  }
  // Segments between fixes: the conditional mean given both ends, plus the bridge variance.
  ParallelChunks(k > 0 ? k - 1 : 0, num_threads, [&](std::size_t s_begin, std::size_t s_end) {
    for (std::size_t s = s_begin; s < s_end; ++s) {
      const std::size_t j0 = first_at_or_after(fix_times_s[s]);
      const std::size_t j1 = first_at_or_after(fix_times_s[s + 1]);
      if (j0 >= j1) continue;
      const OdometrySums& tot = segments[s];
      const Eigen::Matrix2d r = Rotation(state.bias[s]);
      const Eigen::Vector2d p0 = pos(s), p1 = pos(s + 1);
      const Eigen::Vector2d y = r.transpose() * (p1 - p0);  // Observed displacement, magnetic frame.
      const Eigen::Vector2d closure = y - tot.Mean(m, c);
      const Eigen::Matrix2d q_tot_inv = tot.q.inverse();
      Eigen::Matrix<double, 8, 8> cov;
      if (marginals) {
        cov.block<3, 3>(0, 0) = marginals->node[s];
        cov.block<3, 3>(0, 3) = marginals->next[s];
        cov.block<3, 3>(3, 0) = marginals->next[s].transpose();
        cov.block<3, 3>(3, 3) = marginals->node[s + 1];
        cov.block<3, 2>(0, 6) = marginals->global[s];
        cov.block<3, 2>(3, 6) = marginals->global[s + 1];
        cov.block<2, 3>(6, 0) = marginals->global[s].transpose();
        cov.block<2, 3>(6, 3) = marginals->global[s + 1].transpose();
        cov.block<2, 2>(6, 6) = marginals->speed_model;
      }
      PieceWalker walker(epochs, fix_times_s[s]);
      OdometrySums cum;
      for (std::size_t j = j0; j < j1; ++j) {
        cum.Add(walker.SumTo(times_s[j], weighting, options));
        const Eigen::Matrix2d g = cum.q * q_tot_inv;  // Share of the closure error up to here, magnetic frame.
        const Eigen::Vector2d inner = cum.Mean(m, c) + g * closure;
        const Eigen::Vector2d x = p0 + r * inner;
        double var = 0.0;
        if (marginals) {
          const Eigen::Matrix2d gt = r * g * r.transpose();
          Eigen::Matrix<double, 2, 8> jac = Eigen::Matrix<double, 2, 8>::Zero();
          jac.block<2, 2>(0, 0) = Eigen::Matrix2d::Identity() - gt;
          jac.col(2) = kgen * r * inner - r * g * kgen * y;
          jac.block<2, 2>(0, 3) = gt;
          jac.col(6) = r * (cum.a - g * tot.a) * m;
          jac.col(7) = r * (cum.b - g * tot.b);
          const Eigen::Matrix2d bridge = cum.q - cum.q * q_tot_inv * cum.q;
          var = (jac * cov * jac.transpose()).trace() + bridge.trace();
        }
        write(j, x, var);
      }
    }
  });
}

namespace {

// What fix k's residual blocks look like in the problem: its observation in spec (npos when rejected) and the AR(1)
// correlations linking it to the previous and the next used fix (0 where the run starts or ends there).
struct FixLinks {
  std::size_t obs = static_cast<std::size_t>(-1);
  double rho_prev = 0.0, rho_next = 0.0;
};

std::vector<FixLinks> LinksOf(const Preparation& prep, const ProblemSpec& spec) {
  std::vector<FixLinks> links(prep.used.size());
  for (std::size_t j = 0; j < spec.fixes.size(); ++j) {
    const auto it = std::lower_bound(prep.used.begin(), prep.used.end(), spec.fixes[j].fix_index);
    const std::size_t k = static_cast<std::size_t>(it - prep.used.begin());
    links[k].obs = j;
    if (j > 0 && spec.fixes[j].rho > 0.0) {
      links[k].rho_prev = spec.fixes[j].rho;
      links[k - 1].rho_next = spec.fixes[j].rho;  // spec.fixes[j − 1] is fix k − 1 (AddObservations).
    }
  }
  return links;
}

// One whitened linear fix factor r = Σ_i coeff_i·x_{node_i} − b per axis, on up to two fix nodes (indices k).
struct FixFactor {
  std::size_t node[2] = {0, 0};
  double coeff[2] = {0.0, 0.0};
  int n = 0;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

// Fix k's whitened block as BuildCeresProblem adds it (graph/internal/residuals.h): plain (p − f)/σ, or paired with fix k_prev
// at correlation rho. Built from the spec's observations (fix k must be in the problem, and k_prev too if rho > 0).
FixFactor FixBlock(const ProblemSpec& spec, const std::vector<FixLinks>& links, std::size_t k_prev, std::size_t k,
                   double rho) {
  FixFactor f;
  const FixObservation& z = spec.fixes[links[k].obs];
  const Eigen::Vector2d zk(z.east_m, z.north_m);
  if (rho <= 0.0) {
    f.n = 1;
    f.node[0] = k;
    f.coeff[0] = 1.0 / z.sigma_m;
    f.b = zk / z.sigma_m;
    return f;
  }
  const FixObservation& z0 = spec.fixes[links[k_prev].obs];
  const double scale = 1.0 / std::sqrt(1.0 - rho * rho);
  f.n = 2;
  f.node[0] = k_prev;
  f.coeff[0] = -rho * scale / z0.sigma_m;
  f.node[1] = k;
  f.coeff[1] = scale / z.sigma_m;
  f.b = scale * (zk / z.sigma_m - rho * Eigen::Vector2d(z0.east_m, z0.north_m) / z0.sigma_m);
  return f;
}

Eigen::Vector2d FactorResidual(const FixFactor& f, const std::vector<Eigen::Vector2d>& position) {
  Eigen::Vector2d r = -f.b;
  for (int i = 0; i < f.n; ++i) r += f.coeff[i] * position[f.node[i]];
  return r;
}

}  // namespace

std::vector<double> FixBlockWeights(const Preparation& prep, const ProblemSpec& spec,
                                    const std::vector<Eigen::Vector2d>& position) {
  std::vector<double> w(prep.used.size(), 0.0);
  const std::vector<FixLinks> links = LinksOf(prep, spec);
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (links[k].obs == static_cast<std::size_t>(-1)) continue;
    const double rho = links[k].rho_prev;
    const Eigen::Vector2d r = FactorResidual(FixBlock(spec, links, rho > 0.0 ? k - 1 : k, k, rho), position);
    w[k] = RobustWeight(spec.loss, spec.loss_scale, r.squaredNorm());
  }
  return w;
}

std::vector<double> FixInnovations(const Preparation& prep, const std::vector<LocalFix>& fixes,
                                   const SmootherOptions& options, const ProblemSpec& spec, const FixNodeView& view,
                                   const std::vector<double>& weights) {
  const std::size_t n = prep.used.size();
  std::vector<double> z(n, 0.0);
  if (n < 2) return z;
  const std::vector<FixLinks> links = LinksOf(prep, spec);
  // Posterior covariance between fix nodes a and b (|a − b| <= 2) from the view.
  const auto cov = [&](std::size_t a, std::size_t b) -> Eigen::Matrix2d {
    if (a == b) return view.covariance[a];
    const std::size_t lo = std::min(a, b), hi = std::max(a, b);
    const Eigen::Matrix2d c = hi == lo + 1 ? view.cross_next[lo] : view.cross_next2[lo];
    return a < b ? c : Eigen::Matrix2d(c.transpose());
  };
  for (std::size_t k = 0; k < n; ++k) {
    const LocalFix& f = fixes[prep.used[k]];
    const Eigen::Vector2d fix(f.east_m, f.north_m);
    const double s = FixSigma(f, options);
    const bool in_problem = links[k].obs != static_cast<std::size_t>(-1);
    // A rejected fix is not in the problem: nothing to take out, and its error is predicted from the neighbours that
    // are in it, as the AR(1) would link them.
    const auto in = [&](std::size_t j) { return j < n && links[j].obs != static_cast<std::size_t>(-1); };
    const double ra =
        in_problem ? links[k].rho_prev : (k > 0 && in(k - 1) ? FixErrorCorrelation(prep, k, options) : 0.0);
    const double rb =
        in_problem ? links[k].rho_next : (in(k + 1) ? FixErrorCorrelation(prep, k + 1, options) : 0.0);
    // The local nodes: the previous and the next fix where the error runs on through fix k.
    std::vector<std::size_t> local;
    if (ra > 0.0) local.push_back(k - 1);
    local.push_back(k);
    if (rb > 0.0) local.push_back(k + 1);
    const Eigen::Index dim = 2 * static_cast<Eigen::Index>(local.size());
    // At most three nodes: fixed-capacity storage keeps these small dense products off the heap.
    using LocalMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
    using LocalVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
    using RowBlock = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, 6>;
    const auto slot = [&](std::size_t node) {
      return 2 * static_cast<Eigen::Index>(std::find(local.begin(), local.end(), node) - local.begin());
    };
    LocalMat p(dim, dim);
    LocalVec x(dim);
    for (std::size_t a = 0; a < local.size(); ++a) {
      x.segment<2>(2 * a) = view.position[local[a]];
      for (std::size_t b = 0; b < local.size(); ++b) p.block<2, 2>(2 * a, 2 * b) = cov(local[a], local[b]);
    }
    // Information form of the local posterior, then the fix's blocks out and the bridge across it in.
    const Eigen::LDLT<LocalMat> p_ldlt(p);
    LocalMat info = p_ldlt.solve(LocalMat::Identity(dim, dim));
    LocalVec eta = info * x;
    const auto apply = [&](const FixFactor& ff, double sign) {
      RowBlock a = RowBlock::Zero(2, dim);
      for (int i = 0; i < ff.n; ++i) a.block<2, 2>(0, slot(ff.node[i])) = ff.coeff[i] * Eigen::Matrix2d::Identity();
      info += sign * ff.weight * a.transpose() * a;
      eta += sign * ff.weight * a.transpose() * ff.b;
    };
    if (in_problem) {
      FixFactor own = FixBlock(spec, links, ra > 0.0 ? k - 1 : k, k, ra);
      own.weight = weights[k];
      apply(own, -1.0);
    }
    if (in_problem && rb > 0.0) {
      // Fix k + 1's block is paired with fix k: it goes, and fix k + 1 comes back paired across the gap with fix
      // k − 1 (correlation ra·rb), or plain when the run started at k.
      FixFactor next = FixBlock(spec, links, k, k + 1, rb);
      next.weight = weights[k + 1];
      apply(next, -1.0);
      FixFactor bridge = FixBlock(spec, links, ra > 0.0 ? k - 1 : k, k + 1, ra * rb);
      const Eigen::Vector2d r = FactorResidual(bridge, view.position);
      bridge.weight = RobustWeight(spec.loss, spec.loss_scale, r.squaredNorm());
      apply(bridge, +1.0);
    }
    const Eigen::SelfAdjointEigenSolver<LocalMat> eig(info, Eigen::EigenvaluesOnly);
    if (eig.eigenvalues().minCoeff() <= kMinPredictionInformation * info.trace()) continue;
    const LocalMat p_loo = info.inverse();
    const LocalVec x_loo = p_loo * eta;
    // The fix predicted from the rest: its node plus the error its neighbours' errors imply (AR(1) bridge).
    const double den = 1.0 - ra * ra * rb * rb;
    const double alpha = ra * (1.0 - rb * rb) / den, beta = rb * (1.0 - ra * ra) / den;
    const double var = (1.0 - ra * ra) * (1.0 - rb * rb) / den;
    RowBlock g = RowBlock::Zero(2, dim);
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    g.block<2, 2>(0, slot(k)) = Eigen::Matrix2d::Identity();
    if (ra > 0.0) {
      const LocalFix& fp = fixes[prep.used[k - 1]];
      const double c = s * alpha / FixSigma(fp, options);
      g.block<2, 2>(0, slot(k - 1)) = -c * Eigen::Matrix2d::Identity();
      offset += c * Eigen::Vector2d(fp.east_m, fp.north_m);
    }
    if (rb > 0.0) {
      const LocalFix& fn = fixes[prep.used[k + 1]];
      const double c = s * beta / FixSigma(fn, options);
      g.block<2, 2>(0, slot(k + 1)) = -c * Eigen::Matrix2d::Identity();
      offset += c * Eigen::Vector2d(fn.east_m, fn.north_m);
    }
    const Eigen::Vector2d d = fix - (offset + g * x_loo);
    const Eigen::Matrix2d c = g * p_loo * g.transpose() + s * s * var * Eigen::Matrix2d::Identity();
    z[k] = std::sqrt(std::max(0.0, d.dot(c.ldlt().solve(d))));
  }
  return z;
}

std::vector<double> OwnBlockInnovations(const Preparation& prep, const std::vector<LocalFix>& fixes,
                                        const SmootherOptions& options, const FixNodeView& view,
                                        const std::vector<double>& weights) {
  const std::size_t n = prep.used.size();
  std::vector<double> z(n, 0.0);
  if (n < 2) return z;
  for (std::size_t k = 0; k < n; ++k) {
    const LocalFix& f = fixes[prep.used[k]];
    const Eigen::Vector2d fix(f.east_m, f.north_m);
    const double s2 = std::pow(FixSigma(f, options), 2);
    // Only the fix's own plain information comes out of its node's posterior; what its correlated neighbours
    // carry of its error stays in, so the prediction leans towards the fix.
    const Eigen::Matrix2d post_info = view.covariance[k].inverse();
    const Eigen::Matrix2d fix_info = (weights[k] / s2) * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d pred_info = post_info - fix_info;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(pred_info);
    if (eig.eigenvalues().minCoeff() <= kMinPredictionInformation * post_info.trace()) continue;
    const Eigen::Matrix2d pred_cov = pred_info.inverse();
    const Eigen::Vector2d pred = pred_cov * (post_info * view.position[k] - fix_info * fix);
    const Eigen::Vector2d d = fix - pred;
    z[k] = std::sqrt(std::max(0.0, d.dot((pred_cov + s2 * Eigen::Matrix2d::Identity()).ldlt().solve(d))));
  }
  return z;
}

double EstimateNoiseScale(const Preparation& prep, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                          const std::vector<OdometrySums>& segments_unscaled, const std::vector<double>& bias_rad,
                          double m, double c) {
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
    const LocalFix& a = fixes[prep.used[start]];
    const LocalFix& b = fixes[prep.used[k + 1]];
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

std::vector<bool> OutlierFlags(const Preparation& prep, const std::vector<double>& innovations,
                               const std::vector<bool>& rejected, const SmootherOptions& options) {
  const std::size_t n = innovations.size();
  std::vector<bool> out(n, false);
  // Fixes a and a + 1 share their error in the problem when both are in it (AddObservations).
  const auto linked = [&](std::size_t a) {
    return !rejected[a] && !rejected[a + 1] && FixErrorCorrelation(prep, a + 1, options) > 0.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    // A fix whose error is shared with a neighbour's is predicted from that neighbour's error, so one bad fix
    // lifts its neighbours' innovations too: a fix is flagged only if no linked neighbour's innovation is larger
    // (a tie goes to the earlier fix).
    const bool beaten_before = i > 0 && linked(i - 1) && innovations[i - 1] >= innovations[i];
    const bool beaten_after = i + 1 < n && linked(i) && innovations[i + 1] > innovations[i];
    out[i] = innovations[i] > options.outlier_threshold_sigma && !beaten_before && !beaten_after;
  }
  return out;
}

std::vector<double> BridgeClosures(const Preparation& prep, const std::vector<Epoch>& epochs,
                                   const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                                   const ProblemState& state, double noise_scale, const std::vector<bool>& rejected,
                                   const std::vector<bool>& candidates) {
  const std::size_t n = prep.used.size();
  std::vector<double> z(n, kNaN);
  const WeightingModel weighting{state.m(), state.c_mps, noise_scale};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!candidates[i]) continue;  // Each bridge walks two segments' epochs: only where a rejection is in question.
    std::size_t a = i, c = i;
    while (a > 0 && rejected[--a]) {
    }
    while (c + 1 < n && rejected[++c]) {
    }
    if (a == i || c == i || rejected[a] || rejected[c]) continue;
    PieceWalker walker(epochs, prep.fix_times_s[a]);
    const OdometrySums span = walker.SumTo(prep.fix_times_s[c], weighting, options);
    const LocalFix& fa = fixes[prep.used[a]];
    const LocalFix& fc = fixes[prep.used[c]];
    const Eigen::Vector2d e = Rotation(state.bias[a]).transpose() *
                                  Eigen::Vector2d(fc.east_m - fa.east_m, fc.north_m - fa.north_m) -
                              span.Mean(state.m(), state.c_mps);
    const double r2 = std::pow(FixSigma(fa, options), 2) + std::pow(FixSigma(fc, options), 2);
    z[i] = std::sqrt(std::max(0.0, e.dot((span.q + r2 * Eigen::Matrix2d::Identity()).ldlt().solve(e))));
  }
  return z;
}

std::vector<bool> RejectOutliers(const std::vector<bool>& flags, const std::vector<double>& own_block,
                                 const std::vector<double>& bridge, const SmootherOptions& options) {
  std::vector<bool> out = flags;
  std::size_t count = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    // Redundancy: the neighbours on both sides must agree with each other through dead reckoning (their bridge
    // closure inside the threshold) while this fix disagrees with them. Where they do not, dead reckoning erred
    // between them, and the fix that disagrees with it is the evidence, not the fault.
    const bool neighbours_agree = std::isfinite(bridge[i]) && bridge[i] <= options.outlier_threshold_sigma;
    out[i] = out[i] && own_block[i] > options.outlier_threshold_sigma && neighbours_agree;
    count += out[i];
  }
  if (2 * count > out.size() || out.size() < kMinFixesForRejection) out.assign(out.size(), false);
  return out;
}

void PrepareNextPass(const Preparation& prep, const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                     const SmootherOptions& options, const ProblemState& state, const FixNodeView& view,
                     const std::vector<double>& weights, const std::vector<double>& innovations,
                     std::vector<bool>* rejected, double* noise_scale) {
  if (options.reject_outliers) {
    const std::vector<bool> flags = OutlierFlags(prep, innovations, *rejected, options);
    const std::vector<double> own = OwnBlockInnovations(prep, fixes, options, view, weights);
    const std::vector<double> bridge =
        BridgeClosures(prep, epochs, fixes, options, state, *noise_scale, *rejected, flags);
    *rejected = RejectOutliers(flags, own, bridge, options);
  }
  *noise_scale = UpdateNoiseScale(*noise_scale, innovations, *rejected, prep.fix_times_s, options);
}

void FillSolution(const Preparation& prep, const std::vector<LocalFix>& fixes, const SmootherOptions& options,
                  const std::vector<std::size_t>& fix_nodes, const ProblemState& state,
                  const std::vector<double>& innovations, const std::vector<double>& weights,
                  const std::vector<bool>& rejected, const std::vector<double>& bias_sigma_rad,
                  const Eigen::Matrix2d* speed_cov, SmootherResult* result) {
  result->fixes.assign(fixes.size(), FixResidual{});
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    result->fixes[i].fix_index = i;
    result->fixes[i].t_s = fixes[i].t_s;
    result->fixes[i].sigma_m = FixSigma(fixes[i], options);
    result->fixes[i].used = false;
  }
  std::size_t outliers = 0;
  result->bias.clear();
  const std::vector<bool> flags = OutlierFlags(prep, innovations, rejected, options);
  for (std::size_t k = 0; k < prep.used.size(); ++k) {
    const LocalFix& f = fixes[prep.used[k]];
    FixResidual& fr = result->fixes[prep.used[k]];
    fr.used = true;
    fr.east_m = f.east_m - state.positions[2 * fix_nodes[k]];
    fr.north_m = f.north_m - state.positions[2 * fix_nodes[k] + 1];
    fr.normalized = std::hypot(fr.east_m, fr.north_m) / fr.sigma_m;
    fr.rejected = rejected[k];
    fr.weight = fr.rejected || k >= weights.size() ? 0.0 : weights[k];
    fr.innovation = innovations[k];
    fr.outlier = flags[k];
    if (fr.outlier) ++outliers;
    if (fr.rejected) ++result->summary.rejected;
    result->bias.push_back({f.t_s, WrapPi(state.bias[k]), k < bias_sigma_rad.size() ? bias_sigma_rad[k] : kNaN});
  }
  result->summary.outliers = outliers;
  result->speed_model.m_mps_per_g = state.m();
  result->speed_model.c_mps = state.c_mps;
  result->speed_model.r2 = kNaN;
  if (speed_cov) {
    result->m_sigma_mps_per_g = state.m() * std::sqrt(std::max(0.0, (*speed_cov)(0, 0)));
    result->c_sigma_mps = std::sqrt(std::max(0.0, (*speed_cov)(1, 1)));
  }
}

void RecordSolverPass(const ceres::Solver::Summary& s, int pass, SmootherSummary* out) {
  if (pass == 0) out->initial_cost = s.initial_cost;
  out->final_cost = s.final_cost;
  out->iterations += static_cast<int>(s.iterations.size()) - 1;
  ++out->passes;
  out->linear_solver = ceres::LinearSolverTypeToString(s.linear_solver_type_used);
  out->sparse_backend = ceres::SparseLinearAlgebraLibraryTypeToString(s.sparse_linear_algebra_library_type);
  out->termination = std::string(ceres::TerminationTypeToString(s.termination_type)) + ": " + s.message;
  out->converged = s.termination_type == ceres::CONVERGENCE;
}

void SummarizePreparation(const Preparation& prep, std::size_t epochs, SmootherSummary* summary) {
  summary->epochs = epochs;
  summary->fixes_used = prep.used.size();
  summary->fixes_outside = prep.outside;
  summary->self_calibrated = prep.self_calibrated;
  summary->initialiser = prep.init.note;
  summary->init_m_mps_per_g = prep.init.m_mps_per_g;
  summary->init_c_mps = prep.init.c_mps;
  summary->init_bias_rad = prep.init.bias_rad;
}

}  // namespace reckon::graph_internal
