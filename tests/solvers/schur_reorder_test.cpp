// The block swaps and the stable-first reordering of a real Schur form (solvers/detail/schur_swap,
// RealSchur::reorder_stable_first) against their reference, LAPACK's dtrexc and dtrsen from
// Debian's liblapack, and against the properties a reordered Schur form must have: U orthogonal,
// U T U^T = M, T quasi-triangular with standardised 2x2 blocks, the stable eigenvalues leading,
// and the same stable invariant subspace as LAPACK's.
#include <Eigen/Dense>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "solvers/detail/lapack.hpp"
#include "solvers/detail/schur_swap.hpp"
#include "solvers/real_schur.hpp"

using Eigen::MatrixXd;

namespace {

struct Block {
  double re, im;  // im = 0: a real eigenvalue, else the pair re +- im i
};

// M = Q D Q^T with D block upper triangular holding the given eigenvalues (2x2 blocks
// [re b; -im^2/b re], not standardised) under random upper-triangular coupling.
MatrixXd matrix_with_blocks(const std::vector<Block>& blocks, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int n = 0;
  for (const Block& b : blocks) n += b.im == 0.0 ? 1 : 2;
  MatrixXd d = MatrixXd::Zero(n, n);
  int i = 0;
  for (const Block& b : blocks) {
    if (b.im == 0.0) {
      d(i, i) = b.re;
      ++i;
      continue;
    }
    const double off = 0.5 + std::abs(unit(rng));
    d(i, i) = d(i + 1, i + 1) = b.re;
    d(i, i + 1) = off * b.im;
    d(i + 1, i) = -b.im / off;
    i += 2;
  }
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < c; ++r)
      if (d(r, c) == 0.0) d(r, c) = unit(rng);
  MatrixXd random(n, n);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) random(r, c) = unit(rng);
  const MatrixXd q = Eigen::HouseholderQR<MatrixXd>(random).householderQ();
  return q * d * q.transpose();
}

void check_schur_form(const MatrixXd& m, const MatrixXd& t, const MatrixXd& u) {
  const int n = static_cast<int>(m.rows());
  CHECK((u.transpose() * u - MatrixXd::Identity(n, n)).norm() <= 1e-14 * n);
  CHECK((u * t * u.transpose() - m).norm() <= 1e-14 * n * m.norm());
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) CHECK(t(i, j) == 0.0);
  for (int i = 0; i + 2 < n; ++i) CHECK((t(i + 1, i) == 0.0 || t(i + 2, i + 1) == 0.0));
  for (int i = 0; i + 1 < n; ++i)
    if (t(i + 1, i) != 0.0) {
      CHECK(t(i, i) == t(i + 1, i + 1));
      CHECK(t(i, i + 1) * t(i + 1, i) < 0.0);
    }
}

// Two reordered Schur forms of one matrix agree in what defines them: the same block structure,
// the same eigenvalues block by block, and the same nested invariant subspaces (the projectors
// onto U's leading columns at every block boundary). Entries of T and U are not unique: a
// reflector's sign, or the rotation that standardises a 2x2 block, may differ.
void check_same_ordered_schur(const MatrixXd& t, const MatrixXd& u, const MatrixXd& their_t,
                              const MatrixXd& their_u, double tolerance) {
  const int n = static_cast<int>(t.rows());
  const double scale = t.norm();
  for (int i = 0; i < n;) {
    const bool pair = i + 1 < n && t(i + 1, i) != 0.0;
    REQUIRE(pair == (i + 1 < n && their_t(i + 1, i) != 0.0));
    CHECK(t(i, i) == Approx(their_t(i, i)).margin(tolerance * scale));
    if (pair) {
      const double imag = std::sqrt(std::abs(t(i, i + 1) * t(i + 1, i)));
      const double their_imag = std::sqrt(std::abs(their_t(i, i + 1) * their_t(i + 1, i)));
      CHECK(imag == Approx(their_imag).margin(tolerance * scale));
    }
    i += pair ? 2 : 1;
    const MatrixXd ours = u.leftCols(i), theirs = their_u.leftCols(i);
    CHECK((ours * ours.transpose() - theirs * theirs.transpose()).norm() <= tolerance);
  }
}

