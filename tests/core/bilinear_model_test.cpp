#include "core/bilinear_model.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "core/plant.hpp"
#include "tests/support/test_arms.hpp"

using sdre::ArmModel;
using sdre::BilinearModel;
using sdre::OperatingPoint;

namespace {

// The nonlinear arm in the bilinear model's coordinates: x = [Δq; Δq'], u = Δθ (eq. 30).
Eigen::VectorXd nonlinear_rhs(const ArmModel& arm, const OperatingPoint& op,
                              const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const int n = arm.joints();
  Eigen::VectorXd xdot(2 * n);
  xdot.head(n) = x.tail(n);
  xdot.tail(n) = arm.joint_acceleration(op.q + x.head(n), x.tail(n), op.theta + u);
  return xdot;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& reference) {
  return (a - reference).norm() / reference.norm();
}

struct Case {
  ArmModel arm;
  OperatingPoint op;
};

Case paper_case() {
  const auto file = sdre::test::paper_arm_file();
  ArmModel arm(file.parameters);
  OperatingPoint op = sdre::solve_operating_point(arm, file.operating_point);
  return {std::move(arm), std::move(op)};
}

Case vertical_case() {
  ArmModel arm(sdre::test::three_link_vertical_arm());
  sdre::OperatingPointSpec spec;
  spec.q = Eigen::Vector3d(-85, 3, 2) * M_PI / 180;
  spec.bias_tension = Eigen::Vector4d::Constant(20.0);
  OperatingPoint op = sdre::solve_operating_point(arm, spec);
  return {std::move(arm), std::move(op)};
}

}  // namespace

TEST_CASE("bilinear model: A and E are the Jacobians of the nonlinear arm", "[bilinear]") {
  for (const Case& c : {paper_case(), vertical_case()}) {
    const BilinearModel model = sdre::bilinear_approximation(c.arm, c.op);
    const int n = model.state_size();
    const int m = model.input_size();
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(m);
    CHECK(nonlinear_rhs(c.arm, c.op, x0, u0).norm() < 1e-9);  // the operating point is a rest point
    const double h = 1e-7;
    Eigen::MatrixXd a_fd(n, n), e_fd(n, m);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd d = h * Eigen::VectorXd::Unit(n, i);
      a_fd.col(i) =
          (nonlinear_rhs(c.arm, c.op, d, u0) - nonlinear_rhs(c.arm, c.op, -d, u0)) / (2 * h);
    }
    for (int j = 0; j < m; ++j) {
      const Eigen::VectorXd d = h * Eigen::VectorXd::Unit(m, j);
      e_fd.col(j) =
          (nonlinear_rhs(c.arm, c.op, x0, d) - nonlinear_rhs(c.arm, c.op, x0, -d)) / (2 * h);
    }
    CHECK(relative_error(model.a(), a_fd) < 1e-6);
    CHECK(relative_error(model.e(), e_fd) < 1e-6);
  }
}

TEST_CASE("bilinear model: F_i is the q_i-derivative of E at fixed K (eq. 36)", "[bilinear]") {
  for (const Case& c : {paper_case(), vertical_case()}) {
    const BilinearModel model = sdre::bilinear_approximation(c.arm, c.op);
    const auto& p = c.arm.parameters();
    const int nj = c.arm.joints();
    const Eigen::MatrixXd drive = p.tendon_jacobian.transpose() * c.op.stiffness.asDiagonal() *
                                  p.motor_pulley_radii.asDiagonal();
    const double h = 1e-6;
    for (int i = 0; i < nj; ++i) {
      const Eigen::VectorXd d = h * Eigen::VectorXd::Unit(nj, i);
      const Eigen::MatrixXd e_plus = -c.arm.mass_matrix(c.op.q + d).inverse() * drive;
      const Eigen::MatrixXd e_minus = -c.arm.mass_matrix(c.op.q - d).inverse() * drive;
      const Eigen::MatrixXd fd = (e_plus - e_minus) / (2 * h);
      const auto& f = model.f()[static_cast<std::size_t>(i)];
      CHECK(f.topRows(nj).isZero(0.0));
      // Absolute, on the scale of E per radian: F_1 of the paper's arm is zero, its FD is noise.
      CHECK((f.bottomRows(nj) - fd).norm() < 1e-7 * model.e().norm());
    }
    for (int i = nj; i < 2 * nj; ++i) CHECK(model.f()[static_cast<std::size_t>(i)].isZero(0.0));
  }
}

