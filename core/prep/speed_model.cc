// Least-squares fit of the linear VeDBA speed model, two passes over the usable epochs (centred sums, so that the
// normal equations stay well conditioned whatever the offsets).
#include "core/prep/speed_model.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

// VeDBA spread below this (relative to its mean square) counts as no variation: the slope is then undetermined.
constexpr double kMinRelativeVedbaVariance = 1e-12;
constexpr std::size_t kMinEpochs = 3;

bool Usable(const Epoch& e) { return std::isfinite(e.vedba_g) && std::isfinite(e.gps_speed_mps); }

[[noreturn]] void FailSpeedModel(const std::string& what, const std::string& reason) {
  throw InputError(what + ": cannot fit the speed model v = m*VeDBA + c: " + reason +
                   "; give the model with --speed-model M,C or train on another trial with --train-on");
}

}  // namespace

SpeedModel FitSpeedModelPooled(const std::vector<const std::vector<Epoch>*>& trials, const std::string& what) {
  std::size_t n = 0;
  double sum_x = 0.0, sum_y = 0.0, sum_xx = 0.0;
  for (const std::vector<Epoch>* trial : trials) {
    if (trial == nullptr) continue;
    for (const Epoch& e : *trial) {
      if (!Usable(e)) continue;
      ++n;
      sum_x += e.vedba_g;
      sum_y += e.gps_speed_mps;
      sum_xx += static_cast<double>(e.vedba_g) * e.vedba_g;
    }
  }
  if (n < kMinEpochs) {
    std::ostringstream reason;
    reason << "only " << n << " epochs have both VeDBA and GPS speed (at least " << kMinEpochs << " needed)";
    FailSpeedModel(what, reason.str());
  }
  const double mean_x = sum_x / static_cast<double>(n), mean_y = sum_y / static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (const std::vector<Epoch>* trial : trials) {
    if (trial == nullptr) continue;
    for (const Epoch& e : *trial) {
      if (!Usable(e)) continue;
      const double dx = e.vedba_g - mean_x, dy = e.gps_speed_mps - mean_y;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
  }
  if (!(sxx > kMinRelativeVedbaVariance * sum_xx)) {
    FailSpeedModel(what, "VeDBA is the same in every usable epoch, so its slope is undetermined");
  }
  SpeedModel model;
  model.n = n;
  model.m_mps_per_g = sxy / sxx;
  model.c_mps = mean_y - model.m_mps_per_g * mean_x;
  // SS_res = Syy − Sxy²/Sxx for the least-squares line.
  model.r2 = syy > 0.0 ? 1.0 - (syy - sxy * sxy / sxx) / syy : kNaN;
  return model;
}

SpeedModel FitSpeedModel(const std::vector<Epoch>& epochs, const std::string& what) {
  return FitSpeedModelPooled({&epochs}, what);
}

}  // namespace reckon
