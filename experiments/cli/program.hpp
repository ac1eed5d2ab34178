#pragma once
// The two programs built from experiments/cli/main.cpp (CMake option SDRE_STATIC_PROGRAM):
//
//   the static program   bin/sdre, linked with -static (static_program.cpp). A process then
//                        starts without the dynamic loader: about 3 ms of a 15 ms `sdre run` on
//                        the machines of issue 4 (benchmarks/README.md). A static process cannot
//                        open the plugins (solvers/plugin.hpp): they and Ipopt, NLopt and their
//                        libraries would bring a second C library and C++ runtime into it.
//   the full program     dynamically linked, opens the plugins (full_program.cpp): lib/sdre/
//                        sdre-full beside the plugins, or bin/sdre itself when the option is off
//                        (sanitizer and fuzz builds, a system without static archives).
//
// A command that will need a plugin says so with need_plugins() before it has done anything
// else: the static program then replaces itself (execv) with the full program on the same
// command line, and the full program runs the command. So `sdre run` of the direct backends
// never loads the dynamic loader, and every other command works as before.
#include <string>

#include "sdre/version.hpp"
#include "solvers/plugin.hpp"

namespace sdre::cli {

// The full program's file name, in the plugin folder (rules 2 and 3 of solvers/plugin.hpp).
inline constexpr const char* kFullProgramName = detail::kFullProgramFile;
// "sdre VERSION (git REV)": what `sdre --version` prints, and the build a handover checks.
inline std::string program_identity() {
  return std::string("sdre ") + kVersion + " (git " + kGitRevision + ")";
}
// Set by the static program for the full program it hands over to: program_identity(), which the
// full program checks against its own (a full program of another build is an error).
inline constexpr const char* kHandoverVariable = "SDRE_HANDED_OVER_BY";

// First thing in main. The static program keeps the command line for need_plugins(); the full
// program checks a handover's identity, and throws PluginError if it is another build's.
void start_program(int argc, char** argv);

// After a command that succeeded, its output written and closed. The static program flushes the
// standard streams and ends the process there, without running the destructors and exit handlers
// (the command line, the runs' memory, the C++ and Fortran run-times' clean-up): 0.4 ms of a 6.8 ms
// `sdre run` here (benchmarks/README.md, tenth session), and nothing they do outlives the process.
// The full program returns, so that the sanitizers' leak check (at exit) still sees everything.
void end_program_after_success();

// `needed_for` in words ("the ipopt-lmi backend of controller LMI"). In the static program:
// does not return, or throws PluginError naming every place sdre-full was looked for. In the
// full program: does nothing.
void need_plugins(const std::string& needed_for);

}  // namespace sdre::cli
