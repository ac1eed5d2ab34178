// analysis/report: the run report drawn by analysis/plots/run_report.py from a synthetic run
// directory in the format `sdre run` writes (summary.json, <name>/trajectory.csv).
#include "analysis/report.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

constexpr int kJoints = 2;
constexpr int kTendons = 6;
constexpr int kSamples = 200;
constexpr double kSampleTime = 0.005;  // 200 samples over about 1 s

std::string header(bool extra_columns) {
  std::ostringstream h;
  h << "t";
  for (const char* family : {"dq", "dqdot"})
    for (int j = 1; j <= kJoints; ++j) h << ',' << family << '_' << j;
  for (const char* family : {"u", "l", "tension"})
    for (int i = 1; i <= kTendons; ++i) h << ',' << family << '_' << i;
  h << ",V,solve_us,fallback";
  if (extra_columns) h << ",Vdot,xDx,some_future_column";
  return h.str();
}

// A damped oscillation from q_i = q_o + (0, -90 deg), the paper's scenario, with tendon
// elongations l = l_o + J_t dq and tensions from a linear spring.
std::string trajectory_csv(double damping, double omega, bool extra_columns) {
  const double jt[kTendons][kJoints] = {{-1, 0}, {1, 0}, {-1, 1}, {1, -1}, {-1, -1}, {1, 1}};
  std::ostringstream csv;
  csv << header(extra_columns) << '\n';
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kSampleTime;
    const double decay = std::exp(-damping * omega * t);
    const double dq[kJoints] = {0.1 * decay * std::sin(omega * t),
                                -M_PI / 2 * decay * std::cos(omega * t)};
    const double dqdot[kJoints] = {0.1 * omega * decay * std::cos(omega * t),
                                   M_PI / 2 * omega * decay * std::sin(omega * t)};
    csv << t << ',' << dq[0] << ',' << dq[1] << ',' << dqdot[0] << ',' << dqdot[1];
    double l[kTendons];
    for (int i = 0; i < kTendons; ++i) {
      l[i] = 0.00415 + 0.015 * (jt[i][0] * dq[0] + jt[i][1] * dq[1]);
      csv << ',' << -0.5 * (jt[i][0] * dq[0] + jt[i][1] * dq[1]);  // u_i
    }
    for (double li : l) csv << ',' << li;
    for (double li : l) csv << ',' << (li > 0 ? 2080.0 * li : 0.0);
    const double v =
        3.0 * (dq[0] * dq[0] + dq[1] * dq[1]) + 0.01 * (dqdot[0] * dqdot[0] + dqdot[1] * dqdot[1]);
    csv << ',' << v << ',' << 40.0 + (k % 7) << ',' << (k == 50 ? 1 : 0);
    if (extra_columns)
      csv << ',' << -2.0 * damping * omega * v << ',' << -2.1 * damping * omega * v << ",42";
    csv << '\n';
  }
  return csv.str();
}

std::string controller_json(const std::string& name, const std::string& kind,
                            const std::string& settling) {
  return R"({"name": ")" + name + R"(", "kind": ")" + kind +
         R"(", "backend": "newton-kleinman", "trajectory": ")" + name +
         R"(/trajectory.csv", "metrics": {"settling_time_s": )" + settling +
         R"(, "iae": 0.1234, "itae": 0.0456, "overshoot_deg": 12.5, "peak_tension_N": 94.2,
            "min_elongation_m": -0.019, "max_elongation_m": 0.028, "slack_samples": 12,
            "out_of_range_samples": 30},
         "solver": {"backend": "newton-kleinman", "median_us": 43.0, "p99_us": 46.0,
                    "max_residual": 1e-12, "fallbacks": 1}})";
}

std::string summary_json(const std::string& status, const std::string& reason) {
  return R"({"status": ")" + status + R"(", "reason": ")" + reason + R"(",
  "experiment": {"arm": "data/arms/nakayama2015.yaml",
                 "scenario": {"q_target_deg": [-45, 90], "q_initial_deg": [-45, 0],
                              "duration": 0.995, "sample_time": 0.005},
                 "plant": {"model": "nonlinear"}, "nst": {"fitted_range": [0.0, 0.012]}},
  "versions": {"sdre": "0.1.0", "eigen": "3.4.0"}, "git_revision": "0123456789ab",
  "controllers": [)" +
         controller_json("SDRE", "sdre", "0.61") + ", " +
         controller_json("LQR<ref>", "lqr", "null") + "]}";
}

