// reckon: the command line. Each subcommand is a thin layer over the library: parse options, call, print.
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/commands.h"
#include "apps/common.h"
#include "core/error.h"
#include "core/version.h"

int main(int argc, char** argv) {
  reckon::app::CommandLine().assign(argv, argv + argc);
  CLI::App app{"reckon: animal paths from tracking collars (dead reckoning, DCDR, least-squares smoother)"};
  app.set_version_flag("--version", std::string("reckon ") + reckon::kVersion);
  app.require_subcommand(1);
  reckon::app::RegisterEpochs(app);
  reckon::app::RegisterRun(app);
  reckon::app::RegisterCompare(app);
  reckon::app::RegisterSimulate(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const reckon::InputError& e) {
    std::cerr << "reckon: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
