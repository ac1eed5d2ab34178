#pragma once
// Shifts for the QR iteration on a Hamiltonian matrix H = [A, G; Q, -A^T] (2n x 2n), from Van
// Loan's square-reduced method (C. Van Loan, "A symplectic method for approximating all the
// eigenvalues of a Hamiltonian matrix", Linear Algebra Appl. 61, 1984).
//
// Why: the eigenvalues of H come in pairs lambda, -lambda. A lightly damped pair -a +- bi
// (a << b) and its mirror image a +- bi are close, and the Francis shifts from the trailing 2x2
// block cannot tell them apart: on the paper's SDRE the QR iteration took 14-16 sweeps, 7-9 of
// them on the first pair. W = H^2 is skew-Hamiltonian with eigenvalues lambda^2, each twice, and a
// symplectic orthogonal similarity (the PVL form) makes it [W11, W12; 0, W11^T] with W11 upper
// Hessenberg, so the n eigenvalues mu of the n x n W11 give all 2n eigenvalues +- sqrt(mu) for
// about the cost of one Hessenberg reduction. Squaring costs accuracy for eigenvalues small
// against ||H|| (an absolute error of order eps ||H||^2 in mu), which is why they are only
// offered as shifts: the Schur form itself is still computed by the orthogonal QR iteration, so
// its backward stability does not depend on them, and a poor estimate costs at most the sweeps
// RealSchur spends on a hint before it falls back to its own shifts.
#include <Eigen/Core>

#include "solvers/real_schur.hpp"

namespace sdre::detail {

class HamiltonianShifts {
 public:
  // Estimates the eigenvalues of the Hamiltonian h (2n x 2n, finite) as double shifts: the
  // unstable ones as the leading group, offered for the first n deflations, and their mirror
  // images. Returns false, with no pairs, if there is no estimate with four correct digits off the
  // imaginary axis, or W11's QR iteration fails.
  bool compute(const Eigen::Ref<const Eigen::MatrixXd>& h);
  const RealSchur::ShiftPairs& pairs() const { return pairs_; }

 private:
  void resize(int n);
  // The symplectic reflector diag(P, P), P = I - beta v v^T acting on indices first ..
  // first + length - 1 of each half, chosen so that P x = alpha e_1 for x = w_(rows, column).
  template <int kN, int kLength>
  void reflect(int first, int length, int source_row, int column);
  template <int kN>
  void reduce(const Eigen::Ref<const Eigen::MatrixXd>& h);
  int n_ = -1;
  Eigen::MatrixXd w_;           // W = H^2, reduced in place to the PVL form
  Eigen::MatrixXd w11_;         // its leading n x n block
  Eigen::VectorXd v_;           // a reflector
  Eigen::VectorXd sums_;        // the row sums of a reflector's column update
  RealSchur schur_;             // eigenvalues of W11
  Eigen::VectorXd real_roots_;  // sqrt(mu) of the real mu > 0
  RealSchur::ShiftPairs pairs_;
};

}  // namespace sdre::detail
