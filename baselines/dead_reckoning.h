// Dead reckoning alone, exactly as the paper (Methods, "Dead reckoning"): speed from the VeDBA speed model and the
// tilt-compensated heading, integrated every epoch from a starting fix, never corrected.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// What one dead-reckoning run integrated and what it skipped.
struct DeadReckonSummary {
  std::size_t epochs_integrated = 0;  ///< Epochs (or the part after the start) that moved the position.
  std::size_t epochs_before_start = 0;  ///< Epochs ending at or before the start time (not used).
  std::size_t epochs_not_finite = 0;  ///< Epochs with a NaN VeDBA or heading: position held over them.
  std::size_t gaps = 0;               ///< Stretches with no epoch (between epochs, or start to first epoch).
  double gap_s = 0.0;                 ///< Their total length, seconds; the position is held over them.
  double distance_m = 0.0;            ///< Horizontal path length integrated, metres (Σ |v|·Δt).
};

/// The paper's DR (Methods): x_{k+1} = x_k + v·sin φ·Δt, y_{k+1} = y_k + v·cos φ·Δt with v = m·VeDBA + c taken as
/// it is (no clamping: a negative modelled speed walks backwards, exactly as the published method would; the speed
/// model's fit decides) and φ the epoch's heading. Epoch k covers [t_k, t_k + dt_k); velocity is constant over it.
/// For a diving animal (an epoch with a finite depth_rate_mps ż) v is the speed through the water along the body
/// and its horizontal part sign(v)·sqrt(max(0, v² − ż²)) is integrated instead (HorizontalSpeed, core/types.h);
/// DCDR, built on this, follows.
///
/// The track "dr" starts at `start` (its time and position) and has a point at every epoch boundary after it. A
/// start inside an epoch integrates only the part of that epoch after the start. Over a gap between epochs (and
/// from the start to the first epoch) the position is held: the gap gets a point at each end with the same
/// position. An epoch with a NaN VeDBA or heading is held over in the same way (counted in the summary). The
/// stationary flag is not used (the paper does not use it). The track ends at the last epoch's end.
///
/// Throws InputError when the start fix is not finite, or an epoch has a non-finite start or a non-positive length,
/// or starts before the previous epoch ends (beyond kEpochOverlapTolerance_s); the message names the epoch index.
///
/// `threads` above 1 let a second thread fault the track's pages in ahead of the filling (PagesAhead,
/// core/pages.h); the points are the same.
Track DeadReckon(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
                 DeadReckonSummary* summary = nullptr, unsigned threads = 1);
/// As above, giving the epochs up (`reckon run`, where nothing reads them after the method): the pages of the
/// epochs passed are given back as the track fills, and `epochs` is left empty. The same track, bit for bit.
Track DeadReckon(std::vector<Epoch>&& epochs, const SpeedModel& model, const LocalFix& start,
                 DeadReckonSummary* summary = nullptr, unsigned threads = 1);

/// DeadReckon's points handed one by one to `emit`, in time order, instead of kept: for a caller that keeps only
/// some of them (the map of `reckon run` draws a few thousand of a year's 15.8 M), without the whole track's
/// 32 bytes per epoch. The same points, bit for bit, and the same errors.
void DeadReckonEach(const std::vector<Epoch>& epochs, const SpeedModel& model, const LocalFix& start,
                    const std::function<void(const TrackPoint&)>& emit, DeadReckonSummary* summary = nullptr);

/// DR position at an arbitrary time t_s: linear between the DR track's points, which is exact within an epoch
/// because the DR velocity is constant there (and the position is held over gaps). Before the track's start or
/// after its end the end point is held. Throws InputError for an empty track.
TrackPoint DeadReckonAt(const Track& dr_track, double t_s);

/// Checks epoch order and sanity as DeadReckon does; `context` starts the message (e.g. the deployment id).
void CheckEpochs(const std::vector<Epoch>& epochs, const std::string& context);

}  // namespace reckon
