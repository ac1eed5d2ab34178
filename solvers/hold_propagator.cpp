#include "solvers/hold_propagator.hpp"

#include <algorithm>
#include <limits>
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

// The Taylor series of e^B v is summed while ||B||_1 is at most this (the paper's balanced hold
// matrices: 0.3-0.4, 9 to 11 terms); beyond it Eigen's scaling and squaring forms e^B (Padé 13).
constexpr double kTaylorMaxNorm = 2.0;
// With ||B||_1 <= 2 the series is below rounding normwise after 25 terms (2^k / k! < 2^-53 e^-2);
// the componentwise test below may ask for more, and this many are then summed.
constexpr int kTaylorMaxTerms = 40;
// Balancing is redone when the previous interval's D leaves ||B||_1 above this.
constexpr double kRebalanceNorm = 0.5;

// w <- e^G w for the augmented matrix G, on fixed-size copies for the small state sizes (no
// allocation, unrolled products: 5 x 5 for the paper's 4 states).
//
// The work grows with ||G||_1, so G is first balanced, B = D^-1 G D with D = diag(2^k) (dgebal's
// scaling loop), where that lowers the norm; then e^G w = D e^B D^-1 w exactly, as D's entries are
// powers of 2. The paper's G has ||G||_1 ≈ 28 at T = 1 ms (velocity rows 10^4 times the angle
// rows); balanced ≈ 0.3. Successive hold matrices are alike, so the previous interval's D is kept
// while it leaves ||B||_1 <= kRebalanceNorm, and the balancing otherwise starts from it.
//
// Where ||B||_1 <= kTaylorMaxNorm, e^B v = Σ_k B^k v / k! is summed term by term, each a
// matrix-vector product (Al-Mohy & Higham 2011's expmv, here without its substeps), and e^B is
// never formed. The sum stops when what is left is below rounding in every component, relative to
// s = |v| + |B| |v| (the size of the result's components; a test of the whole vector would leave
// a small component, e.g. an angle beside the augmented 1, wrong in its last digits). The bound:
// with θ = ||B||_1, r_i the 1-norm of row i of B and ρ = θ / (k + 1) < 1, the terms after the k-th
// add at most r_i ||term_k||_1 / ((k + 1)(1 - ρ)) to component i, since each is B times a vector
// of 1-norm at most ρ^j ||term_k||_1 / (k + 1) (j = 0, 1, ...). A zero row (the augmented one)
// gets nothing.
template <int kSize>
void exponential_times(const Eigen::MatrixXd& g, Eigen::VectorXd& scale, Eigen::VectorXd& w) {
  constexpr int kRows = kSize > 0 ? kSize : Eigen::Dynamic;
  using Matrix = Eigen::Matrix<double, kRows, kRows>;
  using Vector = Eigen::Matrix<double, kRows, 1>;
  Matrix b = scale.cwiseInverse().asDiagonal() * g * scale.asDiagonal();
  double norm = norm1(b);
  if (!(norm <= kRebalanceNorm)) {
    Vector step(g.rows());
    if (detail::balance_scaling(b, step) && norm1(b) < norm1(g)) {
      scale.array() *= step.array();
    } else {  // a NaN, or a similarity that does not lower the norm
      b = g;
      scale.setOnes();
    }
    norm = norm1(b);
  }
  Vector v = scale.cwiseInverse().asDiagonal() * w;
  if (norm <= kTaylorMaxNorm) {
    constexpr double kUnitRoundoff = 0x1p-53;
    const Matrix magnitude = b.cwiseAbs();
    const Vector rows = magnitude.rowwise().sum();                // r_i
    const Vector size = v.cwiseAbs() + magnitude * v.cwiseAbs();  // s_i
    double allowance = std::numeric_limits<double>::infinity();   // min s_i / r_i
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (rows(i) > 0.0) allowance = std::min(allowance, size(i) / rows(i));
    allowance *= kUnitRoundoff;
    Vector term = v;
    for (int k = 1; k <= kTaylorMaxTerms; ++k) {
      term = (b * term / k).eval();  // B^k v / k!
      v += term;
      const double rho = norm / (k + 1);
      if (rho < 1.0 && term.template lpNorm<1>() <= allowance * (k + 1) * (1.0 - rho)) break;
    }
  } else {  // also a NaN: e^B of it is NaN, which the caller reports
    const Matrix e = b.exp();
    v = (e * v).eval();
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
