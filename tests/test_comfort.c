/* Tests for ride comfort (src/ride/comfort.c).
 * References: |H|·A/√2 from rf_frf_eval with separate per-wheel inputs and
 * explicit delays, and from the quarter-car closed forms; a 1-DOF damper-only
 * body with an analytic RMS integral; a fine independent trapezoid on a
 * linear grid; the exact √(Gd(n0)·V) scaling of w = 2 roads; band and label
 * boundaries exactly at their limits; grid doubling. On a failed trapezoid
 * comparison the integrand is left in test_comfort_fail.dat. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ridefrf/closed.h"
#include "ridefrf/comfort.h"
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/road.h"
#include "ridefrf/weighting.h"
#include "check.h"
#include "scratch.h"

#define PI 3.14159265358979323846
#define G 9.80665

static const char *const models[] = {"examples/hegazy2013_rig.car", "examples/rmit_quarter.car",
                                     "examples/hatchback_half.car", "examples/rmit_half.car",
                                     "examples/sedan_full.car"};
#define NMODELS (sizeof models / sizeof models[0])

static int load(const char *path, rf_model *m, rf_system *s)
{
    char err[256];
    if (rf_model_load(path, m, err, sizeof err) != RF_OK) {
        fprintf(stderr, "%s\n", err);
        return 0;
    }
    return rf_system_assemble(m, s) == RF_OK;
}

/* Names of the comfort outputs, written out per model kind (doc/interface.md §7). */
static void names(rf_model_kind k, const char **acc, const char **travel,
                  const char **tire, const char **wheel)
{
    static const char *const t[3][4] = {
        {"zs_acc", "travel", "tire_force", "zu_acc"},
        {"z_acc", "travel_f", "tire_force_f", "zu_f_acc"},
        {"z_acc", "travel_fl", "tire_force_fl", "zu_fl_acc"}};
    *acc = t[k][0]; *travel = t[k][1]; *tire = t[k][2]; *wheel = t[k][3];
}

/* Static load of the first corner straight from the model values. */
static double static_load(const rf_model *m)
{
    const double *v = m->v;
    switch (m->kind) {
    case RF_QUARTER: return (v[RF_K_MS] + v[RF_K_MU]) * G;
    case RF_HALF: return (v[RF_K_MS] * v[RF_K_B] / (v[RF_K_A] + v[RF_K_B]) + v[RF_K_MUF]) * G;
    case RF_FULL:
        return (v[RF_K_MS] * v[RF_K_B] / (2 * (v[RF_K_A] + v[RF_K_B])) + v[RF_K_MUF]) * G;
    }
    return NAN;
}

/* H of the four comfort outputs to the common road, built independently of
 * rf_system_input("road"): the sum over wheels of the single-wheel response
 * times exp(−jω·delay), rear wheels (x < 0) delayed by (a+b)/V. */
static void h_road(rf_frf *w, const rf_system *s, const rf_output *outs, double speed,
                   double f, double complex *h)
{
    size_t q, k;
    for (k = 0; k < 4; k++) h[k] = 0;
    for (q = 0; q < s->nw; q++) {
        rf_input in;
        double complex hq[4];
        double delay = s->wheel_x[q] < 0 ? s->wheelbase / speed : 0.0;
        rf_system_input(s, s->wheel[q], speed, &in);
        rf_frf_eval(w, &in, outs, 4, f, hq);
        for (k = 0; k < 4; k++) h[k] += hq[k] * cexp(-I * 2 * PI * f * delay);
    }
}

static void find_outputs(const rf_model *m, const rf_system *s, rf_output *outs)
{
    const char *n[4];
    size_t k;
    names(m->kind, &n[0], &n[1], &n[2], &n[3]);
    for (k = 0; k < 4; k++) CHECK(rf_system_output_find(s, n[k], &outs[k]) == RF_OK);
}

