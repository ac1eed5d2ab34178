#include "solvers/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>
#include <type_traits>

#include "sdre/version.hpp"
#include "solvers/detail/plugin_api.hpp"

namespace sdre::detail {
namespace {

namespace fs = std::filesystem;

static_assert(std::is_standard_layout_v<IpoptPlugin> && std::is_standard_layout_v<NloptPlugin>,
              "a table's first member, its identity, must be readable through a pointer to it");

std::vector<fs::path> search_dirs() {
  const char* env = std::getenv(kPluginDirVariable);
  if (env != nullptr && *env != '\0') return {fs::path(env)};
  return program_plugin_folders();
}

std::string identity_words(const PluginIdentity& id) {
  return "interface " + std::to_string(id.abi) + ", sdre " + id.sdre_version + " (git " +
         id.git_revision + ")";
}

const void* open_entry(const char* file_name, const char* entry_point, const char* needed_for) {
  const std::vector<fs::path> dirs = search_dirs();
  std::string tried;
  for (const fs::path& dir : dirs) {
    const fs::path candidate = dir / file_name;
    std::error_code ec;
    if (!fs::is_regular_file(candidate, ec)) {
      tried += "\n  " + candidate.string() + " (no such file)";
      continue;
    }
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + candidate.string() +
               " (cannot be opened: " + (why != nullptr ? why : "unknown dlopen error") + ")";
      continue;
    }
    void* symbol = dlsym(handle, entry_point);
    if (symbol == nullptr) {
      throw PluginError(candidate.string() + ": not an sdre plugin (no entry point " + entry_point +
                        "), needed for " + needed_for);
    }
    using Entry = const void* (*)();
    const void* table = reinterpret_cast<Entry>(symbol)();
    const PluginIdentity& id = *static_cast<const PluginIdentity*>(table);
    const PluginIdentity mine{kPluginAbi, kVersion, kGitRevision};
    if (id.abi != mine.abi || std::string(id.sdre_version) != mine.sdre_version ||
        std::string(id.git_revision) != mine.git_revision) {
      throw PluginError(candidate.string() + " is from another build of sdre (" +
                        identity_words(id) + "; this program: " + identity_words(mine) +
                        "), needed for " + needed_for +
                        ": rebuild or reinstall sdre and its plugins together");
    }
    return table;
  }
  throw PluginError(
      std::string("the plugin ") + file_name + ", needed for " + needed_for +
      ", was not found; looked in:" + tried +
      "\nBuild or install it with sdre (cmake --install puts it in lib/sdre), or set " +
      kPluginDirVariable + " to the folder that holds it.");
}

}  // namespace

const void* load_plugin(const char* file_name, const char* entry_point, const char* needed_for) {
  static std::mutex mutex;
  static std::map<std::string, const void*> opened;  // handles are never closed
  const std::lock_guard<std::mutex> lock(mutex);
  const auto found = opened.find(file_name);
  if (found != opened.end()) return found->second;
  const void* table = open_entry(file_name, entry_point, needed_for);
  opened.emplace(file_name, table);
  return table;
}

}  // namespace sdre::detail
