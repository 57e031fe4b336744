/* Tests for the extraction of stepped-sine and swept-sine fundamentals
 * (src/measure/sines.c) on synthetic signals whose amplitudes, phases,
 * harmonics and means are known exactly: stepped segments of non-integer
 * length at a sample rate that is not a multiple of any frequency, with a
 * start transient and noise; sine sweeps slow and fast through a quarter car
 * simulated here (RK4) and checked against its closed-form frequency
 * response, with a distorted, noisy, offset road; the mode detection on
 * stepped, swept, random and multisine roads; every error path. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "synth.h"
#include "ridefrf/sines.h"

static rf_system sys;

static void setup(void) { synth_quarter(&sys); }

static size_t out_index(const char *name)
{
    rf_output o;
    size_t i;
    for (i = 0; i < rf_system_output_count(&sys); i++) {
        rf_system_output(&sys, i, &o);
        if (strcmp(o.name, name) == 0) return i;
    }
    return (size_t)-1;
}

static void check_segments(const seg *sg, size_t nseg, const rf_measured *m, double tol_rel,
                           double tol_deg)
{
    size_t i, q, o[2] = {out_index("zs_acc"), out_index("travel")};
    for (i = 0; i < nseg; i++)
        for (q = 0; q < 2; q++) {
            const rf_meas_row *r = NULL;
            size_t j;
            for (j = 0; j < m->n; j++)
                if (fabs(m->rows[j].f_hz / sg[i].f_hz - 1) < 1e-3 && m->rows[j].output == o[q] &&
                    fabs(m->rows[j].road_amp_m / sg[i].road_amp - 1) < 0.01)
                    r = &m->rows[j];
            if (!CHECK(r != NULL)) continue;
            CHECK_CLOSE(r->f_hz, sg[i].f_hz, 0, tol_rel * 0.05);
            CHECK_CLOSE(r->road_amp_m, sg[i].road_amp, 0, tol_rel);
            CHECK_CLOSE(r->amp, sg[i].y[q].amp, 0, tol_rel);
            CHECK_CLOSE(r->phase_deg, sg[i].y[q].phase_deg, tol_deg, 0);
            CHECK_CLOSE(r->mean, sg[i].y[q].mean, 3 * tol_rel * sg[i].y[q].amp, 0);
            CHECK_CLOSE(r->h2_amp, sg[i].y[q].h2, 3 * tol_rel * sg[i].y[q].amp, 0);
            CHECK_CLOSE(r->h3_amp, sg[i].y[q].h3, 3 * tol_rel * sg[i].y[q].amp, 0);
        }
}

static void test_stepped(double noise, double tol_rel, double tol_deg)
{
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    char err[512], warn[2048];
    rf_sines_options o = rf_sines_options_default();
    write_stepped(&b, segs, NSEG, 487.3, noise);
    if (!CHECK(rf_timeseries_parse(b.p, b.n, "syn", &sys, &ts, err, sizeof err) == RF_OK)) {
        fprintf(stderr, "%s\n", err);
        free(b.p);
        return;
    }
    if (CHECK(rf_sines_extract(&ts, &sys, &o, &m, err, sizeof err, warn, sizeof warn) == RF_OK)) {
        if (getenv("TS_VERBOSE")) fprintf(stderr, "%s", warn);
        CHECK(m.n == 2 * NSEG);
        CHECK(m.has == (((1u << RF_COL_COUNT) - 1) & ~(1u << RF_COL_INPUT)));
        check_segments(segs, NSEG, &m, tol_rel, tol_deg);
        /* the segments' non-integer ends leave transitions, reported */
        CHECK(strstr(warn, "skipped: 1 cycle") != NULL);
        /* rows of one amplitude level share road_amp_m exactly */
        CHECK(m.rows[0].road_amp_m == m.rows[2].road_amp_m);
        CHECK(m.rows[4].road_amp_m == m.rows[6].road_amp_m);
        CHECK(m.rows[0].f_hz == m.rows[4].f_hz);
        CHECK(m.rows[0].line == 4);
        rf_measured_free(&m);
    } else {
        fprintf(stderr, "%s\n", err);
    }
    /* settle 0 keeps more cycles; still right */
    o.settle_frac = 0;
    o.settle_cycles = 0;
    o.min_cycles = 1;
    if (!CHECK(rf_sines_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_OK))
        fprintf(stderr, "%s\n", err);
    rf_measured_free(&m);
    /* the detection sees the steps */
    {
        rf_sines_mode md = RF_SINES_AUTO;
        char why[256];
        CHECK(rf_sines_detect(&ts, &md, why, sizeof why, err, sizeof err) == RF_OK);
        if (!CHECK(md == RF_SINES_STEPPED)) fprintf(stderr, "stepped read as %s: %s\n",
                                                     rf_sines_mode_name(md), why);
    }
    /* demanding more cycles than a segment holds */
    o = rf_sines_options_default();
    o.min_cycles = 8;
    CHECK(rf_sines_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    if (!CHECK(strstr(err, "syn: t = 0-") != NULL && strstr(err, "too short") != NULL))
        fprintf(stderr, "%s\n", err);
    CHECK(strstr(err, "(line 4)") != NULL);
    /* bad options */
    o = rf_sines_options_default();
    o.settle_frac = 1;
    CHECK(rf_sines_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EINVAL);
    rf_timeseries_free(&ts);
    free(b.p);
}

