#include "solvers/lyapunov.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/detail/lapack.hpp"
#include "solvers/detail/simd_clones.hpp"
#include "solvers/detail/static_size.hpp"

namespace sdre {
namespace {

// Position of the symmetric unknown or equation (k, l) in the Kronecker system.
constexpr int sym_index(int k, int l) { return k <= l ? l * (l + 1) / 2 + k : k * (k + 1) / 2 + l; }

// The symmetric Kronecker form of Ac^T Y + Y Ac = -W. Unknown (k, l), k <= l, stored at index
// l (l + 1) / 2 + k; equation (i, j), i <= j, likewise:
// sum_k Ac(k, i) Y(k, j) + sum_k Y(i, k) Ac(k, j) = -W(i, j).
template <int kN>
void assemble_kronecker(const Eigen::Ref<const Eigen::MatrixXd>& ac,
                        const Eigen::Ref<const Eigen::MatrixXd>& w, Eigen::MatrixXd& m,
                        Eigen::MatrixXd& rhs, int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  m.setZero();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      const int row = sym_index(i, j);
      for (int k = 0; k < n; ++k) {
        m(row, sym_index(k, j)) += ac(k, i);
        m(row, sym_index(i, k)) += ac(k, j);
      }
      rhs(row, 0) = -w(i, j);
    }
  }
}

// The symmetric unknowns of Y in and out of the Kronecker vector (index sym_index(i, j)).
template <int kN>
void pack_symmetric(const Eigen::Ref<const Eigen::MatrixXd>& w, double* v, int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) v[sym_index(i, j)] = -w(i, j);
}

template <int kN>
void unpack_symmetric(const double* v, Eigen::MatrixXd& y, int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  double* out = y.data();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) out[i + j * n] = out[j + i * n] = v[sym_index(i, j)];
}

// out = M v for the inverse M (unknowns x unknowns, column-major) of the symmetric Kronecker
// system, each entry summed over the columns in order. __restrict keeps out in registers where
// the size is fixed (kUnknowns > 0, else `unknowns`).
template <int kUnknowns>
[[gnu::always_inline]] inline void inverse_product(const double* __restrict m,
                                                   const double* __restrict v,
                                                   double* __restrict out, int unknowns) {
  const int size = kUnknowns > 0 ? kUnknowns : unknowns;
  for (int i = 0; i < size; ++i) out[i] = 0.0;
  for (int j = 0; j < size; ++j) {
    const double vj = v[j];
    for (int i = 0; i < size; ++i) out[i] += m[i + j * size] * vj;
  }
}

// The SDRE loop's size (n = 4: 10 unknowns) also for AVX2, four rows an instruction, with the
// same sums (no fused multiply-add).
SDRE_SIMD_CLONES void inverse_product10(const double* __restrict m, const double* __restrict v,
                                        double* __restrict out) {
  inverse_product<10>(m, v, out, 10);
}

}  // namespace

void LyapunovSolver::resize(int n) {
  if (n == n_) return;
  n_ = n;
  resolves_ = 0;
  t_.resize(n, n);
  u_.resize(n, n);
  c_.resize(n, n);
  tmp_.resize(n, n);
  schur_.resize(n);
  const int m = n * (n + 1) / 2;
  lu_.resize(m);
  rhs_.resize(m, 1);
  packed_.resize(m);
}

LyapunovStatus LyapunovSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& ac,
                                     const Eigen::Ref<const Eigen::MatrixXd>& w,
                                     Eigen::MatrixXd& y) {
  if (ac.rows() != ac.cols() || w.rows() != ac.rows() || w.cols() != ac.cols()) {
    throw std::invalid_argument("LyapunovSolver::solve: Ac and W must be square of one size, got " +
                                std::to_string(ac.rows()) + "x" + std::to_string(ac.cols()) +
                                " and " + std::to_string(w.rows()) + "x" +
                                std::to_string(w.cols()));
  }
  const int n = static_cast<int>(ac.rows());
  const bool kronecker =
      settings_.method == LyapunovMethod::kKronecker ||
      (settings_.method == LyapunovMethod::kAuto && n <= settings_.kronecker_max_n);
  last_kronecker_ = kronecker;
  if (kronecker) return solve_kronecker(ac, w, y);
  const LyapunovStatus status = factorize(ac);
  if (status != LyapunovStatus::kSuccess) return status;
  return solve_factorized(w, y);
}

LyapunovStatus LyapunovSolver::factorize(const Eigen::Ref<const Eigen::MatrixXd>& ac) {
  resize(static_cast<int>(ac.rows()));
  if (!schur_.compute(ac, true)) return LyapunovStatus::kSchurFailed;
  t_ = schur_.t();
  u_ = schur_.u();
  return LyapunovStatus::kSuccess;
}

