// Van Loan's square-reduced eigenvalue estimates of a Hamiltonian (detail/hamiltonian_shifts)
// against Eigen's general eigensolver, and the QR iteration given them as shift hints
// (RealSchur::compute with hints): still a Schur factorisation of the same matrix with the same
// eigenvalues, whatever the hints, and in fewer sweeps on the paper's Hamiltonians.
#include "solvers/detail/hamiltonian_shifts.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "solvers/real_schur.hpp"
#include "tests/support/paper_sdre.hpp"

using Eigen::MatrixXd;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// H = [A, -G; -Q, -A^T] with G = B R^{-1} B^T, Q = C^T C: the Hamiltonian of a CARE.
MatrixXd hamiltonian(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q) {
  const Eigen::Index n = a.rows();
  MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  return h;
}

MatrixXd paper_hamiltonian(const sdre::test::PaperSdre& p, double dq2) {
  const MatrixXd b = p.B(dq2);
  return hamiltonian(p.A, b * p.R.inverse() * b.transpose(), p.Q);
}

MatrixXd random_hamiltonian(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  auto random = [&](int r, int c) {
    MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = normal(rng);
    return m;
  };
  const MatrixXd b = random(n, std::max(1, n / 2)), c = random(n, n);
  return hamiltonian(random(n, n), b * b.transpose(), c.transpose() * c);
}

// Every eigenvalue of h has an estimate within Van Loan's error: squaring puts an absolute error
// of order eps ||H||^2 on lambda^2, i.e. eps ||H||^2 / |lambda| on lambda (the factor 100 covers
// the PVL reduction's and W11's QR's own rounding, growing mildly with n).
void check_estimates(const MatrixXd& h) {
  sdre::detail::HamiltonianShifts shifts;
  REQUIRE(shifts.compute(h));
  const sdre::RealSchur::ShiftPairs& pairs = shifts.pairs();
  const int n2 = static_cast<int>(h.rows());
  // The unstable estimates lead, offered for the first n deflations; the rest is their mirror.
  REQUIRE(pairs.count == 2 * pairs.leading);
  CHECK(pairs.leading_deflations == n2 / 2);
  for (int k = 0; k < pairs.count; ++k) {  // each pair: complex conjugates or two reals
    const std::complex<double> p = pairs.values(2 * k), q = pairs.values(2 * k + 1);
    CHECK((p == std::conj(q) || (p.imag() == 0.0 && q.imag() == 0.0)));
    if (k < pairs.leading) {
      CHECK(p.real() >= 0.0);
      CHECK(q.real() >= 0.0);
      CHECK(pairs.values(2 * (pairs.leading + k)) == -p);
      CHECK(pairs.values(2 * (pairs.leading + k) + 1) == -q);
    }
  }
  const Eigen::VectorXcd exact = Eigen::EigenSolver<MatrixXd>(h, false).eigenvalues();
  const double norm2 = h.operatorNorm();
  for (int i = 0; i < n2; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 2 * pairs.count; ++j)
      nearest = std::min(nearest, std::abs(pairs.values(j) - exact(i)));
    const double bound = 100.0 * n2 * kEps * norm2 * norm2 / std::abs(exact(i));
    INFO("eigenvalue " << exact(i) << ", nearest estimate off by " << nearest << ", bound "
                       << bound);
    CHECK(nearest <= bound);
  }
}

void check_schur_form(const MatrixXd& m, const sdre::RealSchur& schur) {
  const int n = static_cast<int>(m.rows());
  const MatrixXd& t = schur.t();
  const MatrixXd& u = schur.u();
  CHECK((u.transpose() * u - MatrixXd::Identity(n, n)).norm() <= 1e-14 * n);
  CHECK((u * t * u.transpose() - m).norm() <= 1e-14 * n * m.norm());
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) CHECK(t(i, j) == 0.0);
  for (int j = 0; j + 2 < n; ++j) CHECK((t(j + 1, j) == 0.0 || t(j + 2, j + 1) == 0.0));
}

// The eigenvalues of two factorisations, matched after sorting, to a relative 1e-9 of ||M||
// (the pairs near each other in the paper's H are well conditioned at that level).
void check_same_eigenvalues(const sdre::RealSchur& a, const sdre::RealSchur& b, double scale) {
  auto sorted = [](const sdre::RealSchur& s) {
    std::vector<std::complex<double>> v;
    v.reserve(static_cast<std::size_t>(s.size()));
    for (int i = 0; i < s.size(); ++i)
      v.emplace_back(s.eigenvalues_real()(i), s.eigenvalues_imag()(i));
    std::sort(v.begin(), v.end(), [](auto x, auto y) {
      return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
    });
    return v;
  };
  const auto ea = sorted(a), eb = sorted(b);
  for (std::size_t i = 0; i < ea.size(); ++i) CHECK(std::abs(ea[i] - eb[i]) <= 1e-9 * scale);
}

}  // namespace

