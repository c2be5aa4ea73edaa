// The map of `reckon run`: how a long series is thinned, and the DR line made thinned without the whole DR track.
#include "eval/run_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "baselines/dead_reckoning.h"

namespace reckon {
namespace {

// Epochs of 2 s walking a slow curve, with a gap and an epoch without heading every so often: DR's extra points
// (a gap's two ends) and held positions are in the series as in a real deployment.
std::vector<Epoch> CurvingWalk(std::size_t n) {
  std::vector<Epoch> epochs;
  double t = 1.7e9;
  for (std::size_t i = 0; i < n; ++i) {
    Epoch e;
    e.t_s = t;
    e.dt_s = 2.0;
    e.vedba_g = 0.2 + 0.1 * std::sin(0.01 * static_cast<double>(i));
    e.heading_rad = std::fmod(0.001 * static_cast<double>(i), 2.0 * kPi);
    if (i % 997 == 500) e.heading_rad = kNaN;
    epochs.push_back(e);
    t += i % 1009 == 700 ? 30.0 : 2.0;  // A 28 s gap now and then.
  }
  return epochs;
}

TEST(RunFigure, ASeriesThatFitsIsDrawnWhole) {
  std::vector<TrackPoint> points(kMaxFigurePoints);
  for (std::size_t i = 0; i < points.size(); ++i) points[i].t_s = static_cast<double>(i);
  const std::vector<TrackPoint> drawn = ThinnedForFigure(points);
  ASSERT_EQ(drawn.size(), points.size());
  EXPECT_EQ(drawn.back().t_s, points.back().t_s);
}

TEST(RunFigure, ALongSeriesKeepsEveryKthPointAndTheLast) {
  // 3·kMax + 2 points: stride 4, so indices 0, 4, 8, ... and the last (3·kMax + 1, not a multiple of 4).
  const std::size_t n = 3 * kMaxFigurePoints + 2;
  std::vector<TrackPoint> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i].t_s = static_cast<double>(i);
  const std::vector<TrackPoint> drawn = ThinnedForFigure(points);
  ASSERT_LE(drawn.size(), kMaxFigurePoints + 1);
  for (std::size_t j = 0; j + 1 < drawn.size(); ++j) EXPECT_EQ(drawn[j].t_s, 4.0 * static_cast<double>(j));
  EXPECT_EQ(drawn.back().t_s, static_cast<double>(n - 1));
}

TEST(RunFigure, ThinnedDeadReckoningIsTheWholeTrackThinned) {
  // Oracle: the whole DR track, then thinned; the streamed line must be the same points, bit for bit.
  SpeedModel model;
  model.m_mps_per_g = 5.0;
  model.c_mps = 0.2;
  for (std::size_t n : {std::size_t{100}, kMaxFigurePoints - 1, 7 * kMaxFigurePoints + 3}) {
    const std::vector<Epoch> epochs = CurvingWalk(n);
    LocalFix start;
    start.t_s = epochs.front().t_s + 0.5;
    start.east_m = 10.0;
    start.north_m = -3.0;
    const std::vector<TrackPoint> oracle = ThinnedForFigure(DeadReckon(epochs, model, start).points);
    const std::vector<TrackPoint> streamed = ThinnedDeadReckoning(epochs, model, start);
    ASSERT_EQ(streamed.size(), oracle.size()) << n;
    for (std::size_t i = 0; i < oracle.size(); ++i) {
      EXPECT_EQ(streamed[i].t_s, oracle[i].t_s) << n << " " << i;
      EXPECT_EQ(streamed[i].east_m, oracle[i].east_m) << n << " " << i;
      EXPECT_EQ(streamed[i].north_m, oracle[i].north_m) << n << " " << i;
    }
  }
}

}  // namespace
}  // namespace reckon
