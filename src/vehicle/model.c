/* ridefrf — vehicle model files (doc/interface.md §2): parse, override, validate. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ridefrf/model.h"
#include "internal.h"
#include "ridefrf/text.h"

/* Longest accepted line, in bytes without the line ending. A model file line
 * is a key, a number and a comment; anything longer is not a model file. */
#define MODEL_MAX_LINE 4096
/* Largest file rf_model_load reads: a model file is a few hundred bytes. */
#define MODEL_MAX_FILE (1024L * 1024L)

enum { KQ = 1u << RF_QUARTER, KH = 1u << RF_HALF, KF = 1u << RF_FULL };
enum { R_POSITIVE = 0, R_NONNEG = 1, R_ANY = 2 };

static const struct {
    const char *name;
    unsigned char valid;    /* kinds (bit mask) the key belongs to */
    unsigned char required; /* kinds in which it is required */
    unsigned char range;    /* R_POSITIVE: > 0; R_NONNEG: >= 0; R_ANY: finite */
    const char *unit;       /* SI unit (doc/interface.md §2) */
} key_info[RF_KEY_COUNT] = {
    [RF_K_MS]    = {"ms",    KQ | KH | KF, KQ | KH | KF, R_POSITIVE, "kg"},
    [RF_K_MU]    = {"mu",    KQ,           KQ,           R_POSITIVE, "kg"},
    [RF_K_KS]    = {"ks",    KQ,           KQ,           R_POSITIVE, "N/m"},
    [RF_K_CS]    = {"cs",    KQ,           KQ,           R_NONNEG, "N s/m"},
    [RF_K_KT]    = {"kt",    KQ,           KQ,           R_POSITIVE, "N/m"},
    [RF_K_CT]    = {"ct",    KQ,           0,            R_NONNEG, "N s/m"},
    [RF_K_IX]    = {"ix",    KF,           KF,           R_POSITIVE, "kg m^2"},
    [RF_K_IY]    = {"iy",    KH | KF,      KH | KF,      R_POSITIVE, "kg m^2"},
    [RF_K_A]     = {"a",     KH | KF,      KH | KF,      R_POSITIVE, "m"},
    [RF_K_B]     = {"b",     KH | KF,      KH | KF,      R_POSITIVE, "m"},
    [RF_K_TF]    = {"tf",    KF,           KF,           R_POSITIVE, "m"},
    [RF_K_TR]    = {"tr",    KF,           KF,           R_POSITIVE, "m"},
    [RF_K_MUF]   = {"muf",   KH | KF,      KH | KF,      R_POSITIVE, "kg"},
    [RF_K_MUR]   = {"mur",   KH | KF,      KH | KF,      R_POSITIVE, "kg"},
    [RF_K_KSF]   = {"ksf",   KH | KF,      KH | KF,      R_POSITIVE, "N/m"},
    [RF_K_KSR]   = {"ksr",   KH | KF,      KH | KF,      R_POSITIVE, "N/m"},
    [RF_K_CSF]   = {"csf",   KH | KF,      KH | KF,      R_NONNEG, "N s/m"},
    [RF_K_CSR]   = {"csr",   KH | KF,      KH | KF,      R_NONNEG, "N s/m"},
    [RF_K_KTF]   = {"ktf",   KH | KF,      KH | KF,      R_POSITIVE, "N/m"},
    [RF_K_KTR]   = {"ktr",   KH | KF,      KH | KF,      R_POSITIVE, "N/m"},
    [RF_K_CTF]   = {"ctf",   KH | KF,      0,            R_NONNEG, "N s/m"},
    [RF_K_CTR]   = {"ctr",   KH | KF,      0,            R_NONNEG, "N s/m"},
    [RF_K_KARBF] = {"karbf", KF,           0,            R_NONNEG, "N/m"},
    [RF_K_KARBR] = {"karbr", KF,           0,            R_NONNEG, "N/m"},
    [RF_K_SEAT_M] = {"seat_m", KQ | KH | KF, 0,          R_POSITIVE, "kg"},
    [RF_K_SEAT_K] = {"seat_k", KQ | KH | KF, 0,          R_POSITIVE, "N/m"},
    [RF_K_SEAT_C] = {"seat_c", KQ | KH | KF, 0,          R_NONNEG, "N s/m"},
    [RF_K_SEAT_X] = {"seat_x", KH | KF,      0,          R_ANY, "m"},
    [RF_K_SEAT_Y] = {"seat_y", KF,           0,          R_ANY, "m"},
};

