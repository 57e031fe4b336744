/* ridefrf — windowed (Welch) frequency-response estimates H1 and H2 with
 * coherence, for one input or two (road and actuator force).
 *
 * Spectra (Welch 1967; Bendat & Piersol, "Random Data", 4th ed., 2010,
 * ch. 9 and 11): the record is cut into segments of M samples (a power of
 * two) overlapping by M/2, each has its mean removed and a Hann window
 * applied; with X_k the DFT of a windowed segment, the cross-spectra
 * G_ab(f_k) = Σ_segments conj(A_k) B_k are averaged over the n_d segments
 * (the common scale cancels in every ratio below). f_k = k / (M dt).
 *
 * One input u, output y:
 *     H1 = G_uy / G_uu,   H2 = G_yy / G_yu,   γ² = |G_uy|² / (G_uu G_yy).
 * Noise on y alone leaves H1 unbiased and H2 biased high by 1/γ²; noise on
 * u alone leaves H2 unbiased and H1 biased low by γ². Random error of |H1|
 * (Bendat & Piersol eq. 9.73): √(1 − γ²) / (|γ| √(2 n_d)).
 *
 * Two inputs u1, u2 (H1 only: H2 needs as many outputs as inputs):
 *     [H_1 H_2] = [G_1y G_2y] G_uu⁻¹,   G_uu = [[G_11, G_12], [G_21, G_22]]
 * (the least-squares solution of Y = H_1 U_1 + H_2 U_2 over the segments,
 * G_ij = Σ conj(U_i) U_j, G_iy = Σ conj(U_i) Y); the multiple coherence
 * γ²_y:x = 1 − G_nn / G_yy with G_nn = G_yy − Σ_i H_i G_iy (the part of y no
 * input explains); the partial coherence of input i, the other removed
 * (B&P eq. 7.115): γ²_iy·j = |G_iy·j|² / (G_ii·j G_yy·j) with
 * G_ab·j = G_ab − G_aj G_jb / G_jj; the condition number of G_uu scaled to
 * unit diagonal, (1 + |ρ|)/(1 − |ρ|) with ρ = G_12/√(G_11 G_22) (the inputs'
 * units do not count; 1 for uncorrelated inputs, ∞ for collinear inputs,
 * which no estimator can separate; the local polynomial estimate's `cond`
 * is the same quantity). Random error of |H_i|
 * from the least squares: var H_i = σ² [G_uu⁻¹]_ii = σ² / G_ii·j with
 * σ² = G_nn / (n_d − 2), of which half is along |H_i|:
 * √(G_nn / (2 (n_d − 2) G_ii·j)) / |H_i| (with one input this is the
 * formula above). Segments overlap, so n_d overstates the independent
 * averages a little (about 10 % for Hann at 50 %, Welch 1967). */
#ifndef RIDEFRF_WELCH_H
#define RIDEFRF_WELCH_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_WELCH_MIN_SEG 16       /* samples per segment, at least */
#define RF_WELCH_MAX_SEG 65536    /* and at most */
#define RF_WELCH_MIN_AVG 4        /* segments averaged, at least (n_d >= 4) */

typedef enum { RF_WELCH_H1 = 0, RF_WELCH_H2 } rf_welch_kind;

typedef struct {
    double f_hz;
    rf_complex h[2];       /* per input (h[1] NaN with one input) */
    double coherence;      /* ordinary γ² (one input) or multiple γ²_y:x, in [0, 1] */
    double partial[2];     /* partial coherence per input (one input: = coherence) */
    double rel_err[2];     /* random error of |h[i]| (above) */
    double cond;           /* condition of the scaled G_uu (1 with one input) */
} rf_welch_bin;

/* The default segment length for ns samples: the largest power of two
 * with at least 15 half-overlapping segments (ns/8), clamped to
 * [RF_WELCH_MIN_SEG, RF_WELCH_MAX_SEG]; 0 when ns < 8 · RF_WELCH_MIN_SEG. */
size_t rf_welch_segment(size_t ns);

/* Estimates at every segment bin with f in [f_lo_hz, f_hi_hz] (bins 1 to
 * M/2 − 1) for output y and inputs u[0..ni), ni = 1 or 2, segments of seg
 * samples (a power of two, RF_WELCH_MIN_SEG..RF_WELCH_MAX_SEG, giving at
 * least RF_WELCH_MIN_AVG segments), into out (max entries; *nbins set).
 * A bin where an input carries no power has NaN estimates and coherence 0.
 * RF_EINVAL for bad arguments (H2 with two inputs, a band with no bin),
 * RF_ERANGE when more than max bins, RF_ENOMEM. */
rf_status rf_welch_frf(const double *const *u, size_t ni, const double *y, size_t ns,
                       double dt_s, size_t seg, rf_welch_kind kind, double f_lo_hz,
                       double f_hi_hz, rf_welch_bin *out, size_t max, size_t *nbins);

#ifdef __cplusplus
}
#endif

#endif
