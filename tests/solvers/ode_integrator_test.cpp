#include "solvers/ode_integrator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

using sdre::OdeAdvanceResult;
using sdre::OdeFunctions;
using sdre::OdeIntegrator;
using sdre::OdeIntegratorSettings;
using sdre::OdeMethod;
using sdre::OdeStatus;
using ConstVector = OdeFunctions::ConstVector;
using Vector = OdeFunctions::Vector;
using Matrix = OdeFunctions::Matrix;

namespace {

constexpr double kSample = 1e-3;  // the project's default sample period [s]
constexpr double kPi = 3.14159265358979323846;

// Tight settings for comparisons against closed forms. CVODE keeps the local error of each step
// below about rtol |x| + atol, so the global error grows with the number of steps, and every
// restart (one per sample, because the input jumps) begins again at order 1 with small steps
// that each add up to ~rtol. Two bounds follow, relative to the solution's scale: over ~100
// restarts the error stays below 1e-8 = 100 rtol; over longer runs it grows at most linearly,
// by less than kErrorPerRestart per restart (measured 0.05-1.7 rtol, depending on the problem
// and method). The measured values are noted at each check.
constexpr double kRtol = 1e-10;
constexpr double kErrorPerRestart = 2.5 * kRtol;

OdeIntegratorSettings tight(OdeMethod method = OdeMethod::kBdf) {
  OdeIntegratorSettings s;
  s.method = method;
  s.rtol = kRtol;
  s.atol = 1e-14;
  return s;
}

// xdot = A x + B u with u held (set between intervals), Jacobian A.
struct LinearPlant {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::VectorXd u;
  long rhs_calls = 0;
  long jacobian_calls = 0;
  OdeFunctions functions() {
    OdeFunctions f;
    f.rhs = [this](double, const ConstVector& x, Vector xdot) {
      ++rhs_calls;
      xdot.noalias() = A * x + B * u;
    };
    f.jacobian = [this](double, const ConstVector&, Matrix j) {
      ++jacobian_calls;
      j = A;
    };
    return f;
  }
};

// A stiff-ish 4-state system: eigenvalues -1, -10, -300, -3000 [1/s] in a non-orthogonal basis,
// two inputs. The fastest mode is 3x faster than the 1 ms sample.
LinearPlant stiff_plant() {
  Eigen::MatrixXd V(4, 4);
  V << 1.0, 0.5, 0.0, 0.2, 0.0, 1.0, 0.3, 0.0, 0.1, 0.0, 1.0, 0.4, 0.0, 0.2, 0.0, 1.0;
  const Eigen::Vector4d lambda(-1.0, -10.0, -300.0, -3000.0);
  LinearPlant p;
  p.A = V * lambda.asDiagonal() * V.inverse();
  p.B = Eigen::MatrixXd(4, 2);
  p.B << 0.0, 1.0, 1.0, 0.0, 0.5, 0.0, 0.0, 2.0;
  p.u = Eigen::VectorXd::Zero(2);
  return p;
}

// Zero-order-hold discretisation over T: [Phi Gamma] = top rows of expm([[A B]; [0 0]] T).
void zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T, Eigen::MatrixXd& Phi,
         Eigen::MatrixXd& Gamma) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, m) = B * T;
  const Eigen::MatrixXd E = M.exp();
  Phi = E.topLeftCorner(n, n);
  Gamma = E.topRightCorner(n, m);
}

// First-order kink: xdot = -k max(x, 0) - c. From x0 > 0 the closed form is
// x = (x0 + c/k) e^{-kt} - c/k until x = 0 at t* = ln((x0 + c/k) / (c/k)) / k, then -c (t - t*).
struct KinkedDecay {
  double k = 1000.0, c = 1.0, x0 = 1.0;
  double crossing() const { return std::log((x0 + c / k) / (c / k)) / k; }
  double exact(double t) const {
    const double ts = crossing();
    return t < ts ? (x0 + c / k) * std::exp(-k * t) - c / k : -c * (t - ts);
  }
  OdeFunctions functions(bool with_switching) const {
    OdeFunctions f;
    f.rhs = [this](double, const ConstVector& x, Vector xdot) {
      xdot(0) = -k * std::max(x(0), 0.0) - c;
    };
    if (with_switching) {
      f.switching_count = 1;
      f.switching = [](double, const ConstVector& x, Vector g) { g(0) = x(0); };
    }
    return f;
  }
};

