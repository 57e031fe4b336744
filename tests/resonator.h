/* Test helpers: deterministic Gaussian noise (noise.h) and a digital resonator whose
 * frequency response is known in closed form (the reference of the
 * frequency-response estimators' tests). The sample interval is DT, defined
 * by the including test. */
#ifndef RIDEFRF_TEST_RESONATOR_H
#define RIDEFRF_TEST_RESONATOR_H

#include <complex.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#define NOISE_SEED 4242
#include "noise.h"



typedef struct {
    double b[3], a[3];   /* a[0] = 1 */
} biquad;

/* A resonance at f0 (Hz) with pole radius r, unit gain at 0 Hz. */
static biquad resonator(double f0, double r)
{
    biquad q;
    double w = 2 * PI * f0 * DT;
    q.a[0] = 1;
    q.a[1] = -2 * r * cos(w);
    q.a[2] = r * r;
    q.b[0] = 0.5 * (1 + q.a[1] + q.a[2]);
    q.b[1] = 0.5 * (1 + q.a[1] + q.a[2]);
    q.b[2] = 0;
    return q;
}

static double complex bq_h(const biquad *q, double f)
{
    double complex z1 = cexp(-I * 2 * PI * f * DT), z2 = z1 * z1;
    return (q->b[0] + q->b[1] * z1 + q->b[2] * z2) / (q->a[0] + q->a[1] * z1 + q->a[2] * z2);
}

static void bq_run(const biquad *q, const double *u, double *y, size_t n, int add)
{
    double u1 = 0, u2 = 0, y1 = 0, y2 = 0;
    size_t k;
    for (k = 0; k < n; k++) {
        double v = q->b[0] * u[k] + q->b[1] * u1 + q->b[2] * u2 - q->a[1] * y1 - q->a[2] * y2;
        u2 = u1;
        u1 = u[k];
        y2 = y1;
        y1 = v;
        y[k] = add ? y[k] + v : v;
    }
}

#endif
