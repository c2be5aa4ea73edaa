// reckon run: one method on one deployment, with the deployment's own fixes (or a regular schedule drawn from
// dense GPS), writing the track and, for the smoother, its per-fix residuals and heading bias. --cross-validate K
// scores the method at held-out fixes where there is no dense ground truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/options.h"
#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "core/deployment.h"
#include "core/error.h"
#include "core/evaluator.h"
#include "core/gps_prep.h"
#include "core/output.h"
#include "core/output_folder.h"
#include "core/pipeline.h"
#include "core/run_record.h"
#include "core/progress.h"
#include "core/speed_model.h"
#include "core/time_parse.h"
#include "graph/smoother.h"

namespace reckon::app {
namespace {
namespace fs = std::filesystem;

struct RunArgs {
  std::string deployment;
  std::string method = "smoother";
  std::string out = "out/run";
  std::string speed_model;
  std::string train_on;
  std::string smoother_prior = "displacement";  // As CompareOptions::smoother_prior, for --train-on.
  double fixes_per_hour = 0.0;
  std::size_t cross_validate = 0;
  ReadOverrides overrides;
};

// The speed model a DR-based method uses: given, trained on another deployment, or fitted on this one's GPS.
const SpeedModel* ChooseModel(const RunArgs& a, const PreparedDeployment& p, SpeedModel* storage,
                              std::string* source, SmootherTraining* training) {
  if (!a.speed_model.empty()) {
    *storage = ParseSpeedModelOption(a.speed_model);
    *source = "--speed-model";
    return storage;
  }
  if (!a.train_on.empty()) {
    const PreparedDeployment other = ReadAndPrepare(a.train_on, a.overrides);
    if (a.method == "smoother" && a.smoother_prior == "displacement") {
      // The smoother's prior is fitted as the smoother uses it, to displacement (graph/smoother.h).
      // ... and the DR noise level measured on the same 1 Hz GPS (graph/noise_calibration.h).
      *training = TrainSmoother(other.epochs, other.truth_1hz, SmootherOptions{}, other.id + " (--train-on)");
      *storage = training->speed_model;
      *source = "trained on " + a.train_on + " by the smoother on its 1 Hz GPS";
    } else {
      *storage = FitSpeedModel(other.epochs, other.id + " (--train-on)");
      *source = "trained on " + a.train_on;
    }
    return storage;
  }
  if (a.method == "smoother") {
    *source = "self-calibrated by the smoother";
    return nullptr;
  }
  *storage = FitSpeedModel(p.epochs, p.id + " (its own GPS; give --speed-model M,C or --train-on for sparse GPS)");
  *source = "fitted on the deployment's own GPS speed";
  return storage;
}

Track RunMethod(const RunArgs& a, const PreparedDeployment& p, const std::vector<LocalFix>& fixes,
                const SpeedModel* model, const SmootherOptions& smoother_options, SmootherResult* smoother_out) {
  if (a.method == "gps") return GpsAlone(fixes);
  if (a.method == "dr") return DeadReckon(p.epochs, *model, fixes.front());
  if (a.method == "dcdr") {
    DcdrSummary summary;
    return Dcdr(p.epochs, *model, fixes, &summary, p.id);
  }
  SmootherResult r = Smooth(p.epochs, fixes, smoother_options, model);
  Track t = r.track;
  if (smoother_out) *smoother_out = std::move(r);
  return t;
}

void RunOne(const RunArgs& a) {
  if (a.method != "gps" && a.method != "dr" && a.method != "dcdr" && a.method != "smoother") {
    throw InputError("--method '" + a.method + "': choose gps, dr, dcdr or smoother");
  }
  if (a.smoother_prior != "displacement" && a.smoother_prior != "regression") {
    throw InputError("--smoother-prior '" + a.smoother_prior + "': choose displacement or regression");
  }
  if (!a.speed_model.empty()) ParseSpeedModelOption(a.speed_model);  // Refused before any work.
  OutputFolder out(a.out, {a.deployment, a.train_on}, std::cout);
  const fs::path dir(out.path());  // Written here, put in place of --out by Commit().
  RunRecord record = StartRunRecord("run");
  const PreparedDeployment p = ReadAndPrepare(a.deployment, a.overrides);
  PrintPrepareSummary(std::cout, p);
  std::vector<LocalFix> all = a.fixes_per_hour > 0.0 ? RegularFixSchedule(p.truth_1hz, a.fixes_per_hour) : p.fixes;
  const std::vector<LocalFix> fixes = FixesInsideEpochs(all, p.epochs);
  if (fixes.size() < all.size()) {
    std::cout << "  fixes in window    " << fixes.size() << " of " << all.size()
              << " (the others lie outside the sensor data and are not used)\n";
  }
  if (fixes.empty()) {
    throw InputError("deployment " + p.id + ": no GPS fix lies inside the sensor data's time span; check that the GPS "
                     "and sensor files belong together (and their time zones)");
  }
  SpeedModel storage;
  std::string model_source;
  SmootherTraining training;
  const SpeedModel* model = a.method == "gps" ? nullptr : ChooseModel(a, p, &storage, &model_source, &training);
  const NoiseScaleCurve& noise = training.noise;
  // With a training trial, the DR noise level measured there at this deployment's median fix spacing stands in
  // where the deployment's own closures are too few to set it.
  SmootherOptions smoother_options;
  // ... and the prior's widths on m and c from the training trial's split-half spread (one individual, one degree
  // of freedom: floored as compare's pooled value is).
  if (std::isfinite(training.m_sigma_log)) {
    smoother_options.m_prior_sigma_log = std::max(kMinSpeedModelSpread, training.m_sigma_log);
    smoother_options.c_prior_sigma_mps = std::max(kMinSpeedModelSpread, training.c_sigma_mps);
  }
  double median_spacing_s = kNaN;
  if (fixes.size() >= 2) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < fixes.size(); ++i) gaps.push_back(fixes[i].t_s - fixes[i - 1].t_s);
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    median_spacing_s = gaps[gaps.size() / 2];
    smoother_options.fallback_noise_scale = noise.At(median_spacing_s);
  }

