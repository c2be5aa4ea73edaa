// The collapsed smoother on synthetic trials: agreement with the per-epoch oracle, recovery of the speed model and
// bias, outliers, a turning collar, determinism, the mirror solution, bad input, and calibration of the 1-σ.
// Every trial is made in the test from a known path (sim/synthetic.h), so the truth is known exactly.
#include "graph/smoother.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "baselines/dcdr.h"
#include "core/error.h"
#include "core/prep/speed_model.h"
#include "graph/odometry.h"
#include "graph/per_epoch_smoother.h"
#include "sim/synthetic.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using sim::MakeTrial;
using sim::SyntheticOptions;
using sim::SyntheticTrial;

// The synthetic trials draw white speed and heading noise (sim/synthetic.h): the smoother is told so.
SmootherOptions White() {
  SmootherOptions o;
  o.speed_error_correlation_s = 0.0;
  o.heading_error_correlation_s = 0.0;
  return o;
}

// 2D-RMS of a track against the truth at epoch boundaries between the first and last fix, metres.
double Rms(const Track& track, const SyntheticTrial& trial) {
  double s = 0.0;
  std::size_t n = 0;
  const double t0 = trial.fixes.front().t_s, t1 = trial.fixes.back().t_s;
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    if (p.t_s < t0 || p.t_s > t1) continue;
    const TrackPoint& q = trial.truth[i];
    s += std::pow(p.east_m - q.east_m, 2) + std::pow(p.north_m - q.north_m, 2);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

// 2D-RMS of any track against the truth at epoch boundaries between the first and last fix, the track interpolated
// linearly in time (DESIGN.md, evaluation protocol), metres.
double RmsInterpolated(const Track& track, const SyntheticTrial& trial) {
  const auto& pts = track.points;
  double s = 0.0;
  std::size_t n = 0, j = 0;
  for (const TrackPoint& q : trial.truth) {
    if (q.t_s < trial.fixes.front().t_s || q.t_s > trial.fixes.back().t_s) continue;
    while (j + 2 < pts.size() && pts[j + 1].t_s <= q.t_s) ++j;
    const double f = std::clamp((q.t_s - pts[j].t_s) / (pts[j + 1].t_s - pts[j].t_s), 0.0, 1.0);
    const double e = pts[j].east_m + f * (pts[j + 1].east_m - pts[j].east_m);
    const double nn = pts[j].north_m + f * (pts[j + 1].north_m - pts[j].north_m);
    s += std::pow(e - q.east_m, 2) + std::pow(nn - q.north_m, 2);
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

// Fraction of truth points (between the first and last fix) inside the circle of radius 2·sigma_m.
void CountCoverage(const SmootherResult& r, const SyntheticTrial& trial, std::size_t* inside, std::size_t* total) {
  for (std::size_t i = 0; i < r.track.points.size(); ++i) {
    const TrackPoint& p = r.track.points[i];
    if (p.t_s < trial.fixes.front().t_s || p.t_s > trial.fixes.back().t_s) continue;
    const TrackPoint& q = trial.truth[i];
    ++*total;
    if (std::hypot(p.east_m - q.east_m, p.north_m - q.north_m) <= 2.0 * p.sigma_m) ++*inside;
  }
}

// A trial with everything the collapsing must handle: fixes inside epochs, stationary bouts, a sensor gap, module
// speed and course at the fixes, and one outlier.
SyntheticTrial RichSmallTrial() {
  SyntheticOptions so;
  so.epochs = 420;
  so.fix_interval_s = 97.3;
  so.stationary_probability = 0.01;
  so.speed_and_course = true;
  so.seed = 7;
  SyntheticTrial trial = MakeTrial(so);
  trial.epochs.erase(trial.epochs.begin() + 200, trial.epochs.begin() + 203);  // A 6 s gap.
  trial.fixes[4].east_m += 180.0;
  return trial;
}

TEST(Smoother, CollapsedAgreesWithPerEpochOracle) {
  // Marginalising the interior positions of the per-epoch problem gives the collapsed segment residuals exactly
  // (linear-Gaussian in those positions, same Gauss-Newton model), so the two differ only by where Ceres stops:
  // with function_tolerance 1e-12 the optimum moves by far less than a millimetre.
  constexpr double kPositionAgreement_m = 1e-3;
  constexpr double kSigmaAgreement_m = 1e-3;
  constexpr double kParameterAgreement = 1e-5;
  const SyntheticTrial trial = RichSmallTrial();
  const SmootherOptions options = White();
  const SmootherResult a = Smooth(trial.epochs, trial.fixes, options, nullptr);
  const SmootherResult b = SmoothPerEpoch(trial.epochs, trial.fixes, options, nullptr);
  EXPECT_EQ(a.summary.formulation, "collapsed");
  EXPECT_EQ(b.summary.formulation, "per-epoch");
  EXPECT_GT(a.summary.speed_residuals, 0u);
  EXPECT_GT(a.summary.course_residuals, 0u);
  ASSERT_EQ(a.track.points.size(), b.track.points.size());
  for (std::size_t i = 0; i < a.track.points.size(); ++i) {
    const TrackPoint& p = a.track.points[i];
    const TrackPoint& q = b.track.points[i];
    ASSERT_EQ(p.t_s, q.t_s);
    EXPECT_NEAR(p.east_m, q.east_m, kPositionAgreement_m) << "point " << i;
    EXPECT_NEAR(p.north_m, q.north_m, kPositionAgreement_m) << "point " << i;
    EXPECT_NEAR(p.sigma_m, q.sigma_m, kSigmaAgreement_m) << "point " << i;
  }
  EXPECT_NEAR(a.speed_model.m_mps_per_g, b.speed_model.m_mps_per_g, kParameterAgreement);
  EXPECT_NEAR(a.speed_model.c_mps, b.speed_model.c_mps, kParameterAgreement);
  EXPECT_NEAR(a.m_sigma_mps_per_g, b.m_sigma_mps_per_g, kParameterAgreement);
  EXPECT_NEAR(a.c_sigma_mps, b.c_sigma_mps, kParameterAgreement);
  ASSERT_EQ(a.bias.size(), b.bias.size());
  for (std::size_t k = 0; k < a.bias.size(); ++k) {
    EXPECT_NEAR(a.bias[k].bias_rad, b.bias[k].bias_rad, kParameterAgreement);
    EXPECT_NEAR(a.bias[k].sigma_rad, b.bias[k].sigma_rad, kParameterAgreement);
  }
  // The outlier test sees the same posterior (node, next and next-but-one covariance blocks) in both.
  constexpr double kInnovationAgreement = 1e-4;
  for (std::size_t k = 0; k < a.fixes.size(); ++k) {
    EXPECT_EQ(a.fixes[k].outlier, b.fixes[k].outlier) << "fix " << k;
    EXPECT_EQ(a.fixes[k].rejected, b.fixes[k].rejected) << "fix " << k;
    EXPECT_NEAR(a.fixes[k].innovation, b.fixes[k].innovation, kInnovationAgreement * (1.0 + a.fixes[k].innovation))
        << "fix " << k;
    EXPECT_NEAR(a.fixes[k].weight, b.fixes[k].weight, kInnovationAgreement) << "fix " << k;
  }
  EXPECT_NEAR(a.summary.final_cost, b.summary.final_cost, 1e-6 * a.summary.final_cost);
}

TEST(Smoother, RecoversSpeedModelAndBias) {
  // Six hours at 12 fixes per hour. The tolerances are about three times the spread of the estimates over seeds,
  // and the truth must also lie within 4 of the smoother's own 1-σ.
  constexpr double kRelativeMTolerance = 0.06;
  constexpr double kCTolerance_mps = 0.12;
  constexpr double kBiasTolerance_rad = 0.04;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    SyntheticOptions so;
    so.epochs = 10800;
    so.m_mps_per_g = 6.0;
    so.c_mps = 0.3;
    so.bias_rad = -0.5;
    so.seed = seed;
    const SyntheticTrial trial = MakeTrial(so);
    const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
    EXPECT_TRUE(r.summary.converged) << r.summary.termination;
    EXPECT_TRUE(r.summary.self_calibrated);
    EXPECT_NEAR(r.speed_model.m_mps_per_g, so.m_mps_per_g, kRelativeMTolerance * so.m_mps_per_g) << seed;
    EXPECT_NEAR(r.speed_model.c_mps, so.c_mps, kCTolerance_mps) << seed;
    EXPECT_LT(std::abs(r.speed_model.m_mps_per_g - so.m_mps_per_g), 4.0 * r.m_sigma_mps_per_g) << seed;
    EXPECT_LT(std::abs(r.speed_model.c_mps - so.c_mps), 4.0 * r.c_sigma_mps) << seed;
    for (const BiasSample& b : r.bias) EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad), 0.0, kBiasTolerance_rad) << seed;
  }
}

