// The 1-σ error ellipse of a 2×2 covariance (core/ellipse.h).
#include "core/ellipse.h"

#include <algorithm>
#include <cmath>

namespace reckon {

EllipseShape ShapeOfCovariance(const HorizontalCovariance& c) {
  EllipseShape shape;
  if (!std::isfinite(c.east_m2) || !std::isfinite(c.east_north_m2) || !std::isfinite(c.north_m2)) return shape;
  // Eigenvalues mean ± r of [[e, x], [x, n]]: mean = (e + n)/2, r = |((e − n)/2, x)|.
  const double half_difference = 0.5 * (c.east_m2 - c.north_m2);
  const double r = std::hypot(half_difference, c.east_north_m2);
  const double minor2 = 0.5 * (c.east_m2 + c.north_m2) - r;
  shape.minor_m = static_cast<float>(std::sqrt(std::max(0.0, minor2)));
  // The major axis is at θ = atan2(2x, e − n)/2 counter-clockwise from east, in (−90°, 90°]; clockwise from north
  // that is 90° − θ, in [0°, 180°).
  const double theta_deg = 0.5 * std::atan2(c.east_north_m2, half_difference) * 180.0 / kPi;
  double azimuth_deg = 90.0 - theta_deg;
  if (azimuth_deg >= 180.0) azimuth_deg -= 180.0;
  shape.azimuth_deg = static_cast<float>(azimuth_deg);
  if (shape.azimuth_deg >= 180.0f) shape.azimuth_deg = 0.0f;  // 179.99999999 rounded up to the float 180.
  return shape;
}

ErrorEllipse EllipseOf(double sigma_m, const EllipseShape& shape) {
  ErrorEllipse e;
  if (!std::isfinite(sigma_m) || !std::isfinite(shape.minor_m) || !std::isfinite(shape.azimuth_deg)) return e;
  e.minor_m = std::min<double>(shape.minor_m, sigma_m);
  e.major_m = std::max(e.minor_m, std::sqrt(std::max(0.0, sigma_m * sigma_m - e.minor_m * e.minor_m)));
  e.azimuth_deg = shape.azimuth_deg;
  return e;
}

ErrorEllipse PointEllipse(const Track& track, std::size_t i) {
  if (i >= track.ellipses.size() || i >= track.points.size()) return ErrorEllipse{};
  return EllipseOf(track.points[i].sigma_m, track.ellipses[i]);
}

HorizontalCovariance CovarianceOf(const ErrorEllipse& e) {
  const double a = e.azimuth_deg * kPi / 180.0;
  // The major axis's unit vector (east, north) = (sin a, cos a); the minor's is perpendicular.
  const double ue = std::sin(a), un = std::cos(a);
  const double major2 = e.major_m * e.major_m, minor2 = e.minor_m * e.minor_m;
  HorizontalCovariance c;
  c.east_m2 = major2 * ue * ue + minor2 * un * un;
  c.east_north_m2 = (major2 - minor2) * ue * un;
  c.north_m2 = major2 * un * un + minor2 * ue * ue;
  return c;
}

}  // namespace reckon