static void test_classifiers(void)
{
    static const double lim[] = {0.315, 0.63, 1.0, 1.6, 2.5};
    static const char *const lab[] = {"not uncomfortable", "a little uncomfortable",
                                      "fairly uncomfortable", "uncomfortable",
                                      "very uncomfortable", "extremely uncomfortable"};
    int i;
    /* bands: 0.04 exactly is medium, 0.06 exactly is medium, above is rough */
    CHECK(rf_comfort_band_of(0.0) == RF_COMFORT_SMOOTH);
    CHECK(rf_comfort_band_of(nextafter(0.04, 0.0)) == RF_COMFORT_SMOOTH);
    CHECK(rf_comfort_band_of(0.04) == RF_COMFORT_MEDIUM);
    CHECK(rf_comfort_band_of(0.05) == RF_COMFORT_MEDIUM);
    CHECK(rf_comfort_band_of(0.06) == RF_COMFORT_MEDIUM);
    CHECK(rf_comfort_band_of(nextafter(0.06, 1.0)) == RF_COMFORT_ROUGH);
    CHECK(rf_comfort_band_of(INFINITY) == RF_COMFORT_ROUGH);
    CHECK(rf_comfort_band_of(NAN) == RF_COMFORT_BAND_UNDEFINED);
    CHECK(strcmp(rf_comfort_band_name(RF_COMFORT_SMOOTH), "smooth") == 0);
    CHECK(strcmp(rf_comfort_band_name(RF_COMFORT_MEDIUM), "medium") == 0);
    CHECK(strcmp(rf_comfort_band_name(RF_COMFORT_ROUGH), "rough") == 0);
    CHECK(strcmp(rf_comfort_band_name(RF_COMFORT_BAND_UNDEFINED), "undefined") == 0);
    CHECK(strcmp(rf_comfort_band_name((rf_comfort_band)42), "?") == 0);
    CHECK(RF_COMFORT_BAND_MEDIUM_G == 0.04 && RF_COMFORT_BAND_ROUGH_G == 0.06);

    /* reactions: each limit belongs to the label above it */
    CHECK(rf_comfort_reaction_of(0.0) == RF_COMFORT_NOT_UNCOMFORTABLE);
    for (i = 0; i < 5; i++) {
        CHECK(rf_comfort_reaction_of(nextafter(lim[i], 0.0)) == (rf_comfort_reaction)i);
        CHECK(rf_comfort_reaction_of(lim[i]) == (rf_comfort_reaction)(i + 1));
        CHECK(rf_comfort_reaction_of(nextafter(lim[i], 10.0)) == (rf_comfort_reaction)(i + 1));
    }
    CHECK(rf_comfort_reaction_of(1e300) == RF_COMFORT_EXTREMELY_UNCOMFORTABLE);
    CHECK(rf_comfort_reaction_of(INFINITY) == RF_COMFORT_EXTREMELY_UNCOMFORTABLE);
    CHECK(rf_comfort_reaction_of(NAN) == RF_COMFORT_REACTION_UNDEFINED);
    for (i = 0; i < 6; i++)
        CHECK(strcmp(rf_comfort_reaction_name((rf_comfort_reaction)i), lab[i]) == 0);
    CHECK(strcmp(rf_comfort_reaction_name(RF_COMFORT_REACTION_UNDEFINED), "undefined") == 0);
    CHECK(strcmp(rf_comfort_reaction_name((rf_comfort_reaction)-1), "?") == 0);
    CHECK(RF_COMFORT_ISO_LITTLE == 0.315 && RF_COMFORT_ISO_FAIRLY == 0.63 &&
          RF_COMFORT_ISO_UNCOMF == 1.0 && RF_COMFORT_ISO_VERY == 1.6 &&
          RF_COMFORT_ISO_EXTREMELY == 2.5);
}

