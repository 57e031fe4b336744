/* ridefrf — in-place complex FFT of a power-of-two length.
 *
 *   forward:  X_k = Σ_j x_j exp(−2πi jk/n)
 *   inverse:  x_j = Σ_k X_k exp(+2πi jk/n)      (no 1/n factor)
 *
 * Iterative radix-2 decimation in time (Cooley & Tukey 1965; Press et al.,
 * Numerical Recipes, 3rd ed., 12.2), twiddles from sin/cos of each stage's
 * angle step computed directly (no recurrence), so the error grows like
 * O(ε log n). Allocates nothing. */
#ifndef RIDEFRF_FFT_H
#define RIDEFRF_FFT_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Transform x[0..n) in place; inverse != 0 for the inverse transform.
 * RF_EINVAL for a NULL x or n not a power of two (n = 1 is a no-op). */
rf_status rf_fft(rf_complex *x, size_t n, int inverse);

#ifdef __cplusplus
}
#endif

#endif
