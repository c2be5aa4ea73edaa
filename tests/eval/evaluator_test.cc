// Tests for the evaluator: scores against closed forms, pooling by hand, MATLAB percentiles against the paper's own
// Table 1, cross-validation on paths with known chord errors, and the deterministic random choices.
#include "eval/evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kTolerance_m = 1e-9;

TrackPoint Pt(double t, double x, double y) { return TrackPoint{t, x, y, kNaN}; }

LocalFix Fix(double t, double x, double y) {
  LocalFix f;
  f.t_s = t;
  f.east_m = x;
  f.north_m = y;
  return f;
}

// A circle of radius r_m centred on the origin, traversed once every period_s, sampled at 1 Hz over [0, n).
std::vector<TrackPoint> Circle(double r_m, double period_s, int n) {
  std::vector<TrackPoint> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / period_s;
    pts.push_back(Pt(i, r_m * std::sin(a), r_m * std::cos(a)));
  }
  return pts;
}

TEST(ScoreTrack, ConstantOffsetGivesItsLengthAsRms) {
  // The truth shifted by (3, 4): every error is 5 m, and the two paths have the same length (D_p = 1).
  const auto truth = Circle(100.0, 120.0, 200);
  Track est;
  est.method = "shifted";
  for (const TrackPoint& p : truth) est.points.push_back(Pt(p.t_s, p.east_m + 3.0, p.north_m + 4.0));
  const TrackScore s = ScoreTrack(est, truth, 10.0, 150.0);
  EXPECT_EQ(s.n_seconds, 141u);
  EXPECT_NEAR(s.rms_m, 5.0, kTolerance_m);
  EXPECT_NEAR(s.max_error_m, 5.0, kTolerance_m);
  EXPECT_NEAR(s.sum_sq_m2, 141.0 * 25.0, 1e-7);
  // d_t: 140 chords of a 1 Hz polygon on the circle, each 2r·sin(π/120).
  const double chord = 2.0 * 100.0 * std::sin(kPi / 120.0);
  EXPECT_NEAR(s.d_t_m, 140.0 * chord, 1e-7);
  EXPECT_NEAR(s.dp, 1.0, 1e-12);
  EXPECT_EQ(s.n_clamped, 0u);
}

TEST(ScoreTrack, GpsAloneOnACircleMatchesClosedForm) {
  // Fixes every 30 s on a circle of period 120 s (4 per lap): d_a is four chords r·√2 per lap; the error at time t
  // in a segment is the distance between the arc point and the chord point at the same time fraction.
  const double r = 50.0;
  const auto truth = Circle(r, 120.0, 241);
  Track gps;
  for (int t = 0; t <= 240; t += 30) gps.points.push_back(truth[t]);
  const TrackScore s = ScoreTrack(gps, truth, 0.0, 240.0);
  double sum_sq = 0.0;
  for (int t = 0; t <= 240; ++t) {
    const double a = 2.0 * kPi * t / 120.0;
    const int seg = std::min(t / 30, 7);
    const double f = (t - 30.0 * seg) / 30.0;
    const double a0 = 2.0 * kPi * (30.0 * seg) / 120.0;
    const double a1 = a0 + kPi / 2.0;
    const double cx = (1 - f) * r * std::sin(a0) + f * r * std::sin(a1);
    const double cy = (1 - f) * r * std::cos(a0) + f * r * std::cos(a1);
    sum_sq += std::pow(cx - r * std::sin(a), 2) + std::pow(cy - r * std::cos(a), 2);
  }
  EXPECT_EQ(s.n_seconds, 241u);
  EXPECT_NEAR(s.rms_m, std::sqrt(sum_sq / 241.0), kTolerance_m);
  EXPECT_NEAR(s.d_a_m, 8.0 * r * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.d_t_m, 240.0 * 2.0 * r * std::sin(kPi / 120.0), 1e-9);
  EXPECT_NEAR(s.dp, s.d_a_m / s.d_t_m, 1e-15);
}

