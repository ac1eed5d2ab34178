#include "solvers/detail/standard_2x2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sdre::detail {
namespace {

// LAPACK dlapy2: sqrt(x^2 + y^2) without overflow (NaN inputs are not passed here).
double hypot_lapack(double x, double y) {
  const double xa = std::abs(x), ya = std::abs(y);
  const double w = std::max(xa, ya), z = std::min(xa, ya);
  if (z == 0.0 || w > std::numeric_limits<double>::max()) return w;
  const double ratio = z / w;
  return w * std::sqrt(1.0 + ratio * ratio);
}

double sign(double magnitude, double of) { return std::copysign(std::abs(magnitude), of); }

}  // namespace

void standardise_2x2(double& a, double& b, double& c, double& d, double& rt1r, double& rt1i,
                     double& rt2r, double& rt2i, double& cs, double& sn) {
  constexpr double kMultiple = 4.0;
  // dlamch('S'), dlamch('P') = eps * radix, and dlanv2's safmn2 = 2^int(log2(safmin / eps) / 2).
  constexpr double kSafeMin = std::numeric_limits<double>::min();
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  static const double kSafeMin2 =
      std::pow(2.0, static_cast<int>(std::log(kSafeMin / kEps) / std::log(2.0) / 2.0));
  static const double kSafeMax2 = 1.0 / kSafeMin2;
  if (c == 0.0 || (b != 0.0 && a - d == 0.0 && std::signbit(b) != std::signbit(c))) {
    cs = 1.0;  // already standard: upper triangular, or a complex pair with equal diagonal
    sn = 0.0;
  } else if (b == 0.0) {  // swap rows and columns
    cs = 0.0;
    sn = 1.0;
    std::swap(a, d);
    b = -c;
    c = 0.0;
  } else {
    double temp = a - d;
    double p = 0.5 * temp;
    const double bcmax = std::max(std::abs(b), std::abs(c));
    const double bcmis = std::min(std::abs(b), std::abs(c)) * sign(1.0, b) * sign(1.0, c);
    double scale = std::max(std::abs(p), bcmax);
    double z = (p / scale) * p + (bcmax / scale) * bcmis;
    if (z >= kMultiple * kEps) {
      // Real eigenvalues: compute a and d.
      z = p + sign(std::sqrt(scale) * std::sqrt(z), p);
      a = d + z;
      d -= (bcmax / z) * bcmis;
      const double tau = hypot_lapack(c, z);
      cs = z / tau;
      sn = c / tau;
      b -= c;
      c = 0.0;
    } else {
      // Complex or (almost) equal real eigenvalues: make the diagonal entries equal.
      double sigma = b + c;
      for (int count = 1;; ++count) {
        scale = std::max(std::abs(temp), std::abs(sigma));
        if (scale >= kSafeMax2) {
          sigma *= kSafeMin2;
          temp *= kSafeMin2;
          if (count <= 20) continue;
        }
        if (scale <= kSafeMin2) {
          sigma *= kSafeMax2;
          temp *= kSafeMax2;
          if (count <= 20) continue;
        }
        break;
      }
      p = 0.5 * temp;
      double tau = hypot_lapack(sigma, temp);
      cs = std::sqrt(0.5 * (1.0 + std::abs(sigma) / tau));
      sn = -(p / (tau * cs)) * sign(1.0, sigma);
      // [aa bb; cc dd] = [a b; c d] [cs -sn; sn cs]
      const double aa = a * cs + b * sn, bb = -a * sn + b * cs;
      const double cc = c * cs + d * sn, dd = -c * sn + d * cs;
      // [a b; c d] = [cs sn; -sn cs] [aa bb; cc dd]
      a = aa * cs + cc * sn;
      b = bb * cs + dd * sn;
      c = -aa * sn + cc * cs;
      d = -bb * sn + dd * cs;
      temp = 0.5 * (a + d);
      a = temp;
      d = temp;
      if (c != 0.0) {
        if (b != 0.0) {
          if (std::signbit(b) == std::signbit(c)) {
            // Real eigenvalues: reduce to upper triangular form.
            const double sab = std::sqrt(std::abs(b)), sac = std::sqrt(std::abs(c));
            p = sign(sab * sac, c);
            tau = 1.0 / std::sqrt(std::abs(b + c));
            a = temp + p;
            d = temp - p;
            b -= c;
            c = 0.0;
            const double cs1 = sab * tau, sn1 = sac * tau;
            temp = cs * cs1 - sn * sn1;
            sn = cs * sn1 + sn * cs1;
            cs = temp;
          }
        } else {
          b = -c;
          c = 0.0;
          temp = cs;
          cs = -sn;
          sn = temp;
        }
      }
    }
  }
  rt1r = a;
  rt2r = d;
  if (c == 0.0) {
    rt1i = 0.0;
    rt2i = 0.0;
  } else {
    rt1i = std::sqrt(std::abs(b)) * std::sqrt(std::abs(c));
    rt2i = -rt1i;
  }
}

}  // namespace sdre::detail
