// Rules 2 and 3 of solvers/plugin.hpp. Apart from plugin.cpp, which opens the plugins with dlopen:
// the static sdre (experiments/cli/static_program.cpp) links this file, not that one.
#include <algorithm>
#include <system_error>

#include "solvers/plugin.hpp"

namespace sdre::detail {

std::vector<std::filesystem::path> program_plugin_folders() {
  namespace fs = std::filesystem;
  std::vector<fs::path> folders;
  const auto add = [&folders](const fs::path& folder) {
    if (std::find(folders.begin(), folders.end(), folder) == folders.end())
      folders.push_back(folder);
  };
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    add(exe.filename() == kFullProgramFile
            ? exe.parent_path()
            : (exe.parent_path() / SDRE_PLUGIN_RELATIVE_DIR).lexically_normal());
  }
  add(fs::path(SDRE_PLUGIN_INSTALL_DIR));
  return folders;
}

}  // namespace sdre::detail
