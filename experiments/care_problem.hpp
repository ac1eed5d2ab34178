#pragma once
// The problem file of `sdre care`: a JSON object {"A": [[..]], "B": .., "Q": .., "R": ..} of
// row-major matrices (lists of rows).
#include <Eigen/Core>
#include <string>

namespace sdre {

struct CareProblemFile {
  Eigen::MatrixXd A, B, Q, R;
};

// Parses the file's text; `file` names it in messages. Bad JSON, a missing, unknown or repeated
// key, a ragged or empty matrix, a non-number, or sizes that do not fit together (A n×n, B n×m,
// Q n×n, R m×m) throws std::invalid_argument naming the file and the key: bad input, where the
// Riccati solver's own size check (a status) is for its programmatic callers.
CareProblemFile parse_care_problem(const std::string& text, const std::string& file);

}  // namespace sdre
