// reckon run: one method on one deployment, with the deployment's own fixes (or a regular schedule drawn from
// dense GPS), writing the track and, for the smoother, its per-fix residuals and heading bias. --cross-validate K
// scores the method at held-out fixes where there is no dense ground truth. The work itself is RunPrepared
// (eval/run.h), which `batch` shares.
#include <chrono>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/options.h"
#include "apps/run_options.h"
#include "core/error.h"
#include "core/io/output_folder.h"
#include "core/io/run_record.h"
#include "core/parallel.h"
#include "core/time.h"

namespace reckon::app {
namespace {
namespace fs = std::filesystem;

struct RunArgs {
  std::string deployment;
  std::string out = "out/run";
  std::string method = "smoother";
  RunChoiceText choices;
  RunOptions options;
  bool no_figure = false;
};

void RunOne(RunArgs& a) {
  a.options.method = ParseMethodOption(a.method);
  a.options.figure = !a.no_figure;
  ParseRunChoices(a.choices, &a.options);
  std::string why;
  if (!a.options.IsValid(&why)) throw InputError(why);
  if (!a.options.speed_model.empty()) ParseSpeedModelOption(a.options.speed_model);  // Refused before any work.
  OutputFolder out(a.out, "run", {a.deployment, a.options.train_on}, std::cout);
  const fs::path dir(out.path());  // Written here, put in place of --out by Commit().
  RunRecord record = StartRunRecord("run");
  PreparedDeployment p = ReadAndPrepare(a.deployment, a.options.overrides, WorkerThreads(a.options.threads));
  const double read_s = Seconds(record.start);
  // The run record's checksums of the files as they were read, taken beside the method where a second thread is
  // allowed: a year's epochs are 1 GB, 1.4 s of hashing at the end otherwise, while the smoother's solve leaves a
  // core idle. (If the run fails first, the failure waits for the hashing to end.)
  record.inputs = RunInputs(a.options, a.deployment);
  std::future<std::vector<std::string>> hashes;
  if (WorkerThreads(a.options.threads) > 1) hashes = std::async(std::launch::async, Sha256OfFiles, record.inputs);
  PrintPrepareSummary(std::cout, p);
  const GivenModel given = ChooseGivenModel(a.options);
  // Given up: nothing reads the deployment after the run, so the method may hand the epochs' pages back.
  const RunOutcome outcome = RunPrepared(a.options, given, std::move(p), dir.string(), std::cout, /*progress=*/true);
  record.options = a.options.ToJson(a.deployment);
  record.options["speed_model_source"] = outcome.model_source;
  if (hashes.valid()) record.input_sha256 = hashes.get();
  record.results = outcome.results;
  // Where the time went, for the scaling benchmark (bench/scaling.cc) and the reader of a slow run.
  record.results["stage_s"] = outcome.stage_s;
  record.results["stage_s"]["read_prepare"] = read_s;
  record.results["outputs"] = ListOutputs(dir.string());  // What a rerun into --out may replace.
  WriteRunRecord(record, (dir / "run.json").string());
  out.Commit();
  std::cout << "wrote " << a.out << "/{";
  for (const std::string& f : outcome.outputs) std::cout << f << ",";
  std::cout << "run.json}\n";
}

}  // namespace

void RegisterRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  RunOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand("run", "Reconstruct one deployment's path with one method");
  cmd->add_option("deployment", args->deployment, "deployment description (TOML) or a phyphox export folder")
      ->required();
  cmd->add_option("--method", args->method, "gps, dr, dcdr or smoother")->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  AddRunOptions(cmd, &o, &args->choices);
  o.threads = 0;
  AddCountOption(cmd, "--threads", &o.threads, 0, 1024,
                 "worker threads for reading the on-collar epochs, the smoother's passes over the epochs and "
                 "formatting track.csv (0 = all cores; outputs do not change)");
  cmd->add_flag("--no-figure", args->no_figure,
                "skip the map (figure/track.png: the 1 Hz GPS where there is one, DR, the track with its 2-sigma band, "
                "the fixes)");
  cmd->callback([args]() { RunOne(*args); });
}

}  // namespace reckon::app
