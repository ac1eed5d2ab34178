#include "experiments/care_problem.hpp"

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

namespace sdre {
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

}  // namespace

CareProblemFile parse_care_problem(const std::string& text, const std::string& file) {
  nlohmann::json doc;
  // nlohmann keeps the last of two equal keys: a key given twice is found while parsing.
  std::vector<std::set<std::string>> keys;  // of each object being parsed
  std::string twice;
  const auto note_keys = [&](int /*depth*/, nlohmann::json::parse_event_t event,
                             nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty() &&
        !keys.back().insert(parsed.get<std::string>()).second && twice.empty())
      twice = parsed.get<std::string>();
    return true;
  };
  try {
    doc = nlohmann::json::parse(text, note_keys);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    throw std::invalid_argument(file + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) {
    throw std::invalid_argument(file + ": expected an object with keys A, B, Q, R");
  }
  if (!twice.empty()) {
    throw std::invalid_argument(file + ": the key '" + twice +
                                "' is given twice; expected each of A, B, Q, R once");
  }
  for (const auto& item : doc.items()) {
    if (item.key() != "A" && item.key() != "B" && item.key() != "Q" && item.key() != "R") {
      throw std::invalid_argument(file + ": unknown key '" + item.key() +
                                  "'; expected only A, B, Q, R (no cross term S)");
    }
  }
  CareProblemFile p{read_matrix(doc, file, "A"), read_matrix(doc, file, "B"),
                    read_matrix(doc, file, "Q"), read_matrix(doc, file, "R")};
  const auto shape = [](const Eigen::MatrixXd& m) {
    return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
  };
  const Eigen::Index n = p.A.rows(), m = p.B.cols();
  const auto bad = [&](const char* key, const Eigen::MatrixXd& x, const std::string& expected) {
    throw std::invalid_argument(file + ": '" + key + "' is " + shape(x) + "; expected " + expected);
  };
  if (p.A.cols() != n) bad("A", p.A, "a square matrix");
  if (p.B.rows() != n) bad("B", p.B, std::to_string(n) + " rows, as A");
  if (p.Q.rows() != n || p.Q.cols() != n) bad("Q", p.Q, shape(p.A) + ", as A");
  if (p.R.rows() != m || p.R.cols() != m)
    bad("R", p.R,
        std::to_string(m) + "×" + std::to_string(m) + " (B has " + std::to_string(m) + " columns)");
  return p;
}

}  // namespace sdre
