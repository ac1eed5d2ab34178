#include "solvers/nlopt_optimizer.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace {

sdre::NloptProblem box(int n, double lo, double hi) {
  sdre::NloptProblem p;
  p.lower = Eigen::VectorXd::Constant(n, lo);
  p.upper = Eigen::VectorXd::Constant(n, hi);
  return p;
}

// Rastrigin-like: global minimum 0 at x = (0.3, −0.2), many local minima around it.
double bumpy(const Eigen::VectorXd& x) {
  const double a = x[0] - 0.3, b = x[1] + 0.2;
  return a * a + b * b + 0.5 * (2.0 - std::cos(6.0 * a) - std::cos(6.0 * b));
}

}  // namespace

TEST_CASE("nlopt: a local algorithm finds the minimum of a shifted quadratic", "[nlopt]") {
  for (const char* algorithm : {"LN_SBPLX", "LN_BOBYQA", "LN_COBYLA"}) {
    auto p = box(3, -5, 5);
    p.evaluate = [](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd>) {
      return (x - Eigen::Vector3d(1.0, -2.0, 0.5)).squaredNorm() + 3.0;
    };
    sdre::NloptSettings s;
    s.algorithm = algorithm;
    s.max_evaluations = 2000;
    s.xtol_rel = 1e-10;
    const auto r = sdre::nlopt_minimize(p, s, Eigen::VectorXd::Zero(3));
    INFO(algorithm << ": " << r.status);
    CHECK((r.x - Eigen::Vector3d(1.0, -2.0, 0.5)).norm() < 1e-5);
    CHECK(r.f == Approx(3.0).margin(1e-9));
    CHECK(r.evaluations <= 2000);
  }
}

TEST_CASE("nlopt: COBYLA honours an inequality constraint (analytic optimum)", "[nlopt]") {
  // min x0 + x1 s.t. x0² + x1² ≤ 1: the optimum is −(1, 1)/√2, f = −√2.
  auto p = box(2, -2, 2);
  p.constraints = 1;
  p.evaluate = [](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> c) {
    c[0] = x.squaredNorm() - 1.0;
    return x.sum();
  };
  sdre::NloptSettings s;
  s.algorithm = "LN_COBYLA";
  s.max_evaluations = 1000;
  s.xtol_rel = 1e-10;
  const auto r = sdre::nlopt_minimize(p, s, Eigen::Vector2d(0.5, -0.5));
  CHECK(r.max_constraint <= 0.0);
  CHECK(r.f == Approx(-std::sqrt(2.0)).epsilon(1e-6));
  CHECK(r.x[0] == Approx(-1.0 / std::sqrt(2.0)).epsilon(1e-4));
}

TEST_CASE("nlopt: a global algorithm escapes the local minima; a seeded stochastic run repeats",
          "[nlopt]") {
  auto p = box(2, -3, 3);
  p.evaluate = [](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd>) { return bumpy(x); };
  sdre::NloptSettings s;
  s.algorithm = "GN_DIRECT_L";
  s.max_evaluations = 3000;
  s.xtol_rel = 0.0;
  const Eigen::VectorXd start = Eigen::Vector2d(2.5, 2.5);  // inside another basin
  const auto direct = sdre::nlopt_minimize(p, s, start);
  CHECK(direct.f < 1e-3);

  s.algorithm = "GN_CRS2_LM";
  s.seed = 42;
  s.max_evaluations = 400;
  const auto a = sdre::nlopt_minimize(p, s, start);
  const auto b = sdre::nlopt_minimize(p, s, start);
  CHECK(a.x == b.x);  // bit for bit
  CHECK(a.f == b.f);
  CHECK(a.evaluations == b.evaluations);
  // The generator is per thread: two runs at once on two threads repeat the serial one.
  sdre::NloptResult t1, t2;
  std::thread first([&] { t1 = sdre::nlopt_minimize(p, s, start); });
  std::thread second([&] { t2 = sdre::nlopt_minimize(p, s, start); });
  first.join();
  second.join();
  CHECK(t1.x == a.x);
  CHECK(t2.x == a.x);
  s.seed = 43;
  const auto c = sdre::nlopt_minimize(p, s, start);
  CHECK(c.x != a.x);
}

TEST_CASE("nlopt: the budget is exact and a stop request keeps the best point", "[nlopt]") {
  auto p = box(2, -3, 3);
  int calls = 0;
  std::atomic<bool> stop{false};
  p.evaluate = [&](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd>) {
    if (++calls == 25) stop.store(true);
    return bumpy(x);
  };
  sdre::NloptSettings s;
  s.algorithm = "GN_DIRECT_L";
  s.max_evaluations = 17;
  auto r = sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero());
  CHECK(r.evaluations == 17);
  CHECK(calls == 17);
  calls = 0;
  s.max_evaluations = 1000;
  r = sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero(), &stop);
  CHECK(r.stopped);
  CHECK(r.status == "forced_stop");
  CHECK(r.evaluations == 25);
  CHECK(std::isfinite(r.f));
  CHECK(r.f == Approx(bumpy(r.x)));
}

TEST_CASE("nlopt: an exception in the objective comes back as itself", "[nlopt]") {
  auto p = box(2, -1, 1);
  p.evaluate = [](const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) -> double {
    throw std::domain_error("the plant exploded");
  };
  sdre::NloptSettings s;
  CHECK_THROWS_MATCHES(sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero()), std::domain_error,
                       Catch::Message("the plant exploded"));
}

TEST_CASE("nlopt: bad names and unsupported constraints are errors that say why", "[nlopt]") {
  auto p = box(2, -1, 1);
  p.evaluate = [](const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd>) { return x.sum(); };
  sdre::NloptSettings s;
  s.algorithm = "LN_SIMPLEXX";
  CHECK_THROWS_WITH(sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero()),
                    Catch::Contains("unknown") && Catch::Contains("LN_SBPLX"));
  s.algorithm = "LD_LBFGS";
  CHECK_THROWS_WITH(sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero()),
                    Catch::Contains("needs gradients"));
  s.algorithm = "LN_SBPLX";
  p.constraints = 1;
  CHECK_THROWS_WITH(sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero()),
                    Catch::Contains("does not handle inequality constraints"));
  s.algorithm = "AUGLAG";
  CHECK_THROWS_WITH(sdre::nlopt_minimize(p, s, Eigen::Vector2d::Zero()),
                    Catch::Contains("needs a local_algorithm"));
  CHECK(sdre::nlopt_supports_constraints("GN_ISRES"));
  CHECK_FALSE(sdre::nlopt_supports_constraints("GN_CRS2_LM"));
}
