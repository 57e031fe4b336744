/* Tests for the time-series reader and the extraction of fundamentals
 * (src/measure/timeseries.c) on synthetic signals whose amplitudes, phases,
 * harmonics and means are known exactly: stepped segments of non-integer
 * length at a sample rate that is not a multiple of any frequency, with a
 * start transient and noise; a linear sine sweep; every error path. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "check.h"
#include "ridefrf/timeseries.h"

#define PI 3.14159265358979323846

static rf_system sys;

static void setup(void)
{
    static const char text[] = "model = quarter\nms = 329\nmu = 31\nks = 23622\ncs = 2000\n"
                               "kt = 212108\nct = 207\n";
    rf_model m;
    char err[256];
    if (rf_model_parse(text, strlen(text), "test", &m, err, sizeof err) != RF_OK ||
        rf_system_assemble(&m, &sys) != RF_OK) {
        fprintf(stderr, "model: %s\n", err);
        exit(2);
    }
}

/* ---- a growing text buffer ---------------------------------------------- */
typedef struct {
    char *p;
    size_t n, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
#include <stdarg.h>
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    int r;
    if (b->cap - b->n < 512) {
        b->cap = b->cap ? 2 * b->cap : 1 << 16;
        b->p = realloc(b->p, b->cap);
        if (!b->p) exit(2);
    }
    va_start(ap, fmt);
    r = vsnprintf(b->p + b->n, b->cap - b->n, fmt, ap);
    va_end(ap);
    if (r > 0) b->n += (size_t)r;
}

/* ---- deterministic Gaussian noise ---------------------------------------- */
static uint64_t rng_s = 12345;
static double unif(void)
{
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(2 * PI * unif()); }

/* One synthetic output: mean + B sin(φ+θ) + h2 sin(2φ+θ2) + h3 sin(3φ+θ3). */
typedef struct {
    double mean, amp, phase_deg, h2, ph2, h3, ph3;
} harm;

static double harm_at(const harm *h, double phi)
{
    return h->mean + h->amp * sin(phi + h->phase_deg * PI / 180) + h->h2 * sin(2 * phi + h->ph2) +
           h->h3 * sin(3 * phi + h->ph3);
}

/* A stepped segment. */
typedef struct {
    double f_hz, road_amp, cycles;   /* cycles need not be whole */
    harm y[2];                       /* zs_acc, travel */
} seg;

/* Writes t zr zs_acc travel at fs; each segment starts at road phase 0 and
 * carries a start transient that dies within its first half; noise_rel is
 * the sample noise relative to each signal's fundamental amplitude. */
static void write_stepped(sbuf *b, const seg *sg, size_t nseg, double fs, double noise_rel)
{
    double t0 = 0;
    size_t k = 0, i;
    sb_printf(b, "# synthetic stepped sine\n# units: t s, zr m\n# t zr zs_acc travel\n");
    for (i = 0; i < nseg; i++) {
        double dur = sg[i].cycles / sg[i].f_hz;
        for (;; k++) {
            double t = (double)k / fs, tau = t - t0, phi, tr;
            if (t >= t0 + dur) break;
            phi = 2 * PI * sg[i].f_hz * tau;
            tr = exp(-tau * sg[i].f_hz * 3) * sin(2 * PI * 1.3 * tau);   /* transient */
            sb_printf(b, "%.12g %.12g %.12g %.12g\n", t,
                      sg[i].road_amp * (sin(phi) + noise_rel * gauss()),
                      harm_at(&sg[i].y[0], phi) + 0.3 * sg[i].y[0].amp * tr +
                          noise_rel * sg[i].y[0].amp * gauss(),
                      harm_at(&sg[i].y[1], phi) + 0.2 * sg[i].y[1].amp * tr +
                          noise_rel * sg[i].y[1].amp * gauss());
        }
        t0 += dur;
    }
}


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

