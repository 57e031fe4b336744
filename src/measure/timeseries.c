/* ridefrf — rig time series: reader and fundamental extraction (see
 * timeseries.h for the method and its limits). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/modal.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"
#include "internal.h"

#define TS_MAX_COLS (2 + RF_TS_MAX_OUT)
/* Intervals sampled for the median dt, and values sampled for the robust
 * (median) noise estimates: enough for a stable median, cheap for 10^7. */
#define TS_MEDIAN_SAMPLE 4097u
#define TS_NOISE_SAMPLE 100001u
/* MAD of a Gaussian: σ = 1.4826 · median |x − median|. */
#define TS_MAD_TO_SIGMA 1.4826
#define TS_NBASIS (2 * RF_TS_HARMONICS + 1)
/* Gauss–Newton refinement of the road frequency: iterations and the
 * relative step at which it stops. */
#define TS_GN_ITER 8
#define TS_GN_TOL 1e-13
/* Slack on "a whole number of cycles" when counting the cycles of a window
 * (crossing times carry rounding). */
#define TS_CYCLE_SLACK 1e-6
/* Samples left out at the end of a stepped window (see stepped()); least
 * squares needs no exact whole number of cycles. */
#define TS_EDGE_SAMPLES 2
/* The first sample counts as a rising zero when it is within the
 * hysteresis or within this fraction of the first step of the road. */
#define TS_START_ZERO 0.5
/* Sweep detection (classify): the smallest change of ln f from one cycle to
 * the next that counts (below: a plateau, numerically), and the fraction of
 * cycle-to-cycle changes that must be significant and of one sign. */
#define TS_SWEEP_MIN_STEP 1e-6
#define TS_SWEEP_FRACTION 0.8
/* Cap of the crossing hysteresis: a fraction of the median |zr − mean|
 * (0.7 A for a sine), so that coarse sampling (a large second-difference
 * "noise") still leaves crossings to find. */
#define TS_HYST_MAX_FRAC 0.3

rf_timeseries_options rf_timeseries_options_default(void)
{
    rf_timeseries_options o;
    o.mode = RF_TS_AUTO;
    o.settle_frac = 0.5;
    o.settle_cycles = 2;
    o.min_cycles = 3;
    o.max_road_noise = 0.05;
    o.max_amp_uncert = 0.05;
    o.sweep_window_cycles = 4;
    o.sweep_rate_frac = 0.1;
    o.level_tol = 0.02;
    o.freq_tol = 1e-3;
    return o;
}

void rf_timeseries_free(rf_timeseries *ts)
{
    size_t i;
    if (!ts) return;
    free(ts->t);
    free(ts->zr);
    for (i = 0; i < RF_TS_MAX_OUT; i++) free(ts->y[i]);
    free(ts->brk_sample);
    free(ts->brk_line);
    memset(ts, 0, sizeof *ts);
}

size_t rf_timeseries_line(const rf_timeseries *ts, size_t k)
{
    size_t lo = 0, hi;
    if (!ts || ts->nbrk == 0) return 0;
    hi = ts->nbrk;
    while (hi - lo > 1) {   /* last break at or before k */
        size_t mid = lo + (hi - lo) / 2;
        if (ts->brk_sample[mid] <= k) lo = mid;
        else hi = mid;
    }
    return ts->brk_line[lo] + (k - ts->brk_sample[lo]);
}

/* ---- reader -------------------------------------------------------------- */


static int word_is(const char *w, size_t wl, const char *s)
{
    return strlen(s) == wl && memcmp(w, s, wl) == 0;
}

