/* ridefrf — measured road profile reader (include/ridefrf/profile.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/profile.h"
#include "ridefrf/text.h"
#include "internal.h"

#define PROFILE_MAX_COLS 3

typedef enum { COL_X, COL_Z, COL_ZL, COL_ZR } col_kind;

/* One reading pass over the file: the header and then data rows. */
typedef struct {
    FILE *f;
    const char *path;
    size_t line, header_line;
    char buf[RF_PROFILE_MAX_LINE + 2];
    int have_header;
    size_t ncols;
    col_kind col[PROFILE_MAX_COLS];
    double scale;                   /* elevation unit to m */
    char pending[RF_PROFILE_MAX_LINE + 2];   /* last comment line seen */
    size_t pending_line;
} reader;

static const char *const base_names[] = {"x", "z", "z_left", "z_right"};

/* Column name (w, n) into kind and unit scale (1 m, 1e-3 mm); 0 if unknown. */
static int column_of(const char *w, size_t n, col_kind *k, double *scale, int *unit_given)
{
    static const struct { const char *name; double scale; col_kind k; int unit; } t[] = {
        {"x", 1, COL_X, 0},          {"x_m", 1, COL_X, 1},
        {"z", 1, COL_Z, 0},          {"z_m", 1, COL_Z, 1},        {"z_mm", 1e-3, COL_Z, 1},
        {"z_left", 1, COL_ZL, 0},    {"z_left_m", 1, COL_ZL, 1},  {"z_left_mm", 1e-3, COL_ZL, 1},
        {"z_right", 1, COL_ZR, 0},   {"z_right_m", 1, COL_ZR, 1}, {"z_right_mm", 1e-3, COL_ZR, 1},
    };
    size_t i;
    for (i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strlen(t[i].name) == n && memcmp(t[i].name, w, n) == 0) {
            *k = t[i].k;
            *scale = t[i].scale;
            *unit_given = t[i].unit;
            return 1;
        }
    return 0;
}

/* Parse the header comment text (after '#'). */
static rf_status parse_header(reader *r, const char *p, size_t line, char *err, size_t errlen)
{
    const char *w[PROFILE_MAX_COLS + 1];
    size_t wl[PROFILE_MAX_COLS + 1], n, i;
    char q[RF_QUOTE_MAX + 4], q2[RF_QUOTE_MAX + 4];
    double scale = 0;
    size_t zcol = 0;
    const char *first_z = NULL;
    size_t first_zl = 0;
    n = rf_words(p, p + strlen(p), w, wl, PROFILE_MAX_COLS);
    if (n == 0 || n > PROFILE_MAX_COLS) {
        rf_errorf(err, errlen, "%s:%zu: header names %s columns; expected '# x z' or "
                  "'# x z_left z_right'", r->path, line, n == 0 ? "no" : "more than 3");
        return RF_EPARSE;
    }
    for (i = 0; i < n; i++) {
        col_kind k;
        double sc;
        int unit;
        if (!column_of(w[i], wl[i], &k, &sc, &unit)) {
            const char *near = rf_text_nearest(w[i], wl[i], base_names, 4);
            rf_errorf(err, errlen, "%s:%zu: column '%s': unknown column%s%s%s (expected "
                      "'# x z' or '# x z_left z_right')", r->path, line,
                      rf_quote(w[i], wl[i], q), near ? " (did you mean '" : "",
                      near ? near : "", near ? "'?)" : "");
            return RF_EPARSE;
        }
        r->col[i] = k;
        if (k != COL_X) {
            if (zcol++ == 0) {
                scale = sc;
                first_z = w[i];
                first_zl = wl[i];
            } else if (sc != scale) {
                rf_errorf(err, errlen, "%s:%zu: columns '%s' and '%s': mixed units (give "
                          "every elevation in m or every one in mm)", r->path, line,
                          rf_quote(first_z, first_zl, q), rf_quote(w[i], wl[i], q2));
                return RF_EPARSE;
            }
        }
    }
    if (!((n == 2 && r->col[0] == COL_X && r->col[1] == COL_Z) ||
          (n == 3 && r->col[0] == COL_X && r->col[1] == COL_ZL && r->col[2] == COL_ZR))) {
        const char *h = p;
        size_t hl;
        while (*h && rf_is_blank(*h)) h++;
        hl = strlen(h);
        while (hl > 0 && rf_is_blank(h[hl - 1])) hl--;
        rf_errorf(err, errlen, "%s:%zu: header '%s': expected '# x z' (one track) or "
                  "'# x z_left z_right' (two), in that order", r->path, line,
                  rf_quote(h, hl, q));
        return RF_EPARSE;
    }
    r->ncols = n;
    r->scale = scale;
    r->have_header = 1;
    r->header_line = line;
    return RF_OK;
}

