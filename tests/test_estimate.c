/* Tests for the local polynomial and local rational estimates
 * (src/measure/estimate.c) against digital resonators whose frequency
 * response is known in closed form (tests/resonator.h), driven from rest by
 * white noise (so the record is no period: the transient term is needed):
 * a resonance far wider than the window, both exact; one narrower than the
 * window (half-power band 1.3 bins), where the polynomial is biased and the
 * rational model is not; two independent inputs separated; with output
 * noise the estimate within its standard error; a long record (its DFT bins
 * by the chirp z-transform, checked against direct sums); every error path. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "check.h"
#include "ridefrf/estimate.h"

#define NS 16384
#define DT 0.002

#include "resonator.h"

static double u1[NS], u2[NS], y[NS];
static rf_est_bin bins[NS / 2];

typedef rf_status (*estimator)(const double *const *, size_t, const double *, size_t, double,
                               double, double, rf_est_bin *, size_t, size_t *);

/* Largest |h/H − 1| over the bins (input i, reference q). */
static double worst(const rf_est_bin *b, size_t n, size_t i, const biquad *q)
{
    size_t k;
    double w = 0;
    for (k = 0; k < n; k++) w = fmax(w, cabs(b[k].h[i] / bq_h(q, b[k].f_hz) - 1));
    return w;
}

static void test_one_input(void)
{
    /* sharp: pole radius 0.9995 at 23.7 Hz, half-power band (1 − r)/(π dt) =
     * 0.08 Hz = 1.3 bins of 0.061 Hz; wide: r = 0.95, 130 bins */
    biquad sharp = resonator(23.7, 0.9995), wide = resonator(23.7, 0.95);
    const double *in[1] = {u1};
    size_t k, nb = 0, inside = 0;
    double w_lpm, w_lrm;
    for (k = 0; k < NS; k++) u1[k] = gauss();
    bq_run(&wide, u1, y, NS, 0);
    CHECK(rf_estimate_lpm(in, 1, y, NS, DT, 10, 40, bins, NS / 2, &nb) == RF_OK);
    CHECK(nb == (size_t)(40 * NS * DT) - (size_t)ceil(10 * NS * DT) + 1);
    CHECK_CLOSE(worst(bins, nb, 0, &wide), 0, 2e-3, 0);
    CHECK(bins[0].cond == 1 && isnan(creal(bins[0].h[1])));
    CHECK(rf_estimate_lrm(in, 1, y, NS, DT, 10, 40, bins, NS / 2, &nb) == RF_OK);
    CHECK_CLOSE(worst(bins, nb, 0, &wide), 0, 2e-3, 0);
    for (k = 0; k < nb; k++) CHECK_CLOSE(bins[k].coherence, 1, 1e-3, 0);

    bq_run(&sharp, u1, y, NS, 0);
    CHECK(rf_estimate_lpm(in, 1, y, NS, DT, 22, 25.5, bins, NS / 2, &nb) == RF_OK);
    w_lpm = worst(bins, nb, 0, &sharp);
    CHECK(rf_estimate_lrm(in, 1, y, NS, DT, 22, 25.5, bins, NS / 2, &nb) == RF_OK);
    w_lrm = worst(bins, nb, 0, &sharp);
    if (!CHECK(w_lpm > 0.05 && w_lrm < 0.01) || getenv("EST_VERBOSE"))
        fprintf(stderr, "sharp resonance: lpm %g, lrm %g\n", w_lpm, w_lrm);

    /* output noise: the estimate within 3 standard errors at 95 % of bins */
    bq_run(&wide, u1, y, NS, 0);
    for (k = 0; k < NS; k++) y[k] += 0.05 * gauss();
    CHECK(rf_estimate_lrm(in, 1, y, NS, DT, 10, 40, bins, NS / 2, &nb) == RF_OK);
    for (k = 0; k < nb; k++)
        inside += cabs(bins[k].h[0] / bq_h(&wide, bins[k].f_hz) - 1) <= 3 * bins[k].rel_err[0];
    if (!CHECK(inside >= 95 * nb / 100)) fprintf(stderr, "%zu of %zu inside\n", inside, nb);
}

