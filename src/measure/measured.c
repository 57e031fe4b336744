/* ridefrf — MEASURED table reader (see measured.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/measured.h"
#include "ridefrf/rig.h"
#include "ridefrf/text.h"
#include "internal.h"

/* Largest magnitude accepted in a measured value. */
#define MEAS_MAX_ABS 1e30
#define MEAS_DEFAULT_COLS 5   /* f_hz road_amp_m output amp phase_deg */

static const char *const col_names[RF_COL_COUNT] = {
    "f_hz", "road_amp_m", "output", "amp", "phase_deg", "mean", "h2_amp", "h3_amp", "input"};

static const char *const pattern_names[RF_PAD_WHEEL] = {"heave", "pitch", "roll", "warp"};

static double sign_of(double x)
{
    return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
}

rf_status rf_pad_signs(const rf_system *s, int input, double sign[RF_MAX_WHEEL])
{
    size_t w;
    if (!s || !sign || input < 0 || input >= RF_PAD_WHEEL + (int)s->nw) return RF_EINVAL;
    for (w = 0; w < s->nw; w++) {
        double sx = sign_of(s->wheel_x[w]), sy = sign_of(s->wheel_y[w]);
        switch (input) {
        case RF_PAD_HEAVE: sign[w] = 1; break;
        case RF_PAD_PITCH: sign[w] = sx; break;
        case RF_PAD_ROLL: sign[w] = sy; break;
        case RF_PAD_WARP: sign[w] = sx * sy; break;
        default: sign[w] = (int)w == input - RF_PAD_WHEEL; break;
        }
        /* a pattern the geometry cannot make: pitch without axles, roll or
         * warp without sides */
        if (input < RF_PAD_WHEEL && sign[w] == 0) return RF_EINVAL;
    }
    return RF_OK;
}

const char *rf_pad_name(const rf_system *s, int input)
{
    double sign[RF_MAX_WHEEL];
    if (rf_pad_signs(s, input, sign) != RF_OK) return NULL;
    return input < RF_PAD_WHEEL ? pattern_names[input] : s->wheel[input - RF_PAD_WHEEL];
}

const char *rf_measured_column_name(rf_column c)
{
    return (unsigned)c < RF_COL_COUNT ? col_names[c] : NULL;
}

void rf_measured_free(rf_measured *m)
{
    if (!m) return;
    free(m->rows);
    m->rows = NULL;
    m->n = 0;
    m->has = 0;
}


/* Columns from a header comment; 1 if it is one, 0 if not, -1 on error. */
static int header_columns(const char *p, const char *end, int *cols, size_t *ncols,
                          const char *src, size_t line, char *err, size_t errlen)
{
    const char *w[RF_COL_COUNT + 1];
    size_t wl[RF_COL_COUNT + 1], n, i, j;
    char q[RF_QUOTE_MAX + 4];
    unsigned seen = 0;
    n = rf_words(p, end, w, wl, RF_COL_COUNT);
    if (n == 0) return 0;
    for (j = 0; j < RF_COL_COUNT; j++)
        if (strlen(col_names[j]) == wl[0] && memcmp(col_names[j], w[0], wl[0]) == 0) break;
    if (j == RF_COL_COUNT) return 0;       /* prose, not a header */
    if (n > RF_COL_COUNT) {
        rf_errorf(err, errlen, "%s:%zu: more than %d columns named", src, line, RF_COL_COUNT);
        return -1;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < RF_COL_COUNT; j++)
            if (strlen(col_names[j]) == wl[i] && memcmp(col_names[j], w[i], wl[i]) == 0) break;
        if (j == RF_COL_COUNT) {
            const char *near = rf_text_nearest(w[i], wl[i], col_names, RF_COL_COUNT);
            rf_errorf(err, errlen, "%s:%zu: column '%s': unknown column%s%s%s", src, line,
                      rf_quote(w[i], wl[i], q), near ? " (did you mean '" : "",
                      near ? near : "", near ? "'?)" : "");
            return -1;
        }
        if (seen & (1u << j)) {
            rf_errorf(err, errlen, "%s:%zu: column '%s': named twice", src, line, col_names[j]);
            return -1;
        }
        seen |= 1u << j;
        cols[i] = (int)j;
    }
    *ncols = n;
    return 1;
}

