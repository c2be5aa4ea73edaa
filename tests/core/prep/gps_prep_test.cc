// Tests for GPS preparation: the anti-alias filter's response, whole-second output, the regular fix schedule by
// exact counts, and the per-epoch GPS speed against closed forms.
#include "core/prep/gps_prep.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

constexpr double kGpsRateTolerance_hz = 1e-9;
constexpr double kPassbandRelTolerance = 0.01;    // 0.1 Hz passes within 1%
constexpr double kStopbandAmplitudeRatio = 0.1;   // 2 Hz attenuated by more than 20 dB
constexpr double kSpeedTolerance_mps = 1e-9;
constexpr double kEdgeMargin_s = 10.0;            // the FIR's ±4 s reach plus interpolation, kept off the ends

LocalFix At(double t, double east, double north, double speed = kNaN) {
  LocalFix f;
  f.t_s = t;
  f.east_m = east;
  f.north_m = north;
  f.speed_mps = speed;
  f.h_acc_m = 2.0 + 0.001 * t;
  return f;
}

TEST(DetectRateTest, MedianIntervalIgnoresGapsAndJitter) {
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) t.push_back(0.2 * i + (i % 3 == 0 ? 0.004 : 0.0));
  for (int i = 0; i < 20; ++i) t.push_back(100.0 + 0.2 * i);  // after an 80 s gap
  EXPECT_NEAR(DetectRateHz(t), 5.0, 0.2);
  const std::vector<double> regular = {10.0, 11.0, 12.0, 13.0};
  EXPECT_NEAR(DetectRateHz(regular), 1.0, kGpsRateTolerance_hz);
  EXPECT_TRUE(std::isnan(DetectRateHz({})));
  EXPECT_TRUE(std::isnan(DetectRateHz({3.0})));
}

TEST(GroundTruthTest, PassesSlowMotionAndRemovesFastMotion) {
  // 5 Hz fixes: east a 0.1 Hz sinusoid, north a 2 Hz cosine (which is +1 at every whole second: undecimated, it
  // would alias to a constant offset), speed a 0.1 Hz sinusoid too.
  const double amplitude = 10.0;
  std::vector<LocalFix> fixes;
  for (int i = 0; i < 5 * 200; ++i) {
    const double t = 1700000000.0 + 0.2 * i;
    fixes.push_back(At(t, amplitude * std::sin(2 * kPi * 0.1 * t), amplitude * std::cos(2 * kPi * 2.0 * t),
                       3.0 + std::sin(2 * kPi * 0.1 * t)));
  }
  const std::vector<LocalFix> truth = GroundTruth1Hz(fixes);
  ASSERT_GE(truth.size(), 199u);
  double worst_pass = 0.0, worst_stop = 0.0, worst_speed = 0.0;
  for (const LocalFix& f : truth) {
    EXPECT_EQ(f.t_s, std::round(f.t_s));
    if (f.t_s < fixes.front().t_s + kEdgeMargin_s || f.t_s > fixes.back().t_s - kEdgeMargin_s) continue;
    worst_pass = std::max(worst_pass, std::fabs(f.east_m - amplitude * std::sin(2 * kPi * 0.1 * f.t_s)));
    worst_stop = std::max(worst_stop, std::fabs(f.north_m));
    worst_speed = std::max(worst_speed, std::fabs(f.speed_mps - 3.0 - std::sin(2 * kPi * 0.1 * f.t_s)));
  }
  EXPECT_LT(worst_pass, kPassbandRelTolerance * amplitude);
  EXPECT_LT(worst_stop, kStopbandAmplitudeRatio * amplitude);
  EXPECT_LT(worst_speed, kPassbandRelTolerance * 1.0);
  // Accuracy is carried from the nearest fix: that fix is the one at the same whole second.
  EXPECT_DOUBLE_EQ(truth[50].h_acc_m, 2.0 + 0.001 * truth[50].t_s);
}

