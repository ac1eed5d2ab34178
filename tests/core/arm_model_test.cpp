#include "core/arm_model.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tests/support/allocation_counter.hpp"
#include "tests/support/test_arms.hpp"

using sdre::ArmModel;
using sdre::ArmParameters;
using sdre::MassMatrixForm;

namespace {

// Independent forward kinematics: centre-of-mass positions and absolute angles of a planar chain.
std::vector<Eigen::Vector2d> com_positions(const ArmParameters& p, const Eigen::VectorXd& q) {
  std::vector<Eigen::Vector2d> out;
  Eigen::Vector2d joint = Eigen::Vector2d::Zero();
  double phi = 0.0;
  for (std::size_t i = 0; i < p.links.size(); ++i) {
    phi += q[static_cast<Eigen::Index>(i)];
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    out.emplace_back(joint + p.links[i].com_distance * u);
    joint += p.links[i].length * u;
  }
  return out;
}

// Kinetic energy from COM velocities by central differences along qdot.
double kinetic_energy(const ArmParameters& p, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qdot) {
  const double h = 1e-6;
  const auto plus = com_positions(p, q + h * qdot);
  const auto minus = com_positions(p, q - h * qdot);
  double t = 0.0;
  double omega = 0.0;
  for (std::size_t i = 0; i < p.links.size(); ++i) {
    omega += qdot[static_cast<Eigen::Index>(i)];
    const Eigen::Vector2d v = (plus[i] - minus[i]) / (2 * h);
    t += 0.5 * p.links[i].mass * v.squaredNorm() + 0.5 * p.links[i].inertia * omega * omega;
  }
  return t;
}

double potential_energy(const ArmParameters& p, const Eigen::VectorXd& q) {
  const auto c = com_positions(p, q);
  double u = 0.0;
  for (std::size_t i = 0; i < p.links.size(); ++i) u -= p.links[i].mass * p.gravity.dot(c[i]);
  return u;
}

}  // namespace

TEST_CASE("arm: the planar-serial mass matrix is the chain's kinetic energy", "[arm]") {
  const ArmParameters p = sdre::test::three_link_vertical_arm();
  const ArmModel arm(p);
  const Eigen::Vector3d q(0.3, -0.7, 1.1);
  const Eigen::Matrix3d m = arm.mass_matrix(q);
  CHECK((m - m.transpose()).norm() == 0.0);
  CHECK(m.llt().info() == Eigen::Success);
  for (const Eigen::Vector3d& qdot :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -2, 0.5), Eigen::Vector3d(-1, 1, 2)}) {
    CHECK(0.5 * qdot.dot(m * qdot) == Approx(kinetic_energy(p, q, qdot)).epsilon(1e-8));
  }
}

TEST_CASE("arm: two-link planar-serial M is the textbook closed form", "[arm]") {
  ArmParameters p = sdre::test::paper_arm_file().parameters;
  p.mass_matrix = MassMatrixForm::kPlanarSerial;
  const ArmModel arm(p);
  const auto& l = p.links;
  const double a1 = l[0].mass * l[0].com_distance * l[0].com_distance + l[0].inertia +
                    l[1].mass * l[0].length * l[0].length;
  const double a2 = l[1].mass * l[1].com_distance * l[1].com_distance + l[1].inertia;
  const double a3 = l[1].mass * l[0].length * l[1].com_distance;
  for (double q2 : {0.0, 0.4, M_PI / 2, 2.5}) {
    const Eigen::Vector2d q(-0.3, q2);
    Eigen::Matrix2d expected;
    expected << a1 + a2 + 2 * a3 * std::cos(q2), a2 + a3 * std::cos(q2), a2 + a3 * std::cos(q2), a2;
    CHECK((arm.mass_matrix(q) - expected).norm() < 1e-15);
    // Textbook Coriolis/centrifugal terms of the same arm.
    const Eigen::Vector2d qd(1.3, -0.8);
    const double s = std::sin(q2);
    const Eigen::Vector2d h_expected(-a3 * s * (2 * qd[0] * qd[1] + qd[1] * qd[1]),
                                     a3 * s * qd[0] * qd[0]);
    CHECK((arm.coriolis(q, qd) - h_expected).norm() < 1e-14);
  }
}

