// Ellipsoid (and, as a named fallback, in-plane ellipse) fit for magnetometer calibration.
#include "core/prep/magcal.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "core/error.h"

namespace reckon {
namespace {

// The normal equations of the (scaled, centred) design are solved only when their reciprocal condition number
// exceeds this; below it the least-squares solution is dominated by rounding.
constexpr double kMinNormalRcond = 1e-12;

[[noreturn]] void Fail(const std::string& what, const std::string& reason) {
  throw InputError(what + ": magnetometer calibration failed: " + reason +
                   "; turn the collar through many orientations (all headings, nose up and down, both sides) for "
                   "the calibration recording, or set [mag] calibration = \"none\" if the field is already "
                   "calibrated (or \"recording\" with a separate calibration file)");
}

bool Finite(double x, double y, double z) { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

// Sample mean and RMS distance from it, over the finite samples: the fit works in u = (h − mean) / scale.
struct Normalisation {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double scale = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of u
  std::size_t n = 0;
};

Normalisation Normalise(const Vec3Series& raw) {
  Normalisation norm;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    norm.mean += Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i]);
    ++norm.n;
  }
  if (norm.n == 0) return norm;
  norm.mean /= static_cast<double>(norm.n);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    const Eigen::Vector3d d = Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i]) - norm.mean;
    scatter += d * d.transpose();
  }
  scatter /= static_cast<double>(norm.n);
  norm.scale = std::sqrt(scatter.trace());
  if (norm.scale > 0.0) norm.covariance = scatter / (norm.scale * norm.scale);
  return norm;
}

// Centre and shape of the quadric uᵀQu + 2gᵀu = 1: (u − c)ᵀ·A·(u − c) = 1 with A = Q / (1 + cᵀQc).
template <int kDim>
bool QuadricCentreAndShape(const Eigen::Matrix<double, kDim, kDim>& q, const Eigen::Matrix<double, kDim, 1>& g,
                           Eigen::Matrix<double, kDim, 1>* centre, Eigen::Matrix<double, kDim, kDim>* shape) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kDim, kDim>> eig(q);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) return false;
  *centre = -q.ldlt().solve(g);
  const double k = 1.0 + centre->dot(q * *centre);
  if (!(k > 0.0)) return false;
  *shape = q / k;
  return true;
}

// Least-squares solution of the normal equations, or false when they are too ill-conditioned to trust.
template <int kDim>
bool SolveNormal(const Eigen::Matrix<double, kDim, kDim>& ata, const Eigen::Matrix<double, kDim, 1>& atb,
                 Eigen::Matrix<double, kDim, 1>* x) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kDim, kDim>> eig(ata);
  if (eig.info() != Eigen::Success) return false;
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(hi > 0.0) || !(lo > kMinNormalRcond * hi)) return false;
  *x = eig.eigenvectors() * ((eig.eigenvectors().transpose() * atb).cwiseQuotient(eig.eigenvalues()));
  return true;
}

// Fills axes, radii and matrix from the raw-unit shape matrix A (ellipsoid (h − B)ᵀA(h − B) = 1).
void SetShape(const Eigen::Matrix3d& a_raw, MagCalibration* cal) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a_raw);
  Eigen::Matrix3d e = eig.eigenvectors();
  if (e.determinant() < 0.0) e.col(2) = -e.col(2);  // a proper rotation; the column's sign is arbitrary anyway
  cal->axes = e;
  cal->radii = eig.eigenvalues().cwiseSqrt().cwiseInverse();
  cal->matrix = e * cal->radii.cwiseInverse().asDiagonal() * e.transpose();
}

void CheckAxisRatio(const MagCalibration& cal, const MagCalOptions& options, const std::string& what) {
  const double ratio = cal.radii.maxCoeff() / cal.radii.minCoeff();
  if (!(ratio <= options.max_axis_ratio)) {
    std::ostringstream reason;
    reason << "the fitted ellipsoid's axes differ by a factor " << ratio << " (more than max_axis_ratio "
           << options.max_axis_ratio << "): the samples do not outline an ellipsoid";
    Fail(what, reason.str());
  }
}

void CheckResidual(const MagCalibration& cal, const MagCalOptions& options, const std::string& what) {
  if (!(cal.residual_rms <= options.max_residual_rms)) {
    std::ostringstream reason;
    reason << "RMS of |H_cal| - 1 is " << cal.residual_rms << " (more than max_residual_rms "
           << options.max_residual_rms << "): the samples are too noisy or disturbed to outline an ellipsoid";
    Fail(what, reason.str());
  }
}

MagCalibration FitFull(const Vec3Series& raw, const Normalisation& norm, const MagCalOptions& options,
                       const std::string& what) {
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  Matrix9d ata = Matrix9d::Zero();
  Vector9d atb = Vector9d::Zero();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    const Eigen::Vector3d u = (Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i]) - norm.mean) / norm.scale;
    Vector9d row;
    row << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.x() * u.y(), 2 * u.x() * u.z(), 2 * u.y() * u.z(),
        2 * u.x(), 2 * u.y(), 2 * u.z();
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row;
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  Vector9d p;
  if (!SolveNormal<9>(ata, atb, &p)) Fail(what, "the least-squares quadric is ill-conditioned");
  Eigen::Matrix3d q;
  q << p(0), p(3), p(4), p(3), p(1), p(5), p(4), p(5), p(2);
  Eigen::Vector3d centre;
  Eigen::Matrix3d shape;
  if (!QuadricCentreAndShape<3>(q, p.tail<3>(), &centre, &shape)) {
    Fail(what, "the fitted quadric is not an ellipsoid (a non-positive principal curvature)");
  }
  MagCalibration cal;
  cal.method = "ellipsoid";
  cal.n = norm.n;
  cal.bias = norm.mean + norm.scale * centre;
  SetShape(shape / (norm.scale * norm.scale), &cal);
  CheckAxisRatio(cal, options, what);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    const double r = cal.Apply(Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i])).norm() - 1.0;
    sum_sq += r * r;
  }
  cal.residual_rms = std::sqrt(sum_sq / static_cast<double>(norm.n));
  CheckResidual(cal, options, what);
  return cal;
}

