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

// Where one stretch of the recovered track goes, in time order: the time of each next point, then the point.
class Stretch {
 public:
  virtual ~Stretch() = default;
  /// The time of the next point.
  virtual double NextTime() const = 0;
  /// The next point (its t_s is NextTime()'s) and, where the recovery makes them, its ellipse.
  virtual void Put(const TrackPoint& point, const EllipseShape* ellipse) = 0;
  /// The walker reads no epoch before `epoch` again.
  virtual void Passed(std::size_t epoch) { (void)epoch; }
};

// One recovery: the solution, with the pieces every time needs. Each stretch of the track is made by one call
// (Head, Segment, Tail) from the walker at its start, so that the points do not depend on how the stretches are
// shared among threads.
class Recovery {
 public:
  Recovery(const SmootherContext& ctx, const CollapsedSolution& solution, bool ellipses)
      : ctx_(ctx), sol_(solution), ellipses_(ellipses && solution.marginals != nullptr), m_(solution.state.m()),
        c_(solution.state.c_mps), kgen_(RotationGenerator()) {}

  bool ellipses() const { return ellipses_; }
  /// The `count` points before the first fix, DR backwards from it; `walker` at the first point's time.
  void Head(std::size_t count, PieceWalker walker, Stretch* out) const;
  /// The `count` points of segment s (fix s to s + 1); `walker` at fix s.
  void Segment(std::size_t s, std::size_t count, PieceWalker walker, Stretch* out) const;
  /// The `count` points at or after the last fix; `walker` at it.
  void Tail(std::size_t count, PieceWalker walker, Stretch* out) const;

 private:
  Eigen::Vector2d Position(std::size_t node) const {
    return Eigen::Vector2d(sol_.state.positions[2 * node], sol_.state.positions[2 * node + 1]);
  }
  void Put(Stretch* out, double t, const Eigen::Vector2d& x, double var_trace, const EllipseShape* e) const {
    out->Put(TrackPoint{t, x.x(), x.y(), sol_.marginals ? std::sqrt(std::max(0.0, var_trace)) : kNaN}, e);
  }
  // The point's ellipse from its whole covariance: the parameters' part (the product sigma_m's trace is taken of,
  // formed once) and the odometry's (magnetic frame, turned into east/north by r).
  static EllipseShape EllipseOf(const Eigen::Matrix2d& parameters, const Eigen::Matrix2d& r,
                                const Eigen::Matrix2d& odometry) {
    const Eigen::Matrix2d cov = parameters + r * odometry * r.transpose();
    return ShapeOfCovariance(HorizontalCovariance{cov(0, 0), 0.5 * (cov(0, 1) + cov(1, 0)), cov(1, 1)});
  }
  void OpenEnd(std::size_t node, double sign, const OdometrySums& s, double t, Stretch* out) const;
  Eigen::Matrix<double, 8, 8> SegmentCovariance(std::size_t s) const;

  const SmootherContext& ctx_;
  const CollapsedSolution& sol_;
  const bool ellipses_;  // Wanted, and the marginals are there to give them.
  const double m_;
  const double c_;
  const Eigen::Matrix2d kgen_;
};

// An open end (before the first fix or after the last): X = P + R(b)·sign·(m·a + c·b) from the fix node.
void Recovery::OpenEnd(std::size_t node, double sign, const OdometrySums& s, double t, Stretch* out) const {
  const Eigen::Matrix2d r = Rotation(sol_.state.bias[node]);
  const Eigen::Vector2d d = sign * s.Mean(m_, c_);
  const Eigen::Vector2d x = Position(node) + r * d;
  double var = 0.0;
  EllipseShape ellipse;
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
    if (ellipses_) ellipse = EllipseOf(parameters, r, s.q);
  }
  Put(out, t, x, var, ellipses_ ? &ellipse : nullptr);
}

void Recovery::Head(std::size_t count, PieceWalker walker, Stretch* out) const {
  if (count == 0) return;
  const OdometrySums head = PieceWalker(walker).SumTo(ctx_.prep.fix_times_s.front(), sol_.weighting, ctx_.options);
  OdometrySums cum;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = out->NextTime();
    cum.Add(walker.SumTo(t, sol_.weighting, ctx_.options));
    OdometrySums rest;
    rest.a = head.a - cum.a;
    rest.b = head.b - cum.b;
    rest.q = head.q - cum.q;
    OpenEnd(0, -1.0, rest, t, out);
    out->Passed(walker.epoch());
  }
}