TEST(ScoreTrack, ApparentDistanceIsClippedToTheFixInterval) {
  // Estimate on the line x = t (1 m/s) at 2 s steps over [0, 100]; scored over [10.5, 20.5]: d_a = 10 m exactly,
  // although the estimate's own points inside are at 12, 14, …, 20.
  Track est;
  for (int t = 0; t <= 100; t += 2) est.points.push_back(Pt(t, t, 0.0));
  std::vector<TrackPoint> truth;
  for (int t = 0; t <= 100; ++t) truth.push_back(Pt(t + 0.5, t + 0.5, 0.0));
  const TrackScore s = ScoreTrack(est, truth, 10.5, 20.5);
  EXPECT_NEAR(s.d_a_m, 10.0, kTolerance_m);
  EXPECT_NEAR(s.d_t_m, 10.0, kTolerance_m);
  EXPECT_EQ(s.n_seconds, 11u);
  EXPECT_NEAR(s.rms_m, 0.0, kTolerance_m);
}

TEST(ScoreTrack, CountsTruthOutsideTheEstimateAsClamped) {
  Track est;
  est.points = {Pt(0.0, 0.0, 0.0), Pt(5.0, 0.0, 0.0)};
  std::vector<TrackPoint> truth;
  for (int t = 0; t <= 10; ++t) truth.push_back(Pt(t, 0.0, 0.0));
  const TrackScore s = ScoreTrack(est, truth, 0.0, 10.0);
  EXPECT_EQ(s.n_clamped, 5u);
}

TEST(ScoreTrack, RefusesBadInput) {
  Track empty;
  const std::vector<TrackPoint> truth = {Pt(0, 0, 0), Pt(1, 1, 0)};
  EXPECT_THROW(ScoreTrack(empty, truth, 0.0, 1.0), InputError);
  Track one;
  one.points = {Pt(0, 0, 0)};
  EXPECT_THROW(ScoreTrack(one, truth, 1.0, 0.0), InputError);
  EXPECT_THROW(ScoreTrack(one, truth, kNaN, 1.0), InputError);
  EXPECT_THROW(ScoreTrack(one, {Pt(1, 0, 0), Pt(1, 0, 0)}, 0.0, 1.0), InputError);
}

TEST(ScoreTrack, NoTruthInTheIntervalGivesAnEmptyScore) {
  Track one;
  one.points = {Pt(0, 0, 0)};
  const TrackScore s = ScoreTrack(one, {Pt(5, 0, 0)}, 0.0, 1.0);
  EXPECT_EQ(s.n_seconds, 0u);
  EXPECT_TRUE(std::isnan(s.rms_m));
}

TEST(CountCoverage, CountsTheSecondsInsideEachCircleByHand) {
  // A track 0.1·i m east of the truth at second i with sigma_m (its DRMS) 1 m: inside the 2DRMS circle while
  // 0.1·i <= 2, inside the 95 % circle while 0.1·i <= sqrt(-ln 0.05) = 1.7308. Seconds 0-40 scored.
  std::vector<TrackPoint> truth;
  Track est;
  for (int i = 0; i <= 50; ++i) {
    truth.push_back(Pt(i, 0.0, 0.0));
    est.points.push_back(TrackPoint{static_cast<double>(i), 0.1 * i, 0.0, 1.0});
  }
  Coverage c;
  CountCoverage(est, truth, 0.0, 40.0, &c);
  EXPECT_EQ(c.seconds, 41u);
  EXPECT_EQ(c.in_2drms, 21u);  // 0-20.
  EXPECT_EQ(c.in_95, 18u);     // 0-17.
  EXPECT_NEAR(kCircle95PerDrms * kCircle95PerDrms, -std::log(0.05), 1e-12);
  CountCoverage(est, truth, 41.0, 50.0, &c);  // Adds: 10 more seconds, all outside.
  EXPECT_EQ(c.seconds, 51u);
  EXPECT_EQ(c.in_95, 18u);
  // A track without sigma_m (DCDR's, GPS alone) has nothing to cover with: no second counts.
  for (TrackPoint& p : est.points) p.sigma_m = kNaN;
  Coverage none;
  CountCoverage(est, truth, 0.0, 50.0, &none);
  EXPECT_EQ(none.seconds, 0u);
}

