/* Tests for ISO 2631-1 frequency weightings (src/ride/weighting.c).
 * References: ISO 8041-1:2017 reference weighting factors (exact 1/3-octave
 * band frequencies, 4 digits), ISO 2631-1:1997 Table 3 (x1000, 3 digits, at
 * the nominal band frequencies), closed-form asymptotes of Annex A. */
#include <complex.h>
#include <math.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "ridefrf/weighting.h"
#include "check.h"

/* glibc defines CMPLX only for compilers with __builtin_complex (not every
 * clang); this fallback is exact for the finite or NaN parts used here. */
#ifndef CMPLX
#define CMPLX(x, y) ((double complex)((double)(x) + _Complex_I * (double)(y)))
#endif

#define RF_PI 3.14159265358979323846

/* ISO 8041 quotes 4 significant digits; 0.1 % covers the last one. */
#define REF_REL 1e-3
/* ISO 2631-1 Table 3 gives factor x1000 as an integer. Most entries are the
 * Annex A formula at the nominal frequency rounded to nearest; Wk at 1.25 Hz
 * (484) and 16 Hz (768) are one unit below that (484.5, 768.7), so allow one
 * unit of the last digit. */
#define TABLE_ABS 1e-3

typedef struct { double f_hz, w; } ref_pt;

/* Independent evaluation in rad/s with monic polynomials, straight from the
 * Annex A formulas, for Wk (all four factors present). */
static double complex wk_direct(double f_hz)
{
    double complex s = CMPLX(0.0, 2.0 * RF_PI * f_hz);
    double w1 = 2 * RF_PI * 0.4, w2 = 2 * RF_PI * 100.0, w3 = 2 * RF_PI * 12.5,
           w4 = 2 * RF_PI * 12.5, w5 = 2 * RF_PI * 2.37, w6 = 2 * RF_PI * 3.35;
    double q4 = 0.63, q5 = 0.91, q6 = 0.91;
    double complex hh = s * s / (s * s + sqrt(2.0) * w1 * s + w1 * w1);
    double complex hl = w2 * w2 / (s * s + sqrt(2.0) * w2 * s + w2 * w2);
    double complex ht = (s + w3) * w4 * w4 / (w3 * (s * s + w4 / q4 * s + w4 * w4));
    double complex hs = (s * s + w5 / q5 * s + w5 * w5) / (s * s + w6 / q6 * s + w6 * w6);
    return hh * hl * ht * hs;
}

static void test_iso8041_reference(void)
{
    /* ISO 8041-1 reference factors at exact band frequencies 10^(n/10). */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, 0.1), 0.03121, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, 1.0), 0.4825, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, pow(10, 0.8)), 1.054, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, 10.0), 0.9884, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, 100.0), 0.08873, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WD, 1.0), 1.011, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WD, pow(10, 0.8)), 0.3226, 0, REF_REL);
    /* the same points at the rounded frequency 6.31 Hz */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, 6.31), 1.054, 0, REF_REL);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WD, 6.31), 0.3226, 0, REF_REL);
}

static void test_iso2631_table3(void)
{
    static const ref_pt wk[] = {
        {0.5, 0.418}, {0.63, 0.459}, {0.8, 0.477}, {1.0, 0.482}, {1.25, 0.484},
        {1.6, 0.494}, {2.0, 0.531}, {2.5, 0.631}, {3.15, 0.804}, {4.0, 0.967},
        {5.0, 1.039}, {6.3, 1.054}, {8.0, 1.036}, {10.0, 0.988}, {12.5, 0.902},
        {16.0, 0.768}, {20.0, 0.636}, {25.0, 0.513}, {31.5, 0.405},
        {40.0, 0.314}, {50.0, 0.246}, {63.0, 0.186}, {80.0, 0.132},
    };
    static const ref_pt wd[] = {
        {0.5, 0.853}, {0.63, 0.944}, {0.8, 0.992}, {1.0, 1.011}, {1.25, 1.008},
        {1.6, 0.968}, {2.0, 0.890}, {2.5, 0.776}, {3.15, 0.642}, {4.0, 0.512},
        {5.0, 0.409}, {6.3, 0.323}, {8.0, 0.253},
    };
    size_t i;
    for (i = 0; i < sizeof wk / sizeof wk[0]; i++)
        CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, wk[i].f_hz), wk[i].w, TABLE_ABS, 0);
    for (i = 0; i < sizeof wd / sizeof wd[0]; i++)
        CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WD, wd[i].f_hz), wd[i].w, TABLE_ABS, 0);
}