// A mass falling (acceleration -a) onto a one-sided spring (stiffness w^2 per unit mass) that
// goes slack at x = 0: xddot = -a - w^2 min(x, 0). Dropped from rest at h, it lands at
// t_f = sqrt(2h/a) with speed v = sqrt(2ha), stays in contact for
// tau = 2 (pi - atan(v w / a)) / w (from x(tau) = 0 with the half-angle identities) and leaves
// with speed v; the motion repeats with period 2 t_f + tau.
struct SlackSpring {
  double a = 9.81, w = 60.0, h = 0.01;
  double fall() const { return std::sqrt(2.0 * h / a); }
  double contact() const { return 2.0 * (kPi - std::atan(std::sqrt(2.0 * h * a) * w / a)) / w; }
  OdeFunctions functions(bool with_switching) const {
    OdeFunctions f;
    f.rhs = [this](double, const ConstVector& x, Vector xdot) {
      xdot(0) = x(1);
      xdot(1) = -a - w * w * std::min(x(0), 0.0);
    };
    f.jacobian = [this](double, const ConstVector& x, Matrix j) {
      j(0, 1) = 1.0;
      j(1, 0) = x(0) < 0.0 ? -w * w : 0.0;
    };
    if (with_switching) {
      f.switching_count = 1;
      f.switching = [](double, const ConstVector& x, Vector g) { g(0) = x(0); };
    }
    return f;
  }
};

}  // namespace

TEST_CASE("ODE integrator: exponential decay over many sample intervals", "[ode]") {
  const OdeMethod method = GENERATE(OdeMethod::kBdf, OdeMethod::kAdams);
  const double lambda = 3.0;
  OdeFunctions f;
  f.rhs = [&](double, const ConstVector& x, Vector xdot) { xdot = -lambda * x; };
  OdeIntegrator integrator(1, f, tight(method));
  Eigen::VectorXd x(1);
  x << 1.0;
  double worst_100 = 0.0, worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const OdeAdvanceResult r = integrator.advance(k * kSample, (k + 1) * kSample, x);
    REQUIRE(r.ok());
    REQUIRE(r.t_reached == (k + 1) * kSample);
    const double exact = std::exp(-lambda * (k + 1) * kSample);
    worst = std::max(worst, std::abs(x(0) - exact) / exact);
    if (k < 100) worst_100 = worst;
  }
  // Measured: BDF 6.0e-8, Adams 4.9e-8 after 1000 restarts (relative).
  INFO("worst relative error over 100 intervals " << worst_100 << ", over 1000 " << worst);
  CHECK(worst_100 < 1e-8);
  CHECK(worst < kErrorPerRestart * 1000);
  CHECK(integrator.statistics().intervals == 1000);
}

TEST_CASE("ODE integrator: harmonic oscillator over many sample intervals", "[ode]") {
  // Measured per restart: BDF 1.7 rtol, Adams 0.4 rtol at 1 ms samples; 0.9 and 0.2 rtol at 10 ms.
  // One period at 10 ms is 100 restarts, one period at 1 ms is 1000.
  const OdeMethod method = GENERATE(OdeMethod::kBdf, OdeMethod::kAdams);
  const double w = 2.0 * kPi;  // 1 Hz
  OdeFunctions f;
  f.rhs = [&](double, const ConstVector& x, Vector xdot) {
    xdot(0) = x(1);
    xdot(1) = -w * w * x(0);
  };
  auto worst_error = [&](double T, int intervals) {
    OdeIntegrator integrator(2, f, tight(method));
    Eigen::VectorXd x(2);
    x << 1.0, 0.0;
    double worst = 0.0;
    for (int k = 0; k < intervals; ++k) {
      const double t1 = (k + 1) * T;
      REQUIRE(integrator.advance(k * T, t1, x).ok());
      // Error in units of the amplitude: position and velocity / w.
      worst = std::max(
          {worst, std::abs(x(0) - std::cos(w * t1)), std::abs(x(1) / w + std::sin(w * t1))});
    }
    return worst;
  };
  const double period_10ms = worst_error(10 * kSample, 100);
  const double period_1ms = worst_error(kSample, 1000);
  INFO(sdre::to_string(method) << ": one period at 10 ms " << period_10ms << ", at 1 ms "
                               << period_1ms);
  CHECK(period_10ms < 1e-8);
  CHECK(period_1ms < kErrorPerRestart * 1000);
}

