#include "solvers/detail/schur_swap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "solvers/detail/standard_2x2.hpp"

namespace sdre::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // LAPACK dlamch('P')
constexpr double kSmallNumber = std::numeric_limits<double>::min() / kEps;

// A Householder reflector H = I - tau v v^T, v = (1, v[1], .., v[kLen-1]), with H x = (beta, 0..).
// The lengths (2 or 3) and block sizes are template parameters so that the loops unroll.
template <int kLen>
struct Reflector {
  double tau = 0.0;
  std::array<double, kLen> v{};
};

template <int kLen>
Reflector<kLen> make_reflector(const double* x) {
  Reflector<kLen> h;
  h.v[0] = 1.0;
  double scale = 0.0;  // sqrt of a sum of squares without overflow
  for (int i = 0; i < kLen; ++i) scale = std::max(scale, std::abs(x[i]));
  if (scale == 0.0) return h;  // tau = 0: H = I
  double tail = 0.0;
  for (int i = 1; i < kLen; ++i) tail += (x[i] / scale) * (x[i] / scale);
  if (tail == 0.0) return h;
  const double alpha = x[0] / scale;
  const double beta = -std::copysign(std::sqrt(alpha * alpha + tail), alpha);
  h.tau = (beta - alpha) / beta;
  for (int i = 1; i < kLen; ++i) h.v[i] = (x[i] / scale) / (alpha - beta);
  return h;
}

// Rows r .. r+kLen-1, columns c0 .. c1-1 of the column-major m: m <- H m.
template <int kLen>
void reflect_rows(const Reflector<kLen>& h, double* m, int ld, int r, int c0, int c1) {
  for (int j = c0; j < c1; ++j) {
    double* col = m + r + j * ld;
    double w = col[0];
    for (int i = 1; i < kLen; ++i) w += h.v[i] * col[i];
    w *= h.tau;
    for (int i = 0; i < kLen; ++i) col[i] -= w * h.v[i];
  }
}

// Columns c .. c+kLen-1, rows r0 .. r1-1: m <- m H.
template <int kLen>
void reflect_columns(const Reflector<kLen>& h, double* m, int ld, int c, int r0, int r1) {
  double* col0 = m + c * ld;
  for (int i = r0; i < r1; ++i) {
    double w = col0[i];
    for (int k = 1; k < kLen; ++k) w += h.v[k] * col0[i + k * ld];
    w *= h.tau;
    for (int k = 0; k < kLen; ++k) col0[i + k * ld] -= w * h.v[k];
  }
}

}  // namespace

void rotate_schur_pair(double* t, double* u, int n, int ld, int j, double cs, double sn) {
  for (int c = j + 2; c < n; ++c) {
    const double a = t[j + c * ld], b = t[j + 1 + c * ld];
    t[j + c * ld] = cs * a + sn * b;
    t[j + 1 + c * ld] = cs * b - sn * a;
  }
  for (int i = 0; i < j; ++i) {
    const double a = t[i + j * ld], b = t[i + (j + 1) * ld];
    t[i + j * ld] = cs * a + sn * b;
    t[i + (j + 1) * ld] = cs * b - sn * a;
  }
  if (u == nullptr) return;
  for (int i = 0; i < n; ++i) {
    const double a = u[i + j * ld], b = u[i + (j + 1) * ld];
    u[i + j * ld] = cs * a + sn * b;
    u[i + (j + 1) * ld] = cs * b - sn * a;
  }
}