TEST(Pool, RmsOverAllSecondsAndSummedDistances) {
  TrackScore a;
  a.n_seconds = 100;
  a.sum_sq_m2 = 100 * 9.0;  // RMS 3
  a.d_a_m = 900.0;
  a.d_t_m = 1000.0;
  TrackScore b;
  b.n_seconds = 300;
  b.sum_sq_m2 = 300 * 25.0;  // RMS 5
  b.d_a_m = 2100.0;
  b.d_t_m = 2000.0;
  const TrackScore p = Pool({a, b});
  // sqrt((100·9 + 300·25) / 400) = sqrt(21), not the mean of the RMS values (4).
  EXPECT_NEAR(p.rms_m, std::sqrt(21.0), 1e-12);
  EXPECT_EQ(p.n_seconds, 400u);
  EXPECT_NEAR(p.d_a_m, 3000.0, 1e-12);
  EXPECT_NEAR(p.d_t_m, 3000.0, 1e-12);
  EXPECT_NEAR(p.dp, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(Pool({}).rms_m));
}

// The paper's Table 1 (Dewhirst et al. 2016), nine dogs: each column and its printed 25th/50th/75th percentile
// rows, computed by the authors in MATLAB. The values are printed to two decimals, so a column's percentile can be
// off by the rounding of the inputs and of the output: at most 0.005 + 0.005.
constexpr double kTableRounding = 0.01;

struct TableColumn {
  const char* name;
  std::vector<double> values;
  double p25, median, p75;
};

TEST(Percentile, ReproducesThePapersTable1) {
  const std::vector<TableColumn> columns = {
      {"ground truth d_t (km)", {16.15, 21.13, 10.67, 11.87, 19.52, 13.49, 16.42, 18.68, 21.36}, 13.08, 16.42,
       19.92},
      {"DCDR 2D-RMS (m)", {37.51, 26.30, 32.29, 19.94, 15.01, 29.14, 23.99, 20.09, 26.82}, 20.05, 26.30, 29.93},
      {"DCDR d_a (km)", {16.77, 21.17, 10.43, 12.41, 20.42, 12.86, 16.34, 18.84, 21.35}, 12.75, 16.77, 20.61},
      {"DCDR % diff", {-3.83, -0.20, 2.32, -4.54, -4.61, 4.61, 0.51, -0.85, 0.03}, -4.01, -0.20, 0.96},
      {"GPS 2D-RMS (m)", {220.23, 369.43, 158.07, 233.48, 433.99, 274.96, 222.82, 293.89, 463.25}, 222.17, 274.96,
       385.57},
      {"GPS d_t - d_a (km)", {7.40, 9.58, 6.89, 4.79, 5.94, 5.12, 8.43, 7.26, 10.47}, 5.73, 7.26, 8.71},
      {"GPS D_p", {0.54, 0.55, 0.35, 0.60, 0.70, 0.62, 0.49, 0.61, 0.51}, 0.50, 0.55, 0.61},
  };
  for (const TableColumn& c : columns) {
    EXPECT_NEAR(Percentile(c.values, 25.0), c.p25, kTableRounding) << c.name;
    EXPECT_NEAR(Percentile(c.values, 50.0), c.median, kTableRounding) << c.name;
    EXPECT_NEAR(Percentile(c.values, 75.0), c.p75, kTableRounding) << c.name;
    const Quartiles q = ComputeQuartiles(c.values);
    EXPECT_EQ(q.p25, Percentile(c.values, 25.0));
    EXPECT_EQ(q.p75, Percentile(c.values, 75.0));
  }
  // The definition matters: the "(n − 1)·p" rule (numpy's default) would put DCDR's 25th percentile at the 3rd
  // value, 20.09, which is more than kTableRounding from the printed 20.05; so this test tells the rules apart.
}

TEST(Percentile, SmallCasesByHand) {
  constexpr double kTolerance = 1e-12;
  // n = 4: x_i at 12.5, 37.5, 62.5, 87.5 %. 25 % is halfway between x_1 and x_2.
  EXPECT_NEAR(Percentile({4.0, 1.0, 3.0, 2.0}, 25.0), 1.5, kTolerance);
  EXPECT_NEAR(Percentile({4.0, 1.0, 3.0, 2.0}, 50.0), 2.5, kTolerance);
  EXPECT_NEAR(Percentile({4.0, 1.0, 3.0, 2.0}, 10.0), 1.0, kTolerance);  // below 12.5 %: clamped
  EXPECT_NEAR(Percentile({4.0, 1.0, 3.0, 2.0}, 95.0), 4.0, kTolerance);  // above 87.5 %: clamped
  EXPECT_NEAR(Percentile({7.0}, 75.0), 7.0, kTolerance);
  EXPECT_NEAR(Percentile({1.0, kNaN, 3.0}, 50.0), 2.0, kTolerance);  // NaN ignored
  EXPECT_TRUE(std::isnan(Percentile({}, 50.0)));
  EXPECT_TRUE(std::isnan(Percentile({kNaN}, 50.0)));
  EXPECT_THROW(Percentile({1.0}, 101.0), InputError);
  EXPECT_THROW(Percentile({1.0}, -1.0), InputError);
}

