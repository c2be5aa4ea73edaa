// The collapsed smoother's noise level and its priors: the odometry noise it learns, dense fixes with shared errors,
// the 1-σ between fixes, one fix with a prior, bad input, the options' ranges, corners, and what training measures.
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
#include "graph/internal/odometry.h"
#include "sim/synthetic.h"
#include "tests/graph/per_epoch_smoother.h"
#include "tests/graph/smoother_test_support.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

using namespace smoother_test;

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
    // 71 closures of 5 minutes: the level comes from those, and the shape stays the configured one (winding spans
    // do not tell along from across track: fitted on them, κ came out 1.2-3.0 on these trials, whose error has
    // exactly the model's shape).
    EXPECT_EQ(r.summary.across_track_scale, 1.0) << r.summary.across_track_source;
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

TEST(Smoother, AShortWalkSetsItsOwnNoiseLevelFromItsFewClosures) {
  // A 10-minute walk with a fix every 30 s (the real hand-held walks at 120 per hour): 19 closures, fewer than 5 of
  // them as long as fix_error_correlation_s (120 s). Its DR noise is twice the configured σ (4× the variance). The
  // level must come from its own closures, pooled with the level measured elsewhere (fallback_noise_scale) counting
  // as 5 closures: from a fallback of 1 the factor rises towards 4, from 16 it falls towards 4. Tolerance: a median
  // of 19 closures is good to about ×/÷2, so the pooled factor is at least 4^(19/24)/2 ≈ 1.5 from 1, and at most
  // 4^(19/24)·16^(5/24)·2 ≈ 11 from 16; each stays on its own side of the middle of the two fallbacks' pull.
  for (std::uint64_t seed = 61; seed < 64; ++seed) {
    SyntheticOptions so = NoisierThanConfigured(300, seed);
    so.fix_interval_s = 30.0;
    so.h_acc_m = 1.0;
    const SyntheticTrial trial = MakeTrial(so);
    SmootherOptions from_one = White();
    from_one.fallback_noise_scale = 1.0;
    SmootherOptions from_sixteen = White();
    from_sixteen.fallback_noise_scale = 16.0;
    const double low = Smooth(trial.epochs, trial.fixes, from_one, nullptr).summary.noise_scale;
    const double high = Smooth(trial.epochs, trial.fixes, from_sixteen, nullptr).summary.noise_scale;
    std::printf("seed %d: factor %.2f from a fallback of 1, %.2f from 16\n", static_cast<int>(seed), low, high);
    EXPECT_GT(low, 1.5) << seed;
    EXPECT_LT(low, 8.0) << seed;
    EXPECT_GT(high, 2.0) << seed;
    EXPECT_LT(high, 11.0) << seed;
  }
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

  // An accuracy of 0 m is a module's report (the readers take [0, 10000] m): floored at fix_sigma_floor_m like any
  // below it, so the track is the one with the fix at the floor's accuracy. A negative one is refused.
  std::vector<LocalFix> zero_acc = trial.fixes, floor_acc = trial.fixes, negative_acc = trial.fixes;
  zero_acc[1].h_acc_m = 0.0;
  floor_acc[1].h_acc_m = SmootherOptions{}.fix_sigma_floor_m;  // Per axis h/√2, below the floor too.
  const SmootherResult at_zero = Smooth(trial.epochs, zero_acc, White(), nullptr);
  const SmootherResult at_floor = Smooth(trial.epochs, floor_acc, White(), nullptr);
  ASSERT_EQ(at_zero.track.points.size(), at_floor.track.points.size());
  EXPECT_EQ(0, std::memcmp(at_zero.track.points.data(), at_floor.track.points.data(),
                           at_zero.track.points.size() * sizeof(TrackPoint)));
  negative_acc[1].h_acc_m = -1.0;
  EXPECT_TRUE(contains(ErrorOf(trial.epochs, negative_acc), "h_acc_m must be >= 0"));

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
  o.across_track_scale = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("across_track_scale"), std::string::npos);
  o = SmootherOptions{};
  o.fix_error_correlation_s = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("fix_error_correlation_s"), std::string::npos);
  o = SmootherOptions{};
  o.screening_function_tolerance = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("screening_function_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

// A 9-minute walk east then north with 5 fixes 2 minutes apart (30 per hour), its magnetometer disturbed by 0.8 rad
// for the 2 minutes before the corner, so that DR cuts the corner by over 100 m: as the real phone walk where a
// genuine fix at the corner was rejected and the track passed 50 m from it. The fixes are exact (h_acc 2 m).
struct CornerWalk {
  std::vector<Epoch> epochs;
  std::vector<LocalFix> fixes;
};
CornerWalk MakeCornerWalk(double disturbance_rad = 0.8, double fix_interval_s = 120.0) {
  constexpr double kT0 = 1.7e9, kSpeed = 1.4, kCorner_s = 270.0;
  CornerWalk w;
  for (int i = 0; i < 270; ++i) {
    Epoch e;
    e.t_s = kT0 + 2.0 * i;
    e.vedba_g = (kSpeed - 0.2) / 5.0;  // v = 5·VeDBA + 0.2
    const double t = 2.0 * i;
    e.heading_rad = t < kCorner_s ? kPi / 2 : 0.0;
    if (t >= kCorner_s - 120.0 && t < kCorner_s) e.heading_rad += disturbance_rad;
    w.epochs.push_back(e);
  }
  for (double t = 1.0; t <= 481.0; t += fix_interval_s) {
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
  constexpr double kThroughTheFix_m = 5.0;
  // As configured (four closures: too few to set the DR noise level, which stays at the level measured elsewhere,
  // 1 here), the fix is kept, and the track goes through the corner's fix instead of cutting the corner (the real
  // walk: 50 m off). When these four closures set the level, two of them carrying the disturbance lifted it, the
  // neighbours' bridge scaled by it "agreed", and the fix was rejected, 89 m off.
  const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &prior);
  ASSERT_EQ(r.fixes.size(), 5u);
  for (const FixResidual& f : r.fixes) EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
  EXPECT_LT(std::hypot(r.fixes[2].east_m, r.fixes[2].north_m), kThroughTheFix_m);
  // At the configured level (no estimate) the fix before the corner disagrees with DR far beyond the threshold (the
  // leave-one-out test alone would reject it), but its neighbours disagree with each other through DR just as much:
  // DR is at fault, the redundancy rule keeps the fix, and the track still goes through it.
  // (The error's shape is held at the configured one too: fitted to these four closures it already takes the
  // fix's innovation below the threshold, 3.4 σ, so the redundancy rule would not be what is tested.)
  SmootherOptions configured_level;
  configured_level.estimate_noise_scale = false;
  configured_level.estimate_across_track_scale = false;
  const SmootherResult at_one = Smooth(w.epochs, w.fixes, configured_level, &prior);
  ASSERT_EQ(at_one.fixes.size(), 5u);
  EXPECT_GT(at_one.fixes[2].innovation, configured_level.outlier_threshold_sigma);
  for (const FixResidual& f : at_one.fixes) EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
  EXPECT_LT(std::hypot(at_one.fixes[2].east_m, at_one.fixes[2].north_m), kThroughTheFix_m);
}

// The largest distance, metres, between the track and a fix at the fix's time.
double FarthestFixOffset_m(const SmootherResult& r) {
  double out = 0.0;
  for (const FixResidual& f : r.fixes) out = std::max(out, std::hypot(f.east_m, f.north_m));
  return out;
}

TEST(Smoother, ADenseWalkWithAMagneticDisturbanceStaysOnItsFixes) {
  // The corner walk with a fix every 60 s or 40 s (60 and 90 per hour, the rates of the real walks) and disturbances
  // of 0.6-1.2 rad: 8 or 12 closures, fewer than 5 of them as long as 120 s, so the walk's own short closures set the
  // DR noise level (2-5 here). No genuine fix may be rejected, and the track must pass within 2 m of each (the fixes
  // are exact, h_acc 2 m: 1.4 m per axis; measured at most 0.8 m). Two things are needed for it, and each is
  // checked to matter: at the configured level (1, the simulator's) DR is trusted too much and the robust loss lets
  // the track pass more than 20 m from a genuine fix in 7 of these 8 walks (up to 140 m); and with the redundancy
  // test scaled by the raised level instead of at most the level measured elsewhere, the disturbed neighbours'
  // bridge "agrees" at 1.0 rad and more, and a genuine fix is rejected (the track 40-63 m from it).
  constexpr double kOnTheFix_m = 2.0, kFarFromTheFix_m = 20.0;
  const SpeedModel prior{5.0, 0.2, kNaN, 0};
  int far_at_configured_level = 0;
  for (double interval_s : {60.0, 40.0}) {
    for (double disturbance_rad : {0.6, 0.8, 1.0, 1.2}) {
      SCOPED_TRACE(testing::Message() << "fix every " << interval_s << " s, " << disturbance_rad << " rad");
      const CornerWalk w = MakeCornerWalk(disturbance_rad, interval_s);
      const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &prior);
      EXPECT_TRUE(r.summary.noise_from_short_closures) << r.summary.noise_source;
      for (const FixResidual& f : r.fixes) EXPECT_FALSE(f.rejected) << "fix at " << f.t_s;
      EXPECT_LT(FarthestFixOffset_m(r), kOnTheFix_m);
      SmootherOptions configured_level;
      configured_level.estimate_noise_scale = false;
      configured_level.estimate_across_track_scale = false;
      far_at_configured_level += FarthestFixOffset_m(Smooth(w.epochs, w.fixes, configured_level, &prior)) >
                                 kFarFromTheFix_m;
    }
  }
  EXPECT_GE(far_at_configured_level, 5);
}

