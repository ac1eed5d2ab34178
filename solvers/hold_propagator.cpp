#include "solvers/hold_propagator.hpp"

#include <Eigen/LU>
#include <array>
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

// Higham (2005), table 2.3: the largest ||B||_1 for which the [m/m] Padé approximant r_m(B) is
// e^B to double precision, m = 3, 5, 7, 9 (the thresholds of Eigen's MatrixExponential too).
constexpr std::array<double, 4> kTheta = {1.495585217958292e-2, 2.539398330063230e-1,
                                          9.504178996162932e-1, 2.097847961257068e0};
// b_0 .. b_m of p_m(B) = Σ b_j B^j; the denominator is q_m(B) = p_m(-B).
constexpr std::array<std::array<double, 10>, 4> kPade = {{
    {120.0, 60.0, 12.0, 1.0},
    {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0},
    {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0},
    {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0, 2162160.0, 110880.0,
     3960.0, 90.0, 1.0},
}};

// w ← e^G w for the augmented matrix G, on fixed-size copies for the small state sizes (no
// allocation, unrolled products: 5 x 5 for the paper's 4 states).
//
// The Padé degree and the number of squarings follow from ||G||_1, so G is first balanced,
// B = D^-1 G D with D = diag(2^k) (dgebal's scaling loop), where that lowers the norm; then
// e^G w = D e^B D^-1 w exactly, as D's entries are powers of 2. The paper's G has ||G||_1 ≈ 28 at
// T = 1 ms (velocity rows 10^4 times the angle rows): Padé 13 and 3 squarings; balanced ≈ 0.3.
// The balancing starts from the previous interval's D (`scale`): successive hold matrices are
// alike, and the loop then has little or nothing left to do.
//
// Where ||B||_1 ≤ θ_9 (no squaring), e^B w = q_m(B)^-1 p_m(B) w: with V the even and U the odd
// terms of p_m, one LU solve of (V - U) with the one right-hand side (V + U) w, and e^B itself is
// never formed. Otherwise Eigen's scaling and squaring forms e^B.
template <int kSize>
void exponential_times(const Eigen::MatrixXd& g, Eigen::VectorXd& scale, Eigen::VectorXd& w) {
  constexpr int kRows = kSize > 0 ? kSize : Eigen::Dynamic;
  using Matrix = Eigen::Matrix<double, kRows, kRows>;
  using Vector = Eigen::Matrix<double, kRows, 1>;
  Matrix b = scale.cwiseInverse().asDiagonal() * g * scale.asDiagonal();
  Vector step(g.rows());
  if (detail::balance_scaling(b, step) && norm1(b) < norm1(g)) {
    scale.array() *= step.array();
  } else {  // a NaN, or a similarity that does not lower the norm
    b = g;
    scale.setOnes();
  }
  Vector v = scale.cwiseInverse().asDiagonal() * w;
  const double norm = norm1(b);
  std::size_t degree = 0;
  while (degree < kTheta.size() && !(norm <= kTheta[degree])) ++degree;
  if (degree == kTheta.size()) {
    const Matrix e = b.exp();
    v = (e * v).eval();
  } else {
    const std::array<double, 10>& p = kPade[degree];
    const std::size_t m = 3 + 2 * degree;
    const Matrix b2 = b * b;
    Matrix even = p[2] * b2, odd = p[3] * b2, power = b2;
    even.diagonal().array() += p[0];
    odd.diagonal().array() += p[1];
    for (std::size_t j = 4; j < m; j += 2) {
      power = (power * b2).eval();
      even += p[j] * power;
      odd += p[j + 1] * power;
    }
    const Matrix u = b * odd;
    const Vector numerator = (even + u) * v;
    const Matrix denominator = even - u;
    v = denominator.partialPivLu().solve(numerator);
  }
  w = scale.asDiagonal() * v;
}

}  // namespace

HoldPropagator::HoldPropagator(int state_size)
    : n_(state_size),
      augmented_(Eigen::MatrixXd::Zero(state_size + 1, state_size + 1)),
      scale_(Eigen::VectorXd::Ones(state_size + 1)),
      augmented_state_(state_size + 1) {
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
  augmented_state_ << x, 1.0;  // [x(T); 1] = e^G [x(0); 1]
  detail::with_static_size<3, 4, 5, 7>(
      n_ + 1, [&](auto size) { exponential_times<size()>(augmented_, scale_, augmented_state_); });
  x = augmented_state_.head(n_);
}

}  // namespace sdre
