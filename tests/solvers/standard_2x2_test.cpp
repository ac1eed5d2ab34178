// The standardised 2 x 2 Schur factorisation (solvers/detail/standard_2x2.hpp) against its
// reference, LAPACK's dlanv2 from Debian's liblapack: the same outputs, bit for bit, on random
// blocks of every kind (real and complex eigenvalues, equal diagonals, zero off-diagonals,
// nearly equal eigenvalues, extreme scales).
#include "solvers/detail/standard_2x2.hpp"

#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>

#include "solvers/detail/lapack.hpp"

namespace {
bool same_bits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}
}  // namespace

TEST_CASE("standardise_2x2 gives dlanv2's outputs bit for bit") {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-150.0, 150.0);
  int complex_blocks = 0, real_blocks = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<double, 4> m{unit(rng), unit(rng), unit(rng), unit(rng)};
    switch (trial % 8) {
      case 1:
        m[3] = m[0];
        break;  // equal diagonal
      case 2:
        m[1] = 0.0;
        break;  // b = 0
      case 3:
        m[2] = 0.0;
        break;  // c = 0
      case 4:
        m[3] = m[0] + 1e-9 * unit(rng);
        break;  // nearly equal
      case 5:
        for (double& v : m) v *= std::pow(10.0, exponent(rng));
        break;  // any scale
      case 6:
        m[2] = -m[1] * (1.0 + 1e-12 * unit(rng));
        m[3] = m[0];
        break;  // near rotation
      case 7:
        m[1] *= 1e-170;
        m[2] *= 1e170;
        break;  // unbalanced
      default:
        break;
    }
    std::array<double, 10> ours{}, theirs{};
    std::copy(m.begin(), m.end(), ours.begin());
    std::copy(m.begin(), m.end(), theirs.begin());
    sdre::detail::standardise_2x2(ours[0], ours[1], ours[2], ours[3], ours[4], ours[5], ours[6],
                                  ours[7], ours[8], ours[9]);
    double* t = theirs.data();
    dlanv2_(t, t + 1, t + 2, t + 3, t + 4, t + 5, t + 6, t + 7, t + 8, t + 9);
    bool equal = true;
    for (int k = 0; k < 10; ++k) equal = equal && same_bits(ours[k], theirs[k]);
    INFO("trial " << trial << ": [" << m[0] << " " << m[1] << "; " << m[2] << " " << m[3] << "]");
    REQUIRE(equal);
    (ours[5] != 0.0 ? complex_blocks : real_blocks) += 1;
  }
  CHECK(complex_blocks > 2000);  // both branches exercised
  CHECK(real_blocks > 2000);
}
