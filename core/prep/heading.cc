// The Appendix's tilt compensation and four-quadrant heading rule, implemented literally so that the DCDR
// baseline stays the published method.
#include "core/prep/heading.h"

#include <cmath>

#include <Eigen/Geometry>

#include "core/types.h"

namespace reckon {
namespace {

// Below this the level axes are a cross product of (near-)parallel vectors: the collar's x axis is vertical
// within ~1e-9 rad, or the acceleration is zero, and no horizontal projection of x exists.
constexpr double kMinLevelAxisNorm = 1e-9;

// The Appendix's piecewise rule, with H_x = 0 handled as its limit (the printed rule divides by zero there).
double FourQuadrantHeading(double hx, double hy) {
  if (hx == 0.0) {  // also −0.0, whose quotient would have the wrong sign
    if (hy < 0.0) return 0.5 * kPi;
    if (hy > 0.0) return 1.5 * kPi;
    return kNaN;
  }
  double phi;
  if (hx < 0.0) {
    phi = kPi - std::atan(hy / hx);
  } else if (hy <= 0.0) {
    phi = -std::atan(hy / hx);
  } else {
    phi = 2.0 * kPi - std::atan(hy / hx);
  }
  phi += 0.0;  // −0.0 (from hy = +0) becomes +0.0
  if (phi >= 2.0 * kPi) phi -= 2.0 * kPi;  // 2π − tiny rounds to 2π
  return phi;
}

}  // namespace

double TiltCompensatedHeading(const Eigen::Vector3d& mean_acc_g, const Eigen::Vector3d& mean_field_cal) {
  if (!mean_acc_g.allFinite() || !mean_field_cal.allFinite()) return kNaN;
  const Eigen::Vector3d z_down = -mean_acc_g;
  const double z_norm = z_down.norm();
  if (!(z_norm > 0.0)) return kNaN;
  const Eigen::Vector3d y_level = z_down.cross(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d x_level = y_level.cross(z_down);
  const double y_norm = y_level.norm();
  if (y_norm < kMinLevelAxisNorm * z_norm) return kNaN;
  Eigen::Matrix3d t_dcm;
  t_dcm.row(0) = x_level / x_level.norm();
  t_dcm.row(1) = y_level / y_norm;
  t_dcm.row(2) = z_down / z_norm;
  const Eigen::Vector3d h_horiz = t_dcm * mean_field_cal;
  return FourQuadrantHeading(h_horiz.x(), h_horiz.y());
}

}  // namespace reckon
