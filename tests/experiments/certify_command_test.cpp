// `sdre certify`: the executable end to end.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {
std::string experiment(const sdre::test::TempDir& dir, const std::string& certificate) {
  return dir.write(
      "c.yaml",
      "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
          "\nscenario: {q_initial_deg: [-45, 0], duration: 0.05}\nplant: {model: bilinear}\n"
          "controllers:\n  - {name: SDRE, kind: sdre, backend: schur, Q: 0.001, R: 10}\n"
          "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n" +
          certificate);
}
struct CertifyOut {
  sdre::test::CommandResult result;
  nlohmann::json certificate;
};

// `sdre certify` of the experiment with this certificate section, --out DIR/cert: exit 0 required,
// and certificate.json read back.
CertifyOut certify_out(const sdre::test::TempDir& dir, const std::string& certificate) {
  const std::string file = experiment(dir, certificate);
  CertifyOut out{sdre::test::run_sdre("certify " + file + " --out " + dir.path("cert")), {}};
  INFO(out.result.output);
  REQUIRE(out.result.exit_code == 0);
  std::ifstream in(dir.path("cert") + "/certificate.json");
  out.certificate = nlohmann::json::parse(in);
  return out;
}
}  // namespace

TEST_CASE("sdre certify --state --json: Theorem 2.1 at one state", "[cli][certify]") {
  const sdre::test::TempDir dir;
  const auto at_speed =
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0,-0.5,0,3 --json");
  INFO(at_speed.output);
  REQUIRE(at_speed.exit_code == 0);
  const auto j = nlohmann::json::parse(at_speed.output);
  for (const char* key :
       {"X", "Xdot", "DeltaX", "lambda_max", "xDx", "ipopt_margin", "lmi_feasible"}) {
    CHECK(j.contains(key));
  }
  // The Ipopt margin is −λ_max(ΔX), and ΔX < 0 fails at this speed.
  CHECK(j["ipopt_margin"].get<double>() == Approx(-j["lambda_max"].get<double>()).epsilon(1e-6));
  CHECK(j["lmi_feasible"] == false);
  const auto at_rest =
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0,-0.5,0,0 --json");
  REQUIRE(at_rest.exit_code == 0);
  const auto r = nlohmann::json::parse(at_rest.output);
  CHECK(r["lambda_max"].get<double>() < 0.0);
  CHECK(r["lmi_feasible"] == true);

  const auto bad = sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0,1,x,0");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Catch::Contains("--state: 'x' is not a number"));
  const auto short_state = sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0,1");
  CHECK(short_state.exit_code == 2);
  CHECK_THAT(short_state.output, Catch::Contains("expected 4"));
  const auto trailing =  // read as four numbers before
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0,-0.5,0,0,");
  CHECK(trailing.exit_code == 2);
  CHECK_THAT(trailing.output, Catch::Contains("ends with a comma"));
  // Decimal only: std::stod read 0x10 as 16 rad; a subnormal is a number, 1e400 is not (review).
  const auto hex = sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 0x10,0,0,0");
  CHECK(hex.exit_code == 2);
  CHECK_THAT(hex.output, Catch::Contains("--state: '0x10' is not a number"));
  const auto signs =
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --state +-0.1,0,0,0");
  CHECK(signs.exit_code == 2);
  CHECK_THAT(signs.output, Catch::Contains("--state: '+-0.1' is not a number"));
  CHECK(
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 1e-320,0,0,0").exit_code ==
      0);
  const auto huge = sdre::test::run_sdre("certify " + experiment(dir, "") + " --state 1e400,0,0,0");
  CHECK(huge.exit_code == 2);
  CHECK_THAT(huge.output, Catch::Contains("outside the range of doubles"));
  // A λ_max of rounding size (−7.8e-16 against terms of 27) decides nothing either way.
  const auto edge = sdre::test::run_sdre("certify " + experiment(dir, "") +
                                         " --state 0,0.3,0,0.05521790614727706");
  REQUIRE(edge.exit_code == 0);
  CHECK_THAT(edge.output, Catch::Contains("eq. 5 is not decided") &&
                              !Catch::Contains("eq. 5 holds") && !Catch::Contains("eq. 5 fails"));
  const auto no_section =
      sdre::test::run_sdre("certify " + experiment(dir, "") + " --out " + dir.path("o"));
  CHECK(no_section.exit_code == 2);
  CHECK_THAT(no_section.output, Catch::Contains("'certificate:' section"));
}

