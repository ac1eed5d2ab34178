#include "solvers/riccati_solver.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "solvers/detail/simd_clones.hpp"
#include "solvers/detail/static_size.hpp"
#include "solvers/riccati_backends.hpp"

namespace sdre {
namespace {

// Plain loops over the columns: at the 4 x 4 of an SDRE loop Eigen's dynamic-size reductions
// cost more in dispatch than in arithmetic.
double norm1(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  double best = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const double* column = m.data() + j * m.outerStride();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < m.rows(); ++i) sum += std::abs(column[i]);
    best = std::max(best, sum);
  }
  return best;
}

bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  bool finite = true;
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const double* column = m.data() + j * m.outerStride();
    for (Eigen::Index i = 0; i < m.rows(); ++i) finite &= std::isfinite(column[i]);
  }
  return finite;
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

// In place M <- L^{-1} M and M <- L^{-T} M for the lower triangle L of l (a Cholesky factor, k x k
// for k inputs). Plain loops: at the m = 6 of an SDRE loop Eigen's blocked triangular solve costs
// more in dispatch than in arithmetic. kK > 0: k known at compile time (detail/static_size.hpp).
//
// With k known, the columns go kColumns at a time through local arrays. A column's substitution
// is a chain of k divisions, each waiting for the one before; one column after another, in place,
// RiccatiSolver::finish had 3 % of a 1 s run's instructions and 7 % of its main thread's time
// (callgrind; perf, fourteenth session), while the chains of different columns are independent
// and the CPU overlaps them. Every entry gets the same
// operations in the same order as column by column, so the result is the same to the bit.
constexpr int kColumns = 4;

template <int kK, int kC>
void lower_solve_block(const double* __restrict lp, Eigen::Index ld, double* __restrict mp,
                       Eigen::Index ldm) {
  double v[kC][kK];
  for (int c = 0; c < kC; ++c)
    for (int i = 0; i < kK; ++i) v[c][i] = mp[i + c * ldm];
  for (int j = 0; j < kK; ++j) {
    const double d = lp[j + j * ld];
    for (int c = 0; c < kC; ++c) v[c][j] /= d;
    for (int i = j + 1; i < kK; ++i) {
      const double lij = lp[i + j * ld];
      for (int c = 0; c < kC; ++c) v[c][i] -= lij * v[c][j];
    }
  }
  for (int c = 0; c < kC; ++c)
    for (int i = 0; i < kK; ++i) mp[i + c * ldm] = v[c][i];
}

template <int kK, int kC>
void lower_transposed_solve_block(const double* __restrict lp, Eigen::Index ld,
                                  double* __restrict mp, Eigen::Index ldm) {
  double v[kC][kK];
  for (int c = 0; c < kC; ++c)
    for (int i = 0; i < kK; ++i) v[c][i] = mp[i + c * ldm];
  for (int j = kK - 1; j >= 0; --j) {
    double s[kC];
    for (int c = 0; c < kC; ++c) s[c] = v[c][j];
    for (int i = j + 1; i < kK; ++i) {
      const double lij = lp[i + j * ld];
      for (int c = 0; c < kC; ++c) s[c] -= lij * v[c][i];
    }
    const double d = lp[j + j * ld];
    for (int c = 0; c < kC; ++c) v[c][j] = s[c] / d;
  }
  for (int c = 0; c < kC; ++c)
    for (int i = 0; i < kK; ++i) mp[i + c * ldm] = v[c][i];
}

// kColumns columns at a time, then one at a time.
template <typename Block, typename Single>
void by_blocks(Eigen::MatrixXd& m, Block block, Single single) {
  Eigen::Index c = 0;
  for (; c + kColumns <= m.cols(); c += kColumns) block(m.data() + c * m.outerStride());
  for (; c < m.cols(); ++c) single(m.data() + c * m.outerStride());
}

template <int kK>
void lower_solve_sized(const Eigen::MatrixXd& l, Eigen::MatrixXd& m) {
  const double* lp = l.data();
  const Eigen::Index ld = l.outerStride(), ldm = m.outerStride();
  if constexpr (kK > 0) {
    by_blocks(
        m, [&](double* mp) { lower_solve_block<kK, kColumns>(lp, ld, mp, ldm); },
        [&](double* mp) { lower_solve_block<kK, 1>(lp, ld, mp, ldm); });
  } else {
    const Eigen::Index k = l.rows();
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      double* v = m.col(c).data();
      for (Eigen::Index j = 0; j < k; ++j) {
        v[j] /= lp[j + j * ld];
        const double vj = v[j];
        for (Eigen::Index i = j + 1; i < k; ++i) v[i] -= lp[i + j * ld] * vj;
      }
    }
  }
}

