/* Test helpers of the records suites (test_records*.c, test_nlrecords.c):
 * their independent simulators' uniform sensor noise (xorshift64*, state
 * rng seeded by the test) and classical RK4 step of a quarter car's state
 * (zs, zu, vs, vu), the derivative given by the test for its truth q and
 * excitation x; a fitted parameter looked up by name, and whether a key is
 * a term of the final model. (static inline: a suite may leave some unused.) */
#ifndef RIDEFRF_TEST_RECORDS_SUITE_H
#define RIDEFRF_TEST_RECORDS_SUITE_H

#include <string.h>
#include "ridefrf/records.h"

static unsigned long long rng;
static inline double urand(void)
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

typedef void (*qsim_deriv)(const void *q, const void *x, double t, const double *s, double *d);

static inline void qsim_rk4(qsim_deriv f, const void *q, const void *x, double t, double h, double *s)
{
    double k1[4], k2[4], k3[4], k4[4], y[4];
    int i;
    f(q, x, t, s, k1);
    for (i = 0; i < 4; i++) y[i] = s[i] + 0.5 * h * k1[i];
    f(q, x, t + 0.5 * h, y, k2);
    for (i = 0; i < 4; i++) y[i] = s[i] + 0.5 * h * k2[i];
    f(q, x, t + 0.5 * h, y, k3);
    for (i = 0; i < 4; i++) y[i] = s[i] + h * k3[i];
    f(q, x, t + h, y, k4);
    for (i = 0; i < 4; i++) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static inline const rf_update_param *param(const rf_records_diagnosis *d, const char *name)
{
    size_t i;
    for (i = 0; i < d->up.nparam; i++)
        if (strcmp(d->up.p[i].name, name) == 0) return &d->up.p[i];
    return NULL;
}

static inline int is_term(const rf_records_diagnosis *d, const char *name)
{
    size_t i;
    for (i = 0; i < d->up.nterm; i++)
        if (strcmp(d->up.p[d->up.term[i]].name, name) == 0) return 1;
    return 0;
}

#endif
