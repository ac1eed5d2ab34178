#include "core/nst_curve.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/polynomial_reference.hpp"
#include "tests/support/test_arms.hpp"

using sdre::NstCurve;
using sdre::NstCurveSettings;
using sdre::OutOfRangePolicy;
using sdre::TendonRegime;

namespace {
// The paper's NST polynomial (section 5), ascending powers, N with l in m.
NstCurveSettings paper_curve(OutOfRangePolicy policy = OutOfRangePolicy::kEndSlope) {
  return {{0.0, -5.63e2, 1.27e6, -4.38e8, 8.03e10, -6.6e12, 2.12e14}, 0.0, 0.012, policy};
}
}  // namespace

TEST_CASE("NST curve: slack, the dip near zero, and the fitted range", "[nst]") {
  const NstCurve curve(paper_curve());
  SECTION("a tendon cannot push") {
    CHECK(curve.evaluate(-1e-3).tension == 0.0);
    CHECK(curve.evaluate(-1e-3).regime == TendonRegime::kSlack);
    CHECK(curve.evaluate(0.0).regime == TendonRegime::kSlack);
    CHECK(curve.evaluate(std::nan("")).regime == TendonRegime::kSlack);
  }
  SECTION("the negative dip of the fit is clipped to zero tension and zero slope") {
    const double l = 2e-4;  // the polynomial is about -0.06 N here
    REQUIRE(curve.polynomial(l) < 0.0);
    CHECK(curve.evaluate(l).tension == 0.0);
    CHECK(curve.evaluate(l).stiffness == 0.0);
    CHECK(curve.evaluate(l).regime == TendonRegime::kClipped);
  }
  SECTION("inside the fit, tension and slope are the polynomial and its derivative") {
    const double l = 4e-3;
    const double h = 1e-8;
    CHECK(curve.tension(l) == Approx(curve.polynomial(l)).epsilon(1e-15));
    CHECK(curve.stiffness(l) ==
          Approx((curve.polynomial(l + h) - curve.polynomial(l - h)) / (2 * h)).epsilon(1e-7));
    CHECK(curve.curvature(l) ==
          Approx((curve.stiffness(l + h) - curve.stiffness(l - h)) / (2 * h)).epsilon(1e-6));
  }
  SECTION("end-slope policy continues linearly beyond the fit and flags it") {
    const double end = 0.012;
    const double l = 0.028;
    const auto s = curve.evaluate(l);
    CHECK(s.regime == TendonRegime::kAboveRange);
    CHECK(s.stiffness == Approx(curve.polynomial_slope(end)));
    CHECK(s.tension == Approx(curve.polynomial(end) + curve.polynomial_slope(end) * (l - end)));
    CHECK(s.tension < 1000.0);  // the polynomial itself gives about 29 kN here
  }
  SECTION("polynomial policy extrapolates the fit and still flags it") {
    const NstCurve raw(paper_curve(OutOfRangePolicy::kPolynomial));
    const auto s = raw.evaluate(0.028);
    CHECK(s.regime == TendonRegime::kAboveRange);
    CHECK(s.tension == Approx(raw.polynomial(0.028)));
    CHECK(s.tension > 2.9e4);
  }
  SECTION("regime counts") {
    sdre::TendonRegimeCounts counts;
    for (double l : {-1e-3, 2e-4, 4e-3, 0.02, 0.03}) counts.add(curve.evaluate(l).regime);
    CHECK(counts.slack == 1);
    CHECK(counts.clipped == 1);
    CHECK(counts.out_of_range == 2);
  }
}

