// reckon: the command line. Each subcommand is a thin layer over the library: parse options, call, print.
#include <CLI/CLI.hpp>

#include <iostream>

#include "core/error.h"
#include "core/version.h"

int main(int argc, char** argv) {
  CLI::App app{"reckon: animal paths from tracking collars (dead reckoning, DCDR, least-squares smoother)"};
  app.set_version_flag("--version", std::string("reckon ") + reckon::kVersion);
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
