#include "core/bilinear_model.hpp"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <utility>

namespace sdre {

BilinearModel::BilinearModel(Eigen::MatrixXd a, Eigen::MatrixXd e, std::vector<Eigen::MatrixXd> f)
    : a_(std::move(a)), e_(std::move(e)), f_(std::move(f)) {
  const Eigen::Index n = a_.rows();
  if (a_.cols() != n) throw std::invalid_argument("bilinear model: A must be square");
  if (e_.rows() != n) throw std::invalid_argument("bilinear model: E must have n rows");
  if (static_cast<Eigen::Index>(f_.size()) != n) {
    throw std::invalid_argument("bilinear model: F must hold one matrix per state (" +
                                std::to_string(n) + "), got " + std::to_string(f_.size()));
  }
  for (std::size_t i = 0; i < f_.size(); ++i) {
    if (f_[i].rows() != n || f_[i].cols() != e_.cols()) {
      throw std::invalid_argument("bilinear model: F[" + std::to_string(i) +
                                  "] must have the shape of E");
    }
    if (!f_[i].isZero(0.0)) dependent_states_.push_back(static_cast<int>(i));
  }
}

void BilinearModel::state_matrix(const Eigen::Ref<const Eigen::VectorXd>&,
                                 Eigen::Ref<Eigen::MatrixXd> a) const {
  a = a_;
}

void BilinearModel::input_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 Eigen::Ref<Eigen::MatrixXd> b) const {
  b = e_;
  for (const int i : dependent_states_) {  // the other F_i are zero: they would add exact zeros
    const double xi = x[i];
    if (xi != 0.0) b += xi * f_[static_cast<std::size_t>(i)];
  }
}

void BilinearModel::state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                                            const Eigen::Ref<const Eigen::VectorXd>&,
                                            Eigen::Ref<Eigen::MatrixXd> da) const {
  da.setZero();
}

void BilinearModel::input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>&,
                                            const Eigen::Ref<const Eigen::VectorXd>& v,
                                            Eigen::Ref<Eigen::MatrixXd> db) const {
  db.setZero();
  for (std::size_t i = 0; i < f_.size(); ++i) db += v[static_cast<Eigen::Index>(i)] * f_[i];
}

std::vector<bool> BilinearModel::state_dependence() const {
  std::vector<bool> depends(f_.size());
  for (const int i : dependent_states_) depends[static_cast<std::size_t>(i)] = true;
  return depends;
}

BilinearModel bilinear_approximation(const ArmModel& arm, const OperatingPoint& op) {
  const int nj = arm.joints();
  const int nt = arm.tendons();
  const int n = 2 * nj;
  const auto& p = arm.parameters();
  const Eigen::MatrixXd m_inv = arm.mass_matrix(op.q).inverse();
  const Eigen::MatrixXd k = op.stiffness.asDiagonal();
  const Eigen::MatrixXd jtk = p.tendon_jacobian.transpose() * k;          // J_tᵀ K
  const Eigen::MatrixXd drive = jtk * p.motor_pulley_radii.asDiagonal();  // J_tᵀ K R_a
  const Eigen::MatrixXd joint_stiffness =
      arm.gravity_torque_jacobian(op.q) + jtk * p.tendon_jacobian;  // g'_q + J_tᵀKJ_t

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.topRightCorner(nj, nj).setIdentity();
  a.bottomLeftCorner(nj, nj) = -m_inv * joint_stiffness;
  a.bottomRightCorner(nj, nj) = -m_inv * p.damping;

  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, nt);
  e.bottomRows(nj) = -m_inv * drive;

  std::vector<Eigen::MatrixXd> f(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(n, nt));
  const std::vector<Eigen::MatrixXd> dm = arm.mass_matrix_derivatives(op.q);
  for (int i = 0; i < nj; ++i) {
    const Eigen::MatrixXd dm_inv = -m_inv * dm[static_cast<std::size_t>(i)] * m_inv;
    f[static_cast<std::size_t>(i)].bottomRows(nj) = -dm_inv * drive;
  }
  return BilinearModel(std::move(a), std::move(e), std::move(f));
}

}  // namespace sdre
