// The paper's study, end to end: the default simulated study (9 dogs × 3–8 trials, seed 1) through the files, the
// readers, the pipeline and `reckon compare`, side by side with the paper's figures (issue 3, "How we know it is
// credible", and issue 5, "What it must reach"). It prints both and asserts the credibility factors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/compare.h"
#include "sim/simulate.h"

namespace reckon::app {
namespace {
namespace fs = std::filesystem;

constexpr double kCredibilityFactor = 1.5;          // issue 3
constexpr double kPaperDcdrRms12_m = 26.30;         // Table 1, DCDR median 2D-RMS at 12 fixes/h
constexpr double kSmootherRatioAt12 = 0.7;        // issue 5: at most 0.7 x DCDR at 12 fixes/h
constexpr double kSelfCalRatioAt12 = 0.8;         // issue 5: self-calibrated, at most 0.8 x trained DCDR
constexpr double kPaperGpsDp[][2] = {{720, 0.88}, {60, 0.65}, {12, 0.55}, {2, 0.26}};  // Results, Table 1, Discussion

// One test, so that the study is simulated and compared once (CTest runs each test in its own process, and the
// sections share one study). The sections are SCOPED_TRACEd so that a failure names its claim.
class PaperStudy {
 public:
  PaperStudy() {
    const fs::path dir = fs::path(RECKON_TEST_TMP) / "paper_study";
    fs::remove_all(dir);
    sim::SimulationOptions sim;  // The default study, seed 1.
    sim::SimulateStudy(sim, (dir / "study").string());
    CompareOptions o;
    o.make_figures = false;
    o.tracks = TrackSelection::kNone;
    std::ostringstream sink;
    {
      // Put std::cout back even when RunCompare throws, so that the failure is reported instead of crashing.
      struct Restore {
        std::streambuf* old;
        ~Restore() { std::cout.rdbuf(old); }
      } restore{std::cout.rdbuf(sink.rdbuf())};
      RunCompare((dir / "study").string(), (dir / "out").string(), o);
    }
    std::ifstream in(dir / "out" / "summary.json");
    summary_ = nlohmann::json::parse(in);
  }
  double Median(const char* methods, const char* method, double rate, const char* what) const {
    const nlohmann::json& v = summary_[methods][method][RateKey(rate)][what]["median"];
    return v.is_number() ? v.get<double>() : kNaN;
  }
  const nlohmann::json& summary() const { return summary_; }

