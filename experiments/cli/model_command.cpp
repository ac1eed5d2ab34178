#include <CLI/CLI.hpp>

#include "experiments/cli/commands.hpp"

namespace sdre::cli {
void add_model_command(CLI::App& app) {
  app.add_subcommand("model", "Print the operating point and bilinear model of an arm file");
}
}  // namespace sdre::cli
