/* Tests for the virtual rig (src/rig/rig.c) against independent references:
 * the closed-form linear FRF, locked-system closed forms, the exact linear
 * FRF of the top-mount system derived here, describing-function limits,
 * step halving, and the practice cases of an independent simulator. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "check.h"
#include "scratch.h"
#include "ridefrf/closed.h"
#include "ridefrf/rig.h"

#define PI 3.14159265358979323846

static rf_model quarter(double ms, double mu, double ks, double cs, double kt, double ct)
{
    rf_model m;
    char err[256];
    char text[512];
    snprintf(text, sizeof text, "model = quarter\nms = %.17g\nmu = %.17g\nks = %.17g\n"
             "cs = %.17g\nkt = %.17g\nct = %.17g\n", ms, mu, ks, cs, kt, ct);
    if (rf_model_parse(text, strlen(text), "test", &m, err, sizeof err) != RF_OK) {
        fprintf(stderr, "model: %s\n", err);
        exit(2);
    }
    return m;
}

/* Closed-form responses per metre of road in RF_RIG_* order. */
static void linear_ref(const rf_model *m, double f, double complex *h)
{
    rf_closed c = rf_closed_quarter(m, f);
    h[RF_RIG_ZS] = c.ts;
    h[RF_RIG_ZU] = c.tu;
    h[RF_RIG_ZS_ACC] = c.ts_acc;
    h[RF_RIG_ZU_ACC] = c.tu_acc;
    h[RF_RIG_TRAVEL] = c.travel;
    h[RF_RIG_TIRE_FORCE] = c.tire_force;
}

static double complex as_complex(const rf_rig_harmonics *h)
{
    /* response = amp sin(ωt + φ) = Im(amp e^{jφ} e^{jωt}) */
    return h->amp * cexp(I * h->phase_deg * PI / 180.0);
}

static double phase_diff_deg(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    return d;
}

static double freq(int i, int n) { return 0.5 * pow(40.0, (double)i / (n - 1)); }

/* Worst relative deviation of the rig's fundamentals from h·A (complex),
 * and of mean/h2/h3 relative to the fundamental; writes a .dat on request. */
static void compare_linear(const rf_model *m, const rf_rig_effects *e, const char *what,
                           double tol_rel, double tol_other)
{
    static const double amps[] = {0.0021, 0.0063, 0.0117};
    double worst = 0, worst_ph = 0, worst_other = 0;
    FILE *dat = NULL;
    int i, a, q, bad = 0;
    for (a = 0; a < 3; a++)
        for (i = 0; i < 12; i++) {
            double f = freq(i, 12), A = amps[a];
            double complex h[RF_RIG_NOUT];
            rf_rig_harmonics out[RF_RIG_NOUT];
            if (rf_rig_point(m, e, NULL, f, A, out) != RF_OK) {
                bad = 1;
                continue;
            }
            linear_ref(m, f, h);
            for (q = 0; q < RF_RIG_NOUT; q++) {
                double ref = cabs(h[q]) * A;
                double d = cabs(as_complex(&out[q]) - h[q] * A) / ref;
                double o = fmax(fabs(out[q].mean), fmax(out[q].h2_amp, out[q].h3_amp)) / ref;
                double dp = fabs(phase_diff_deg(out[q].phase_deg, carg(h[q]) * 180 / PI));
                worst = fmax(worst, d);
                worst_other = fmax(worst_other, o);
                worst_ph = fmax(worst_ph, dp);
                if (d > tol_rel && !dat) {
                    char name[128];
                    snprintf(name, sizeof name, "test_rig_%s", what);
                    dat = scratch_dump(name);
                    if (dat) fprintf(dat, "# f_hz road_amp_m output rig_amp ref_amp rig_phase ref_phase\n");
                }
                if (dat)
                    fprintf(dat, "%.9g %.9g %d %.12g %.12g %.9g %.9g\n", f, A, q, out[q].amp, ref,
                            out[q].phase_deg, carg(h[q]) * 180 / PI);
            }
        }
    if (dat) fclose(dat);
    printf("%-22s vs linear FRF: amp/phase %.2e rel, phase %.2e deg, mean/h2/h3 %.2e\n", what,
           worst, worst_ph, worst_other);
    CHECK(!bad);
    CHECK(worst < tol_rel);
    CHECK(worst_ph < tol_rel * 180 / PI + 1e-9);
    CHECK(worst_other < tol_other);
}

