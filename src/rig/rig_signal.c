/* The rig's signals as a measurement: noise and resampling (ridefrf/rig_signal.h). */
#include <math.h>
#include "ridefrf/rig_signal.h"

rf_rng rf_rng_init(uint64_t seed)
{
    rf_rng r = {seed, 0, 0};
    return r;
}

/* splitmix64, top 53 bits, centred in their interval: never 0 or 1. */
static double rng_uniform(rf_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double rf_rng_normal(rf_rng *r)
{
    double u, v;
    if (r->have) {
        r->have = 0;
        return r->spare;
    }
    u = rng_uniform(r);
    v = rng_uniform(r);
    r->spare = sqrt(-2 * log(u)) * sin(6.28318530717958647692 * v);
    r->have = 1;
    return sqrt(-2 * log(u)) * cos(6.28318530717958647692 * v);
}

void rf_rig_noise_harmonics(rf_rng *r, rf_rig_harmonics *h, double rel, double phase_deg)
{
    double fl = RF_RIG_NOISE_FLOOR * h->amp, s2 = sqrt(0.5);
    double h2r = h->h2_amp + fl * s2 * rf_rng_normal(r), h2i = fl * s2 * rf_rng_normal(r);
    double h3r = h->h3_amp + fl * s2 * rf_rng_normal(r), h3i = fl * s2 * rf_rng_normal(r);
    h->mean += fl * rf_rng_normal(r);
    h->h2_amp = hypot(h2r, h2i);
    h->h3_amp = hypot(h3r, h3i);
    h->amp *= 1 + rel * rf_rng_normal(r);
    h->phase_deg += phase_deg * rf_rng_normal(r);
    h->phase_deg = fmod(h->phase_deg, 360.0);
    if (h->phase_deg > 180) h->phase_deg -= 360;
    if (h->phase_deg <= -180) h->phase_deg += 360;
}

double rf_rms(const double *y, size_t n)
{
    double s = 0;
    size_t k;
    for (k = 0; k < n; k++) s += y[k] * y[k];
    return sqrt(s / (double)(n ? n : 1));
}

void rf_resample_periodic(const double *x, size_t n, size_t stride, size_t nch, double h,
                          double tau, double *y)
{
    double u = tau / h, mu;
    size_t j = (size_t)u, i0, i1, i2, i3, c;
    if (j >= n) j = n - 1;
    mu = u - (double)j;
    i0 = (j + n - 1) % n * stride;
    i1 = j * stride;
    i2 = (j + 1) % n * stride;
    i3 = (j + 2) % n * stride;
    {   /* weights at nodes -1, 0, 1, 2 */
        double w0 = -mu * (mu - 1) * (mu - 2) / 6, w1 = (mu + 1) * (mu - 1) * (mu - 2) / 2;
        double w2 = -(mu + 1) * mu * (mu - 2) / 2, w3 = (mu + 1) * mu * (mu - 1) / 6;
        for (c = 0; c < nch; c++)
            y[c] = w0 * x[i0 + c] + w1 * x[i1 + c] + w2 * x[i2 + c] + w3 * x[i3 + c];
    }
}
