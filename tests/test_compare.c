/* Two settings compared: crossovers against closed forms, band mean squares. */
#include <math.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/closed.h"
#include "ridefrf/compare.h"

#define PI 3.14159265358979323846


static rf_model quarter(double cs, double kt)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    set_key(&m, RF_K_MS, 240.5); set_key(&m, RF_K_MU, 43.25); set_key(&m, RF_K_KS, 12385);
    set_key(&m, RF_K_CS, cs); set_key(&m, RF_K_KT, kt); set_key(&m, RF_K_CT, 0);
    return m;
}

typedef struct {
    rf_model m;
    rf_system s;
    rf_frf *w;
    rf_input in;
    rf_output out;
    rf_compare_side side;
} setting;

static void make(setting *x, double cs, double kt, const char *input, const char *output)
{
    x->m = quarter(cs, kt);
    CHECK(rf_system_assemble(&x->m, &x->s) == RF_OK);
    CHECK(rf_system_input(&x->s, input, 0, &x->in) == RF_OK);
    CHECK(rf_system_output_find(&x->s, output, &x->out) == RF_OK);
    x->w = rf_frf_alloc(&x->s);
    CHECK(x->w != NULL);
    x->side.frf = x->w;
    x->side.in = &x->in;
    x->side.out = &x->out;
}

/* With a rigid tire the body sees its base moved by the road: all damping
 * curves of |zs/zr| pass through one point, ω = √2·ωn (1-DOF base
 * excitation). Hard is better below it, soft above. */
static void test_invariant_point(void)
{
    setting a, b;
    rf_grid g = {1, 0.1, 100, 2000};
    rf_compare_cross cr[8];
    size_t n = 0;
    int first = -1;
    make(&a, 700, 1e13, "road", "zs");
    make(&b, 1500, 1e13, "road", "zs");
    CHECK(rf_compare_crossings(&a.side, &b.side, &g, cr, 8, &n, &first) == RF_OK);
    CHECK(n == 1 && first == 1);
    CHECK_CLOSE(cr[0].f_hz, sqrt(2 * 12385 / 240.5) / (2 * PI), 0, 1e-6);
    CHECK(cr[0].below == 1);
    rf_frf_free(a.w);
    rf_frf_free(b.w);
}

/* Real tire: each crossover of body acceleration per road displacement is
 * where the closed-form transmissibilities (closed.h) have equal moduli. */
static void test_closed_form_crossings(void)
{
    setting a, b;
    rf_grid g = {1, 0.1, 100, 3000};
    rf_compare_cross cr[8];
    size_t n = 0, i;
    make(&a, 700, 200000, "road", "zs_acc");
    make(&b, 1500, 200000, "road", "zs_acc");
    CHECK(rf_compare_crossings(&a.side, &b.side, &g, cr, 8, &n, NULL) == RF_OK);
    CHECK(n >= 1 && n <= 8);
    for (i = 0; i < n && i < 8; i++) {
        double ha = cabs(rf_closed_quarter(&a.m, cr[i].f_hz).ts_acc);
        double hb = cabs(rf_closed_quarter(&b.m, cr[i].f_hz).ts_acc);
        CHECK_CLOSE(ha, hb, 0, 1e-9);
        /* the better side swaps at each crossover */
        if (i) CHECK(cr[i].below != cr[i - 1].below);
    }
    CHECK(cr[0].below == 1 && cr[0].f_hz > 1.0 && cr[0].f_hz < 3.0);
    /* only the count when max is 0 */
    {
        size_t n0 = 0;
        CHECK(rf_compare_crossings(&a.side, &b.side, &g, NULL, 0, &n0, NULL) == RF_OK);
        CHECK(n0 == n);
    }
    /* A against itself: ties everywhere, no crossover */
    {
        size_t n1 = 5;
        int first = 3;
        CHECK(rf_compare_crossings(&a.side, &a.side, &g, cr, 8, &n1, &first) == RF_OK);
        CHECK(n1 == 0 && first == -1);
    }
    CHECK(rf_compare_crossings(&a.side, NULL, &g, cr, 8, &n, NULL) == RF_EINVAL);
    CHECK(rf_compare_crossings(&a.side, &b.side, &g, NULL, 8, &n, NULL) == RF_EINVAL);

    {
        /* against a fine trapezoid in ln f on 1..5 Hz */
        double lo = 1, hi = 5, sum = 0, du = log(hi / lo) / 20000;
        setting z;
        int k;
        make(&z, 950, 200000, "road", "zs");
        /* |zs/zr| -> 1 far below the body mode */
        CHECK_CLOSE(rf_compare_band_ms(&z.side, 1e-4, 2e-4, 8), 1.0, 0, 1e-6);
        for (k = 0; k <= 20000; k++) {
            double h = rf_compare_mag(&z.side, lo * exp(du * k));
            sum += (k == 0 || k == 20000 ? 0.5 : 1.0) * h * h * du;
        }
        CHECK_CLOSE(rf_compare_band_ms(&z.side, lo, hi, 400), sum / log(hi / lo), 0, 1e-6);
        CHECK(isnan(rf_compare_band_ms(&z.side, 5, 1, 400)));
        /* A against itself ties; against |H|^2 of the trapezoid above */
        CHECK_CLOSE(rf_compare_band_db(&z.side, &z.side, lo, hi), 0, 1e-12, 0);
        CHECK_CLOSE(rf_compare_band_db(&z.side, &a.side, lo, hi),
                    10 * log10(sum / log(hi / lo) / rf_compare_band_ms(&a.side, lo, hi, 400)),
                    1e-5, 0);   /* 4.34 dB x the 1e-6 of the trapezoid */
        CHECK(isnan(rf_compare_band_db(&z.side, &a.side, hi, lo)));
        rf_frf_free(z.w);
    }
    rf_frf_free(a.w);
    rf_frf_free(b.w);
}

/* Region edges: fmin, fb, fw/√2, fw·√2, fmax. */
static void test_regions(void)
{
    rf_grid g;
    double e[RF_COMPARE_NREGION + 1];
    char err[128];
    if (!CHECK(rf_grid_parse("log:0.1:100:50", &g, err, sizeof err) == RF_OK)) return;
    CHECK(rf_compare_regions(&g, 1.13, 10.7, e) == 1);
    CHECK_CLOSE(e[0], 0.1, 0, 1e-15);
    CHECK(e[1] == 1.13);
    CHECK_CLOSE(e[2] * e[3], 10.7 * 10.7, 0, 1e-15);
    CHECK_CLOSE(e[3] / e[2], 2, 0, 1e-15);
    CHECK_CLOSE(e[4], 100, 0, 1e-15);
    CHECK(rf_compare_regions(&g, 9, 10.7, e) == 0);     /* not half an octave apart */
    CHECK(rf_compare_regions(&g, NAN, 10.7, e) == 0);
    CHECK(strcmp(rf_compare_region_name(2), "wheel_hop") == 0);
    CHECK(rf_compare_region_name(RF_COMPARE_NREGION) == NULL);
}

int main(void)
{
    test_regions();
    test_invariant_point();
    test_closed_form_crossings();
    return check_summary();
}
