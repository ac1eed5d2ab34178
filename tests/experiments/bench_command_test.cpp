// `sdre bench riccati`: the executable end to end on a short sweep (what the numbers are, not how
// fast they are: speed targets are met in benchmarks, not in tests).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "tests/support/temp_files.hpp"

TEST_CASE("sdre bench riccati --json: every backend, both modes, ratios from interleaved passes",
          "[cli][bench]") {
  const auto result = sdre::test::run_sdre("bench riccati --json --samples 20 --repetitions 3");
  REQUIRE(result.exit_code == 0);
  const auto j = nlohmann::json::parse(result.output);
  CHECK(j["benchmark"] == "riccati");
  std::set<std::string> seen;
  for (const auto& c : j["cases"]) {
    const std::string backend = c["backend"];
    CHECK(c["failures"] == 0);
    CHECK(c["median_us"].get<double>() > 0.0);
    seen.insert(backend + " " + c["mode"].get<std::string>());
    if (backend == "slicot-sb02md") {
      CHECK(c["solves"] == 60);  // 20 points x 3 passes after the warm-up
      continue;
    }
    const bool slow = backend == "ipopt-lmi";  // one pass over every 100th point
    CHECK(c["solves"] == (slow ? 1 : 60));
    CHECK(c["sb02md_interleaved_failures"] == 0);
    CHECK(c["sb02md_interleaved_median_us"].get<double>() > 0.0);
    const double ratio = c["ratio_to_sb02md"], low = c["ratio_to_sb02md_range"][0],
                 high = c["ratio_to_sb02md_range"][1];
    CHECK(0.0 < low);
    CHECK(low <= ratio);
    CHECK(ratio <= high);
  }
  for (const char* name : {"slicot-sb02md cold", "schur cold", "schur warm", "newton-kleinman cold",
                           "newton-kleinman warm", "ipopt-lmi cold"}) {
    CHECK(seen.count(name) == 1);
  }
  CHECK_FALSE(j["scaling"].empty());
}

TEST_CASE("sdre bench: bad arguments are errors that say what was expected",
          "[cli][bench][errors]") {
  const auto unknown = sdre::test::run_sdre("bench nonsense");
  CHECK(unknown.exit_code != 0);
  CHECK_THAT(unknown.output, Catch::Contains("known benchmarks are 'riccati', 'carex'"));
  const auto repetitions = sdre::test::run_sdre("bench riccati --repetitions 0");
  CHECK(repetitions.exit_code != 0);
  CHECK_THAT(repetitions.output, Catch::Contains("--repetitions must be >= 1"));
}