// The fallback for a ring: the ellipse in the plane of the two major directions of the samples.
MagCalibration FitPlanar(const Vec3Series& raw, const Normalisation& norm, const Eigen::Matrix3d& directions,
                         const MagCalOptions& options, const std::string& what) {
  // directions: eigenvectors of the covariance, ascending, so column 0 is the plane's normal.
  const Eigen::Vector3d normal = directions.col(0);
  Eigen::Matrix<double, 3, 2> plane;
  plane << directions.col(1), directions.col(2);
  using Vector5d = Eigen::Matrix<double, 5, 1>;
  using Matrix5d = Eigen::Matrix<double, 5, 5>;
  Matrix5d ata = Matrix5d::Zero();
  Vector5d atb = Vector5d::Zero();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    const Eigen::Vector2d w =
        plane.transpose() * ((Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i]) - norm.mean) / norm.scale);
    Vector5d row;
    row << w.x() * w.x(), w.y() * w.y(), 2 * w.x() * w.y(), 2 * w.x(), 2 * w.y();
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row;
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  Vector5d p;
  if (!SolveNormal<5>(ata, atb, &p)) Fail(what, "the samples span only a plane and its ellipse is ill-conditioned");
  Eigen::Matrix2d q;
  q << p(0), p(2), p(2), p(1);
  Eigen::Vector2d centre;
  Eigen::Matrix2d shape;
  if (!QuadricCentreAndShape<2>(q, p.tail<2>(), &centre, &shape)) {
    Fail(what, "the samples span only a plane and do not outline an ellipse in it");
  }
  const Eigen::Vector3d ring_centre = norm.mean + norm.scale * (plane * centre);
  MagCalibration cal;
  cal.method = "planar";
  cal.n = norm.n;
  cal.bias = ring_centre - normal * normal.dot(ring_centre);  // the normal component is unobservable: assume 0
  const Eigen::Matrix2d shape_raw = shape / (norm.scale * norm.scale);
  const Eigen::Vector2d in_plane_eigen = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(shape_raw).eigenvalues();
  const double normal_eigen = std::sqrt(in_plane_eigen(0) * in_plane_eigen(1));
  const Eigen::Matrix3d a_raw =
      plane * shape_raw * plane.transpose() + normal_eigen * normal * normal.transpose();
  SetShape(a_raw, &cal);
  CheckAxisRatio(cal, options, what);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!Finite(raw.x[i], raw.y[i], raw.z[i])) continue;
    const Eigen::Vector3d h = cal.Apply(Eigen::Vector3d(raw.x[i], raw.y[i], raw.z[i]));
    const double r = (h - normal * normal.dot(h)).norm() - 1.0;
    sum_sq += r * r;
  }
  cal.residual_rms = std::sqrt(sum_sq / static_cast<double>(norm.n));
  CheckResidual(cal, options, what);
  return cal;
}

}  // namespace

bool MagCalOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (min_samples < 10) return fail("min_samples must be at least 10 (the quadric has 9 parameters)");
  if (!(min_spread_ratio > 0.0 && min_spread_ratio < 1.0)) return fail("min_spread_ratio must be in (0, 1)");
  if (!(max_axis_ratio > 1.0)) return fail("max_axis_ratio must be > 1");
  if (!(max_residual_rms > 0.0)) return fail("max_residual_rms must be > 0");
  return true;
}

MagCalibration FitEllipsoid(const Vec3Series& raw, const MagCalOptions& options, const std::string& what) {
  std::string invalid;
  if (!options.IsValid(&invalid)) throw InputError(what + ": magnetometer calibration options: " + invalid);
  const Normalisation norm = Normalise(raw);
  if (norm.n < options.min_samples) {
    std::ostringstream reason;
    reason << "only " << norm.n << " finite samples (at least " << options.min_samples << " needed)";
    Fail(what, reason.str());
  }
  if (!(norm.scale > 0.0)) Fail(what, "all samples are the same vector");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(norm.covariance);
  const Eigen::Vector3d ev = spread.eigenvalues();  // ascending
  if (ev(0) >= options.min_spread_ratio * ev(2)) return FitFull(raw, norm, options, what);
  if (options.planar_fallback && ev(1) >= options.min_spread_ratio * ev(2)) {
    return FitPlanar(raw, norm, spread.eigenvectors(), options, what);
  }
  std::ostringstream reason;
  reason << "the samples do not span three dimensions (spread ratio " << ev(0) / ev(2) << " < min_spread_ratio "
         << options.min_spread_ratio << (options.planar_fallback ? ", nor a plane" : "") << ")";
  Fail(what, reason.str());
}

}  // namespace reckon
