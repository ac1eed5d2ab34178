#pragma once
// A planar serial N-joint arm driven by M > N tendons through nonlinear spring tensioners,
// paper section 3:
//   M(q) q'' + D q' + h(q, q') + g(q) = τ = −J_tᵀ f_t(l)     (17), (19), (22)
//   l = J_t q + R_a θ                                          (18)
// M(q) comes from the links' kinematics (not typed in); h is derived from M through the
// Christoffel symbols, h_k = Σ_ij Γ_kij q'_i q'_j with Γ_kij = ½(∂M_kj/∂q_i + ∂M_ki/∂q_j −
// ∂M_ij/∂q_k).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "core/nst_curve.hpp"

namespace sdre {

struct LinkParameters {
  double length = 0.0;        // L_i, joint i to joint i+1 [m]
  double com_distance = 0.0;  // L_ig, joint i to the link's centre of mass [m]
  double mass = 0.0;          // m_i [kg]
  double inertia = 0.0;       // I_i about the centre of mass, normal to the plane [kg m²]
};

// How M(q) is formed from the links.
enum class MassMatrixForm {
  // The textbook planar serial chain: M = Σ_i m_i J_ciᵀ J_ci + I_i e_iᵀ e_i, e_i = [1…1 0…0].
  // For two links: a1 = m1 L1g² + I1 + m2 L1², M12 = a2 + a3 cos q2.
  kPlanarSerial,
  // The paper's two-link M as printed in section 5, a1 = m1 L1g² + m1 L1² + I1 (with m1, not m2),
  // and the M12 misprint corrected to a2 + a3 cos q2 (shared/paper/NOTES.md, points 1 and 2).
  kNakayama2015AsPrinted,
};

struct ArmParameters {
  std::vector<LinkParameters> links;  // N links
  MassMatrixForm mass_matrix = MassMatrixForm::kPlanarSerial;
  Eigen::MatrixXd damping;                            // D, N×N [N m s/rad]
  Eigen::MatrixXd tendon_jacobian;                    // J_t, M×N [m/rad]
  Eigen::VectorXd motor_pulley_radii;                 // diagonal of R_a, M [m]
  NstCurveSettings nst;                               // f_t(l), the same curve on every tendon
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  // in the base frame [m/s²]; 0: horizontal
};

// The arm's tendon state at (q, θ): elongations, tensions, and the regime of each tendon.
struct TendonState {
  Eigen::VectorXd elongation;  // l [m]
  Eigen::VectorXd tension;     // f_t(l) [N]
  Eigen::VectorXd stiffness;   // f_t'(l) [N/m]
  std::vector<TendonRegime> regime;
};

// Scratch storage for the allocation-free ArmModel::joint_acceleration, which CVODE calls tens
// of thousands of times a simulated second: each member is sized when first used, and reused
// after (a call for an arm of other sizes resizes it). Its contents between calls mean nothing.
// Not shared between threads.
struct ArmDynamicsWorkspace {
  Eigen::VectorXd phi;                            // absolute link angles φ
  Eigen::Matrix2Xd com_jacobian;                  // J_ci
  Eigen::Matrix2Xd com_jacobian_derivative;       // ∂J_ci/∂q_w
  Eigen::MatrixXd product;                        // (∂J_ci/∂q_w)ᵀ J_ci
  Eigen::MatrixXd mass;                           // M(q)
  std::vector<Eigen::MatrixXd> mass_derivatives;  // ∂M/∂q_i
  Eigen::VectorXd column;                         // (∂M/∂q_i) q'
  Eigen::VectorXd damping_torque, tendon_torque, gravity_torque, coriolis;
  Eigen::VectorXd torque;  // the right side of eq. (29)
  TendonState tendons;
  Eigen::LDLT<Eigen::MatrixXd> mass_factor;
};

class ArmModel {
 public:
  // Validates sizes and signs (throws std::invalid_argument naming the parameter): N ≥ 1 link,
  // positive masses and lengths, non-negative inertias and centre-of-mass distances with the last
  // link's inertia about its joint I + m c² positive, D N×N, J_t M×N with M > N and rank N, R_a
  // positive, M entries.
  explicit ArmModel(ArmParameters parameters);

  int joints() const { return static_cast<int>(parameters_.links.size()); }
  int tendons() const { return static_cast<int>(parameters_.tendon_jacobian.rows()); }
  const ArmParameters& parameters() const { return parameters_; }
  const NstCurve& nst() const { return nst_; }

  Eigen::MatrixXd mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  // ∂M/∂q_i for i = 0..N−1.
  std::vector<Eigen::MatrixXd> mass_matrix_derivatives(
      const Eigen::Ref<const Eigen::VectorXd>& q) const;
  // h(q, q') = Ṁ q' − ½ ∂/∂q (q'ᵀ M q'), eq. (13).
  Eigen::VectorXd coriolis(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qdot) const;
  // g(q) = ∂U/∂q, eq. (14), and its Jacobian g'_q (eq. 33).
  Eigen::VectorXd gravity_torque(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  Eigen::MatrixXd gravity_torque_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  TendonState tendon_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& theta) const;
  // The same into `state`, reusing its vectors' storage (no allocation once they have the size).
  void tendon_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& theta, TendonState& state) const;
  // q'' from eq. (29); `with_coriolis = false` drops h as the paper does.
  Eigen::VectorXd joint_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                     const Eigen::Ref<const Eigen::VectorXd>& theta,
                                     bool with_coriolis = true) const;
  // The same into `qddot` (size N), with scratch storage from `workspace`. Allocates nothing once
  // the workspace has been used by this arm with with_coriolis = true (the terms of `false` are a
  // subset). The form above is this one with a fresh workspace: both give the same numbers.
  // Throws std::invalid_argument for vectors of the wrong sizes.
  void joint_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qdot,
                          const Eigen::Ref<const Eigen::VectorXd>& theta, bool with_coriolis,
                          ArmDynamicsWorkspace& workspace, Eigen::Ref<Eigen::VectorXd> qddot) const;

 private:
  ArmParameters parameters_;
  NstCurve nst_;
};

}  // namespace sdre
