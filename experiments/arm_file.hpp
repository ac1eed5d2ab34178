#pragma once
// Reading an arm description (data/arms/*.yaml): the arm's parameters and its operating point.
// The format is documented in data/arms/README.md; every error names the file, line and key.
#include <string>

#include "core/arm_model.hpp"
#include "core/operating_point.hpp"

namespace sdre {

struct ArmFile {
  std::string path;
  std::string name;
  ArmParameters parameters;
  OperatingPointSpec operating_point;
};

ArmFile load_arm_file(const std::string& path);
// The same from the file's text; `path` names it in messages (load_arm_file reads and calls this).
ArmFile parse_arm_file(const std::string& text, const std::string& path);
// The operating point of the file's arm (solve_operating_point), its errors prefixed with the
// file's path: its checks (one of bias_tension and stiffness, balance, a reachable tension or
// stiffness) need the model, so parse_arm_file does not make them.
OperatingPoint solve_file_operating_point(const ArmFile& file, const ArmModel& arm);

}  // namespace sdre