static void test_two_inputs(void)
{
    biquad qa = resonator(23.7, 0.999), qb = resonator(61.3, 0.99);
    const double *in[2] = {u1, u2};
    estimator est[2] = {rf_estimate_lpm, rf_estimate_lrm};
    size_t k, nb = 0, e;
    for (k = 0; k < NS; k++) {
        u1[k] = gauss();
        u2[k] = 7.3 * gauss();   /* another unit */
    }
    bq_run(&qa, u1, y, NS, 0);
    bq_run(&qb, u2, y, NS, 1);
    /* lrm through both resonances; lpm away from them */
    CHECK(rf_estimate_lrm(in, 2, y, NS, DT, 10, 80, bins, NS / 2, &nb) == RF_OK);
    CHECK_CLOSE(worst(bins, nb, 0, &qa), 0, 0.01, 0);
    CHECK_CLOSE(worst(bins, nb, 1, &qb), 0, 0.01, 0);
    for (e = 0; e < 2; e++) {
        CHECK(est[e](in, 2, y, NS, DT, 35, 50, bins, NS / 2, &nb) == RF_OK);
        CHECK_CLOSE(worst(bins, nb, 0, &qa), 0, 0.01, 0);
        CHECK_CLOSE(worst(bins, nb, 1, &qb), 0, 0.01, 0);
        for (k = 0; k < nb; k++) CHECK(bins[k].cond >= 1 && bins[k].cond < 20);
    }
}

/* 2^17 + 3 samples (not a power of two), 7 800 bins: the chirp z-transform path. The estimate of
 * the noise-free resonator is as exact as on a short record, and bins
 * picked from it equal direct sums. */
static void test_long(void)
{
    size_t n = ((size_t)1 << 17) + 3, k, nb = 0, nb2 = 0;
    double *x = malloc(n * sizeof *x), *yy = malloc(n * sizeof *yy);
    rf_est_bin *b = malloc(10000 * sizeof *b), *b2 = malloc(20 * sizeof *b2);
    biquad q = resonator(23.7, 0.999);
    const double *in[1] = {x};
    if (!x || !yy || !b || !b2) exit(2);
    for (k = 0; k < n; k++) x[k] = gauss();
    bq_run(&q, x, yy, n, 0);
    CHECK(rf_estimate_lrm(in, 1, yy, n, DT, 10, 40, b, 10000, &nb) == RF_OK);
    CHECK(nb > 7000);
    CHECK_CLOSE(worst(b, nb, 0, &q), 0, 1e-5, 0);
    /* a narrow band (direct sums: few bins) gives the same estimates */
    CHECK(rf_estimate_lrm(in, 1, yy, n, DT, 23.7, 23.701, b2, 20, &nb2) == RF_OK);
    for (k = 0; k < nb && nb2 > 0; k++)
        if (b[k].f_hz == b2[0].f_hz) {
            CHECK_CLOSE(cabs(b[k].h[0] - b2[0].h[0]), 0, 1e-8 * cabs(b2[0].h[0]), 0);
            CHECK(b[k].rel_err[0] < 1e-8 && b2[0].rel_err[0] < 1e-8);   /* round-off only */
            break;
        }
    CHECK(k < nb);
    free(x);
    free(yy);
    free(b);
    free(b2);
}

static void test_errors(void)
{
    const double *in[2] = {u1, u2};
    size_t nb;
    CHECK(rf_estimate_lrm(in, 3, y, NS, DT, 5, 60, bins, NS / 2, &nb) == RF_EINVAL);
    CHECK(rf_estimate_lrm(NULL, 1, y, NS, DT, 5, 60, bins, NS / 2, &nb) == RF_EINVAL);
    CHECK(rf_estimate_lrm(in, 1, NULL, NS, DT, 5, 60, bins, NS / 2, &nb) == RF_EINVAL);
    CHECK(rf_estimate_lrm(in, 1, y, NS, DT, 600, 700, bins, NS / 2, &nb) == RF_EINVAL);
    CHECK(rf_estimate_lrm(in, 1, y, NS, DT, 5, 60, bins, 10, &nb) == RF_ERANGE);
    CHECK(rf_estimate_lrm(in, 1, y, 40, DT, 5, 60, bins, NS / 2, &nb) == RF_EINVAL);
    CHECK(rf_estimate_lpm(in, 1, y, NS, 0, 5, 60, bins, NS / 2, &nb) == RF_EINVAL);
}

int main(void)
{
    test_one_input();
    test_two_inputs();
    test_long();
    test_errors();
    return check_summary();
}
