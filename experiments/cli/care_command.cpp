// `sdre care --backend NAME PROBLEM.json [--json]`: one CARE from a JSON file
// {"A": [[..]], "B": .., "Q": .., "R": ..} (row-major rows). Prints X, K, residual, iterations,
// status and seconds; a problem without a stabilising solution exits 1 with the status in words.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "experiments/cli/commands.hpp"
#include "experiments/json_io.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre::cli {
namespace {

Eigen::MatrixXd read_matrix(const nlohmann::json& doc, const std::string& file,
                            const std::string& key) {
  if (!doc.contains(key)) {
    throw std::invalid_argument(file + ": missing key '" + key + "' (expected a list of rows)");
  }
  const nlohmann::json& rows = doc.at(key);
  if (!rows.is_array() || rows.empty()) {
    throw std::invalid_argument(file + ": key '" + key + "' must be a non-empty list of rows");
  }
  std::size_t cols = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_array() || rows[i].empty()) {
      throw std::invalid_argument(file + ": key '" + key + "', row " + std::to_string(i + 1) +
                                  " must be a non-empty list of numbers");
    }
    if (i == 0) cols = rows[i].size();
    if (rows[i].size() != cols) {
      throw std::invalid_argument(file + ": key '" + key + "' has ragged rows: row " +
                                  std::to_string(i + 1) + " has " + std::to_string(rows[i].size()) +
                                  " entries, row 1 has " + std::to_string(cols));
    }
  }
  Eigen::MatrixXd m(rows.size(), cols);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      if (!rows[i][j].is_number()) {
        throw std::invalid_argument(file + ": key '" + key + "', row " + std::to_string(i + 1) +
                                    ", column " + std::to_string(j + 1) + " is not a number");
      }
      m(i, j) = rows[i][j].get<double>();
    }
  }
  return m;
}

struct CareOptions {
  std::string backend = "schur";
  std::string file;
  bool json = false;
};

void run_care(const CareOptions& options) {
  auto solver = make_riccati_solver(options.backend);  // unknown name: invalid_argument
  std::ifstream in(options.file);
  if (!in) throw std::invalid_argument(options.file + ": cannot open the problem file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(options.file + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) {
    throw std::invalid_argument(options.file + ": expected an object with keys A, B, Q, R");
  }
  const Eigen::MatrixXd A = read_matrix(doc, options.file, "A");
  const Eigen::MatrixXd B = read_matrix(doc, options.file, "B");
  const Eigen::MatrixXd Q = read_matrix(doc, options.file, "Q");
  const Eigen::MatrixXd R = read_matrix(doc, options.file, "R");
  const RiccatiResult r = solver->solve({A, B, Q, R});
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
  care->add_option("--backend", options->backend, "Riccati backend: schur | newton-kleinman")
      ->capture_default_str();
  care->add_option("problem", options->file, "JSON file with row-major A, B, Q, R")->required();
  care->add_flag("--json", options->json, "Print JSON instead of text");
  care->callback([options] { run_care(*options); });
}

}  // namespace sdre::cli