  SmootherResult smoothed;
  Track track;
  {
    Progress progress("running " + a.method, 1);
    track = RunMethod(a, p, fixes, model, smoother_options, &smoothed);
  }
  track.method = a.method;
  std::cout << "  method             " << a.method << " with " << fixes.size() << " fixes";
  if (!model_source.empty()) std::cout << "; speed model " << model_source;
  std::cout << "\n";
  if (a.method == "smoother") {
    std::printf("  estimated          m = %.4f +- %.4f (m/s)/g, c = %.4f +- %.4f m/s, %zu fixes flagged as outliers\n",
                smoothed.speed_model.m_mps_per_g, smoothed.m_sigma_mps_per_g, smoothed.speed_model.c_mps,
                smoothed.c_sigma_mps, smoothed.summary.outliers);
    std::cout << "  solver             " << smoothed.summary.BriefReport() << "\n";
    std::printf("  DR noise level     variance factor %.3f (%s)\n", smoothed.summary.noise_scale,
                noise.empty() ? "from the deployment's own fixes, 1 where they are too few"
                              : "from its own fixes, or where too few the training trial's level at the median fix "
                                "spacing");
    for (std::size_t i = 0; i < noise.span_s.size(); ++i) {
      std::printf("    training trial   factor %.3f over %.0f s spans (%zu windows)\n", noise.factor[i],
                  noise.span_s[i], noise.windows[i]);
    }
  }

  // The track in local and geodetic coordinates.
  {
    AtomicFile file((dir / "track.csv").string());
    CsvWriter csv(&file);
    csv.Header({"time", "t_s", "lat_deg", "lon_deg", "east_m", "north_m", "sigma_m"});
    for (const TrackPoint& q : track.points) {
      double lat, lon;
      p.frame->Reverse(q.east_m, q.north_m, &lat, &lon);
      csv.Text(FormatIso8601(q.t_s)).Fixed(q.t_s, 3).Fixed(lat, 8).Fixed(lon, 8).Fixed(q.east_m, 3);
      csv.Fixed(q.north_m, 3).Fixed(q.sigma_m, 3);
      csv.EndRow();
    }
    csv.Flush();
    file.Commit();
  }
  if (a.method == "smoother") {
    AtomicFile file((dir / "fixes.csv").string());
    CsvWriter csv(&file);
    csv.Header({"t_s", "residual_east_m", "residual_north_m", "sigma_m", "normalized", "weight", "outlier", "used"});
    for (const FixResidual& f : smoothed.fixes) {
      csv.Fixed(f.t_s, 3).Fixed(f.east_m, 3).Fixed(f.north_m, 3).Fixed(f.sigma_m, 3).Fixed(f.normalized, 3);
      csv.Fixed(f.weight, 4).Int(f.outlier ? 1 : 0).Int(f.used ? 1 : 0);
      csv.EndRow();
    }
    csv.Flush();
    file.Commit();
    AtomicFile bias_file((dir / "bias.csv").string());
    CsvWriter bias(&bias_file);
    bias.Header({"t_s", "bias_deg", "sigma_deg"});
    for (const BiasSample& b : smoothed.bias) {
      bias.Fixed(b.t_s, 3).Fixed(b.bias_rad * 180.0 / kPi, 3).Fixed(b.sigma_rad * 180.0 / kPi, 3);
      bias.EndRow();
    }
    bias.Flush();
    bias_file.Commit();
  }