TEST_CASE("sdre certify --out writes certificate.json over the box", "[cli][certify]") {
  const sdre::test::TempDir dir;
  const auto [result, j] =
      certify_out(dir,
                  "certificate:\n  region: {dq_2_deg: [-90, 45], dqdot_2_deg_s: [-3000, 3000]}\n  "
                  "grid: [7, 5]\n  multistart: 2\n");
  const auto& region = j["region"];
  CHECK(region["lambda_max"].size() == 7);
  CHECK(region["lambda_max"][0].size() == 5);
  CHECK(region["exact"] == true);
  CHECK(region["worst_lambda_max"].get<double>() > 0.0);  // fails at speed
  CHECK(region["worst_state_named"].size() == 2);
  CHECK(region["certified_fraction"].get<double>() < 1.0);
  // The worst-point search's two starts are two cells apart in some axis (22.5 deg, 1500 deg/s
  // cells); the plain two worst points sit side by side at the box's fast corner.
  const auto& starts = region["worst_search"]["starts_named"];
  REQUIRE(starts.size() == 2);
  const double d_angle = std::abs(starts[0][0].get<double>() - starts[1][0].get<double>());
  const double d_speed = std::abs(starts[0][1].get<double>() - starts[1][1].get<double>());
  CHECK((d_angle >= 2 * 22.5 - 1e-9 || d_speed >= 2 * 1500.0 - 1e-9));
  CHECK(j["trajectories"].contains("SDRE"));
  CHECK(j["trajectories"].contains("LQR"));
  // On the bilinear plant the plant's V̇ is the model's xᵀΔXx.
  const auto& sdre_run = j["trajectories"]["SDRE"];
  for (std::size_t k = 0; k < sdre_run["t"].size(); k += 10) {
    CHECK(sdre_run["Vdot"][k].get<double>() ==
          Approx(sdre_run["xDx"][k].get<double>()).epsilon(1e-8).margin(1e-12));
  }
  CHECK_THAT(result.output, Catch::Contains("certificate.html"));
}

TEST_CASE("sdre certify --out: a box of every state gets its report", "[cli][certify]") {
  // Beyond two axes the maps were written flat, and the report refused them (exit 0, no html).
  const sdre::test::TempDir dir;
  const auto [result, j] = certify_out(
      dir,
      "certificate:\n  region: {dq_2_deg: [-90, 45], dqdot_2_deg_s: [-3000, 10000], dq_1_deg: "
      "[-10, 10], dqdot_1_deg_s: [-100, 100]}\n  grid: [3, 3, 3, 2]\n  multistart: 2\n");
  CHECK_THAT(result.output, Catch::Contains("report:  ") && !Catch::Contains("not written"));
  const auto& lambda = j["region"]["lambda_max"];
  REQUIRE(lambda.size() == 3);
  REQUIRE(lambda[0].size() == 3);
  REQUIRE(lambda[0][0].size() == 3);
  REQUIRE(lambda[0][0][0].size() == 2);
  CHECK(j["region"]["spans_state"] == true);
  CHECK_THAT(j["region"]["roa_resolution"].get<std::string>(), !Catch::Contains("at zero"));
  // The last axis innermost: [0][0][0][1] is the grid's first point with dqdot_1 at +100 deg/s
  // (the decay map, which depends on every state; λ_max depends on dq_2 and dqdot_2 alone).
  const auto point = sdre::test::run_sdre(
      "certify " + dir.path("c.yaml") +
      " --json --state -0.17453292519943295,-1.5707963267948966,1.7453292519943295,"
      "-52.35987755982988");
  REQUIRE(point.exit_code == 0);
  const auto p = nlohmann::json::parse(point.output);
  const double decay = p["xDx"].get<double>() / p["V"].get<double>();
  CHECK(j["region"]["normalised_decrease"][0][0][0][1].get<double>() ==
        Approx(decay).epsilon(1e-9));
  CHECK(j["region"]["normalised_decrease"][0][0][0][0].get<double>() !=
        Approx(decay).epsilon(1e-3));
  std::ifstream in(dir.path("cert/certificate.html"));
  std::stringstream html;
  html << in.rdbuf();
  CHECK_THAT(html.str(), Catch::Contains("an upper bound on the certified level"));
}

TEST_CASE("sdre certify --out: a box whose grid ends round outside it in the search's scaling",
          "[cli][certify]") {
  // With Δq2' in [-100, 100]°/s on 21 points, (x - lower) / (upper - lower) gives 1 + 2^-52 at
  // the upper end: the worst-case search once refused that start and lost the run.
  const sdre::test::TempDir dir;
  const nlohmann::json j =
      certify_out(dir,
                  "certificate:\n  region: {dq_2_deg: [-90, 45], dqdot_2_deg_s: [-100, 100]}\n  "
                  "grid: [28, 21]\n  multistart: 8\n")
          .certificate;
  CHECK(j["region"]["spans_state"] == false);  // two of the four states
  CHECK(j["region"]["initial_state_in_box"] == true);
  CHECK_THAT(j["region"]["roa_resolution"].get<std::string>(), Catch::Contains("1024 rays"));
}
