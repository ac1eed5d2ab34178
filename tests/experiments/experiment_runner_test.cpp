#include "experiments/experiment_runner.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/controller.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

// The paper's scenario on a chosen plant, written to a temporary experiment file.
std::string experiment_text(const std::string& plant, const std::string& duration = "1.0",
                            const std::string& controllers =
                                "  - {name: SDRE, kind: sdre, backend: schur, Q: 0.001, R: 10}\n"
                                "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n") {
  return "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
         "\nscenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: " + duration +
         ", sample_time: 0.001}\nplant: {model: " + plant +
         ", rtol: 1.0e-10, atol: 1.0e-12}\ncontrollers:\n" + controllers;
}

// Fails (NaN) once joint 2 has come back within 30 degrees of the target.
class PoisonedPlant final : public sdre::Plant {
 public:
  explicit PoisonedPlant(std::unique_ptr<sdre::Plant> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return "poisoned"; }
  int state_size() const override { return inner_->state_size(); }
  int input_size() const override { return inner_->input_size(); }
  std::unique_ptr<sdre::PlantWorkspace> make_workspace() const override {
    return inner_->make_workspace();
  }
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
           Eigen::Ref<Eigen::VectorXd> xdot, sdre::PlantWorkspace& workspace) const override {
    inner_->rhs(x, u, xdot, workspace);
    if (x[1] > -0.5) xdot.setConstant(std::numeric_limits<double>::quiet_NaN());
  }

 private:
  std::unique_ptr<sdre::Plant> inner_;
};

}  // namespace

TEST_CASE("runner: sampled-data loop on the linear plant is the discrete closed form", "[runner]") {
  // With a fixed LQR gain K on x' = A x + E u, one sample maps x_k to
  // x_{k+1} = (e^{AT} − ∫₀ᵀ e^{As} ds E K) x_k: an independent reference via the exponential of
  // the augmented matrix [[A, E], [0, 0]].
  const sdre::test::TempDir dir;
  const auto config = sdre::load_experiment_file(dir.write(
      "e.yaml", experiment_text("linear", "0.2",
                                "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n")));
  const auto setup = sdre::make_experiment_setup(config);
  const auto run = sdre::run_controller(config, setup, config.controllers[0]);
  REQUIRE(run.status == sdre::RunStatus::kComplete);
  REQUIRE(run.trajectory.samples.size() == 201);

  const sdre::LqrController lqr(setup.model, config.controllers[0].Q, config.controllers[0].R,
                                "schur");
  const int n = 4, m = 6;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = setup.model.a() * 1e-3;
  aug.topRightCorner(n, m) = setup.model.e() * 1e-3;
  // Matrix exponential by scaling and squaring of a Taylor series (‖aug‖ ≈ 20 → 2^-10 scaling).
  Eigen::MatrixXd scaled = aug / 1024.0, term = Eigen::MatrixXd::Identity(n + m, n + m);
  Eigen::MatrixXd phi = term;
  for (int k = 1; k < 30; ++k) {
    term = term * scaled / k;
    phi += term;
  }
  for (int i = 0; i < 10; ++i) phi = phi * phi;
  const Eigen::MatrixXd step = phi.topLeftCorner(n, n) - phi.topRightCorner(n, m) * lqr.K();
  Eigen::VectorXd x = run.trajectory.samples[0].x;
  double worst = 0.0;
  for (const auto& sample : run.trajectory.samples) {
    worst = std::max(worst, (sample.x - x).head(2).cwiseAbs().maxCoeff());
    x = step * x;
  }
  CHECK(worst < 1e-7);
}

TEST_CASE("runner: records tendons, metrics and solver statistics", "[runner]") {
  const sdre::test::TempDir dir;
  const auto config =
      sdre::load_experiment_file(dir.write("e.yaml", experiment_text("nonlinear", "0.3")));
  const auto setup = sdre::make_experiment_setup(config);
  const auto run = sdre::run_controller(config, setup, config.controllers[1]);
  REQUIRE(run.status == sdre::RunStatus::kComplete);
  const auto& first = run.trajectory.samples.front();
  // l = l_o + J_t Δq + R_a u at the first sample.
  const Eigen::VectorXd l = setup.op.elongation +
                            setup.arm.parameters().tendon_jacobian * first.x.head(2) +
                            setup.arm.parameters().motor_pulley_radii.cwiseProduct(first.u);
  CHECK((first.elongation - l).norm() < 1e-15);
  CHECK(first.slack_tendons == 2);         // Δq2 = −90°: two tendons pushed below zero
  CHECK(first.out_of_range_tendons == 2);  // and two stretched beyond the 12 mm fit
  CHECK(run.metrics.slack_samples > 0);
  CHECK(run.metrics.min_elongation_m < 0.0);
  CHECK(run.metrics.peak_tension_N > 75.0);
  CHECK(run.integrator.root_events > 0);  // the kinks were located, not stepped over
  CHECK(run.solver.fallbacks == 0);
}

