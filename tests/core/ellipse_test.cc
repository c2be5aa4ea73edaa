// The 1-σ ellipse of a 2×2 covariance (core/ellipse.h) against Eigen's symmetric eigen-solver, an independent
// decomposition: the axes are the square roots of the eigenvalues, the azimuth the major eigenvector's direction,
// major² + minor² the trace (sigma_m²), and the ellipse gives the covariance back.
#include "core/ellipse.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace reckon {
namespace {

// The shape is stored in floats (core/types.h, EllipseShape): 2^-24 relative, so axes agree to a few 1e-7 of the
// largest axis and the azimuth to 1e-5 degrees. Named with margin over those.
constexpr double kEllipseAxisTolerance = 1e-6;   // Relative to sigma_m.
constexpr double kEllipseAngleTolerance_deg = 1e-4;
constexpr double kEllipseTraceTolerance = 1e-6;  // |major² + minor² − sigma_m²| / sigma_m².

// Angular distance between two axis directions (mod 180°), degrees.
double AxisAngleDifference_deg(double a_deg, double b_deg) {
  const double d = std::fmod(std::fabs(a_deg - b_deg), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(Ellipse, MatchesEigenDecompositionOfRandomCovariances) {
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> log_axis(-2.0, 3.0), angle(0.0, kPi);
  for (int trial = 0; trial < 2000; ++trial) {
    // A covariance from random axes and direction, in metres² spanning 1e-4 to 1e6.
    const double s1 = std::pow(10.0, log_axis(rng)), s2 = std::pow(10.0, log_axis(rng)), phi = angle(rng);
    Eigen::Matrix2d rot;
    rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    const Eigen::Matrix2d cov = rot * Eigen::Vector2d(s1 * s1, s2 * s2).asDiagonal() * rot.transpose();
    const HorizontalCovariance c{cov(0, 0), cov(0, 1), cov(1, 1)};
    const double sigma_m = std::sqrt(cov.trace());
    const ErrorEllipse e = EllipseOf(sigma_m, ShapeOfCovariance(c));

    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const double major = std::sqrt(eig.eigenvalues()(1)), minor = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
    const Eigen::Vector2d u = eig.eigenvectors().col(1);  // (east, north) of the major axis.
    const double azimuth_deg = std::atan2(u.x(), u.y()) * 180.0 / kPi;
    EXPECT_NEAR(e.major_m, major, kEllipseAxisTolerance * sigma_m) << trial;
    EXPECT_NEAR(e.minor_m, minor, kEllipseAxisTolerance * sigma_m) << trial;
    EXPECT_NEAR((e.major_m * e.major_m + e.minor_m * e.minor_m) / (sigma_m * sigma_m), 1.0, kEllipseTraceTolerance);
    EXPECT_GE(e.azimuth_deg, 0.0);
    EXPECT_LT(e.azimuth_deg, 180.0);
    if (major - minor > 1e-3 * major) {  // A nearly round ellipse has no direction to compare.
      EXPECT_LT(AxisAngleDifference_deg(e.azimuth_deg, azimuth_deg), kEllipseAngleTolerance_deg) << trial;
    }
    // And back: the ellipse reproduces the covariance.
    const HorizontalCovariance back = CovarianceOf(e);
    const double scale = sigma_m * sigma_m;
    EXPECT_NEAR(back.east_m2, c.east_m2, kEllipseAxisTolerance * scale) << trial;
    EXPECT_NEAR(back.east_north_m2, c.east_north_m2, kEllipseAxisTolerance * scale) << trial;
    EXPECT_NEAR(back.north_m2, c.north_m2, kEllipseAxisTolerance * scale) << trial;
  }
}

TEST(Ellipse, AzimuthIsClockwiseFromNorth) {
  // Longer east-west: the major axis points east (90°); longer north-south: north (0°); east and north errors
  // positively correlated: north-east (45°); negatively: north-west (135°).
  EXPECT_NEAR(ShapeOfCovariance({9.0, 0.0, 1.0}).azimuth_deg, 90.0, kEllipseAngleTolerance_deg);
  EXPECT_NEAR(ShapeOfCovariance({1.0, 0.0, 9.0}).azimuth_deg, 0.0, kEllipseAngleTolerance_deg);
  EXPECT_NEAR(ShapeOfCovariance({5.0, 4.0, 5.0}).azimuth_deg, 45.0, kEllipseAngleTolerance_deg);
  EXPECT_NEAR(ShapeOfCovariance({5.0, -4.0, 5.0}).azimuth_deg, 135.0, kEllipseAngleTolerance_deg);
  const ErrorEllipse e = EllipseOf(std::sqrt(10.0), ShapeOfCovariance({9.0, 0.0, 1.0}));
  EXPECT_NEAR(e.major_m, 3.0, kEllipseAxisTolerance);
  EXPECT_NEAR(e.minor_m, 1.0, kEllipseAxisTolerance);
}

TEST(Ellipse, UnknownWhereTheTrackHasNone) {
  Track track;
  track.points = {TrackPoint{0.0, 1.0, 2.0, 3.0}};
  EXPECT_TRUE(std::isnan(PointEllipse(track, 0).major_m));  // No ellipses: a method without one.
  track.ellipses = {ShapeOfCovariance({4.0, 0.0, 5.0})};
  EXPECT_NEAR(PointEllipse(track, 0).minor_m, 2.0, kEllipseAxisTolerance);
  EXPECT_TRUE(std::isnan(EllipseOf(kNaN, ShapeOfCovariance({4.0, 0.0, 5.0})).minor_m));
  EXPECT_TRUE(std::isnan(ShapeOfCovariance({kNaN, 0.0, 1.0}).minor_m));
}

}  // namespace
}  // namespace reckon
