#include "core/operating_point.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/test_arms.hpp"

using sdre::ArmModel;
using sdre::OperatingPointSpec;

TEST_CASE("operating point: the paper's arm with f_b = 5 N", "[operating-point]") {
  const auto file = sdre::test::paper_arm_file();
  const ArmModel arm(file.parameters);
  const auto op = sdre::solve_operating_point(arm, file.operating_point);
  const auto& p = arm.parameters();
  for (int i = 0; i < arm.tendons(); ++i) {
    CHECK(op.tension[i] == Approx(5.0).epsilon(1e-12));
    CHECK(op.elongation[i] == Approx(4.1463e-3).epsilon(1e-4));  // NOTES point 3
    CHECK(op.stiffness[i] == Approx(2.08e3).epsilon(1e-2));
  }
  // eq. (31): balance, and l_o = J_t q_o + R_a θ_o.
  CHECK((p.tendon_jacobian.transpose() * op.tension).norm() < 1e-12);
  CHECK((p.tendon_jacobian * op.q + p.motor_pulley_radii.cwiseProduct(op.theta) - op.elongation)
            .norm() < 1e-15);
}

TEST_CASE("operating point: given by stiffness", "[operating-point]") {
  const auto file = sdre::test::paper_arm_file(true);
  const ArmModel arm(file.parameters);
  const auto op = sdre::solve_operating_point(arm, file.operating_point);
  for (int i = 0; i < arm.tendons(); ++i) {
    CHECK(op.stiffness[i] == Approx(1.532e4).epsilon(1e-12));
    CHECK(op.elongation[i] == Approx(10.67e-3).epsilon(1e-3));
    CHECK(op.tension[i] == Approx(47.4).epsilon(1e-3));
  }
}

TEST_CASE("operating point: gravity is held by a least-norm drive tension", "[operating-point]") {
  const ArmModel arm(sdre::test::three_link_vertical_arm());
  OperatingPointSpec spec;
  spec.q = Eigen::Vector3d(-85, 3, 2) * M_PI / 180;
  spec.bias_tension = Eigen::Vector4d::Constant(20.0);
  const auto op = sdre::solve_operating_point(arm, spec);
  const Eigen::VectorXd residual =
      arm.gravity_torque(op.q) + arm.parameters().tendon_jacobian.transpose() * op.tension;
  CHECK(residual.norm() < 1e-9);
  CHECK(arm.gravity_torque(op.q).norm() > 0.1);
  // f_t − f_b is orthogonal to the bias direction (least norm: it lies in the range of J_t).
  const Eigen::VectorXd drive = op.tension - spec.bias_tension;
  CHECK(std::abs(drive.sum()) < 1e-9);
}

TEST_CASE("operating point: inconsistent specifications are errors", "[operating-point][errors]") {
  const auto file = sdre::test::paper_arm_file();
  const ArmModel arm(file.parameters);
  OperatingPointSpec spec = file.operating_point;
  SECTION("bias that produces torque") {
    spec.bias_tension << 5, 6, 5, 5, 5, 5;
    CHECK_THROWS_WITH(sdre::solve_operating_point(arm, spec), Catch::Contains("J_tᵀ f_b = 0"));
  }
  SECTION("tension beyond the fitted range") {
    spec.bias_tension.setConstant(500.0);
    CHECK_THROWS_WITH(sdre::solve_operating_point(arm, spec),
                      Catch::Contains("not reached inside the NST's fitted range"));
  }
  SECTION("both tension and stiffness") {
    spec.stiffness = Eigen::VectorXd::Constant(6, 1e4);
    CHECK_THROWS_WITH(sdre::solve_operating_point(arm, spec), Catch::Contains("exactly one"));
  }
  SECTION("wrong size") {
    spec.bias_tension = Eigen::VectorXd::Constant(5, 5.0);
    CHECK_THROWS_WITH(sdre::solve_operating_point(arm, spec),
                      Catch::Contains("6 positive entries"));
  }
  SECTION("stiffness out of balance") {
    spec.bias_tension.resize(0);
    spec.stiffness = Eigen::VectorXd::Constant(6, 1e4);
    spec.stiffness[0] = 2e4;
    CHECK_THROWS_WITH(sdre::solve_operating_point(arm, spec), Catch::Contains("do not balance"));
  }
}