/* Sine roads: RMS = |H(V/L)|·A/√2 for every model, several speeds. */
static void test_sine(void)
{
    size_t mi;
    for (mi = 0; mi < NMODELS; mi++) {
        rf_model m;
        rf_system s;
        rf_output outs[4];
        rf_frf *fw;
        rf_comfort *w;
        double speed;
        const char *n[4];
        if (!CHECK(load(models[mi], &m, &s))) continue;
        find_outputs(&m, &s, outs);
        names(m.kind, &n[0], &n[1], &n[2], &n[3]);
        fw = rf_frf_alloc(&s);
        w = rf_comfort_alloc(&s);
        if (!CHECK(fw && w)) { rf_frf_free(fw); rf_comfort_free(w); continue; }
        for (speed = 1.385; speed < 40; speed *= 1.7) {
            rf_road r = {RF_ROAD_SINE, 0.0237, 3.85, 0, NULL, NULL};
            rf_comfort_result res;
            double complex h[4];
            double f = speed / 3.85, k = 0.0237 / sqrt(2.0), load0 = static_load(&m);
            CHECK(rf_comfort_eval(w, &r, speed, 0, &res) == RF_OK);
            h_road(fw, &s, outs, speed, f, h);
            CHECK_CLOSE(res.f_excitation_hz, f, 0, 1e-15);
            CHECK_CLOSE(res.rms_acc, cabs(h[0]) * k, 0, 1e-12);
            CHECK_CLOSE(res.rms_travel, cabs(h[1]) * k, 0, 1e-12);
            CHECK_CLOSE(res.rms_tire_force, cabs(h[2]) * k, 0, 1e-12);
            CHECK_CLOSE(res.rms_wheel_acc, cabs(h[3]) * k, 0, 1e-12);
            CHECK_CLOSE(res.static_load_n, load0, 0, 1e-14);
            CHECK_CLOSE(res.rms_tire_force_ratio, cabs(h[2]) * k / load0, 0, 1e-12);
            CHECK_CLOSE(res.rms_acc_g, res.rms_acc / G, 0, 1e-15);
            CHECK_CLOSE(res.rms_acc_wk, rf_weighting_gain(RF_WEIGHT_WK, f) * res.rms_acc, 0, 1e-15);
            CHECK(res.band == rf_comfort_band_of(res.rms_acc_g));
            CHECK(res.iso2631 == rf_comfort_reaction_of(res.rms_acc_wk));
            CHECK(res.n_intervals == 0 && res.rel_err_est == 0);
            if (m.kind == RF_QUARTER) {   /* closed forms */
                rf_closed cl = rf_closed_quarter(&m, f);
                CHECK_CLOSE(res.rms_acc, cabs(cl.ts_acc) * k, 0, 1e-10);
                CHECK_CLOSE(res.rms_wheel_acc, cabs(cl.tu_acc) * k, 0, 1e-10);
                CHECK_CLOSE(res.rms_travel, cabs(cl.travel) * k, 0, 1e-10);
                CHECK_CLOSE(res.rms_tire_force, cabs(cl.tire_force) * k, 0, 1e-10);
            }
            CHECK(strcmp(res.acc_output, n[0]) == 0 && strcmp(res.travel_output, n[1]) == 0 &&
                  strcmp(res.tire_output, n[2]) == 0 && strcmp(res.wheel_acc_output, n[3]) == 0);
        }
        /* Wk at exactly 1 Hz: ISO 8041-1 reference factor 0.4825 */
        {
            rf_road r = {RF_ROAD_SINE, 0.01, 2.385, 0, NULL, NULL};
            rf_comfort_result res;
            CHECK(rf_comfort_eval(w, &r, 2.385, 0, &res) == RF_OK);
            CHECK_CLOSE(res.rms_acc_wk / res.rms_acc, 0.4825, 0, 1e-3);
        }
        rf_frf_free(fw);
        rf_comfort_free(w);
    }
}

/* The hegazy rig at 25 mm, λ = 1.85 m: our own linear numbers of
 * doc/seed-data.md (cs = 700 and 950), which are |H|·A/√2 to 4 digits. */
static void test_seed000(void)
{
    static const struct { double cs, f, sprung, unsprung; } ref[] = {
        {700, 1.85, 1.522, 2.308}, {700, 2.9, 1.512, NAN}, {700, 1.38, NAN, 1.282},
        {950, 1.85, 1.655, 2.356}, {950, 2.9, 1.811, NAN}, {950, 1.38, NAN, 1.334}};
    size_t i;
    for (i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        rf_model m;
        rf_system s;
        char err[128], set[32];
        rf_road r = {RF_ROAD_SINE, 0.025, 1.85, 0, NULL, NULL};
        rf_comfort_result res;
        rf_comfort *w;
        if (!CHECK(load(models[0], &m, &s))) return;
        snprintf(set, sizeof set, "cs=%g", ref[i].cs);
        CHECK(rf_model_set(&m, set, err, sizeof err) == RF_OK);
        rf_system_assemble(&m, &s);
        w = rf_comfort_alloc(&s);
        if (!CHECK(w != NULL)) return;
        CHECK(rf_comfort_eval(w, &r, ref[i].f * 1.85, 0, &res) == RF_OK);
        if (!isnan(ref[i].sprung)) CHECK_CLOSE(res.rms_acc, ref[i].sprung, 6e-4, 0);
        if (!isnan(ref[i].unsprung)) CHECK_CLOSE(res.rms_wheel_acc, ref[i].unsprung, 6e-4, 0);
        rf_comfort_free(w);
    }
}

/* Independent trapezoid on a uniform linear grid of npts points over
 * 0.5–80 Hz, delays applied by hand; returns the five RMS values
 * (acc, travel, tire force, wheel acc, Wk acc). */
static void trapezoid(const rf_system *s, const rf_output *outs, int cls, double speed,
                      size_t npts, double *rms, FILE *dump)
{
    rf_frf *fw = rf_frf_alloc(s);
    double sum[5] = {0}, df = (80.0 - 0.5) / (double)(npts - 1);
    size_t i, k;
    for (i = 0; i < npts; i++) {
        double f = 0.5 + df * (double)i, wt = (i == 0 || i == npts - 1) ? 0.5 : 1.0;
        double gd = rf_road_iso8608_gd_n0(cls) * 0.01 * speed / (f * f);
        double complex h[4];
        double wk = rf_weighting_gain(RF_WEIGHT_WK, f);
        h_road(fw, s, outs, speed, f, h);
        for (k = 0; k < 4; k++) sum[k] += wt * cabs(h[k]) * cabs(h[k]) * gd;
        sum[4] += wt * wk * wk * cabs(h[0]) * cabs(h[0]) * gd;
        if (dump && i % 64 == 0)
            fprintf(dump, "%.12g %.12g %.12g\n", f, cabs(h[0]) * cabs(h[0]) * gd,
                    cabs(h[1]) * cabs(h[1]) * gd);
    }
    for (k = 0; k < 5; k++) rms[k] = sqrt(sum[k] * df);
    rf_frf_free(fw);
}