static const char *const kind_names[] = {"quarter", "half", "full"};
#define KIND_COUNT 3

static int kind_ok(rf_model_kind kind)
{
    return (int)kind >= 0 && (int)kind < KIND_COUNT;
}

const char *rf_model_key_name(rf_key k)
{
    if ((int)k < 0 || (int)k >= RF_KEY_COUNT) return NULL;
    return key_info[k].name;
}

const char *rf_model_key_unit(rf_key k)
{
    if ((int)k < 0 || (int)k >= RF_KEY_COUNT) return NULL;
    return key_info[k].unit;
}

const char *rf_model_kind_name(rf_model_kind kind)
{
    return kind_ok(kind) ? kind_names[kind] : NULL;
}

int rf_model_key_valid(rf_model_kind kind, rf_key k)
{
    if (!kind_ok(kind) || (int)k < 0 || (int)k >= RF_KEY_COUNT) return 0;
    return (key_info[k].valid >> kind) & 1u;
}

int rf_model_key_required(rf_model_kind kind, rf_key k)
{
    if (!kind_ok(kind) || (int)k < 0 || (int)k >= RF_KEY_COUNT) return 0;
    return (key_info[k].required >> kind) & 1u;
}

/* Key index for the first n bytes of name in kind, or -1. */
static int key_find_n(rf_model_kind kind, const char *name, size_t n)
{
    int k;
    for (k = 0; k < RF_KEY_COUNT; k++)
        if (strlen(key_info[k].name) == n && memcmp(key_info[k].name, name, n) == 0
            && rf_model_key_valid(kind, (rf_key)k))
            return k;
    return -1;
}

int rf_model_key_find(rf_model_kind kind, const char *name)
{
    if (!name || !kind_ok(kind)) return -1;
    return key_find_n(kind, name, strlen(name));
}

static const char *key_nearest_n(rf_model_kind kind, const char *name, size_t n)
{
    const char *names[RF_KEY_COUNT];
    int k;
    for (k = 0; k < RF_KEY_COUNT; k++)
        names[k] = rf_model_key_valid(kind, (rf_key)k) ? key_info[k].name : NULL;
    return rf_text_nearest(name, n, names, RF_KEY_COUNT);
}

const char *rf_model_key_nearest(rf_model_kind kind, const char *name)
{
    if (!name || !kind_ok(kind)) return NULL;
    return key_nearest_n(kind, name, strlen(name));
}

static const char *kind_nearest_n(const char *name, size_t n)
{
    return rf_text_nearest(name, n, kind_names, KIND_COUNT);
}

/* ---- messages ------------------------------------------------------------ */

/* "must be > 0 (got -3)" etc. into buf if v is out of range for key k. */
static int range_problem(rf_key k, double v, char *buf, size_t n)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "must be finite (got %g)", v);
        return 1;
    }
    if (fabs(v) > RF_MODEL_MAX_ABS) {
        snprintf(buf, n, "magnitude must be <= %g (got %g)", RF_MODEL_MAX_ABS, v);
        return 1;
    }
    if (key_info[k].range == R_POSITIVE && !(v > 0)) {
        snprintf(buf, n, "must be > 0 (got %g)", v);
        return 1;
    }
    if (key_info[k].range == R_NONNEG && !(v >= 0)) {
        snprintf(buf, n, "must be >= 0 (got %g)", v);
        return 1;
    }
    return 0;
}

/* ---- lines --------------------------------------------------------------- */

typedef struct {
    const char *key, *val;
    size_t keylen, vallen;
    int blank; /* only blanks and comment */
} line_tok;

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}

static void trim(const char **s, size_t *n)
{
    while (*n > 0 && is_blank(**s)) { (*s)++; (*n)--; }
    while (*n > 0 && is_blank((*s)[*n - 1])) (*n)--;
}

/* Split one line (n bytes, no '\n', trailing '\r' already removed) into key
 * and value; checks length, binary bytes and the '=' syntax. */
