#include "experiments/tuning_study.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/controller.hpp"
#include "experiments/experiment_runner.hpp"
#include "experiments/tuning_outputs.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

// The paper's arm returning from 30° off on joint 2, short enough for tests.
std::string experiment_text(const std::string& plant = "bilinear",
                            const std::string& duration = "0.15") {
  return "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
         "\nscenario: {q_target_deg: [-45, 90], q_initial_deg: [-45, 60], duration: " + duration +
         ", sample_time: 0.001}\nplant: {model: " + plant +
         ", rtol: 1.0e-8, atol: 1.0e-10}\ncontrollers:\n"
         "  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n";
}

std::string study_text(const std::string& extra = "",
                       const std::string& stages =
                           "  - {algorithm: GN_CRS2_LM, max_evaluations: 8, starts: 2, seed: 3}\n"
                           "  - {algorithm: LN_COBYLA, max_evaluations: 5, starts: 2}\n") {
  return "experiment: e.yaml\n"
         "initial_states: [{q_initial_deg: [-30, 80]}]\n"
         "weights: {Q: per-joint, R: shared, Q_log10: [-5, -1]}\n"
         "constraints: {from_time_s: 0.02, peak_tension_N: 200, elongation_in_fit: true}\n" +
         extra + "stages:\n" + stages;
}

// One shared Q weight (one decision variable) with one constraint, for single evaluations.
std::string shared_q_study(const std::string& constraint) {
  return "experiment: e.yaml\nweights: {Q: shared, Q_log10: [-5, 3]}\nconstraints: {" + constraint +
         "}\nstages: [{algorithm: LN_SBPLX, max_evaluations: 3}]\n";
}

struct Files {
  sdre::test::TempDir dir;
  std::string study;
  explicit Files(const std::string& study_yaml = study_text(),
                 const std::string& experiment = experiment_text()) {
    dir.write("e.yaml", experiment);
    study = dir.write("s.yaml", study_yaml);
  }
};

