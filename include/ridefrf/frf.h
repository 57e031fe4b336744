/* ridefrf — frequency response of a vehicle system.
 *
 * For excitation frequency ω = 2π f the DOF response to the road inputs is
 *     X(ω) = (K − ω²M + jωC)⁻¹ (Kr + jωCr)      (n-by-nw)
 * and to a unit force on DOF d it is the d-th column of (K − ω²M + jωC)⁻¹.
 * A workspace holds the system and the factorisation; evaluation allocates
 * nothing. */
#ifndef RIDEFRF_FRF_H
#define RIDEFRF_FRF_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rf_frf rf_frf;

/* Workspace for one system; returns NULL on allocation failure. The system
 * is copied. */
rf_frf *rf_frf_alloc(const rf_system *s);
void rf_frf_free(rf_frf *w);

/* DOF responses to every wheel input at f_hz: x is n-by-nw row-major.
 * Returns RF_OK, RF_EILLCOND (result computed, digits lost), or RF_ESINGULAR
 * (x filled with NaN). */
rf_status rf_frf_dofs(rf_frf *w, double f_hz, rf_complex *x);

/* Responses of nout outputs to one input at f_hz, written to h[0..nout).
 * Same return codes as rf_frf_dofs; on RF_ESINGULAR h holds NaN + jNaN
 * except where the output is infinite in a defined way. */
rf_status rf_frf_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                      size_t nout, double f_hz, rf_complex *h);

/* Reciprocal condition estimate of the last factorisation (0 = singular)
 * by rf_frf_dofs or rf_frf_eval: the LU's pivot ratio min|u_kk|/max|u_kk|,
 * or, when that is below 1e-6, the exact 1/(‖A‖₁‖A⁻¹‖₁); RF_EILLCOND below
 * 1e-12 (relative error up to ~eps/rcond). The batch functions leave it
 * unspecified.
 *
 * Low frequencies: for ω² < 1e-6 · max_i K_ii/M_ii road responses are
 * computed in relative coordinates (x = K⁻¹Kr u + ξ, see frf.c) so that
 * travel and tire force keep ~1e-10 relative accuracy down to 0 Hz; the
 * batch functions route those frequencies through the dense path too. */
double rf_frf_rcond(const rf_frf *w);

/* ---- batch evaluation over many frequencies ------------------------------
 *
 * The same responses as rf_frf_dofs and rf_frf_eval, for nf frequencies at
 * once, agreeing with them to about 1e-13 relative on well-conditioned
 * systems (tests/test_frf_fast.c checks 1e-12 on random vehicles).
 *
 * Method. The structure is read from the sparsity of M, C and K (no model
 * kind is assumed): the DOFs are split into "wheel" blocks of one or two
 * DOFs that couple to each other only inside the block (a 2-by-2 block is an
 * axle joined by an anti-roll bar) and a small "body" block of at most
 * RF_FRF_MAX_BODY DOFs. With the wheel blocks ordered first, LU of
 * A(ω) = K − ω²M + jωC eliminates each wheel block in a few operations and
 * leaves the Schur complement on the body block
 *     S = A_BB − A_BW A_WW⁻¹ A_WB,
 * which is factored densely (Doolittle form). The code is straight-line
 * kernels specialised at compile time for the body order (1 to 3) and the
 * number of right-hand sides (1 to 4), chosen once per workspace, with the
 * wheel blocks' (k, m, c) coefficients in a table; each step is one loop
 * over RF_FRF_LANES frequencies in structure of arrays (separate re/im
 * arrays), so the compiler vectorises across frequencies; on x86-64 with
 * GCC or Clang the kernels are also compiled for AVX2 and AVX-512 and
 * chosen at run time (target_clones).
 *
 * The elimination order is fixed, so every frequency is checked instead of
 * pivoted: at each step the pivot must pass the threshold test of threshold
 * partial pivoting (Duff, Erisman & Reid, Direct Methods for Sparse Matrices,
 * 2nd ed., 7.8) applied to scaled partial pivoting,
 *     |u_kk| / s_k >= RF_FRF_PIVOT_THRESHOLD · |a_ik| / s_i  for every i > k
 * (s_i the largest |re| + |im| of the original row i), the pivot ratio
 * min|u_kk| / max(max|u_kk|, max s_i) must be at least
 * RF_FRF_PIVOT_RATIO_MIN (the row scales keep it honest when every pivot is
 * small against the matrix, as next to an undamped wheel hop), and every
 * result must be finite. A frequency that fails any of these (near an
 * undamped resonance, overflow, a non-finite entry) is recomputed by the
 * dense path (rf_frf_dofs / rf_frf_eval), whose values and status it then
 * has exactly. When the system has no such structure every frequency goes
 * through the dense path. Nothing is allocated; the block buffers live in
 * the workspace, so a workspace must not be used by two threads at once.
 * The result for a frequency does not depend on the other frequencies in
 * the batch or on where it sits in it. */
#define RF_FRF_MAX_BODY 3
#define RF_FRF_LANES 32
/* Threshold of the threshold test above: a pivot may be up to ten times
 * smaller (after row scaling) than the one scaled partial pivoting would
 * pick, the customary choice of sparse direct solvers (UMFPACK's default). */
#define RF_FRF_PIVOT_THRESHOLD 0.1
/* Frequencies whose pivot ratio falls below this go to the dense path, so
 * that the dense path's own estimate (RF_EILLCOND below a 1-norm rcond of
 * 1e-12, computed exactly when its pivot ratio is below 1e-6) decides the
 * status there; the six decades of margin absorb the difference between
 * the two pivot sequences and between a pivot ratio and the true rcond
 * (which can be 400 times smaller next to an undamped resonance). */
#define RF_FRF_PIVOT_RATIO_MIN 1e-6

/* DOF responses to every wheel input at nf frequencies f_hz[0..nf):
 * x[(i·n + d)·nw + q] is DOF d's response to wheel q at f_hz[i] (nf blocks
 * laid out as rf_frf_dofs's x). st (may be NULL) receives each frequency's
 * status as rf_frf_dofs would return it: RF_OK, RF_EILLCOND or RF_ESINGULAR
 * (that frequency's block of x filled with NaN); the fast path reports RF_OK
 * for the frequencies it computes. Returns RF_EINVAL (nothing computed) for
 * NULL pointers with nf > 0 or a non-finite frequency, else the worst
 * per-frequency status (RF_ESINGULAR, then RF_EILLCOND, then RF_OK). */
rf_status rf_frf_batch(rf_frf *w, const double *f_hz, size_t nf, rf_complex *x,
                       rf_status *st);

/* Responses of nout outputs to one input at nf frequencies, as rf_frf_eval:
 * h[i·nout + j] is output j at f_hz[i]. Only the DOFs the outputs read are
 * solved for. Statuses and return value as rf_frf_batch; RF_EINVAL also for
 * a force input naming no DOF of the system. Frequencies are processed
 * RF_FRF_LANES at a time, so calls with fewer waste some of the work. */
rf_status rf_frf_batch_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                            size_t nout, const double *f_hz, size_t nf,
                            rf_complex *h, rf_status *st);

/* Order of the dense block the batch path factors per frequency after
 * eliminating the wheel blocks (1 for the quarter car, 2 half, 3 full), or
 * n when the system has no wheel-block structure and the batch functions
 * use the dense path throughout. */
size_t rf_frf_batch_order(const rf_frf *w);

/* Frequencies the batch functions have recomputed by the dense path (their
 * checks failed) since the workspace was allocated. */
size_t rf_frf_batch_fallbacks(const rf_frf *w);

#ifdef __cplusplus
}
#endif

#endif
