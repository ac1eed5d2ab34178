// The plugins (solvers/plugin.hpp) through the `sdre` executable, each in a fresh process: found
// next to the build's bin/, not needed by a run of the direct backends, and a missing or broken
// plugin is an error in words naming the file, the places tried and the fix. And in this process:
// exceptions across the plugin boundary in both directions.
#include "solvers/plugin.hpp"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/ipopt_nlp.hpp"
#include "solvers/nlopt_optimizer.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/support/test_arms.hpp"

namespace {

const char* const kCare =
    R"({"A": [[0,1],[-2,-3]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]})";

// SDRE_PLUGIN_DIR for the commands run while it lives (popen's children inherit it).
class PluginDir {
 public:
  explicit PluginDir(const std::string& dir) { setenv(sdre::kPluginDirVariable, dir.c_str(), 1); }
  ~PluginDir() { unsetenv(sdre::kPluginDirVariable); }
  PluginDir(const PluginDir&) = delete;
  PluginDir& operator=(const PluginDir&) = delete;
};

std::string run_experiment(const sdre::test::TempDir& dir) {
  return dir.write("e.yaml",
                   "arm: " + sdre::test::source_path("data/arms/nakayama2015-printed.yaml") +
                       "\nscenario: {q_initial_deg: [-45, 0], duration: 0.01}\n"
                       "plant: {model: bilinear}\ncontrollers:\n"
                       "  - {name: SDRE, kind: sdre, backend: newton-kleinman, Q: 0.001, R: 10}\n"
                       "  - {name: LQR, kind: lqr, backend: schur, Q: 0.001, R: 10}\n");
}

// min x^2 on [-1, 1] with the constraint g(x) = x in [-1, 1]: one variable, one Jacobian entry,
// which `bad_structure` puts outside the 1 x 1 Jacobian; `throwing` objectives throw.
class TinyNlp final : public sdre::SmoothNlp {
 public:
  TinyNlp(bool bad_structure, bool throwing) : bad_(bad_structure), throwing_(throwing) {}
  int num_variables() const override { return 1; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> xl, Eigen::Ref<Eigen::VectorXd> xu,
              Eigen::Ref<Eigen::VectorXd> gl, Eigen::Ref<Eigen::VectorXd> gu) const override {
    xl.setConstant(-1.0);
    xu.setConstant(1.0);
    gl.setConstant(-1.0);
    gu.setConstant(1.0);
  }
  void starting_point(Eigen::Ref<Eigen::VectorXd> x) const override { x.setConstant(0.5); }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& x) override {
    if (throwing_) throw std::domain_error("the model's objective failed");
    return x(0) * x(0);
  }
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> grad) override {
    grad(0) = 2.0 * x(0);
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> g) override {
    g(0) = x(0);
  }
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    rows = {bad_ ? 3 : 0};
    cols = {0};
  }
  void jacobian_values(const Eigen::Ref<const Eigen::VectorXd>&,
                       Eigen::Ref<Eigen::VectorXd> values) override {
    values(0) = 1.0;
  }

 private:
  bool bad_, throwing_;
};

}  // namespace

// Both sides of the boundary must share one C++ runtime for these to hold (the plugins link the
// shared libstdc++; a program with a second, static copy would leave std::uncaught_exceptions()
// off by one in each copy after every exception one throws and the other catches:
// benchmarks/README.md).
TEST_CASE("plugins: exceptions cross the boundary with their type and message, both ways",
          "[plugin][errors]") {
  SECTION("thrown inside the Ipopt plugin, caught here") {
    TinyNlp nlp(true, false);
    CHECK_THROWS_MATCHES(sdre::solve_with_ipopt(nlp), std::invalid_argument,
                         Catch::Message("solve_with_ipopt: Jacobian entry outside m x n"));
  }
  SECTION("thrown by a callback here, caught inside the Ipopt plugin") {
    TinyNlp nlp(false, true);
    const sdre::IpoptOutcome out = sdre::solve_with_ipopt(nlp);
    CHECK_FALSE(out.success);
    CHECK(out.callback_error == "the model's objective failed");
    CHECK_THAT(out.status, Catch::Contains("(a callback threw: the model's objective failed)"));
  }
  SECTION("thrown by a callback here, rethrown by the NLopt plugin, caught here") {
    sdre::NloptProblem p;
    p.lower = Eigen::Vector2d(-1.0, -1.0);
    p.upper = Eigen::Vector2d(1.0, 1.0);
    p.evaluate = [](const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) -> double {
      throw std::out_of_range("the run left the table");
    };
    CHECK_THROWS_MATCHES(sdre::nlopt_minimize(p, sdre::NloptSettings{}, Eigen::Vector2d::Zero()),
                         std::out_of_range, Catch::Message("the run left the table"));
  }
  CHECK(std::uncaught_exceptions() == 0);
}

TEST_CASE("plugins: the ipopt-lmi backend opens the Ipopt plugin of the build", "[plugin]") {
  const sdre::test::TempDir dir;
  const auto result =
      sdre::test::run_sdre("care --backend ipopt-lmi " + dir.write("p.json", kCare) + " --json");
  INFO(result.output);
  CHECK(result.exit_code == 0);
  CHECK_THAT(result.output, Catch::Contains("\"status\": \"solved\""));
}

TEST_CASE("plugins: sdre run with the direct backends needs no plugin", "[plugin]") {
  const sdre::test::TempDir dir;
  const PluginDir nowhere(dir.path("none"));
  const auto result = sdre::test::run_sdre("run " + run_experiment(dir) + " --out " +
                                           dir.path("out") + " --no-report --quiet");
  INFO(result.output);
  CHECK(result.exit_code == 0);
}

TEST_CASE("plugins: a missing or broken plugin is an error in words, exit 1", "[plugin][errors]") {
  const sdre::test::TempDir dir;
  const std::string problem = dir.write("p.json", kCare);
  SECTION("missing: the file, the place looked, the fix") {
    const PluginDir nowhere(dir.path("none"));
    const auto result = sdre::test::run_sdre("care --backend ipopt-lmi " + problem);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("libsdre_ipopt.so") &&
                                  Catch::Contains("was not found") &&
                                  Catch::Contains(dir.path("none") + "/libsdre_ipopt.so") &&
                                  Catch::Contains("set SDRE_PLUGIN_DIR"));
  }
  SECTION("not a shared object: cannot be opened, with the loader's reason") {
    dir.write("libsdre_nlopt.so", "not an ELF file\n");
    const PluginDir broken(dir.path());
    const std::string study = dir.write(
        "s.yaml", "experiment: " + sdre::test::source_path("experiments/nakayama2015/paper.yaml") +
                      "\nweights: {Q: shared, R: shared, Q_log10: [-6, 1]}\n"
                      "stages: [{algorithm: LN_SBPLX, max_evaluations: 2}]\n");
    const auto result = sdre::test::run_sdre("tune " + study + " --out " + dir.path("out"));
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("libsdre_nlopt.so (cannot be opened: "));
  }
}