TEST(CrossValidate, StraightConstantSpeedPathHasNoError) {
  std::vector<LocalFix> fixes;
  for (int i = 0; i < 20; ++i) fixes.push_back(Fix(10.0 * i, 3.0 * i, -2.0 * i));
  const CorrectionFunction straight_lines = [](const std::vector<LocalFix>& kept) {
    Track t;
    t.method = "gps";
    for (const LocalFix& f : kept) t.points.push_back(Pt(f.t_s, f.east_m, f.north_m));
    return t;
  };
  const CrossValidationScore s = CrossValidate(fixes, 3, straight_lines);
  // Held out: 3, 6, 9, 12, 15, 18 (19 is the last fix and is kept).
  EXPECT_EQ(s.held_out, (std::vector<std::size_t>{3, 6, 9, 12, 15, 18}));
  EXPECT_EQ(s.n_kept, 14u);
  EXPECT_NEAR(s.rms_m, 0.0, kTolerance_m);
}

TEST(CrossValidate, CircleHeldOutFixErrorIsTheSagitta) {
  // Fixes every 10° on a circle of radius 200 m; holding out every 2nd leaves chords of 20°, whose midpoint lies
  // r·(1 − cos 10°) inside the held-out fix (the sagitta).
  const double r = 200.0;
  std::vector<LocalFix> fixes;
  for (int i = 0; i <= 36; ++i) {
    const double a = i * kPi / 18.0;
    fixes.push_back(Fix(i * 5.0, r * std::sin(a), r * std::cos(a)));
  }
  const CrossValidationScore s = CrossValidate(fixes, 2, [](const std::vector<LocalFix>& kept) {
    Track t;
    for (const LocalFix& f : kept) t.points.push_back(Pt(f.t_s, f.east_m, f.north_m));
    return t;
  });
  const double sagitta = r * (1.0 - std::cos(kPi / 18.0));
  EXPECT_EQ(s.n_held_out, 17u);
  EXPECT_NEAR(s.rms_m, sagitta, 1e-9);
  EXPECT_NEAR(s.median_m, sagitta, 1e-9);
  EXPECT_NEAR(s.max_m, sagitta, 1e-9);
}

TEST(CrossValidate, RefusesBadInput) {
  const std::vector<LocalFix> three = {Fix(0, 0, 0), Fix(1, 1, 1), Fix(2, 2, 2)};
  const CorrectionFunction nothing = [](const std::vector<LocalFix>&) { return Track{}; };
  EXPECT_THROW(CrossValidate(three, 1, nothing), InputError);
  EXPECT_THROW(CrossValidate({Fix(0, 0, 0), Fix(1, 1, 1)}, 2, nothing), InputError);
  EXPECT_THROW(CrossValidate(three, 2, nothing), InputError);  // empty track returned
}

TEST(ChooseTrainingTrials, DeterministicAndIndependentOfOrderAndOthers) {
  std::map<std::string, std::vector<std::string>> study = {
      {"dog1", {"t1", "t2", "t3"}}, {"dog2", {"a", "b"}}, {"dog3", {"only"}}, {"dog4", {"x", "y", "z", "w"}}};
  const auto a = ChooseTrainingTrials(study, 42);
  EXPECT_EQ(a, ChooseTrainingTrials(study, 42));
  for (const auto& [individual, trial] : a) {
    const auto& trials = study.at(individual);
    EXPECT_NE(std::find(trials.begin(), trials.end(), trial), trials.end()) << individual;
  }
  EXPECT_EQ(a.at("dog3"), "only");
  auto reordered = study;
  std::reverse(reordered["dog1"].begin(), reordered["dog1"].end());
  std::reverse(reordered["dog4"].begin(), reordered["dog4"].end());
  reordered["dog0"] = {"p", "q"};
  const auto b = ChooseTrainingTrials(reordered, 42);
  for (const auto& [individual, trial] : a) EXPECT_EQ(b.at(individual), trial) << individual;
}

