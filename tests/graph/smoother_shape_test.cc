// The shape of the smoother's DR error, across against along track (SmootherOptions::across_track_scale): the fit
// from a deployment's own closures against its closed form, where it is kept and where not, and what it is worth on
// walks whose compass errs across track.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "baselines/dcdr.h"
#include "core/error.h"
#include "core/track.h"
#include "eval/evaluator.h"
#include "graph/internal/shape_choice.h"
#include "graph/smoother.h"
#include "sim/hand_held_walk.h"
#include "sim/synthetic.h"
#include "tests/graph/smoother_test_support.h"

namespace reckon {
namespace {

using namespace smoother_test;

// The across-track variance factor the closures of a trial should show when its heading noise is k times the σ of
// White(): per epoch the across-track variance is s² + v²·σ_h² (s the speed floor, which the synthetic trial's slip
// draws too), so the factor is (s² + (v·k·σ_h)²)/(s² + (v·σ_h)²), a closed form of the trial's speed. The trials
// walk at v = 5·0.2 + 0.2 = 1.2 m/s and trot at 5·0.5 + 0.2 = 2.7 m/s (sim/synthetic.h), so it lies between the
// factors at those two speeds.
void AcrossFactorRange(double k, double* low, double* high) {
  const SmootherOptions o = White();
  const auto factor = [&](double v) {
    const double s2 = o.speed_sigma_mps * o.speed_sigma_mps, h = v * o.heading_sigma_rad;
    return (s2 + k * k * h * h) / (s2 + h * h);
  };
  *low = std::min(factor(1.2), factor(2.7));
  *high = std::max(factor(1.2), factor(2.7));
}

TEST(Smoother, FindsTheShapeOfTheDeadReckoningErrorFromItsClosures) {
  // An hour with a fix every 20 s (179 closures of 10 nearly straight epochs), speed noise as configured and heading
  // noise at 2, 1 and 1/3 times the configured σ. The fitted across-track factor must lie in the closed-form range
  // (AcrossFactorRange) widened by ×/÷kTolerance: the log of a variance ratio from 180 closures has a sampling SD of
  // about 0.15, and 1.5 is e^0.41. With the estimate off the configured factor stands.
  constexpr double kTolerance = 1.5;
  for (double k : {2.0, 1.0, 1.0 / 3.0}) {
    double low = 0.0, high = 0.0;
    AcrossFactorRange(k, &low, &high);
    for (std::uint64_t seed = 31; seed < 34; ++seed) {
      SCOPED_TRACE(testing::Message() << "heading noise x " << k << ", seed " << seed);
      SyntheticOptions so;
      so.epochs = 1800;
      so.fix_interval_s = 20.0;
      so.h_acc_m = 1.0;  // Per axis: at the smoother's floor of 1 m, so that the fixes' variance is what it assumes.
      so.heading_sigma_rad = k * White().heading_sigma_rad;
      so.seed = seed;
      const SyntheticTrial trial = MakeTrial(so);
      // The trial's fix errors are white, but told they were correlated over longer than the trial, so that no
      // closure is as long as fix_error_correlation_s: the regime of a short deployment with dense fixes, where the
      // shape is fitted, with 179 closures (their ends count as independent in the fit whatever the correlation).
      SmootherOptions told = White();
      told.fix_error_correlation_s = 4000.0;
      // The fit is under test, not the choice among shapes that follows it (and may keep the configured one).
      told.choose_shape_by_held_out_fixes = false;
      const SmootherResult r = Smooth(trial.epochs, trial.fixes, told, nullptr);
      std::printf("heading x %.2f seed %d: factor %.3f (closed form %.3f-%.3f), %s\n", k, static_cast<int>(seed),
                  r.summary.across_track_scale, low, high, r.summary.across_track_source.c_str());
      EXPECT_GT(r.summary.across_track_scale, low / kTolerance);
      EXPECT_LT(r.summary.across_track_scale, high * kTolerance);
      SmootherOptions configured = told;
      configured.estimate_across_track_scale = false;
      EXPECT_EQ(Smooth(trial.epochs, trial.fixes, configured, nullptr).summary.across_track_scale, 1.0);
    }
  }
}

TEST(Smoother, KeepsTheConfiguredShapeWithFewerThanThreeClosures) {
  // Two closures are too few for the fit's two parameters: the configured factor stands, and the summary says why.
  SyntheticOptions so;
  so.epochs = 150;
  so.fix_interval_s = 120.0;
  so.seed = 3;
  const SyntheticTrial trial = MakeTrial(so);
  ASSERT_EQ(trial.fixes.size(), 3u);
  SmootherOptions o = White();
  o.across_track_scale = 2.5;
  const SmootherResult r = Smooth(trial.epochs, trial.fixes, o, nullptr);
  EXPECT_EQ(r.summary.across_track_scale, 2.5);
  EXPECT_NE(r.summary.across_track_source.find("fewer than 3"), std::string::npos) << r.summary.across_track_source;
  // Three closures are fitted.
  so.epochs = 200;
  const SyntheticTrial three = MakeTrial(so);
  ASSERT_EQ(three.fixes.size(), 4u);
  EXPECT_NE(Smooth(three.epochs, three.fixes, o, nullptr).summary.across_track_source.find("3 closures"),
            std::string::npos);
}

TEST(Smoother, AHandHeldWalkWithACompassThatErrsAcrossTrackStaysWithDcdrOrBetter) {
  // 12 hand-held walks (sim/hand_held_walk.h: 5-10 minutes, a one-cycle compass deviation up to 0.25 rad, the phone
  // up to 0.2 rad off the walking direction, the hand's sway, exact fixes) with a fix every 30 and every 60 s (120
  // and 60 per hour, the rates of the real walks of issue 9), the smoother given the walk's speed model as prior.
  // These errors are systematic across track, unlike the white heading noise the smoother is configured with.
  // Fitting the error's shape from the walk's own closures (10-20 of them) must bring the smoother's median 2D-RMS
  // to at most DCDR's, and below the smoother's with the configured shape. Measured: at 30 s the median ratio to DCDR
  // is 1.30 with the configured shape and 0.79 with the fitted one (refitted between passes; 0.85 with the first fit
  // alone), at 60 s 1.09 and 0.67 (0.83) (bench_hand_held_walks has 40 walks and more kinds of error). kNoWorse
  // allows the median of 12 walks its sampling spread.
  constexpr double kNoWorse = 1.05;
  for (double interval_s : {30.0, 60.0}) {
    std::vector<double> fitted, configured;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const ScoredWalk scored = MakeScoredWalk(seed, interval_s);
      const sim::HandHeldWalk& w = scored.walk;
      const double dcdr = scored.dcdr_rms_m;
      SmootherOptions fixed_shape;
      fixed_shape.estimate_across_track_scale = false;
      fitted.push_back(WalkRms(Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given).track, w) / dcdr);
      configured.push_back(WalkRms(Smooth(w.epochs, w.fixes, fixed_shape, &w.given).track, w) / dcdr);
    }
    const double median_fitted = ComputeQuartiles(fitted).median;
    const double median_configured = ComputeQuartiles(configured).median;
    std::printf("fix every %.0f s: smoother / DCDR median %.2f with the fitted shape, %.2f with the configured one\n",
                interval_s, median_fitted, median_configured);
    EXPECT_LT(median_fitted, kNoWorse) << interval_s;
    EXPECT_LT(median_fitted, median_configured) << interval_s;
  }
}

