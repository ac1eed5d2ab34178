// `sdre run`: the executable end to end on a short run of the paper's experiment.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string short_experiment(const sdre::test::TempDir& dir, const std::string& duration = "0.05") {
  return dir.write("e.yaml",
                   "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
                       "\nscenario: {q_initial_deg: [-45, 0], duration: " + duration +
                       "}\nplant: {model: nonlinear}\ncontrollers:\n"
                       "  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n"
                       "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n");
}
// `sdre run EXPERIMENT --out DIR/o` for an experiment it must refuse: exit 2 and no o/ created
// (nothing is left behind for a bad input); returns what it printed.
std::string refused_run(const sdre::test::TempDir& dir, const std::string& experiment) {
  const auto result = sdre::test::run_sdre("run " + experiment + " --out " + dir.path("o"));
  CHECK(result.exit_code == 2);
  CHECK(!std::filesystem::exists(dir.path("o")));
  return result.output;
}
}  // namespace

TEST_CASE("sdre run writes trajectories and summary.json", "[cli][run]") {
  const sdre::test::TempDir dir;
  const std::string experiment = short_experiment(dir);
  const std::string out = dir.path("out");
  const auto result =
      sdre::test::run_sdre("run " + experiment + " --out " + out + " --no-report --quiet");
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto summary = nlohmann::json::parse(read(out + "/summary.json"));
  CHECK(summary["status"] == "complete");
  CHECK(summary["git_revision"].is_string());
  CHECK(summary["versions"].contains("sundials"));
  CHECK(summary["experiment"]["plant"]["model"] == "nonlinear");
  REQUIRE(summary["controllers"].size() == 2);
  for (const auto& c : summary["controllers"]) {
    for (const char* key :
         {"settling_time_s", "iae", "itae", "overshoot_deg", "peak_tension_N", "min_elongation_m",
          "max_elongation_m", "slack_samples", "out_of_range_samples"}) {
      CHECK(c["metrics"].contains(key));
    }
    for (const char* key : {"backend", "median_us", "p99_us", "max_residual", "fallbacks"}) {
      CHECK(c["solver"].contains(key));
    }
    const std::string csv = read(out + "/" + c["name"].get<std::string>() + "/trajectory.csv");
    CHECK_THAT(csv.substr(0, csv.find('\n')),
               Catch::StartsWith("t,dq_1,dq_2,dqdot_1,dqdot_2,u_1,") &&
                   Catch::Contains(",l_6,tension_1,") && Catch::Contains(",V,solve_us,fallback"));
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 51);  // header + samples 0..50
  }
  // An existing output directory is not overwritten without --force.
  const auto again =
      sdre::test::run_sdre("run " + experiment + " --out " + out + " --no-report --quiet");
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.output, Catch::Contains("pass --force"));
  CHECK(sdre::test::run_sdre("run " + experiment + " --out " + out + " --no-report --quiet --force")
            .exit_code == 0);
}

TEST_CASE("sdre run --force: an earlier run's controllers and report do not stay", "[cli][run]") {
  const sdre::test::TempDir dir;
  const std::string out = dir.path("out");
  REQUIRE(sdre::test::run_sdre("run " + short_experiment(dir, "0.01") + " --out " + out +
                               " --no-report --quiet")
              .exit_code == 0);
  REQUIRE(std::filesystem::exists(out + "/LQR/trajectory.csv"));
  dir.write("out/report.html", "<p>the report of the run with LQR</p>\n");
  dir.write("out/figures/joint_error_q1.png", "an earlier figure");
  dir.write("out/notes.txt", "the researcher's own file\n");
  dir.write("out/mine/data.csv", "a folder that is no controller's\n");
  // A trajectory.csv that no earlier summary.json lists (the Python loop's --out writes one).
  dir.write("out/python/trajectory.csv", "t,dq_1\n0,1\n");
  const std::string sdre_only = dir.write(
      "sdre-only.yaml", "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
                            "\nscenario: {q_initial_deg: [-45, 0], duration: 0.01}\n"
                            "plant: {model: nonlinear}\ncontrollers:\n"
                            "  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, "
                            "R: 10}\n");
  const auto again =
      sdre::test::run_sdre("run " + sdre_only + " --out " + out + " --no-report --quiet --force");
  INFO(again.output);
  REQUIRE(again.exit_code == 0);
  // What summary.json lists is what the folder holds: SDRE, and not the earlier LQR or its report.
  const auto summary = nlohmann::json::parse(read(out + "/summary.json"));
  REQUIRE(summary["controllers"].size() == 1);
  CHECK(std::filesystem::exists(out + "/SDRE/trajectory.csv"));
  CHECK_FALSE(std::filesystem::exists(out + "/LQR"));
  CHECK_FALSE(std::filesystem::exists(out + "/report.html"));
  CHECK_FALSE(std::filesystem::exists(out + "/figures"));
  // Files and folders no sdre run wrote stay.
  CHECK(read(out + "/notes.txt") == "the researcher's own file\n");
  CHECK(std::filesystem::exists(out + "/mine/data.csv"));
  CHECK(std::filesystem::exists(out + "/python/trajectory.csv"));
}

