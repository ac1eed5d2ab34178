// The sampled-data loop against an independent implementation: SciPy's CARE solver and a
// fine-step Runge–Kutta integration (tests/reference/sampled_data_loop.py), on the bilinear plant
// of the paper's section 5 (Δq2(0) = −90°, 1 ms samples, 1 s). And the trajectory must not depend
// on the Riccati backend. And the Python loop of the speed comparison
// (benchmarks/python_sdre_loop.py --out) does the job of `sdre run`: the same trajectory.csv and
// summary.json, worked out independently.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/experiment_runner.hpp"
#include "solvers/riccati_solver.hpp"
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

// A CSV file as its header and its columns by name.
struct CsvColumns {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
};

CsvColumns read_csv_columns(const std::string& text) {
  CsvColumns csv;
  std::istringstream in(text);
  std::string line, cell;
  std::getline(in, line);
  for (std::istringstream header(line); std::getline(header, cell, ',');) csv.names.push_back(cell);
  for (const auto& row : read_csv_rows(text)) {
    REQUIRE(row.size() == csv.names.size());
    for (std::size_t i = 0; i < row.size(); ++i) csv.columns[csv.names[i]].push_back(row[i]);
  }
  return csv;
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
  const auto reference = read_csv_rows(sdre::test::read_file(dir.path("reference.csv")));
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

TEST_CASE("the Python loop of the speed comparison writes what sdre run writes",
          "[runner][reference][cli]") {
  // Issue 4's speed target compares `sdre run` end to end with the same loop in Python; with
  // --out that loop also records and writes sdre's outputs. Both use the exact zero-order-hold
  // step, so they follow one trajectory to roundoff, and every column and metric must agree:
  // the elongations (eq. 18), the NST tensions with slack and the end-slope beyond the fit, V,
  // the settling time, IAE, ITAE, overshoot and the counts, each implemented twice.
  const sdre::test::TempDir dir;
  const std::string arm = sdre::test::source_path("data/arms/nakayama2015-printed.yaml");
  const std::string experiment = dir.write(
      "e.yaml", "arm: " + arm +
                    "\nscenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 0], duration: 1.0,"
                    " sample_time: 0.001}\nplant: {model: bilinear, integrator: exact}\n"
                    "controllers:\n"
                    "  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n");
  REQUIRE(sdre::test::run_sdre("run " + experiment + " --out " + dir.path("sdre") +
                               " --no-report --quiet")
              .exit_code == 0);
  const auto model = sdre::test::run_sdre("model --json " + arm);
  REQUIRE(model.exit_code == 0);
  const std::string command = std::string(SDRE_SYSTEM_PYTHON) + " " +
                              sdre::test::source_path("benchmarks/python_sdre_loop.py") + " " +
                              dir.write("model.json", model.output) + " --integrator exact --out " +
                              dir.path("python") + " > " + dir.path("python.log");
  REQUIRE(std::system(command.c_str()) == 0);

  const CsvColumns ours =
      read_csv_columns(sdre::test::read_file(dir.path("sdre/SDRE/trajectory.csv")));
  const CsvColumns theirs =
      read_csv_columns(sdre::test::read_file(dir.path("python/trajectory.csv")));
  // sdre's columns in sdre's order; SciPy's direct solver has no `iterations`.
  std::vector<std::string> expected_names = ours.names;
  std::erase(expected_names, "iterations");
  CHECK(theirs.names == expected_names);
  REQUIRE(theirs.columns.at("t").size() == 1001);
  REQUIRE(ours.columns.at("t").size() == 1001);
  for (const std::string& name : theirs.names) {
    if (name == "solve_us" || name == "residual") continue;  // timings; two solvers' roundoff
    const auto& a = ours.columns.at(name);
    const auto& b = theirs.columns.at(name);
    double scale = 0.0, gap = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      scale = std::max(scale, std::abs(a[k]));
      gap = std::max(gap, std::abs(a[k] - b[k]));
    }
    INFO(name << ": largest gap " << gap << " against a largest value of " << scale);
    CHECK(gap <= 1e-10 * std::max(scale, 1e-300));
  }
  // The same normalised residual, reckoned by each program: every sample's X of sdre meets the
  // Newton-Kleinman backend's tolerance (1e-13; 1.8e-14 measured), SciPy's unrefined X does not
  // (3.7e-12 measured) but stays at the level of its own solver's rounding.
  const auto largest = [](const CsvColumns& csv) {
    const auto& r = csv.columns.at("residual");
    return *std::max_element(r.begin(), r.end());
  };
  CHECK(largest(ours) < sdre::RiccatiSettings{}.residual_tolerance);
  CHECK(largest(theirs) < 1e-10);

  const auto summary = nlohmann::json::parse(sdre::test::read_file(dir.path("sdre/summary.json")));
  const auto reference =
      nlohmann::json::parse(sdre::test::read_file(dir.path("python/summary.json")));
  const auto& a = summary["controllers"][0]["metrics"];
  const auto& b = reference["controllers"][0]["metrics"];
  for (const char* key : {"settling_time_s", "iae", "itae", "overshoot_deg", "peak_tension_N",
                          "min_elongation_m", "max_elongation_m"}) {
    INFO(key << ": sdre " << a[key] << ", Python " << b[key]);
    CHECK(a[key].get<double>() == Approx(b[key].get<double>()).epsilon(1e-10));
  }
  for (const char* key : {"slack_samples", "out_of_range_samples"}) {
    INFO(key);
    CHECK(a[key] == b[key]);
  }
  // Not vacuous: the run goes slack, leaves the NST's fitted range and settles.
  CHECK(b["slack_samples"].get<int>() > 0);
  CHECK(b["out_of_range_samples"].get<int>() > 0);
  CHECK(b["settling_time_s"].get<double>() > 0.1);
}
