// reckon compare: the paper's study (Table 1, the fix-rate sweep, figures) on any study, with the smoother beside
// DCDR on identical inputs.
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/compare.h"
#include "apps/options.h"
#include "core/error.h"
#include "core/io/output_folder.h"

namespace reckon::app {
namespace {

struct CompareArgs {
  std::string study;
  std::string out = "out/compare";
  std::vector<double> rates;
  std::string speed_model;
  bool no_smoother = false;
  bool no_figures = false;
  std::string smoother_prior = "displacement";
  std::string tracks = "table";
  CompareOptions options;
};

void RunCompareCommand(CompareArgs& args) {
  CompareOptions& o = args.options;
  if (!args.rates.empty()) o.fixes_per_hour = args.rates;
  if (!args.speed_model.empty()) {
    o.speed_model = ParseSpeedModelOption(args.speed_model);
    o.fixed_speed_model = true;
  }
  o.smoother = !args.no_smoother;
  o.make_figures = !args.no_figures;
  if (!ParseTrackSelection(args.tracks, &o.tracks)) {
    throw InputError("reckon compare: --tracks must be none, table or all");
  }
  if (!ParseSmootherPriorFit(args.smoother_prior, &o.smoother_prior)) {
    throw InputError("reckon compare: --smoother-prior must be displacement or regression");
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError("reckon compare: " + why);  // Before the output folder is touched.
  OutputFolder out(args.out, "compare", {args.study, o.train_on}, std::cout);
  const CompareOutcome outcome = RunCompare(args.study, out.path(), o);
  out.Commit();
  std::cout << "moved the outputs into " << args.out << " (replacing the previous run's as a whole)\n";
  // The outputs of the rest are in place; the exit status still says that something was left out.
  if (outcome.nothing_scored) {
    throw PartialFailure("compare: nothing was scored (why is said above, and in summary.json \"nothing_scored\"); "
                         "the tables are empty");
  }
  if (outcome.failures > 0) {
    throw PartialFailure("compare: " + std::to_string(outcome.failures) +
                         " deployment(s) or rates left out (listed above and in summary.json \"failures\"); the "
                         "outputs hold the rest");
  }
}

}  // namespace

void RegisterCompare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CompareOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "compare", "Score GPS alone, DR, DCDR and the smoother on a study at every fix rate (the paper's Table 1, "
                 "sweep and figures)");
  cmd->add_option("study", args->study,
                  "study manifest (TOML), folder of deployments, or one deployment (TOML or phyphox folder)")
      ->required();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  AddNumberListOption(cmd, "--fixes-per-hour", &args->rates, kFixRateRange_per_h, "fixes/h",
                      "fix rates of the sweep (default 720,360,240,120,60,12,6,4,2)");
  AddNumberOption(cmd, "--table-fixes-per-hour", &o.table_fixes_per_hour, kFixRateRange_per_h, "fixes/h",
                  "the rate Table 1 is drawn at")
      ->capture_default_str();
  AddCountOption(cmd, "--seed", &o.seed, 0, UINT64_MAX, "seed of the training-trial choice and outlier injection");
  cmd->add_option("--speed-model", args->speed_model, "set the speed model v = M*VeDBA + C for every trial: M,C");
  cmd->add_option("--train-on", o.train_on, "train the speed model on this deployment's 1 Hz GPS for every trial");
  cmd->add_flag("--no-smoother", args->no_smoother, "run only the baselines (GPS alone, DR, DCDR)");
  cmd->add_flag("--smoother-speed-curve", o.smoother_options.fit_vedba_curve,
                "bend the trained smoother's speed line to each individual's gaits, fitted on its training trial "
                "(docs/smoother.md, \"The speed curve\"; an experiment, off by default)");
  cmd->add_option("--smoother-prior", args->smoother_prior,
                  "how the trained smoother's prior on m, c is fitted on the training trial: displacement (the "
                  "smoother on its 1 Hz GPS) or regression (the paper's fit, as DR and DCDR)")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-fraction", &o.outlier_fraction, kFractionRange, "",
                  "also score variants with this fraction of fixes displaced by outliers")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-min-m", &o.outlier_min_m, kOutlierDisplacementRange_m, "m",
                  "smallest outlier displacement, m")
      ->capture_default_str();
  AddNumberOption(cmd, "--outlier-max-m", &o.outlier_max_m, kOutlierDisplacementRange_m, "m",
                  "largest outlier displacement, m")
      ->capture_default_str();
  AddCountOption(cmd, "--threads", &o.threads, 0, 1024,
                 "worker threads across trials (0 = all cores; results do not change)");
  cmd->add_option("--tracks", args->tracks, "which tracks to write: none, table (at the Table 1 rate) or all")
      ->capture_default_str();
  cmd->add_flag("--no-figures", args->no_figures, "skip the gnuplot figures");
  cmd->add_option("--figure-format", o.figures.format, "png or svg")->capture_default_str();
  AddReadOverrideOptions(cmd, &o.overrides);
  cmd->callback([args]() { RunCompareCommand(*args); });
}

}  // namespace reckon::app