void LyapunovSolver::set_schur(const Eigen::Ref<const Eigen::MatrixXd>& t,
                               const Eigen::Ref<const Eigen::MatrixXd>& u) {
  if (t.rows() != t.cols() || u.rows() != t.rows() || u.cols() != t.cols()) {
    throw std::invalid_argument("LyapunovSolver::set_schur: T and U must be square of one size");
  }
  resize(static_cast<int>(t.rows()));
  t_ = t;
  u_ = u;
}

LyapunovStatus LyapunovSolver::solve_factorized(const Eigen::Ref<const Eigen::MatrixXd>& w,
                                                Eigen::MatrixXd& y) {
  const int n = n_;
  if (w.rows() != n || w.cols() != n) {
    throw std::invalid_argument("LyapunovSolver::solve_factorized: W must be " + std::to_string(n) +
                                "x" + std::to_string(n));
  }
  rcond_ = std::numeric_limits<double>::quiet_NaN();
  // C = -U^T W U
  tmp_.noalias() = w * u_;
  c_.noalias() = -u_.transpose() * tmp_;
  const int isgn = 1;
  double scale = 1.0;
  int info = 0;
  dtrsyl_("T", "N", &isgn, &n, &n, t_.data(), &n, t_.data(), &n, c_.data(), &n, &scale, &info, 1,
          1);
  if (info == 1 || !(scale > 0.0)) return LyapunovStatus::kSingular;
  if (scale != 1.0) c_ /= scale;
  tmp_.noalias() = u_ * c_;
  y.resize(n, n);
  y.noalias() = tmp_ * u_.transpose();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i) y(i, j) = y(j, i) = 0.5 * (y(i, j) + y(j, i));
  if (!y.allFinite()) return LyapunovStatus::kSingular;
  return LyapunovStatus::kSuccess;
}

double LyapunovSolver::rcond() {
  if (rcond_pending_) {
    rcond_ = lu_.rcond();  // exact once resolve() has formed the inverse
    rcond_pending_ = false;
  }
  return rcond_;
}

LyapunovStatus LyapunovSolver::resolve(const Eigen::Ref<const Eigen::MatrixXd>& w,
                                       Eigen::MatrixXd& y) {
  if (!last_kronecker_) return solve_factorized(w, y);
  const int n = n_, m = n * (n + 1) / 2;
  y.resize(n, n);
  // From the second resolve with one factorisation on, the product with the system's inverse
  // (formed once, m solves) instead of the triangular solves. A warm-started SDRE loop makes
  // about 4 resolves a sample and keeps a factorisation for about 9 samples.
  if (resolves_ < 2) ++resolves_;
  const bool by_inverse = resolves_ >= 2 && m <= kMaxInverseUnknowns;
  detail::with_static_size<2, 3, 4>(n, [&](auto size) {
    if (by_inverse) {
      constexpr int kN = decltype(size)::value;
      const int unknowns = kN > 0 ? kN * (kN + 1) / 2 : m;
      pack_symmetric<size()>(w, packed_.data(), n);
      const double* inverse = lu_.inverse().data();
      double* out = rhs_.data();
      if (unknowns == 10) {
        inverse_product10(inverse, packed_.data(), out);
      } else {
        inverse_product<0>(inverse, packed_.data(), out, unknowns);
      }
    } else {
      pack_symmetric<size()>(w, rhs_.data(), n);
      lu_.solve(rhs_);
    }
    unpack_symmetric<size()>(rhs_.data(), y, n);
  });
  return y.allFinite() ? LyapunovStatus::kSuccess : LyapunovStatus::kSingular;
}

LyapunovStatus LyapunovSolver::solve_kronecker(const Eigen::Ref<const Eigen::MatrixXd>& ac,
                                               const Eigen::Ref<const Eigen::MatrixXd>& w,
                                               Eigen::MatrixXd& y) {
  const int n = static_cast<int>(ac.rows());
  resize(n);
  detail::with_static_size<2, 3, 4>(
      n, [&](auto size) { assemble_kronecker<size()>(ac, w, lu_.lu(), rhs_, n); });
  const bool ok = lu_.factorize_in_place();
  resolves_ = 0;
  rcond_pending_ = false;
  if (settings_.estimate_rcond || !ok) {
    rcond_ = ok ? lu_.rcond() : 0.0;
    if (!ok || rcond_ < settings_.min_rcond) return LyapunovStatus::kSingular;
  } else {
    rcond_pending_ = true;
  }
  lu_.solve(rhs_);
  y.resize(n, n);
  detail::with_static_size<2, 3, 4>(
      n, [&](auto size) { unpack_symmetric<size()>(rhs_.data(), y, n); });
  if (!y.allFinite()) return LyapunovStatus::kSingular;
  return LyapunovStatus::kSuccess;
}

}  // namespace sdre
