// The method run and output writing of `reckon run`, used by `run` on one deployment and by `batch` on many.
#include "eval/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "core/choice.h"
#include "core/error.h"
#include "core/io/netcdf_io.h"
#include "core/io/netcdf_tables.h"
#include "core/io/output.h"
#include "core/io/output_tables.h"
#include "core/io/ranges.h"
#include "core/io/run_record.h"
#include "core/io/time_parse.h"
#include "core/parallel.h"
#include "core/prep/gps_prep.h"
#include "core/prep/speed_model.h"
#include "core/progress.h"
#include "core/time.h"
#include "eval/evaluator.h"
#include "eval/report.h"
#include "eval/run_figure.h"
#include "graph/smoother.h"

namespace reckon {
namespace fs = std::filesystem;

namespace {

// "csv,geojson": the formats as --format takes them.
std::string FormatList(const std::vector<TrackFormat>& formats) {
  std::string out;
  for (TrackFormat f : formats) out += (out.empty() ? "" : ",") + std::string(ToString(f));
  return out;
}

}  // namespace

bool RunOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(fixes_per_hour >= 0.0) || fixes_per_hour > 3600.0) {
    return fail("--fixes-per-hour must be in (0, 3600] per hour (or not given: every kept fix)");
  }
  if (formats.empty()) return fail("--format names no format: give csv, netcdf, geojson, gpx, kml or movebank");
  return true;
}

nlohmann::json RunOptions::ToJson(const std::string& deployment) const {
  const ReadOverrides& o = overrides;
  // NaN (not given) is stored as null: JSON has no NaN.
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"deployment", deployment},
          {"method", ToString(method)},
          {"fixes_per_hour", fixes_per_hour},
          {"speed_model", speed_model},
          {"train_on", train_on},
          {"smoother_prior", ToString(smoother_prior)},
          {"speed_curve", speed_curve},
          {"cross_validate", cross_validate},
          {"format", FormatList(formats)},
          {"figure", figure},
          {"threads", threads},
          {"overrides",
           {{"accel_axes", o.accel_axes},
            {"mag_axes", o.mag_axes},
            {"mag_calibration", o.mag_calibration ? ToString(*o.mag_calibration) : ""},
            {"accel_units", o.accel_units}, {"epoch_s", number(o.epoch_s)}, {"max_h_acc_m", number(o.max_h_acc_m)},
            {"gap_s", number(o.gap_s)}, {"stationary_vedba_g", number(o.stationary_vedba_g)}}}};
}

SpeedModel ParseSpeedModelOption(const std::string& text) {
  const std::size_t comma = text.find(',');
  const std::string m = text.substr(0, comma);
  const std::string c = comma == std::string::npos ? "" : text.substr(comma + 1);
  SpeedModel model;
  std::string why =
      comma == std::string::npos ? "expected M,C" : CheckNumber(m, kSpeedSlopeRange_mps_per_g, "(m/s)/g", &model.m_mps_per_g);
  if (why.empty()) why = CheckNumber(c, kSpeedInterceptRange_mps, "m/s", &model.c_mps);
  if (!why.empty()) {
    throw InputError("--speed-model '" + ShownText(text) + "': " + why +
                     "; give M,C (e.g. 6.2,0.3): M > 0 in (m/s)/g, C in m/s");
  }
  return model;
}

GivenModel ChooseGivenModel(const RunOptions& a) {
  GivenModel given;
  if (!a.speed_model.empty()) {
    given.model = ParseSpeedModelOption(a.speed_model);
    given.set = true;
    given.source = "--speed-model";
  } else if (!a.train_on.empty() && a.method != Method::kGps) {
    const PreparedDeployment other = Prepare(ReadDeployment(a.train_on, a.overrides));
    if (a.method == Method::kSmoother && a.smoother_prior == SmootherPriorFit::kDisplacement) {
      // The smoother's prior is fitted as the smoother uses it, to displacement (graph/smoother.h), and the DR noise
      // level and the speed model's spread are measured on the same 1 Hz GPS.
      SmootherOptions train;
      train.fit_vedba_curve = a.speed_curve;
      given.training = TrainSmoother(other.epochs, other.truth_1hz, train, other.id + " (--train-on)");
      given.model = given.training.speed_model;
      given.source = "trained on " + a.train_on + " by the smoother on its 1 Hz GPS";
    } else {
      given.model = FitSpeedModel(other.epochs, other.id + " (--train-on)");
      given.source = "trained on " + a.train_on;
    }
    given.set = true;
  }
  return given;
}

