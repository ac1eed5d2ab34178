#include "core/arm_model.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace sdre {

namespace {

std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("arm: " + message);
}

// Absolute link angles φ_j = q_1 + … + q_j of the planar chain.
Eigen::VectorXd absolute_angles(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Eigen::VectorXd phi(q.size());
  double sum = 0.0;
  for (Eigen::Index j = 0; j < q.size(); ++j) phi[j] = (sum += q[j]);
  return phi;
}

// Jacobian (2×N) of link i's centre of mass. With `wrt >= 0`, its derivative ∂J/∂q_wrt instead.
Eigen::Matrix2Xd com_jacobian(const std::vector<LinkParameters>& links, const Eigen::VectorXd& phi,
                              int i, int wrt = -1) {
  const int n = static_cast<int>(links.size());
  Eigen::Matrix2Xd jac = Eigen::Matrix2Xd::Zero(2, n);
  // Segment j of the path to the centre of mass: length L_j for j < i, L_ig for j = i.
  for (int j = 0; j <= i; ++j) {
    const double r = j < i ? links[j].length : links[i].com_distance;
    Eigen::Vector2d column;
    if (wrt < 0) {
      column << -r * std::sin(phi[j]), r * std::cos(phi[j]);  // ∂/∂φ_j of r u(φ_j)
    } else if (wrt <= j) {
      column << -r * std::cos(phi[j]), -r * std::sin(phi[j]);  // ∂/∂q_wrt of the above
    } else {
      continue;
    }
    // Segment j moves with every joint k ≤ j.
    for (int k = 0; k <= j; ++k) jac.col(k) += column;
  }
  return jac;
}

}  // namespace

ArmModel::ArmModel(ArmParameters parameters)
    : parameters_(std::move(parameters)), nst_(parameters_.nst) {
  const auto& p = parameters_;
  const int n = joints();
  require(n >= 1, "at least one link is required");
  for (int i = 0; i < n; ++i) {
    const auto& link = p.links[static_cast<std::size_t>(i)];
    const std::string name = "links[" + std::to_string(i) + "]";
    require(std::isfinite(link.length) && link.length > 0, name + ".length must be positive");
    require(std::isfinite(link.com_distance) && link.com_distance >= 0,
            name + ".com must be non-negative");
    require(std::isfinite(link.mass) && link.mass > 0, name + ".mass must be positive");
    require(std::isfinite(link.inertia) && link.inertia >= 0,
            name + ".inertia must be non-negative");
  }
  require(p.damping.rows() == n && p.damping.cols() == n, "damping must be " + std::to_string(n) +
                                                              "×" + std::to_string(n) + ", got " +
                                                              shape(p.damping));
  require(p.damping.allFinite(), "damping must be finite");
  const Eigen::Index m = p.tendon_jacobian.rows();
  require(p.tendon_jacobian.cols() == n, "tendon jacobian must have one column per joint (" +
                                             std::to_string(n) + "), got " +
                                             shape(p.tendon_jacobian));
  require(m > n, "a tendon-driven arm needs more tendons than joints (M > N), got M = " +
                     std::to_string(m) + ", N = " + std::to_string(n));
  require(p.tendon_jacobian.allFinite(), "tendon jacobian must be finite");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.tendon_jacobian);
  const Eigen::VectorXd& sigma = svd.singularValues();
  require(sigma[n - 1] > 1e-12 * sigma[0], "tendon jacobian must have rank N (eq. 18)");
  require(p.motor_pulley_radii.size() == m, "motor pulley radii must have one entry per tendon (" +
                                                std::to_string(m) + "), got " +
                                                std::to_string(p.motor_pulley_radii.size()));
  require(p.motor_pulley_radii.allFinite() && (p.motor_pulley_radii.array() > 0).all(),
          "motor pulley radii must be positive");
  require(p.gravity.allFinite(), "gravity must be finite");
  require(p.mass_matrix != MassMatrixForm::kNakayama2015AsPrinted || n == 2,
          "mass matrix form 'nakayama2015-as-printed' is defined for two links only");
}

