// Tests for the tilt-compensated heading: sensor readings are synthesised independently from a known attitude
// (Eigen AngleAxis, NED world, FRD collar) and the heading must come back.
#include "core/prep/heading.h"

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/types.h"

namespace reckon {
namespace {

constexpr double kDegree = kPi / 180.0;
constexpr double kTiltHeadingTolerance_rad = 0.1 * kDegree;
constexpr double kAtan2AgreementTolerance_rad = 1e-12;
constexpr double kInclination_rad = 66.0 * kDegree;  // UK-like field, steep enough to punish a bad tilt correction

// Collar-to-NED rotation for heading ψ, pitch θ, roll φ (aerospace z-y-x order).
Eigen::Matrix3d Attitude(double heading, double pitch, double roll) {
  return (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

struct Reading {
  Eigen::Vector3d acc_g;
  Eigen::Vector3d field;
};

// At rest the accelerometer reads the specific force: the reaction to gravity, −g·down = (0, 0, −1) g in NED.
Reading Sense(const Eigen::Matrix3d& collar_to_ned, double field_strength = 48.0) {
  const Eigen::Vector3d field_ned(std::cos(kInclination_rad), 0.0, std::sin(kInclination_rad));
  return {collar_to_ned.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0),
          collar_to_ned.transpose() * (field_strength * field_ned)};
}

double AngleDiff(double a, double b) { return std::fabs(WrapPi(a - b)); }

TEST(HeadingTest, RecoversHeadingInAllQuadrantsUnderTilt) {
  for (double heading_deg = 0.0; heading_deg < 360.0; heading_deg += 7.5) {
    for (double pitch_deg : {-60.0, -35.0, 0.0, 20.0, 60.0}) {
      for (double roll_deg : {-60.0, -10.0, 0.0, 45.0, 60.0}) {
        const Reading r = Sense(Attitude(heading_deg * kDegree, pitch_deg * kDegree, roll_deg * kDegree));
        const double phi = TiltCompensatedHeading(r.acc_g, r.field);
        ASSERT_TRUE(std::isfinite(phi));
        EXPECT_GE(phi, 0.0);
        EXPECT_LT(phi, 2.0 * kPi);
        EXPECT_LT(AngleDiff(phi, heading_deg * kDegree), kTiltHeadingTolerance_rad)
            << "heading " << heading_deg << " pitch " << pitch_deg << " roll " << roll_deg;
      }
    }
  }
}

TEST(HeadingTest, AgreesWithAtan2OfTheLevelledField) {
  // Second oracle: level the field with the true attitude's heading-free part and take atan2(−Hy, Hx).
  std::mt19937_64 rng(20260412);
  const auto uniform = [&rng](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 2000; ++i) {
    const double heading = uniform(0.0, 2.0 * kPi);
    const double pitch = uniform(-60.0, 60.0) * kDegree;
    const double roll = uniform(-60.0, 60.0) * kDegree;
    const Reading r = Sense(Attitude(heading, pitch, roll), uniform(0.2, 600.0));
    const Eigen::Matrix3d level = Attitude(0.0, pitch, roll);  // collar -> level frame
    const Eigen::Vector3d h = level * r.field;
    const double oracle = WrapTwoPi(std::atan2(-h.y(), h.x()));
    EXPECT_LT(AngleDiff(TiltCompensatedHeading(r.acc_g, r.field), oracle), kAtan2AgreementTolerance_rad);
    // Scaling the acceleration (dynamic windows, m/s² slips) changes nothing: only its direction is used.
    EXPECT_LT(AngleDiff(TiltCompensatedHeading(2.5 * r.acc_g, r.field), oracle), kAtan2AgreementTolerance_rad);
  }
}

TEST(HeadingTest, CardinalDirectionsIncludingHxZero) {
  // Level collar, horizontal field components set directly: H = (Hx, Hy, Hz) with heading = atan2(−Hy, Hx).
  const Eigen::Vector3d level_acc(0.0, 0.0, -1.0);
  EXPECT_NEAR(TiltCompensatedHeading(level_acc, {1.0, 0.0, 2.0}), 0.0, kAtan2AgreementTolerance_rad);
  EXPECT_NEAR(TiltCompensatedHeading(level_acc, {0.0, -1.0, 2.0}), 0.5 * kPi, kAtan2AgreementTolerance_rad);
  EXPECT_NEAR(TiltCompensatedHeading(level_acc, {-1.0, 0.0, 2.0}), kPi, kAtan2AgreementTolerance_rad);
  EXPECT_NEAR(TiltCompensatedHeading(level_acc, {0.0, 1.0, 2.0}), 1.5 * kPi, kAtan2AgreementTolerance_rad);
  EXPECT_NEAR(TiltCompensatedHeading(level_acc, {-0.0, -1.0, 2.0}), 0.5 * kPi, kAtan2AgreementTolerance_rad);
  // Just west of north: must stay below 2π, not wrap to 2π itself.
  const double phi = TiltCompensatedHeading(level_acc, {1.0, 1e-18, 2.0});
  EXPECT_GE(phi, 0.0);
  EXPECT_LT(phi, 2.0 * kPi);
  EXPECT_FALSE(std::signbit(TiltCompensatedHeading(level_acc, {1.0, 0.0, 2.0})));
}

TEST(HeadingTest, UndefinedCasesAreNaN) {
  const Eigen::Vector3d field(0.4, 0.1, 0.9);
  EXPECT_TRUE(std::isnan(TiltCompensatedHeading({0.0, 0.0, 0.0}, field)));
  EXPECT_TRUE(std::isnan(TiltCompensatedHeading({-1.0, 0.0, 0.0}, field)));  // x axis vertical
  EXPECT_TRUE(std::isnan(TiltCompensatedHeading({0.0, 0.0, -1.0}, {0.0, 0.0, 1.0})));  // field vertical
  EXPECT_TRUE(std::isnan(TiltCompensatedHeading({kNaN, 0.0, -1.0}, field)));
  EXPECT_TRUE(std::isnan(TiltCompensatedHeading({0.0, 0.0, -1.0}, {kNaN, 0.0, 1.0})));
}

}  // namespace
}  // namespace reckon
