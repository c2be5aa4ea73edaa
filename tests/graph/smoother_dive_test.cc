// The smoother on a diving animal: the speed through the water is m·VeDBA + c, the horizontal speed its projection
// sqrt(v² − ż²) (core/types.h HorizontalSpeed). The trial is made here from a known path whose epochs alternate
// level swimming and dives, so that no single (m, c) fits both without the projection; the truth is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graph/internal/odometry.h"
#include "graph/smoother.h"
#include "sim/synthetic.h"
#include "tests/graph/smoother_test_support.h"

namespace reckon {
namespace {

using smoother_test::Rms;

constexpr double kM_mps_per_g = 5.0;
constexpr double kC_mps = 0.2;

// Two hours of 2 s epochs: 120 s cycles of 40 s level, 40 s down, 40 s up, the depth rate 0.6 × the speed through
// the water (a pitch of 37°: horizontal 0.8 × it). Fixes every 120 s, 0.5 m noise per axis.
sim::SyntheticTrial DiveTrial() {
  sim::SyntheticRng rng(7);
  sim::SyntheticTrial trial;
  const double t0 = 1.7e9, dt = 2.0;
  double east = 0.0, north = 0.0;
  trial.truth.push_back({t0, east, north, 0.0});
  for (int k = 0; k < 3600; ++k) {
    Epoch e;
    e.t_s = t0 + dt * k;
    e.dt_s = dt;
    e.vedba_g = 0.2 + 0.12 * std::sin(k / 23.0) + 0.05 * std::sin(k / 5.3);
    e.heading_rad = WrapTwoPi(0.004 * k + 0.6 * std::sin(k / 61.0));
    const double v = kM_mps_per_g * e.vedba_g + kC_mps;
    const int phase = (k % 60) / 20;  // 0 level, 1 down, 2 up.
    e.depth_rate_mps = phase == 0 ? 0.0 : (phase == 1 ? 0.6 : -0.6) * v;
    const double h = HorizontalSpeed(v, e.depth_rate_mps);
    east += h * dt * std::sin(e.heading_rad);
    north += h * dt * std::cos(e.heading_rad);
    trial.epochs.push_back(e);
    trial.truth.push_back({e.t_s + dt, east, north, 0.0});
  }
  for (double t = t0 + 0.7; t < trial.truth.back().t_s; t += 120.0) {
    const std::size_t i = static_cast<std::size_t>((t - t0) / dt);
    const double f = (t - trial.truth[i].t_s) / dt;
    LocalFix fix;
    fix.t_s = t;
    fix.east_m = trial.truth[i].east_m + f * (trial.truth[i + 1].east_m - trial.truth[i].east_m) + 0.5 * rng.Normal();
    fix.north_m =
        trial.truth[i].north_m + f * (trial.truth[i + 1].north_m - trial.truth[i].north_m) + 0.5 * rng.Normal();
    fix.h_acc_m = std::sqrt(2.0) * 0.5;
    trial.fixes.push_back(fix);
  }
  return trial;
}

TEST(SmootherDive, TheProjectionRecoversTheSpeedThroughTheWaterAndThePath) {
  const sim::SyntheticTrial trial = DiveTrial();
  const SmootherResult r = Smooth(trial.epochs, trial.fixes, smoother_test::White(), nullptr);
  EXPECT_TRUE(r.summary.converged) << r.summary.termination;
  EXPECT_NEAR(r.speed_model.m_mps_per_g, kM_mps_per_g, 0.03 * kM_mps_per_g);
  EXPECT_NEAR(r.speed_model.c_mps, kC_mps, 0.05);
  const double rms_m = Rms(r.track, trial);
  EXPECT_LT(rms_m, 1.0);

  // The same epochs taken as level: one line cannot be both the level and the diving speed, so the fit and the
  // path are worse. (Its m falls between the level 5 and the dives' 0.8 × 5: 4.29 when measured.)
  sim::SyntheticTrial level = trial;
  for (Epoch& e : level.epochs) e.depth_rate_mps = kNaN;
  const SmootherResult l = Smooth(level.epochs, level.fixes, smoother_test::White(), nullptr);
  const double rms_level_m = Rms(l.track, trial);
  EXPECT_LT(l.speed_model.m_mps_per_g, 0.95 * kM_mps_per_g);
  EXPECT_LT(3.0 * rms_m, rms_level_m) << "with depth " << rms_m << " m, level " << rms_level_m << " m";
}

TEST(SmootherDive, OdometryScalesADivingEpochByItsHorizontalFraction) {
  // At the weighting model (m, c) an epoch with depth rate 0.6·v moves 0.8 of a level one's m·A + c·B. v = 1.25 m/s
  // and ż = 0.75 m/s (a 3-4-5 triangle), and the VeDBA of 0.25 g that gives v at m = 4, c = 0.25, are exact in an
  // epoch's floats (core/types.h).
  const double v = 1.25, m_mps_per_g = 4.0, c_mps = 0.25;
  std::vector<Epoch> epochs(1);
  epochs[0].t_s = 0.0;
  epochs[0].dt_s = 2.0;
  epochs[0].vedba_g = 0.25F;
  ASSERT_EQ(m_mps_per_g * epochs[0].vedba_g + c_mps, v);
  epochs[0].heading_rad = 1.0;
  const graph_internal::WeightingModel weighting{m_mps_per_g, c_mps, 1.0};
  const graph_internal::Piece piece{0.0, 2.0, 0, false};
  const graph_internal::OdometrySums level =
      graph_internal::PieceSums(piece, epochs, weighting, smoother_test::White());
  epochs[0].depth_rate_mps = -0.6 * v;
  const graph_internal::OdometrySums dive =
      graph_internal::PieceSums(piece, epochs, weighting, smoother_test::White());
  EXPECT_NEAR((dive.Mean(m_mps_per_g, c_mps) - 0.8 * level.Mean(m_mps_per_g, c_mps)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(dive.Mean(m_mps_per_g, c_mps).norm(), 0.8 * v * 2.0, 1e-12);
  EXPECT_EQ(dive.q, level.q);  // The noise model stays at the speed through the water (docs/smoother.md).
}

}  // namespace
}  // namespace reckon
