#include "solvers/detail/small_lu.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "solvers/detail/static_size.hpp"

namespace sdre::detail {

void SmallLu::resize(int n) {
  if (n == n_) return;
  n_ = n;
  lu_.resize(n, n);
  piv_.assign(n, 0);
  x_.resize(n);
  y_.resize(n);
  inverse_pivots_.resize(n);
  if (n <= kPreallocatedInverse) inverse_.resize(n, n);
  inverse_formed_ = false;
}

bool SmallLu::factorize(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  resize(static_cast<int>(a.rows()));
  lu_ = a;
  return factorize_in_place();
}

namespace {

// The Kronecker systems of Lyapunov equations with n = 2, 3, 4 states and the U11 of n = 4.
template <class F>
void with_lu_size(int n, F&& f) {
  with_static_size<3, 4, 6, 10>(n, std::forward<F>(f));
}

// Also stores the reciprocals of U's diagonal (inverse_pivots): the solves multiply instead of
// dividing, and the divisions are what their dependency chain waits on.
template <int kN>
bool factorize_kernel(double* a, int* piv, double* inverse_pivots, int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  bool singular = false;
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(a[k + k * n]);
    for (int i = k + 1; i < n; ++i) {
      const double v = std::abs(a[i + k * n]);
      if (v > best) {
        best = v;
        p = i;
      }
    }
    piv[k] = p;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(a[k + j * n], a[p + j * n]);
    const double pivot = a[k + k * n];
    const double inv = 1.0 / pivot;  // +-inf for a zero pivot: a solve then is not finite either
    inverse_pivots[k] = inv;
    if (pivot == 0.0) {
      singular = true;
      continue;
    }
    for (int i = k + 1; i < n; ++i) a[i + k * n] *= inv;
    for (int j = k + 1; j < n; ++j) {
      const double akj = a[k + j * n];
      for (int i = k + 1; i < n; ++i) a[i + j * n] -= a[i + k * n] * akj;
    }
  }
  return !singular;
}

template <int kN>
void solve_kernel(const double* a, const int* piv, const double* inverse_pivots, double* x,
                  int runtime_n) {
  const int n = kN > 0 ? kN : runtime_n;
  for (int k = 0; k < n; ++k)
    if (piv[k] != k) std::swap(x[k], x[piv[k]]);
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int i = j + 1; i < n; ++i) x[i] -= a[i + j * n] * xj;
  }
  for (int j = n - 1; j >= 0; --j) {
    x[j] *= inverse_pivots[j];
    const double xj = x[j];
    for (int i = 0; i < j; ++i) x[i] -= a[i + j * n] * xj;
  }
}

// solve_kernel on kColumns right-hand sides at once, in a local array: each column's
// substitutions are a chain of dependent multiply-subtracts, and one column after another, in
// place, the solves had 2.4 % of a 1 s run's instructions and 3.6 % of its main thread's time
// (callgrind; perf, fourteenth session), while the chains of different columns are independent
// and overlap. Every entry gets solve_kernel's operations
// in its order: the same result to the bit.
constexpr int kColumns = 4;

template <int kN>
void solve_block_kernel(const double* __restrict a, const int* __restrict piv,
                        const double* __restrict inverse_pivots, double* __restrict b,
                        Eigen::Index ldb) {
  double x[kColumns][kN];
  for (int c = 0; c < kColumns; ++c)
    for (int i = 0; i < kN; ++i) x[c][i] = b[i + c * ldb];
  for (int k = 0; k < kN; ++k)
    if (piv[k] != k)
      for (auto& column : x) std::swap(column[k], column[piv[k]]);
  for (int j = 0; j < kN; ++j) {
    for (int i = j + 1; i < kN; ++i) {
      const double aij = a[i + j * kN];
      for (auto& column : x) column[i] -= aij * column[j];
    }
  }
  for (int j = kN - 1; j >= 0; --j) {
    for (auto& column : x) column[j] *= inverse_pivots[j];
    for (int i = 0; i < j; ++i) {
      const double aij = a[i + j * kN];
      for (auto& column : x) column[i] -= aij * column[j];
    }
  }
  for (int c = 0; c < kColumns; ++c)
    for (int i = 0; i < kN; ++i) b[i + c * ldb] = x[c][i];
}

}  // namespace