// A trajectory.csv with its solve_us column removed.
std::string without_timing(const std::string& path) {
  std::ifstream in(path);
  std::string line, out;
  int skip = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (skip < 0) {
      skip = static_cast<int>(std::find(cells.begin(), cells.end(), "solve_us") - cells.begin());
    }
    for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
      if (i != skip) out += cells[static_cast<std::size_t>(i)] + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("tuning: the study file is read strictly, with file and line in every error",
          "[tuning]") {
  const Files ok;
  const auto study = sdre::load_tuning_study(ok.study);
  CHECK(study.initial_states.size() == 2);
  CHECK(sdre::decision_size(study) == 2);  // one Q per joint, R shared and fixed
  CHECK(study.constraints.size() == 3);
  CHECK(study.resolved["stages"][1]["constraints"] == "nlopt");
  CHECK(study.resolved["stages"][0]["constraints"] == "penalty");

  const Files typo(study_text("objectiv: {itae_weight: 1}\n"));
  CHECK_THROWS_WITH(sdre::load_tuning_study(typo.study),
                    Catch::Contains("s.yaml:5") && Catch::Contains("objectiv"));
  const Files unseeded(study_text("", "  - {algorithm: GN_ISRES, max_evaluations: 5}\n"));
  CHECK_THROWS_WITH(sdre::load_tuning_study(unseeded.study), Catch::Contains("seed"));
  const Files unknown(study_text("", "  - {algorithm: GN_FOO, max_evaluations: 5}\n"));
  CHECK_THROWS_WITH(sdre::load_tuning_study(unknown.study),
                    Catch::Contains("s.yaml:6") && Catch::Contains("GN_DIRECT_L"));
  const Files repeated(
      study_text("", "  - {algorithm: GN_DIRECT_L, max_evaluations: 5, starts: 2}\n"));
  CHECK_THROWS_WITH(sdre::load_tuning_study(repeated.study), Catch::Contains("deterministic"));
  const Files bounds(
      "experiment: e.yaml\nweights: {Q: per-state, R: per-input, Q_log10: [1, 0]}\n"
      "stages: [{algorithm: LN_SBPLX, max_evaluations: 3}]\n");
  CHECK_THROWS_WITH(sdre::load_tuning_study(bounds.study), Catch::Contains("lower < upper"));
}

TEST_CASE("tuning: the fixed R scale removes a direction that does not change the gain",
          "[tuning]") {
  const Files f(
      "experiment: e.yaml\nweights: {Q: per-state, R: per-input, Q_log10: [-5, 0], "
      "R_log10: [-1, 3]}\nstages: [{algorithm: LN_SBPLX, max_evaluations: 3}]\n");
  const auto study = sdre::load_tuning_study(f.study);
  REQUIRE(sdre::decision_size(study) == 4 + 6 - 1);
  CHECK(sdre::baseline_point(study).isApprox(
      (Eigen::VectorXd(9) << -3, -3, -3, -3, 1, 1, 1, 1, 1).finished()));
  Eigen::VectorXd x(9);
  x << -2.5, -1.0, -3.0, -4.0, 0.5, 1.5, 2.0, 1.2, 0.8;
  const auto c = sdre::controller_at(study, x);
  CHECK(c.R(0, 0) == 10.0);  // the anchor
  CHECK(c.Q(1, 1) == Approx(0.1));
  CHECK(c.R(2, 2) == Approx(std::pow(10.0, 1.5)));
  // (cQ, cR) gives the same gain as (Q, R): the direction the anchor removes.
  const auto setup = sdre::make_experiment_setup(study.experiment);
  const sdre::LqrController a(setup.model, c.Q, c.R, "schur");
  const sdre::LqrController b(setup.model, 37.0 * c.Q, 37.0 * c.R, "schur");
  CHECK((a.K() - b.K()).norm() < 1e-9 * a.K().norm());
}

TEST_CASE("tuning: the refined settling time lies in the sample interval of the grid one",
          "[tuning]") {
  sdre::Trajectory t;
  t.joints = 1;
  for (int k = 0; k <= 10; ++k) {
    sdre::TrajectorySample s;
    s.t = 0.1 * k;
    s.x = Eigen::Vector2d(std::exp(-0.6 * k), 0.0);  // band 0.02 crossed between k = 6 and 7
    t.samples.push_back(s);
  }
  const double refined = sdre::smooth_settling_time(t, 0.02, 1.0);
  const double m6 = std::exp(-3.6), m7 = std::exp(-4.2);
  CHECK(refined == Approx(0.6 + 0.1 * (m6 - 0.02) / (m6 - m7)));
  CHECK(refined > 0.6);
  CHECK(refined <= 0.7);
  // Not settled by the end: beyond the duration, growing with the final error.
  CHECK(sdre::smooth_settling_time(t, 0.001, 1.0) == Approx(std::exp(-6.0) / 0.001));
}

TEST_CASE("tuning: runs on threads sharing one setup repeat the serial runs bit for bit",
          "[tuning]") {
  // The thread-safety run_controller claims: a const ExperimentSetup shared by threads, each
  // run with its own controller, Riccati workspace, CVODE memory and SUNDIALS context.
  const Files f(study_text(), experiment_text("nonlinear", "0.08"));
  const auto study = sdre::load_tuning_study(f.study);
  const auto setup = sdre::make_experiment_setup(study.experiment);
  const sdre::ControllerConfig c = sdre::controller_at(study, Eigen::Vector2d(-2.0, -2.5));
  const auto serial = sdre::run_controller(study.experiment, setup, c);
  REQUIRE(serial.status == sdre::RunStatus::kComplete);
  std::vector<sdre::ControllerRun> parallel(4);
  std::vector<std::thread> threads;
  threads.reserve(parallel.size());
  for (auto& r : parallel) {
    threads.emplace_back([&] { r = sdre::run_controller(study.experiment, setup, c); });
  }
  for (auto& t : threads) t.join();
  for (const auto& r : parallel) {
    REQUIRE(r.trajectory.samples.size() == serial.trajectory.samples.size());
    bool same = true;
    for (std::size_t k = 0; k < r.trajectory.samples.size(); ++k) {
      same = same && r.trajectory.samples[k].x == serial.trajectory.samples[k].x &&
             r.trajectory.samples[k].u == serial.trajectory.samples[k].u;
    }
    CHECK(same);
  }
  // And the evaluator's state-parallel evaluation equals its serial one.
  const sdre::TuningEvaluator evaluator(study);
  const auto one = evaluator.evaluate(Eigen::Vector2d(-2.0, -2.5), 1);
  const auto two = evaluator.evaluate(Eigen::Vector2d(-2.0, -2.5), 2);
  CHECK(one.objective == two.objective);
  CHECK(one.states[1].itae == two.states[1].itae);
  CHECK(one.states[0].itae == serial.metrics.itae);
}

TEST_CASE("tuning: a failed evaluation is recorded with its reason and scored infeasible",
          "[tuning]") {
  const Files f(shared_q_study("peak_tension_N: 200"), experiment_text("nonlinear", "0.1"));
  const auto study = sdre::load_tuning_study(f.study);
  const sdre::TuningEvaluator evaluator(study);
  const auto e = evaluator.evaluate(Eigen::VectorXd::Constant(1, 3.0), 1);  // Q/R = 100
  CHECK(e.failed);
  CHECK_FALSE(e.feasible);
  CHECK_FALSE(e.reason.empty());
  CHECK(e.objective == 10.0 * 0.1);
  CHECK(e.constraints[0].g == 10.0);
}

TEST_CASE("tuning: a baseline that is not a point of the grouped weights is an error",
          "[tuning][errors]") {
  // Q = [0.01, 0.01, 1e-4, 1e-4] with per-joint groups (dq_j with dqdot_j): the study would start
  // from the log-mean of each group, another controller than the baseline it reports against.
  std::string experiment = experiment_text();
  const std::string q = "Q: 0.001, R: 10}";
  experiment.replace(experiment.find(q), q.size(), "Q: [0.01, 0.01, 1.0e-4, 1.0e-4], R: 10}");
  const Files f(study_text(), experiment);
  CHECK_THROWS_WITH(sdre::load_tuning_study(f.study),
                    Catch::Contains("s.yaml:3") &&
                        Catch::Contains("different Q weights within one group") &&
                        Catch::Contains("Q_1 = 0.01, Q_3 = 0.0001"));
  const Files per_state(study_text().replace(study_text().find("per-joint"), 9, "per-state"),
                        experiment);
  CHECK_NOTHROW(sdre::load_tuning_study(per_state.study));
}

TEST_CASE("tuning: a failed evaluation ranks below every one that did not fail", "[tuning]") {
  // The review's case: a valid run that never settles and exceeds a limit 40 times its scale
  // (J 6.66 against 10 durations, g 40 against 10) was ranked below a diverged one, which could
  // then be reported as the least violating point and start a COBYLA stage.
  const Files f(shared_q_study("peak_tension_N: 1"), experiment_text("bilinear", "0.02"));
  const auto study = sdre::load_tuning_study(f.study);
  const sdre::TuningEvaluator evaluator(study);
  const auto valid = evaluator.evaluate(Eigen::VectorXd::Constant(1, -5.0), 1);  // Q/R = 1e-6
  REQUIRE_FALSE(valid.failed);
  REQUIRE_FALSE(valid.settling_time_s.has_value());  // 20 ms: far from settled
  CHECK(valid.objective > 10.0 * 0.02);              // to an optimiser, worse than a failure
  sdre::TuningEvaluation failed = valid;
  failed.failed = true;
  failed.objective = 10.0 * 0.02;
  for (auto& c : failed.constraints) c.g = 10.0;
  REQUIRE(valid.constraints[0].g > 10.0);  // 1 N: exceeded far beyond the failure's g
  sdre::TuningEvaluation worse = valid;    // valid, and further off still
  for (auto& c : worse.constraints) c.g += 30.0;
  CHECK(sdre::better_evaluation(worse, 1, failed, 0));
  CHECK_FALSE(sdre::better_evaluation(failed, 0, worse, 1));
  CHECK(sdre::less_violating(worse, failed));
  CHECK_FALSE(sdre::less_violating(failed, worse));
  CHECK(sdre::less_violating(valid, worse));
}

TEST_CASE("tuning: the same study and seed give the same history on 1 and 2 threads", "[tuning]") {
  const Files f;
  const auto study = sdre::load_tuning_study(f.study);
  sdre::TuningOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = sdre::run_tuning_study(study, one);
  const auto b = sdre::run_tuning_study(study, two);
  REQUIRE(a.status == "complete");
  REQUIRE(a.history.size() == b.history.size());
  CHECK(a.history.size() == 1 + 2 * 8 + 2 * 5);
  bool same = true;
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    same = same && a.history[i].x == b.history[i].x &&
           a.history[i].objective == b.history[i].objective &&
           a.history[i].stage == b.history[i].stage;
  }
  CHECK(same);
  CHECK(a.best == b.best);
  REQUIRE(a.best);
  // The best is at least as good as every feasible point, and no worse than the baseline.
  const auto& best = a.history[*a.best];
  CHECK(best.feasible);
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    CHECK_FALSE(sdre::better_evaluation(a.history[i], i, best, *a.best));
  }
}

