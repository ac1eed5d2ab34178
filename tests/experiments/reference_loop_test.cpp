// The sampled-data loop against an independent implementation: SciPy's CARE solver and a
// fine-step Runge–Kutta integration (tests/reference/sampled_data_loop.py), on the bilinear plant
// of the paper's section 5 (Δq2(0) = −90°, 1 ms samples, 1 s). And the trajectory must not depend
// on the Riccati backend.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "experiments/experiment_runner.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

std::vector<std::vector<double>> read_csv_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

sdre::ExperimentConfig paper_on_bilinear_plant(const sdre::test::TempDir& dir) {
  return sdre::load_experiment_file(dir.write(
      "e.yaml", "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
                    "\nscenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0,"
                    " sample_time: 0.001}\nplant: {model: bilinear, rtol: 1.0e-10, atol: 1.0e-12}\n"
                    "controllers:\n"
                    "  - {name: schur, kind: sdre, backend: schur, Q: 0.001, R: 10}\n"
                    "  - {name: nk, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n"));
}

}  // namespace

TEST_CASE("SDRE loop on the bilinear plant matches SciPy + RK4 and is backend-agnostic",
          "[runner][reference][paper]") {
  const sdre::test::TempDir dir;
  const auto config = paper_on_bilinear_plant(dir);
  const auto setup = sdre::make_experiment_setup(config);
  const auto schur = sdre::run_controller(config, setup, config.controllers[0]);
  const auto nk = sdre::run_controller(config, setup, config.controllers[1]);
  REQUIRE(schur.status == sdre::RunStatus::kComplete);
  REQUIRE(nk.status == sdre::RunStatus::kComplete);
  CHECK(schur.solver.fallbacks == 0);
  CHECK(nk.solver.fallbacks == 0);

  // Backend-agnostic (issue target 1e-8 rad).
  double backend_gap = 0.0;
  for (std::size_t k = 0; k < schur.trajectory.samples.size(); ++k) {
    backend_gap = std::max(
        backend_gap,
        (schur.trajectory.samples[k].x - nk.trajectory.samples[k].x).head(2).cwiseAbs().maxCoeff());
  }
  CHECK(backend_gap < 1e-8);

  // The independent reference (target 1e-5 rad; RK4 with 50 substeps is accurate to ~1e-10).
  const auto model = sdre::test::run_sdre(
      "model --json " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml"));
  REQUIRE(model.exit_code == 0);
  const std::string model_path = dir.write("model.json", model.output);
  const std::string command = std::string(SDRE_SYSTEM_PYTHON) + " " +
                              sdre::test::source_path("tests/reference/sampled_data_loop.py") +
                              " " + model_path +
                              " --kind sdre --q 0.001 --r 10 --x0 0,-1.5707963267948966,0,0"
                              " --duration 1 --sample-time 0.001 > " +
                              dir.path("reference.csv");
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(dir.path("reference.csv"));
  std::stringstream text;
  text << in.rdbuf();
  const auto reference = read_csv_rows(text.str());
  REQUIRE(reference.size() == schur.trajectory.samples.size());
  double gap = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const auto& x = schur.trajectory.samples[k].x;
    CHECK(reference[k][0] == Approx(schur.trajectory.samples[k].t).margin(1e-12));
    gap = std::max({gap, std::abs(x[0] - reference[k][1]), std::abs(x[1] - reference[k][2])});
  }
  INFO("largest joint-angle gap to the reference: " << gap << " rad");
  CHECK(gap < 1e-5);
  // Not vacuous: the arm did move through the whole range.
  CHECK(std::abs(reference.back()[2]) < 1e-3);
}

TEST_CASE("the exact hold step of the bilinear plant agrees with CVODE", "[runner][reference]") {
  const sdre::test::TempDir dir;
  auto config = paper_on_bilinear_plant(dir);
  config.controllers.resize(1);
  config.scenario.duration = 0.3;
  const auto setup = sdre::make_experiment_setup(config);
  const auto cvode = sdre::run_controller(config, setup, config.controllers[0]);
  config.plant.exact_hold = true;
  const auto exact = sdre::run_controller(config, setup, config.controllers[0]);
  REQUIRE(cvode.status == sdre::RunStatus::kComplete);
  REQUIRE(exact.status == sdre::RunStatus::kComplete);
  CHECK(exact.integrator.steps == 0);  // CVODE was not used
  double gap = 0.0;
  for (std::size_t k = 0; k < cvode.trajectory.samples.size(); ++k) {
    gap = std::max(gap, (cvode.trajectory.samples[k].x - exact.trajectory.samples[k].x)
                            .head(2)
                            .cwiseAbs()
                            .maxCoeff());
  }
  INFO("largest joint-angle gap: " << gap << " rad");
  CHECK(gap < 1e-7);  // CVODE at rtol 1e-10 over 300 restarts
  CHECK(gap > 0.0);   // two different integrations
}

TEST_CASE("plant integrator 'exact' is for affine plants only", "[experiment-file][errors]") {
  const sdre::test::TempDir dir;
  const std::string text =
      "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
      "\nscenario: {q_initial_deg: [-45, 0], duration: 0.1}\nplant: {model: nonlinear, "
      "integrator: exact}\ncontrollers: [{name: A, kind: lqr, Q: 1, R: 1}]\n";
  CHECK_THROWS_WITH(
      sdre::load_experiment_file(dir.write("e.yaml", text)),
      Catch::Contains("plant.integrator") && Catch::Contains("only the bilinear and linear"));
}
