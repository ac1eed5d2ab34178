// `sdre care --backend NAME PROBLEM.json [--json]`: one CARE from a JSON file
// {"A": [[..]], "B": .., "Q": .., "R": ..} (row-major rows). Prints X, K, residual, iterations,
// status and seconds; a problem without a stabilising solution exits 1 with the status in words.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "experiments/care_problem.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "experiments/json_io.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre::cli {
namespace {

struct CareOptions {
  std::string backend = "schur";
  std::string file;
  bool json = false;
};

void run_care(const CareOptions& options) {
  if (riccati_solver_uses_plugin(options.backend))
    need_plugins("the " + options.backend + " backend");
  auto solver = make_riccati_solver(options.backend);  // unknown name: invalid_argument
  std::ifstream in(options.file, std::ios::binary);
  if (!in) throw std::invalid_argument(options.file + ": cannot open the problem file");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const CareProblemFile p = parse_care_problem(text, options.file);
  const RiccatiResult r = solver->solve({p.A, p.B, p.Q, p.R});
  if (!r.ok()) {
    throw CommandFailure(options.backend + ": " + to_string(r.status) +
                         (r.detail.empty() ? std::string() : " (" + r.detail + ")"));
  }
  if (options.json) {
    nlohmann::json out;
    out["X"] = matrix_to_json(r.X);
    out["K"] = matrix_to_json(r.K);
    out["residual"] = r.residual;
    out["iterations"] = r.iterations;
    out["status"] = to_string(r.status);
    out["seconds"] = r.seconds;
    std::cout << out.dump(2) << "\n";
    return;
  }
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, "  ", "\n", "    ", "");
  std::cout << "backend     " << solver->name() << "\n"
            << "status      " << to_string(r.status) << "\n"
            << "residual    " << r.residual << "  (normalised)\n"
            << "iterations  " << r.iterations << "\n"
            << "seconds     " << r.seconds << "\n"
            << "X =\n"
            << r.X.format(fmt) << "\n"
            << "K =\n"
            << r.K.format(fmt) << "\n";
}

}  // namespace

void add_care_command(CLI::App& app) {
  auto options = std::make_shared<CareOptions>();
  CLI::App* care = app.add_subcommand(
      "care", "Solve A^T X + X A - X B R^-1 B^T X + Q = 0 from a JSON file {A, B, Q, R}");
  std::string names;
  for (const std::string& name : riccati_solver_names())
    names += (names.empty() ? "" : " | ") + name;
  care->add_option("--backend", options->backend, "Riccati backend: " + names)
      ->capture_default_str();
  care->add_option("problem", options->file, "JSON file with row-major A, B, Q, R")->required();
  care->add_flag("--json", options->json, "Print JSON instead of text");
  care->callback([options] { run_care(*options); });
}

}  // namespace sdre::cli
