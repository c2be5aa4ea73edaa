// Tests for the magnetometer calibration: fields distorted by a known hard and soft iron must come back to a unit
// sphere, and degenerate recordings must give the documented outcome.
#include "core/prep/magcal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/prep/heading.h"

namespace reckon {
namespace {

constexpr double kSphereTolerance = 0.01;          // |H_cal| within 1% of 1, noise-free
constexpr double kNoisySphereTolerance = 0.03;     // the same with 1% sensor noise
constexpr double kBiasRelTolerance = 0.01;         // |B − B_true| / field strength
constexpr double kNoisyBiasRelTolerance = 0.02;
constexpr double kRotationTolerance = 1e-9;
constexpr double kCalibratedHeadingTolerance_rad = 0.5 * kPi / 180.0;
constexpr double kField_uT = 48.0;
constexpr double kBandHeadingTolerance_rad = 1.0 * kPi / 180.0;  // partial coverage: looser than a full sphere

// Deterministic uniform and normal deviates on the raw engine output (the same bytes on every standard library).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  double Normal() { return std::sqrt(-2.0 * std::log(Uniform())) * std::cos(2.0 * kPi * Uniform()); }
  Eigen::Vector3d UnitVector() {
    Eigen::Vector3d v(Normal(), Normal(), Normal());
    return v.normalized();
  }

 private:
  std::mt19937_64 engine_;
};

struct Distortion {
  Eigen::Vector3d hard_iron;
  Eigen::Matrix3d soft_iron;  // symmetric positive definite
};

Distortion TypicalDistortion() {
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return {Eigen::Vector3d(23.0, -41.0, 12.5), rotation * Eigen::Vector3d(1.25, 0.85, 1.05).asDiagonal() *
                                                  rotation.transpose()};
}

Vec3Series Record(const Distortion& d, int n, double noise_uT, std::uint64_t seed) {
  Rng rng(seed);
  Vec3Series s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d raw = d.soft_iron * (kField_uT * rng.UnitVector()) + d.hard_iron +
                                noise_uT * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    s.push_back(0.1 * i, raw.x(), raw.y(), raw.z());
  }
  return s;
}

double MaxSphereError(const MagCalibration& cal, const Distortion& d, std::uint64_t seed) {
  // Fresh, noise-free orientations (not the fit data): the calibration must hold everywhere on the sphere.
  Rng rng(seed);
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d raw = d.soft_iron * (kField_uT * rng.UnitVector()) + d.hard_iron;
    worst = std::max(worst, std::fabs(cal.Apply(raw).norm() - 1.0));
  }
  return worst;
}

TEST(MagCalTest, RecoversHardAndSoftIron) {
  const Distortion d = TypicalDistortion();
  const MagCalibration cal = FitEllipsoid(Record(d, 600, 0.0, 1), MagCalOptions(), "test");
  EXPECT_EQ(cal.method, "ellipsoid");
  EXPECT_EQ(cal.n, 600u);
  EXPECT_LT(MaxSphereError(cal, d, 2), kSphereTolerance);
  EXPECT_LT((cal.bias - d.hard_iron).norm() / kField_uT, kBiasRelTolerance);
  EXPECT_LT(cal.residual_rms, kSphereTolerance);
  // The symmetric M that maps S·sphere to a sphere is unique: M = S⁻¹ / |H|, so M·S·|H| = I.
  EXPECT_LT((cal.matrix * d.soft_iron * kField_uT - Eigen::Matrix3d::Identity()).norm(), kSphereTolerance);
  // E a proper rotation, and M = E·diag(1/r)·Eᵀ.
  EXPECT_LT((cal.axes.transpose() * cal.axes - Eigen::Matrix3d::Identity()).norm(), kRotationTolerance);
  EXPECT_NEAR(cal.axes.determinant(), 1.0, kRotationTolerance);
  EXPECT_LT((cal.axes * cal.radii.cwiseInverse().asDiagonal() * cal.axes.transpose() - cal.matrix).norm(),
            kRotationTolerance);
  // The radii are the soft iron's principal scales times the field strength.
  Eigen::Vector3d expected_radii(0.85, 1.05, 1.25);
  Eigen::Vector3d radii = cal.radii;
  std::sort(radii.data(), radii.data() + 3);
  EXPECT_LT(((radii / kField_uT) - expected_radii).cwiseAbs().maxCoeff(), kSphereTolerance);
}

