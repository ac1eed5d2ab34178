#include "analysis/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace sdre {

namespace {
void check_shapes(const std::vector<double>& t, const Eigen::Ref<const Eigen::MatrixXd>& e) {
  if (static_cast<Eigen::Index>(t.size()) != e.rows()) {
    throw std::invalid_argument("metrics: " + std::to_string(t.size()) + " times but " +
                                std::to_string(e.rows()) + " error rows");
  }
}

template <class Weight>
double weighted_integral(const std::vector<double>& t, const Eigen::Ref<const Eigen::MatrixXd>& e,
                         Weight weight) {
  check_shapes(t, e);
  double total = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double a = weight(t[k - 1]) * e.row(static_cast<Eigen::Index>(k - 1)).cwiseAbs().sum();
    const double b = weight(t[k]) * e.row(static_cast<Eigen::Index>(k)).cwiseAbs().sum();
    total += 0.5 * (a + b) * (t[k] - t[k - 1]);
  }
  return total;
}
}  // namespace

double settling_time(const std::vector<double>& t,
                     const Eigen::Ref<const Eigen::MatrixXd>& joint_error, double band_fraction) {
  check_shapes(t, joint_error);
  if (t.empty()) return -1.0;
  // 2 % (band_fraction) of the largest initial joint error. A run from the target itself (with
  // an initial velocity) has none: then of its largest joint error over the run.
  double reference = joint_error.row(0).cwiseAbs().maxCoeff();
  if (reference == 0.0) reference = joint_error.cwiseAbs().maxCoeff();
  const double band = band_fraction * reference;
  // Walk backwards to the last sample outside the band; settled from the next one.
  for (Eigen::Index k = joint_error.rows() - 1; k >= 0; --k) {
    if (joint_error.row(k).cwiseAbs().maxCoeff() > band) {
      return k + 1 < joint_error.rows() ? t[static_cast<std::size_t>(k + 1)] : -1.0;
    }
  }
  return t.front();
}

double integral_absolute_error(const std::vector<double>& t,
                               const Eigen::Ref<const Eigen::MatrixXd>& joint_error) {
  return weighted_integral(t, joint_error, [](double) { return 1.0; });
}

double integral_time_absolute_error(const std::vector<double>& t,
                                    const Eigen::Ref<const Eigen::MatrixXd>& joint_error) {
  return weighted_integral(t, joint_error, [](double s) { return s; });
}

}  // namespace sdre
