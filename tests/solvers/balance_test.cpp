// The diagonal balancing kernel (solvers/detail/balance.hpp) against its reference, LAPACK's
// dgebal with JOB = 'S' from Debian's liblapack: the same factors and the same balanced matrix,
// bit for bit, on matrices whose entries span many orders of magnitude.
#include "solvers/detail/balance.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "solvers/detail/lapack.hpp"

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Entries of random sign and magnitude 10^U(-span, span), a fraction of them zero, and a zero
// diagonal (as symplectic balancing passes |H| without its diagonal).
MatrixXd badly_scaled(int n, double span, double zeros, std::mt19937& rng) {
  std::uniform_real_distribution<double> exponent(-span, span), unit(0.0, 1.0);
  MatrixXd m(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m(i, j) =
          unit(rng) < zeros ? 0.0 : (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
  m.diagonal().setZero();
  return m;
}

}  // namespace

TEST_CASE("balance_scaling gives dgebal's factors and balanced matrix, bit for bit") {
  std::mt19937 rng(2015);
  int scaled_cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 12;
    const double span =
        trial % 4 == 0 ? 2.0 : (trial % 4 == 1 ? 8.0 : (trial % 4 == 2 ? 40.0 : 200.0));
    const MatrixXd m = badly_scaled(n, span, 0.2, rng);
    MatrixXd ours = m, theirs = m;
    VectorXd our_scale(n), their_scale(n);
    REQUIRE(sdre::detail::balance_scaling(ours, our_scale));
    int ilo = 0, ihi = 0, info = 0;
    dgebal_("S", &n, theirs.data(), &n, &ilo, &ihi, their_scale.data(), &info, 1);
    REQUIRE(info == 0);
    INFO("trial " << trial << ", n = " << n << ", span 1e" << span);
    CHECK(our_scale == their_scale);
    CHECK(ours == theirs);
    if ((our_scale.array() != 1.0).any()) ++scaled_cases;
  }
  CHECK(scaled_cases > 300);  // the comparison is not of identities
}

TEST_CASE("balance_scaling reports a NaN entry") {
  MatrixXd m = MatrixXd::Ones(3, 3);
  m(1, 2) = std::numeric_limits<double>::quiet_NaN();
  VectorXd scale(3);
  CHECK_FALSE(sdre::detail::balance_scaling(m, scale));
}