namespace {

// The smoother's per-fix residuals (fixes.csv) and heading bias (bias.csv).
void WriteSmootherCsvs(const std::string& out_dir, const SmootherResult& smoothed) {
  AtomicFile file((fs::path(out_dir) / "fixes.csv").string());
  CsvWriter csv(&file);
  csv.Header({"t_s", "residual_east_m", "residual_north_m", "sigma_m", "normalized", "weight", "outlier", "used"});
  for (const FixResidual& f : smoothed.fixes) {
    csv.Fixed(f.t_s, 3).Fixed(f.east_m, 3).Fixed(f.north_m, 3).Fixed(f.sigma_m, 3).Fixed(f.normalized, 3);
    csv.Fixed(f.weight, 4).Int(f.outlier ? 1 : 0).Int(f.used ? 1 : 0);
    csv.EndRow();
  }
  csv.Flush();
  file.Commit();
  AtomicFile bias_file((fs::path(out_dir) / "bias.csv").string());
  CsvWriter bias(&bias_file);
  bias.Header({"t_s", "bias_deg", "sigma_deg"});
  for (const BiasSample& b : smoothed.bias) {
    bias.Fixed(b.t_s, 3).Fixed(b.bias_rad * 180.0 / kPi, 3).Fixed(b.sigma_rad * 180.0 / kPi, 3);
    bias.EndRow();
  }
  bias.Flush();
  bias_file.Commit();
}

// The fixes the method corrected with, in WGS 84, with what it made of each (the smoother's outlier test; every
// fix is "used" by the other methods).
std::vector<ExportFix> ExportFixes(const std::vector<LocalFix>& fixes, const PreparedDeployment& p, Method method,
                                   const SmootherResult& smoothed) {
  std::vector<ExportFix> out;
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    ExportFix f;
    f.t_s = fixes[i].t_s;
    p.frame->Reverse(fixes[i].east_m, fixes[i].north_m, &f.lat_deg, &f.lon_deg);
    f.h_acc_m = fixes[i].h_acc_m;
    f.status = "used";
    if (method == Method::kSmoother && i < smoothed.fixes.size()) {
      if (smoothed.fixes[i].outlier) f.status = "outlier";
      if (smoothed.fixes[i].rejected) f.status = "rejected";
    }
    out.push_back(f);
  }
  return out;
}

// Writes the track (in every one of options.formats) and the smoother's per-fix files; returns the file names.
std::vector<std::string> WriteOutputs(const RunOptions& a, const PreparedDeployment& p, const Track& track,
                                      const std::vector<LocalFix>& fixes, const SmootherResult& smoothed,
                                      const std::string& out_dir) {
  std::vector<std::string> outputs;
  const TrackLabel label{p.individual.empty() ? p.id : p.individual, p.id, track.method};
  const std::vector<ExportFix> shown = ExportFixes(fixes, p, a.method, smoothed);  // Once for every format.
  for (TrackFormat format : a.formats) {
    const std::string name = TrackFileName(format);
    const std::string path = (fs::path(out_dir) / name).string();
    if (format == TrackFormat::kNetcdf) {
      WriteNetcdf(path, TrackTable(track, *p.frame, p.id));
    } else if (format == TrackFormat::kCsv) {
      WriteTrackCsv(path, track, *p.frame, WorkerThreads(a.threads));
    } else {
      WriteTrackExport(path, format, track, *p.frame, label, shown);
    }
    outputs.push_back(name);
  }
  if (a.method == Method::kSmoother) {
    WriteSmootherCsvs(out_dir, smoothed);
    outputs.insert(outputs.end(), {"fixes.csv", "bias.csv"});
  }
  return outputs;
}

// Why no fix lies inside the epochs, with the two time spans. When most of the sensor span gave no epoch, that is the
// cause (the epochs line of the summary says why windows were skipped), not the clocks.
std::string NoFixInsideMessage(const PreparedDeployment& p, const std::vector<LocalFix>& all) {
  std::string m = "deployment " + p.id + ": no GPS fix lies inside the sensor data's epochs";
  if (!p.epochs.empty() && !all.empty()) {
    const double covered_s = static_cast<double>(p.epochs.size()) * p.settings.epoch_s;
    m += " (" + std::to_string(p.epochs.size()) + " epochs from " + FormatIso8601(p.epochs.front().t_s) + " to " +
         FormatIso8601(p.epochs.back().t_s + p.epochs.back().dt_s) + "; fixes from " + FormatIso8601(all.front().t_s) +
         " to " + FormatIso8601(all.back().t_s) + ")";
    if (covered_s < 0.5 * p.summary.duration_s) {
      return m + ": the epochs cover only " + Formatted("%.1f", 100.0 * covered_s / p.summary.duration_s) +
             " % of the sensor data's span, so most windows were skipped (the summary's epochs line and notes say "
             "why: a stream's irregular stamps, bursts or gaps), and no fix falls in the rest";
    }
  }
  return m + "; check that the GPS and sensor files belong together (and the clocks' time zones)";
}

