// Dead reckoning: the paper's per-epoch integration of speed and heading.
#include "baselines/dead_reckoning.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/pages.h"
#include "core/track.h"

namespace reckon {
namespace {

// A gap shorter than this is clock round-off between touching windows, not missing data.
constexpr double kGapThreshold_s = 1e-6;

}  // namespace

void CheckEpochs(const std::vector<Epoch>& epochs, const std::string& context) {
  const std::string who = context.empty() ? std::string("epochs") : context + ": epochs";
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    const Epoch& e = epochs[k];
    if (!std::isfinite(e.t_s) || !std::isfinite(e.dt_s) || !(e.dt_s > 0.0)) {
      std::ostringstream os;
      os << who << ": epoch " << k << " has start " << e.t_s << " s and length " << e.dt_s
         << " s; each epoch needs a finite start and a positive length (recompute the epochs)";
      throw InputError(os.str());
    }
    if (k > 0) {
      const double prev_end = epochs[k - 1].t_s + epochs[k - 1].dt_s;
      if (e.t_s < prev_end - kEpochOverlapTolerance_s) {
        std::ostringstream os;
        os.precision(15);
        os << who << ": epoch " << k << " starts at " << e.t_s << " s, before epoch " << k - 1 << " ends at "
           << prev_end << " s; epochs must be in time order without overlap (recompute or sort them)";
        throw InputError(os.str());
      }
    }
  }
}

namespace {

// DeadReckonEach's walk. With `release` (the caller owns the epochs and frees them next) the pages of the epochs
// passed are given back a slab at a time, so that a year's epochs (481 MiB) are not resident whole beside the
// track that replaces them.
void Walk(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
          const std::function<void(const TrackPoint&)>& emit, DeadReckonSummary* summary, bool release) {
  if (!std::isfinite(start.t_s) || !std::isfinite(start.east_m) || !std::isfinite(start.north_m)) {
    throw InputError("dead reckoning: the start fix has a non-finite time or position; start from a valid fix");
  }
  CheckEpochs(epochs, "dead reckoning");
  DeadReckonSummary s;
  double x = start.east_m;
  double y = start.north_m;
  double t = start.t_s;  // time of the last point emitted
  emit(TrackPoint{t, x, y, kNaN});
  ReleaseBehind<Epoch> behind(epochs.data(), 0, epochs.size(), release);
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    behind.Passed(k);
    const Epoch& e = epochs[k];
    const double end = e.t_s + e.dt_s;
    if (end <= t + kGapThreshold_s) {
      ++s.epochs_before_start;
      continue;
    }
    const double begin = std::max(e.t_s, t);
    if (begin > t + kGapThreshold_s) {
      ++s.gaps;
      s.gap_s += begin - t;
      emit(TrackPoint{begin, x, y, kNaN});
    }
    const double dt = end - begin;
    // A diving animal's speed through the water, projected on the horizontal (core/types.h HorizontalSpeed);
    // unchanged where the epoch has no depth rate.
    const double v = HorizontalSpeed(model.Speed(e.vedba_g), e.depth_rate_mps);
    if (std::isfinite(v) && std::isfinite(e.heading_rad)) {
      const double heading_rad = e.heading_rad;  // Widened: std::sin of a float would be a float's sine.
      x += v * std::sin(heading_rad) * dt;
      y += v * std::cos(heading_rad) * dt;
      s.distance_m += std::fabs(v) * dt;
      ++s.epochs_integrated;
    } else {
      ++s.epochs_not_finite;
    }
    emit(TrackPoint{end, x, y, kNaN});
    t = end;
  }
  if (summary != nullptr) *summary = s;
}

Track TrackOf(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
              DeadReckonSummary* summary, unsigned threads, bool release) {
  Track track;
  track.method = "dr";
  // A point per epoch, the start, and one more at each gap: reserved at that bound, so that a year's track (32 bytes
  // a point) is never copied into a bigger vector while the old one is alive.
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < epochs.size(); ++i) {
    gaps += epochs[i].t_s > epochs[i - 1].t_s + epochs[i - 1].dt_s + kGapThreshold_s ? 1 : 0;
  }
  ReserveInHugePages(&track.points, epochs.size() + 2 + gaps);
  PagesAhead ahead(track.points.data(), track.points.capacity() * sizeof(TrackPoint), threads > 1);
  Walk(
      epochs, model, start,
      [&](const TrackPoint& p) {
        track.points.push_back(p);
        ahead.FilledTo(track.points.data() + track.points.size());
      },
      summary, release);
  return track;
}

}  // namespace

void DeadReckonEach(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
                    const std::function<void(const TrackPoint&)>& emit, DeadReckonSummary* summary) {
  Walk(epochs, model, start, emit, summary, /*release=*/false);
}

Track DeadReckon(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
                 DeadReckonSummary* summary, unsigned threads) {
  return TrackOf(epochs, model, start, summary, threads, /*release=*/false);
}

Track DeadReckon(std::vector<Epoch>&& epochs, const SpeedModel& model, const LocalFix& start,
                 DeadReckonSummary* summary, unsigned threads) {
  std::vector<Epoch> owned = std::move(epochs);  // Freed on return, also when a check throws.
  return TrackOf(owned, model, start, summary, threads, /*release=*/true);
}

TrackPoint DeadReckonAt(const Track& dr_track, double t_s) { return InterpolateTrack(dr_track.points, t_s); }

}  // namespace reckon
