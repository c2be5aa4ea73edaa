// Tests for dead reckoning against closed forms (straight runs) and against a known path whose epochs were made
// from it exactly (no drift), plus the edge cases: a start inside an epoch, gaps, NaN epochs, bad epochs.
#include "baselines/dead_reckoning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "test_paths.h"

namespace reckon {
namespace {

using testing::FixAt;
using testing::MakeEpoch;

constexpr double kTolerance_m = 1e-9;

TEST(DeadReckon, StraightRunMatchesClosedForm) {
  // Constant v = 2·0.5 + 0.3 = 1.3 m/s on heading 30° for 10 epochs of 2 s: displacement 26 m along (sin, cos) of
  // the heading as the epochs store it (the float nearest 30°; 0.5 g is a float exactly).
  SpeedModel model;
  model.m_mps_per_g = 2.0;
  model.c_mps = 0.3;
  const double heading = StoredHeading(kPi / 6.0);
  const double sin_h = std::sin(heading), cos_h = std::cos(heading);
  std::vector<Epoch> epochs;
  for (int k = 0; k < 10; ++k) epochs.push_back(MakeEpoch(100.0 + 2.0 * k, 0.5, heading));
  const Track t = DeadReckon(epochs, model, FixAt(100.0, 5.0, -7.0));
  EXPECT_EQ(t.method, "dr");
  ASSERT_EQ(t.points.size(), 11u);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(t.points[k].t_s, 100.0 + 2.0 * k, 1e-12);
    EXPECT_NEAR(t.points[k].east_m, 5.0 + 1.3 * 2.0 * k * sin_h, kTolerance_m);
    EXPECT_NEAR(t.points[k].north_m, -7.0 + 1.3 * 2.0 * k * cos_h, kTolerance_m);
  }
  // Mid-epoch position is on the straight line, by time.
  const TrackPoint p = DeadReckonAt(t, 103.5);
  EXPECT_NEAR(p.east_m, 5.0 + 1.3 * 3.5 * sin_h, kTolerance_m);
  EXPECT_NEAR(p.north_m, -7.0 + 1.3 * 3.5 * cos_h, kTolerance_m);
}

TEST(DeadReckon, ReproducesAPathWhoseEpochsWereMadeFromIt) {
  SpeedModel model;
  model.m_mps_per_g = 3.1;
  model.c_mps = 0.2;
  const double t0 = 1.7e9;
  const auto epochs = testing::ExactEpochs(t0, 2.0, 500, model);
  double x0, y0;
  testing::ReferencePath(t0, &x0, &y0);
  DeadReckonSummary summary;
  const Track t = DeadReckon(epochs, model, FixAt(t0, x0, y0), &summary);
  ASSERT_EQ(t.points.size(), 501u);
  for (const TrackPoint& p : t.points) {
    double x, y;
    testing::ReferencePath(p.t_s, &x, &y);
    const double tolerance_m = testing::StoredChordsDrift_m(epochs, model, p.t_s);
    EXPECT_NEAR(p.east_m, x, tolerance_m);
    EXPECT_NEAR(p.north_m, y, tolerance_m);
  }
  EXPECT_EQ(summary.epochs_integrated, 500u);
  EXPECT_EQ(summary.gaps, 0u);
}

TEST(DeadReckon, EpochsGivenUpGiveTheSameTrackBitForBit) {
  // 200,000 epochs: three slabs of pages given back while the walk goes on, and a gap inside one of them.
  SpeedModel model;
  model.m_mps_per_g = 3.1;
  model.c_mps = 0.2;
  std::vector<Epoch> epochs = testing::ExactEpochs(1.7e9, 2.0, 200000, model);
  epochs.erase(epochs.begin() + 70000, epochs.begin() + 70010);
  const LocalFix start = FixAt(1.7e9 + 1.0, 3.0, -4.0);
  DeadReckonSummary kept_summary, given_summary;
  const Track kept = DeadReckon(epochs, model, start, &kept_summary, 2);
  std::vector<Epoch> given_up = epochs;
  const Track given = DeadReckon(std::move(given_up), model, start, &given_summary, 2);
  EXPECT_TRUE(given_up.empty());
  testing::ExpectSamePoints(given, kept);
  EXPECT_EQ(given_summary.gaps, 1u);
  EXPECT_EQ(given_summary.epochs_integrated, kept_summary.epochs_integrated);
  EXPECT_EQ(given_summary.distance_m, kept_summary.distance_m);
}

TEST(DeadReckon, StartInsideAnEpochUsesTheRemainingFraction) {
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  // 1 m/s due north in [0, 2), due east in [2, 4) (as stored: the float nearest π/2). Start at t = 0.5: 1.5 m north,
  // then 2 m east.
  const double east_rad = StoredHeading(kPi / 2.0);
  const std::vector<Epoch> epochs = {MakeEpoch(0.0, 1.0, 0.0), MakeEpoch(2.0, 1.0, east_rad)};
  DeadReckonSummary summary;
  const Track t = DeadReckon(epochs, model, FixAt(0.5, 0.0, 0.0), &summary);
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_EQ(t.points[0].t_s, 0.5);
  EXPECT_NEAR(t.points[1].north_m, 1.5, kTolerance_m);
  EXPECT_NEAR(t.points[1].east_m, 0.0, kTolerance_m);
  EXPECT_NEAR(t.points[2].east_m, 2.0 * std::sin(east_rad), kTolerance_m);
  EXPECT_NEAR(t.points[2].north_m, 1.5 + 2.0 * std::cos(east_rad), kTolerance_m);
  EXPECT_NEAR(summary.distance_m, 3.5, kTolerance_m);
}

TEST(DeadReckon, EpochsBeforeTheStartAreSkipped) {
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  const std::vector<Epoch> epochs = {MakeEpoch(0.0, 1.0, 0.0), MakeEpoch(2.0, 1.0, 0.0), MakeEpoch(4.0, 1.0, 0.0)};
  DeadReckonSummary summary;
  const Track t = DeadReckon(epochs, model, FixAt(4.0, 0.0, 0.0), &summary);
  EXPECT_EQ(summary.epochs_before_start, 2u);
  ASSERT_EQ(t.points.size(), 2u);
  EXPECT_NEAR(t.points[1].north_m, 2.0, kTolerance_m);
}

TEST(DeadReckon, HoldsPositionOverGapsAndNanEpochs) {
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  // North 2 m in [0, 2); nothing in [2, 10); a NaN heading in [10, 12); east 2 m in [12, 14) (as stored: the float
  // nearest π/2).
  const double east_rad = StoredHeading(kPi / 2.0);
  const std::vector<Epoch> epochs = {MakeEpoch(0.0, 1.0, 0.0), MakeEpoch(10.0, 1.0, kNaN),
                                     MakeEpoch(12.0, 1.0, east_rad)};
  DeadReckonSummary summary;
  const Track t = DeadReckon(epochs, model, FixAt(0.0, 0.0, 0.0), &summary);
  EXPECT_EQ(summary.gaps, 1u);
  EXPECT_NEAR(summary.gap_s, 8.0, 1e-12);
  EXPECT_EQ(summary.epochs_not_finite, 1u);
  EXPECT_EQ(summary.epochs_integrated, 2u);
  // Held through the gap and the NaN epoch.
  for (double time : {2.0, 6.0, 10.0, 11.0, 12.0}) {
    const TrackPoint p = DeadReckonAt(t, time);
    EXPECT_NEAR(p.east_m, 0.0, kTolerance_m) << time;
    EXPECT_NEAR(p.north_m, 2.0, kTolerance_m) << time;
  }
  const TrackPoint end = DeadReckonAt(t, 14.0);
  EXPECT_NEAR(end.east_m, 2.0 * std::sin(east_rad), kTolerance_m);
  EXPECT_NEAR(end.north_m, 2.0 + 2.0 * std::cos(east_rad), kTolerance_m);
}

TEST(DeadReckon, NegativeModelSpeedIsNotClamped) {
  // v = 1·0.125 − 0.5 = −0.375 m/s on heading north: the paper's formula walks south, and so must we.
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  model.c_mps = -0.5;
  const Track t = DeadReckon({MakeEpoch(0.0, 0.125, 0.0)}, model, FixAt(0.0, 0.0, 0.0));
  EXPECT_NEAR(t.points.back().north_m, -0.75, kTolerance_m);
}

TEST(DeadReckon, RefusesOverlappingEpochs) {
  SpeedModel model;
  try {
    DeadReckon({MakeEpoch(0.0, 1.0, 0.0), MakeEpoch(1.0, 1.0, 0.0)}, model, FixAt(0.0, 0.0, 0.0));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("epoch 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

TEST(DeadReckon, RefusesNonPositiveEpochLength) {
  SpeedModel model;
  EXPECT_THROW(DeadReckon({MakeEpoch(0.0, 1.0, 0.0, 0.0)}, model, FixAt(0.0, 0.0, 0.0)), InputError);
  EXPECT_THROW(DeadReckon({MakeEpoch(kNaN, 1.0, 0.0)}, model, FixAt(0.0, 0.0, 0.0)), InputError);
}

TEST(DeadReckon, RefusesNonFiniteStart) {
  SpeedModel model;
  EXPECT_THROW(DeadReckon({MakeEpoch(0.0, 1.0, 0.0)}, model, FixAt(0.0, kNaN, 0.0)), InputError);
}

TEST(DeadReckon, NoEpochsGiveTheStartOnly) {
  const Track t = DeadReckon({}, SpeedModel{}, FixAt(3.0, 1.0, 2.0));
  ASSERT_EQ(t.points.size(), 1u);
  EXPECT_EQ(DeadReckonAt(t, 100.0).east_m, 1.0);
}

}  // namespace
}  // namespace reckon