/* We (rotational, rad/s²): ISO 2631-1:1997 Table 4 (factor x1000, at the
 * nominal one-third-octave frequencies), and the ISO 8041 reference value
 * at the reference frequency 100 rad/s (15.915 Hz), 0.06287. */
static void test_we(void)
{
    static const ref_pt we[] = {
        {0.1, 0.0625}, {0.125, 0.0975}, {0.16, 0.159}, {0.2, 0.245}, {0.25, 0.368},
        {0.315, 0.536}, {0.4, 0.723}, {0.5, 0.862}, {0.63, 0.939}, {0.8, 0.941},
        {1.0, 0.880}, {1.25, 0.772}, {1.6, 0.632}, {2.0, 0.512}, {2.5, 0.409},
        {3.15, 0.323}, {4.0, 0.253}, {5.0, 0.202}, {6.3, 0.160}, {8.0, 0.125},
        {10.0, 0.100}, {12.5, 0.0801}, {16.0, 0.0625}, {20.0, 0.0500}, {25.0, 0.0399},
        {31.5, 0.0316}, {40.0, 0.0247}, {50.0, 0.0194}, {63.0, 0.0148}, {80.0, 0.0105},
    };
    size_t i;
    for (i = 0; i < sizeof we / sizeof we[0]; i++)
        CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WE, we[i].f_hz), we[i].w, TABLE_ABS, 0);
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WE, 100.0 / (2 * RF_PI)), 0.06287, 0, REF_REL);
    /* above f4 = 1 Hz We falls as 1/f (velocity-proportional): W·f → f4 */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WE, 20.0) * 20.0, 1.0, 0, 1e-2);
}

static void test_direct_form(void)
{
    static const double fs[] = {0.0137, 0.385, 2.385, 7.77, 41.3, 523.0};
    size_t i;
    for (i = 0; i < sizeof fs / sizeof fs[0]; i++) {
        double complex got = rf_weighting_response(RF_WEIGHT_WK, fs[i]);
        double complex want = wk_direct(fs[i]);
        CHECK_CLOSE(creal(got), creal(want), 1e-14 * cabs(want), 0);
        CHECK_CLOSE(cimag(got), cimag(want), 1e-14 * cabs(want), 0);
    }
}

