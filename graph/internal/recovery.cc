// Recovery of the track between fixes (graph/internal/recovery.h).
#include "graph/internal/recovery.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "core/ellipse.h"
#include "core/pages.h"

namespace reckon::graph_internal {

namespace {

// The generator of R: dR(b)/db = K·R(b).
Eigen::Matrix2d RotationGenerator() {
  Eigen::Matrix2d k;
  k << 0.0, 1.0, -1.0, 0.0;
  return k;
}

// One recovery: the solution and where the points go, with the pieces every time needs.
class Recovery {
 public:
  Recovery(const SmootherContext& ctx, const CollapsedSolution& solution, std::vector<TrackPoint>* points,
           std::vector<EllipseShape>* ellipses)
      : ctx_(ctx), sol_(solution), points_(points), ellipses_(solution.marginals ? ellipses : nullptr),
        m_(solution.state.m()), c_(solution.state.c_mps), kgen_(RotationGenerator()) {
    if (ellipses) ellipses->clear();
    if (ellipses_) {
      ellipses_->reserve(points->size());
      AdviseHugePages(ellipses_->data(), points->size() * sizeof(EllipseShape));
      ellipses_->resize(points->size());
    }
  }

  void Head();
  void Tail();
  void Segment(std::size_t s);

 private:
  Eigen::Vector2d Position(std::size_t node) const {
    return Eigen::Vector2d(sol_.state.positions[2 * node], sol_.state.positions[2 * node + 1]);
  }
  // Threads read every point's t_s here while others write other points' positions: distinct fields, no race.
  std::size_t FirstAtOrAfter(double t) const {
    const auto before = [](const TrackPoint& p, double time_s) { return p.t_s < time_s; };
    return static_cast<std::size_t>(std::lower_bound(points_->begin(), points_->end(), t, before) - points_->begin());
  }
  double Time(std::size_t j) const { return (*points_)[j].t_s; }
  void Write(std::size_t j, const Eigen::Vector2d& x, double var_trace) const {
    TrackPoint& p = (*points_)[j];
    p.east_m = x.x();
    p.north_m = x.y();
    p.sigma_m = sol_.marginals ? std::sqrt(std::max(0.0, var_trace)) : kNaN;
  }
  // The point's ellipse from its whole covariance: the parameters' part (the product sigma_m's trace is taken of,
  // formed once) and the odometry's (magnetic frame, turned into east/north by r).
  void WriteEllipse(std::size_t j, const Eigen::Matrix2d& parameters, const Eigen::Matrix2d& r,
                    const Eigen::Matrix2d& odometry) const {
    const Eigen::Matrix2d cov = parameters + r * odometry * r.transpose();
    (*ellipses_)[j] = ShapeOfCovariance(HorizontalCovariance{cov(0, 0), 0.5 * (cov(0, 1) + cov(1, 0)), cov(1, 1)});
  }
  void OpenEnd(std::size_t node, double sign, const OdometrySums& s, std::size_t j) const;
  Eigen::Matrix<double, 8, 8> SegmentCovariance(std::size_t s) const;

