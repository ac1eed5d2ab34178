#include "core/plant.hpp"

#include <catch2/catch.hpp>
#include <random>
#include <stdexcept>

#include "tests/support/allocation_counter.hpp"
#include "tests/support/test_arms.hpp"

namespace {
struct PaperPlants {
  sdre::ArmModel arm;
  sdre::OperatingPoint op;
  sdre::BilinearModel model;
};
PaperPlants paper() {
  const auto file = sdre::test::paper_arm_file(true);
  sdre::ArmModel arm(file.parameters);
  sdre::OperatingPoint op = sdre::solve_operating_point(arm, file.operating_point);
  sdre::BilinearModel model = sdre::bilinear_approximation(arm, op);
  return {std::move(arm), std::move(op), std::move(model)};
}
}  // namespace

TEST_CASE("plants: the operating point is a rest point of every plant", "[plant]") {
  const PaperPlants p = paper();
  const sdre::NonlinearArmPlant nonlinear(p.arm, p.op);
  const sdre::BilinearPlant bilinear(p.model);
  const sdre::BilinearPlant linear(p.model, true);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(4), u = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd xdot(4);
  for (const sdre::Plant* plant :
       {static_cast<const sdre::Plant*>(&nonlinear), static_cast<const sdre::Plant*>(&bilinear),
        static_cast<const sdre::Plant*>(&linear)}) {
    plant->rhs(x, u, xdot);
    CHECK(xdot.norm() < 1e-9);
  }
  CHECK(nonlinear.name() == "nonlinear");
  CHECK(linear.name() == "linear");
}

TEST_CASE("plants: bilinear rhs is eq. (37) and its Jacobian is exact", "[plant]") {
  const PaperPlants p = paper();
  const sdre::BilinearPlant bilinear(p.model);
  const sdre::BilinearPlant linear(p.model, true);
  const Eigen::Vector4d x(0.1, -0.6, 1.0, -2.0);
  Eigen::VectorXd u(6);
  u << 0.01, -0.02, 0.03, 0.0, -0.01, 0.02;
  Eigen::VectorXd xdot(4);
  bilinear.rhs(x, u, xdot);
  CHECK((xdot - (p.model.a() * x + p.model.B(x) * u)).norm() < 1e-9);
  linear.rhs(x, u, xdot);
  CHECK((xdot - (p.model.a() * x + p.model.e() * u)).norm() < 1e-9);
  Eigen::MatrixXd j(4, 4), fd(4, 4);
  const double h = 1e-6;
  for (const sdre::BilinearPlant* plant : {&bilinear, &linear}) {
    plant->jacobian(x, u, j);
    Eigen::VectorXd plus(4), minus(4);
    for (int i = 0; i < 4; ++i) {
      plant->rhs(x + h * Eigen::Vector4d::Unit(i), u, plus);
      plant->rhs(x - h * Eigen::Vector4d::Unit(i), u, minus);
      fd.col(i) = (plus - minus) / (2 * h);
    }
    CHECK((j - fd).norm() < 1e-6 * j.norm());
  }
}

TEST_CASE("plants: under a held input the affine plants are M x + c, and M is their Jacobian",
          "[plant]") {
  // The exact step integrates these plants from hold_dynamics alone (plant.hpp), and their rhs
  // is M x + c from a workspace that keeps M and c while u is unchanged.
  const PaperPlants p = paper();
  const sdre::BilinearPlant bilinear(p.model);
  const sdre::BilinearPlant linear(p.model, true);
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd m(4, 4), j(4, 4);
  Eigen::VectorXd c(4), xdot(4), fresh(4);
  for (const sdre::BilinearPlant* plant : {&bilinear, &linear}) {
    REQUIRE(plant->affine_under_hold());
    const auto workspace = plant->make_workspace();  // one for every trial: u changes each time
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector4d x =
          Eigen::Vector4d::NullaryExpr([&] { return 2.0 * uniform(generator); });
      const Eigen::VectorXd u =
          Eigen::VectorXd::NullaryExpr(6, [&] { return 0.05 * uniform(generator); });
      // Eq. (37) as written: A x + B(x) u, B(x) = E + Σ x_i F_i (E alone for the linear plant).
      const Eigen::VectorXd reference =
          p.model.a() * x + (plant == &linear ? p.model.e() : p.model.B(x)) * u;
      plant->hold_dynamics(u, m, c);
      const double scale = m.norm() * x.norm() + c.norm();
      CHECK((m * x + c - reference).norm() <= 1e-13 * scale);
      plant->rhs(x, u, xdot, *workspace);
      CHECK((xdot - reference).norm() <= 1e-13 * scale);
      plant->rhs(x, u, fresh);  // a workspace of its own: no M or c carried over
      CHECK(xdot == fresh);
      plant->jacobian(x, u, j);
      CHECK(m == j);
    }
    const auto nonlinear_workspace = sdre::NonlinearArmPlant(p.arm, p.op).make_workspace();
    CHECK_THROWS_AS(
        plant->rhs(Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(6), xdot, *nonlinear_workspace),
        std::invalid_argument);
  }
}

TEST_CASE("plants: the nonlinear rhs with its workspace allocates nothing, from the first call",
          "[plant]") {
  const PaperPlants p = paper();
  const Eigen::Vector4d x(0.1, -1.2, 0.5, -3.0);
  Eigen::VectorXd u(6);
  u << 0.01, -0.02, 0.03, 0.0, -0.01, 0.02;
  Eigen::VectorXd xdot(4), reference(4);
  for (const bool coriolis : {true, false}) {
    const sdre::NonlinearArmPlant plant(p.arm, p.op, coriolis);
    const auto workspace = plant.make_workspace();
    long allocations = 0;
    {
      const sdre::test::AllocationCounter counter;
      plant.rhs(x, u, xdot, *workspace);
      allocations = counter.count();
    }
    CHECK(allocations == 0);
    plant.rhs(x, u, reference);  // a workspace of its own
    CHECK(xdot == reference);
    const sdre::BilinearPlant bilinear(p.model);
    const auto other = bilinear.make_workspace();
    CHECK_THROWS_AS(plant.rhs(x, u, xdot, *other), std::invalid_argument);
  }
}

TEST_CASE("plants: the nonlinear arm's switching functions are the tendon kinks", "[plant]") {
  const PaperPlants p = paper();
  const sdre::NonlinearArmPlant plant(p.arm, p.op);
  const auto& kinks = p.arm.nst().kinks();
  REQUIRE(plant.switching_count() == 6 * static_cast<int>(kinks.size()));
  const Eigen::Vector4d x(0.0, -1.5, 0.0, 0.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd g(plant.switching_count());
  plant.switching(x, u, g);
  const auto tendons = p.arm.tendon_state(p.op.q + x.head(2), p.op.theta + u);
  for (int i = 0; i < 6; ++i) {
    for (std::size_t k = 0; k < kinks.size(); ++k) {
      CHECK(g[i * static_cast<int>(kinks.size()) + static_cast<int>(k)] ==
            Approx(tendons.elongation[i] - kinks[k]).margin(1e-15));
    }
  }
  // With Δq2 = −1.5 rad the tendons on the second joint are slack or beyond the fit.
  CHECK((g.array() < 0).any());
  CHECK((g.array() > 0).any());
}