namespace {

void standardise_block(double* t, double* u, int n, int ld, int j) {
  double wr1 = 0, wi1 = 0, wr2 = 0, wi2 = 0, cs = 1, sn = 0;
  standardise_2x2(t[j + j * ld], t[j + (j + 1) * ld], t[j + 1 + j * ld], t[j + 1 + (j + 1) * ld],
                  wr1, wi1, wr2, wi2, cs, sn);
  rotate_schur_pair(t, u, n, ld, j, cs, sn);
}

// Two 1x1 blocks: the rotation that zeroes the (2,1) entry of G T G^T (LAPACK dlartg's signs).
void swap_1x1(double* t, double* u, int n, int ld, int j1) {
  const double t11 = t[j1 + j1 * ld], t22 = t[j1 + 1 + (j1 + 1) * ld];
  const double f = t[j1 + (j1 + 1) * ld], g = t22 - t11;
  double cs = 1.0, sn = 0.0;
  if (f == 0.0) {
    cs = 0.0;
    sn = std::copysign(1.0, g);
  } else if (g != 0.0) {
    const double d = std::hypot(f, g);
    cs = std::abs(f) / d;
    sn = g / std::copysign(d, f);
  }
  rotate_schur_pair(t, u, n, ld, j1, cs, sn);
  t[j1 + j1 * ld] = t22;
  t[j1 + 1 + (j1 + 1) * ld] = t11;
}

// The swap with at least one 2x2 block (kP + kQ >= 3).
template <int kP, int kQ>
bool swap_with_2x2(double* t, double* u, int n, int ld, int j1) {
  const int p = kP, q = kQ, len = kP + kQ;
  auto T = [t, ld, j1](int i, int j) -> double& { return t[j1 + i + (j1 + j) * ld]; };
  // The block, and the threshold of dlaexc's acceptance test.
  // a_max and c_max: the diagonal blocks' largest entries, for dlasy2's smallest pivot below.
  std::array<double, 16> d{};
  double block_max = 0.0, a_max = 0.0, c_max = 0.0;
  for (int j = 0; j < len; ++j)
    for (int i = 0; i < len; ++i) {
      d[i + j * 4] = T(i, j);
      block_max = std::max(block_max, std::abs(T(i, j)));
      if (i < p && j < p) a_max = std::max(a_max, std::abs(T(i, j)));
      if (i >= p && j >= p) c_max = std::max(c_max, std::abs(T(i, j)));
    }
  const double threshold = std::max(10.0 * kEps * block_max, kSmallNumber);

  // A X - X C = B as a (pq) x (pq) system (I_q (x) A - C^T (x) I_p) vec(X) = vec(B), solved by
  // Gaussian elimination with complete pivoting; pivots below smin are raised to smin, as in
  // LAPACK's dlasy2, so that nearly equal eigenvalues give a large X and a rejected swap rather
  // than a division by zero.
  const int m = p * q;
  std::array<double, 16> k{};
  std::array<double, 4> rhs{};
  const double smin = std::max(kEps * std::max(a_max, c_max), kSmallNumber);
  for (int col = 0; col < q; ++col)
    for (int row = 0; row < p; ++row) {
      const int r = row + col * p;
      rhs[r] = T(row, p + col);
      for (int col2 = 0; col2 < q; ++col2)
        for (int row2 = 0; row2 < p; ++row2) {
          double entry = 0.0;
          if (col == col2) entry += T(row, row2);
          if (row == row2) entry -= T(p + col2, p + col);
          k[r + (row2 + col2 * p) * 4] = entry;
        }
    }
  std::array<int, 4> column_of{0, 1, 2, 3};  // unknown held in each column after pivoting
  for (int s = 0; s < m; ++s) {
    int pr = s, pc = s;
    double best = -1.0;
    for (int c = s; c < m; ++c)
      for (int r = s; r < m; ++r)
        if (std::abs(k[r + c * 4]) > best) {
          best = std::abs(k[r + c * 4]);
          pr = r;
          pc = c;
        }
    if (pr != s) {
      for (int c = 0; c < m; ++c) std::swap(k[s + c * 4], k[pr + c * 4]);
      std::swap(rhs[s], rhs[pr]);
    }
    if (pc != s) {
      for (int r = 0; r < m; ++r) std::swap(k[r + s * 4], k[r + pc * 4]);
      std::swap(column_of[s], column_of[pc]);
    }
    if (std::abs(k[s + s * 4]) < smin) k[s + s * 4] = smin;
    for (int r = s + 1; r < m; ++r) {
      const double l = k[r + s * 4] / k[s + s * 4];
      for (int c = s + 1; c < m; ++c) k[r + c * 4] -= l * k[s + c * 4];
      rhs[r] -= l * rhs[s];
    }
  }
  std::array<double, 4> x{};
  for (int s = m - 1; s >= 0; --s) {
    double v = rhs[s];
    for (int c = s + 1; c < m; ++c) v -= k[s + c * 4] * rhs[c];
    rhs[s] = v / k[s + s * 4];
  }
  for (int s = 0; s < m; ++s) x[column_of[s]] = rhs[s];

  // QR of [-X; I] ((p+q) x q, column-major, ld 4): reflector c acts on rows c .. c+p.
  std::array<double, 8> basis{};
  for (int c = 0; c < q; ++c) {
    for (int r = 0; r < p; ++r) basis[r + c * 4] = -x[r + c * p];
    basis[p + c + c * 4] = 1.0;
  }
  std::array<Reflector<p + 1>, q> h;
  for (int c = 0; c < q; ++c) {
    h[c] = make_reflector<p + 1>(&basis[c + c * 4]);
    reflect_rows(h[c], basis.data(), 4, c, c + 1, q);
  }

  // Provisionally on the copy: reject if the new lower-left block, or the change of a 1x1
  // eigenvalue, is not negligible (or not finite: an X that overflowed).
  for (int c = 0; c < q; ++c) {
    reflect_rows(h[c], d.data(), 4, c, 0, len);
    reflect_columns(h[c], d.data(), 4, c, 0, len);
  }
  double defect = 0.0;
  for (int j = 0; j < q; ++j)
    for (int i = q; i < len; ++i) defect = std::max(defect, std::abs(d[i + j * 4]));
  const double old_a = T(0, 0), old_c = T(p, p);
  if (q == 1) defect = std::max(defect, std::abs(d[0] - old_c));
  if (p == 1) defect = std::max(defect, std::abs(d[(len - 1) * 5] - old_a));
  if (!(defect <= threshold)) return false;

  for (int c = 0; c < q; ++c) {
    reflect_rows(h[c], t, ld, j1 + c, j1, n);
    reflect_columns(h[c], t, ld, j1 + c, 0, j1 + len);
    if (u != nullptr) reflect_columns(h[c], u, ld, j1 + c, 0, n);
  }
  for (int j = 0; j < q; ++j)
    for (int i = q; i < len; ++i) T(i, j) = 0.0;
  if (q == 1) T(0, 0) = old_c;  // a 1x1 eigenvalue moves exactly, as in dlaexc
  if (p == 1) T(len - 1, len - 1) = old_a;
  if (q == 2) standardise_block(t, u, n, ld, j1);
  if (p == 2) standardise_block(t, u, n, ld, j1 + q);
  return true;
}

}  // namespace

bool swap_schur_blocks(double* t, double* u, int n, int ld, int j1, int p, int q) {
  if (p == 1 && q == 1) {
    swap_1x1(t, u, n, ld, j1);
    return true;
  }
  if (p == 1) return swap_with_2x2<1, 2>(t, u, n, ld, j1);
  if (q == 1) return swap_with_2x2<2, 1>(t, u, n, ld, j1);
  return swap_with_2x2<2, 2>(t, u, n, ld, j1);
}

}  // namespace sdre::detail
