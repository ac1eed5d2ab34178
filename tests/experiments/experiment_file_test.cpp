#include "experiments/experiment_file.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

std::string paper_experiment() {
  std::ifstream in(sdre::test::source_path("experiments/nakayama2015/paper.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's experiment with one substring replaced, loaded from a temporary directory with its
// arm path made absolute.
sdre::ExperimentConfig load_changed(const std::string& from, const std::string& to) {
  std::string text = paper_experiment();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  // Keep the arm path valid from the temporary directory.
  const std::string arm = "../../data/arms/nakayama2015-printed.yaml";
  const auto arm_at = text.find(arm);
  if (arm_at != std::string::npos) {
    text.replace(arm_at, arm.size(),
                 sdre::test::source_path("data/arms/nakayama2015-printed.yaml"));
  }
  const sdre::test::TempDir dir;
  return sdre::load_experiment_file(dir.write("experiment.yaml", text));
}

// The message of the error that load_changed(from, to) throws.
std::string load_error(const std::string& from, const std::string& to) {
  try {
    load_changed(from, to);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("experiment file: the paper's experiment", "[experiment-file]") {
  const auto config =
      sdre::load_experiment_file(sdre::test::source_path("experiments/nakayama2015/paper.yaml"));
  CHECK(config.arm.name == "nakayama2015-printed");
  CHECK(config.scenario.q_initial[1] == 0.0);
  CHECK(config.scenario.q_target[1] == Approx(M_PI / 2));
  CHECK(config.scenario.sample_time == 1e-3);
  CHECK(config.plant.model == sdre::PlantModel::kNonlinear);
  REQUIRE(config.controllers.size() == 2);
  CHECK(config.controllers[0].kind == sdre::ControllerKind::kSdre);
  CHECK(config.controllers[0].Q.isApprox(0.001 * Eigen::MatrixXd::Identity(4, 4)));
  CHECK(config.controllers[1].R.isApprox(10 * Eigen::MatrixXd::Identity(6, 6)));
  CHECK(config.resolved["controllers"][1]["backend"] == "schur");
  CHECK(config.resolved["scenario"]["q_initial_deg"][0].get<double>() == Approx(-45));
  CHECK(config.controllers[0].warm_start == sdre::WarmStartName::kExtrapolated);
  CHECK(config.resolved["controllers"][0]["warm_start"] == "extrapolated");
  CHECK(config.controllers[0].extrapolation_degree == 3);
  CHECK(config.resolved["controllers"][0]["extrapolation_degree"] == 3);
}

TEST_CASE("experiment file: the warm start's extrapolation degree", "[experiment-file]") {
  for (const int degree : {1, 2, 3}) {
    const auto config =
        load_changed("R: 10}", "R: 10, extrapolation_degree: " + std::to_string(degree) + "}");
    CHECK(config.controllers[0].extrapolation_degree == degree);
    CHECK(config.resolved["controllers"][0]["extrapolation_degree"] == degree);
  }
  for (const std::string bad : {"0", "4", "2.5", "cubic"}) {
    INFO(bad);
    CHECK_THAT(
        load_error("Q: 0.001, R: 10}", "Q: 0.001, R: 10, extrapolation_degree: " + bad + "}"),
        Catch::Contains("controllers[0].extrapolation_degree") &&
            Catch::Contains(bad == "cubic" ? "a finite number" : "a whole number in [1, 3]"));
  }
}

TEST_CASE("experiment file: warm_start by name, and the booleans of older files",
          "[experiment-file]") {
  const auto warm_start_of = [](const std::string& value) {
    const auto config = load_changed("R: 10}", "R: 10, warm_start: " + value + "}");
    CHECK(config.resolved["controllers"][0]["warm_start"] ==
          to_string(config.controllers[0].warm_start));
    return config.controllers[0].warm_start;
  };
  CHECK(warm_start_of("extrapolated") == sdre::WarmStartName::kExtrapolated);
  CHECK(warm_start_of("previous") == sdre::WarmStartName::kPrevious);
  CHECK(warm_start_of("none") == sdre::WarmStartName::kNone);
  CHECK(warm_start_of("true") == sdre::WarmStartName::kExtrapolated);
  CHECK(warm_start_of("false") == sdre::WarmStartName::kNone);
  CHECK_THAT(load_error("Q: 0.001, R: 10}", "Q: 0.001, R: 10, warm_start: yesterday}"),
             Catch::Contains("controllers[0].warm_start") &&
                 Catch::Contains("'extrapolated', 'previous', 'none'"));
}

TEST_CASE("experiment file: bad input names the key and the line", "[experiment-file][errors]") {
  CHECK_THAT(load_error("duration: 1.0", "duration: .nan"),
             Catch::Contains("key 'scenario.duration'") &&
                 Catch::Contains("expected a finite number, got '.nan'"));
  CHECK_THAT(load_error("duration: 1.0", "duration: .inf"),
             Catch::Contains("expected a finite number, got '.inf'"));
  CHECK_THAT(load_error("duration: 1.0", "duraton: 1.0"),
             Catch::Contains("experiment.yaml:6:") && Catch::Contains("key 'scenario.duraton'"));
  CHECK_THAT(load_error("duration: 1.0", "duration: -1"),
             Catch::Contains("scenario.duration") && Catch::Contains("positive"));
  CHECK_THAT(load_error("sample_time: 0.001", "sample_time: 0"), Catch::Contains("positive"));
  CHECK_THAT(load_error("sample_time: 0.001", "sample_time: 2"),
             Catch::Contains("no longer than the duration"));
  CHECK_THAT(
      load_error("model: nonlinear", "model: quadratic"),
      Catch::Contains("plant.model") && Catch::Contains("'nonlinear', 'bilinear', 'linear'"));
  CHECK_THAT(load_error("kind: lqr", "kind: pid"), Catch::Contains("controllers[1].kind"));
  CHECK_THAT(load_error("Q: 0.001, R: 10}\n  - {name: LQR", "Q: 0.001, R: -1}\n  - {name: LQR"),
             Catch::Contains("controllers[0].R") && Catch::Contains("positive definite"));
  CHECK_THAT(load_error("Q: 0.001, R: 10}\n  - {name: LQR", "Q: [1, 2, 3], R: 10}\n  - {name: LQR"),
             Catch::Contains("controllers[0].Q") && Catch::Contains("4 numbers"));
  CHECK_THAT(load_error("name: LQR", "name: SDRE"),
             Catch::Contains("not used by another controller"));
  CHECK_THAT(load_error("q_initial_deg: [-45, 0]", "q_initial_deg: [-45]"),
             Catch::Contains("scenario.q_initial_deg") && Catch::Contains("2 numbers"));
  CHECK_THAT(load_error("arm: ../../data/arms/nakayama2015-printed.yaml", "arm: missing.yaml"),
             Catch::Contains("key 'arm'") && Catch::Contains("no such file"));
  CHECK_THAT(load_error("controllers:", "controlers:"), Catch::Contains("one of the keys"));
  // A float-to-integer conversion out of range was undefined behaviour (UBSan, issue 7).
  CHECK_THAT(load_error("rtol: 1.0e-8", "rtol: 1.0e-8, max_steps: 1e300"),
             Catch::Contains("plant.max_steps") && Catch::Contains("a whole number in [1, "));
  CHECK_THAT(load_error("rtol: 1.0e-8", "rtol: 1.0e-8, max_steps: 2.5"),
             Catch::Contains("plant.max_steps"));
}

TEST_CASE("experiment file: what the run would misread or trip over later is an error now",
          "[experiment-file][errors]") {
  // Each once passed the loader (review): a name that is a file of the output folder (the run
  // then failed writing summary.json, leaving half its output), one too long for a folder, a
  // misspelt backend (found after the first controller had run), and a duration the loop
  // rounded to whole samples while summary.json kept the one asked for.
  CHECK_THAT(load_error("name: LQR", "name: summary.json"),
             Catch::Contains("controllers[1].name") && Catch::Contains("a file of the output"));
  CHECK_THAT(load_error("name: LQR", "name: figures"), Catch::Contains("controllers[1].name"));
  CHECK_THAT(load_error("name: LQR", "name: " + std::string(300, 'L')),
             Catch::Contains("at most 128 characters"));
  CHECK_THAT(load_error("backend: schur", "backend: shcur"),
             Catch::Contains("experiment.yaml:") && Catch::Contains("controllers[1].backend") &&
                 Catch::Contains("'schur', 'newton-kleinman', 'ipopt-lmi'"));
  CHECK_THAT(load_error("duration: 1.0", "duration: 1.0005"),
             Catch::Contains("scenario.duration") && Catch::Contains("whole number of sample"));
  CHECK_NOTHROW(load_changed("duration: 1.0", "duration: 0.05"));  // 50.000000000000007 samples
  // Without sample_time, a duration below the default's: the message names the duration.
  CHECK_THAT(load_error("duration: 1.0, sample_time: 0.001", "duration: 0.0005"),
             Catch::Contains("scenario.duration") && Catch::Contains("the default") &&
                 !Catch::Contains("missing required key"));
  // A start on the target: the settling band (2 % of no error) is empty, and a run that stayed
  // within 4e-16 rad of the target reported that it never settles.
  CHECK_THAT(load_error("q_initial_deg: [-45, 0]", "q_initial_deg: [-45, 90]"),
             Catch::Contains("scenario.q_initial_deg") && Catch::Contains("off the target") &&
                 Catch::Contains("settling band"));
  CHECK_NOTHROW(load_changed("q_initial_deg: [-45, 0]", "q_initial_deg: [-45, 89.999]"));
  CHECK_NOTHROW(load_changed("q_initial_deg: [-45, 0]",  // a velocity kick from the target
                             "q_initial_deg: [-45, 90], qdot_initial_deg_s: [0, 100]"));
}

TEST_CASE("experiment file: the certificate section", "[experiment-file][certificate]") {
  const std::string base =
      "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
      "\nscenario: {q_initial_deg: [-45, 0], duration: 0.1}\ncontrollers:\n"
      "  - {name: S, kind: sdre, Q: 0.001, R: 10}\n";
  const sdre::test::TempDir dir;
  auto load = [&](const std::string& certificate) {
    return sdre::load_experiment_file(dir.write("c.yaml", base + certificate));
  };
  auto error = [&](const std::string& certificate) -> std::string {
    try {
      load(certificate);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  const auto config = load(
      "certificate:\n  region: {dq_2_deg: [-90, 45], dqdot_2_deg_s: [-3000, 3000]}\n  grid: [181, "
      "121]\n");
  REQUIRE(config.certificate.present);
  REQUIRE(config.certificate.axes.size() == 2);
  CHECK(config.certificate.axes[0].index == 1);
  CHECK(config.certificate.axes[1].index == 3);
  CHECK(config.certificate.axes[1].to_si == Approx(M_PI / 180));
  CHECK(config.certificate.grid == std::vector<int>{181, 121});
  CHECK(config.certificate.controller == "S");
  CHECK(config.certificate.multistart == 8);
  CHECK(load("certificate:\n  region: {dq_1: [-0.1, 0.1]}\n").certificate.grid ==
        std::vector<int>{101});

  CHECK_THAT(error("certificate:\n  region: {dq_2_deg: [10, -10]}\n"),
             Catch::Contains("lower < upper"));
  CHECK_THAT(error("certificate:\n  region: {dq_2_deg: [0, 0]}\n"),
             Catch::Contains("non-empty interval"));
  CHECK_THAT(error("certificate:\n  region: {dq_3_deg: [-1, 1]}\n"),
             Catch::Contains("unknown state 'dq_3_deg'") && Catch::Contains("j in 1..2"));
  CHECK_THAT(error("certificate:\n  region: {theta_1: [-1, 1]}\n"),
             Catch::Contains("unknown state 'theta_1'"));
  // Shorter than "dq_": was std::out_of_range from substr (fuzzing, issue 7).
  for (const char* key : {"dq", "d", "dqdot"}) {
    CHECK_THAT(error(std::string("certificate:\n  region: {") + key + ": [-1, 1]}\n"),
               Catch::Contains("unknown state '" + std::string(key) + "'"));
  }
  CHECK_THAT(error("certificate:\n  region: {dq_1_deg_s: [-1, 1]}\n"),
             Catch::Contains("unknown state"));
  CHECK_THAT(error("certificate:\n  region: {}\n"), Catch::Contains("a mapping of state names"));
  CHECK_THAT(error("certificate:\n  region: {dq_1: [-1, 1]}\n  grid: [10, 10]\n"),
             Catch::Contains("one point count per state"));
  CHECK_THAT(error("certificate:\n  region: {dq_1: [-1, 1], dq_1_deg: [-1, 1]}\n"),
             Catch::Contains("not already in the box"));
  CHECK_THAT(error("certificate:\n  region: {dq_1: [-1, 1]}\n  controller: LQR\n"),
             Catch::Contains("SDRE controller"));
  CHECK_THAT(error("certificate:\n  regoin: {dq_1: [-1, 1]}\n"),
             Catch::Contains("one of the keys"));
}
