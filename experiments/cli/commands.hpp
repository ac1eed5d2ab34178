#pragma once
// The sub-commands of the `sdre` executable. Each add_*_command registers one sub-command on the
// application; its callback throws std::invalid_argument for bad input (exit code 2) and
// sdre::CommandFailure for a numerical outcome the user asked about but cannot have (exit code 1).
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace sdre::cli {

struct CommandFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void add_model_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_certify_command(CLI::App& app);
void add_care_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_tune_command(CLI::App& app);

}  // namespace sdre::cli
