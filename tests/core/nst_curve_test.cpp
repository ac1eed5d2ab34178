#include "core/nst_curve.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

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