TEST(Smoother, TrainingByDisplacementIsFreeOfTheSpeedMagnitudeBias) {
  // A training trial with fixes every 2 s (errors correlated as the smoother assumes), and every GPS speed, at the
  // epochs and at the fixes, measured as a magnitude with 0.6 m/s of noise per axis, as a module's Doppler speed is:
  // |v + n| > v on average, most at low speed, so the paper's regression of speed on VeDBA comes out with c too high
  // and m too low. The smoother's fit to displacement sees the position noise as zero-mean vectors and must recover
  // the true line within the tolerances of RecoversSpeedModelAndBias (the biased module speeds at the fixes must
  // not pull it back).
  constexpr double kRelativeMTolerance = 0.06;
  constexpr double kCTolerance_mps = 0.12;
  constexpr double kSpeedNoisePerAxis_mps = 0.6;  // A collar module's Doppler speed near walking pace (sAcc ~1 m/s).
  constexpr double kBiasShareLeft = 0.25;         // At most this share of the regression's bias in c may remain.
  for (std::uint64_t seed : {21u, 22u}) {
    SyntheticOptions so;
    so.epochs = 1800;
    so.fix_interval_s = 2.0;
    so.h_acc_m = 1.0;
    so.fix_error_correlation_s = White().fix_error_correlation_s;
    so.speed_and_course = true;
    so.m_mps_per_g = 6.0;
    so.c_mps = 0.3;
    so.seed = seed;
    SyntheticTrial trial = MakeTrial(so);
    sim::SyntheticRng noise(seed + 1000);
    const auto magnitude = [&](double v) {
      return std::hypot(v + kSpeedNoisePerAxis_mps * noise.Normal(), kSpeedNoisePerAxis_mps * noise.Normal());
    };
    for (Epoch& e : trial.epochs) e.gps_speed_mps = magnitude(e.gps_speed_mps);
    for (LocalFix& f : trial.fixes) f.speed_mps = magnitude(f.speed_mps);
    trial.epochs[100].heading_rad = kNaN;  // A sensor fault: not one of the epochs used.
    const SpeedModel regression = FitSpeedModel(trial.epochs, "synthetic");
    const SpeedModel trained = TrainSpeedModelByDisplacement(trial.epochs, trial.fixes, White(), "synthetic");
    std::printf("seed %d: regression m %.2f c %.2f; by displacement m %.2f c %.2f (true 6.00, 0.30)\n",
                static_cast<int>(seed), regression.m_mps_per_g, regression.c_mps, trained.m_mps_per_g, trained.c_mps);
    EXPECT_NEAR(trained.m_mps_per_g, so.m_mps_per_g, kRelativeMTolerance * so.m_mps_per_g) << seed;
    EXPECT_NEAR(trained.c_mps, so.c_mps, kCTolerance_mps) << seed;
    // The bias the training avoids, and how much of it is left.
    EXPECT_GT(regression.c_mps - so.c_mps, kCTolerance_mps) << seed;
    EXPECT_LT(std::abs(trained.c_mps - so.c_mps), kBiasShareLeft * (regression.c_mps - so.c_mps)) << seed;
    EXPECT_EQ(trained.n, trial.epochs.size() - 1);
  }
  // A training deployment the smoother cannot run on is refused, naming it.
  const SyntheticTrial one = MakeTrial(SyntheticOptions{});
  const std::string error =
      test::ErrorOf([&] { TrainSpeedModelByDisplacement(one.epochs, {one.fixes.front()}, White(), "dog7-t2"); });
  EXPECT_TRUE(test::Contains(error, "dog7-t2")) << error;
}