TEST(Smoother, AnIsolatedOutlierAmongNeighboursThatAgreeIsStillRejected) {
  // The same walk without the disturbance, and the fix before the corner displaced 80 m: its neighbours agree
  // through DR, so the redundancy is there and the fix is left out. The error's shape is refitted between passes
  // with a prior as wide as it can physically be, on the closures of the fixes kept: 3, the two beside the outlier
  // joined. Fitted with that prior to all four closures before any fix was judged, the shape took up the outlier as
  // across-track DR error (κ 7-12) and it was kept (docs/smoother.md, "The error's shape").
  CornerWalk w = MakeCornerWalk();
  for (Epoch& e : w.epochs) e.heading_rad = e.t_s - w.epochs.front().t_s < 270.0 ? kPi / 2 : 0.0;
  w.fixes[2].north_m += 80.0;
  const SpeedModel prior{5.0, 0.2, kNaN, 0};
  const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &prior);
  ASSERT_EQ(r.fixes.size(), 5u);
  EXPECT_TRUE(r.fixes[2].rejected);
  for (std::size_t i : {0u, 1u, 3u, 4u}) EXPECT_FALSE(r.fixes[i].rejected) << i;
  EXPECT_NE(r.summary.across_track_source.find("3 closures between consecutive fixes kept"), std::string::npos)
      << r.summary.across_track_source;
}

}  // namespace
}  // namespace reckon

namespace reckon {
namespace {

using namespace graph_internal;  // The stages behind the face, tested one by one.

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
