// Cost of one 1 ms sample interval of OdeIntegrator::advance on a small stiff-ish linear system
// (n = 4, eigenvalues -1, -10, -300, -3000 1/s) under a held state-feedback input, with the
// analytic Jacobian and with CVODE's difference quotients. Counters: CVODE steps, rhs calls and
// Jacobians per interval.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "solvers/ode_integrator.hpp"

namespace {

struct Plant {
  Eigen::MatrixXd A, B, K;
  Eigen::VectorXd u;
};

Plant make_plant() {
  Eigen::MatrixXd V(4, 4);
  V << 1.0, 0.5, 0.0, 0.2, 0.0, 1.0, 0.3, 0.0, 0.1, 0.0, 1.0, 0.4, 0.0, 0.2, 0.0, 1.0;
  const Eigen::Vector4d lambda(-1.0, -10.0, -300.0, -3000.0);
  Plant p;
  p.A = V * lambda.asDiagonal() * V.inverse();
  p.B = Eigen::MatrixXd(4, 2);
  p.B << 0.0, 1.0, 1.0, 0.0, 0.5, 0.0, 0.0, 2.0;
  p.K = Eigen::MatrixXd(2, 4);
  p.K << 0.5, 1.0, 0.0, 0.1, 0.2, 0.0, 0.3, 1.0;
  p.u = Eigen::VectorXd::Zero(2);
  return p;
}

void BM_OneInterval(benchmark::State& state) {
  const bool analytic = state.range(0) != 0;
  Plant p = make_plant();
  sdre::OdeFunctions f;
  f.rhs = [&p](double, const sdre::OdeFunctions::ConstVector& x, sdre::OdeFunctions::Vector xdot) {
    xdot.noalias() = p.A * x + p.B * p.u;
  };
  f.jacobian = [&p](double, const sdre::OdeFunctions::ConstVector&, sdre::OdeFunctions::Matrix j) {
    j = p.A;
  };
  sdre::OdeIntegratorSettings s;
  s.rtol = 1e-8;
  s.atol = 1e-10;
  s.analytic_jacobian = analytic;
  sdre::OdeIntegrator integrator(4, f, s);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(4);
  double t = 0.0;
  constexpr double kSample = 1e-3;
  for (auto _ : state) {
    // A reference step every 0.5 s keeps the state moving, so intervals are not trivially quiet.
    const double r = (static_cast<long>(t / 0.5) % 2 == 0) ? 1.0 : -1.0;
    p.u = -p.K * x + Eigen::Vector2d(r, 0.0);
    const sdre::OdeAdvanceResult result = integrator.advance(t, t + kSample, x);
    if (!result.ok()) state.SkipWithError(result.message.c_str());
    t += kSample;
    benchmark::DoNotOptimize(x.data());
  }
  const auto& stats = integrator.statistics();
  const auto n = static_cast<double>(stats.intervals);
  state.counters["steps"] = stats.steps / n;
  state.counters["rhs"] = (stats.rhs_evaluations + stats.rhs_evaluations_jacobian) / n;
  state.counters["jac"] = stats.jacobian_evaluations / n;
  state.counters["err_fails"] = stats.error_test_failures / n;
}
BENCHMARK(BM_OneInterval)->ArgName("analytic_jacobian")->Arg(1)->Arg(0);

}  // namespace

BENCHMARK_MAIN();