static rf_status reader_open(reader *r, const char *path, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    r->f = fopen(path, "rb");
    if (!r->f) {
        rf_errorf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return RF_EIO;
    }
    return RF_OK;
}

/* Next data row into x and z[] (file units); 1 on a row, 0 at the end,
 * -1 on an error (err written). */
static int next_row(reader *r, double *x, double *z, rf_status *st, char *err, size_t errlen)
{
    for (;;) {
        size_t len;
        char *hash, *p;
        const char *w[PROFILE_MAX_COLS + 1];
        size_t wl[PROFILE_MAX_COLS + 1], n, i;
        char why[128];
        if (!fgets(r->buf, sizeof r->buf, r->f)) {
            if (ferror(r->f)) {
                rf_errorf(err, errlen, "%s: cannot read: %s", r->path, strerror(errno));
                *st = RF_EIO;
                return -1;
            }
            return 0;
        }
        r->line++;
        len = strlen(r->buf);
        if (len > RF_PROFILE_MAX_LINE && r->buf[len - 1] != '\n') {
            rf_errorf(err, errlen, "%s:%zu: line longer than %d bytes", r->path, r->line,
                      RF_PROFILE_MAX_LINE);
            *st = RF_EPARSE;
            return -1;
        }
        if (memchr(r->buf, '\0', len) != NULL || (len && strlen(r->buf) != len)) {
            rf_errorf(err, errlen, "%s:%zu: NUL byte in line (binary file?)", r->path, r->line);
            *st = RF_EPARSE;
            return -1;
        }
        if (r->line == 1 && len >= 3 && memcmp(r->buf, "\xEF\xBB\xBF", 3) == 0)
            memmove(r->buf, r->buf + 3, len - 2);
        p = r->buf;
        hash = strchr(p, '#');
        if (hash) {
            /* a comment line (nothing before '#') may be the header */
            const char *s = p;
            while (s < hash && rf_is_blank(*s)) s++;
            if (s == hash && !r->have_header) {
                size_t cl = strcspn(hash + 1, "\r\n");
                memcpy(r->pending, hash + 1, cl);
                r->pending[cl] = '\0';
                r->pending_line = r->line;
            }
            *hash = '\0';
        }
        n = rf_words(p, p + strlen(p), w, wl, PROFILE_MAX_COLS);
        for (i = 0; i < n; i++)   /* rf_words: blanks are space, tab, CR; not LF */
            while (wl[i] > 0 && w[i][wl[i] - 1] == '\n') wl[i]--;
        if (n == 1 && wl[0] == 0) n = 0;
        if (n == 0) continue;
        if (!r->have_header) {
            if (!r->pending_line) {
                rf_errorf(err, errlen, "%s:%zu: no header line naming the columns before "
                          "the first row (# x z or # x z_left z_right)", r->path, r->line);
                *st = RF_EPARSE;
                return -1;
            }
            if ((*st = parse_header(r, r->pending, r->pending_line, err, errlen)) != RF_OK)
                return -1;
        }
        if (n != r->ncols) {
            rf_errorf(err, errlen, "%s:%zu: %s%zu values, the header (line %zu) names %zu "
                      "columns", r->path, r->line, n > r->ncols ? "more than " : "",
                      n > r->ncols ? r->ncols : n, r->header_line, r->ncols);
            *st = RF_EPARSE;
            return -1;
        }
        for (i = 0; i < n; i++) {
            double v;
            if (!rf_parse_decimal(w[i], wl[i], RF_PROFILE_MAX_ABS, &v, why, sizeof why)) {
                rf_errorf(err, errlen, "%s:%zu: column '%s': %s", r->path, r->line,
                          i == 0 ? "x" : base_names[r->col[i]], why);
                *st = RF_EPARSE;
                return -1;
            }
            if (i == 0) *x = v;
            else z[i - 1] = v;
        }
        return 1;
    }
}