TEST(Smoother, OutliersDoNotPullTheTrackAndAreFlagged) {
  SyntheticOptions so;
  so.epochs = 7200;  // 4 h, 48 fixes.
  so.seed = 21;
  const SyntheticTrial clean = MakeTrial(so);
  SyntheticTrial dirty = clean;
  // 100-500 m, in different directions, on 5 of 48 fixes.
  const std::vector<std::size_t> bad = {3, 11, 20, 33, 41};
  const std::vector<double> dist = {100.0, 230.0, 500.0, 160.0, 370.0};
  for (std::size_t j = 0; j < bad.size(); ++j) {
    dirty.fixes[bad[j]].east_m += dist[j] * std::cos(1.3 * static_cast<double>(j));
    dirty.fixes[bad[j]].north_m += dist[j] * std::sin(1.3 * static_cast<double>(j));
  }
  const SmootherResult rc = Smooth(clean.epochs, clean.fixes, White(), nullptr);
  const SmootherResult rd = Smooth(dirty.epochs, dirty.fixes, White(), nullptr);
  const double rms_clean = Rms(rc.track, clean), rms_dirty = Rms(rd.track, clean);
  // Losing 5 of 48 fixes costs a little accuracy; being pulled 100-500 m would cost tens of metres.
  constexpr double kAllowedGrowth = 1.2;
  EXPECT_LT(rms_dirty, kAllowedGrowth * rms_clean) << rms_clean << " -> " << rms_dirty;
  std::size_t flagged = 0;
  for (std::size_t k = 0; k < rd.fixes.size(); ++k) {
    const bool injected = std::find(bad.begin(), bad.end(), k) != bad.end();
    if (injected) {
      EXPECT_TRUE(rd.fixes[k].outlier) << "fix " << k;
      EXPECT_LT(rd.fixes[k].weight, 0.05) << "fix " << k;
    }
    if (rd.fixes[k].outlier) ++flagged;
  }
  EXPECT_EQ(flagged, bad.size());
  EXPECT_EQ(rd.summary.outliers, bad.size());
  EXPECT_EQ(rc.summary.outliers, 0u);
  // The track passes within a few metres of the true position at each outlier's time, not near the outlier.
  for (std::size_t k : bad) {
    const double t = dirty.fixes[k].t_s;
    const TrackPoint truth = sim::TruthAt(clean, t);
    const TrackPoint& fix_est = *std::lower_bound(rd.track.points.begin(), rd.track.points.end(), t,
                                                  [](const TrackPoint& p, double x) { return p.t_s < x; });
    EXPECT_LT(std::hypot(fix_est.east_m - truth.east_m, fix_est.north_m - truth.north_m), 30.0) << "fix " << k;
  }
}

TEST(Smoother, FollowsACollarTurningOnTheNeck) {
  // A 30° turn halfway through a 4 h trial. The random walk lets the bias move between fixes, and the fixes on
  // either side of the turn share it out, so it is judged three fixes (15 min) away from the turn on either side.
  constexpr double kBiasTolerance_rad = 0.06;  // ≈ 3.4°, against a 30° (0.52 rad) step.
  SyntheticOptions so;
  so.epochs = 7200;
  so.bias_rad = 0.2;
  so.bias_jump_rad = 30.0 * kPi / 180.0;
  so.seed = 31;
  const SyntheticTrial trial = MakeTrial(so);
  const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
  const double t_jump = trial.epochs.front().t_s + so.jump_fraction * so.epochs * so.dt_s;
  std::size_t before = 0, after = 0;
  for (const BiasSample& b : r.bias) {
    if (b.t_s < t_jump - 3 * so.fix_interval_s) {
      EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad), 0.0, kBiasTolerance_rad) << b.t_s - t_jump;
      ++before;
    } else if (b.t_s > t_jump + 3 * so.fix_interval_s) {
      EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad - so.bias_jump_rad), 0.0, kBiasTolerance_rad) << b.t_s - t_jump;
      ++after;
    }
  }
  EXPECT_GT(before, 10u);
  EXPECT_GT(after, 10u);
  // A constant-bias smoother (random walk pinned) cannot follow, and does worse.
  SmootherOptions pinned = White();
  pinned.bias_random_walk_rad_per_sqrt_s = 1e-7;
  const SmootherResult p = Smooth(trial.epochs, trial.fixes, pinned, nullptr);
  EXPECT_LT(Rms(r.track, trial), Rms(p.track, trial));
}