TEST(Smoother, WithAFixEveryTwoMinutesTheShapeRefittedOnJudgedFixesBeatsTheFirstFit) {
  // The same walks with a fix every 2 minutes (30 per hour): 3-4 closures, where the first fit's prior (SD 1 on
  // log κ) holds the shape near the configured one and the smoother stayed above DCDR. Refitted between passes on
  // the fixes the pass kept, with the prior as wide as the shape can physically be, the walks' own closures set it.
  // The refit must bring the median ratio to DCDR below the first fit's and to at most DCDR's. Measured on these 12
  // walks: 0.72 against 1.04 (bench_hand_held_walks: 0.70 against 1.11 on walks 1-40, 0.88 against 1.00 on 101-140).
  constexpr double kNoWorse = 1.0;
  std::vector<double> refitted, first_fit;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const ScoredWalk scored = MakeScoredWalk(seed, 120.0);
    const sim::HandHeldWalk& w = scored.walk;
    const double dcdr = scored.dcdr_rms_m;
    SmootherOptions no_refit;
    no_refit.refit_across_track_scale = false;
    const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
    const SmootherResult first = Smooth(w.epochs, w.fixes, no_refit, &w.given);
    refitted.push_back(WalkRms(r.track, w) / dcdr);
    first_fit.push_back(WalkRms(first.track, w) / dcdr);
    // Where the first fit ran, the passes refitted it (and say so); with the refit off, the first fit is what the
    // last pass used.
    if (first.summary.across_track_source.find("closures between consecutive fixes") != std::string::npos) {
      EXPECT_NE(r.summary.across_track_source.find("kept"), std::string::npos) << r.summary.across_track_source;
      EXPECT_EQ(first.summary.across_track_source.find("kept"), std::string::npos);
    }
  }
  const double median_refitted = ComputeQuartiles(refitted).median;
  const double median_first = ComputeQuartiles(first_fit).median;
  std::printf("fix every 120 s: smoother / DCDR median %.2f refitted, %.2f with the first fit only\n", median_refitted,
              median_first);
  EXPECT_LT(median_refitted, median_first);
  EXPECT_LT(median_refitted, kNoWorse);
}

