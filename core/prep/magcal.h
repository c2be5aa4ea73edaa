// Magnetometer calibration: an ellipsoid fitted to raw field samples gives the hard-iron bias B and the soft-iron
// matrix M with H_cal = M·(H_raw − B) (paper, Appendix "Magnetometer calibration and tilt correction").
#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "core/types.h"

namespace reckon {

/// A calibration H_cal = M·(H_raw − B). The default is the identity ("none": the field is used as read).
struct MagCalibration {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< B: centre of the fitted ellipsoid, sensor units.
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< M = E·diag(1/r)·Eᵀ, 1/sensor units.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();    ///< E: principal axes as columns, a proper rotation.
  Eigen::Vector3d radii = Eigen::Vector3d::Ones();       ///< r: radii along the columns of E, sensor units.
  /// RMS of |H_cal| − 1 over the samples fitted ("planar": of the in-plane radius − 1); NaN when not fitted.
  double residual_rms = kNaN;
  std::size_t n = 0;            ///< Samples the fit used.
  /// "none" (identity), "ellipsoid" (the Appendix's fit), or "planar" (the fallback for samples that span only a
  /// plane: see MagCalOptions::planar_fallback).
  std::string method = "none";

  /// H_cal = M·(H_raw − B); a unit sphere for the calibration data when the fit is good.
  Eigen::Vector3d Apply(const Eigen::Vector3d& raw) const { return matrix * (raw - bias); }
};

/// Options of FitEllipsoid. The thresholds reject fits that would otherwise return a confident-looking but
/// meaningless matrix.
struct MagCalOptions {
  /// Fewer finite samples than this are refused (the quadric has 9 parameters).
  std::size_t min_samples = 20;
  /// The samples must span 3-D: the smallest eigenvalue of their covariance divided by the largest must reach
  /// this. A collar turned only about one axis gives a flat ring (ratio ~0).
  double min_spread_ratio = 1e-2;
  /// Largest/smallest fitted radius above this is taken as a failed fit (real soft iron stays well below 2).
  double max_axis_ratio = 5.0;
  /// RMS of |H_cal| − 1 over the fit data above this means the ellipsoid does not describe the data.
  double max_residual_rms = 0.2;
  /// Samples spanning only a plane (a ring): true fits the ellipse in that plane instead (method "planar"): B gets
  /// the ring's in-plane centre and no component along the plane's normal (unobservable, assumed 0); M maps the
  /// ring to a unit circle and scales the normal by the geometric mean of the in-plane scales. Heading is then
  /// right for a collar that stays near the ring's attitude. false: an InputError instead.
  bool planar_fallback = true;

  bool IsValid(std::string* error) const;
};

/// Fits the calibration to raw samples turned through many orientations (paper, Appendix): algebraic least squares
/// on the general quadric a·x² + b·y² + c·z² + 2d·xy + 2e·xz + 2f·yz + 2g·x + 2h·y + 2i·z = 1 (in coordinates
/// centred on the sample mean and scaled to unit RMS, for conditioning), then centre B, principal axes E and radii
/// r, M = E·diag(1/r)·Eᵀ. Non-finite samples are skipped. O(n) time, O(1) memory beyond the input.
///
/// Throws InputError naming `what` (e.g. "dog3-t2: mag_cal.csv") when: fewer than min_samples; samples that do not
/// span 3-D (unless planar_fallback and they span a plane); a quadric that is not an ellipsoid; an axis ratio or
/// residual beyond the options. The message says to turn the collar through many orientations or to choose
/// another [mag] calibration.
MagCalibration FitEllipsoid(const Vec3Series& raw, const MagCalOptions& options, const std::string& what);

}  // namespace reckon
