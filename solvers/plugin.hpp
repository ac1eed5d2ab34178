#pragma once
// Plugins: the parts of sdre that need a heavy third-party library only some commands use live in
// shared objects opened with dlopen the first time they are needed, so that a process that never
// needs them (every `sdre run` of the schur and newton-kleinman backends) does not load them at
// start:
//
//   libsdre_ipopt.so  Ipopt 3.11 with MUMPS, SCOTCH, gfortran...  (solvers/ipopt_nlp.hpp: the
//                     ipopt-lmi backend, the LMI margin and box search of `sdre certify`)
//   libsdre_nlopt.so  NLopt 2.7                                   (solvers/nlopt_optimizer.hpp:
//                     `sdre tune`)
//
// A plugin file is looked up, in this order:
//   1. $SDRE_PLUGIN_DIR when it is set and not empty (then the only place looked);
//   2. EXE/SDRE_PLUGIN_RELATIVE_DIR, EXE the folder of the running executable: the same relative
//      place in the build tree (build/bin -> build/lib/sdre) and in an install (PREFIX/bin ->
//      PREFIX/lib/sdre), wherever the install was moved. For the full program sdre-full
//      (experiments/cli/program.hpp), which lives beside the plugins, EXE itself;
//   3. the configured install location (CMAKE_INSTALL_PREFIX/lib/sdre when sdre was configured).
// A plugin is opened once per process and never closed. Its entry point returns a table of
// functions (solvers/detail/plugin_api.hpp) stamped with the interface number, the sdre version
// and the git revision it was built from; a table from another build is refused.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace sdre {

// A plugin that cannot be found, opened or trusted: the message says what needed it, every place
// tried and why each failed, and how to fix it.
struct PluginError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The environment variable of rule 1.
inline constexpr const char* kPluginDirVariable = "SDRE_PLUGIN_DIR";

namespace detail {

struct PluginIdentity;

// The file name of the full program (experiments/cli/program.hpp), in the plugin folder.
inline constexpr const char* kFullProgramFile = "sdre-full";

// The plugin folders of rules 2 and 3, in that order, without repeats (solvers/plugin_folders.cpp;
// no dlopen, so that the static sdre can look up sdre-full by the same rules).
std::vector<std::filesystem::path> program_plugin_folders();

// Opens `file_name` by the rules above, calls its extern "C" `entry_point` (a function without
// arguments returning a pointer to a table whose first member is a PluginIdentity) and checks
// the identity. `needed_for` says in words what asked for it ("the ipopt-lmi Riccati backend").
// Thread-safe; throws PluginError.
const void* load_plugin(const char* file_name, const char* entry_point, const char* needed_for);

}  // namespace detail
}  // namespace sdre
