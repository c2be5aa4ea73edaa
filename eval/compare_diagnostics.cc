#include <cmath>
#include <cstdio>
#include <map>

#include "core/prep/gps_prep.h"
#include "eval/compare_stages.h"
#include "eval/report.h"

namespace reckon::compare_stages {

namespace {

// What the smoother made of the injected outliers, where compare injected some (--outlier-fraction).
void AddOutlierDiagnostics(const Comparison& c, nlohmann::json* summary) {
  const std::size_t k_outliers = c.MethodIndex("smoother_outliers");
  if (k_outliers == c.methods.size()) return;
  std::size_t injected = 0, caught = 0, flagged = 0;
  for (const Item& it : c.items) {
    if (it.methods.empty()) continue;
    injected += it.methods[k_outliers].outliers_injected;
    caught += it.methods[k_outliers].outliers_caught;
    flagged += it.methods[k_outliers].outliers_flagged;
  }
  const CompareOptions& o = c.o;
  (*summary)["outliers"] = {{"fraction", o.outlier_fraction}, {"min_m", o.outlier_min_m},
                            {"max_m", o.outlier_max_m},       {"injected", injected},
                            {"flagged_by_smoother", flagged}, {"injected_and_flagged", caught}};
}

}  // namespace

// The smoother's own diagnostics for summary.json: self-calibration against a fit on the 1 Hz GPS, the 2-σ
// coverage, and what it made of injected outliers.
void AddSmootherDiagnostics(const Comparison& c, nlohmann::json* summary) {
  const CompareOptions& o = c.o;
  const std::size_t k_trained = c.MethodIndex("smoother"), k_self = c.MethodIndex("smoother_selfcal");
  if (k_trained == c.methods.size()) return;
  nlohmann::json selfcal, coverage, noise = nlohmann::json::object();
  for (std::size_t r = 0; r < o.fixes_per_hour.size(); ++r) {
    // The DR noise level each smoother found, and in how many trials it came from the few short closures.
    std::vector<double> f_trained, f_self, kappa_trained, kappa_self;
    std::size_t short_trained = 0, short_self = 0;
    std::map<std::string, std::size_t> chosen_trained, chosen_self;  // Trials per shape chosen by held-out fixes.
    std::map<std::string, std::size_t> speed_trained;  // ... and per speed model (the trained smoother only).
    // Self-calibration: how far the smoother's own m, c land from a fit on the trial's 1 Hz GPS.
    std::vector<double> dm, dc;
    // Calibration of the 1-σ: the share of reference seconds inside the 95 % circle (95 % if it is right) and inside
    // the 2DRMS circle (95.4-98.2 %), against the true path where there is one and against the 1 Hz GPS always.
    std::size_t n_gps = 0, n_true = 0, in2_gps = 0, in2_true = 0, in95_gps = 0, in95_true = 0;
    for (const Item& it : c.items) {
      if (it.rate != r || it.methods.empty()) continue;
      const Trial& t = c.trials[it.trial];
      const MethodOutcome& self = it.methods[k_self];
      if (self.scored && t.own_fit.n > 0) {
        dm.push_back(self.m - t.own_fit.m_mps_per_g);
        dc.push_back(self.c - t.own_fit.c_mps);
      }
      const MethodOutcome& trained = it.methods[k_trained];
      if (trained.scored && std::isfinite(trained.noise_scale)) {
        f_trained.push_back(trained.noise_scale);
        kappa_trained.push_back(trained.across_track_scale);
        short_trained += trained.noise_from_short_closures;
        if (!trained.shape_choice.empty()) ++chosen_trained[trained.shape_choice];
        if (!trained.speed_choice.empty()) ++speed_trained[trained.speed_choice];
      }
      if (self.scored && std::isfinite(self.noise_scale)) {
        f_self.push_back(self.noise_scale);
        kappa_self.push_back(self.across_track_scale);
        short_self += self.noise_from_short_closures;
        if (!self.shape_choice.empty()) ++chosen_self[self.shape_choice];
      }
      n_gps += trained.coverage_gps.seconds;
      n_true += trained.coverage_true.seconds;
      in2_gps += trained.coverage_gps.in_2drms;
      in2_true += trained.coverage_true.in_2drms;
      in95_gps += trained.coverage_gps.in_95;
      in95_true += trained.coverage_true.in_95;
    }
    const std::string key = RateKey(o.fixes_per_hour[r]);
    if (!f_trained.empty()) {
      noise[key]["smoother"] = {{"variance_factor", QuartilesJson(f_trained)},
                                {"across_track_factor", QuartilesJson(kappa_trained)},
                                {"trials", f_trained.size()},
                                {"from_short_closures", short_trained},
                                {"shape_chosen_by_held_out_fixes", chosen_trained},
                                {"speed_model_chosen_by_held_out_fixes", speed_trained}};
    }
    if (!f_self.empty()) {
      noise[key]["smoother_selfcal"] = {{"variance_factor", QuartilesJson(f_self)},
                                        {"across_track_factor", QuartilesJson(kappa_self)},
                                        {"trials", f_self.size()},
                                        {"from_short_closures", short_self},
                                        {"shape_chosen_by_held_out_fixes", chosen_self}};
    }
    if (!dm.empty()) {
      selfcal[key] = {{"m_minus_fit", QuartilesJson(dm)}, {"c_minus_fit", QuartilesJson(dc)}, {"trials", dm.size()}};
    }
    if (n_gps > 0) {
      coverage[key] = {{"circle95_vs_gps", static_cast<double>(in95_gps) / n_gps},
                       {"circle2drms_vs_gps", static_cast<double>(in2_gps) / n_gps},
                       {"seconds_vs_gps", n_gps}};
      if (n_true > 0) {
        coverage[key]["circle95_vs_true"] = static_cast<double>(in95_true) / n_true;
        coverage[key]["circle2drms_vs_true"] = static_cast<double>(in2_true) / n_true;
        coverage[key]["seconds_vs_true"] = n_true;
      }
    }
  }
  (*summary)["smoother_selfcal_vs_1hz_fit"] = selfcal;
  (*summary)["smoother_coverage"] = coverage;
  (*summary)["smoother_dr_noise"] = noise;
  AddOutlierDiagnostics(c, summary);
}

// The 1 Hz GPS reference against the true path, pooled per individual like every method (simulated studies only).
// A track's D_p can be within ±2 % of both references only where the reference's own D_p is within about ±4 %.
void AddReferenceDiagnostics(const Comparison& c, nlohmann::json* summary) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t r = 0; r < c.o.fixes_per_hour.size(); ++r) {
    std::vector<double> rms, dp;
    for (const auto& [individual, names] : c.by_individual) {
      std::vector<TrackScore> scores;
      for (const Item& it : c.items) {
        if (it.rate == r && it.reference_vs_true.n_seconds > 0 && c.trials[it.trial].individual == individual &&
            !it.methods.empty() && it.methods.front().scored) {
          scores.push_back(it.reference_vs_true);
        }
      }
      if (scores.empty()) continue;
      const TrackScore pooled = Pool(scores);
      rms.push_back(pooled.rms_m);
      dp.push_back(pooled.dp);
    }
    if (rms.empty()) continue;
    out[RateKey(c.o.fixes_per_hour[r])] = {
        {"rms_m", QuartilesJson(rms)}, {"dp", QuartilesJson(dp)}, {"n_individuals", rms.size()}};
  }
  if (!out.empty()) (*summary)["reference_vs_true"] = out;
}

