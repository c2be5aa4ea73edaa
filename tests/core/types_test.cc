// The stored precision of an epoch (core/types.h): a heading kept in [0, 2π) as a float, and the on-collar means as
// the floats nearest the doubles read.
#include "core/types.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace reckon {
namespace {

TEST(StoredHeading, IsTheNearestFloatInsideZeroToTwoPi) {
  // Every float of a heading is within half a float's step (2^-24 of it) of the double.
  for (double h = 0.0; h < 2.0 * kPi; h += 0.001) {
    const float f = StoredHeading(h);
    EXPECT_GE(f, 0.0F) << h;
    EXPECT_LT(static_cast<double>(f), 2.0 * kPi) << h;
    EXPECT_LE(std::fabs(static_cast<double>(f) - h), h * 0x1p-24) << h;
  }
  EXPECT_EQ(StoredHeading(0.0), 0.0F);
  EXPECT_TRUE(std::isnan(StoredHeading(kNaN)));
}

TEST(StoredHeading, AHeadingJustBelowTwoPiIsStoredAsNorth) {
  // The float nearest 2π is above it: a heading that rounds to it is 0, the same direction, not 2π + 1.7e-7.
  const double just_below = std::nextafter(2.0 * kPi, 0.0);
  ASSERT_GE(static_cast<double>(static_cast<float>(just_below)), 2.0 * kPi);
  EXPECT_EQ(StoredHeading(just_below), 0.0F);
  // The largest float below 2π stays as it is.
  const float largest = std::nextafter(static_cast<float>(2.0 * kPi), 0.0F);
  ASSERT_LT(static_cast<double>(largest), 2.0 * kPi);
  EXPECT_EQ(StoredHeading(largest), largest);
}

TEST(StoredVec3, IsTheNearestFloatOfEachComponent) {
  const Vec3f v = StoredVec3(0.1, -48123.456, 1e-30);
  EXPECT_EQ(v.x, static_cast<float>(0.1));
  EXPECT_EQ(v.y, static_cast<float>(-48123.456));
  EXPECT_EQ(v.z, static_cast<float>(1e-30));
}

}  // namespace
}  // namespace reckon