static void test_linear(void)
{
    rf_model m = quarter(300, 40, 18000, 1200, 180000, 0);
    rf_model mt = quarter(287.5, 41.3, 21850, 1385, 193000, 407);
    rf_rig_effects e = rf_rig_effects_none();
    rf_damper_table lin;
    compare_linear(&m, &e, "none", 1e-5, 1e-6);
    compare_linear(&mt, &e, "tire_damping ct", 1e-5, 1e-6);
    /* asymmetric damper with equal sides = linear */
    e.c_comp = e.c_reb = 1385;
    compare_linear(&mt, &e, "damper_asym equal", 1e-5, 1e-6);
    /* a linear table (with a gas force at v = 0, which is static) */
    e = rf_rig_effects_none();
    lin.n = 4;
    lin.v[0] = -2.0; lin.v[1] = -0.3; lin.v[2] = 0.45; lin.v[3] = 3.0;
    for (size_t i = 0; i < lin.n; i++) lin.f[i] = 137.0 + 1385 * lin.v[i];
    e.damper = &lin;
    compare_linear(&mt, &e, "damper table F=cv", 1e-5, 1e-6);
    /* lift-off with a load that is never reached; tiny k3 amplitude */
    e = rf_rig_effects_none();
    e.static_load_n = 1e7;
    compare_linear(&mt, &e, "tire_liftoff huge load", 1e-5, 1e-6);
    e = rf_rig_effects_none();
    e.k3 = 1e3;   /* k3 X^2 / kt < 1e-9 at these amplitudes */
    compare_linear(&mt, &e, "tire_stiffening tiny", 1e-5, 1e-6);
}

/* Top mount: damper c in series with kb has impedance jωc·kb/(kb + jωc);
 * solve the 2-DOF system with it (derived here, independent of rig.c). */
static void test_topmount(void)
{
    double ms = 300, mu = 40, ks = 18000, cs = 1200, kt = 180000, kb = 65000;
    rf_model m = quarter(ms, mu, ks, cs, kt, 0);
    rf_rig_effects e = rf_rig_effects_none();
    double worst = 0;
    int i, q;
    e.kb = kb;
    for (i = 0; i < 12; i++) {
        double f = freq(i, 12), w = 2 * PI * f, A = 0.0047;
        double complex jw = I * w, zd = jw * cs * kb / (kb + jw * cs), zs = ks + zd;
        double complex a11 = -w * w * ms + zs, a22 = -w * w * mu + zs + kt;
        double complex det = a11 * a22 - zs * zs, xs = zs * kt / det, xu = a11 * kt / det;
        double complex ref[RF_RIG_NOUT] = {xs, xu, -w * w * xs, -w * w * xu, xs - xu, kt * (1 - xu)};
        rf_rig_harmonics out[RF_RIG_NOUT];
        CHECK(rf_rig_point(&m, &e, NULL, f, A, out) == RF_OK);
        for (q = 0; q < RF_RIG_NOUT; q++)
            worst = fmax(worst, cabs(as_complex(&out[q]) - ref[q] * A) / (cabs(ref[q]) * A));
    }
    printf("%-22s vs exact 3-state FRF: %.2e rel\n", "damper_topmount", worst);
    CHECK(worst < 1e-5);
}

/* Locked limits: huge body friction fixes the body (the wheel is then a
 * 1-DOF on ks + kt with cs + ct); huge suspension friction makes one mass
 * ms + mu on the tire. */