template <int kK>
void lower_transposed_solve_sized(const Eigen::MatrixXd& l, Eigen::MatrixXd& m) {
  const double* lp = l.data();
  const Eigen::Index ld = l.outerStride(), ldm = m.outerStride();
  if constexpr (kK > 0) {
    by_blocks(
        m, [&](double* mp) { lower_transposed_solve_block<kK, kColumns>(lp, ld, mp, ldm); },
        [&](double* mp) { lower_transposed_solve_block<kK, 1>(lp, ld, mp, ldm); });
  } else {
    const Eigen::Index k = l.rows();
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      double* v = m.col(c).data();
      for (Eigen::Index j = k - 1; j >= 0; --j) {
        double s = v[j];
        for (Eigen::Index i = j + 1; i < k; ++i) s -= lp[i + j * ld] * v[i];
        v[j] = s / lp[j + j * ld];
      }
    }
  }
}

// The input counts of the arms in data/ (2 joints: 4 or 6 tendons).
void lower_solve(const Eigen::MatrixXd& l, Eigen::MatrixXd& m) {
  detail::with_static_size<2, 3, 4, 6>(static_cast<int>(l.rows()), [&](auto size) {
    lower_solve_sized<decltype(size)::value>(l, m);
  });
}

void lower_transposed_solve(const Eigen::MatrixXd& l, Eigen::MatrixXd& m) {
  detail::with_static_size<2, 3, 4, 6>(static_cast<int>(l.rows()), [&](auto size) {
    lower_transposed_solve_sized<decltype(size)::value>(l, m);
  });
}

// G = M^T M for M = L^{-1} B^T (m x n): each entry summed over k in order, the upper triangle
// mirrored (the same products as the lower one). kN > 0: n known at compile time.
template <int kN>
void gram_sized(const Eigen::MatrixXd& m_matrix, Eigen::MatrixXd& g) {
  const Eigen::Index n = kN > 0 ? kN : m_matrix.cols(), m = m_matrix.rows();
  const double* mp = m_matrix.data();
  double* gp = g.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i <= j; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < m; ++k) sum += mp[k + i * m] * mp[k + j * m];
      gp[i + j * n] = gp[j + i * n] = sum;
    }
  }
}

// The warm start symmetrised, warm = (X0 + X0^T) / 2, and its closed loop Ac = A - G warm.
template <int kN>
void warm_closed_loop_sized(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::MatrixXd& g,
                            const Eigen::MatrixXd& x0, Eigen::MatrixXd& warm, Eigen::MatrixXd& ac) {
  const Eigen::Index n = kN > 0 ? kN : a.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) warm(i, j) = 0.5 * (x0(i, j) + x0(j, i));
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) sum += g(i, k) * warm(k, j);
      ac(i, j) = a(i, j) - sum;
    }
  }
}

std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