static int compare_trapezoid(const char *path, const char *set, int cls, double speed,
                             size_t npts, double rel)
{
    rf_model m;
    rf_system s;
    rf_output outs[4];
    rf_comfort *w;
    rf_comfort_result res;
    rf_road r = {RF_ROAD_ISO8608, 0, 0, cls, NULL, NULL};
    double ref[5];
    char err[128];
    int ok = 1;
    if (!CHECK(load(path, &m, &s))) return 0;
    if (set) {
        CHECK(rf_model_set(&m, set, err, sizeof err) == RF_OK);
        rf_system_assemble(&m, &s);
    }
    find_outputs(&m, &s, outs);
    w = rf_comfort_alloc(&s);
    if (!CHECK(w != NULL)) return 0;
    CHECK(rf_comfort_eval(w, &r, speed, 0, &res) == RF_OK);
    trapezoid(&s, outs, cls, speed, npts, ref, NULL);
    ok &= CHECK_CLOSE(res.rms_acc, ref[0], 0, rel);
    ok &= CHECK_CLOSE(res.rms_travel, ref[1], 0, rel);
    ok &= CHECK_CLOSE(res.rms_tire_force, ref[2], 0, rel);
    ok &= CHECK_CLOSE(res.rms_wheel_acc, ref[3], 0, rel);
    ok &= CHECK_CLOSE(res.rms_acc_wk, ref[4], 0, rel);
    CHECK_CLOSE(res.rms_tire_force_ratio, ref[2] / static_load(&m), 0, rel);
    CHECK(isnan(res.f_excitation_hz));
    if (!ok) {
        FILE *d = scratch_dump("test_comfort_fail");
        if (d) {
            fprintf(d, "# %s %s class %d V %g: f_hz acc_integrand travel_integrand\n", path,
                    set ? set : "", cls, speed);
            trapezoid(&s, outs, cls, speed, npts, ref, d);
            fclose(d);
        }
    }
    rf_comfort_free(w);
    return ok;
}

static void test_iso_trapezoid(void)
{
    /* seed vehicles; trapezoid error with 2e5 points is < 1e-7 relative */
    compare_trapezoid(models[0], NULL, 2, 6.9444444444, 200001, 1e-6);
    compare_trapezoid(models[1], NULL, 4, 12.5, 200001, 1e-6);
    compare_trapezoid(models[2], NULL, 2, 25 / 3.6, 200001, 1e-6);
    compare_trapezoid(models[3], NULL, 1, 2.2, 200001, 1e-6);
    compare_trapezoid(models[4], NULL, 3, 17.3, 200001, 1e-6);
    /* a lightly damped rig (body zeta ~0.006, wheel hop ~0.003): needs the
     * mode-resolved grid; 0.1 % is the accuracy doc/interface.md §7 states */
    compare_trapezoid(models[0], "cs=20", 2, 6.9444444444, 400001, 1e-3);
}

/* Damper-only body: m x'' + c x' = c u' (no spring), plus a stiff, well
 * damped decoupled wheel DOF that the road does not drive. Then
 * |x/u|² = a²/(a²+f²), a = c/(2πm), and with Gd = C/f², C = Gd(n0) n0² V,
 *   rms_acc² = (2π)⁴ C a² [ (f2 − f1) − a (atan(f2/a) − atan(f1/a)) ]. */
