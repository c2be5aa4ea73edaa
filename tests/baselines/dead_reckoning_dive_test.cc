// Dead reckoning of a diving animal against a closed form: a dive at a constant speed through the water with known
// descent and ascent rates covers a known horizontal distance. The depth rates come from 1 Hz depth samples through
// the preparation's own code (core/prep/depth_rate.h), so the test runs the whole path a logger's depth takes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "core/prep/depth_rate.h"
#include "test_paths.h"

namespace reckon {
namespace {

using testing::FixAt;
using testing::MakeEpoch;

constexpr double kT0_s = 1.7e9;
// A 3-4-5 triangle whose sides are exact in the float an epoch keeps its depth rate in (core/types.h), so that the
// closed forms below hold to the double's precision.
constexpr double kSpeed_mps = 2.5;    // Through the water, along the body: m·VeDBA + c with the model below.
constexpr double kDescent_mps = 1.5;  // Then the same rate up: horizontal speed sqrt(2.5² − 1.5²) = 2 m/s.
constexpr double kPhase_s = 20.0;     // Level, down, up, level: 20 s each.

// The dive's depth, m, at t seconds after kT0_s: level at 1 m, down to 31 m, back up to 1 m, level.
double DiveDepth(double t_s) {
  if (t_s <= kPhase_s) return 1.0;
  if (t_s <= 2.0 * kPhase_s) return 1.0 + kDescent_mps * (t_s - kPhase_s);
  if (t_s <= 3.0 * kPhase_s) return 1.0 + kDescent_mps * (3.0 * kPhase_s - t_s);
  return 1.0;
}

struct Dive {
  std::vector<Epoch> epochs;
  SpeedModel model;
  double heading_rad = 0.0;  // Due north (a float exactly, as π/2 is not): the distance is the north coordinate.
};

// 2 s epochs over the four phases, with depth rates from 1 Hz samples; window = the epoch, so that no epoch's
// samples straddle a change of phase (phases start on even seconds).
Dive MakeDive() {
  Dive d;
  d.model.m_mps_per_g = 4.0;
  d.model.c_mps = 0.5;
  const double vedba_g = (kSpeed_mps - d.model.c_mps) / d.model.m_mps_per_g;
  for (int k = 0; k < 40; ++k) d.epochs.push_back(MakeEpoch(kT0_s + 2.0 * k, vedba_g, d.heading_rad));
  DepthSeries depth;
  depth.column = "Depth";
  depth.rate_window_s = 2.0;
  for (int t = 0; t <= 80; ++t) {
    depth.t_s.push_back(kT0_s + t);
    depth.depth_m.push_back(DiveDepth(t));
  }
  const DepthRateSummary s = AttachDepthRates(depth, &d.epochs);
  EXPECT_EQ(s.epochs_with_rate, 40u);
  return d;
}

TEST(DeadReckonDive, CoversTheClosedFormHorizontalDistance) {
  const Dive d = MakeDive();
  // Level 20 s at 2.5 m/s, down and up 40 s at sqrt(2.5² − 1.5²) = 2 m/s, level 20 s at 2.5 m/s: 50 + 80 + 50 m.
  const double horizontal_m = 2.0 * kPhase_s * kSpeed_mps +
                              2.0 * kPhase_s * std::sqrt(kSpeed_mps * kSpeed_mps - kDescent_mps * kDescent_mps);
  ASSERT_DOUBLE_EQ(horizontal_m, 180.0);
  DeadReckonSummary summary;
  const Track t = DeadReckon(d.epochs, d.model, FixAt(kT0_s, 0.0, 0.0), &summary);
  EXPECT_NEAR(t.points.back().north_m, horizontal_m, 1e-9);
  EXPECT_NEAR(t.points.back().east_m, 0.0, 1e-9);
  EXPECT_NEAR(summary.distance_m, horizontal_m, 1e-9);
  // Mid-descent (t = 30 s): 50 m level, then 10 s at 2 m/s.
  EXPECT_NEAR(DeadReckonAt(t, kT0_s + 30.0).north_m, 50.0 + 20.0, 1e-9);
}

TEST(DeadReckonDive, WithoutDepthTheWholeSpeedIsHorizontal) {
  Dive d = MakeDive();
  for (Epoch& e : d.epochs) e.depth_rate_mps = kNaN;
  const Track t = DeadReckon(d.epochs, d.model, FixAt(kT0_s, 0.0, 0.0));
  EXPECT_NEAR(t.points.back().north_m, 80.0 * kSpeed_mps, 1e-9);
}

TEST(DeadReckonDive, DcdrBetweenTrueFixesNeedsNoCorrection) {
  // Fixes at the start and at the end of the dive's true horizontal track: DR with the projection meets the second
  // one, so DCDR's correction is zero; without the projection it is the 20 m the dive did not go.
  const Dive d = MakeDive();
  const std::vector<LocalFix> fixes = {FixAt(kT0_s, 0.0, 0.0), FixAt(kT0_s + 80.0, 0.0, 180.0)};
  DcdrSummary with_depth;
  Dcdr(d.epochs, d.model, fixes, &with_depth);
  EXPECT_NEAR(with_depth.max_correction_m, 0.0, 1e-9);
  Dive level = d;
  for (Epoch& e : level.epochs) e.depth_rate_mps = kNaN;
  DcdrSummary without;
  Dcdr(level.epochs, level.model, fixes, &without);
  EXPECT_NEAR(without.max_correction_m, 200.0 - 180.0, 1e-9);
}

}  // namespace
}  // namespace reckon
