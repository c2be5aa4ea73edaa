// The speed curve (graph/vedba_curve.h): the map itself, its fit against trials whose speed is a known function of
// VeDBA (sim/synthetic.h with a quadratic term), and what it is worth to the trained smoother.
#include "graph/vedba_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "graph/smoother.h"
#include "sim/synthetic.h"

namespace reckon {
namespace {

using sim::MakeTrial;
using sim::SyntheticOptions;
using sim::SyntheticTrial;

TEST(VedbaCurve, IsAPiecewiseLinearMapThatContinuesWithTheLinesSlope) {
  const VedbaCurve identity;
  EXPECT_TRUE(identity.IsIdentity());
  EXPECT_EQ(identity.Apply(0.37), 0.37);
  const VedbaCurve c{{0.1, 0.3, 0.5}, {0.05, 0.35, 0.45}};
  EXPECT_DOUBLE_EQ(c.Apply(0.1), 0.05);
  EXPECT_DOUBLE_EQ(c.Apply(0.2), 0.2);     // Halfway between 0.05 and 0.35.
  EXPECT_DOUBLE_EQ(c.Apply(0.4), 0.4);     // Halfway between 0.35 and 0.45.
  EXPECT_DOUBLE_EQ(c.Apply(0.05), 0.0);    // Slope 1 below the first knot.
  EXPECT_DOUBLE_EQ(c.Apply(0.7), 0.65);    // And above the last.
  EXPECT_TRUE(std::isnan(c.Apply(kNaN)));
  std::string error;
  EXPECT_TRUE(c.IsValid(&error));
  EXPECT_FALSE((VedbaCurve{{0.1}, {0.1}}).IsValid(&error));
  EXPECT_FALSE((VedbaCurve{{0.1, 0.1}, {0.1, 0.2}}).IsValid(&error));
  EXPECT_FALSE((VedbaCurve{{0.1, 0.2}, {0.1}}).IsValid(&error));
  EXPECT_FALSE((VedbaCurve{{0.1, 0.2}, {0.1, kNaN}}).IsValid(&error));
  SmootherOptions o;
  o.vedba_curve = VedbaCurve{{0.2, 0.1}, {0.1, 0.2}};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("vedba_curve"), std::string::npos) << error;
}

// An hour of 2 s epochs whose gait level changes every 2 minutes to a level drawn uniformly from 0.05–0.6 g (the
// synthetic trials of sim/synthetic.h have only two gaits, through which any curve is a line), each epoch's VeDBA
// the level plus 0.03 g of noise, the speed m·x + c + k·x² with 0.2 m/s of noise, exact fixes every second but for
// 0.5 m of white noise, and the magnetometer reading course − bias with 0.1 rad of noise.
struct CurvedTrial {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
};

constexpr double kM = 5.0, kC = 0.2, kBias = 0.3;

double TrueSpeed(double x, double k) { return kM * x + kC + k * x * x; }

CurvedTrial MakeCurvedTrial(double k, std::uint64_t seed) {
  sim::SyntheticRng rng(seed);
  CurvedTrial t;
  const double t0 = 1.7e9, dt = 2.0;
  double e = 0.0, n = 0.0, course = 1.0, level = 0.3;
  std::vector<double> te{t0}, pe{0.0}, pn{0.0};
  for (int i = 0; i < 1800; ++i) {
    if (i % 60 == 0) level = 0.05 + 0.55 * rng.Uniform();
    Epoch ep;
    ep.t_s = t0 + i * dt;
    ep.dt_s = dt;
    ep.vedba_g = std::max(0.01, level + 0.03 * rng.Normal());
    const double v = std::max(0.0, TrueSpeed(ep.vedba_g, k) + 0.2 * rng.Normal());
    course += 0.1 * rng.Normal();
    ep.heading_rad = WrapTwoPi(course - kBias + 0.1 * rng.Normal());
    e += v * dt * std::sin(course);
    n += v * dt * std::cos(course);
    t.epochs.push_back(ep);
    te.push_back(ep.t_s + dt);
    pe.push_back(e);
    pn.push_back(n);
  }
  for (std::size_t i = 0; i + 1 < te.size(); ++i) {  // Fixes at every second: epoch ends and midpoints.
    for (double f : {0.0, 0.5}) {
      LocalFix fix;
      fix.t_s = te[i] + f * dt;
      fix.east_m = pe[i] + f * (pe[i + 1] - pe[i]) + 0.5 * rng.Normal();
      fix.north_m = pn[i] + f * (pn[i + 1] - pn[i]) + 0.5 * rng.Normal();
      fix.h_acc_m = 0.7;
      t.fixes.push_back(fix);
    }
  }
  return t;
}

// 2D-RMS of a track's epoch-boundary points against the dense fixes at the same times (0.5 m of noise), metres.
double RmsAgainstFixes(const Track& track, const std::vector<LocalFix>& fixes) {
  double s = 0.0;
  std::size_t n = 0, j = 0;
  for (const TrackPoint& p : track.points) {
    while (j < fixes.size() && fixes[j].t_s < p.t_s) ++j;
    if (j == fixes.size() || fixes[j].t_s != p.t_s) continue;
    s += std::pow(p.east_m - fixes[j].east_m, 2) + std::pow(p.north_m - fixes[j].north_m, 2);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

VedbaCurveFit FitOn(const CurvedTrial& trial) {
  return FitVedbaCurve(trial.epochs, trial.fixes, {BiasSample{trial.fixes.front().t_s, kBias, kNaN}});
}

// Between 0.1 and 0.55 g the curve on its line must give the true mean speed at that gait level: the piecewise-
// linear approximation of the quadratic is good to a few cm/s with 3 or more bins, and an hour of 30 s windows pins
// each knot's speed to about 0.1 m/s.
constexpr double kSpeedTolerance_mps = 0.2;
const double kLevels[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.55};

TEST(VedbaCurve, RecoversASpeedThatIsNotALineInVedba) {
  const double k = 8.0;  // (m/s)/g²: 2.4 m/s above the line at 0.55 g.
  for (std::uint64_t seed : {1, 2, 3}) {
    const VedbaCurveFit fit = FitOn(MakeCurvedTrial(k, seed));
    ASSERT_GT(fit.bins, 1) << "seed " << seed;
    ASSERT_FALSE(fit.curve.IsIdentity());
    for (double x : kLevels) {
      EXPECT_NEAR(fit.line.Speed(fit.curve.Apply(x)), TrueSpeed(x, k), kSpeedTolerance_mps)
          << "seed " << seed << ", " << x;
    }
    // The chosen candidate scored best on the held-out halves, and better than the line.
    double chosen = kNaN;
    for (const VedbaCurveCandidate& c : fit.candidates) {
      if (c.bins == fit.bins) chosen = c.cv_rms_m;
    }
    for (const VedbaCurveCandidate& c : fit.candidates) EXPECT_GE(c.cv_rms_m, chosen) << c.bins << " bins";
    ASSERT_EQ(fit.candidates.front().bins, 1);
    EXPECT_GT(fit.candidates.front().cv_rms_m, chosen);
  }
}

TEST(VedbaCurve, WhatEverItChoosesOnALineIsThatLine) {
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const VedbaCurveFit fit = FitOn(MakeCurvedTrial(0.0, seed));
    if (fit.curve.IsIdentity()) continue;
    for (double x : kLevels) {
      EXPECT_NEAR(fit.line.Speed(fit.curve.Apply(x)), TrueSpeed(x, 0.0), kSpeedTolerance_mps)
          << "seed " << seed << ", " << x;
    }
  }
}

TEST(VedbaCurve, BendsTheGaitLevelNotEachEpoch) {
  // Two moving epochs of one stretch: both move by the same h(x̄) − x̄, so their difference keeps the line's slope.
  // Every VeDBA here, and every bent one, is a binary fraction that an epoch's float holds exactly (core/types.h).
  std::vector<Epoch> epochs;
  for (int i = 0; i < 5; ++i) epochs.push_back({1000.0 + 2.0 * i, 2.0F, 0.25F + 0.015625F * i, 0.0F, false});
  epochs.push_back({1010.0, 2.0F, 0.00390625F, 0.0F, true});  // Stationary: left as it is, not in the level.
  epochs.push_back({1100.0, 2.0F, 0.5F, 0.0F, false});        // After a gap: its own level.
  const std::vector<double> levels = GaitLevels(epochs);
  EXPECT_NEAR(levels[0], 0.28125, 1e-12);  // The mean of 0.25 ... 0.3125.
  EXPECT_NEAR(levels[5], 0.28125, 1e-12);
  EXPECT_NEAR(levels[6], 0.5, 1e-12);
  const VedbaCurve c{{0.0, 0.5, 1.0}, {0.0, 0.75, 1.0}};  // h(0.28125) = 0.421875, h(0.5) = 0.75.
  const std::vector<Epoch> bent = OnCurveScale(epochs, c);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(bent[i].vedba_g, epochs[i].vedba_g + 0.140625, 1e-12) << i;
  EXPECT_EQ(bent[5].vedba_g, 0.00390625F);
  EXPECT_NEAR(bent[6].vedba_g, 0.75, 1e-12);
  EXPECT_EQ(OnCurveScale(epochs, VedbaCurve{})[3].vedba_g, epochs[3].vedba_g);
}

TEST(VedbaCurve, TooFewEpochsKeepTheLine) {
  SyntheticOptions so;
  so.epochs = 40;
  so.fix_interval_s = 1.0;
  const SyntheticTrial trial = MakeTrial(so);
  const VedbaCurveFit fit =
      FitVedbaCurve(trial.epochs, trial.fixes, {BiasSample{trial.fixes.front().t_s, so.bias_rad, kNaN}});
  EXPECT_TRUE(fit.curve.IsIdentity());
  EXPECT_EQ(fit.bins, 1);
}

// What the curve is worth: an individual whose speed bends away from the line, trained on one dense trial, smoothed
// on others with a fix every 5 minutes. With the curve the trained smoother's track must be closer to the truth.
TEST(VedbaCurve, MakesTheTrainedSmootherBetterWhereTheSpeedBends) {
  const double k = 8.0;
  const SmootherOptions line;  // The default: the plain line.
  SmootherOptions curved;
  curved.fit_vedba_curve = true;
  const CurvedTrial training = MakeCurvedTrial(k, 11);
  const SmootherTraining with_line = TrainSmoother(training.epochs, training.fixes, line, "line");
  const SmootherTraining with_curve = TrainSmoother(training.epochs, training.fixes, curved, "curve");
  ASSERT_TRUE(with_line.curve.curve.IsIdentity());
  ASSERT_FALSE(with_curve.curve.curve.IsIdentity());
  int better = 0;
  double sum_line = 0.0, sum_curve = 0.0;
  for (std::uint64_t seed : {21, 22, 23, 24, 25}) {
    const CurvedTrial trial = MakeCurvedTrial(k, seed);
    std::vector<LocalFix> sparse;
    for (std::size_t i = 0; i < trial.fixes.size(); ++i) {
      if (i % 600 == 1) sparse.push_back(trial.fixes[i]);
    }
    SmootherOptions a = line, b = curved;
    ApplyTraining(with_line, 300.0, &a);
    ApplyTraining(with_curve, 300.0, &b);
    const double e_line = RmsAgainstFixes(Smooth(trial.epochs, sparse, a, &with_line.speed_model).track, trial.fixes);
    const double e_curve = RmsAgainstFixes(Smooth(trial.epochs, sparse, b, &with_curve.speed_model).track, trial.fixes);
    better += e_curve < e_line ? 1 : 0;
    sum_line += e_line;
    sum_curve += e_curve;
    std::printf("seed %llu: line %.2f m, curve %.2f m\n", static_cast<unsigned long long>(seed), e_line, e_curve);
  }
  EXPECT_GE(better, 4);
  EXPECT_LT(sum_curve, 0.8 * sum_line);
}

}  // namespace
}  // namespace reckon
