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
};

/// At most this many points of a series are drawn (every k-th beyond it): a year of 2 s epochs is 15.8 M points,
/// which no map needs.
inline constexpr std::size_t kMaxFigurePoints = 20000;

/// Writes `figure/track.<png>` with its data files and gnuplot script under out_dir, and returns the files written
/// relative to out_dir. A missing or failing gnuplot is a note on log, not an error (the data and script are still
/// there to draw by hand).
std::vector<std::string> WriteRunFigure(const RunFigureInput& in, const std::string& out_dir, std::ostream& log);

}  // namespace reckon