TEST(Smoother, AFixLeftOutBeforeTheShapeIsRefittedStaysOut) {
  // The walks with a fix every 2 minutes and at least 5 fixes (the fewest the outlier test judges), the middle fix
  // displaced 100 m (in a direction that turns with the seed). The first pass rejects it in most walks (at the first
  // fit's shape); the shape is then refitted without it. Judged again under that wider shape, the outlier was
  // readmitted in some walks and the track followed it: median 2D-RMS 19.9 m against 4.7 m with the first fit alone
  // (walks 1-40). Kept out, the refit must do no worse than the first fit, and far better than DCDR, which goes
  // through every fix. Measured: 4.0 m, first fit 4.7 m, DCDR 40.9 m (bench_hand_held_walks's second table).
  constexpr double kOffset_m = 100.0, kFarBetterThanDcdr = 0.25;
  std::vector<double> refitted, first_fit, dcdr;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const ScoredWalk scored = MakeScoredWalk(seed, 120.0);
    const sim::HandHeldWalk& w = scored.walk;
    if (w.fixes.size() < 5) continue;
    std::vector<LocalFix> fixes = w.fixes;
    const std::size_t k = fixes.size() / 2;
    fixes[k].east_m += kOffset_m * std::sin(2.399 * static_cast<double>(seed));
    fixes[k].north_m += kOffset_m * std::cos(2.399 * static_cast<double>(seed));
    SmootherOptions no_refit;
    no_refit.refit_across_track_scale = false;
    refitted.push_back(WalkRms(Smooth(w.epochs, fixes, SmootherOptions{}, &w.given).track, w));
    first_fit.push_back(WalkRms(Smooth(w.epochs, fixes, no_refit, &w.given).track, w));
    DcdrSummary dcdr_summary;
    dcdr.push_back(WalkRms(Dcdr(w.epochs, w.given, fixes, &dcdr_summary), w));
  }
  ASSERT_GE(refitted.size(), 10u);
  const double median = ComputeQuartiles(refitted).median;
  const double median_first = ComputeQuartiles(first_fit).median;
  const double median_dcdr = ComputeQuartiles(dcdr).median;
  std::printf("%zu walks, one fix 100 m off: median 2D-RMS %.2f m refitted, %.2f m first fit, %.2f m DCDR\n",
              refitted.size(), median, median_first, median_dcdr);
  EXPECT_LE(median, median_first);
  EXPECT_LT(median, kFarBetterThanDcdr * median_dcdr);
}

// The walks of bench_hand_held_walks' fourth case: the compass errs as above and the speed too (VeDBA wandering with
// the hand, SD 0.2 over 30 s, and a stop every 3 minutes), where the refitted shape lost its lead over DCDR.
sim::HandHeldWalkOptions WalkWithSpeedErrors() {
  sim::HandHeldWalkOptions wo;
  wo.speed_noise_sd = 0.2;
  wo.stops_per_s = 1.0 / 180.0;
  return wo;
}

