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
  // The tendons as the arm file gives them: J_t = R (J_t / R), R_a, the NST curve.
  const auto& tendons = j["tendons"];
  REQUIRE(tendons["jacobian"].size() == 6);
  CHECK(tendons["jacobian"][2][0].get<double>() == -0.015);
  CHECK(tendons["jacobian"][2][1].get<double>() == 0.015);
  CHECK(tendons["motor_pulley_radii"][5].get<double>() == 0.01);
  CHECK(tendons["nst"]["coefficients"][6].get<double>() == 2.12e14);
  CHECK(tendons["nst"]["fitted_range"][1].get<double>() == 0.012);
  CHECK(tendons["nst"]["out_of_range"] == "end-slope");
  // eq. 18 at the operating point gives its elongations.
  for (int i = 0; i < 6; ++i) {
    double l = 0.0;
    for (int k = 0; k < 2; ++k)
      l += tendons["jacobian"][i][k].get<double>() * j["operating_point"]["q"][k].get<double>();
    l += tendons["motor_pulley_radii"][i].get<double>() *
         j["operating_point"]["theta"][i].get<double>();
    CHECK(l == Approx(j["operating_point"]["l"][i].get<double>()).epsilon(1e-12));
  }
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
