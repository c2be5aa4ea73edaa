// GPS alone: the paper's low-fix-rate baseline, the fixes joined by straight lines (Methods, "Low fix rate GPS").
#pragma once

#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// The track "gps": one point per fix (time, east, north, sigma_m = the fix's h_acc_m), so that linear
/// interpolation between points (InterpolateTrack) is the straight line between consecutive fixes and the track's
/// own-rate distance is the paper's d_a for down-sampled GPS. Throws InputError for a fix with a non-finite time or
/// position, or fixes out of strictly increasing time order (the message names the fix index).
Track GpsAlone(const std::vector<LocalFix>& fixes);

/// The checks GpsAlone makes, shared with the other baselines: finite times and positions, strictly increasing
/// times. `context` starts the message (e.g. the deployment id).
void CheckFixes(const std::vector<LocalFix>& fixes, const std::string& context);

}  // namespace reckon
