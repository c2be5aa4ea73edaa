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
#include "core/ellipse.h"
#include "core/error.h"
#include "core/prep/speed_model.h"
#include "graph/internal/odometry.h"
#include "sim/synthetic.h"
#include "tests/graph/per_epoch_smoother.h"
#include "tests/graph/smoother_test_support.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

using namespace smoother_test;

TEST(Smoother, CollapsedAgreesWithPerEpochOracle) {
  // Marginalising the interior positions of the per-epoch problem gives the collapsed segment residuals exactly
  // (linear-Gaussian in those positions, same Gauss-Newton model), so the two differ only by where Ceres stops:
  // solved to a relative cost change of 1e-12 (tighter than the default: this compares layouts, not stopping
  // rules), the optimum moves by far less than a millimetre.
  constexpr double kPositionAgreement_m = 1e-3;
  constexpr double kSigmaAgreement_m = 1e-3;
  constexpr double kParameterAgreement = 1e-5;
  const SyntheticTrial trial = RichSmallTrial();
  // The DR noise level held at the configured model's: at the level this trial's few closures give (2.8), the
  // Cauchy loss on its 180 m outlier leaves more than one local optimum, and the two layouts, started alike, can
  // end in different ones (final costs 55.1 and 53.3 without rejection). Both share the level's estimate
  // (PrepareProblem); what is compared here is the layout.
  SmootherOptions options = White();
  options.estimate_noise_scale = false;
  options.function_tolerance = 1e-12;
  options.screening_function_tolerance = 1e-12;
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
    // The whole 2×2 covariance, analytic (J·Σ_z·Jᵀ + bridge) against ceres::Covariance at the epoch's node.
    const ErrorEllipse ea = PointEllipse(a.track, i), eb = PointEllipse(b.track, i);
    EXPECT_NEAR(ea.major_m, eb.major_m, kSigmaAgreement_m) << "point " << i;
    EXPECT_NEAR(ea.minor_m, eb.minor_m, kSigmaAgreement_m) << "point " << i;
    const HorizontalCovariance ca = CovarianceOf(ea), cb = CovarianceOf(eb);
    const double cov_tolerance_m2 = 2.0 * kSigmaAgreement_m * p.sigma_m;  // d(σ²) = 2σ·dσ.
    EXPECT_NEAR(ca.east_m2, cb.east_m2, cov_tolerance_m2) << "point " << i;
    EXPECT_NEAR(ca.east_north_m2, cb.east_north_m2, cov_tolerance_m2) << "point " << i;
    EXPECT_NEAR(ca.north_m2, cb.north_m2, cov_tolerance_m2) << "point " << i;
  }
  ASSERT_EQ(a.track.ellipses.size(), a.track.points.size());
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

// Why the smoother's track can be long by a few per cent where the collar's heading yaws about the course
// (docs/smoother.md, "Not done / known limits"): over a span of many epochs a step along u(course + j) advances
// along the course by cos j on average, so fitting the speed to the fixes' displacement scales it by
// 1/E[cos j] = exp(σ_j²/2) for a Gaussian yaw of SD σ_j. Oracle: that closed form, on trials whose heading noise is
// exactly such a yaw (sim/synthetic.h draws it white, per epoch), self-calibrated on fixes 2 minutes apart.
TEST(Smoother, DisplacementFitOverLongSpansLengthensTheSpeedByTheYawsMeanCosine) {
  // Between the simulator's walking yaw (15°) and its resting one (35°), where the effect is plain against the
  // fit's own scatter; 0.02 rad, next to no yaw, for the contrast.
  constexpr double kYawSigma_rad = 0.45;
  constexpr double kQuietSigma_rad = 0.02;
  // 60 epochs per span: many times the yaw's correlation (white here), as 12 fixes/h is for the simulator's 4 s.
  constexpr double kFixInterval_s = 120.0;
  // Relative error allowed on the fitted speed at the trial's mean VeDBA: four hours of fixes pin it to about 1 %
  // (seeds 31–33: within 0.4 % of the closed form; seed 31 at 5 minutes, 0.8 %), against the 10 % the yaw makes.
  constexpr double kRelativeTolerance = 0.02;
  for (std::uint64_t seed : {31u, 32u, 33u}) {
    for (double sigma : {kQuietSigma_rad, kYawSigma_rad}) {
      SyntheticOptions so;
      so.epochs = 7200;  // 4 hours.
      so.fix_interval_s = kFixInterval_s;
      so.h_acc_m = 1.0;
      so.heading_sigma_rad = sigma;
      so.m_mps_per_g = 6.0;
      so.c_mps = 0.3;
      so.seed = seed;
      const SyntheticTrial trial = MakeTrial(so);
      double vedba_sum = 0.0;
      std::size_t moving = 0;
      for (const Epoch& e : trial.epochs) {
        if (e.stationary) continue;
        vedba_sum += e.vedba_g;
        ++moving;
      }
      const double mean_vedba_g = vedba_sum / static_cast<double>(moving);
      const SpeedModel fit = TrainSpeedModelByDisplacement(trial.epochs, trial.fixes, White(), "yaw");
      const double ratio = (fit.m_mps_per_g * mean_vedba_g + fit.c_mps) / (so.m_mps_per_g * mean_vedba_g + so.c_mps);
      const double expected = std::exp(0.5 * sigma * sigma);
      std::printf("seed %d, yaw %.2f rad: fitted speed / true speed %.4f, 1/E[cos j] %.4f\n",
                  static_cast<int>(seed), sigma, ratio, expected);
      EXPECT_NEAR(ratio, expected, kRelativeTolerance * expected) << "seed " << seed << " yaw " << sigma;
    }
  }
}

