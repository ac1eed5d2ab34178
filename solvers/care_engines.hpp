#pragma once
// The two algorithms behind the Riccati backends, each written once and shared: the Schur
// method (Laub 1979) and the Newton step with exact line search (Kleinman 1968; Benner & Byers
// 1998). The Schur backend is the first plus optional Newton refinement; the Newton-Kleinman
// backend is the second started from a warm start or from the first. Internal to solvers/.
#include <Eigen/Core>
#include <string>

#include "solvers/detail/hamiltonian_shifts.hpp"
#include "solvers/detail/small_lu.hpp"
#include "solvers/lyapunov.hpp"
#include "solvers/real_schur.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre::detail {

// Symplectic diagonal balancing of H = [A, -G; -Q, -A^T] by powers of 2 (SciPy's balanced=True,
// after Benner): d such that, with D1 = diag(d), the similarity diag(D1, D1^{-1}) balances |H|,
// i.e. A~ = D1 A D1^{-1}, G~ = D1 G D1, Q~ = D1^{-1} Q D1^{-1} and X = D1 X~ D1. Returns false
// (d = 1) if the balancing meets a NaN. m (2n x 2n) and sca (2n) are workspace, resized as needed.
bool symplectic_balancing(const Eigen::Ref<const Eigen::MatrixXd>& a,
                          const Eigen::Ref<const Eigen::MatrixXd>& g,
                          const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::MatrixXd& m,
                          Eigen::VectorXd& sca, Eigen::VectorXd& d);

// Laub's method: ordered real Schur form of the (scaled, balanced) Hamiltonian
//     H = [A, -G; -Q, -A^T],
// X = U21 U11^{-1} from a solve with an rcond check, symmetrised, scaling undone. The QR
// iteration is given shifts from Van Loan's square-reduced method (detail/hamiltonian_shifts).
class SchurCare {
 public:
  // Writes X; returns kSuccess or the reason there is no X. rcond is that of U11.
  RiccatiStatus solve(const PreparedCare& care, const RiccatiSettings& settings, Eigen::MatrixXd& x,
                      double& rcond, std::string& detail);
  // After a successful solve: the leading n eigenvalues are the stable ones of the Hamiltonian,
  // i.e. the closed-loop eigenvalues of A - G X.
  const RealSchur& hamiltonian_schur() const { return schur_; }

 private:
  void resize(int n);
  int n_ = -1;
  Eigen::MatrixXd g_, q_, h_, m_, rhs_;  // g_, q_: G and Q norm-scaled
  Eigen::VectorXd d_, d_inverse_, sca_;  // d_: the symplectic balancing D1 (powers of 2)
  HamiltonianShifts shifts_;
  RealSchur schur_;
  SmallLu lu_;
};

struct NewtonOutcome {
  RiccatiStatus status = RiccatiStatus::kSuccess;
  int iterations = 0;
  bool converged = false;  // reached the residual tolerance (or the step criterion)
  double residual = 0.0;   // normalised residual of the returned X
  double rcond = 0.0;      // of the last Lyapunov solve (NaN for Bartels-Stewart)
  // The iteration stopped unconverged with that rcond below the Lyapunov solver's min_rcond.
  bool singular_operator = false;
  // The fastest contraction rate measured over the chord steps (+inf when a reused operator had
  // to be replaced by a fresh factorisation; 0 when no rate was measured).
  double chord_rate = 0.0;
};

// Newton steps on X, in step form: (A - G X)^T N + N (A - G X) + R(X) = 0, X <- X + t N with t
// minimising ||R(X + t N)||_F on [0, 2], where R(X + tN) = (1 - t) R(X) - t^2 N G N.
// first_step_lyapunov, if given, is already factorised for A - G X of the X passed in (the warm
// start's Hurwitz test did it) and makes the first step a triangular solve. With
// first_step_lyapunov_reused it was factorised for a nearby X (an earlier sample): the
// iteration then starts with chord steps on it, and a fresh factorisation takes over if they
// contract slowly or do not lower the residual.
// With require_small_step (a warm start), each Newton step is followed by up to three chord
// steps with its factorised operator while they contract fast (see
// RiccatiSettings::predicted_error_tolerance).
// Stops when the normalised residual <= tolerance (with require_small_step: and the last relative
// step <= settings.step_acceptance or the estimated error after a chord step <=
// settings.predicted_error_tolerance, at least one step taken), the step is at rounding level,
// the residual stops decreasing (keeping the best X), or after max_steps corrections.
class NewtonCare {
 public:
  NewtonOutcome iterate(const PreparedCare& care, const RiccatiSettings& settings,
                        Eigen::MatrixXd& x, int max_steps, double tolerance,
                        bool require_small_step = false,
                        LyapunovSolver* first_step_lyapunov = nullptr,
                        bool first_step_lyapunov_reused = false);

 private:
  template <int kN>
  NewtonOutcome iterate_sized(const PreparedCare& care, const RiccatiSettings& settings,
                              Eigen::MatrixXd& x_matrix, int max_steps, double tolerance,
                              bool require_small_step, LyapunovSolver* first_step_lyapunov,
                              bool first_step_lyapunov_reused);
  void resize(int n);
  int n_ = -1;
  Eigen::MatrixXd r_, work_, ac_, step_, v_, gn_, best_;
  LyapunovSolver lyapunov_;
};

// argmin over [0, 2] of f(t) = alpha (1 - t)^2 - 2 beta (1 - t) t^2 + gamma t^4 (Benner-Byers).
double exact_line_search(double alpha, double beta, double gamma);

}  // namespace sdre::detail
