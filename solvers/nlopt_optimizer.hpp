#pragma once
// NloptOptimizer: NLopt 2.7.1 behind a small interface that knows vectors and callbacks. NLopt
// itself is in the plugin libsdre_nlopt.so (solvers/plugins/nlopt_plugin.cpp, the only file that
// includes nlopt.hpp), opened on first use (solvers/plugin.hpp): nlopt_check_algorithm,
// nlopt_derivative_free_algorithms and nlopt_minimize throw sdre::PluginError when it cannot be.
//
// A problem is a box lower ≤ x ≤ upper, a derivative-free objective f(x) and m inequality
// constraints c(x) ≤ 0 computed together by one callback (one expensive simulation gives both).
// The algorithm is chosen by NLopt's name without the "NLOPT_" prefix ("GN_DIRECT_L",
// "GN_CRS2_LM", "GN_ISRES", "LN_SBPLX", "LN_COBYLA", "LN_BOBYQA", "AUGLAG" with a local
// algorithm, ...). Gradient-based algorithms (xD_*) are rejected: the callback has no gradient.
// Constraints are passed to NLopt only for the algorithms that honour them (COBYLA, ISRES,
// AUGLAG); asking for constraints with any other algorithm is an error, so a caller that wants a
// penalty there must build it into f itself and say so.
//
// NLopt calls the callback serially. When it asks for the constraints at the point whose
// objective it has just asked for (COBYLA, ISRES and AUGLAG do), the cached values are returned:
// one callback call per point.
//
// Reproducibility: the stochastic algorithms draw from NLopt's Mersenne twister, which Debian's
// NLopt 2.7.1 keeps in thread-local storage; `seed` is set with nlopt::srand on the calling
// thread before every run, so runs on different threads with their own seeds do not interfere.
//
// Failure handling: nothing is thrown through NLopt. An exception from the callback is kept as
// a std::exception_ptr (NLopt itself would only report a bare "nlopt failure"), the run is
// stopped, and minimize() rethrows the original exception. A stop request (`stop` set, e.g. by
// SIGINT) ends the run with status "forced_stop". NLopt's roundoff_limited and forced_stop
// outcomes are statuses, not errors: the best point seen is returned in every case.
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace sdre {

struct NloptSettings {
  std::string algorithm = "LN_SBPLX";  // NLopt's name without "NLOPT_"
  std::string local_algorithm;         // AUGLAG / AUGLAG_EQ / G_MLSL*: the subsidiary (required)
  int max_evaluations = 100;           // callback calls, > 0
  double xtol_rel = 1e-4;              // relative step tolerance; 0 = off
  double ftol_rel = 0.0;               // relative objective tolerance; 0 = off
  double ftol_abs = 0.0;               // absolute objective tolerance; 0 = off
  double constraint_tolerance = 0.0;   // NLopt's tol on c(x) ≤ 0 for the constrained algorithms
  int population = 0;                  // CRS2 / ISRES / ESCH population; 0 = NLopt's default
  Eigen::VectorXd initial_step;  // local algorithms' first step per coordinate; empty = NLopt's
  unsigned long seed = 0;        // nlopt::srand before the run
};

struct NloptProblem {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  int constraints = 0;  // m: c has this size, feasible where every c_i ≤ 0
  // f(x), writing c(x) into `c` (size m). Called serially, on the thread of minimize().
  std::function<double(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> c)> evaluate;
};

struct NloptResult {
  // The best point the callback saw: the lowest f among the points with every c_i ≤ 0, or, if
  // there is none, the point of least max_i c_i (ties: the earlier). NLopt's own final x is not
  // used: after a forced stop it is unspecified.
  Eigen::VectorXd x;
  double f = 0.0;               // f(x)
  double max_constraint = 0.0;  // max_i c_i(x) (0 without constraints)
  std::string status;           // NLopt's result in words: "xtol_reached", "maxeval_reached", ...
  bool stopped = false;         // ended by the stop request
  int evaluations = 0;          // callback calls
};

// True where NLopt honours inequality constraints (COBYLA, ISRES, AUGLAG, ORIG_DIRECT).
bool nlopt_supports_constraints(const std::string& algorithm);
// True for the global algorithms (the names starting "GN_" / "G_"): they need finite bounds.
bool nlopt_is_global(const std::string& algorithm);
// True where the algorithm draws random numbers (CRS2, ISRES, ESCH, MLSL, DIRECT_L_RAND, ...).
bool nlopt_is_stochastic(const std::string& algorithm);
// Throws std::invalid_argument for a name NLopt does not know or one needing gradients; the
// message lists the derivative-free names.
void nlopt_check_algorithm(const std::string& name);
std::vector<std::string> nlopt_derivative_free_algorithms();

// Minimises from x0 (clamped into the box). Throws std::invalid_argument for a malformed problem
// or settings (naming the field); rethrows an exception raised by the callback.
NloptResult nlopt_minimize(const NloptProblem& problem, const NloptSettings& settings,
                           const Eigen::VectorXd& x0, const std::atomic<bool>* stop = nullptr);

}  // namespace sdre
