// reckon batch: `run` on every deployment of a study (eval/batch.h), and --merge to join a job array's shards.
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/options.h"
#include "apps/run_options.h"
#include "eval/batch.h"
#include "core/error.h"

namespace reckon::app {
namespace {

struct BatchArgs {
  std::string study;
  std::string out;
  std::string shard;
  std::vector<std::string> merge;
  bool no_resume = false;
  BatchOptions options;
  std::vector<std::string> methods = {"smoother"};  // --method, parsed into options.methods.
  RunChoiceText choices;
};

void RunBatchCommand(BatchArgs& a) {
  if (a.out.empty()) throw InputError("batch needs --out DIR (the folder the outputs and summary go to)");
  std::vector<BatchRow> rows;
  if (!a.merge.empty()) {
    if (!a.study.empty()) throw InputError("batch --merge takes shard folders, not a study ('" + a.study + "')");
    rows = MergeBatches(a.merge, a.out, CommandLine(), std::cout);
  } else {
    if (a.study.empty()) throw InputError("batch needs a study (manifest, folder or deployment) or --merge DIR...");
    if (!a.shard.empty()) ParseShard(a.shard, &a.options);
    a.options.resume = !a.no_resume;
    a.options.methods.clear();
    for (const std::string& m : a.methods) a.options.methods.push_back(ParseMethodOption(m));
    ParseRunChoices(a.choices, &a.options.run);
    a.options.argv = CommandLine();
    rows = RunBatch(a.study, a.out, a.options, std::cout);
  }
  // The batch ran but some deployment failed: exit status 3 (core/error.h PartialFailure; 2 is bad input before any
  // work, 1 an internal error).
  std::size_t failed = 0;
  for (const BatchRow& r : rows) failed += r.status != "ok" ? 1 : 0;
  if (failed > 0) {
    throw PartialFailure("batch: " + std::to_string(failed) + " run(s) failed (listed above and in summary.csv); "
                         "the outputs hold the rest");
  }
}

}  // namespace

void RegisterBatch(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  BatchOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run one or several methods on every deployment of a study, in parallel, resumable and shardable "
               "(exit status 3 if a deployment failed)");
  cmd->add_option("study", args->study,
                  "study manifest (TOML), folder of deployments, or one deployment (TOML or phyphox folder)");
  cmd->add_option("--out", args->out, "output folder (one subfolder per deployment id and method)")->required();
  cmd->add_option("--method", args->methods, "methods to run, comma separated: gps, dr, dcdr, smoother")
      ->delimiter(',')
      ->capture_default_str();
  // A count, as compare's and run's --threads: "-2" is refused naming the rule, the same words in every subcommand.
  AddCountOption(cmd, "--threads", &o.threads, 0, 1024,
                 "worker threads across deployments (0 = all cores; outputs do not change)");
  cmd->add_option("--shard", args->shard, "run only deployments K, K+N, K+2N, ... of the study (0 <= K < N)");
  cmd->add_option("--merge", args->merge, "join the summaries of these shard folders into --out")->expected(1, -1);
  cmd->add_flag("--no-resume", args->no_resume, "redo every deployment, even those whose outputs are up to date");
  AddRunOptions(cmd, &o.run, &args->choices);
  cmd->callback([args]() { RunBatchCommand(*args); });
}

}  // namespace reckon::app