/* A road too noisy to use, and an output too noisy (its row dropped). */
static void test_noisy(void)
{
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    char err[512], warn[2048];
    seg s1[2] = {segs[0], segs[1]};
    rf_sines_options so = rf_sines_options_default();
    write_stepped(&b, s1, 2, 487.3, 0.6);
    CHECK(rf_timeseries_parse(b.p, b.n, "noisy", &sys, &ts, err, sizeof err) == RF_OK);
    /* auto: so noisy that it is no sine (broadband); read as steps: too noisy */
    CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_EPARSE);
    CHECK(strstr(err, "noisy: the road is broadband") != NULL);
    so.mode = RF_SINES_STEPPED;
    CHECK(rf_sines_extract(&ts, &sys, &so, &m, err, sizeof err, warn, sizeof warn) == RF_EPARSE);
    if (!CHECK(strstr(err, "noisy: t = ") != NULL && strstr(err, "too noisy: the road zr") != NULL))
        fprintf(stderr, "%s\n", err);
    rf_timeseries_free(&ts);
    free(b.p);

    /* clean road, travel buried in noise: only the travel rows go, with a warning */
    {
        double fs = 500, f = 2.3, A = 0.004;
        size_t k, n = (size_t)(12 / f * fs);
        sbuf c = {0};
        sb_printf(&c, "# t zr zs_acc travel\n");
        for (k = 0; k < n; k++) {
            double t = (double)k / fs, phi = 2 * PI * f * t;
            sb_printf(&c, "%.12g %.12g %.12g %.12g\n", t, A * sin(phi), 0.5 * sin(phi + 0.3),
                      1e-4 * sin(phi) + 2e-3 * gauss());
        }
        CHECK(rf_timeseries_parse(c.p, c.n, "mixed", &sys, &ts, err, sizeof err) == RF_OK);
        CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_OK);
        CHECK(m.n == 1 && m.rows[0].output == out_index("zs_acc"));
        CHECK(strstr(warn, "column 'travel': row dropped") != NULL);
        CHECK_CLOSE(m.rows[0].phase_deg, 0.3 * 180 / PI, 1e-6, 0);
        CHECK_CLOSE(m.rows[0].f_hz, f, 0, 1e-9);
        rf_measured_free(&m);
        /* a warning buffer too small is cut with "..." */
        CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, 20) == RF_OK);
        CHECK(strlen(warn) == 19 && strcmp(warn + 15, "...\n") == 0);
        rf_measured_free(&m);
        rf_timeseries_free(&ts);
        free(c.p);
    }
}

/* The same test point twice is refused, as in a MEASURED table. */
static void test_repeat(void)
{
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    char err[512];
    seg s3[3] = {segs[0], segs[1], segs[0]};
    write_stepped(&b, s3, 3, 487.3, 0);
    CHECK(rf_timeseries_parse(b.p, b.n, "rep", &sys, &ts, err, sizeof err) == RF_OK);
    CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    if (!CHECK(strstr(err, "rep: t = 0 s (line 4) and t = 16.") != NULL &&
               strstr(err, "the same test point twice (1.37 Hz, road amplitude 0.0031 m)") != NULL))
        fprintf(stderr, "%s\n", err);
    rf_timeseries_free(&ts);
    free(b.p);
}

/* ---- a quarter car simulated here, independent of the library ---------- */