TEST_CASE("ODE integrator: sampled-data loop with a held input matches the ZOH recursion",
          "[ode]") {
  // A damped oscillator under state feedback u_k = r - K x_k, held for one sample. The exact
  // sampled solution is x_{k+1} = Phi x_k + Gamma u_k with Phi, Gamma from one matrix exponential.
  LinearPlant p;
  p.A = Eigen::MatrixXd(2, 2);
  p.A << 0.0, 1.0, -25.0, -0.5;
  p.B = Eigen::MatrixXd(2, 1);
  p.B << 0.0, 1.0;
  p.u = Eigen::VectorXd::Zero(1);
  const Eigen::RowVector2d K(40.0, 6.0);
  const double r = 3.0;
  const double T = 2 * kSample;
  Eigen::MatrixXd Phi, Gamma;
  zoh(p.A, p.B, T, Phi, Gamma);

  OdeIntegrator integrator(2, p.functions(), tight());
  Eigen::VectorXd x(2), reference(2);
  x << 0.2, -1.0;
  reference = x;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    p.u(0) = r - K.dot(x);
    const Eigen::VectorXd u_ref = Eigen::VectorXd::Constant(1, r - K.dot(reference));
    REQUIRE(integrator.advance(k * T, (k + 1) * T, x).ok());
    reference = Phi * reference + Gamma * u_ref;
    worst = std::max(worst, (x - reference).lpNorm<Eigen::Infinity>());
  }
  INFO("worst error " << worst << ", final state " << x.transpose());
  // The state is O(1) (it settles near r / (25 + 40) = 0.046); measured 1.0e-8.
  CHECK(worst < kErrorPerRestart * 200);
  CHECK(integrator.statistics().restarts == 200);
}

TEST_CASE("ODE integrator: a switching function locates the kink and saves work", "[ode]") {
  const KinkedDecay kink;
  // The kink is continuous in f (only f' jumps), which CVODE's error control handles anyway, so
  // the saving is modest (measured: 400 vs 433 steps, 16 vs 20 error-test failures); it shows on
  // long intervals, at 1 ms samples the restarts dominate.
  const double interval = 10 * kSample;  // 20 intervals of 10 ms, the kink at t* = 6.9 ms
  auto run = [&](bool with_switching, std::vector<double>* events) {
    OdeFunctions f = kink.functions(with_switching);
    if (events != nullptr) {
      f.on_event = [events](double t, const ConstVector&,
                            const Eigen::Ref<const Eigen::VectorXi>& crossed) {
        CHECK(crossed(0) == -1);
        events->push_back(t);
      };
    }
    OdeIntegrator integrator(1, f, tight());
    Eigen::VectorXd x(1);
    x << kink.x0;
    double worst = 0.0;
    for (int k = 0; k < 20; ++k) {
      REQUIRE(integrator.advance(k * interval, (k + 1) * interval, x).ok());
      worst = std::max(worst, std::abs(x(0) - kink.exact((k + 1) * interval)));
    }
    return std::make_pair(worst, integrator.statistics());
  };
  std::vector<double> events;
  const auto [error_with, stats_with] = run(true, &events);
  const auto [error_without, stats_without] = run(false, nullptr);
  REQUIRE(events.size() == 1);
  // |x'| = c = 1 at the crossing, so the time error is the state error, ~1e-10.
  CHECK(events[0] == Approx(kink.crossing()).margin(1e-9));
  CHECK(stats_with.root_events == 1);
  CHECK(stats_with.restarts == 21);
  INFO("with: error " << error_with << ", steps " << stats_with.steps << ", error-test failures "
                      << stats_with.error_test_failures << "; without: error " << error_without
                      << ", steps " << stats_without.steps << ", error-test failures "
                      << stats_without.error_test_failures);
  CHECK(error_with < 1e-8);
  CHECK(stats_with.steps < stats_without.steps);
  CHECK(stats_with.error_test_failures + stats_with.nonlinear_convergence_failures <
        stats_without.error_test_failures + stats_without.nonlinear_convergence_failures);
}