static rf_status tokenize(const char *s, size_t n, const char *src,
                          unsigned line, line_tok *t, char *err, size_t errlen)
{
    char q[RF_QUOTE_MAX + 4];
    const char *eq;
    size_t i;
    memset(t, 0, sizeof *t);
    if (n > MODEL_MAX_LINE) {
        rf_errorf(err, errlen, "%s:%u: line longer than %d bytes", src, line,
                  MODEL_MAX_LINE);
        return RF_EPARSE;
    }
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '\0') {
            rf_errorf(err, errlen, "%s:%u: NUL byte in line (binary file?)", src,
                      line);
            return RF_EPARSE;
        }
        if (c == '\r') {
            rf_errorf(err, errlen, "%s:%u: carriage return inside a line "
                      "(old Mac line endings?)", src, line);
            return RF_EPARSE;
        }
        if ((c < 0x20 && !is_blank((char)c)) || c == 0x7f) {
            rf_errorf(err, errlen, "%s:%u: control byte 0x%02x in line "
                      "(not a text file?)", src, line, (unsigned)c);
            return RF_EPARSE;
        }
    }
    for (i = 0; i < n; i++)
        if (s[i] == '#') { n = i; break; }
    trim(&s, &n);
    if (n == 0) { t->blank = 1; return RF_OK; }
    eq = memchr(s, '=', n);
    if (!eq) {
        rf_errorf(err, errlen, "%s:%u: expected 'key = value' (got '%s')", src,
                  line, rf_quote(s, n, q));
        return RF_EPARSE;
    }
    t->key = s;
    t->keylen = (size_t)(eq - s);
    t->val = eq + 1;
    t->vallen = n - t->keylen - 1;
    trim(&t->key, &t->keylen);
    trim(&t->val, &t->vallen);
    if (t->keylen == 0) {
        rf_errorf(err, errlen, "%s:%u: empty key before '='", src, line);
        return RF_EPARSE;
    }
    if (t->vallen == 0) {
        rf_errorf(err, errlen, "%s:%u: key '%s': empty value", src, line,
                  rf_quote(t->key, t->keylen, q));
        return RF_EPARSE;
    }
    return RF_OK;
}

/* Walks the lines of a text: next() gives the next line's bytes. */
typedef struct {
    const char *text;
    size_t len, pos;
    unsigned line;
} line_iter;

static int next_line(line_iter *it, const char **s, size_t *n)
{
    const char *nl;
    if (it->pos >= it->len) return 0;
    *s = it->text + it->pos;
    nl = memchr(*s, '\n', it->len - it->pos);
    *n = nl ? (size_t)(nl - *s) : it->len - it->pos;
    it->pos += *n + (nl ? 1u : 0u);
    it->line++;
    if (*n > 0 && (*s)[*n - 1] == '\r') (*n)--;  /* CRLF */
    return 1;
}

static void iter_init(line_iter *it, const char *text, size_t len)
{
    it->text = text;
    it->len = len;
    it->pos = 0;
    it->line = 0;
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) it->pos = 3; /* BOM */
}

static int is_model_key(const line_tok *t)
{
    return t->keylen == 5 && memcmp(t->key, "model", 5) == 0;
}

/* ", 'ksf' is a key of half and full models" when the key is one of another
 * kind, else "". */
static void other_kind_note(rf_model_kind kind, const char *name, size_t n,
                            char *buf, size_t len)
{
    char q[RF_QUOTE_MAX + 4];
    int k, other;
    buf[0] = '\0';
    for (other = 0; other < KIND_COUNT; other++) {
        if (other == (int)kind) continue;
        k = key_find_n((rf_model_kind)other, name, n);
        if (k < 0) continue;
        {
            unsigned mask = key_info[k].valid & ~(1u << kind);
            snprintf(buf, len, "; '%s' is a key of %s%s%s%s%s models",
                     rf_quote(name, n, q),
                     (mask & KQ) ? "quarter" : "",
                     (mask & KQ) && (mask & (KH | KF)) ? " and " : "",
                     (mask & KH) ? "half" : "",
                     (mask & KH) && (mask & KF) ? " and " : "",
                     (mask & KF) ? "full" : "");
        }
        return;
    }
}

static void unknown_key_msg(rf_model_kind kind, const char *prefix,
                            const char *name, size_t n, char *err, size_t errlen)
{
    char q[RF_QUOTE_MAX + 4], note[128], hint[64];
    const char *near = key_nearest_n(kind, name, n);
    other_kind_note(kind, name, n, note, sizeof note);
    hint[0] = '\0';
    if (near) snprintf(hint, sizeof hint, " (did you mean '%s'?)", near);
    rf_errorf(err, errlen, "%s key '%s': unknown key for a %s model%s%s", prefix,
              rf_quote(name, n, q), kind_names[kind], hint, note);
}

