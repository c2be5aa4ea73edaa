// Dead-reckoning odometry in the magnetic frame: the epochs cut into pieces at arbitrary node times (fix times
// fall inside epochs), and the pieces collapsed into the sums that the smoother's segment residual needs.
//
// A moving piece of duration τ with heading φ moves y = v·τ·u(φ), u(φ) = (sin φ, cos φ) (east, north), v = m·VeDBA + c
// (paper, Methods). Summed: y = m·A + c·B, A = Σ VeDBA·τ·u(φ), B = Σ τ·u(φ). A heading bias b rotates every piece
// alike, u(φ + b) = R(b)·u(φ), so the true displacement of a whole segment is R(b)·(m·A + c·B) (docs/smoother.md,
// "Collapsing the epochs"). For a diving animal each piece is scaled by its epoch's horizontal fraction
// h = HorizontalFraction(v, ż) (core/types.h) at the WeightingModel's speed: y = h·v·τ·u(φ) (docs/smoother.md,
// "Diving animals").
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"
#include "graph/internal/rotation.h"
#include "graph/smoother_options.h"

namespace reckon::graph_internal {

/// Collapsed odometry of an interval: its displacement is R(b)·(m·a + c·b) with covariance R(b)·q·R(b)ᵀ.
struct OdometrySums {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  ///< Σ VeDBA·τ·u(φ), g·s, magnetic frame (east, north).
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  ///< Σ τ·u(φ), s.
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();  ///< Σ covariance of the pieces, m², magnetic frame.
  double duration_s = 0.0;

  void Add(const OdometrySums& o) {
    a += o.a;
    b += o.b;
    q += o.q;
    duration_s += o.duration_s;
  }
  /// Mean displacement for the speed model (m, c), magnetic frame, metres.
  Eigen::Vector2d Mean(double m_mps_per_g, double c_mps) const { return m_mps_per_g * a + c_mps * b; }
};

/// One piece of time inside [first epoch start, last epoch end): part of one epoch, or part of a gap between two.
struct Piece {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::size_t epoch = 0;  ///< The epoch it belongs to (for a gap: the epoch after it).
  bool gap = false;
};

/// The speed model the noise model is evaluated at (the odometry covariance grows with speed), and a diving
/// animal's horizontal fraction of each epoch.
struct WeightingModel {
  double m_mps_per_g = 0.0;
  double c_mps = 0.0;
  /// A-posteriori variance factor of the odometry (SmootherOptions::estimate_noise_scale): multiplies every
  /// piece's covariance. 1 = the noise model as configured.
  double noise_scale = 1.0;
  /// The factor on every moving piece's across-track variance: SmootherOptions::across_track_scale as configured,
  /// or as the deployment's closures estimated it (graph/internal/noise_scale.h). 0 leaves only the along-track term.
  double across_track_scale = 1.0;
};

/// The shape of DR's error: the factor on the across-track variance (SmootherOptions::across_track_scale, and
/// WeightingModel::across_track_scale of the passes), and where it came from (graph/internal/noise_scale.h).
struct AcrossTrackShape {
  double scale = 1.0;   ///< The factor; the configured one where the closures are too few.
  std::string source;   ///< What set it, for the run's summary (SmootherSummary::across_track_source).
  bool fitted = false;  ///< Fitted to the closures (not the configured factor): the passes refit it.
};

/// Sums of one piece. Noise is white in time: a piece of length τ of an epoch of length dt carries τ/dt of the
/// epoch's variance, so that splitting an epoch at a fix does not change the total. Along track 1-σ per epoch
/// (σ_v0 + k·v)·dt, across track sqrt(σ_v0² + (v·σ_φ)²)·dt; stationary epochs: zero mean, isotropic σ_stat·dt; gaps:
/// zero mean, isotropic σ_gap·τ.
OdometrySums PieceSums(const Piece& piece, const std::vector<Epoch>& epochs, const WeightingModel& weighting,
                       const SmootherOptions& options);

/// PieceSums without WeightingModel::noise_scale.
OdometrySums UnscaledPieceSums(const Piece& piece, const std::vector<Epoch>& epochs, const WeightingModel& weighting,
                               const SmootherOptions& options);

/// Walks forward through the epochs' time span, handing out the pieces between successive times.
class PieceWalker {
 public:
  /// Starts at t_start_s (clamped into the epochs' span). epochs must be sorted and non-overlapping.
  PieceWalker(const std::vector<Epoch>& epochs, double t_start_s);

  /// Calls f(const Piece&) for each piece in [current time, t_end_s), then moves the current time to t_end_s
  /// (or to the end of the last epoch, whichever is first).
  template <class F>
  void AdvanceTo(double t_end_s, F&& f) {
    const std::size_t n = epochs_->size();
    while (t_ < t_end_s && i_ < n) {
      const Epoch& e = (*epochs_)[i_];
      const double end_s = e.t_s + e.dt_s;
      if (t_ < e.t_s) {  // In the gap before epoch i_.
        Piece p{t_, std::min(e.t_s, t_end_s), i_, true};
        t_ = p.t1_s;
        f(p);
        continue;
      }
      Piece p{t_, std::min(end_s, t_end_s), i_, false};
      t_ = p.t1_s;
      if (t_ >= end_s) ++i_;
      if (p.t1_s > p.t0_s) f(p);
    }
  }
  /// Sums of [current time, t_end_s), and moves there.
  OdometrySums SumTo(double t_end_s, const WeightingModel& weighting, const SmootherOptions& options);

  double time_s() const { return t_; }
  /// The epoch the walker reads next: it reads none before it again.
  std::size_t epoch() const { return i_; }

 private:
  const std::vector<Epoch>* epochs_;
  std::size_t i_ = 0;
  double t_ = 0.0;
};

/// Start of the first epoch and end of the last, seconds.
double SpanStart(const std::vector<Epoch>& epochs);
double SpanEnd(const std::vector<Epoch>& epochs);

/// Collapses the odometry between consecutive node times (sorted, inside the span): result[k] covers
/// [node_times_s[k], node_times_s[k + 1]). Segments are independent, so they are shared among num_threads threads;
/// each is summed by one thread in time order, which makes the result independent of the thread count.
std::vector<OdometrySums> CollapseSegments(const std::vector<Epoch>& epochs, const std::vector<double>& node_times_s,
                                           const WeightingModel& weighting, const SmootherOptions& options,
                                           int num_threads);

/// How ParallelChunks splits [0, n): `count` chunks, chunk c = [c·size, min(n, (c + 1)·size)), none empty.
struct Chunking {
  std::size_t count = 1;
  std::size_t size = 0;
};
Chunking ChunksOf(std::size_t n, int num_threads);

/// Runs f(begin, end) over [0, n) split into contiguous chunks on up to num_threads threads, the first chunk on the
/// calling thread (f must only write to its own indices). Where f throws, every chunk still runs to its end or its
/// own throw, and the lowest chunk's exception is rethrown once all are done.
void ParallelChunks(std::size_t n, int num_threads, const std::function<void(std::size_t, std::size_t)>& f);

}  // namespace reckon::graph_internal
