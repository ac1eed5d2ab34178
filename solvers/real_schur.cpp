#include "solvers/real_schur.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/detail/schur_swap.hpp"
#include "solvers/detail/simd_clones.hpp"
#include "solvers/detail/standard_2x2.hpp"
#include "solvers/detail/static_size.hpp"

namespace sdre {

namespace {

// The double-shift bulge chase's reflector in EISPACK hqr2's form: with (x, y, z) = w / s and
// (q, r) = w[1..2] / w[0], P v = v - t (x, y, z) where t = v0 + q v1 + r v2 for rows, and
// t = x v0 + y v1 + z v2 with updates (1, q, r) for columns. The row form acts on `count`
// columns of three rows of a column-major matrix (stride ld); the column form on `count` rows
// of three columns. The 2-row/column forms are the last reflector of a sweep (r = 0). Not inlined
// (SIMD clones): a call per reflector costs less than the column loops gain from AVX2.
SDRE_SIMD_CLONES void reflect_rows3(double* __restrict row0, int ld, int count, double x, double y,
                                    double z, double q, double r) {
  for (int j = 0; j < count; ++j) {
    double* c = row0 + j * ld;
    double t = c[0] + q * c[1];
    t += r * c[2];
    c[2] -= t * z;
    c[0] -= t * x;
    c[1] -= t * y;
  }
}

SDRE_SIMD_CLONES void reflect_rows2(double* __restrict row0, int ld, int count, double x, double y,
                                    double q) {
  for (int j = 0; j < count; ++j) {
    double* c = row0 + j * ld;
    const double t = c[0] + q * c[1];
    c[0] -= t * x;
    c[1] -= t * y;
  }
}

SDRE_SIMD_CLONES void reflect_columns3(double* __restrict c0, double* __restrict c1,
                                       double* __restrict c2, int count, double x, double y,
                                       double z, double q, double r) {
  for (int i = 0; i < count; ++i) {
    double t = x * c0[i] + y * c1[i];
    t += z * c2[i];
    c2[i] -= t * r;
    c0[i] -= t;
    c1[i] -= t * q;
  }
}

SDRE_SIMD_CLONES void reflect_columns2(double* __restrict c0, double* __restrict c1, int count,
                                       double x, double y, double q) {
  for (int i = 0; i < count; ++i) {
    const double t = x * c0[i] + y * c1[i];
    c0[i] -= t;
    c1[i] -= t * q;
  }
}

double sq(double v) { return v * v; }

// The hints to use (nullptr: none), after checking that they are consistent.
const RealSchur::ShiftPairs* checked(const RealSchur::ShiftPairs* hints) {
  if (hints == nullptr || hints->count <= 0) return nullptr;
  if (hints->values.size() < 2 * static_cast<Eigen::Index>(hints->count) || hints->leading < 0 ||
      hints->leading > hints->count) {
    throw std::invalid_argument("RealSchur: shift hints with count " +
                                std::to_string(hints->count) + ", leading " +
                                std::to_string(hints->leading) + " and " +
                                std::to_string(hints->values.size()) + " values");
  }
  return hints;
}

}  // namespace

// The double shift from the pending hint closest to the eigenvalues of the trailing 2x2 block t
// (column-major, leading dimension ld), in hqr2's terms: the shifts are the roots of
// (s - x)(s - y) - w, so x = y = the pair's mean real part and w = x y - its product, relative to
// the exceptional shifts applied so far (exshift). A pair with one member pending is used as a
// double shift at that member. Returns false if the current group has no pending hint.
bool RealSchur::hinted_shift(const ShiftPairs& hints, int deflated, const double* t, int ld,
                             double exshift, double& x, double& y, double& w) const {
  const bool leading = deflated < hints.leading_deflations;
  const int begin = leading ? 0 : hints.leading, end = leading ? hints.leading : hints.count;
  const double a = t[0] + exshift, b = t[ld], c = t[1], d = t[1 + ld] + exshift;
  // The trailing block's eigenvalues: mean +- sqrt(disc), real or a conjugate pair.
  const double mean = 0.5 * (a + d), half = 0.5 * (a - d), disc = half * half + b * c;
  const double root = std::sqrt(std::abs(disc));
  const double e1_re = disc >= 0 ? mean + root : mean, e2_re = disc >= 0 ? mean - root : mean;
  const double e_im = disc >= 0 ? 0.0 : root;  // +-e_im: compare |im| parts
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = begin; k < end; ++k) {
    for (int member = 0; member < 2; ++member) {
      if (!hint_pending_[2 * k + member]) continue;
      // Squared distances: std::abs of a complex number is a hypot call.
      const std::complex<double> h = hints.values(2 * k + member);
      const double im = sq(std::abs(h.imag()) - e_im);
      const double distance = std::min(sq(h.real() - e1_re), sq(h.real() - e2_re)) + im;
      if (distance < best_distance) {
        best_distance = distance;
        best = k;
      }
    }
  }
  if (best < 0) return false;
  const bool first = hint_pending_[2 * best], second = hint_pending_[2 * best + 1];
  const std::complex<double> p = hints.values(2 * best + (first ? 0 : 1)) - exshift;
  const std::complex<double> q = hints.values(2 * best + (second ? 1 : 0)) - exshift;
  x = y = 0.5 * (p.real() + q.real());
  w = x * y - (p * q).real();
  return true;
}