TEST_CASE("NST curve: inverse problems of the operating point", "[nst]") {
  const NstCurve curve(paper_curve());
  SECTION("tension 5 N (the paper's bias) is at about 4.15 mm") {
    const double l = curve.elongation_for_tension(5.0);
    CHECK(curve.tension(l) == Approx(5.0).epsilon(1e-13));
    CHECK(l == Approx(4.146e-3).epsilon(1e-3));
  }
  SECTION("stiffness inverse") {
    const double l = curve.elongation_for_stiffness(15000.0);
    CHECK(curve.stiffness(l) == Approx(15000.0).epsilon(1e-12));
  }
  SECTION("targets outside the fit are errors that say so") {
    CHECK_THROWS_WITH(curve.elongation_for_tension(1e4),
                      Catch::Contains("not reached inside the NST's fitted range"));
    CHECK_THROWS_WITH(curve.elongation_for_tension(-1.0), Catch::Contains("positive tension"));
    CHECK_THROWS_WITH(curve.elongation_for_stiffness(1e8), Catch::Contains("stiffness"));
  }
}

TEST_CASE("NST curve: a fit that starts above zero, under the end-slope policy", "[nst]") {
  // The paper's polynomial fitted over [2, 12] mm: below 2 mm the tension is the line through
  // f(2 mm) = 1.537 N with slope 1343 N/m, which leaves zero at 0.8557 mm.
  auto settings = paper_curve();
  settings.fit_min = 0.002;
  const NstCurve curve(settings);
  const double zero = 0.002 - curve.polynomial(0.002) / curve.polynomial_slope(0.002);
  REQUIRE(zero == Approx(8.5568e-4).epsilon(1e-4));
  SECTION("the kinks are those of the line and the fit, not the polynomial's below the fit") {
    // The polynomial's own dip ends at 0.532 mm, where the line is still zero: no kink there.
    REQUIRE(curve.kinks().size() == 3);
    CHECK(curve.kinks()[0] == Approx(zero).epsilon(1e-12));
    CHECK(curve.kinks()[1] == 0.002);
    CHECK(curve.kinks()[2] == 0.012);
    const double h = 1e-9;
    CHECK(curve.tension(zero - h) == 0.0);
    CHECK(curve.tension(zero + h) > 0.0);
    CHECK(curve.tension(5.317e-4 + 1e-6) == 0.0);
  }
  SECTION("a target tension below the fit's is not reached inside it") {
    CHECK_THROWS_WITH(curve.elongation_for_tension(1.0),
                      Catch::Contains("not reached inside the NST's fitted range"));
    const double l = curve.elongation_for_tension(5.0);
    CHECK(curve.tension(l) == Approx(5.0).epsilon(1e-13));
  }
  SECTION("a fit whose line below it is positive at l = 0 would make the tension jump there") {
    // p = 1000 l - 2e4 l^2 on [5, 20] mm: the line through f(5 mm) = 4.5 N, slope 800 N/m, is
    // 0.5 N at l = 0, where a slack tendon has none (eq. 19).
    CHECK_THROWS_WITH(NstCurve({{0.0, 1000.0, -2e4}, 0.005, 0.020, OutOfRangePolicy::kEndSlope}),
                      Catch::Contains("jump at l = 0"));
    CHECK_NOTHROW(NstCurve({{0.0, 1000.0, -2e4}, 0.005, 0.020, OutOfRangePolicy::kPolynomial}));
  }
  SECTION("a target tension below the fit of a curve from 5 mm") {
    settings.fit_min = 0.005;  // f(5 mm) = 7.06 N: the paper's 5 N bias lies below the fit
    CHECK_THROWS_WITH(NstCurve(settings).elongation_for_tension(5.0),
                      Catch::Contains("not reached inside the NST's fitted range"));
  }
}

TEST_CASE("NST curve: the inverses converge on any fitted range of doubles", "[nst]") {
  // 200 halvings of [0, 1e45] m end 1e-15 m wide, far from the 4 mm root (4e-18 m wide needed).
  auto settings = paper_curve();
  settings.fit_max = 1e45;
  const NstCurve wide(settings);
  CHECK(wide.tension(wide.elongation_for_tension(5.0)) == Approx(5.0).epsilon(1e-13));
  CHECK(wide.stiffness(wide.elongation_for_stiffness(15320.0)) == Approx(15320.0).epsilon(1e-12));
  settings.fit_max = 1e300;  // the polynomial overflows there
  CHECK_THROWS_WITH(NstCurve(settings),
                    Catch::Contains("overflows at the end of the fitted range"));
}

