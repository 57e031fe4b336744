/* Tests for the Welch H1/H2 estimates (src/measure/welch.c) against a
 * digital resonator whose frequency response is known in closed form,
 *     y[n] = b0 u[n] + b1 u[n-1] + b2 u[n-2] - a1 y[n-1] - a2 y[n-2],
 *     H(f) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), z = e^{j2πf dt},
 * driven by white Gaussian noise: without noise H1 = H2 = H and γ² = 1;
 * with output noise H1 is unbiased within its random error and H2 is high by
 * 1/γ²; with input noise H1 is low by 1/(1 + σm²/σu²) and H2 unbiased (Bendat &
 * Piersol 2010, 9.1-9.2); with two inputs the MIMO H1 separates them, the
 * condition number is that of their covariance, collinear inputs give NaN. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "ridefrf/welch.h"

#define NS 262144
#define SEG 4096
#define DT 0.002
#define ND ((NS - SEG) / (SEG / 2) + 1)   /* segments averaged */

#include "resonator.h"

static double u1[NS], u2[NS], um[NS], y[NS], yn[NS];
static rf_welch_bin bins[SEG / 2];

static int cmp_double(const void *a, const void *b)
{
    double p = *(const double *)a, q = *(const double *)b;
    return p < q ? -1 : p > q;
}

/* Median of x[0..n) (sorts a copy). */
static double median(const double *x, size_t n)
{
    double *c = malloc(n * sizeof *c), m;
    size_t i;
    if (!c) exit(2);
    for (i = 0; i < n; i++) c[i] = x[i];
    qsort(c, n, sizeof *c, cmp_double);
    m = c[n / 2];
    free(c);
    return m;
}

static void test_single(void)
{
    biquad q = resonator(23.7, 0.96);
    const double *in[1];
    double rat1[SEG / 2], rat2[SEG / 2], sn = 0.3, sm = 0.4;
    size_t k, nb = 0, i, m, inside;
    double worst_coh = 1;
    for (k = 0; k < NS; k++) u1[k] = gauss();
    bq_run(&q, u1, y, NS, 0);
    in[0] = u1;
    /* no noise: H1 = H2 = H within the Hann window's bias at the resonance
     * (its half-power band is 6 bins here), coherence 1 */
    if (!CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK))
        return;
    CHECK(nb == (size_t)(200 * SEG * DT));
    CHECK_CLOSE(bins[0].f_hz, 1 / (SEG * DT), 1e-12, 0);
    for (i = 0; i < nb; i++) {
        double complex h = bq_h(&q, bins[i].f_hz);
        CHECK_CLOSE(cabs(bins[i].h[0] / h - 1), 0, 0.02, 0);
        worst_coh = fmin(worst_coh, bins[i].coherence);
        CHECK(bins[i].partial[0] == bins[i].coherence && isnan(creal(bins[i].h[1])));
        CHECK(bins[i].cond == 1);
    }
    CHECK_CLOSE(worst_coh, 1, 0.02, 0);
    if (!CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H2, 0.1, 200, bins, SEG / 2, &nb) == RF_OK))
        return;
    for (i = 0; i < nb; i++)
        CHECK_CLOSE(cabs(bins[i].h[0] / bq_h(&q, bins[i].f_hz) - 1), 0, 0.02, 0);

    /* output noise σn: H1 unbiased, within 3 of its random errors at 99 % of
     * the bins; H2 high by 1/γ² with γ² = |H|²σu² / (|H|²σu² + σn²); where
     * γ² is small both |H| estimates are Rician (biased high): bins with
     * γ² >= 0.5 only */
    for (k = 0; k < NS; k++) yn[k] = y[k] + sn * gauss();
    CHECK(rf_welch_frf(in, 1, yn, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0, inside = 0, m = 0; i < nb; i++) {
        double h = cabs(bq_h(&q, bins[i].f_hz));
        double g2 = h * h / (h * h + sn * sn);
        if (g2 < 0.5) continue;
        inside += fabs(cabs(bins[i].h[0]) / h - 1) <= 3 * bins[i].rel_err[0];
        rat1[m++] = cabs(bins[i].h[0]) / h;
        /* the coherence estimate's spread: √2 γ (1 − γ²) / √n_d (B&P 9.82) */
        CHECK_CLOSE(bins[i].coherence, g2, 4 * sqrt(2 * g2) * (1 - g2) / sqrt(ND) + 0.01, 0);
    }
    CHECK(m > 100);
    CHECK(inside >= 99 * m / 100);
    CHECK_CLOSE(median(rat1, m), 1, 0.01, 0);
    CHECK(rf_welch_frf(in, 1, yn, NS, DT, SEG, RF_WELCH_H2, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0, m = 0; i < nb; i++) {
        double h = cabs(bq_h(&q, bins[i].f_hz));
        double g2 = h * h / (h * h + sn * sn);
        if (g2 < 0.5) continue;   /* H2's spread grows as 1/γ² */
        rat2[m++] = cabs(bins[i].h[0]) / h * g2;
    }
    CHECK(m > 100);
    CHECK_CLOSE(median(rat2, m), 1, 0.02, 0);

    /* input noise σm on the measured input: H1 low by 1/(1 + σm²), H2 unbiased */
    for (k = 0; k < NS; k++) um[k] = u1[k] + sm * gauss();
    in[0] = um;
    CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0; i < nb; i++) rat1[i] = cabs(bins[i].h[0]) / cabs(bq_h(&q, bins[i].f_hz));
    CHECK_CLOSE(median(rat1, nb), 1 / (1 + sm * sm), 0.01, 0);
    CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H2, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0; i < nb; i++) rat2[i] = cabs(bins[i].h[0]) / cabs(bq_h(&q, bins[i].f_hz));
    CHECK_CLOSE(median(rat2, nb), 1, 0.02, 0);
}

