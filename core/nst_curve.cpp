#include "core/nst_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace sdre {

std::string to_string(OutOfRangePolicy policy) {
  switch (policy) {
    case OutOfRangePolicy::kEndSlope:
      return "end-slope";
    case OutOfRangePolicy::kPolynomial:
      return "polynomial";
  }
  return "unknown";
}

OutOfRangePolicy out_of_range_policy_from_string(const std::string& name) {
  if (name == "end-slope") return OutOfRangePolicy::kEndSlope;
  if (name == "polynomial") return OutOfRangePolicy::kPolynomial;
  throw std::invalid_argument("unknown out-of-range policy '" + name +
                              "': expected 'end-slope' or 'polynomial'");
}

void TendonRegimeCounts::add(TendonRegime regime) {
  switch (regime) {
    case TendonRegime::kSlack:
      ++slack;
      break;
    case TendonRegime::kClipped:
      ++clipped;
      break;
    case TendonRegime::kBelowRange:
    case TendonRegime::kAboveRange:
      ++out_of_range;
      break;
    case TendonRegime::kInRange:
      break;
  }
}

NstCurve::NstCurve(NstCurveSettings settings) : settings_(std::move(settings)) {
  const auto& c = settings_.coefficients;
  if (c.empty()) throw std::invalid_argument("NST curve: 'coefficients' must not be empty");
  for (double ck : c) {
    if (!std::isfinite(ck)) throw std::invalid_argument("NST curve: coefficients must be finite");
  }
  if (!std::isfinite(settings_.fit_min) || !std::isfinite(settings_.fit_max) ||
      settings_.fit_min < 0.0 || settings_.fit_max <= settings_.fit_min) {
    std::ostringstream msg;
    msg << "NST curve: 'fitted_range' must satisfy 0 <= min < max, got [" << settings_.fit_min
        << ", " << settings_.fit_max << "]";
    throw std::invalid_argument(msg.str());
  }
  if (std::abs(c[0]) > 1e-12) {
    throw std::invalid_argument("NST curve: f_t(0) must be 0 (eq. 19), got constant coefficient " +
                                std::to_string(c[0]));
  }
  // Monotone on the fit: checked on a fine grid of the clipped curve (a tolerance of 1e-9 of the
  // tension scale allows rounding, not a real decrease).
  constexpr int kGrid = 20000;
  double previous = std::max(0.0, polynomial(settings_.fit_min));
  const double scale = std::max(1.0, std::abs(polynomial(settings_.fit_max)));
  for (int i = 1; i <= kGrid; ++i) {
    const double l = settings_.fit_min + (settings_.fit_max - settings_.fit_min) * i / kGrid;
    const double f = std::max(0.0, polynomial(l));
    if (f < previous - 1e-9 * scale) {
      std::ostringstream msg;
      msg << "NST curve: tension is not monotone on the fitted range: it decreases from "
          << previous << " N to " << f << " N at l = " << l << " m";
      throw std::invalid_argument(msg.str());
    }
    previous = f;
  }
  find_kinks();
}

void NstCurve::find_kinks() {
  // Where max(0, p) switches between 0 and p: sign changes of p on (0, fit_max], located on a
  // grid and refined by bisection; plus 0 itself when the tension rises from l = 0 at once.
  const double hi = settings_.fit_max;
  constexpr int kGrid = 20000;
  if (polynomial(hi * 1e-9) > 0.0 || polynomial_slope(0.0) > 0.0) kinks_.push_back(0.0);
  double previous_l = 0.0;
  double previous = polynomial(hi * 1e-9);
  for (int i = 1; i <= kGrid; ++i) {
    const double l = hi * i / kGrid;
    const double p = polynomial(l);
    if ((previous <= 0.0) != (p <= 0.0)) {
      double a = previous_l, b = l;
      for (int k = 0; k < 200 && b - a > 1e-15 * hi; ++k) {
        const double mid = 0.5 * (a + b);
        ((polynomial(mid) <= 0.0) == (previous <= 0.0) ? a : b) = mid;
      }
      kinks_.push_back(0.5 * (a + b));
    }
    previous_l = l;
    previous = p;
  }
  if (settings_.policy == OutOfRangePolicy::kEndSlope) {
    if (settings_.fit_min > 0.0) kinks_.push_back(settings_.fit_min);
    kinks_.push_back(settings_.fit_max);
  }
  std::sort(kinks_.begin(), kinks_.end());
}