TEST(MagCalTest, RobustToSensorNoise) {
  const Distortion d = TypicalDistortion();
  const MagCalibration cal = FitEllipsoid(Record(d, 3000, 0.01 * kField_uT, 3), MagCalOptions(), "noisy");
  EXPECT_EQ(cal.method, "ellipsoid");
  EXPECT_LT(MaxSphereError(cal, d, 4), kNoisySphereTolerance);
  EXPECT_LT((cal.bias - d.hard_iron).norm() / kField_uT, kNoisyBiasRelTolerance);
  // The residual reflects the noise (about 1%), not a failed fit.
  EXPECT_GT(cal.residual_rms, 0.005);
  EXPECT_LT(cal.residual_rms, 0.02);
}

TEST(MagCalTest, NonFiniteSamplesAreSkipped) {
  const Distortion d = TypicalDistortion();
  Vec3Series s = Record(d, 300, 0.0, 5);
  s.x[7] = kNaN;
  s.z[100] = std::numeric_limits<double>::infinity();
  const MagCalibration cal = FitEllipsoid(s, MagCalOptions(), "test");
  EXPECT_EQ(cal.n, 298u);
  EXPECT_LT(MaxSphereError(cal, d, 6), kSphereTolerance);
}

TEST(MagCalTest, WornCollarBandGivesGoodHeadings) {
  // A collar worn rather than turned by hand: all headings but pitch and roll within ±30°, 0.5% noise. The fit sees
  // only a band of the ellipsoid; what matters downstream is the tilt-compensated heading of clean readings.
  const Distortion d = TypicalDistortion();
  const double incl = 66.0 * kPi / 180.0, tilt = 30.0 * kPi / 180.0;
  const Eigen::Vector3d field_ned = kField_uT * Eigen::Vector3d(std::cos(incl), 0.0, std::sin(incl));
  Rng rng(11);
  Vec3Series s;
  std::vector<Eigen::Matrix3d> attitudes;
  for (int i = 0; i < 3000; ++i) {
    const double heading = 2.0 * kPi * rng.Uniform();
    const double pitch = tilt * (2.0 * rng.Uniform() - 1.0), roll = tilt * (2.0 * rng.Uniform() - 1.0);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d raw = d.soft_iron * (r.transpose() * field_ned) + d.hard_iron +
                                0.005 * kField_uT * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    s.push_back(i, raw.x(), raw.y(), raw.z());
    attitudes.push_back(r);
  }
  const MagCalibration cal = FitEllipsoid(s, MagCalOptions(), "band");
  EXPECT_EQ(cal.method, "ellipsoid");
  double worst = 0.0;
  for (const Eigen::Matrix3d& r : attitudes) {
    const Eigen::Vector3d clean = d.soft_iron * (r.transpose() * field_ned) + d.hard_iron;
    const double phi = TiltCompensatedHeading(r.transpose() * Eigen::Vector3d(0, 0, -1), cal.Apply(clean));
    worst = std::max(worst, std::fabs(WrapPi(phi - std::atan2(r(1, 0), r(0, 0)))));
  }
  EXPECT_LT(worst, kBandHeadingTolerance_rad);
}

// A level collar turned through all headings: the field traces a ring at constant z (inclination 66°).
Vec3Series Ring(const Eigen::Vector3d& hard_iron, double scale_x, double scale_y, int n) {
  Vec3Series s;
  const double incl = 66.0 * kPi / 180.0;
  for (int i = 0; i < n; ++i) {
    const double heading = 2.0 * kPi * i / n;
    const Eigen::Vector3d body(kField_uT * std::cos(incl) * std::cos(heading),
                               -kField_uT * std::cos(incl) * std::sin(heading), kField_uT * std::sin(incl));
    const Eigen::Vector3d raw(scale_x * body.x(), scale_y * body.y(), body.z());
    s.push_back(i, raw.x() + hard_iron.x(), raw.y() + hard_iron.y(), raw.z() + hard_iron.z());
  }
  return s;
}