static void test_locks(void)
{
    double ms = 300, mu = 40, ks = 18000, cs = 1200, kt = 180000, ct = 210;
    rf_model m = quarter(ms, mu, ks, cs, kt, ct);
    rf_rig_effects e = rf_rig_effects_none();
    double wb = 0, wz = 0, ws = 0, wt = 0;
    int i;
    for (i = 0; i < 10; i++) {
        double f = freq(i, 10), w = 2 * PI * f, A = 0.0061;
        double complex jw = I * w, zt = kt + jw * ct;
        double complex xu = zt / (-w * w * mu + ks + jw * cs + zt);
        double complex x1 = zt / (-w * w * (ms + mu) + zt);
        rf_rig_harmonics out[RF_RIG_NOUT];
        e = rf_rig_effects_none();
        e.friction_body_n = 1e7;
        CHECK(rf_rig_point(&m, &e, NULL, f, A, out) == RF_OK);
        wb = fmax(wb, out[RF_RIG_ZS_ACC].amp / (w * w * A));
        wz = fmax(wz, cabs(as_complex(&out[RF_RIG_ZU]) - xu * A) / (cabs(xu) * A));
        e = rf_rig_effects_none();
        e.friction_susp_n = 1e7;
        CHECK(rf_rig_point(&m, &e, NULL, f, A, out) == RF_OK);
        ws = fmax(ws, cabs(as_complex(&out[RF_RIG_ZS_ACC]) + w * w * x1 * A) / (cabs(w * w * x1) * A));
        wt = fmax(wt, out[RF_RIG_TRAVEL].amp / A);
    }
    printf("%-22s body acc/road acc %.2e, wheel vs 1-DOF %.2e\n", "friction_body 1e7 N", wb, wz);
    printf("%-22s body vs 1-DOF %.2e, travel/road %.2e\n", "friction_susp 1e7 N", ws, wt);
    CHECK(wb < 1e-12);
    CHECK(wz < 1e-5);
    CHECK(ws < 1e-5);
    CHECK(wt < 1e-12);
}

/* Progressive tire at moderate amplitude: close to the describing function
 * k_eq = kt + ¾ k3 X² (X the tire deflection amplitude), with odd harmonics
 * only. */
static void test_stiffening(void)
{
    rf_model m = quarter(300, 40, 18000, 1200, 180000, 0), mq;
    rf_rig_effects e = rf_rig_effects_none();
    double worst = 0, even = 0, odd = 0;
    int i;
    e.k3 = 1.2e8;
    for (i = 0; i < 8; i++) {
        double f = freq(i, 8), A = 0.008, x = 0, keq = 180000;
        rf_rig_harmonics out[RF_RIG_NOUT];
        double complex h[RF_RIG_NOUT];
        int it;
        CHECK(rf_rig_point(&m, &e, NULL, f, A, out) == RF_OK);
        mq = m;
        for (it = 0; it < 50; it++) {  /* fixed point on X */
            mq.v[RF_K_KT] = keq;
            linear_ref(&mq, f, h);
            x = cabs(h[RF_RIG_TIRE_FORCE]) * A / keq;
            keq = 180000 + 0.75 * e.k3 * x * x;
        }
        worst = fmax(worst, fabs(out[RF_RIG_ZU_ACC].amp / (cabs(h[RF_RIG_ZU_ACC]) * A) - 1));
        even = fmax(even, out[RF_RIG_TRAVEL].h2_amp / out[RF_RIG_TRAVEL].amp);
        odd = fmax(odd, out[RF_RIG_ZU_ACC].h3_amp / out[RF_RIG_ZU_ACC].amp);
    }
    printf("%-22s vs DF k_eq: %.2e rel, h2/amp %.1e, h3/amp %.1e\n", "tire_stiffening 1.2e8",
           worst, even, odd);
    CHECK(worst < 0.02);
    CHECK(even < 1e-6);
    CHECK(odd > 1e-3);
}

/* Lift-off with a light static load: at wheel hop the tire leaves the road,
 * the wheel sits lower on average (mean tire deflection > 0 keeps the mean
 * tire force zero), and even harmonics appear. */
static void test_liftoff(void)
{
    rf_model m = quarter(300, 40, 18000, 1200, 180000, 0);
    rf_rig_effects e = rf_rig_effects_none(), bonded;
    rf_rig_harmonics out[RF_RIG_NOUT], lin[RF_RIG_NOUT];
    e.static_load_n = 600;
    CHECK(rf_rig_point(&m, &e, NULL, 11.3, 0.007, out) == RF_OK);
    bonded = rf_rig_effects_none();
    CHECK(rf_rig_point(&m, &bonded, NULL, 11.3, 0.007, lin) == RF_OK);
    printf("%-22s at 11.3 Hz: zu mean %.3g m, tire h2/amp %.3f, tire amp %.4g vs bonded %.4g N\n",
           "tire_liftoff 600 N", out[RF_RIG_ZU].mean, out[RF_RIG_TIRE_FORCE].h2_amp /
           out[RF_RIG_TIRE_FORCE].amp, out[RF_RIG_TIRE_FORCE].amp, lin[RF_RIG_TIRE_FORCE].amp);
    CHECK(fabs(out[RF_RIG_ZU].mean) > 1e-4);
    CHECK(out[RF_RIG_TIRE_FORCE].h2_amp > 0.05 * out[RF_RIG_TIRE_FORCE].amp);
    CHECK(out[RF_RIG_TIRE_FORCE].amp < lin[RF_RIG_TIRE_FORCE].amp);
    /* the tire cannot pull: the dynamic force never goes below -load; its
     * fundamental stays below what a bonded tire transmits */
    CHECK(fabs(out[RF_RIG_TIRE_FORCE].mean) < 1e-6 * out[RF_RIG_TIRE_FORCE].amp + 1e-9);
}