TEST_CASE("ODE integrator: a spring going slack, crossing times and directions", "[ode]") {
  const SlackSpring spring;
  std::vector<double> times;
  std::vector<int> directions;
  OdeFunctions f = spring.functions(true);
  f.on_event = [&](double t, const ConstVector&, const Eigen::Ref<const Eigen::VectorXi>& c) {
    times.push_back(t);
    directions.push_back(c(0));
  };
  OdeIntegratorSettings s = tight();
  s.analytic_jacobian = true;
  OdeIntegrator integrator(2, f, s);
  Eigen::VectorXd x(2);
  x << spring.h, 0.0;
  const int samples = 1000;  // 1 s: six bounces and a half
  for (int k = 0; k < samples; ++k)
    REQUIRE(integrator.advance(k * kSample, (k + 1) * kSample, x).ok());

  // Expected: land at t_f, leave at t_f + tau, land at 3 t_f + tau, leave at 3 t_f + 2 tau, ...
  std::vector<double> expected;
  const double tf = spring.fall(), tau = spring.contact();
  for (double t = tf; t < samples * kSample;) {
    expected.push_back(t);
    t += tau;
    if (t < samples * kSample) expected.push_back(t);
    t += 2 * tf;
  }
  REQUIRE(times.size() == expected.size());
  REQUIRE(times.size() >= 8);
  for (std::size_t i = 0; i < times.size(); ++i) {
    // |x'| = v = 0.44 m/s at the crossings: a time error of 1e-9 s is a state error of 4e-10 m.
    CHECK(times[i] == Approx(expected[i]).margin(1e-9));
    CHECK(directions[i] == (i % 2 == 0 ? -1 : +1));
  }
  CHECK(integrator.statistics().root_events == static_cast<long>(times.size()));
}

TEST_CASE("ODE integrator: analytic and difference-quotient Jacobians agree", "[ode]") {
  auto run = [](bool analytic) {
    LinearPlant p = stiff_plant();
    OdeIntegratorSettings s = tight();
    s.analytic_jacobian = analytic;
    OdeIntegrator integrator(4, p.functions(), s);
    Eigen::VectorXd x(4);
    x << 1.0, -0.5, 0.25, 2.0;
    for (int k = 0; k < 200; ++k) {
      p.u << std::sin(0.01 * k), 1.0 - 0.002 * k;
      REQUIRE(integrator.advance(k * kSample, (k + 1) * kSample, x).ok());
    }
    CHECK(p.rhs_calls == integrator.statistics().rhs_evaluations +
                             integrator.statistics().rhs_evaluations_jacobian);
    if (analytic) CHECK(p.jacobian_calls == integrator.statistics().jacobian_evaluations);
    return std::make_pair(x, integrator.statistics());
  };
  const auto [x_analytic, stats_analytic] = run(true);
  const auto [x_dq, stats_dq] = run(false);
  INFO("difference " << (x_analytic - x_dq).lpNorm<Eigen::Infinity>());
  // The Jacobian only steers Newton's iteration; both solutions meet the same tolerance.
  CHECK((x_analytic - x_dq).lpNorm<Eigen::Infinity>() <
        1e-8 * x_analytic.lpNorm<Eigen::Infinity>());
  CHECK(stats_analytic.jacobian_evaluations > 0);
  CHECK(stats_analytic.rhs_evaluations_jacobian == 0);
  CHECK(stats_dq.jacobian_evaluations > 0);
  CHECK(stats_dq.rhs_evaluations_jacobian >= 4 * stats_dq.jacobian_evaluations);
}

TEST_CASE("ODE integrator: statistics accumulate across restarts", "[ode]") {
  LinearPlant p = stiff_plant();
  OdeIntegrator integrator(4, p.functions(), tight());
  Eigen::VectorXd x = Eigen::VectorXd::Ones(4);
  std::int64_t previous_steps = 0, previous_rhs = 0;
  for (int k = 0; k < 50; ++k) {
    REQUIRE(integrator.advance(k * kSample, (k + 1) * kSample, x).ok());
    const auto& s = integrator.statistics();
    CHECK(s.intervals == k + 1);
    CHECK(s.restarts == k + 1);
    CHECK(s.steps > previous_steps);  // ReInit zeroes CVODE's counters; ours keep growing
    CHECK(s.rhs_evaluations > previous_rhs);
    previous_steps = s.steps;
    previous_rhs = s.rhs_evaluations;
  }
  const auto& s = integrator.statistics();
  CHECK(s.steps >= 50);
  CHECK(s.linear_solver_setups >= 50);  // at least one factorisation after each restart
  CHECK(s.jacobian_evaluations >= 50);
  CHECK(s.failed_intervals == 0);
  CHECK(p.rhs_calls == s.rhs_evaluations + s.rhs_evaluations_jacobian);
  integrator.reset_statistics();
  CHECK(integrator.statistics().steps == 0);
  CHECK(integrator.statistics().intervals == 0);
}

