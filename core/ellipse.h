// A track point's 1-σ error ellipse: from its 2×2 horizontal covariance to the compact shape a Track keeps
// (core/types.h, EllipseShape) and back to the axes the outputs write (docs/formats.md, track.csv).
#pragma once

#include <cstddef>

#include "core/types.h"

namespace reckon {

/// A 1-σ error ellipse in the local level frame; every member NaN where the method has none.
struct ErrorEllipse {
  double major_m = kNaN;      ///< Semi-major 1-σ axis, metres.
  double minor_m = kNaN;      ///< Semi-minor 1-σ axis, metres (≤ major_m).
  double azimuth_deg = kNaN;  ///< The major axis's direction, degrees clockwise from north, in [0, 180).
};

/// A horizontal covariance, metres² (east, north).
struct HorizontalCovariance {
  double east_m2 = kNaN;        ///< σ_east².
  double east_north_m2 = kNaN;  ///< cov(east, north).
  double north_m2 = kNaN;       ///< σ_north².
};

/// The shape (minor axis and azimuth) of the covariance's 1-σ ellipse: the eigen-decomposition of the symmetric
/// 2×2 matrix in closed form. Its trace is the point's sigma_m², which the track keeps, so the shape and sigma_m
/// together give the covariance back. A round covariance (equal axes) has no direction: its azimuth is 90 (east),
/// as the closed form gives it. A slightly negative eigenvalue (round-off) is taken as 0; a non-finite covariance
/// gives NaN.
EllipseShape ShapeOfCovariance(const HorizontalCovariance& covariance);

/// The ellipse of a point whose 1-σ DRMS is sigma_m and whose shape is `shape`: major = sqrt(sigma_m² − minor²)
/// (never below minor). NaN members where sigma_m or the shape is NaN.
ErrorEllipse EllipseOf(double sigma_m, const EllipseShape& shape);

/// Point i's ellipse: all NaN where the track has none (track.ellipses empty).
ErrorEllipse PointEllipse(const Track& track, std::size_t i);

/// The covariance an ellipse stands for: R·diag(major², minor²)·Rᵀ with the major axis at the azimuth.
HorizontalCovariance CovarianceOf(const ErrorEllipse& ellipse);

}  // namespace reckon
