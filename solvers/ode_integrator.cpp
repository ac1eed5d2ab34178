#include "solvers/ode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <sundials/sundials_context.hpp>
#include <utility>

namespace sdre {

std::string to_string(OdeMethod method) {
  switch (method) {
    case OdeMethod::kBdf:
      return "bdf";
    case OdeMethod::kAdams:
      return "adams";
  }
  return "unknown";
}

OdeMethod ode_method_from_string(const std::string& name) {
  if (name == "bdf") return OdeMethod::kBdf;
  if (name == "adams") return OdeMethod::kAdams;
  throw std::invalid_argument("unknown ODE method '" + name + "': expected 'bdf' or 'adams'");
}

std::string to_string(OdeStatus status) {
  switch (status) {
    case OdeStatus::kSuccess:
      return "success";
    case OdeStatus::kSolverFailure:
      return "solver failure";
    case OdeStatus::kCallbackFailure:
      return "callback failure";
    case OdeStatus::kTooManyEvents:
      return "too many events";
  }
  return "unknown";
}

namespace {

constexpr int kBdfMaxOrder = 5;
constexpr int kAdamsMaxOrder = 12;
constexpr int kUnrecoverable = -1;
constexpr int kRecoverable = 1;

std::string flag_name(int flag) {
  // CVodeGetReturnFlagName returns malloc'd memory.
  const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  return name != nullptr ? std::string(name.get()) : std::string("unknown flag");
}

void check_setup(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("OdeIntegrator: ") + call + " failed with " +
                             flag_name(flag));
  }
}

void validate(int state_size, const OdeFunctions& f, const OdeIntegratorSettings& s) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("OdeIntegrator: " + what);
  };
  if (state_size < 1) fail("state_size must be >= 1, got " + std::to_string(state_size));
  if (!f.rhs) fail("functions.rhs is required");
  if (!(s.rtol > 0.0 && s.rtol < 1.0)) {
    fail("settings.rtol must be in (0, 1), got " + std::to_string(s.rtol));
  }
  if (!(s.atol > 0.0 && std::isfinite(s.atol))) {
    fail("settings.atol must be finite and > 0, got " + std::to_string(s.atol));
  }
  const int max_order = s.method == OdeMethod::kBdf ? kBdfMaxOrder : kAdamsMaxOrder;
  if (s.max_order < 0 || s.max_order > max_order) {
    fail("settings.max_order must be in [0, " + std::to_string(max_order) + "] for " +
         to_string(s.method) + ", got " + std::to_string(s.max_order));
  }
  if (s.max_steps < 1) fail("settings.max_steps must be >= 1, got " + std::to_string(s.max_steps));
  if (!(s.initial_step >= 0.0 && std::isfinite(s.initial_step))) {
    fail("settings.initial_step must be finite and >= 0, got " + std::to_string(s.initial_step));
  }
  if (!(s.max_step >= 0.0 && std::isfinite(s.max_step))) {
    fail("settings.max_step must be finite and >= 0, got " + std::to_string(s.max_step));
  }
  if (s.analytic_jacobian && !f.jacobian) {
    fail("settings.analytic_jacobian is set but functions.jacobian is empty");
  }
  if (f.switching_count < 0) {
    fail("functions.switching_count must be >= 0, got " + std::to_string(f.switching_count));
  }
  if (f.switching_count > 0 && !f.switching) {
    fail("functions.switching_count is " + std::to_string(f.switching_count) +
         " but functions.switching is empty");
  }
  if (s.nonfinite_retries < 0) {
    fail("settings.nonfinite_retries must be >= 0, got " + std::to_string(s.nonfinite_retries));
  }
  if (s.max_events_per_interval < 0) {
    fail("settings.max_events_per_interval must be >= 0, got " +
         std::to_string(s.max_events_per_interval));
  }
}

bool is_callback_flag(int flag) {
  return flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR || flag == CV_REPTD_RHSFUNC_ERR ||
         flag == CV_UNREC_RHSFUNC_ERR || flag == CV_RTFUNC_FAIL || flag == CV_LSETUP_FAIL ||
         flag == CV_CONV_FAILURE;
}

}  // namespace

