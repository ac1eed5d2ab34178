#pragma once
// The LMI margin of Theorem 2.1's condition (5), Delta X(x) < 0 (Nakayama 2015, eq. (2)):
//
//     t* = max t  s.t.  Delta X + t I <= 0,      Delta X < 0  iff  t* > 0,
//
// solved with Ipopt (solvers/ipopt_nlp.hpp, serialised process-wide) as an equality-constrained
// NLP with a lower-triangular factor L, Ipopt having no PSD cone:
//
//     minimise -t  over (t, vech L)  s.t.  vech(-(D + t I) - L L^T) = 0,   D = Delta X / ||Delta
//     X||_F
//
// from the strictly feasible start t0 = -2, L0 = chol(2 I - D). Exact Jacobian and Hessian
// (solvers/lmi_factor.hpp). At the optimum -(D + t* I) is PSD and singular; for a simple
// largest eigenvalue of Delta X the constraints still satisfy LICQ (the t column supplies the one
// direction the factor cannot) and second-order sufficiency holds, so Ipopt converges fast. A
// repeated largest eigenvalue makes the multiplier non-unique and the convergence slower but
// still correct. The answer equals -lambda_max(Delta X); this route exists because it returns
// an LMI certificate (the factor L) and is the same machinery the region certificate uses.
#include <Eigen/Core>
#include <string>

namespace sdre {

struct LmiMarginSettings {
  int max_iterations = 200;  // Ipopt "max_iter"
  double tolerance = 1e-12;  // Ipopt "tol" on the normalised problem
  // feasible requires t* > certify_tolerance * ||Delta X||_F (a margin of rounding size is no
  // certificate), beyond what the factor leaves of its constraint (LmiMarginResult::feasible).
  double certify_tolerance = 1e-10;
};

struct LmiMarginResult {
  double margin = 0.0;  // t* (same units as Delta X); NaN when Ipopt failed
  // Delta X < 0, proved by the factor: solved, and t* > (certify_tolerance + ||M||_F) ||Delta X||_F
  // with M = (Delta X + t* I + L L^T) / ||Delta X||_F, Ipopt's residual of its constraint.
  bool feasible = false;
  bool solved = false;     // Ipopt converged (solved, or solved to an acceptable level)
  std::string status;      // Ipopt's status in words
  int iterations = 0;      // Ipopt iterations
  double kkt_error = 0.0;  // Ipopt's unscaled KKT error on the normalised problem
  // max_ij |Delta X + t* I + L L^T|_ij / ||Delta X||_F at Ipopt's answer.
  double constraint_violation = 0.0;
  Eigen::MatrixXd factor;  // L with -(Delta X + t* I) = L L^T (to constraint_violation)
};

// delta_x must be square, finite and symmetric (||D - D^T||_F <= 1e-12 ||D||_F): otherwise
// std::invalid_argument naming the argument. An empty (0 x 0) matrix is an error too.
LmiMarginResult lmi_negativity_margin(const Eigen::Ref<const Eigen::MatrixXd>& delta_x,
                                      const LmiMarginSettings& settings = {});

}  // namespace sdre
