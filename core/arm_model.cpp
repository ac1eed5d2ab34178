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
void absolute_angles(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd& phi) {
  phi.resize(q.size());
  double sum = 0.0;
  for (Eigen::Index j = 0; j < q.size(); ++j) phi[j] = (sum += q[j]);
}

// Jacobian (2×N) of link i's centre of mass into `jac`. With `wrt >= 0`, its derivative
// ∂J/∂q_wrt instead.
void com_jacobian(const std::vector<LinkParameters>& links, const Eigen::VectorXd& phi, int i,
                  int wrt, Eigen::Matrix2Xd& jac) {
  const int n = static_cast<int>(links.size());
  jac.setZero(2, n);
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
}

// The printed form's M = [a1 + a2 + 2 a3 cos q2, a2 + a3 cos q2; a2 + a3 cos q2, a2], its a1 as
// printed (m1 L1g² + m1 L1² + I1, NOTES point 2).
struct PrintedCoefficients {
  double a1, a2, a3;
};
PrintedCoefficients printed_coefficients(const std::vector<LinkParameters>& links) {
  return {links[0].mass * links[0].com_distance * links[0].com_distance +
              links[0].mass * links[0].length * links[0].length + links[0].inertia,
          links[1].mass * links[1].com_distance * links[1].com_distance + links[1].inertia,
          links[1].mass * links[0].length * links[1].com_distance};
}

// M(q) into `m`.
void mass_matrix_into(const ArmParameters& p, const Eigen::Ref<const Eigen::VectorXd>& q,
                      ArmDynamicsWorkspace& w, Eigen::MatrixXd& m) {
  const auto& links = p.links;
  const int n = static_cast<int>(links.size());
  if (p.mass_matrix == MassMatrixForm::kNakayama2015AsPrinted) {
    const auto [a1, a2, a3] = printed_coefficients(links);
    const double c = std::cos(q[1]);
    m.resize(2, 2);
    m << a1 + a2 + 2 * a3 * c, a2 + a3 * c, a2 + a3 * c, a2;
    return;
  }
  absolute_angles(q, w.phi);
  m.setZero(n, n);
  for (int i = 0; i < n; ++i) {
    com_jacobian(links, w.phi, i, -1, w.com_jacobian);
    m.noalias() += links[i].mass * w.com_jacobian.transpose() * w.com_jacobian;
    m.topLeftCorner(i + 1, i + 1).array() += links[i].inertia;  // ω_i = q'_1 + … + q'_i
  }
}

// ∂M/∂q_i for i = 0..N−1 into `dm`.
void mass_matrix_derivatives_into(const ArmParameters& p,
                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                  ArmDynamicsWorkspace& w, std::vector<Eigen::MatrixXd>& dm) {
  const auto& links = p.links;
  const int n = static_cast<int>(links.size());
  dm.resize(static_cast<std::size_t>(n));
  for (Eigen::MatrixXd& d : dm) d.setZero(n, n);
  if (p.mass_matrix == MassMatrixForm::kNakayama2015AsPrinted) {
    const double a3 = printed_coefficients(links).a3;
    const double s = std::sin(q[1]);
    dm[1] << -2 * a3 * s, -a3 * s, -a3 * s, 0.0;
    return;
  }
  absolute_angles(q, w.phi);
  for (int i = 0; i < n; ++i) {
    com_jacobian(links, w.phi, i, -1, w.com_jacobian);
    for (int wrt = 0; wrt < n; ++wrt) {
      com_jacobian(links, w.phi, i, wrt, w.com_jacobian_derivative);
      w.product.noalias() = w.com_jacobian_derivative.transpose() * w.com_jacobian;
      dm[static_cast<std::size_t>(wrt)] += links[i].mass * (w.product + w.product.transpose());
    }
  }
}

// h(q, q') into `h`.
void coriolis_into(const ArmParameters& p, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& qdot, ArmDynamicsWorkspace& w,
                   Eigen::VectorXd& h) {
  mass_matrix_derivatives_into(p, q, w, w.mass_derivatives);
  const auto n = static_cast<int>(q.size());
  h.setZero(n);
  for (int i = 0; i < n; ++i) {
    w.column.noalias() = w.mass_derivatives[static_cast<std::size_t>(i)] * qdot;
    h += qdot[i] * w.column;           // Ṁ q'
    h[i] -= 0.5 * qdot.dot(w.column);  // −½ ∂(q'ᵀMq')/∂q_i
  }
}

