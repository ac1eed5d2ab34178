// Lyapunov solves (solvers/lyapunov.hpp) and the real Schur kernel (solvers/real_schur.hpp):
// residuals, agreement of the two methods, reuse of a Schur form, and the PBH test.
#include "solvers/lyapunov.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cstdlib>

#include "solvers/real_schur.hpp"
#include "solvers/stabilisability.hpp"

using Eigen::MatrixXd;

namespace {
MatrixXd stable_random(int n, unsigned seed) {
  std::srand(seed);
  MatrixXd a = MatrixXd::Random(n, n);
  const double shift = a.eigenvalues().real().maxCoeff() + 0.5;
  a -= shift * MatrixXd::Identity(n, n);
  return a;
}
}  // namespace

TEST_CASE("real Schur form: U orthogonal, U T U^T = M, standardised blocks, stable first") {
  for (int n : {1, 2, 5, 8, 17}) {
    std::srand(100 + n);
    const MatrixXd m = MatrixXd::Random(n, n) * 10.0;
    sdre::RealSchur schur;
    REQUIRE(schur.compute(m, true));
    const MatrixXd& t = schur.t();
    const MatrixXd& u = schur.u();
    CHECK((u.transpose() * u - MatrixXd::Identity(n, n)).norm() <= 1e-13 * n);
    CHECK((u * t * u.transpose() - m).norm() <= 1e-13 * m.norm() * n);
    for (int j = 0; j < n; ++j)
      for (int i = j + 2; i < n; ++i) CHECK(t(i, j) == 0.0);
    for (int i = 0; i + 1 < n; ++i) {
      if (t(i + 1, i) != 0.0) {
        CHECK(t(i, i) == t(i + 1, i + 1));
        CHECK(t(i, i + 1) * t(i + 1, i) < 0.0);
      }
    }
    const Eigen::VectorXcd reference = m.eigenvalues();
    CHECK(schur.spectral_abscissa() == Approx(reference.real().maxCoeff()).margin(1e-10));
    const int stable = schur.reorder_stable_first();
    int expected = 0;
    for (int i = 0; i < n; ++i) expected += reference(i).real() < 0 ? 1 : 0;
    CHECK(stable == expected);
    for (int i = 0; i < n; ++i) CHECK((schur.eigenvalues_real()(i) < 0) == (i < stable));
    CHECK((schur.u() * schur.t() * schur.u().transpose() - m).norm() <= 1e-12 * m.norm() * n);
  }
}

TEST_CASE("Lyapunov: Kronecker and Bartels-Stewart agree and leave a rounding-level residual") {
  for (int n : {1, 2, 3, 4, 6, 12}) {
    const MatrixXd ac = stable_random(n, n);
    std::srand(7 * n);
    MatrixXd w = MatrixXd::Random(n, n);
    w = (w + w.transpose()).eval();
    MatrixXd y_k, y_b;
    sdre::LyapunovSolver kron({sdre::LyapunovMethod::kKronecker});
    sdre::LyapunovSolver bs({sdre::LyapunovMethod::kBartelsStewart});
    REQUIRE(kron.solve(ac, w, y_k) == sdre::LyapunovStatus::kSuccess);
    REQUIRE(bs.solve(ac, w, y_b) == sdre::LyapunovStatus::kSuccess);
    const double scale = 2 * ac.norm() * y_b.norm() + w.norm();
    CHECK((ac.transpose() * y_k + y_k * ac + w).norm() <= 1e-13 * scale);
    CHECK((ac.transpose() * y_b + y_b * ac + w).norm() <= 1e-13 * scale);
    CHECK((y_k - y_b).norm() <= 1e-11 * y_b.norm());
    CHECK(kron.rcond() > 0.0);
    // Reusing the Schur form for a second right-hand side.
    const MatrixXd w2 = MatrixXd::Identity(n, n);
    MatrixXd y2;
    REQUIRE(bs.solve_factorized(w2, y2) == sdre::LyapunovStatus::kSuccess);
    CHECK((ac.transpose() * y2 + y2 * ac + w2).norm() <= 1e-13 * (2 * ac.norm() * y2.norm() + 1));
  }
}

TEST_CASE("Lyapunov: resolves of one Kronecker factorisation (LU, then its inverse) agree") {
  // The first resolve uses the LU factors, later ones the system's inverse formed from them:
  // every right-hand side must give the residual of a fresh solve and agree with it.
  for (int n : {1, 2, 3, 4}) {
    const MatrixXd ac = stable_random(n, 40 + n);
    sdre::LyapunovSolver reused({sdre::LyapunovMethod::kKronecker});
    MatrixXd y, y_fresh;
    REQUIRE(reused.solve(ac, MatrixXd::Identity(n, n), y) == sdre::LyapunovStatus::kSuccess);
    for (int k = 0; k < 5; ++k) {
      std::srand(300 + 10 * n + k);
      MatrixXd w = MatrixXd::Random(n, n);
      w = (w + w.transpose()).eval();
      INFO("n = " << n << ", resolve " << k);
      REQUIRE(reused.resolve(w, y) == sdre::LyapunovStatus::kSuccess);
      sdre::LyapunovSolver fresh({sdre::LyapunovMethod::kKronecker});
      REQUIRE(fresh.solve(ac, w, y_fresh) == sdre::LyapunovStatus::kSuccess);
      const double scale = 2 * ac.norm() * y_fresh.norm() + w.norm();
      CHECK((ac.transpose() * y + y * ac + w).norm() <= 1e-13 * scale);
      CHECK((y - y_fresh).norm() <= 1e-12 * y_fresh.norm());
      CHECK((y - y.transpose()).norm() == 0.0);
    }
  }
}

TEST_CASE("Lyapunov: a singular operator (eigenvalues summing to zero) is reported") {
  MatrixXd ac(2, 2);
  ac << 0, 1, -1, 0;  // +-i: lambda_1 + lambda_2 = 0
  MatrixXd y;
  sdre::LyapunovSolver kron({sdre::LyapunovMethod::kKronecker});
  CHECK(kron.solve(ac, MatrixXd::Identity(2, 2), y) == sdre::LyapunovStatus::kSingular);
}

TEST_CASE("PBH stabilisability test") {
  MatrixXd a(3, 3), b(3, 1);
  a << 1, 0, 0, 0, -1, 0, 0, 0, 2;
  b << 1, 1, 0;
  CHECK_FALSE(sdre::is_stabilisable(a, b));  // the mode 2 is unstable and unreached
  b << 1, 1, 1;
  CHECK(sdre::is_stabilisable(a, b));
  b << 0, 0, 1;
  CHECK_FALSE(sdre::is_stabilisable(a, b));  // mode 1
  a(0, 0) = -1;
  CHECK(sdre::is_stabilisable(a, b));  // the unreached modes are stable
  // Complex unstable pair, reached through the coupling.
  MatrixXd osc(2, 2), bo(2, 1);
  osc << 0.1, 1, -1, 0.1;
  bo << 0, 1;
  CHECK(sdre::is_stabilisable(osc, bo));
  bo << 0, 0;
  CHECK_FALSE(sdre::is_stabilisable(osc, bo));
}
