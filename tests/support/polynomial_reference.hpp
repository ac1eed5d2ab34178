#pragma once
// Brute-force references for the exact polynomial checks of core/polynomial_roots and
// core/nst_curve: polynomials built from known roots, and dense grids.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sdre::test {

// a Π (x − r)^m over (r, m), as ascending coefficients.
inline std::vector<double> polynomial_from_roots(double a,
                                                 const std::vector<std::pair<double, int>>& roots) {
  std::vector<double> c{a};
  for (const auto& [root, multiplicity] : roots) {
    for (int k = 0; k < multiplicity; ++k) {
      std::vector<double> next(c.size() + 1, 0.0);
      for (std::size_t j = 0; j < c.size(); ++j) {
        next[j + 1] += c[j];
        next[j] -= root * c[j];
      }
      c = next;
    }
  }
  return c;
}

inline double horner(const std::vector<double>& c, double x) {
  double value = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) value = value * x + c[k];
  return value;
}

// The sign of p(x) where the rounding of Horner's rule cannot have decided it (|p| above the
// error bound 2 d ε Σ|c_k||x|^k, doubled), else 0.
inline int reliable_sign(const std::vector<double>& c, double x) {
  const double value = horner(c, x);
  double magnitude = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) magnitude = magnitude * std::abs(x) + std::abs(c[k]);
  const double bound =
      4.0 * static_cast<double>(c.size()) * std::numeric_limits<double>::epsilon() * magnitude;
  if (std::abs(value) <= bound) return 0;
  return value > 0.0 ? 1 : -1;
}

// Checks claimed sign changes of p on (lo, hi) against a grid of n + 1 points: between two
// consecutive grid points whose sign rounding cannot have decided, the number of claimed changes
// must be odd exactly when the signs differ. Returns "" or what disagrees.
inline std::string sign_change_mismatch(const std::vector<double>& c, double lo, double hi,
                                        const std::vector<double>& claimed, int n) {
  double previous_x = 0.0;
  int previous_sign = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = i == n ? hi : lo + (hi - lo) * i / n;
    const int sign = reliable_sign(c, x);
    if (sign == 0) continue;
    if (previous_sign != 0) {
      int count = 0;
      for (double r : claimed) count += static_cast<int>(r > previous_x && r <= x);
      if ((count % 2 == 1) != (sign != previous_sign)) {
        std::ostringstream msg;
        msg.precision(17);
        msg << count << " claimed sign changes in (" << previous_x << ", " << x
            << "] where p goes from sign " << previous_sign << " to " << sign;
        return msg.str();
      }
    }
    previous_x = x;
    previous_sign = sign;
  }
  return "";
}

// The largest fall of max(0, p) over a run of decreasing values on a grid of n + 1 points of
// [lo, hi]: the grid check of monotonicity with the resolution of the grid.
inline double dense_grid_largest_fall(const std::vector<double>& c, double lo, double hi, int n) {
  double largest = 0.0;
  double run_start = std::max(0.0, horner(c, lo));
  double previous = run_start;
  for (int i = 1; i <= n; ++i) {
    const double f = std::max(0.0, horner(c, i == n ? hi : lo + (hi - lo) * i / n));
    if (f >= previous) run_start = f;  // a decreasing run ends (rounding-level rises end it too)
    largest = std::max(largest, run_start - f);
    previous = f;
  }
  return largest;
}

}  // namespace sdre::test