rf_status rf_profile_scan(const char *path, rf_profile_info *info, char *err, size_t errlen)
{
    reader r;
    rf_status st = RF_OK;
    double x, z[2], prev = 0;
    size_t prev_line = 0;
    int got;
    if (err && errlen) err[0] = '\0';
    if (!path || !info) return RF_EINVAL;
    memset(info, 0, sizeof *info);
    if ((st = reader_open(&r, path, err, errlen)) != RF_OK) return st;
    while ((got = next_row(&r, &x, z, &st, err, errlen)) == 1) {
        if (info->npoints > 0) {
            double step = x - prev;
            if (!(step > 0)) {
                rf_errorf(err, errlen, "%s:%zu: distance %.12g m is not greater than %.12g m "
                          "on line %zu (distances must increase)", path, r.line, x, prev,
                          prev_line);
                fclose(r.f);
                return RF_EPARSE;
            }
            if (info->npoints == 1 || step < info->step_min_m) info->step_min_m = step;
            if (info->npoints == 1 || step > info->step_max_m) info->step_max_m = step;
        } else {
            info->x_first_m = x;
        }
        prev = x;
        prev_line = r.line;
        info->npoints++;
    }
    fclose(r.f);
    if (got < 0) return st;
    if (!r.have_header) {
        rf_errorf(err, errlen, "%s: no data rows%s", path,
                  r.pending_line ? "" : " and no header line (# x z or # x z_left z_right)");
        return RF_EPARSE;
    }
    if (info->npoints < RF_PROFILE_MIN_POINTS) {
        if (info->npoints == 1)
            rf_errorf(err, errlen, "%s: one point: a profile needs at least %d points", path,
                      RF_PROFILE_MIN_POINTS);
        else
            rf_errorf(err, errlen, "%s: %zu points: a profile needs at least %d points", path,
                      info->npoints, RF_PROFILE_MIN_POINTS);
        return RF_EPARSE;
    }
    info->ntrack = r.ncols - 1;
    info->z_scale = r.scale;
    info->x_last_m = prev;
    info->dx_m = (info->x_last_m - info->x_first_m) / (double)(info->npoints - 1);
    if (!(info->dx_m > 0) || !isfinite(info->dx_m)) {
        rf_errorf(err, errlen, "%s: distances span no length", path);
        return RF_EPARSE;
    }
    if (info->step_max_m > RF_PROFILE_MAX_GAP * info->dx_m) {
        rf_errorf(err, errlen, "%s: a step of %.6g m is more than %g times the mean spacing "
                  "%.6g m (a gap): fill or split the profile", path, info->step_max_m,
                  RF_PROFILE_MAX_GAP, info->dx_m);
        return RF_EPARSE;
    }
    info->resampled = info->step_max_m > (1 + RF_PROFILE_UNIFORM_TOL) * info->dx_m ||
                      info->step_min_m < (1 - RF_PROFILE_UNIFORM_TOL) * info->dx_m;
    info->nsamples = info->npoints;
    return RF_OK;
}

rf_status rf_profile_spectrum(const char *path, const rf_profile_info *info,
                              rf_spectrum **out, char *err, size_t errlen)
{
    reader r;
    rf_status st = RF_OK;
    rf_spectrum *sp;
    double x, z[2] = {0, 0}, px = 0, pz[2] = {0, 0};
    size_t seg, rows = 0, next = 0, t;
    int got;
    if (err && errlen) err[0] = '\0';
    if (!path || !info || !out || info->ntrack < 1 || info->ntrack > 2) return RF_EINVAL;
    *out = NULL;
    seg = rf_spectrum_segment(info->nsamples);
    if (seg == 0) return RF_EINVAL;
    sp = rf_spectrum_alloc(info->ntrack, seg, info->dx_m);
    if (!sp) return RF_ENOMEM;
    if ((st = reader_open(&r, path, err, errlen)) != RF_OK) {
        rf_spectrum_free(sp);
        return st;
    }
    while ((got = next_row(&r, &x, z, &st, err, errlen)) == 1) {
        for (t = 0; t < info->ntrack; t++) z[t] *= info->z_scale;
        if (!info->resampled) {
            rf_spectrum_push(sp, z);
        } else {
            /* samples x_first + i·dx in (px, x]: linear interpolation */
            for (;;) {
                double xs = info->x_first_m + (double)next * info->dx_m, zs[2];
                if (next + 1 == info->nsamples) xs = info->x_last_m;   /* exact end */
                if (next >= info->nsamples || xs > x) break;
                if (rows == 0 || xs >= x) {
                    for (t = 0; t < info->ntrack; t++) zs[t] = z[t];
                } else {
                    double a = (xs - px) / (x - px);
                    for (t = 0; t < info->ntrack; t++) zs[t] = pz[t] + a * (z[t] - pz[t]);
                }
                rf_spectrum_push(sp, zs);
                next++;
            }
        }
        px = x;
        for (t = 0; t < info->ntrack; t++) pz[t] = z[t];
        rows++;
    }
    fclose(r.f);
    if (got < 0 || rows != info->npoints) {
        if (got >= 0)
            rf_errorf(err, errlen, "%s: the file changed while it was read", path);
        rf_spectrum_free(sp);
        return got < 0 ? st : RF_EIO;
    }
    if (rf_spectrum_finish(sp) != RF_OK) {
        rf_spectrum_free(sp);
        rf_errorf(err, errlen, "%s: too short for a spectrum", path);
        return RF_EPARSE;
    }
    *out = sp;
    return RF_OK;
}
