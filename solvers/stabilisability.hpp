#pragma once
// Stabilisability of (A, B): every uncontrollable mode of A has Re lambda < 0 (PBH: rank
// [A - lambda I, B] = n for every eigenvalue with Re lambda >= 0).
//
// Computed by the controllability staircase (orthogonal block-Hessenberg form; Van Dooren 1981,
// Boley; SLICOT AB01OD): orthogonal Householder transformations with column pivoting split the
// state space into the controllable subspace of dimension nc and its complement, with
//     Z^T A Z = [Ac  *  ]      Z^T B = [Bc]
//               [0   Auc],             [0 ],
// and (A, B) is stabilisable iff every eigenvalue of the (n - nc) x (n - nc) block Auc has
// Re lambda < -margin_tolerance * max(1, ||A||_1). O(n^3) in total, whatever the number of
// unstable modes (the per-mode SVD of a PBH test costs O(n^3) per mode).
//
// Numerically: first a diagonal similarity by powers of 2 that balances the rows of [A, B] against
// the columns of A, and unit-norm columns of B (stabilisability is invariant under both, and a
// badly scaled state is not a lost rank). A rank decision in the staircase discards a block whose
// largest pivot is at most rank_tolerance * max(||A||_F, ||B||_F) (of the balanced data). A
// Hurwitz A needs no staircase at all: the test then costs one eigenvalue computation of A.
// After the first call for a given (n, m) nothing is allocated.
#include <Eigen/Core>
#include <complex>
#include <vector>

#include "solvers/real_schur.hpp"

namespace sdre {

struct StabilisabilitySettings {
  double margin_tolerance = 1e-10;  // eigenvalues this close to the axis (relative) count unstable
  double rank_tolerance = 1e-10;    // relative pivot size below which a direction is unreached
};

struct StabilisabilityReport {
  bool stabilisable = true;
  bool eigenvalues_converged = true;  // false: a QR iteration for eigenvalues failed
  bool a_hurwitz = false;             // check() found A Hurwitz (so no staircase was needed)
  int controllable_dimension = 0;     // nc of the staircase (n when A is Hurwitz: not computed)
  // The uncontrollable eigenvalue with the largest real part (if any).
  std::complex<double> weakest_mode{0.0, 0.0};
  // Relative size of the largest pivot the staircase discarded (how nearly the uncontrollable
  // subspace is reached); 0 when nothing was discarded.
  double weakest_sigma = 0.0;
  int tested_modes = 0;  // eigenvalues of the uncontrollable block
};

class StabilisabilityTest {
 public:
  explicit StabilisabilityTest(StabilisabilitySettings settings = {}) : settings_(settings) {}
  // Throws std::invalid_argument if A is not square or B has not A's row count.
  const StabilisabilityReport& check(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXd>& b);
  // The staircase alone (no Hurwitz shortcut), for callers that know A is not Hurwitz.
  const StabilisabilityReport& check_staircase(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                               const Eigen::Ref<const Eigen::MatrixXd>& b);
  const StabilisabilityReport& report() const { return report_; }

 private:
  void resize(int n, int m);
  StabilisabilitySettings settings_;
  StabilisabilityReport report_;
  RealSchur schur_;
  int n_ = -1, m_ = -1;
  Eigen::MatrixXd a_, b_, block_;
  Eigen::VectorXd d_, v_, norms_;
  std::vector<int> perm_;
};

// Convenience: one call, allocating.
bool is_stabilisable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& b,
                     StabilisabilitySettings settings = {});

}  // namespace sdre