static void test_limits(void)
{
    int w;
    double f;
    /* Wk below f1: Hh ~ -(f/f1)^2, Hl = Ht = 1, Hs -> (f5/f6)^2. */
    f = 1e-4;
    {
        double complex h = rf_weighting_response(RF_WEIGHT_WK, f);
        double want = -(f / 0.4) * (f / 0.4) * (2.37 / 3.35) * (2.37 / 3.35);
        CHECK_CLOSE(creal(h), want, 0, 1e-3);
        CHECK(fabs(cimag(h)) < 1e-3 * fabs(want));
    }
    /* Wk far above f2: |W| ~ f2^2 f4^2 / (f3 f^3). */
    f = 1e5;
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WK, f),
                100.0 * 100.0 * 12.5 * 12.5 / (12.5 * f * f * f), 0, 1e-3);
    /* Wd far above f2: |W| ~ f2^2 f4^2 / (f3 f^3) too (no step). */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WD, f),
                100.0 * 100.0 * 2.0 * 2.0 / (2.0 * f * f * f), 0, 1e-3);
    /* Wj mid-band: only the step, whose high-frequency gain is 1. */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WJ, 31.6), 1.0, 0, 2e-3);

    for (w = 0; w < (int)RF_WEIGHT_COUNT; w++) {
        rf_weight ww = (rf_weight)w;
        double g_lo = rf_weighting_gain(ww, 1e-5), g_hi = rf_weighting_gain(ww, 1e6);
        double complex h = rf_weighting_response(ww, 3.385);
        CHECK(g_lo < 1e-7);
        CHECK(g_hi < 1e-7);
        CHECK(rf_weighting_gain(ww, 0.0) == 0.0);
        CHECK(rf_weighting_gain(ww, INFINITY) == 0.0);
        CHECK_CLOSE(rf_weighting_gain(ww, 3.385), cabs(h), 0, 1e-15);
        CHECK(isnan(rf_weighting_gain(ww, -1.0)));
        CHECK(isnan(rf_weighting_gain(ww, NAN)));
    }
    CHECK(isnan(rf_weighting_gain(RF_WEIGHT_COUNT, 1.0)));
    CHECK(isnan(creal(rf_weighting_response((rf_weight)-1, 1.0))));
}

static void test_peaks(void)
{
    /* Wf (motion sickness) passes 0.1-0.5 Hz: gain near 1 at 0.16 Hz, small at
     * 2 Hz (the low-pass at 0.63 Hz and the transition at 0.25 Hz). */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WF, 0.16), 1.0, 0.01, 0);
    CHECK(rf_weighting_gain(RF_WEIGHT_WF, 2.0) < 0.01);
    /* Wc: flat (~1) between the band-pass and the 8 Hz transition. */
    CHECK_CLOSE(rf_weighting_gain(RF_WEIGHT_WC, 2.0), 1.0, 0.015, 0);
}

static void test_names_params(void)
{
    rf_weight w = RF_WEIGHT_WK;
    rf_weighting_params p;
    int i;
    for (i = 0; i < (int)RF_WEIGHT_COUNT; i++) {
        CHECK(rf_weighting_from_name(rf_weighting_name((rf_weight)i), &w) == RF_OK);
        CHECK(w == (rf_weight)i);
    }
    CHECK(rf_weighting_from_name("wk", &w) == RF_EINVAL);
    CHECK(rf_weighting_from_name("Wk ", &w) == RF_EINVAL);
    CHECK(rf_weighting_from_name("", &w) == RF_EINVAL);
    CHECK(rf_weighting_from_name(NULL, &w) == RF_EINVAL);
    CHECK(rf_weighting_from_name("Wk", NULL) == RF_EINVAL);
    CHECK(strcmp(rf_weighting_name(RF_WEIGHT_COUNT), "?") == 0);
    CHECK(rf_weighting_params_get(RF_WEIGHT_WK, &p) == RF_OK);
    CHECK(p.f1_hz == 0.4 && p.f2_hz == 100.0 && p.f3_hz == 12.5 && p.f4_hz == 12.5);
    CHECK(p.q4 == 0.63 && p.f5_hz == 2.37 && p.q5 == 0.91 && p.f6_hz == 3.35);
    CHECK(p.q6 == 0.91 && p.k == 1.0);
    CHECK(rf_weighting_params_get(RF_WEIGHT_WD, &p) == RF_OK);
    CHECK(p.f3_hz == 2.0 && p.f4_hz == 2.0 && isinf(p.f5_hz) && isinf(p.f6_hz));
    CHECK(rf_weighting_params_get(RF_WEIGHT_COUNT, &p) == RF_EINVAL);
    CHECK(rf_weighting_params_get(RF_WEIGHT_WK, NULL) == RF_EINVAL);
}

int main(void)
{
    test_iso8041_reference();
    test_iso2631_table3();
    test_we();
    test_direct_form();
    test_limits();
    test_peaks();
    test_names_params();
    return check_summary();
}
