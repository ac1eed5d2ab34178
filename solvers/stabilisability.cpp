#include "solvers/stabilisability.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sdre {

void StabilisabilityTest::resize(int n, int m) {
  if (n == n_ && m == m_) return;
  n_ = n;
  m_ = m;
  a_.resize(n, n);
  b_.resize(n, m);
  d_.resize(n);
  v_.resize(n);
  norms_.resize(std::max(n, m));
  perm_.assign(std::max(n, m), 0);
}

const StabilisabilityReport& StabilisabilityTest::check(
    const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != a.cols() || b.rows() != a.rows()) {
    throw std::invalid_argument("stabilisability test: A must be n x n and B n x m, got A " +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", B " +
                                std::to_string(b.rows()) + "x" + std::to_string(b.cols()));
  }
  report_ = StabilisabilityReport{};
  const int n = static_cast<int>(a.rows());
  report_.controllable_dimension = n;
  if (n == 0) return report_;
  if (!schur_.compute(a, false)) {
    report_.eigenvalues_converged = false;
    report_.stabilisable = false;
    return report_;
  }
  const double norm_a = a.cwiseAbs().colwise().sum().maxCoeff();
  const double margin = settings_.margin_tolerance * std::max(1.0, norm_a);
  if (schur_.spectral_abscissa() < -margin) {  // Hurwitz: nothing needs reaching
    report_.a_hurwitz = true;
    return report_;
  }
  return check_staircase(a, b);
}

const StabilisabilityReport& StabilisabilityTest::check_staircase(
    const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != a.cols() || b.rows() != a.rows()) {
    throw std::invalid_argument("stabilisability test: A must be n x n and B n x m");
  }
  report_ = StabilisabilityReport{};
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(b.cols());
  report_.controllable_dimension = 0;
  if (n == 0) return report_;
  resize(n, m);
  a_ = a;
  b_ = b;
  const double norm_a = a.cwiseAbs().colwise().sum().maxCoeff();
  const double margin = settings_.margin_tolerance * std::max(1.0, norm_a);
  // Balance: state i scaled by f (row i of [A, B] times f, column i of A over f) so that the
  // off-diagonal row and column norms agree, f a power of 2; then unit columns of B.
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const double diag = a_(i, i);
      const double c = std::sqrt(std::max(0.0, a_.col(i).squaredNorm() - diag * diag));
      const double r =
          std::sqrt(std::max(0.0, a_.row(i).squaredNorm() - diag * diag) + b_.row(i).squaredNorm());
      if (!(c > 0.0) || !(r > 0.0)) continue;
      const double e = std::round(0.5 * std::log2(c / r));
      if (e == 0.0) continue;
      const double f = std::exp2(e);
      a_.row(i) *= f;
      b_.row(i) *= f;
      a_.col(i) /= f;
      changed = true;
    }
    if (!changed) break;
  }
  for (int j = 0; j < m; ++j) {
    const double c = b_.col(j).stableNorm();  // norm() overflows at entries of 1e155
    if (c > 0.0) b_.col(j) *= std::exp2(-std::round(std::log2(c)));
  }
  const double tol = settings_.rank_tolerance * std::max(a_.norm(), b_.norm());
  // Staircase. The block to reduce is B (step 0), then the columns [prev, k) of A below row k.
  int k = 0, prev = -1;
  double discarded = 0.0;
  while (k < n) {
    Eigen::MatrixXd& blk = (prev < 0) ? b_ : a_;
    const int c0 = (prev < 0) ? 0 : prev;
    const int cols = (prev < 0) ? m : k - prev;
    for (int j = 0; j < cols; ++j) perm_[j] = c0 + j;
    int r = 0;
    double remaining = 0.0;
    while (k + r < n && r < cols) {
      // Pivot: the unprocessed column with the largest norm in rows k + r .. n - 1.
      int best = r;
      double best_norm = -1.0;
      for (int j = r; j < cols; ++j) {
        const double v = blk.col(perm_[j]).segment(k + r, n - k - r).norm();
        if (v > best_norm) {
          best_norm = v;
          best = j;
        }
      }
      if (best_norm <= tol) {
        remaining = best_norm;
        break;
      }
      std::swap(perm_[r], perm_[best]);
      const int row = k + r, len = n - row;
      // Householder v with H x = -sign(x0) ||x|| e0, H = I - 2 v v^T / (v^T v).
      auto x = blk.col(perm_[r]).segment(row, len);
      v_.head(len) = x;
      const double alpha = x(0) >= 0 ? -best_norm : best_norm;
      v_(0) -= alpha;
      const double vtv = v_.head(len).squaredNorm();
      if (vtv > 0.0) {
        const double beta = 2.0 / vtv;
        auto v = v_.head(len);
        // Left on the block's matrix (rows row..n-1, every column), right on A (columns row..).
        if (prev < 0) {
          for (int j = 0; j < m; ++j) {
            const double s = beta * v.dot(b_.col(j).segment(row, len));
            b_.col(j).segment(row, len) -= s * v;
          }
        }
        for (int j = 0; j < n; ++j) {
          const double s = beta * v.dot(a_.col(j).segment(row, len));
          a_.col(j).segment(row, len) -= s * v;
        }
        for (int i = 0; i < n; ++i) {
          const double s = beta * a_.row(i).segment(row, len).dot(v.transpose());
          a_.row(i).segment(row, len) -= s * v.transpose();
        }
      }
      ++r;
    }
    if (r < cols && k + r < n) {
      // What the rank decision neglected, if it did not stop because the block ran out of rows.
      if (remaining == 0.0) {
        for (int j = r; j < cols; ++j)
          remaining = std::max(remaining, blk.col(perm_[j]).segment(k + r, n - k - r).norm());
      }
      discarded = std::max(discarded, remaining);
    }
    if (r == 0) break;
    prev = k;
    k += r;
  }
  report_.controllable_dimension = k;
  const double scale = std::max(a_.norm(), b_.norm());
  report_.weakest_sigma = scale > 0.0 ? discarded / scale : 0.0;
  if (k == n) return report_;
  const int nu = n - k;
  if (!schur_.compute(a_.bottomRightCorner(nu, nu), false)) {
    report_.eigenvalues_converged = false;
    report_.stabilisable = false;
    return report_;
  }
  report_.tested_modes = nu;
  int worst = 0;
  for (int i = 0; i < nu; ++i)
    if (schur_.eigenvalues_real()(i) > schur_.eigenvalues_real()(worst)) worst = i;
  report_.weakest_mode = {schur_.eigenvalues_real()(worst),
                          std::abs(schur_.eigenvalues_imag()(worst))};
  if (report_.weakest_mode.real() >= -margin) report_.stabilisable = false;
  return report_;
}

bool is_stabilisable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& b, StabilisabilitySettings settings) {
  StabilisabilityTest test(settings);
  return test.check(a, b).stabilisable;
}

}  // namespace sdre