TEST(Smoother, WhereItsFixesCanJudgeItTheShapeIsChosenByHeldOutFixes) {
  // 12 such walks with a fix every 30 s (10-20 fixes). Without the choice the refitted shape is the one run; with
  // it, the candidate whose track best predicts the walk's own held-out fixes. The choice must lower the median
  // ratio to DCDR and bring it below DCDR, and on every walk run the candidate with the least held-out RMS.
  // Measured on these walks: 0.88 with the choice against 1.08 without (bench_hand_held_walks, 40 walks: 0.86
  // against 1.01 on walks 1-40, 0.86 against 0.96 on 101-140). kBelowDcdr allows 12 walks' sampling spread.
  constexpr double kBelowDcdr = 0.95;
  std::vector<double> chosen, refitted;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const ScoredWalk scored = MakeScoredWalk(seed, 30.0, WalkWithSpeedErrors());
    const sim::HandHeldWalk& w = scored.walk;
    SmootherOptions no_choice;
    no_choice.choose_shape_by_held_out_fixes = false;
    const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
    chosen.push_back(WalkRms(r.track, w) / scored.dcdr_rms_m);
    refitted.push_back(WalkRms(Smooth(w.epochs, w.fixes, no_choice, &w.given).track, w) / scored.dcdr_rms_m);
    const SmootherSummary& s = r.summary;
    EXPECT_GE(s.shape_folds, kMinShapeFolds) << seed;
    EXPECT_LE(s.shape_folds, kMaxShapeFolds) << seed;
    int least = 0;
    for (int c = 1; c < 3; ++c) least = s.shape_held_out_rms_m[c] < s.shape_held_out_rms_m[least] ? c : least;
    EXPECT_EQ(s.shape_choice, kShapeCandidateNames[least]) << seed;
  }
  const double median_chosen = ComputeQuartiles(chosen).median, median_refitted = ComputeQuartiles(refitted).median;
  std::printf("VeDBA wandering, stops, a fix every 30 s: smoother / DCDR median %.2f chosen by held-out fixes, %.2f "
              "refitted\n",
              median_chosen, median_refitted);
  EXPECT_LT(median_chosen, median_refitted);
  EXPECT_LT(median_chosen, kBelowDcdr);
}

TEST(Smoother, AShapesHeldOutRmsIsTheTrackOfTheOtherFixesAtEachHeldOutFix) {
  // The score of the shape's first fit recomputed by hand on one walk of 10-20 fixes (every interior fix held
  // out): each interior fix left out, the smoother run on the rest with the first fit alone, its track interpolated
  // at the fix's time. It must equal what the choice reports for that candidate (the same runs: to rounding).
  constexpr double kSameRuns_m = 1e-9;
  const ScoredWalk scored = MakeScoredWalk(4, 30.0, WalkWithSpeedErrors());
  const sim::HandHeldWalk& w = scored.walk;
  ASSERT_LE(w.fixes.size() - 2, kMaxShapeFolds);
  const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
  ASSERT_EQ(r.summary.shape_folds, w.fixes.size() - 2);
  SmootherOptions first_fit;
  first_fit.choose_shape_by_held_out_fixes = false;
  first_fit.refit_across_track_scale = false;
  double sum2 = 0.0;
  std::vector<double> error2_per_sigma2;
  for (std::size_t k = 1; k + 1 < w.fixes.size(); ++k) {
    std::vector<LocalFix> rest = w.fixes;
    rest.erase(rest.begin() + static_cast<long>(k));
    const TrackPoint p = InterpolateTrack(Smooth(w.epochs, rest, first_fit, &w.given).track.points, w.fixes[k].t_s);
    const double e2 = std::pow(p.east_m - w.fixes[k].east_m, 2) + std::pow(p.north_m - w.fixes[k].north_m, 2);
    sum2 += e2;
    error2_per_sigma2.push_back(e2 / (p.sigma_m * p.sigma_m));
  }
  const double by_hand = std::sqrt(sum2 / static_cast<double>(w.fixes.size() - 2));
  std::printf("first fit's held-out RMS %.4f m by hand, %.4f m reported (%s chosen)\n", by_hand,
              r.summary.shape_held_out_rms_m[1], r.summary.shape_choice.c_str());
  EXPECT_NEAR(r.summary.shape_held_out_rms_m[1], by_hand, kSameRuns_m);
  // The chosen candidate's 1-σ scaled so that the median e²/sigma_m² at the held-out fixes is ln 2 (a round
  // Gaussian's): recomputed from the same runs, and every point's 1-σ that factor times the uncalibrated one.
  ASSERT_EQ(r.summary.shape_choice, "first fit");
  const double scale_by_hand = std::sqrt(ComputeQuartiles(error2_per_sigma2).median / std::log(2.0));
  std::printf("1-sigma scale %.4f by hand, %.4f reported\n", scale_by_hand, r.summary.sigma_scale);
  EXPECT_NEAR(r.summary.sigma_scale, scale_by_hand, 1e-12 * scale_by_hand);
  SmootherOptions uncalibrated;
  uncalibrated.calibrate_sigma_by_held_out_fixes = false;
  const SmootherResult u = Smooth(w.epochs, w.fixes, uncalibrated, &w.given);
  ASSERT_EQ(u.track.points.size(), r.track.points.size());
  EXPECT_EQ(u.summary.sigma_scale, 1.0);
  for (std::size_t i = 0; i < r.track.points.size(); ++i) {
    EXPECT_EQ(u.track.points[i].east_m, r.track.points[i].east_m) << i;
    EXPECT_NEAR(r.track.points[i].sigma_m, r.summary.sigma_scale * u.track.points[i].sigma_m,
                1e-12 * u.track.points[i].sigma_m)
        << i;
  }
  // The held-out runs shared among two threads: the same scores and the same track, to the bit.
  SmootherOptions two_threads;
  two_threads.num_threads = 2;
  const SmootherResult r2 = Smooth(w.epochs, w.fixes, two_threads, &w.given);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(r2.summary.shape_held_out_rms_m[c], r.summary.shape_held_out_rms_m[c]) << c;
  ASSERT_EQ(r2.track.points.size(), r.track.points.size());
  for (std::size_t i = 0; i < r.track.points.size(); ++i) {
    EXPECT_EQ(r2.track.points[i].east_m, r.track.points[i].east_m) << i;
    EXPECT_EQ(r2.track.points[i].sigma_m, r.track.points[i].sigma_m) << i;
  }
}