/* Halving the step changes every effect's fundamentals by < 1e-4 (we get
 * ~1e-6) and mean/h2/h3 (relative to the fundamental) likewise. */
static void test_halving(void)
{
    static rf_damper_table soft;
    static const double v[] = {-0.5, -0.25, -0.1, 0, 0.1, 0.25, 0.5};
    static const double fv[] = {-333, -214, -143, 0, 95, 238, 333};
    rf_model m = quarter(300, 40, 18000, 1200, 180000, 0);
    const char *names[] = {"friction_body 40", "friction_susp 60", "damper_asym 600/1800",
                           "damper_topmount 6e4", "tire_liftoff 1000", "tire_stiffening 3e8",
                           "damper table x3.6", "table + topmount 1e5", "both frictions"};
    size_t k, i;
    soft.n = 7;
    for (i = 0; i < 7; i++) {
        soft.v[i] = v[i];
        soft.f[i] = 3.6 * fv[i];
    }
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        rf_rig_effects e = rf_rig_effects_none();
        rf_rig_options o = rf_rig_options_default(), o2;
        double worst = 0, worst_o = 0;
        int a;
        switch (k) {
        case 0: e.friction_body_n = 40; break;
        case 1: e.friction_susp_n = 60; break;
        case 2: e.c_comp = 600; e.c_reb = 1800; break;
        case 3: e.kb = 6e4; break;
        case 4: e.static_load_n = 1000; break;
        case 5: e.k3 = 3e8; break;
        case 6: e.damper = &soft; break;
        case 7: e.damper = &soft; e.kb = 1e5; break;
        default: e.friction_body_n = 30; e.friction_susp_n = 50; break;
        }
        o.steady_tol = 1e-7;
        o2 = o;
        o2.steps_per_cycle_min *= 2;
        o2.steps_per_mode *= 2;
        for (a = 0; a < 2; a++)
            for (i = 0; i < 7; i++) {
                double f = freq((int)i, 7), A = a ? 0.015 : 0.003;
                rf_rig_harmonics h1[RF_RIG_NOUT], h2[RF_RIG_NOUT];
                int q;
                CHECK(rf_rig_point(&m, &e, &o, f, A, h1) == RF_OK);
                CHECK(rf_rig_point(&m, &e, &o2, f, A, h2) == RF_OK);
                for (q = 0; q < RF_RIG_NOUT; q++) {
                    double ref = h2[q].amp;
                    if (!(ref > 0)) continue;
                    worst = fmax(worst, cabs(as_complex(&h1[q]) - as_complex(&h2[q])) / ref);
                    worst_o = fmax(worst_o, fmax(fabs(h1[q].mean - h2[q].mean),
                                                 fmax(fabs(h1[q].h2_amp - h2[q].h2_amp),
                                                      fabs(h1[q].h3_amp - h2[q].h3_amp))) / ref);
                }
            }
        printf("%-22s halving h: fundamentals %.2e, mean/h2/h3 %.2e\n", names[k], worst, worst_o);
        CHECK(worst < 1e-4);
        CHECK(worst_o < 1e-4);
    }
}

/* The independent simulator's practice cases: RMS of 20 log10(rig/measured)
 * over every row should be the 1 % noise (≈ 0.087 dB). */