static const seg segs[] = {
    {1.37, 0.0031, 12.3, {{0.0, 0.212, 37.5, 0.0061, 0.3, 0.0093, -1.1},
                          {0.00041, 0.0018, -12.25, 0.00005, 1.0, 0.00002, 2.0}}},
    {4.1, 0.0031, 30.7, {{0.0, 1.73, 171.2, 0.0, 0.0, 0.041, 0.4},
                         {-0.00013, 0.0049, -151.5, 0.00011, -2.0, 0.0, 0.0}}},
    {1.37, 0.0067, 11.6, {{0.0, 0.431, 36.1, 0.0151, 0.5, 0.021, -1.3},
                          {0.0012, 0.0036, -13.0, 0.00021, 1.1, 0.00005, 2.2}}},
    {0.83, 0.0067, 9.2, {{0.0, 0.17, 8.5, 0.002, 0.0, 0.001, 0.0},
                         {0.0011, 0.0008, -3.3, 0.0001, 0.0, 0.00001, 0.0}}},
};
#define NSEG (sizeof segs / sizeof segs[0])

static void test_stepped(double noise, double tol_rel, double tol_deg)
{
    sbuf b = {0};
    rf_timeseries ts;
    rf_measured m;
    char err[512], warn[2048];
    rf_timeseries_options o = rf_timeseries_options_default();
    write_stepped(&b, segs, NSEG, 487.3, noise);
    CHECK(rf_timeseries_sniff(b.p, b.n) == 1);
    if (!CHECK(rf_timeseries_parse(b.p, b.n, "syn", &sys, &ts, err, sizeof err) == RF_OK)) {
        fprintf(stderr, "%s\n", err);
        free(b.p);
        return;
    }
    CHECK(ts.nout == 2);
    CHECK(rf_timeseries_line(&ts, 0) == 4);
    CHECK(rf_timeseries_line(&ts, 10) == 14);
    if (CHECK(rf_timeseries_extract(&ts, &sys, &o, &m, err, sizeof err, warn, sizeof warn) == RF_OK)) {
        if (getenv("TS_VERBOSE")) fprintf(stderr, "%s", warn);
        CHECK(m.n == 2 * NSEG);
        CHECK(m.has == (1u << RF_COL_COUNT) - 1);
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
    if (!CHECK(rf_timeseries_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_OK))
        fprintf(stderr, "%s\n", err);
    rf_measured_free(&m);
    /* forced sweep mode on a stepped record: the steps are far too fast */
    o = rf_timeseries_options_default();
    o.mode = RF_TS_SWEEP;
    CHECK(rf_timeseries_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    CHECK(strstr(err, "sweep too fast") != NULL);
    /* demanding more cycles than a segment holds */
    o = rf_timeseries_options_default();
    o.min_cycles = 8;
    CHECK(rf_timeseries_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    if (!CHECK(strstr(err, "syn: t = 0-") != NULL && strstr(err, "too short") != NULL))
        fprintf(stderr, "%s\n", err);
    CHECK(strstr(err, "(line 4)") != NULL);
    /* bad options */
    o = rf_timeseries_options_default();
    o.settle_frac = 1;
    CHECK(rf_timeseries_extract(&ts, &sys, &o, &m, err, sizeof err, NULL, 0) == RF_EINVAL);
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
    CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_EPARSE);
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
        CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, sizeof warn) == RF_OK);
        CHECK(m.n == 1 && m.rows[0].output == out_index("zs_acc"));
        CHECK(strstr(warn, "column 'travel': row dropped") != NULL);
        CHECK_CLOSE(m.rows[0].phase_deg, 0.3 * 180 / PI, 1e-6, 0);
        CHECK_CLOSE(m.rows[0].f_hz, f, 0, 1e-9);
        rf_measured_free(&m);
        /* a warning buffer too small is cut with "..." */
        CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, warn, 20) == RF_OK);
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
    CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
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
        CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
        if (!CHECK(strstr(err, "sweep: t = ") != NULL && strstr(err, "sweep too fast") != NULL))
            fprintf(stderr, "%s\n", err);
    } else if (CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_OK)) {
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

/* Parse errors: each with its message. */
static void expect_parse(const char *text, const char *want)
{
    rf_timeseries ts;
    char err[512] = "";
    rf_status st = rf_timeseries_parse(text, strlen(text), "f.ts", &sys, &ts, err, sizeof err);
    if (!CHECK(st == RF_EPARSE) || !CHECK(strstr(err, want) != NULL))
        fprintf(stderr, "  text %.60s...: got '%s', want '%s'\n", text, err, want);
    CHECK(ts.n == 0 && ts.t == NULL);
}

static char *uniform(size_t n, const char *hdr)
{
    sbuf b = {0};
    size_t k;
    sb_printf(&b, "%s", hdr);
    for (k = 0; k < n; k++) sb_printf(&b, "%.6f %.6g %.6g\n", 0.01 * (double)k, sin(0.3 * (double)k), 0.1);
    return b.p;
}

static void test_errors(void)
{
    char *ok = uniform(40, "# t zr zs_acc\n"), *txt;
    rf_timeseries ts;
    rf_measured m;
    char err[512], big[RF_TS_MAX_LINE + 64];
    size_t len;
    CHECK(rf_timeseries_parse(ok, strlen(ok), "f.ts", &sys, &ts, err, sizeof err) == RF_OK);
    rf_timeseries_free(&ts);
    expect_parse("0 0 0\n", "f.ts:1: no column header");
    expect_parse("# zr t zs_acc\n0 0 0\n", "f.ts:1: column 't': missing");
    expect_parse("# t zs_acc zr\n0 0 0\n", "f.ts:1: column 'zr': missing");
    expect_parse("# t zr\n0 0\n", "f.ts:1: the header names no output");
    expect_parse("# t zr zs_ac\n0 0 0\n", "f.ts:1: column 'zs_ac': unknown output for this model "
                 "(did you mean 'zs_acc'?)");
    expect_parse("# t zr zs_acc zs_acc\n0 0 0 0\n", "column 'zs_acc': named twice");
    expect_parse("# t zr zs_acc zr\n0 0 0 0\n", "column 'zr': named twice");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0\n", "f.ts:3: 2 columns, expected 3");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 0 4\n", "f.ts:3: more than 3 columns, expected 3");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 abc\n", "f.ts:3: column 'zs_acc': value 'abc' is not a number");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 1.5x\n", "f.ts:3: column 'zs_acc': trailing text");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 NaN 0\n", "f.ts:3: column 'zr': 'NaN' in the middle of the series");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 -inf\n", "f.ts:3: column 'zs_acc': '-inf' in the middle");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 1e400\n", "f.ts:3: column 'zs_acc': magnitude");
    expect_parse("# t zr zs_acc\n0 0 0\n0.02 0 0\n0.01 0 0\n", "f.ts:4: column 't': time not strictly "
                 "increasing (0.01 after 0.02 on line 3)");
    expect_parse("# t zr zs_acc\n0 0 0\n0 0 0\n", "f.ts:3: column 't': time not strictly increasing");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 0\n", "f.ts: 2 samples; at least 16");
    expect_parse("# t zr zs_acc\n", "f.ts: no data rows");
    expect_parse("", "f.ts: no data rows");
    expect_parse("# t zr zs_acc\n0 0 0\n0.01 0 0\n\001\002\n", "f.ts:4: 1 columns, expected 3");
    /* non-uniform: a dropped sample on line 22 (the 21st sample) */
    txt = uniform(40, "# t zr zs_acc\n");
    {
        char *p = strstr(txt, "0.200000 ");
        char *e = strchr(p, '\n');
        memmove(p, e + 1, strlen(e + 1) + 1);
    }
    expect_parse(txt, "f.ts:22: column 't': non-uniform sampling: step 0.02 s after t = 0.19, the "
                 "median step is 0.01 s (tolerance 0.01 of it");
    free(txt);
    /* jitter below the tolerance is accepted: t with 3 decimals at 1/300 s */
    {
        sbuf b = {0};
        size_t k;
        sb_printf(&b, "# t zr zs_acc\n");
        for (k = 0; k < 40; k++) sb_printf(&b, "%.5f 0 0\n", (double)k / 300);
        CHECK(rf_timeseries_parse(b.p, b.n, "j", &sys, &ts, err, sizeof err) == RF_OK);
        rf_timeseries_free(&ts);
        free(b.p);
    }
    /* a line over 4 KiB and a NUL byte */
    memset(big, ' ', sizeof big);
    memcpy(big, "# t zr zs_acc\n0 0 0\n0.01 0 0", 28);
    big[sizeof big - 1] = '\n';
    {
        rf_status st = rf_timeseries_parse(big, sizeof big, "f.ts", &sys, &ts, err, sizeof err);
        CHECK(st == RF_EPARSE && strstr(err, "f.ts:3: line longer than 4096 bytes") != NULL);
    }
    {
        static const char nul[] = "# t zr zs_acc\n0 0 0\n0.01 0\0 0\n";
        CHECK(rf_timeseries_parse(nul, sizeof nul - 1, "f.ts", &sys, &ts, err, sizeof err) == RF_EPARSE);
        CHECK(strstr(err, "f.ts:3: NUL byte") != NULL);
    }
    /* comments and blank lines inside the data keep line numbers right */
    txt = uniform(40, "# t zr zs_acc\n");
    len = strlen(txt);
    {
        sbuf b = {0};
        char *p = strstr(txt, "0.100000 ");
        sb_printf(&b, "%.*s\n# pause\n\n%s", (int)(p - txt), txt, p);
        CHECK(rf_timeseries_parse(b.p, b.n, "f.ts", &sys, &ts, err, sizeof err) == RF_OK);
        CHECK(rf_timeseries_line(&ts, 9) == 11 && rf_timeseries_line(&ts, 10) == 15);
        CHECK(rf_timeseries_line(&ts, 39) == 44);
        rf_timeseries_free(&ts);
        free(b.p);
    }
    (void)len;
    free(txt);
    /* sniffing */
    CHECK(rf_timeseries_sniff("# f_hz road_amp_m output amp\n1 2 zs 3\n", 38) == 0);
    CHECK(rf_timeseries_sniff("# comment\n#  t   zr travel\n\n0 0 0\n", 34) == 1);
    CHECK(rf_timeseries_sniff("1 2 3\n", 6) == 0);
    CHECK(rf_timeseries_sniff("# t zr", 6) == 0);   /* no data line */
    /* NULL arguments */
    CHECK(rf_timeseries_parse(NULL, 3, "x", &sys, &ts, err, sizeof err) == RF_EINVAL);
    CHECK(rf_timeseries_extract(NULL, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EINVAL);
    CHECK(rf_timeseries_load("/nonexistent/ts", &sys, &ts, err, sizeof err) == RF_EIO);
    CHECK(strstr(err, "/nonexistent/ts: cannot open") != NULL);
    /* too short: the road does not complete two cycles */
    CHECK(rf_timeseries_parse(ok, strlen(ok), "f.ts", &sys, &ts, err, sizeof err) == RF_OK);
    CHECK(rf_timeseries_extract(&ts, &sys, NULL, &m, err, sizeof err, NULL, 0) == RF_EPARSE);
    CHECK(strstr(err, "f.ts: t = 0-0.39 s: too short: the road zr completes") != NULL);
    rf_timeseries_free(&ts);
    free(ok);
}

