#include "core/polynomial_roots.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace sdre {
namespace {

// NaN (an overflow: inf - inf) counts as zero: it never brackets a sign change.
int sign_of(double value) {
  if (value > 0.0) return 1;
  if (value < 0.0) return -1;
  return 0;
}

void trim(std::vector<double>& c) {
  while (!c.empty() && c.back() == 0.0) c.pop_back();
}

// Scaled so that the largest |c[k]| is 1, without trailing zeros: the same roots, and the
// derivatives of a high degree (k! growth) cannot overflow.
std::vector<double> normalised(std::vector<double> c) {
  double largest = 0.0;
  for (double ck : c) largest = std::max(largest, std::abs(ck));
  if (largest > 0.0) {
    for (double& ck : c) ck /= largest;
  }
  trim(c);
  return c;
}

// The sign change of q on [a, b], where q is monotone, q(a) has the sign sign_a and q(b) not:
// halved until a and b are adjacent doubles (at most ~2,100 halvings from [-max, max]).
double bisect(const std::vector<double>& q, double a, double b, int sign_a) {
  constexpr int kMaxHalvings = 2200;
  double qa = polynomial_value(q, a);
  double qb = polynomial_value(q, b);
  for (int i = 0; i < kMaxHalvings; ++i) {
    const double mid = 0.5 * a + 0.5 * b;  // no overflow of b - a
    if (!(mid > a && mid < b)) break;
    const double q_mid = polynomial_value(q, mid);
    if (sign_of(q_mid) == sign_a) {
      a = mid;
      qa = q_mid;
    } else {
      b = mid;
      qb = q_mid;
    }
  }
  return std::abs(qa) <= std::abs(qb) ? a : b;
}

// The sign changes of q on (lo, hi), given its critical points there (sorted): between two
// consecutive breakpoints q is monotone, so a change of sign between them is one crossing. A
// breakpoint where q is exactly zero and whose neighbours differ in sign is the crossing itself.
std::vector<double> crossings(const std::vector<double>& q, double lo, double hi,
                              const std::vector<double>& critical) {
  std::vector<double> breakpoints;
  breakpoints.reserve(critical.size() + 2);
  breakpoints.push_back(lo);
  breakpoints.insert(breakpoints.end(), critical.begin(), critical.end());
  breakpoints.push_back(hi);
  std::vector<double> found;
  std::size_t last = 0;  // the last breakpoint with a nonzero sign, if last_sign != 0
  int last_sign = 0;
  for (std::size_t i = 0; i < breakpoints.size(); ++i) {
    const int sign = sign_of(polynomial_value(q, breakpoints[i]));
    if (sign == 0) continue;
    if (last_sign != 0 && sign != last_sign) {
      found.push_back(last + 1 == i ? bisect(q, breakpoints[last], breakpoints[i], last_sign)
                                    : breakpoints[last + 1]);
    }
    last = i;
    last_sign = sign;
  }
  // Inside the open interval, once each (two brackets share an end).
  found.erase(
      std::remove_if(found.begin(), found.end(), [&](double x) { return x <= lo || x >= hi; }),
      found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

}  // namespace

double polynomial_value(const std::vector<double>& coefficients, double x) {
  double value = 0.0;
  for (std::size_t k = coefficients.size(); k-- > 0;) value = value * x + coefficients[k];
  return value;
}

std::vector<double> polynomial_derivative(const std::vector<double>& coefficients) {
  std::vector<double> derivative;
  for (std::size_t k = 1; k < coefficients.size(); ++k) {
    derivative.push_back(static_cast<double>(k) * coefficients[k]);
  }
  return derivative;
}

std::vector<double> polynomial_sign_changes(const std::vector<double>& coefficients, double lo,
                                            double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::invalid_argument("polynomial_sign_changes: the interval must be finite");
  }
  if (!std::all_of(coefficients.begin(), coefficients.end(),
                   [](double ck) { return std::isfinite(ck); })) {
    throw std::invalid_argument("polynomial_sign_changes: the coefficients must be finite");
  }
  if (!(lo < hi)) return {};
  // p, p', p'', ... down to a linear polynomial; the derivatives scaled (same roots).
  std::vector<std::vector<double>> chain{coefficients};
  trim(chain.front());
  while (chain.back().size() > 2) {
    chain.push_back(normalised(polynomial_derivative(normalised(chain.back()))));
  }
  // From the linear one (monotone on the whole interval) up: the sign changes of each are the
  // critical points of the one above it.
  std::vector<double> changes;
  for (std::size_t k = chain.size(); k-- > 0;) changes = crossings(chain[k], lo, hi, changes);
  return changes;
}

}  // namespace sdre