// Distinct eigenvalues at least 0.2 apart and 0.2 from the imaginary axis.
std::vector<Block> random_blocks(int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Block> blocks;
  while (static_cast<int>(blocks.size()) < count) {
    const double re = 3.0 * unit(rng);
    const double im = rng() % 2 == 0 ? 0.0 : 0.3 + 2.0 * std::abs(unit(rng));
    if (std::abs(re) < 0.2) continue;
    bool apart = true;
    for (const Block& b : blocks) apart = apart && std::hypot(b.re - re, b.im - im) > 0.2;
    if (apart) blocks.push_back({re, im});
  }
  return blocks;
}

}  // namespace

TEST_CASE("Schur block swaps of every size pair agree with LAPACK's dtrexc") {
  std::mt19937 rng(2026);
  std::array<int, 4> swaps_of_kind{};  // (p, q) = (1,1), (1,2), (2,1), (2,2)
  for (int trial = 0; trial < 400; ++trial) {
    const MatrixXd m = matrix_with_blocks(random_blocks(2 + trial % 5, rng), rng);
    const int n = static_cast<int>(m.rows());
    sdre::RealSchur schur;
    REQUIRE(schur.compute(m, true));
    // Every pair of adjacent blocks of the computed form, swapped by the port and by dtrexc.
    const MatrixXd& t0 = schur.t();
    std::vector<int> starts;
    for (int i = 0; i < n;) {
      starts.push_back(i);
      i += (i + 1 < n && t0(i + 1, i) != 0.0) ? 2 : 1;
    }
    starts.push_back(n);
    for (std::size_t b = 0; b + 2 < starts.size(); ++b) {
      const int j1 = starts[b], bp = starts[b + 1] - j1, bq = starts[b + 2] - starts[b + 1];
      MatrixXd ours_t = t0, ours_u = schur.u(), lapack_t = t0, lapack_u = schur.u();
      const bool accepted =
          sdre::detail::swap_schur_blocks(ours_t.data(), ours_u.data(), n, n, j1, bp, bq);
      int ifst = j1 + bp + 1, ilst = j1 + 1, info = 0;  // 1-based: move block 2 before block 1
      std::vector<double> work(n);
      dtrexc_("V", &n, lapack_t.data(), &n, lapack_u.data(), &n, &ifst, &ilst, work.data(), &info,
              1);
      REQUIRE(accepted);
      REQUIRE(info == 0);
      ++swaps_of_kind[(bp - 1) + 2 * (bq - 1)];
      check_schur_form(m, ours_t, ours_u);
      check_same_ordered_schur(ours_t, ours_u, lapack_t, lapack_u, 1e-13);
    }
  }
  for (int kind : swaps_of_kind) CHECK(kind >= 50);
}