#define JIT_NOISE 0.3 /* road sample noise of the jittery chirp (test_detect) */
#define QMS 329.0
#define QMU 31.0
#define QKS 23622.0
#define QCS 2000.0
#define QKT 212108.0
#define QCT 207.0

/* Closed form: (K − ω²M + jωC) X = (Kr + jωCr) for X = (zs, zu) per metre
 * of road, by Cramer's rule. */
static void qc_h(double f_hz, double complex *hs, double complex *hu)
{
    double w = 2 * PI * f_hz;
    double complex a11 = QKS - w * w * QMS + I * w * QCS, a12 = -(QKS + I * w * QCS);
    double complex a22 = QKS + QKT - w * w * QMU + I * w * (QCS + QCT), b2 = QKT + I * w * QCT;
    double complex det = a11 * a22 - a12 * a12;
    *hs = -a12 * b2 / det;
    *hu = a11 * b2 / det;
}

typedef void (*road_fn)(double t, const void *ctx, double *z, double *zd);

static void qc_deriv(const double *x, double z, double zd, double *dx)
{
    double fs = QKS * (x[0] - x[1]) + QCS * (x[2] - x[3]);
    double ft = QKT * (x[1] - z) + QCT * (x[3] - zd);
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = -fs / QMS;
    dx[3] = (fs - ft) / QMU;
}

/* Writes "# t zr zs zu" at fs from rest, RK4 with 8 sub steps per sample:
 * the car is driven by road() (which may be distorted, as a servo-driven
 * plate is); the zr column adds a sensor offset and noise noise_rel × A,
 * zs a noise 1e-3 of that. */
static void write_qc(sbuf *b, road_fn road, const void *ctx, double dur, double fs,
                     double A, double noise_rel, double offset)
{
    double x[4] = {0, 0, 0, 0}, h = 1 / (fs * 8);
    size_t k, j, n = (size_t)(dur * fs);
    sb_printf(b, "# t zr zs zu\n");
    for (k = 0; k < n; k++) {
        double t = (double)k / fs, z, zd;
        road(t, ctx, &z, &zd);
        sb_printf(b, "%.12g %.12g %.12g %.12g\n", t, z + offset + noise_rel * A * gauss(),
                  x[0] + noise_rel * 1e-3 * A * gauss(), x[1]);
        for (j = 0; j < 8; j++) {
            double tt = t + (double)j * h, k1[4], k2[4], k3[4], k4[4], y[4];
            size_t i;
            road(tt, ctx, &z, &zd);
            qc_deriv(x, z, zd, k1);
            road(tt + h / 2, ctx, &z, &zd);
            for (i = 0; i < 4; i++) y[i] = x[i] + h / 2 * k1[i];
            qc_deriv(y, z, zd, k2);
            for (i = 0; i < 4; i++) y[i] = x[i] + h / 2 * k2[i];
            qc_deriv(y, z, zd, k3);
            road(tt + h, ctx, &z, &zd);
            for (i = 0; i < 4; i++) y[i] = x[i] + h * k3[i];
            qc_deriv(y, z, zd, k4);
            for (i = 0; i < 4; i++) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        }
    }
}

/* A linear chirp f0 + rate·t of amplitude A with 2nd and 3rd harmonics
 * of relative size dist (the plate's distortion). */
typedef struct {
    double f0, rate, A, dist;
} chirp;

static void chirp_road(double t, const void *ctx, double *z, double *zd)
{
    const chirp *c = ctx;
    double phi = 2 * PI * (c->f0 * t + 0.5 * c->rate * t * t), w = 2 * PI * (c->f0 + c->rate * t);
    *z = c->A * (sin(phi) + c->dist * sin(2 * phi + 0.4) + c->dist * sin(3 * phi - 0.7));
    *zd = c->A * w * (cos(phi) + 2 * c->dist * cos(2 * phi + 0.4) + 3 * c->dist * cos(3 * phi - 0.7));
}

/* Sweeps slow and far faster than any quasi-steady window allows (the old
 * limit 0.1·4πζ²fn² of this car's body mode was 0.2 Hz/s): every row's
 * amp/road_amp_m and phase within tol_db/tol_deg of the closed form. */
