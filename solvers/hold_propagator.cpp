#include "solvers/hold_propagator.hpp"

#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace sdre {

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
  exponential_ = augmented_.exp();
  next_.noalias() = exponential_.topLeftCorner(n_, n_) * x;
  next_ += exponential_.topRightCorner(n_, 1);
  x = next_;
}

}  // namespace sdre