// The fixes the method corrects with: the kept fixes or a regular schedule, those inside the sensor data.
std::vector<LocalFix> ChooseFixes(const RunOptions& a, const PreparedDeployment& p, std::ostream& log) {
  const std::vector<LocalFix> all =
      a.fixes_per_hour > 0.0 ? RegularFixSchedule(p.truth_1hz, a.fixes_per_hour) : p.fixes;
  std::vector<LocalFix> fixes = FixesInsideEpochs(all, p.epochs);
  if (fixes.size() < all.size()) {
    log << "  fixes in window    " << fixes.size() << " of " << all.size()
        << " (the others lie outside the sensor data and are not used)\n";
  }
  if (fixes.empty()) throw InputError(NoFixInsideMessage(p, all));
  return fixes;
}

// The median interval between fixes, seconds; NaN with fewer than two.
double MedianSpacing(const std::vector<LocalFix>& fixes) {
  if (fixes.size() < 2) return kNaN;
  std::vector<double> gaps;
  for (std::size_t i = 1; i < fixes.size(); ++i) gaps.push_back(fixes[i].t_s - fixes[i - 1].t_s);
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

// The held-out RMS errors per candidate, metres, for run.json: null for a candidate not run (NumberOrNull).
template <std::size_t N>
nlohmann::json RmsPerCandidate(const double (&rms_m)[N]) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : rms_m) out.push_back(NumberOrNull(v));
  return out;
}

// The shape's choice by held-out fixes (SmootherOptions::choose_shape_by_held_out_fixes): what ran and each
// candidate's RMS error at the held-out fixes (null where it was not run).
nlohmann::json ShapeChoiceJson(const SmootherSummary& s) {
  return {{"chosen", s.shape_choice},
          {"held_out_fixes", s.shape_folds},
          {"candidates", kShapeCandidateNames},
          {"held_out_rms_m", RmsPerCandidate(s.shape_held_out_rms_m)},
          {"sigma_scale", s.sigma_scale}};
}

// What the smoother was given and found of the DR noise and its priors, for run.json.
nlohmann::json SmootherNoiseJson(const SmootherTraining& training, const SmootherOptions& o,
                                 const SmootherResult& smoothed, double median_spacing_s) {
  return {{"dr_noise",
           {{"variance_factor", smoothed.summary.noise_scale},
            {"fallback_variance_factor", o.fallback_noise_scale},
            {"source", smoothed.summary.noise_source},
            {"across_track_factor", smoothed.summary.across_track_scale},
            {"across_track_factor_source", smoothed.summary.across_track_source},
            {"shape_choice", ShapeChoiceJson(smoothed.summary)},
            {"speed_model_choice",  // SmootherOptions::choose_speed_by_held_out_fixes, by the same fixes.
             {{"chosen", smoothed.summary.speed_choice}, {"candidates", kSpeedCandidateNames},
              {"held_out_rms_m", RmsPerCandidate(smoothed.summary.speed_held_out_rms_m)}}},
            {"median_fix_spacing_s", NumberOrNull(median_spacing_s)},
            {"training_trial_by_span", NoiseCurveJson(training.noise)}}},
          {"speed_curve", VedbaCurveJson(training.curve)},
          {"prior_widths",
           {{"m_sigma_log", o.m_prior_sigma_log},
            {"c_sigma_mps", o.c_prior_sigma_mps},
            {"source", std::isfinite(training.m_sigma_log) ? "training trial's split-half spread"
                                                           : "defaults (graph/smoother_options.h)"}}}};
}

