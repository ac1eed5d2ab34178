#include "core/nst_curve.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/polynomial_roots.hpp"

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
  // Monotone on the fit: the critical points of p (the sign changes of p') split the range into
  // pieces on which p is monotone; on none may max(0, p) fall by more than 1e-9 of the tension
  // scale (that allows rounding, not a real decrease).
  slope_coefficients_ = polynomial_derivative(c);
  if (!std::isfinite(polynomial(settings_.fit_max)) ||
      !std::isfinite(polynomial_slope(settings_.fit_max))) {
    std::ostringstream msg;
    msg << "NST curve: the polynomial overflows at the end of the fitted range, l = "
        << settings_.fit_max << " m (f_t = " << polynomial(settings_.fit_max)
        << " N); expected a range of elongations the fit is for";
    throw std::invalid_argument(msg.str());
  }
  std::vector<double> ends =
      polynomial_sign_changes(slope_coefficients_, settings_.fit_min, settings_.fit_max);
  ends.insert(ends.begin(), settings_.fit_min);
  ends.push_back(settings_.fit_max);
  const double scale = std::max(1.0, std::abs(polynomial(settings_.fit_max)));
  for (std::size_t i = 1; i < ends.size(); ++i) {
    const double from = std::max(0.0, polynomial(ends[i - 1]));
    const double to = std::max(0.0, polynomial(ends[i]));
    if (to < from - 1e-9 * scale) {
      std::ostringstream msg;
      msg << "NST curve: tension is not monotone on the fitted range: it decreases from " << from
          << " N at l = " << ends[i - 1] << " m to " << to << " N at l = " << ends[i] << " m";
      throw std::invalid_argument(msg.str());
    }
  }
  // Below a fit that starts above 0, the end-slope line must not carry tension at l = 0, where a
  // slack tendon has none: it would make the tension jump there.
  if (settings_.policy == OutOfRangePolicy::kEndSlope && settings_.fit_min > 0.0) {
    const TensionSample at_min = evaluate_polynomial(settings_.fit_min, TendonRegime::kInRange);
    const double at_zero = at_min.tension - at_min.stiffness * settings_.fit_min;
    if (at_zero > 1e-9 * scale) {
      std::ostringstream msg;
      msg << "NST curve: below the fitted range [" << settings_.fit_min << ", " << settings_.fit_max
          << "] m the end-slope policy continues the line through f_t = " << at_min.tension
          << " N with slope " << at_min.stiffness << " N/m, which is " << at_zero
          << " N at l = 0: the tension would jump at l = 0, where eq. 19 needs f_t(0) = 0; fit the "
             "curve from 0, or use out_of_range: polynomial";
      throw std::invalid_argument(msg.str());
    }
  }
  find_kinks();
}

void NstCurve::find_kinks() {
  // Where the tension switches between 0 and the polynomial: the sign changes of p where p is
  // what is evaluated.
  const double hi = settings_.fit_max;
  const bool line_below = settings_.policy == OutOfRangePolicy::kEndSlope && settings_.fit_min > 0;
  if (line_below) {
    // Below the fit the tension is the end-slope line, zero or less at l = 0 (the constructor):
    // it leaves zero where it crosses it. Inside the fit, p's own sign changes.
    const TensionSample at_min = evaluate_polynomial(settings_.fit_min, TendonRegime::kInRange);
    if (at_min.tension > 0.0 && at_min.stiffness > 0.0)
      kinks_.push_back(std::max(0.0, settings_.fit_min - at_min.tension / at_min.stiffness));
    const std::vector<double> changes =
        polynomial_sign_changes(settings_.coefficients, settings_.fit_min, hi);
    kinks_.insert(kinks_.end(), changes.begin(), changes.end());
  } else {
    // The sign changes of p on (1e-9 fit_max, fit_max) (p(0) may be a rounding away from 0), and
    // 0 itself when the tension rises from l = 0 at once.
    const double lo = hi * 1e-9;
    if (polynomial(lo) > 0.0 || polynomial_slope(0.0) > 0.0) kinks_.push_back(0.0);
    const std::vector<double> changes = polynomial_sign_changes(settings_.coefficients, lo, hi);
    kinks_.insert(kinks_.end(), changes.begin(), changes.end());
  }
  if (settings_.policy == OutOfRangePolicy::kEndSlope) {
    if (settings_.fit_min > 0.0) kinks_.push_back(settings_.fit_min);
    kinks_.push_back(settings_.fit_max);
  }
  std::sort(kinks_.begin(), kinks_.end());
  kinks_.erase(std::unique(kinks_.begin(), kinks_.end()), kinks_.end());
}

double NstCurve::polynomial(double elongation) const {
  return polynomial_value(settings_.coefficients, elongation);  // Horner
}

double NstCurve::polynomial_slope(double elongation) const {
  return polynomial_value(slope_coefficients_, elongation);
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
// Bisection on a monotone function over [lo, hi] with g(lo) < 0 <= g(hi), to rounding: the
// final bracket, across which g changes sign (where g jumps, the jump).
template <class Function>
std::pair<double, double> bisect(Function g, double lo, double hi) {
  // 2,200 halvings take any bracket of doubles down to rounding (2^2200 > 1e308 / 1e-308).
  for (int i = 0; i < 2200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return {lo, hi};
}
double middle(std::pair<double, double> bracket) { return 0.5 * (bracket.first + bracket.second); }
}  // namespace

double NstCurve::elongation_for_tension(double tension) const {
  const double lo = settings_.fit_min;
  const double hi = settings_.fit_max;
  const double f_hi = this->tension(hi);
  if (!(tension > 0.0) || tension < this->tension(lo) || tension > f_hi) {
    std::ostringstream msg;
    msg << "the tension " << tension << " N is not reached inside the NST's fitted range [" << lo
        << ", " << hi << "] m (tension there: " << this->tension(lo) << " to " << f_hi
        << " N); expected a positive tension in that span";
    throw std::invalid_argument(msg.str());
  }
  // The clipped curve is monotone on the fit (checked in the constructor): the last elongation
  // with zero tension is the start of the monotone branch.
  return middle(bisect([&](double l) { return this->tension(l) - tension; }, lo, hi));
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
      const auto [below, above] =
          bisect([&](double x) { return this->stiffness(x) - stiffness; }, previous_l, l);
      const auto misses = [&](double x) {
        return std::abs(this->stiffness(x) - stiffness) > 1e-6 * stiffness;
      };
      double found = 0.5 * (below + above);
      // A bracket that shrank onto l = 0 (a slope reached at once) has its middle round to 0,
      // which is slack; its upper end is on the slope.
      if (misses(found) && !misses(above)) found = above;
      // The slope is not continuous where the tension leaves zero: a target inside that jump is
      // bracketed by it, and reached nowhere.
      if (misses(found)) {
        std::ostringstream msg;
        msg << "tendon stiffness " << stiffness << " N/m is not reached on the NST: its slope "
            << "jumps from " << this->stiffness(below) << " to " << this->stiffness(above)
            << " N/m at l = " << found << " m, where the tension leaves zero";
        throw std::invalid_argument(msg.str());
      }
      return found;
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
