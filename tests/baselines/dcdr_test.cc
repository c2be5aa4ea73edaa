// Tests for DCDR: through every fix, equal to DR where DR has no drift, a case computed by hand, gaps, a single
// fix, no fixes, and DR carried on after the last fix.
#include "baselines/dcdr.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "core/error.h"
#include "eval/evaluator.h"
#include "test_paths.h"

namespace reckon {
namespace {

using testing::FixAt;
using testing::MakeEpoch;

constexpr double kTol = 1e-9;  // metres

// Epochs of a drifting DR: the exact epochs of the reference path with the speed scaled by 1.15 and the heading
// turned by 0.2 rad, so that DR wanders tens of metres from the fixes.
std::vector<Epoch> DriftingEpochs(double t0, std::size_t n, const SpeedModel& model) {
  auto epochs = testing::ExactEpochs(t0, 2.0, n, model);
  for (Epoch& e : epochs) {
    e.vedba_g = (1.15 * model.Speed(e.vedba_g) - model.c_mps) / model.m_mps_per_g;
    e.heading_rad = WrapTwoPi(e.heading_rad + 0.2);
  }
  return epochs;
}

TEST(Dcdr, PassesThroughEveryFix) {
  SpeedModel model;
  model.m_mps_per_g = 2.5;
  model.c_mps = 0.4;
  const double t0 = 5000.0;
  const auto epochs = DriftingEpochs(t0, 900, model);
  // Fixes every 61.3 s so that most fall inside an epoch, not on a boundary.
  std::vector<LocalFix> fixes;
  for (double t = t0; t <= t0 + 1790.0; t += 61.3) {
    double x, y;
    testing::ReferencePath(t, &x, &y);
    fixes.push_back(FixAt(t, x, y));
  }
  DcdrSummary summary;
  const Track track = Dcdr(epochs, model, fixes, &summary, "dog1-t1");
  EXPECT_EQ(track.method, "dcdr");
  // The drift is real: without correction DR would be far off at the last fix.
  const Track dr = DeadReckon(epochs, model, fixes.front());
  double worst_dr_m = 0.0;
  for (const LocalFix& f : fixes) {
    const TrackPoint q = DeadReckonAt(dr, f.t_s);
    worst_dr_m = std::max(worst_dr_m, std::hypot(q.east_m - f.east_m, q.north_m - f.north_m));
  }
  EXPECT_GT(worst_dr_m, 25.0);
  for (const LocalFix& f : fixes) {
    const TrackPoint p = InterpolateTrack(track.points, f.t_s);
    EXPECT_NEAR(p.east_m, f.east_m, kTol) << "fix at " << f.t_s;
    EXPECT_NEAR(p.north_m, f.north_m, kTol) << "fix at " << f.t_s;
  }
  // A point exactly at every fix time, and strictly increasing times throughout.
  std::size_t found = 0;
  for (const TrackPoint& p : track.points) {
    for (const LocalFix& f : fixes) found += (p.t_s == f.t_s);
  }
  EXPECT_EQ(found, fixes.size());
  for (std::size_t i = 1; i < track.points.size(); ++i) EXPECT_GT(track.points[i].t_s, track.points[i - 1].t_s);
  EXPECT_TRUE(summary.corrected);
  EXPECT_EQ(summary.segments, fixes.size() - 1);
  EXPECT_GT(summary.max_correction_m, 1.0);
}

TEST(Dcdr, EqualsDeadReckoningWhenDeadReckoningHasNoDrift) {
  SpeedModel model;
  model.m_mps_per_g = 2.0;
  model.c_mps = 0.1;
  const double t0 = 0.0;
  const auto epochs = testing::ExactEpochs(t0, 2.0, 600, model);
  // Fixes on DR's own track, some inside epochs: DR that has no drift.
  LocalFix start;
  testing::ReferencePath(t0, &start.east_m, &start.north_m);
  start.t_s = t0;
  const Track dr = DeadReckon(epochs, model, start);
  std::vector<LocalFix> fixes;
  for (double t : {0.0, 137.0, 300.0, 555.5, 901.0, 1199.0}) {
    const TrackPoint q = DeadReckonAt(dr, t);
    fixes.push_back(FixAt(t, q.east_m, q.north_m));
  }
  const Track dcdr = Dcdr(epochs, model, fixes, nullptr);
  for (const TrackPoint& p : dcdr.points) {
    const TrackPoint q = DeadReckonAt(dr, p.t_s);
    EXPECT_NEAR(p.east_m, q.east_m, kTol) << p.t_s;
    EXPECT_NEAR(p.north_m, q.north_m, kTol) << p.t_s;
  }
  // Every DR boundary appears in the DCDR track (plus the fix times).
  EXPECT_EQ(dcdr.points.size(), dr.points.size() + 4);  // 4 fixes fall inside epochs; 0 and 300 are boundaries
}

TEST(Dcdr, EpochsGivenUpGiveTheSameTrackBitForBit) {
  // 200,000 drifting epochs (three slabs given back as DR passes them), a fix every 10 minutes.
  SpeedModel model;
  model.m_mps_per_g = 2.5;
  model.c_mps = 0.4;
  const double t0 = 5000.0;
  const std::vector<Epoch> epochs = DriftingEpochs(t0, 200000, model);
  std::vector<LocalFix> fixes;
  for (double t = t0; t <= t0 + 399000.0; t += 600.0) {
    double x, y;
    testing::ReferencePath(t, &x, &y);
    fixes.push_back(FixAt(t, x, y));
  }
  DcdrSummary kept_summary, given_summary;
  const Track kept = Dcdr(epochs, model, fixes, &kept_summary, "dog1-t1", 2);
  std::vector<Epoch> given_up = epochs;
  const Track given = Dcdr(std::move(given_up), model, fixes, &given_summary, "dog1-t1", 2);
  EXPECT_TRUE(given_up.empty());
  testing::ExpectSamePoints(given, kept);
  EXPECT_EQ(given_summary.max_correction_m, kept_summary.max_correction_m);
  EXPECT_GT(kept_summary.max_correction_m, 1.0);
}

TEST(Dcdr, HandComputedThreeFixCase) {
  // Positions below are (along, across) = (north, east): DR runs due north, a heading that an epoch's float holds
  // exactly (π/2 it does not).
  // DR: 1 m/s due north (m = 1, c = 0, VeDBA = 1) over four 2 s epochs from t = 0, so P̃(t) = (t, 0).
  // Fixes: X(0) = (0, 0), X(3) = (2, 1), X(8) = (6, 0).
  // Segment [0, 3]: v = X(0) − P̃(0) = (0, 0); c = X(3) − (P̃(3) + v) = (2, 1) − (3, 0) = (−1, 1).
  //   P(2) = (2, 0) + (0, 0) + (2/3)·(−1, 1) = (4/3, 2/3);  P(3) = (3, 0) + (−1, 1) = (2, 1) = X(3).
  // Segment [3, 8]: v = X(3) − P̃(3) = (2, 1) − (3, 0) = (−1, 1); c = X(8) − (P̃(8) + v) = (6, 0) − (7, 1) = (−1, −1).
  //   P(4) = (4, 0) + (−1, 1) + (1/5)·(−1, −1) = (2.8, 0.8);  P(6) = (6, 0) + (−1, 1) + (3/5)·(−1, −1) = (4.4, 0.4);
  //   P(8) = (8, 0) + (−1, 1) + (−1, −1) = (6, 0) = X(8).
  // (The Appendix's printed c = X(8) + v − P̃(8) = (−3, 1) would end at (4, 2), not at the fix.)
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  std::vector<Epoch> epochs;
  for (int k = 0; k < 4; ++k) epochs.push_back(MakeEpoch(2.0 * k, 1.0, 0.0));
  const std::vector<LocalFix> fixes = {FixAt(0.0, 0.0, 0.0), FixAt(3.0, 1.0, 2.0), FixAt(8.0, 0.0, 6.0)};
  DcdrSummary summary;
  const Track t = Dcdr(epochs, model, fixes, &summary);
  const double expected[][3] = {{0.0, 0.0, 0.0}, {2.0, 4.0 / 3.0, 2.0 / 3.0}, {3.0, 2.0, 1.0},
                                {4.0, 2.8, 0.8}, {6.0, 4.4, 0.4},             {8.0, 6.0, 0.0}};
  ASSERT_EQ(t.points.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(t.points[i].t_s, expected[i][0], 1e-12);
    EXPECT_NEAR(t.points[i].north_m, expected[i][1], kTol) << i;
    EXPECT_NEAR(t.points[i].east_m, expected[i][2], kTol) << i;
  }
  EXPECT_NEAR(summary.max_correction_m, std::sqrt(2.0), kTol);
  EXPECT_NEAR(summary.mean_correction_m, std::sqrt(2.0), kTol);
  EXPECT_NEAR(summary.drift_rate_mps, 2.0 * std::sqrt(2.0) / 8.0, kTol);
  EXPECT_EQ(summary.uncorrected_tail_s, 0.0);
}

TEST(Dcdr, SegmentWithoutEpochsIsTheStraightLineBetweenFixes) {
  // Epochs only in [0, 10); fixes at 0, 10, 40, 70: the segments [10, 40] and [40, 70] have no epochs, so DR holds
  // position there and DCDR must equal GPS alone (the straight line) on them.
  SpeedModel model;
  model.m_mps_per_g = 1.5;
  std::vector<Epoch> epochs;
  for (int k = 0; k < 5; ++k) epochs.push_back(MakeEpoch(2.0 * k, 1.0, 0.3 * k));
  const std::vector<LocalFix> fixes = {FixAt(0.0, 0.0, 0.0), FixAt(10.0, 9.0, 11.0), FixAt(40.0, 30.0, -5.0),
                                       FixAt(70.0, 12.0, 3.0)};
  DcdrSummary summary;
  const Track dcdr = Dcdr(epochs, model, fixes, &summary);
  const Track gps = GpsAlone(fixes);
  for (double t = 10.0; t <= 70.0; t += 1.25) {
    const TrackPoint p = InterpolateTrack(dcdr.points, t);
    const TrackPoint q = InterpolateTrack(gps.points, t);
    EXPECT_NEAR(p.east_m, q.east_m, kTol) << t;
    EXPECT_NEAR(p.north_m, q.north_m, kTol) << t;
  }
  EXPECT_FALSE(summary.notes.empty());
}

TEST(Dcdr, GapInsideASegmentIsCorrectedLinearly) {
  // 1 m/s north in [0, 2) and [8, 10); nothing in [2, 8). P̃ = (0, 2) held over the gap, (0, 4) at 10.
  // Fixes X(0) = (0, 0), X(10) = (10, 4): v = 0, c = (10, 4) − (0, 4) = (10, 0).
  // In the gap P(t) = (0, 2) + (t/10)·(10, 0) = (t, 2): a straight line at c/Δt = 1 m/s east.
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  const std::vector<Epoch> epochs = {MakeEpoch(0.0, 1.0, 0.0), MakeEpoch(8.0, 1.0, 0.0)};
  DcdrSummary summary;
  const Track t = Dcdr(epochs, model, {FixAt(0.0, 0.0, 0.0), FixAt(10.0, 10.0, 4.0)}, &summary);
  for (double time : {2.0, 3.5, 5.0, 8.0}) {
    const TrackPoint p = InterpolateTrack(t.points, time);
    EXPECT_NEAR(p.east_m, time, kTol) << time;
    EXPECT_NEAR(p.north_m, 2.0, kTol) << time;
  }
  EXPECT_EQ(summary.dead_reckoning.gaps, 1u);
}

TEST(Dcdr, SingleFixIsDeadReckoningFromIt) {
  SpeedModel model;
  model.m_mps_per_g = 2.0;
  model.c_mps = 0.2;
  const auto epochs = DriftingEpochs(0.0, 50, model);
  const LocalFix fix = FixAt(7.0, 3.0, 4.0);
  DcdrSummary summary;
  const Track dcdr = Dcdr(epochs, model, {fix}, &summary, "seal-7");
  const Track dr = DeadReckon(epochs, model, fix);
  ASSERT_EQ(dcdr.points.size(), dr.points.size());
  for (std::size_t i = 0; i < dr.points.size(); ++i) {
    EXPECT_EQ(dcdr.points[i].t_s, dr.points[i].t_s);
    EXPECT_NEAR(dcdr.points[i].east_m, dr.points[i].east_m, kTol);
    EXPECT_NEAR(dcdr.points[i].north_m, dr.points[i].north_m, kTol);
  }
  EXPECT_FALSE(summary.corrected);
  EXPECT_EQ(summary.segments, 0u);
  EXPECT_NE(summary.BriefReport().find("single fix"), std::string::npos) << summary.BriefReport();
}

TEST(Dcdr, AfterTheLastFixDeadReckoningContinuesUncorrectedFromIt) {
  SpeedModel model;
  model.m_mps_per_g = 2.0;
  const auto epochs = DriftingEpochs(0.0, 100, model);  // to t = 200
  const std::vector<LocalFix> fixes = {FixAt(0.0, 0.0, 0.0), FixAt(120.0, 40.0, -10.0)};
  DcdrSummary summary;
  const Track dcdr = Dcdr(epochs, model, fixes, &summary);
  const Track dr = DeadReckon(epochs, model, fixes.front());
  // After t = 120 the DCDR track is DR translated onto the last fix: same displacement from the fix.
  const TrackPoint dr_at_fix = DeadReckonAt(dr, 120.0);
  for (double t : {130.0, 155.5, 200.0}) {
    const TrackPoint p = InterpolateTrack(dcdr.points, t);
    const TrackPoint q = DeadReckonAt(dr, t);
    EXPECT_NEAR(p.east_m - 40.0, q.east_m - dr_at_fix.east_m, kTol) << t;
    EXPECT_NEAR(p.north_m + 10.0, q.north_m - dr_at_fix.north_m, kTol) << t;
  }
  EXPECT_NEAR(summary.uncorrected_tail_s, 80.0, 1e-9);
  EXPECT_NEAR(dcdr.points.back().t_s, 200.0, 1e-9);
}

TEST(Dcdr, NoFixesIsAnInputErrorNamingTheDeployment) {
  SpeedModel model;
  try {
    Dcdr({MakeEpoch(0.0, 1.0, 0.0)}, model, {}, nullptr, "dog4-t3");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dog4-t3"), std::string::npos) << what;
    EXPECT_NE(what.find("no GPS fix"), std::string::npos) << what;
  }
}

TEST(Dcdr, FixesOutOfOrderAreAnInputErrorNamingTheDeployment) {
  SpeedModel model;
  try {
    Dcdr({MakeEpoch(0.0, 1.0, 0.0)}, model, {FixAt(5.0, 0.0, 0.0), FixAt(1.0, 0.0, 0.0)}, nullptr, "dog4-t3");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dog4-t3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reckon
