#include "solvers/riccati_solver.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "solvers/riccati_backends.hpp"

namespace sdre {
namespace {

double norm1(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  double best = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j) best = std::max(best, m.col(j).cwiseAbs().sum());
  return best;
}

double asymmetry1(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  double best = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    double c = 0.0;
    for (Eigen::Index i = 0; i < m.rows(); ++i) c += std::abs(m(i, j) - m(j, i));
    best = std::max(best, c);
  }
  return best;
}

std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

struct RegistryEntry {
  const char* name;
  std::unique_ptr<RiccatiSolver> (*make)(const RiccatiSettings&);
};

constexpr RegistryEntry kRegistry[] = {
    {"schur", &detail::make_schur_riccati_solver},
    {"newton-kleinman", &detail::make_newton_kleinman_riccati_solver},
    {"ipopt-lmi", &detail::make_ipopt_lmi_riccati_solver},
};

}  // namespace

std::string to_string(RiccatiStatus status) {
  switch (status) {
    case RiccatiStatus::kSuccess:
      return "solved";
    case RiccatiStatus::kInputNotFinite:
      return "input not finite (NaN or infinity in A, B, Q, R or the warm start)";
    case RiccatiStatus::kShapesInconsistent:
      return "shapes inconsistent (need A n x n, B n x m, Q n x n, R m x m)";
    case RiccatiStatus::kQNotSymmetricPsd:
      return "Q is not symmetric positive semidefinite";
    case RiccatiStatus::kRNotSymmetricPd:
      return "R is not symmetric positive definite";
    case RiccatiStatus::kNotStabilisable:
      return "(A, B) is not stabilisable";
    case RiccatiStatus::kHamiltonianImaginaryAxis:
      return "Hamiltonian eigenvalues on or too near the imaginary axis (no stabilising solution)";
    case RiccatiStatus::kSingularSolve:
      return "the solve for X is singular to working precision (no stabilising solution)";
    case RiccatiStatus::kNoConvergence:
      return "no convergence";
  }
  return "unknown status";
}

double care_residual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& q,
                     const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd& residual,
                     Eigen::MatrixXd& work) {
  const Eigen::Index n = a.rows();
  residual.resize(n, n);
  work.resize(n, n);
  // R(X) = A^T X + X A - X G X + Q, with A^T X = (X A)^T for symmetric X.
  work.noalias() = x * a;
  residual = work + work.transpose() + q;
  work.noalias() = g * x;
  residual.noalias() -= x * work;
  const double nx = norm1(x);
  const double denominator = norm1(q) + 2.0 * norm1(a) * nx + nx * nx * norm1(g);
  const double numerator = norm1(residual);
  if (denominator == 0.0) return numerator == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return numerator / denominator;
}

RiccatiResult RiccatiSolver::solve(const RiccatiProblem& problem) {
  RiccatiResult result;
  solve(problem, nullptr, result);
  return result;
}

RiccatiResult RiccatiSolver::solve(const RiccatiProblem& problem,
                                   const Eigen::Ref<const Eigen::MatrixXd>& warm_start) {
  RiccatiResult result;
  const Eigen::MatrixXd copy = warm_start;
  solve(problem, &copy, result);
  return result;
}

void RiccatiSolver::fail(RiccatiResult& result, RiccatiStatus status, std::string detail) const {
  result.status = status;
  result.detail = std::move(detail);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.X.setConstant(nan);
  result.K.setConstant(nan);
  result.closed_loop_eigenvalues.resize(0);
}

