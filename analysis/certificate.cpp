#include "analysis/certificate.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <limits>
#include <stdexcept>
#include <utility>

namespace sdre {

namespace {
double largest_eigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}
// V, xᵀΔXx, λ_max(ΔX) and their rounding bands from point.X and point.DeltaX at x; terms: the
// Frobenius size of what ΔX is the sum of.
void complete(CertificatePoint& point, const Eigen::Ref<const Eigen::VectorXd>& x, double terms) {
  point.V = x.dot(point.X * x);
  point.xDx = x.dot(point.DeltaX * x);
  point.lambda_max = largest_eigenvalue(point.DeltaX);
  point.lambda_rounding = CertificatePoint::kSignTolerance * terms;
  point.decrease_rounding = point.lambda_rounding * x.squaredNorm();
}
}  // namespace

CertificateEvaluator::CertificateEvaluator(const SdlrModel& model, Eigen::MatrixXd q,
                                           const Eigen::MatrixXd& r, const std::string& backend)
    : model_(model),
      q_(std::move(q)),
      r_(r),
      r_inv_(r.inverse()),
      solver_(make_riccati_solver(backend)) {}

bool CertificateEvaluator::solve(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 CertificatePoint& point) {
  const Eigen::MatrixXd a = model_.A(x);
  const Eigen::MatrixXd b = model_.B(x);
  solver_->solve({a, b, q_, r_}, nullptr, result_);
  point.status = result_.status;
  if (!result_.ok()) {
    point.detail =
        to_string(result_.status) + (result_.detail.empty() ? "" : ": " + result_.detail);
    return false;
  }
  point.X = result_.X;
  point.K = result_.K;
  return true;
}

bool CertificateEvaluator::derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::MatrixXd& X,
                                      const Eigen::Ref<const Eigen::VectorXd>& v,
                                      Eigen::MatrixXd& out) {
  const Eigen::Index n = model_.state_size();
  const Eigen::Index m = model_.input_size();
  const Eigen::MatrixXd a = model_.A(x);
  const Eigen::MatrixXd b = model_.B(x);
  Eigen::MatrixXd a_dot(n, n), b_dot(n, m);
  model_.state_matrix_derivative(x, v, a_dot);
  model_.input_matrix_derivative(x, v, b_dot);
  const Eigen::MatrixXd g = b * r_inv_ * b.transpose();
  const Eigen::MatrixXd cross = b_dot * r_inv_ * b.transpose();
  const Eigen::MatrixXd g_dot = cross + cross.transpose();
  const Eigen::MatrixXd ac = a - g * X;
  const Eigen::MatrixXd xa = X * a_dot;
  Eigen::MatrixXd w = xa + xa.transpose() - X * g_dot * X;
  w = 0.5 * (w + w.transpose());
  if (lyapunov_.solve(ac, w, out) != LyapunovStatus::kSuccess) return false;
  out = 0.5 * (out + out.transpose());
  return true;
}

void CertificateEvaluator::finish(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  CertificatePoint& point) {
  if (!derivative(x, point.X, point.xdot, point.Xdot)) {
    point.detail =
        "the Lyapunov equation for Ẋ is singular (A − G X has eigenvalues λ_i + λ_j = 0)";
    return;
  }
  const Eigen::MatrixXd b = model_.B(x);
  const Eigen::MatrixXd xb = point.X * b;
  const Eigen::MatrixXd q_plus_xgx = q_ + xb * r_inv_ * xb.transpose();
  point.DeltaX = point.Xdot - q_plus_xgx;  // eq. (2) with (4)
  point.DeltaX = 0.5 * (point.DeltaX + point.DeltaX.transpose());
  complete(point, x, point.Xdot.norm() + q_plus_xgx.norm());
}

CertificatePoint CertificateEvaluator::at(const Eigen::Ref<const Eigen::VectorXd>& x) {
  CertificatePoint point;
  if (!solve(x, point)) return point;
  return from_solution(x, point.X, point.K);
}

CertificatePoint CertificateEvaluator::from_solution(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                     const Eigen::MatrixXd& X,
                                                     const Eigen::MatrixXd& K) {
  CertificatePoint point;
  point.X = X;
  point.K = K;
  point.xdot = model_.A(x) * x - model_.B(x) * (K * x);  // the model's closed loop
  finish(x, point);
  return point;
}

CertificatePoint CertificateEvaluator::along(const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& xdot) {
  CertificatePoint point;
  if (!solve(x, point)) return point;
  point.xdot = xdot;
  finish(x, point);
  return point;
}

double CertificateEvaluator::lyapunov_rate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::MatrixXd& X,
                                           const Eigen::Ref<const Eigen::VectorXd>& xdot) {
  if (!derivative(x, X, xdot, xdot_work_)) return std::numeric_limits<double>::quiet_NaN();
  return x.dot(xdot_work_ * x) + 2.0 * x.dot(X * xdot);
}

CertificatePoint fixed_gain_certificate(const SdlrModel& model, const Eigen::MatrixXd& X,
                                        const Eigen::MatrixXd& K,
                                        const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>* xdot) {
  CertificatePoint point;
  point.X = X;
  point.K = K;
  const Eigen::MatrixXd a_k = model.A(x) - model.B(x) * K;
  point.xdot = xdot != nullptr ? Eigen::VectorXd(*xdot) : Eigen::VectorXd(a_k * x);
  point.Xdot = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  const Eigen::MatrixXd x_a_k = X * a_k;
  point.DeltaX = x_a_k + x_a_k.transpose();
  complete(point, x, 2.0 * x_a_k.norm());
  return point;
}

}  // namespace sdre