double NstCurve::polynomial(double elongation) const {
  const auto& c = settings_.coefficients;
  return std::accumulate(c.rbegin(), c.rend(), 0.0, [elongation](double value, double ck) {
    return value * elongation + ck;  // Horner
  });
}

double NstCurve::polynomial_slope(double elongation) const {
  double value = 0.0;
  const auto& c = settings_.coefficients;
  for (std::size_t k = c.size() - 1; k >= 1; --k)
    value = value * elongation + static_cast<double>(k) * c[k];
  return value;
}

double NstCurve::polynomial_curvature(double elongation) const {
  double value = 0.0;
  const auto& c = settings_.coefficients;
  for (std::size_t k = c.size() - 1; k >= 2; --k) {
    value = value * elongation + static_cast<double>(k * (k - 1)) * c[k];
  }
  return value;
}

TensionSample NstCurve::evaluate_polynomial(double elongation, TendonRegime regime) const {
  const double f = polynomial(elongation);
  if (f <= 0.0)
    return {0.0, 0.0, regime == TendonRegime::kInRange ? TendonRegime::kClipped : regime};
  return {f, polynomial_slope(elongation), regime};
}

TensionSample NstCurve::evaluate(double elongation) const {
  if (!(elongation > 0.0))
    return {0.0, 0.0, TendonRegime::kSlack};  // also NaN: no tension, flagged slack
  const bool below = elongation < settings_.fit_min;
  const bool above = elongation > settings_.fit_max;
  if (!below && !above) return evaluate_polynomial(elongation, TendonRegime::kInRange);
  const TendonRegime regime = below ? TendonRegime::kBelowRange : TendonRegime::kAboveRange;
  if (settings_.policy == OutOfRangePolicy::kPolynomial)
    return evaluate_polynomial(elongation, regime);
  const double end = below ? settings_.fit_min : settings_.fit_max;
  const TensionSample at_end = evaluate_polynomial(end, regime);
  const double f = at_end.tension + at_end.stiffness * (elongation - end);
  if (f <= 0.0) return {0.0, 0.0, regime};
  return {f, at_end.stiffness, regime};
}

double NstCurve::curvature(double elongation) const {
  const TensionSample s = evaluate(elongation);
  if (s.tension <= 0.0) return 0.0;
  if (s.out_of_range() && settings_.policy == OutOfRangePolicy::kEndSlope) return 0.0;
  return polynomial_curvature(elongation);
}

namespace {
// Bisection on a monotone function over [lo, hi] with g(lo) < 0 <= g(hi), to rounding.
template <class Function>
double bisect(Function g, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double NstCurve::elongation_for_tension(double tension) const {
  const double lo = settings_.fit_min;
  const double hi = settings_.fit_max;
  const double f_hi = this->tension(hi);
  if (!(tension > 0.0) || tension > f_hi) {
    std::ostringstream msg;
    msg << "bias tension " << tension << " N is not reached inside the NST's fitted range [" << lo
        << ", " << hi << "] m (tension there: " << this->tension(lo) << " to " << f_hi
        << " N); expected a positive tension in that span";
    throw std::invalid_argument(msg.str());
  }
  // The clipped curve is monotone on the fit (checked in the constructor): the last elongation
  // with zero tension is the start of the monotone branch.
  return bisect([&](double l) { return this->tension(l) - tension; }, lo, hi);
}

double NstCurve::elongation_for_stiffness(double stiffness) const {
  const double lo = settings_.fit_min;
  const double hi = settings_.fit_max;
  // Scan for the first crossing of the slope from below, then bisect inside that cell.
  constexpr int kGrid = 2000;  // 6 µm cells on a 12 mm fit; the crossing is then bisected
  double previous_l = lo;
  double previous = this->stiffness(lo) - stiffness;
  for (int i = 1; i <= kGrid; ++i) {
    const double l = lo + (hi - lo) * i / kGrid;
    const double g = this->stiffness(l) - stiffness;
    if (previous < 0.0 && g >= 0.0) {
      return bisect([&](double x) { return this->stiffness(x) - stiffness; }, previous_l, l);
    }
    previous_l = l;
    previous = g;
  }
  std::ostringstream msg;
  msg << "tendon stiffness " << stiffness << " N/m is not reached inside the NST's fitted range ["
      << lo << ", " << hi << "] m (slope there up to " << this->stiffness(hi) << " N/m)";
  throw std::invalid_argument(msg.str());
}

}  // namespace sdre
