// The one 2-D rotation of the smoother, for doubles and for Ceres' Jets alike.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace reckon::graph_internal {

/// R(b): turns a heading clockwise by b radians, R(b)·u(φ) = u(φ + b) with u(φ) = (sin φ, cos φ) (east, north):
/// R(b) = [[cos b, sin b], [−sin b, cos b]] on (east, north). Its transpose R(b)ᵀ = R(−b) turns an observed
/// displacement back into the magnetic frame. T is double, or a ceres::Jet inside a residual.
template <typename T>
Eigen::Matrix<T, 2, 2> Rotation(const T& b) {
  using std::cos;
  using std::sin;
  const T cb = cos(b), sb = sin(b);
  Eigen::Matrix<T, 2, 2> r;
  r << cb, sb, -sb, cb;
  return r;
}

}  // namespace reckon::graph_internal