TEST(Smoother, IdenticalForAnyThreadCount) {
  SyntheticOptions so;
  so.epochs = 43200;  // One day, 288 fixes: enough segments for every thread to get work.
  so.seed = 41;
  const SyntheticTrial trial = MakeTrial(so);
  SmootherOptions one = White();
  one.num_threads = 1;
  const SmootherResult r1 = Smooth(trial.epochs, trial.fixes, one, nullptr);
  for (int threads : {2, 3, 4}) {
    SmootherOptions many = White();
    many.num_threads = threads;
    const SmootherResult rn = Smooth(trial.epochs, trial.fixes, many, nullptr);
    ASSERT_EQ(r1.track.points.size(), rn.track.points.size());
    EXPECT_EQ(0,
              std::memcmp(r1.track.points.data(), rn.track.points.data(), r1.track.points.size() * sizeof(TrackPoint)))
        << threads << " threads";
    EXPECT_EQ(r1.speed_model.m_mps_per_g, rn.speed_model.m_mps_per_g);
    EXPECT_EQ(r1.speed_model.c_mps, rn.speed_model.c_mps);
    EXPECT_EQ(r1.summary.final_cost, rn.summary.final_cost);
  }
}

TEST(Smoother, MirrorSolutionIsNotReached) {
  // Negative speed with the heading turned by π fits odometry as well as the truth. The initialiser's closed form
  // returns m = |m·e^{ib}| > 0 and the solver works on log m, so neither can produce it; this checks the end result
  // over true biases all around the circle (including near π, where a zero-bias fit would give m < 0), with and
  // without a prior, and from the initialiser's fallback start.
  constexpr double kBiasTolerance_rad = 0.1;
  constexpr double kRelativeMTolerance = 0.15;
  // Biases anywhere on the circle: the mounting is unknown, so the bias prior is the wide one the options name
  // for that case (the default 0.1 rad would, rightly, not believe a collar worn back to front).
  SmootherOptions unknown_mounting = White();
  unknown_mounting.bias_prior_sigma_rad = 1.0;
  for (int i = 0; i < 12; ++i) {
    SyntheticOptions so;
    so.epochs = 1800;
    so.bias_rad = WrapPi(-kPi + 0.05 + i * (2.0 * kPi / 12.0));
    so.seed = 100 + i;
    const SyntheticTrial trial = MakeTrial(so);
    const SpeedModel prior{so.m_mps_per_g * 1.3, 0.0, kNaN, 0};
    for (const SpeedModel* p : {static_cast<const SpeedModel*>(nullptr), &prior}) {
      const SmootherResult r = Smooth(trial.epochs, trial.fixes, unknown_mounting, p);
      EXPECT_GT(r.summary.init_m_mps_per_g, 0.0);
      EXPECT_NEAR(WrapPi(r.summary.init_bias_rad - so.bias_rad), 0.0, 0.3) << "init, bias " << so.bias_rad;
      EXPECT_NEAR(r.speed_model.m_mps_per_g, so.m_mps_per_g, kRelativeMTolerance * so.m_mps_per_g) << so.bias_rad;
      for (const BiasSample& b : r.bias) EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad), 0.0, kBiasTolerance_rad);
    }
  }
  // Fallback start: VeDBA that never varies makes A and B parallel, the closed form singular. The DR speed is then
  // wrong by gait (the truth's VeDBA did vary), which the bias walk partly absorbs, so only "not the mirror" (π away)
  // is asked of the bias here.
  constexpr double kNotMirrorTolerance_rad = 0.5;
  SyntheticOptions so;
  so.epochs = 1800;
  so.bias_rad = 2.8;
  so.stationary_probability = 0.0;
  SyntheticTrial trial = MakeTrial(so);
  for (Epoch& e : trial.epochs) e.vedba_g = 0.3;
  const SpeedModel prior{5.0, 0.2, kNaN, 0};
  const SmootherResult r = Smooth(trial.epochs, trial.fixes, unknown_mounting, &prior);
  EXPECT_NE(r.summary.initialiser.find("fell back"), std::string::npos) << r.summary.initialiser;
  // Self-calibrated on the same data: the speed (all in c·B now) must stay forward, not flip to c < 0.
  const SmootherResult rs = Smooth(trial.epochs, trial.fixes, unknown_mounting, nullptr);
  EXPECT_GT(rs.speed_model.Speed(0.3), 0.0);
  for (const BiasSample& b : rs.bias) EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad), 0.0, kNotMirrorTolerance_rad);
  EXPECT_GT(r.speed_model.m_mps_per_g, 0.0);
  for (const BiasSample& b : r.bias) EXPECT_NEAR(WrapPi(b.bias_rad - so.bias_rad), 0.0, kNotMirrorTolerance_rad);
}

TEST(Smoother, BeatsDcdrWithANoisyFix) {
  // Both get the same epochs and fixes, and DCDR (baselines/dcdr.h, the paper's linear drift correction) even gets
  // the true speed model. The collar reads 17° off true north (declination + mounting) and one fix is 60 m off:
  // DCDR passes through every fix and spreads each segment's error linearly; the smoother estimates the bias and
  // weighs the fix against the odometry.
  constexpr double kRequiredRatio = 0.7;  // The target at 12 fixes per hour.
  SyntheticOptions so;
  so.epochs = 3600;
  so.bias_rad = 0.3;
  so.seed = 51;
  SyntheticTrial trial = MakeTrial(so);
  trial.fixes[10].east_m += 60.0;
  const SpeedModel truth_model{so.m_mps_per_g, so.c_mps, kNaN, 0};
  DcdrSummary dcdr_summary;
  const double rms_dcdr = RmsInterpolated(Dcdr(trial.epochs, truth_model, trial.fixes, &dcdr_summary), trial);
  const SmootherResult selfcal = Smooth(trial.epochs, trial.fixes, White(), nullptr);
  const double rms_selfcal = RmsInterpolated(selfcal.track, trial);
  const double rms_prior = RmsInterpolated(Smooth(trial.epochs, trial.fixes, White(), &truth_model).track, trial);
  std::printf("2D-RMS: DCDR %.2f m, smoother self-calibrated %.2f m, with prior %.2f m\n", rms_dcdr, rms_selfcal,
              rms_prior);
  EXPECT_TRUE(selfcal.fixes[10].outlier);
  EXPECT_LT(rms_selfcal, kRequiredRatio * rms_dcdr);
  EXPECT_LT(rms_prior, kRequiredRatio * rms_dcdr);
}