// R(X) = A^T X + X A - X G X + Q for symmetric X (A^T X = (X A)^T), with ||R(X)||_1, ||X A||_1 and
// ||X G X||_1. On raw column-major arrays (leading dimensions lda.., a local product buffer when
// the size is static) so that the compiler sees no aliasing and unrolls the fixed sizes. The
// summation order (each product entry summed over k in order, X G X summed before it is subtracted)
// is kept as it was: the Schur backend's refinement decisions compare this residual with a
// threshold near rounding level (solvers/README.md, "Left to do"). Every product is formed a column
// at a time, column_j += M(:, k) * N(k, j) for k in order, which sums each entry in that order and
// runs down contiguous columns (two or four rows an instruction).
template <int kN>
[[gnu::always_inline]] inline void care_residual_body(
    const double* a, Eigen::Index lda, const double* g, Eigen::Index ldg, const double* q,
    Eigen::Index ldq, const double* x, Eigen::Index ldx, double* residual, double* work_buffer,
    int runtime_n, double& norm_residual, double& norm_xa, double& norm_xgx) {
  const int n = kN > 0 ? kN : runtime_n;
  std::array<double, (kN > 0 ? kN * kN : 1)> local{};
  double* work = kN > 0 ? local.data() : work_buffer;
  for (int j = 0; j < n; ++j) {  // work = X A
    for (int i = 0; i < n; ++i) work[i + j * n] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double akj = a[k + j * lda];
      for (int i = 0; i < n; ++i) work[i + j * n] += x[i + k * ldx] * akj;
    }
  }
  norm_xa = 0.0;
  for (int j = 0; j < n; ++j) {
    double column_xa = 0.0;
    for (int i = 0; i < n; ++i) {
      residual[i + j * n] = work[i + j * n] + work[j + i * n] + q[i + j * ldq];
      column_xa += std::abs(work[i + j * n]);
    }
    norm_xa = std::max(norm_xa, column_xa);
  }
  for (int j = 0; j < n; ++j) {  // work = G X
    for (int i = 0; i < n; ++i) work[i + j * n] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double xkj = x[k + j * ldx];
      for (int i = 0; i < n; ++i) work[i + j * n] += g[i + k * ldg] * xkj;
    }
  }
  norm_residual = norm_xgx = 0.0;
  for (int j = 0; j < n; ++j) {  // residual -= X (G X), each entry of X G X summed first
    double column_xgx = 0.0;
    if constexpr (kN > 0) {
      std::array<double, kN> xgx{};
      for (int k = 0; k < n; ++k) {
        const double wkj = work[k + j * n];
        for (int i = 0; i < n; ++i) xgx[i] += x[i + k * ldx] * wkj;
      }
      for (int i = 0; i < n; ++i) {
        residual[i + j * n] -= xgx[i];
        column_xgx += std::abs(xgx[i]);
      }
    } else {  // the same sums, an entry at a time (no column buffer of run-time size)
      for (int i = 0; i < n; ++i) {
        double xgx = 0.0;
        for (int k = 0; k < n; ++k) xgx += x[i + k * ldx] * work[k + j * n];
        residual[i + j * n] -= xgx;
        column_xgx += std::abs(xgx);
      }
    }
    norm_xgx = std::max(norm_xgx, column_xgx);
    double column_r = 0.0;
    for (int i = 0; i < n; ++i) column_r += std::abs(residual[i + j * n]);
    norm_residual = std::max(norm_residual, column_r);
  }
}

// The SDRE loop's size (4 states) also for AVX2, where a column is one register: the same
// element-wise sums without fused multiply-adds, so the result does not depend on the CPU.
SDRE_SIMD_CLONES void care_residual_kernel4(const double* a, Eigen::Index lda, const double* g,
                                            Eigen::Index ldg, const double* q, Eigen::Index ldq,
                                            const double* x, Eigen::Index ldx, double* residual,
                                            double* norms) {
  care_residual_body<4>(a, lda, g, ldg, q, ldq, x, ldx, residual, nullptr, 4, norms[0], norms[1],
                        norms[2]);
}

struct RegistryEntry {
  const char* name;
  std::unique_ptr<RiccatiSolver> (*make)(const RiccatiSettings&);
  bool uses_plugin;  // solvers/plugin.hpp
};

constexpr RegistryEntry kRegistry[] = {
    {"schur", &detail::make_schur_riccati_solver, false},
    {"newton-kleinman", &detail::make_newton_kleinman_riccati_solver, false},
    {"ipopt-lmi", &detail::make_ipopt_lmi_riccati_solver, true},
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
      // "Too near" is relative to ||H||: a slow mode beside fast ones (a stiff A, or a small R)
      // can be refused while it has a solution (solvers/README.md, "Left to do").
      return "Hamiltonian eigenvalues on or too near the imaginary axis, relative to ||H|| (no "
             "stabilising solution, or a closed-loop mode too slow beside the fast ones to tell)";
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
  return care_residual(a, g, q, x, residual, work, norm1(q));
}

