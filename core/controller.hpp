#pragma once
// State-feedback controllers over a state-dependent linear representation (section 2).
//
// SdreController — the extended-quadratic-Lyapunov SDRE controller: at each sample, X(x) from the
//   SDRE  A(x)ᵀX + X A(x) − X B(x) R⁻¹ B(x)ᵀ X + Q = 0  (eq. 4) with any Riccati backend, warm
//   started from the previous sample's X, and u = −R⁻¹ B(x)ᵀ X(x) x  (eq. 6); V = xᵀ X(x) x (eq.
//   7).
// LqrController — the paper's comparison: B frozen at B(0) = E, one X solved once.
//
// Where the SDRE cannot be solved (A(x), B(x) not stabilisable, or the backend fails), the
// failure policy decides the gain — hold the last good (X, K), or use the LQR (X, K) — and the
// sample is flagged; a failed solve never becomes a silently wrong gain.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/sdlr_model.hpp"
#include "solvers/riccati_solver.hpp"

namespace sdre {

enum class FailurePolicy {
  kHoldLastGain,  // keep the last (X, K) that solved (the LQR one before the first success)
  kLqrGain,       // use the LQR (X, K) of B(0)
};

// Where each SDRE sample's Riccati solve starts. X(x) moves smoothly along a sampled trajectory,
// so the line through the last two samples' solutions is off by O(T^2) where the last one alone is
// off by O(T): on the paper's 1 s exact-hold run, 62 samples need 5 or more Newton-Kleinman
// corrections instead of 150. A warm start that does not stabilise A - G X0 is refused by the
// backend, which then solves from scratch (Schur): the choice changes what a solve costs, not the
// X it converges to (to the backend's tolerance).
enum class WarmStart {
  kNone,          // every sample solved from scratch
  kPrevious,      // X0 = X(x_{k-1})
  kExtrapolated,  // X0 extrapolated from the last solved samples (extrapolation_degree)
};

struct ControlSample {
  Eigen::VectorXd u;           // the input to hold until the next sample
  double lyapunov = 0.0;       // V = xᵀ X x with the X the gain came from
  double solve_seconds = 0.0;  // time in the Riccati backend for this sample (0: none solved)
  double residual = 0.0;       // normalised CARE residual of the X used
  int iterations = 0;
  bool fallback = false;                           // the gain came from the failure policy
  RiccatiStatus status = RiccatiStatus::kSuccess;  // this sample's solve (if any)
  std::string detail;                              // the solve's words when it failed
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Computes the sample at state x into `out` (storage reused between calls).
  virtual void compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) = 0;
  // The X behind the most recent sample (for V and the certificate).
  virtual const Eigen::MatrixXd& X() const = 0;
  virtual const Eigen::MatrixXd& K() const = 0;
};

// Thrown when a controller cannot start: the LQR problem at the origin has no stabilising
// solution, so there is no gain to begin with or to fall back on.
struct ControllerSetupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class LqrController final : public Controller {
 public:
  // X from the CARE of (A(0), B(0)) with the named backend; throws ControllerSetupError.
  LqrController(const SdlrModel& model, const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                const std::string& backend);
  void compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) override;
  const Eigen::MatrixXd& X() const override { return x_; }
  const Eigen::MatrixXd& K() const override { return k_; }
  double residual() const { return residual_; }

 private:
  Eigen::MatrixXd x_, k_;
  Eigen::VectorXd xx_;  // X x, workspace
  double residual_ = 0.0;
};

// The Riccati settings of the SDRE loop (also what benchmarks/riccati_bench.cpp times as "loop").
inline RiccatiSettings sdre_loop_riccati_settings() {
  RiccatiSettings s;
  s.compute_closed_loop_eigenvalues = false;
  s.estimate_rcond = false;
  return s;
}

struct SdreControllerSettings {
  FailurePolicy on_failure = FailurePolicy::kHoldLastGain;  // see FailurePolicy
  WarmStart warm_start = WarmStart::kExtrapolated;
  // kExtrapolated: X0 is the polynomial of this degree (1 to 3) through X at the last degree + 1
  // samples, which all solved (fewer after a failure or at the start, down to X(x_{k-1}) alone):
  //   1: 2 X_{k-1} - X_{k-2}                        (off by O(T^2) where X_{k-1} is off by O(T))
  //   2: 3 X_{k-1} - 3 X_{k-2} + X_{k-3}            (O(T^3))
  //   3: 4 X_{k-1} - 6 X_{k-2} + 4 X_{k-3} - X_{k-4} (O(T^4))
  // The samples of a 1 ms loop lie on a smooth path, so each degree leaves the Newton-Kleinman
  // backend fewer corrections (the paper's 1 s run on the bilinear plant: 3,425, 2,866 and 2,474).
  int extrapolation_degree = 3;
  // The backend's settings. The loop needs X and K only, so the closed-loop eigenvalues (a Schur
  // form per sample) and the rcond estimate of Newton-Kleinman's last Lyapunov system (each about
  // a fifth of a warm solve) are not computed unless asked for; the residual of every sample is.
  RiccatiSettings riccati = sdre_loop_riccati_settings();
};

class SdreController final : public Controller {
 public:
  // The model must outlive the controller. Throws std::invalid_argument for an unknown backend
  // (listing the known ones) and ControllerSetupError when the LQR fallback cannot be solved.
  SdreController(const SdlrModel& model, const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                 const std::string& backend, SdreControllerSettings settings = {});
  void compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) override;
  const Eigen::MatrixXd& X() const override { return *x_used_; }
  const Eigen::MatrixXd& K() const override { return *k_used_; }
  const RiccatiSolver& solver() const { return *solver_; }

 private:
  const SdlrModel& model_;
  Eigen::MatrixXd q_, r_;
  SdreControllerSettings settings_;
  std::unique_ptr<RiccatiSolver> solver_;
  LqrController lqr_;
  // Workspace (sized once): A(x), B(x), the solve's result, the last good (X, K), the X solved
  // at the samples before it and the extrapolated warm start.
  Eigen::MatrixXd a_, b_;
  RiccatiResult result_;
  Eigen::MatrixXd x_good_, k_good_, warm_;
  // x_before_[i]: X of the (i + 2)-th last sample, for the extrapolation (extrapolation_degree).
  std::vector<Eigen::MatrixXd> x_before_;
  Eigen::VectorXd xx_;  // X x
  bool have_good_ = false;
  // The samples just before this one that solved, up to extrapolation_degree + 1: x_good_ is the
  // last one's X, x_before_[0..solved_in_a_row_ - 2] those of the ones before it.
  int solved_in_a_row_ = 0;
  const Eigen::MatrixXd* x_used_;
  const Eigen::MatrixXd* k_used_;
};

}  // namespace sdre
