// Fix blocks (graph/internal/fix_blocks.h).
#include "graph/internal/fix_blocks.h"

#include <algorithm>
#include <cmath>

namespace reckon::graph_internal {

namespace {

// Fix error correlations below this are treated as none (fixes more than ~7 correlation times apart): the
// difference is far below any fix's accuracy, and a plain fix residual keeps such problems as they were.
constexpr double kMinFixErrorCorrelation = 1e-3;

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

double FixErrorCorrelation(const Preparation& prep, std::size_t k, const SmootherOptions& options) {
  if (k == 0 || k >= prep.fix_times_s.size() || !options.correlate_fix_errors ||
      !(options.fix_error_correlation_s > 0.0)) {
    return 0.0;
  }
  const double rho = std::exp(-(prep.fix_times_s[k] - prep.fix_times_s[k - 1]) / options.fix_error_correlation_s);
  return rho < kMinFixErrorCorrelation ? 0.0 : rho;
}

void AddObservations(const SmootherContext& ctx, const std::vector<std::size_t>& fix_nodes,
                     const std::vector<bool>& rejected, ProblemSpec* spec) {
  const Preparation& prep = ctx.prep;
  const std::vector<Epoch>& epochs = ctx.epochs;
  const SmootherOptions& options = ctx.options;
  const std::size_t k = prep.used.size();
  spec->num_biases = k;
  // Reserved at their largest: a year's vectors grown by doubling would hold two copies at once, in the solve's peak.
  spec->walks.reserve(k);
  spec->fixes.reserve(k);
  spec->speeds.reserve(k);
  spec->courses.reserve(k);
  for (std::size_t i = 0; i < k; ++i) {
    const LocalFix& f = ctx.fixes[prep.used[i]];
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

}  // namespace reckon::graph_internal