double care_residual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& g,
                     const Eigen::Ref<const Eigen::MatrixXd>& q,
                     const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd& residual,
                     Eigen::MatrixXd& work, double norm_q) {
  const int n = static_cast<int>(a.rows());
  residual.resize(n, n);
  work.resize(n, n);
  // norms: ||R(X)||_1, ||X A||_1, ||X G X||_1.
  std::array<double, 3> norms{};
  if (n == 4) {
    care_residual_kernel4(a.data(), a.outerStride(), g.data(), g.outerStride(), q.data(),
                          q.outerStride(), x.data(), x.outerStride(), residual.data(),
                          norms.data());
  } else {
    detail::with_static_size<2, 6>(n, [&](auto size) {
      care_residual_body<size()>(a.data(), a.outerStride(), g.data(), g.outerStride(), q.data(),
                                 q.outerStride(), x.data(), x.outerStride(), residual.data(),
                                 work.data(), n, norms[0], norms[1], norms[2]);
    });
  }
  const double numerator = norms[0];
  // Relative to the terms' own sizes (Q, X A + A^T X, X G X), not to the bound of norms
  // ||Q|| + 2 ||A|| ||X|| + ||G|| ||X||^2, which on a stiff problem is orders above them and
  // hid a relative error of 1e-3 in X (review): on the paper's SDRE 4.5e5 to 3.2e6 times.
  // Zero only where Q, X A and X G X are, and then so is R(X): 0, not 0 / 0.
  const double denominator = norm_q + 2.0 * norms[1] + norms[2];
  if (denominator == 0.0) return 0.0;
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
    care.warm_start_lyapunov =
        (care.warm_start != nullptr && warm_lyapunov_ready_) ? &warm_lyapunov_ : nullptr;
    care.warm_start_lyapunov_reused = care.warm_start_lyapunov != nullptr && operator_reused_;
    last_chord_rate_ = std::numeric_limits<double>::infinity();  // unless the backend says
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
// Bit for bit: a validated (finite) matrix never matches one with a NaN; -0 and +0 differ, which
// only costs a re-validation.
bool same(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::MatrixXd& seen) {
  if (x.rows() != seen.rows() || x.cols() != seen.cols()) return false;
  const auto column_bytes = static_cast<std::size_t>(x.rows()) * sizeof(double);
  if (x.outerStride() == x.rows())  // contiguous, as the SDRE loop's matrices are: one comparison
    return std::memcmp(x.data(), seen.data(), column_bytes * static_cast<std::size_t>(x.cols())) ==
           0;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    if (std::memcmp(x.data() + j * x.outerStride(), seen.data() + j * seen.rows(), column_bytes) !=
        0)
      return false;
  }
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
  const char* bad = (!a_known && !all_finite(p.A))             ? "A"
                    : !all_finite(p.B)                         ? "B"
                    : (!qr_known && !all_finite(p.Q))          ? "Q"
                    : (!qr_known && !all_finite(p.R))          ? "R"
                    : (warm_start && !all_finite(*warm_start)) ? "the warm start"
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
    // Eigenvalues, not LDL^T's pivots: the pivoted LDL^T stops at a zero pivot and leaves the
    // rest of D zero, so [[0, 1], [1, 0]] (eigenvalues +-1) passed as PSD (review).
    q_eigen_.compute(p.Q, Eigen::EigenvaluesOnly);
    const double lambda_min =
        q_eigen_.info() == Eigen::Success ? q_eigen_.eigenvalues().minCoeff() : -norm_q;
    if (norm_q > 0.0 && lambda_min < -s.psd_tolerance * norm_q) {
      std::ostringstream msg;
      msg << "Q has a negative eigenvalue " << lambda_min << " (||Q||_1 = " << norm_q << ")";
      fail(result, RiccatiStatus::kQNotSymmetricPsd, msg.str());
      return false;
    }
    const double norm_r = norm1(p.R);
    if (asymmetry1(p.R) > s.symmetry_tolerance * norm_r) {
      fail(result, RiccatiStatus::kRNotSymmetricPd, "R is not symmetric");
      return false;
    }
    r_llt_.compute(p.R);
    if (r_llt_.info() != Eigen::Success) {
      fail(result, RiccatiStatus::kRNotSymmetricPd, "R has no Cholesky factor");
      return false;
    }
    // Singular, or only badly scaled? The rcond of D^-1/2 R D^-1/2 (D = diag(R) > 0, as R has a
    // Cholesky factor) decides: diag(1e15, 1) is as regular as I, and was refused (review).
    const auto scaled_rcond = [&] {
      const Eigen::VectorXd d = p.R.diagonal().cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd scaled = d.asDiagonal() * p.R * d.asDiagonal();
      const Eigen::LLT<Eigen::MatrixXd> llt(scaled);
      return llt.info() == Eigen::Success ? llt.rcond() : 0.0;
    };
    if (!(r_llt_.rcond() >= s.r_min_rcond) && !(scaled_rcond() >= s.r_min_rcond)) {
      fail(result, RiccatiStatus::kRNotSymmetricPd, "R is singular to working precision");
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
  rinv_bt_.resize(m, n);  // B^T, by plain loops (Eigen's transposed assignment costs more here)
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < m; ++k) rinv_bt_(k, i) = p.B(i, k);
  }
  lower_solve(r_llt_.matrixLLT(), rinv_bt_);
  g_.resize(n, n);
  detail::with_static_size<2, 3, 4, 6>(
      static_cast<int>(n), [&](auto size) { gram_sized<decltype(size)::value>(rinv_bt_, g_); });
  if (!all_finite(g_)) {  // B = 1e200: G overflows, and every test after it would misread
    fail(result, RiccatiStatus::kInputNotFinite,
         "G = B R^-1 B^T overflows (entries beyond 1.8e308): rescale the inputs");
    return false;
  }
  // A warm start X0 with A - G X0 Hurwitz is a stabilising feedback: it certifies stabilisability.
  warm_lyapunov_ready_ = false;
  operator_reused_ = false;
  // A direct backend needs no warm-start test when A is known Hurwitz (nothing to certify).
  const bool warm_start_useful = uses_warm_start() || !(a_known && a_hurwitz_);
  if (warm_start != nullptr && warm_start_useful) {
    warm_.resize(n, n);
    ac_.resize(n, n);
    detail::with_static_size<2, 3, 4, 6>(static_cast<int>(n), [&](auto size) {
      warm_closed_loop_sized<decltype(size)::value>(p.A, g_, *warm_start, warm_, ac_);
    });
    if (s.max_reused_chord_rate > 0.0 && operator_reusable_ && p_.rows() == n &&
        last_chord_rate_ <= s.max_reused_chord_rate && lyapunov_inequality_holds()) {
      warm_lyapunov_ready_ = operator_reused_ = true;
      result.warm_started = true;
      return true;
    }
    operator_reusable_ = false;
    if (closed_loop_hurwitz()) {
      operator_reusable_ = warm_lyapunov_ready_;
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

bool RiccatiSolver::closed_loop_hurwitz() {
  const Eigen::Index n = ac_.rows();
  if (n <= settings_.kronecker_max_n) {
    // Lyapunov's theorem with the inertia theorem: if Ac^T P + P Ac = -(I - E) with ||E|| < 1,
    // then P is regular and P > 0 iff Ac is Hurwitz. The computed P is accepted when its
    // residual, plus a bound on the rounding of computing it, is at most 1/2, and then
    // |lambda(P)| >= 1 / (4 ||Ac||) whichever its sign, which Cholesky resolves while
    // ||Ac|| ||P|| stays far below 1/eps. Otherwise the test is inconclusive: eigenvalues decide.
    if (warm_lyapunov_.settings().kronecker_max_n != settings_.kronecker_max_n ||
        warm_lyapunov_.settings().estimate_rcond) {
      LyapunovSettings ls;
      ls.kronecker_max_n = settings_.kronecker_max_n;
      ls.estimate_rcond = false;
      warm_lyapunov_ = LyapunovSolver(ls);
    }
    if (identity_.rows() != n) identity_ = Eigen::MatrixXd::Identity(n, n);
    if (warm_lyapunov_.solve(ac_, identity_, p_) == LyapunovStatus::kSuccess) {
      form_lyapunov_sum();
      residual_ += identity_;
      const double size = norm1(ac_) * norm1(p_);
      constexpr double kEps = std::numeric_limits<double>::epsilon();
      if (size <= 1e12 && norm1(residual_) + 4.0 * double(n) * kEps * size <= 0.5) {
        warm_lyapunov_ready_ = true;
        p_llt_.compute(p_);
        return p_llt_.info() == Eigen::Success;
      }
    }
  }
  return closed_loop_schur_.compute(ac_, false) && closed_loop_schur_.spectral_abscissa() < 0.0;
}

void RiccatiSolver::form_lyapunov_sum() {
  const Eigen::Index n = ac_.rows();
  work_.resize(n, n);
  residual_.resize(n, n);
  work_.noalias() = p_.lazyProduct(ac_);
  residual_ = work_ + work_.transpose();
}

namespace {
// Does the symmetric n x n matrix m (column-major, its lower triangle read) have a Cholesky
// factor, every pivot positive? Overwrites m. Plain loops: Eigen's LLT cost five times as many
// instructions at n = 4 (the warm-start test and the certificate of every SDRE sample).
template <int kN>
bool cholesky_succeeds(double* m, int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  for (int j = 0; j < n; ++j) {
    double pivot = m[j + j * n];
    for (int k = 0; k < j; ++k) pivot -= m[j + k * n] * m[j + k * n];
    if (!(pivot > 0.0)) return false;  // also NaN
    const double root = std::sqrt(pivot);
    m[j + j * n] = root;
    for (int i = j + 1; i < n; ++i) {
      double v = m[i + j * n];
      for (int k = 0; k < j; ++k) v -= m[i + k * n] * m[j + k * n];
      m[i + j * n] = v / root;
    }
  }
  return true;
}
}  // namespace

bool RiccatiSolver::lyapunov_inequality_holds() {
  const Eigen::Index n = ac_.rows();
  // Forming P Ac and the sum errs by at most about 2 (n + 2) eps ||P|| ||Ac|| in norm, and
  // Cholesky's backward error is of the same order: a margin of 8 (n + 2) eps ||P|| ||Ac|| on
  // the diagonal keeps the test a proof.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double margin = 8.0 * double(n + 2) * kEps * norm1(p_) * norm1(ac_);
  bool holds = false;
  // At the SDRE loop's sizes on fixed-size copies (this runs at nearly every sample).
  detail::with_static_size<2, 3, 4>(static_cast<int>(n), [&](auto size) {
    constexpr int kN = decltype(size)::value;
    if constexpr (kN > 0) {
      using Fixed = Eigen::Matrix<double, kN, kN>;
      const Eigen::Map<const Fixed> p(p_.data()), ac(ac_.data());
      const Fixed p_ac = p.lazyProduct(ac);
      Fixed minus_sum = -(p_ac + p_ac.transpose());
      minus_sum.diagonal().array() -= margin;
      holds = cholesky_succeeds<kN>(minus_sum.data(), kN);
    } else {
      form_lyapunov_sum();
      residual_ = -residual_;
      residual_.diagonal().array() -= margin;
      holds = cholesky_succeeds<0>(residual_.data(), static_cast<int>(n));
    }
  });
  return holds;
}

void RiccatiSolver::remember_a(const Eigen::Ref<const Eigen::MatrixXd>& a, bool hurwitz) {
  if (!settings_.cache_validation) return;
  a_seen_ = a;
  a_hurwitz_ = hurwitz;
  a_seen_valid_ = true;
}

void RiccatiSolver::finish(const PreparedCare& care, RiccatiResult& result,
                           const double* known_eigenvalues_real,
                           const double* known_eigenvalues_imag, double known_residual) {
  const RiccatiProblem& p = *care.problem;
  result.residual = std::isnan(known_residual)
                        ? care_residual(p.A, g_, p.Q, result.X, residual_, work_, care.norm_q)
                        : known_residual;
  // K = R^{-1} B^T X = L^{-T} (L^{-1} B^T) X.
  result.K.noalias() = rinv_bt_.lazyProduct(result.X);
  lower_transposed_solve(r_llt_.matrixLLT(), result.K);
  if (!(result.residual <= settings_.max_accepted_residual)) {
    std::ostringstream msg;
    msg << "normalised residual " << result.residual << " exceeds "
        << settings_.max_accepted_residual;
    result.status = RiccatiStatus::kNoConvergence;
    result.detail = msg.str();
    return;
  }
  // Neither the loop's settings (no eigenvalues) nor the Hamiltonian's stable eigenvalues (stable
  // by construction, whatever X came out of them: review) show that A - G X is Hurwitz.
  if (!settings_.compute_closed_loop_eigenvalues || known_eigenvalues_real != nullptr) {
    if (!lyapunov_proves_hurwitz(p.A, g_, result.X, care.norm_a, care.norm_g, certificate_)) {
      ac_ = p.A;
      ac_.noalias() -= g_.lazyProduct(result.X);
      if (!closed_loop_schur_.compute(ac_, false)) {
        result.status = RiccatiStatus::kNoConvergence;
        result.detail = "the eigenvalues of the closed loop could not be computed";
        return;
      }
      const double abscissa = closed_loop_schur_.spectral_abscissa();
      if (!(abscissa < 0.0)) {
        not_stabilising(result, abscissa);
        return;
      }
    }
  }
  if (!settings_.compute_closed_loop_eigenvalues) {
    result.closed_loop_eigenvalues.resize(0);
    return;
  }
  const int n = care.n;
  if (result.closed_loop_eigenvalues.size() != n) result.closed_loop_eigenvalues.resize(n);
  double abscissa = -std::numeric_limits<double>::infinity();
  if (known_eigenvalues_real != nullptr) {
    for (int i = 0; i < n; ++i) {
      result.closed_loop_eigenvalues(i) = {known_eigenvalues_real[i], known_eigenvalues_imag[i]};
      abscissa = std::max(abscissa, known_eigenvalues_real[i]);
    }
  } else {
    ac_ = p.A;
    ac_.noalias() -= g_.lazyProduct(result.X);
    const bool hinted = result.warm_started && closed_loop_hints_.count > 0 &&
                        closed_loop_hints_.leading_deflations == n;
    if (!closed_loop_schur_.compute(ac_, false, hinted ? &closed_loop_hints_ : nullptr)) {
      closed_loop_hints_.count = 0;
      result.status = RiccatiStatus::kNoConvergence;
      result.detail = "the eigenvalues of the closed loop could not be computed";
      return;
    }
    remember_closed_loop_eigenvalues();
    for (int i = 0; i < n; ++i) {
      result.closed_loop_eigenvalues(i) = {closed_loop_schur_.eigenvalues_real()(i),
                                           closed_loop_schur_.eigenvalues_imag()(i)};
    }
    abscissa = closed_loop_schur_.spectral_abscissa();
  }
  if (!(abscissa < 0.0)) not_stabilising(result, abscissa);
}

void RiccatiSolver::not_stabilising(RiccatiResult& result, double abscissa) const {
  std::ostringstream msg;
  msg << "the computed X is not stabilising (spectral abscissa of A - G X " << abscissa << ")";
  result.status = RiccatiStatus::kNoConvergence;
  result.detail = msg.str();
}

namespace {
// lyapunov_proves_hurwitz, written once, with the size fixed at compile time where it is one of
// the SDRE loop's (0: run-time size, on the workspace's buffers), as care_residual_body.
template <int kN>
bool lyapunov_proves_hurwitz_body(const double* a, Eigen::Index lda, const double* g,
                                  const double* x, int runtime_n, double norm_a, double norm_g,
                                  HurwitzCertificateWorkspace& workspace) {
  const int n = kN > 0 ? kN : runtime_n;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  std::array<double, (kN > 0 ? kN * kN : 1)> local_m{}, local_ac{}, local_x_ac{};
  if constexpr (kN == 0) {
    workspace.m.resize(n * n);
    workspace.ac.resize(n * n);
    workspace.x_ac.resize(n * n);
  }
  double* m = kN > 0 ? local_m.data() : workspace.m.data();
  double* ac = kN > 0 ? local_ac.data() : workspace.ac.data();
  double* x_ac = kN > 0 ? local_x_ac.data() : workspace.x_ac.data();
  double norm_x = 0.0;
  for (int j = 0; j < n; ++j) {
    double column = 0.0;
    for (int i = 0; i < n; ++i) column += std::abs(x[i + j * n]);
    norm_x = std::max(norm_x, column);
  }
  const double unit = 8.0 * double(n + 2) * kEps * norm_x;
  for (int k = 0; k < n * n; ++k) m[k] = x[k];
  for (int i = 0; i < n; ++i) m[i + i * n] -= unit;
  if (!cholesky_succeeds<kN>(m, n)) return false;
  double norm_ac = 0.0;
  for (int j = 0; j < n; ++j) {  // Ac = A - G X
    for (int i = 0; i < n; ++i) ac[i + j * n] = a[i + j * lda];
    for (int k = 0; k < n; ++k) {
      const double xkj = x[k + j * n];
      for (int i = 0; i < n; ++i) ac[i + j * n] -= g[i + k * n] * xkj;
    }
    double column = 0.0;
    for (int i = 0; i < n; ++i) column += std::abs(ac[i + j * n]);
    norm_ac = std::max(norm_ac, column);
  }
  for (int j = 0; j < n; ++j) {  // X Ac
    for (int i = 0; i < n; ++i) x_ac[i + j * n] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double akj = ac[k + j * n];
      for (int i = 0; i < n; ++i) x_ac[i + j * n] += x[i + k * n] * akj;
    }
  }
  const double margin = unit * (norm_a + norm_g * norm_x + norm_ac);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m[i + j * n] = -(x_ac[i + j * n] + x_ac[j + i * n]);
  for (int i = 0; i < n; ++i) m[i + i * n] -= margin;
  return cholesky_succeeds<kN>(m, n);
}
}  // namespace

bool lyapunov_proves_hurwitz(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::MatrixXd& g,
                             const Eigen::MatrixXd& x, double norm_a, double norm_g,
                             HurwitzCertificateWorkspace& workspace) {
  // V(z) = z^T X z with X > 0 and Ac^T X + X Ac < 0 proves Ac = A - G X Hurwitz (Lyapunov). The
  // stabilising solution with Q > 0 passes: X > 0 and, by the CARE, Ac^T X + X Ac = -(Q + X G X)
  // up to the residual. Forming Ac and X Ac errs by at most about (n + 2) eps ||X|| (||A|| +
  // ||G|| ||X|| + ||Ac||) in norm, Cholesky's backward error is of that order: the margin of
  // 8 times that keeps a pass a proof, and X is factored less 8 (n + 2) eps ||X|| I, so that a
  // Cholesky of rounding size cannot pass an X with a tiny negative eigenvalue. A fail (Q
  // singular, or not stabilising) is inconclusive.
  const int n = static_cast<int>(x.rows());
  bool holds = false;
  detail::with_static_size<2, 3, 4>(n, [&](auto size) {
    holds = lyapunov_proves_hurwitz_body<size()>(a.data(), a.outerStride(), g.data(), x.data(), n,
                                                 norm_a, norm_g, workspace);
  });
  return holds;
}

// Pairs for RealSchur: a complex pair as it is, real eigenvalues two by two in their order (an
// odd one out with itself), all in the leading group.
void RiccatiSolver::remember_closed_loop_eigenvalues() {
  const Eigen::VectorXd& wr = closed_loop_schur_.eigenvalues_real();
  const Eigen::VectorXd& wi = closed_loop_schur_.eigenvalues_imag();
  const int n = static_cast<int>(wr.size());
  Eigen::VectorXcd& values = closed_loop_hints_.values;
  if (values.size() < n + 1) values.resize(n + 1);
  int count = 0;
  int pending_real = -1;
  for (int i = 0; i < n; ++i) {
    if (wi(i) != 0.0) {
      values(2 * count) = {wr(i), wi(i)};
      values(2 * count + 1) = {wr(i + 1), wi(i + 1)};
      ++count;
      ++i;
    } else if (pending_real < 0) {
      pending_real = i;
    } else {
      values(2 * count) = wr(pending_real);
      values(2 * count + 1) = wr(i);
      ++count;
      pending_real = -1;
    }
  }
  if (pending_real >= 0) {
    values(2 * count) = values(2 * count + 1) = wr(pending_real);
    ++count;
  }
  closed_loop_hints_.count = closed_loop_hints_.leading = count;
  closed_loop_hints_.leading_deflations = n;
}

std::vector<std::string> riccati_solver_names() {
  std::vector<std::string> names;
  for (const RegistryEntry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

namespace {

const RegistryEntry* registry_entry(std::string_view name) {
  for (const RegistryEntry& e : kRegistry) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

bool riccati_solver_uses_plugin(std::string_view name) {
  const RegistryEntry* e = registry_entry(name);
  return e != nullptr && e->uses_plugin;
}

std::unique_ptr<RiccatiSolver> make_riccati_solver(std::string_view name,
                                                   RiccatiSettings settings) {
  if (const RegistryEntry* e = registry_entry(name)) return e->make(settings);
  std::string known;
  for (const RegistryEntry& e : kRegistry)
    known += (known.empty() ? "'" : ", '") + std::string(e.name) + "'";
  throw std::invalid_argument("unknown Riccati backend '" + std::string(name) +
                              "': known backends are " + known);
}

}  // namespace sdre