TEST(MagCalTest, FlatRingUsesThePlanarFallback) {
  const Eigen::Vector3d hard_iron(15.0, -9.0, 30.0);
  const Vec3Series ring = Ring(hard_iron, 1.2, 0.9, 360);
  const MagCalibration cal = FitEllipsoid(ring, MagCalOptions(), "dog1-t1: mag.csv");
  EXPECT_EQ(cal.method, "planar");
  // In-plane bias recovered; along the normal (z) it is unobservable and documented as 0.
  EXPECT_NEAR(cal.bias.x(), hard_iron.x(), kBiasRelTolerance * kField_uT);
  EXPECT_NEAR(cal.bias.y(), hard_iron.y(), kBiasRelTolerance * kField_uT);
  EXPECT_NEAR(cal.bias.z(), 0.0, kBiasRelTolerance * kField_uT);
  EXPECT_LT(cal.residual_rms, kSphereTolerance);
  // What the fallback is for: a level collar's heading comes out right after it.
  for (std::size_t i = 0; i < ring.size(); i += 17) {
    const Eigen::Vector3d h = cal.Apply(Eigen::Vector3d(ring.x[i], ring.y[i], ring.z[i]));
    const double phi = TiltCompensatedHeading(Eigen::Vector3d(0, 0, -1), h);
    EXPECT_LT(std::fabs(WrapPi(phi - 2.0 * kPi * i / ring.size())), kCalibratedHeadingTolerance_rad) << i;
  }
}

void ExpectCalibrationError(const Vec3Series& s, const MagCalOptions& options, const std::string& needle) {
  try {
    FitEllipsoid(s, options, "dog2-t4: mag_cal.csv");
    FAIL() << "expected InputError (" << needle << ")";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("dog2-t4: mag_cal.csv"), std::string::npos) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_NE(message.find("turn the collar through many orientations"), std::string::npos) << message;
    EXPECT_NE(message.find("[mag] calibration = "), std::string::npos) << message;
  }
}

TEST(MagCalTest, FlatRingWithoutFallbackIsAnError) {
  MagCalOptions options;
  options.planar_fallback = false;
  ExpectCalibrationError(Ring({0, 0, 0}, 1.0, 1.0, 100), options, "do not span three dimensions");
}

TEST(MagCalTest, TooFewSamplesIsAnError) {
  ExpectCalibrationError(Record(TypicalDistortion(), 12, 0.0, 7), MagCalOptions(), "only 12 finite samples");
}

TEST(MagCalTest, ALineIsAnErrorEvenWithTheFallback) {
  Vec3Series s;
  for (int i = 0; i < 50; ++i) s.push_back(i, 1.0 + i, 2.0 + 2 * i, -i);
  ExpectCalibrationError(s, MagCalOptions(), "do not span three dimensions");
  Vec3Series same;
  for (int i = 0; i < 50; ++i) same.push_back(i, 1.0, 2.0, 3.0);
  ExpectCalibrationError(same, MagCalOptions(), "same vector");
}

TEST(MagCalTest, AHyperboloidIsNotAnEllipsoid) {
  // x² + y² − z²/4 = 1: spans 3-D, but the quadric has a negative curvature.
  Rng rng(8);
  Vec3Series s;
  for (int i = 0; i < 400; ++i) {
    const double a = 2.0 * kPi * rng.Uniform(), t = 2.0 * rng.Uniform() - 1.0;
    const double r = std::sqrt(1.0 + t * t);
    s.push_back(i, r * std::cos(a), r * std::sin(a), 2.0 * t);
  }
  ExpectCalibrationError(s, MagCalOptions(), "not an ellipsoid");
}

TEST(MagCalTest, ResidualAndAxisRatioLimitsAreEnforced) {
  const Distortion d = TypicalDistortion();
  MagCalOptions options;
  options.max_residual_rms = 1e-3;
  ExpectCalibrationError(Record(d, 500, 0.02 * kField_uT, 9), options, "max_residual_rms");
  options = MagCalOptions();
  options.max_axis_ratio = 1.2;  // the distortion's ratio is 1.25 / 0.85
  ExpectCalibrationError(Record(d, 500, 0.0, 10), options, "max_axis_ratio");
}

TEST(MagCalTest, OptionsValidation) {
  std::string error;
  EXPECT_TRUE(MagCalOptions().IsValid(&error));
  MagCalOptions o;
  o.min_samples = 5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_samples"), std::string::npos);
  o = MagCalOptions();
  o.min_spread_ratio = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  o = MagCalOptions();
  o.max_axis_ratio = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  o = MagCalOptions();
  o.max_residual_rms = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THROW(FitEllipsoid(Record(TypicalDistortion(), 100, 0.0, 1), o, "x"), InputError);
}

TEST(MagCalTest, DefaultIsIdentity) {
  const MagCalibration none;
  EXPECT_EQ(none.method, "none");
  const Eigen::Vector3d v(3.0, -4.0, 5.0);
  EXPECT_EQ(none.Apply(v), v);
}

}  // namespace
}  // namespace reckon
