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

// The search from `first` (DCDR's, which gives the points before it back to the system) must be the whole search
// wherever points[first] is before t: the full-range result is the oracle, at every point's time, between points,
// on repeated times, and past both ends.
TEST(InterpolateTrack, FromAPointBeforeTheTimeIsTheWholeSearch) {
  std::vector<TrackPoint> pts;
  for (int i = 0; i < 40; ++i) pts.push_back(Pt(2.0 * i - (i % 7 == 3 ? 2.0 : 0.0), 0.3 * i * i, -1.7 * i));
  for (double t = -3.0; t <= 82.0; t += 0.25) {
    const TrackPoint whole = InterpolateTrack(pts, t);
    for (std::size_t first = 0; first < pts.size(); ++first) {
      if (first > 0 && !(pts[first].t_s < t)) break;
      const TrackPoint from = InterpolateTrack(pts, t, first);
      ASSERT_EQ(from.east_m, whole.east_m) << "t " << t << ", first " << first;
      ASSERT_EQ(from.north_m, whole.north_m) << "t " << t << ", first " << first;
    }
  }
  EXPECT_EQ(InterpolateTrack(pts, 1e9, 99).east_m, pts.back().east_m);  // `first` past the end is held at it.
}

}  // namespace
}  // namespace reckon
