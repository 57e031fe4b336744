/* ridefrf — small dense linear algebra: complex LU, real eigenvalues.
 *
 * Matrices are row-major: element (i, j) of an n-by-m matrix is a[i*m + j].
 * Nothing here allocates; callers own every buffer. */
#ifndef RIDEFRF_LINALG_H
#define RIDEFRF_LINALG_H

#ifdef __STDC_NO_COMPLEX__
#error "ridefrf needs C99 complex arithmetic"
#endif
#include <complex.h>
#include <stddef.h>
#include "ridefrf/status.h"

/* LU decomposition with scaled partial pivoting (Golub & Van Loan 3.4.1, with
 * row scaling by the largest modulus of each row when choosing the pivot):
 * P·A = L·U, L unit lower triangular, both stored in place of a.
 * perm[i] is the row of the original A that became row i.
 * *rcond_est (may be NULL) receives a cheap reciprocal condition estimate
 * min|u_ii| / max|u_ii| (0 when singular).
 * Returns RF_OK, RF_ESINGULAR when a pivot is exactly zero (a is then
 * partially factored and must not be used for solving), RF_EINVAL for n == 0
 * or NULL pointers. */
rf_status rf_linalg_lu_decomp(size_t n, double complex *a, size_t *perm,
                              double *rcond_est);

/* Solve A·X = B for nrhs right-hand sides given the factors of
 * rf_linalg_lu_decomp. b is n-by-nrhs row-major and is overwritten by X. */
void rf_linalg_lu_solve(size_t n, const double complex *lu, const size_t *perm,
                        size_t nrhs, double complex *b);

/* All eigenvalues of a real n-by-n matrix: Hessenberg reduction by Householder
 * reflections, then Francis double-shift QR (Golub & Van Loan 7.4, 7.5).
 * a is destroyed. eig receives n values, complex-conjugate pairs adjacent,
 * in no particular order. Returns RF_ENOCONV if QR fails to converge within
 * RF_LINALG_QR_MAX_ITER iterations per eigenvalue. */
#define RF_LINALG_QR_MAX_ITER 60
rf_status rf_linalg_eig_real(size_t n, double *a, double complex *eig);

#endif
