#pragma once
// The force-elongation curve of a nonlinear spring tensioner (NST), paper eq. (19):
// f_t(l) is monotone, f_t >= 0 and f_t(0) = 0. The curve is data: a polynomial fitted over a
// range of elongations. Outside that fit the polynomial means nothing, so what happens there is an
// explicit policy, and every evaluation outside it is reported (regime) so runs can count it.
#include <cstdint>
#include <string>
#include <vector>

namespace sdre {

enum class OutOfRangePolicy {
  kEndSlope,    // continue linearly with the value and slope at the nearest end of the fit
  kPolynomial,  // evaluate the polynomial anyway (the paper's implicit choice)
};

std::string to_string(OutOfRangePolicy policy);
// Throws std::invalid_argument naming the accepted spellings ("end-slope", "polynomial").
OutOfRangePolicy out_of_range_policy_from_string(const std::string& name);

enum class TendonRegime : std::uint8_t {
  kSlack,       // l <= 0: a tendon cannot push, tension 0
  kClipped,     // 0 < l and the polynomial dips below zero (fit artefact near l = 0): tension 0
  kInRange,     // inside the fitted range
  kBelowRange,  // 0 < l < fitted minimum
  kAboveRange,  // l > fitted maximum
};

struct TensionSample {
  double tension = 0.0;    // f_t(l) [N]
  double stiffness = 0.0;  // d f_t / d l [N/m], consistent with `tension` (0 where clipped)
  TendonRegime regime = TendonRegime::kInRange;
  bool out_of_range() const {
    return regime == TendonRegime::kBelowRange || regime == TendonRegime::kAboveRange;
  }
};

struct NstCurveSettings {
  // c[k] multiplies l^k: f(l) = c0 + c1 l + ... [N, l in m]. c0 should be 0 (eq. 19).
  std::vector<double> coefficients;
  double fit_min = 0.0;  // fitted elongation range [m]
  double fit_max = 0.0;
  OutOfRangePolicy policy = OutOfRangePolicy::kEndSlope;
};

class NstCurve {
 public:
  // Validates: at least one coefficient, all finite, 0 <= fit_min < fit_max, f(0) = 0 within
  // 1e-12 N, max(0, f) non-decreasing on the fitted range, and, for a fit from fit_min > 0 under
  // the end-slope policy, a line below it that is not positive at l = 0 (else the tension would
  // jump there). Throws std::invalid_argument.
  explicit NstCurve(NstCurveSettings settings);

  TensionSample evaluate(double elongation) const;
  double tension(double elongation) const { return evaluate(elongation).tension; }
  double stiffness(double elongation) const { return evaluate(elongation).stiffness; }
  // Second derivative of the polynomial (where it is used); 0 where the tension is linear or 0.
  double curvature(double elongation) const;

  // Elongation with f_t(l) = tension on the monotone branch inside the fitted range.
  // Throws std::invalid_argument if the tension is not reached inside the fit.
  double elongation_for_tension(double tension) const;
  // Elongation with f_t'(l) = stiffness on the fitted range (first crossing from the low end,
  // where the slope is increasing). Throws std::invalid_argument if there is none, also when the
  // target lies inside the jump of the slope where the tension leaves zero.
  double elongation_for_stiffness(double stiffness) const;

  // Elongations where the tension is not smooth (sorted): where it leaves zero (0, or the end of
  // the clipped dip) and, under the end-slope policy, the ends of the fitted range. An integrator
  // restarts at these (root finding on l_i − kink) instead of stepping across them.
  const std::vector<double>& kinks() const { return kinks_; }

  const NstCurveSettings& settings() const { return settings_; }
  double polynomial(double elongation) const;
  double polynomial_slope(double elongation) const;

 private:
  double polynomial_curvature(double elongation) const;
  void find_kinks();
  TensionSample evaluate_polynomial(double elongation, TendonRegime regime) const;
  NstCurveSettings settings_;
  std::vector<double> slope_coefficients_;  // of p' (polynomial_derivative of the coefficients)
  std::vector<double> kinks_;
};

// Counts of tendon evaluations per regime, for the reports of a run.
struct TendonRegimeCounts {
  std::int64_t slack = 0;
  std::int64_t clipped = 0;
  std::int64_t out_of_range = 0;
  void add(TendonRegime regime);
};

}  // namespace sdre