static void test_sweep(double rate, double dist, double noise, double tol_db, double tol_deg)
{
    chirp c = {0.6, rate, 0.0045, dist};
    double dur = (9 - c.f0) / rate, fs = 200, worst_db = 0, worst_deg = 0;
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    rf_sines_mode md;
    char err[512], why[256], warn[8192];
    size_t i, nrow = 0;
    write_qc(&b, chirp_road, &c, dur, fs, c.A, noise, 1.7e-3);
    if (getenv("TS_DUMP")) {   /* a copy to look at */
        FILE *f = fopen(getenv("TS_DUMP"), "w");
        if (f) {
            fwrite(b.p, 1, b.n, f);
            fclose(f);
        }
    }
    if (!CHECK(rf_timeseries_parse(b.p, b.n, "sweep", &sys, &ts, err, sizeof err) == RF_OK)) {
        fprintf(stderr, "%s\n", err);
        free(b.p);
        return;
    }
    CHECK(rf_sines_detect(&ts, &md, why, sizeof why, err, sizeof err) == RF_OK);
    if (!CHECK(md == RF_SINES_SWEEP))
        fprintf(stderr, "sweep %g Hz/s read as %s: %s\n", rate, rf_sines_mode_name(md), why);
    if (CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_OK)) {
        if (getenv("TS_VERBOSE")) fprintf(stderr, "%s", warn);
        for (i = 0; i < m.n; i++) {
            const rf_meas_row *r = &m.rows[i];
            double complex hs, hu, h;
            double db, dp;
            rf_output o;
            rf_system_output(&sys, r->output, &o);
            qc_h(r->f_hz, &hs, &hu);
            h = strcmp(o.name, "zs") == 0 ? hs : hu;
            db = 20 * log10(r->amp / r->road_amp_m / cabs(h));
            dp = remainder(r->phase_deg - carg(h) * 180 / PI, 360);
            if (fabs(db) > fabs(worst_db)) worst_db = db;
            if (fabs(dp) > fabs(worst_deg)) worst_deg = dp;
            if (getenv("TS_VERBOSE"))
                fprintf(stderr, "%g %s %g dB %g deg\n", r->f_hz, o.name, db, dp);
            nrow++;
            CHECK(r->f_hz > c.f0 && r->f_hz < 9);
            CHECK_CLOSE(r->road_amp_m, c.A, 0, 0.02);
        }
        CHECK(nrow >= 10);
        if (!CHECK(fabs(worst_db) <= tol_db && fabs(worst_deg) <= tol_deg))
            fprintf(stderr, "sweep %g Hz/s: worst %g dB, %g deg over %zu rows\n", rate, worst_db,
                    worst_deg, nrow);
        /* rows in time order: rising frequency */
        CHECK(m.rows[m.n - 1].f_hz > m.rows[0].f_hz);
        rf_measured_free(&m);
    } else {
        fprintf(stderr, "%s\n", err);
    }
    rf_timeseries_free(&ts);
    free(b.p);
}

/* Broadband roads: random (filtered noise) and a multisine. */
/* 40 tones 0.25 Hz apart; ctx NULL: Schroeder phases, else random phases */
static void multi_road(double t, const void *ctx, double *z, double *zd)
{
    const double *rph = ctx;
    int i;
    *z = *zd = 0;
    for (i = 1; i <= 40; i++) {
        double f = 0.25 * i, ph = rph ? rph[i - 1] : -PI * i * (i - 1) / 40.0;
        *z += 1e-3 * sin(2 * PI * f * t + ph);
        *zd += 1e-3 * 2 * PI * f * cos(2 * PI * f * t + ph);
    }
}