TEST(Smoother, NoWorseThanDcdrOnWhiteNoise) {
  // No bias, no outlier, noise exactly white: DCDR with the true speed model is then close to the optimal bridge,
  // so the smoother (self-calibrated) can only tie; it must not lose.
  constexpr double kAllowedRatio = 1.02;
  SyntheticOptions so;
  so.epochs = 3600;
  so.bias_rad = 0.0;
  so.seed = 52;
  const SyntheticTrial trial = MakeTrial(so);
  const SpeedModel truth_model{so.m_mps_per_g, so.c_mps, kNaN, 0};
  DcdrSummary dcdr_summary;
  const double rms_dcdr = RmsInterpolated(Dcdr(trial.epochs, truth_model, trial.fixes, &dcdr_summary), trial);
  const double rms_smoother = RmsInterpolated(Smooth(trial.epochs, trial.fixes, White(), nullptr).track, trial);
  std::printf("2D-RMS, white noise only: DCDR %.2f m, smoother %.2f m\n", rms_dcdr, rms_smoother);
  EXPECT_LT(rms_smoother, kAllowedRatio * rms_dcdr);
}

TEST(Smoother, UncertaintyIsCalibrated) {
  // Over ten 2 h trials, the fraction of true positions inside the 2·sigma_m circle (2DRMS). A correct Gaussian
  // gives 95.4 % (flat error ellipse) to 98.2 % (round); the issue asks for 85-99 %.
  std::size_t inside = 0, total = 0;
  for (std::uint64_t seed = 61; seed < 71; ++seed) {
    SyntheticOptions so;
    so.epochs = 3600;
    so.seed = seed;
    const SyntheticTrial trial = MakeTrial(so);
    CountCoverage(Smooth(trial.epochs, trial.fixes, White(), nullptr), trial, &inside, &total);
  }
  const double fraction = static_cast<double>(inside) / static_cast<double>(total);
  std::printf("fraction of true positions within 2 sigma: %.3f (%zu of %zu)\n", fraction, inside, total);
  EXPECT_GE(fraction, 0.85);
  EXPECT_LE(fraction, 0.99);
}

// A trial whose DR noise is twice the σ of White(): speed 0.4 m/s + 30 %, heading 0.3 rad (4× the variance).
SyntheticOptions NoisierThanConfigured(std::size_t epochs, std::uint64_t seed) {
  SyntheticOptions so;
  so.epochs = epochs;
  so.speed_sigma_mps = 0.4;
  so.speed_sigma_fraction = 0.3;
  so.heading_sigma_rad = 0.3;
  so.seed = seed;
  return so;
}

TEST(Smoother, LearnsTheOdometryNoiseLevel) {
  // The trials' DR noise has twice the σ the smoother is configured with (4× the variance). The variance factor
  // must find that from the fixes, and the 1-σ must stay calibrated. Tolerance: the factor is a median over ~70
  // innovations per trial, good to about ±40 %.
  constexpr double kTrueFactor = 4.0;
  std::size_t inside = 0, total = 0;
  for (std::uint64_t seed = 81; seed < 85; ++seed) {
    const SyntheticOptions so = NoisierThanConfigured(10800, seed);
    const SyntheticTrial trial = MakeTrial(so);
    const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
    EXPECT_GT(r.summary.noise_scale, kTrueFactor / 1.6) << seed;
    EXPECT_LT(r.summary.noise_scale, kTrueFactor * 1.6) << seed;
    CountCoverage(r, trial, &inside, &total);
  }
  const double fraction = static_cast<double>(inside) / static_cast<double>(total);
  EXPECT_GE(fraction, 0.85);
  EXPECT_LE(fraction, 0.99);
  // Without the factor the smoother believes its DR too much and the 2-σ region misses far more often.
  std::size_t inside_fixed = 0, total_fixed = 0;
  SmootherOptions fixed = White();
  fixed.estimate_noise_scale = false;
  for (std::uint64_t seed = 81; seed < 85; ++seed) {
    const SyntheticOptions so = NoisierThanConfigured(10800, seed);
    const SyntheticTrial trial = MakeTrial(so);
    CountCoverage(Smooth(trial.epochs, trial.fixes, fixed, nullptr), trial, &inside_fixed, &total_fixed);
  }
  EXPECT_LT(static_cast<double>(inside_fixed) / static_cast<double>(total_fixed), fraction);
  std::printf("coverage with the learnt factor %.3f, without %.3f\n", fraction,
              static_cast<double>(inside_fixed) / static_cast<double>(total_fixed));
}

