#pragma once
// OdeIntegrator: CVODE (SUNDIALS 6.4) behind a small interface that knows vectors and callbacks.
//
// Built for sampled-data simulation: a controller computes u_k at t_k and holds it until t_{k+1}
// (zero-order hold), so the right-hand side jumps at every sample. advance(t_k, t_{k+1}, x)
// therefore restarts CVODE at t_k (CVodeReInit: no history is carried across the jump) and stops
// exactly at t_{k+1} (CVodeSetStopTime, armed again every interval because it disarms itself).
// Kinks inside an interval (a tendon going slack at l = 0, a tension curve switching to its
// linear continuation) are given as switching functions g_i(t, x): CVODE's root finding locates
// each zero crossing, the integration stops there and restarts from the root (again a ReInit,
// since f is not smooth across it), so the step-size controller never has to fight the kink.
//
// Model/workspace split: the object owns one sundials::Context (one per object, so objects used
// in different threads share nothing), the CVODE memory, N_Vector, dense SUNMatrix and dense
// linear solver, all created once for the state size. advance() allocates nothing on success.
//
// No exception ever crosses the C boundary: an exception thrown by a callback is caught in the
// trampoline, CVODE is told the failure is unrecoverable (-1), and advance() returns a failure
// status carrying the callback's message and the std::exception_ptr (the wrapper never rethrows;
// call std::rethrow_exception(result.exception) to do so). CVODE's own error printing is
// silenced; its last message is kept for the status text.
#include <Eigen/Core>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>

namespace sdre {

enum class OdeMethod {
  kBdf,    // backward differentiation formulas, orders 1..5: stiff problems (tendons, contacts)
  kAdams,  // Adams-Moulton, orders 1..12: smooth non-stiff problems
};

std::string to_string(OdeMethod method);
// Throws std::invalid_argument naming the accepted spellings ("bdf", "adams").
OdeMethod ode_method_from_string(const std::string& name);

struct OdeIntegratorSettings {
  OdeMethod method = OdeMethod::kBdf;  // linear multistep family
  double rtol = 1e-8;                  // relative tolerance on the local error, 0 < rtol < 1
  double atol = 1e-10;  // absolute tolerance (scalar, state units), > 0 so x = 0 is allowed
  std::int64_t max_steps = 20000;  // max internal steps per advance() interval (all segments)
  int max_order = 0;               // max method order; 0 = the method's maximum (BDF 5, Adams 12)
  double initial_step = 0.0;       // first step after each restart; 0 = CVODE's estimate
  double max_step = 0.0;           // largest step; 0 = unbounded
  bool analytic_jacobian = false;  // use OdeFunctions::jacobian; false = CVODE's difference
                                   // quotients of the rhs
  int max_events_per_interval = 1000;  // root restarts per interval before failing (chattering)
  // A NaN/Inf in the rhs (or Jacobian) output is first reported to CVODE as a recoverable error,
  // up to this many times per interval: it retries with a smaller step (a too-long trial step
  // may have left the model's domain). The next one is unrecoverable, so a model that stays
  // non-finite fails at once with its reason instead of creeping up to the bad point until
  // max_steps. 0 = fail at the first non-finite value.
  int nonfinite_retries = 10;
};

// The problem, as callbacks over Eigen views of CVODE's own storage (no copies).
struct OdeFunctions {
  using ConstVector = Eigen::Ref<const Eigen::VectorXd>;
  using Vector = Eigen::Ref<Eigen::VectorXd>;
  using Matrix = Eigen::Ref<Eigen::MatrixXd>;
  // xdot = f(t, x). Required.
  std::function<void(double t, const ConstVector& x, Vector xdot)> rhs;
  // J = df/dx (n x n, column-major), every entry to be written; J arrives zeroed. Required when
  // settings.analytic_jacobian is set.
  std::function<void(double t, const ConstVector& x, Matrix jacobian)> jacobian;
  // g(t, x), switching_count values whose zero crossings are located and restarted from.
  int switching_count = 0;
  std::function<void(double t, const ConstVector& x, Vector g)> switching;
  // Optional: called at each root before the restart, with crossed(i) = +1 / -1 when g_i
  // crossed upwards / downwards (0: not this one). It may change the user's own mode variables
  // (the restart picks them up) but not x.
  std::function<void(double t, const ConstVector& x,
                     const Eigen::Ref<const Eigen::VectorXi>& crossed)>
      on_event;
};

enum class OdeStatus {
  kSuccess,          // t1 reached
  kSolverFailure,    // CVODE returned a negative flag (see flag, flag_name, message)
  kCallbackFailure,  // a callback threw or produced a non-finite value
  kTooManyEvents,    // more than max_events_per_interval root restarts in one interval
};

std::string to_string(OdeStatus status);

struct OdeAdvanceResult {
  OdeStatus status = OdeStatus::kSuccess;
  int flag = 0;                  // last CVODE return flag (>= 0 unless it failed)
  std::string flag_name;         // CVodeGetReturnFlagName(flag); empty on success
  double t_reached = 0.0;        // time of the state left in x (t1 on success)
  int events = 0;                // root restarts in this interval
  std::string message;           // what went wrong, in words; empty on success
  std::exception_ptr exception;  // the callback's exception, if one threw
  bool ok() const { return status == OdeStatus::kSuccess; }
};

// Totals over every interval since construction (CVODE's own counters restart at each ReInit).
struct OdeStatistics {
  std::int64_t intervals = 0;         // advance() calls
  std::int64_t failed_intervals = 0;  // advance() calls that did not reach t1
  std::int64_t restarts = 0;          // CVodeReInit calls (one per interval plus one per event)
  std::int64_t steps = 0;             // accepted internal steps
  std::int64_t rhs_evaluations = 0;   // rhs calls by the integrator itself
  std::int64_t rhs_evaluations_jacobian = 0;  // rhs calls for difference-quotient Jacobians
  std::int64_t jacobian_evaluations = 0;      // Jacobians formed (analytic or by differences)
  std::int64_t linear_solver_setups = 0;      // LU factorisations of I - gamma J
  std::int64_t error_test_failures = 0;
  std::int64_t nonlinear_convergence_failures = 0;
  std::int64_t root_events = 0;            // zero crossings restarted from
  std::int64_t switching_evaluations = 0;  // g calls
};

class OdeIntegrator {
 public:
  // Throws std::invalid_argument naming the offending argument or setting: state_size < 1, no
  // rhs, rtol not in (0, 1), atol <= 0, negative max_order or above the method's maximum,
  // max_steps < 1, negative initial_step or max_step, analytic_jacobian without a jacobian,
  // switching_count < 0 or > 0 without switching, max_events_per_interval < 0,
  // nonfinite_retries < 0.
  OdeIntegrator(int state_size, OdeFunctions functions, OdeIntegratorSettings settings = {});
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;
  OdeIntegrator(OdeIntegrator&&) noexcept;
  OdeIntegrator& operator=(OdeIntegrator&&) noexcept;

  // Integrates from t0 to t1 starting at x (CVODE restarted at t0) and leaves the state reached
  // in x: x(t1) on success, on failure the state at result.t_reached. Throws
  // std::invalid_argument for x of the wrong size, non-finite t0/t1/x, or t1 <= t0; every
  // numerical outcome is a status.
  OdeAdvanceResult advance(double t0, double t1, Eigen::Ref<Eigen::VectorXd> x);

  int state_size() const;
  const OdeIntegratorSettings& settings() const;
  const OdeStatistics& statistics() const;
  void reset_statistics();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sdre