static void test_closed_form(void)
{
    rf_system s;
    rf_comfort *w;
    rf_comfort_result res, res2;
    double mb = 287.3, c = 1385.0, a = c / (2 * PI * mb), speed = 13.7, want, C;
    int cls;
    memset(&s, 0, sizeof s);
    s.n = 2;
    s.nw = 1;
    s.m[0] = mb;
    s.c[0] = c;
    s.cr[0] = c;                       /* body driven through the damper */
    s.m[3] = 31.0;                     /* wheel: fn ~ 5 kHz, zeta 0.5 */
    s.k[3] = 31.0 * pow(2 * PI * 5000.0, 2);
    s.c[3] = 2 * 0.5 * sqrt(s.k[3] * 31.0);
    strcpy(s.dof[0], "zs");
    strcpy(s.dof[1], "zu");
    strcpy(s.wheel[0], "road");
    s.static_load[0] = (mb + 31.0) * G;
    w = rf_comfort_alloc(&s);
    if (!CHECK(w != NULL)) return;
    for (cls = 0; cls <= 7; cls += 3) {
        rf_road r = {RF_ROAD_ISO8608, 0, 0, cls, NULL, NULL};
        C = rf_road_iso8608_gd_n0(cls) * 0.01 * speed;
        want = sqrt(pow(2 * PI, 4) * C * a * a *
                    ((80.0 - 0.5) - a * (atan(80.0 / a) - atan(0.5 / a))));
        CHECK(rf_comfort_eval(w, &r, speed, 0, &res) == RF_OK);
        CHECK_CLOSE(res.rms_acc, want, 0, 1e-7);
        /* fixed grids converge at Simpson's h⁴ rate */
        CHECK(rf_comfort_eval(w, &r, speed, 64, &res) == RF_OK);
        CHECK(rf_comfort_eval(w, &r, speed, 128, &res2) == RF_OK);
        CHECK(fabs(res2.rms_acc - want) < fabs(res.rms_acc - want) / 8);
        CHECK(res.n_intervals == 64 && res2.n_intervals == 128);
    }
    rf_comfort_free(w);
}

/* RMS ∝ √(Gd(n0)·V) for w = 2: classes ×2 each (any model, the grid does not
 * depend on the class), and √V for the quarter car (no delay: same grid). */
static void test_scaling(void)
{
    size_t mi;
    for (mi = 0; mi < NMODELS; mi++) {
        rf_model m;
        rf_system s;
        rf_comfort *w;
        rf_comfort_result r0, r1;
        int k;
        double v;
        if (!CHECK(load(models[mi], &m, &s))) continue;
        w = rf_comfort_alloc(&s);
        if (!CHECK(w != NULL)) continue;
        for (v = 2.385; v < 40; v *= 2.9) {
            rf_road ra = {RF_ROAD_ISO8608, 0, 0, 0, NULL, NULL};
            CHECK(rf_comfort_eval(w, &ra, v, 0, &r0) == RF_OK);
            for (k = 1; k <= 7; k++) {
                rf_road rk = {RF_ROAD_ISO8608, 0, 0, k, NULL, NULL};
                double f = ldexp(1.0, k);
                CHECK(rf_comfort_eval(w, &rk, v, 0, &r1) == RF_OK);
                CHECK_CLOSE(r1.rms_acc, f * r0.rms_acc, 0, 1e-12);
                CHECK_CLOSE(r1.rms_acc_wk, f * r0.rms_acc_wk, 0, 1e-12);
                CHECK_CLOSE(r1.rms_travel, f * r0.rms_travel, 0, 1e-12);
                CHECK_CLOSE(r1.rms_tire_force_ratio, f * r0.rms_tire_force_ratio, 0, 1e-12);
                CHECK_CLOSE(r1.rms_wheel_acc, f * r0.rms_wheel_acc, 0, 1e-12);
                CHECK(r1.n_intervals == r0.n_intervals);
            }
            if (m.kind == RF_QUARTER) {
                rf_road rc = {RF_ROAD_ISO8608, 0, 0, 2, NULL, NULL};
                double v2 = v * 3.17;
                CHECK(rf_comfort_eval(w, &rc, v, 0, &r0) == RF_OK);
                CHECK(rf_comfort_eval(w, &rc, v2, 0, &r1) == RF_OK);
                CHECK_CLOSE(r1.rms_acc / r0.rms_acc, sqrt(3.17), 0, 1e-12);
                CHECK_CLOSE(r1.rms_acc_wk / r0.rms_acc_wk, sqrt(3.17), 0, 1e-12);
                CHECK_CLOSE(r1.rms_travel / r0.rms_travel, sqrt(3.17), 0, 1e-12);
                CHECK_CLOSE(r1.rms_wheel_acc / r0.rms_wheel_acc, sqrt(3.17), 0, 1e-12);
                CHECK_CLOSE(r1.rms_tire_force_ratio / r0.rms_tire_force_ratio, sqrt(3.17), 0,
                            1e-12);
            }
        }
        rf_comfort_free(w);
    }
}

/* The automatic grid: doubling it (twice) changes every RMS by < 0.1 % —
 * in fact < 1e-5 — for every model over the speed range of the seeds,
 * and for lightly damped variants. */