TEST(Smoother, HeldOutFixesBringTheCircleOfAWalkWithExactFixesToItsNominalShare) {
  // 12 walks (the default errors) with a fix every 30 s. The fixes are exact but report 1.5 m, so the model's 95 %
  // circle holds every second of the truth; scaled to the errors at the held-out fixes, the median share must
  // fall into the 85-99 % that issue 9 asks of a calibrated 1-σ (the positions do not change: checked above).
  // Measured: 1.000 without the scale, 0.95 with it (bench_hand_held_walks, 40 walks: 0.945 on walks 1-40).
  constexpr double kLow = 0.85, kHigh = 0.99;
  std::vector<double> calibrated, model;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const ScoredWalk scored = MakeScoredWalk(seed, 30.0);
    const sim::HandHeldWalk& w = scored.walk;
    const SmootherResult r = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
    const auto share_in_circle = [&](const Track& track) {
      Coverage cover;
      CountCoverage(track, w.truth, w.fixes.front().t_s, w.fixes.back().t_s, &cover);
      return static_cast<double>(cover.in_95) / static_cast<double>(cover.seconds);
    };
    calibrated.push_back(share_in_circle(r.track));
    // The model's own 1-σ is the scaled one over the scale (AShapesHeldOutRms... checks that point by point).
    Track as_modelled = r.track;
    for (TrackPoint& p : as_modelled.points) p.sigma_m /= r.summary.sigma_scale;
    model.push_back(share_in_circle(as_modelled));
  }
  const double median = ComputeQuartiles(calibrated).median;
  std::printf("a fix every 30 s: median share of the truth inside the 95 %% circle %.3f scaled, %.3f as modelled\n",
              median, ComputeQuartiles(model).median);
  EXPECT_GE(median, kLow);
  EXPECT_LE(median, kHigh);
}