TEST(GroundTruthTest, ConstantVelocityIsUnchangedUpToTheEnds) {
  // A straight line is in the filter's passband everywhere, and unit DC gain keeps even the run's ends close.
  std::vector<LocalFix> fixes;
  for (int i = 0; i < 5 * 60; ++i) fixes.push_back(At(100.1 + 0.2 * i, 1.5 * (100.1 + 0.2 * i), -7.0));
  const std::vector<LocalFix> truth = GroundTruth1Hz(fixes);
  ASSERT_EQ(truth.size(), 59u);  // 101 .. 159
  EXPECT_DOUBLE_EQ(truth.front().t_s, 101.0);
  for (const LocalFix& f : truth) {
    EXPECT_NEAR(f.north_m, -7.0, 1e-9);
    if (f.t_s >= 106.0 && f.t_s <= 154.0) {
      EXPECT_NEAR(f.east_m, 1.5 * f.t_s, 1e-6) << f.t_s;
    }
  }
}

TEST(GroundTruthTest, GapsSplitRunsAndInventNothing) {
  std::vector<LocalFix> fixes;
  for (int i = 0; i <= 5 * 30; ++i) fixes.push_back(At(0.2 * i, i, 0.0));          // 0 .. 30 s
  for (int i = 0; i <= 5 * 30; ++i) fixes.push_back(At(42.6 + 0.2 * i, i, 0.0));   // 42.6 .. 72.6 s
  const std::vector<LocalFix> truth = GroundTruth1Hz(fixes);
  ASSERT_EQ(truth.size(), 31u + 30u);  // 0..30 and 43..72
  for (const LocalFix& f : truth) EXPECT_TRUE(f.t_s <= 30.0 || f.t_s >= 43.0) << f.t_s;
}

TEST(GroundTruthTest, AnIsolatedFixBetweenGapsIsLeftOutAndCounted) {
  // A lone 5 Hz fix on a whole second, with gaps longer than kGroundTruthMaxGap_s on both sides (two GPS outages
  // close together): the low-pass has less than a quarter of its weight there, so that second is undefined. It
  // once came out as a NaN position that stopped `reckon compare` (simulated study seeds 5 and 7).
  std::vector<LocalFix> fixes;
  for (int i = 0; i <= 5 * 20; ++i) fixes.push_back(At(0.2 * i, i, 0.0));         // 0 .. 20 s
  fixes.push_back(At(25.0, 3.0, 4.0));                                            // alone at 25 s
  for (int i = 0; i <= 5 * 20; ++i) fixes.push_back(At(30.0 + 0.2 * i, i, 0.0));  // 30 .. 50 s
  std::size_t unfiltered = 99;
  const std::vector<LocalFix> truth = GroundTruth1Hz(fixes, &unfiltered);
  EXPECT_EQ(unfiltered, 1u);
  ASSERT_EQ(truth.size(), 21u + 21u);  // 0..20 and 30..50, not 25
  for (const LocalFix& f : truth) {
    EXPECT_NE(f.t_s, 25.0);
    EXPECT_TRUE(std::isfinite(f.east_m) && std::isfinite(f.north_m)) << f.t_s;
  }
}

TEST(GroundTruthTest, OneHertzDataPassThrough) {
  std::vector<LocalFix> fixes;
  for (int i = 0; i < 30; ++i) fixes.push_back(At(10.3 + i, std::sin(i), std::cos(i)));
  fixes.push_back(At(45.3, 0.0, 0.0));
  const std::vector<LocalFix> truth = GroundTruth1Hz(fixes);
  ASSERT_EQ(truth.size(), fixes.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_EQ(truth[i].t_s, fixes[i].t_s);
    EXPECT_EQ(truth[i].east_m, fixes[i].east_m);
  }
  EXPECT_TRUE(GroundTruth1Hz({}).empty());
}

std::vector<LocalFix> OneHertzHour(double t0) {
  std::vector<LocalFix> truth;
  for (int i = 0; i < 3600; ++i) truth.push_back(At(t0 + i, i, -i));
  return truth;
}

