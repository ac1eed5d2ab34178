#pragma once
// Stabilisability of (A, B) by the Popov-Belevitch-Hautus test: (A, B) is stabilisable iff
// rank [A - lambda I, B] = n for every eigenvalue lambda of A with Re lambda >= 0.
// Numerically: every eigenvalue with Re lambda >= -margin_tolerance * max(1, ||A||_1) is tested,
// and it is uncontrollable if the smallest singular value of [A - lambda I, B], after row and
// column equilibration by powers of 2 (rank is invariant, a badly scaled state is not a lost
// rank), is at most rank_tolerance times the largest. A stable A needs no singular value
// decomposition, so for the usual case the test costs one eigenvalue computation of A. The Riccati
// solvers call it before they solve; it is exposed for models and certificates.
#include <Eigen/Core>
#include <Eigen/SVD>
#include <complex>

#include "solvers/real_schur.hpp"

namespace sdre {

struct StabilisabilitySettings {
  double margin_tolerance = 1e-10;  // eigenvalues this close to the axis (relative) are tested
  double rank_tolerance = 1e-10;    // relative sigma_min below which a mode is uncontrollable
};

struct StabilisabilityReport {
  bool stabilisable = true;
  bool eigenvalues_converged = true;  // false: the QR iteration for eig(A) failed
  // The eigenvalue with the smallest relative sigma_min among the tested ones (if any), and it.
  std::complex<double> weakest_mode{0.0, 0.0};
  double weakest_sigma = 1.0;  // relative sigma_min; 1 when nothing was tested
  int tested_modes = 0;
};

class StabilisabilityTest {
 public:
  explicit StabilisabilityTest(StabilisabilitySettings settings = {}) : settings_(settings) {}
  // Throws std::invalid_argument if A is not square or B has not A's row count.
  const StabilisabilityReport& check(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXd>& b);
  const StabilisabilityReport& report() const { return report_; }

 private:
  StabilisabilitySettings settings_;
  StabilisabilityReport report_;
  RealSchur schur_;
  Eigen::MatrixXcd pencil_;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd_;
};

// Convenience: one call, allocating.
bool is_stabilisable(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& b,
                     StabilisabilitySettings settings = {});

}  // namespace sdre