  nlohmann::json results = {{"method", a.method}, {"fixes", fixes.size()}, {"points", track.points.size()}};
  // The speed model the method was given (the smoother's prior; DR's and DCDR's model), so that a rerun can check it.
  if (model) results["speed_model_given"] = {{"m_mps_per_g", model->m_mps_per_g}, {"c_mps", model->c_mps}};
  if (a.method == "smoother") {
    nlohmann::json curve = nlohmann::json::array();
    for (std::size_t i = 0; i < noise.span_s.size(); ++i) {
      curve.push_back({{"span_s", noise.span_s[i]}, {"factor", noise.factor[i]}, {"windows", noise.windows[i]}});
    }
    results["dr_noise"] = {{"variance_factor", smoothed.summary.noise_scale},
                           {"fallback_variance_factor", smoother_options.fallback_noise_scale},
                           {"median_fix_spacing_s", median_spacing_s},
                           {"training_trial_by_span", curve}};
    results["prior_widths"] = {{"m_sigma_log", smoother_options.m_prior_sigma_log},
                               {"c_sigma_mps", smoother_options.c_prior_sigma_mps},
                               {"source", std::isfinite(training.m_sigma_log) ? "training trial's split-half spread"
                                                                              : "defaults (smoother_options.h)"}};
  }
  if (!p.truth_1hz.empty() && fixes.size() >= 2 && a.fixes_per_hour > 0.0) {
    const TrackScore s = ScoreTrack(track, AsTrackPoints(p.truth_1hz), fixes.front().t_s, fixes.back().t_s);
    std::printf("  vs 1 Hz GPS        2D-RMS %.2f m, d_a %.3f km, d_t %.3f km, D_p %.3f\n", s.rms_m, s.d_a_m / 1000,
                s.d_t_m / 1000, s.dp);
    results["vs_gps"] = {{"rms_m", s.rms_m}, {"dp", s.dp}};
  }
  if (a.cross_validate > 0) {
    const CrossValidationScore cv = CrossValidate(fixes, a.cross_validate, [&](const std::vector<LocalFix>& kept) {
      return RunMethod(a, p, kept, model, smoother_options, nullptr);
    });
    std::printf("  cross-validation   every %zu-th fix held out: %zu scored, RMS %.1f m, median %.1f m, max %.1f m\n",
                cv.k, cv.n_held_out, cv.rms_m, cv.median_m, cv.max_m);
    results["cross_validation"] = {{"k", cv.k},           {"held_out", cv.n_held_out}, {"rms_m", cv.rms_m},
                                   {"median_m", cv.median_m}, {"max_m", cv.max_m}};
  }
  record.options = {{"deployment", a.deployment},       {"method", a.method},
                    {"fixes_per_hour", a.fixes_per_hour}, {"speed_model_source", model_source},
                    {"speed_model", a.speed_model},       {"train_on", a.train_on},
                    {"smoother_prior", a.smoother_prior}, {"cross_validate", a.cross_validate}};
  for (const std::string& used : {a.deployment, a.train_on}) {
    if (used.empty()) continue;
    for (const std::string& f : FilesUnder(fs::is_directory(used) ? used : fs::path(used).parent_path().string())) {
      record.inputs.push_back(f);
    }
  }
  record.results = results;
  WriteRunRecord(record, (dir / "run.json").string());
  out.Commit();
  std::cout << "wrote " << a.out << "/{track.csv" << (a.method == "smoother" ? ",fixes.csv,bias.csv" : "")
            << ",run.json}\n";
}

}  // namespace

void RegisterRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Reconstruct one deployment's path with one method");
  cmd->add_option("deployment", args->deployment, "deployment description (TOML) or a phyphox export folder")
      ->required();
  cmd->add_option("--method", args->method, "gps, dr, dcdr or smoother")->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--speed-model", args->speed_model, "speed model v = M*VeDBA + C: M,C");
  cmd->add_option("--train-on", args->train_on, "fit the speed model on this deployment's GPS");
  cmd->add_option("--smoother-prior", args->smoother_prior,
                  "with --train-on, how the smoother's prior on m, c is fitted: displacement (the smoother on the "
                  "training deployment's 1 Hz GPS) or regression (the paper's fit, as DR and DCDR)")
      ->capture_default_str();
  AddNumberOption(cmd, "--fixes-per-hour", &args->fixes_per_hour, kFixRateRange_per_h, "fixes/h",
                  "correct with a regular schedule drawn from dense GPS at this rate (default: every kept fix)");
  AddCountOption(cmd, "--cross-validate", &args->cross_validate, 2, 1000000,
                 "hold out every K-th fix, correct with the rest and score at the held-out fixes (default: off)");
  AddReadOverrideOptions(cmd, &args->overrides);
  cmd->callback([args]() { RunOne(*args); });
}

}  // namespace reckon::app
