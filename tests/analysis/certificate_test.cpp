#include "analysis/certificate.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "core/bilinear_model.hpp"
#include "tests/support/test_arms.hpp"

namespace {

sdre::BilinearModel paper_model() {
  const auto file = sdre::test::paper_arm_file(true);
  const sdre::ArmModel arm(file.parameters);
  return sdre::bilinear_approximation(arm, sdre::solve_operating_point(arm, file.operating_point));
}

// A fully state-dependent SDLR with ∂A/∂x ≠ 0 as well: a pendulum-like x' = [x2; −sinc(x1) x1 − c
// x2 + (1 + x1²) u].
class PendulumModel final : public sdre::SdlrModel {
 public:
  int state_size() const override { return 2; }
  int input_size() const override { return 1; }
  static double sinc(double v) { return v == 0.0 ? 1.0 : std::sin(v) / v; }
  static double dsinc(double v) {
    return v == 0.0 ? 0.0 : (v * std::cos(v) - std::sin(v)) / (v * v);
  }
  void state_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::MatrixXd> a) const override {
    a << 0, 1, -4.0 * sinc(x[0]), -0.3;
  }
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::MatrixXd> b) const override {
    b << 0, 1 + x[0] * x[0];
  }
  void state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::MatrixXd> da) const override {
    da << 0, 0, -4.0 * dsinc(x[0]) * v[0], 0;
  }
  void input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::MatrixXd> db) const override {
    db << 0, 2 * x[0] * v[0];
  }
  std::vector<bool> state_dependence() const override { return {true, false}; }
};

Eigen::MatrixXd sdre_solution(const sdre::SdlrModel& model, const Eigen::MatrixXd& q,
                              const Eigen::MatrixXd& r, const Eigen::VectorXd& x) {
  auto solver = sdre::make_riccati_solver("schur");
  const Eigen::MatrixXd a = model.A(x), b = model.B(x);
  const auto result = solver->solve({a, b, q, r});
  REQUIRE(result.ok());
  return result.X;
}

}  // namespace

TEST_CASE("certificate: Ẋ from the differentiated SDRE equals finite differences of X(x)",
          "[certificate]") {
  const sdre::BilinearModel paper = paper_model();
  const PendulumModel pendulum;
  struct Case {
    const sdre::SdlrModel* model;
    Eigen::MatrixXd q, r;
    Eigen::VectorXd x, v;
  };
  Eigen::Vector4d xp(0.02, -0.7, 1.5, -3.0), vp(0.3, -1.0, 20.0, 50.0);
  const std::vector<Case> cases = {
      {&paper, 1e-3 * Eigen::MatrixXd::Identity(4, 4), 10 * Eigen::MatrixXd::Identity(6, 6), xp,
       vp},
      {&pendulum, Eigen::MatrixXd::Identity(2, 2), 0.5 * Eigen::MatrixXd::Identity(1, 1),
       Eigen::Vector2d(0.8, -0.4), Eigen::Vector2d(-1.2, 2.0)}};
  for (const Case& c : cases) {
    sdre::CertificateEvaluator evaluator(*c.model, c.q, c.r, "schur");
    const Eigen::MatrixXd x0 = sdre_solution(*c.model, c.q, c.r, c.x);
    Eigen::MatrixXd xdot;
    REQUIRE(evaluator.derivative(c.x, x0, c.v, xdot));
    const double h = 1e-5 / c.v.norm();
    const Eigen::MatrixXd fd = (sdre_solution(*c.model, c.q, c.r, c.x + h * c.v) -
                                sdre_solution(*c.model, c.q, c.r, c.x - h * c.v)) /
                               (2 * h);
    INFO("‖Ẋ‖ = " << xdot.norm() << ", ‖FD‖ = " << fd.norm());
    CHECK((xdot - fd).norm() < 1e-6 * fd.norm());
    CHECK((xdot - xdot.transpose()).norm() == 0.0);
  }
}

TEST_CASE("certificate: xᵀΔXx is V̇ along the model's closed loop (eq. 8)", "[certificate]") {
  const PendulumModel model;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2),
                        r = 0.5 * Eigen::MatrixXd::Identity(1, 1);
  sdre::CertificateEvaluator evaluator(model, q, r, "schur");
  const Eigen::Vector2d x(0.9, -0.6);
  const sdre::CertificatePoint point = evaluator.at(x);
  REQUIRE(point.ok());
  // V(t) = x(t)ᵀ X(x(t)) x(t) along the continuous closed loop ẋ = A(x)x − B(x)K(x)x, by RK4 steps
  // either side of t = 0 and a central difference: independent of the Lyapunov route.
  auto f = [&](const Eigen::Vector2d& z) -> Eigen::Vector2d {
    const Eigen::MatrixXd xz = sdre_solution(model, q, r, z);
    const Eigen::MatrixXd b = model.B(z);
    return model.A(z) * z - b * (r.inverse() * b.transpose() * xz * z);
  };
  auto step = [&](const Eigen::Vector2d& z, double dt) {
    const Eigen::Vector2d k1 = f(z), k2 = f(z + 0.5 * dt * k1), k3 = f(z + 0.5 * dt * k2),
                          k4 = f(z + dt * k3);
    return Eigen::Vector2d(z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  };
  auto v = [&](const Eigen::Vector2d& z) { return z.dot(sdre_solution(model, q, r, z) * z); };
  const double dt = 1e-4;
  const double vdot_fd = (v(step(x, dt)) - v(step(x, -dt))) / (2 * dt);
  CHECK(point.xDx == Approx(vdot_fd).epsilon(1e-6));
  CHECK(point.xDx < 0.0);
  // And the same number from the general rate along the model's ẋ.
  CHECK(evaluator.lyapunov_rate(x, point.X, point.xdot) == Approx(point.xDx).epsilon(1e-10));
  CHECK(point.lambda_max >= point.xDx / x.squaredNorm() - 1e-12);  // Rayleigh quotient bound
}

TEST_CASE("certificate: the paper's SDRE depends on Δq2 only; fixed gains", "[certificate]") {
  const sdre::BilinearModel model = paper_model();
  const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(4, 4),
                        r = 10 * Eigen::MatrixXd::Identity(6, 6);
  sdre::CertificateEvaluator evaluator(model, q, r, "newton-kleinman");
  const Eigen::Vector4d x(0.1, -0.5, 2.0, 4.0);
  const auto point = evaluator.at(x);
  REQUIRE(point.ok());
  Eigen::MatrixXd d;
  for (int i : {0, 2, 3}) {
    REQUIRE(evaluator.derivative(x, point.X, Eigen::Vector4d::Unit(i), d));
    CHECK(d.norm() == 0.0);
  }
  REQUIRE(evaluator.derivative(x, point.X, Eigen::Vector4d::Unit(1), d));
  CHECK(d.norm() > 0.0);
  // A fixed gain: V̇ = 2xᵀXẋ with ẋ of the model under that gain.
  const auto fixed = sdre::fixed_gain_certificate(model, point.X, point.K, x);
  const Eigen::VectorXd xdot = model.A(x) * x - model.B(x) * point.K * x;
  CHECK(fixed.xDx == Approx(2 * x.dot(point.X * xdot)).epsilon(1e-12));
  CHECK(fixed.Xdot.norm() == 0.0);
}