 private:
  nlohmann::json summary_;
};

void GpsAloneProportionalAccuracyAsThePaper(const PaperStudy& study) {
  SCOPED_TRACE("GPS alone: median D_p within a factor 1.5 of the paper's (issue 3)");
  std::printf("%8s %10s %10s %14s\n", "fixes/h", "sim D_p", "paper D_p", "sim 2D-RMS m");
  for (const auto& [rate, paper] : kPaperGpsDp) {
    const double dp = study.Median("methods", "gps", rate, "dp");
    std::printf("%8.0f %10.3f %10.2f %14.1f\n", rate, dp, paper, study.Median("methods", "gps", rate, "rms_m"));
    EXPECT_GT(dp, paper / kCredibilityFactor) << rate << " fixes/h";
    EXPECT_LT(dp, paper * kCredibilityFactor) << rate << " fixes/h";
  }
}

void DcdrPositionErrorAsThePaperAtTwelveFixesPerHour(const PaperStudy& study) {
  SCOPED_TRACE("DCDR: median 2D-RMS at 12 fixes/h within a factor 1.5 of the paper's (issue 3)");
  const double rms = study.Median("methods", "dcdr", 12, "rms_m");
  std::printf("DCDR median 2D-RMS at 12 fixes/h: simulated %.2f m, paper %.2f m (Table 1 range 15-38 m)\n", rms,
              kPaperDcdrRms12_m);
  EXPECT_GT(rms, kPaperDcdrRms12_m / kCredibilityFactor);
  EXPECT_LT(rms, kPaperDcdrRms12_m * kCredibilityFactor);
}

void SmootherBesideDcdr(const PaperStudy& study) {
  SCOPED_TRACE("smoother beside DCDR (issue 5)");
  std::printf("%8s | %9s %9s %6s | %9s %9s %6s | %7s %7s\n", "fixes/h", "DCDR m", "smooth m", "ratio", "DCDR m*",
              "smooth m*", "ratio*", "DCDR Dp", "sm. Dp");
  for (double rate : {720.0, 360.0, 240.0, 120.0, 60.0, 12.0, 6.0, 4.0, 2.0}) {
    const double d = study.Median("methods", "dcdr", rate, "rms_m"), s = study.Median("methods", "smoother", rate, "rms_m");
    const double dt = study.Median("methods_vs_true", "dcdr", rate, "rms_m");
    const double st = study.Median("methods_vs_true", "smoother", rate, "rms_m");
    std::printf("%8.0f | %9.2f %9.2f %6.2f | %9.2f %9.2f %6.2f | %7.3f %7.3f\n", rate, d, s, s / d, dt, st, st / dt,
                study.Median("methods", "dcdr", rate, "dp"), study.Median("methods", "smoother", rate, "dp"));
  }
  std::printf("(* against the true path; the others against the 1 Hz GPS, as the paper)\n");
  const nlohmann::json& coverage = study.summary()["smoother_coverage"];
  for (const auto& [rate, c] : coverage.items()) {
    std::printf("smoother coverage at %s fixes/h: true-path seconds inside the 95 %% circle %.3f, inside 2DRMS %.3f\n",
                rate.c_str(), c["circle95_vs_true"].get<double>(), c["circle2drms_vs_true"].get<double>());
  }
  // Issue 5: the 1-σ is calibrated: the region that should hold 95 % holds between 85 % and 99 % of the true
  // positions, at every rate (at 240-720 fixes/h only because fix errors are modelled as shared: graph/).
  ASSERT_EQ(coverage.size(), 9u);
  for (const auto& [rate, c] : coverage.items()) {
    SCOPED_TRACE(rate);
    EXPECT_GT(c["circle95_vs_true"].get<double>(), 0.85);
    EXPECT_LT(c["circle95_vs_true"].get<double>(), 0.99);
  }
  // The DR noise level, per rate (docs/smoother.md, "Noise levels from the data"): every trial of this study (20-60
  // min) either holds 5 closures of 120 s (a fix every 2 min or more often) or has fewer than 5 closures of any span,
  // so the short closures never set it here; the factor is within its bounds in every trial.
  const nlohmann::json& noise = study.summary()["smoother_dr_noise"];
  ASSERT_EQ(noise.size(), 9u) << noise.dump();
  for (const auto& [rate, n] : noise.items()) {
    SCOPED_TRACE(rate);
    EXPECT_GT(n["smoother"]["trials"].get<int>(), 0);
    EXPECT_EQ(n["smoother"]["from_short_closures"].get<int>(), 0);
    EXPECT_GE(n["smoother"]["variance_factor"]["p25"].get<double>(), 0.25);  // SmootherOptions::noise_scale_min
  }
  // Why D_p cannot be within [0.98, 1.02] against both references (docs/results.md): the 1 Hz GPS reference is
  // itself more than 4 % longer than the true path (1.02 / 0.98 = 1.041), so no track is within 2 % of both. If
  // this stops holding, the simulator has changed and the D_p target against the true path must be looked at again.
  ASSERT_TRUE(study.summary().contains("reference_vs_true"));
  const double reference_dp = study.summary().at("reference_vs_true").at("12").at("dp").at("median").get<double>();
  std::printf("1 Hz GPS reference against the true path at 12 fixes/h: median D_p %.3f\n", reference_dp);
  EXPECT_GT(reference_dp, 1.02 / 0.98);
  // Issue 5, "What it must reach", on the default study (same fixes and epochs for both methods):
  // at 12 fixes/h at most 0.7 x DCDR's median 2D-RMS against both references, and (issue 9: on simulated data D_p is
  // judged against the true path, since the 1 Hz GPS is itself longer than the path) D_p within [0.97, 1.03]
  // against the true path;
  for (const char* reference : {"methods", "methods_vs_true"}) {
    SCOPED_TRACE(reference);
    EXPECT_LE(study.Median(reference, "smoother", 12, "rms_m"),
              kSmootherRatioAt12 * study.Median(reference, "dcdr", 12, "rms_m"));
  }
  std::printf("smoother D_p at 12 fixes/h: %.3f against the true path, %.3f against the 1 Hz GPS\n",
              study.Median("methods_vs_true", "smoother", 12, "dp"), study.Median("methods", "smoother", 12, "dp"));
  EXPECT_GE(study.Median("methods_vs_true", "smoother", 12, "dp"), 0.97);
  EXPECT_LE(study.Median("methods_vs_true", "smoother", 12, "dp"), 1.03);
  // no worse than DCDR at every rate from 2 to 120 per hour against the 1 Hz GPS, and at every rate against the true
  // path (at 720 per hour DCDR nearly copies the 1 Hz GPS that is also the reference);
  for (double rate : {720.0, 360.0, 240.0, 120.0, 60.0, 12.0, 6.0, 4.0, 2.0}) {
    SCOPED_TRACE(rate);
    if (rate <= 120.0) {
      EXPECT_LE(study.Median("methods", "smoother", rate, "rms_m"), study.Median("methods", "dcdr", rate, "rms_m"));
    }
    EXPECT_LE(study.Median("methods_vs_true", "smoother", rate, "rms_m"),
              study.Median("methods_vs_true", "dcdr", rate, "rms_m"));
  }
  // self-calibrated (no training trial) at most 0.8 x DCDR's trained median 2D-RMS at 12 per hour.
  EXPECT_LE(study.Median("methods", "smoother_selfcal", 12, "rms_m"),
            kSelfCalRatioAt12 * study.Median("methods", "dcdr", 12, "rms_m"));
}

TEST(PaperStudyTest, SideBySideWithThePaper) {
  const PaperStudy study;
  GpsAloneProportionalAccuracyAsThePaper(study);
  DcdrPositionErrorAsThePaperAtTwelveFixesPerHour(study);
  SmootherBesideDcdr(study);
}

}  // namespace
}  // namespace reckon::app
