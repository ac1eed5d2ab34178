#include "core/controller.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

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
      warm_(model.state_size(), model.state_size()),
      x_used_(&lqr_.X()),
      k_used_(&lqr_.K()) {
  if (settings_.extrapolation_degree < 1 || settings_.extrapolation_degree > 3) {
    throw std::invalid_argument(
        "SdreControllerSettings::extrapolation_degree: expected 1, 2 or 3, got " +
        std::to_string(settings_.extrapolation_degree));
  }
  if (settings_.warm_start == WarmStart::kExtrapolated) {
    x_before_.assign(static_cast<std::size_t>(settings_.extrapolation_degree),
                     Eigen::MatrixXd(model.state_size(), model.state_size()));
  }
}

void SdreController::compute(const Eigen::Ref<const Eigen::VectorXd>& x, ControlSample& out) {
  model_.state_matrix(x, a_);
  model_.input_matrix(x, b_);
  const Eigen::MatrixXd* warm = nullptr;
  if (settings_.warm_start != WarmStart::kNone && have_good_) warm = &x_good_;
  if (settings_.warm_start == WarmStart::kExtrapolated && solved_in_a_row_ >= 2) {
    // The extrapolating polynomial at t_k: the binomial coefficients of the degree's difference,
    // X0 = sum_{j=1}^{d+1} (-1)^(j+1) C(d+1, j) X_{k-j}.
    static constexpr double kCoefficients[3][4] = {
        {2.0, -1.0}, {3.0, -3.0, 1.0}, {4.0, -6.0, 4.0, -1.0}};
    const int degree = std::min(settings_.extrapolation_degree, solved_in_a_row_ - 1);
    const double* c = kCoefficients[degree - 1];
    warm_ = c[0] * x_good_;
    for (int j = 1; j <= degree; ++j) warm_ += c[j] * x_before_[j - 1];
    warm = &warm_;
  }
  solver_->solve({a_, b_, q_, r_}, warm, result_);
  out.solve_seconds = result_.seconds;
  out.iterations = result_.iterations;
  out.status = result_.status;
  if (result_.ok()) {
    if (!x_before_.empty() && solved_in_a_row_ > 0) {
      // Shift the history by one: x_good_ (the sample before's) becomes x_before_[0].
      std::rotate(x_before_.rbegin(), x_before_.rbegin() + 1, x_before_.rend());
      x_before_.front() = x_good_;
    }
    solved_in_a_row_ = std::min(solved_in_a_row_ + 1, static_cast<int>(x_before_.size()) + 1);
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
