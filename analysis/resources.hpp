#pragma once
// Where sdre finds the files it ships besides the libraries: the plotting scripts the reports run
// and the data and example experiments. Names are relative to one tree, laid out as an install
// puts it under PREFIX/share/sdre:
//
//   plots/run_report.py, plots/report_common.py, ...   (analysis/plots/ in the source tree)
//   data/arms/*.yaml, data/benchmarks/*.json            (data/ in the source tree)
//   experiments/nakayama2015/*.yaml                     (experiments/nakayama2015/ likewise)
//
// A name is looked up, in this order:
//   1. $SDRE_SHARE_DIR when it is set and not empty. It is then the only place looked: a wrong
//      setting is an error, never silently replaced by another copy.
//   2. EXE/../share/sdre, EXE the folder of the running executable: an installed `sdre` (or a
//      program installed next to it) finds its own prefix, wherever the install was moved.
//   3. The configured install location (CMAKE_INSTALL_PREFIX/share/sdre when the library was
//      configured), only if its `revision` file names this build's version and git revision, so
//      that an older install never shadows a newer build tree.
//   4. The source tree the library was built from, if it still exists.
// When none has the file the error lists every place tried and how to fix it.
#include <string>

namespace sdre {

struct ResourceLookup {
  std::string path;   // the file found; empty if none
  std::string error;  // why nothing was found: each place tried, and the fix; empty if found
  explicit operator bool() const { return !path.empty(); }
};

// The environment variable of rule 1.
inline constexpr const char* kShareDirVariable = "SDRE_SHARE_DIR";

// Looks name (e.g. "plots/run_report.py") up by the rules above. Never throws on a missing file.
ResourceLookup locate_resource(const std::string& name);

// locate_resource(name).path; throws std::runtime_error with the lookup's error when not found.
std::string find_resource(const std::string& name);

}  // namespace sdre