static void test_practice(void)
{
    static const char *cases[] = {"none", "tire_damping", "friction_body"};
    /* the same data ship in the tree; run from the repository root */
    static const char *root = "tests/data/cases";
    static const char *names[] = {"zs", "zu", "zs_acc", "zu_acc", "travel", "tire_force"};
    size_t c;
    for (c = 0; c < 3; c++) {
        char path[512], line[512], err[256];
        rf_model m;
        rf_rig_effects e = rf_rig_effects_none();
        FILE *f = NULL;
        double s2 = 0, sp = 0, lastf = -1, lasta = -1;
        rf_rig_harmonics h[RF_RIG_NOUT];
        int n = 0, ok = 1;
        snprintf(path, sizeof path, "%s/%s/measured.tsv", root, cases[c]);
        f = fopen(path, "r");
        if (!CHECK(f != NULL)) {   /* missing data is a failure, not a skip */
            fprintf(stderr, "%s: cannot open (run from the repository root)\n", path);
            continue;
        }
        snprintf(path, sizeof path, "%s/%s/model.car", root, cases[c]);
        if (rf_model_load(path, &m, err, sizeof err) != RF_OK) {
            fclose(f);
            CHECK(0);
            continue;
        }
        if (c == 1) m.v[RF_K_CT] = 400;         /* truth.json */
        if (c == 2) e.friction_body_n = 40;
        while (fgets(line, sizeof line, f)) {
            double fr, a, amp, ph;
            char out[32];
            int q;
            if (line[0] == '#') continue;
            if (sscanf(line, "%lf %lf %31s %lf %lf", &fr, &a, out, &amp, &ph) != 5) continue;
            if (fr != lastf || a != lasta) {
                if (rf_rig_point(&m, &e, NULL, fr, a, h) != RF_OK) ok = 0;
                lastf = fr;
                lasta = a;
            }
            for (q = 0; q < RF_RIG_NOUT && strcmp(names[q], out) != 0; q++) {}
            if (q == RF_RIG_NOUT) continue;
            s2 += pow(20 * log10(h[q].amp / amp), 2);
            sp += pow(phase_diff_deg(h[q].phase_deg, ph), 2);
            n++;
        }
        fclose(f);
        printf("practice %-14s %d rows: RMS %.4f dB, phase RMS %.3f deg (noise 1 %% = 0.087 dB, 0.5 deg)\n",
               cases[c], n, sqrt(s2 / n), sqrt(sp / n));
        CHECK(ok);
        CHECK(n == 360);
        CHECK(sqrt(s2 / n) < 0.11);
        CHECK(sqrt(sp / n) < 0.65);
    }
}

typedef struct {
    size_t n;
    double s1, c1, dt, t_last, zr0;
    double w;
} trace;

static void on_sample(void *ctx, double t, double zr, const double y[RF_RIG_NOUT])
{
    trace *tr = ctx;
    if (tr->n == 0) tr->zr0 = zr;
    tr->s1 += y[RF_RIG_TRAVEL] * sin(tr->w * t);
    tr->c1 += y[RF_RIG_TRAVEL] * cos(tr->w * t);
    tr->t_last = t;
    tr->n++;
}