TEST(ChooseTrainingTrials, SeedsMatterAndChoicesAreUniform) {
  // 3000 individuals with 3 trials: each trial is chosen about 1000 times; σ = sqrt(3000·(1/3)·(2/3)) ≈ 25.8, so a
  // 5σ band fails only for a broken draw.
  std::map<std::string, std::vector<std::string>> study;
  for (int i = 0; i < 3000; ++i) study["ind" + std::to_string(i)] = {"a", "b", "c"};
  const auto one = ChooseTrainingTrials(study, 1);
  const auto two = ChooseTrainingTrials(study, 2);
  std::map<std::string, int> counts;
  int differ = 0;
  for (const auto& [individual, trial] : one) {
    ++counts[trial];
    differ += (two.at(individual) != trial);
  }
  constexpr double kFiveSigma = 5.0 * 25.82;
  for (const char* t : {"a", "b", "c"}) EXPECT_NEAR(counts[t], 1000.0, kFiveSigma) << t;
  EXPECT_NEAR(differ, 2000.0, 5.0 * 25.82);  // another seed agrees by chance one time in three
}

TEST(ChooseTrainingTrials, RefusesIndividualWithoutTrials) {
  EXPECT_THROW(ChooseTrainingTrials({{"dog9", {}}}, 1), InputError);
}

TEST(InjectOutliers, DisplacesTheRequestedShareWithinTheDistanceRange) {
  std::vector<LocalFix> fixes;
  for (int i = 0; i < 1000; ++i) fixes.push_back(Fix(i, 0.5 * i, 0.0));
  std::vector<bool> injected;
  const auto out = InjectOutliers(fixes, 0.1, 50.0, 200.0, 7, &injected);
  ASSERT_EQ(out.size(), fixes.size());
  ASSERT_EQ(injected.size(), fixes.size());
  int count = 0;
  double sum_sin = 0.0, sum_cos = 0.0;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const double dx = out[i].east_m - fixes[i].east_m;
    const double dy = out[i].north_m - fixes[i].north_m;
    const double d = std::hypot(dx, dy);
    EXPECT_EQ(out[i].t_s, fixes[i].t_s);
    if (injected[i]) {
      ++count;
      EXPECT_GE(d, 50.0 - 1e-9);
      EXPECT_LE(d, 200.0 + 1e-9);
      sum_sin += dx / d;
      sum_cos += dy / d;
    } else {
      EXPECT_EQ(d, 0.0);
    }
  }
  EXPECT_EQ(count, 100);
  // Uniform directions: the mean unit vector of 100 has σ ≈ sqrt(1/200) ≈ 0.071 per component.
  EXPECT_NEAR(sum_sin / count, 0.0, 5 * 0.071);
  EXPECT_NEAR(sum_cos / count, 0.0, 5 * 0.071);
  const auto again = InjectOutliers(fixes, 0.1, 50.0, 200.0, 7, nullptr);
  for (std::size_t i = 0; i < fixes.size(); ++i) EXPECT_EQ(again[i].east_m, out[i].east_m);
  const auto other = InjectOutliers(fixes, 0.1, 50.0, 200.0, 8, nullptr);
  int same = 0;
  for (std::size_t i = 0; i < fixes.size(); ++i) same += (other[i].east_m == out[i].east_m);
  EXPECT_LT(same, 1000);
}

TEST(InjectOutliers, RefusesBadArguments) {
  const std::vector<LocalFix> fixes = {Fix(0, 0, 0)};
  EXPECT_THROW(InjectOutliers(fixes, 1.5, 1.0, 2.0, 1, nullptr), InputError);
  EXPECT_THROW(InjectOutliers(fixes, -0.1, 1.0, 2.0, 1, nullptr), InputError);
  EXPECT_THROW(InjectOutliers(fixes, 0.5, 3.0, 2.0, 1, nullptr), InputError);
  EXPECT_THROW(InjectOutliers(fixes, 0.5, -1.0, 2.0, 1, nullptr), InputError);
}

}  // namespace
}  // namespace reckon
