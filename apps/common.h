// Pieces the subcommands share: the command-line form of a deployment's description keys, and the printed summary
// of a prepared deployment.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>

#include <ostream>
#include <string>
#include <vector>

#include "core/io/deployment.h"
#include "core/io/run_record.h"
#include "core/prep/pipeline.h"
#include "eval/run.h"

namespace reckon::app {

/// The argv of this process, for run records.
std::vector<std::string>& CommandLine();

/// A run record for subcommand `command` with this process's command line and `seed`, its clock started now.
RunRecord StartRunRecord(const std::string& command, std::uint64_t seed = 0);

/// Reads and prepares one deployment (ReadDeployment, then Prepare), with a progress line on a terminal: a
/// deployment of months takes tens of seconds to read and calibrate. The line is cleared before returning, so that
/// the caller's summary prints on a clean line. `threads` read and calibrate the on-collar epochs (the same
/// deployment for any count).
PreparedDeployment ReadAndPrepare(const std::string& path, const ReadOverrides& overrides, unsigned threads);

}  // namespace reckon::app
