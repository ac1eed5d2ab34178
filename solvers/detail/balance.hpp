#pragma once
// Diagonal balancing by powers of 2 (Parlett & Reinsch 1969): the scaling loop of LAPACK 3.11
// dgebal with JOB = 'S', in C++. For the 8 x 8 Hamiltonians of the SDRE loop the Fortran call
// costs more in its generic machinery (lsame, dlamch, Blue's dnrm2, idamax per column) than in
// arithmetic; this follows the same loop and the same tests, so it returns the same factors
// (tests/solvers/balance_test.cpp compares it with dgebal).
#include <Eigen/Core>

namespace sdre::detail {

// Balances m in place (m <- D^{-1} m D) and writes the factors D = diag(scale), each a power of
// 2. Returns false if m has a NaN (dgebal's INFO = -3), with m and scale then undefined.
bool balance_scaling(Eigen::Ref<Eigen::MatrixXd> m, Eigen::Ref<Eigen::VectorXd> scale);

}  // namespace sdre::detail