TEST_CASE("runner: a slack tendon is one without tension, whichever part of the curve",
          "[runner]") {
  // With a fit from 2 mm, the end-slope line below it reaches zero at 0.86 mm: such a tendon
  // (l > 0, out of the fit) carries nothing, and was not counted slack (review: 7 of 11 samples
  // with a tendon at zero tension were).
  const sdre::test::TempDir dir;
  std::string arm =
      sdre::test::read_file(sdre::test::source_path("data/arms/nakayama2015-printed.yaml"));
  const std::string range = "fitted_range: [0, 0.012]";
  REQUIRE(arm.find(range) != std::string::npos);
  arm.replace(arm.find(range), range.size(), "fitted_range: [0.002, 0.012]");
  dir.write("arm.yaml", arm);
  std::string text = experiment_text("nonlinear", "0.1");
  text.replace(text.find("arm: ") + 5, text.find('\n') - 5, dir.path("arm.yaml"));
  const auto config = sdre::load_experiment_file(dir.write("e.yaml", text));
  const auto setup = sdre::make_experiment_setup(config);
  const auto run = sdre::run_controller(config, setup, config.controllers[1]);
  REQUIRE(run.status == sdre::RunStatus::kComplete);
  long with_zero_tension = 0, slack_above_zero_length = 0;
  for (const auto& sample : run.trajectory.samples) {
    const int zero = static_cast<int>((sample.tension.array() == 0.0).count());
    CHECK(sample.slack_tendons == zero);
    with_zero_tension += zero > 0;
    slack_above_zero_length +=
        ((sample.tension.array() == 0.0) && (sample.elongation.array() > 0.0)).any();
  }
  CHECK(run.metrics.slack_samples == with_zero_tension);
  CHECK(slack_above_zero_length > 0);  // the case the regimes missed occurs in this run
}

TEST_CASE("runner: a stop request ends the run as interrupted, keeping what was computed",
          "[runner]") {
  const sdre::test::TempDir dir;
  const auto config =
      sdre::load_experiment_file(dir.write("e.yaml", experiment_text("bilinear", "0.5")));
  const auto setup = sdre::make_experiment_setup(config);
  std::atomic<bool> stop{true};
  sdre::RunOptions options;
  options.stop = &stop;
  const auto run = sdre::run_controller(config, setup, config.controllers[1], options);
  CHECK(run.status == sdre::RunStatus::kInterrupted);
  CHECK_THAT(run.reason, Catch::Contains("interrupted at t = 0"));
  CHECK(run.trajectory.samples.size() == 1);
}

TEST_CASE("runner: a run stopped after the arm entered the band reports no settling time",
          "[runner]") {
  const sdre::test::TempDir dir;
  const auto config =
      sdre::load_experiment_file(dir.write("e.yaml", experiment_text("bilinear", "0.5")));
  const auto setup = sdre::make_experiment_setup(config);
  const auto& lqr = config.controllers[1];
  const auto whole = sdre::run_controller(config, setup, lqr);
  REQUIRE(whole.status == sdre::RunStatus::kComplete);
  REQUIRE(whole.metrics.settling_time_s);
  REQUIRE(*whole.metrics.settling_time_s < 0.4);
  // Stopped at 0.45 s, in the band since the settling time: the truncated samples alone would
  // read as settled, but whether the arm stays there is not known.
  std::atomic<bool> stop{false};
  sdre::RunOptions options;
  options.stop = &stop;
  options.check = [&](const sdre::TrajectorySample& sample) {
    if (sample.t >= 0.45) stop = true;
    return std::string();
  };
  const auto stopped = sdre::run_controller(config, setup, lqr, options);
  REQUIRE(stopped.status == sdre::RunStatus::kInterrupted);
  REQUIRE(stopped.trajectory.samples.size() == 451);
  CHECK_FALSE(stopped.metrics.settling_time_s);
  // The rest is kept: the same samples as the whole run's first 451, and metrics over them.
  CHECK(stopped.trajectory.samples[450].x == whole.trajectory.samples[450].x);
  CHECK(stopped.metrics.iae > 0.0);
  CHECK(stopped.metrics.iae < whole.metrics.iae);
}

TEST_CASE("runner: an integrator failure stops the run with the time and the reason", "[runner]") {
  const sdre::test::TempDir dir;
  const auto config =
      sdre::load_experiment_file(dir.write("e.yaml", experiment_text("bilinear", "0.5")));
  auto setup = sdre::make_experiment_setup(config);
  setup.plant = std::make_unique<PoisonedPlant>(std::move(setup.plant));
  const auto run = sdre::run_controller(config, setup, config.controllers[1]);
  CHECK(run.status == sdre::RunStatus::kFailed);
  CHECK_THAT(run.reason,
             Catch::Contains("integrator failed in the sample interval starting at t ="));
  REQUIRE(run.trajectory.samples.size() > 3);
  CHECK(run.trajectory.samples.size() < 500);
  CHECK(run.trajectory.samples.back().x.allFinite());  // nothing after the failure was recorded
}

