/* ridefrf — what the virtual rig does to its signals as a measurement:
 * seeded Gaussian noise (splitmix64 and Box–Muller, the same numbers on every
 * platform for one seed), the noise model of a MEASURED row (`rig --noise`),
 * the RMS of a signal and the periodic 4-point Lagrange resampling of a
 * steady-state block (`rig --timeseries` at --ts-rate). */
#ifndef RIDEFRF_RIG_SIGNAL_H
#define RIDEFRF_RIG_SIGNAL_H

#include <stddef.h>
#include <stdint.h>
#include "ridefrf/rig.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Noise floor of a MEASURED row: complex Gaussian of RMS this fraction of
 * the fundamental on h2 and h3, N(0, this fraction) on the mean, as in the
 * practice cases (tests/data/cases/README.md). */
#define RF_RIG_NOISE_FLOOR 1e-3

/* Generator state; rf_rng_init(seed) starts a stream. */
typedef struct {
    uint64_t s;
    int have;       /* Box–Muller's second value is waiting in spare */
    double spare;
} rf_rng;

rf_rng rf_rng_init(uint64_t seed);
/* One N(0, 1) value. */
double rf_rng_normal(rf_rng *r);

/* The noise of one MEASURED row: amp·(1 + rel·N), phase + phase_deg·N
 * (wrapped to (−180, 180]), mean + RF_RIG_NOISE_FLOOR·amp·N and h2, h3 with
 * a complex floor of RMS RF_RIG_NOISE_FLOOR·amp (draws in that order: h2
 * re, im, h3 re, im, mean, amp, phase). */
void rf_rig_noise_harmonics(rf_rng *r, rf_rig_harmonics *h, double rel, double phase_deg);

/* Root mean square of y[0..n-1] (0 for n = 0). */
double rf_rms(const double *y, size_t n);

/* The value at time tau of nch channels sampled at t = k·h, k = 0..n-1, as a
 * periodic signal of period n·h: 4-point Lagrange on the samples at
 * j−1, j, j+1, j+2 (indices mod n), j = floor(tau/h) (at most n−1).
 * Channel c of sample k is x[k·stride + c]; y[c] receives the values. Exact
 * for a cubic away from the wrap. Needs n >= 1, tau >= 0. */
void rf_resample_periodic(const double *x, size_t n, size_t stride, size_t nch, double h,
                          double tau, double *y);

#ifdef __cplusplus
}
#endif

#endif
