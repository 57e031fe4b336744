/* ridefrf — non-parametric frequency-response estimates from records of any
 * excitation (chirps, random, multisine), with one or two inputs.
 *
 * The local polynomial method (Pintelon, Schoukens, Vandersteen and Barbé,
 * "Estimation of nonparametric noise and FRF models for multivariable
 * systems", Mechanical Systems and Signal Processing 24, 2010): on the DFT of
 * the whole record (rectangular, no window), around each bin k the
 * frequency responses and the transient (the leakage of a record that is
 * not periodic) are low-order polynomials in the bin offset r:
 *     Y(k+r) = Σ_i H_i(k+r) U_i(k+r) + T(k+r),  |r| <= RF_EST_HALF_WIDTH,
 * fitted by least squares. H_i(k) is the estimate; the residual gives the
 * noise and a coherence 1 − noise power / output power; the two inputs'
 * correlation over the window gives the condition of their cross-spectral
 * matrix. Unlike a windowed H1 (Welch) there is no window bias at a sharp
 * resonance, the transient is modelled instead of smeared, and two
 * correlated inputs are separated as long as they are not collinear over
 * the window. The DFT bins of the band are direct sums for short records and
 * a chirp z-transform (one FFT convolution, exact to rounding) for long ones
 * (FFTs of at most 2^23 points: records up to about 4·10^6 samples). */
#ifndef RIDEFRF_ESTIMATE_H
#define RIDEFRF_ESTIMATE_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_EST_HALF_WIDTH 6   /* bins either side: 13 equations */
#define RF_EST_DEGREE 2       /* polynomial degree of H and T */
/* The local rational method (McKelvey and Guérin, "Non-parametric
 * frequency response estimation using a local rational model", IFAC
 * SYSID 2012): the same window with H_i = N_i(r)/D(r) and T = T(r)/D(r),
 * N_i and T of degree RF_EST_DEGREE, D = 1 + d_1 r + d_2 r² (a resonance
 * inside the window, which no quadratic follows), fitted by Levy's
 * linearisation Y·D = Σ N_i U_i + T; H_i(k) = N_i(0). RF_EST_LRM_HALF_WIDTH
 * bins either side: 17 equations for 8 unknowns with one input, 11 with two. */
#define RF_EST_LRM_HALF_WIDTH 8
#define RF_EST_LRM_DEN 2
/* Input power below this fraction of the largest (−20 dB) is outside the
 * band a record excites. */
#define RF_EST_BAND_FLOOR 1e-2

typedef struct {
    double f_hz;
    rf_complex h[2];   /* per input (h[1] NaN with one input) */
    double rel_err[2];     /* standard error of h[i] / |h[i]| (from the residual) */
    double coherence;      /* 1 − residual power / output power, in [0, 1] */
    double cond;           /* condition of the inputs' 2x2 cross-spectral matrix (1: one input) */
} rf_est_bin;

/* The band [f_lo, f_hi] (Hz) where any of the inputs u[0..ni) carries power
 * above RF_EST_BAND_FLOOR of the largest, from averaged spectra of short
 * segments. RF_EINVAL for bad arguments or an input without power. */
rf_status rf_estimate_band(const double *const *u, size_t ni, size_t ns, double dt_s,
                           double *f_lo_hz, double *f_hi_hz);

/* Estimates at every DFT bin with f in [f_lo, f_hi] for output y and inputs
 * u[0..ni), ni = 1 or 2, into out (max entries; *nbins set). RF_EINVAL for
 * bad arguments or a band with no bin, RF_ERANGE when more than max bins. */
rf_status rf_estimate_lpm(const double *const *u, size_t ni, const double *y, size_t ns,
                          double dt_s, double f_lo_hz, double f_hi_hz, rf_est_bin *out,
                          size_t max, size_t *nbins);

/* The same with the local rational method (above; the residual, errors and
 * coherence are those of the linearised fit). Same codes. */
rf_status rf_estimate_lrm(const double *const *u, size_t ni, const double *y, size_t ns,
                          double dt_s, double f_lo_hz, double f_hi_hz, rf_est_bin *out,
                          size_t max, size_t *nbins);

#ifdef __cplusplus
}
#endif

#endif