static void test_two_inputs(void)
{
    biquad qa = resonator(23.7, 0.96), qb = resonator(61.3, 0.9);
    const double *in[2] = {u1, u2};
    size_t k, nb = 0, i, inside = 0, m;
    double conds[SEG / 2], rho = 0.8;
    /* independent inputs of equal power: cond near 1, both paths found,
     * multiple coherence 1 without noise (checked where both paths carry
     * |H| >= 0.3: where one is far weaker, the other's window leakage is
     * noise to it) */
    for (k = 0; k < NS; k++) {
        u1[k] = gauss();
        u2[k] = gauss();
    }
    bq_run(&qa, u1, y, NS, 0);
    bq_run(&qb, u2, y, NS, 1);
    CHECK(rf_welch_frf(in, 2, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0, m = 0; i < nb; i++) {
        double complex ha = bq_h(&qa, bins[i].f_hz), hb = bq_h(&qb, bins[i].f_hz);
        conds[i] = bins[i].cond;
        CHECK_CLOSE(bins[i].coherence, 1, 0.02, 0);
        if (cabs(ha) < 0.3 || cabs(hb) < 0.3) continue;
        m++;
        CHECK_CLOSE(cabs(bins[i].h[0] / ha - 1), 0, 0.03, 0);
        CHECK_CLOSE(cabs(bins[i].h[1] / hb - 1), 0, 0.03, 0);
        CHECK_CLOSE(bins[i].partial[0], 1, 0.05, 0);
        CHECK_CLOSE(bins[i].partial[1], 1, 0.05, 0);
    }
    CHECK(m > 50);
    CHECK_CLOSE(median(conds, nb), 1, 0.3, 0);   /* 127 averages: ±2/√127 per eigenvalue */
    /* correlated inputs (correlation 0.8): cond = (1 + ρ)/(1 − ρ) = 9, still
     * separated; with output noise within 3 random errors at 98 % of bins */
    for (k = 0; k < NS; k++) u2[k] = rho * u1[k] + sqrt(1 - rho * rho) * u2[k];
    bq_run(&qa, u1, y, NS, 0);
    bq_run(&qb, u2, y, NS, 1);
    for (k = 0; k < NS; k++) y[k] += 0.1 * gauss();
    CHECK(rf_welch_frf(in, 2, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    for (i = 0, m = 0; i < nb; i++) {
        double complex ha = bq_h(&qa, bins[i].f_hz), hb = bq_h(&qb, bins[i].f_hz);
        conds[i] = bins[i].cond;
        if (cabs(ha) < 0.3 || cabs(hb) < 0.3) continue;
        m++;
        if (getenv("WV") && m % 20 == 0)
            fprintf(stderr, "%g: a %g (%g) b %g (%g) coh %g p %g %g\n", bins[i].f_hz,
                    cabs(bins[i].h[0]) / cabs(ha) - 1, bins[i].rel_err[0],
                    cabs(bins[i].h[1]) / cabs(hb) - 1, bins[i].rel_err[1], bins[i].coherence,
                    bins[i].partial[0], bins[i].partial[1]);
        inside += fabs(cabs(bins[i].h[0]) / cabs(ha) - 1) <= 3 * bins[i].rel_err[0] &&
                  fabs(cabs(bins[i].h[1]) / cabs(hb) - 1) <= 3 * bins[i].rel_err[1];
    }
    if (!CHECK(inside >= 98 * m / 100)) fprintf(stderr, "%zu of %zu inside\n", inside, m);
    CHECK_CLOSE(median(conds, nb), (1 + rho) / (1 - rho), 0, 0.1);
    /* the inputs' units do not count: u2 in mN instead of N */
    {
        rf_welch_bin b0 = bins[100];
        for (k = 0; k < NS; k++) u2[k] *= 1e3;
        CHECK(rf_welch_frf(in, 2, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
        CHECK_CLOSE(bins[100].cond, b0.cond, 0, 1e-9);
        CHECK_CLOSE(cabs(bins[100].h[1] * 1e3 - b0.h[1]), 0, 1e-9 * cabs(b0.h[1]), 0);
        CHECK_CLOSE(bins[100].partial[1], b0.partial[1], 0, 1e-9);
        for (k = 0; k < NS; k++) u2[k] *= 1e-3;
    }
    /* collinear: no separation (NaN), condition infinite or huge */
    for (k = 0; k < NS; k++) u2[k] = -2 * u1[k];
    CHECK(rf_welch_frf(in, 2, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_OK);
    CHECK(isnan(creal(bins[10].h[0])) && isnan(creal(bins[10].h[1])) && bins[10].cond > 1e12);
}

static void test_errors(void)
{
    const double *in[2] = {u1, u2};
    size_t nb;
    CHECK(rf_welch_segment(100) == 0);
    CHECK(rf_welch_segment(8 * RF_WELCH_MIN_SEG) == RF_WELCH_MIN_SEG);
    CHECK(rf_welch_segment(15000) == 1024);
    CHECK(rf_welch_segment((size_t)1 << 30) == RF_WELCH_MAX_SEG);
    CHECK(rf_welch_frf(in, 2, y, NS, DT, SEG, RF_WELCH_H2, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(in, 1, y, NS, DT, 1000, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(in, 1, y, 2 * SEG, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H1, 300, 400, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(in, 1, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, 10, &nb) == RF_ERANGE);
    CHECK(rf_welch_frf(in, 3, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(NULL, 1, y, NS, DT, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
    CHECK(rf_welch_frf(in, 1, y, NS, 0, SEG, RF_WELCH_H1, 0.1, 200, bins, SEG / 2, &nb) == RF_EINVAL);
}

int main(void)
{
    test_single();
    test_two_inputs();
    test_errors();
    return check_summary();
}
