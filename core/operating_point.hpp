#pragma once
// The steady state the bilinear model is built around, eq. (31):
//   g(q_o) = −J_tᵀ f_t(l_o),   l_o = J_t q_o + R_a θ_o,   q'_o = 0.
// It is given either by a bias tension per tendon (f_t = f_b + f_τ with J_tᵀ f_b = 0, eqs. 20-21,
// f_τ the least-norm tension holding gravity) or by a tendon stiffness f_t'(l_o) per tendon.
#include <Eigen/Core>

#include "core/arm_model.hpp"

namespace sdre {

struct OperatingPointSpec {
  Eigen::VectorXd q;             // q_o [rad]
  Eigen::VectorXd bias_tension;  // f_b per tendon [N], or empty
  Eigen::VectorXd stiffness;     // f_t'(l_o) per tendon [N/m], or empty (exactly one is given)
};

struct OperatingPoint {
  Eigen::VectorXd q;           // q_o [rad]
  Eigen::VectorXd theta;       // θ_o [rad]
  Eigen::VectorXd elongation;  // l_o [m]
  Eigen::VectorXd tension;     // f_t(l_o) [N]
  Eigen::VectorXd stiffness;   // f_t'(l_o) [N/m], the diagonal of K
};

// Throws std::invalid_argument (naming the quantity) when the spec is inconsistent: wrong sizes,
// both or neither of tension and stiffness, a bias that produces torque, a tension or stiffness
// the NST curve does not reach inside its fitted range, or a stiffness point out of balance.
OperatingPoint solve_operating_point(const ArmModel& arm, const OperatingPointSpec& spec);

}  // namespace sdre