TEST_CASE("bilinear model: F plus the dropped NST curvature is the mixed derivative",
          "[bilinear]") {
  // ∂²q''/∂q_i∂θ_j of the nonlinear arm = F_i e_j − M⁻¹ J_tᵀ diag(f_t''(l_o) ∘ J_t e_i) R_a e_j;
  // the paper keeps the first term only (it linearises f_t, eq. 34).
  const Case c = paper_case();
  const BilinearModel model = sdre::bilinear_approximation(c.arm, c.op);
  const auto& p = c.arm.parameters();
  const int nj = c.arm.joints();
  const int m = c.arm.tendons();
  const Eigen::MatrixXd m_inv = c.arm.mass_matrix(c.op.q).inverse();
  const double h = 1e-4;
  for (int i = 0; i < nj; ++i) {
    Eigen::VectorXd curvature(m);
    for (int k = 0; k < m; ++k) {
      curvature[k] = c.arm.nst().curvature(c.op.elongation[k]) * p.tendon_jacobian(k, i);
    }
    const Eigen::MatrixXd dropped = -m_inv * p.tendon_jacobian.transpose() *
                                    curvature.asDiagonal() * p.motor_pulley_radii.asDiagonal();
    Eigen::MatrixXd mixed(nj, m);
    const Eigen::VectorXd dx = h * Eigen::VectorXd::Unit(2 * nj, i);
    for (int j = 0; j < m; ++j) {
      const Eigen::VectorXd du = h * Eigen::VectorXd::Unit(m, j);
      mixed.col(j) = (nonlinear_rhs(c.arm, c.op, dx, du) - nonlinear_rhs(c.arm, c.op, dx, -du) -
                      nonlinear_rhs(c.arm, c.op, -dx, du) + nonlinear_rhs(c.arm, c.op, -dx, -du))
                         .tail(nj) /
                     (4 * h * h);
    }
    const Eigen::MatrixXd expected =
        model.f()[static_cast<std::size_t>(i)].bottomRows(nj) + dropped;
    CHECK(relative_error(expected, mixed) < 1e-4);
    // The dropped term is nearly all of it here: 99.6 % (Δq2) and 100 % (Δq1, whose F is zero).
    CHECK(dropped.norm() > 0.9 * mixed.norm());
  }
}

TEST_CASE("bilinear model: B(x), derivatives and state dependence", "[bilinear]") {
  const Case c = paper_case();
  const BilinearModel model = sdre::bilinear_approximation(c.arm, c.op);
  Eigen::Vector4d x(0.1, -0.5, 2.0, -3.0);
  const Eigen::MatrixXd b = model.B(x);
  CHECK((b - (model.e() + x[1] * model.f()[1])).norm() < 1e-12);  // ∂M/∂q1 = 0: F_1 = 0
  const Eigen::Vector4d v(0.3, 0.7, -1.0, 2.0);
  Eigen::MatrixXd db(4, 6), da(4, 4);
  model.input_matrix_derivative(x, v, db);
  model.state_matrix_derivative(x, v, da);
  const double h = 1e-6;
  CHECK((db - (model.B(x + h * v) - model.B(x - h * v)) / (2 * h)).norm() < 1e-6);
  CHECK(da.isZero(0.0));
  const std::vector<bool> depends = model.state_dependence();
  CHECK(depends == std::vector<bool>{false, true, false, false});  // X depends on Δq2 only
}