TEST_CASE("ODE integrator: a NaN in the rhs ends in a failure status with time and reason",
          "[ode]") {
  const int retries = GENERATE(10, 0);
  const double t_bad = 0.0105;
  OdeFunctions f;
  f.rhs = [&](double t, const ConstVector& x, Vector xdot) {
    xdot = -x;
    if (t > t_bad) xdot(0) = std::numeric_limits<double>::quiet_NaN();
  };
  OdeIntegratorSettings s = tight();
  s.nonfinite_retries = retries;
  OdeIntegrator integrator(2, f, s);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(2);
  OdeAdvanceResult r;
  int k = 0;
  for (; k < 20; ++k) {
    r = integrator.advance(k * kSample, (k + 1) * kSample, x);
    if (!r.ok()) break;
  }
  INFO("retries " << retries << ": " << sdre::to_string(r.status) << " " << r.flag_name << ": "
                  << r.message);
  REQUIRE(!r.ok());
  CHECK(k == 10);  // the interval [10 ms, 11 ms] holds t_bad
  CHECK(r.status == OdeStatus::kCallbackFailure);
  CHECK(r.flag < 0);
  CHECK(r.flag_name.rfind("CV_", 0) == 0);
  CHECK(r.t_reached >= 10 * kSample);
  CHECK(r.t_reached <= t_bad);
  CHECK_THAT(r.message, Catch::Contains("rhs") && Catch::Contains("non-finite"));
  CHECK(x.allFinite());  // the state reached, not the garbage
  CHECK(x(1) == Approx(std::exp(-r.t_reached)).epsilon(1e-8));
  CHECK(integrator.statistics().failed_intervals == 1);
}

TEST_CASE("ODE integrator: exceptions in callbacks never cross CVODE", "[ode]") {
  const double t_bad = 0.0025;
  SECTION("rhs") {
    bool armed = true;
    OdeFunctions f;
    f.rhs = [&](double t, const ConstVector& x, Vector xdot) {
      if (armed && t > t_bad) throw std::runtime_error("tendon table lookup failed");
      xdot = -x;
    };
    OdeIntegrator integrator(1, f, tight());
    Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
    OdeAdvanceResult r;
    for (int k = 0; k < 5 && (r = integrator.advance(k * kSample, (k + 1) * kSample, x)).ok();
         ++k) {
    }
    REQUIRE(r.status == OdeStatus::kCallbackFailure);
    CHECK_THAT(r.message, Catch::Contains("tendon table lookup failed") && Catch::Contains("rhs"));
    CHECK(r.t_reached >= 2 * kSample);
    CHECK(r.t_reached <= t_bad);
    REQUIRE(r.exception);
    CHECK_THROWS_AS(std::rethrow_exception(r.exception), std::runtime_error);
    // The integrator is still usable afterwards.
    armed = false;
    x << 1.0;
    REQUIRE(integrator.advance(0.0, kSample, x).ok());
    CHECK(x(0) == Approx(std::exp(-kSample)).epsilon(1e-9));
  }
  SECTION("jacobian") {
    OdeFunctions f;
    f.rhs = [](double, const ConstVector& x, Vector xdot) { xdot = -x; };
    f.jacobian = [](double, const ConstVector&, OdeFunctions::Matrix) {
      throw std::logic_error("no Jacobian");
    };
    OdeIntegratorSettings s = tight();
    s.analytic_jacobian = true;
    OdeIntegrator integrator(1, f, s);
    Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
    const OdeAdvanceResult r = integrator.advance(0.0, kSample, x);
    CHECK(r.status == OdeStatus::kCallbackFailure);
    CHECK_THAT(r.message, Catch::Contains("jacobian") && Catch::Contains("no Jacobian"));
  }
  SECTION("switching function") {
    OdeFunctions f;
    f.rhs = [](double, const ConstVector& x, Vector xdot) { xdot = -x; };
    f.switching_count = 2;
    f.switching = [](double t, const ConstVector&, Vector g) {
      if (t > 0.5 * kSample) throw std::runtime_error("bad switch");
      g.setOnes();
    };
    OdeIntegrator integrator(1, f, tight());
    Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
    const OdeAdvanceResult r = integrator.advance(0.0, kSample, x);
    CHECK(r.status == OdeStatus::kCallbackFailure);
    CHECK_THAT(r.message, Catch::Contains("switching function") && Catch::Contains("bad switch"));
    CHECK(r.t_reached <= 0.5 * kSample);
  }
}