static rf_status find_kind(const char *text, size_t len, const char *src,
                           rf_model_kind *kind, char *err, size_t errlen)
{
    char q[RF_QUOTE_MAX + 4];
    line_iter it;
    line_tok t;
    const char *s;
    size_t n;
    unsigned model_line = 0;
    rf_status st;
    iter_init(&it, text, len);
    while (next_line(&it, &s, &n)) {
        if ((st = tokenize(s, n, src, it.line, &t, err, errlen)) != RF_OK)
            return st;
        if (t.blank || !is_model_key(&t)) continue;
        if (model_line) {
            rf_errorf(err, errlen, "%s:%u: key 'model': duplicate "
                      "(first given on line %u)", src, it.line, model_line);
            return RF_EPARSE;
        }
        model_line = it.line;
        {
            int k, found = -1;
            for (k = 0; k < KIND_COUNT; k++)
                if (strlen(kind_names[k]) == t.vallen
                    && memcmp(kind_names[k], t.val, t.vallen) == 0)
                    found = k;
            if (found < 0) {
                const char *near = kind_nearest_n(t.val, t.vallen);
                char hint[64];
                if (near) snprintf(hint, sizeof hint, "did you mean '%s'?", near);
                else snprintf(hint, sizeof hint, "expected quarter, half or full");
                rf_errorf(err, errlen, "%s:%u: key 'model': unknown model '%s' (%s)",
                          src, it.line, rf_quote(t.val, t.vallen, q), hint);
                return RF_EPARSE;
            }
            *kind = (rf_model_kind)found;
        }
    }
    if (!model_line) {
        rf_errorf(err, errlen, "%s: no 'model = quarter|half|full' line", src);
        return RF_EPARSE;
    }
    return RF_OK;
}

rf_status rf_model_parse(const char *text, size_t len, const char *source,
                         rf_model *m, char *err, size_t errlen)
{
    const char *src = source ? source : "model";
    unsigned first[RF_KEY_COUNT] = {0};
    char why[160], pre[64];
    rf_model tmp;
    line_iter it;
    line_tok t;
    const char *s;
    size_t n;
    rf_status st;

    if (err && errlen) err[0] = '\0';
    if (!m || (!text && len > 0)) {
        rf_errorf(err, errlen, "%s: invalid argument (NULL text or model)", src);
        return RF_EINVAL;
    }
    memset(&tmp, 0, sizeof tmp);
    if (!text) text = "";
    if ((st = find_kind(text, len, src, &tmp.kind, err, errlen)) != RF_OK)
        return st;

    iter_init(&it, text, len);
    while (next_line(&it, &s, &n)) {
        int k;
        double v;
        if (tokenize(s, n, src, it.line, &t, err, errlen) != RF_OK)
            return RF_EPARSE;  /* not reached: find_kind saw every line */
        if (t.blank || is_model_key(&t)) continue;
        k = key_find_n(tmp.kind, t.key, t.keylen);
        if (k < 0) {
            snprintf(pre, sizeof pre, "%s:%u:", src, it.line);
            unknown_key_msg(tmp.kind, pre, t.key, t.keylen, err, errlen);
            return RF_EPARSE;
        }
        if (first[k]) {
            rf_errorf(err, errlen, "%s:%u: key '%s': duplicate (first given on "
                      "line %u)", src, it.line, key_info[k].name, first[k]);
            return RF_EPARSE;
        }
        first[k] = it.line;
        if (!rf_parse_decimal(t.val, t.vallen, RF_MODEL_MAX_ABS, &v, why, sizeof why)
            || range_problem((rf_key)k, v, why, sizeof why)) {
            rf_errorf(err, errlen, "%s:%u: key '%s': %s", src, it.line,
                      key_info[k].name, why);
            return RF_EPARSE;
        }
        tmp.v[k] = v;
        tmp.set[k] = 1;
    }
    if ((st = rf_model_validate(&tmp, src, err, errlen)) != RF_OK) return st;
    *m = tmp;
    return RF_OK;
}

rf_status rf_model_load(const char *path, rf_model *m, char *err, size_t errlen)
{
    char *buf;
    size_t got = 0;
    rf_status st;

    if (err && errlen) err[0] = '\0';
    if (!path || !m) {
        rf_errorf(err, errlen, "invalid argument (NULL path or model)");
        return RF_EINVAL;
    }
    st = rf_read_file(path, (size_t)MODEL_MAX_FILE, &buf, &got, err, errlen);
    if (st != RF_OK) return st;
    st = rf_model_parse(buf, got, path, m, err, errlen);
    free(buf);
    return st;
}