TEST_CASE("bilinear model: B(x) and the plant's M(u), c(u) are the sums of eq. (37) entry by entry",
          "[bilinear]") {
  // A model with F_0 = F_3 = 0 and F_1, F_2 dense (the paper's arm has F_1 alone), against the
  // sums written out over every state: leaving out the zero F_i must not change them.
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto random = [&](int rows, int cols) {
    return Eigen::MatrixXd(
        Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return 100.0 * uniform(generator); }));
  };
  const int n = 4, m = 6;
  const Eigen::MatrixXd a = random(n, n), e = random(n, m);
  std::vector<Eigen::MatrixXd> f = {Eigen::MatrixXd::Zero(n, m), random(n, m), random(n, m),
                                    Eigen::MatrixXd::Zero(n, m)};
  const BilinearModel model(a, e, f);
  CHECK(model.dependent_states() == std::vector<int>{1, 2});
  CHECK(model.state_dependence() == std::vector<bool>{false, true, true, false});
  const sdre::BilinearPlant plant(model);
  Eigen::MatrixXd b(n, m), hold(n, n);
  Eigen::VectorXd offset(n);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector4d x = Eigen::Vector4d::NullaryExpr([&] { return uniform(generator); });
    if (trial % 4 == 0) x[1] = 0.0;  // a zero state adds nothing
    const Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(m, [&] { return uniform(generator); });
    model.input_matrix(x, b);
    const Eigen::MatrixXd b_sum = e + x[0] * f[0] + x[1] * f[1] + x[2] * f[2] + x[3] * f[3];
    CHECK((b - b_sum).cwiseAbs().maxCoeff() <= 1e-13 * b_sum.cwiseAbs().maxCoeff());
    // M = A + [F_1 u, ..., F_n u] and c = E u: A x + B(x) u = M x + c for every x.
    plant.hold_dynamics(u, hold, offset);
    Eigen::MatrixXd m_sum = a;
    for (int i = 0; i < n; ++i) m_sum.col(i) += f[static_cast<std::size_t>(i)] * u;
    CHECK((hold - m_sum).cwiseAbs().maxCoeff() <= 1e-13 * m_sum.cwiseAbs().maxCoeff());
    CHECK((offset - e * u).cwiseAbs().maxCoeff() <= 1e-13 * (e * u).cwiseAbs().maxCoeff());
    const Eigen::VectorXd rhs = a * x + b * u;
    CHECK((hold * x + offset - rhs).norm() <= 1e-12 * (a.norm() * x.norm() + b.norm() * u.norm()));
  }
}

TEST_CASE("bilinear model: the paper's printed A, E and F are reproduced", "[bilinear][paper]") {
  // Section 5 as printed. Entries of magnitude >= 1 are compared (the smaller ones print the
  // rounding residue of exact zeros such as -0.0009); tolerance 0.5 % (four printed digits, and the
  // printed damping -2.469 is itself 0.17 % from what the printed parameters give).
  Eigen::Matrix4d a;
  a << 0, 0, 1, 0, 0, 0, 0, 1, -10190, 6797, -2.469, 2.469, 10190, -20880, 2.469, -7.584;
  Eigen::Matrix<double, 4, 6> e, f2;
  e << 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1133, -1133, 2266, -2266, -0.0009, 0.0009, -1133, 1133,
      -4613, 4613, 2347, -2347;
  f2 << 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.0005, 0.0005, -677.1, 677.1, 677.1, -677.1, 677.1,
      -677.1, 2031, -2031, -677.1, 677.1;
  const auto file = sdre::test::paper_arm_file(true);
  const ArmModel arm(file.parameters);
  const BilinearModel model =
      sdre::bilinear_approximation(arm, sdre::solve_operating_point(arm, file.operating_point));
  int compared = 0;
  auto compare = [&](const Eigen::MatrixXd& printed, const Eigen::MatrixXd& computed) {
    for (Eigen::Index i = 0; i < printed.rows(); ++i) {
      for (Eigen::Index j = 0; j < printed.cols(); ++j) {
        if (std::abs(printed(i, j)) >= 1) {
          INFO("entry (" << i << ", " << j << "): printed " << printed(i, j) << ", computed "
                         << computed(i, j));
          CHECK(std::abs(computed(i, j) / printed(i, j) - 1) < 5e-3);
          ++compared;
        } else {
          CHECK(std::abs(computed(i, j)) < 1e-3);  // the printed near-zeros are zeros
        }
      }
    }
  };
  compare(a, model.a());
  compare(e, model.e());
  compare(f2, model.f()[1]);
  CHECK(compared == 10 + 10 + 10);
  for (std::size_t i : {0u, 2u, 3u}) CHECK(model.f()[i].isZero(0.0));

  // And the stated bias (5 N) does not give them: its stiffness is 7.4 times smaller.
  const auto stated = sdre::test::paper_arm_file(false);
  const ArmModel stated_arm(stated.parameters);
  const BilinearModel stated_model = sdre::bilinear_approximation(
      stated_arm, sdre::solve_operating_point(stated_arm, stated.operating_point));
  CHECK(a(2, 0) / stated_model.a()(2, 0) == Approx(7.36).epsilon(1e-2));
}