/* The file reader gives the same as the text parser, line by line. */
static void test_load(void)
{
    sbuf b = {0};
    rf_timeseries a, c;
    char err[512], path[] = "/tmp/ridefrf_ts_XXXXXX";
    FILE *f;
    int yes = -1, fd;
    size_t k;
    write_stepped(&b, segs, 2, 300.1, 0);
    fd = mkstemp(path);
    f = fd >= 0 ? fdopen(fd, "wb") : NULL;
    if (!f) { CHECK(0); free(b.p); return; }
    fwrite(b.p, 1, b.n, f);
    fclose(f);
    CHECK(rf_timeseries_sniff_file(path, &yes, err, sizeof err) == RF_OK && yes == 1);
    CHECK(rf_timeseries_load(path, &sys, &a, err, sizeof err) == RF_OK);
    CHECK(rf_timeseries_parse(b.p, b.n, path, &sys, &c, err, sizeof err) == RF_OK);
    CHECK(a.n == c.n && a.n > 1000);
    for (k = 0; k < a.n && k < c.n; k++)
        if (a.t[k] != c.t[k] || a.y[1][k] != c.y[1][k]) break;
    CHECK(k == a.n);
    rf_timeseries_free(&a);
    rf_timeseries_free(&c);
    remove(path);
    free(b.p);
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
    test_load();
    return check_summary();
}
