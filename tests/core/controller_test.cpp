#include "core/controller.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/bilinear_model.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/test_arms.hpp"

namespace {

sdre::BilinearModel paper_model() {
  const auto file = sdre::test::paper_arm_file(true);
  const sdre::ArmModel arm(file.parameters);
  return sdre::bilinear_approximation(arm, sdre::solve_operating_point(arm, file.operating_point));
}

// A double integrator whose input vanishes for x_1 > 1: there (A, B) is not stabilisable.
class VanishingInputModel final : public sdre::SdlrModel {
 public:
  int state_size() const override { return 2; }
  int input_size() const override { return 1; }
  void state_matrix(const Eigen::Ref<const Eigen::VectorXd>&,
                    Eigen::Ref<Eigen::MatrixXd> a) const override {
    a << 0, 1, 0, 0;
  }
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::MatrixXd> b) const override {
    b << 0, (x[0] > 1.0 ? 0.0 : 1.0 + 0.1 * x[0]);
  }
  void state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                               const Eigen::Ref<const Eigen::VectorXd>&,
                               Eigen::Ref<Eigen::MatrixXd> da) const override {
    da.setZero();
  }
  void input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::MatrixXd> db) const override {
    db << 0, 0.1 * v[0];
  }
  std::vector<bool> state_dependence() const override { return {true, false}; }
};

}  // namespace

TEST_CASE("controllers: SDRE at the origin is the LQR; u = −R⁻¹BᵀXx (eq. 6)", "[controller]") {
  const sdre::BilinearModel model = paper_model();
  const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd r = 10 * Eigen::MatrixXd::Identity(6, 6);
  sdre::SdreController sdre_controller(model, q, r, "schur");
  sdre::LqrController lqr(model, q, r, "schur");
  sdre::ControlSample a, b;
  const Eigen::Vector4d small(0.0, 0.0, 1e-3, 0.0);  // Δq = 0: B(x) = E
  sdre_controller.compute(small, a);
  lqr.compute(small, b);
  CHECK((a.u - b.u).norm() < 1e-10 * b.u.norm());
  CHECK(!a.fallback);

  const Eigen::Vector4d x(0.05, -0.4, 0.3, -1.0);
  sdre_controller.compute(x, a);
  REQUIRE(a.status == sdre::RiccatiStatus::kSuccess);
  const Eigen::MatrixXd b_x = model.B(x);
  const Eigen::MatrixXd& xs = sdre_controller.X();
  // X solves the SDRE at x (eq. 4), and u and V come from it.
  const Eigen::MatrixXd residual = model.a().transpose() * xs + xs * model.a() -
                                   xs * b_x * r.inverse() * b_x.transpose() * xs + q;
  CHECK(residual.norm() < 1e-9 * xs.norm() * model.a().norm());
  CHECK((a.u + r.inverse() * b_x.transpose() * xs * x).norm() < 1e-12 * (1 + a.u.norm()));
  CHECK(a.lyapunov == Approx(x.dot(xs * x)).epsilon(1e-14));
  // The LQR keeps its gain: u is linear in x.
  lqr.compute(2 * x, b);
  sdre::ControlSample c;
  lqr.compute(x, c);
  CHECK((b.u - 2 * c.u).norm() < 1e-12 * b.u.norm());
}

TEST_CASE("controllers: every warm start converges to the same X; extrapolation saves corrections",
          "[controller]") {
  // States along a smooth path like the paper's run (1 ms apart): the warm start changes where
  // each Newton-Kleinman solve starts, not the X it converges to (checked against Schur from
  // scratch at every state). Each degree of extrapolation starts closer, so needs fewer
  // corrections than the one below it.
  const sdre::BilinearModel model = paper_model();
  const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd r = 10 * Eigen::MatrixXd::Identity(6, 6);
  const auto state = [](int k) {
    const double t = 1e-3 * k;
    return Eigen::Vector4d(0.1 * std::sin(7 * t), -1.5 * std::exp(-6 * t) * std::cos(9 * t),
                           0.7 * std::cos(7 * t), 9 * std::exp(-6 * t) * std::sin(9 * t));
  };
  std::unique_ptr<sdre::RiccatiSolver> schur = sdre::make_riccati_solver("schur");
  struct Start {
    const char* name;
    sdre::WarmStart warm_start;
    int degree;
  };
  const Start starts[] = {{"none", sdre::WarmStart::kNone, 3},
                          {"previous", sdre::WarmStart::kPrevious, 3},
                          {"extrapolated, degree 1", sdre::WarmStart::kExtrapolated, 1},
                          {"extrapolated, degree 2", sdre::WarmStart::kExtrapolated, 2},
                          {"extrapolated, degree 3", sdre::WarmStart::kExtrapolated, 3}};
  std::vector<int> corrections;
  for (const Start& start : starts) {
    sdre::SdreControllerSettings settings;
    settings.warm_start = start.warm_start;
    settings.extrapolation_degree = start.degree;
    sdre::SdreController controller(model, q, r, "newton-kleinman", settings);
    double worst = 0.0;
    int count = 0;
    for (int k = 0; k < 300; ++k) {
      const Eigen::Vector4d x = state(k);
      sdre::ControlSample sample;
      controller.compute(x, sample);
      REQUIRE(!sample.fallback);
      count += sample.iterations;
      const sdre::RiccatiResult reference = schur->solve({model.a(), model.B(x), q, r});
      REQUIRE(reference.ok());
      worst = std::max(worst, (controller.X() - reference.X).norm() / reference.X.norm());
    }
    INFO("warm start " << start.name << ": largest relative gap to Schur " << worst << ", " << count
                       << " corrections");
    CHECK(worst < 1e-12);
    corrections.push_back(count);
  }
  // (Without a warm start the backend solves by Schur, with no Newton corrections.)
  for (std::size_t i = 2; i < corrections.size(); ++i) {
    INFO(starts[i].name << ": " << corrections[i] << " corrections, " << starts[i - 1].name << ": "
                        << corrections[i - 1]);
    CHECK(corrections[i] < corrections[i - 1]);
  }
}

