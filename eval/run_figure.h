// The map `reckon run` draws beside its track (RunOptions::figure): east against north in metres with the 1 Hz GPS
// where the deployment has it, dead reckoning, the method's track with its 2-σ band, and the fixes it used, in the
// style of compare's path figure (eval/figures.h).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/prep/pipeline.h"
#include "core/types.h"
#include "eval/method.h"

namespace reckon {

/// What to draw: the deployment, the method's track and the fixes it used. DR is drawn beside it at dr_model
/// (none: no DR line), except for GPS alone and DR itself.
struct RunFigureInput {
  const PreparedDeployment* deployment = nullptr;
  const Track* track = nullptr;
  const std::vector<LocalFix>* fixes = nullptr;
  Method method = Method::kSmoother;
  const SpeedModel* dr_model = nullptr;
  /// The DR line made before the method (ThinnedDeadReckoning), where the method was given the epochs; nullptr:
  /// made here from the deployment's epochs.
  const std::vector<TrackPoint>* dr_line = nullptr;
};

/// At most this many points of a series are drawn (every k-th beyond it): a year of 2 s epochs is 15.8 M points,
/// which no map needs. A 1000-pixel map shows no more detail than this, and gnuplot's cairo terminal strokes a
/// dense, self-crossing line in time that grows faster than its length: the year's four series took 8.2 s to draw
/// at 20,000 points each and 0.67 s at 5,000 (docs/performance.md). Deployments shorter than about 2.8 hours of
/// 2 s epochs are drawn whole.
inline constexpr std::size_t kMaxFigurePoints = 5000;

/// The points of a series the map draws: every k-th, k the smallest stride that leaves at most kMaxFigurePoints,
/// and the last; all of them when they fit.
std::vector<TrackPoint> ThinnedForFigure(const std::vector<TrackPoint>& points);

/// The map's DR line: ThinnedForFigure(DeadReckon(epochs, model, start).points), made without the whole DR track
/// (32 bytes per epoch, 505 MB for a year, which came on top of the run's peak: the method's track and the epochs
/// are alive when the map is drawn).
std::vector<TrackPoint> ThinnedDeadReckoning(const std::vector<Epoch>& epochs, const SpeedModel& model,
                                             const LocalFix& start);

/// Writes `figure/track.<png>` with its data files and gnuplot script under out_dir, and returns the files written
/// relative to out_dir. A missing or failing gnuplot is a note on log, not an error (the data and script are still
/// there to draw by hand).
std::vector<std::string> WriteRunFigure(const RunFigureInput& in, const std::string& out_dir, std::ostream& log);

}  // namespace reckon
