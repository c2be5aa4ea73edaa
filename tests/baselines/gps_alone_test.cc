// Tests for GPS alone: the fixes become the track, and bad fix lists are refused with a clear message.
#include "baselines/gps_alone.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "eval/evaluator.h"
#include "test_paths.h"

namespace reckon {
namespace {

using testing::FixAt;

TEST(GpsAlone, TrackPointsAreTheFixes) {
  std::vector<LocalFix> fixes = {FixAt(10.0, 1.0, 2.0), FixAt(20.0, 5.0, -3.0), FixAt(35.0, 0.5, 0.25)};
  fixes[1].h_acc_m = 4.5;
  const Track t = GpsAlone(fixes);
  EXPECT_EQ(t.method, "gps");
  ASSERT_EQ(t.points.size(), fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_EQ(t.points[i].t_s, fixes[i].t_s);
    EXPECT_EQ(t.points[i].east_m, fixes[i].east_m);
    EXPECT_EQ(t.points[i].north_m, fixes[i].north_m);
  }
  EXPECT_EQ(t.points[1].sigma_m, 4.5);
}

TEST(GpsAlone, InterpolationIsTheStraightLineBetweenFixes) {
  constexpr double kTolerance_m = 1e-12;
  const Track t = GpsAlone({FixAt(0.0, 0.0, 0.0), FixAt(10.0, 10.0, 20.0)});
  // A quarter of the way in time is a quarter of the way along the line.
  const TrackPoint p = InterpolateTrack(t.points, 2.5);
  EXPECT_NEAR(p.east_m, 2.5, kTolerance_m);
  EXPECT_NEAR(p.north_m, 5.0, kTolerance_m);
}

TEST(GpsAlone, NoFixesGiveAnEmptyTrack) { EXPECT_TRUE(GpsAlone({}).points.empty()); }

TEST(GpsAlone, RefusesFixesOutOfOrder) {
  try {
    GpsAlone({FixAt(10.0, 0.0, 0.0), FixAt(10.0, 1.0, 1.0)});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fix 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("increasing time order"), std::string::npos) << e.what();
  }
}

TEST(GpsAlone, RefusesNonFiniteFix) {
  EXPECT_THROW(GpsAlone({FixAt(10.0, kNaN, 0.0)}), InputError);
  EXPECT_THROW(GpsAlone({FixAt(kNaN, 0.0, 0.0)}), InputError);
}

}  // namespace
}  // namespace reckon