static int same_point(const rf_meas_row *a, const rf_meas_row *b)
{
    return a->output == b->output && a->input == b->input && a->f_hz == b->f_hz &&
           a->road_amp_m == b->road_amp_m;
}

static int by_point(const void *pa, const void *pb)
{
    const rf_meas_row *a = *(const rf_meas_row *const *)pa, *b = *(const rf_meas_row *const *)pb;
    if (a->output != b->output) return a->output < b->output ? -1 : 1;
    if (a->input != b->input) return a->input < b->input ? -1 : 1;
    if (a->road_amp_m != b->road_amp_m) return a->road_amp_m < b->road_amp_m ? -1 : 1;
    if (a->f_hz != b->f_hz) return a->f_hz < b->f_hz ? -1 : 1;
    return a->line < b->line ? -1 : (a->line > b->line);
}

/* Reject a repeated (output, road_amp_m, f_hz) test point. */
static rf_status check_duplicates(const rf_measured *m, const char *src, char *err,
                                  size_t errlen)
{
    const rf_meas_row **idx;
    size_t i;
    if (m->n < 2) return RF_OK;
    idx = malloc(m->n * sizeof *idx);
    if (!idx) {
        rf_errorf(err, errlen, "%s: out of memory", src);
        return RF_ENOMEM;
    }
    for (i = 0; i < m->n; i++) idx[i] = &m->rows[i];
    qsort(idx, m->n, sizeof *idx, by_point);
    for (i = 1; i < m->n; i++)
        if (same_point(idx[i - 1], idx[i])) {
            rf_errorf(err, errlen, "%s:%zu: duplicated test point (f_hz %g, road_amp_m %g, "
                      "same output%s as line %zu)", src, idx[i]->line, idx[i]->f_hz,
                      idx[i]->road_amp_m, (m->has & (1u << RF_COL_INPUT)) ? " and input" : "",
                      idx[i - 1]->line);
            free(idx);
            return RF_EPARSE;
        }
    free(idx);
    return RF_OK;
}