TEST_CASE("runner: certificate columns — V̇ of the plant and xᵀΔXx of the model",
          "[runner][certificate]") {
  const sdre::test::TempDir dir;
  sdre::RunOptions options;
  options.certificate = true;
  for (const std::string plant : {"bilinear", "nonlinear"}) {
    const auto config =
        sdre::load_experiment_file(dir.write("e.yaml", experiment_text(plant, "0.2")));
    const auto setup = sdre::make_experiment_setup(config);
    for (const auto& controller : config.controllers) {
      const auto run = sdre::run_controller(config, setup, controller, options);
      REQUIRE(run.status == sdre::RunStatus::kComplete);
      REQUIRE(run.trajectory.has_certificate);
      double gap = 0.0, scale = 0.0;
      for (const auto& s : run.trajectory.samples) {
        REQUIRE(std::isfinite(s.vdot));
        gap = std::max(gap, std::abs(s.vdot - s.xdx));
        scale = std::max(scale, std::abs(s.xdx));
        CHECK(s.lambda_max * s.x.squaredNorm() >= s.xdx - 1e-9 * scale);
      }
      INFO(plant << " " << controller.name << ": max |V̇ − xᵀΔXx| = " << gap << " of " << scale);
      if (plant == "bilinear") {
        CHECK(gap < 1e-9 * scale);  // the model is the plant: they coincide
      } else {
        CHECK(gap > 1e-3 * scale);  // the modelling error the paper's section 5 observes
      }
      // V̇ integrates to the change of V between samples only approximately (V̇ is sampled and
      // the input is held), but the sign of the decrease over the run must agree.
      CHECK(run.trajectory.samples.back().lyapunov < run.trajectory.samples.front().lyapunov);
    }
  }
  // RunOptions::csv_path: the CSV written as the run goes is the run's csv(), columns and all.
  options.csv_path = dir.path("streamed.csv");
  const auto config =
      sdre::load_experiment_file(dir.write("e.yaml", experiment_text("bilinear", "0.01")));
  const auto setup = sdre::make_experiment_setup(config);
  const auto run = sdre::run_controller(config, setup, config.controllers[0], options);
  CHECK(run.csv_written);
  const std::string csv = run.trajectory.csv();
  CHECK_THAT(csv.substr(0, csv.find('\n')), Catch::EndsWith(",Vdot,xDx,lambda_max"));
  CHECK(sdre::test::read_file(options.csv_path) == csv);
}

TEST_CASE("runner: after the first sample the loop allocates nothing (no certificate)",
          "[runner]") {
  // Counted from the second recorded sample to the last: every solve, integration and record in
  // between, on each plant and integrator, with both direct Riccati backends. The one exception
  // is SUNDIALS's: CVODE's difference-quotient Jacobian, used for the nonlinear plant, clones an
  // empty N_Vector at every evaluation (cvLsDenseDQJac, 3 allocations). Anything allocating per
  // rhs evaluation or per step would make tens of times more.
  const sdre::test::TempDir dir;
  const std::string controllers =
      "  - {name: NK, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n"
      "  - {name: Schur, kind: sdre, backend: schur, Q: 0.001, R: 10}\n"
      "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n";
  for (const std::string plant :
       {"nonlinear", "bilinear", "bilinear, integrator: exact", "linear"}) {
    const auto config =
        sdre::load_experiment_file(dir.write("e.yaml", experiment_text(plant, "0.1", controllers)));
    const auto setup = sdre::make_experiment_setup(config);
    for (const auto& controller : config.controllers) {
      INFO(plant << ", " << controller.name);
      std::unique_ptr<sdre::test::AllocationCounter> counter;
      long samples = 0, allocations = -1;
      sdre::RunOptions options;
      options.csv_path = dir.path("trajectory.csv");  // the loop's side of the CSV stream, too
      options.check = [&](const sdre::TrajectorySample&) {
        if (++samples == 2) counter = std::make_unique<sdre::test::AllocationCounter>();
        if (samples == 101) allocations = counter->count();
        return std::string();
      };
      const auto run = sdre::run_controller(config, setup, controller, options);
      counter.reset();
      REQUIRE(run.status == sdre::RunStatus::kComplete);
      REQUIRE(samples == 101);
      if (plant == "nonlinear") {
        CHECK(allocations <= 3 * run.integrator.jacobian_evaluations);
        CHECK(run.integrator.steps > 10 * run.integrator.jacobian_evaluations);
      } else {
        CHECK(allocations == 0);
      }
    }
  }
}
