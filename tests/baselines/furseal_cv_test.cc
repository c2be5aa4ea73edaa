// Cross-validation on a real recording without dense ground truth: the northern fur seal of the R package
// TrackReconstruction (data/fixtures/furseal-trackreconstruction, GPL ≥ 2). Six Fastloc fixes fall inside the
// 2.3 h of accelerometer and magnetometer data; every second one of the interior fixes is held out, GPS alone and
// DCDR are corrected with the rest and scored at the held-out fixes (docs/evaluation.md, "Without dense ground truth").
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "baselines/dcdr.h"
#include "baselines/gps_alone.h"
#include "core/io/deployment.h"
#include "core/prep/pipeline.h"
#include "eval/evaluator.h"

namespace reckon {
namespace {

// A speed model from the kept fixes alone (the seal has no dense GPS to fit the paper's model on): v = m·VeDBA
// through the origin, m by least squares of each kept segment's straight-line distance on Σ VeDBA·Δt over it.
// Straight lines understate a tortuous path, so this m is a lower bound; it only has to be the same for every run.
SpeedModel SegmentSpeedModel(const std::vector<Epoch>& epochs, const std::vector<LocalFix>& fixes) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i + 1 < fixes.size(); ++i) {
    double a = 0.0;
    for (const Epoch& e : epochs) {
      if (e.t_s >= fixes[i].t_s && e.t_s + e.dt_s <= fixes[i + 1].t_s && std::isfinite(e.vedba_g)) {
        a += e.vedba_g * e.dt_s;
      }
    }
    const double d = std::hypot(fixes[i + 1].east_m - fixes[i].east_m, fixes[i + 1].north_m - fixes[i].north_m);
    num += a * d;
    den += a * a;
  }
  SpeedModel m;
  m.m_mps_per_g = den > 0.0 ? num / den : 0.0;
  return m;
}

TEST(FursealCrossValidation, GpsAloneAndDcdrAtHeldOutFixes) {
  const PreparedDeployment p =
      Prepare(ReadDeployment(std::string(RECKON_DATA_DIR) + "/fixtures/furseal-trackreconstruction/deployment.toml"));
  ASSERT_FALSE(p.epochs.empty());
  const double begin = p.epochs.front().t_s;
  const double end = p.epochs.back().t_s + p.epochs.back().dt_s;
  std::vector<LocalFix> fixes;
  for (const LocalFix& f : p.fixes) {
    if (f.t_s >= begin && f.t_s <= end) fixes.push_back(f);
  }
  // The fixture's README counts 6 fixes inside the window (counted outside reckon).
  ASSERT_EQ(fixes.size(), 6u);

  const CrossValidationScore gps = CrossValidate(fixes, 2, [](const std::vector<LocalFix>& kept) {
    return GpsAlone(kept);
  });
  const CrossValidationScore dcdr = CrossValidate(fixes, 2, [&](const std::vector<LocalFix>& kept) {
    return Dcdr(p.epochs, SegmentSpeedModel(p.epochs, kept), kept, nullptr, p.id);
  });
  // Indices 2 and 4 are held out (0 and 5 are the ends; k = 2).
  EXPECT_EQ(gps.held_out, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(dcdr.held_out, gps.held_out);
  EXPECT_EQ(dcdr.n_kept, 4u);
  for (const CrossValidationScore* s : {&gps, &dcdr}) {
    ASSERT_EQ(s->errors_m.size(), 2u);
    for (double e : s->errors_m) {
      EXPECT_TRUE(std::isfinite(e));
      // A fur seal swims at most a few m/s; the kept neighbours are at most ~80 min apart, so no sensible
      // reconstruction is further than 15 km from a held-out fix.
      EXPECT_LT(e, 15000.0);
    }
  }
  std::cout << "fur seal cross-validation (k = 2, " << gps.n_held_out << " held out): GPS alone RMS " << gps.rms_m
            << " m, DCDR RMS " << dcdr.rms_m << " m\n";
  RecordProperty("gps_rms_m", std::to_string(gps.rms_m));
  RecordProperty("dcdr_rms_m", std::to_string(dcdr.rms_m));
}

}  // namespace
}  // namespace reckon