struct OdeIntegrator::Impl {
  Impl(int n, OdeFunctions f, OdeIntegratorSettings s)
      : n(n), functions(std::move(f)), settings(s), crossed(functions.switching_count) {}
  Impl(const Impl&) = delete;  // owns the CVODE memory
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (scratch != nullptr) N_VDestroy(scratch);
    if (y != nullptr) N_VDestroy(y);
  }

  // Records a failure inside a callback (called from within a catch block or for a non-finite
  // value). Only the first one of an advance() is kept: it is the cause, later ones follow.
  void record_callback_failure(const char* which, double t, const std::string& what) noexcept {
    try {
      if (callback_failed) return;
      callback_failed = true;
      std::ostringstream msg;
      msg.precision(17);
      msg << which << " at t = " << t << ": " << what;
      callback_message = msg.str();
    } catch (...) {
      callback_failed = true;
    }
  }
  int caught(const char* which, double t) noexcept {
    if (!exception) exception = std::current_exception();
    try {
      throw;
    } catch (const std::exception& e) {
      record_callback_failure(which, t, std::string("threw: ") + e.what());
    } catch (...) {
      record_callback_failure(which, t, "threw an exception not derived from std::exception");
    }
    return kUnrecoverable;
  }
  int nonfinite(const char* which, double t, const double* values, Eigen::Index size) noexcept {
    Eigen::Index first = 0;
    while (first + 1 < size && std::isfinite(values[first])) ++first;
    record_callback_failure(
        which, t,
        "non-finite value " + std::to_string(values[first]) + " in entry " + std::to_string(first));
    return kUnrecoverable;
  }
  // A non-finite rhs/Jacobian: recoverable if so configured (the message is kept for the status
  // in case CVODE gives up, but a later failure may still replace it).
  int nonfinite_output(const char* which, double t, const double* values, Eigen::Index size) {
    nonfinite(which, t, values, size);
    if (nonfinite_count++ >= settings.nonfinite_retries) return kUnrecoverable;
    callback_failed = false;  // CVODE may recover: keep the message, not the verdict
    return kRecoverable;
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::VectorXd> xdot(N_VGetArrayPointer(ydot), self->n);
      self->functions.rhs(t, x, xdot);
      if (!xdot.allFinite()) return self->nonfinite_output("rhs", t, xdot.data(), self->n);
      return 0;
    } catch (...) {
      return self->caught("rhs", t);
    }
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::MatrixXd> j(SUNDenseMatrix_Data(jac), self->n, self->n);
      j.setZero();
      self->functions.jacobian(t, x, j);
      if (!j.allFinite()) return self->nonfinite_output("jacobian", t, j.data(), j.size());
      return 0;
    } catch (...) {
      return self->caught("jacobian", t);
    }
  }

  static int switching(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::VectorXd> g(gout, self->functions.switching_count);
      self->functions.switching(t, x, g);
      if (!g.allFinite()) return self->nonfinite("switching function", t, g.data(), g.size());
      return 0;
    } catch (...) {
      return self->caught("switching function", t);
    }
  }

  // NOLINTNEXTLINE(readability-non-const-parameter): CVErrHandlerFn's signature has char* msg
  static void error_handler(int error_code, const char* module, const char* function, char* msg,
                            void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->cvode_code = error_code;
      self->cvode_message.assign(module != nullptr ? module : "");
      self->cvode_message.append("::").append(function != nullptr ? function : "");
      self->cvode_message.append(": ").append(msg != nullptr ? msg : "");
    } catch (...) {
    }
  }

  // Adds the counters of the CVODE segment just finished (before the next ReInit resets them)
  // and returns its number of steps.
  long accumulate_segment() {
    long nst = 0, nfe = 0, nsetups = 0, netf = 0, ncfn = 0, nje = 0, nfels = 0, nge = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinSolvSetups(mem, &nsetups);
    CVodeGetNumErrTestFails(mem, &netf);
    CVodeGetNumNonlinSolvConvFails(mem, &ncfn);
    CVodeGetNumJacEvals(mem, &nje);
    CVodeGetNumLinRhsEvals(mem, &nfels);
    if (functions.switching_count > 0) CVodeGetNumGEvals(mem, &nge);
    stats.steps += nst;
    stats.rhs_evaluations += nfe;
    stats.linear_solver_setups += nsetups;
    stats.error_test_failures += netf;
    stats.nonlinear_convergence_failures += ncfn;
    stats.jacobian_evaluations += nje;
    stats.rhs_evaluations_jacobian += nfels;
    stats.switching_evaluations += nge;
    return nst;
  }

  int n;
  OdeFunctions functions;
  OdeIntegratorSettings settings;
  sundials::Context context;  // declared before the SUNDIALS objects: destroyed after them
  N_Vector y = nullptr;
  N_Vector scratch = nullptr;  // rhs output of the rare explicit end step
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* mem = nullptr;
  Eigen::VectorXi crossed;  // CVodeGetRootInfo output
  OdeStatistics stats;
  // Per-advance failure record.
  bool callback_failed = false;
  int nonfinite_count = 0;
  std::string callback_message;
  std::exception_ptr exception;
  int cvode_code = 0;
  std::string cvode_message;
};