TEST_CASE("ODE integrator: two integrators in two threads match sequential runs", "[ode]") {
  // Each run owns its integrator (and so its SUNDIALS context); results must be bit-identical.
  auto run_stiff = [] {
    LinearPlant p = stiff_plant();
    OdeIntegrator integrator(4, p.functions(), tight());
    Eigen::VectorXd x = Eigen::VectorXd::Ones(4);
    for (int k = 0; k < 300; ++k) {
      p.u << -x(0), -x(3);
      if (!integrator.advance(k * kSample, (k + 1) * kSample, x).ok()) x.setConstant(-1.0);
    }
    return x;
  };
  auto run_spring = [] {
    const SlackSpring spring;
    OdeIntegrator integrator(2, spring.functions(true), tight(OdeMethod::kAdams));
    Eigen::VectorXd x(2);
    x << spring.h, 0.0;
    for (int k = 0; k < 300; ++k) {
      if (!integrator.advance(k * kSample, (k + 1) * kSample, x).ok()) x.setConstant(-1.0);
    }
    return x;
  };
  const Eigen::VectorXd stiff_sequential = run_stiff();
  const Eigen::VectorXd spring_sequential = run_spring();
  Eigen::VectorXd stiff_threaded, spring_threaded;
  std::thread a([&] { stiff_threaded = run_stiff(); });
  std::thread b([&] { spring_threaded = run_spring(); });
  a.join();
  b.join();
  CHECK(stiff_threaded == stiff_sequential);
  CHECK(spring_threaded == spring_sequential);
  CHECK(stiff_sequential(0) != -1.0);
}

TEST_CASE("ODE integrator: bad arguments throw invalid_argument naming them", "[ode]") {
  OdeFunctions f;
  f.rhs = [](double, const ConstVector& x, Vector xdot) { xdot = -x; };
  auto with = [](auto change) {
    OdeIntegratorSettings s;
    change(s);
    return s;
  };
  using Catch::Contains;
  CHECK_THROWS_AS(OdeIntegrator(1, f, with([](auto& s) { s.rtol = 0.0; })), std::invalid_argument);
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.rtol = -1e-6; })), Contains("rtol"));
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.atol = 0.0; })), Contains("atol"));
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.max_order = 6; })),
                    Contains("max_order"));
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.max_steps = 0; })),
                    Contains("max_steps"));
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.initial_step = -1.0; })),
                    Contains("initial_step"));
  CHECK_THROWS_WITH(OdeIntegrator(1, f, with([](auto& s) { s.analytic_jacobian = true; })),
                    Contains("jacobian"));
  CHECK_THROWS_WITH(OdeIntegrator(0, f), Contains("state_size"));
  CHECK_THROWS_WITH(OdeIntegrator(1, OdeFunctions{}), Contains("rhs"));
  OdeFunctions no_g = f;
  no_g.switching_count = 1;
  CHECK_THROWS_WITH(OdeIntegrator(1, no_g), Contains("switching"));
  CHECK_THROWS_WITH(sdre::ode_method_from_string("rk4"), Contains("bdf") && Contains("adams"));

  OdeIntegrator integrator(2, f);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(2);
  CHECK_THROWS_WITH(integrator.advance(1.0, 1.0, x), Contains("t1"));
  CHECK_THROWS_AS(integrator.advance(1.0, 0.5, x), std::invalid_argument);
  CHECK_THROWS_WITH(integrator.advance(std::nan(""), 1.0, x), Contains("t0"));
  Eigen::VectorXd wrong = Eigen::VectorXd::Ones(3);
  CHECK_THROWS_WITH(integrator.advance(0.0, 1.0, wrong), Contains("x") && Contains("size"));
  CHECK(integrator.statistics().intervals == 0);
}
