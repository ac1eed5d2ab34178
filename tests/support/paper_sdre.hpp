#pragma once
// The paper's SDRE with the printed matrices (data/benchmarks/nakayama2015-printed-sdre.json):
// B(dq2) = E + F2 dq2, Q = 0.001 I, R = 10 I. Read without the arm code, so solvers tests can use
// it.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace sdre::test {

struct PaperSdre {
  Eigen::MatrixXd A, E, F2, Q, R;
  Eigen::MatrixXd B(double dq2) const { return E + F2 * dq2; }
};

inline Eigen::MatrixXd matrix_from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j].get<double>();
  return m;
}

inline PaperSdre load_paper_sdre() {
  std::ifstream in(std::string(SDRE_SOURCE_DIR) +
                   "/data/benchmarks/nakayama2015-printed-sdre.json");
  REQUIRE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  return {matrix_from_json(j["A"]), matrix_from_json(j["E"]), matrix_from_json(j["F2"]),
          matrix_from_json(j["Q"]), matrix_from_json(j["R"])};
}

// dq2 of sample k of the benchmark sweep: -90 .. +45 deg in `samples` equal steps.
inline double dq2_at(int k, int samples = 2000) {
  return (-90.0 + 135.0 * k / (samples - 1)) * M_PI / 180.0;
}

}  // namespace sdre::test
