// run's and batch's options on the command line, and the speed model they give.
#include "apps/run_options.h"

#include "apps/options.h"
#include "core/error.h"
#include "core/prep/speed_model.h"

namespace reckon::app {

Method ParseMethodOption(const std::string& text) {
  Method method = Method::kSmoother;
  if (!ParseMethod(text, &method)) throw InputError("--method '" + text + "': choose gps, dr, dcdr or smoother");
  return method;
}

void ParseRunChoices(const RunChoiceText& text, RunOptions* options) {
  if (!ParseSmootherPriorFit(text.smoother_prior, &options->smoother_prior)) {
    throw InputError("--smoother-prior '" + text.smoother_prior + "': choose displacement or regression");
  }
  options->formats = ParseTrackFormats(text.format, "--format");
}

void AddRunOptions(CLI::App* cmd, RunOptions* o, RunChoiceText* text) {
  cmd->add_option("--speed-model", o->speed_model, "speed model v = M*VeDBA + C: M,C");
  cmd->add_option("--train-on", o->train_on, "fit the speed model on this deployment's GPS");
  cmd->add_option("--smoother-prior", text->smoother_prior,
                  "with --train-on, how the smoother's prior on m, c is fitted: displacement (the smoother on the "
                  "training deployment's 1 Hz GPS) or regression (the paper's fit, as DR and DCDR)")
      ->capture_default_str();
  cmd->add_flag("--smoother-speed-curve", o->speed_curve,
                "with --train-on, bend the smoother's speed line to the gaits of the training deployment "
                "(docs/smoother.md, \"The speed curve\"; an experiment, off by default)");
  AddNumberOption(cmd, "--fixes-per-hour", &o->fixes_per_hour, kFixRateRange_per_h, "fixes/h",
                  "correct with a regular schedule drawn from dense GPS at this rate (default: every kept fix)");
  AddCountOption(cmd, "--cross-validate", &o->cross_validate, 2, 1000000,
                 "hold out every K-th fix, correct with the rest and score at the held-out fixes (default: off)");
  cmd->add_option("--format", text->format,
                  "the track's formats, comma-separated: csv (track.csv), netcdf (track.nc), geojson, gpx, kml, "
                  "movebank (track_movebank.csv)")
      ->capture_default_str();
  AddReadOverrideOptions(cmd, &o->overrides);
}

}  // namespace reckon::app
