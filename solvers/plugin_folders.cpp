// Rules 2 and 3 of solvers/plugin.hpp. Apart from plugin.cpp, which opens the plugins with dlopen:
// the static sdre (experiments/cli/static_program.cpp) links this file, not that one.
#include <system_error>

#include "solvers/plugin.hpp"

namespace sdre::detail {

std::vector<std::filesystem::path> program_plugin_folders() {
  namespace fs = std::filesystem;
  std::vector<fs::path> folders;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    folders.push_back(exe.filename() == kFullProgramFile
                          ? exe.parent_path()
                          : (exe.parent_path() / SDRE_PLUGIN_RELATIVE_DIR).lexically_normal());
  }
  const fs::path installed(SDRE_PLUGIN_INSTALL_DIR);
  if (folders.empty() || folders.front() != installed) folders.push_back(installed);
  return folders;
}

}  // namespace sdre::detail