TEST_CASE("square-reduced estimates find every eigenvalue of a Hamiltonian") {
  std::mt19937 rng(7);
  for (int n = 1; n <= 8; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      INFO("n = " << n << ", trial " << trial);
      check_estimates(random_hamiltonian(n, rng));
    }
  }
  const sdre::test::PaperSdre p = sdre::test::load_paper_sdre();
  for (int k : {0, 500, 1000, 1500, 1999}) {
    INFO("paper, sample " << k);
    check_estimates(paper_hamiltonian(p, sdre::test::dq2_at(k)));
  }
}

TEST_CASE("square-reduced estimates reject a matrix that is not 2n x 2n, and n = 0 has none") {
  sdre::detail::HamiltonianShifts shifts;
  CHECK_THROWS_AS(shifts.compute(MatrixXd::Zero(3, 3)), std::invalid_argument);
  CHECK_THROWS_AS(shifts.compute(MatrixXd::Zero(4, 2)), std::invalid_argument);
  CHECK_FALSE(shifts.compute(MatrixXd::Zero(0, 0)));
  CHECK(shifts.pairs().count == 0);
}

TEST_CASE("hinted QR gives a Schur form with the same eigenvalues in fewer sweeps, stable first") {
  const sdre::test::PaperSdre p = sdre::test::load_paper_sdre();
  sdre::detail::HamiltonianShifts shifts;
  sdre::RealSchur plain, hinted;
  int plain_sweeps = 0, hinted_sweeps = 0, samples = 0, stable_leading = 0;
  for (int k = 0; k < 2000; k += 25) {
    const MatrixXd h = paper_hamiltonian(p, sdre::test::dq2_at(k));
    REQUIRE(shifts.compute(h));
    REQUIRE(plain.compute(h, true));
    REQUIRE(hinted.compute(h, true, &shifts.pairs()));
    check_schur_form(h, hinted);
    check_same_eigenvalues(plain, hinted, h.norm());
    // The unstable eigenvalues deflated first, at the bottom: the stable ones lead already.
    bool leading = true;
    for (int i = 0; i < 4; ++i) leading = leading && hinted.eigenvalues_real()(i) < 0.0;
    stable_leading += leading ? 1 : 0;
    plain_sweeps += plain.sweeps();
    hinted_sweeps += hinted.sweeps();
    ++samples;
  }
  INFO("mean sweeps: " << double(plain_sweeps) / samples << " plain, "
                       << double(hinted_sweeps) / samples << " hinted");
  // Measured 15.3 and 5.3 on the balanced H of the Schur backend; the bar leaves room for the
  // unbalanced H here while asking for the mirror-pair problem to be gone.
  CHECK(hinted_sweeps * 2 <= plain_sweeps);
  CHECK(stable_leading == samples);
}

TEST_CASE("hints far from every eigenvalue still give a correct Schur form") {
  std::mt19937 rng(11);
  sdre::RealSchur plain, hinted;
  sdre::RealSchur::ShiftPairs wrong;
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 10; ++trial) {
      const MatrixXd h = random_hamiltonian(n, rng);
      wrong.values.resize(2 * n);
      for (int k = 0; k < n; ++k) {  // a pair at 1e3 ||H|| and a real pair that misses too
        wrong.values(2 * k) = {1e3 * h.norm(), (k % 2) * 1e3 * h.norm()};
        wrong.values(2 * k + 1) = std::conj(wrong.values(2 * k));
      }
      wrong.count = wrong.leading = n;
      wrong.leading_deflations = 2 * n;
      INFO("n = " << n << ", trial " << trial);
      REQUIRE(plain.compute(h, true));
      REQUIRE(hinted.compute(h, true, &wrong));
      check_schur_form(h, hinted);
      check_same_eigenvalues(plain, hinted, h.norm());
      // Each deflation costs at most kHintedSweeps wasted sweeps before the Francis shifts.
      CHECK(hinted.sweeps() <= plain.sweeps() + sdre::RealSchur::kHintedSweeps * 2 * n + 10);
    }
  }
}

TEST_CASE("inconsistent shift hints are an error naming their sizes") {
  sdre::RealSchur schur;
  sdre::RealSchur::ShiftPairs hints;
  hints.values.resize(2);
  hints.count = 2;  // needs 4 values
  CHECK_THROWS_WITH(schur.compute(MatrixXd::Identity(3, 3), true, &hints),
                    Catch::Contains("count 2") && Catch::Contains("2 values"));
  hints.count = 1;
  hints.leading = 2;
  CHECK_THROWS_AS(schur.compute(MatrixXd::Identity(3, 3), true, &hints), std::invalid_argument);
}

TEST_CASE("compute_hessenberg on a Hessenberg matrix agrees with compute") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n : {1, 2, 3, 4, 7}) {
    MatrixXd m = MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= std::min(n - 1, j + 1); ++i) m(i, j) = unit(rng);
    MatrixXd with_garbage = m;  // below the subdiagonal: read as zero
    for (int j = 0; j < n; ++j)
      for (int i = j + 2; i < n; ++i) with_garbage(i, j) = 1e3;
    sdre::RealSchur a, b;
    REQUIRE(a.compute(m, true));
    REQUIRE(b.compute_hessenberg(with_garbage, true));
    check_schur_form(m, b);
    check_same_eigenvalues(a, b, m.norm());
  }
}