void Recovery::Tail(std::size_t count, PieceWalker walker, Stretch* out) const {
  OdometrySums cum;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = out->NextTime();
    cum.Add(walker.SumTo(t, sol_.weighting, ctx_.options));
    OpenEnd(ctx_.prep.fix_times_s.size() - 1, 1.0, cum, t, out);
    out->Passed(walker.epoch());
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
void Recovery::Segment(std::size_t s, std::size_t count, PieceWalker walker, Stretch* out) const {
  if (count == 0) return;
  const OdometrySums& tot = sol_.segments[s];
  const Eigen::Matrix2d r = Rotation(sol_.state.bias[s]);
  const Eigen::Vector2d p0 = Position(s), p1 = Position(s + 1);
  const Eigen::Vector2d y = r.transpose() * (p1 - p0);  // Observed displacement, magnetic frame.
  const Eigen::Vector2d closure = y - tot.Mean(m_, c_);
  const Eigen::Matrix2d q_tot_inv = tot.q.inverse();
  Eigen::Matrix<double, 8, 8> cov;
  if (sol_.marginals) cov = SegmentCovariance(s);
  OdometrySums cum;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = out->NextTime();
    cum.Add(walker.SumTo(t, sol_.weighting, ctx_.options));
    const Eigen::Matrix2d g = cum.q * q_tot_inv;  // Share of the closure error up to here, magnetic frame.
    const Eigen::Vector2d inner = cum.Mean(m_, c_) + g * closure;
    const Eigen::Vector2d x = p0 + r * inner;
    double var = 0.0;
    EllipseShape ellipse;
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
      if (ellipses_) ellipse = EllipseOf(parameters, r, bridge);
    }
    Put(out, t, x, var, ellipses_ ? &ellipse : nullptr);
    out->Passed(walker.epoch());
  }
}

// The first of the sorted points at or after t.
std::size_t FirstAtOrAfter(const std::vector<TrackPoint>& points, double t) {
  const auto before = [](const TrackPoint& p, double time_s) { return p.t_s < time_s; };
  return static_cast<std::size_t>(std::lower_bound(points.begin(), points.end(), t, before) - points.begin());
}

// RecoverPositions' stretch: points whose times are given, filled in place from index `next` on. Threads read every
// point's t_s while others write other points: each writes only its own stretch.
class FillPoints : public Stretch {
 public:
  FillPoints(std::vector<TrackPoint>* points, std::vector<EllipseShape>* ellipses, std::size_t next)
      : points_(points), ellipses_(ellipses), next_(next) {}
  double NextTime() const override { return (*points_)[next_].t_s; }
  void Put(const TrackPoint& point, const EllipseShape* ellipse) override {
    (*points_)[next_] = point;
    if (ellipse && ellipses_) (*ellipses_)[next_] = *ellipse;
    ++next_;
  }

 private:
  std::vector<TrackPoint>* points_;
  std::vector<EllipseShape>* ellipses_;
  std::size_t next_;
};

// The next point of a track at the epoch boundaries: an epoch's start, or (end) the end of an epoch that no epoch
// follows at once.
struct BoundaryCursor {
  std::size_t epoch = 0;
  bool end = false;
};

// An epoch's end is a point of its own where no epoch starts there: at a gap, and after the last. Within the
// overlap tolerance an epoch starts where the last ended: a float length (core/types.h) of an epoch_s that no float
// holds exactly ends the window up to 1e-7 of it early.
bool EndsAlone(const std::vector<Epoch>& epochs, std::size_t i) {
  return i + 1 == epochs.size() || epochs[i + 1].t_s > epochs[i].t_s + epochs[i].dt_s + kEpochOverlapTolerance_s;
}

double TimeAt(const std::vector<Epoch>& epochs, BoundaryCursor c) {
  const Epoch& e = epochs[c.epoch];
  return c.end ? e.t_s + e.dt_s : e.t_s;
}

// Reads epochs c.epoch and c.epoch + 1.
BoundaryCursor After(const std::vector<Epoch>& epochs, BoundaryCursor c) {
  if (!c.end && EndsAlone(epochs, c.epoch)) return BoundaryCursor{c.epoch, true};
  return BoundaryCursor{c.epoch + 1, false};
}

