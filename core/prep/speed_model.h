// The speed model v = m·VeDBA + c fitted by least squares to the GPS mean speed of each epoch (paper, Methods
// "Speed estimation from accelerometer measurements": y_GPS = m·VeDBA + c).
#pragma once

#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// Ordinary least squares of gps_speed_mps on vedba_g over the epochs where both are finite (all of them,
/// stationary or not, as the paper). r2 = 1 − SS_res/SS_tot (NaN when every GPS speed is the same); n = epochs
/// used. Throws InputError naming `what` (e.g. "dog3-t1") when fewer than 3 epochs are usable or VeDBA does not
/// vary, saying to give the model (--speed-model M,C) or train on another trial (--train-on).
SpeedModel FitSpeedModel(const std::vector<Epoch>& epochs, const std::string& what);

/// The same fit over the epochs of several training trials pooled together (null entries are skipped).
SpeedModel FitSpeedModelPooled(const std::vector<const std::vector<Epoch>*>& trials, const std::string& what);

}  // namespace reckon
