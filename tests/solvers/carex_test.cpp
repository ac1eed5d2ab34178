// CAREX accuracy (Abels & Benner, SLICOT working note 1999-14): every backend on the collection's
// cases with closed-form solutions (solvers/carex.hpp builds them from the recipes), forward error
// ||X - X_exact||_F / ||X_exact||_F against a per-case tolerance from the case's condition number.
//
// Tolerance: a solver that is backward stable in A, G and Q has a forward error of at most about
// kappa * eps, kappa the first-order relative condition number of the CARE at X (Byers; computed
// here from the Kronecker form of the closed-loop Lyapunov operator). We allow c * n * kappa * eps
// with c = 20, the slack of the O(n) rounding in forming H, the Schur form and the solve for X,
// and never less than 10 n eps (the rounding of X itself and of the closed form). For the n = 64
// circulant case (#16) kappa is not formed (a 4096 x 4096 operator); its closed loop has every
// eigenvalue <= -1 and G = Q = I, so ||Omega^{-1}|| <= 1/2 and kappa <= 1 + ||A|| ||X|| + ||X||^2
// relative to ||X||: a few units; we allow 1e-13. SLICOT SB02MD is solved in the same test and
// must not be more accurate than the backends by more than the rounding floor (the issue's
// "at least as good as the best of SciPy and SLICOT"; SciPy is compared in solvers/README.md).
#include "solvers/carex.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "solvers/detail/slicot_sb02md.hpp"
#include "solvers/riccati_solver.hpp"

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
}

TEST_CASE("CAREX closed-form cases: every backend reaches a forward error within its condition") {
  for (const sdre::CarexCase& c : sdre::carex_closed_form_cases()) {
    const int n = static_cast<int>(c.A.rows());
    const Eigen::MatrixXd G = c.B * c.R.llt().solve(c.B.transpose());
    double tol = 1e-13;
    double kappa = std::numeric_limits<double>::quiet_NaN();
    if (n <= 8) {
      kappa = sdre::care_condition_number(c.A, G, c.Q, c.X);
      tol = std::max(20.0 * n * kappa * kEps, 10.0 * n * kEps);
    }
    sdre::detail::Sb02md slicot(n);
    REQUIRE(slicot.solve(c.A, c.B, c.Q, c.R) == 0);
    const double slicot_error = (slicot.x() - c.X).norm() / c.X.norm();
    // The direct backends; ipopt-lmi is the slow independent route, checked in ipopt_lmi_test.cpp.
    for (const std::string name : {"schur", "newton-kleinman"}) {
      // Case 2.4 has Hamiltonian eigenvalues +-sqrt(2) eps = +-1.4e-7 with ||H||_1 ~ 3: genuine,
      // but inside the default imaginary_axis_tolerance (1e-7 ||H||_1, set to reject a Jordan pair
      // on the axis). The collection is run with 1e-9 (see solvers/README.md).
      sdre::RiccatiSettings settings;
      settings.imaginary_axis_tolerance = 1e-9;
      const sdre::RiccatiResult r =
          sdre::make_riccati_solver(name, settings)->solve({c.A, c.B, c.Q, c.R});
      INFO(c.name << " " << name << ": " << sdre::to_string(r.status) << " " << r.detail
                  << ", kappa " << kappa << ", SB02MD error " << slicot_error);
      REQUIRE(r.ok());
      const double error = (r.X - c.X).norm() / c.X.norm();
      INFO("forward error " << error << ", tolerance " << tol);
      CHECK(error <= tol);
      CHECK(error <= std::max(slicot_error, 10.0 * n * kEps));
    }
  }
}

TEST_CASE("CARE condition number: a scalar CARE has the closed form kappa") {
  // 2 a x - g x^2 + q = 0: dx (2 (a - g x)) = -(2 x da - x^2 dg + dq), so
  // kappa = (|q| + 2 |a| |x| + g x^2) / (2 |a - g x| |x|) in the Frobenius (= absolute) norm.
  const double a = -1.5, g = 2.0, q = 3.0;
  const double x = q / (std::sqrt(a * a + g * q) - a);
  Eigen::MatrixXd A(1, 1), G(1, 1), Q(1, 1), X(1, 1);
  A << a;
  G << g;
  Q << q;
  X << x;
  const double expected = (q + 2 * std::abs(a) * x + g * x * x) / (2 * std::abs(a - g * x) * x);
  CHECK(sdre::care_condition_number(A, G, Q, X) == Approx(expected).epsilon(1e-12));
}
