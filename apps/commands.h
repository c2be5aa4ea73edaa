// The reckon subcommands. Each apps/cmd_<name>.cc registers one subcommand on the CLI11 app; main() calls them all.
// A subcommand's callback throws reckon::InputError for bad input; main() prints it and exits with status 2.
#pragma once

#include <CLI/CLI.hpp>

namespace reckon::app {

void RegisterEpochs(CLI::App& app);    // reckon epochs DEPLOYMENT --out FILE
void RegisterSimulate(CLI::App& app);  // reckon simulate ...
void RegisterCompare(CLI::App& app);   // reckon compare STUDY --out DIR
void RegisterRun(CLI::App& app);       // reckon run DEPLOYMENT --method M --out DIR
void RegisterBatch(CLI::App& app);     // reckon batch STUDY --out DIR

}  // namespace reckon::app