// What the smoother estimated, how its solve went and where its DR noise level came from, for the printed summary.
void LogSmootherRun(const SmootherResult& smoothed, const SmootherTraining& training, std::ostream& log) {
  const NoiseScaleCurve& noise = training.noise;
  log << Formatted(
      "  estimated          m = %.4f +- %.4f (m/s)/g, c = %.4f +- %.4f m/s, %zu fixes flagged as outliers\n",
      smoothed.speed_model.m_mps_per_g, smoothed.m_sigma_mps_per_g, smoothed.speed_model.c_mps, smoothed.c_sigma_mps,
      smoothed.summary.outliers);
  log << "  solver             " << smoothed.summary.BriefReport() << "\n";
  log << Formatted("  DR noise level     variance factor %.3f (first estimate from %s)\n", smoothed.summary.noise_scale,
                   smoothed.summary.noise_source.c_str());
  log << Formatted("  DR error shape     across-track variance x %.3g (%s)\n", smoothed.summary.across_track_scale,
                   smoothed.summary.across_track_source.c_str());
  log << "  shape chosen       " << smoothed.summary.ShapeChoiceLine() << "\n";
  log << "  speed model chosen " << smoothed.summary.SpeedChoiceLine() << "\n";
  for (std::size_t i = 0; i < noise.span_s.size(); ++i) {
    log << Formatted("    training trial   factor %.3f over %.0f s spans (%zu windows)\n", noise.factor[i],
                     noise.span_s[i], noise.windows[i]);
  }
  const VedbaCurveFit& curve = training.curve;
  if (!curve.candidates.empty()) {
    log << Formatted("  speed curve        %s (split-half cross-validation on %zu windows of the training trial)\n",
                     curve.curve.IsIdentity() ? "the line" : Formatted("%d bins of gait level", curve.bins).c_str(),
                     curve.windows);
  }
}

// Where a run writes and what it prints.
struct RunSink {
  const std::string& out_dir;
  std::ostream& log;
  bool progress = false;
};

// The speed model the method is given, and where it came from: the one given, none (GPS alone; the smoother
// calibrating itself), or the deployment's own fit, kept in *own.
const SpeedModel* ChooseModel(const RunOptions& a, const GivenModel& given, const PreparedDeployment& p,
                              SpeedModel* own, std::string* source) {
  if (a.method == Method::kGps) return nullptr;
  if (given.set) {
    *source = given.source;
    return &given.model;
  }
  if (a.method == Method::kSmoother) {
    *source = "self-calibrated by the smoother";
    return nullptr;
  }
  *own = FitSpeedModel(p.epochs, p.id + " (its own GPS; give --speed-model M,C or --train-on for sparse GPS)");
  *source = "fitted on the deployment's own GPS speed";
  return own;
}

