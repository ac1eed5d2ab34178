#pragma once
// sdre's interface to Ipopt (3.11.9, MUMPS only): a small dense-callback NLP interface and
// solve_with_ipopt(), used by the ipopt-lmi Riccati backend, the LMI margin and the box search.
// Ipopt itself is touched in one place, the plugin libsdre_ipopt.so (solvers/plugins/
// ipopt_plugin.cpp), opened on the first call of a function below (solvers/plugin.hpp); each of
// them throws sdre::PluginError when the plugin cannot be loaded.
//
//     minimise f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u   (bounds of +-1e19 mean none)
//
// Thread safety: Ipopt 3.11's MUMPS (the sequential libmumps-seq, with Fortran module state) is
// not thread-safe and 3.11 has no guard of its own. solve_with_ipopt() therefore serialises every
// Ipopt solve of the process through one mutex (plugins/ipopt_plugin.cpp): callers on several
// threads are safe and get the same results as sequential solves, but never run two Ipopt solves at
// once. The callbacks of an SmoothNlp run on the calling thread, inside that lock: they must not
// call solve_with_ipopt() themselves (that would deadlock; it is detected and reported as a
// failure).
//
// Exceptions: a callback that throws never crosses Ipopt's C++ boundary. The adapter catches it,
// records its message in IpoptOutcome::callback_error, returns false to Ipopt and asks Ipopt to
// stop at the next iteration; the outcome then has success == false.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace sdre {

// A smooth NLP with exact first derivatives and, optionally, the exact Hessian of the
// Lagrangian sigma f + sum_i lambda_i g_i (otherwise Ipopt's limited-memory BFGS is used).
// Sparse structures are (row, col) pairs, 0-based; the Hessian lists its lower triangle only.
class SmoothNlp {
 public:
  virtual ~SmoothNlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(Eigen::Ref<Eigen::VectorXd> x_lower, Eigen::Ref<Eigen::VectorXd> x_upper,
                      Eigen::Ref<Eigen::VectorXd> g_lower,
                      Eigen::Ref<Eigen::VectorXd> g_upper) const = 0;
  virtual void starting_point(Eigen::Ref<Eigen::VectorXd> x) const = 0;
  virtual double objective(const Eigen::Ref<const Eigen::VectorXd>& x) = 0;
  virtual void gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Ref<Eigen::VectorXd> grad) = 0;
  virtual void constraints(const Eigen::Ref<const Eigen::VectorXd>& x,
                           Eigen::Ref<Eigen::VectorXd> g) = 0;
  virtual void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const = 0;
  // Values in the order of jacobian_structure().
  virtual void jacobian_values(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> values) = 0;
  virtual bool has_hessian() const { return false; }
  // Optionally, a start for the constraint multipliers lambda (num_constraints() of them): if this
  // returns true, Ipopt starts from (x0, lambda0) with warm_start_init_point (bound multipliers 0:
  // the NLP must then have no finite bounds). The default: none, Ipopt estimates lambda itself.
  virtual bool starting_multipliers(Eigen::Ref<Eigen::VectorXd> /*lambda*/) { return false; }
  virtual void hessian_structure(std::vector<int>& /*rows*/, std::vector<int>& /*cols*/) const {}
  virtual void hessian_values(const Eigen::Ref<const Eigen::VectorXd>& /*x*/, double /*sigma*/,
                              const Eigen::Ref<const Eigen::VectorXd>& /*lambda*/,
                              Eigen::Ref<Eigen::VectorXd> /*values*/) {}
};

struct IpoptOptions {
  double tol = 1e-10;              // Ipopt "tol": scaled NLP error at convergence
  double acceptable_tol = 1e-8;    // "acceptable_tol" (after acceptable_iter such iterations)
  double constr_viol_tol = 1e-10;  // "constr_viol_tol": unscaled max |constraint violation|
  double dual_inf_tol = 1e-8;      // "dual_inf_tol": unscaled max dual infeasibility
  int max_iterations = 500;        // "max_iter"
  // Further options by name, e.g. {"mu_strategy", "adaptive"}; numbers as decimal text.
  std::vector<std::pair<std::string, std::string>> string_options;
  std::vector<std::pair<std::string, double>> numeric_options;
  std::vector<std::pair<std::string, int>> integer_options;
};

struct IpoptOutcome {
  // Ipopt's ApplicationReturnStatus (0 solved, 1 solved to acceptable level, < 0 failures).
  int status_code = -199;
  std::string status;  // in words, e.g. "solved", "maximum number of iterations exceeded"
  // status_code is 0 or 1 and no callback threw.
  bool success = false;
  int iterations = 0;
  Eigen::VectorXd x;       // final iterate (NaN when Ipopt returned none)
  Eigen::VectorXd lambda;  // constraint multipliers at x
  double objective = 0.0;  // f(x)
  // Unscaled, from Ipopt's statistics at the final iterate: max-norm dual infeasibility, max
  // constraint violation, complementarity, and the overall KKT error (their maximum).
  double dual_infeasibility = 0.0;
  double constraint_violation = 0.0;
  double complementarity = 0.0;
  double kkt_error = 0.0;
  std::string callback_error;  // what the first throwing callback said; empty if none threw
};

// Loads the Ipopt plugin now, so that a command that will need it fails before it starts work.
void require_ipopt();

// Solves nlp with Ipopt (linear_solver mumps, print_level 0, sb yes), serialised process-wide.
// Never throws for a numerical outcome; throws std::invalid_argument for inconsistent sizes.
IpoptOutcome solve_with_ipopt(SmoothNlp& nlp, const IpoptOptions& options = {});

// Ipopt's ApplicationReturnStatus code in words.
std::string ipopt_status_words(int status_code);

// Number of Ipopt solves started in this process (for tests of the serialisation).
long ipopt_solve_count();

}  // namespace sdre
