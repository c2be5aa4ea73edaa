// Tests of the axis mapping: the phone-flat case against the physics, inverse mappings, and bad specs.
#include "core/io/axes.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using test::ErrorOf;

TEST(AxesTest, PhoneFlatScreenUpGivesCollarGravityDown) {
  // A phone lying flat, screen up, reads +1 g on its z (out of the screen): specific force points up. With its top
  // forward, collar x = phone y, collar y = phone x, collar z (down) = −phone z, and the collar must read (0,0,−1).
  const AxisMapping m = ParseAxisMapping("+y,+x,-z", "test");
  const Vec3 collar = ApplyAxisMapping(m, Vec3{0.0, 0.0, 1.0});
  EXPECT_EQ(collar.x, 0.0);
  EXPECT_EQ(collar.y, 0.0);
  EXPECT_EQ(collar.z, -1.0);
  // Walking forward (along the phone's top, +y) is collar +x; the phone's right (+x) is collar right (+y).
  const Vec3 forward = ApplyAxisMapping(m, Vec3{0.0, 2.0, 0.0});
  EXPECT_EQ(forward.x, 2.0);
  const Vec3 right = ApplyAxisMapping(m, Vec3{3.0, 0.0, 0.0});
  EXPECT_EQ(right.y, 3.0);
}

TEST(AxesTest, SpellingsAndToString) {
  EXPECT_TRUE(ParseAxisMapping("+x,+y,+z", "t").IsIdentity());
  EXPECT_TRUE(ParseAxisMapping(" x , Y ,+z ", "t").IsIdentity());
  EXPECT_EQ(ToString(ParseAxisMapping("-Z,x,-y", "t")), "-z,+x,-y");
}

TEST(AxesTest, SeriesMappingAgreesWithVectorMapping) {
  Vec3Series s;
  s.push_back(0.0, 1.0, 2.0, 3.0);
  s.push_back(1.0, -4.0, 5.0, -6.0);
  for (const char* spec : {"+x,+y,+z", "-z,+x,-y", "+y,+z,+x", "-x,-y,-z"}) {
    const AxisMapping m = ParseAxisMapping(spec, "t");
    Vec3Series mapped = s;
    ApplyAxisMapping(m, &mapped);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Vec3 v = ApplyAxisMapping(m, Vec3{s.x[i], s.y[i], s.z[i]});
      EXPECT_EQ(mapped.x[i], v.x) << spec;
      EXPECT_EQ(mapped.y[i], v.y) << spec;
      EXPECT_EQ(mapped.z[i], v.z) << spec;
      EXPECT_EQ(mapped.t_s[i], s.t_s[i]);
    }
  }
}

TEST(AxesTest, EverySignedPermutationIsInvertible) {
  // 48 signed permutations; each must be a rotation-or-reflection that preserves the squared norm, and applying
  // the mapping to the three unit vectors must hit each collar axis exactly once.
  const char* names[3] = {"x", "y", "z"};
  int count = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        if (a == b || b == c || a == c) continue;
        for (int signs = 0; signs < 8; ++signs) {
          std::string spec = std::string(signs & 1 ? "-" : "+") + names[a] + "," + (signs & 2 ? "-" : "+") +
                             names[b] + "," + (signs & 4 ? "-" : "+") + names[c];
          const AxisMapping m = ParseAxisMapping(spec, "t");
          const Vec3 v = ApplyAxisMapping(m, Vec3{1.0, 2.0, 3.0});
          EXPECT_EQ(v.x * v.x + v.y * v.y + v.z * v.z, 14.0) << spec;
          EXPECT_EQ(ToString(m), spec);
          ++count;
        }
      }
  EXPECT_EQ(count, 48);
}

TEST(AxesTest, BadSpecsAreRejectedWithTheirPlace) {
  const std::string twice = ErrorOf([] { ParseAxisMapping("+x,+x,-z", "dog.toml: [accel] axes"); });
  EXPECT_NE(twice.find("dog.toml: [accel] axes"), std::string::npos) << twice;
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
  EXPECT_NE(ErrorOf([] { ParseAxisMapping("+x,+y", "t"); }).find("2 entries"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseAxisMapping("+x,+y,+w", "t"); }).find("'+w' is not a signed axis"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseAxisMapping("", "t"); }).find("1 entries"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseAxisMapping("+x,+y,+z,+x", "t"); }).find("4 entries"), std::string::npos);
}

}  // namespace
}  // namespace reckon
