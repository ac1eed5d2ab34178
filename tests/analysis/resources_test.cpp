// analysis/resources: where the plotting scripts and data are found (SDRE_SHARE_DIR, the
// install, the source tree). Each test case runs in its own process (catch_discover_tests), so
// setting the environment here touches no other test.
#include "analysis/resources.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "tests/support/temp_files.hpp"

namespace {

// Sets or unsets SDRE_SHARE_DIR for one scope.
class ShareDirVariable {
 public:
  explicit ShareDirVariable(const char* value) {
    if (value == nullptr) {
      unsetenv(sdre::kShareDirVariable);
    } else {
      setenv(sdre::kShareDirVariable, value, 1);
    }
  }
  ~ShareDirVariable() { unsetenv(sdre::kShareDirVariable); }
  ShareDirVariable(const ShareDirVariable&) = delete;
  ShareDirVariable& operator=(const ShareDirVariable&) = delete;
};

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}

}  // namespace

TEST_CASE("locate_resource: a build finds the scripts and data of its source tree", "[resources]") {
  const ShareDirVariable unset(nullptr);
  const std::string source = SDRE_SOURCE_DIR;
  const sdre::ResourceLookup script = sdre::locate_resource("plots/run_report.py");
  REQUIRE(script);
  CHECK(script.error.empty());
  CHECK(same_file(script.path, source + "/analysis/plots/run_report.py"));
  CHECK(same_file(sdre::find_resource("data/arms/nakayama2015-printed.yaml"),
                  source + "/data/arms/nakayama2015-printed.yaml"));
  CHECK(same_file(sdre::find_resource("experiments/nakayama2015/paper.yaml"),
                  source + "/experiments/nakayama2015/paper.yaml"));
}

TEST_CASE("locate_resource: SDRE_SHARE_DIR comes first and is the only place looked",
          "[resources]") {
  const sdre::test::TempDir share;
  std::filesystem::create_directories(share.path("plots"));
  const std::string script = share.write("plots/run_report.py", "print('mine')\n");
  const ShareDirVariable set(share.path().c_str());

  CHECK(same_file(sdre::find_resource("plots/run_report.py"), script));
  // The source tree has this file, but a set SDRE_SHARE_DIR is not silently replaced.
  const sdre::ResourceLookup missing = sdre::locate_resource("data/arms/nakayama2015-printed.yaml");
  CHECK_FALSE(missing);
  CHECK(missing.path.empty());
  CHECK_THAT(missing.error, Catch::Contains("SDRE_SHARE_DIR=" + share.path()) &&
                                Catch::Contains("data/arms/nakayama2015-printed.yaml"));
  CHECK_THROWS_AS(sdre::find_resource("data/arms/nakayama2015-printed.yaml"), std::runtime_error);
}

TEST_CASE("locate_resource: an empty SDRE_SHARE_DIR counts as unset", "[resources]") {
  const ShareDirVariable empty("");
  CHECK(same_file(sdre::find_resource("plots/run_report.py"),
                  std::string(SDRE_SOURCE_DIR) + "/analysis/plots/run_report.py"));
}

TEST_CASE("locate_resource: a file found nowhere is an error listing every place tried",
          "[resources]") {
  const ShareDirVariable unset(nullptr);
  const sdre::ResourceLookup lookup = sdre::locate_resource("plots/no_such_script.py");
  CHECK_FALSE(lookup);
  CHECK_THAT(lookup.error, Catch::Contains("plots/no_such_script.py not found") &&
                               Catch::Contains("share/sdre/plots/no_such_script.py") &&
                               Catch::Contains(std::string(SDRE_SOURCE_DIR) +
                                               "/analysis/plots/no_such_script.py") &&
                               Catch::Contains("Set SDRE_SHARE_DIR"));
  CHECK_THROWS_WITH(sdre::find_resource("plots/no_such_script.py"),
                    Catch::Contains("plots/no_such_script.py not found"));
}