bool SmallLu::factorize_in_place() {
  const int n = n_;
  double* a = lu_.data();
  norm1_ = 0.0;
  for (int j = 0; j < n; ++j) {
    double c = 0.0;
    for (int i = 0; i < n; ++i) c += std::abs(a[i + j * n]);
    norm1_ = std::max(norm1_, c);
  }
  with_lu_size(n, [&](auto size) {
    singular_ = !factorize_kernel<size()>(a, piv_.data(), inverse_pivots_.data(), n);
  });
  inverse_formed_ = false;
  return !singular_;
}

void SmallLu::form_inverse() {
  if (inverse_.rows() != n_) inverse_.resize(n_, n_);
  inverse_.setIdentity();
  solve(inverse_);
  inverse_formed_ = true;
}

void SmallLu::solve(Eigen::Ref<Eigen::MatrixXd> b) const {
  const int n = n_;
  with_lu_size(n, [&](auto size) {
    Eigen::Index c = 0;
    if constexpr (size() > 0) {
      for (; c + kColumns <= b.cols(); c += kColumns) {
        solve_block_kernel<size()>(lu_.data(), piv_.data(), inverse_pivots_.data(), b.col(c).data(),
                                   b.outerStride());
      }
    }
    for (; c < b.cols(); ++c)
      solve_kernel<size()>(lu_.data(), piv_.data(), inverse_pivots_.data(), b.col(c).data(), n);
  });
}

void SmallLu::solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const {
  const int n = n_;
  const double* a = lu_.data();
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    double* x = b.col(c).data();
    // U^T z = b
    for (int j = 0; j < n; ++j) {
      double s = x[j];
      for (int i = 0; i < j; ++i) s -= a[i + j * n] * x[i];
      x[j] = s * inverse_pivots_(j);
    }
    // L^T w = z
    for (int j = n - 1; j >= 0; --j) {
      double s = x[j];
      for (int i = j + 1; i < n; ++i) s -= a[i + j * n] * x[i];
      x[j] = s;
    }
    for (int k = n - 1; k >= 0; --k)
      if (piv_[k] != k) std::swap(x[k], x[piv_[k]]);
  }
}

double SmallLu::rcond() {
  const int n = n_;
  if (n == 0) return 1.0;
  if (singular_ || norm1_ == 0.0) return 0.0;
  if (n <= kExactRcondSize || inverse_formed_) {
    // A^{-1} from n solves: n^3 flops, fewer instructions than the estimator's solve pairs at
    // these sizes, and the exact value.
    const double inverse_norm = inverse().cwiseAbs().colwise().sum().maxCoeff();
    return std::isfinite(inverse_norm) ? 1.0 / (norm1_ * inverse_norm) : 0.0;
  }
  x_.setConstant(1.0 / n);
  double estimate = 0.0;
  for (int iteration = 0; iteration < 5; ++iteration) {
    y_ = x_;
    solve(y_);
    estimate = y_.lpNorm<1>();
    for (int i = 0; i < n; ++i) x_(i) = y_(i) >= 0.0 ? 1.0 : -1.0;
    solve_transposed(x_);
    Eigen::Index j = 0;
    const double zmax = x_.cwiseAbs().maxCoeff(&j);
    // Hager's stopping test ||z||_inf <= z^T x_old, where z^T x_old = sign(y)^T y = ||y||_1.
    if (zmax <= estimate) break;
    x_.setZero();
    x_(j) = 1.0;
  }
  // Higham's alternative lower bound guards against the estimator's worst cases.
  for (int i = 0; i < n; ++i)
    x_(i) = (i % 2 == 0 ? 1.0 : -1.0) * (1.0 + double(i) / std::max(1, n - 1));
  solve(x_);
  estimate = std::max(estimate, 2.0 * x_.lpNorm<1>() / (3.0 * n));
  if (!std::isfinite(estimate)) return 0.0;
  return 1.0 / (norm1_ * estimate);
}

}  // namespace sdre::detail
