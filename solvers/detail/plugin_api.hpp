#pragma once
// The tables of functions the plugins export (solvers/plugin.hpp). Both sides are compiled from
// these headers in the same build; load_plugin() refuses a table whose identity differs from the
// program's (kPluginAbi, sdre::kVersion, sdre::kGitRevision), so the C++ types may cross.
#include <Eigen/Core>
#include <atomic>
#include <string>
#include <vector>

#include "solvers/ipopt_nlp.hpp"
#include "solvers/nlopt_optimizer.hpp"

namespace sdre::detail {

// Raised whenever a table below changes.
inline constexpr int kPluginAbi = 1;

struct PluginIdentity {
  int abi = 0;
  const char* sdre_version = "";
  const char* git_revision = "";
};

// libsdre_ipopt.so, entry point sdre_ipopt_plugin: solve_with_ipopt() and its helpers.
struct IpoptPlugin {
  PluginIdentity identity;
  IpoptOutcome (*solve)(SmoothNlp& nlp, const IpoptOptions& options) = nullptr;
  std::string (*status_words)(int status_code) = nullptr;
  long (*solve_count)() = nullptr;
};

// libsdre_nlopt.so, entry point sdre_nlopt_plugin. `minimize` gets an already validated problem
// (nlopt_minimize() checks it): `with_local` says whether settings.local_algorithm is to be set.
struct NloptPlugin {
  PluginIdentity identity;
  std::vector<std::string> (*derivative_free_algorithms)() = nullptr;
  bool (*is_algorithm)(const std::string& name) = nullptr;  // any name NLopt knows
  NloptResult (*minimize)(const NloptProblem& problem, const NloptSettings& settings,
                          const Eigen::VectorXd& x0, const std::atomic<bool>* stop,
                          bool with_local) = nullptr;
};

inline constexpr const char* kIpoptPluginFile = "libsdre_ipopt.so";
inline constexpr const char* kIpoptPluginEntry = "sdre_ipopt_plugin";
inline constexpr const char* kNloptPluginFile = "libsdre_nlopt.so";
inline constexpr const char* kNloptPluginEntry = "sdre_nlopt_plugin";

}  // namespace sdre::detail
