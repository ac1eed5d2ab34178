#include "solvers/nlopt_optimizer.hpp"

#include <algorithm>
#include <stdexcept>

#include "solvers/detail/plugin_api.hpp"
#include "solvers/plugin.hpp"

namespace sdre {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool needs_local(const std::string& name) {
  return starts_with(name, "AUGLAG") || starts_with(name, "G_MLSL");
}

// NLopt itself is in the plugin libsdre_nlopt.so (solvers/plugin.hpp), opened on first use.
const detail::NloptPlugin& plugin() {
  static const auto* table = static_cast<const detail::NloptPlugin*>(detail::load_plugin(
      detail::kNloptPluginFile, detail::kNloptPluginEntry, "sdre tune (NLopt)"));
  return *table;
}

}  // namespace

bool nlopt_supports_constraints(const std::string& a) {
  return a == "LN_COBYLA" || a == "GN_ISRES" || starts_with(a, "AUGLAG") ||
         starts_with(a, "GN_ORIG_DIRECT");
}

bool nlopt_is_global(const std::string& a) { return starts_with(a, "GN_") || starts_with(a, "G_"); }

bool nlopt_is_stochastic(const std::string& a) {
  return a == "GN_CRS2_LM" || a == "GN_ISRES" || a == "GN_ESCH" || starts_with(a, "G_MLSL") ||
         starts_with(a, "GN_MLSL") || a == "GN_DIRECT_L_RAND" || a == "GN_DIRECT_L_RAND_NOSCAL" ||
         a == "GD_STOGO_RAND";
}

std::vector<std::string> nlopt_derivative_free_algorithms() {
  return plugin().derivative_free_algorithms();
}

void nlopt_check_algorithm(const std::string& name) {
  const std::vector<std::string> known = nlopt_derivative_free_algorithms();
  if (std::find(known.begin(), known.end(), name) != known.end()) return;
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  const bool gradient = plugin().is_algorithm(name);
  throw std::invalid_argument(
      "NLopt algorithm '" + name +
      "': " + (gradient ? "needs gradients, which this objective does not have" : "unknown") +
      "; the derivative-free ones are " + list);
}

NloptResult nlopt_minimize(const NloptProblem& problem, const NloptSettings& settings,
                           const Eigen::VectorXd& x0, const std::atomic<bool>* stop) {
  nlopt_check_algorithm(settings.algorithm);
  const Eigen::Index n = problem.lower.size();
  if (n == 0 || problem.upper.size() != n || x0.size() != n) {
    throw std::invalid_argument("nlopt_minimize: lower, upper and x0 must have the same size > 0");
  }
  if (!(problem.lower.array() < problem.upper.array()).all() || !problem.lower.allFinite() ||
      !problem.upper.allFinite()) {
    throw std::invalid_argument("nlopt_minimize: finite bounds with lower < upper required");
  }
  if (!problem.evaluate) throw std::invalid_argument("nlopt_minimize: no evaluate callback");
  if (settings.max_evaluations <= 0) {
    throw std::invalid_argument("nlopt_minimize: max_evaluations must be > 0");
  }
  if (problem.constraints < 0) throw std::invalid_argument("nlopt_minimize: constraints < 0");
  if (problem.constraints > 0 && !nlopt_supports_constraints(settings.algorithm)) {
    throw std::invalid_argument("NLopt algorithm '" + settings.algorithm +
                                "' does not handle inequality constraints; use LN_COBYLA, "
                                "GN_ISRES or AUGLAG, or put a penalty into the objective");
  }
  const bool local = needs_local(settings.algorithm);
  if (local) {
    if (settings.local_algorithm.empty()) {
      throw std::invalid_argument("NLopt algorithm '" + settings.algorithm +
                                  "' needs a local_algorithm (e.g. LN_SBPLX)");
    }
    nlopt_check_algorithm(settings.local_algorithm);
    if (nlopt_is_global(settings.local_algorithm)) {
      throw std::invalid_argument("local_algorithm '" + settings.local_algorithm +
                                  "' is a global algorithm; give a local one (LN_*)");
    }
  }
  if (settings.initial_step.size() != 0 && settings.initial_step.size() != n) {
    throw std::invalid_argument("nlopt_minimize: initial_step must be empty or have size " +
                                std::to_string(n));
  }

  return plugin().minimize(problem, settings, x0, stop, local);
}

}  // namespace sdre