// A 4-hour trial (48 fixes) and the same with 5 of its fixes moved 100-500 m, in different directions.
struct OutlierTrial {
  SyntheticTrial clean, dirty;
  std::vector<std::size_t> bad = {3, 11, 20, 33, 41};
};

OutlierTrial TrialWithFiveOutliers() {
  SyntheticOptions so;
  so.epochs = 7200;  // 4 h, 48 fixes.
  so.seed = 21;
  OutlierTrial t;
  t.clean = MakeTrial(so);
  t.dirty = t.clean;
  const std::vector<double> dist = {100.0, 230.0, 500.0, 160.0, 370.0};
  for (std::size_t j = 0; j < t.bad.size(); ++j) {
    t.dirty.fixes[t.bad[j]].east_m += dist[j] * std::cos(1.3 * static_cast<double>(j));
    t.dirty.fixes[t.bad[j]].north_m += dist[j] * std::sin(1.3 * static_cast<double>(j));
  }
  return t;
}

TEST(Smoother, OutliersDoNotPullTheTrackAndAreFlagged) {
  const OutlierTrial trial = TrialWithFiveOutliers();
  const SyntheticTrial& clean = trial.clean;
  const SyntheticTrial& dirty = trial.dirty;
  const std::vector<std::size_t>& bad = trial.bad;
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

TEST(Smoother, ScreeningPassesStopEarlierAndEndWhereFullySolvedPassesEnd) {
  // The passes before the last stop at screening_function_tolerance (1e-7), the last at function_tolerance (1e-9).
  // Against passes that all solve to 1e-9, on the outlier trial above (5 outliers among 48 fixes, 100-500 m): the
  // same fixes flagged, at most as many iterations, and the same track to within what the last pass's own stopping
  // rule leaves (the year's tracks differ by at most 2.1 cm: docs/performance.md, "The screening passes").
  constexpr double kSameTrack_m = 0.05;
  const OutlierTrial t = TrialWithFiveOutliers();
  const SyntheticTrial& dirty = t.dirty;
  const SmootherOptions screened = White();
  SmootherOptions full = White();
  full.screening_function_tolerance = full.function_tolerance;
  ASSERT_GT(screened.screening_function_tolerance, screened.function_tolerance);
  const SmootherResult a = Smooth(dirty.epochs, dirty.fixes, screened, nullptr);
  const SmootherResult b = Smooth(dirty.epochs, dirty.fixes, full, nullptr);
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (std::size_t k = 0; k < a.fixes.size(); ++k) EXPECT_EQ(a.fixes[k].outlier, b.fixes[k].outlier) << "fix " << k;
  EXPECT_EQ(a.summary.outliers, t.bad.size());
  EXPECT_LE(a.summary.iterations, b.summary.iterations);
  ASSERT_EQ(a.track.points.size(), b.track.points.size());
  double farthest_m = 0.0;
  for (std::size_t i = 0; i < a.track.points.size(); ++i) {
    const TrackPoint& p = a.track.points[i];
    const TrackPoint& q = b.track.points[i];
    farthest_m = std::max(farthest_m, std::hypot(p.east_m - q.east_m, p.north_m - q.north_m));
  }
  std::printf("iterations %d screened, %d fully solved; tracks at most %.4f m apart\n", a.summary.iterations,
              b.summary.iterations, farthest_m);
  EXPECT_LT(farthest_m, kSameTrack_m);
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
  const double rms_dcdr = Rms(Dcdr(trial.epochs, truth_model, trial.fixes, &dcdr_summary), trial);
  const SmootherResult selfcal = Smooth(trial.epochs, trial.fixes, White(), nullptr);
  const double rms_selfcal = Rms(selfcal.track, trial);
  const double rms_prior = Rms(Smooth(trial.epochs, trial.fixes, White(), &truth_model).track, trial);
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
  const double rms_dcdr = Rms(Dcdr(trial.epochs, truth_model, trial.fixes, &dcdr_summary), trial);
  const double rms_smoother = Rms(Smooth(trial.epochs, trial.fixes, White(), nullptr).track, trial);
  std::printf("2D-RMS, white noise only: DCDR %.2f m, smoother %.2f m\n", rms_dcdr, rms_smoother);
  EXPECT_LT(rms_smoother, kAllowedRatio * rms_dcdr);
}

// The squared Mahalanobis distance of the truth from a point under its 1-σ ellipse: the error's components along
// the major and minor axes (east, north of the major axis = sin, cos of its azimuth), each over its axis.
double EllipseMahalanobis2(const TrackPoint& p, const ErrorEllipse& e, const TrackPoint& truth) {
  const double a = e.azimuth_deg * kPi / 180.0;
  const double de = truth.east_m - p.east_m, dn = truth.north_m - p.north_m;
  const double along_major = de * std::sin(a) + dn * std::cos(a), along_minor = de * std::cos(a) - dn * std::sin(a);
  return std::pow(along_major / e.major_m, 2) + std::pow(along_minor / e.minor_m, 2);
}

TEST(Smoother, UncertaintyIsCalibrated) {
  // Over ten 2 h trials, the fraction of true positions inside the 2·sigma_m circle (2DRMS). A correct Gaussian
  // gives 95.4 % (flat error ellipse) to 98.2 % (round); the issue asks for 85-99 %. The ellipse is held to the
  // stronger test: the truth's squared Mahalanobis distance under it is χ² with 2 degrees of freedom, so 95 % of
  // the true positions lie inside the ellipse scaled to χ²₂(0.95) = 5.991, whatever its shape (85-99 % required).
  constexpr double kChi2TwoDof95 = 5.991;
  std::size_t inside = 0, total = 0, inside_ellipse = 0, total_ellipse = 0;
  for (std::uint64_t seed = 61; seed < 71; ++seed) {
    SyntheticOptions so;
    so.epochs = 3600;
    so.seed = seed;
    const SyntheticTrial trial = MakeTrial(so);
    const SmootherResult r = Smooth(trial.epochs, trial.fixes, White(), nullptr);
    CountCoverage(r, trial, &inside, &total);
    ASSERT_EQ(r.track.ellipses.size(), r.track.points.size());
    for (std::size_t i = 0; i < r.track.points.size(); ++i) {
      const TrackPoint& p = r.track.points[i];
      if (p.t_s < trial.fixes.front().t_s || p.t_s > trial.fixes.back().t_s) continue;
      ++total_ellipse;
      if (EllipseMahalanobis2(p, PointEllipse(r.track, i), trial.truth[i]) <= kChi2TwoDof95) ++inside_ellipse;
    }
  }
  const double fraction = static_cast<double>(inside) / static_cast<double>(total);
  const double fraction_ellipse = static_cast<double>(inside_ellipse) / static_cast<double>(total_ellipse);
  std::printf("fraction of true positions within 2 sigma: %.3f (%zu of %zu); inside the 95 %% ellipse: %.3f\n",
              fraction, inside, total, fraction_ellipse);
  EXPECT_GE(fraction, 0.85);
  EXPECT_LE(fraction, 0.99);
  EXPECT_GE(fraction_ellipse, 0.85);
  EXPECT_LE(fraction_ellipse, 0.99);
}

}  // namespace
}  // namespace reckon