TEST(Smoother, DenseFixesWithSharedErrorsDoNotTalkTheNoiseLevelDown) {
  // Fixes every 10 s whose errors are correlated over 60 s (as GNSS errors are), and DR noise twice the configured
  // σ. Neighbouring fixes share their error, so closures between them and leave-one-out innovations understate DR's
  // error; spans of at least fix_error_correlation_s (120 s) must still find the factor of 4, within the same
  // ×/÷1.6 as LearnsTheOdometryNoiseLevel. With the spans switched off the estimate runs low.
  constexpr double kTrueFactor = 4.0;
  for (std::uint64_t seed = 91; seed < 94; ++seed) {
    SyntheticOptions so = NoisierThanConfigured(3600, seed);
    so.fix_interval_s = 10.0;
    so.fix_error_correlation_s = 60.0;
    const SyntheticTrial trial = MakeTrial(so);
    const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
    SmootherOptions white_fixes = White();
    white_fixes.fix_error_correlation_s = 0.0;
    const SmootherResult w = Smooth(trial.epochs, trial.fixes, white_fixes, nullptr);
    std::printf("seed %d: factor %.2f with 120 s spans, %.2f treating the fixes as white; 2D-RMS %.2f / %.2f m\n",
                static_cast<int>(seed), r.summary.noise_scale, w.summary.noise_scale, Rms(r.track, trial),
                Rms(w.track, trial));
    EXPECT_GT(r.summary.noise_scale, kTrueFactor / 1.6) << seed;
    EXPECT_LT(r.summary.noise_scale, kTrueFactor * 1.6) << seed;
    EXPECT_LT(w.summary.noise_scale, r.summary.noise_scale) << seed;
    EXPECT_LT(Rms(r.track, trial), Rms(w.track, trial)) << seed;  // Over-trusted DR costs accuracy too.
  }
}

TEST(Smoother, DenseFixesWithSharedErrorsKeepTheUncertaintyCalibrated) {
  // Fixes every 10 s whose errors follow a first-order Gauss–Markov process with the default correlation time
  // (120 s: ρ = 0.92 between neighbours). Modelled as shared, the 2-σ circle holds 85–99 % of the true positions, as
  // in UncertaintyIsCalibrated; treated as independent, 12 neighbouring fixes seem to average their common error
  // away and the circle is too small.
  std::size_t inside = 0, total = 0, inside_white = 0, total_white = 0;
  SmootherOptions independent = White();
  independent.correlate_fix_errors = false;
  for (std::uint64_t seed = 101; seed < 107; ++seed) {
    SyntheticOptions so;
    so.epochs = 1800;
    so.fix_interval_s = 10.0;
    so.fix_error_correlation_s = White().fix_error_correlation_s;
    so.seed = seed;
    const SyntheticTrial trial = MakeTrial(so);
    CountCoverage(Smooth(trial.epochs, trial.fixes, White(), nullptr), trial, &inside, &total);
    CountCoverage(Smooth(trial.epochs, trial.fixes, independent, nullptr), trial, &inside_white, &total_white);
  }
  const double fraction = static_cast<double>(inside) / static_cast<double>(total);
  const double fraction_white = static_cast<double>(inside_white) / static_cast<double>(total_white);
  std::printf("dense correlated fixes, share within 2 sigma: %.3f modelled, %.3f as independent\n", fraction,
              fraction_white);
  EXPECT_GE(fraction, 0.85);
  EXPECT_LE(fraction, 0.99);
  EXPECT_LT(fraction_white, 0.85);
}

TEST(Smoother, AMultipathJumpAmongDenseSharedErrorFixesIsFlagged) {
  // Fixes every 5 s whose errors share a 120 s Gauss–Markov process (ρ = 0.96 between neighbours, as at 720 fixes/h),
  // and one fix displaced by 6σ (12 m, a multipath jump). Its neighbours carry nearly its error, so the leave-one-out
  // test must use them: the jump stands out far beyond the 4σ threshold, and it alone is flagged (its neighbours,
  // whose predictions it spoils, are not). Without the jump, and with the DR noise level the trial was
  // drawn with (no variance factor, whose estimate from ~30 closures varies ×/÷1.7 between seeds), the innovations
  // are a χ with 2 degrees of freedom: mean z² = 2, here within ±30 % (measured 1.6–1.8; the statistic is a little
  // conservative).
  constexpr double kJumpSigmas = 6.0;
  constexpr double kMeanZ2Tolerance = 1.3;  // ×/÷
  constexpr double kJumpWeightMax = 0.2;    // Cauchy weight at a whitened residual above ~6σ is below 0.2.
  SmootherOptions fixed_level = White();
  fixed_level.estimate_noise_scale = false;
  for (std::uint64_t seed : {31u, 32u}) {
    SyntheticOptions so;
    so.epochs = 1800;
    so.fix_interval_s = 5.0;
    so.h_acc_m = 2.0;
    so.fix_error_correlation_s = White().fix_error_correlation_s;
    so.seed = seed;
    SyntheticTrial trial = MakeTrial(so);
    const SmootherResult clean = Smooth(trial.epochs, trial.fixes, fixed_level, nullptr);
    double mean_z2 = 0.0;
    for (const FixResidual& f : clean.fixes) mean_z2 += f.innovation * f.innovation / clean.fixes.size();
    const std::size_t jumped = trial.fixes.size() / 2;
    trial.fixes[jumped].east_m += kJumpSigmas * so.h_acc_m;
    const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
    std::printf("seed %d: jumped fix innovation %.1f sigma, %zu flagged; clean trial mean z^2 %.2f (chi2_2: 2)\n",
                static_cast<int>(seed), r.fixes[jumped].innovation, r.summary.outliers, mean_z2);
    EXPECT_GT(r.fixes[jumped].innovation, 2.0 * White().outlier_threshold_sigma) << seed;
    EXPECT_TRUE(r.fixes[jumped].outlier) << seed;
    EXPECT_EQ(r.summary.outliers, 1u) << seed;
    // Kept in the solve (it is not gross: RejectOutliers), but the robust loss on its whitened block all but
    // ignores it.
    EXPECT_FALSE(r.fixes[jumped].rejected) << seed;
    EXPECT_GT(r.fixes[jumped].weight, 0.0) << seed;
    EXPECT_LT(r.fixes[jumped].weight, kJumpWeightMax) << seed;
    EXPECT_GT(mean_z2, 2.0 / kMeanZ2Tolerance) << seed;
    EXPECT_LT(mean_z2, 2.0 * kMeanZ2Tolerance) << seed;
  }
}

