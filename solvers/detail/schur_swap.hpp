#pragma once
// Swapping two adjacent diagonal blocks of a real Schur form by an orthogonal similarity: the
// direct swap of Bai & Demmel (1993), the method of LAPACK's dlaexc, written for the 1x1 and 2x2
// blocks of a quasi-triangular T.
//
// With T = [A B; 0 C] on rows/columns j1 .. j1+p+q-1 (A p x p, C q x q), the Sylvester equation
// A X - X C = B gives the invariant subspace range([-X; I]) of C's eigenvalues; the QR
// factorisation [-X; I] = Q [R; 0] (q Householder reflectors of length p + 1) makes Q^T T Q =
// [C' *; 0 A'] with C' similar to C. The swap is computed first on a copy of the block and
// rejected, leaving T and U untouched, when the new lower-left block is not negligible
// (max > 10 eps max|block|, dlaexc's test): then the eigenvalues are too close for a stable swap.
// New 2x2 blocks are standardised (standard_2x2.hpp), and can split into two 1x1 blocks.
//
// Why not LAPACK's dtrsen: on the 8 x 8 Hamiltonian of an SDRE sample its one 2x2 / 2x2 swap cost
// 10k instructions, most of them machine-constant queries (dlamch) and option parsing (lsame).
namespace sdre::detail {

// T and U column-major n x n with leading dimension ld; U (may be null) accumulates the
// transformation (U <- U Q). Swaps the p x p block at j1 with the q x q block at j1 + p
// (p, q in {1, 2}). Returns false if the swap was rejected (T and U unchanged).
bool swap_schur_blocks(double* t, double* u, int n, int ld, int j1, int p, int q);

// The plane rotation G = [cs sn; -sn cs] of rows and columns j, j+1 of a Schur form,
// T <- G T G^T and U <- U G^T, given that the 2x2 block at j has already been transformed:
// rows j, j+1 from column j + 2 on, columns j, j+1 above row j, and all of U's rows (U may be
// null).
void rotate_schur_pair(double* t, double* u, int n, int ld, int j, double cs, double sn);

}  // namespace sdre::detail