TEST(Smoother, AHeldOutRunThatFailsLeavesTheRunAsItWasAndSaysWhy) {
  // The choice is a check on the run, not the result: where a held-out run stops with an InputError, the run on
  // every fix is returned untouched (its track, its 1-σ) and the summary names the failure.
  const ScoredWalk scored = MakeScoredWalk(4, 30.0);
  const sim::HandHeldWalk& w = scored.walk;
  SmootherOptions no_choice;
  no_choice.choose_shape_by_held_out_fixes = false;
  const SmootherResult run = Smooth(w.epochs, w.fixes, no_choice, &w.given);
  ASSERT_TRUE(run.summary.across_track_fitted);
  ASSERT_GE(w.fixes.size() - 2, kMinShapeFolds);
  const graph_internal::ShapeSolver failing = [](const std::vector<LocalFix>&,
                                                  const SmootherOptions&) -> SmootherResult {
    throw InputError("smoother: fix 3: time or position is not finite");
  };
  const SmootherResult out =
      graph_internal::ChooseShapeByHeldOutFixes(w.fixes, SmootherOptions{}, run, failing, /*speed_model_given=*/true);
  EXPECT_EQ(out.summary.shape_choice.rfind("not chosen (a held-out run failed: smoother: fix 3", 0), 0u)
      << out.summary.shape_choice;
  EXPECT_EQ(out.summary.shape_folds, 0u);
  EXPECT_EQ(out.summary.speed_choice.rfind("not chosen (", 0), 0u) << out.summary.speed_choice;
  EXPECT_TRUE(std::isnan(out.summary.speed_held_out_rms_m[1]));
  EXPECT_EQ(out.summary.sigma_scale, 1.0);
  ASSERT_EQ(out.track.points.size(), run.track.points.size());
  for (std::size_t i = 0; i < run.track.points.size(); ++i) {
    EXPECT_EQ(out.track.points[i].east_m, run.track.points[i].east_m) << i;
    EXPECT_EQ(out.track.points[i].sigma_m, run.track.points[i].sigma_m) << i;
  }
}

TEST(Smoother, WithFewerInteriorFixesThanTheChoiceNeedsTheRefittedShapeRuns) {
  // A walk with a fix every 2 minutes (3-4 interior fixes): too few held-out fixes to judge a shape by, so no
  // candidate is run and the track is the refitted shape's, the same to the bit.
  const ScoredWalk scored = MakeScoredWalk(2, 120.0);
  const sim::HandHeldWalk& w = scored.walk;
  ASSERT_LT(w.fixes.size() - 2, kMinShapeFolds);
  SmootherOptions no_choice;
  no_choice.choose_shape_by_held_out_fixes = false;
  const SmootherResult with = Smooth(w.epochs, w.fixes, SmootherOptions{}, &w.given);
  const SmootherResult without = Smooth(w.epochs, w.fixes, no_choice, &w.given);
  EXPECT_EQ(with.summary.shape_folds, 0u);
  EXPECT_EQ(with.summary.shape_choice.rfind("not chosen (", 0), 0u) << with.summary.shape_choice;
  ASSERT_EQ(with.track.points.size(), without.track.points.size());
  for (std::size_t i = 0; i < with.track.points.size(); ++i) {
    EXPECT_EQ(with.track.points[i].east_m, without.track.points[i].east_m) << i;
    EXPECT_EQ(with.track.points[i].north_m, without.track.points[i].north_m) << i;
  }
}

TEST(HandHeldWalk, SameOptionsSameWalkAndBadOptionsAreRefused) {
  sim::HandHeldWalkOptions o;
  o.seed = 5;
  const sim::HandHeldWalk a = sim::MakeHandHeldWalk(o), b = sim::MakeHandHeldWalk(o);
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  ASSERT_EQ(a.truth.size(), a.epochs.size() + 1);
  for (std::size_t i = 0; i < a.epochs.size(); ++i) EXPECT_EQ(a.epochs[i].heading_rad, b.epochs[i].heading_rad);
  // The fixes sit on the truth, 30 s apart.
  for (std::size_t k = 1; k < a.fixes.size(); ++k) EXPECT_NEAR(a.fixes[k].t_s - a.fixes[k - 1].t_s, 30.0, 1e-9);
  o.fix_interval_s = 0.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THROW(sim::MakeHandHeldWalk(o), std::invalid_argument);
}