TEST_CASE("NST curve: a stiffness inside the slope's jump is not reached", "[nst][errors]") {
  // Where the clipped dip ends (0.532 mm) the slope jumps from 0 to 461.8 N/m: no elongation has
  // a slope of 200 N/m, and the scan's bisection would otherwise return the jump.
  const NstCurve curve(paper_curve());
  for (double stiffness : {100.0, 200.0, 400.0}) {
    CAPTURE(stiffness);
    CHECK_THROWS_WITH(curve.elongation_for_stiffness(stiffness),
                      Catch::Contains("jumps from 0 to 461.76"));
  }
  const double l = curve.elongation_for_stiffness(500.0);  // just above the jump: reached
  CHECK(curve.stiffness(l) == Approx(500.0).epsilon(1e-10));
  // A linear curve has its slope from l = 0 on: the bracket shrinks onto 0, whose middle rounds
  // to 0 (slack), but the slope is reached (review).
  const NstCurve linear({{0.0, 1000.0}, 0.0, 0.01, OutOfRangePolicy::kEndSlope});
  CHECK(linear.stiffness(linear.elongation_for_stiffness(1000.0)) == 1000.0);
}

TEST_CASE("NST curve: invalid curves are rejected", "[nst][errors]") {
  auto s = paper_curve();
  SECTION("non-monotone on the fitted range") {
    s.coefficients = {0.0, 100.0, -1e5};  // rises then falls inside [0, 12 mm]
    CHECK_THROWS_WITH(NstCurve(s), Catch::Contains("not monotone"));
  }
  SECTION("f(0) != 0") {
    s.coefficients[0] = 1.0;
    CHECK_THROWS_WITH(NstCurve(s), Catch::Contains("f_t(0) must be 0"));
  }
  SECTION("empty range") {
    s.fit_max = 0.0;
    CHECK_THROWS_WITH(NstCurve(s), Catch::Contains("fitted_range"));
  }
  SECTION("policy names") {
    CHECK(sdre::out_of_range_policy_from_string("end-slope") == OutOfRangePolicy::kEndSlope);
    CHECK_THROWS_WITH(sdre::out_of_range_policy_from_string("clamp"),
                      Catch::Contains("expected 'end-slope' or 'polynomial'"));
  }
}

TEST_CASE("NST curve: kinks are where the tension is not smooth", "[nst]") {
  const NstCurve curve(paper_curve());
  const auto& kinks = curve.kinks();
  REQUIRE(kinks.size() == 2);  // the end of the dip and the end of the fit
  CHECK(curve.polynomial(kinks[0]) == Approx(0.0).margin(1e-12));
  CHECK(kinks[0] == Approx(5.317e-4).epsilon(1e-3));
  CHECK(kinks[1] == 0.012);
  // At the end of the dip the slope jumps from 0 to about 462 N/m; at the end of the fit the
  // end-slope continuation keeps the slope and drops the curvature.
  const double h = 1e-8;
  const double k0 = kinks[0];
  CHECK((curve.tension(k0 + h) - curve.tension(k0)) / h == Approx(461.8).epsilon(1e-3));
  CHECK(curve.tension(k0 - h) == 0.0);
  CHECK(curve.stiffness(0.012 + h) == Approx(curve.stiffness(0.012 - h)).epsilon(1e-5));
  CHECK(curve.curvature(0.012 - h) > 1e6);
  CHECK(curve.curvature(0.012 + h) == 0.0);
  const NstCurve raw(paper_curve(OutOfRangePolicy::kPolynomial));
  CHECK(raw.kinks().size() == 1);
  const NstCurve no_dip({{0.0, 100.0, 1e5}, 0.0, 0.01, OutOfRangePolicy::kPolynomial});
  CHECK(no_dip.kinks() == std::vector<double>{0.0});
}