/* nan, inf, infinity with an optional sign, any case. */
static int not_finite_word(const char *w, size_t wl)
{
    char b[12];
    size_t i, j = 0;
    if (wl && (w[0] == '+' || w[0] == '-')) { w++; wl--; }
    if (wl < 3 || wl > 8) return 0;
    for (i = 0; i < wl; i++) {
        char c = w[i];
        b[j++] = (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
    }
    b[j] = '\0';
    return strcmp(b, "nan") == 0 || strcmp(b, "inf") == 0 || strcmp(b, "infinity") == 0;
}

typedef struct {
    const char *src;
    const rf_system *s;
    rf_timeseries ts;
    size_t cap, capbrk;
    char hdr[RF_TS_MAX_LINE + 1];
    size_t hdr_len, hdr_line;
    int started;
    size_t ncols, last_line;
    const char *colname[TS_MAX_COLS];
    char outname[RF_TS_MAX_OUT][RF_NAME_MAX];
    double dts[TS_MEDIAN_SAMPLE];
    size_t ndts;
    char *err;
    size_t errlen;
    rf_status st;
} parser;

static int fail(parser *p, rf_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static int fail(parser *p, rf_status st, const char *fmt, ...)
{
    va_list ap;
    p->st = st;
    if (p->err && p->errlen) {
        va_start(ap, fmt);
        vsnprintf(p->err, p->errlen, fmt, ap);
        va_end(ap);
    }
    return 0;
}

/* Interpret the column header; 0 on error. */
static int header(parser *p)
{
    const char *w[TS_MAX_COLS + 1];
    size_t wl[TS_MAX_COLS + 1], n, i, j, nsys = rf_system_output_count(p->s);
    char q[RF_QUOTE_MAX + 4];
    static const char *const hint = "the last comment line before the data must name the "
                                    "columns: '# t zr OUTPUT...'";
    const char *cand[RF_TS_MAX_OUT + 2];
    char names[RF_TS_MAX_OUT][RF_NAME_MAX];
    if (p->hdr_line == 0)
        return fail(p, RF_EPARSE, "%s:%zu: no column header (%s)", p->src, p->last_line, hint);
    n = rf_words(p->hdr, p->hdr + p->hdr_len, w, wl, TS_MAX_COLS);
    if (n > TS_MAX_COLS)
        return fail(p, RF_EPARSE, "%s:%zu: more than %d columns named", p->src, p->hdr_line,
                    TS_MAX_COLS);
    if (n == 0 || !word_is(w[0], wl[0], "t"))
        return fail(p, RF_EPARSE, "%s:%zu: column 't': missing (%s)", p->src, p->hdr_line, hint);
    if (n < 2 || !word_is(w[1], wl[1], "zr"))
        return fail(p, RF_EPARSE, "%s:%zu: column 'zr': missing (%s)", p->src, p->hdr_line, hint);
    if (n < 3)
        return fail(p, RF_EPARSE, "%s:%zu: the header names no output (%s)", p->src,
                    p->hdr_line, hint);
    if (nsys > RF_TS_MAX_OUT) nsys = RF_TS_MAX_OUT;
    for (j = 0; j < nsys; j++) {
        rf_output o;
        rf_system_output(p->s, j, &o);
        memcpy(names[j], o.name, RF_NAME_MAX);
        cand[j] = names[j];
    }
    cand[nsys] = "t";
    cand[nsys + 1] = "zr";
    p->colname[0] = "t";
    p->colname[1] = "zr";
    for (i = 2; i < n; i++) {
        for (j = 0; j < nsys && !word_is(w[i], wl[i], names[j]); j++) {}
        if (j == nsys) {
            const char *near = rf_text_nearest(w[i], wl[i], cand, nsys + 2);
            if (word_is(w[i], wl[i], "t") || word_is(w[i], wl[i], "zr"))
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': named twice", p->src,
                            p->hdr_line, rf_quote(w[i], wl[i], q));
            return fail(p, RF_EPARSE, "%s:%zu: column '%s': unknown output for this model%s%s%s",
                        p->src, p->hdr_line, rf_quote(w[i], wl[i], q),
                        near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
        }
        for (size_t k = 0; k < i - 2; k++)
            if (p->ts.out[k] == j)
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': named twice", p->src,
                            p->hdr_line, names[j]);
        p->ts.out[i - 2] = j;
        memcpy(p->outname[i - 2], names[j], RF_NAME_MAX);
        p->colname[i] = p->outname[i - 2];
    }
    p->ncols = n;
    p->ts.nout = n - 2;
    return 1;
}

static int grow(parser *p)
{
    size_t nc = p->cap ? 2 * p->cap : 4096, i;
    double *b;
    if (nc > RF_TS_MAX_SAMPLES) nc = RF_TS_MAX_SAMPLES;
    if (nc > SIZE_MAX / sizeof(double)) return fail(p, RF_ENOMEM, "%s: out of memory", p->src);
    if (!(b = realloc(p->ts.t, nc * sizeof *b))) goto oom;
    p->ts.t = b;
    if (!(b = realloc(p->ts.zr, nc * sizeof *b))) goto oom;
    p->ts.zr = b;
    for (i = 0; i < p->ts.nout; i++) {
        if (!(b = realloc(p->ts.y[i], nc * sizeof *b))) goto oom;
        p->ts.y[i] = b;
    }
    p->cap = nc;
    return 1;
oom:
    return fail(p, RF_ENOMEM, "%s: out of memory (%zu samples)", p->src, nc);
}

static int add_break(parser *p, size_t k, size_t line)
{
    if (p->ts.nbrk == p->capbrk) {
        size_t nc = p->capbrk ? 2 * p->capbrk : 64;
        size_t *a, *b;
        if (nc > SIZE_MAX / sizeof(size_t)) return fail(p, RF_ENOMEM, "%s: out of memory", p->src);
        a = realloc(p->ts.brk_sample, nc * sizeof *a);
        if (!a) return fail(p, RF_ENOMEM, "%s: out of memory", p->src);
        p->ts.brk_sample = a;
        b = realloc(p->ts.brk_line, nc * sizeof *b);
        if (!b) return fail(p, RF_ENOMEM, "%s: out of memory", p->src);
        p->ts.brk_line = b;
        p->capbrk = nc;
    }
    p->ts.brk_sample[p->ts.nbrk] = k;
    p->ts.brk_line[p->ts.nbrk] = line;
    p->ts.nbrk++;
    return 1;
}

/* One line (without its newline); 0 on error. */
static int feed(parser *p, const char *l, size_t len, size_t line)
{
    const char *end = l + len, *q, *hash;
    p->last_line = line;
    if (len > RF_TS_MAX_LINE)
        return fail(p, RF_EPARSE, "%s:%zu: line longer than %u bytes", p->src, line,
                    RF_TS_MAX_LINE);
    if (memchr(l, '\0', len))
        return fail(p, RF_EPARSE, "%s:%zu: NUL byte in line (binary file?)", p->src, line);
    for (q = l; q < end && rf_is_blank(*q); q++) {}
    if (q < end && *q == '#') {
        if (!p->started) {
            p->hdr_len = (size_t)(end - q - 1);
            memcpy(p->hdr, q + 1, p->hdr_len);
            p->hdr_line = line;
        }
        return 1;
    }
    hash = memchr(l, '#', len);
    {
        const char *w[TS_MAX_COLS + 1];
        size_t wl[TS_MAX_COLS + 1], n, i, k = p->ts.n;
        double v[TS_MAX_COLS];
        char why[160], q2[RF_QUOTE_MAX + 4];
        n = rf_words(l, hash ? hash : end, w, wl, TS_MAX_COLS);
        if (n == 0) return 1;
        if (!p->started) {
            if (!header(p)) return 0;
            p->started = 1;
        }
        if (n != p->ncols)
            return fail(p, RF_EPARSE, "%s:%zu: %s%zu columns, expected %zu (t zr %s ...)",
                        p->src, line, n > p->ncols ? "more than " : "",
                        n > p->ncols ? p->ncols : n, p->ncols, p->colname[2]);
        for (i = 0; i < n; i++) {
            if (not_finite_word(w[i], wl[i]))
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': '%s' in the middle of the series "
                            "(a gap in the record? cut the record there or fill the gap)",
                            p->src, line, p->colname[i], rf_quote(w[i], wl[i], q2));
            if (!rf_parse_decimal(w[i], wl[i], RF_TS_MAX_ABS, &v[i], why, sizeof why))
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': %s", p->src, line,
                            p->colname[i], why);
        }
        if (k > 0 && !(v[0] > p->ts.t[k - 1]))
            return fail(p, RF_EPARSE, "%s:%zu: column 't': time not strictly increasing (%.12g "
                        "after %.12g on line %zu)", p->src, line, v[0], p->ts.t[k - 1],
                        rf_timeseries_line(&p->ts, k - 1));
        if (k >= RF_TS_MAX_SAMPLES)
            return fail(p, RF_EPARSE, "%s:%zu: more than %u samples (the stated limit)", p->src,
                        line, RF_TS_MAX_SAMPLES);
        if (k == p->cap && !grow(p)) return 0;
        if ((k == 0 || line != rf_timeseries_line(&p->ts, k - 1) + 1) && !add_break(p, k, line))
            return 0;
        p->ts.t[k] = v[0];
        p->ts.zr[k] = v[1];
        for (i = 2; i < n; i++) p->ts.y[i - 2][k] = v[i];
        if (k > 0 && p->ndts < TS_MEDIAN_SAMPLE) p->dts[p->ndts++] = v[0] - p->ts.t[k - 1];
        p->ts.n = k + 1;
    }
    return 1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Checks after the last line; 0 on error. */
