#pragma once
// The CAREX cases with closed-form stabilising solutions (Abels & Benner, SLICOT working note
// 1999-14; recipes as in Benner, Laub & Mehrmann's carex.m, whose example numbers are given):
// 1.1 (#1), 1.2 (#2), 2.1 (#7, eps = 1e-6), 2.3 (#9, eps = 1e6), 2.4 (#10, eps = 1e-7),
// 2.6 (#12, eps = 1e6, badly scaled) and the scalable circulant #16 (n = 64). Example 2.5 (#11)
// is left out: its Q is indefinite, which the RiccatiSolver contract rejects. Used by
// tests/solvers/carex_test.cpp and `sdre bench carex`.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace sdre {

struct CarexCase {
  std::string name;               // "1.1", "2.6 (eps=1e6)", ...
  Eigen::MatrixXd A, B, Q, R, X;  // G = B R^{-1} B^T; X the closed-form solution
};

std::vector<CarexCase> carex_closed_form_cases();

// First-order relative condition number of the CARE at X (Byers 1985; Kenney & Hewer 1990):
// ||dX|| / ||X|| <= kappa * (relative perturbation of A, G, Q), Frobenius norms, computed from the
// Kronecker form of the closed-loop Lyapunov operator (n^2 x n^2; meant for n <= 8).
double care_condition_number(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& x);

}  // namespace sdre
