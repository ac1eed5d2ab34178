// The two programs (experiments/cli/program.hpp), each run in a fresh process: with
// SDRE_STATIC_PROGRAM, bin/sdre is static and hands the commands that need a plugin over to
// lib/sdre/sdre-full; the outcome, output and exit code are the full program's. Without it,
// bin/sdre is the full program and the same commands give the same results.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

const char* const kCare =
    R"({"A": [[0,1],[-2,-3]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]})";

std::string experiment(const sdre::test::TempDir& dir, const std::string& backend) {
  return dir.write("e.yaml",
                   "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
                       "\nscenario: {q_initial_deg: [-45, 0], duration: 0.002}\n"
                       "plant: {model: bilinear, integrator: exact}\ncontrollers:\n"
                       "  - {name: SDRE, kind: sdre, backend: " +
                       backend + ", Q: 0.001, R: 10}\n");
}

}  // namespace

TEST_CASE("programs: sdre run with the ipopt-lmi backend, handed over where bin/sdre is static",
          "[program]") {
  const sdre::test::TempDir dir;
  const auto result = sdre::test::run_sdre("run " + experiment(dir, "ipopt-lmi") + " --out " +
                                           dir.path("out") + " --no-report --quiet");
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const std::string summary = sdre::test::read_file(dir.path("out/summary.json"));
  CHECK_THAT(summary, Catch::Contains("\"backend\": \"ipopt-lmi\""));
  CHECK_THAT(summary, Catch::Contains("\"fallbacks\": 0"));
}

TEST_CASE("programs: a handed-over command keeps its error and exit code", "[program][errors]") {
  const sdre::test::TempDir dir;
  const auto result = sdre::test::run_sdre("care --backend ipopt-lmi " + dir.path("missing.json"));
  INFO(result.output);
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Catch::Contains(dir.path("missing.json") + ": cannot open"));
}

#if SDRE_STATIC_PROGRAM
TEST_CASE(
    "programs: the static sdre alone runs the direct backends, and says where it looked "
    "for sdre-full",
    "[program][errors]") {
  const sdre::test::TempDir dir;
  std::filesystem::create_directories(dir.path("bin"));
  const std::string lone = dir.path("bin/sdre");
  std::filesystem::copy_file(SDRE_CLI_PATH, lone);

  const auto run =
      sdre::test::run_program(lone, "run " + experiment(dir, "newton-kleinman") + " --out " +
                                        dir.path("out") + " --no-report --quiet");
  INFO(run.output);
  CHECK(run.exit_code == 0);

  const auto care =
      sdre::test::run_program(lone, "care --backend ipopt-lmi " + dir.write("p.json", kCare));
  INFO(care.output);
  CHECK(care.exit_code == 1);
  CHECK_THAT(care.output, Catch::Contains("the ipopt-lmi backend runs in the full program"));
  // Not found beside this copy; or, on a machine with sdre installed in the configured prefix,
  // found there and refused as another build's.
  CHECK_THAT(care.output, (Catch::Contains("was not found") &&
                           Catch::Contains(dir.path("lib/sdre/sdre-full"))) ||
                              Catch::Contains("is from another build"));
}

TEST_CASE("programs: sdre-full refuses a handover from another build", "[program][errors]") {
  const auto result = sdre::test::run_program(
      "SDRE_HANDED_OVER_BY='sdre 0.0.0 (git 000000000000)' " SDRE_FULL_PROGRAM_PATH, "--version");
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Catch::Contains("is from another build") &&
                                Catch::Contains("that is sdre 0.0.0 (git 000000000000)"));
}
#endif

TEST_CASE("programs: command-line errors exit 2, and an unknown command is named",
          "[program][errors]") {
  const auto unknown = sdre::test::run_sdre("frobnicate");
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.output, Catch::Contains("unknown command 'frobnicate'") &&
                                 Catch::Contains("model, run, certify, care, bench, tune"));
  const auto missing = sdre::test::run_sdre("run");  // CLI11's own code was 106
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("experiment is required"));
  CHECK(sdre::test::run_sdre("run --bogus x.yaml --out o").exit_code == 2);
  CHECK(sdre::test::run_sdre("--help").exit_code == 0);
  CHECK(sdre::test::run_sdre("--version").exit_code == 0);
}
