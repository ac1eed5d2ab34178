#include "solvers/detail/balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/detail/static_size.hpp"

namespace sdre::detail {
namespace {

// ||v||_2 and max |v_i| of n entries with stride. ||v||_2 is the plain sum of squares in order
// where every nonzero entry is in the range where reference BLAS's dnrm2 (Blue's algorithm) sums
// them unscaled, and so has the same bits; scaled by the largest entry otherwise.
template <int kN>
void norms(const double* v, Eigen::Index runtime_n, Eigen::Index stride, double& norm2,
           double& largest) {
  const Eigen::Index n = kN > 0 ? kN : runtime_n;
  constexpr double kSmall = 0x1p-511;  // dnrm2's tsml and tbig
  constexpr double kBig = 0x1p486;
  double sum = 0.0, big = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = std::abs(v[i * stride]);
    sum += x * x;
    big = std::max(big, x);
    if (x != 0.0) smallest = std::min(smallest, x);
  }
  largest = big;
  if ((smallest > kSmall && big < kBig) || big == 0.0) {
    norm2 = std::sqrt(sum);
    return;
  }
  sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = v[i * stride] / big;
    sum += x * x;
  }
  norm2 = big * std::sqrt(sum);
}

// kN > 0: the size, known at compile time (detail/static_size.hpp); the norms' loops unrolled.
template <int kN>
bool balance_kernel(double* a, Eigen::Index runtime_n, Eigen::Index ld,
                    Eigen::Ref<Eigen::VectorXd> scale) {
  const Eigen::Index n = kN > 0 ? kN : runtime_n;
  constexpr double kRadix = 2.0;    // dgebal's SCLFAC
  constexpr double kFactor = 0.95;  // a scaling must reduce c + r by 5 %
  // dlamch('S') / dlamch('P'): the smallest number whose reciprocal does not overflow, over
  // eps * radix (= 2^-52, numeric_limits' epsilon).
  constexpr double kMin1 =
      std::numeric_limits<double>::min() / std::numeric_limits<double>::epsilon();
  constexpr double kMax1 = 1.0 / kMin1;
  constexpr double kMin2 = kMin1 * kRadix;
  constexpr double kMax2 = 1.0 / kMin2;
  bool converged = false;
  while (!converged) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double* column = a + i * ld;
      double* row = a + i;
      double c = 0, ca = 0, r = 0, ra = 0;
      norms<kN>(column, n, 1, c, ca);
      norms<kN>(row, n, ld, r, ra);
      if (c == 0.0 || r == 0.0) continue;
      if (std::isnan(c + ca + r + ra)) return false;
      double g = r / kRadix;
      double f = 1.0;
      const double s = c + r;
      while (c < g && std::max({f, c, ca}) < kMax2 && std::min({r, g, ra}) > kMin2) {
        f *= kRadix;
        c *= kRadix;
        ca *= kRadix;
        r /= kRadix;
        g /= kRadix;
        ra /= kRadix;
      }
      g = c / kRadix;
      while (g >= r && std::max(r, ra) < kMax2 && std::min({f, c, g, ca}) > kMin2) {
        f /= kRadix;
        c /= kRadix;
        g /= kRadix;
        ca /= kRadix;
        r *= kRadix;
        ra *= kRadix;
      }
      if (c + r >= kFactor * s) continue;
      if (f < 1.0 && scale(i) < 1.0 && f * scale(i) <= kMin1) continue;
      if (f > 1.0 && scale(i) > 1.0 && scale(i) >= kMax1 / f) continue;
      scale(i) *= f;
      converged = false;
      const double inverse = 1.0 / f;
      for (Eigen::Index j = 0; j < n; ++j) row[j * ld] *= inverse;
      for (Eigen::Index k = 0; k < n; ++k) column[k] *= f;
    }
  }
  return true;
}

}  // namespace

bool balance_scaling(Eigen::Ref<Eigen::MatrixXd> m, Eigen::Ref<Eigen::VectorXd> scale) {
  scale.setOnes();
  bool ok = false;
  // The Hamiltonians of n = 2, 3, 4 states.
  with_static_size<4, 6, 8>(static_cast<int>(m.rows()), [&](auto size) {
    ok = balance_kernel<decltype(size)::value>(m.data(), m.rows(), m.outerStride(), scale);
  });
  return ok;
}

}  // namespace sdre::detail
