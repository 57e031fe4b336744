/* Tests for the time-series reader (src/measure/timeseries.c): a synthetic
 * stepped record, every parse error with its message, line numbers across
 * comments, sniffing, and the file reader against the text parser. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "scratch.h"
#include "synth.h"
#include "ridefrf/timeseries.h"

static rf_system sys;

static void setup(void) { synth_quarter(&sys); }

/* A synthetic stepped record: sniffed, parsed, line numbers right. */
static void test_stepped_record(void)
{
    sbuf b = {0};
    rf_timeseries ts;
    char err[512];
    write_stepped(&b, segs, NSEG, 487.3, 0);
    CHECK(rf_timeseries_sniff(b.p, b.n) == 1);
    if (!CHECK(rf_timeseries_parse(b.p, b.n, "syn", &sys, &ts, err, sizeof err) == RF_OK)) {
        fprintf(stderr, "%s\n", err);
        free(b.p);
        return;
    }
    CHECK(ts.nout == 2);
    CHECK(rf_timeseries_line(&ts, 0) == 4);
    CHECK(rf_timeseries_line(&ts, 10) == 14);
    CHECK(ts.n > 1000 && ts.t[0] == 0 && ts.y[0] != NULL && ts.y[1] != NULL);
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
    CHECK(rf_timeseries_load("/nonexistent/ts", &sys, &ts, err, sizeof err) == RF_EIO);
    CHECK(strstr(err, "/nonexistent/ts: cannot open") != NULL);
    free(ok);
}

/* A half or full car: one road column per wheel pad, in any place after t,
 * each to its wheel; the errors of pads and models that do not match. */
