// Tilt-compensated magnetic heading from a window's mean acceleration and mean calibrated field
// (paper, Appendix "Magnetometer calibration and tilt correction").
#pragma once

#include <Eigen/Core>

namespace reckon {

/// Heading of the collar's x axis projected on the horizontal plane, radians clockwise from magnetic north, in
/// [0, 2π) (paper, Appendix): z_down = −Ā, y_level = z_down × [1 0 0]ᵀ, x_level = y_level × z_down,
/// T = [x̂_level ŷ_level ẑ_down]ᵀ, H_horiz = T·H̄, then the Appendix's piecewise four-quadrant rule on
/// (H_horiz_x, H_horiz_y); H_horiz_x = 0 is taken as the limit (π/2 for H_y < 0, 3π/2 for H_y > 0).
///
/// mean_acc_g: mean specific force over the window in the collar frame (FRD; (0, 0, −1) g at rest and level).
/// mean_field_cal: mean calibrated field in the same frame (any scale; only its direction matters).
/// Returns NaN where the heading is undefined: a zero or non-finite input, the collar's x axis vertical (the
/// level frame does not exist), or a field with no horizontal component.
double TiltCompensatedHeading(const Eigen::Vector3d& mean_acc_g, const Eigen::Vector3d& mean_field_cal);

}  // namespace reckon
