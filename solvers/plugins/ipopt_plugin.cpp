// libsdre_ipopt.so (solvers/plugin.hpp): the one place sdre touches Ipopt. solve_with_ipopt() and
// its helpers of solvers/ipopt_nlp.hpp, behind the table of solvers/detail/plugin_api.hpp.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "sdre/version.hpp"
#include "solvers/detail/plugin_api.hpp"
#include "solvers/ipopt_nlp.hpp"

namespace sdre {
namespace {

// The process-wide lock of every Ipopt solve (MUMPS in Ipopt 3.11 is not thread-safe).
std::mutex g_ipopt_mutex;
std::atomic<long> g_solve_count{0};
thread_local bool t_inside_ipopt = false;

using Ipopt::Index;
using Ipopt::Number;

class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(SmoothNlp& nlp, IpoptOutcome& out)
      : nlp_(nlp), out_(out), n_(nlp.num_variables()), m_(nlp.num_constraints()) {
    nlp.jacobian_structure(jac_rows_, jac_cols_);
    if (nlp.has_hessian()) nlp.hessian_structure(hess_rows_, hess_cols_);
    if (jac_rows_.size() != jac_cols_.size() || hess_rows_.size() != hess_cols_.size())
      throw std::invalid_argument("solve_with_ipopt: sparsity rows and cols differ in length");
    for (std::size_t k = 0; k < jac_rows_.size(); ++k)
      if (jac_rows_[k] < 0 || jac_rows_[k] >= m_ || jac_cols_[k] < 0 || jac_cols_[k] >= n_)
        throw std::invalid_argument("solve_with_ipopt: Jacobian entry outside m x n");
    for (std::size_t k = 0; k < hess_rows_.size(); ++k)
      if (hess_cols_[k] < 0 || hess_rows_[k] < hess_cols_[k] || hess_rows_[k] >= n_)
        throw std::invalid_argument("solve_with_ipopt: Hessian entry outside the lower triangle");
  }

  bool failed() const { return !out_.callback_error.empty(); }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_h = static_cast<Index>(hess_rows_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded([&] {
      nlp_.bounds(Eigen::Map<Eigen::VectorXd>(x_l, n), Eigen::Map<Eigen::VectorXd>(x_u, n),
                  Eigen::Map<Eigen::VectorXd>(g_l, m), Eigen::Map<Eigen::VectorXd>(g_u, m));
    });
  }

  // Asked for multipliers only with warm_start_init_point, i.e. when has_multipliers().
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if ((init_z || init_lambda) && !has_multipliers_) return false;
    return guarded([&] {
      if (init_x) nlp_.starting_point(Eigen::Map<Eigen::VectorXd>(x, n));
      if (init_z)
        for (Index i = 0; i < n; ++i) z_l[i] = z_u[i] = 0.0;
      if (init_lambda) Eigen::Map<Eigen::VectorXd>(lambda, m) = lambda0_;
    });
  }

  // Asks the NLP for its starting multipliers once, before the solve.
  bool has_multipliers() {
    lambda0_.setZero(m_);
    bool given = false;
    const bool ok = guarded([&] { given = nlp_.starting_multipliers(lambda0_); });
    has_multipliers_ = ok && given;  // a throw is recorded and fails the solve
    return has_multipliers_;
  }

  bool eval_f(Index n, const Number* x, bool, Number& value) override {
    return guarded([&] { value = nlp_.objective(Eigen::Map<const Eigen::VectorXd>(x, n)); });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    return guarded([&] {
      nlp_.gradient(Eigen::Map<const Eigen::VectorXd>(x, n), Eigen::Map<Eigen::VectorXd>(grad, n));
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      nlp_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), Eigen::Map<Eigen::VectorXd>(g, m));
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = jac_rows_[k];
        cols[k] = jac_cols_[k];
      }
      return true;
    }
    return guarded([&] {
      nlp_.jacobian_values(Eigen::Map<const Eigen::VectorXd>(x, n),
                           Eigen::Map<Eigen::VectorXd>(values, nele));
    });
  }

  bool eval_h(Index n, const Number* x, bool, Number sigma, Index m, const Number* lambda, bool,
              Index nele, Index* rows, Index* cols, Number* values) override {
    if (!nlp_.has_hessian()) return false;
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = hess_rows_[k];
        cols[k] = hess_cols_[k];
      }
      return true;
    }
    return guarded([&] {
      nlp_.hessian_values(Eigen::Map<const Eigen::VectorXd>(x, n), sigma,
                          Eigen::Map<const Eigen::VectorXd>(lambda, m),
                          Eigen::Map<Eigen::VectorXd>(values, nele));
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !failed();  // a throwing callback stops the solve at the next iteration
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number*, const Number* lambda,
                         Number objective, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    if (x != nullptr) out_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    if (lambda != nullptr) out_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    out_.objective = objective;
  }

 private:
  template <class F>
  bool guarded(F&& f) noexcept {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      if (out_.callback_error.empty()) out_.callback_error = e.what();
    } catch (...) {
      if (out_.callback_error.empty()) out_.callback_error = "a non-standard exception";
    }
    return false;
  }

  SmoothNlp& nlp_;
  IpoptOutcome& out_;
  int n_ = 0, m_ = 0;
  bool has_multipliers_ = false;
  Eigen::VectorXd lambda0_;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
};