static void check_doubling(const rf_system *s, int cls, double speed)
{
    rf_comfort *w = rf_comfort_alloc(s);
    rf_comfort_result r0, r1, r2;
    rf_road r = {RF_ROAD_ISO8608, 0, 0, cls, NULL, NULL};
    if (!CHECK(w != NULL)) return;
    CHECK(rf_comfort_eval(w, &r, speed, 0, &r0) == RF_OK);
    CHECK(r0.n_intervals >= RF_COMFORT_N_MIN && r0.n_intervals <= RF_COMFORT_N_MAX);
    CHECK((r0.n_intervals & (r0.n_intervals - 1)) == 0);
    CHECK(r0.rel_err_est <= RF_COMFORT_REL_TOL / 30);
    CHECK(rf_comfort_eval(w, &r, speed, r0.n_intervals, &r1) == RF_OK);
    CHECK(r1.rms_acc == r0.rms_acc && r1.rms_wheel_acc == r0.rms_wheel_acc);
    CHECK(rf_comfort_eval(w, &r, speed, 2 * r0.n_intervals, &r1) == RF_OK);
    CHECK(rf_comfort_eval(w, &r, speed, 4 * r0.n_intervals, &r2) == RF_OK);
    CHECK_CLOSE(r1.rms_acc, r0.rms_acc, 0, 1e-5);
    CHECK_CLOSE(r1.rms_acc_wk, r0.rms_acc_wk, 0, 1e-5);
    CHECK_CLOSE(r1.rms_travel, r0.rms_travel, 0, 1e-5);
    CHECK_CLOSE(r1.rms_tire_force_ratio, r0.rms_tire_force_ratio, 0, 1e-5);
    CHECK_CLOSE(r1.rms_wheel_acc, r0.rms_wheel_acc, 0, 1e-5);
    CHECK_CLOSE(r2.rms_acc, r1.rms_acc, 0, 1e-5);
    CHECK_CLOSE(r2.rms_travel, r1.rms_travel, 0, 1e-5);
    CHECK_CLOSE(r2.rms_wheel_acc, r1.rms_wheel_acc, 0, 1e-5);
    rf_comfort_free(w);
}

static void test_doubling(void)
{
    static const char *const light[] = {"cs=20", "cs=20,kt=180000", NULL};
    size_t mi;
    double v;
    for (mi = 0; mi < NMODELS; mi++) {
        rf_model m;
        rf_system s;
        if (!CHECK(load(models[mi], &m, &s))) continue;
        for (v = 2.5; v <= 10.0; v += 2.5) check_doubling(&s, 2, v);
        check_doubling(&s, 7, 33.3);
    }
    for (mi = 0; light[mi]; mi++) {
        rf_model m;
        rf_system s;
        rf_comfort *w;
        rf_comfort_result res;
        rf_road r = {RF_ROAD_ISO8608, 0, 0, 3, NULL, NULL};
        char err[128], buf[64], *p;
        if (!CHECK(load(models[0], &m, &s))) continue;
        snprintf(buf, sizeof buf, "%s", light[mi]);
        for (p = strtok(buf, ","); p; p = strtok(NULL, ","))
            CHECK(rf_model_set(&m, p, err, sizeof err) == RF_OK);
        rf_system_assemble(&m, &s);
        check_doubling(&s, 3, 9.1);
        /* lightly damped: the modes, not the floor, set the grid */
        w = rf_comfort_alloc(&s);
        CHECK(rf_comfort_eval(w, &r, 9.1, 0, &res) == RF_OK);
        CHECK(res.n_intervals > RF_COMFORT_N_MIN);
        rf_comfort_free(w);
    }
    /* a slow half car: the wheelbase-delay ripple sets the grid */
    {
        rf_model m;
        rf_system s;
        rf_comfort *w;
        rf_comfort_result res;
        rf_road r = {RF_ROAD_ISO8608, 0, 0, 1, NULL, NULL};
        if (CHECK(load(models[2], &m, &s))) {
            check_doubling(&s, 1, 0.37);
            w = rf_comfort_alloc(&s);
            CHECK(rf_comfort_eval(w, &r, 0.37, 0, &res) == RF_OK);
            CHECK(res.n_intervals >= 16384);
            rf_comfort_free(w);
        }
    }
}

