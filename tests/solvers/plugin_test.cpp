// The plugins (solvers/plugin.hpp) through the `sdre` executable, each in a fresh process: found
// next to the build's bin/, not needed by a run of the direct backends, and a missing or broken
// plugin is an error in words naming the file, the places tried and the fix.
#include "solvers/plugin.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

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

}  // namespace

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