// RunPrepared on `p`. `owned` is p itself where the caller gave it up, else nullptr: DR, DCDR and the smoother are
// then given its epochs where nothing reads them after the method (no cross-validation; the map's DR line made
// first), and give their pages back as they pass them (docs/performance.md, "The epochs given up", "The smoother's
// epochs given up").
RunOutcome RunPreparedOn(const RunOptions& a, const GivenModel& given, const PreparedDeployment& p,
                         PreparedDeployment* owned, const RunSink& sink) {
  const std::string& out_dir = sink.out_dir;
  std::ostream& log = sink.log;
  const std::vector<LocalFix> fixes = ChooseFixes(a, p, log);
  RunOutcome outcome;
  SpeedModel own;
  const SpeedModel* model = ChooseModel(a, given, p, &own, &outcome.model_source);

  // With a training deployment, its DR noise level at this deployment's fix spacing and its prior widths.
  const double median_spacing_s = MedianSpacing(fixes);
  SmootherOptions smoother_options;
  ApplyTraining(given.training, median_spacing_s, &smoother_options);
  smoother_options.num_threads = static_cast<int>(WorkerThreads(a.threads));
  SmootherResult smoothed;
  Track track;
  const std::size_t epochs = p.epochs.size();
  // The self-calibrated smoother's map draws DR at the smoother's own speed model, known only after the epochs
  // are gone: that run keeps them.
  const bool give_up = owned != nullptr && a.cross_validate == 0 && a.method != Method::kGps &&
                       (a.method != Method::kSmoother || model != nullptr || !a.figure);
  std::vector<TrackPoint> dr_line;  // The map's, where the method is given the epochs.
  const auto start = std::chrono::steady_clock::now();
  {
    Progress line("running " + ToString(a.method), sink.progress ? 1 : 0);
    if (give_up && a.figure && a.method != Method::kDr) {
      dr_line = ThinnedDeadReckoning(p.epochs, *model, fixes.front());
    }
    track = give_up ? RunMethod(a.method, std::move(*owned), fixes, model, smoother_options, &smoothed)
                    : RunMethod(a.method, p, fixes, model, smoother_options, &smoothed);
  }
  track.method = ToString(a.method);
  log << "  method             " << track.method << " with " << fixes.size() << " fixes";
  if (!outcome.model_source.empty()) log << "; speed model " << outcome.model_source;
  log << "\n";
  if (a.method == Method::kSmoother) LogSmootherRun(smoothed, given.training, log);

  const auto written = std::chrono::steady_clock::now();
  // Made only now, so that a run that fails (no fix in the window, a speed model that cannot be fitted) leaves no
  // folder behind.
  fs::create_directories(out_dir);
  outcome.outputs = WriteOutputs(a, p, track, fixes, smoothed, out_dir);
  if (a.figure) {
    // DR beside the method at the speed model the method used (the smoother's own where it calibrated itself).
    const SpeedModel* dr_model = a.method == Method::kSmoother && !model ? &smoothed.speed_model : model;
    const RunFigureInput figure{&p, &track, &fixes, a.method, dr_model, give_up ? &dr_line : nullptr};
    const std::vector<std::string> drawn = WriteRunFigure(figure, out_dir, log);
    outcome.outputs.insert(outcome.outputs.end(), drawn.begin(), drawn.end());
  }
  const auto done = std::chrono::steady_clock::now();
  outcome.stage_s = {{"method", Seconds(start, written)}, {"write", Seconds(written, done)}};

  nlohmann::json& results = outcome.results;
  results = {{"method", track.method}, {"fixes", fixes.size()}, {"points", track.points.size()},
             {"epochs", epochs}, {"prepare", PrepareSummaryJson(p)}};
  // The speed model the method was given (the smoother's prior; DR's and DCDR's model), so that a rerun can check it.
  if (model) results["speed_model_given"] = {{"m_mps_per_g", model->m_mps_per_g}, {"c_mps", model->c_mps}};
  if (a.method == Method::kSmoother) results.update(SmootherNoiseJson(given.training, smoother_options, smoothed, median_spacing_s));
  if (!p.truth_1hz.empty() && fixes.size() >= 2 && a.fixes_per_hour > 0.0) {
    const TrackScore s = ScoreTrack(track, AsTrackPoints(p.truth_1hz), fixes.front().t_s, fixes.back().t_s);
    log << Formatted("  vs 1 Hz GPS        2D-RMS %.2f m, d_a %.3f km, d_t %.3f km, D_p %.3f\n", s.rms_m,
                     s.d_a_m / 1000, s.d_t_m / 1000, s.dp);
    results["vs_gps"] = {{"rms_m", s.rms_m}, {"dp", s.dp}};
  }
  if (a.cross_validate > 0) {
    const CrossValidationScore cv = CrossValidate(fixes, a.cross_validate, [&](const std::vector<LocalFix>& kept) {
      return RunMethod(a.method, p, kept, model, smoother_options, nullptr);
    });
    log << Formatted(
        "  cross-validation   every %zu-th fix held out: %zu scored, RMS %.1f m, median %.1f m, max %.1f m\n", cv.k,
        cv.n_held_out, cv.rms_m, cv.median_m, cv.max_m);
    results["cross_validation"] = {{"k", cv.k},           {"held_out", cv.n_held_out}, {"rms_m", cv.rms_m},
                                   {"median_m", cv.median_m}, {"max_m", cv.max_m}};
  }
  return outcome;
}

}  // namespace

RunOutcome RunPrepared(const RunOptions& a, const GivenModel& given, const PreparedDeployment& p,
                       const std::string& out_dir, std::ostream& log, bool progress) {
  return RunPreparedOn(a, given, p, nullptr, RunSink{out_dir, log, progress});
}

RunOutcome RunPrepared(const RunOptions& a, const GivenModel& given, PreparedDeployment&& p,
                       const std::string& out_dir, std::ostream& log, bool progress) {
  return RunPreparedOn(a, given, p, &p, RunSink{out_dir, log, progress});
}

std::vector<std::string> RunInputs(const RunOptions& a, const std::string& deployment) {
  std::vector<std::string> inputs;
  for (const std::string& used : {deployment, a.train_on}) {
    if (used.empty()) continue;
    for (const std::string& f : DeploymentFiles(used)) {
      if (std::find(inputs.begin(), inputs.end(), f) == inputs.end()) inputs.push_back(f);
    }
  }
  return inputs;
}

}  // namespace reckon