TEST_CASE("sdre run: the same inputs give the same results, timings aside", "[cli][run]") {
  const sdre::test::TempDir dir;
  const std::string experiment = short_experiment(dir, "0.03");
  for (const char* name : {"a", "b"}) {
    REQUIRE(sdre::test::run_sdre("run " + experiment + " --out " + dir.path(name) +
                                 " --no-report --quiet")
                .exit_code == 0);
  }
  // Trajectories are byte-identical except the solve-time column.
  auto without_timing = [](const std::string& csv) {
    std::stringstream in(csv), out;
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      std::string cell;
      while (std::getline(row, cell, ',')) cells.push_back(cell);
      cells.erase(cells.end() - 4);  // solve_us: the 4th column from the end
      for (const auto& c : cells) out << c << ',';
      out << '\n';
    }
    return out.str();
  };
  CHECK(without_timing(read(dir.path("a") + "/SDRE/trajectory.csv")) ==
        without_timing(read(dir.path("b") + "/SDRE/trajectory.csv")));
  auto summary = [&](const char* name) {
    auto j = nlohmann::json::parse(read(dir.path(name) + "/summary.json"));
    for (auto& c : j["controllers"]) {
      c.erase("timing");
      c["solver"].erase("median_us");
      c["solver"].erase("p99_us");
    }
    j["experiment"].erase("file");
    return j;
  };
  CHECK(summary("a") == summary("b"));
}

TEST_CASE("sdre run: bad experiments exit 2 with the key and line", "[cli][run][errors]") {
  const sdre::test::TempDir dir;
  const std::string bad =
      dir.write("bad.yaml",
                "arm: nowhere.yaml\nscenario: {q_initial_deg: [0, 0], duration: 1}\n"
                "controllers: [{name: A, kind: sdre, Q: 1, R: 1}]\n");
  CHECK_THAT(refused_run(dir, bad),
             Catch::Contains("bad.yaml:1:") && Catch::Contains("no such file"));
}

TEST_CASE(
    "sdre run: an operating point that cannot be formed names the arm file and leaves no --out",
    "[cli][run][errors]") {
  const sdre::test::TempDir dir;
  std::string arm = read(sdre::test::source_path("data/arms/nakayama2015-printed.yaml"));
  const std::string key = "  stiffness: 1.532e4";
  REQUIRE(arm.find(key) != std::string::npos);
  arm.replace(arm.find(key), key.size(), "  bias_tension: 40\n" + key);  // both: which one?
  const std::string arm_path = dir.write("arm.yaml", arm);
  const std::string experiment =
      dir.write("e.yaml",
                "arm: arm.yaml\nscenario: {q_initial_deg: [-45, 0], duration: 0.01}\n"
                "controllers: [{name: SDRE, kind: sdre, Q: 0.001, R: 10}]\n");
  CHECK_THAT(refused_run(dir, experiment),
             Catch::Contains(arm_path + ": operating point") &&
                 Catch::Contains("exactly one of 'bias_tension' and 'stiffness'"));
}

TEST_CASE("sdre run: an output directory that cannot be created exits 2 naming it",
          "[cli][run][errors]") {
  const sdre::test::TempDir dir;
  const std::string experiment = short_experiment(dir);
  // A regular file where a parent directory should be (a permission test would pass as root).
  const std::string blocker = dir.write("blocker", "not a directory\n");
  const auto result =
      sdre::test::run_sdre("run " + experiment + " --out " + blocker + "/out --no-report --quiet");
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output,
             Catch::Contains("--out " + blocker + "/out") && Catch::Contains("cannot be created"));
}

TEST_CASE("sdre run: SIGINT or SIGTERM leaves an interrupted summary with what was computed",
          "[cli][run][signals]") {
  for (const char* signal : {"INT", "TERM"}) {
    INFO("SIG" << signal);
    const sdre::test::TempDir dir;
    const std::string experiment = short_experiment(dir, "100");  // far longer than the test waits
    const std::string out = dir.path("out");
    // The shell's background job ignores SIGINT by POSIX; sdre installs its own handler anyway.
    const std::string script = std::string(SDRE_CLI_PATH) + " run " + experiment + " --out " + out +
                               " --no-report --quiet > " + dir.path("log") +
                               " 2>&1 & pid=$!; for i in $(seq 300); do [ -e " + out +
                               " ] && break; sleep 0.1; done; sleep 0.5; kill -" + signal +
                               " $pid; wait $pid; echo $? > " + dir.path("code");
    REQUIRE(std::system(("/bin/sh -c '" + script + "'").c_str()) == 0);
    const int code = std::stoi(read(dir.path("code")));
    INFO(read(dir.path("log")));
    CHECK(code != 0);
    const auto summary = nlohmann::json::parse(read(out + "/summary.json"));
    CHECK(summary["status"] == "interrupted");
    const std::string csv = read(out + "/SDRE/trajectory.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') > 2);  // the samples up to the stop are kept
  }
}