/* Parse one data field into the row; 0 and a message on error. */
static int field(rf_meas_row *r, int col, const char *w, size_t wl, const rf_system *s,
                 const char *src, size_t line, char *err, size_t errlen)
{
    char why[160], q[RF_QUOTE_MAX + 4];
    double v;
    const char *name = col_names[col];
    if (col == RF_COL_INPUT) {
        const char *cand[RF_PAD_COUNT], *near;
        size_t n = 0;
        int k;
        for (k = 0; k < RF_PAD_COUNT; k++) {
            const char *pn = rf_pad_name(s, k);
            if (!pn) continue;
            if (strlen(pn) == wl && memcmp(pn, w, wl) == 0) { r->input = k; return 1; }
            cand[n++] = pn;
        }
        near = rf_text_nearest(w, wl, cand, n);
        rf_errorf(err, errlen, "%s:%zu: column 'input': '%s' is not an input of a %s car "
                  "(pads: %s%s%s%s%s; patterns heave, pitch%s)%s%s%s", src, line,
                  rf_quote(w, wl, q), s->nw == 2 ? "half" : "full", s->wheel[0],
                  s->nw > 1 ? ", " : "", s->nw > 1 ? s->wheel[1] : "",
                  s->nw > 2 ? ", " : "", s->nw > 2 ? "rl, rr" : "",
                  s->nw > 2 ? ", roll, warp" : "", near ? " (did you mean '" : "",
                  near ? near : "", near ? "'?)" : "");
        return 0;
    }
    if (col == RF_COL_OUTPUT) {
        char buf[RF_NAME_MAX];
        rf_output o;
        size_t i, n = rf_system_output_count(s);
        if (wl < RF_NAME_MAX) {
            memcpy(buf, w, wl);
            buf[wl] = '\0';
            for (i = 0; i < n; i++) {
                rf_system_output(s, i, &o);
                if (strcmp(o.name, buf) == 0) { r->output = i; return 1; }
            }
        }
        {
            static char names[RF_MAX_OUTPUT][RF_NAME_MAX];
            const char *cand[RF_MAX_OUTPUT], *near;
            for (i = 0; i < n; i++) {
                rf_system_output(s, i, &o);
                memcpy(names[i], o.name, RF_NAME_MAX);
                cand[i] = names[i];
            }
            near = rf_text_nearest(w, wl, cand, n);
            rf_errorf(err, errlen, "%s:%zu: column 'output': unknown output '%s' for this "
                      "model%s%s%s", src, line, rf_quote(w, wl, q), near ? " (did you mean '" : "",
                      near ? near : "", near ? "'?)" : "");
        }
        return 0;
    }
    if ((col == RF_COL_PHASE || col == RF_COL_MEAN || col == RF_COL_H2 || col == RF_COL_H3) &&
        wl == 3 && memcmp(w, "nan", 3) == 0) {
        v = NAN;   /* "nan" = this evidence unknown for this row */
    } else if (!rf_parse_decimal(w, wl, MEAS_MAX_ABS, &v, why, sizeof why)) {
        rf_errorf(err, errlen, "%s:%zu: column '%s': %s", src, line, name, why);
        return 0;
    }
    switch (col) {
    case RF_COL_F_HZ: r->f_hz = v; break;
    case RF_COL_ROAD_AMP: r->road_amp_m = v; break;
    case RF_COL_AMP: r->amp = v; break;
    case RF_COL_PHASE: r->phase_deg = v; break;
    case RF_COL_MEAN: r->mean = v; break;
    case RF_COL_H2: r->h2_amp = v; break;
    default: r->h3_amp = v; break;
    }
    if ((col == RF_COL_F_HZ || col == RF_COL_ROAD_AMP || col == RF_COL_AMP) && !(v > 0)) {
        rf_errorf(err, errlen, "%s:%zu: column '%s': must be > 0 (got %s)", src, line, name,
                  rf_quote(w, wl, q));
        return 0;
    }
    if (col == RF_COL_F_HZ && !(v >= RF_RIG_F_MIN_HZ && v <= RF_RIG_F_MAX_HZ)) {
        rf_errorf(err, errlen, "%s:%zu: column 'f_hz': %s Hz is outside the range the rig "
                  "simulates (%g to %g Hz)", src, line, rf_quote(w, wl, q), RF_RIG_F_MIN_HZ,
                  RF_RIG_F_MAX_HZ);
        return 0;
    }
    if ((col == RF_COL_H2 || col == RF_COL_H3) && v < 0) {
        rf_errorf(err, errlen, "%s:%zu: column '%s': must be >= 0 (got %s)", src, line, name,
                  rf_quote(w, wl, q));
        return 0;
    }
    return 1;
}