nlohmann::json FailuresJson(const std::vector<Failure>& failures) {
  nlohmann::json out = nlohmann::json::array();
  for (const Failure& f : failures) {
    nlohmann::json e = {{"deployment", f.deployment}, {"stage", f.stage}, {"reason", f.reason}};
    if (std::isfinite(f.fixes_per_hour)) e["fixes_per_hour"] = f.fixes_per_hour;
    out.push_back(e);
  }
  return out;
}

namespace {

// GPS at least this fast can be the paper's 1 Hz reference (a fix every 2 s or less), Hz.
constexpr double kDenseGpsRate_hz = 0.5;

// One deployment's GPS as a reader would check it: kept fixes, their median interval, and those inside the sensor
// data (the only ones a rate's schedule can be drawn from).
std::string GpsLine(const Trial& t) {
  const double rate_hz = t.data.summary.gps_rate_hz;
  char interval[64] = "fewer than two fixes";
  if (std::isfinite(rate_hz) && rate_hz > 0.0) {
    const double s = 1.0 / rate_hz;
    std::snprintf(interval, sizeof interval, s < 120.0 ? "median interval %.3g s" : "median interval %.3g min",
                  s < 120.0 ? s : s / 60.0);
  }
  char line[320];
  std::snprintf(line, sizeof line, "\n  %s: %zu fixes, %s, %zu inside its sensor data", t.data.id.c_str(),
                t.data.fixes.size(), interval, FixesInsideEpochs(t.data.fixes, t.data.epochs).size());
  return line;
}

}  // namespace

std::string NothingScoredReason(const Comparison& c) {
  for (const Item& it : c.items) {
    if (!it.methods.empty() && it.methods.front().scored) return "";
  }
  std::string lines;
  bool any_dense = false;
  for (const Trial& t : c.trials) {
    if (!t.data.epochs.empty() || !t.data.fixes.empty()) {  // Read; a reading failure is listed with its reason.
      lines += GpsLine(t);
      any_dense = any_dense || t.data.summary.gps_rate_hz >= kDenseGpsRate_hz;
    }
  }
  if (!any_dense) {
    return "nothing was scored: compare scores every method against a deployment's dense GPS (at 1 Hz, the "
           "paper's protocol, docs/evaluation.md) and draws each rate's fixes from it, and no deployment of this "
           "study has dense GPS:" + lines +
           "\nWith sparse GPS, score a method at held-out fixes instead: reckon run DEPLOYMENT --method dcdr "
           "--speed-model M,C --cross-validate 2 --out DIR";
  }
  return "nothing was scored: every trial had fewer than two fixes inside its sensor data at every rate (a trial "
         "shorter than the fix interval), or could not be trained on or scored (listed with the failures):" + lines;
}

}  // namespace reckon::compare_stages
