// The smoother's residuals as Ceres cost functors. Each is whitened (divided by its 1-σ, or multiplied by the square
// root of its information matrix) so that the cost is ½·Σ r². Positions are metres east/north, the bias radians
// (true course = magnetic heading + bias), the speed gradient enters as log m so that m = exp(log m) > 0 and the
// mirror solution (m < 0 with the heading turned by π) is outside the parameter space. Each functor's Cost is its
// cost function: Create makes one on its own, CostArena::Make one of a problem's many.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>

#include "core/types.h"
#include "graph/internal/cost_arena.h"
#include "graph/internal/rotation.h"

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
/// forward, keeps W constant in b. R(b) turns a heading clockwise by b: R(b)·u(φ) = u(φ + b) (graph/internal/
/// rotation.h).
class OdometryResidual {
 public:
  using Cost = InlineAutoDiffCost<OdometryResidual, 2, 2, 2, 1, 1, 1>;
  /// vedba_sum: A = Σ VeDBA·τ·u(φ) (g·s); time_sum: B = Σ τ·u(φ) (s); whitening: W with Wᵀ·W = Q⁻¹ (1/m).
  OdometryResidual(const Eigen::Vector2d& vedba_sum, const Eigen::Vector2d& time_sum, const Eigen::Matrix2d& whitening)
      : vedba_sum_(vedba_sum), time_sum_(time_sum), whitening_(whitening) {}

  template <typename T>
  bool operator()(const T* p0, const T* p1, const T* bias, const T* log_m, const T* c, T* r) const {
    using std::exp;
    const T dx = p1[0] - p0[0], dy = p1[1] - p0[1];
    // R(−b) = R(b)ᵀ = [[cos b, −sin b], [sin b, cos b]] on (east, north).
    const Eigen::Matrix<T, 2, 2> back = Rotation(bias[0]).transpose();
    const T yx = back(0, 0) * dx + back(0, 1) * dy;
    const T yy = back(1, 0) * dx + back(1, 1) * dy;
    const T m = exp(log_m[0]);
    const T ex = yx - (m * vedba_sum_.x() + c[0] * time_sum_.x());
    const T ey = yy - (m * vedba_sum_.y() + c[0] * time_sum_.y());
    r[0] = whitening_(0, 0) * ex + whitening_(0, 1) * ey;
    r[1] = whitening_(1, 0) * ex + whitening_(1, 1) * ey;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& vedba_sum, const Eigen::Vector2d& time_sum,
                                     const Eigen::Matrix2d& whitening) {
    return new Cost(OdometryResidual(vedba_sum, time_sum, whitening));
  }

 private:
  const Eigen::Vector2d vedba_sum_;
  const Eigen::Vector2d time_sum_;
  const Eigen::Matrix2d whitening_;
};

/// A GPS fix: position east, north (metres) and the per-axis 1-σ it is weighted with (metres).
struct FixPoint {
  double east_m = 0.0;
  double north_m = 0.0;
  double sigma_m = 1.0;
};

/// A GPS fix on its node: r = (p − f)/σ per axis (σ = h_acc, floored).
class FixPositionResidual {
 public:
  using Cost = InlineAutoDiffCost<FixPositionResidual, 2, 2>;
  FixPositionResidual(double east_m, double north_m, double sigma_m)
      : east_m_(east_m), north_m_(north_m), sigma_m_(sigma_m) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = (p[0] - east_m_) / sigma_m_;
    r[1] = (p[1] - north_m_) / sigma_m_;
    return true;
  }
  static ceres::CostFunction* Create(double east_m, double north_m, double sigma_m) {
    return new Cost(FixPositionResidual(east_m, north_m, sigma_m));
  }

 private:
  const double east_m_, north_m_, sigma_m_;
};

/// A fix whose error is correlated with the previous fix's (first-order Gauss–Markov, correlation ρ over the gap):
/// the Prais–Winsten whitening of the pair, r = ((p − f)/σ − ρ·(p₀ − f₀)/σ₀)/sqrt(1 − ρ²) per axis, on the previous
/// fix's node p₀ and this fix's node p. With ρ = 0 it is FixPositionResidual. The first fix of a correlated run keeps
/// FixPositionResidual, so that the whole run has the likelihood of a stationary AR(1) error with per-fix σ.
class CorrelatedFixResidual {
 public:
  using Cost = InlineAutoDiffCost<CorrelatedFixResidual, 2, 2, 2>;
  CorrelatedFixResidual(const FixPoint& previous, const FixPoint& fix, double rho)
      : previous_(previous), fix_(fix), rho_(rho), pair_scale_(1.0 / std::sqrt(1.0 - rho * rho)) {}
  template <typename T>
  bool operator()(const T* p0, const T* p, T* r) const {
    r[0] = ((p[0] - fix_.east_m) / fix_.sigma_m - rho_ * (p0[0] - previous_.east_m) / previous_.sigma_m) * pair_scale_;
    r[1] =
        ((p[1] - fix_.north_m) / fix_.sigma_m - rho_ * (p0[1] - previous_.north_m) / previous_.sigma_m) * pair_scale_;
    return true;
  }
  static ceres::CostFunction* Create(const FixPoint& previous, const FixPoint& fix, double rho) {
    return new Cost(CorrelatedFixResidual(previous, fix, rho));
  }

