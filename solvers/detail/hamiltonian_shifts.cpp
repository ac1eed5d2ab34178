#include "solvers/detail/hamiltonian_shifts.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/detail/static_size.hpp"

namespace sdre::detail {

void HamiltonianShifts::resize(int n) {
  if (n == n_) return;
  n_ = n;
  w_.resize(2 * n, 2 * n);
  w11_.resize(n, n);
  v_.resize(n);
  sums_.resize(2 * n);
  schur_.resize(n);
  pairs_.values.resize(2 * n + 2);  // (n + 1) / 2 unstable pairs at most, and their mirrors
  real_roots_.resize(n);
}

template <int kN, int kLength>
void HamiltonianShifts::reflect(int first, int runtime_length, int source_row, int column) {
  const int n = kN > 0 ? kN : n_, n2 = 2 * n;
  const int length = kLength > 0 ? kLength : runtime_length;
  double* __restrict w = w_.data();
  auto W = [=](int i, int j) -> double& { return w[i + j * n2]; };
  double* __restrict v = v_.data();
  double norm2 = 0.0;
  for (int i = 0; i < length; ++i) {
    v[i] = W(source_row + i, column);
    norm2 += v[i] * v[i];
  }
  if (norm2 == 0.0) return;
  const double alpha = v[0] > 0.0 ? -std::sqrt(norm2) : std::sqrt(norm2);
  v[0] -= alpha;
  // v^T v = norm2 - 2 alpha x0 + alpha^2 = -2 alpha v0, so beta = 2 / v^T v = -1 / (alpha v0).
  const double beta = -1.0 / (alpha * v[0]);
  double* __restrict f = sums_.data();
  for (const int offset : {0, n}) {
    const int r0 = offset + first;
    for (int c = 0; c < n2; ++c) {  // rows r0 .. r0 + length - 1: W <- P W
      double s = 0.0;
      for (int i = 0; i < length; ++i) s += v[i] * W(r0 + i, c);
      s *= beta;
      for (int i = 0; i < length; ++i) W(r0 + i, c) -= s * v[i];
    }
    for (int r = 0; r < n2; ++r) f[r] = 0.0;  // columns r0 ..: W <- W P, down contiguous columns
    for (int i = 0; i < length; ++i) {
      const double* col = &W(0, r0 + i);
      for (int r = 0; r < n2; ++r) f[r] += col[r] * v[i];
    }
    for (int i = 0; i < length; ++i) {
      double* col = &W(0, r0 + i);
      const double vi = beta * v[i];
      for (int r = 0; r < n2; ++r) col[r] -= f[r] * vi;
    }
  }
}

// W = H^2, then the PVL reduction (Van Loan's algorithm 1), column by column: a symplectic
// reflector clears W21's column j below row j + 1, a symplectic rotation of coordinates j + 1 and
// n + j + 1 clears W21(j + 1, j) into W11(j + 1, j), a second reflector clears W11's column j
// below the subdiagonal. W21 is skew-symmetric, so its row j is then zero too (up to rounding,
// which is ignored: only W11 is read). kN > 0: n known at compile time (detail/static_size.hpp).
template <int kN>
void HamiltonianShifts::reduce(const Eigen::Ref<const Eigen::MatrixXd>& h) {
  const int n = kN > 0 ? kN : n_, n2 = 2 * n;
  double* __restrict w = w_.data();
  auto W = [=](int i, int j) -> double& { return w[i + j * n2]; };
  for (int j = 0; j < n2; ++j) {
    double* column = &W(0, j);
    for (int i = 0; i < n2; ++i) column[i] = 0.0;
    for (int k = 0; k < n2; ++k) {
      const double h_kj = h(k, j);
      const double* h_k = h.data() + k * h.outerStride();
      for (int i = 0; i < n2; ++i) column[i] += h_k[i] * h_kj;
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    const int length = n - j - 1;
    // Fixed reflector lengths for n = 4 (3 and 2).
    auto reflect_from = [&](int source_row) {
      with_static_size<2, 3>(length, [&](auto size) {
        reflect<kN, decltype(size)::value>(j + 1, length, source_row, j);
      });
    };
    if (length >= 2) reflect_from(n + j + 1);
    const double a = W(j + 1, j), b = W(n + j + 1, j);
    const double r = std::hypot(a, b);
    if (r > 0.0) {
      const double c = a / r, s = b / r;
      for (int k = 0; k < n2; ++k) {
        const double u = W(j + 1, k), t = W(n + j + 1, k);
        W(j + 1, k) = c * u + s * t;
        W(n + j + 1, k) = c * t - s * u;
      }
      double* col_u = &W(0, j + 1);
      double* col_t = &W(0, n + j + 1);
      for (int k = 0; k < n2; ++k) {
        const double u = col_u[k], t = col_t[k];
        col_u[k] = c * u + s * t;
        col_t[k] = c * t - s * u;
      }
    }
    if (length >= 2) reflect_from(j + 1);
  }
}

bool HamiltonianShifts::compute(const Eigen::Ref<const Eigen::MatrixXd>& h) {
  if (h.rows() != h.cols() || h.rows() % 2 != 0) {
    throw std::invalid_argument("HamiltonianShifts: the matrix must be square of even size, got " +
                                std::to_string(h.rows()) + " x " + std::to_string(h.cols()));
  }
  const int n = static_cast<int>(h.rows()) / 2;
  resize(n);
  pairs_.count = pairs_.leading = pairs_.leading_deflations = 0;
  if (n == 0) return false;
  with_static_size<2, 3, 4>(n, [&](auto size) { reduce<decltype(size)::value>(h); });
  w11_ = w_.topLeftCorner(n, n);
  if (!w11_.allFinite() || !schur_.compute_hessenberg(w11_, false)) return false;
  // mu carries an absolute error of order eps ||W|| <= eps ||H||^2: a mu below 1e4 times that
  // has fewer than four correct digits and is not offered (its eigenvalues are then found with
  // the Francis shifts, as without hints). Nor is a real mu <= 0 (a pair on the imaginary axis).
  double norm_h = 0.0;
  for (int j = 0; j < 2 * n; ++j) norm_h = std::max(norm_h, h.col(j).cwiseAbs().sum());
  const double floor = 1e4 * std::numeric_limits<double>::epsilon() * norm_h * norm_h;
  // The unstable estimates first, as the leading group: a complex pair mu, conj(mu) gives
  // lambda = sqrt(mu) (real part >= 0) and the pair (lambda, conj(lambda)); the real sqrt(mu) of
  // a real mu > 0 are paired in increasing order (an odd one out with itself). The stable group
  // is their mirror image.
  const Eigen::VectorXd& wr = schur_.eigenvalues_real();
  const Eigen::VectorXd& wi = schur_.eigenvalues_imag();
  Eigen::VectorXcd& out = pairs_.values;
  int count = 0, reals = 0;
  for (int i = 0; i < n;) {
    const bool accurate = std::hypot(wr(i), wi(i)) > floor;
    if (wi(i) == 0.0) {
      if (accurate && wr(i) > 0.0) real_roots_(reals++) = std::sqrt(wr(i));
      ++i;
      continue;
    }
    if (accurate) {
      const std::complex<double> lambda = std::sqrt(std::complex<double>(wr(i), std::abs(wi(i))));
      out(2 * count) = lambda;
      out(2 * count + 1) = std::conj(lambda);
      ++count;
    }
    i += 2;
  }
  std::sort(real_roots_.data(), real_roots_.data() + reals);
  for (int i = 0; i < reals; i += 2) {
    out(2 * count) = real_roots_(i);
    out(2 * count + 1) = real_roots_(std::min(i + 1, reals - 1));
    ++count;
  }
  if (count == 0 || !out.head(2 * count).allFinite()) return false;  // count: unstable pairs
  for (int k = 0; k < 2 * count; ++k) out(2 * count + k) = -out(k);
  pairs_.count = 2 * count;
  pairs_.leading = count;
  pairs_.leading_deflations = n;
  return true;
}

}  // namespace sdre::detail