TEST(Smoother, SigmaIsSmallestAtFixesAndGrowsBetween) {
  SyntheticOptions so;
  so.epochs = 900;
  so.fix_offset_s = 0.0;  // Fixes on epoch boundaries, so a track point sits exactly at each fix.
  const SyntheticTrial trial = MakeTrial(so);
  const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
  const auto at = [&](double t) {
    return std::lower_bound(r.track.points.begin(), r.track.points.end(), t,
                            [](const TrackPoint& p, double x) { return p.t_s < x; })
        ->sigma_m;
  };
  const double s_fix = at(trial.fixes[1].t_s);
  const double s_mid = at(0.5 * (trial.fixes[1].t_s + trial.fixes[2].t_s));
  EXPECT_LT(s_fix, std::sqrt(2.0) * so.h_acc_m);  // The fix alone would give sqrt(2)·h_acc (DRMS).
  EXPECT_GT(s_mid, s_fix);
}

TEST(Smoother, OneFixWithPriorAndFixesOutsideTheEpochs) {
  SyntheticOptions so;
  so.epochs = 300;
  SyntheticTrial trial = MakeTrial(so);
  std::vector<LocalFix> fixes = {trial.fixes[1]};
  LocalFix late = trial.fixes[1];
  late.t_s = SpanEnd(trial.epochs) + 100.0;
  fixes.push_back(late);
  const SpeedModel prior{so.m_mps_per_g, so.c_mps, kNaN, 0};
  const SmootherResult r = Smooth(trial.epochs, fixes, White(), &prior);
  EXPECT_EQ(r.summary.fixes_used, 1u);
  EXPECT_EQ(r.summary.fixes_outside, 1u);
  EXPECT_FALSE(r.fixes[1].used);
  EXPECT_EQ(r.track.points.size(), trial.epochs.size() + 1);
  EXPECT_THROW(Smooth(trial.epochs, fixes, White(), nullptr), InputError);  // Self-calibration: needs 2.
}

// Runs Smooth and returns the InputError's message ("" if none was thrown).
std::string ErrorOf(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes,
                    const SmootherOptions& options = White(), const SpeedModel* prior = nullptr) {
  try {
    Smooth(epochs, fixes, options, prior);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Smoother, BadInputIsAnInputErrorThatSaysWhatToDo) {
  SyntheticOptions so;
  so.epochs = 300;
  const SyntheticTrial trial = MakeTrial(so);
  const auto contains = [](const std::string& s, const char* what) { return s.find(what) != std::string::npos; };

  EXPECT_TRUE(contains(ErrorOf(trial.epochs, {}), "no GPS fixes"));
  EXPECT_TRUE(contains(ErrorOf({}, trial.fixes), "no epochs"));

  std::vector<Epoch> unsorted = trial.epochs;
  std::swap(unsorted[10], unsorted[11]);
  const std::string e1 = ErrorOf(unsorted, trial.fixes);
  EXPECT_TRUE(contains(e1, "epoch 11") && contains(e1, "sort")) << e1;

  std::vector<Epoch> overlapping = trial.epochs;
  overlapping[5].t_s -= 1.0;
  EXPECT_TRUE(contains(ErrorOf(overlapping, trial.fixes), "must not overlap"));

  std::vector<Epoch> negative_vedba = trial.epochs;
  negative_vedba[7].vedba_g = -0.1;
  EXPECT_TRUE(contains(ErrorOf(negative_vedba, trial.fixes), "epoch 7"));

  // An undefined heading or VeDBA is not an error but a gap (documented in Smooth): it is counted, and the solve
  // still passes near every fix.
  std::vector<Epoch> nan_heading = trial.epochs;
  nan_heading[7].heading_rad = kNaN;
  nan_heading[8].vedba_g = kNaN;
  const SmootherResult gapped = Smooth(nan_heading, trial.fixes, SmootherOptions{}, nullptr);
  EXPECT_EQ(gapped.summary.epochs_without_odometry, 2u);
  EXPECT_EQ(gapped.summary.epochs, trial.epochs.size() - 2);

  std::vector<LocalFix> unsorted_fixes = trial.fixes;
  std::swap(unsorted_fixes[0], unsorted_fixes[1]);
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, unsorted_fixes), "strictly increasing"));

  std::vector<LocalFix> nan_fix = trial.fixes;
  nan_fix[1].north_m = kNaN;
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, nan_fix), "fix 1"));

  std::vector<LocalFix> far_fixes = trial.fixes;
  for (LocalFix& f : far_fixes) f.t_s += 1e6;
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, far_fixes), "one clock"));

  SmootherOptions bad_options;
  bad_options.heading_sigma_rad = -1.0;
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, trial.fixes, bad_options), "heading_sigma_rad"));

  const SpeedModel negative{-3.0, 0.1, kNaN, 0};
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, trial.fixes, White(), &negative), "m must be > 0"));
}