static void test_errors(void)
{
    rf_model m;
    rf_system s;
    rf_comfort *w;
    rf_comfort_result res, keep;
    rf_road iso = {RF_ROAD_ISO8608, 0, 0, 2, NULL, NULL}, sine = {RF_ROAD_SINE, 0.01, 2.0, 0, NULL, NULL}, bad;
    char err[128];
    CHECK(rf_comfort_alloc(NULL) == NULL);
    rf_comfort_free(NULL);
    if (!CHECK(load(models[2], &m, &s))) return;
    w = rf_comfort_alloc(&s);
    if (!CHECK(w != NULL)) return;
    memset(&keep, 0x5a, sizeof keep);
    res = keep;
    CHECK(rf_comfort_eval(NULL, &iso, 5, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, NULL, 5, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, 5, 0, NULL) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, 0, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, -5, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, NAN, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, INFINITY, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &sine, 0, 0, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, 5, 6, &res) == RF_EINVAL);     /* not a multiple of 4 */
    CHECK(rf_comfort_eval(w, &iso, 5, 2, &res) == RF_EINVAL);
    CHECK(rf_comfort_eval(w, &iso, 5, 2 * RF_COMFORT_N_MAX, &res) == RF_EINVAL);
    bad = iso; bad.iso_class = 8;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    bad.iso_class = -1;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    bad = sine; bad.amp_m = 0;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    bad = sine; bad.wavelength_m = -1;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    bad = sine; bad.amp_m = INFINITY;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    bad = sine; bad.kind = (rf_road_kind)0;
    CHECK(rf_comfort_eval(w, &bad, 5, 0, &res) == RF_EINVAL);
    CHECK(memcmp(&res, &keep, sizeof res) == 0);   /* untouched on RF_EINVAL */
    /* a sine road ignores n_intervals */
    CHECK(rf_comfort_eval(w, &sine, 5, 6, &res) == RF_OK);
    rf_comfort_free(w);

    /* undamped: the ISO integral of an undamped resonance does not converge */
    if (!CHECK(load(models[0], &m, &s))) return;
    CHECK(rf_model_set(&m, "cs=0", err, sizeof err) == RF_OK);
    rf_system_assemble(&m, &s);
    w = rf_comfort_alloc(&s);
    if (!CHECK(w != NULL)) return;
    {
        rf_status st = rf_comfort_eval(w, &iso, 5, 0, &res);
        CHECK(st == RF_ENOCONV || st == RF_ESINGULAR);
        CHECK(res.n_intervals == RF_COMFORT_N_MAX);
    }
    rf_comfort_free(w);
}


/* rf_comfort_psd_at: on the quarter car equal to the closed forms times the
 * ISO PSD; over the band its trapezoid integral (in ln f, on a grid of its
 * own) equals each RMS² of rf_comfort_eval, on every seed vehicle and on
 * the sedan with a seat and a body point on independent tracks. */
static double psd_key(const rf_comfort_psd *p, int k)
{
    const double v[] = {p->acc, p->acc_wk, p->travel, p->tire_force, p->wheel_acc,
                        p->pitch_acc_we, p->roll_acc_we, p->point_acc, p->point_acc_wk,
                        p->seat_acc, p->seat_acc_wk};
    return v[k];
}
#define PSD_KEYS 11

static void check_psd_integral(const char *path, const char *const *sets, size_t nsets,
                               double coherence, int at, double speed, int cls)
{
    rf_model m;
    rf_system s;
    rf_comfort_options o;
    rf_comfort *w;
    rf_comfort_result res;
    rf_road road;
    double sum[PSD_KEYS] = {0}, prev[PSD_KEYS] = {0}, want[PSD_KEYS];
    const size_t n = 1u << 17;
    size_t i, j, bad = 0;
    char err[256];
    if (!load(path, &m, &s)) { CHECK(0); return; }
    for (i = 0; i < nsets; i++) CHECK(rf_model_set(&m, sets[i], err, sizeof err) == RF_OK);
    CHECK(rf_model_validate(&m, path, err, sizeof err) == RF_OK);
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    rf_comfort_options_init(&o);
    o.track_coherence = coherence;
    o.at = at;
    o.at_x_m = at ? 0.4 : 0;
    o.at_y_m = at && m.kind == RF_FULL ? 0.35 : 0;
    w = rf_comfort_alloc_opts(&s, &o);
    CHECK(w != NULL);
    if (!w) return;
    memset(&road, 0, sizeof road);
    road.kind = RF_ROAD_ISO8608;
    road.iso_class = cls;
    CHECK(rf_comfort_eval(w, &road, speed, 0, &res) == RF_OK);
    {
        const double r[PSD_KEYS] = {res.rms_acc, res.rms_acc_wk, res.rms_travel,
                                    res.rms_tire_force, res.rms_wheel_acc, res.rms_pitch_acc_we,
                                    res.rms_roll_acc_we, res.point_rms_acc, res.point_rms_acc_wk,
                                    res.seat_rms_acc, res.seat_rms_acc_wk};
        for (j = 0; j < PSD_KEYS; j++) want[j] = r[j] * r[j];
    }
    for (i = 0; i <= n; i++) {   /* trapezoid in u = ln f */
        double u0 = log(RF_COMFORT_F_LO_HZ), u1 = log(RF_COMFORT_F_HI_HZ);
        double f = i == n ? RF_COMFORT_F_HI_HZ : exp(u0 + (u1 - u0) * (double)i / (double)n);
        rf_comfort_psd p;
        if (rf_comfort_psd_at(w, &road, speed, f, &p) != RF_OK) bad++;
        for (j = 0; j < PSD_KEYS; j++) {
            double g = psd_key(&p, (int)j) * f;
            if (i) sum[j] += 0.5 * (g + prev[j]) * (u1 - u0) / (double)n;
            prev[j] = g;
        }
    }
    CHECK(bad == 0);
    for (j = 0; j < PSD_KEYS; j++) {
        double rel = want[j] > 0 ? fabs(sum[j] - want[j]) / want[j] : fabs(sum[j]);
        CHECK(rel < 2e-4);
        if (!(rel < 2e-4))
            fprintf(stderr, "  %s: psd key %zu integrates to %.12g, comfort gives %.12g\n",
                    path, j, sum[j], want[j]);
    }
    rf_comfort_free(w);
}