static int finish(parser *p)
{
    size_t k;
    double med, tol;
    if (!p->started || p->ts.n == 0)
        return fail(p, RF_EPARSE, "%s: no data rows", p->src);
    if (p->ts.n < RF_TS_MIN_SAMPLES)
        return fail(p, RF_EPARSE, "%s: %zu samples; at least %u are needed", p->src, p->ts.n,
                    RF_TS_MIN_SAMPLES);
    qsort(p->dts, p->ndts, sizeof p->dts[0], cmp_double);
    med = p->dts[p->ndts / 2];
    tol = RF_TS_DT_TOL * med;
    for (k = 1; k < p->ts.n; k++) {
        double dt = p->ts.t[k] - p->ts.t[k - 1];
        if (fabs(dt - med) > tol)
            return fail(p, RF_EPARSE, "%s:%zu: column 't': non-uniform sampling: step %.6g s "
                        "after t = %.12g, the median step is %.6g s (tolerance %g of it; a "
                        "dropped sample or spliced records?)", p->src,
                        rf_timeseries_line(&p->ts, k), dt, p->ts.t[k - 1], med, RF_TS_DT_TOL);
    }
    return 1;
}

static void parser_init(parser *p, const char *src, const rf_system *s, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    p->src = src;
    p->s = s;
    p->err = err;
    p->errlen = errlen;
    p->st = RF_OK;
    snprintf(p->ts.source, sizeof p->ts.source, "%s", src);
}

static rf_status parser_done(parser *p, int ok, rf_timeseries *ts)
{
    if (ok) ok = finish(p);
    if (!ok) {
        rf_timeseries_free(&p->ts);
        return p->st == RF_OK ? RF_EPARSE : p->st;
    }
    *ts = p->ts;
    return RF_OK;
}

rf_status rf_timeseries_parse(const char *text, size_t len, const char *source,
                              const rf_system *s, rf_timeseries *ts, char *err, size_t errlen)
{
    parser *p;
    const char *q, *end;
    size_t line = 0;
    int ok = 1;
    rf_status st;
    if (!ts) return RF_EINVAL;
    memset(ts, 0, sizeof *ts);
    if ((!text && len) || !source || !s) return RF_EINVAL;
    p = malloc(sizeof *p);
    if (!p) {
        rf_errorf(err, errlen, "%s: out of memory", source);
        return RF_ENOMEM;
    }
    parser_init(p, source, s, err, errlen);
    for (q = text, end = text + len; ok && q < end;) {
        const char *eol = memchr(q, '\n', (size_t)(end - q));
        if (!eol) eol = end;
        ok = feed(p, q, (size_t)(eol - q), ++line);
        q = eol + (eol < end);
    }
    st = parser_done(p, ok, ts);
    free(p);
    return st;
}

/* Buffered line reader: lines longer than RF_TS_MAX_LINE are reported as
 * such (their first RF_TS_MAX_LINE + 1 bytes are returned). */
typedef struct {
    FILE *f;
    char buf[1 << 16];
    size_t pos, len;
    char line[RF_TS_MAX_LINE + 2];
} line_reader;

/* 1: a line in r->line, *n bytes; 0: end of file; -1: read error. */
static int read_line(line_reader *r, size_t *n)
{
    size_t k = 0;
    int any = 0;
    for (;;) {
        if (r->pos == r->len) {
            r->len = fread(r->buf, 1, sizeof r->buf, r->f);
            r->pos = 0;
            if (r->len == 0) {
                if (ferror(r->f)) return -1;
                *n = k;
                return any;
            }
        }
        any = 1;
        {
            char *nl = memchr(r->buf + r->pos, '\n', r->len - r->pos);
            size_t take = (nl ? (size_t)(nl - r->buf) : r->len) - r->pos;
            size_t room = RF_TS_MAX_LINE + 1 - k;
            memcpy(r->line + k, r->buf + r->pos, take < room ? take : room);
            k += take < room ? take : room;
            r->pos += take;
            if (nl) {
                r->pos++;
                *n = k;
                return 1;
            }
        }
    }
}

static rf_status open_reader(const char *path, line_reader **out, char *err, size_t errlen)
{
    line_reader *r;
    errno = 0;
    r = malloc(sizeof *r);
    if (!r) {
        rf_errorf(err, errlen, "%s: out of memory", path);
        return RF_ENOMEM;
    }
    r->f = fopen(path, "rb");
    if (!r->f) {
        rf_errorf(err, errlen, "%s: cannot open: %s", path, strerror(errno ? errno : ENOENT));
        free(r);
        return RF_EIO;
    }
    r->pos = r->len = 0;
    *out = r;
    return RF_OK;
}

rf_status rf_timeseries_load(const char *path, const rf_system *s, rf_timeseries *ts,
                             char *err, size_t errlen)
{
    line_reader *r;
    parser *p;
    size_t line = 0, n;
    int ok = 1, got;
    rf_status st;
    if (!ts) return RF_EINVAL;
    memset(ts, 0, sizeof *ts);
    if (!path || !s) return RF_EINVAL;
    if ((st = open_reader(path, &r, err, errlen)) != RF_OK) return st;
    p = malloc(sizeof *p);
    if (!p) {
        fclose(r->f);
        free(r);
        rf_errorf(err, errlen, "%s: out of memory", path);
        return RF_ENOMEM;
    }
    parser_init(p, path, s, err, errlen);
    while (ok && (got = read_line(r, &n)) != 0) {
        if (got < 0) {
            ok = fail(p, RF_EIO, "%s: cannot read: %s", path, strerror(errno ? errno : EIO));
            break;
        }
        ok = feed(p, r->line, n, ++line);
    }
    fclose(r->f);
    free(r);
    st = parser_done(p, ok, ts);
    free(p);
    return st;
}

/* Sniffing: is the last comment before the first data line "t zr ..."? */
static int header_is_ts(const char *h, size_t n)
{
    const char *w[3];
    size_t wl[3], k = rf_words(h, h + n, w, wl, 2);
    return k >= 2 && word_is(w[0], wl[0], "t") && word_is(w[1], wl[1], "zr");
}

/* State of a sniff: -1 undecided, 0/1 decided. */
static int sniff_line(const char *l, size_t n, const char **hdr, size_t *hlen)
{
    const char *q = l, *end = l + n;
    while (q < end && rf_is_blank(*q)) q++;
    if (q == end) return -1;
    if (*q == '#') {
        *hdr = q + 1;
        *hlen = (size_t)(end - q - 1);
        return -1;
    }
    return *hdr ? header_is_ts(*hdr, *hlen) : 0;
}

int rf_timeseries_sniff(const char *text, size_t len)
{
    const char *q, *end, *hdr = NULL;
    size_t hlen = 0;
    if (!text) return 0;
    q = text;
    end = text + len;
    while (q < end) {
        const char *eol = memchr(q, '\n', (size_t)(end - q));
        int r;
        if (!eol) eol = end;
        r = sniff_line(q, (size_t)(eol - q), &hdr, &hlen);
        if (r >= 0) return r;
        q = eol + (eol < end);
    }
    return 0;
}