rf_status rf_measured_parse(const char *text, size_t len, const char *src,
                            const rf_system *s, rf_measured *out, char *err, size_t errlen)
{
    int cols[RF_COL_COUNT] = {RF_COL_F_HZ, RF_COL_ROAD_AMP, RF_COL_OUTPUT, RF_COL_AMP,
                              RF_COL_PHASE};
    size_t ncols = MEAS_DEFAULT_COLS, line = 0, cap = 0, i;
    int pads;   /* a half or full car: the rows name the pads they drive */
    const char *p = text, *end;
    const char *hdr = NULL, *hdr_end = NULL;
    size_t hdr_line = 0;
    int data_started = 0;
    rf_measured m = {0, NULL, 0};
    rf_status st = RF_EPARSE;

    if (!text || !src || !s || !out) return RF_EINVAL;
    pads = s->nw > 1;
    if (pads) {   /* f_hz input road_amp_m output amp phase_deg */
        static const int four_poster[] = {RF_COL_F_HZ, RF_COL_INPUT, RF_COL_ROAD_AMP,
                                          RF_COL_OUTPUT, RF_COL_AMP, RF_COL_PHASE};
        memcpy(cols, four_poster, sizeof four_poster);
        ncols = sizeof four_poster / sizeof four_poster[0];
    }
    end = text + len;
    memset(out, 0, sizeof *out);
    while (p < end) {
        const char *eol = memchr(p, '\n', (size_t)(end - p)), *q, *hash;
        if (!eol) eol = end;
        line++;
        if ((size_t)(eol - p) > RF_MEASURED_MAX_LINE) {
            rf_errorf(err, errlen, "%s:%zu: line longer than %u bytes", src, line,
                      RF_MEASURED_MAX_LINE);
            goto fail;
        }
        if (memchr(p, '\0', (size_t)(eol - p))) {
            rf_errorf(err, errlen, "%s:%zu: NUL byte in line (binary file?)", src, line);
            goto fail;
        }
        for (q = p; q < eol && rf_is_blank(*q); q++) {}
        hash = memchr(p, '#', (size_t)(eol - p));
        if (q < eol && *q == '#') {
            if (!data_started) { hdr = q + 1; hdr_end = eol; hdr_line = line; }
            p = eol + (eol < end);
            continue;
        }
        {
            const char *w[RF_COL_COUNT + 1];
            size_t wl[RF_COL_COUNT + 1], n = rf_words(p, hash ? hash : eol, w, wl, RF_COL_COUNT);
            p = eol + (eol < end);
            if (n == 0) continue;
            if (!data_started) {
                int h = hdr ? header_columns(hdr, hdr_end, cols, &ncols, src, hdr_line, err, errlen) : 0;
                if (h < 0) goto fail;
                for (i = 0; i < ncols; i++) m.has |= 1u << cols[i];
                for (i = 0; i <= RF_COL_AMP; i++)
                    if (!(m.has & (1u << i))) {
                        rf_errorf(err, errlen, "%s:%zu: column '%s': required but not named "
                                  "in the header", src, hdr_line, col_names[i]);
                        goto fail;
                    }
                if (pads != !!(m.has & (1u << RF_COL_INPUT))) {
                    rf_errorf(err, errlen, pads ? "%s:%zu: column 'input': required for a %s "
                              "car (the pads each row drives: a wheel, or heave, pitch%s)"
                              : "%s:%zu: column 'input': only for half and full cars (a %s "
                              "car has one pad%s)", src, hdr_line,
                              s->nw == 1 ? "quarter" : s->nw == 2 ? "half" : "full",
                              s->nw > 2 ? ", roll, warp" : "");
                    goto fail;
                }
                data_started = 1;
            }
            if (n != ncols) {
                rf_errorf(err, errlen, "%s:%zu: %s%zu columns, expected %zu (%s ...)", src, line,
                          n > ncols ? "more than " : "", n > ncols ? ncols : n, ncols,
                          col_names[cols[0]]);
                goto fail;
            }
            if (m.n >= RF_MEASURED_MAX_ROWS) {
                rf_errorf(err, errlen, "%s:%zu: more than %u rows", src, line, RF_MEASURED_MAX_ROWS);
                goto fail;
            }
            if (m.n == cap) {
                size_t nc = cap ? 2 * cap : 256;
                rf_meas_row *nr = realloc(m.rows, nc * sizeof *nr);
                if (!nr) {
                    rf_errorf(err, errlen, "%s: out of memory", src);
                    st = RF_ENOMEM;
                    goto fail;
                }
                m.rows = nr;
                cap = nc;
            }
            rf_meas_row *r = &m.rows[m.n];
            r->phase_deg = r->mean = r->h2_amp = r->h3_amp = NAN;
            r->input = RF_PAD_HEAVE;
            r->line = line;
            for (i = 0; i < ncols; i++)
                if (!field(r, cols[i], w[i], wl[i], s, src, line, err, errlen)) goto fail;
            m.n++;
        }
    }
    if (m.n == 0) {
        rf_errorf(err, errlen, "%s: no data rows", src);
        goto fail;
    }
    st = check_duplicates(&m, src, err, errlen);
    if (st != RF_OK) goto fail;
    *out = m;
    return RF_OK;
fail:
    free(m.rows);
    return st;
}

rf_status rf_measured_load(const char *path, const rf_system *s, rf_measured *out,
                           char *err, size_t errlen)
{
    char *buf;
    size_t len;
    rf_status st;
    if (!path || !out) return RF_EINVAL;
    st = rf_read_file(path, RF_MEASURED_MAX_BYTES, &buf, &len, err, errlen);
    if (st != RF_OK) return st;
    st = rf_measured_parse(buf, len, path, s, out, err, errlen);
    free(buf);
    return st;
}
