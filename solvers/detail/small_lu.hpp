#pragma once
// LU factorisation with partial pivoting of a small dense matrix held in a preallocated workspace,
// with solves (A x = b and A^T x = b, in place) and the 1-norm reciprocal condition number
// (LAPACK dgecon's quantity; exact at the smallest sizes, Hager's estimate above them). No
// allocation after resize(n). Used for the U11 solve of the Schur method and the Kronecker form
// of tiny Lyapunov equations, where Eigen's blocked PartialPivLU costs more in overhead than in
// arithmetic.
#include <Eigen/Core>
#include <vector>

namespace sdre::detail {

class SmallLu {
 public:
  void resize(int n);
  // Factorises a (n x n). Returns false if a pivot is exactly zero.
  bool factorize(const Eigen::Ref<const Eigen::MatrixXd>& a);
  // Works on the matrix already in lu() (filled by the caller), avoiding a copy.
  bool factorize_in_place();
  Eigen::MatrixXd& lu() { return lu_; }
  // In place: b <- A^{-1} b, or b <- A^{-T} b; b has n rows, any number of columns.
  void solve(Eigen::Ref<Eigen::MatrixXd> b) const;
  void solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const;
  // 1 / (||A||_1 ||A^{-1}||_1): exact up to n = kExactRcondSize (from A^{-1}), above it with
  // ||A^{-1}||_1 estimated (Hager 1984, Higham 1988), a lower bound.
  double rcond();
  static constexpr int kExactRcondSize = 8;
  // ||A||_1 of the last factorisation.
  double norm1() const { return norm1_; }

 private:
  int n_ = -1;
  double norm1_ = 0.0;
  bool singular_ = false;
  Eigen::MatrixXd lu_;
  std::vector<int> piv_;
  Eigen::VectorXd x_, y_;
  Eigen::VectorXd inverse_pivots_;  // 1 / U(k, k) (inf for a zero pivot, as the division gave)
  Eigen::MatrixXd inverse_;         // rcond()'s A^{-1}, n <= kExactRcondSize
};

}  // namespace sdre::detail