Eigen::MatrixXd ArmModel::mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const auto& links = parameters_.links;
  const int n = joints();
  if (parameters_.mass_matrix == MassMatrixForm::kNakayama2015AsPrinted) {
    const double a1 = links[0].mass * links[0].com_distance * links[0].com_distance +
                      links[0].mass * links[0].length * links[0].length + links[0].inertia;
    const double a2 =
        links[1].mass * links[1].com_distance * links[1].com_distance + links[1].inertia;
    const double a3 = links[1].mass * links[0].length * links[1].com_distance;
    const double c = std::cos(q[1]);
    Eigen::MatrixXd m(2, 2);
    m << a1 + a2 + 2 * a3 * c, a2 + a3 * c, a2 + a3 * c, a2;
    return m;
  }
  const Eigen::VectorXd phi = absolute_angles(q);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix2Xd jac = com_jacobian(links, phi, i);
    m.noalias() += links[i].mass * jac.transpose() * jac;
    m.topLeftCorner(i + 1, i + 1).array() += links[i].inertia;  // ω_i = q'_1 + … + q'_i
  }
  return m;
}

std::vector<Eigen::MatrixXd> ArmModel::mass_matrix_derivatives(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const auto& links = parameters_.links;
  const int n = joints();
  std::vector<Eigen::MatrixXd> dm(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(n, n));
  if (parameters_.mass_matrix == MassMatrixForm::kNakayama2015AsPrinted) {
    const double a3 = links[1].mass * links[0].length * links[1].com_distance;
    const double s = std::sin(q[1]);
    dm[1] << -2 * a3 * s, -a3 * s, -a3 * s, 0.0;
    return dm;
  }
  const Eigen::VectorXd phi = absolute_angles(q);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix2Xd jac = com_jacobian(links, phi, i);
    for (int w = 0; w < n; ++w) {
      const Eigen::Matrix2Xd djac = com_jacobian(links, phi, i, w);
      const Eigen::MatrixXd product = djac.transpose() * jac;
      dm[static_cast<std::size_t>(w)] += links[i].mass * (product + product.transpose());
    }
  }
  return dm;
}

Eigen::VectorXd ArmModel::coriolis(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot) const {
  const std::vector<Eigen::MatrixXd> dm = mass_matrix_derivatives(q);
  const int n = joints();
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    h.noalias() += qdot[i] * (dm[static_cast<std::size_t>(i)] * qdot);  // Ṁ q'
    h[i] -= 0.5 * qdot.dot(dm[static_cast<std::size_t>(i)] * qdot);  // −½ ∂(q'ᵀMq')/∂q_i
  }
  return h;
}

Eigen::VectorXd ArmModel::gravity_torque(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const int n = joints();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  if (parameters_.gravity.isZero(0.0)) return g;
  const Eigen::VectorXd phi = absolute_angles(q);
  // U = −Σ m_i gᵀ p_ci, so ∂U/∂q = −Σ m_i J_ciᵀ g.
  for (int i = 0; i < n; ++i) {
    g.noalias() -= parameters_.links[i].mass *
                   (com_jacobian(parameters_.links, phi, i).transpose() * parameters_.gravity);
  }
  return g;
}

Eigen::MatrixXd ArmModel::gravity_torque_jacobian(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const int n = joints();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n, n);
  if (parameters_.gravity.isZero(0.0)) return jac;
  const Eigen::VectorXd phi = absolute_angles(q);
  for (int i = 0; i < n; ++i) {
    for (int w = 0; w < n; ++w) {
      jac.col(w).noalias() -=
          parameters_.links[i].mass *
          (com_jacobian(parameters_.links, phi, i, w).transpose() * parameters_.gravity);
    }
  }
  return jac;
}

TendonState ArmModel::tendon_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  TendonState s;
  tendon_state(q, theta, s);
  return s;
}

void ArmModel::tendon_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& theta, TendonState& s) const {
  const int m = tendons();
  s.elongation.resize(m);
  s.elongation.noalias() = parameters_.tendon_jacobian * q;
  s.elongation += parameters_.motor_pulley_radii.cwiseProduct(theta);  // eq. (18)
  s.tension.resize(m);
  s.stiffness.resize(m);
  s.regime.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const TensionSample sample = nst_.evaluate(s.elongation[i]);
    s.tension[i] = sample.tension;
    s.stiffness[i] = sample.stiffness;
    s.regime[static_cast<std::size_t>(i)] = sample.regime;
  }
}

Eigen::VectorXd ArmModel::joint_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                             const Eigen::Ref<const Eigen::VectorXd>& theta,
                                             bool with_coriolis) const {
  const TendonState tendons = tendon_state(q, theta);
  Eigen::VectorXd rhs = -parameters_.damping * qdot - gravity_torque(q) -
                        parameters_.tendon_jacobian.transpose() * tendons.tension;
  if (with_coriolis) rhs -= coriolis(q, qdot);
  return mass_matrix(q).ldlt().solve(rhs);  // eq. (29)
}

}  // namespace sdre
