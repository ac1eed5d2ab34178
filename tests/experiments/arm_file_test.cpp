#include "experiments/arm_file.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

std::string paper_text() {
  std::ifstream in(sdre::test::source_path("data/arms/nakayama2015.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's arm file with one substring replaced; the replacement must happen.
std::string with(const std::string& from, const std::string& to) {
  std::string text = paper_text();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string load_error(const std::string& text) {
  const sdre::test::TempDir dir;
  const std::string path = dir.write("arm.yaml", text);
  try {
    sdre::load_arm_file(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("arm file: the shipped arms load", "[arm-file]") {
  const auto arm = sdre::test::paper_arm_file();
  CHECK(arm.name == "nakayama2015");
  CHECK(arm.parameters.links.size() == 2);
  CHECK(arm.parameters.tendon_jacobian.rows() == 6);
  CHECK(arm.parameters.tendon_jacobian(4, 1) == Approx(-0.015));
  CHECK(arm.operating_point.q[1] == Approx(M_PI / 2));
  CHECK(arm.operating_point.bias_tension.size() == 6);
  CHECK(sdre::test::paper_arm_file(true).operating_point.stiffness[3] == 1.532e4);
}

TEST_CASE("arm file: bad input names the file, line and key", "[arm-file][errors]") {
  SECTION("unknown key (a typo)") {
    const std::string e = load_error(with("damping:", "dampnig:"));
    CHECK_THAT(e, Catch::Contains("arm.yaml:13:1") && Catch::Contains("key 'dampnig'") &&
                      Catch::Contains("one of the keys"));
  }
  SECTION("missing key") {
    CHECK_THAT(load_error(with("  motor_pulley_radius: 0.01", "")),
               Catch::Contains("missing required key 'motor_pulley_radius'"));
  }
  SECTION("not a number") {
    CHECK_THAT(load_error(with("mass: 0.252", "mass: heavy")),
               Catch::Contains("key 'links[0].mass'") &&
                   Catch::Contains("expected a finite number, got 'heavy'"));
  }
  SECTION("ragged jacobian") {
    CHECK_THAT(load_error(with("- [ 1, -1]", "- [ 1, -1, 2]")),
               Catch::Contains("tendons.jacobian[3]") && Catch::Contains("a row of 2 numbers"));
  }
  SECTION("wrong number of joint angles") {
    CHECK_THAT(load_error(with("q_deg: [-45, 90]", "q_deg: [-45, 90, 0]")),
               Catch::Contains("operating_point.q_deg") && Catch::Contains("2 angles"));
  }
  SECTION("bad policy name") {
    CHECK_THAT(load_error(with("out_of_range: end-slope", "out_of_range: clamp")),
               Catch::Contains("expected 'end-slope' or 'polynomial'"));
  }
  SECTION("a key that is not a name (was an escaped YAML::TypedBadConversion)") {
    CHECK_THAT(load_error(with("damping:", "? [damping]\n:")),
               Catch::Contains("arm.yaml:13:") && Catch::Contains("a key that is a plain name"));
  }
  SECTION("syntax error") {
    CHECK_THAT(load_error(with("damping: [0.005, 0.005]", "damping: [0.005, 0.005")),
               Catch::Contains("YAML syntax error"));
  }
  SECTION("non-monotone NST curve") {
    CHECK_THAT(load_error(with("coefficients: [0, -5.63e2,", "coefficients: [0, 5e3, -1e6,")),
               Catch::Contains("arm.yaml") && Catch::Contains("not monotone"));
  }
  SECTION("negative mass, and a negative com, at their line") {
    CHECK_THAT(load_error(with("mass: 0.143", "mass: -0.143")),
               Catch::Contains("arm.yaml:9:") && Catch::Contains("links[1].mass") &&
                   Catch::Contains("positive"));
    CHECK_THAT(load_error(with("com: 0.0182", "com: -0.0182")),
               Catch::Contains("arm.yaml:8:") && Catch::Contains("key 'links[0].com'") &&
                   Catch::Contains("a non-negative number"));
  }
  SECTION("the model's checks name the file and the key, not the first line") {
    const std::string e = load_error(with("damping: [0.005, 0.005]", "damping: [0.005, -0.005]"));
    CHECK_THAT(e, Catch::Contains("arm.yaml: arm: damping must not add energy"));
  }
  SECTION("missing file") {
    try {
      sdre::load_arm_file("/nonexistent/arm.yaml");
      FAIL("no error");
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains("/nonexistent/arm.yaml: no such file"));
    }
  }
}

TEST_CASE("arm file: a scalar gravity and an operating point that cannot be formed",
          "[arm-file][errors]") {
  // gravity: -9.81 was copied into both components, a vector of 13.9 m/s² at 45° (review).
  CHECK_THAT(load_error(with("gravity: [0, 0]", "gravity: -9.81")),
             Catch::Contains("arm.yaml:14") && Catch::Contains("key 'gravity'") &&
                 Catch::Contains("a list of numbers"));
  CHECK_THAT(load_error(with("gravity: [0, 0]", "gravity: [0, -9.81, 0]")),
             Catch::Contains("key 'gravity'") && Catch::Contains("[g_x, g_y]"));
  // The operating point's checks need the model: they come with the file's path too.
  const sdre::test::TempDir dir;
  const std::string path =
      dir.write("arm.yaml", with("bias_tension: 5", "bias_tension: 5\n  stiffness: 15000"));
  const sdre::ArmFile file = sdre::load_arm_file(path);
  const sdre::ArmModel arm(file.parameters);
  CHECK_THROWS_WITH(sdre::solve_file_operating_point(file, arm),
                    Catch::Contains(path + ": operating point") &&
                        Catch::Contains("exactly one of 'bias_tension' and 'stiffness'"));
  // A tension beyond the fit names the tendon and both parts of it, not only their sum (it said
  // "bias tension -16.7 N" where the file gave 20 N, review).
  const std::string high = dir.write("high.yaml", with("bias_tension: 5", "bias_tension: 500"));
  const sdre::ArmFile high_file = sdre::load_arm_file(high);
  CHECK_THROWS_WITH(
      sdre::solve_file_operating_point(high_file, sdre::ArmModel(high_file.parameters)),
      Catch::Contains("tendon 1 needs bias_tension 500 N plus the drive tension 0 N") &&
          Catch::Contains("the tension 500 N is not reached"));
}