static void test_api(void)
{
    rf_model m = quarter(300, 40, 18000, 1200, 180000, 0), half;
    rf_rig_effects e = rf_rig_effects_none(), bad;
    rf_rig_options o = rf_rig_options_default(), ob;
    rf_rig_harmonics h[RF_RIG_NOUT], h2[RF_RIG_NOUT];
    rf_rig_info info;
    rf_damper_table t;
    trace tr = {0, 0, 0, 0, 0, 0, 0};
    char err[256];
    const char *txt;
    double f = 3.37, A = 0.005;
    clock_t c0;
    int i, np = 0;

    /* the sample callback replays exactly the measured block */
    tr.w = 2 * PI * f;
    CHECK(rf_rig_point_ex(&m, &e, &o, f, A, h, &info, on_sample, &tr) == RF_OK);
    CHECK(tr.n == info.steps_per_cycle * (size_t)o.measure_cycles);
    CHECK(tr.zr0 == 0);
    CHECK_CLOSE(hypot(tr.s1, tr.c1) * 2 / (double)tr.n, h[RF_RIG_TRAVEL].amp, 0,
                1e-6);
    CHECK_CLOSE(info.h_s, 1 / (f * (double)info.steps_per_cycle), 0, 1e-12);
    CHECK(info.h_s <= 1 / (o.steps_per_mode * info.f_max_hz) * (1 + 1e-12));
    /* deterministic */
    e.friction_body_n = 40;
    CHECK(rf_rig_point(&m, &e, NULL, f, A, h) == RF_OK);
    CHECK(rf_rig_point(&m, &e, NULL, f, A, h2) == RF_OK);
    CHECK(memcmp(h, h2, sizeof h) == 0);
    for (i = 0; i < RF_RIG_NOUT; i++) CHECK(h[i].phase_deg > -180 && h[i].phase_deg <= 180);

    /* cost per point over 0.5-20 Hz (printed; sanitizer builds are slower) */
    c0 = clock();
    for (i = 0; i < 20; i++, np++) rf_rig_point(&m, &e, NULL, freq(i, 20), 0.007, h);
    printf("cost: %.3f ms per point (friction_body 40 N, 0.5-20 Hz, 7 mm)\n",
           1e3 * (double)(clock() - c0) / CLOCKS_PER_SEC / np);
    e = rf_rig_effects_none();

    /* argument errors */
    CHECK(rf_rig_point(NULL, &e, NULL, f, A, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, NULL, NULL, f, A, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, f, A, NULL) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, 0, A, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, -1, A, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, NAN, A, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, f, 0, h) == RF_EINVAL);
    CHECK(rf_rig_point(&m, &e, NULL, f, INFINITY, h) == RF_EINVAL);
    txt = "model = half\nms = 600\niy = 700\na = 1.2\nb = 1.4\nmuf = 40\nmur = 40\n"
          "ksf = 2e4\nksr = 2e4\ncsf = 1500\ncsr = 1500\nktf = 2e5\nktr = 2e5\n";
    CHECK(rf_model_parse(txt, strlen(txt), "h", &half, err, sizeof err) == RF_OK);
    CHECK(rf_rig_point(&half, &e, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.friction_body_n = -1;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.friction_susp_n = NAN;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.kb = 0;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.kb = NAN;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.kb = 1e5; bad.c_comp = 0; bad.c_reb = 900;  /* mount needs F invertible */
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.c_comp = -5;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.static_load_n = -100;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    bad = e; bad.k3 = INFINITY;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    t.n = 2; t.v[0] = 0.2; t.v[1] = 0.1; t.f[0] = 0; t.f[1] = 1;
    bad = e; bad.damper = &t;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    t.n = 1;
    CHECK(rf_rig_point(&m, &bad, NULL, f, A, h) == RF_EINVAL);
    ob = o; ob.steps_per_cycle_min = 2;
    CHECK(rf_rig_point(&m, &e, &ob, f, A, h) == RF_EINVAL);
    ob = o; ob.measure_cycles = 0;
    CHECK(rf_rig_point(&m, &e, &ob, f, A, h) == RF_EINVAL);
    ob = o; ob.steady_tol = 0;
    CHECK(rf_rig_point(&m, &e, &ob, f, A, h) == RF_EINVAL);
    ob = o; ob.max_time_s = NAN;
    CHECK(rf_rig_point(&m, &e, &ob, f, A, h) == RF_EINVAL);
    /* a slow drift that cannot settle within two blocks */
    bad = e; bad.c_comp = 300; bad.c_reb = 2500;
    ob = o; ob.max_time_s = 1e-6; ob.settle_cycles = 0;
    CHECK(rf_rig_point(&m, &bad, &ob, 10.6, 0.007, h) == RF_ENOCONV);

    /* damper tables */
    txt = "# v F\n-0.5 -333\n-0.25, -214  # csv is fine\n\n0 0\n0.5 333\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_OK);
    CHECK(t.n == 4 && t.v[1] == -0.25 && t.f[3] == 333);
    txt = "0 0\n0.1 5\n0.1 7\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "t.tsv:3:") != NULL);
    txt = "0 0\n0.1 5\n0.2 4\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "t.tsv:3:") && strstr(err, "force"));
    txt = "0 0\n0.1\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "t.tsv:2:") != NULL);
    txt = "0 0 0\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "t.tsv:1:") != NULL);
    txt = "0 0\n0.1 abc\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "t.tsv:2: force") != NULL);
    txt = "# nothing\n0 0\n";
    CHECK(rf_rig_table_parse(txt, strlen(txt), "t.tsv", &t, err, sizeof err) == RF_EPARSE);
    CHECK(strstr(err, "at least 2") != NULL);
    CHECK(rf_rig_table_parse(NULL, 0, "t", NULL, err, sizeof err) == RF_EINVAL);
    CHECK(rf_rig_table_load("/nonexistent/table.tsv", &t, err, sizeof err) == RF_EIO);
    CHECK(strstr(err, "/nonexistent/table.tsv: cannot open") != NULL);
}

int main(void)
{
    test_linear();
    test_topmount();
    test_locks();
    test_stiffening();
    test_liftoff();
    test_halving();
    test_practice();
    test_api();
    return check_summary();
}
