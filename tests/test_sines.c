/* Tests for the extraction of stepped-sine and swept-sine fundamentals
 * (src/measure/sines.c) on synthetic signals whose amplitudes, phases,
 * harmonics and means are known exactly: stepped segments of non-integer
 * length at a sample rate that is not a multiple of any frequency, with a
 * start transient and noise; a linear sine sweep; every error path. */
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
    /* forced sweep mode on a stepped record: the steps are far too fast */
    o = rf_sines_options_default();
    o.mode = RF_SINES_SWEEP;
    CHECK(rf_sines_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    CHECK(strstr(err, "sweep too fast") != NULL);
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
    write_stepped(&b, s1, 2, 487.3, 0.2);
    CHECK(rf_timeseries_parse(b.p, b.n, "noisy", &sys, &ts, err, sizeof err) == RF_OK);
    CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_EPARSE);
    CHECK(strstr(err, "noisy: t = ") != NULL && strstr(err, "too noisy: the road zr") != NULL);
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

/* A linear sweep: road A sin φ(t), output B sin(φ + θ) — the quasi-steady
 * answer is exact, so the windows must return B and θ at their frequency. */
static void test_sweep(double rate, int want_ok)
{
    double fs = 400, f0 = 1.5, f1 = 6, A = 0.0045, dur = (f1 - f0) / rate;
    size_t k, n = (size_t)(dur * fs), i;
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    char err[512];
    sb_printf(&b, "# t zr zs_acc\n");
    for (k = 0; k < n; k++) {
        double t = (double)k / fs, phi = 2 * PI * (f0 * t + 0.5 * rate * t * t);
        sb_printf(&b, "%.12g %.12g %.12g\n", t, A * sin(phi), 0.0123 + 0.91 * sin(phi - 1.2) +
                  0.02 * sin(3 * phi));
    }
    CHECK(rf_timeseries_parse(b.p, b.n, "sweep", &sys, &ts, err, sizeof err) == RF_OK);
    if (!want_ok) {
        CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
        if (!CHECK(strstr(err, "sweep: t = ") != NULL && strstr(err, "sweep too fast") != NULL))
            fprintf(stderr, "%s\n", err);
    } else if (CHECK(rf_sines_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_OK)) {
        CHECK(m.n > 10);
        for (i = 0; i < m.n; i++) {
            CHECK_CLOSE(m.rows[i].road_amp_m, A, 0, 1e-6);
            CHECK_CLOSE(m.rows[i].amp, 0.91, 0, 1e-4);
            CHECK_CLOSE(m.rows[i].phase_deg, -1.2 * 180 / PI, 0.01, 0);
            CHECK_CLOSE(m.rows[i].h3_amp, 0.02, 1e-4, 0);
            CHECK_CLOSE(m.rows[i].mean, 0.0123, 1e-4, 0);
            CHECK(m.rows[i].f_hz > f0 && m.rows[i].f_hz < f1);
        }
        /* increasing frequency */
        CHECK(m.rows[m.n - 1].f_hz > m.rows[0].f_hz);
        rf_measured_free(&m);
    } else {
        fprintf(stderr, "%s\n", err);
    }
    rf_timeseries_free(&ts);
    free(b.p);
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
    test_sweep(0.05, 1);
    test_sweep(1, 0);   /* limit: 0.1 x 4 pi 0.311^2 1.307^2 = 0.208 Hz/s */
    test_errors();
    return check_summary();
}
