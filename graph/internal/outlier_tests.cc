// Outlier tests (graph/internal/outlier_tests.h).
#include "graph/internal/outlier_tests.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>

#include "graph/internal/fix_blocks.h"
#include "graph/internal/odometry.h"

namespace reckon::graph_internal {

namespace {

// Fewer fixes than this: a leave-one-out prediction has too little support to call any fix an outlier.
constexpr std::size_t kMinFixesForRejection = 5;
// A node whose information is almost all its own fix's has no prediction to test the fix against (relative).
constexpr double kMinPredictionInformation = 1e-6;

// At most three nodes: fixed-capacity storage keeps these small dense products off the heap.
using LocalMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using LocalVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using RowBlock = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, 6>;

// The joint posterior of fix k's node and its neighbours' (`local`: the previous and the next fix where the error
// runs on through fix k), in information form, so that blocks can be taken out and put in.
struct LocalPosterior {
  std::vector<std::size_t> local;
  Eigen::Index dim = 0;
  LocalMat info;
  LocalVec eta;

  Eigen::Index Slot(std::size_t node) const {
    return 2 * static_cast<Eigen::Index>(std::find(local.begin(), local.end(), node) - local.begin());
  }
  // Adds (sign +1) or takes out (−1) one whitened fix factor with its robust weight.
  void Apply(const FixFactor& ff, double sign) {
    RowBlock a = RowBlock::Zero(2, dim);
    for (int i = 0; i < ff.n; ++i) a.block<2, 2>(0, Slot(ff.node[i])) = ff.coeff[i] * Eigen::Matrix2d::Identity();
    info += sign * ff.weight * a.transpose() * a;
    eta += sign * ff.weight * a.transpose() * ff.b;
  }
};

// The posterior of the local nodes, from the view.
LocalPosterior PosteriorAt(const FixNodeView& view, std::vector<std::size_t> local) {
  // Posterior covariance between fix nodes a and b (|a − b| <= 2) from the view.
  const auto cov = [&](std::size_t a, std::size_t b) -> Eigen::Matrix2d {
    if (a == b) return view.covariance[a];
    const std::size_t lo = std::min(a, b), hi = std::max(a, b);
    const Eigen::Matrix2d c = hi == lo + 1 ? view.cross_next[lo] : view.cross_next2[lo];
    return a < b ? c : Eigen::Matrix2d(c.transpose());
  };
  LocalPosterior post;
  post.local = std::move(local);
  post.dim = 2 * static_cast<Eigen::Index>(post.local.size());
  const Eigen::Index dim = post.dim;
  LocalMat p(dim, dim);
  LocalVec x(dim);
  for (std::size_t a = 0; a < post.local.size(); ++a) {
    x.segment<2>(2 * a) = view.position[post.local[a]];
    for (std::size_t b = 0; b < post.local.size(); ++b) {
      p.block<2, 2>(2 * a, 2 * b) = cov(post.local[a], post.local[b]);
    }
  }
  const Eigen::LDLT<LocalMat> p_ldlt(p);
  post.info = p_ldlt.solve(LocalMat::Identity(dim, dim));
  post.eta = post.info * x;
  return post;
}

// The AR(1) correlations of fix k with the previous (first) and the next (second) used fix, as the problem links
// them. A rejected fix is not in the problem: its error is predicted from the neighbours that are in it, as the
// AR(1) would link them.
std::pair<double, double> CorrelationsAround(const SmootherContext& ctx, const std::vector<FixLinks>& links,
                                             std::size_t k) {
  const std::size_t n = links.size();
  const bool in_problem = links[k].obs != static_cast<std::size_t>(-1);
  const auto in = [&](std::size_t j) { return j < n && links[j].obs != static_cast<std::size_t>(-1); };
  const double ra =
      in_problem ? links[k].rho_prev : (k > 0 && in(k - 1) ? FixErrorCorrelation(ctx.prep, k, ctx.options) : 0.0);
  const double rb =
      in_problem ? links[k].rho_next : (in(k + 1) ? FixErrorCorrelation(ctx.prep, k + 1, ctx.options) : 0.0);
  return {ra, rb};
}

// Fix k's blocks out of the local posterior, and the bridge across it in: fix k + 1's block is paired with fix k,
// so it goes, and fix k + 1 comes back paired across the gap with fix k − 1 (correlation ra·rb), or plain when the
// run started at k. Fix k must be in the problem.
void TakeOutFix(const ProblemSpec& spec, const std::vector<FixLinks>& links, const FixNodeView& view,
                const std::vector<double>& weights, std::size_t k, LocalPosterior* post) {
  const double ra = links[k].rho_prev, rb = links[k].rho_next;
  FixFactor own = FixBlock(spec, links, ra > 0.0 ? k - 1 : k, k, ra);
  own.weight = weights[k];
  post->Apply(own, -1.0);
  if (rb > 0.0) {
    FixFactor next = FixBlock(spec, links, k, k + 1, rb);
    next.weight = weights[k + 1];
    post->Apply(next, -1.0);
    FixFactor bridge = FixBlock(spec, links, ra > 0.0 ? k - 1 : k, k + 1, ra * rb);
    const Eigen::Vector2d r = FactorResidual(bridge, view.position);
    bridge.weight = RobustWeight(spec.loss, spec.loss_scale, r.squaredNorm());
    post->Apply(bridge, +1.0);
  }
}

// Fix k against its prediction from the rest (`post`, with fix k's blocks taken out): its node plus the error that
// its neighbours' errors imply (the AR(1) bridge), σ units; 0 where the rest hardly informs the node.
double LeaveOneOutInnovation(const SmootherContext& ctx, std::size_t k, double ra, double rb,
                             const LocalPosterior& post) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  const LocalFix& f = ctx.fixes[prep.used[k]];
  const Eigen::Vector2d fix(f.east_m, f.north_m);
  const double s = FixSigma(f, options);
  const LocalMat& info = post.info;
  const Eigen::SelfAdjointEigenSolver<LocalMat> eig(info, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() <= kMinPredictionInformation * info.trace()) return 0.0;
  const LocalMat p_loo = info.inverse();
  const LocalVec x_loo = p_loo * post.eta;
  const double den = 1.0 - ra * ra * rb * rb;
  const double alpha = ra * (1.0 - rb * rb) / den, beta = rb * (1.0 - ra * ra) / den;
  const double var = (1.0 - ra * ra) * (1.0 - rb * rb) / den;
  RowBlock g = RowBlock::Zero(2, post.dim);
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  g.block<2, 2>(0, post.Slot(k)) = Eigen::Matrix2d::Identity();
  if (ra > 0.0) {
    const LocalFix& fp = ctx.fixes[prep.used[k - 1]];
    const double c = s * alpha / FixSigma(fp, options);
    g.block<2, 2>(0, post.Slot(k - 1)) = -c * Eigen::Matrix2d::Identity();
    offset += c * Eigen::Vector2d(fp.east_m, fp.north_m);
  }
  if (rb > 0.0) {
    const LocalFix& fn = ctx.fixes[prep.used[k + 1]];
    const double c = s * beta / FixSigma(fn, options);
    g.block<2, 2>(0, post.Slot(k + 1)) = -c * Eigen::Matrix2d::Identity();
    offset += c * Eigen::Vector2d(fn.east_m, fn.north_m);
  }
  const Eigen::Vector2d d = fix - (offset + g * x_loo);
  const Eigen::Matrix2d c = g * p_loo * g.transpose() + s * s * var * Eigen::Matrix2d::Identity();
  return std::sqrt(std::max(0.0, d.dot(c.ldlt().solve(d))));
}

}  // namespace