TEST_CASE("controllers: a warm-started SDRE sample allocates nothing once the history is full",
          "[controller]") {
  // The extrapolation's history shifts by moving matrices, not by copying into new ones.
  const sdre::BilinearModel model = paper_model();
  const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd r = 10 * Eigen::MatrixXd::Identity(6, 6);
  sdre::SdreController controller(model, q, r, "newton-kleinman");
  sdre::ControlSample sample;
  const auto state = [](int k) {
    const double t = 1e-3 * k;
    return Eigen::Vector4d(0.01 * std::sin(7 * t), -0.1 * std::cos(9 * t), 0.07 * std::cos(7 * t),
                           0.9 * std::sin(9 * t));
  };
  for (int k = 0; k < 10; ++k) controller.compute(state(k), sample);  // sizes every workspace
  long allocations = 0;
  int fallbacks = 0;
  {
    const sdre::test::AllocationCounter counter;
    for (int k = 10; k < 60; ++k) {
      controller.compute(state(k), sample);
      fallbacks += sample.fallback;
    }
    allocations = counter.count();
  }
  CHECK(fallbacks == 0);
  CHECK(allocations == 0);
}

TEST_CASE("controllers: the extrapolation's degree is checked", "[controller]") {
  const sdre::BilinearModel model = paper_model();
  const Eigen::MatrixXd q = 1e-3 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd r = 10 * Eigen::MatrixXd::Identity(6, 6);
  for (const int degree : {0, 4}) {
    sdre::SdreControllerSettings settings;
    settings.extrapolation_degree = degree;
    CHECK_THROWS_WITH(
        sdre::SdreController(model, q, r, "newton-kleinman", settings),
        Catch::Contains("extrapolation_degree: expected 1, 2 or 3, got " + std::to_string(degree)));
  }
}

TEST_CASE("controllers: the failure policy where the SDRE has no solution", "[controller]") {
  const VanishingInputModel model;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::Vector2d good(0.5, 0.0), bad(1.5, 0.0);
  for (const std::string backend : {"schur", "newton-kleinman"}) {
    INFO(backend);
    SECTION("hold the last good gain") {
      sdre::SdreController controller(model, q, r, backend);
      sdre::ControlSample first, second;
      controller.compute(good, first);
      REQUIRE(!first.fallback);
      const Eigen::MatrixXd k_good = controller.K();
      controller.compute(bad, second);
      CHECK(second.fallback);
      CHECK(second.status == sdre::RiccatiStatus::kNotStabilisable);
      CHECK_THAT(second.detail, Catch::Contains("not stabilisable"));
      CHECK((second.u + k_good * bad).norm() < 1e-14);
    }
    SECTION("use the LQR gain") {
      sdre::SdreControllerSettings settings;
      settings.on_failure = sdre::FailurePolicy::kLqrGain;
      sdre::SdreController controller(model, q, r, backend, settings);
      sdre::LqrController lqr(model, q, r, backend);
      sdre::ControlSample first, second;
      controller.compute(good, first);
      controller.compute(bad, second);
      CHECK(second.fallback);
      CHECK((second.u + lqr.K() * bad).norm() < 1e-14);
      CHECK(second.lyapunov == Approx(bad.dot(lqr.X() * bad)));
    }
  }
}

TEST_CASE("controllers: no gain at the origin is a setup error", "[controller][errors]") {
  class Uncontrollable final : public sdre::SdlrModel {
   public:
    int state_size() const override { return 1; }
    int input_size() const override { return 1; }
    void state_matrix(const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::MatrixXd> a) const override {
      a << 1.0;
    }
    void input_matrix(const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::MatrixXd> b) const override {
      b << 0.0;
    }
    void state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                                 const Eigen::Ref<const Eigen::VectorXd>&,
                                 Eigen::Ref<Eigen::MatrixXd> d) const override {
      d.setZero();
    }
    void input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                                 const Eigen::Ref<const Eigen::VectorXd>&,
                                 Eigen::Ref<Eigen::MatrixXd> d) const override {
      d.setZero();
    }
    std::vector<bool> state_dependence() const override { return {false}; }
  } model;
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  CHECK_THROWS_AS(sdre::LqrController(model, one, one, "schur"), sdre::ControllerSetupError);
  CHECK_THROWS_WITH(sdre::SdreController(model, one, one, "schur"),
                    Catch::Contains("not stabilisable"));
  CHECK_THROWS_WITH(sdre::SdreController(model, one, one, "bogus"), Catch::Contains("schur"));
}