namespace {

// The constructor's verdict on a curve fitted over [fit_min, fit_max].
bool accepted(const NstCurveSettings& s) {
  try {
    const NstCurve curve(s);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// The kinks against the dense-grid reference: 0 by its rule, the others where the grid sees p
// change sign on (1e-9 fit_max, fit_max). Under the polynomial policy (no end-of-fit kinks).
std::string kinks_mismatch(const NstCurve& curve, int grid) {
  const auto& s = curve.settings();
  const double lo = 1e-9 * s.fit_max;
  std::vector<double> inside = curve.kinks();
  const bool zero = curve.polynomial(lo) > 0.0 || curve.polynomial_slope(0.0) > 0.0;
  if (zero != (!inside.empty() && inside.front() == 0.0)) return "the kink at 0";
  if (zero) inside.erase(inside.begin());
  return sdre::test::sign_change_mismatch(s.coefficients, lo, s.fit_max, inside, grid);
}

}  // namespace

TEST_CASE("NST curve: the monotone verdict and the kinks agree with a dense grid", "[nst]") {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kGrid = 200000;
  int accepted_count = 0;
  int rejected_count = 0;
  int undecided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // a l Π (l − r)^m, degree 1 to 6, on [0, 1] or [0.3, 1]. Half the trials keep every root at
    // or below fit_min with a > 0: monotone on the fit (Gauss–Lucas), with kinks below it.
    const int degree = 1 + trial % 6;
    const double fit_min = (trial / 6) % 2 == 0 ? 0.0 : 0.3;
    const bool monotone_by_construction = (trial / 12) % 2 == 0;
    std::vector<std::pair<double, int>> roots{{0.0, 1}};
    for (int total = 1; total < degree;) {
      const double u = unit(rng);
      const int m = std::min(degree - total, u < 0.6 ? 1 : (u < 0.85 ? 2 : 3));
      const double r =
          monotone_by_construction ? -0.3 + (fit_min + 0.3) * unit(rng) : -0.2 + 1.4 * unit(rng);
      roots.emplace_back(r, m);
      total += m;
    }
    const double a =
        (monotone_by_construction || unit(rng) < 0.5 ? 1.0 : -1.0) * (0.5 + 10.0 * unit(rng));
    const NstCurveSettings s{sdre::test::polynomial_from_roots(a, roots), fit_min, 1.0,
                             OutOfRangePolicy::kPolynomial};
    INFO("trial " << trial << ", first coefficients " << s.coefficients[1] << ", "
                  << s.coefficients.back() << ", degree " << degree);
    // The grid resolves a fall to about |p''| h² ≲ 1e-8 here: falls near the threshold are
    // left to the exact cases below.
    const double tolerance =
        1e-9 * std::max(1.0, std::abs(sdre::test::horner(s.coefficients, 1.0)));
    const double fall = sdre::test::dense_grid_largest_fall(s.coefficients, fit_min, 1.0, kGrid);
    if (fall > 0.01 * tolerance && fall < 100 * tolerance) {
      ++undecided;
      continue;
    }
    const bool monotone = fall <= tolerance;
    const bool ok = accepted(s);
    CHECK(ok == monotone);
    if (monotone_by_construction) CHECK(monotone);
    if (!monotone || !ok) {
      ++rejected_count;
      continue;
    }
    ++accepted_count;
    CHECK(kinks_mismatch(NstCurve(s), kGrid).empty());
  }
  CHECK(accepted_count > 100);
  CHECK(rejected_count > 50);
  CHECK(undecided < 5);
}

TEST_CASE("NST curve: tangencies and curves that decrease only slightly", "[nst]") {
  SECTION("p' touches zero inside the fit (1e6 ((l − r)³ + r³)): monotone, one kink at 0") {
    for (double r : {0.004, 0.006, 0.0095}) {
      NstCurveSettings s{sdre::test::polynomial_from_roots(1e6, {{r, 3}}), 0.0, 0.012,
                         OutOfRangePolicy::kPolynomial};
      s.coefficients[0] = 0.0;  // + 1e6 r³: p' = 3e6 (l − r)² ≥ 0, p > 0 on (0, 12 mm]
      const NstCurve curve(s);
      CHECK(curve.kinks() == std::vector<double>{0.0});
    }
  }
  SECTION("p touches zero inside the fit (l (l − r)²): a tangency is no kink") {
    for (double r : {0.3, 0.5}) {
      const NstCurveSettings s{sdre::test::polynomial_from_roots(1.0, {{0.0, 1}, {r, 2}}), r, 1.0,
                               OutOfRangePolicy::kPolynomial};
      const NstCurve curve(s);
      CHECK(curve.kinks().front() == 0.0);
      CHECK(kinks_mismatch(curve, 200000).empty());
      CHECK(curve.kinks().size() % 2 == 1);  // 0, then pairs of rounding at most
    }
  }
  SECTION("a local maximum and minimum w apart fall by w³/2: rejected above 1e-9 of scale") {
    // p = l³ − 1.5 (u + v) l² + 3 u v l, p' = 3 (l − u)(l − v), u, v = 0.5 ∓ w/2; p(1) < 1 so
    // the tolerance is 1e-9 N. A grid of 20,000 cells sees at most 1.2e-10 per cell here.
    const auto curve = [](double fall) {
      const double w = std::cbrt(2.0 * fall);
      const double u = 0.5 - 0.5 * w;
      const double v = 0.5 + 0.5 * w;
      return NstCurveSettings{
          {0.0, 3.0 * u * v, -1.5 * (u + v), 1.0}, 0.0, 1.0, OutOfRangePolicy::kEndSlope};
    };
    CHECK_THROWS_WITH(NstCurve(curve(3e-9)),
                      Catch::Contains("not monotone") && Catch::Contains("at l = 0.499") &&
                          Catch::Contains(" m to ") && Catch::Contains("at l = 0.500"));
    CHECK_NOTHROW(NstCurve(curve(0.3e-9)));
  }
  SECTION("a decrease while p < 0 is clipped away (l² (l − 0.5) falls on (0, 1/3))") {
    const NstCurve curve({sdre::test::polynomial_from_roots(1.0, {{0.0, 2}, {0.5, 1}}), 0.0, 1.0,
                          OutOfRangePolicy::kPolynomial});
    REQUIRE(curve.kinks().size() == 1);
    CHECK(curve.kinks()[0] == Approx(0.5).epsilon(1e-15));
  }
}

TEST_CASE("NST curve: the arms of data/arms, exact checks against a dense grid", "[nst]") {
  for (bool printed : {false, true}) {
    const NstCurveSettings s = sdre::test::paper_arm_file(printed).parameters.nst;
    const NstCurve curve(s);
    INFO((printed ? "printed" : "nominal") << " arm");
    CHECK(sdre::test::dense_grid_largest_fall(s.coefficients, s.fit_min, s.fit_max, 1000000) <=
          1e-9 * curve.polynomial(s.fit_max));
    REQUIRE(curve.kinks().size() == 2);
    CHECK(curve.kinks()[1] == s.fit_max);
    NstCurveSettings raw = s;
    raw.policy = OutOfRangePolicy::kPolynomial;
    CHECK(kinks_mismatch(NstCurve(raw), 1000000).empty());
    CHECK(NstCurve(raw).kinks() == std::vector<double>{curve.kinks()[0]});
  }
  // Perturbed paper curves (each coefficient by up to ±30 %): the verdict matches the grid.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> factor(0.7, 1.3);
  int rejected = 0;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    NstCurveSettings s = paper_curve(OutOfRangePolicy::kPolynomial);
    for (std::size_t k = 1; k < s.coefficients.size(); ++k) s.coefficients[k] *= factor(rng);
    const double tolerance =
        1e-9 * std::max(1.0, std::abs(sdre::test::horner(s.coefficients, 0.012)));
    const double fall = sdre::test::dense_grid_largest_fall(s.coefficients, 0.0, 0.012, 200000);
    if (fall > 0.01 * tolerance && fall < 100 * tolerance) continue;
    ++compared;
    INFO("trial " << trial << ", fall on the grid " << fall);
    CHECK(accepted(s) == (fall <= tolerance));
    if (fall > tolerance) {
      ++rejected;
    } else {
      CHECK(kinks_mismatch(NstCurve(s), 200000).empty());
    }
  }
  CHECK(compared > 190);
  CHECK(rejected > 10);
  CHECK(rejected < compared - 10);
}