rf_status rf_timeseries_sniff_file(const char *path, int *yes, char *err, size_t errlen)
{
    line_reader *r;
    char hdr[RF_TS_MAX_LINE + 2];
    size_t n, hlen = 0;
    int res = 0, have = 0;
    rf_status st;
    if (!path || !yes) return RF_EINVAL;
    *yes = 0;
    if ((st = open_reader(path, &r, err, errlen)) != RF_OK) return st;
    while (read_line(r, &n) > 0) {
        const char *h = have ? hdr : NULL;
        int d = sniff_line(r->line, n, &h, &hlen);
        if (d >= 0) { res = d; break; }
        if (h && h != hdr) {   /* a new comment line: keep a copy */
            memcpy(hdr, h, hlen);
            have = 1;
        }
    }
    fclose(r->f);
    free(r);
    *yes = res;
    return RF_OK;
}

/* ---- extraction: small dense least squares -------------------------------- */

/* Solve the symmetric positive definite n-by-n system G x = b in place
 * (Cholesky, G row-major); 0 if G is not positive definite. */
static int chol_solve(double *g, double *b, size_t n)
{
    size_t i, j, k;
    for (j = 0; j < n; j++) {
        double d = g[j * n + j];
        for (k = 0; k < j; k++) d -= g[j * n + k] * g[j * n + k];
        if (!(d > 0)) return 0;
        d = sqrt(d);
        g[j * n + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = g[i * n + j];
            for (k = 0; k < j; k++) s -= g[i * n + k] * g[j * n + k];
            g[i * n + j] = s / d;
        }
    }
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++) s -= g[i * n + k] * b[k];
        b[i] = s / g[i * n + i];
    }
    for (i = n; i-- > 0;) {
        double s = b[i];
        for (k = i + 1; k < n; k++) s -= g[k * n + i] * b[k];
        b[i] = s / g[i * n + i];
    }
    return 1;
}

/* The road's phase model over a window: φ(t) = 2π (f τ + r/2 τ²), τ = t − tc. */
typedef struct {
    double tc, f_hz, rate_hz_s;
} phase_model;

static void basis(const phase_model *pm, double t, double *phi)
{
    double tau = t - pm->tc, ph = RF_TWO_PI * tau * (pm->f_hz + 0.5 * pm->rate_hz_s * tau);
    double s1 = sin(ph), c1 = cos(ph), s = s1, c = c1;
    int m;
    phi[0] = 1;
    for (m = 1; m <= RF_TS_HARMONICS; m++) {
        double sn, cn;
        phi[2 * m - 1] = s;
        phi[2 * m] = c;
        sn = s * c1 + c * s1;
        cn = c * c1 - s * s1;
        s = sn;
        c = cn;
    }
}

/* Result of fitting one column. */
typedef struct {
    double coef[TS_NBASIS];
    double resid_ms;     /* mean square residual (per degree of freedom) */
} fit_result;

/* Least squares of columns cols[0..nc) over samples [k0, k1) on the basis. */
static int fit_columns(const double *t, const double *const *cols, size_t nc, size_t k0,
                       size_t k1, const phase_model *pm, fit_result *res)
{
    double g[TS_NBASIS * TS_NBASIS] = {0}, phi[TS_NBASIS];
    double b[TS_MAX_COLS][TS_NBASIS], yy[TS_MAX_COLS];
    size_t k, i, j, c, n = k1 - k0;
    if (n <= TS_NBASIS) return 0;
    memset(b, 0, sizeof b);
    memset(yy, 0, sizeof yy);
    for (k = k0; k < k1; k++) {
        basis(pm, t[k], phi);
        for (i = 0; i < TS_NBASIS; i++)
            for (j = 0; j <= i; j++) g[i * TS_NBASIS + j] += phi[i] * phi[j];
        for (c = 0; c < nc; c++) {
            double y = cols[c][k];
            for (i = 0; i < TS_NBASIS; i++) b[c][i] += phi[i] * y;
            yy[c] += y * y;
        }
    }
    for (i = 0; i < TS_NBASIS; i++)
        for (j = i + 1; j < TS_NBASIS; j++) g[i * TS_NBASIS + j] = g[j * TS_NBASIS + i];
    for (c = 0; c < nc; c++) {
        double gc[TS_NBASIS * TS_NBASIS], x[TS_NBASIS], ss = yy[c];
        memcpy(gc, g, sizeof gc);
        memcpy(x, b[c], sizeof x);
        if (!chol_solve(gc, x, TS_NBASIS)) return 0;
        for (i = 0; i < TS_NBASIS; i++) ss -= x[i] * b[c][i];
        memcpy(res[c].coef, x, sizeof x);
        res[c].resid_ms = fmax(ss, 0) / (double)(n - TS_NBASIS);
    }
    return 1;
}

/* Gauss–Newton on zr ≈ c + a sin ωτ + b cos ωτ over [k0, k1): refines pm->f_hz. */
static void refine_frequency(const double *t, const double *zr, size_t k0, size_t k1,
                             phase_model *pm)
{
    int it;
    double a = 0, bb = 0;
    for (it = 0; it < TS_GN_ITER; it++) {
        double g[16] = {0}, r[4] = {0}, w = RF_TWO_PI * pm->f_hz, dw;
        size_t k, i, j;
        int lin = it == 0;   /* first pass: a, b from the linear fit only */
        for (k = k0; k < k1; k++) {
            double tau = t[k] - pm->tc, s = sin(w * tau), c = cos(w * tau);
            double phi[4] = {1, s, c, lin ? 0 : tau * (a * c - bb * s)};
            for (i = 0; i < 4; i++) {
                r[i] += phi[i] * zr[k];
                for (j = 0; j < 4; j++) g[i * 4 + j] += phi[i] * phi[j];
            }
        }
        if (lin) g[15] = 1;   /* δω = 0 */
        if (!chol_solve(g, r, 4)) return;
        a = r[1];
        bb = r[2];
        if (lin) continue;
        dw = r[3];
        if (fabs(dw) > 0.05 * w) return;   /* not converging: keep the crossing estimate */
        pm->f_hz = (w + dw) / RF_TWO_PI;
        if (fabs(dw) < TS_GN_TOL * w) return;
    }
}

/* ---- extraction: cycles -------------------------------------------------- */

/* Robust noise scale of x[k] from second differences, over [k0, k1). */
static double noise_sigma(const double *x, size_t k0, size_t k1, double *scratch)
{
    size_t n = k1 - k0, m = 0, step, k;
    if (n < 3) return 0;
    step = (n - 2 + TS_NOISE_SAMPLE - 1) / TS_NOISE_SAMPLE;
    if (step == 0) step = 1;
    for (k = k0 + 1; k + 1 < k1 && m < TS_NOISE_SAMPLE; k += step)
        scratch[m++] = fabs(x[k + 1] - 2 * x[k] + x[k - 1]);
    qsort(scratch, m, sizeof *scratch, cmp_double);
    return TS_MAD_TO_SIGMA * scratch[m / 2] / sqrt(6.0);
}