// The speed mechanisms (sim/hand_held_walk.h), against what they are said to be: VeDBA's relative error an AR(1)
// of the stated SD and correlation time, measured against the walker's own speed model v = 4·VeDBA + 0.3 and the
// truth's own steps; stops standing still, their VeDBA within [0, 2·stop_vedba_g] and flagged stationary exactly
// where it falls below the deployment's threshold. Without them no epoch stands still.
TEST(HandHeldWalk, VedbaWandersAndStopsStandStillAsStated) {
  constexpr double kWalkerM = 4.0, kWalkerC = 0.3;  // sim/hand_held_walk.h, MakeHandHeldWalk.
  sim::HandHeldWalkOptions o;
  o.min_minutes = o.max_minutes = 120.0;  // 3600 epochs: the SD to about 10 %, the lag-1 correlation to 0.03.
  o.speed_noise_sd = 0.2;
  o.speed_noise_tau_s = 30.0;
  o.stops_per_s = 1.0 / 120.0;
  o.seed = 3;
  const sim::HandHeldWalk w = sim::MakeHandHeldWalk(o);
  const double threshold_g = DeploymentSettings{}.stationary_vedba_g;
  const auto true_speed_mps = [&](std::size_t i) {
    return std::hypot(w.truth[i + 1].east_m - w.truth[i].east_m, w.truth[i + 1].north_m - w.truth[i].north_m) /
           w.epochs[i].dt_s;
  };
  std::vector<double> error;  // VeDBA's relative error at the moving epochs, in order (a stop breaks the run).
  double sum_xy = 0.0, sum_xx = 0.0;
  std::size_t still = 0, flagged = 0;
  for (std::size_t i = 0; i < w.epochs.size(); ++i) {
    const Epoch& e = w.epochs[i];
    const double v = true_speed_mps(i);
    EXPECT_EQ(e.stationary, e.vedba_g < threshold_g) << "epoch " << i;
    flagged += e.stationary ? 1 : 0;
    if (v == 0.0) {
      ++still;
      EXPECT_LE(e.vedba_g, 2.0 * o.stop_vedba_g) << "epoch " << i;
      error.clear();  // The AR(1) runs on through a stop; only consecutive moving epochs are paired.
      continue;
    }
    error.push_back(e.vedba_g * kWalkerM / (v - kWalkerC) - 1.0);
    if (error.size() >= 2) {
      sum_xy += error[error.size() - 1] * error[error.size() - 2];
      sum_xx += error[error.size() - 2] * error[error.size() - 2];
    }
  }
  // About one stop of 10-40 s every 2 minutes: a fifth of the time or so; some stops below the threshold, not all.
  EXPECT_GT(still, w.epochs.size() / 20);
  EXPECT_LT(still, w.epochs.size() / 2);
  EXPECT_GT(flagged, 0u);
  EXPECT_LT(flagged, still);
  const double lag1 = sum_xy / sum_xx, expected_lag1 = std::exp(-2.0 / o.speed_noise_tau_s);
  EXPECT_NEAR(lag1, expected_lag1, 0.03);
  // The SD over all moving epochs, from the pairs' denominator (mean 0 by construction).
  double sum2 = 0.0, n = 0.0;
  for (std::size_t i = 0; i < w.epochs.size(); ++i) {
    const double v = true_speed_mps(i);
    if (v == 0.0) continue;
    const double x = w.epochs[i].vedba_g * kWalkerM / (v - kWalkerC) - 1.0;
    sum2 += x * x, n += 1.0;
  }
  std::printf("VeDBA's relative error: SD %.3f (stated %.2f), lag-1 correlation %.3f (stated %.3f); %zu of %zu epochs "
              "standing, %zu of them flagged stationary\n",
              std::sqrt(sum2 / n), o.speed_noise_sd, lag1, expected_lag1, still, w.epochs.size(), flagged);
  EXPECT_NEAR(std::sqrt(sum2 / n), o.speed_noise_sd, 0.1 * o.speed_noise_sd);

  // Without them: the walk as before, never still.
  sim::HandHeldWalkOptions plain;
  plain.seed = 3;
  for (const Epoch& e : sim::MakeHandHeldWalk(plain).epochs) EXPECT_FALSE(e.stationary);
  std::string why;
  o.speed_noise_sd = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o.speed_noise_sd = 0.2;
  o.stops_per_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o.stops_per_s = 1.0 / 120.0;
  o.speed_noise_tau_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o.speed_noise_tau_s = 30.0;
  o.stop_vedba_g = -0.01;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("stop_vedba_g"), std::string::npos) << why;
  o.stop_vedba_g = 0.02;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace
}  // namespace reckon
