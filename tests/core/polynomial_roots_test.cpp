#include "core/polynomial_roots.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/polynomial_reference.hpp"

using sdre::polynomial_sign_changes;
using sdre::test::polynomial_from_roots;
using sdre::test::sign_change_mismatch;

namespace {

std::string describe(const std::vector<double>& c) {
  std::ostringstream out;
  out.precision(17);
  out << "coefficients:";
  for (double ck : c) out << ' ' << ck;
  return out.str();
}

bool strictly_inside_and_increasing(const std::vector<double>& x, double lo, double hi) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > lo && x[i] < hi)) return false;
    if (i > 0 && !(x[i] > x[i - 1])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("polynomial sign changes: random polynomials of degree 1 to 6 with known roots",
          "[polynomial]") {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // How close a reported change must be to its root: rounding moves a simple root by far less;
  // a root of multiplicity m only to about (ε · the size of p)^(1/m).
  const double window[] = {0.0, 1e-7, 1e-3, 5e-3};
  int multiple_roots_inside = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double s = trial % 2 == 0 ? 1.0 : 0.012;  // [0, 1] and the NST's [0, 12 mm]
    const int degree = 1 + (trial / 2) % 6;
    std::vector<std::pair<double, int>> roots;
    int total = 0;
    while (total < degree) {
      const double u = unit(rng);
      const int m = std::min(degree - total, u < 0.6 ? 1 : (u < 0.85 ? 2 : 3));
      const double r = -0.2 + 1.4 * unit(rng);
      const bool apart = std::abs(r) > 0.01 && std::abs(r - 1.0) > 0.01 &&
                         std::none_of(roots.begin(), roots.end(), [&](const auto& root) {
                           return std::abs(root.first - r * s) < 0.05 * s;
                         });
      if (!apart) continue;
      roots.emplace_back(r * s, m);
      total += m;
    }
    const double a = (unit(rng) < 0.5 ? -1.0 : 1.0) * (0.5 + 1.5 * unit(rng)) *
                     std::pow(1.0 / s, degree);  // p of order 1 on the interval
    const std::vector<double> c = polynomial_from_roots(a, roots);
    const std::vector<double> changes = polynomial_sign_changes(c, 0.0, s);
    INFO("trial " << trial << ", " << describe(c));
    CHECK(strictly_inside_and_increasing(changes, 0.0, s));
    std::vector<int> near(roots.size(), 0);
    for (double x : changes) {
      std::size_t j = 0;
      while (j < roots.size() && std::abs(x - roots[j].first) > window[roots[j].second] * s) {
        ++j;
      }
      INFO("a sign change at " << x);
      REQUIRE(j < roots.size());  // every change is at a known root
      ++near[j];
    }
    for (std::size_t j = 0; j < roots.size(); ++j) {
      const auto [r, m] = roots[j];
      INFO("root " << r << " of multiplicity " << m);
      if (r <= 0.0 || r >= s) {
        CHECK(near[j] == 0);
      } else if (m == 1) {
        CHECK(near[j] == 1);
      } else {
        CHECK(near[j] % 2 == m % 2);  // a crossing, or none, up to rounding's extra pairs
        ++multiple_roots_inside;
      }
    }
    CHECK(sign_change_mismatch(c, 0.0, s, changes, 20000).empty());
  }
  CHECK(multiple_roots_inside > 50);  // double and triple roots were exercised
}

TEST_CASE("polynomial sign changes: tangencies, roots at the ends and at critical points",
          "[polynomial]") {
  SECTION("a double root touches zero: no sign change") {
    CHECK(polynomial_sign_changes(polynomial_from_roots(1.0, {{0.5, 2}}), 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes(polynomial_from_roots(-3.0, {{0.25, 2}, {0.75, 2}}), 0.0, 1.0)
              .empty());
  }
  SECTION("a triple root is one crossing, where rounding decides p's sign") {
    // (x − 0.5)³ evaluates to rounding (~1e-16) within about 5e-6 of the root.
    const std::vector<double> changes =
        polynomial_sign_changes(polynomial_from_roots(1.0, {{0.5, 3}}), 0.0, 1.0);
    REQUIRE(changes.size() == 1);
    CHECK(changes[0] == Approx(0.5).margin(1e-5));
  }
  SECTION("a root at a critical point of the level below (x³ − x: 0 between ±1/√3)") {
    const std::vector<double> changes = polynomial_sign_changes({0.0, -1.0, 0.0, 1.0}, -2.0, 2.0);
    REQUIRE(changes.size() == 3);
    CHECK(changes[0] == Approx(-1.0).epsilon(1e-15));
    CHECK(changes[1] == 0.0);
    CHECK(changes[2] == Approx(1.0).epsilon(1e-15));
  }
  SECTION("a root at an end of the interval is not inside it") {
    CHECK(polynomial_sign_changes({0.0, 1.0}, 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes({-1.0, 1.0}, 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes({-0.5, 1.0}, 0.0, 1.0) == std::vector<double>{0.5});
  }
  SECTION("constants, zero, trailing zeros, an empty interval") {
    CHECK(polynomial_sign_changes({}, 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes({0.0, 0.0}, 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes({2.0}, 0.0, 1.0).empty());
    CHECK(polynomial_sign_changes({-0.5, 1.0, 0.0, 0.0}, 0.0, 1.0) == std::vector<double>{0.5});
    CHECK(polynomial_sign_changes({-0.5, 1.0}, 1.0, 0.0).empty());
  }
  SECTION("ten simple roots (k/11), each isolated") {
    std::vector<std::pair<double, int>> roots;
    for (int k = 1; k <= 10; ++k) roots.emplace_back(k / 11.0, 1);
    const std::vector<double> c = polynomial_from_roots(1.0, roots);
    const std::vector<double> changes = polynomial_sign_changes(c, 0.0, 1.0);
    REQUIRE(changes.size() == 10);
    for (int k = 1; k <= 10; ++k) CHECK(changes[k - 1] == Approx(k / 11.0).epsilon(1e-9));
  }
}

TEST_CASE("polynomial sign changes: high degrees neither overflow nor miss a change",
          "[polynomial]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int degree : {20, 60, 200}) {
    std::vector<double> c(degree + 1);
    for (double& ck : c) ck = normal(rng) * 1e250;  // the derivatives (k! growth) overflow unscaled
    for (const auto& [lo, hi] : {std::pair{0.0, 1.0}, std::pair{-1.5, 1.5}}) {
      const std::vector<double> changes = polynomial_sign_changes(c, lo, hi);
      INFO("degree " << degree << " on [" << lo << ", " << hi << "]");
      CHECK(strictly_inside_and_increasing(changes, lo, hi));
      CHECK(sign_change_mismatch(c, lo, hi, changes, 200000).empty());
    }
  }
}

TEST_CASE("polynomial sign changes: contract errors", "[polynomial][errors]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(polynomial_sign_changes({0.0, 1.0}, 0.0, inf), std::invalid_argument);
  CHECK_THROWS_AS(polynomial_sign_changes({0.0, std::nan("")}, 0.0, 1.0), std::invalid_argument);
}
