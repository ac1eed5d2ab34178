#include "solvers/hold_propagator.hpp"

#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "solvers/detail/balance.hpp"
#include "solvers/detail/static_size.hpp"

namespace sdre {
namespace {

template <class Matrix>
double norm1(const Matrix& a) {
  return a.cwiseAbs().colwise().sum().maxCoeff();
}

// e^G of the augmented matrix, on a fixed-size copy for the small state sizes (no allocation,
// unrolled products: 5 x 5 for the paper's 4 states). Eigen chooses the Padé degree and the number
// of squarings from ||G||_1, so G is first balanced, B = D^-1 G D with D = diag(2^k) (dgebal's
// scaling loop), where that lowers the norm; then e^G = D e^B D^-1, exactly, as D's entries are
// powers of 2. The paper's G has ||G||_1 ≈ 28 at T = 1 ms (velocity rows 10^4 times the angle
// rows): Padé 13 and 3 squarings; balanced ≈ 0.3: Padé 5 or 7 and none.
template <int kSize>
void exponentiate(const Eigen::MatrixXd& g, Eigen::MatrixXd& exponential) {
  constexpr int kRows = kSize > 0 ? kSize : Eigen::Dynamic;
  using Matrix = Eigen::Matrix<double, kRows, kRows>;
  using Vector = Eigen::Matrix<double, kRows, 1>;
  Matrix balanced = g;
  Vector scale(g.rows());
  if (detail::balance_scaling(balanced, scale) && norm1(balanced) < norm1(g)) {
    const Matrix e = balanced.exp();
    exponential = scale.asDiagonal() * e * scale.cwiseInverse().asDiagonal();
  } else {
    balanced = g;  // a NaN, or a similarity that does not lower the norm
    const Matrix e = balanced.exp();
    exponential = e;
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
