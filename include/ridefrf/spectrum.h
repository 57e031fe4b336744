/* ridefrf — the displacement spectrum of a measured road profile, and the
 * ISO 8608 class it fits.
 *
 * Estimate (Welch 1967): a profile sampled every dx metres on one or two
 * tracks is cut into segments of M points (a power of two) overlapping by
 * M/2; each segment has its least-squares straight line removed (the
 * profile's grade and offset are no road input) and a Hann window applied;
 * with X_k the DFT of a windowed segment the one-sided spatial PSD and the
 * left-right cross-spectrum are averaged over the K segments:
 *     G_ab(n_k) = 2 · X_a,k · conj(X_b,k) · dx / Σ w_j²,   n_k = k / (M·dx)
 * (m³ = m²/(cycle/m)). Samples after the last whole segment are unused.
 * The estimate is used between RF_SPECTRUM_LO_BINS·Δn (below, the Hann
 * window's leakage biases a steep spectrum by more than ~1/k² = 1 %) and
 * the Nyquist frequency 1/(2dx) divided by RF_SPECTRUM_SMOOTH.
 *
 * Evaluation: the PSD at n is the average of the bin powers (bin k holds
 * the power G_k·Δn spread evenly over [n_k − Δn/2, n_k + Δn/2]) over the
 * band [n/RF_SPECTRUM_SMOOTH, n·RF_SPECTRUM_SMOOTH] (1/12 octave), so the
 * integrals of comfort see the measured power, not the scatter of
 * single bins (for a true n^−2 spectrum the band average differs from the
 * value at n by ~1e-4).
 *
 * ISO 8608 fit (ISO 8608:2016 clause 6 and Annex C: waviness w = 2,
 * n0 = 0.1 cycle/m): in every one-third-octave band [n_b·2^−1/6,
 * n_b·2^1/6] inside the fit range, the band's measured power P_b divided by
 * the power a unit Gd(n0) road would have there, ∫ (n/n0)^−2 dn, estimates
 * Gd(n0); the fit is their geometric mean over the bands (a least-squares
 * line of slope −2 in log-log). The fit range is the ISO 8608 range
 * RF_SPECTRUM_ISO_N_LO .. RF_SPECTRUM_ISO_N_HI cycle/m intersected with the
 * profile's band; two tracks are fitted on their mean PSD (G_ll + G_rr)/2.
 * The class is the one whose band [8·4^k, 32·4^k)·1e-6 m³ (geometric
 * means of neighbouring classes' Gd(n0) as limits; A from 0, H unbounded)
 * holds Gd(n0). */
#ifndef RIDEFRF_SPECTRUM_H
#define RIDEFRF_SPECTRUM_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_SPECTRUM_MAX_TRACKS 2
#define RF_SPECTRUM_MIN_SEG 32          /* points per segment, at least */
#define RF_SPECTRUM_MAX_SEG 32768       /* and at most (2^15) */
#define RF_SPECTRUM_LO_BINS 10.0        /* lowest usable n, in bins */
#define RF_SPECTRUM_SMOOTH 1.0293022366 /* 2^(1/24): half of a 1/12-octave band */
#define RF_SPECTRUM_ISO_N_LO 0.011      /* ISO 8608 fit range, cycle/m */
#define RF_SPECTRUM_ISO_N_HI 2.83

typedef struct rf_spectrum rf_spectrum;

/* The segment length for a profile of npoints samples: the largest power
 * of two <= npoints/4 (at least 7 half-overlapping segments), clamped to
 * [RF_SPECTRUM_MIN_SEG, RF_SPECTRUM_MAX_SEG]; 0 when npoints <
 * 4·RF_SPECTRUM_MIN_SEG (too short for a spectrum). */
size_t rf_spectrum_segment(size_t npoints);

/* Accumulator for ntrack (1 or 2) tracks sampled every dx_m (> 0, finite)
 * metres, segments of seg points (a power of two >= 4). NULL on a bad
 * argument or allocation failure. Free with rf_spectrum_free. */
rf_spectrum *rf_spectrum_alloc(size_t ntrack, size_t seg, double dx_m);
void rf_spectrum_free(rf_spectrum *sp);

/* Feed one sample: z[0..ntrack) elevations (m) at the next distance.
 * RF_EINVAL after rf_spectrum_finish or for a non-finite value. */
rf_status rf_spectrum_push(rf_spectrum *sp, const double *z);

/* Average the segments and prepare evaluation. RF_EINVAL if no whole
 * segment was pushed. */
rf_status rf_spectrum_finish(rf_spectrum *sp);

/* After finish: number of tracks, segments averaged, bin spacing Δn
 * (cycle/m) and the usable band [*n_lo, *n_hi] (cycle/m). */
size_t rf_spectrum_tracks(const rf_spectrum *sp);
size_t rf_spectrum_segments(const rf_spectrum *sp);
double rf_spectrum_dn(const rf_spectrum *sp);
void rf_spectrum_band(const rf_spectrum *sp, double *n_lo, double *n_hi);

/* Band-averaged PSDs at n_cpm (header comment): g_ll (track 1), g_rr and
 * the cross-spectrum g_lr = E[Z_l conj(Z_r)] (for one track g_rr = g_ll
 * and g_lr = g_ll). Any output pointer may be NULL. Outside the usable
 * band the values are still computed from the bins there are (0 beyond the
 * Nyquist frequency); RF_EINVAL before finish or for n_cpm <= 0. */
rf_status rf_spectrum_eval(const rf_spectrum *sp, double n_cpm, double *g_ll, double *g_rr,
                           rf_complex *g_lr);

typedef struct {
    double gd_n0;          /* fitted Gd(n0), m³ */
    int iso_class;         /* 0 (A) .. 7 (H) */
    double n_lo_cpm, n_hi_cpm;  /* fit range actually used (whole bands) */
    size_t nbands;         /* one-third-octave bands in the fit */
    double rms_log_dev;    /* RMS of ln(band estimate / fit): how well w = 2 fits */
} rf_spectrum_iso_fit;

/* The ISO 8608 fit (header comment). RF_EINVAL before finish or when no
 * whole one-third-octave band lies in the fit range. */
rf_status rf_spectrum_iso8608_fit(const rf_spectrum *sp, rf_spectrum_iso_fit *fit);

/* Class index of a Gd(n0) (m³) by the limits in the header comment; -1 for
 * NaN or a negative value. */
int rf_spectrum_iso8608_class_of(double gd_n0);

#ifdef __cplusplus
}
#endif

#endif
