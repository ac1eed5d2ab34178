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
  // A^{-1} of the last factorisation, formed by n solves on first use and then kept (for many
  // right-hand sides on one factorisation, a product has independent sums where the solves are
  // a chain).
  const Eigen::MatrixXd& inverse() {
    if (!inverse_formed_) form_inverse();
    return inverse_;
  }
  // 1 / (||A||_1 ||A^{-1}||_1): exact from inverse() up to n = kExactRcondSize or whenever it
  // has been formed, otherwise with ||A^{-1}||_1 estimated (Hager 1984, Higham 1988), a lower
  // bound.
  double rcond();
  static constexpr int kExactRcondSize = 8;

 private:
  void form_inverse();
  int n_ = -1;
  double norm1_ = 0.0;
  bool singular_ = false;
  Eigen::MatrixXd lu_;
  std::vector<int> piv_;
  Eigen::VectorXd x_, y_;
  Eigen::VectorXd inverse_pivots_;  // 1 / U(k, k) (inf for a zero pivot, as the division gave)
  Eigen::MatrixXd inverse_;         // inverse(); preallocated for n <= kPreallocatedInverse
  bool inverse_formed_ = false;
  // The sizes whose inverse is formed in an SDRE loop: rcond's exact path and the Kronecker
  // systems of n <= 4 states (10 unknowns).
  static constexpr int kPreallocatedInverse = 10;
};

}  // namespace sdre::detail
