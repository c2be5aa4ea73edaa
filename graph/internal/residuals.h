// The smoother's residuals as Ceres cost functors. Each is whitened (divided by its 1-σ, or multiplied by the square
// root of its information matrix) so that the cost is ½·Σ r². Positions are metres east/north, the bias radians
// (true course = magnetic heading + bias), the speed gradient enters as log m so that m = exp(log m) > 0 and the
// mirror solution (m < 0 with the heading turned by π) is outside the parameter space.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>

#include "core/types.h"

namespace reckon::graph_internal {

namespace residual_internal {
inline double Value(double x) { return x; }
template <typename T, int N>
double Value(const ceres::Jet<T, N>& x) {
  return x.a;
}
/// a − b wrapped to (−π, π] (the wrap is a constant shift, so derivatives pass through).
template <typename T>
T AngleDiff(const T& a, double b) {
  T d = a - b;
  const double k = std::round(Value(d) / (2.0 * kPi));
  return d - k * 2.0 * kPi;
}
}  // namespace residual_internal

/// Odometry between two nodes (a collapsed segment, or one piece in the per-epoch oracle):
/// r = W·(R(−b)·(p1 − p0) − (m·A + c·B)), with W the inverse Cholesky factor of the odometry covariance Q (magnetic
/// frame). Rotating the observed displacement back into the magnetic frame, instead of rotating the prediction
/// forward, keeps W constant in b. R(b) turns a heading clockwise by b: R(b)·u(φ) = u(φ + b).
struct OdometryResidual {
  OdometryResidual(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Matrix2d& whitening)
      : a_(a), b_(b), w_(whitening) {}

  template <typename T>
  bool operator()(const T* p0, const T* p1, const T* bias, const T* log_m, const T* c, T* r) const {
    using std::cos;
    using std::exp;
    using std::sin;
    const T dx = p1[0] - p0[0], dy = p1[1] - p0[1];
    const T cb = cos(bias[0]), sb = sin(bias[0]);
    // R(−b) = [[cos b, −sin b], [sin b, cos b]] on (east, north).
    const T yx = cb * dx - sb * dy;
    const T yy = sb * dx + cb * dy;
    const T m = exp(log_m[0]);
    const T ex = yx - (m * a_.x() + c[0] * b_.x());
    const T ey = yy - (m * a_.y() + c[0] * b_.y());
    r[0] = w_(0, 0) * ex + w_(0, 1) * ey;
    r[1] = w_(1, 0) * ex + w_(1, 1) * ey;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Matrix2d& w) {
    return new ceres::AutoDiffCostFunction<OdometryResidual, 2, 2, 2, 1, 1, 1>(new OdometryResidual(a, b, w));
  }

  Eigen::Vector2d a_, b_;
  Eigen::Matrix2d w_;
};

/// A GPS fix on its node: r = (p − f)/σ per axis (σ = h_acc, floored).
struct FixPositionResidual {
  FixPositionResidual(double east_m, double north_m, double sigma_m) : e_(east_m), n_(north_m), s_(sigma_m) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = (p[0] - e_) / s_;
    r[1] = (p[1] - n_) / s_;
    return true;
  }
  static ceres::CostFunction* Create(double east_m, double north_m, double sigma_m) {
    return new ceres::AutoDiffCostFunction<FixPositionResidual, 2, 2>(
        new FixPositionResidual(east_m, north_m, sigma_m));
  }
  double e_, n_, s_;
};

/// A fix whose error is correlated with the previous fix's (first-order Gauss–Markov, correlation ρ over the gap):
/// the Prais–Winsten whitening of the pair, r = ((p − f)/σ − ρ·(p₀ − f₀)/σ₀)/sqrt(1 − ρ²) per axis, on the previous
/// fix's node p₀ and this fix's node p. With ρ = 0 it is FixPositionResidual. The first fix of a correlated run keeps
/// FixPositionResidual, so that the whole run has the likelihood of a stationary AR(1) error with per-fix σ.
struct CorrelatedFixResidual {
  CorrelatedFixResidual(double east0_m, double north0_m, double sigma0_m, double east_m, double north_m,
                        double sigma_m, double rho)
      : e0_(east0_m), n0_(north0_m), s0_(sigma0_m), e_(east_m), n_(north_m), s_(sigma_m), rho_(rho),
        scale_(1.0 / std::sqrt(1.0 - rho * rho)) {}
  template <typename T>
  bool operator()(const T* p0, const T* p, T* r) const {
    r[0] = ((p[0] - e_) / s_ - rho_ * (p0[0] - e0_) / s0_) * scale_;
    r[1] = ((p[1] - n_) / s_ - rho_ * (p0[1] - n0_) / s0_) * scale_;
    return true;
  }
  static ceres::CostFunction* Create(double east0_m, double north0_m, double sigma0_m, double east_m, double north_m,
                                     double sigma_m, double rho) {
    return new ceres::AutoDiffCostFunction<CorrelatedFixResidual, 2, 2, 2>(
        new CorrelatedFixResidual(east0_m, north0_m, sigma0_m, east_m, north_m, sigma_m, rho));
  }
  double e0_, n0_, s0_, e_, n_, s_, rho_, scale_;
};

