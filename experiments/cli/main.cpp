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
      return app.exit(e);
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
