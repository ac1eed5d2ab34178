// `sdre care` end to end: JSON out, the status in words and exit 1 for an unsolvable problem,
// exit 2 naming file and key for bad input.
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Run {
  int code = -1;
  std::string out;
};

Run run(const std::string& args) {
  const std::string command = std::string(SDRE_CLI_PATH) + " " + args + " 2>&1";
  Run r;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.out += buffer.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / ("sdre_care_" + name);
  std::ofstream(p) << text;
  return p.string();
}

// `sdre care` of a file with this text: exit 2 with `message` (and the file's path, if asked).
void refused(const std::string& name, const std::string& text, const std::string& message,
             bool names_file = false) {
  const std::string file = write(name, text);
  const Run r = run("care " + file);
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(r.out.find(message) != std::string::npos);
  if (names_file) CHECK(r.out.find(file) != std::string::npos);
}

}  // namespace

TEST_CASE("sdre care --json prints X, K, residual, iterations, status, seconds") {
  const std::string file =
      write("ok.json", R"({"A": [[0,1],[-2,-3]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]})");
  for (const char* backend : {"schur", "newton-kleinman"}) {
    const Run r = run(std::string("care --backend ") + backend + " " + file + " --json");
    REQUIRE(r.code == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"X", "K", "residual", "iterations", "status", "seconds"})
      CHECK(j.contains(key));
    // Closed form: x12 = x22 = sqrt(5) - 2, x11 = sqrt(5) - 1 (checked by substitution).
    CHECK(j["X"][0][0].get<double>() == Approx(std::sqrt(5.0) - 1.0).epsilon(1e-14));
    CHECK(j["residual"].get<double>() <= 1e-14);
  }
}

TEST_CASE("sdre care: an unsolvable problem exits 1 with the status in words") {
  const std::string file = write(
      "unstab.json", R"({"A": [[1,0],[0,-1]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]})");
  const Run r = run("care " + file);
  CHECK(r.code == 1);
  CHECK(r.out.find("(A, B) is not stabilisable") != std::string::npos);
}

TEST_CASE("sdre care: bad input names the file and the key") {
  const std::string ragged =
      write("ragged.json", R"({"A": [[1,0],[0]], "B": [[0],[1]], "Q": [[1,0],[0,1]], "R": [[1]]})");
  Run r = run("care " + ragged);
  CHECK(r.code == 2);
  CHECK(r.out.find(ragged) != std::string::npos);
  CHECK(r.out.find("'A'") != std::string::npos);
  const std::string missing = write("missing.json", R"({"A": [[1]], "B": [[1]], "Q": [[1]]})");
  r = run("care " + missing);
  CHECK(r.code == 2);
  CHECK(r.out.find("missing key 'R'") != std::string::npos);
  const std::string broken = write("broken.json", R"({"A": [[1]], )");
  r = run("care " + broken);
  CHECK(r.code == 2);
  CHECK(r.out.find("not valid JSON") != std::string::npos);
  // A number out of double's range was an escaped json out_of_range (exit 3; fuzzing, issue 7).
  const std::string overflow =
      write("overflow.json", R"({"A": [[1e400]], "B": [[1]], "Q": [[1]], "R": [[1]]})");
  r = run("care " + overflow);
  CHECK(r.code == 2);
  CHECK(r.out.find("not valid JSON") != std::string::npos);
  // JSON has no NaN or infinity literals: a file that writes them is not JSON.
  const std::string nan =
      write("nan.json", R"({"A": [[NaN]], "B": [[1]], "Q": [[1]], "R": [[1]]})");
  r = run("care " + nan);
  CHECK(r.code == 2);
  CHECK(r.out.find("not valid JSON") != std::string::npos);
  r = run("care --backend nope " + missing);
  CHECK(r.code == 2);
  CHECK(r.out.find("'schur', 'newton-kleinman'") != std::string::npos);
  // A key given twice was read as its last value, and an unknown one ignored (review).
  refused("twice.json", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]], "A": [[-1]]})",
          "the key 'A' is given twice");
  refused("cross.json", R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]], "S": [[0.5]]})",
          "unknown key 'S'");
  // Sizes that do not fit are bad input too (was: exit 1, "failed", no file named).
  refused("wide.json", R"({"A": [[1,2,3]], "B": [[1]], "Q": [[1]], "R": [[1]]})",
          "wide.json: 'A' is 1×3; expected a square matrix", true);
  refused("r_size.json", R"({"A": [[1]], "B": [[1, 0]], "Q": [[1]], "R": [[1]]})",
          "'R' is 1×1; expected 2×2 (B has 2 columns)");
}