// A run directory with two controllers, SDRE (with the optional V' columns) and LQR.
void write_run(const sdre::test::TempDir& dir, const std::string& status = "complete",
               const std::string& reason = "") {
  std::filesystem::create_directories(dir.path("SDRE"));
  std::filesystem::create_directories(dir.path("LQR<ref>"));
  dir.write("SDRE/trajectory.csv", trajectory_csv(0.25, 18.0, true));
  dir.write("LQR<ref>/trajectory.csv", trajectory_csv(0.5, 12.0, false));
  dir.write("summary.json", summary_json(status, reason));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("write_run_report draws every figure into a self-contained report.html", "[report]") {
  sdre::test::TempDir dir;
  write_run(dir);
  const sdre::ReportResult result = sdre::write_run_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  REQUIRE(result.html_path == dir.path("report.html"));
  const std::string html = read_text(result.html_path);

  // Self-contained: images inline, nothing fetched from elsewhere.
  CHECK_THAT(html, Catch::Contains("data:image/png;base64,"));
  CHECK_THAT(html, !Catch::Contains("src=\"http") && !Catch::Contains("<link") &&
                       !Catch::Contains("<script"));
  // Both controllers (names escaped), the tables and the status.
  CHECK_THAT(html, Catch::Contains(">SDRE<") && Catch::Contains("LQR&lt;ref&gt;"));
  CHECK_THAT(html, Catch::Contains("id=\"metrics\"") && Catch::Contains("id=\"solver\""));
  CHECK_THAT(html, Catch::Contains("not settled"));  // LQR's null settling time
  CHECK_THAT(html, Catch::Contains("Status: <b>complete</b>"));
  CHECK_THAT(html, Catch::Contains("0123456789ab") && Catch::Contains("nakayama2015.yaml"));
  // Each figure, as an embedded image in the page and as PNG and SVG files.
  for (const std::string stem :
       {"joint_error_q1", "joint_error_q2", "lyapunov_early", "lyapunov_late",
        "lyapunov_derivative_early", "lyapunov_derivative_late", "tendon_elongations",
        "tendon_tensions", "motor_inputs", "solve_time"}) {
    INFO(stem);
    CHECK_THAT(html, Catch::Contains("id=\"fig-" + stem + "\""));
    CHECK(std::filesystem::file_size(dir.path("figures/" + stem + ".png")) > 1000);
    CHECK(std::filesystem::file_size(dir.path("figures/" + stem + ".svg")) > 1000);
  }
  CHECK_THAT(html, Catch::Contains("fig. 4") && Catch::Contains("fig. 10"));
  CHECK_THAT(html, Catch::Contains("some_future_column"));  // listed as not drawn, not an error
}

TEST_CASE("write_run_report: a run that did not complete gets a prominent warning", "[report]") {
  sdre::test::TempDir dir;
  write_run(dir, "interrupted", "stopped by SIGINT at t = 0.4 s");
  // The stopped controller's null settling time is not known, not "not settled".
  std::string summary = summary_json("interrupted", "stopped by SIGINT at t = 0.4 s");
  const std::string lqr = R"("name": "LQR<ref>", )";
  summary.replace(summary.find(lqr), lqr.size(), lqr + R"("status": "interrupted", )");
  dir.write("summary.json", summary);
  const sdre::ReportResult result = sdre::write_run_report(dir.path());
  INFO(result.message);
  REQUIRE(result.ok);
  const std::string html = read_text(result.html_path);
  CHECK_THAT(html, Catch::Contains("class=\"status bad\"") && Catch::Contains("interrupted") &&
                       Catch::Contains("stopped by SIGINT at t = 0.4 s"));
  CHECK_THAT(html,
             Catch::Contains("not known (run interrupted)") && !Catch::Contains(">not settled<"));
}

TEST_CASE("run report: the joint-error legend of a stopped controller says its settling is unknown",
          "[report]") {
  // The legend is drawn into the figures: its words are checked at their source.
  const std::string script =
      "import sys; sys.path.insert(0, '" + sdre::test::source_path("analysis/plots") +
      "'); import run_report as r; "
      "print(r._settling_label({'name': 'A', 'status': 'interrupted', 'metrics': "
      "{'settling_time_s': None}})); "
      "print(r._settling_label({'name': 'B', 'status': 'complete', 'metrics': "
      "{'settling_time_s': None}})); "
      "print(r._settling_label({'name': 'C', 'metrics': {'settling_time_s': 0.29}}))";
  const auto result = sdre::test::run_program(SDRE_SYSTEM_PYTHON, "-c \"" + script + "\"");
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK(
      result.output ==
      "A: run interrupted, settling not known\nB: not settled\nC: all joints settle at 0.290 s\n");
}

TEST_CASE("write_run_report: a missing summary.json is a status naming the file",
          "[report][errors]") {
  sdre::test::TempDir dir;
  const sdre::ReportResult result = sdre::write_run_report(dir.path());
  CHECK_FALSE(result.ok);
  CHECK(result.html_path.empty());
  CHECK_THAT(result.message, Catch::Contains("summary.json") && Catch::Contains("not found"));
  CHECK_THAT(result.message, !Catch::Contains("Traceback"));
  CHECK_FALSE(std::filesystem::exists(dir.path("report.html")));
}

TEST_CASE("write_run_report: a report that fails leaves no earlier report.html behind",
          "[report][errors]") {
  sdre::test::TempDir dir;
  write_run(dir);
  dir.write("report.html", "<p>the report of an earlier run</p>\n");
  dir.write("summary.json", R"({"status": "complete", )");  // the new run's, not JSON
  const sdre::ReportResult result = sdre::write_run_report(dir.path());
  CHECK_FALSE(result.ok);
  CHECK_THAT(result.message, Catch::Contains("not valid JSON"));
  CHECK_FALSE(std::filesystem::exists(dir.path("report.html")));
}

TEST_CASE("write_run_report: garbled inputs are statuses naming the file and what was expected",
          "[report][errors]") {
  sdre::test::TempDir dir;
  write_run(dir);
  SECTION("a trajectory with a wrong header") {
    dir.write("LQR<ref>/trajectory.csv", "time,q1,q2\n0,1,2\n");
    const sdre::ReportResult result = sdre::write_run_report(dir.path());
    CHECK_FALSE(result.ok);
    CHECK_THAT(result.message, Catch::Contains("LQR<ref>/trajectory.csv") &&
                                   Catch::Contains("missing columns") && Catch::Contains("dq_1"));
    CHECK_THAT(result.message, !Catch::Contains("Traceback"));
  }
  SECTION("a trajectory with a truncated row") {
    std::string csv = trajectory_csv(0.25, 18.0, true);
    csv.resize(csv.size() - 40);
    dir.write("SDRE/trajectory.csv", csv);
    const sdre::ReportResult result = sdre::write_run_report(dir.path());
    CHECK_FALSE(result.ok);
    CHECK_THAT(result.message, Catch::Contains("SDRE/trajectory.csv") &&
                                   Catch::Contains("line " + std::to_string(kSamples + 1)));
  }
  SECTION("a missing trajectory") {
    std::filesystem::remove(dir.path("SDRE/trajectory.csv"));
    const sdre::ReportResult result = sdre::write_run_report(dir.path());
    CHECK_FALSE(result.ok);
    CHECK_THAT(result.message,
               Catch::Contains("SDRE/trajectory.csv") && Catch::Contains("not found"));
  }
  SECTION("a summary.json that is not JSON") {
    dir.write("summary.json", R"({"status": "complete", )");
    const sdre::ReportResult result = sdre::write_run_report(dir.path());
    CHECK_FALSE(result.ok);
    CHECK_THAT(result.message,
               Catch::Contains("summary.json") && Catch::Contains("not valid JSON"));
  }
  SECTION("a summary.json without controllers") {
    dir.write("summary.json", R"({"status": "complete", "controllers": []})");
    const sdre::ReportResult result = sdre::write_run_report(dir.path());
    CHECK_FALSE(result.ok);
    CHECK_THAT(result.message, Catch::Contains("summary.json") && Catch::Contains("'controllers'"));
  }
}

TEST_CASE("html_escape replaces the five HTML special characters", "[report]") {
  CHECK(sdre::html_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  CHECK(sdre::html_escape("plain") == "plain");
}