TEST_CASE("tuning: a stop request before the start leaves an interrupted, empty study",
          "[tuning]") {
  const Files f;
  const auto study = sdre::load_tuning_study(f.study);
  std::atomic<bool> stop{true};
  sdre::TuningOptions options;
  options.stop = &stop;
  const auto r = sdre::run_tuning_study(study, options);
  CHECK(r.status == "interrupted");
  CHECK(r.history.empty());
  const auto out = sdre::write_tuning_outputs(f.dir.path("out"), study, r, false);
  CHECK(out.tuning["status"] == "interrupted");
  CHECK(std::filesystem::exists(f.dir.path("out/tuning.json")));
}

TEST_CASE("tuning: best.yaml run by the experiment loader reproduces the study exactly",
          "[tuning]") {
  const Files f(study_text("", "  - {algorithm: LN_SBPLX, max_evaluations: 6}\n"));
  const auto study = sdre::load_tuning_study(f.study);
  const auto r = sdre::run_tuning_study(study);
  const std::string out = f.dir.path("out");
  std::filesystem::create_directories(out);
  const auto outputs = sdre::write_tuning_outputs(out, study, r, false);
  const auto& j = outputs.tuning;
  CHECK(j["verification"]["reproduces_study"] == true);
  for (const char* key : {"baseline", "best"}) {
    CHECK(j[key]["Q"].size() == 4);
    CHECK(j[key]["R"].size() == 6);
    CHECK(j[key].contains("settling_time_s"));
  }
  CHECK(j["evaluations"] == r.history.size());
  CHECK(j["history"].size() == r.history.size());
  CHECK(j["best"]["constraints"]["peak_tension_N"]["limit"] == 200.0);
  // The file itself, read back: the experiment loader sees the study's exact weights.
  const auto config = sdre::load_experiment_file(out + "/best.yaml");
  const std::size_t best = r.best.value_or(r.least_violating);
  CHECK(config.controllers[0].Q.diagonal() == r.history[best].q);
  CHECK(config.controllers[1].Q == study.baseline.Q);
  CHECK(config.scenario.q_initial == study.initial_states[0].q);
  CHECK(std::filesystem::exists(out + "/best/summary.json"));
}