OdeIntegrator::OdeIntegrator(int state_size, OdeFunctions functions,
                             OdeIntegratorSettings settings) {
  validate(state_size, functions, settings);
  impl_ = std::make_unique<Impl>(state_size, std::move(functions), settings);
  Impl& m = *impl_;
  const OdeIntegratorSettings& s = m.settings;

  m.y = N_VNew_Serial(state_size, m.context);
  if (m.y == nullptr) throw std::runtime_error("OdeIntegrator: N_VNew_Serial failed");
  N_VConst(0.0, m.y);
  m.scratch = N_VClone(m.y);
  if (m.scratch == nullptr) throw std::runtime_error("OdeIntegrator: N_VClone failed");
  m.mem = CVodeCreate(s.method == OdeMethod::kBdf ? CV_BDF : CV_ADAMS, m.context);
  if (m.mem == nullptr) throw std::runtime_error("OdeIntegrator: CVodeCreate failed");
  check_setup(CVodeSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  check_setup(CVodeInit(m.mem, &Impl::rhs, 0.0, m.y), "CVodeInit");
  check_setup(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  check_setup(CVodeSStolerances(m.mem, s.rtol, s.atol), "CVodeSStolerances");

  m.matrix = SUNDenseMatrix(state_size, state_size, m.context);
  if (m.matrix == nullptr) throw std::runtime_error("OdeIntegrator: SUNDenseMatrix failed");
  m.linear_solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
  if (m.linear_solver == nullptr) throw std::runtime_error("OdeIntegrator: SUNLinSol_Dense failed");
  check_setup(CVodeSetLinearSolver(m.mem, m.linear_solver, m.matrix), "CVodeSetLinearSolver");
  if (s.analytic_jacobian) check_setup(CVodeSetJacFn(m.mem, &Impl::jacobian), "CVodeSetJacFn");

  check_setup(CVodeSetMaxNumSteps(m.mem, static_cast<long>(s.max_steps)), "CVodeSetMaxNumSteps");
  if (s.max_order > 0) check_setup(CVodeSetMaxOrd(m.mem, s.max_order), "CVodeSetMaxOrd");
  check_setup(CVodeSetInitStep(m.mem, s.initial_step), "CVodeSetInitStep");
  if (s.max_step > 0.0) check_setup(CVodeSetMaxStep(m.mem, s.max_step), "CVodeSetMaxStep");
  if (m.functions.switching_count > 0) {
    check_setup(CVodeRootInit(m.mem, m.functions.switching_count, &Impl::switching),
                "CVodeRootInit");
    // Restarting at a root leaves g = 0 at the new initial time; that is expected here.
    check_setup(CVodeSetNoInactiveRootWarn(m.mem), "CVodeSetNoInactiveRootWarn");
  }
}

OdeIntegrator::~OdeIntegrator() = default;
OdeIntegrator::OdeIntegrator(OdeIntegrator&&) noexcept = default;
OdeIntegrator& OdeIntegrator::operator=(OdeIntegrator&&) noexcept = default;

int OdeIntegrator::state_size() const { return impl_->n; }
const OdeIntegratorSettings& OdeIntegrator::settings() const { return impl_->settings; }
const OdeStatistics& OdeIntegrator::statistics() const { return impl_->stats; }
void OdeIntegrator::reset_statistics() { impl_->stats = OdeStatistics{}; }

OdeAdvanceResult OdeIntegrator::advance(double t0, double t1, Eigen::Ref<Eigen::VectorXd> x) {
  Impl& m = *impl_;
  if (x.size() != m.n) {
    throw std::invalid_argument("OdeIntegrator::advance: x has size " + std::to_string(x.size()) +
                                ", expected the state size " + std::to_string(m.n));
  }
  if (!std::isfinite(t0)) throw std::invalid_argument("OdeIntegrator::advance: t0 must be finite");
  if (!std::isfinite(t1)) throw std::invalid_argument("OdeIntegrator::advance: t1 must be finite");
  if (!(t1 > t0)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "OdeIntegrator::advance: t1 must be > t0, got t0 = " << t0 << ", t1 = " << t1;
    throw std::invalid_argument(msg.str());
  }
  if (!x.allFinite()) throw std::invalid_argument("OdeIntegrator::advance: x must be finite");

  m.callback_failed = false;
  m.nonfinite_count = 0;
  m.callback_message.clear();
  m.exception = nullptr;
  m.cvode_code = 0;
  m.cvode_message.clear();
  ++m.stats.intervals;

  Eigen::Map<Eigen::VectorXd> y(N_VGetArrayPointer(m.y), m.n);
  y = x;
  OdeAdvanceResult result;
  double t = t0;
  std::int64_t steps_left = m.settings.max_steps;

  auto fail = [&](OdeStatus status, int flag, std::string message) {
    result.status = status;
    result.flag = flag;
    result.flag_name = flag_name(flag);
    result.message = std::move(message);
    result.exception = m.exception;
    ++m.stats.failed_intervals;
  };

  while (true) {
    // CVODE refuses an interval shorter than ~2 ulp of t (CV_TOO_CLOSE), which is left after a
    // root found within roundoff of t1: cover it with one explicit Euler step (error ~ h^2).
    const double remaining = t1 - t;
    if (remaining <=
        4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t), std::abs(t1))) {
      if (remaining > 0.0) {
        double* ydata = N_VGetArrayPointer(m.y);
        const int flag = Impl::rhs(t, m.y, m.scratch, &m);
        ++m.stats.rhs_evaluations;
        if (flag == 0) {
          const double* fdata = N_VGetArrayPointer(m.scratch);
          for (int i = 0; i < m.n; ++i) ydata[i] += remaining * fdata[i];
        }
        if (flag != 0) {
          fail(OdeStatus::kCallbackFailure, CV_RHSFUNC_FAIL, m.callback_message);
          break;
        }
      }
      t = t1;
      break;
    }
    if (steps_left <= 0) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "max_steps = " << m.settings.max_steps << " internal steps used before t1 = " << t1
          << " (reached t = " << t << ")";
      fail(OdeStatus::kSolverFailure, CV_TOO_MUCH_WORK, msg.str());
      break;
    }

    // The RHS is not smooth across t (an input sample or a root): restart without history.
    int flag = CVodeReInit(m.mem, t, m.y);
    if (flag >= 0) flag = CVodeSetStopTime(m.mem, t1);
    if (flag >= 0) flag = CVodeSetMaxNumSteps(m.mem, static_cast<long>(steps_left));
    if (flag < 0) {
      fail(OdeStatus::kSolverFailure, flag, "CVODE restart failed: " + m.cvode_message);
      break;
    }
    ++m.stats.restarts;

    double tret = t;
    flag = CVode(m.mem, t1, m.y, &tret, CV_NORMAL);
    steps_left -= m.accumulate_segment();
    if (flag < 0) {
      t = tret;
      std::ostringstream msg;
      msg.precision(17);
      const bool from_callback = !m.callback_message.empty() && is_callback_flag(flag);
      if (from_callback) msg << m.callback_message << "; ";
      msg << "CVODE stopped at t = " << t << " (interval [" << t0 << ", " << t1 << "])";
      if (!m.cvode_message.empty()) msg << ": " << m.cvode_message;
      fail(from_callback ? OdeStatus::kCallbackFailure : OdeStatus::kSolverFailure, flag,
           msg.str());
      break;
    }
    if (flag == CV_ROOT_RETURN) {
      t = tret;
      ++result.events;
      ++m.stats.root_events;
      if (result.events > m.settings.max_events_per_interval) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "more than max_events_per_interval = " << m.settings.max_events_per_interval
            << " switching-function crossings in [" << t0 << ", " << t1 << "], last at t = " << t
            << " (chattering?)";
        fail(OdeStatus::kTooManyEvents, flag, msg.str());
        break;
      }
      if (m.functions.on_event) {
        CVodeGetRootInfo(m.mem, m.crossed.data());
        try {
          const Eigen::Map<const Eigen::VectorXd> xr(N_VGetArrayPointer(m.y), m.n);
          m.functions.on_event(t, xr, m.crossed);
        } catch (...) {
          m.caught("on_event", t);
          fail(OdeStatus::kCallbackFailure, CV_RTFUNC_FAIL, m.callback_message);
          break;
        }
      }
      continue;
    }
    t = t1;  // CV_SUCCESS or CV_TSTOP_RETURN: the stop time t1 was reached (tret == t1)
    result.flag = flag;
    break;
  }

  x = y;
  result.t_reached = t;
  return result;
}

}  // namespace sdre
