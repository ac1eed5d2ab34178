#pragma once
// The bilinear approximation of the tendon-driven arm around a steady state, eq. (37):
//   x' = A x + (E + Σ_i F_i x_i) u,   x = [Δq; Δq'],   u = Δθ,
//   A   = [[0, I], [−M⁻¹(q_o)(g'_q(q_o) + J_tᵀ K J_t), −M⁻¹(q_o) D]],   K = diag f_t'(l_o)
//   E   = [0; −M⁻¹(q_o) J_tᵀ K R_a]
//   F_i = [0; −(∂M⁻¹/∂q_i)(q_o) J_tᵀ K R_a] for the Δq_i states (i < N), 0 for the rates,
// with ∂M⁻¹/∂q_i = −M⁻¹ (∂M/∂q_i) M⁻¹. Products Δq·Δq and the NST curvature f_t'' are dropped,
// as in the paper (eqs. 32-36): F is the q-derivative of E at fixed K.
#include <Eigen/Core>
#include <vector>

#include "core/arm_model.hpp"
#include "core/operating_point.hpp"
#include "core/sdlr_model.hpp"

namespace sdre {

class BilinearModel final : public SdlrModel {
 public:
  // F has one n×m matrix per state (F[i] multiplies x_i). Throws std::invalid_argument on sizes.
  BilinearModel(Eigen::MatrixXd a, Eigen::MatrixXd e, std::vector<Eigen::MatrixXd> f);

  int state_size() const override { return static_cast<int>(a_.rows()); }
  int input_size() const override { return static_cast<int>(e_.cols()); }
  void state_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::MatrixXd> a) const override;
  void input_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                    Eigen::Ref<Eigen::MatrixXd> b) const override;
  void state_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::MatrixXd> da) const override;
  void input_matrix_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::MatrixXd> db) const override;
  std::vector<bool> state_dependence() const override;

  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& e() const { return e_; }
  const std::vector<Eigen::MatrixXd>& f() const { return f_; }
  // The states i whose F_i is not zero, in order: the only ones B(x) depends on (for the arms of
  // eq. 37 some joint angles; Δq_2 alone for the paper's 2-joint arm, where ∂M/∂q_1 = 0).
  const std::vector<int>& dependent_states() const { return dependent_states_; }

 private:
  Eigen::MatrixXd a_;
  Eigen::MatrixXd e_;
  std::vector<Eigen::MatrixXd> f_;
  std::vector<int> dependent_states_;
};

// A, E, F of eq. (37) for an arm at an operating point, computed analytically.
BilinearModel bilinear_approximation(const ArmModel& arm, const OperatingPoint& op);

}  // namespace sdre