void RiccatiSolver::solve(const RiccatiProblem& problem, const Eigen::MatrixXd* warm_start,
                          RiccatiResult& result) {
  const auto start = std::chrono::steady_clock::now();
  result.status = RiccatiStatus::kSuccess;
  result.detail.clear();
  result.iterations = 0;
  result.rcond = std::numeric_limits<double>::quiet_NaN();
  result.residual = std::numeric_limits<double>::quiet_NaN();
  result.warm_started = false;
  const Eigen::Index n = problem.A.rows(), m = problem.B.cols();
  if (result.X.rows() != n || result.X.cols() != n) result.X.resize(n, n);
  if (result.K.rows() != m || result.K.cols() != n) result.K.resize(m, n);
  if (validate(problem, warm_start, result)) {
    PreparedCare care;
    care.problem = &problem;
    care.n = static_cast<int>(n);
    care.m = static_cast<int>(m);
    care.G = &g_;
    care.norm_a = norm_a_seen_;
    care.norm_q = norm_q_seen_;
    care.r_llt = &r_llt_;
    care.norm_g = norm1(g_);
    care.warm_start = (warm_start != nullptr && result.warm_started) ? &warm_ : nullptr;
    result.warm_started = false;
    do_solve(care, result);
    if (result.status != RiccatiStatus::kSuccess) {
      std::string words = std::move(result.detail);
      fail(result, result.status, std::move(words));
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {
bool same(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::MatrixXd& seen) {
  if (x.rows() != seen.rows() || x.cols() != seen.cols()) return false;
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      if (!(x(i, j) == seen(i, j))) return false;
  return true;
}
}  // namespace

bool RiccatiSolver::validate(const RiccatiProblem& p, const Eigen::MatrixXd* warm_start,
                             RiccatiResult& result) {
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  if (n < 1 || p.A.cols() != n || p.B.rows() != n || m < 1 || p.Q.rows() != n || p.Q.cols() != n ||
      p.R.rows() != m || p.R.cols() != m ||
      (warm_start != nullptr && (warm_start->rows() != n || warm_start->cols() != n))) {
    fail(result, RiccatiStatus::kShapesInconsistent,
         "A " + shape(p.A) + ", B " + shape(p.B) + ", Q " + shape(p.Q) + ", R " + shape(p.R) +
             (warm_start ? ", warm start " + shape(*warm_start) : std::string()));
    return false;
  }
  const RiccatiSettings& s = settings_;
  // Exactly the inputs validated last time (finite, since NaN != NaN): their checks still hold.
  const bool qr_known = s.cache_validation && qr_seen_ && same(p.Q, q_seen_) && same(p.R, r_seen_);
  const bool a_known = s.cache_validation && a_seen_valid_ && same(p.A, a_seen_);
  const char* bad = (!a_known && !p.A.allFinite())             ? "A"
                    : !p.B.allFinite()                         ? "B"
                    : (!qr_known && !p.Q.allFinite())          ? "Q"
                    : (!qr_known && !p.R.allFinite())          ? "R"
                    : (warm_start && !warm_start->allFinite()) ? "the warm start"
                                                               : nullptr;
  if (bad != nullptr) {
    fail(result, RiccatiStatus::kInputNotFinite, std::string(bad) + " has a NaN or infinite entry");
    return false;
  }
  if (!qr_known) {
    qr_seen_ = false;
    const double norm_q = norm1(p.Q);
    if (asymmetry1(p.Q) > s.symmetry_tolerance * norm_q) {
      fail(result, RiccatiStatus::kQNotSymmetricPsd, "Q is not symmetric");
      return false;
    }
    q_ldlt_.compute(p.Q);
    if (norm_q > 0.0 && q_ldlt_.vectorD().minCoeff() < -s.psd_tolerance * norm_q) {
      std::ostringstream msg;
      msg << "Q has a negative pivot " << q_ldlt_.vectorD().minCoeff() << " (||Q||_1 = " << norm_q
          << ")";
      fail(result, RiccatiStatus::kQNotSymmetricPsd, msg.str());
      return false;
    }
    const double norm_r = norm1(p.R);
    if (asymmetry1(p.R) > s.symmetry_tolerance * norm_r) {
      fail(result, RiccatiStatus::kRNotSymmetricPd, "R is not symmetric");
      return false;
    }
    r_llt_.compute(p.R);
    if (r_llt_.info() != Eigen::Success || !(r_llt_.rcond() >= s.r_min_rcond)) {
      fail(result, RiccatiStatus::kRNotSymmetricPd,
           r_llt_.info() != Eigen::Success ? "R has no Cholesky factor"
                                           : "R is singular to working precision");
      return false;
    }
    norm_q_seen_ = norm_q;
    if (s.cache_validation) {
      q_seen_ = p.Q;
      r_seen_ = p.R;
      qr_seen_ = true;
    }
  }
  if (!a_known) {
    a_seen_valid_ = false;
    norm_a_seen_ = norm1(p.A);
  }
  // G = B R^{-1} B^T = (L^{-1} B^T)^T (L^{-1} B^T).
  rinv_bt_ = p.B.transpose();
  r_llt_.matrixL().solveInPlace(rinv_bt_);
  g_.resize(n, n);
  g_.noalias() = rinv_bt_.transpose() * rinv_bt_;
  // A warm start X0 with A - G X0 Hurwitz is a stabilising feedback: it certifies stabilisability.
  if (warm_start != nullptr) {
    warm_ = 0.5 * (*warm_start + warm_start->transpose());
    ac_ = p.A;
    ac_.noalias() -= g_ * warm_;
    if (closed_loop_schur_.compute(ac_, false) && closed_loop_schur_.spectral_abscissa() < 0.0) {
      result.warm_started = true;
      return true;
    }
  }
  // A known Hurwitz A needs no test; a known non-Hurwitz A needs the staircase with this B.
  if (a_known && a_hurwitz_) return true;
  const StabilisabilityReport& report =
      a_known ? stabilisability_.check_staircase(p.A, p.B) : stabilisability_.check(p.A, p.B);
  if (!a_known && report.eigenvalues_converged) remember_a(p.A, report.a_hurwitz);
  if (!report.stabilisable) {
    std::ostringstream msg;
    if (!report.eigenvalues_converged) {
      msg << "the eigenvalues of A could not be computed";
      fail(result, RiccatiStatus::kNoConvergence, msg.str());
      return false;
    }
    msg << "the mode " << report.weakest_mode.real() << (report.weakest_mode.imag() < 0 ? "" : "+")
        << report.weakest_mode.imag() << "i of A is uncontrollable (controllable subspace of "
        << "dimension " << report.controllable_dimension << " of " << n << ")";
    fail(result, RiccatiStatus::kNotStabilisable, msg.str());
    return false;
  }
  return true;
}

void RiccatiSolver::remember_a(const Eigen::Ref<const Eigen::MatrixXd>& a, bool hurwitz) {
  if (!settings_.cache_validation) return;
  a_seen_ = a;
  a_hurwitz_ = hurwitz;
  a_seen_valid_ = true;
}

void RiccatiSolver::finish(const PreparedCare& care, RiccatiResult& result,
                           const double* known_real, const double* known_imag) {
  const RiccatiProblem& p = *care.problem;
  result.residual = care_residual(p.A, g_, p.Q, result.X, residual_, work_);
  result.K.noalias() = p.B.transpose() * result.X;
  r_llt_.solveInPlace(result.K);
  if (!(result.residual <= settings_.max_accepted_residual)) {
    std::ostringstream msg;
    msg << "normalised residual " << result.residual << " exceeds "
        << settings_.max_accepted_residual;
    result.status = RiccatiStatus::kNoConvergence;
    result.detail = msg.str();
    return;
  }
  if (!settings_.compute_closed_loop_eigenvalues) {
    result.closed_loop_eigenvalues.resize(0);
    return;
  }
  const int n = care.n;
  if (result.closed_loop_eigenvalues.size() != n) result.closed_loop_eigenvalues.resize(n);
  double abscissa = -std::numeric_limits<double>::infinity();
  if (known_real != nullptr) {
    for (int i = 0; i < n; ++i) {
      result.closed_loop_eigenvalues(i) = {known_real[i], known_imag[i]};
      abscissa = std::max(abscissa, known_real[i]);
    }
  } else {
    ac_ = p.A;
    ac_.noalias() -= g_ * result.X;
    if (!closed_loop_schur_.compute(ac_, false)) {
      result.status = RiccatiStatus::kNoConvergence;
      result.detail = "the eigenvalues of the closed loop could not be computed";
      return;
    }
    for (int i = 0; i < n; ++i) {
      result.closed_loop_eigenvalues(i) = {closed_loop_schur_.eigenvalues_real()(i),
                                           closed_loop_schur_.eigenvalues_imag()(i)};
    }
    abscissa = closed_loop_schur_.spectral_abscissa();
  }
  if (!(abscissa < 0.0)) {
    std::ostringstream msg;
    msg << "the computed X is not stabilising (spectral abscissa of A - G X " << abscissa << ")";
    result.status = RiccatiStatus::kNoConvergence;
    result.detail = msg.str();
  }
}

std::vector<std::string> riccati_solver_names() {
  std::vector<std::string> names;
  for (const RegistryEntry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<RiccatiSolver> make_riccati_solver(std::string_view name,
                                                   RiccatiSettings settings) {
  for (const RegistryEntry& e : kRegistry) {
    if (name == e.name) return e.make(settings);
  }
  std::string known;
  for (const RegistryEntry& e : kRegistry)
    known += (known.empty() ? "'" : ", '") + std::string(e.name) + "'";
  throw std::invalid_argument("unknown Riccati backend '" + std::string(name) +
                              "': known backends are " + known);
}

}  // namespace sdre
