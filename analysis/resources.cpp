#include "analysis/resources.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "sdre/version.hpp"

namespace sdre {

namespace {

namespace fs = std::filesystem;

bool is_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// The share-tree name as the source tree spells it: plots/ lives in analysis/plots/.
fs::path source_relative(const std::string& name) {
  const std::string plots = "plots/";
  if (name.compare(0, plots.size(), plots) == 0) return fs::path("analysis") / name;
  return fs::path(name);
}

// The folder of the running executable, empty if /proc/self/exe cannot be read.
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path();
}

// The first line of root/revision equals this build's "VERSION REVISION".
bool stamp_matches(const fs::path& root) {
  std::ifstream in(root / "revision");
  std::string line;
  if (!in || !std::getline(in, line)) return false;
  return line == std::string(kVersion) + " " + kGitRevision;
}

}  // namespace

ResourceLookup locate_resource(const std::string& name) {
  ResourceLookup result;
  const char* env = std::getenv(kShareDirVariable);
  if (env != nullptr && *env != '\0') {
    const fs::path candidate = fs::path(env) / name;
    if (is_file(candidate)) {
      result.path = candidate.string();
    } else {
      result.error = std::string("sdre: ") + name + " not found: " + kShareDirVariable + "=" + env +
                     " has no " + candidate.string() + " (unset " + kShareDirVariable +
                     " to search the install and source trees)";
    }
    return result;
  }

  std::string tried;
  const auto try_path = [&](const fs::path& candidate, const std::string& why_not) {
    if (why_not.empty() && is_file(candidate)) {
      result.path = candidate.string();
      return true;
    }
    tried += "\n  " + candidate.string() + (why_not.empty() ? " (no such file)" : why_not);
    return false;
  };

  const fs::path exe_dir = executable_dir();
  if (!exe_dir.empty() &&
      try_path((exe_dir.parent_path() / "share" / "sdre" / name).lexically_normal(), "")) {
    return result;
  }
  const fs::path installed(SDRE_INSTALL_SHARE_DIR);
  if (try_path(installed / name, stamp_matches(installed)
                                     ? ""
                                     : " (skipped: no revision file naming this build's " +
                                           std::string(kVersion) + " " + kGitRevision + ")")) {
    return result;
  }
  if (try_path(fs::path(SDRE_SOURCE_DIR) / source_relative(name), "")) return result;

  result.error = std::string("sdre: ") + name + " not found; looked in:" + tried + "\nSet " +
                 kShareDirVariable + " to the share/sdre folder of an sdre install.";
  return result;
}

std::string find_resource(const std::string& name) {
  ResourceLookup found = locate_resource(name);
  if (!found) throw std::runtime_error(found.error);
  return std::move(found.path);
}

}  // namespace sdre
