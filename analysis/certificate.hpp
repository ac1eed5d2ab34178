#pragma once
// Theorem 2.1 made computable. With X(x) the SDRE solution (eq. 4) and u = −R⁻¹Bᵀ(x)X(x)x (eq. 6),
// V = xᵀX(x)x (eq. 7) has  V̇ = xᵀΔX(x)x  (eq. 8) with
//   ΔX(x) = Ẋ(x) − Q − X B R⁻¹ Bᵀ X                                             (eq. 2 with 4)
// where Ẋ is the derivative of X along the motion, Ẋ = Σ_i (∂X/∂x_i) ẋ_i. Differentiating the
// SDRE along a direction v gives one Lyapunov equation for Ẋ_v = Σ_i v_i ∂X/∂x_i:
//   A_cᵀ Ẋ_v + Ẋ_v A_c + Ȧᵀ X + X Ȧ − X Ġ X = 0,   A_c = A − G X,   G = B R⁻¹ Bᵀ,
//   Ȧ = Σ v_i ∂A/∂x_i,  Ġ = Ḃ R⁻¹ Bᵀ + B R⁻¹ Ḃᵀ,  Ḃ = Σ v_i ∂B/∂x_i,
// solved exactly here (no finite differences in time). ΔX < 0 (eq. 5) is the matrix condition of
// the theorem; xᵀΔXx < 0 is the decrease of V itself — they can disagree.
//
// For a fixed-gain controller (LQR: X and K constant) the same quantities are V̇ = 2xᵀXẋ, i.e.
// ΔX = X A_K(x) + A_K(x)ᵀ X with A_K(x) = A(x) − B(x)K, and Ẋ = 0.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/sdlr_model.hpp"
#include "solvers/lyapunov.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre {

struct CertificatePoint {
  RiccatiStatus status = RiccatiStatus::kSuccess;  // of the SDRE solve at x
  std::string detail;                              // words when something failed
  Eigen::MatrixXd X;                               // X(x)
  Eigen::MatrixXd K;                               // R⁻¹Bᵀ(x)X(x)
  Eigen::VectorXd xdot;                            // the ẋ that Ẋ is taken along
  Eigen::MatrixXd Xdot;                            // Ẋ along xdot
  Eigen::MatrixXd DeltaX;                          // ΔX(x), eq. (2)
  double V = 0.0;                                  // xᵀXx
  double xDx = 0.0;                                // xᵀΔXx: the model's V̇
  double lambda_max = 0.0;                         // λ_max(ΔX): < 0 is eq. (5)
  // What rounding can do to λ_max and to xᵀΔXx: kSignTolerance times the size of the terms ΔX is
  // formed from (‖Ẋ‖_F + ‖Q + XBR⁻¹BᵀX‖_F), times |x|² for xᵀΔXx. A sign within them is not
  // decided: λ_max = −7.8e-16 was reported as "eq. 5 holds" (review).
  static constexpr double kSignTolerance = 1e-10;
  double lambda_rounding = 0.0;
  double decrease_rounding = 0.0;
  bool ok() const { return status == RiccatiStatus::kSuccess && detail.empty(); }
  bool delta_x_negative() const { return lambda_max < -lambda_rounding; }  // eq. (5), decided
  bool delta_x_not_negative() const { return lambda_max > lambda_rounding; }
  bool decreases() const { return xDx < -decrease_rounding; }  // V̇ < 0 under the model, decided
};

class CertificateEvaluator {
 public:
  // The model must outlive the evaluator. Throws std::invalid_argument for an unknown backend.
  CertificateEvaluator(const SdlrModel& model, Eigen::MatrixXd q, const Eigen::MatrixXd& r,
                       const std::string& backend = "schur");

  // X(x), and the certificate with ẋ from the model's own closed loop ẋ = A(x)x + B(x)u,
  // u = −K(x)x: the V̇ of Theorem 2.1.
  CertificatePoint at(const Eigen::Ref<const Eigen::VectorXd>& x);
  // The certificate from a solution already at hand (X = X(x), K = R⁻¹B(x)ᵀX), ẋ of the model.
  CertificatePoint from_solution(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::MatrixXd& X, const Eigen::MatrixXd& K);
  // The same with ẋ given (e.g. by a plant): then xᵀΔXx is not V̇ unless ẋ is the model's.
  CertificatePoint along(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& xdot);
  // The derivative of the SDRE solution along v at x, given X = X(x): Σ v_i ∂X/∂x_i.
  // Returns false (and leaves `out` unspecified) if the Lyapunov equation is singular.
  bool derivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd& X,
                  const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::MatrixXd& out);

  // The rate of V = xᵀX(x)x along an arbitrary ẋ (e.g. the plant's): xᵀẊx + 2xᵀXẋ.
  // NaN if the Lyapunov equation for Ẋ is singular.
  double lyapunov_rate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd& X,
                       const Eigen::Ref<const Eigen::VectorXd>& xdot);

  const SdlrModel& model() const { return model_; }
  const Eigen::MatrixXd& Q() const { return q_; }
  const Eigen::MatrixXd& R() const { return r_; }

 private:
  bool solve(const Eigen::Ref<const Eigen::VectorXd>& x, CertificatePoint& point);
  void finish(const Eigen::Ref<const Eigen::VectorXd>& x, CertificatePoint& point);

  const SdlrModel& model_;
  Eigen::MatrixXd q_, r_, r_inv_;
  std::unique_ptr<RiccatiSolver> solver_;
  LyapunovSolver lyapunov_;
  RiccatiResult result_;
  Eigen::MatrixXd xdot_work_;
};

// ΔX and V̇ of a fixed gain (X, K) on the model at x: ΔX = X A_K + A_Kᵀ X, A_K = A(x) − B(x)K.
CertificatePoint fixed_gain_certificate(const SdlrModel& model, const Eigen::MatrixXd& X,
                                        const Eigen::MatrixXd& K,
                                        const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>* xdot = nullptr);

}  // namespace sdre
