#pragma once
// The bodies of the libFuzzer targets (tests/fuzz/*_fuzz.cpp) and of the corpus regression test
// (fuzz_corpus_test.cpp, part of `make test`): each feeds bytes to a reader as a file's contents
// and returns what went wrong, or "" if nothing did.
//
// Expected: std::invalid_argument, the input errors of the readers (`sdre` exits 2 with them), and
// its message names the file. A bug: any other exception (`sdre` would call it an internal error),
// a message without the file's name, and of course crashes, hangs and sanitizer reports.
#include <algorithm>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "core/bilinear_model.hpp"
#include "core/operating_point.hpp"
#include "experiments/arm_file.hpp"
#include "experiments/care_problem.hpp"
#include "experiments/experiment_file.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre::fuzz {

template <class Read>
std::string expect_only_input_errors(const std::string& file, Read read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind(file, 0) != 0) {
      return "an input error that does not start with the file's name: " + std::string(e.what());
    }
  } catch (const std::exception& e) {
    return std::string("unexpected exception ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
  return "";
}

// Then what `sdre model` does with the arm: its operating point and bilinear model (their input
// errors are statuses of the model, "operating point: ...", without the file's name).
inline std::string arm_file_input(const std::string& text) {
  const std::string file = "fuzz-arm.yaml";
  std::optional<ArmFile> arm;
  std::string problem = expect_only_input_errors(file, [&] { arm = parse_arm_file(text, file); });
  if (!problem.empty() || !arm) return problem;
  return expect_only_input_errors("", [&] {
    const ArmModel model(arm->parameters);
    bilinear_approximation(model, solve_operating_point(model, arm->operating_point));
  });
}

// Named as a file of experiments/nakayama2015/, so that `arm: ../../data/arms/...` resolves.
inline std::string experiment_file_input(const std::string& text) {
  const std::string file = SDRE_SOURCE_DIR "/experiments/nakayama2015/fuzz-experiment.yaml";
  return expect_only_input_errors(file, [&] { parse_experiment_file(text, file); });
}

// What `sdre care` does with a problem file: read it, then solve it with both backends (small
// problems only: the solvers are not what is fuzzed, their input validation is).
inline std::string care_problem_input(const std::string& text) {
  const std::string file = "fuzz-problem.json";
  return expect_only_input_errors(file, [&] {
    const CareProblemFile p = parse_care_problem(text, file);
    const auto small = [](const Eigen::MatrixXd& m) { return m.rows() <= 6 && m.cols() <= 6; };
    if (!(small(p.A) && small(p.B) && small(p.Q) && small(p.R))) return;
    for (const char* backend : {"schur", "newton-kleinman"}) {
      make_riccati_solver(backend)->solve({p.A, p.B, p.Q, p.R});
    }
  });
}

}  // namespace sdre::fuzz