typedef struct {
    double t;      /* crossing time */
    size_t k;      /* first sample at or after it */
} crossing;

/* Upward crossings of zr − offset with hysteresis θ: armed once at or below
 * −θ, counted on reaching +θ; the time is the linear interpolation across
 * the last sign change in between (exact at a step of the road's slope,
 * where a line through the two threshold samples is not). */
static size_t find_crossings(const double *t, const double *zr, size_t n, double offset,
                             double theta, crossing *c)
{
    size_t k, nc = 0, neg = 0;
    int armed = 0;
    double y0 = zr[0] - offset, y1 = zr[1] - offset;
    /* a record that starts on a rising zero (as the rig's does) starts a cycle */
    if (fabs(y0) <= fmax(theta, TS_START_ZERO * fabs(y1 - y0)) && y1 > y0) {
        c[nc].t = t[0] - y0 * (t[1] - t[0]) / (y1 - y0);
        c[nc].k = 0;
        nc++;
        armed = 0;
    }
    for (k = nc ? 1 : 0; k < n; k++) {
        double y = zr[k] - offset;
        if (y < 0 || (y <= -theta)) neg = k;   /* last sample below zero */
        if (y <= -theta) {
            armed = 1;
        } else if (armed && y >= theta) {
            double ya = zr[neg] - offset, yb = zr[neg + 1] - offset;
            c[nc].t = t[neg] + (t[neg + 1] - t[neg]) * (-ya) / (yb - ya);
            c[nc].k = neg + 1;
            nc++;
            armed = 0;
        }
    }
    /* and one that ends just before a rising zero ends one */
    {
        double ya = zr[n - 2] - offset, yb = zr[n - 1] - offset, dt = t[n - 1] - t[n - 2];
        if (armed && yb < 0 && yb > ya && -yb <= (yb - ya) * (1 + TS_CYCLE_SLACK)) {
            c[nc].t = t[n - 1] + dt * (-yb) / (yb - ya);
            c[nc].k = n;
            nc++;
        }
    }
    return nc;
}

/* Robust scatter of x[1..n) − x[0..n−1) second differences (per element). */
static double scatter2(const double *x, size_t n, double *scratch)
{
    size_t i, m = 0;
    if (n < 4) return 0;
    for (i = 1; i + 1 < n; i++) scratch[m++] = fabs(x[i + 1] - 2 * x[i] + x[i - 1]);
    qsort(scratch, m, sizeof *scratch, cmp_double);
    return TS_MAD_TO_SIGMA * scratch[m / 2] / sqrt(6.0);
}

/* One analysis window (stepped segment or sweep window). */
typedef struct {
    size_t k0, k1;          /* samples used */
    size_t kseg;            /* first sample of the segment (for line numbers) */
    double t0, t1;          /* segment time range, for messages */
    double f_hz, rate, amp; /* road */
    double tc;
    size_t first_row;
} window;

typedef struct {
    char *w;
    size_t len, cap;
} warn_buf;

