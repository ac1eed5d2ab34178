#pragma once
// Exact isolation of the real sign changes of a polynomial on an interval, for the checks of the
// NST curve (core/nst_curve). The critical points of p (the sign changes of p', found the same way
// one degree lower) split [lo, hi] into pieces on which p is monotone, so each piece holds at most
// one sign change of p, bracketed by the values at its ends and bisected to adjacent doubles. The
// recursion runs down to a linear polynomial: a degree-d polynomial costs O(d²) evaluations plus
// one bisection (at most ~2,100 halvings, ~60 for an interval of one binade) per sign change.
#include <vector>

namespace sdre {

// Σ c[k] x^k by Horner's rule.
double polynomial_value(const std::vector<double>& coefficients, double x);

// The coefficients of the derivative: (k + 1) c[k + 1]; empty for a constant.
std::vector<double> polynomial_derivative(const std::vector<double>& coefficients);

// The points of the open interval (lo, hi) where the polynomial Σ c[k] x^k changes sign — its
// real roots of odd multiplicity — sorted, each one of the two adjacent doubles that bracket the
// sign change (the one with the smaller |p|). A root of even multiplicity (p touches zero without
// crossing it) is not a sign change; a root at lo or hi is not inside. Sign changes are those of
// p evaluated in double precision: near a multiple root, where rounding decides the sign, a
// crossing can come out as three close ones. Requires finite lo < hi and finite coefficients.
std::vector<double> polynomial_sign_changes(const std::vector<double>& coefficients, double lo,
                                            double hi);

}  // namespace sdre