// g(q) into `g`.
void gravity_torque_into(const ArmParameters& p, const Eigen::Ref<const Eigen::VectorXd>& q,
                         ArmDynamicsWorkspace& w, Eigen::VectorXd& g) {
  const auto n = static_cast<int>(q.size());
  g.setZero(n);
  if (p.gravity.isZero(0.0)) return;
  absolute_angles(q, w.phi);
  // U = −Σ m_i gᵀ p_ci, so ∂U/∂q = −Σ m_i J_ciᵀ g.
  for (int i = 0; i < n; ++i) {
    com_jacobian(p.links, w.phi, i, -1, w.com_jacobian);
    g.noalias() -= p.links[i].mass * (w.com_jacobian.transpose() * p.gravity);
  }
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
    // I + m c² is the last link's inertia about its joint; with it 0 that joint's row of the mass
    // matrix is zero and M singular (an inner link still carries the links beyond it).
    require(i + 1 < n || link.inertia + link.mass * link.com_distance * link.com_distance > 0,
            name +
                " (the last link) has no inertia about its joint (com and inertia both 0): the "
                "mass matrix would be singular");
  }
  require(p.damping.rows() == n && p.damping.cols() == n, "damping must be " + std::to_string(n) +
                                                              "×" + std::to_string(n) + ", got " +
                                                              shape(p.damping));
  require(p.damping.allFinite(), "damping must be finite");
  {
    // Viscous damping takes energy out, q'ᵀ D q' >= 0: a sign typo would quietly add energy.
    const Eigen::MatrixXd symmetric = 0.5 * (p.damping + p.damping.transpose());
    const double lowest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly)
            .eigenvalues()
            .minCoeff();
    std::ostringstream msg;
    msg << "damping must not add energy (q'ᵀ D q' >= 0): its symmetric part has the eigenvalue "
        << lowest << " N m s/rad";
    require(lowest >= -1e-12 * symmetric.cwiseAbs().maxCoeff(), msg.str());
  }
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
  if (p.mass_matrix == MassMatrixForm::kNakayama2015AsPrinted) {
    // det M = a1 a2 - a3² cos² q2 (mass_matrix_into): positive at every q2 iff a1 a2 > a3². The
    // printed a1 has m1 L1² where the physics has m2 L1², so a light first link can break it.
    const auto [a1, a2, a3] = printed_coefficients(p.links);
    std::ostringstream msg;
    msg << "mass matrix form 'nakayama2015-as-printed': M(q) is not positive definite at every "
           "q2 (a1 a2 = "
        << a1 * a2 << " <= a3² = " << a3 * a3
        << "; its a1 has m1 L1² where 'planar-serial' has m2 L1²)";
    require(a1 * a2 > a3 * a3, msg.str());
  }
}

Eigen::MatrixXd ArmModel::mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  ArmDynamicsWorkspace w;
  mass_matrix_into(parameters_, q, w, w.mass);
  return std::move(w.mass);
}

std::vector<Eigen::MatrixXd> ArmModel::mass_matrix_derivatives(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  ArmDynamicsWorkspace w;
  mass_matrix_derivatives_into(parameters_, q, w, w.mass_derivatives);
  return std::move(w.mass_derivatives);
}

Eigen::VectorXd ArmModel::coriolis(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot) const {
  ArmDynamicsWorkspace w;
  coriolis_into(parameters_, q, qdot, w, w.coriolis);
  return std::move(w.coriolis);
}

Eigen::VectorXd ArmModel::gravity_torque(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  ArmDynamicsWorkspace w;
  gravity_torque_into(parameters_, q, w, w.gravity_torque);
  return std::move(w.gravity_torque);
}

Eigen::MatrixXd ArmModel::gravity_torque_jacobian(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const int n = joints();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n, n);
  if (parameters_.gravity.isZero(0.0)) return jac;
  Eigen::VectorXd phi;
  absolute_angles(q, phi);
  Eigen::Matrix2Xd djac;
  for (int i = 0; i < n; ++i) {
    for (int w = 0; w < n; ++w) {
      com_jacobian(parameters_.links, phi, i, w, djac);
      jac.col(w).noalias() -= parameters_.links[i].mass * (djac.transpose() * parameters_.gravity);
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
  ArmDynamicsWorkspace w;
  Eigen::VectorXd qddot(joints());
  joint_acceleration(q, qdot, theta, with_coriolis, w, qddot);
  return qddot;
}

void ArmModel::joint_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                  const Eigen::Ref<const Eigen::VectorXd>& theta,
                                  bool with_coriolis, ArmDynamicsWorkspace& w,
                                  Eigen::Ref<Eigen::VectorXd> qddot) const {
  const auto& p = parameters_;
  const Eigen::Index n = joints();
  if (q.size() != n || qdot.size() != n || theta.size() != tendons() || qddot.size() != n) {
    throw std::invalid_argument(
        "ArmModel::joint_acceleration: q, q' and q'' need " + std::to_string(n) +
        " entries and theta " + std::to_string(tendons()) + ", got " + std::to_string(q.size()) +
        ", " + std::to_string(qdot.size()) + ", " + std::to_string(qddot.size()) + " and " +
        std::to_string(theta.size()));
  }
  tendon_state(q, theta, w.tendons);
  w.damping_torque.noalias() = p.damping * qdot;
  w.tendon_torque.noalias() = p.tendon_jacobian.transpose() * w.tendons.tension;
  gravity_torque_into(p, q, w, w.gravity_torque);
  w.torque = -w.damping_torque - w.gravity_torque - w.tendon_torque;
  if (with_coriolis) {
    coriolis_into(p, q, qdot, w, w.coriolis);
    w.torque -= w.coriolis;
  }
  mass_matrix_into(p, q, w, w.mass);
  w.mass_factor.compute(w.mass);
  qddot = w.mass_factor.solve(w.torque);  // eq. (29)
}

}  // namespace sdre