TEST_CASE("tuning: `sdre tune` writes tuning.json, best.yaml, best/ and tuning.html", "[tuning]") {
  const Files f(study_text("",
                           "  - {algorithm: GN_DIRECT_L, max_evaluations: 6}\n"
                           "  - {algorithm: LN_BOBYQA, max_evaluations: 4}\n"));
  const std::string out = f.dir.path("out");
  const auto r = sdre::test::run_sdre("tune " + f.study + " --out " + out + " --threads 2");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("reproduces the study: yes"));
  for (const char* file :
       {"tuning.json", "best.yaml", "best/summary.json", "best/report.html", "tuning.html",
        "figures/convergence.png", "figures/tradeoff.png", "figures/response.png"}) {
    CHECK(std::filesystem::exists(out + "/" + file));
  }
  // An existing directory is refused without --force (exit code 2, input error).
  const auto again = sdre::test::run_sdre("tune " + f.study + " --out " + out);
  CHECK(again.exit_code == 2);
  // And `sdre run` on best.yaml reproduces the verification run's numbers exactly.
  const auto rerun =
      sdre::test::run_sdre("run " + out + "/best.yaml --out " + out + "/rerun --no-report --quiet");
  REQUIRE(rerun.exit_code == 0);
  // (every column but solve_us, the one timing).
  const std::string ta = without_timing(out + "/best/tuned/trajectory.csv");
  CHECK(ta.size() > 1000);
  CHECK(ta == without_timing(out + "/rerun/tuned/trajectory.csv"));
}