static void test_detect(void)
{
    sbuf b = {0};
    rf_timeseries ts;
    rf_sines_mode md;
    rf_measured m;
    char err[512], why[256];
    size_t k;
    double y = 0, yp = 0;
    /* random: white noise through two first-order low passes at 200 Hz */
    sb_printf(&b, "# t zr zs\n");
    for (k = 0; k < 6000; k++) {
        y += 0.2 * (gauss() - y);
        yp += 0.2 * (y - yp);
        sb_printf(&b, "%.12g %.12g %.12g\n", (double)k / 200, 1e-3 * yp, 2e-3 * y);
    }
    CHECK(rf_timeseries_parse(b.p, b.n, "rand", &sys, &ts, err, sizeof err) == RF_OK);
    CHECK(rf_sines_detect(&ts, &md, why, sizeof why, err, sizeof err) == RF_OK);
    if (!CHECK(md == RF_SINES_BROADBAND) || getenv("TS_VERBOSE")) fprintf(stderr, "random read as %s: %s\n",
                                                  rf_sines_mode_name(md), why);
    CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    CHECK(strstr(err, "rand: the road is broadband") != NULL);
    rf_timeseries_free(&ts);
    free(b.p);
    /* Schroeder phases (locally a chirp, repeated each period) and random */
    for (k = 0; k < 2; k++) {
        double rph[40];
        size_t i;
        for (i = 0; i < 40; i++) rph[i] = 2 * PI * unif();
        memset(&b, 0, sizeof b);
        write_qc(&b, multi_road, k ? rph : NULL, 20, 200, 1e-3, 0.01, 0);
        CHECK(rf_timeseries_parse(b.p, b.n, "multi", &sys, &ts, err, sizeof err) == RF_OK);
        CHECK(rf_sines_detect(&ts, &md, why, sizeof why, err, sizeof err) == RF_OK);
        if (!CHECK(md == RF_SINES_BROADBAND) || getenv("TS_VERBOSE"))
            fprintf(stderr, "multisine (%s phases) read as %s: %s\n", k ? "random" : "Schroeder",
                    rf_sines_mode_name(md), why);
        rf_timeseries_free(&ts);
        free(b.p);
    }
    /* a chirp 0.6-10 Hz at 0.3 Hz/s whose road carries 30 % sample noise: its
     * cycle frequencies (on the moving average) jitter by 2 %, more than the
     * lab rig's 1.7 %; the sweep is still seen */
    {
        chirp c = {0.6, 0.3, 0.0045, 0.04};
        memset(&b, 0, sizeof b);
        write_qc(&b, chirp_road, &c, (10 - c.f0) / c.rate, 500, c.A, JIT_NOISE, 0);
        CHECK(rf_timeseries_parse(b.p, b.n, "jitter", &sys, &ts, err, sizeof err) == RF_OK);
        CHECK(rf_sines_detect(&ts, &md, why, sizeof why, err, sizeof err) == RF_OK);
        if (!CHECK(md == RF_SINES_SWEEP) || getenv("TS_VERBOSE"))
            fprintf(stderr, "noisy chirp read as %s: %s\n", rf_sines_mode_name(md), why);
        rf_timeseries_free(&ts);
        free(b.p);
    }
    /* NULL arguments */
    CHECK(rf_sines_detect(NULL, &md, NULL, 0, err, sizeof err) == RF_EINVAL);
    CHECK(strcmp(rf_sines_mode_name(RF_SINES_BROADBAND), "broadband") == 0);
    CHECK(rf_sines_mode_name((rf_sines_mode)9) == NULL);
}

/* Error paths of the extraction itself. */
static void test_errors(void)
{
    char *ok;
    rf_timeseries ts;
    rf_measured m;
    char err[512];
    sbuf b = {0};
    size_t k;
    sb_printf(&b, "# t zr zs_acc\n");
    for (k = 0; k < 40; k++) sb_printf(&b, "%.6f %.6g %.6g\n", 0.01 * (double)k, sin(0.3 * (double)k), 0.1);
    ok = b.p;
    /* NULL arguments */
    CHECK(rf_sines_extract(NULL, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EINVAL);
    /* too short: the road does not complete two cycles */
    CHECK(rf_timeseries_parse(ok, strlen(ok), "f.ts", &sys, &ts, err, sizeof err) == RF_OK);
    CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    CHECK(strstr(err, "f.ts: t = 0-0.39 s: too short: the road zr completes") != NULL);
    CHECK(rf_sines_extract(&ts, NULL, NULL, &m, err, sizeof err, NULL, 0) == RF_EINVAL);
    CHECK(rf_sines_extract(&ts, &sys, NULL, NULL, err, sizeof err, NULL, 0) == RF_EINVAL);
    rf_timeseries_free(&ts);
    free(ok);
}

int main(void)
{
    setup();
    test_stepped(0, 2e-6, 2e-4);
    rng_s = 777;
    test_stepped(0.01, 3e-3, 0.2);
    test_noisy();
    test_repeat();
    /* clean road, a slow and a fast sweep (the body mode's decay time 1/(ζω)
     * is 0.3 s: 0.3 Hz of the fast sweep pass in it, twice its half-power
     * band); then a road 6 % distorted, 3 % noisy and offset */
    test_sweep(0.05, 0, 0, 0.05, 1);
    test_sweep(1, 0, 0, 0.05, 1);
    test_sweep(0.3, 0.04, 0.03, 0.6, 3);
    test_detect();
    test_errors();
    return check_summary();
}
