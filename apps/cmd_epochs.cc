// reckon epochs: one deployment's calibrated 2 s epochs (VeDBA, heading, stationary flag, GPS mean speed) to CSV,
// with a summary of what was read and fitted.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/common.h"
#include "apps/options.h"
#include "core/error.h"
#include "core/io/deployment.h"
#include "core/io/netcdf_io.h"
#include "core/io/netcdf_tables.h"
#include "core/io/output.h"
#include "core/io/output_folder.h"
#include "core/io/output_tables.h"
#include "core/io/run_record.h"
#include "core/io/time_parse.h"
#include "core/parallel.h"
#include "core/prep/pipeline.h"
#include "core/prep/speed_model.h"

namespace reckon::app {
namespace {

struct EpochsArgs {
  std::string deployment;
  std::string out;
  std::string format = "csv";  // or "netcdf" (core/io/netcdf_tables.h EpochsTable)
  unsigned threads = 0;        // For formatting the CSV; 0 = every core. The bytes do not depend on it.
  ReadOverrides overrides;
};

void RunEpochs(const EpochsArgs& args) {
  if (args.format != "csv" && args.format != "netcdf") {
    throw InputError("--format '" + args.format + "': choose csv or netcdf");
  }
  if (args.out.empty() || args.out.back() == '/') {
    throw InputError("epochs --out '" + args.out + "': give a file name, e.g. --out out/epochs.csv");
  }
  // The run owns FILE and FILE.run.json until it ends: a second run into the same file stops here.
  const OutputLock lock(args.out);
  for (const std::string& action : CleanUpKilledRuns(args.out)) std::cout << "note: " << action << "\n";
  const std::string record_path = args.out + ".run.json";
  CheckOutputFilePath(args.out);
  CheckOutputFilePath(record_path);
  // An input named as --out is refused as one (AtomicFile, once the inputs are read); any other file of the user's
  // here, before the work.
  const std::vector<std::string> inputs = DeploymentFiles(args.deployment);
  const bool is_input = std::any_of(inputs.begin(), inputs.end(), [&](const std::string& f) {
    std::error_code ec;
    return std::filesystem::equivalent(f, args.out, ec);
  });
  const std::string why = is_input ? "" : WhyFileIsNotReplaceable(args.out, "epochs");
  if (!why.empty()) {
    throw InputError(At(args.out, 0, why + "; reckon replaces only its own outputs: remove it or choose another "
                                          "--out"));
  }
  RunRecord record = StartRunRecord("epochs");
  const PreparedDeployment prepared = ReadAndPrepare(args.deployment, args.overrides, WorkerThreads(args.threads));
  PrintPrepareSummary(std::cout, prepared);

  nlohmann::json results = {{"epochs", prepared.epochs.size()},
                            {"fixes_kept", prepared.summary.gps_filter.kept},
                            {"fixes_dropped", prepared.summary.gps_filter.dropped_accuracy},
                            {"prepare", PrepareSummaryJson(prepared)}};
  if (prepared.summary.epochs_with_gps_speed >= 3) {
    try {
      const SpeedModel model = FitSpeedModel(prepared.epochs, prepared.id);
      std::printf("  speed model        v = %.4f * VeDBA + %.4f m/s (r^2 %.3f, %zu epochs)\n", model.m_mps_per_g,
                  model.c_mps, model.r2, model.n);
      results["speed_model"] = {{"m_mps_per_g", model.m_mps_per_g}, {"c_mps", model.c_mps}, {"r2", model.r2},
                                {"n", model.n}};
    } catch (const InputError& e) {
      std::cout << "  speed model        not fitted: " << e.what() << "\n";
    }
  } else {
    std::cout << "  speed model        not fitted: fewer than 3 epochs have GPS speed\n";
  }

  record.options = {{"deployment", args.deployment},
                    {"epoch_s", prepared.settings.epoch_s},
                    {"max_h_acc_m", prepared.settings.max_h_acc_m},
                    {"stationary_vedba_g", prepared.settings.stationary_vedba_g},
                    {"gap_s", prepared.settings.gap_s},
                    {"mag_calibration", ToString(prepared.summary.magcal_source)},
                    {"format", args.format},
                    {"threads", args.threads}};
  // The description and the recordings it names, from whatever folder the command was started.
  record.inputs = DeploymentFiles(args.deployment);
  record.results = results;
  // Both files are written in full before either is renamed into place, so that a failure (a full disk) leaves
  // the previous pair, not a new table beside an old record.
  // (A netCDF file is written and renamed by the library's own writer first, then the record.)
  const std::string record_text = RunRecordText(record);  // Hashes the inputs before the temporaries exist.
  if (args.format == "netcdf") {
    WriteNetcdf(args.out, EpochsTable(prepared.epochs, prepared.id));
    WriteFileAtomically(record_path, record_text);
  } else {
    AtomicFile csv_file(args.out);
    WriteEpochsCsv(prepared.epochs, &csv_file, prepared.summary.depth.declared, WorkerThreads(args.threads));
    AtomicFile record_file(record_path);
    record_file.Write(record_text);
    csv_file.Commit();
    record_file.Commit();
  }
  std::cout << "wrote " << prepared.epochs.size() << " epochs to " << args.out << "\n";
}

}  // namespace

void RegisterEpochs(CLI::App& app) {
  auto args = std::make_shared<EpochsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "epochs", "Read one deployment and write its calibrated 2 s epochs (VeDBA, heading, stationary, GPS speed)");
  cmd->add_option("deployment", args->deployment, "deployment description (TOML) or a phyphox export folder")
      ->required();
  cmd->add_option("--out", args->out, "file to write (a run record FILE.run.json is written beside it)")
      ->required();
  cmd->add_option("--format", args->format, "csv, or netcdf (netCDF-4, compressed, with units; name it .nc)")
      ->capture_default_str();
  AddCountOption(cmd, "--threads", &args->threads, 0, 1024,
                 "worker threads for reading the on-collar epochs and formatting the CSV (0 = all cores; the file "
                 "does not change)");
  AddReadOverrideOptions(cmd, &args->overrides);
  cmd->callback([args]() { RunEpochs(*args); });
}

}  // namespace reckon::app
