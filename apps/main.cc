// reckon: the command line. Each subcommand is a thin layer over the library: parse options, call, print.
#include <CLI/CLI.hpp>

#include <filesystem>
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
  reckon::app::RegisterBatch(app);
  reckon::app::RegisterCompare(app);
  reckon::app::RegisterSimulate(app);
  // A first word that is neither an option nor a subcommand: CLI11 would only say "A subcommand is required".
  bool known = argc < 2 || argv[1][0] == '-';
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) known = known || sub->check_name(argv[1]);
  if (!known) {
    std::cerr << "reckon: unknown subcommand '" << reckon::ShownText(argv[1])
              << "': choose epochs, run, batch, compare or simulate (reckon --help lists them)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error (an unknown option, a bad value) is bad input: status 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const reckon::PartialFailure& e) {
    std::cerr << "reckon: " << e.what() << "\n";
    return 3;
  } catch (const reckon::InputError& e) {
    std::cerr << "reckon: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // An output folder that cannot be made (a file in the way, no permission), an unreadable input folder.
    std::cerr << "reckon: " << e.what() << "; check the path and its permissions\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "reckon: internal error: " << e.what() << " (please report it with the command line)\n";
    return 1;
  }
  return 0;
}