TEST_CASE("arm: the paper's printed M with the M12 misprint corrected", "[arm]") {
  const ArmModel arm(sdre::test::paper_arm_file().parameters);
  const auto& l = arm.parameters().links;
  const double a1 = l[0].mass * l[0].com_distance * l[0].com_distance +
                    l[0].mass * l[0].length * l[0].length + l[0].inertia;
  const double a2 = l[1].mass * l[1].com_distance * l[1].com_distance + l[1].inertia;
  const double a3 = l[1].mass * l[0].length * l[1].com_distance;
  const Eigen::Vector2d q(-M_PI / 4, 0.7);
  Eigen::Matrix2d expected;
  expected << a1 + a2 + 2 * a3 * std::cos(0.7), a2 + a3 * std::cos(0.7), a2 + a3 * std::cos(0.7),
      a2;
  CHECK((arm.mass_matrix(q) - expected).norm() < 1e-15);
}

TEST_CASE("arm: ∂M/∂q, h and g'_q against finite differences", "[arm]") {
  const ArmParameters base = sdre::test::three_link_vertical_arm();
  for (const MassMatrixForm form :
       {MassMatrixForm::kPlanarSerial, MassMatrixForm::kNakayama2015AsPrinted}) {
    ArmParameters p =
        form == MassMatrixForm::kPlanarSerial ? base : sdre::test::paper_arm_file().parameters;
    const ArmModel arm(p);
    const int n = arm.joints();
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.2, -0.9);
    Eigen::VectorXd qdot = Eigen::VectorXd::LinSpaced(n, 1.5, -0.4);
    const double h = 1e-6;
    const auto dm = arm.mass_matrix_derivatives(q);
    Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd grad_t(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
      const Eigen::MatrixXd fd =
          (arm.mass_matrix(q + h * e) - arm.mass_matrix(q - h * e)) / (2 * h);
      CHECK((dm[static_cast<std::size_t>(i)] - fd).norm() < 1e-8 * (1 + fd.norm()));
      mdot += fd * qdot[i];
      grad_t[i] = 0.5 * qdot.dot(fd * qdot);
    }
    // Lagrange (eq. 13): h = Ṁ q' − ½ ∂(q'ᵀ M q')/∂q.
    const Eigen::VectorXd h_ref = mdot * qdot - grad_t;
    CHECK((arm.coriolis(q, qdot) - h_ref).norm() < 1e-8 * (1 + h_ref.norm()));
    // Gravity from the potential energy and its Jacobian.
    Eigen::VectorXd g_ref(n);
    Eigen::MatrixXd dg_ref(n, n);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i);
      g_ref[i] = (potential_energy(p, q + h * e) - potential_energy(p, q - h * e)) / (2 * h);
      dg_ref.col(i) = (arm.gravity_torque(q + h * e) - arm.gravity_torque(q - h * e)) / (2 * h);
    }
    CHECK((arm.gravity_torque(q) - g_ref).norm() < 1e-7 * (1 + g_ref.norm()));
    CHECK((arm.gravity_torque_jacobian(q) - dg_ref).norm() < 1e-7 * (1 + dg_ref.norm()));
  }
}

