#include "core/controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace sdre {

LqrController::LqrController(const SdlrModel& model, const Eigen::MatrixXd& q,
                             const Eigen::MatrixXd& r, const std::string& backend) {
  const Eigen::VectorXd origin = Eigen::VectorXd::Zero(model.state_size());
  const Eigen::MatrixXd a = model.A(origin);
  const Eigen::MatrixXd b = model.B(origin);  // B(0) = E for the bilinear model
  std::unique_ptr<RiccatiSolver> solver = make_riccati_solver(backend);
  const RiccatiResult result = solver->solve({a, b, q, r});
  if (!result.ok()) {
    throw ControllerSetupError("the LQR problem at the operating point cannot be solved with '" +
                               backend + "': " + to_string(result.status) +
                               (result.detail.empty() ? "" : " (" + result.detail + ")"));
  }
  x_ = result.X;
  k_ = result.K;
  residual_ = result.residual;
}

void LqrController::compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) {
  out.u.noalias() = -k_ * x;
  xx_.noalias() = x_ * x;
  out.lyapunov = x.dot(xx_);
  out.solve_seconds = 0.0;
  out.residual = residual_;
  out.iterations = 0;
  out.fallback = false;
  out.status = RiccatiStatus::kSuccess;
  out.detail.clear();
}

SdreController::SdreController(const SdlrModel& model, const Eigen::MatrixXd& q,
                               const Eigen::MatrixXd& r, const std::string& backend,
                               SdreControllerSettings settings)
    : model_(model),
      q_(q),
      r_(r),
      settings_(settings),
      solver_(make_riccati_solver(backend, settings.riccati)),
      lqr_(model, q, r, backend),
      a_(model.state_size(), model.state_size()),
      b_(model.state_size(), model.input_size()),
      x_before_good_(model.state_size(), model.state_size()),
      warm_(model.state_size(), model.state_size()),
      x_used_(&lqr_.X()),
      k_used_(&lqr_.K()) {}

void SdreController::compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) {
  model_.state_matrix(x, a_);
  model_.input_matrix(x, b_);
  const Eigen::MatrixXd* warm = nullptr;
  if (settings_.warm_start != WarmStart::kNone && have_good_) warm = &x_good_;
  if (settings_.warm_start == WarmStart::kExtrapolated && solved_in_a_row_ == 2) {
    warm_ = 2.0 * x_good_ - x_before_good_;
    warm = &warm_;
  }
  solver_->solve({a_, b_, q_, r_}, warm, result_);
  out.solve_seconds = result_.seconds;
  out.iterations = result_.iterations;
  out.status = result_.status;
  if (result_.ok()) {
    if (solved_in_a_row_ > 0) x_before_good_ = x_good_;  // x_good_ is the sample before's
    solved_in_a_row_ = std::min(solved_in_a_row_ + 1, 2);
    x_good_ = result_.X;
    k_good_ = result_.K;
    have_good_ = true;
    x_used_ = &x_good_;
    k_used_ = &k_good_;
    out.fallback = false;
    out.residual = result_.residual;
    out.detail.clear();
  } else {
    const bool hold = settings_.on_failure == FailurePolicy::kHoldLastGain && have_good_;
    x_used_ = hold ? &x_good_ : &lqr_.X();
    k_used_ = hold ? &k_good_ : &lqr_.K();
    out.fallback = true;
    solved_in_a_row_ = 0;
    out.residual = std::numeric_limits<double>::quiet_NaN();
    out.detail = to_string(result_.status) + (result_.detail.empty() ? "" : ": " + result_.detail);
  }
  out.u.noalias() = -(*k_used_) * x;
  xx_.noalias() = *x_used_ * x;
  out.lyapunov = x.dot(xx_);
}

}  // namespace sdre
