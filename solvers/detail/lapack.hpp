#pragma once
// The LAPACK routines the solvers call, declared with the Fortran calling convention of Debian's
// reference liblapack: every argument by pointer, LOGICAL as a 4-byte int, and the hidden lengths
// of CHARACTER arguments appended as size_t. Only solvers/ and the tests that use LAPACK as the
// reference of a port (dtrsen, dtrexc, dgebal, dlanv2) include this header.
#include <cstddef>

extern "C" {
// Reorders a real Schur form so that the selected eigenvalues lead (JOB='N': no condition numbers).
void dtrsen_(const char* job, const char* compq, const int* select, const int* n, double* t,
             const int* ldt, double* q, const int* ldq, double* wr, double* wi, int* m, double* s,
             double* sep, double* work, const int* lwork, int* iwork, const int* liwork, int* info,
             std::size_t job_len, std::size_t compq_len);
// Moves the diagonal block of a real Schur form at row ifst to row ilst by adjacent swaps.
void dtrexc_(const char* compq, const int* n, double* t, const int* ldt, double* q, const int* ldq,
             int* ifst, int* ilst, double* work, int* info, std::size_t compq_len);
// Solves op(A) X + isgn X op(B) = scale C for quasi-triangular A and B.
void dtrsyl_(const char* trana, const char* tranb, const int* isgn, const int* m, const int* n,
             const double* a, const int* lda, const double* b, const int* ldb, double* c,
             const int* ldc, double* scale, int* info, std::size_t trana_len,
             std::size_t tranb_len);
// Balances a general matrix (JOB='S': scaling only), Parlett-Reinsch with powers of 2.
void dgebal_(const char* job, const int* n, double* a, const int* lda, int* ilo, int* ihi,
             double* scale, int* info, std::size_t job_len);
// Schur factorisation of a real 2x2 non-symmetric matrix in standardised form.
void dlanv2_(double* a, double* b, double* c, double* d, double* rt1r, double* rt1i, double* rt2r,
             double* rt2i, double* cs, double* sn);
}
