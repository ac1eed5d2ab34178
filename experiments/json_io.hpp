#pragma once
// JSON conversions shared by the commands: matrices as lists of rows (row-major), vectors as lists.
// nlohmann::json writes doubles with max_digits10, so the numbers round-trip.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sdre {

nlohmann::json matrix_to_json(const Eigen::Ref<const Eigen::MatrixXd>& m);
nlohmann::json vector_to_json(const Eigen::Ref<const Eigen::VectorXd>& v);
// Reads a row-major matrix; throws std::invalid_argument naming `what` (file and key).
Eigen::MatrixXd matrix_from_json(const nlohmann::json& j, const std::string& what);

}  // namespace sdre
