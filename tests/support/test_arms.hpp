#pragma once
// Arms shared by the tests: the paper's (loaded from data/) and small synthetic ones.
#include <string>

#include "core/arm_model.hpp"
#include "experiments/arm_file.hpp"

namespace sdre::test {

inline std::string source_path(const std::string& relative) {
  return std::string(SDRE_SOURCE_DIR) + "/" + relative;
}

inline ArmFile paper_arm_file(bool printed = false) {
  return load_arm_file(
      source_path(printed ? "data/arms/nakayama2015-printed.yaml" : "data/arms/nakayama2015.yaml"));
}

// A three-link vertical arm with four tendons, textbook inertia and gravity: exercises every
// term the paper's arm leaves at zero (N = 3, g(q) ≠ 0, planar-serial M).
inline ArmParameters three_link_vertical_arm() {
  ArmParameters p;
  p.links = {{0.3, 0.12, 1.2, 0.01}, {0.25, 0.1, 0.8, 0.006}, {0.15, 0.07, 0.3, 0.002}};
  p.mass_matrix = MassMatrixForm::kPlanarSerial;
  p.damping = Eigen::Vector3d(0.02, 0.015, 0.01).asDiagonal();
  p.tendon_jacobian.resize(4, 3);
  p.tendon_jacobian << -1, 0, 0, 1, -1, 0, 0, 1, -1, 0, 0, 1;
  p.tendon_jacobian *= 0.02;
  p.motor_pulley_radii = Eigen::Vector4d(0.01, 0.012, 0.01, 0.011);
  p.nst = {{0.0, -5.63e2, 1.27e6, -4.38e8, 8.03e10, -6.6e12, 2.12e14},
           0.0,
           0.012,
           OutOfRangePolicy::kEndSlope};
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  return p;
}

}  // namespace sdre::test
