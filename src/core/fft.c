/* ridefrf — radix-2 complex FFT (include/ridefrf/fft.h). */
#include <math.h>
#include "ridefrf/fft.h"
#include "internal.h"

rf_status rf_fft(double complex *x, size_t n, int inverse)
{
    size_t i, j, len;
    if (!x || n == 0 || (n & (n - 1)) != 0) return RF_EINVAL;
    for (i = 1, j = 0; i < n; i++) {   /* bit reversal */
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double complex t = x[i];
            x[i] = x[j];
            x[j] = t;
        }
    }
    for (len = 2; len <= n; len <<= 1) {
        double step = (inverse ? RF_TWO_PI : -RF_TWO_PI) / (double)len;
        size_t half = len / 2, k;
        for (k = 0; k < half; k++) {
            double complex wk = CMPLX(cos(step * (double)k), sin(step * (double)k));
            for (i = k; i < n; i += len) {
                double complex u = x[i], v = x[i + half] * wk;
                x[i] = u + v;
                x[i + half] = u - v;
            }
        }
    }
    return RF_OK;
}