rf_status rf_model_set(rf_model *m, const char *assignment, char *err,
                       size_t errlen)
{
    char q[RF_QUOTE_MAX + 4], why[160];
    const char *s, *eq, *key, *val;
    size_t n, keylen, vallen;
    double v;
    int k;

    if (err && errlen) err[0] = '\0';
    if (!m || !assignment || !kind_ok(m->kind)) {
        rf_errorf(err, errlen, "-s: invalid argument (NULL or bad model)");
        return RF_EINVAL;
    }
    s = assignment;
    n = strlen(s);
    trim(&s, &n);
    eq = memchr(s, '=', n);
    if (!eq) {
        rf_errorf(err, errlen, "-s '%s': expected key=value", rf_quote(s, n, q));
        return RF_EPARSE;
    }
    key = s;
    keylen = (size_t)(eq - s);
    val = eq + 1;
    vallen = n - keylen - 1;
    trim(&key, &keylen);
    trim(&val, &vallen);
    if (keylen == 0) {
        rf_errorf(err, errlen, "-s '%s': empty key before '='", rf_quote(s, n, q));
        return RF_EPARSE;
    }
    if (keylen == 5 && memcmp(key, "model", 5) == 0) {
        rf_errorf(err, errlen, "-s model: the model kind cannot be overridden");
        return RF_EPARSE;
    }
    k = key_find_n(m->kind, key, keylen);
    if (k < 0) {
        char note[128];
        const char *near = key_nearest_n(m->kind, key, keylen);
        other_kind_note(m->kind, key, keylen, note, sizeof note);
        if (near)
            rf_errorf(err, errlen, "-s %s: unknown key for a %s model "
                      "(did you mean '%s'?)%s", rf_quote(key, keylen, q),
                      kind_names[m->kind], near, note);
        else
            rf_errorf(err, errlen, "-s %s: unknown key for a %s model%s",
                      rf_quote(key, keylen, q), kind_names[m->kind], note);
        return RF_EPARSE;
    }
    if (!rf_parse_decimal(val, vallen, RF_MODEL_MAX_ABS, &v, why, sizeof why)) {
        rf_errorf(err, errlen, "-s %s: %s", key_info[k].name, why);
        return RF_EPARSE;
    }
    m->v[k] = v;
    m->set[k] = 1;
    return RF_OK;
}

static int is_seat_key(int k)
{
    return k >= RF_K_SEAT_M && k <= RF_K_SEAT_Y;
}

/* A seat is seat_m, seat_k and seat_c together; seat_x, seat_y place it. */
static rf_status seat_complete(const rf_model *m, const char *src, char *err,
                               size_t errlen)
{
    static const rf_key need[] = {RF_K_SEAT_M, RF_K_SEAT_K, RF_K_SEAT_C};
    int k, given = -1;
    size_t i;
    for (k = RF_K_SEAT_M; k <= RF_K_SEAT_Y && given < 0; k++)
        if (m->set[k]) given = k;
    if (given < 0) return RF_OK;
    for (i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!m->set[need[i]]) {
            rf_errorf(err, errlen, "%s: key '%s': required with %s (a seat needs "
                      "seat_m, seat_k and seat_c) but missing", src,
                      key_info[need[i]].name, key_info[given].name);
            return RF_EPARSE;
        }
    return RF_OK;
}

rf_status rf_model_validate(const rf_model *m, const char *source, char *err,
                            size_t errlen)
{
    const char *src = source ? source : "model";
    char why[160];
    int k;
    if (err && errlen) err[0] = '\0';
    if (!m || !kind_ok(m->kind)) {
        rf_errorf(err, errlen, "%s: invalid argument (NULL or bad model kind)", src);
        return RF_EINVAL;
    }
    for (k = 0; k < RF_KEY_COUNT; k++)
        if (rf_model_key_required(m->kind, (rf_key)k) && !m->set[k]) {
            rf_errorf(err, errlen, "%s: key '%s': required for a %s model but "
                      "missing", src, key_info[k].name, kind_names[m->kind]);
            return RF_EPARSE;
        }
    for (k = 0; k < RF_KEY_COUNT; k++)
        if (rf_model_key_valid(m->kind, (rf_key)k) && (m->set[k] || !is_seat_key(k))
            && range_problem((rf_key)k, m->v[k], why, sizeof why)) {
            rf_errorf(err, errlen, "%s: key '%s': %s", src, key_info[k].name, why);
            return RF_EPARSE;
        }
    return seat_complete(m, src, err, errlen);
}

int rf_model_has_seat(const rf_model *m)
{
    return m && m->set[RF_K_SEAT_M] && m->set[RF_K_SEAT_K] && m->set[RF_K_SEAT_C];
}
