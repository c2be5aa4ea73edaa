// Pieces of epochs between node times and their collapsed sums (graph/internal/odometry.h).
#include "graph/internal/odometry.h"

#include <cmath>
#include <exception>
#include <system_error>
#include <thread>

namespace reckon::graph_internal {

OdometrySums PieceSums(const Piece& piece, const std::vector<Epoch>& epochs, const WeightingModel& weighting,
                       const SmootherOptions& options) {
  OdometrySums s = UnscaledPieceSums(piece, epochs, weighting, options);
  s.q *= weighting.noise_scale;
  return s;
}

OdometrySums UnscaledPieceSums(const Piece& piece, const std::vector<Epoch>& epochs, const WeightingModel& weighting,
                               const SmootherOptions& options) {
  OdometrySums s;
  const double tau_s = piece.t1_s - piece.t0_s;
  s.duration_s = tau_s;
  if (tau_s <= 0.0) return s;
  if (piece.gap) {
    const double var = options.gap_sigma_mps * options.gap_sigma_mps * tau_s * tau_s;
    s.q = var * Eigen::Matrix2d::Identity();
    return s;
  }
  const Epoch& e = epochs[piece.epoch];
  // White noise: the piece carries τ/dt of the epoch's variance (σ·dt)², i.e. σ²·dt·τ.
  const double scale_s2 = e.dt_s * tau_s;
  if (e.stationary) {
    s.q = options.stationary_sigma_mps * options.stationary_sigma_mps * scale_s2 * Eigen::Matrix2d::Identity();
    return s;
  }
  const double heading_rad = e.heading_rad;  // Widened: std::sin of a float would be a float's sine.
  const Eigen::Vector2d u(std::sin(heading_rad), std::cos(heading_rad));
  const Eigen::Vector2d n(u.y(), -u.x());  // Across track (to the right).
  s.a = e.vedba_g * tau_s * u;
  s.b = tau_s * u;
  const double v = std::max(0.0, weighting.m_mps_per_g * e.vedba_g + weighting.c_mps);
  if (std::isfinite(e.depth_rate_mps)) {
    // A diving animal: only the horizontal part of its speed through the water moves it. sqrt(v² − ż²) is not
    // linear in (m, c), so it enters as the factor h = sqrt(v² − ż²)/v at this pass's speed model, which keeps
    // the sums linear (and collapsible); the passes move that model to the latest fit (docs/smoother.md,
    // "Diving animals").
    const double h = HorizontalFraction(v, e.depth_rate_mps);
    s.a *= h;
    s.b *= h;
  }
  const double along = options.speed_sigma_mps + options.speed_sigma_fraction * v;
  const double across2 =
      options.speed_sigma_mps * options.speed_sigma_mps + v * v * options.heading_sigma_rad * options.heading_sigma_rad;
  // Correlated errors: the long-run variance of an error with correlation time τ is (1 + 2τ/dt) times the white.
  const double along_gain = 1.0 + 2.0 * options.speed_error_correlation_s / e.dt_s;
  const double across_gain = 1.0 + 2.0 * options.heading_error_correlation_s / e.dt_s;
  s.q = scale_s2 * (along_gain * along * along * u * u.transpose() +
                    weighting.across_track_scale * across_gain * across2 * n * n.transpose());
  return s;
}

double SpanStart(const std::vector<Epoch>& epochs) { return epochs.empty() ? kNaN : epochs.front().t_s; }
double SpanEnd(const std::vector<Epoch>& epochs) {
  return epochs.empty() ? kNaN : epochs.back().t_s + epochs.back().dt_s;
}

PieceWalker::PieceWalker(const std::vector<Epoch>& epochs, double t_start_s) : epochs_(&epochs) {
  t_ = std::max(t_start_s, SpanStart(epochs));
  // First epoch whose start is after t_: the one before it contains t_ unless t_ is in a gap.
  auto it = std::upper_bound(epochs.begin(), epochs.end(), t_, [](double t, const Epoch& e) { return t < e.t_s; });
  i_ = static_cast<std::size_t>(it - epochs.begin());
  if (i_ > 0 && t_ < epochs[i_ - 1].t_s + epochs[i_ - 1].dt_s) --i_;
}

OdometrySums PieceWalker::SumTo(double t_end_s, const WeightingModel& weighting, const SmootherOptions& options) {
  OdometrySums total;
  AdvanceTo(t_end_s, [&](const Piece& p) { total.Add(PieceSums(p, *epochs_, weighting, options)); });
  return total;
}

Chunking ChunksOf(std::size_t n, int num_threads) {
  // A thread only for every 64 items: fewer are not worth starting one for.
  const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(std::max(1, num_threads), n / 64 + 1));
  Chunking c;
  c.size = (n + threads - 1) / threads;
  c.count = c.size == 0 ? 1 : (n + c.size - 1) / c.size;  // Rounding up can leave fewer non-empty chunks.
  return c;
}

void ParallelChunks(std::size_t n, int num_threads, const std::function<void(std::size_t, std::size_t)>& f) {
  const Chunking chunks = ChunksOf(n, num_threads);
  if (chunks.count == 1) {
    f(0, n);
    return;
  }
  // An exception escaping a std::thread ends the process: in a batch, every deployment. Each chunk's is kept and the
  // lowest chunk's rethrown here, after every thread has joined, so the caller sees the same error on any thread
  // count.
  std::vector<std::exception_ptr> errors(chunks.count);
  const auto run = [&](std::size_t c) {
    const std::size_t begin = c * chunks.size, end = std::min(n, begin + chunks.size);
    try {
      f(begin, end);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(chunks.count - 1);
  try {
    for (std::size_t c = 1; c < chunks.count; ++c) pool.emplace_back(run, c);
  } catch (const std::system_error&) {
    // No thread for the chunks left: they run on this one, after the first.
  }
  run(0);
  for (std::size_t c = pool.size() + 1; c < chunks.count; ++c) run(c);
  for (auto& th : pool) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

std::vector<OdometrySums> CollapseSegments(const std::vector<Epoch>& epochs, const std::vector<double>& node_times_s,
                                           const WeightingModel& weighting, const SmootherOptions& options,
                                           int num_threads) {
  const std::size_t k = node_times_s.size() < 2 ? 0 : node_times_s.size() - 1;
  std::vector<OdometrySums> out(k);
  ParallelChunks(k, num_threads, [&](std::size_t begin, std::size_t end) {
    if (begin >= end) return;
    PieceWalker walker(epochs, node_times_s[begin]);
    for (std::size_t s = begin; s < end; ++s) out[s] = walker.SumTo(node_times_s[s + 1], weighting, options);
  });
  return out;
}

}  // namespace reckon::graph_internal
