// The full program of experiments/cli/program.hpp: dynamically linked, opens the plugins itself.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "experiments/cli/program.hpp"
#include "solvers/plugin.hpp"

namespace sdre::cli {

void start_program(int /*argc*/, char** argv) {
  const char* by = std::getenv(kHandoverVariable);
  if (by == nullptr || *by == '\0') return;
  const std::string handed_over_by = by;
  unsetenv(kHandoverVariable);  // not for the report's Python, nor a command this one starts
  const std::string mine = program_identity();
  if (handed_over_by != mine) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    throw PluginError((ec ? std::string(kFullProgramName) : self.string()) +
                      " is from another build than the sdre that handed the command over to it "
                      "(invoked as " +
                      argv[0] + "): this is " + mine + ", that is " + handed_over_by +
                      "; rebuild or reinstall sdre whole");
  }
}

void end_program_after_success() {}

void need_plugins(const std::string& /*needed_for*/) {}

}  // namespace sdre::cli
