// analysis/certificate_report: the certificate report drawn by
// analysis/plots/certificate_report.py from a synthetic certificate.json in the format
// `sdre certify` writes.
#include "analysis/certificate_report.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_files.hpp"

namespace {

using nlohmann::json;

constexpr int kGrid0 = 21;  // Δq₂ [deg]
constexpr int kGrid1 = 15;  // Δq̇₂ [deg/s]
constexpr int kSamples = 150;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// λ_max(ΔX) of the synthetic certificate: positive at large positive speed (Ẋ dominates),
// negative near the origin, as in the paper's early transient. `margin` shifts it down.
double lambda_max(double dq_deg, double dqdot_degs, double margin) {
  return 4.0 * (dqdot_degs / 3000.0) * std::pow(1.0 + dq_deg / 90.0, 2) - 0.3 - margin;
}

// A damped oscillation from Δq₂ = −90 deg, with V, V̇, xᵀΔXx and λ_max along it.
json trajectory(double damping, double omega, double margin) {
  json t = json::array(), v = json::array(), vdot = json::array(), xdx = json::array(),
       lam = json::array(), q = json::array(), qdot = json::array();
  for (int k = 0; k < kSamples; ++k) {
    const double s = k / (kSamples - 1.0);
    const double decay = std::exp(-damping * omega * s);
    const double dq = -90.0 * decay * std::cos(omega * s);
    const double dqdot =
        90.0 * omega * decay * (std::sin(omega * s) + damping * std::cos(omega * s));
    const double value = 3e-4 * dq * dq + 1e-7 * dqdot * dqdot;
    const double model = -2.0 * damping * omega * value + (s < 0.05 ? 30.0 * value : 0.0);
    t.push_back(s);
    v.push_back(value);
    xdx.push_back(model);
    vdot.push_back(k == 7 ? kNaN : 1.1 * model);  // a NaN is written as null
    lam.push_back(lambda_max(dq, dqdot, margin));
    q.push_back(dq);
    qdot.push_back(dqdot);
  }
  return {{"t", t},
          {"V", v},
          {"Vdot", vdot},
          {"xDx", xdx},
          {"lambda_max", lam},
          {"named", json::array({q, qdot})}};
}

// certificate.json with two controllers; margin > 0.3 + 8 makes ΔX < 0 on the whole box.
json certificate(const std::string& status, double margin, bool exact) {
  json axis0 = json::array(), axis1 = json::array(), lam = json::array(), dec = json::array();
  for (int j = 0; j < kGrid1; ++j) axis1.push_back(-3000.0 + 6000.0 * j / (kGrid1 - 1));
  int certified = 0;
  for (int i = 0; i < kGrid0; ++i) {
    const double a = -90.0 + 135.0 * i / (kGrid0 - 1);
    axis0.push_back(a);
    json lam_row = json::array(), dec_row = json::array();
    for (int j = 0; j < kGrid1; ++j) {
      const double b = axis1[j].get<double>();
      const double l = lambda_max(a, b, margin);
      certified += l < 0 ? 1 : 0;
      lam_row.push_back(l);
      dec_row.push_back(a == 0 && b == 0 ? kNaN : 0.5 * l - 0.2);
    }
    lam.push_back(lam_row);
    dec.push_back(dec_row);
  }
  const double worst = lambda_max(45.0, 3000.0, margin);
  return {{"status", status},
          {"reason", status == "complete" ? "" : "stopped by SIGINT during the worst-case search"},
          {"experiment",
           {{"arm", "data/arms/nakayama2015.yaml"},
            {"arm_name", "nakayama2015"},
            {"scenario",
             {{"q_initial_deg", {-45, 0}},
              {"q_target_deg", {-45, 90}},
              {"duration", 1.0},
              {"sample_time", 0.001}}},
            {"plant", {{"model", "nonlinear"}}},
            {"controllers", json::array({{{"name", "SDRE"}}, {{"name", "LQR<ref>"}}})}}},
          {"versions", {{"sdre", "0.1.0"}, {"eigen", "3.4.0"}}},
          {"git_revision", "0123456789ab"},
          {"controller", "SDRE"},
          {"backend", "newton-kleinman"},
          {"Q", {{1e-3, 0, 0, 0}, {0, 1e-3, 0, 0}, {0, 0, 1e-3, 0}, {0, 0, 0, 1e-3}}},
          {"R", {{10, 0}, {0, 10}}},
          {"region",
           {{"states", {"dq_2", "dqdot_2"}},
            {"labels", {"Δq₂ [deg]", "Δq̇₂ [deg/s]"}},
            {"bounds", {{-90, 45}, {-3000, 3000}}},
            {"grid", {kGrid0, kGrid1}},
            {"axes", {axis0, axis1}},
            {"lambda_max", lam},
            {"normalised_decrease", dec},
            {"exact", exact},
            {"exact_reason", exact ? "X depends on dq_2 only and ẋ of dq_2 is dqdot_2: ΔX depends "
                                     "on (dq_2, dqdot_2) only, so the λ_max map is exact"
                                   : "ΔX depends on all four states: the map is a slice with "
                                     "dq_1 and dqdot_1 at zero"},
            {"worst_lambda_max", worst},
            {"worst_state", {0.0, 0.785, 0.0, 52.4}},
            {"worst_state_named", {45, 3000}},
            {"worst_search",
             {{"method", "grid + Ipopt multistart (8 starts)"},
              {"status", "converged"},
              {"kkt_error", 1e-9},
              {"improved_on_grid_by", 0.0}}},
            {"worst_decrease", 0.5 * worst - 0.2},
            {"worst_decrease_state_named", {45, 3000}},
            {"certified_fraction", certified / double(kGrid0 * kGrid1)},
            {"decrease_fraction", 0.97},
            {"roa_level", 0.42},
            {"roa_resolution", "21 × 15 grid over the box; other states at zero"},
            {"roa_limited_by", "a grid point with xᵀΔXx ≥ 0"},
            {"spans_state", false},
            {"initial_state_in_box", true},
            {"initial_state_V", 0.634},
            {"initial_state_named", {-90, 0}}}},
          {"well_posedness",
           {{"min_closed_loop_margin", 1.2}, {"max_x_condition", 3e5}, {"unsolved_points", 0}}},
          {"trajectories",
           {{"SDRE", trajectory(0.25, 18.0, margin)}, {"LQR<ref>", trajectory(0.5, 12.0, margin)}}},
          {"caveats", {"The NST curve is extrapolated beyond its fitted range."}}};
}

void write(const sdre::test::TempDir& dir, const json& cert) {
  dir.write("certificate.json", cert.dump());
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("write_certificate_report: a violated ΔX < 0 is reported as such, with every figure",
          "[report][certificate]") {
  sdre::test::TempDir dir;
  write(dir, certificate("complete", 0.0, true));
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  REQUIRE(result.html_path == dir.path("certificate.html"));
  const std::string html = read_text(result.html_path);

  // Self-contained: images inline, nothing fetched from elsewhere.
  CHECK_THAT(html, Catch::Contains("data:image/png;base64,"));
  CHECK_THAT(html, !Catch::Contains("src=\"http") && !Catch::Contains("<link") &&
                       !Catch::Contains("<script"));
  CHECK_THAT(html, Catch::Contains(">SDRE<") && Catch::Contains("LQR&lt;ref&gt;"));
  CHECK_THAT(html, Catch::Contains("Status: <b>complete</b>"));
  // The verdict in words: where ΔX < 0 fails, the theorem does not apply.
  CHECK_THAT(html, Catch::Contains("ΔX &lt; 0 fails at Δq₂ = 45 deg, Δq̇₂ = 3000 deg/s") &&
                       Catch::Contains("the theorem does not apply there"));
  CHECK_THAT(html, !Catch::Contains("No violation of ΔX"));
  CHECK_THAT(html, Catch::Contains("<b>exact</b>") && Catch::Contains("This is an exact map"));
  CHECK_THAT(html, Catch::Contains("<b>outside</b> the estimate"));  // V(x₀) = 0.634 > 0.42
  // The caveats that always apply, and the one from the file.
  CHECK_THAT(html, Catch::Contains("Model and plant") && Catch::Contains("Sample-and-hold") &&
                       Catch::Contains("Sampled grid and local search") &&
                       Catch::Contains("extrapolated beyond its fitted range"));
  CHECK_THAT(html, Catch::Contains("0123456789ab") && Catch::Contains("id=\"well-posedness\""));
  for (const std::string stem :
       {"lyapunov_early", "lyapunov_late", "decrease_early", "decrease_late", "lambda_trajectory",
        "region_lambda_max", "region_decrease"}) {
    INFO(stem);
    CHECK_THAT(html, Catch::Contains("id=\"fig-" + stem + "\""));
    CHECK(std::filesystem::file_size(dir.path("figures/" + stem + ".png")) > 1000);
    CHECK(std::filesystem::file_size(dir.path("figures/" + stem + ".svg")) > 1000);
  }
  CHECK_THAT(html, Catch::Contains("fig. 6") && Catch::Contains("fig. 9"));
}

TEST_CASE("write_certificate_report: what the region-of-attraction level says about x₀",
          "[report][certificate]") {
  sdre::test::TempDir dir;
  json cert = certificate("complete", 0.0, true);
  cert["region"]["roa_level"] = 0.9;  // above V(x₀) = 0.634
  auto verdict = [&] {
    write(dir, cert);
    const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
    INFO(result.message);
    REQUIRE(result.ok);
    return read_text(result.html_path);
  };
  SECTION("a box of two of the four states: the level is the slice's, not the system's") {
    const std::string html = verdict();
    CHECK_THAT(html, Catch::Contains("<b>not</b> a region of attraction of the system") &&
                         !Catch::Contains("<b>inside</b> the estimate"));
    CHECK_THAT(html, Catch::Contains("depends on them through x itself"));  // the decay map
    CHECK_THAT(html, Catch::Contains("This is an exact map"));  // the λ_max map still is
    CHECK_THAT(html, Catch::Contains("limited by a grid point with xᵀΔXx ≥ 0"));
  }
  SECTION("a box of every state: inside the estimate, which is sampled (an upper bound)") {
    cert["region"]["spans_state"] = true;
    const std::string html = verdict();
    CHECK_THAT(html, Catch::Contains("<b>inside</b> the estimate: V(x₀) = 0.634 &lt; c = 0.9") &&
                         Catch::Contains("an <b>upper bound</b> on the certified level"));
    // The row is not marked as a certificate (green).
    const auto row = html.find("<b>inside</b> the estimate");
    const auto row_start = html.rfind("<tr", row);
    CHECK(html.substr(row_start, row - row_start).find("good") == std::string::npos);
  }
  SECTION("an initial state outside the box: nothing is said") {
    cert["region"]["spans_state"] = true;
    cert["region"]["initial_state_in_box"] = false;
    const std::string html = verdict();
    CHECK_THAT(html, Catch::Contains("is not in the box") && !Catch::Contains("<b>inside</b>"));
  }
}

TEST_CASE("write_certificate_report: no violation on a sliced box supports, does not prove",
          "[report][certificate]") {
  sdre::test::TempDir dir;
  write(dir, certificate("interrupted", 9.0, false));
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  const std::string html = read_text(result.html_path);
  CHECK_THAT(html, Catch::Contains("No violation of ΔX &lt; 0 found on the grid and by the search "
                                   "in the box") &&
                       Catch::Contains("it does not prove it (sampled/searched, not verified)"));
  CHECK_THAT(html,
             Catch::Contains("<b>a slice</b>") && Catch::Contains("dq_1 and dqdot_1 at zero"));
  CHECK_THAT(html, Catch::Contains("class=\"status bad\"") && Catch::Contains("interrupted") &&
                       Catch::Contains("stopped by SIGINT during the worst-case search"));
}

TEST_CASE("write_certificate_report: a worst λ_max within rounding of 0 decides nothing",
          "[report][certificate]") {
  // −7.8e-16 against a band of 2.7e-12 read "No violation of ΔX < 0 found", in green (review).
  sdre::test::TempDir dir;
  json cert = certificate("complete", 9.0, true);  // ΔX < 0 on the whole box
  cert["region"]["worst_lambda_max"] = -7.8e-16;
  cert["region"]["worst_lambda_rounding"] = 2.7e-12;
  write(dir, cert);
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  const std::string html = read_text(result.html_path);
  CHECK_THAT(html, Catch::Contains("Not decided: the largest λ_max(ΔX) found, -7.8e-16") &&
                       !Catch::Contains("No violation of ΔX"));
  cert["region"]["worst_lambda_max"] = -1e-3;  // beyond the band: the green verdict again
  write(dir, cert);
  REQUIRE(sdre::write_certificate_report(dir.path()).ok);
  CHECK_THAT(read_text(result.html_path), Catch::Contains("No violation of ΔX"));
}

TEST_CASE("write_certificate_report: a run with no certificate at any sample reads '—', not nan",
          "[report][certificate]") {
  // A run on fallback gains throughout has no X(x): its lambda_max, xDx and Vdot are all null.
  sdre::test::TempDir dir;
  json cert = certificate("complete", 0.0, true);
  json& lqr = cert["trajectories"]["LQR<ref>"];
  for (const char* key : {"lambda_max", "xDx", "Vdot"}) {
    for (auto& v : lqr[key]) v = nullptr;
  }
  write(dir, cert);
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  const std::string html = read_text(result.html_path);
  CHECK_THAT(html, !Catch::Contains("nan %"));
  const auto row = html.find("<tr><td class=\"l\">LQR&lt;ref&gt;</td>");
  REQUIRE(row != std::string::npos);
  CHECK_THAT(html.substr(row, html.find("</tr>", row) - row), Catch::Contains("<td>—</td>"));
}

TEST_CASE("write_certificate_report: a missing certificate.json is a status naming the file",
          "[report][certificate][errors]") {
  sdre::test::TempDir dir;
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  CHECK_FALSE(result.ok);
  CHECK(result.html_path.empty());
  CHECK_THAT(result.message, Catch::Contains("certificate.json") && Catch::Contains("not found"));
  CHECK_THAT(result.message, !Catch::Contains("Traceback"));
  CHECK_FALSE(std::filesystem::exists(dir.path("certificate.html")));
}

TEST_CASE("write_certificate_report: missing or garbled keys are statuses naming file and key",
          "[report][certificate][errors]") {
  sdre::test::TempDir dir;
  json cert = certificate("complete", 0.0, true);
  std::string key;
  SECTION("a missing map") {
    cert["region"].erase("lambda_max");
    key = "'region.lambda_max'";
  }
  SECTION("a map of the wrong shape") {
    cert["region"]["normalised_decrease"].erase(0);
    key = "'region.normalised_decrease'";
  }
  SECTION("a trajectory without V̇") {
    cert["trajectories"]["SDRE"].erase("Vdot");
    key = "'trajectories.SDRE.Vdot'";
  }
  SECTION("a text where a number belongs") {
    cert["region"]["roa_level"] = "large";
    key = "'region.roa_level'";
  }
  SECTION("an unknown status") {
    cert["status"] = "done";
    key = "'status'";
  }
  write(dir, cert);
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  INFO(result.message);
  CHECK_FALSE(result.ok);
  CHECK_THAT(result.message, Catch::Contains("certificate.json") && Catch::Contains(key));
  CHECK_THAT(result.message, !Catch::Contains("Traceback"));
  CHECK_FALSE(std::filesystem::exists(dir.path("certificate.html")));
}

TEST_CASE("write_certificate_report: not JSON is a status naming the file",
          "[report][certificate][errors]") {
  sdre::test::TempDir dir;
  dir.write("certificate.json", R"({"status": "complete", )");
  const sdre::ReportResult result = sdre::write_certificate_report(dir.path());
  CHECK_FALSE(result.ok);
  CHECK_THAT(result.message,
             Catch::Contains("certificate.json") && Catch::Contains("not valid JSON"));
}