TEST(FixScheduleTest, AGapOfDecadesIsCrossedWithoutLosingTheHourAfterIt) {
  // Two hours of 1 Hz truth 60 years apart (a stray stamp): every slot of both hours is filled, as for each alone.
  std::vector<LocalFix> truth = OneHertzHour(5000.0);
  const double later = 5000.0 + 60 * 365.25 * 86400.0;
  for (const LocalFix& f : OneHertzHour(later)) truth.push_back(f);
  for (double rate : {3600.0, 720.0, 7.0}) {
    const std::vector<LocalFix> both = RegularFixSchedule(truth, rate);
    std::size_t in_later_hour = 0;
    for (const LocalFix& f : both) in_later_hour += f.t_s >= later ? 1 : 0;
    EXPECT_EQ(both.size() - in_later_hour, RegularFixSchedule(OneHertzHour(5000.0), rate).size()) << rate;
    // The later hour's slots are those of the schedule that started 60 years earlier: as many as fit in it.
    EXPECT_GE(in_later_hour, static_cast<std::size_t>(rate) - 1) << rate;
    EXPECT_LE(in_later_hour, static_cast<std::size_t>(rate) + 1) << rate;
  }
}

TEST(FixScheduleTest, ExactCountsAndTimes) {
  const std::vector<LocalFix> truth = OneHertzHour(5000.0);
  for (double rate : {720.0, 360.0, 240.0, 120.0, 60.0, 12.0, 6.0, 4.0, 2.0}) {
    const std::vector<LocalFix> fixes = RegularFixSchedule(truth, rate);
    // The hour holds samples 0 .. 3599 s: scheduled times k·3600/N for k = 0 .. N − 1.
    ASSERT_EQ(fixes.size(), static_cast<std::size_t>(rate)) << rate;
    for (std::size_t k = 0; k < fixes.size(); ++k) EXPECT_DOUBLE_EQ(fixes[k].t_s, 5000.0 + k * 3600.0 / rate);
  }
  // 7 per hour: 514.29 s apart; each fix the truth sample nearest its scheduled time.
  const std::vector<LocalFix> seven = RegularFixSchedule(truth, 7.0);
  ASSERT_EQ(seven.size(), 7u);
  for (std::size_t k = 0; k < seven.size(); ++k) {
    EXPECT_LE(std::fabs(seven[k].t_s - (5000.0 + k * 3600.0 / 7.0)), kScheduleMatch_s);
    EXPECT_DOUBLE_EQ(seven[k].east_m, seven[k].t_s - 5000.0);
  }
}

TEST(FixesInsideEpochsTest, KeepsTheEpochSpanWithItsEndsAndNothingElse) {
  std::vector<Epoch> epochs(3);
  for (int i = 0; i < 3; ++i) {
    epochs[i].t_s = 100.0 + 2.0 * i;
    epochs[i].dt_s = 2.0;
  }
  // Span [100, 106]: 99.9 and 106.1 lie outside, both ends are inside.
  std::vector<LocalFix> fixes;
  for (double t : {99.9, 100.0, 103.0, 106.0, 106.1}) fixes.push_back(At(t, t, 0.0));
  const std::vector<LocalFix> inside = FixesInsideEpochs(fixes, epochs);
  ASSERT_EQ(inside.size(), 3u);
  EXPECT_EQ(inside.front().t_s, 100.0);
  EXPECT_EQ(inside[1].t_s, 103.0);
  EXPECT_EQ(inside.back().t_s, 106.0);
  EXPECT_TRUE(FixesInsideEpochs(fixes, {}).empty());
}

TEST(FixScheduleTest, AnOutageLosesItsFixWithoutMovingOthers) {
  std::vector<LocalFix> truth;
  for (const LocalFix& f : OneHertzHour(0.0)) {
    if (f.t_s < 590.0 || f.t_s > 610.0) truth.push_back(f);
  }
  const std::vector<LocalFix> fixes = RegularFixSchedule(truth, 12.0);
  ASSERT_EQ(fixes.size(), 11u);  // the fix due at 600 s is missing
  for (const LocalFix& f : fixes) {
    EXPECT_NE(f.t_s, 600.0);
    EXPECT_EQ(std::fmod(f.t_s, 300.0), 0.0);
  }
}

TEST(FixScheduleTest, BadRateIsAnInputError) {
  EXPECT_THROW(RegularFixSchedule(OneHertzHour(0.0), 0.0), InputError);
  EXPECT_THROW(RegularFixSchedule(OneHertzHour(0.0), -12.0), InputError);
  EXPECT_THROW(RegularFixSchedule(OneHertzHour(0.0), kNaN), InputError);
  EXPECT_TRUE(RegularFixSchedule({}, 12.0).empty());
}

