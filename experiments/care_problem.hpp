#pragma once
// The problem file of `sdre care`: a JSON object {"A": [[..]], "B": .., "Q": .., "R": ..} of
// row-major matrices (lists of rows).
#include <Eigen/Core>
#include <string>

namespace sdre {

struct CareProblemFile {
  Eigen::MatrixXd A, B, Q, R;
};

// Parses the file's text; `file` names it in messages. Bad JSON, a missing key, a ragged or empty
// matrix or a non-number throws std::invalid_argument naming the file and the key. The sizes are
// checked by the Riccati solver (a mismatch is a status, not an exception).
CareProblemFile parse_care_problem(const std::string& text, const std::string& file);

}  // namespace sdre