std::vector<double> FixInnovations(const SmootherContext& ctx, const ProblemSpec& spec, const FixNodeView& view,
                                   const std::vector<double>& weights) {
  const std::size_t n = ctx.prep.used.size();
  std::vector<double> z(n, 0.0);
  if (n < 2) return z;
  const std::vector<FixLinks> links = LinksOf(ctx.prep, spec);
  // Each fix's test reads the view and writes only its own z[k]: the chunks give the same bytes on any thread
  // count. On a year (97,000 fixes) the tests took 0.37 s a pass on one thread.
  ParallelChunks(n, ctx.num_threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const auto [ra, rb] = CorrelationsAround(ctx, links, k);
      // The local nodes: the previous and the next fix where the error runs on through fix k.
      std::vector<std::size_t> local;
      if (ra > 0.0) local.push_back(k - 1);
      local.push_back(k);
      if (rb > 0.0) local.push_back(k + 1);
      LocalPosterior post = PosteriorAt(view, std::move(local));
      // A rejected fix is not in the problem: nothing to take out.
      if (links[k].obs != static_cast<std::size_t>(-1)) TakeOutFix(spec, links, view, weights, k, &post);
      z[k] = LeaveOneOutInnovation(ctx, k, ra, rb, post);
    }
  });
  return z;
}