std::vector<Epoch> EpochsFrom(double t0, int n) {
  std::vector<Epoch> epochs(n);
  for (int k = 0; k < n; ++k) epochs[k].t_s = t0 + 2.0 * k;
  return epochs;
}

TEST(GpsSpeedTest, MeanOfModuleSpeedInsideEachWindow) {
  std::vector<LocalFix> gps;
  for (int i = 0; i < 20; ++i) gps.push_back(At(100.0 + i, 0.0, 0.0, 0.1 * i));  // speed = 0.1·(t − 100)
  std::vector<Epoch> epochs = EpochsFrom(96.0, 14);
  AttachGpsMeanSpeed(gps, &epochs);
  for (const Epoch& e : epochs) {
    if (e.t_s < 100.0 || e.t_s >= 120.0) {
      EXPECT_TRUE(std::isnan(e.gps_speed_mps)) << e.t_s;
    } else {
      // Fixes at t and t + 1 inside [t, t + 2): mean 0.1·(t − 100 + 0.5).
      const double mean_mps = 0.1 * (e.t_s - 100.0 + 0.5);
      EXPECT_NEAR(e.gps_speed_mps, mean_mps, kSpeedTolerance_mps + test::FloatStorage(mean_mps)) << e.t_s;
    }
  }
}

TEST(GpsSpeedTest, PathLengthWhenFixesCarryNoSpeed) {
  // A circle of radius 20 m at 0.05 rad/s sampled at 1 Hz, offset half a second from the windows: the path length
  // through the interpolated edges is the chord sum, computed here directly.
  const double r = 20.0, w = 0.05;
  std::vector<LocalFix> gps;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.5 + i;
    gps.push_back(At(t, r * std::cos(w * t), r * std::sin(w * t)));
  }
  std::vector<Epoch> epochs = EpochsFrom(0.0, 31);
  AttachGpsMeanSpeed(gps, &epochs);
  const auto pos = [&](double t) {  // linear interpolation between the 1 Hz samples
    const double a = std::floor(t - 0.5) + 0.5, f = t - a;
    return std::make_pair((1 - f) * r * std::cos(w * a) + f * r * std::cos(w * (a + 1)),
                          (1 - f) * r * std::sin(w * a) + f * r * std::sin(w * (a + 1)));
  };
  for (const Epoch& e : epochs) {
    if (e.t_s < 0.5 || e.t_s + 2.0 > 59.5) {
      EXPECT_TRUE(std::isnan(e.gps_speed_mps)) << e.t_s;
      continue;
    }
    const double ts[] = {e.t_s, e.t_s + 0.5, e.t_s + 1.5, e.t_s + 2.0};
    double length = 0.0;
    for (int i = 0; i < 3; ++i) {
      const auto p = pos(ts[i]), q = pos(ts[i + 1]);
      length += std::hypot(q.first - p.first, q.second - p.second);
    }
    EXPECT_NEAR(e.gps_speed_mps, length / 2.0, kSpeedTolerance_mps + test::FloatStorage(length / 2.0)) << e.t_s;
    EXPECT_NEAR(e.gps_speed_mps, r * w, 0.001 * r * w);  // ≈ the true speed: chords of a gentle arc
  }
}

TEST(GpsSpeedTest, PathLengthIsNaNAcrossAGap) {
  std::vector<LocalFix> gps;
  for (int i = 0; i <= 10; ++i) gps.push_back(At(i, 1.0 * i, 0.0));
  for (int i = 14; i <= 20; ++i) gps.push_back(At(i, 1.0 * i, 0.0));  // 4 s outage between 10 and 14
  std::vector<Epoch> epochs = EpochsFrom(0.0, 10);
  AttachGpsMeanSpeed(gps, &epochs);
  for (const Epoch& e : epochs) {
    if (e.t_s + 2.0 <= 10.0 || (e.t_s >= 14.0 && e.t_s + 2.0 <= 20.0)) {
      EXPECT_NEAR(e.gps_speed_mps, 1.0, kSpeedTolerance_mps) << e.t_s;
    } else {
      EXPECT_TRUE(std::isnan(e.gps_speed_mps)) << e.t_s;
    }
  }
}

}  // namespace
}  // namespace reckon
