// Issue 3, "How we know it is credible": the default simulated study (9 dogs × 3–8 trials of 20–60 min) side by
// side with the paper. GPS alone at the paper's fix rates: each median proportional accuracy D_p (per individual,
// trials pooled as Table 1 does, median over individuals) must lie within a factor 1.5 of the paper's. The
// GPS-alone 2D-RMS and the distances per individual are printed beside the paper's, not asserted (docs/simulator.md
// explains why the paper's GPS-alone 2D-RMS cannot be matched by straight lines between fixes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "baselines/gps_alone.h"
#include "core/prep/geodesy.h"
#include "core/prep/gps_prep.h"
#include "core/prep/pipeline.h"
#include "eval/evaluator.h"
#include "sim/simulate.h"

namespace reckon::sim {
namespace {

struct PaperRate {
  double fixes_per_hour;
  double dp_median;   // Results/Discussion/Table 1
  double rms_median_m;  // NaN where the paper gives none
};
// 720/h: "median D_p > 0.88"; 60/h: 0.65 (Results, Fig. 3D); 12/h: 0.55 and 2D-RMS 274.96 m (Table 1);
// 2/h: distance underestimated by 74 % (D_p 0.26) and 2D-RMS 1970 m (Discussion).
constexpr PaperRate kPaper[] = {{720, 0.88, 8.37}, {60, 0.65, kNaN}, {12, 0.55, 274.96}, {2, 0.26, 1970.0}};
constexpr double kCredibilityFactor = 1.5;  // issue 3
constexpr double kPaperMedianDistance_km = 16.42;  // Table 1, ground truth per dog

TEST(PaperCredibilityTest, GpsAloneProportionalAccuracyWithinAFactorOfOnePointFive) {
  SimulationOptions o;  // the default study
  std::map<std::string, std::vector<TrackScore>> scores[4];
  std::map<std::string, double> distance_m;
  for (const PlannedDeployment& p : PlanStudy(o)) {
    const std::string& id = p.individual.id;
    {
      const SimulatedTrial t = SimulateTrial(o, p.individual, p.trial, p.start_s, p.duration_s);
      // The paper's protocol on the simulated GPS: accuracy filter, 1 Hz ground truth, fixes down-sampled from it.
      const LocalFrame frame = FrameAtFirstGoodFix(t.gps, 10.0, t.id);
      const std::vector<LocalFix> truth = GroundTruth1Hz(ToLocalFixes(t.gps, frame, 10.0, nullptr));
      const std::vector<TrackPoint> truth_points = AsTrackPoints(truth);
      for (std::size_t q = 1; q < truth_points.size(); ++q) {
        distance_m[id] += std::hypot(truth_points[q].east_m - truth_points[q - 1].east_m,
                                     truth_points[q].north_m - truth_points[q - 1].north_m);
      }
      for (int r = 0; r < 4; ++r) {
        const std::vector<LocalFix> fixes = RegularFixSchedule(truth, kPaper[r].fixes_per_hour);
        if (fixes.size() < 2) continue;  // a trial shorter than one interval has no GPS-alone path
        scores[r][id].push_back(ScoreTrack(GpsAlone(fixes), truth_points, fixes.front().t_s, fixes.back().t_s));
      }
    }
  }
  std::vector<double> km;
  for (const auto& [id, d] : distance_m) km.push_back(d / 1000.0);
  std::printf("distance per individual (1 Hz ground truth): median %.2f km [p25 %.2f, p75 %.2f]; paper %.2f km\n",
              Percentile(km, 50), Percentile(km, 25), Percentile(km, 75), kPaperMedianDistance_km);
  std::printf("%10s %12s %10s %14s %12s\n", "fixes/h", "sim D_p", "paper D_p", "sim 2D-RMS m", "paper m");
  for (int r = 0; r < 4; ++r) {
    std::vector<double> dp, rms;
    for (const auto& [id, list] : scores[r]) {
      const TrackScore pooled = Pool(list);
      dp.push_back(pooled.dp);
      rms.push_back(pooled.rms_m);
    }
    const double sim_dp = Percentile(dp, 50);
    std::printf("%10.0f %12.3f %10.2f %14.1f %12.1f\n", kPaper[r].fixes_per_hour, sim_dp, kPaper[r].dp_median,
                Percentile(rms, 50), kPaper[r].rms_median_m);
    EXPECT_GT(sim_dp, kPaper[r].dp_median / kCredibilityFactor) << kPaper[r].fixes_per_hour << " fixes/h";
    EXPECT_LT(sim_dp, kPaper[r].dp_median * kCredibilityFactor) << kPaper[r].fixes_per_hour << " fixes/h";
  }
}

}  // namespace
}  // namespace reckon::sim
