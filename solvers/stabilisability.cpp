#include "solvers/stabilisability.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sdre {

const StabilisabilityReport& StabilisabilityTest::check(
    const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != a.cols() || b.rows() != a.rows()) {
    throw std::invalid_argument("stabilisability test: A must be n x n and B n x m, got A " +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", B " +
                                std::to_string(b.rows()) + "x" + std::to_string(b.cols()));
  }
  report_ = StabilisabilityReport{};
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(b.cols());
  if (n == 0) return report_;
  if (!schur_.compute(a, false)) {
    report_.eigenvalues_converged = false;
    report_.stabilisable = false;
    return report_;
  }
  const double norm_a = a.cwiseAbs().colwise().sum().maxCoeff();
  const double margin = settings_.margin_tolerance * std::max(1.0, norm_a);
  for (int i = 0; i < n; ++i) {
    const double re = schur_.eigenvalues_real()(i);
    const double im = schur_.eigenvalues_imag()(i);
    if (re < -margin || im < 0.0) continue;  // stable, or the conjugate of a tested mode
    if (pencil_.rows() != n || pencil_.cols() != n + m) pencil_.resize(n, n + m);
    pencil_.leftCols(n) = a.cast<std::complex<double>>();
    pencil_.leftCols(n).diagonal().array() -= std::complex<double>(re, im);
    pencil_.rightCols(m) = b.cast<std::complex<double>>();
    // Rank is invariant under row and column scaling: equilibrate (powers of 2, a few passes) so
    // that a badly scaled state, x' = D x, does not look like a lost rank.
    for (int pass = 0; pass < 4; ++pass) {
      for (int i = 0; i < n; ++i) {
        const double r = pencil_.row(i).norm();
        if (r > 0) pencil_.row(i) *= std::exp2(-std::round(std::log2(r)));
      }
      for (int j = 0; j < n + m; ++j) {
        const double c = pencil_.col(j).norm();
        if (c > 0) pencil_.col(j) *= std::exp2(-std::round(std::log2(c)));
      }
    }
    svd_.compute(pencil_);
    const double sigma = svd_.singularValues()(n - 1) / std::max(1.0, svd_.singularValues()(0));
    ++report_.tested_modes;
    if (sigma < report_.weakest_sigma) {
      report_.weakest_sigma = sigma;
      report_.weakest_mode = {re, im};
    }
    if (sigma <= settings_.rank_tolerance) report_.stabilisable = false;
  }
  return report_;
}

bool is_stabilisable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& b, StabilisabilitySettings settings) {
  StabilisabilityTest test(settings);
  return test.check(a, b).stabilisable;
}

}  // namespace sdre
