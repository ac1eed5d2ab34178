#include "core/operating_point.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sdre {

namespace {
std::string format(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << "[" << v.transpose().format(Eigen::IOFormat(6, Eigen::DontAlignCols, ", ", ", ")) << "]";
  return out.str();
}
std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

OperatingPoint solve_operating_point(const ArmModel& arm, const OperatingPointSpec& spec) {
  const int n = arm.joints();
  const int m = arm.tendons();
  const Eigen::MatrixXd& jt = arm.parameters().tendon_jacobian;
  const Eigen::VectorXd& ra = arm.parameters().motor_pulley_radii;
  if (spec.q.size() != n || !spec.q.allFinite()) {
    throw std::invalid_argument("operating point: q must have " + std::to_string(n) +
                                " finite entries, got " + std::to_string(spec.q.size()));
  }
  const bool by_tension = spec.bias_tension.size() > 0;
  const bool by_stiffness = spec.stiffness.size() > 0;
  if (by_tension == by_stiffness) {
    throw std::invalid_argument(
        "operating point: give exactly one of 'bias_tension' and 'stiffness'");
  }
  const Eigen::VectorXd& given = by_tension ? spec.bias_tension : spec.stiffness;
  const char* name = by_tension ? "bias_tension" : "stiffness";
  if (given.size() != m || !given.allFinite() || (given.array() <= 0).any()) {
    throw std::invalid_argument(std::string("operating point: '") + name + "' must have " +
                                std::to_string(m) + " positive entries (one per tendon), got " +
                                format(given));
  }

  OperatingPoint op;
  op.q = spec.q;
  const Eigen::VectorXd g = arm.gravity_torque(spec.q);
  op.elongation.resize(m);
  if (by_tension) {
    // A bias tension must not produce torque (eq. 21).
    const Eigen::VectorXd bias_torque = jt.transpose() * spec.bias_tension;
    if (bias_torque.norm() > 1e-9 * jt.norm() * spec.bias_tension.norm()) {
      throw std::invalid_argument("operating point: bias_tension " + format(spec.bias_tension) +
                                  " produces the torque J_tᵀ f_b = " + format(bias_torque) +
                                  "; a bias must satisfy J_tᵀ f_b = 0 (eq. 21)");
    }
    // Least-norm drive tension that holds gravity: J_tᵀ f_τ = −g(q_o).
    const Eigen::VectorXd drive = -jt * (jt.transpose() * jt).ldlt().solve(g);
    op.tension = spec.bias_tension + drive;
    for (int i = 0; i < m; ++i) {
      try {
        op.elongation[i] = arm.nst().elongation_for_tension(op.tension[i]);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("operating point: tendon " + std::to_string(i + 1) +
                                    " needs bias_tension " + format_number(spec.bias_tension[i]) +
                                    " N plus the drive tension " + format_number(drive[i]) +
                                    " N that holds gravity at q: " + e.what());
      }
    }
  } else {
    // Tendons of one stiffness (the usual case: every one) share its elongation, and the search
    // (a 2,000-cell scan of the NST's slope) is a tenth of a 1 s run's start-up: once a value.
    for (int i = 0; i < m; ++i) {
      const int same = static_cast<int>(
          std::find(spec.stiffness.data(), spec.stiffness.data() + i, spec.stiffness[i]) -
          spec.stiffness.data());
      op.elongation[i] =
          same < i ? op.elongation[same] : arm.nst().elongation_for_stiffness(spec.stiffness[i]);
    }
  }
  op.tension.resize(m);
  op.stiffness.resize(m);
  for (int i = 0; i < m; ++i) {
    const TensionSample s = arm.nst().evaluate(op.elongation[i]);
    op.tension[i] = s.tension;
    op.stiffness[i] = s.stiffness;
  }
  const Eigen::VectorXd residual = g + jt.transpose() * op.tension;  // eq. (31)
  const double scale = jt.norm() * op.tension.norm() + g.norm();
  if (residual.norm() > 1e-9 * scale) {
    throw std::invalid_argument("operating point: the tendon tensions " + format(op.tension) +
                                " N do not balance the arm at q_o (residual torque " +
                                format(residual) + " N m, eq. 31)");
  }
  op.theta = (op.elongation - jt * op.q).cwiseQuotient(ra);
  return op;
}

}  // namespace sdre
