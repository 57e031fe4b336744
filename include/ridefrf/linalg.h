/* ridefrf — small dense linear algebra: complex LU, real eigenvalues.
 *
 * Matrices are row-major: element (i, j) of an n-by-m matrix is a[i*m + j].
 * Nothing here allocates; callers own every buffer. */
#ifndef RIDEFRF_LINALG_H
#define RIDEFRF_LINALG_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest order accepted by rf_linalg_lu_decomp and rf_linalg_lu_solve: the
 * row scale factors live in a fixed local array so that nothing allocates.
 * Vehicle models need n <= 14 (7 degrees of freedom). */
#define RF_LINALG_MAX_N 64

/* LU decomposition with scaled partial pivoting (Golub & Van Loan 3.4.1, with
 * row scaling by the largest modulus of each row when choosing the pivot):
 * P·A = L·U, L unit lower triangular, both stored in place of a.
 * At step k the pivot is the row i >= k maximising |a_ik| / s_i, where
 * s_i = max_j |a_ij| over the original row i and |z| is the modulus cabs(z);
 * the choice is therefore invariant to scaling the rows of A.
 * perm[i] is the row of the original A that became row i.
 * *rcond_est (may be NULL) receives a cheap reciprocal condition estimate
 * min|u_ii| / max|u_ii| (0 when singular). It is a diagnostic, not a bound:
 * it is small for near-singular A, but also for badly row-scaled A.
 * Returns RF_OK, RF_ESINGULAR when a pivot is exactly zero (a is then
 * partially factored and must not be used for solving), RF_EINVAL for n == 0,
 * n > RF_LINALG_MAX_N, NULL pointers or a non-finite entry (a untouched). */
rf_status rf_linalg_lu_decomp(size_t n, rf_complex *a, size_t *perm,
                              double *rcond_est);

/* Solve A·X = B for nrhs right-hand sides given the factors of
 * rf_linalg_lu_decomp (which must have returned RF_OK): permutation, forward
 * substitution with unit L, back substitution with U.
 * b is n-by-nrhs row-major and is overwritten by X. Does nothing when n == 0,
 * n > RF_LINALG_MAX_N, nrhs == 0 or a pointer is NULL. */
void rf_linalg_lu_solve(size_t n, const rf_complex *lu, const size_t *perm,
                        size_t nrhs, rf_complex *b);

/* All eigenvalues of a real n-by-n matrix: balancing by powers of two
 * (Parlett & Reinsch; Golub & Van Loan 7.5.7), Hessenberg reduction by
 * Householder reflections, then Francis double-shift QR with deflation and
 * exceptional shifts (Golub & Van Loan 7.4.2, 7.5.1, 7.5.2).
 * a is destroyed. eig receives n values, complex-conjugate pairs adjacent
 * (positive imaginary part first, the second exactly the conjugate of the
 * first), in no particular order. Any n >= 1 is accepted.
 * Accuracy: each eigenvalue has absolute error about DBL_EPSILON times the
 * norm of the balanced matrix, times its condition number; purely imaginary
 * eigenvalues (undamped systems) come back with real parts at that level.
 * Returns RF_OK; RF_EINVAL for n == 0, NULL pointers or a non-finite entry;
 * RF_ENOCONV if QR needs more than RF_LINALG_QR_MAX_ITER iterations for one
 * eigenvalue (or pair); eigenvalues not found are then set to NaN. */
#define RF_LINALG_QR_MAX_ITER 60
rf_status rf_linalg_eig_real(size_t n, double *a, rf_complex *eig);

#ifdef __cplusplus
}
#endif

#endif
