// ParseChoice: the word of a choice is written once, in its ToString, and parsed back from it.
#include "core/choice.h"

#include <gtest/gtest.h>

#include <string>

namespace reckon {
namespace {

enum class Colour { kRed, kGreen };
std::string ToString(Colour c) { return c == Colour::kRed ? "red" : "green"; }

TEST(ParseChoice, FindsTheMemberNamedAndLeavesTheValueAloneOtherwise) {
  Colour c = Colour::kRed;
  EXPECT_TRUE(ParseChoice("green", {Colour::kRed, Colour::kGreen}, &c));
  EXPECT_EQ(c, Colour::kGreen);
  EXPECT_FALSE(ParseChoice("blue", {Colour::kRed, Colour::kGreen}, &c));
  EXPECT_FALSE(ParseChoice("green", {Colour::kRed}, &c));  // Only the members listed are candidates.
  EXPECT_EQ(c, Colour::kGreen);
}

}  // namespace
}  // namespace reckon