TEST_CASE("arm: joint acceleration is eq. (29), with and without h", "[arm]") {
  const ArmModel arm(sdre::test::three_link_vertical_arm());
  const Eigen::Vector3d q(-1.2, 0.3, 0.1);
  const Eigen::Vector3d qdot(0.5, -1.0, 2.0);
  const Eigen::Vector4d theta(0.9, 0.7, 0.6, 0.8);
  const auto tendons = arm.tendon_state(q, theta);
  const auto& p = arm.parameters();
  const Eigen::Vector3d torque = -p.tendon_jacobian.transpose() * tendons.tension;
  const Eigen::Vector3d qdd = arm.joint_acceleration(q, qdot, theta, true);
  const Eigen::Vector3d lhs =
      arm.mass_matrix(q) * qdd + p.damping * qdot + arm.coriolis(q, qdot) + arm.gravity_torque(q);
  CHECK((lhs - torque).norm() < 1e-10 * (1 + torque.norm()));
  const Eigen::Vector3d qdd_no_h = arm.joint_acceleration(q, qdot, theta, false);
  const Eigen::Vector3d lhs_no_h =
      arm.mass_matrix(q) * qdd_no_h + p.damping * qdot + arm.gravity_torque(q);
  CHECK((lhs_no_h - torque).norm() < 1e-10 * (1 + torque.norm()));
  CHECK((qdd - qdd_no_h).norm() > 1e-3);
}

TEST_CASE(
    "arm: joint acceleration into a workspace: the same numbers, and no allocation after "
    "its first call",
    "[arm]") {
  const ArmModel vertical(sdre::test::three_link_vertical_arm());       // N = 3, gravity
  const ArmModel printed(sdre::test::paper_arm_file(true).parameters);  // N = 2, M = 6, as printed
  const Eigen::Vector3d q3(-1.2, 0.3, 0.1), qdot3(0.5, -1.0, 2.0);
  const Eigen::Vector4d theta4(0.9, 0.7, 0.6, 0.8);
  const Eigen::Vector2d q2(-0.8, 1.4), qdot2(0.3, -2.0);
  const Eigen::VectorXd theta6 = Eigen::VectorXd::LinSpaced(6, 0.4, 0.6);
  sdre::ArmDynamicsWorkspace workspace;
  Eigen::VectorXd qddot3(3), qddot2(2);
  // One workspace for both arms, in turn: its sizes change, its numbers must not carry over.
  for (int round = 0; round < 2; ++round) {
    for (const bool coriolis : {true, false}) {
      vertical.joint_acceleration(q3, qdot3, theta4, coriolis, workspace, qddot3);
      CHECK(qddot3 == vertical.joint_acceleration(q3, qdot3, theta4, coriolis));
      printed.joint_acceleration(q2, qdot2, theta6, coriolis, workspace, qddot2);
      CHECK(qddot2 == printed.joint_acceleration(q2, qdot2, theta6, coriolis));
    }
  }
  for (const ArmModel* arm : {&vertical, &printed}) {
    const int n = arm->joints();
    const Eigen::VectorXd q = n == 3 ? Eigen::VectorXd(q3) : Eigen::VectorXd(q2);
    const Eigen::VectorXd qdot = n == 3 ? Eigen::VectorXd(qdot3) : Eigen::VectorXd(qdot2);
    const Eigen::VectorXd theta = n == 3 ? Eigen::VectorXd(theta4) : theta6;
    std::vector<Eigen::VectorXd> qs(10);
    for (int k = 0; k < 10; ++k) qs[static_cast<std::size_t>(k)] = q * (1.0 + 0.01 * k);
    Eigen::VectorXd qddot(n);
    arm->joint_acceleration(q, qdot, theta, true, workspace, qddot);  // sizes the workspace
    long allocations = 0;
    {
      const sdre::test::AllocationCounter counter;
      for (int k = 0; k < 10; ++k) {
        arm->joint_acceleration(qs[static_cast<std::size_t>(k)], qdot, theta, k % 2 == 0, workspace,
                                qddot);
      }
      allocations = counter.count();
    }
    CHECK(allocations == 0);
  }
}

