/* ridefrf — rig time series: the reader (format and checks in
 * timeseries.h; the extraction of fundamentals is sines.c). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"
#include "internal.h"

#define TS_MAX_COLS (2 + RF_MAX_WHEEL + RF_TS_MAX_OUT)   /* t, roads, actuator, outputs */
/* Intervals sampled for the median dt: enough for a stable median, cheap
 * for 10^7. */
#define TS_MEDIAN_SAMPLE 4097u

void rf_timeseries_free(rf_timeseries *ts)
{
    size_t i;
    if (!ts) return;
    free(ts->t);
    for (i = 0; i < RF_MAX_WHEEL; i++) free(ts->road[i]);
    free(ts->act);
    for (i = 0; i < RF_TS_MAX_OUT; i++) free(ts->y[i]);
    free(ts->brk_sample);
    free(ts->brk_line);
    memset(ts, 0, sizeof *ts);
}

int rf_timeseries_road_still(const rf_timeseries *ts)
{
    size_t k, w;
    for (k = 1; k < ts->n; k++)
        for (w = 0; w < ts->nroad; w++)
            if (ts->road[w][k] != ts->road[w][0]) return 0;
    return 1;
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
    size_t act_col;                 /* column of `actuator` (0: none) */
    size_t road_of[TS_MAX_COLS];    /* 1 + wheel of a road column, 0 otherwise */
    char padname[RF_MAX_WHEEL][RF_NAME_MAX + 3];   /* zr_f, zr_fl, ... */
    int inputs_only;                /* outputs may be absent */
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

/* The road columns of a half or full car: one `zr_WHEEL` per wheel pad,
 * anywhere after `t`; 0 on error. */
static int pad_header(parser *p, const char *const *w, const size_t *wl, size_t n)
{
    const rf_system *s = p->s;
    const char *cand[RF_MAX_WHEEL];
    char list[RF_MAX_WHEEL * (RF_NAME_MAX + 4)], q[RF_QUOTE_MAX + 4];
    const char *kind = s->nw == 2 ? "half" : "full";
    size_t i, k, len = 0;
    list[0] = '\0';
    for (k = 0; k < s->nw; k++) {
        snprintf(p->padname[k], sizeof p->padname[k], "zr_%s", s->wheel[k]);
        cand[k] = p->padname[k];
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", k ? " " : "", cand[k]);
    }
    for (i = 1; i < n; i++) {
        if (word_is(w[i], wl[i], "zr"))
            return fail(p, RF_EPARSE, "%s:%zu: column 'zr': a %s car has one road column per "
                        "wheel pad: %s", p->src, p->hdr_line, kind, list);
        if (wl[i] < 3 || memcmp(w[i], "zr_", 3) != 0) continue;
        for (k = 0; k < s->nw && !word_is(w[i], wl[i], cand[k]); k++) {}
        if (k == s->nw) {
            const char *near = rf_text_nearest(w[i], wl[i], cand, s->nw);
            return fail(p, RF_EPARSE, "%s:%zu: column '%s': not a wheel pad of a %s car (pads: "
                        "%s)%s%s%s", p->src, p->hdr_line, rf_quote(w[i], wl[i], q), kind, list,
                        near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
        }
        {
            size_t j;
            for (j = 1; j < i; j++)
                if (p->road_of[j] == k + 1)
                    return fail(p, RF_EPARSE, "%s:%zu: column '%s': named twice", p->src,
                                p->hdr_line, cand[k]);
        }
        p->road_of[i] = k + 1;
        p->colname[i] = p->padname[k];
    }
    for (k = 0; k < s->nw; k++) {
        for (i = 1; i < n && p->road_of[i] != k + 1; i++) {}
        if (i == n)
            return fail(p, RF_EPARSE, "%s:%zu: column '%s': missing (a %s car has one road "
                        "column per wheel pad: %s)", p->src, p->hdr_line, cand[k], kind, list);
    }
    return 1;
}

/* Interpret the column header; 0 on error. */
static int header(parser *p)
{
    const char *w[TS_MAX_COLS + 1];
    size_t wl[TS_MAX_COLS + 1], n, i, j, nsys = rf_system_output_count(p->s);
    char q[RF_QUOTE_MAX + 4];
    const char *hint = p->s->nw > 1 ? "the last comment line before the data must name the "
                                      "columns: '# t zr_WHEEL... OUTPUT...'"
                                    : "the last comment line before the data must name the "
                                      "columns: '# t zr [actuator] OUTPUT...'";
    const char *cand[RF_TS_MAX_OUT + 3];
    size_t no = 0;
    char names[RF_TS_MAX_OUT][RF_NAME_MAX];
    if (p->hdr_line == 0)
        return fail(p, RF_EPARSE, "%s:%zu: no column header (%s)", p->src, p->last_line, hint);
    n = rf_words(p->hdr, p->hdr + p->hdr_len, w, wl, TS_MAX_COLS);
    if (n > TS_MAX_COLS)
        return fail(p, RF_EPARSE, "%s:%zu: more than %d columns named", p->src, p->hdr_line,
                    TS_MAX_COLS);
    if (n == 0 || !word_is(w[0], wl[0], "t"))
        return fail(p, RF_EPARSE, "%s:%zu: column 't': missing (%s)", p->src, p->hdr_line, hint);
    if (p->s->nw > 1) {
        if (!pad_header(p, w, wl, n)) return 0;
    } else if (n >= 2 && wl[1] > 3 && memcmp(w[1], "zr_", 3) == 0) {
        return fail(p, RF_EPARSE, "%s:%zu: column '%s': a wheel pad's road; a quarter car has "
                    "one road column, 'zr'", p->src, p->hdr_line, rf_quote(w[1], wl[1], q));
    } else if (n < 2 || !word_is(w[1], wl[1], "zr")) {
        return fail(p, RF_EPARSE, "%s:%zu: column 'zr': missing (%s)", p->src, p->hdr_line, hint);
    } else {
        p->road_of[1] = 1;
    }
    if (n < 2 + p->s->nw && !p->inputs_only)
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
    cand[nsys + 2] = "actuator";
    p->colname[0] = "t";
    if (p->s->nw == 1) p->colname[1] = "zr";
    for (i = 1; i < n; i++) {
        if (p->road_of[i]) continue;
        if (word_is(w[i], wl[i], "actuator")) {
            if (p->s->nw > 1)
                return fail(p, RF_EPARSE, "%s:%zu: column 'actuator': actuator forces are read "
                            "for quarter cars only for now", p->src, p->hdr_line);
            if (p->act_col)
                return fail(p, RF_EPARSE, "%s:%zu: column 'actuator': named twice", p->src,
                            p->hdr_line);
            p->act_col = i;
            p->colname[i] = "actuator";
            continue;
        }
        for (j = 0; j < nsys && !word_is(w[i], wl[i], names[j]); j++) {}
        if (j == nsys) {
            const char *near = rf_text_nearest(w[i], wl[i], cand, nsys + 3);
            if (word_is(w[i], wl[i], "t") || word_is(w[i], wl[i], "zr"))
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': named twice", p->src,
                            p->hdr_line, rf_quote(w[i], wl[i], q));
            return fail(p, RF_EPARSE, "%s:%zu: column '%s': unknown output for this model%s%s%s",
                        p->src, p->hdr_line, rf_quote(w[i], wl[i], q),
                        near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
        }
        for (size_t k = 0; k < no; k++)
            if (p->ts.out[k] == j)
                return fail(p, RF_EPARSE, "%s:%zu: column '%s': named twice", p->src,
                            p->hdr_line, names[j]);
        p->ts.out[no] = j;
        memcpy(p->outname[no], names[j], RF_NAME_MAX);
        p->colname[i] = p->outname[no];
        no++;
    }
    if (no == 0 && !p->inputs_only)
        return fail(p, RF_EPARSE, "%s:%zu: the header names no output, only the inputs (%s)",
                    p->src, p->hdr_line, hint);
    p->ncols = n;
    p->ts.nout = no;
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
    for (i = 0; i < p->s->nw; i++) {
        if (!(b = realloc(p->ts.road[i], nc * sizeof *b))) goto oom;
        p->ts.road[i] = b;
    }
    p->ts.zr = p->ts.road[0];
    p->ts.nroad = p->s->nw;
    if (p->act_col) {
        if (!(b = realloc(p->ts.act, nc * sizeof *b))) goto oom;
        p->ts.act = b;
    }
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
            return fail(p, RF_EPARSE, "%s:%zu: %s%zu columns, expected %zu (t %s ...)",
                        p->src, line, n > p->ncols ? "more than " : "",
                        n > p->ncols ? p->ncols : n, p->ncols, p->colname[1]);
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
        {
            size_t o = 0;
            for (i = 1; i < n; i++) {
                if (p->road_of[i]) p->ts.road[p->road_of[i] - 1][k] = v[i];
                else if (i == p->act_col) p->ts.act[k] = v[i];
                else p->ts.y[o++][k] = v[i];
            }
        }
        if (k > 0 && p->ndts < TS_MEDIAN_SAMPLE) p->dts[p->ndts++] = v[0] - p->ts.t[k - 1];
        p->ts.n = k + 1;
    }
    return 1;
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
    qsort(p->dts, p->ndts, sizeof p->dts[0], rf_cmp_double);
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

static rf_status load(const char *path, const rf_system *s, int inputs_only, rf_timeseries *ts,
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
    p->inputs_only = inputs_only;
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

/* Sniffing: does the last comment before the first data line name `t`
 * first and a road column (`zr`, `zr_WHEEL`)? */
static int header_is_ts(const char *h, size_t n)
{
    const char *w[TS_MAX_COLS + 1];
    size_t wl[TS_MAX_COLS + 1], k = rf_words(h, h + n, w, wl, TS_MAX_COLS), i;
    if (k < 2 || !word_is(w[0], wl[0], "t")) return 0;
    for (i = 1; i < k && i < TS_MAX_COLS; i++)
        if (word_is(w[i], wl[i], "zr") || (wl[i] > 3 && memcmp(w[i], "zr_", 3) == 0)) return 1;
    return 0;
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

rf_status rf_timeseries_load(const char *path, const rf_system *s, rf_timeseries *ts,
                             char *err, size_t errlen)
{
    return load(path, s, 0, ts, err, errlen);
}

rf_status rf_timeseries_load_inputs(const char *path, const rf_system *s, rf_timeseries *ts,
                                    char *err, size_t errlen)
{
    return load(path, s, 1, ts, err, errlen);
}
