#include "solvers/lmi_margin.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/ipopt_nlp.hpp"
#include "solvers/lmi_factor.hpp"

namespace sdre {
namespace {

// Variables [t, vech L]; constraints vech(-(D + t I) - L L^T) = 0.
class MarginNlp final : public SmoothNlp {
 public:
  explicit MarginNlp(const Eigen::MatrixXd& d)
      : v_(static_cast<int>(d.rows())), factor_{v_, 1}, d_(d) {}
  const detail::Vech& vech() const { return v_; }
  int num_variables() const override { return 1 + v_.size; }
  int num_constraints() const override { return v_.size; }
  void bounds(Eigen::Ref<Eigen::VectorXd> xl, Eigen::Ref<Eigen::VectorXd> xu,
              Eigen::Ref<Eigen::VectorXd> gl, Eigen::Ref<Eigen::VectorXd> gu) const override {
    detail::free_variables_zero_constraints(xl, xu, gl, gu);
  }
  // ||D||_F = 1, so lambda_max(D) <= 1 and 2 I - D >= I: a strictly feasible start.
  void starting_point(Eigen::Ref<Eigen::VectorXd> x) const override {
    x(0) = -2.0;
    const Eigen::MatrixXd s = 2.0 * Eigen::MatrixXd::Identity(v_.n, v_.n) - d_;
    const Eigen::MatrixXd l = s.llt().matrixL();
    v_.pack(l, x.tail(v_.size));
  }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& x) override { return -x(0); }
  void gradient(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> g) override {
    g.setZero();
    g(0) = -1.0;
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& x,
                   Eigen::Ref<Eigen::VectorXd> c) override {
    const Eigen::MatrixXd L = v_.lower(x.tail(v_.size));
    Eigen::MatrixXd m = -d_ - L * L.transpose();
    m.diagonal().array() -= x(0);
    v_.pack(m, c);
  }
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    for (int r = 0; r < v_.size; ++r)
      if (v_.row[r] == v_.col[r]) {
        rows.push_back(r);
        cols.push_back(0);
      }
    factor_.jacobian_structure(rows, cols);
  }
  void jacobian_values(const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> values) override {
    int e = 0;
    for (int r = 0; r < v_.size; ++r)
      if (v_.row[r] == v_.col[r]) values(e++) = -1.0;
    factor_.jacobian_values(v_.lower(x.tail(v_.size)), values.data() + e);
  }
  bool has_hessian() const override { return true; }
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const override {
    factor_.hessian_structure(rows, cols);
  }
  void hessian_values(const Eigen::Ref<const Eigen::VectorXd>&, double,
                      const Eigen::Ref<const Eigen::VectorXd>& lambda,
                      Eigen::Ref<Eigen::VectorXd> values) override {
    factor_.hessian_values(v_.multipliers(lambda), values.data());
  }

 private:
  detail::Vech v_;
  detail::FactorTerm factor_;
  Eigen::MatrixXd d_;
};

}  // namespace

LmiMarginResult lmi_negativity_margin(const Eigen::Ref<const Eigen::MatrixXd>& delta_x,
                                      const LmiMarginSettings& settings) {
  const Eigen::Index n = delta_x.rows();
  if (n < 1 || delta_x.cols() != n)
    throw std::invalid_argument(
        "lmi_negativity_margin: delta_x must be square and non-empty, got " + std::to_string(n) +
        "x" + std::to_string(delta_x.cols()));
  if (!delta_x.allFinite())
    throw std::invalid_argument("lmi_negativity_margin: delta_x has a NaN or infinite entry");
  const double scale = delta_x.norm();
  if ((delta_x - delta_x.transpose()).norm() > 1e-12 * scale)
    throw std::invalid_argument("lmi_negativity_margin: delta_x is not symmetric");

  LmiMarginResult res;
  const double s = scale > 0.0 ? scale : 1.0;
  const Eigen::MatrixXd d = 0.5 * (delta_x + delta_x.transpose()) / s;
  MarginNlp nlp(d);
  IpoptOptions o;
  o.tol = settings.tolerance;
  o.acceptable_tol = 1e3 * settings.tolerance;
  o.constr_viol_tol = settings.tolerance;
  o.dual_inf_tol = settings.tolerance;
  o.max_iterations = settings.max_iterations;
  const IpoptOutcome out = solve_with_ipopt(nlp, o);
  res.solved = out.success;
  res.status = out.status;
  res.iterations = out.iterations;
  res.kkt_error = out.kkt_error;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!out.x.allFinite()) {
    res.margin = nan;
    res.constraint_violation = nan;
    res.factor = Eigen::MatrixXd::Constant(n, n, nan);
    return res;
  }
  const double t = out.x(0);
  res.factor = std::sqrt(s) * nlp.vech().lower(out.x.tail(nlp.vech().size));
  Eigen::MatrixXd m = d + res.factor * res.factor.transpose() / s;
  m.diagonal().array() += t;
  res.constraint_violation = m.cwiseAbs().maxCoeff();
  res.margin = res.solved ? s * t : nan;
  // D = M - t I - L L^T / s gives lambda_max(D) <= ||M||_2 - t <= ||M||_F - t: the factor proves
  // D < 0 only where t clears what Ipopt left of its constraint. A loose or acceptable stop
  // otherwise "certified" D = diag(1e-6, -1, -0.5) with t = 3.8e-4 (tolerance 1e-3).
  res.feasible = res.solved && t > settings.certify_tolerance + m.norm();
  return res;
}

}  // namespace sdre
