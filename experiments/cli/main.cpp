// sdre: SDRE control of tendon-driven arms. `sdre --help` lists the sub-commands. Built twice,
// as the static and the full program (experiments/cli/program.hpp).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>

#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "solvers/plugin.hpp"

int main(int argc, char** argv) {
  try {  // also around the set-up: building the command line allocates
    sdre::cli::start_program(argc, argv);
    CLI::App app{"sdre: state-dependent Riccati equation control of tendon-driven robot arms"};
    app.set_version_flag("--version", sdre::cli::program_identity());
    app.require_subcommand(1);
    sdre::cli::add_model_command(app);
    sdre::cli::add_run_command(app);
    sdre::cli::add_certify_command(app);
    sdre::cli::add_care_command(app);
    sdre::cli::add_bench_command(app);
    sdre::cli::add_tune_command(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      // A first word that is no command reads as "a subcommand is required": name it.
      if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
        std::string commands;
        for (const CLI::App* c : app.get_subcommands({}))
          commands += (commands.empty() ? "" : ", ") + c->get_name();
        std::cerr << "sdre: error: unknown command '" << argv[1] << "'; the commands are "
                  << commands << " (sdre --help)\n";
        return 2;
      }
      // --help and --version exit 0; every command-line error 2, as the README says.
      return app.exit(e) == 0 ? 0 : 2;
    }
    sdre::cli::end_program_after_success();
  } catch (const std::invalid_argument& e) {
    std::cerr << "sdre: error: " << e.what() << "\n";
    return 2;
  } catch (const sdre::PluginError& e) {  // an incomplete build or install, in words
    std::cerr << "sdre: error: " << e.what() << "\n";
    return 1;
  } catch (const sdre::cli::CommandFailure& e) {
    std::cerr << "sdre: failed: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder or file the OS refused
    std::cerr << "sdre: failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sdre: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
