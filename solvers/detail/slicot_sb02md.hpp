#pragma once
// SLICOT SB02MD (libslicot-dev), the reference CARE solver the Riccati backends are measured
// against: Laub's Schur method with SB02MD's own scaling (SCAL = 'G'), used by `sdre bench
// riccati`, benchmarks/riccati_bench.cpp and the CAREX accuracy test. Header-only on purpose:
// solvers/ does not link SLICOT; whoever includes this links it (sdre_experiments carries it).
// Workspaces are allocated once per size; solve() forms G = B R^{-1} B^T (Cholesky of R) as a
// caller of SB02MD must, and that is part of what a benchmark times.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <vector>

extern "C" void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal,
                        const char* sort, const int* n, double* a, const int* lda, double* g,
                        const int* ldg, double* q, const int* ldq, double* rcond, double* wr,
                        double* wi, double* s, const int* lds, double* u, const int* ldu,
                        int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
                        std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);

namespace sdre::detail {

class Sb02md {
 public:
  explicit Sb02md(int n, bool scale = false)
      : n_(n),
        scale_(scale),
        a_(n, n),
        g_(n, n),
        q_(n, n),
        s_(2 * n, 2 * n),
        u_(2 * n, 2 * n),
        wr_(2 * n),
        wi_(2 * n),
        iwork_(2 * n),
        bwork_(2 * n),
        dwork_(std::max(2, 6 * n) * 8) {}
  // Returns SB02MD's INFO (0 on success); X in x().
  int solve(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
            const Eigen::Ref<const Eigen::MatrixXd>& q,
            const Eigen::Ref<const Eigen::MatrixXd>& r) {
    llt_.compute(r);
    rb_ = b.transpose();
    llt_.matrixL().solveInPlace(rb_);
    g_.noalias() = rb_.transpose() * rb_;
    return solve_g(a, g_, q);
  }
  // With G given (CAREX states its cases with G).
  int solve_g(const Eigen::Ref<const Eigen::MatrixXd>& a,
              const Eigen::Ref<const Eigen::MatrixXd>& g,
              const Eigen::Ref<const Eigen::MatrixXd>& q) {
    a_ = a;
    if (g.data() != g_.data()) g_ = g;
    q_ = q;
    const int n2 = 2 * n_, ldw = static_cast<int>(dwork_.size());
    int info = 0;
    rcond_ = 0;
    sb02md_("C", "D", "U", scale_ ? "G" : "N", "S", &n_, a_.data(), &n_, g_.data(), &n_, q_.data(),
            &n_, &rcond_, wr_.data(), wi_.data(), s_.data(), &n2, u_.data(), &n2, iwork_.data(),
            dwork_.data(), &ldw, bwork_.data(), &info, 1, 1, 1, 1, 1);
    return info;
  }
  const Eigen::MatrixXd& x() const { return q_; }
  double rcond() const { return rcond_; }

 private:
  int n_;
  bool scale_;
  double rcond_ = 0;
  Eigen::MatrixXd a_, g_, q_, s_, u_, rb_;
  Eigen::VectorXd wr_, wi_;
  std::vector<int> iwork_, bwork_;
  std::vector<double> dwork_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace sdre::detail
