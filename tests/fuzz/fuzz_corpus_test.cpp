// Every file of the fuzz seed corpus (tests/fuzz/corpus/<target>/, with the reproducers of the
// bugs the fuzzers found) through the fuzz targets' bodies: a regression test in `make test` and,
// sanitized, in `make test-sanitize`, without clang or libFuzzer.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "tests/fuzz/fuzz_inputs.hpp"

namespace {

void check_corpus(const std::string& target, const std::function<std::string(std::string)>& body) {
  const std::filesystem::path dir =
      std::filesystem::path(SDRE_SOURCE_DIR) / "tests/fuzz/corpus" / target;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    INFO(entry.path().string());
    const std::string problem = body(text);
    INFO(problem);
    CHECK(problem.empty());
    ++files;
  }
  CHECK(files > 0);
}

}  // namespace

TEST_CASE("fuzz corpus: arm files give results or input errors naming the file") {
  check_corpus("arm_file", sdre::fuzz::arm_file_input);
}

TEST_CASE("fuzz corpus: experiment files give results or input errors naming the file") {
  check_corpus("experiment_file", sdre::fuzz::experiment_file_input);
}

TEST_CASE("fuzz corpus: care problem files give results or input errors naming the file") {
  check_corpus("care_problem", sdre::fuzz::care_problem_input);
}