TEST_CASE("arm: invalid parameters name what is wrong", "[arm][errors]") {
  ArmParameters p = sdre::test::three_link_vertical_arm();
  SECTION("mass") {
    p.links[1].mass = 0.0;
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("links[1].mass must be positive"));
  }
  SECTION("a link with no inertia about its joint") {
    // com 0 and inertia 0: the last link's row of M is zero, and M singular.
    p.links[2].com_distance = 0.0;
    p.links[2].inertia = 0.0;
    CHECK_THROWS_WITH(ArmModel(p),
                      Catch::Contains("links[2] (the last link) has no inertia about its joint"));
    p.links[2].inertia = 1e-4;  // a point at the joint, but a body: fine
    CHECK_NOTHROW(ArmModel(p));
    p.links[0].com_distance = 0.0;  // an inner link carries the links beyond it: M is regular
    p.links[0].inertia = 0.0;
    const ArmModel inner(p);
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(3, 0.3);
    CHECK(inner.mass_matrix(q).ldlt().vectorD().minCoeff() > 0.0);
  }
  SECTION("damping size") {
    p.damping = Eigen::Matrix2d::Identity();
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("damping must be 3×3, got 2×2"));
  }
  SECTION("jacobian columns") {
    p.tendon_jacobian = Eigen::MatrixXd::Ones(4, 2);
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("one column per joint"));
  }
  SECTION("not more tendons than joints") {
    p.tendon_jacobian = p.tendon_jacobian.topRows(3).eval();
    p.motor_pulley_radii = p.motor_pulley_radii.head(3).eval();
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("M > N"));
  }
  SECTION("rank") {
    p.tendon_jacobian.col(2) = p.tendon_jacobian.col(1);
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("rank N"));
  }
  SECTION("pulleys") {
    p.motor_pulley_radii[2] = -0.01;
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("motor pulley radii must be positive"));
  }
  SECTION("printed form needs two links") {
    p.mass_matrix = MassMatrixForm::kNakayama2015AsPrinted;
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("two links only"));
  }
  SECTION("damping that adds energy: a negative entry, or an indefinite matrix") {
    p.damping(1, 1) = -0.005;
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("damping must not add energy") &&
                                       Catch::Contains("eigenvalue -0.005"));
    p.damping = Eigen::Matrix3d::Constant(0.05);  // rank one, eigenvalues 0.15, 0, 0: allowed
    CHECK_NOTHROW(ArmModel(p));
    p.damping.diagonal().setConstant(0.005);  // symmetric part with eigenvalue -0.045
    CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("eigenvalue -0.045"));
    p.damping.setZero();  // an undamped arm is physical
    CHECK_NOTHROW(ArmModel(p));
  }
}

TEST_CASE("arm: the printed form is refused where its M(q) is not positive definite",
          "[arm][errors]") {
  // det M = a1 a2 - a3² cos² q2: the paper's arm has a1 a2 > a3²; a first link of 10 g without
  // inertia (a1 = m1 (L1g² + L1²)) does not, and M(0) has the eigenvalue -8.4e-5 (review).
  ArmParameters p = sdre::test::paper_arm_file().parameters;
  const ArmModel paper(p);
  for (double q2 : {0.0, 1.0, M_PI}) {
    CHECK(paper.mass_matrix(Eigen::Vector2d(0.0, q2)).ldlt().vectorD().minCoeff() > 0.0);
  }
  p.links[0].mass = 0.01;
  p.links[0].inertia = 0.0;
  p.mass_matrix = MassMatrixForm::kPlanarSerial;  // the physical form stays definite
  const ArmModel serial(p);
  CHECK(serial.mass_matrix(Eigen::Vector2d(0.0, 0.0)).ldlt().vectorD().minCoeff() > 0.0);
  p.mass_matrix = MassMatrixForm::kNakayama2015AsPrinted;
  CHECK_THROWS_WITH(ArmModel(p), Catch::Contains("M(q) is not positive definite at every q2"));
}