 private:
  const FixPoint previous_;   ///< The previous fix (node p₀).
  const FixPoint fix_;        ///< This fix (node p).
  const double rho_;          ///< Error correlation with the previous fix, in [0, 1).
  const double pair_scale_;   ///< 1/sqrt(1 − ρ²).
};

/// Random walk of the heading bias between consecutive fixes: r = (b1 − b0)/(σ_rw·sqrt(Δt)).
class BiasWalkResidual {
 public:
  using Cost = InlineAutoDiffCost<BiasWalkResidual, 1, 1, 1>;
  /// sigma_rad: the 1-σ of the bias change over the gap, σ_rw·sqrt(Δt).
  explicit BiasWalkResidual(double sigma_rad) : sigma_rad_(sigma_rad) {}
  template <typename T>
  bool operator()(const T* b0, const T* b1, T* r) const {
    r[0] = (b1[0] - b0[0]) / sigma_rad_;
    return true;
  }
  static ceres::CostFunction* Create(double sigma_rad) {
    return new Cost(BiasWalkResidual(sigma_rad));
  }

 private:
  const double sigma_rad_;
};

/// A Gaussian prior on one scalar: r = (x − μ)/σ, the difference wrapped to (−π, π] when the scalar is an angle.
class ScalarPriorResidual {
 public:
  using Cost = InlineAutoDiffCost<ScalarPriorResidual, 1, 1>;
  ScalarPriorResidual(double mean, double sigma, bool angle) : mean_(mean), sigma_(sigma), is_angle_(angle) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (is_angle_ ? residual_internal::AngleDiff(x[0], mean_) : x[0] - mean_) / sigma_;
    return true;
  }
  static ceres::CostFunction* Create(double mean, double sigma, bool angle) {
    return new Cost(ScalarPriorResidual(mean, sigma, angle));
  }

 private:
  const double mean_, sigma_;  ///< In the scalar's unit (radians for an angle).
  const bool is_angle_;
};

/// A one-sided prior: the speed at the median moving VeDBA is not negative, r = min(0, m·VeDBA + c)/σ. It closes
/// the mirror reached through c: when VeDBA hardly varies, c·B carries the motion and (c < 0, b) fits as well as
/// (−c, b + π). The cost r² is continuously differentiable.
class PositiveSpeedResidual {
 public:
  using Cost = InlineAutoDiffCost<PositiveSpeedResidual, 1, 1, 1>;
  PositiveSpeedResidual(double vedba_g, double sigma_mps) : vedba_g_(vedba_g), sigma_mps_(sigma_mps) {}
  template <typename T>
  bool operator()(const T* log_m, const T* c, T* r) const {
    using std::exp;
    const T speed = exp(log_m[0]) * vedba_g_ + c[0];
    r[0] = speed < T(0.0) ? speed / sigma_mps_ : T(0.0);
    return true;
  }
  static ceres::CostFunction* Create(double vedba_g, double sigma_mps) {
    return new Cost(PositiveSpeedResidual(vedba_g, sigma_mps));
  }

 private:
  const double vedba_g_, sigma_mps_;
};

/// The module's speed at a fix against the speed model on the epoch that contains it:
/// r = (m·VeDBA + c − s_gps)/σ.
class FixSpeedResidual {
 public:
  using Cost = InlineAutoDiffCost<FixSpeedResidual, 1, 1, 1>;
  FixSpeedResidual(double vedba_g, double speed_mps, double sigma_mps)
      : vedba_g_(vedba_g), speed_mps_(speed_mps), sigma_mps_(sigma_mps) {}
  template <typename T>
  bool operator()(const T* log_m, const T* c, T* r) const {
    using std::exp;
    r[0] = (exp(log_m[0]) * vedba_g_ + c[0] - speed_mps_) / sigma_mps_;
    return true;
  }
  static ceres::CostFunction* Create(double vedba_g, double speed_mps, double sigma_mps) {
    return new Cost(FixSpeedResidual(vedba_g, speed_mps, sigma_mps));
  }

 private:
  const double vedba_g_, speed_mps_, sigma_mps_;
};

/// The module's course at a fix against the epoch's magnetic heading plus the bias: r = wrap(φ + b − course)/σ.
class FixCourseResidual {
 public:
  using Cost = InlineAutoDiffCost<FixCourseResidual, 1, 1>;
  FixCourseResidual(double heading_rad, double course_rad, double sigma_rad)
      : heading_rad_(heading_rad), course_rad_(course_rad), sigma_rad_(sigma_rad) {}
  template <typename T>
  bool operator()(const T* bias, T* r) const {
    r[0] = residual_internal::AngleDiff(bias[0] + heading_rad_, course_rad_) / sigma_rad_;
    return true;
  }
  static ceres::CostFunction* Create(double heading_rad, double course_rad, double sigma_rad) {
    return new Cost(FixCourseResidual(heading_rad, course_rad, sigma_rad));
  }

 private:
  const double heading_rad_, course_rad_, sigma_rad_;
};

}  // namespace reckon::graph_internal