// A deflated eigenvalue re + im i: the closest pending hint value within 1e-3 relative is taken
// as its estimate and no longer offered.
void RealSchur::mark_found(const ShiftPairs& hints, double re, double im) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2 * hints.count; ++k) {
    if (!hint_pending_[k]) continue;
    const double distance = sq(hints.values(k).real() - re) + sq(hints.values(k).imag() - im);
    if (distance < best_distance) {
      best_distance = distance;
      best = k;
    }
  }
  if (best >= 0 && best_distance <= 1e-6 * (re * re + im * im)) hint_pending_[best] = 0;
}

void RealSchur::resize(int n) {
  if (n < 0) throw std::invalid_argument("RealSchur: size must be >= 0, got " + std::to_string(n));
  if (n == n_) return;
  n_ = n;
  t_.resize(n, n);
  u_.resize(n, n);
  wr_.resize(n);
  wi_.resize(n);
  ort_.resize(n);
  row_sums_.resize(n);
}

double RealSchur::spectral_abscissa() const {
  double a = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) a = std::max(a, wr_(i));
  return a;
}

void RealSchur::load(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (m.rows() != m.cols()) throw std::invalid_argument("RealSchur: matrix must be square");
  resize(static_cast<int>(m.rows()));
  t_ = m;
  sweeps_ = 0;
}

bool RealSchur::compute(const Eigen::Ref<const Eigen::MatrixXd>& m, bool compute_u,
                        const ShiftPairs* hints) {
  load(m);
  if (n_ == 0) return true;
  // A fixed size helps the Hessenberg reduction (8.3k instead of 11.6k instructions on the
  // paper's 8 x 8 Hamiltonian) but not the QR iteration, whose loops start at the bulge.
  detail::with_static_size<4, 6, 8>(
      n_, [&](auto size) { hessenberg<decltype(size)::value>(compute_u); });
  return francis_qr(compute_u, checked(hints));
}

bool RealSchur::compute_hessenberg(const Eigen::Ref<const Eigen::MatrixXd>& m, bool compute_u,
                                   const ShiftPairs* hints) {
  load(m);
  for (int j = 0; j < n_; ++j)
    for (int i = j + 2; i < n_; ++i) t_(i, j) = 0.0;
  if (compute_u) u_.setIdentity();
  return francis_qr(compute_u, checked(hints));
}

