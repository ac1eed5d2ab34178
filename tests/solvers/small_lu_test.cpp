// The small LU of the Schur method's U11 solve and the Kronecker Lyapunov solves
// (solvers/detail/small_lu.hpp): solves against Eigen's, and the reciprocal condition number
// against 1 / (||A||_1 ||A^{-1}||_1) from Eigen's explicit inverse.
#include "solvers/detail/small_lu.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using Eigen::MatrixXd;

namespace {

// A random matrix with condition number about 10^decades: U diag(10^-k/(n-1) decades) V^T.
MatrixXd with_condition(int n, double decades, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixXd g1(n, n), g2(n, n);
  for (int i = 0; i < n * n; ++i) {
    g1.data()[i] = normal(rng);
    g2.data()[i] = normal(rng);
  }
  const MatrixXd u = Eigen::HouseholderQR<MatrixXd>(g1).householderQ();
  const MatrixXd v = Eigen::HouseholderQR<MatrixXd>(g2).householderQ();
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s(i) = std::pow(10.0, -decades * i / std::max(1, n - 1));
  return u * s.asDiagonal() * v.transpose();
}

double exact_rcond(const MatrixXd& a) {
  const MatrixXd inverse = a.inverse();
  return 1.0 /
         (a.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
}

}  // namespace

TEST_CASE("small LU: solves agree with Eigen's, A x = b and A^T x = b") {
  std::mt19937 rng(11);
  for (int n : {1, 2, 3, 4, 5, 6, 8, 10, 12}) {
    // Up to three columns one at a time; from four, blocks of four and the rest one at a time.
    for (int columns : {1, 3, 4, 5, 9}) {
      INFO("n = " << n << ", " << columns << " columns");
      const MatrixXd a = with_condition(n, 4.0, rng);
      const MatrixXd b = MatrixXd::Random(n, columns);
      sdre::detail::SmallLu lu;
      REQUIRE(lu.factorize(a));
      MatrixXd x = b, xt = b;
      lu.solve(x);
      lu.solve_transposed(xt);
      const MatrixXd reference = a.partialPivLu().solve(b);
      const MatrixXd reference_t = a.transpose().partialPivLu().solve(b);
      // Both backward stable: forward errors within cond(A) ~ 1e4 times rounding.
      CHECK((x - reference).norm() <= 1e-10 * reference.norm());
      CHECK((xt - reference_t).norm() <= 1e-10 * reference_t.norm());
      // A block of columns gets each column's operations in its order: the same bits as the
      // columns solved one by one.
      for (int c = 0; c < columns; ++c) {
        MatrixXd single = b.col(c);
        lu.solve(single);
        CHECK((single.array() == x.col(c).array()).all());
      }
    }
  }
}

TEST_CASE("small LU: rcond is 1 / (||A||_1 ||A^-1||_1), exact up to n = 8, estimated above") {
  std::mt19937 rng(12);
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8}) {
    for (double decades : {0.0, 3.0, 8.0, 12.0}) {
      const MatrixXd a = with_condition(n, decades, rng);
      sdre::detail::SmallLu lu;
      REQUIRE(lu.factorize(a));
      const double exact = exact_rcond(a);
      // ||A^{-1}||_1 from the LU's solves, the reference from Eigen's inverse: both inverses
      // carry relative errors of about cond(A) eps, and cond(A) = 1 / exact.
      const double eps = std::numeric_limits<double>::epsilon();
      CHECK(std::abs(lu.rcond() / exact - 1.0) <= 10.0 * n * eps / exact);
    }
  }
  // Above n = 8, Hager's estimator: a lower bound on ||A^{-1}||_1 (so rcond is not below the
  // exact value), within the factor of a few that the estimator attains in practice.
  for (int n : {9, 12, 16}) {
    for (double decades : {0.0, 3.0, 8.0}) {
      const MatrixXd a = with_condition(n, decades, rng);
      sdre::detail::SmallLu lu;
      REQUIRE(lu.factorize(a));
      const double exact = exact_rcond(a);
      CHECK(lu.rcond() >= exact * (1.0 - 1e-8));
      CHECK(lu.rcond() <= 10.0 * exact);
    }
  }
}

TEST_CASE("small LU: inverse() is A^-1, and once formed rcond is exact at any size") {
  std::mt19937 rng(13);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int n : {3, 10, 12}) {
    const MatrixXd a = with_condition(n, 3.0, rng);
    sdre::detail::SmallLu lu;
    REQUIRE(lu.factorize(a));
    const MatrixXd reference = a.inverse();
    CHECK((lu.inverse() - reference).norm() <= 1e-11 * reference.norm());
    const double exact = exact_rcond(a);
    CHECK(std::abs(lu.rcond() / exact - 1.0) <= 10.0 * n * eps / exact);
    // A new factorisation drops the old inverse.
    const MatrixXd b = with_condition(n, 1.0, rng);
    REQUIRE(lu.factorize(b));
    CHECK((lu.inverse() - b.inverse()).norm() <= 1e-11 * b.inverse().norm());
  }
}

TEST_CASE("small LU: an exactly singular matrix has rcond 0") {
  MatrixXd a(3, 3);
  a << 1, 2, 3, 2, 4, 6, 0, 1, 1;
  sdre::detail::SmallLu lu;
  CHECK_FALSE(lu.factorize(a));
  CHECK(lu.rcond() == 0.0);
}