std::vector<double> OwnBlockInnovations(const SmootherContext& ctx, const FixNodeView& view,
                                        const std::vector<double>& weights) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  const std::size_t n = prep.used.size();
  std::vector<double> z(n, 0.0);
  if (n < 2) return z;
  for (std::size_t k = 0; k < n; ++k) {
    const LocalFix& f = ctx.fixes[prep.used[k]];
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

std::vector<double> BridgeClosures(const SmootherContext& ctx, const ProblemState& state,
                                   const WeightingModel& weighting,
                                   const std::vector<bool>& rejected, const std::vector<bool>& candidates) {
  const Preparation& prep = ctx.prep;
  const SmootherOptions& options = ctx.options;
  const std::size_t n = prep.used.size();
  std::vector<double> z(n, kNaN);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!candidates[i]) continue;  // Each bridge walks two segments' epochs: only where a rejection is in question.
    std::size_t a = i, c = i;
    while (a > 0 && rejected[--a]) {
    }
    while (c + 1 < n && rejected[++c]) {
    }
    if (a == i || c == i || rejected[a] || rejected[c]) continue;
    PieceWalker walker(ctx.epochs, prep.fix_times_s[a]);
    const OdometrySums span = walker.SumTo(prep.fix_times_s[c], weighting, options);
    const LocalFix& fa = ctx.fixes[prep.used[a]];
    const LocalFix& fc = ctx.fixes[prep.used[c]];
    const Eigen::Vector2d e = Rotation(state.bias[a]).transpose() *
                                  Eigen::Vector2d(fc.east_m - fa.east_m, fc.north_m - fa.north_m) -
                              span.Mean(state.m(), state.c_mps);
    const double r2 = std::pow(FixSigma(fa, options), 2) + std::pow(FixSigma(fc, options), 2);
    z[i] = std::sqrt(std::max(0.0, e.dot((span.q + r2 * Eigen::Matrix2d::Identity()).ldlt().solve(e))));
  }
  return z;
}

std::vector<bool> RejectOutliers(const std::vector<bool>& flags, const std::vector<double>& own_block,
                                 const std::vector<double>& bridge, const std::vector<bool>& kept_out,
                                 const SmootherOptions& options) {
  std::vector<bool> out = flags;
  std::size_t count = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    // Redundancy: the neighbours on both sides must agree with each other through dead reckoning (their bridge
    // closure inside the threshold) while this fix disagrees with them. Where they do not, dead reckoning erred
    // between them, and the fix that disagrees with it is the evidence, not the fault.
    const bool neighbours_agree = std::isfinite(bridge[i]) && bridge[i] <= options.outlier_threshold_sigma;
    out[i] = (out[i] && own_block[i] > options.outlier_threshold_sigma && neighbours_agree) || kept_out[i];
    count += out[i];
  }
  if (2 * count > out.size() || out.size() < kMinFixesForRejection) return kept_out;
  return out;
}

}  // namespace reckon::graph_internal
