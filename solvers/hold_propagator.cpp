#include "solvers/hold_propagator.hpp"

#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "solvers/detail/static_size.hpp"

namespace sdre {
namespace {

// e^A of the augmented matrix, on a fixed-size copy for the small state sizes (no allocation,
// unrolled products: the same scaling and squaring, 5 x 5 for the paper's 4 states).
template <int kSize>
void exponentiate(const Eigen::MatrixXd& a, Eigen::MatrixXd& exponential) {
  if constexpr (kSize > 0) {
    const Eigen::Matrix<double, kSize, kSize> fixed = a;
    const Eigen::Matrix<double, kSize, kSize> e = fixed.exp();
    exponential = e;
  } else {
    exponential = a.exp();
  }
}

}  // namespace

HoldPropagator::HoldPropagator(int state_size)
    : n_(state_size),
      augmented_(Eigen::MatrixXd::Zero(state_size + 1, state_size + 1)),
      exponential_(state_size + 1, state_size + 1),
      next_(state_size) {
  if (state_size < 1) throw std::invalid_argument("HoldPropagator: state_size must be ≥ 1");
}

void HoldPropagator::advance(const Eigen::Ref<const Eigen::MatrixXd>& m,
                             const Eigen::Ref<const Eigen::VectorXd>& c, double t,
                             Eigen::Ref<Eigen::VectorXd> x) {
  if (m.rows() != n_ || m.cols() != n_ || c.size() != n_ || x.size() != n_) {
    throw std::invalid_argument("HoldPropagator: M must be " + std::to_string(n_) + "×" +
                                std::to_string(n_) + " and c, x of size " + std::to_string(n_));
  }
  if (!(t > 0.0)) throw std::invalid_argument("HoldPropagator: the interval must be positive");
  augmented_.topLeftCorner(n_, n_) = m * t;
  augmented_.topRightCorner(n_, 1) = c * t;
  detail::with_static_size<3, 4, 5, 7>(
      n_ + 1, [&](auto size) { exponentiate<size()>(augmented_, exponential_); });
  next_.noalias() = exponential_.topLeftCorner(n_, n_) * x;
  next_ += exponential_.topRightCorner(n_, 1);
  x = next_;
}

}  // namespace sdre