static void test_pads(void)
{
    static const char half_txt[] = "model = half\nms = 900\niy = 1300\na = 1.1\nb = 1.4\n"
        "muf = 40\nmur = 35\nksf = 22000\nksr = 20000\ncsf = 1500\ncsr = 1300\n"
        "ktf = 200000\nktr = 200000\n";
    static const char full_txt[] = "model = full\nms = 1400\nix = 500\niy = 2200\na = 1.2\n"
        "b = 1.5\ntf = 1.5\ntr = 1.5\nmuf = 40\nmur = 40\nksf = 25000\nksr = 22000\n"
        "csf = 1800\ncsr = 1600\nktf = 200000\nktr = 200000\n";
    rf_model mh, mf;
    rf_system sh, sf;
    rf_timeseries ts;
    char err[512];
    sbuf b = {0};
    size_t k;
    if (!CHECK(rf_model_parse(half_txt, strlen(half_txt), "h", &mh, err, sizeof err) == RF_OK) ||
        !CHECK(rf_model_parse(full_txt, strlen(full_txt), "f", &mf, err, sizeof err) == RF_OK) ||
        !CHECK(rf_system_assemble(&mh, &sh) == RF_OK) || !CHECK(rf_system_assemble(&mf, &sf) == RF_OK))
        return;
    sb_printf(&b, "# t z zr_r pitch zr_f\n");
    for (k = 0; k < 20; k++)
        sb_printf(&b, "%.3f %g %g %g %g\n", 0.01 * (double)k, 1.0 + (double)k, 2.0 + (double)k,
                  3.0 + (double)k, 4.0 + (double)k);
    CHECK(rf_timeseries_sniff(b.p, b.n) == 1);
    if (CHECK(rf_timeseries_parse(b.p, b.n, "h.ts", &sh, &ts, err, sizeof err) == RF_OK)) {
        rf_output o0, o1;
        CHECK(ts.nroad == 2 && ts.zr == ts.road[0] && ts.nout == 2 && ts.act == NULL);
        CHECK(ts.road[0][3] == 7.0 && ts.road[1][3] == 5.0);   /* zr_f, zr_r */
        CHECK(ts.y[0][3] == 4.0 && ts.y[1][3] == 6.0);
        CHECK(rf_timeseries_road_still(&ts) == 0);
        rf_system_output(&sh, ts.out[0], &o0);
        rf_system_output(&sh, ts.out[1], &o1);
        CHECK(strcmp(o0.name, "z") == 0 && strcmp(o1.name, "pitch") == 0);
        rf_timeseries_free(&ts);
    }
    free(b.p);
    memset(&b, 0, sizeof b);
    sb_printf(&b, "# t zr_fl zr_fr zr_rl zr_rr roll travel_rr\n");
    for (k = 0; k < 20; k++)
        sb_printf(&b, "%.3f 1 2 3 4 5 %g\n", 0.01 * (double)k, (double)k);
    if (CHECK(rf_timeseries_parse(b.p, b.n, "f.ts", &sf, &ts, err, sizeof err) == RF_OK)) {
        CHECK(ts.nroad == 4 && ts.road[0][5] == 1 && ts.road[1][5] == 2 && ts.road[2][5] == 3 &&
              ts.road[3][5] == 4 && ts.y[1][5] == 5.0);
        CHECK(rf_timeseries_road_still(&ts) == 1);   /* every pad held where it is */
        rf_timeseries_free(&ts);
    }
    free(b.p);
    /* the same, but the last pad moves in the last sample: not still */
    memset(&b, 0, sizeof b);
    sb_printf(&b, "# t zr_fl zr_fr zr_rl zr_rr roll travel_rr\n");
    for (k = 0; k < 20; k++)
        sb_printf(&b, "%.3f 1 2 3 %g 5 %g\n", 0.01 * (double)k, k == 19 ? 4.25 : 4.0, (double)k);
    if (CHECK(rf_timeseries_parse(b.p, b.n, "f.ts", &sf, &ts, err, sizeof err) == RF_OK)) {
        CHECK(rf_timeseries_road_still(&ts) == 0);
        rf_timeseries_free(&ts);
    }
    free(b.p);
    /* errors */
    {
        const struct { const rf_system *s; const char *hdr, *want; } bad[] = {
            {&sh, "# t zr z\n0 0 0\n", "f.ts:1: column 'zr': a half car has one road column per "
                                       "wheel pad: zr_f zr_r"},
            {&sh, "# t zr_f z\n0 0 0\n", "f.ts:1: column 'zr_r': missing (a half car has one road "
                                         "column per wheel pad: zr_f zr_r)"},
            {&sh, "# t zr_f zr_rl z\n0 0 0 0\n", "f.ts:1: column 'zr_rl': not a wheel pad of a "
                                                 "half car (pads: zr_f zr_r); did you mean 'zr_r'?"},
            {&sh, "# t zr_f zr_r zr_f z\n0 0 0 0 0\n", "f.ts:1: column 'zr_f': named twice"},
            {&sh, "# t zr_f zr_r\n0 0 0\n", "f.ts:1: the header names no output"},
            {&sh, "# t zr_f zr_r actuator z\n0 0 0 0 0\n", "f.ts:1: column 'actuator': actuator "
                                                            "forces are read for quarter cars only"},
            {&sf, "# t zr_f zr_r z\n0 0 0 0\n", "f.ts:1: column 'zr_f': not a wheel pad of a full "
                                                "car (pads: zr_fl zr_fr zr_rl zr_rr)"},
            {&sf, "# t zr_fl zr_fr zr_rl z\n0 0 0 0 0\n", "f.ts:1: column 'zr_rr': missing"},
            {&sys, "# t zr_f zs_acc\n0 0 0\n", "f.ts:1: column 'zr_f': a wheel pad's road; a "
                                               "quarter car has one road column, 'zr'"},
            {&sh, "# t zr_f zr_r zs\n0 0 0 0\n", "f.ts:1: column 'zs': unknown output for this "
                                                 "model (did you mean 'z'?)"},
        };
        for (k = 0; k < sizeof bad / sizeof *bad; k++) {
            char e2[512] = "";
            rf_status st = rf_timeseries_parse(bad[k].hdr, strlen(bad[k].hdr), "f.ts", bad[k].s,
                                               &ts, e2, sizeof e2);
            if (!CHECK(st == RF_EPARSE) || !CHECK(strstr(e2, bad[k].want) != NULL))
                fprintf(stderr, "  case %zu: got '%s', want '%s'\n", k, e2, bad[k].want);
        }
    }
    CHECK(rf_timeseries_sniff("# t z zr_f zr_r\n0 0 0 0\n", 24) == 1);
}

/* The file reader gives the same as the text parser, line by line. */
static void test_load(void)
{
    sbuf b = {0};
    rf_timeseries a, c;
    char err[512], path[512];
    FILE *f;
    int yes = -1;
    size_t k;
    write_stepped(&b, segs, 2, 300.1, 0);
    f = scratch_open("ts", path, sizeof path);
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
    test_stepped_record();
    test_errors();
    test_pads();
    test_load();
    return check_summary();
}