// Householder reduction to upper Hessenberg form (EISPACK orthes/ortran), U accumulated.
// kN > 0: the size, known at compile time (detail/static_size.hpp).
template <int kN>
void RealSchur::hessenberg(bool compute_u) {
  const int n = kN > 0 ? kN : n_;
  double* __restrict h = t_.data();
  const int ld = n;
  auto H = [=](int i, int j) -> double& { return h[i + j * ld]; };
  const int high = n - 1;
  for (int m = 1; m <= high - 1; ++m) {
    double scale = 0.0;
    for (int i = m; i <= high; ++i) scale += std::abs(H(i, m - 1));
    if (scale == 0.0) {
      ort_(m) = 0.0;
      continue;
    }
    double hh = 0.0;
    for (int i = high; i >= m; --i) {
      ort_(i) = H(i, m - 1) / scale;
      hh += ort_(i) * ort_(i);
    }
    double g = std::sqrt(hh);
    if (ort_(m) > 0) g = -g;
    hh -= ort_(m) * g;
    ort_(m) -= g;
    for (int j = m; j < n; ++j) {
      double f = 0.0;
      for (int i = high; i >= m; --i) f += ort_(i) * H(i, j);
      f /= hh;
      for (int i = m; i <= high; ++i) H(i, j) -= f * ort_(i);
    }
    // H <- H (I - u u^T / hh) column by column: each row's sum f_i = sum_j u_j H(i, j) in the
    // same order as a row-wise loop (j from high down), but the loops run down contiguous
    // columns of the column-major H.
    double* __restrict f = row_sums_.data();
    for (int i = 0; i <= high; ++i) f[i] = 0.0;
    for (int j = high; j >= m; --j) {
      const double u = ort_(j);
      const double* column = &H(0, j);
      for (int i = 0; i <= high; ++i) f[i] += u * column[i];
    }
    for (int i = 0; i <= high; ++i) f[i] /= hh;
    for (int j = m; j <= high; ++j) {
      const double u = ort_(j);
      double* column = &H(0, j);
      for (int i = 0; i <= high; ++i) column[i] -= f[i] * u;
    }
    ort_(m) *= scale;
    H(m, m - 1) = scale * g;
  }
  if (compute_u) {
    u_.setIdentity();
    double* __restrict v = u_.data();
    auto V = [=](int i, int j) -> double& { return v[i + j * ld]; };
    for (int m = high - 1; m >= 1; --m) {
      if (H(m, m - 1) == 0.0) continue;
      for (int i = m + 1; i <= high; ++i) ort_(i) = H(i, m - 1);
      for (int j = m; j <= high; ++j) {
        double g = 0.0;
        for (int i = m; i <= high; ++i) g += ort_(i) * V(i, j);
        // Double division avoids possible underflow (EISPACK).
        g = (g / ort_(m)) / H(m, m - 1);
        for (int i = m; i <= high; ++i) V(i, j) += g * ort_(i);
      }
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) H(i, j) = 0.0;
}

// Francis double-shift QR on the Hessenberg matrix (EISPACK hqr2, Schur part), with the 2x2
// blocks standardised as LAPACK dlahqr does (dlanv2, in detail/standard_2x2).
bool RealSchur::francis_qr(bool compute_u, const ShiftPairs* hints) {
  const int nn = n_;
  const int ld = nn;
  double* __restrict h = t_.data();
  double* __restrict v = u_.data();
  auto H = [h, ld](int i, int j) -> double& { return h[i + j * ld]; };
  auto V = [v, ld](int i, int j) -> double& { return v[i + j * ld]; };
  const double eps = std::numeric_limits<double>::epsilon();
  const int max_sweeps = max_iterations_per_eigenvalue * std::max(10, nn);
  int n = nn - 1;
  double exshift = 0.0;
  double norm = 0.0;
  for (int i = 0; i < nn; ++i)
    for (int j = std::max(i - 1, 0); j < nn; ++j) norm += std::abs(H(i, j));
  if (norm == 0.0) norm = 1.0;
  if (hints != nullptr) hint_pending_.assign(2 * static_cast<std::size_t>(hints->count), 1);
  int iter = 0;
  double p = 0, q = 0, r = 0, s = 0, z = 0, w = 0, x = 0, y = 0;
  while (n >= 0) {
    int l = n;
    while (l > 0) {
      s = std::abs(H(l - 1, l - 1)) + std::abs(H(l, l));
      if (s == 0.0) s = norm;
      if (std::abs(H(l, l - 1)) < eps * s) break;
      --l;
    }
    if (l > 0) H(l, l - 1) = 0.0;  // split: the block above is independent
    if (l == n) {
      H(n, n) += exshift;
      if (n > 0) H(n, n - 1) = 0.0;
      wr_(n) = H(n, n);
      wi_(n) = 0.0;
      if (hints != nullptr) mark_found(*hints, wr_(n), 0.0);
      --n;
      iter = 0;
    } else if (l == n - 1) {
      H(n, n) += exshift;
      H(n - 1, n - 1) += exshift;
      if (n - 1 > 0) H(n - 1, n - 2) = 0.0;
      double cs = 0, sn = 0;
      detail::standardise_2x2(H(n - 1, n - 1), H(n - 1, n), H(n, n - 1), H(n, n), wr_(n - 1),
                              wi_(n - 1), wr_(n), wi_(n), cs, sn);
      if (hints != nullptr) {
        mark_found(*hints, wr_(n - 1), wi_(n - 1));
        mark_found(*hints, wr_(n), wi_(n));
      }
      // Eigenvalues only: no off-block updates.
      if (compute_u) detail::rotate_schur_pair(h, v, nn, ld, n - 1, cs, sn);
      n -= 2;
      iter = 0;
    } else {
      if (++sweeps_ > max_sweeps) return false;
      x = H(n, n);
      y = H(n - 1, n - 1);
      w = H(n, n - 1) * H(n - 1, n);
      if (hints != nullptr && iter < kHintedSweeps)
        hinted_shift(*hints, nn - 1 - n, &H(n - 1, n - 1), ld, exshift, x, y, w);
      if (iter == 10) {  // Wilkinson's exceptional shift
        exshift += x;
        for (int i = 0; i <= n; ++i) H(i, i) -= x;
        s = std::abs(H(n, n - 1)) + std::abs(H(n - 1, n - 2));
        x = y = 0.75 * s;
        w = -0.4375 * s * s;
      }
      if (iter == 30) {  // a second exceptional shift
        s = (y - x) / 2.0;
        s = s * s + w;
        if (s > 0) {
          s = std::sqrt(s);
          if (y < x) s = -s;
          s = x - w / ((y - x) / 2.0 + s);
          for (int i = 0; i <= n; ++i) H(i, i) -= s;
          exshift += s;
          x = y = w = 0.964;
        }
      }
      ++iter;
      // Two consecutive small subdiagonal elements.
      int m = n - 2;
      while (m >= l) {
        z = H(m, m);
        r = x - z;
        s = y - z;
        p = (r * s - w) / H(m + 1, m) + H(m, m + 1);
        q = H(m + 1, m + 1) - z - r - s;
        r = H(m + 2, m + 1);
        s = std::abs(p) + std::abs(q) + std::abs(r);
        p /= s;
        q /= s;
        r /= s;
        if (m == l) break;
        if (std::abs(H(m, m - 1)) * (std::abs(q) + std::abs(r)) <
            eps * (std::abs(p) *
                   (std::abs(H(m - 1, m - 1)) + std::abs(z) + std::abs(H(m + 1, m + 1))))) {
          break;
        }
        --m;
      }
      for (int i = m + 2; i <= n; ++i) {
        H(i, i - 2) = 0.0;
        if (i > m + 2) H(i, i - 3) = 0.0;
      }
      const int row_end = compute_u ? nn : n + 1;
      const int col_begin = compute_u ? 0 : l;
      for (int k = m; k <= n - 1; ++k) {
        const bool notlast = (k != n - 1);
        if (k != m) {
          p = H(k, k - 1);
          q = H(k + 1, k - 1);
          r = notlast ? H(k + 2, k - 1) : 0.0;
          x = std::abs(p) + std::abs(q) + std::abs(r);
          if (x == 0.0) continue;
          // Reciprocals: the divisions sit on the sweep's critical path, one reflector after
          // the other (three divisions per reflector instead of eight).
          const double inv_x = 1.0 / x;
          p *= inv_x;
          q *= inv_x;
          r *= inv_x;
        }
        s = std::sqrt(p * p + q * q + r * r);
        if (p < 0) s = -s;
        if (s == 0.0) continue;
        if (k != m) {
          H(k, k - 1) = -s * x;
        } else if (l != m) {
          H(k, k - 1) = -H(k, k - 1);
        }
        p += s;
        const double inv_s = 1.0 / s, inv_p = 1.0 / p;
        x = p * inv_s;
        y = q * inv_s;
        z = r * inv_s;
        q *= inv_p;
        r *= inv_p;
        // H <- P H P with P = I - w w^T / (w^T w / 2), w = (p + s, q, r): rows k .. k+2 (to the
        // right), columns k .. k+2 (above), and U's columns. Split by reflector length so that
        // each loop is branch-free over pointers that cannot alias.
        const int col_end = std::min(n, k + 3);
        if (notlast) {
          reflect_rows3(&H(k, k), ld, row_end - k, x, y, z, q, r);
          reflect_columns3(&H(col_begin, k), &H(col_begin, k + 1), &H(col_begin, k + 2),
                           col_end + 1 - col_begin, x, y, z, q, r);
          if (compute_u) reflect_columns3(&V(0, k), &V(0, k + 1), &V(0, k + 2), nn, x, y, z, q, r);
        } else {
          reflect_rows2(&H(k, k), ld, row_end - k, x, y, q);
          reflect_columns2(&H(col_begin, k), &H(col_begin, k + 1), col_end + 1 - col_begin, x, y,
                           q);
          if (compute_u) reflect_columns2(&V(0, k), &V(0, k + 1), nn, x, y, q);
        }
      }
    }
  }
  // Remove what the bulge chase left below the subdiagonal (the swaps read whole blocks).
  for (int j = 0; j < nn; ++j)
    for (int i = j + 2; i < nn; ++i) H(i, j) = 0.0;
  return true;
}

// Moves each stable block up past the unstable blocks before it, one adjacent swap at a time
// (the ordering of LAPACK dtrsen/dtrexc; the swaps in detail/schur_swap). A moved 2x2 block can
// split into two real eigenvalues: the block structure is read from T's subdiagonal after
// every swap.
int RealSchur::reorder_stable_first() {
  const int n = n_;
  double* t = t_.data();
  auto T = [t, n](int i, int j) -> double& { return t[i + j * n]; };
  auto block_size = [&](int i) { return (i + 1 < n && T(i + 1, i) != 0.0) ? 2 : 1; };
  // A standardised 2x2 block has equal diagonal entries, the real part of its pair.
  auto stable = [&](int i) { return T(i, i) < 0.0; };
  int leading = 0;  // rows 0 .. leading-1 hold stable blocks only
  // Each swap moves a stable block up; the bound only guards against eigenvalues so close to the
  // axis that rounding flips their sign back and forth between swaps.
  int swaps_left = n * n + 4;
  while (true) {
    int i = leading;
    while (i < n && !stable(i)) i += block_size(i);
    if (i >= n) break;
    if (i == leading) {
      leading += block_size(i);
      continue;
    }
    const int before = (i - 2 >= leading && T(i - 1, i - 2) != 0.0) ? 2 : 1;
    if (--swaps_left < 0 ||
        !detail::swap_schur_blocks(t, u_.data(), n, n, i - before, before, block_size(i))) {
      return -1;
    }
  }
  for (int i = 0; i < n;) {
    if (block_size(i) == 1) {
      wr_(i) = T(i, i);
      wi_(i) = 0.0;
      ++i;
      continue;
    }
    const double imag = std::sqrt(std::abs(T(i, i + 1))) * std::sqrt(std::abs(T(i + 1, i)));
    wr_(i) = wr_(i + 1) = T(i, i);
    wi_(i) = imag;
    wi_(i + 1) = -imag;
    i += 2;
  }
  return leading;
}

}  // namespace sdre
