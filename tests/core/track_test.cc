// Track interpolation, the one way every method and the evaluator read a track between its points.
#include "core/track.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kTolerance_m = 1e-9;

TrackPoint Pt(double t, double x, double y) { return TrackPoint{t, x, y, kNaN}; }

TEST(InterpolateTrack, LinearInTimeAndHeldOutside) {
  const std::vector<TrackPoint> pts = {Pt(0.0, 0.0, 0.0), Pt(4.0, 8.0, -4.0), Pt(6.0, 8.0, 0.0)};
  const TrackPoint a = InterpolateTrack(pts, 1.0);
  EXPECT_NEAR(a.east_m, 2.0, kTolerance_m);
  EXPECT_NEAR(a.north_m, -1.0, kTolerance_m);
  const TrackPoint b = InterpolateTrack(pts, 5.5);
  EXPECT_NEAR(b.east_m, 8.0, kTolerance_m);
  EXPECT_NEAR(b.north_m, -1.0, kTolerance_m);
  EXPECT_EQ(InterpolateTrack(pts, -3.0).east_m, 0.0);
  EXPECT_EQ(InterpolateTrack(pts, 99.0).north_m, 0.0);
  EXPECT_THROW(InterpolateTrack({}, 0.0), InputError);
}

}  // namespace
}  // namespace reckon