// Where each fix falls among the track's points: the first point at or after it, and the cursor there.
struct BoundaryLayout {
  std::size_t points = 0;               // The track's points in all.
  std::vector<std::size_t> first;       // Per time.
  std::vector<BoundaryCursor> cursor;   // Per time; past the last epoch where no point is at or after it.
};

BoundaryLayout LayOut(const std::vector<Epoch>& epochs, const std::vector<double>& times_s) {
  BoundaryLayout l;
  l.first.resize(times_s.size(), 0);
  l.cursor.resize(times_s.size(), BoundaryCursor{epochs.size(), false});
  std::size_t f = 0;
  for (BoundaryCursor c; c.epoch < epochs.size(); c = After(epochs, c), ++l.points) {
    const double t = TimeAt(epochs, c);
    for (; f < times_s.size() && times_s[f] <= t; ++f) {
      l.first[f] = l.points;
      l.cursor[f] = c;
    }
  }
  for (; f < times_s.size(); ++f) l.first[f] = l.points;
  return l;
}

// RecoverTrack's stretch: the points appended to vectors of their own as the recovery makes them, their times from
// the cursor, with the pages of the epochs behind both the cursor and the walker given back where the caller gave
// the epochs up.
class MakePoints : public Stretch {
 public:
  MakePoints(const std::vector<Epoch>& epochs, BoundaryCursor from, std::vector<TrackPoint>* points,
             std::vector<EllipseShape>* ellipses, ReleaseBehind<Epoch> behind)
      : epochs_(epochs), cursor_(from), points_(points), ellipses_(ellipses), behind_(behind) {}
  double NextTime() const override { return TimeAt(epochs_, cursor_); }
  void Put(const TrackPoint& point, const EllipseShape* ellipse) override {
    points_->push_back(point);
    if (ellipse && ellipses_) ellipses_->push_back(*ellipse);
    cursor_ = After(epochs_, cursor_);
  }
  void Passed(std::size_t epoch) override { behind_.Passed(std::min(epoch, cursor_.epoch)); }

 private:
  const std::vector<Epoch>& epochs_;
  BoundaryCursor cursor_;
  std::vector<TrackPoint>* points_;
  std::vector<EllipseShape>* ellipses_;  // nullptr: no ellipses.
  ReleaseBehind<Epoch> behind_;
};

// Moves `from` onto the end of `to` (reserved for it) a slab at a time, giving from's pages back behind the copy,
// so that the two are never resident whole together.
template <typename T>
void AppendGivingBack(std::vector<T>* to, std::vector<T>* from) {
  const std::size_t slab = ReleaseBehind<T>::kDefaultSlab;
  ReleaseBehind<T> behind(from->data(), 0, from->size(), true, slab);
  for (std::size_t i = 0; i < from->size(); i += slab) {
    const std::size_t end = std::min(from->size(), i + slab);
    to->insert(to->end(), from->begin() + static_cast<std::ptrdiff_t>(i),
               from->begin() + static_cast<std::ptrdiff_t>(end));
    behind.Passed(end);
  }
  std::vector<T>().swap(*from);
}

// A stretch of the track a thread makes: the head with the first segments, some segments, or the last segments
// with the tail.
struct Part {
  std::vector<TrackPoint> points;
  std::vector<EllipseShape> ellipses;
};

// Epochs kept at either end of a thread's range when giving pages back: its stretch's cursor reads one epoch past
// its range (After), and so may the neighbour's, whose range starts at its walker's epoch or its cursor's.
constexpr std::size_t kRangeMargin = 2;

}  // namespace

std::vector<TrackPoint> PointsAtEpochBoundaries(const std::vector<Epoch>& epochs) {
  std::vector<TrackPoint> points;
  ReserveInHugePages(&points, LayOut(epochs, {}).points);
  for (BoundaryCursor c; c.epoch < epochs.size(); c = After(epochs, c)) points.emplace_back().t_s = TimeAt(epochs, c);
  return points;
}