static void test_psd(void)
{
    static const char *const seat[] = {"seat_m=60", "seat_k=38000", "seat_c=900",
                                       "seat_x=-0.1", "seat_y=0.37"};
    static const char *const seat_half[] = {"seat_m=60", "seat_k=38000", "seat_c=900",
                                            "seat_x=-0.35"};
    rf_model m;
    rf_system s;
    rf_comfort *w;
    rf_road road;
    rf_comfort_psd p;
    size_t k;
    /* quarter car: |T|² Gd from the closed forms */
    if (!load(models[1], &m, &s)) { CHECK(0); return; }
    w = rf_comfort_alloc(&s);
    memset(&road, 0, sizeof road);
    road.kind = RF_ROAD_ISO8608;
    road.iso_class = 2;
    for (k = 0; k < 7; k++) {
        const double fs[] = {0.5, 0.9, 1.37, 3.3, 9.8, 31.0, 80.0};
        double f = fs[k], gd = rf_road_iso8608_psd_hz(2, 12.5, f), wk;
        rf_closed c = rf_closed_quarter(&m, f);
        CHECK(rf_comfort_psd_at(w, &road, 12.5, f, &p) == RF_OK);
        wk = rf_weighting_gain(RF_WEIGHT_WK, f);
        CHECK_CLOSE(p.road, gd, 0, 1e-12);
        CHECK_CLOSE(p.acc, cabs(c.ts_acc) * cabs(c.ts_acc) * gd, 0, 1e-9);
        CHECK_CLOSE(p.acc_wk, wk * wk * cabs(c.ts_acc) * cabs(c.ts_acc) * gd, 0, 1e-9);
        CHECK_CLOSE(p.travel, cabs(c.travel) * cabs(c.travel) * gd, 0, 1e-9);
        CHECK_CLOSE(p.tire_force, cabs(c.tire_force) * cabs(c.tire_force) * gd, 0, 1e-9);
        CHECK_CLOSE(p.wheel_acc, cabs(c.tu_acc) * cabs(c.tu_acc) * gd, 0, 1e-9);
        CHECK(p.seat_acc == 0 && p.point_acc == 0 && p.pitch_acc_we == 0);
    }
    /* refused: outside the band, a sine road, NULL */
    CHECK(rf_comfort_psd_at(w, &road, 12.5, 0.49, &p) == RF_EINVAL);
    CHECK(rf_comfort_psd_at(w, &road, 12.5, 80.1, &p) == RF_EINVAL);
    CHECK(rf_comfort_psd_at(w, &road, 0, 1, &p) == RF_EINVAL);
    CHECK(rf_comfort_psd_at(w, NULL, 12.5, 1, &p) == RF_EINVAL);
    road.kind = RF_ROAD_SINE;
    road.amp_m = 0.01;
    road.wavelength_m = 2;
    CHECK(rf_comfort_psd_at(w, &road, 12.5, 1, &p) == RF_EINVAL);
    rf_comfort_free(w);
    /* the integrals */
    for (k = 0; k < NMODELS; k++) check_psd_integral(models[k], NULL, 0, 1, 0, 13.9, 2);
    check_psd_integral("examples/hatchback_half.car", seat_half, 4, 1, 1, 8.3, 3);
    check_psd_integral("examples/sedan_full.car", seat, 5, 0, 1, 22.2, 1);
    check_psd_integral("examples/sedan_full.car", seat, 5, 0.6, 1, 16.7, 3);
}

int main(void)
{
    test_classifiers();
    test_sine();
    test_seed000();
    test_closed_form();
    test_scaling();
    test_iso_trapezoid();
    test_doubling();
    test_errors();
    test_psd();
    return check_summary();
}
