#pragma once
// Continuous Lyapunov equation  Ac^T Y + Y Ac + W = 0  for symmetric W (the Newton step of the
// Riccati solvers, and later dX/dx of the SDRE certificate, where Ac = A - G X is the closed loop).
//
// Two methods, one answer:
// - Bartels-Stewart: Ac = U T U^T (real Schur), T^T Z + Z T = -U^T W U by LAPACK dtrsyl,
//   Y = U Z U^T. The Schur form can be computed here or adopted from the caller
//   (set_schur), and is kept for any number of right-hand sides: the certificate solves one
//   equation per state direction with the same Ac.
// - Kronecker: the n(n+1)/2 symmetric unknowns of Y from one LU solve. O(n^6), but for n <= 4 it
//   is faster than a Schur form (see benchmarks/riccati_bench.cpp) and it gives the rcond of the
//   linear solve.
// The solution is unique iff no two eigenvalues of Ac sum to zero; a Hurwitz Ac guarantees it.
// After the first call for a given n nothing is allocated.
#include <Eigen/Core>

#include "solvers/detail/small_lu.hpp"
#include "solvers/real_schur.hpp"

namespace sdre {

enum class LyapunovMethod {
  kAuto,            // Kronecker for n <= kronecker_max_n, else Bartels-Stewart
  kBartelsStewart,  // Schur form of Ac and dtrsyl
  kKronecker,       // symmetric Kronecker system and LU
};

enum class LyapunovStatus {
  kSuccess,
  kSchurFailed,  // the QR iteration for the Schur form of Ac did not converge
  kSingular,     // Ac has eigenvalues lambda_i + lambda_j = 0 (to working precision)
};

struct LyapunovSettings {
  LyapunovMethod method = LyapunovMethod::kAuto;
  int kronecker_max_n = 4;   // kAuto uses Kronecker up to this n (measured crossover)
  double min_rcond = 1e-14;  // Kronecker: a system with a smaller rcond counts as singular
  // Kronecker: estimate rcond at every solve (Hager's estimator, about 10 triangular solves). With
  // false only an exactly zero pivot is singular, and rcond() estimates it on demand.
  bool estimate_rcond = true;
};

class LyapunovSolver {
 public:
  explicit LyapunovSolver(LyapunovSettings settings = {}) : settings_(settings) {}

  // Solves Ac^T Y + Y Ac + W = 0 (W symmetric). Y is resized if needed.
  LyapunovStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& ac,
                       const Eigen::Ref<const Eigen::MatrixXd>& w, Eigen::MatrixXd& y);

  // Bartels-Stewart in two stages: factorise Ac once, then solve for any number of W.
  LyapunovStatus factorize(const Eigen::Ref<const Eigen::MatrixXd>& ac);
  // Adopts a real Schur form Ac = U T U^T computed elsewhere (T quasi-triangular, standardised).
  void set_schur(const Eigen::Ref<const Eigen::MatrixXd>& t,
                 const Eigen::Ref<const Eigen::MatrixXd>& u);
  LyapunovStatus solve_factorized(const Eigen::Ref<const Eigen::MatrixXd>& w, Eigen::MatrixXd& y);
  // Another right-hand side for the Ac of the last successful solve() (its Kronecker LU or Schur
  // form is kept): costs a triangular solve, not a factorisation.
  LyapunovStatus resolve(const Eigen::Ref<const Eigen::MatrixXd>& w, Eigen::MatrixXd& y);

  // The Schur form of the last factorize (Bartels-Stewart only) and the rcond of the last
  // Kronecker solve (NaN after a Bartels-Stewart solve, which has no single linear solve).
  const Eigen::MatrixXd& schur_t() const { return t_; }
  const Eigen::MatrixXd& schur_u() const { return u_; }
  const RealSchur& schur() const { return schur_; }
  double rcond();
  const LyapunovSettings& settings() const { return settings_; }
  // Sizes the workspaces for n (every solve does it on first use of a size).
  void resize(int n);

 private:
  LyapunovStatus solve_kronecker(const Eigen::Ref<const Eigen::MatrixXd>& ac,
                                 const Eigen::Ref<const Eigen::MatrixXd>& w, Eigen::MatrixXd& y);
  LyapunovSettings settings_;
  int n_ = -1;
  double rcond_ = 0.0;
  bool last_kronecker_ = false, rcond_pending_ = false;
  RealSchur schur_;
  Eigen::MatrixXd t_, u_, c_, tmp_;
  detail::SmallLu lu_;
  Eigen::MatrixXd rhs_;
  Eigen::VectorXd packed_;  // resolve()'s right-hand side when it multiplies by the inverse
  // resolve(): from the second resolve of a Kronecker factorisation on, the product with its
  // inverse (SmallLu::inverse), for n <= 4 (at most 10 unknowns).
  static constexpr int kMaxInverseUnknowns = 10;
  int resolves_ = 0;
};

}  // namespace sdre