std::string status_words(int code) {
  switch (code) {
    case Ipopt::Solve_Succeeded:
      return "solved";
    case Ipopt::Solved_To_Acceptable_Level:
      return "solved to an acceptable level";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search direction became too small";
    case Ipopt::Diverging_Iterates:
      return "iterates diverging";
    case Ipopt::User_Requested_Stop:
      return "stopped by a callback";
    case Ipopt::Feasible_Point_Found:
      return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "maximum number of iterations exceeded";
    case Ipopt::Restoration_Failed:
      return "restoration phase failed";
    case Ipopt::Error_In_Step_Computation:
      return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "maximum CPU time exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "not enough degrees of freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "invalid problem definition";
    case Ipopt::Invalid_Option:
      return "invalid option";
    case Ipopt::Invalid_Number_Detected:
      return "invalid number (NaN or infinity) in a function evaluation";
    case Ipopt::Unrecoverable_Exception:
      return "unrecoverable exception inside Ipopt";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "non-Ipopt exception thrown";
    case Ipopt::Insufficient_Memory:
      return "insufficient memory";
    case Ipopt::Internal_Error:
      return "Ipopt internal error";
  }
  return "unknown Ipopt status " + std::to_string(code);
}

long solve_count() { return g_solve_count.load(); }

IpoptOutcome solve(SmoothNlp& nlp, const IpoptOptions& o) {
  IpoptOutcome out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.x = Eigen::VectorXd::Constant(nlp.num_variables(), nan);
  out.lambda = Eigen::VectorXd::Constant(nlp.num_constraints(), nan);
  out.objective = out.dual_infeasibility = out.constraint_violation = out.complementarity =
      out.kkt_error = nan;
  if (nlp.num_variables() < 1 || nlp.num_constraints() < 0)
    throw std::invalid_argument("solve_with_ipopt: need at least one variable");
  if (t_inside_ipopt) {
    out.status = "solve_with_ipopt called from inside an Ipopt callback (would deadlock)";
    out.callback_error = out.status;
    return out;
  }
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(nlp, out);

  std::lock_guard<std::mutex> lock(g_ipopt_mutex);
  t_inside_ipopt = true;
  ++g_solve_count;
  try {
    // No console journal: nothing is printed, whatever print_level says.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
    Ipopt::OptionsList& opts = *app->Options();
    opts.SetIntegerValue("print_level", 0);
    opts.SetStringValue("sb", "yes");
    opts.SetStringValue("linear_solver", "mumps");
    opts.SetNumericValue("tol", o.tol);
    opts.SetNumericValue("acceptable_tol", o.acceptable_tol);
    opts.SetNumericValue("constr_viol_tol", o.constr_viol_tol);
    opts.SetNumericValue("dual_inf_tol", o.dual_inf_tol);
    opts.SetIntegerValue("max_iter", o.max_iterations);
    if (!nlp.has_hessian()) opts.SetStringValue("hessian_approximation", "limited-memory");
    if (adapter->has_multipliers()) opts.SetStringValue("warm_start_init_point", "yes");
    bool options_ok = true;
    for (const auto& [k, v] : o.string_options) options_ok &= opts.SetStringValue(k, v);
    for (const auto& [k, v] : o.numeric_options) options_ok &= opts.SetNumericValue(k, v);
    for (const auto& [k, v] : o.integer_options) options_ok &= opts.SetIntegerValue(k, v);
    Ipopt::ApplicationReturnStatus st = Ipopt::Invalid_Option;
    // Initialize("") reads no ipopt.opt from the working directory.
    if (options_ok) st = app->Initialize("");
    if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(adapter);
    out.status_code = static_cast<int>(st);
    if (Ipopt::IsValid(app->Statistics())) {
      out.iterations = app->Statistics()->IterationCount();
      double kkt = nan;
      app->Statistics()->Infeasibilities(out.dual_infeasibility, out.constraint_violation,
                                         out.complementarity, kkt);
      out.kkt_error = kkt;
    }
  } catch (const std::exception& e) {
    out.status_code = Ipopt::NonIpopt_Exception_Thrown;
    if (out.callback_error.empty()) out.callback_error = e.what();
  } catch (...) {
    out.status_code = Ipopt::Unrecoverable_Exception;
  }
  t_inside_ipopt = false;
  out.status = status_words(out.status_code);
  if (!out.callback_error.empty()) out.status += " (a callback threw: " + out.callback_error + ")";
  out.success =
      out.callback_error.empty() && (out.status_code == Ipopt::Solve_Succeeded ||
                                     out.status_code == Ipopt::Solved_To_Acceptable_Level);
  return out;
}

const detail::IpoptPlugin kTable{
    {detail::kPluginAbi, kVersion, kGitRevision}, &solve, &status_words, &solve_count};

}  // namespace
}  // namespace sdre

extern "C" __attribute__((visibility("default"))) const void* sdre_ipopt_plugin() {
  return &sdre::kTable;
}