TEST(SmootherOptions, DefaultsAreValidAndEachRangeIsChecked) {
  std::string error;
  EXPECT_TRUE(SmootherOptions{}.IsValid(&error)) << error;
  SmootherOptions o;
  o.num_threads = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("num_threads"), std::string::npos);
  o = SmootherOptions{};
  o.robust_scale_sigma = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("robust_scale_sigma"), std::string::npos);
  o = SmootherOptions{};
  o.weight_passes = 0;
  EXPECT_FALSE(o.IsValid(&error));
  o = SmootherOptions{};
  o.fix_sigma_floor_m = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  o = SmootherOptions{};
  o.fix_error_correlation_s = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("fix_error_correlation_s"), std::string::npos);
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

// A 9-minute walk east then north with 5 fixes 2 minutes apart (30 per hour), its magnetometer disturbed by 0.8 rad
// for the 2 minutes before the corner, so that DR cuts the corner by over 100 m: as the real phone walk where a
// genuine fix at the corner was rejected and the track passed 50 m from it. The fixes are exact (h_acc 2 m).
struct CornerWalk {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
};
CornerWalk MakeCornerWalk() {
  constexpr double kT0 = 1.7e9, kSpeed = 1.4, kCorner_s = 270.0, kDisturbance_rad = 0.8;
  CornerWalk w;
  for (int i = 0; i < 270; ++i) {
    Epoch e;
    e.t_s = kT0 + 2.0 * i;
    e.vedba_g = (kSpeed - 0.2) / 5.0;  // v = 5·VeDBA + 0.2
    const double t = 2.0 * i;
    e.heading_rad = t < kCorner_s ? kPi / 2 : 0.0;
    if (t >= kCorner_s - 120.0 && t < kCorner_s) e.heading_rad += kDisturbance_rad;
    w.epochs.push_back(e);
  }
  for (double t : {1.0, 121.0, 241.0, 361.0, 481.0}) {
    LocalFix f;
    f.t_s = kT0 + t;
    f.east_m = kSpeed * std::min(t, kCorner_s);
    f.north_m = kSpeed * std::max(0.0, t - kCorner_s);
    f.h_acc_m = 2.0;
    w.fixes.push_back(f);
  }
  return w;
}

TEST(Smoother, AFixThatDisagreesWithDeadReckoningAtACornerIsKept) {
  const CornerWalk w = MakeCornerWalk();
  const SpeedModel prior{5.0, 0.2, kNaN, 0};
  const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &prior);
  ASSERT_EQ(r.fixes.size(), 5u);
  // The fix before the corner disagrees with DR far beyond the threshold (the leave-one-out test alone would reject
  // it), but its neighbours disagree with each other through DR just as much: DR is at fault, and the fix stays.
  EXPECT_GT(r.fixes[2].innovation, SmootherOptions{}.outlier_threshold_sigma);
  for (const FixResidual& f : r.fixes) EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
  // So the track goes through the corner's fix instead of cutting the corner (the real walk: 50 m off).
  constexpr double kThroughTheFix_m = 5.0;
  EXPECT_LT(std::hypot(r.fixes[2].east_m, r.fixes[2].north_m), kThroughTheFix_m);
}

TEST(Smoother, AnIsolatedOutlierAmongNeighboursThatAgreeIsStillRejected) {
  // The same walk without the disturbance, and the fix before the corner displaced 80 m: its neighbours agree
  // through DR, so the redundancy is there and the fix is left out.
  CornerWalk w = MakeCornerWalk();
  for (Epoch& e : w.epochs) e.heading_rad = e.t_s - w.epochs.front().t_s < 270.0 ? kPi / 2 : 0.0;
  w.fixes[2].north_m += 80.0;
  const SpeedModel prior{5.0, 0.2, kNaN, 0};
  const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &prior);
  ASSERT_EQ(r.fixes.size(), 5u);
  EXPECT_TRUE(r.fixes[2].rejected);
  for (std::size_t i : {0u, 1u, 3u, 4u}) EXPECT_FALSE(r.fixes[i].rejected) << i;
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

TEST(Smoother, TrainingMeasuresTheSpeedModelsSpreadAndTheNoiseLevel) {
  // One speed model throughout (v = 6·VeDBA + 0.3): each half of the trial must find it again, so the split-half
  // spread is the sampling error of a half-hour fit on dense fixes, a few per cent at most; the DR noise drawn from
  // the model as configured (White) measures near 1 at every span (noise_calibration_test.cc checks the level).
  constexpr double kMaxSpreadLog = 0.05, kMaxSpread_mps = 0.1;
  SyntheticOptions so;
  so.epochs = 1800;  // 1 hour
  so.fix_interval_s = 2.0;
  so.h_acc_m = 1.0;
  so.m_mps_per_g = 6.0;
  so.c_mps = 0.3;
  so.seed = 5;
  const SyntheticTrial trial = MakeTrial(so);
  const SmootherTraining t = TrainSmoother(trial.epochs, trial.fixes, White(), "synthetic");
  ASSERT_TRUE(std::isfinite(t.m_sigma_log) && std::isfinite(t.c_sigma_mps));
  EXPECT_LT(t.m_sigma_log, kMaxSpreadLog);
  EXPECT_LT(t.c_sigma_mps, kMaxSpread_mps);
  EXPECT_FALSE(t.noise.empty());
  // A training trial too short to split leaves the spread unmeasured (the defaults stand).
  SyntheticOptions short_trial = so;
  short_trial.epochs = 200;  // 400 s of fixes every 2 s: 100 per half
  const SyntheticTrial s = MakeTrial(short_trial);
  const SmootherTraining ts = TrainSmoother(s.epochs, s.fixes, White(), "short");
  EXPECT_TRUE(std::isnan(ts.m_sigma_log));
}

}  // namespace
}  // namespace reckon
