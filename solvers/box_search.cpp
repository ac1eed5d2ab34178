#include "solvers/box_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "solvers/ipopt_nlp.hpp"

namespace sdre {
namespace {

// minimise -f over the box, no constraints.
class BoxNlp final : public SmoothNlp {
 public:
  BoxNlp(const BoxObjective& f, const BoxGradient& grad, const Eigen::VectorXd& lower,
         const Eigen::VectorXd& upper, const Eigen::VectorXd& start, double fd_step)
      : f_(f), grad_(grad), lower_(lower), upper_(upper), start_(start), fd_step_(fd_step) {}
  int num_variables() const override { return static_cast<int>(lower_.size()); }
  int num_constraints() const override { return 0; }
  void bounds(Eigen::Ref<Eigen::VectorXd> xl, Eigen::Ref<Eigen::VectorXd> xu,
              Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {
    xl = lower_;
    xu = upper_;
  }
  void starting_point(Eigen::Ref<Eigen::VectorXd> x) const override { x = start_; }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& x) override { return -f_(x); }
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> g) override {
    if (grad_) {
      grad_(x, g);
      g = -g;
      return;
    }
    Eigen::VectorXd y = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double h = fd_step_ * std::max(1.0, std::abs(x(i)));
      const double up = std::min(x(i) + h, upper_(i)), down = std::max(x(i) - h, lower_(i));
      y(i) = up;
      const double fu = f_(y);
      y(i) = down;
      const double fd = f_(y);
      y(i) = x(i);
      g(i) = up > down ? -(fu - fd) / (up - down) : 0.0;
    }
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) override {
  }
  void jacobian_structure(std::vector<int>&, std::vector<int>&) const override {}
  void jacobian_values(const Eigen::Ref<const Eigen::VectorXd>&,
                       Eigen::Ref<Eigen::VectorXd>) override {}

 private:
  const BoxObjective& f_;
  const BoxGradient& grad_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  const Eigen::VectorXd& start_;
  double fd_step_;
};

}  // namespace

BoxSearchResult maximize_over_box(const BoxObjective& f, const BoxGradient& gradient,
                                  const Eigen::Ref<const Eigen::VectorXd>& lower_in,
                                  const Eigen::Ref<const Eigen::VectorXd>& upper_in,
                                  const std::vector<Eigen::VectorXd>& starts,
                                  const BoxSearchSettings& settings) {
  const Eigen::Index d = lower_in.size();
  if (!f) throw std::invalid_argument("maximize_over_box: f is empty");
  if (d < 1 || upper_in.size() != d)
    throw std::invalid_argument(
        "maximize_over_box: lower and upper must be non-empty and of one size");
  if (!lower_in.allFinite() || !upper_in.allFinite() || (lower_in.array() > upper_in.array()).any())
    throw std::invalid_argument(
        "maximize_over_box: the box needs finite bounds with lower <= upper");
  if (starts.empty()) throw std::invalid_argument("maximize_over_box: starts is empty");
  for (std::size_t k = 0; k < starts.size(); ++k)
    if (starts[k].size() != d || !starts[k].allFinite() ||
        (starts[k].array() < lower_in.array()).any() ||
        (starts[k].array() > upper_in.array()).any())
      throw std::invalid_argument("maximize_over_box: start " + std::to_string(k) +
                                  " is not a point of the box");
  const Eigen::VectorXd lower = lower_in, upper = upper_in;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  IpoptOptions o;
  o.tol = settings.tolerance;
  o.acceptable_tol = 1e3 * settings.tolerance;
  o.max_iterations = settings.max_iterations;
  o.numeric_options = {{"bound_relax_factor", 0.0}};

  BoxSearchResult res;
  res.best_x = Eigen::VectorXd::Constant(d, nan);
  res.best_value = nan;
  for (const Eigen::VectorXd& start : starts) {
    BoxNlp nlp(f, gradient, lower, upper, start, settings.fd_relative_step);
    const IpoptOutcome out = solve_with_ipopt(nlp, o);
    BoxStartResult s;
    s.start = start;
    s.x = out.x;
    s.solved = out.success;
    s.status = out.status;
    s.iterations = out.iterations;
    s.kkt_error = out.kkt_error;
    s.error = out.callback_error;
    s.value = nan;
    if (s.x.allFinite()) {
      s.x = s.x.cwiseMax(lower).cwiseMin(upper);
      try {
        s.value = f(s.x);
      } catch (const std::exception& e) {
        if (s.error.empty()) s.error = e.what();
        s.solved = false;
      }
    }
    res.starts.push_back(std::move(s));
  }
  // The best solved start; failing that, the best finite value of any start.
  for (bool need_solved : {true, false}) {
    for (std::size_t k = 0; k < res.starts.size(); ++k) {
      const BoxStartResult& s = res.starts[k];
      if ((need_solved && !s.solved) || !std::isfinite(s.value)) continue;
      if (res.best_start < 0 || s.value > res.best_value) {
        res.best_start = static_cast<int>(k);
        res.best_value = s.value;
      }
    }
    if (res.best_start >= 0) break;
  }
  if (res.best_start >= 0) {
    const BoxStartResult& b = res.starts[res.best_start];
    res.best_x = b.x;
    res.solved = b.solved;
    res.status = b.status;
    res.kkt_error = b.kkt_error;
  } else {
    res.status = "no start gave a finite value: " + res.starts.front().status;
    res.kkt_error = nan;
  }
  return res;
}

std::vector<Eigen::VectorXd> box_random_starts(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                               const Eigen::Ref<const Eigen::VectorXd>& upper,
                                               int count, unsigned long seed) {
  if (lower.size() != upper.size() || (lower.array() > upper.array()).any() || count < 0)
    throw std::invalid_argument("box_random_starts: need lower <= upper of one size, count >= 0");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd x(lower.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = lower(i) + u(rng) * (upper(i) - lower(i));
    out.push_back(x);
  }
  return out;
}

}  // namespace sdre