  const SmootherContext& ctx_;
  const CollapsedSolution& sol_;
  std::vector<TrackPoint>* points_;
  std::vector<EllipseShape>* ellipses_;  // nullptr: no ellipses wanted, or no marginals to give them.
  const double m_;
  const double c_;
  const Eigen::Matrix2d kgen_;
};

// An open end (before the first fix or after the last): X = P + R(b)·sign·(m·a + c·b) from the fix node.
void Recovery::OpenEnd(std::size_t node, double sign, const OdometrySums& s, std::size_t j) const {
  const Eigen::Matrix2d r = Rotation(sol_.state.bias[node]);
  const Eigen::Vector2d d = sign * s.Mean(m_, c_);
  const Eigen::Vector2d x = Position(node) + r * d;
  double var = 0.0;
  if (sol_.marginals) {
    const ChainMarginals& marginals = *sol_.marginals;
    Eigen::Matrix<double, 2, 5> jac;
    jac.block<2, 2>(0, 0).setIdentity();
    jac.col(2) = kgen_ * r * d;
    jac.col(3) = sign * r * s.a * m_;
    jac.col(4) = sign * r * s.b;
    Eigen::Matrix<double, 5, 5> cov;
    cov.block<3, 3>(0, 0) = marginals.node[node];
    cov.block<3, 2>(0, 3) = marginals.global[node];
    cov.block<2, 3>(3, 0) = marginals.global[node].transpose();
    cov.block<2, 2>(3, 3) = marginals.speed_model;
    const Eigen::Matrix2d parameters = jac * cov * jac.transpose();
    var = parameters.trace() + s.q.trace();  // Rotation keeps the trace.
    if (ellipses_) WriteEllipse(j, parameters, r, s.q);
  }
  Write(j, x, var);
}

// Head: times before the first fix, DR backwards from it.
void Recovery::Head() {
  const std::vector<Epoch>& epochs = ctx_.epochs;
  const std::vector<double>& fix_times_s = ctx_.prep.fix_times_s;
  const std::size_t end = FirstAtOrAfter(fix_times_s.front());
  if (end == 0) return;
  PieceWalker walker(epochs, Time(0));
  const OdometrySums head =
      PieceWalker(epochs, Time(0)).SumTo(fix_times_s.front(), sol_.weighting, ctx_.options);
  OdometrySums cum;
  for (std::size_t j = 0; j < end; ++j) {
    cum.Add(walker.SumTo(Time(j), sol_.weighting, ctx_.options));
    OdometrySums rest;
    rest.a = head.a - cum.a;
    rest.b = head.b - cum.b;
    rest.q = head.q - cum.q;
    OpenEnd(0, -1.0, rest, j);
  }
}

// Tail: times at or after the last fix.
void Recovery::Tail() {
  const std::vector<double>& fix_times_s = ctx_.prep.fix_times_s;
  const std::size_t begin = FirstAtOrAfter(fix_times_s.back());
  PieceWalker walker(ctx_.epochs, fix_times_s.back());
  OdometrySums cum;
  for (std::size_t j = begin; j < points_->size(); ++j) {
    cum.Add(walker.SumTo(Time(j), sol_.weighting, ctx_.options));
    OpenEnd(fix_times_s.size() - 1, 1.0, cum, j);
  }
}

// Joint covariance of (node s, bias s, node s + 1, bias s + 1, log m, c).
Eigen::Matrix<double, 8, 8> Recovery::SegmentCovariance(std::size_t s) const {
  const ChainMarginals& marginals = *sol_.marginals;
  Eigen::Matrix<double, 8, 8> cov;
  cov.block<3, 3>(0, 0) = marginals.node[s];
  cov.block<3, 3>(0, 3) = marginals.next[s];
  cov.block<3, 3>(3, 0) = marginals.next[s].transpose();
  cov.block<3, 3>(3, 3) = marginals.node[s + 1];
  cov.block<3, 2>(0, 6) = marginals.global[s];
  cov.block<3, 2>(3, 6) = marginals.global[s + 1];
  cov.block<2, 3>(6, 0) = marginals.global[s].transpose();
  cov.block<2, 3>(6, 3) = marginals.global[s + 1].transpose();
  cov.block<2, 2>(6, 6) = marginals.speed_model;
  return cov;
}

// Segment s between fixes s and s + 1: the conditional mean given both ends, plus the bridge variance.
void Recovery::Segment(std::size_t s) {
  const std::vector<double>& fix_times_s = ctx_.prep.fix_times_s;
  const std::size_t j0 = FirstAtOrAfter(fix_times_s[s]);
  const std::size_t j1 = FirstAtOrAfter(fix_times_s[s + 1]);
  if (j0 >= j1) return;
  const OdometrySums& tot = sol_.segments[s];
  const Eigen::Matrix2d r = Rotation(sol_.state.bias[s]);
  const Eigen::Vector2d p0 = Position(s), p1 = Position(s + 1);
  const Eigen::Vector2d y = r.transpose() * (p1 - p0);  // Observed displacement, magnetic frame.
  const Eigen::Vector2d closure = y - tot.Mean(m_, c_);
  const Eigen::Matrix2d q_tot_inv = tot.q.inverse();
  Eigen::Matrix<double, 8, 8> cov;
  if (sol_.marginals) cov = SegmentCovariance(s);
  PieceWalker walker(ctx_.epochs, fix_times_s[s]);
  OdometrySums cum;
  for (std::size_t j = j0; j < j1; ++j) {
    cum.Add(walker.SumTo(Time(j), sol_.weighting, ctx_.options));
    const Eigen::Matrix2d g = cum.q * q_tot_inv;  // Share of the closure error up to here, magnetic frame.
    const Eigen::Vector2d inner = cum.Mean(m_, c_) + g * closure;
    const Eigen::Vector2d x = p0 + r * inner;
    double var = 0.0;
    if (sol_.marginals) {
      const Eigen::Matrix2d gt = r * g * r.transpose();
      Eigen::Matrix<double, 2, 8> jac = Eigen::Matrix<double, 2, 8>::Zero();
      jac.block<2, 2>(0, 0) = Eigen::Matrix2d::Identity() - gt;
      jac.col(2) = kgen_ * r * inner - r * g * kgen_ * y;
      jac.block<2, 2>(0, 3) = gt;
      jac.col(6) = r * (cum.a - g * tot.a) * m_;
      jac.col(7) = r * (cum.b - g * tot.b);
      const Eigen::Matrix2d bridge = cum.q - cum.q * q_tot_inv * cum.q;
      const Eigen::Matrix2d parameters = jac * cov * jac.transpose();
      var = parameters.trace() + bridge.trace();
      if (ellipses_) WriteEllipse(j, parameters, r, bridge);
    }
    Write(j, x, var);
  }
}

}  // namespace

std::vector<TrackPoint> PointsAtEpochBoundaries(const std::vector<Epoch>& epochs, unsigned threads) {
  // An epoch's end is a point of its own where no epoch starts there: at a gap, and after the last. Within the
  // overlap tolerance an epoch starts where the last ended: a float length (core/types.h) of an epoch_s that no
  // float holds exactly ends the window up to 1e-7 of it early.
  const auto ends_alone = [&](std::size_t i) {
    return i + 1 == epochs.size() || epochs[i + 1].t_s > epochs[i].t_s + epochs[i].dt_s + kEpochOverlapTolerance_s;
  };
  // Counted first, so that the track (32 bytes a point) is allocated once at its size: a vector that grew past a
  // reserve would hold the old and the new copy at once.
  std::size_t n = epochs.size();
  for (std::size_t i = 0; i < epochs.size(); ++i) n += ends_alone(i) ? 1 : 0;
  std::vector<TrackPoint> points;
  points.reserve(n);
  AdviseHugePages(points.data(), n * sizeof(TrackPoint));
  PagesAhead ahead(points.data(), n * sizeof(TrackPoint), threads > 1);
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    points.emplace_back().t_s = epochs[i].t_s;
    if (ends_alone(i)) points.emplace_back().t_s = epochs[i].t_s + epochs[i].dt_s;
    ahead.FilledTo(points.data() + points.size());
  }
  return points;
}

void RecoverPositions(const SmootherContext& ctx, const CollapsedSolution& solution, std::vector<TrackPoint>* points,
                      std::vector<EllipseShape>* ellipses) {
  Recovery recovery(ctx, solution, points, ellipses);
  recovery.Head();
  recovery.Tail();
  const std::size_t k = ctx.prep.fix_times_s.size();
  ParallelChunks(k > 0 ? k - 1 : 0, ctx.num_threads, [&](std::size_t s_begin, std::size_t s_end) {
    for (std::size_t s = s_begin; s < s_end; ++s) recovery.Segment(s);
  });
}

}  // namespace reckon::graph_internal
