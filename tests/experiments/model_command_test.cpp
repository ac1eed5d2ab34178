// `sdre model`: the executable end to end.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

TEST_CASE("sdre model --json prints the operating point and the matrices", "[cli][model]") {
  const auto result = sdre::test::run_sdre(
      "model --json " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml"));
  REQUIRE(result.exit_code == 0);
  const auto j = nlohmann::json::parse(result.output);
  CHECK(j["operating_point"]["q"].size() == 2);
  CHECK(j["operating_point"]["theta"].size() == 6);
  CHECK(j["operating_point"]["stiffness"][0].get<double>() == Approx(1.532e4));
  CHECK(j["A"].size() == 4);
  CHECK(j["A"][2][0].get<double>() == Approx(-10190).epsilon(5e-3));
  CHECK(j["E"][3][4].get<double>() == Approx(2347).epsilon(5e-3));
  REQUIRE(j["F"].size() == 4);
  CHECK(j["F"][1][3][2].get<double>() == Approx(2031).epsilon(5e-3));  // F[i] multiplies x_i
}

TEST_CASE("sdre model: errors exit non-zero with the message", "[cli][model][errors]") {
  const auto missing = sdre::test::run_sdre("model /nonexistent.yaml");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("no such file"));
  const auto version = sdre::test::run_sdre("--version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.output, Catch::StartsWith("sdre 0."));
  CHECK(sdre::test::run_sdre("").exit_code != 0);  // a sub-command is required
}
