#pragma once
// The Schur factorisation of a real 2 x 2 matrix in standardised form: LAPACK 3.11 dlanv2 in
// C++ (the Fortran routine asks dlamch for its machine constants on every call, which costs more
// than its arithmetic; tests/solvers/standard_2x2_test.cpp compares the two bit for bit).
//   [a b; c d] = [cs -sn; sn cs] [aa bb; cc dd] [cs sn; -sn cs]
// with either cc = 0 (real eigenvalues aa, dd) or aa = dd and bb cc < 0 (the complex pair
// aa +- sqrt(|bb cc|) i). On return a, b, c, d hold aa, bb, cc, dd.
namespace sdre::detail {

void standardise_2x2(double& a, double& b, double& c, double& d, double& rt1r, double& rt1i,
                     double& rt2r, double& rt2i, double& cs, double& sn);

}  // namespace sdre::detail