TEST_CASE("Swaps that would not be backward stable are rejected as dtrexc rejects them") {
  // Nearly equal eigenvalues in 2x2 blocks of extreme non-normality (off-diagonal ratios up to
  // 1e16) and a small coupling: the cases where dlaexc's acceptance test (the new lower-left
  // block below 10 eps max|block|) fails. A rejected swap must leave T and U untouched; an
  // accepted one must be backward stable. The port decides as dtrexc does on all but a few
  // borderline cases, where the two Sylvester solutions round differently: there the port
  // accepted swaps whose backward error was below 6e-16 (23 of 20,000 in a search with
  // another seed), never the other way round. With this seed dtrexc rejects 560 of the 4,000
  // swaps and the port the same 560.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int lapack_rejected = 0, both_rejected = 0, only_lapack_accepted = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int p = 2, q = 1 + trial % 2, n = p + q;
    MatrixXd t = MatrixXd::Zero(n, n);
    auto put_block = [&](int j, int size, double re, double im) {
      t(j, j) = re;
      if (size == 1) return;
      const double ratio = std::pow(10.0, 8.0 * unit(rng));
      t(j + 1, j + 1) = re;
      t(j, j + 1) = ratio * im;
      t(j + 1, j) = -im / ratio;
    };
    const double re = unit(rng), im = 0.5 + std::abs(unit(rng));
    put_block(0, p, re, im);
    put_block(p, q, re + std::pow(10.0, -16.0 * std::abs(unit(rng))),
              im + std::pow(10.0, -16.0 * std::abs(unit(rng))));
    const double coupling = std::pow(10.0, -8.0 * std::abs(unit(rng)));
    for (int c = p; c < n; ++c)
      for (int r = 0; r < p; ++r) t(r, c) = coupling * unit(rng);
    MatrixXd ours = t, ours_u = MatrixXd::Identity(n, n);
    const bool accepted =
        sdre::detail::swap_schur_blocks(ours.data(), ours_u.data(), n, n, 0, p, q);
    MatrixXd theirs = t, theirs_u = MatrixXd::Identity(n, n);
    int ifst = p + 1, ilst = 1, info = 0;
    std::vector<double> work(n);
    dtrexc_("V", &n, theirs.data(), &n, theirs_u.data(), &n, &ifst, &ilst, work.data(), &info, 1);
    if (info != 0) ++lapack_rejected;
    if (!accepted) {
      CHECK(ours == t);
      CHECK(ours_u == MatrixXd::Identity(n, n));
      if (info != 0) ++both_rejected;
      if (info == 0) ++only_lapack_accepted;
    } else {
      // The zeroed block is at most 10 eps max|block| in each of its p q <= 4 entries (Frobenius
      // <= 20 eps ||T||); the reflectors add a few eps ||T|| of rounding.
      const double eps = std::numeric_limits<double>::epsilon();
      CHECK((ours_u * ours * ours_u.transpose() - t).norm() <= 30.0 * eps * t.norm());
    }
  }
  CHECK(lapack_rejected >= 100);
  CHECK(only_lapack_accepted == 0);
  CHECK(both_rejected >= 0.98 * lapack_rejected);
}

TEST_CASE("Stable-first reordering agrees with LAPACK's dtrsen") {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 600; ++trial) {
    const int count = 1 + trial % 7;
    const MatrixXd m = matrix_with_blocks(random_blocks(count, rng), rng);
    const int n = static_cast<int>(m.rows());
    sdre::RealSchur schur;
    REQUIRE(schur.compute(m, true));
    MatrixXd lapack_t = schur.t(), lapack_u = schur.u();
    std::vector<int> select(n);
    for (int i = 0; i < n; ++i) select[i] = schur.eigenvalues_real()(i) < 0.0 ? 1 : 0;
    Eigen::VectorXd wr(n), wi(n);
    int lapack_m = 0, info = 0, liwork = 1, iwork = 0;
    const int lwork = n;
    double s = 0, sep = 0;
    std::vector<double> work(n);
    dtrsen_("N", "V", select.data(), &n, lapack_t.data(), &n, lapack_u.data(), &n, wr.data(),
            wi.data(), &lapack_m, &s, &sep, work.data(), &lwork, &iwork, &liwork, &info, 1, 1);
    REQUIRE(info == 0);

    const int stable = schur.reorder_stable_first();
    REQUIRE(stable == lapack_m);
    check_schur_form(m, schur.t(), schur.u());
    for (int i = 0; i < n; ++i) {
      CHECK((schur.eigenvalues_real()(i) < 0.0) == (i < stable));
      CHECK(schur.eigenvalues_real()(i) == Approx(wr(i)).margin(1e-12 * m.norm()));
      CHECK(schur.eigenvalues_imag()(i) == Approx(wi(i)).margin(1e-12 * m.norm()));
    }
    check_same_ordered_schur(schur.t(), schur.u(), lapack_t, lapack_u, 1e-12);
  }
}
