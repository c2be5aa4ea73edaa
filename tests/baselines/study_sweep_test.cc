// End to end on synthetic trials: GPS alone, DR and DCDR at the paper's fix rates, scored by the evaluator and
// written by the report writers. The assertions are the paper's qualitative findings, which must hold on any
// tortuous path with a drifting DR: DCDR beats low-rate GPS, GPS alone underestimates distance more the fewer
// fixes it has, and DCDR's distance stays close to the truth (Results; Table 1; Figs 3–4).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "eval/evaluator.h"
#include "eval/figures.h"
#include "eval/report.h"

namespace reckon {
namespace {

constexpr double kTrialLength_s = 7200.0;
constexpr double kEpoch_s = 2.0;
// Width of the uniform noise on the 1 Hz GPS, metres: small, as the paper's low-passed 1 Hz GPS; larger noise
// inflates d_t itself (Ranacher et al. 2015), which the true-path scores show.
constexpr double kGpsNoise_m = 1.0;

struct Walker {
  double a1, w1, a2, w2, a3, w3, phase;
};

void TruePosition(const Walker& w, double t, double* x, double* y) {
  *x = w.a1 * std::sin(w.w1 * t) + w.a2 * std::sin(w.w2 * t + w.phase) + w.a3 * std::sin(w.w3 * t);
  *y = w.a1 * std::cos(0.8 * w.w1 * t) + w.a2 * std::cos(1.3 * w.w2 * t) + w.a3 * std::cos(0.9 * w.w3 * t + 1.0);
}

double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Trial {
  std::vector<TrackPoint> truth;   // the true path at 1 Hz
  std::vector<TrackPoint> gps1hz;  // 1 Hz GPS: truth + noise (the paper's ground truth)
  std::vector<Epoch> epochs;       // drifting DR inputs
};

Trial MakeTrial(const Walker& w, double speed_scale, double heading_bias_rad, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Trial trial;
  for (int t = 0; t <= static_cast<int>(kTrialLength_s); ++t) {
    double x, y;
    TruePosition(w, t, &x, &y);
    trial.truth.push_back({static_cast<double>(t), x, y, kNaN});
    const double noise_e = kGpsNoise_m * (Uniform(rng) - 0.5);
    const double noise_n = kGpsNoise_m * (Uniform(rng) - 0.5);
    trial.gps1hz.push_back({static_cast<double>(t), x + noise_e, y + noise_n, kNaN});
  }
  for (double t = 0.0; t < kTrialLength_s; t += kEpoch_s) {
    double xa, ya, xb, yb;
    TruePosition(w, t, &xa, &ya);
    TruePosition(w, t + kEpoch_s, &xb, &yb);
    Epoch e;
    e.t_s = t;
    e.dt_s = kEpoch_s;
    e.vedba_g = speed_scale * std::hypot(xb - xa, yb - ya) / kEpoch_s * (1.0 + 0.3 * (Uniform(rng) - 0.5));
    e.heading_rad = WrapTwoPi(std::atan2(xb - xa, yb - ya) + heading_bias_rad + 0.4 * (Uniform(rng) - 0.5));
    trial.epochs.push_back(e);
  }
  return trial;
}

std::vector<LocalFix> DownSample(const std::vector<TrackPoint>& gps1hz, double fixes_per_hour) {
  const double interval_s = 3600.0 / fixes_per_hour;
  std::vector<LocalFix> fixes;
  for (double t = 0.0; t <= kTrialLength_s + 1e-9; t += interval_s) {
    const TrackPoint& p = gps1hz[static_cast<std::size_t>(std::llround(t))];
    LocalFix f;
    f.t_s = p.t_s;
    f.east_m = p.east_m;
    f.north_m = p.north_m;
    fixes.push_back(f);
  }
  return fixes;
}

// GPS alone, DR and DCDR on every trial at every rate, scored against the 1 Hz GPS and the true path.
std::vector<MethodRateResult> ScoreSweep(const std::vector<Trial>& trials, const SpeedModel& model,
                                         const std::vector<double>& rates) {
  std::vector<MethodRateResult> results;
  for (double rate : rates) {
    MethodRateResult gps{"gps", rate, {}}, dr{"dr", rate, {}}, dcdr{"dcdr", rate, {}};
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const Trial& trial = trials[i];
      const auto fixes = DownSample(trial.gps1hz, rate);
      const double t0 = fixes.front().t_s;
      const double t1 = fixes.back().t_s;
      const Track tracks[3] = {GpsAlone(fixes), DeadReckon(trial.epochs, model, fixes.front()),
                               Dcdr(trial.epochs, model, fixes, nullptr, "walker" + std::to_string(i))};
      MethodRateResult* blocks[3] = {&gps, &dr, &dcdr};
      for (int m = 0; m < 3; ++m) {
        IndividualScore s;
        s.individual = "walker" + std::to_string(i + 1);
        s.trials_scored = {"t1"};
        s.vs_gps = Pool({ScoreTrack(tracks[m], trial.gps1hz, t0, t1)});
        s.has_vs_true = true;
        s.vs_true = Pool({ScoreTrack(tracks[m], trial.truth, t0, t1)});
        blocks[m]->individuals.push_back(s);
      }
    }
    results.push_back(gps);
    results.push_back(dr);
    results.push_back(dcdr);
  }
  return results;
}

TEST(StudySweep, ReproducesThePapersFindingsAndWritesTheReport) {
  const std::vector<double> rates = {720, 360, 240, 120, 60, 12, 6, 4, 2};
  const std::vector<Walker> walkers = {{300, 0.0021, 60, 0.013, 12, 0.09, 0.3},
                                       {250, 0.0017, 80, 0.011, 15, 0.07, 1.1},
                                       {350, 0.0025, 50, 0.017, 10, 0.11, 2.0},
                                       {280, 0.0019, 70, 0.015, 14, 0.08, 0.7}};
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  std::vector<Trial> trials;
  for (std::size_t i = 0; i < walkers.size(); ++i) {
    trials.push_back(MakeTrial(walkers[i], 1.0 + 0.04 * i, 0.05 + 0.03 * i, 100 + i));
  }
  const std::vector<MethodRateResult> results = ScoreSweep(trials, model, rates);

  auto median = [&](const std::string& method, double rate, bool dp, bool vs_true = false) {
    for (const MethodRateResult& r : results) {
      if (r.method != method || r.fixes_per_hour != rate) continue;
      std::vector<double> v;
      for (const IndividualScore& s : r.individuals) {
        const TrackScore& sc = vs_true ? s.vs_true : s.vs_gps;
        v.push_back(dp ? sc.dp : sc.rms_m);
      }
      return Percentile(v, 50.0);
    }
    return kNaN;
  };
  // DCDR beats GPS alone at 12 fixes per hour, by a wide margin (paper: 26 m against 275 m).
  EXPECT_LT(median("dcdr", 12, false), 0.5 * median("gps", 12, false));
  // GPS alone underestimates distance, more so at fewer fixes (Fig. 3B).
  EXPECT_LT(median("gps", 2, true), median("gps", 12, true));
  EXPECT_LT(median("gps", 12, true), median("gps", 720, true));
  EXPECT_LT(median("gps", 12, true), 0.9);
  // DCDR's distance hardly depends on the fix rate (Fig. 4B): within 15 % of the truth at 2 and at 12 per hour.
  EXPECT_NEAR(median("dcdr", 12, true), 1.0, 0.15);
  EXPECT_NEAR(median("dcdr", 2, true), 1.0, 0.15);
  EXPECT_NEAR(median("dcdr", 12, true, true), 1.0, 0.15);
  // Against the 1 Hz GPS the noise lengthens d_t, so every D_p is lower than against the true path.
  EXPECT_LT(median("dcdr", 12, true), median("dcdr", 12, true, true));
  // DCDR's error grows as fixes get sparser (Fig. 4A).
  EXPECT_LT(median("dcdr", 12, false), median("dcdr", 2, false));

  const std::filesystem::path dir = std::filesystem::path(RECKON_TEST_TMP) / "study_sweep";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Table1Options table;
  table.methods = {"dcdr", "gps"};
  const std::string md = Table1Markdown(results, table);
  EXPECT_NE(md.find("walker4"), std::string::npos);
  const FigureSummary sweep = WriteSweepFigures(results, dir.string(), "sweep", FigureOptions{});
  EXPECT_TRUE(sweep.ok) << sweep.message;
  const Trial& t = trials[0];
  const auto fixes12 = DownSample(t.gps1hz, 12);
  const auto fixes2 = DownSample(t.gps1hz, 2);
  std::vector<PathSeries> series = {
      {"Ground truth GPS (3600 fixes/h)", t.gps1hz, PathStyle::kLine},
      {"Down-sampled GPS (12 fixes/h)", GpsAlone(fixes12).points, PathStyle::kLinePoints},
      {"DR", DeadReckon(t.epochs, model, fixes12.front()).points, PathStyle::kLine},
      {"DCDR (2 fixes/h)", Dcdr(t.epochs, model, fixes2, nullptr).points, PathStyle::kLine},
      {"DCDR (12 fixes/h)", Dcdr(t.epochs, model, fixes12, nullptr).points, PathStyle::kLine},
      {"Drift-correction fixes (12/h)", GpsAlone(fixes12).points, PathStyle::kMarkers},
  };
  const FigureSummary path = WritePathFigure("walker1, trial t1", series, dir.string(), "path", FigureOptions{});
  EXPECT_TRUE(path.ok) << path.message;
}

}  // namespace
}  // namespace reckon