static void warnf(warn_buf *wb, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warnf(warn_buf *wb, const char *fmt, ...)
{
    va_list ap;
    int r;
    if (!wb->w || wb->cap == 0 || wb->len + 1 >= wb->cap) return;
    va_start(ap, fmt);
    r = vsnprintf(wb->w + wb->len, wb->cap - wb->len, fmt, ap);
    va_end(ap);
    if (r < 0) return;
    if ((size_t)r + 2 > wb->cap - wb->len) {   /* cut: end with "...\n" */
        if (wb->cap >= 5) memcpy(wb->w + wb->cap - 5, "...\n", 5);
        wb->len = wb->cap - 1;
        return;
    }
    wb->len += (size_t)r;
    wb->w[wb->len++] = '\n';
    wb->w[wb->len] = '\0';
}

static size_t lower_bound(const double *t, size_t n, double x)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (t[mid] < x) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static double wrap_deg(double d)
{
    d = fmod(d, 360.0);
    if (d > 180) d -= 360;
    if (d <= -180) d += 360;
    return d;
}

/* Lowest sweep-rate limit over the modes: min 4π ζ² fn² (Hz/s). */
static double sweep_limit(const rf_system *s, double *fn, double *zeta)
{
    rf_mode modes[RF_MAX_MODE];
    size_t nm = 0, i;
    double best = INFINITY;
    *fn = NAN;
    *zeta = NAN;
    if (rf_modal_analyze(s, 0, modes, &nm) != RF_OK) return INFINITY;
    for (i = 0; i < nm; i++) {
        double z = fmin(fmax(modes[i].zeta, 0), 1), lim;
        if (!(modes[i].fn_hz > 0)) continue;
        lim = 4 * RF_PI * z * z * modes[i].fn_hz * modes[i].fn_hz;
        if (lim < best) {
            best = lim;
            *fn = modes[i].fn_hz;
            *zeta = z;
        }
    }
    return best;
}

typedef struct {
    const rf_timeseries *ts;
    const rf_system *s;
    const rf_timeseries_options *o;
    char *err;
    size_t errlen;
    warn_buf wb;
    rf_meas_row *rows;
    size_t nrows;
    window *win;
    size_t nwin;
} extractor;

#define TS_WHERE "%s: t = %.6g-%.6g s (line %zu): "
#define TS_WHERE_ARGS(x, wdw) (x)->ts->source, (wdw)->t0, (wdw)->t1, \
    rf_timeseries_line((x)->ts, (wdw)->kseg)

/* Fit the window and append its rows; RF_EPARSE on a noisy road. */
static rf_status analyse(extractor *x, window *wd)
{
    const rf_timeseries *ts = x->ts;
    const double *cols[TS_MAX_COLS];
    fit_result fr[TS_MAX_COLS];
    phase_model pm;
    size_t c, n = wd->k1 - wd->k0;
    double ar, thr, harm = 0, noise;
    int m;
    pm.tc = wd->tc;
    pm.f_hz = wd->f_hz;
    pm.rate_hz_s = wd->rate;
    cols[0] = ts->zr;
    for (c = 0; c < ts->nout; c++) cols[c + 1] = ts->y[c];
    if (!fit_columns(ts->t, cols, ts->nout + 1, wd->k0, wd->k1, &pm, fr)) {
        rf_errorf(x->err, x->errlen, TS_WHERE "too short: %zu samples in the window, the fit "
                  "needs more than %d", TS_WHERE_ARGS(x, wd), n, TS_NBASIS);
        return RF_EPARSE;
    }
    ar = hypot(fr[0].coef[1], fr[0].coef[2]);
    thr = atan2(fr[0].coef[2], fr[0].coef[1]);
    for (m = 2; m <= RF_TS_HARMONICS; m++)
        harm += 0.5 * (fr[0].coef[2 * m - 1] * fr[0].coef[2 * m - 1] +
                       fr[0].coef[2 * m] * fr[0].coef[2 * m]);
    noise = ar > 0 ? sqrt(fr[0].resid_ms + harm) / (ar / sqrt(2.0)) : INFINITY;
    if (!(noise <= x->o->max_road_noise)) {
        rf_errorf(x->err, x->errlen, TS_WHERE "too noisy: the road zr at %.6g Hz is not a clean "
                  "sine (residual RMS %.3g of the fundamental's RMS, at most %g accepted)",
                  TS_WHERE_ARGS(x, wd), wd->f_hz, noise, x->o->max_road_noise);
        return RF_EPARSE;
    }
    wd->amp = ar;
    wd->first_row = x->nrows;
    for (c = 0; c < ts->nout; c++) {
        const double *q = fr[c + 1].coef;
        double amp = hypot(q[1], q[2]), se = amp > 0 ? sqrt(2 * fr[c + 1].resid_ms / (double)n) / amp
                                                     : INFINITY;
        rf_meas_row *r;
        if (!(se <= x->o->max_amp_uncert)) {
            rf_output o;
            if (rf_system_output(x->s, ts->out[c], &o) != RF_OK) snprintf(o.name, sizeof o.name, "?");
            if (amp > 0)
                warnf(&x->wb, TS_WHERE "column '%s': row dropped at %.6g Hz: too noisy (relative "
                      "standard error of its amplitude %.3g, at most %g accepted)",
                      TS_WHERE_ARGS(x, wd), o.name, wd->f_hz, se, x->o->max_amp_uncert);
            else
                warnf(&x->wb, TS_WHERE "column '%s': row dropped at %.6g Hz: no fundamental "
                      "(the signal does not move at the road's frequency)",
                      TS_WHERE_ARGS(x, wd), o.name, wd->f_hz);
            continue;
        }
        r = &x->rows[x->nrows++];
        r->f_hz = wd->f_hz;
        r->road_amp_m = ar;
        r->output = ts->out[c];
        r->amp = amp;
        r->phase_deg = wrap_deg((atan2(q[2], q[1]) - thr) * (180.0 / RF_PI));
        r->mean = q[0];
        r->h2_amp = hypot(q[3], q[4]);
        r->h3_amp = hypot(q[5], q[6]);
        r->line = rf_timeseries_line(ts, wd->kseg);
    }
    return RF_OK;
}

/* Segments of a stepped-sine record from the cycles; fills x->win. */
static rf_status stepped(extractor *x, const crossing *cr, size_t ncr, const double *lf,
                         const double *la, double sig_f, double sig_a, double dt)
{
    const rf_timeseries *ts = x->ts;
    const rf_timeseries_options *o = x->o;
    size_t ncyc = ncr - 1, i = 0;
    while (i < ncyc) {
        size_t j = i + 1;
        double sf = lf[i], sa = la[i];
        while (j < ncyc) {
            double mf = sf / (double)(j - i), ma = sa / (double)(j - i);
            double tolf = fmax(RF_TS_STEP_FREQ_TOL, 4 * sig_f) + dt * exp(lf[j]);
            double tola = fmax(RF_TS_STEP_AMP_TOL, 4 * sig_a);
            if (fabs(lf[j] - mf) > tolf || fabs(la[j] - ma) > tola) break;
            sf += lf[j];
            sa += la[j];
            j++;
        }
        {
            window wd;
            size_t nc = j - i;
            double ts0 = cr[i].t, te = cr[j].t, f0, ncycles, settle, use;
            /* frequency from the crossings: least-squares slope of index vs time */
            {
                double st = 0, sk = 0, stt = 0, stk = 0, nn = (double)(nc + 1);
                size_t q;
                for (q = i; q <= j; q++) {
                    double tt = cr[q].t - ts0, kk = (double)(q - i);
                    st += tt;
                    sk += kk;
                    stt += tt * tt;
                    stk += tt * kk;
                }
                f0 = (nn * stk - st * sk) / (nn * stt - st * st);
            }
            memset(&wd, 0, sizeof wd);
            wd.t0 = i == 0 ? ts->t[0] : ts0;   /* the record's start belongs to the first */
            wd.t1 = te;
            wd.kseg = i == 0 ? 0 : cr[i].k;
            if (nc < RF_TS_MIN_RUN) {
                warnf(&x->wb, TS_WHERE "skipped: %zu cycle%s at %.6g Hz between steps (a "
                      "transition)", TS_WHERE_ARGS(x, &wd), nc, nc == 1 ? "" : "s", f0);
                i = j;
                continue;
            }
            ncycles = (te - ts0) * f0;
            settle = fmax(o->settle_frac * ncycles, o->settle_cycles);
            use = floor(ncycles - settle + TS_CYCLE_SLACK);
            if (use < o->min_cycles) {
                rf_errorf(x->err, x->errlen, TS_WHERE "too short: %.4g cycles at %.6g Hz leave "
                          "%.0f whole cycles after the settle part (%.3g cycles); at least "
                          "%g are needed", TS_WHERE_ARGS(x, &wd), ncycles, f0, fmax(use, 0),
                          settle, o->min_cycles);
                return RF_EPARSE;
            }
            wd.f_hz = f0;
            /* stop TS_EDGE_SAMPLES short of the next segment: its first sample can
             * sit before the crossing (of the mean) that ends this one */
            wd.k1 = lower_bound(ts->t, ts->n, te - TS_EDGE_SAMPLES * dt);
            wd.k0 = lower_bound(ts->t, ts->n, te - use / f0);
            wd.tc = 0.5 * (ts->t[wd.k0] + ts->t[wd.k1 - 1]);
            {
                phase_model pm = {wd.tc, f0, 0};
                refine_frequency(ts->t, ts->zr, wd.k0, wd.k1, &pm);
                if (fabs(pm.f_hz / f0 - 1) < 0.01) {
                    wd.f_hz = pm.f_hz;
                    wd.k0 = lower_bound(ts->t, ts->n, te - use / wd.f_hz);
                    wd.tc = 0.5 * (ts->t[wd.k0] + ts->t[wd.k1 - 1]);
                }
            }
            x->win[x->nwin++] = wd;
        }
        i = j;
    }
    return RF_OK;
}

/* Windows of a sine sweep; fills x->win. */
static rf_status sweep(extractor *x, const rf_system *s, const crossing *cr, size_t ncr)
{
    const rf_timeseries *ts = x->ts;
    const rf_timeseries_options *o = x->o;
    size_t W = (size_t)o->sweep_window_cycles, i, ncyc = ncr - 1;
    size_t skip = (size_t)ceil(o->settle_cycles);
    double fn, zeta, lim = o->sweep_rate_frac * sweep_limit(s, &fn, &zeta);
    if (ncyc < skip + W) {
        window wd;
        memset(&wd, 0, sizeof wd);
        wd.t0 = ts->t[0];
        wd.t1 = ts->t[ts->n - 1];
        rf_errorf(x->err, x->errlen, TS_WHERE "too short for a sweep: %zu whole cycles; the "
                  "settle part (%zu) and one window (%zu cycles) are needed",
                  TS_WHERE_ARGS(x, &wd), ncyc, skip, W);
        return RF_EPARSE;
    }
    for (i = skip; i + W <= ncyc; i += W) {
        window wd;
        double g[9] = {0}, r[3] = {0}, tc = 0.5 * (cr[i].t + cr[i + W].t);
        size_t q, a, b;
        for (q = i; q <= i + W; q++) {
            double tau = cr[q].t - tc, ph[3] = {1, tau, tau * tau}, kk = (double)(q - i);
            for (a = 0; a < 3; a++) {
                r[a] += ph[a] * kk;
                for (b = 0; b < 3; b++) g[a * 3 + b] += ph[a] * ph[b];
            }
        }
        memset(&wd, 0, sizeof wd);
        wd.t0 = cr[i].t;
        wd.t1 = cr[i + W].t;
        wd.kseg = cr[i].k;
        if (!chol_solve(g, r, 3) || !(r[1] > 0)) {
            rf_errorf(x->err, x->errlen, TS_WHERE "the road's crossings do not give a frequency",
                      TS_WHERE_ARGS(x, &wd));
            return RF_EPARSE;
        }
        wd.f_hz = r[1];
        wd.rate = 2 * r[2];
        if (fabs(wd.rate) > lim) {
            rf_errorf(x->err, x->errlen, TS_WHERE "sweep too fast: df/dt = %.4g Hz/s at %.4g Hz; "
                      "the quasi-steady estimate needs |df/dt| <= %.4g Hz/s (%g of 4 pi zeta^2 "
                      "fn^2 of the mode at %.4g Hz, zeta %.3g)", TS_WHERE_ARGS(x, &wd), wd.rate,
                      wd.f_hz, lim, o->sweep_rate_frac, fn, zeta);
            return RF_EPARSE;
        }
        wd.tc = tc;
        wd.k0 = cr[i].k;
        wd.k1 = cr[i + W].k;
        x->win[x->nwin++] = wd;
    }
    return RF_OK;
}

/* Stepped sine or sweep: in a sweep nearly every cycle's frequency differs
 * from the previous cycle's beyond its noise, in one direction; a stepped
 * record has plateaus, where the differences are noise. (A sweep too slow
 * to show above the noise from cycle to cycle is analysed as steps; its
 * runs then stay within the step tolerance.) */
static rf_ts_mode classify(const double *lf, size_t ncyc, double sig_f)
{
    size_t i, sig = 0, up = 0;
    double thr = fmax(4 * sqrt(2.0) * sig_f, TS_SWEEP_MIN_STEP);
    if (ncyc < 4) return RF_TS_STEPPED;
    for (i = 0; i + 1 < ncyc; i++) {
        double d = lf[i + 1] - lf[i];
        if (fabs(d) > thr) {
            sig++;
            up += d > 0;
        }
    }
    if ((double)sig < TS_SWEEP_FRACTION * (double)(ncyc - 1)) return RF_TS_STEPPED;
    if ((double)up < TS_SWEEP_FRACTION * (double)sig &&
        (double)(sig - up) < TS_SWEEP_FRACTION * (double)sig)
        return RF_TS_STEPPED;
    return RF_TS_SWEEP;
}

/* Merge values within a relative tolerance into their mean (levels). */
typedef struct {
    double v;
    size_t i;
} vi;

static int cmp_vi(const void *a, const void *b)
{
    const vi *p = a, *q = b;
    return p->v < q->v ? -1 : p->v > q->v;
}

static void merge_levels(vi *v, size_t n, double tol, double *out)
{
    size_t i = 0, j, k;
    qsort(v, n, sizeof *v, cmp_vi);
    while (i < n) {
        double sum = v[i].v;
        for (j = i + 1; j < n && v[j].v <= (sum / (double)(j - i)) * (1 + tol); j++) sum += v[j].v;
        for (k = i; k < j; k++) out[v[k].i] = sum / (double)(j - i);
        i = j;
    }
}

/* A window's test point, for finding repeats by sorting. */
typedef struct {
    double f, a;
    size_t i;
} point;

static int cmp_point(const void *pa, const void *pb)
{
    const point *p = pa, *q = pb;
    if (p->f != q->f) return p->f < q->f ? -1 : 1;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return p->i < q->i ? -1 : (p->i > q->i);
}

rf_status rf_timeseries_extract(const rf_timeseries *ts, const rf_system *s,
                                const rf_timeseries_options *opt, rf_measured *out,
                                char *err, size_t errlen, char *warn, size_t warnlen)
{
    rf_timeseries_options o = opt ? *opt : rf_timeseries_options_default();
    extractor x;
    crossing *cr = NULL;
    double *scratch = NULL, *lf = NULL, *la = NULL, *lev = NULL, *fq = NULL;
    vi *vv = NULL;
    size_t ncr, i, nscr, maxw;
    double mean = 0, sig, theta, dt, sig_f, sig_a;
    rf_status st = RF_ENOMEM;
    rf_ts_mode mode;

    if (!out) return RF_EINVAL;
    memset(out, 0, sizeof *out);
    if (warn && warnlen) warn[0] = '\0';
    if (!ts || !s || ts->n < RF_TS_MIN_SAMPLES || ts->nout == 0 || !ts->t || !ts->zr)
        return RF_EINVAL;
    if (!(o.settle_frac >= 0 && o.settle_frac < 1 && o.settle_cycles >= 0 &&
          o.min_cycles >= 1 && o.max_road_noise > 0 && o.max_amp_uncert > 0 &&
          o.sweep_window_cycles >= 2 && o.sweep_window_cycles <= 1e6 &&
          o.sweep_rate_frac > 0 && o.level_tol >= 0 && o.level_tol < 0.5 &&
          o.freq_tol >= 0 && o.freq_tol < 0.5 && o.settle_cycles <= 1e9 &&
          (o.mode == RF_TS_AUTO || o.mode == RF_TS_STEPPED || o.mode == RF_TS_SWEEP))) {
        rf_errorf(err, errlen, "%s: invalid extraction options", ts->source);
        return RF_EINVAL;
    }
    memset(&x, 0, sizeof x);
    x.ts = ts;
    x.s = s;
    x.o = &o;
    x.err = err;
    x.errlen = errlen;
    x.wb.w = warn;
    x.wb.cap = warnlen;
    nscr = ts->n < TS_NOISE_SAMPLE ? ts->n : TS_NOISE_SAMPLE;
    scratch = malloc(nscr * sizeof *scratch);
    cr = malloc((ts->n / 2 + 3) * sizeof *cr);
    if (!scratch || !cr) goto oom;

    for (i = 0; i < ts->n; i++) mean += ts->zr[i];
    mean /= (double)ts->n;
    sig = noise_sigma(ts->zr, 0, ts->n, scratch);
    theta = RF_TS_HYST_SIGMA * sig;
    {   /* at most TS_HYST_MAX_FRAC of the median |zr − mean| (coarse sampling) */
        size_t m = 0, step = (ts->n + nscr - 1) / nscr;
        for (i = 0; i < ts->n && m < nscr; i += step) scratch[m++] = fabs(ts->zr[i] - mean);
        qsort(scratch, m, sizeof *scratch, cmp_double);
        theta = fmin(theta, TS_HYST_MAX_FRAC * scratch[m / 2]);
    }
    dt = (ts->t[ts->n - 1] - ts->t[0]) / (double)(ts->n - 1);
    ncr = find_crossings(ts->t, ts->zr, ts->n, mean, theta, cr);
    if (ncr < 3) {
        rf_errorf(err, errlen, "%s: t = %.6g-%.6g s: too short: the road zr completes %zu "
                  "cycle%s (upward crossings of its mean %.6g m with hysteresis %.3g m)",
                  ts->source, ts->t[0], ts->t[ts->n - 1], ncr ? ncr - 1 : 0,
                  ncr == 2 ? "" : "s", mean, theta);
        st = RF_EPARSE;
        goto done;
    }
    /* per-cycle log frequency and log amplitude */
    lf = malloc(2 * (ncr - 1) * sizeof *lf);
    if (!lf) goto oom;
    la = lf + (ncr - 1);
    for (i = 0; i + 1 < ncr; i++) {
        size_t k, k0 = cr[i].k, k1 = cr[i + 1].k;
        double ss = 0;
        for (k = k0; k < k1; k++) ss += (ts->zr[k] - mean) * (ts->zr[k] - mean);
        lf[i] = -log(cr[i + 1].t - cr[i].t);
        la[i] = k1 > k0 ? 0.5 * log(2 * ss / (double)(k1 - k0) + 1e-300) : -690;
    }
    {
        double *sc2 = malloc((ncr + 1) * sizeof *sc2);
        if (!sc2) goto oom;
        sig_f = scatter2(lf, ncr - 1, sc2);
        sig_a = scatter2(la, ncr - 1, sc2);
        free(sc2);
    }
    maxw = ncr;
    x.win = malloc(maxw * sizeof *x.win);
    if (!x.win) goto oom;
    mode = o.mode;
    if (mode == RF_TS_AUTO) mode = classify(lf, ncr - 1, sig_f);
    x.nwin = 0;
    st = mode == RF_TS_STEPPED ? stepped(&x, cr, ncr, lf, la, sig_f, sig_a, dt)
                               : sweep(&x, s, cr, ncr);
    if (st != RF_OK) goto done;
    if (x.nwin == 0) {
        rf_errorf(err, errlen, "%s: no usable segment (every run of cycles is a transition)",
                  ts->source);
        st = RF_EPARSE;
        goto done;
    }
    if (x.nwin > SIZE_MAX / sizeof(rf_meas_row) / ts->nout) goto oom;
    x.rows = malloc(x.nwin * ts->nout * sizeof *x.rows);
    if (!x.rows) goto oom;
    for (i = 0; i < x.nwin; i++)
        if ((st = analyse(&x, &x.win[i])) != RF_OK) goto done;
    if (x.nrows == 0) {
        rf_errorf(err, errlen, "%s: every output is too noisy in every segment", ts->source);
        st = RF_EPARSE;
        goto done;
    }
    /* amplitude levels and shared frequencies */
    vv = malloc(x.nwin * sizeof *vv);
    lev = malloc(2 * x.nwin * sizeof *lev);
    if (!vv || !lev) goto oom;
    fq = lev + x.nwin;
    for (i = 0; i < x.nwin; i++) vv[i] = (vi){x.win[i].amp, i};
    merge_levels(vv, x.nwin, o.level_tol, lev);
    for (i = 0; i < x.nwin; i++) vv[i] = (vi){x.win[i].f_hz, i};
    merge_levels(vv, x.nwin, o.freq_tol, fq);
    for (i = 0; i < x.nwin; i++) {
        size_t r, rend = i + 1 < x.nwin ? x.win[i + 1].first_row : x.nrows;
        double sc = lev[i] / x.win[i].amp;
        for (r = x.win[i].first_row; r < rend; r++) {
            rf_meas_row *q = &x.rows[r];
            q->road_amp_m = lev[i];
            q->f_hz = fq[i];
            q->amp *= sc;
            q->mean *= sc;
            q->h2_amp *= sc;
            q->h3_amp *= sc;
        }
    }
    /* a repeated test point: sort the windows by (frequency, level) */
    {
        point *pt = malloc(x.nwin * sizeof *pt);
        if (!pt) goto oom;
        for (i = 0; i < x.nwin; i++) pt[i] = (point){fq[i], lev[i], i};
        qsort(pt, x.nwin, sizeof *pt, cmp_point);
        for (i = 1; i < x.nwin; i++)
            if (pt[i - 1].f == pt[i].f && pt[i - 1].a == pt[i].a) {
                const window *wa = &x.win[pt[i - 1].i], *wb = &x.win[pt[i].i];
                rf_errorf(err, errlen, "%s: t = %.6g s (line %zu) and t = %.6g s (line %zu): the "
                          "same test point twice (%.6g Hz, road amplitude %.6g m); cut one of "
                          "them", ts->source, wa->t0, rf_timeseries_line(ts, wa->kseg), wb->t0,
                          rf_timeseries_line(ts, wb->kseg), pt[i].f, pt[i].a);
                free(pt);
                st = RF_EPARSE;
                goto done;
            }
        free(pt);
    }
    out->n = x.nrows;
    out->rows = x.rows;
    out->has = (1u << RF_COL_COUNT) - 1;
    x.rows = NULL;
    st = RF_OK;
    goto done;
oom:
    rf_errorf(err, errlen, "%s: out of memory", ts->source);
    st = RF_ENOMEM;
done:
    free(scratch);
    free(cr);
    free(lf);
    free(x.win);
    free(x.rows);
    free(vv);
    free(lev);
    return st;
}