void RecoverPositions(const SmootherContext& ctx, const CollapsedSolution& solution, std::vector<TrackPoint>* points,
                      std::vector<EllipseShape>* ellipses) {
  const Recovery recovery(ctx, solution, ellipses != nullptr);
  if (ellipses) ellipses->clear();
  std::vector<EllipseShape>* shapes = recovery.ellipses() ? ellipses : nullptr;
  if (shapes) {
    ReserveInHugePages(shapes, points->size());
    shapes->resize(points->size());
  }
  const std::vector<double>& fix_times_s = ctx.prep.fix_times_s;
  const std::size_t k = fix_times_s.size();
  if (k == 0 || points->empty()) return;
  const std::size_t head = FirstAtOrAfter(*points, fix_times_s.front());
  if (head > 0) {
    FillPoints out(points, shapes, 0);
    recovery.Head(head, PieceWalker(ctx.epochs, points->front().t_s), &out);
  }
  const std::size_t tail = FirstAtOrAfter(*points, fix_times_s.back());
  FillPoints tail_out(points, shapes, tail);
  recovery.Tail(points->size() - tail, PieceWalker(ctx.epochs, fix_times_s.back()), &tail_out);
  ParallelChunks(k - 1, ctx.num_threads, [&](std::size_t s_begin, std::size_t s_end) {
    for (std::size_t s = s_begin; s < s_end; ++s) {
      const std::size_t j0 = FirstAtOrAfter(*points, fix_times_s[s]), j1 = FirstAtOrAfter(*points, fix_times_s[s + 1]);
      if (j0 >= j1) continue;
      FillPoints out(points, shapes, j0);
      recovery.Segment(s, j1 - j0, PieceWalker(ctx.epochs, fix_times_s[s]), &out);
    }
  });
}

void RecoverTrack(const SmootherContext& ctx, const CollapsedSolution& solution, bool give_back_epochs,
                  Track* track) {
  const std::vector<Epoch>& epochs = ctx.epochs;
  const std::vector<double>& fix_times_s = ctx.prep.fix_times_s;
  const std::size_t k = fix_times_s.size();
  track->points.clear();
  track->ellipses.clear();
  if (k == 0 || epochs.empty()) return;
  const Recovery recovery(ctx, solution, true);
  const BoundaryLayout layout = LayOut(epochs, fix_times_s);
  // Every walker's start is found here, before a page is given back: a binary search over the epochs would read a
  // given-back page as zeros.
  const PieceWalker at_start(epochs, SpanStart(epochs));
  std::vector<PieceWalker> at_fix;
  at_fix.reserve(k);
  for (double t : fix_times_s) at_fix.emplace_back(epochs, t);
  const auto range_start = [&](std::size_t s) { return std::min(at_fix[s].epoch(), layout.cursor[s].epoch); };

  const Chunking chunks = ChunksOf(k - 1, ctx.num_threads);
  std::vector<Part> parts(chunks.count);
  ParallelChunks(k - 1, ctx.num_threads, [&](std::size_t s_begin, std::size_t s_end) {
    const std::size_t c = chunks.size == 0 ? 0 : s_begin / chunks.size;
    const bool first = c == 0, last = c + 1 == chunks.count;
    const std::size_t j_begin = first ? 0 : layout.first[s_begin];
    const std::size_t j_end = last ? layout.points : layout.first[s_end];
    const std::size_t lo = first ? 0 : range_start(s_begin) + kRangeMargin;
    const std::size_t hi = last ? epochs.size() : range_start(s_end);
    // The first part is the track itself, reserved for the whole: the others are appended to it.
    std::vector<TrackPoint>* points = first ? &track->points : &parts[c].points;
    std::vector<EllipseShape>* ellipses = first ? &track->ellipses : &parts[c].ellipses;
    ReserveInHugePages(points, first ? layout.points : j_end - j_begin);
    if (recovery.ellipses()) ReserveInHugePages(ellipses, first ? layout.points : j_end - j_begin);
    MakePoints out(epochs, first ? BoundaryCursor{} : layout.cursor[s_begin], points,
                   recovery.ellipses() ? ellipses : nullptr,
                   ReleaseBehind<Epoch>(epochs.data(), lo, hi > kRangeMargin ? hi - kRangeMargin : 0,
                                        give_back_epochs));
    if (first) recovery.Head(layout.first[0], at_start, &out);
    for (std::size_t s = s_begin; s < s_end; ++s) {
      recovery.Segment(s, layout.first[s + 1] - layout.first[s], at_fix[s], &out);
    }
    if (last) recovery.Tail(layout.points - layout.first[k - 1], at_fix[k - 1], &out);
  });
  for (std::size_t c = 1; c < parts.size(); ++c) {
    AppendGivingBack(&track->points, &parts[c].points);
    AppendGivingBack(&track->ellipses, &parts[c].ellipses);
  }
}

}  // namespace reckon::graph_internal
