// The speed model chosen by held-out fixes (SmootherOptions::choose_speed_by_held_out_fixes): where the error's
// shape is chosen by a walk's own held-out fixes and a speed model was given, the same fixes judge m and c fitted
// against m and c held as given. docs/smoother.md, "The speed model chosen by held-out fixes".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/track.h"
#include "graph/smoother.h"
#include "tests/graph/smoother_test_support.h"

namespace reckon {
namespace {

using namespace smoother_test;

TEST(Smoother, TheGivenSpeedModelIsHeldOnlyWhereTheHeldOutFixesPreferIt) {
  // The speed model's choice (SmootherOptions::choose_speed_by_held_out_fixes) on one walk with a fix every 30 s:
  // the candidate run is the one with the smaller RMS at the held-out fixes, and where it is "as given" m stays
  // where it was given. With the given slope 1.5 times the walker's, holding it must lose at the held-out fixes
  // (the fixes are exact: a path 50 % too long between them misses every held-out one), so the fit runs. Without a
  // speed model there is nothing to hold. The thread count changes nothing where the model is held.
  const ScoredWalk scored = MakeScoredWalk(4, 30.0);
  const sim::HandHeldWalk& w = scored.walk;
  const SmootherResult run = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
  ASSERT_GT(run.summary.shape_folds, 0u) << run.summary.shape_choice;
  const double fitted = run.summary.speed_held_out_rms_m[0], held = run.summary.speed_held_out_rms_m[1];
  ASSERT_TRUE(std::isfinite(fitted) && std::isfinite(held)) << run.summary.speed_choice;
  std::printf("walk 4, a fix every 30 s: speed model %s\n", run.summary.SpeedChoiceLine().c_str());
  EXPECT_EQ(run.summary.speed_choice, kSpeedCandidateNames[held < fitted ? 1 : 0]);
  if (held < fitted) {
    EXPECT_NEAR(std::log(run.speed_model.m_mps_per_g / w.given.m_mps_per_g), 0.0, 5.0 * kHeldSpeedModelSigma);
  }

  SpeedModel far_off = w.given;
  far_off.m_mps_per_g *= 1.5;
  const SmootherResult off = Smooth(w.epochs, w.fixes, SmootherOptions{}, &far_off);
  EXPECT_EQ(off.summary.speed_choice, kSpeedCandidateNames[0]) << off.summary.SpeedChoiceLine();
  EXPECT_GT(off.summary.speed_held_out_rms_m[1], off.summary.speed_held_out_rms_m[0]);

  // The held-out runs share the threads, one fold a thread: on a walk where the given model is held (0.5 rad of
  // sway, the first such walk of seeds 1-12), the choice and the track are the same on 1 and 3 threads.
  sim::HandHeldWalkOptions swaying;
  swaying.sway_rad = 0.5;
  bool compared = false;
  for (std::uint64_t seed = 1; seed <= 12 && !compared; ++seed) {
    const ScoredWalk s = MakeScoredWalk(seed, 30.0, swaying);
    const SmootherResult one = Smooth(s.walk.epochs, s.walk.fixes, SmootherOptions{}, &s.walk.given);
    if (one.summary.speed_choice != kSpeedCandidateNames[1]) continue;
    SmootherOptions three_threads;
    three_threads.num_threads = 3;
    const SmootherResult three = Smooth(s.walk.epochs, s.walk.fixes, three_threads, &s.walk.given);
    EXPECT_EQ(three.summary.speed_choice, one.summary.speed_choice) << "seed " << seed;
    EXPECT_EQ(three.summary.speed_held_out_rms_m[1], one.summary.speed_held_out_rms_m[1]) << "seed " << seed;
    ASSERT_EQ(three.track.points.size(), one.track.points.size());
    for (std::size_t i = 0; i < one.track.points.size(); ++i) {
      ASSERT_EQ(three.track.points[i].east_m, one.track.points[i].east_m) << "seed " << seed << ", point " << i;
      ASSERT_EQ(three.track.points[i].sigma_m, one.track.points[i].sigma_m) << "seed " << seed << ", point " << i;
    }
    compared = true;
  }
  EXPECT_TRUE(compared) << "no walk of seeds 1-12 held the given model";

  const SmootherResult self = Smooth(w.epochs, w.fixes, SmootherOptions{}, nullptr);
  EXPECT_EQ(self.summary.speed_choice, "not chosen (no speed model given)");
  EXPECT_TRUE(std::isnan(self.summary.speed_held_out_rms_m[1]));
}

TEST(Smoother, WhereTheHandsSwayIsLargeTheHeldOutFixesKeepTheSpeedModelThatDcdrUses) {
  // Walks whose headings jitter by 0.5 rad an epoch (the hand's sway five times the walks' default): a fit of m to
  // the displacement between fixes lengthens it by 1/E[cos] of the jitter (docs/smoother.md, "The speed model
  // chosen by held-out fixes"), and the given model, the walker's own to within 10 %, is then often the better.
  // Over 12 walks with a fix every 30 s the choice must hold it on some and bring the median 2D-RMS of the
  // smoother no higher than without the choice. Measured: held on 8 of 12; median ratio with / without 0.953.
  sim::HandHeldWalkOptions wo;
  wo.sway_rad = 0.5;
  std::vector<double> ratio;
  int held = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const ScoredWalk scored = MakeScoredWalk(seed, 30.0, wo);
    const sim::HandHeldWalk& w = scored.walk;
    SmootherOptions without;
    without.choose_speed_by_held_out_fixes = false;
    const SmootherResult with = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
    held += with.summary.speed_choice == kSpeedCandidateNames[1] ? 1 : 0;
    ratio.push_back(WalkRms(with.track, w) / WalkRms(Smooth(w.epochs, w.fixes, without, &w.given).track, w));
  }
  const double median = ComputeQuartiles(ratio).median;
  std::printf("sway 0.5 rad, a fix every 30 s: the given model held on %d of 12 walks; median 2D-RMS ratio with / "
              "without the choice %.3f\n", held, median);
  EXPECT_GE(held, 3);
  EXPECT_LE(median, 1.0);
}

}  // namespace
}  // namespace reckon