/// Random walk of the heading bias between consecutive fixes: r = (b1 − b0)/(σ_rw·sqrt(Δt)).
struct BiasWalkResidual {
  explicit BiasWalkResidual(double sigma_rad) : s_(sigma_rad) {}
  template <typename T>
  bool operator()(const T* b0, const T* b1, T* r) const {
    r[0] = (b1[0] - b0[0]) / s_;
    return true;
  }
  static ceres::CostFunction* Create(double sigma_rad) {
    return new ceres::AutoDiffCostFunction<BiasWalkResidual, 1, 1, 1>(new BiasWalkResidual(sigma_rad));
  }
  double s_;
};

/// A Gaussian prior on one scalar: r = (x − μ)/σ, the difference wrapped to (−π, π] when the scalar is an angle.
struct ScalarPriorResidual {
  ScalarPriorResidual(double mean, double sigma, bool angle) : mean_(mean), s_(sigma), angle_(angle) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (angle_ ? residual_internal::AngleDiff(x[0], mean_) : x[0] - mean_) / s_;
    return true;
  }
  static ceres::CostFunction* Create(double mean, double sigma, bool angle) {
    return new ceres::AutoDiffCostFunction<ScalarPriorResidual, 1, 1>(new ScalarPriorResidual(mean, sigma, angle));
  }
  double mean_, s_;
  bool angle_;
};

/// A one-sided prior: the speed at the median moving VeDBA is not negative, r = min(0, m·VeDBA + c)/σ. It closes
/// the mirror reached through c: when VeDBA hardly varies, c·B carries the motion and (c < 0, b) fits as well as
/// (−c, b + π). The cost r² is continuously differentiable.
struct PositiveSpeedResidual {
  PositiveSpeedResidual(double vedba_g, double sigma_mps) : v_(vedba_g), s_(sigma_mps) {}
  template <typename T>
  bool operator()(const T* log_m, const T* c, T* r) const {
    using std::exp;
    const T speed = exp(log_m[0]) * v_ + c[0];
    r[0] = speed < T(0.0) ? speed / s_ : T(0.0);
    return true;
  }
  static ceres::CostFunction* Create(double vedba_g, double sigma_mps) {
    return new ceres::AutoDiffCostFunction<PositiveSpeedResidual, 1, 1, 1>(
        new PositiveSpeedResidual(vedba_g, sigma_mps));
  }
  double v_, s_;
};

/// The module's speed at a fix against the speed model on the epoch that contains it:
/// r = (m·VeDBA + c − s_gps)/σ.
struct FixSpeedResidual {
  FixSpeedResidual(double vedba_g, double speed_mps, double sigma_mps) : v_(vedba_g), s_(speed_mps), sd_(sigma_mps) {}
  template <typename T>
  bool operator()(const T* log_m, const T* c, T* r) const {
    using std::exp;
    r[0] = (exp(log_m[0]) * v_ + c[0] - s_) / sd_;
    return true;
  }
  static ceres::CostFunction* Create(double vedba_g, double speed_mps, double sigma_mps) {
    return new ceres::AutoDiffCostFunction<FixSpeedResidual, 1, 1, 1>(
        new FixSpeedResidual(vedba_g, speed_mps, sigma_mps));
  }
  double v_, s_, sd_;
};

/// The module's course at a fix against the epoch's magnetic heading plus the bias: r = wrap(φ + b − course)/σ.
struct FixCourseResidual {
  FixCourseResidual(double heading_rad, double course_rad, double sigma_rad)
      : h_(heading_rad), course_(course_rad), s_(sigma_rad) {}
  template <typename T>
  bool operator()(const T* bias, T* r) const {
    r[0] = residual_internal::AngleDiff(bias[0] + h_, course_) / s_;
    return true;
  }
  static ceres::CostFunction* Create(double heading_rad, double course_rad, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<FixCourseResidual, 1, 1>(
        new FixCourseResidual(heading_rad, course_rad, sigma_rad));
  }
  double h_, course_, s_;
};

}  // namespace reckon::graph_internal
