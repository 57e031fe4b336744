/* ridefrf — parameter studies (see sweep.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/sweep.h"
#include "ridefrf/text.h"
#include "internal.h"

/* Longest piece of user text quoted in a message. */
#define SWEEP_QUOTE_MAX 60

static const struct {
    const char *name;
    rf_sweep_kind kind;
    rf_key key;
    const char *others;   /* what to sweep on half and full cars */
} derived[] = {
    {"zeta", RF_SWEEP_ZETA, RF_K_CS, "csf or csr"},
    {"mass_ratio", RF_SWEEP_MASS_RATIO, RF_K_MU, "muf or mur"},
    {"stiffness_ratio", RF_SWEEP_STIFFNESS_RATIO, RF_K_KT, "ktf or ktr"},
};
#define NDERIVED (sizeof derived / sizeof derived[0])

static const char *quote(const char *s, char *buf, size_t len)
{
    size_t n = strlen(s);
    if (n <= SWEEP_QUOTE_MAX) snprintf(buf, len, "%s", s);
    else snprintf(buf, len, "%.*s...", SWEEP_QUOTE_MAX, s);
    return buf;
}

/* Strict number over [p, p+n): [+-]digits[.digits][(e|E)[+-]digits]. */
static int parse_number(const char *p, size_t n, double *out)
{
    char buf[64], *end;
    size_t i = 0, digits = 0;
    if (n == 0 || n >= sizeof buf) return 0;
    if (p[i] == '+' || p[i] == '-') i++;
    while (i < n && p[i] >= '0' && p[i] <= '9') { i++; digits++; }
    if (i < n && p[i] == '.') {
        i++;
        while (i < n && p[i] >= '0' && p[i] <= '9') { i++; digits++; }
    }
    if (digits == 0) return 0;
    if (i < n && (p[i] == 'e' || p[i] == 'E')) {
        size_t ed = 0;
        i++;
        if (i < n && (p[i] == '+' || p[i] == '-')) i++;
        while (i < n && p[i] >= '0' && p[i] <= '9') { i++; ed++; }
        if (ed == 0) return 0;
    }
    if (i != n) return 0;
    memcpy(buf, p, n);
    buf[n] = '\0';
    *out = strtod(buf, &end);
    if (!isfinite(*out)) return 0;
    if (*out == 0) *out = 0.0;   /* no -0 */
    return 1;
}

static rf_status unknown_name(rf_model_kind kind, const char *name, size_t len,
                              const char *spec, char *err, size_t errlen)
{
    const char *cand[RF_KEY_COUNT + NDERIVED], *near;
    char q[SWEEP_QUOTE_MAX + 8];
    size_t k, nc = 0;
    for (k = 0; k < RF_KEY_COUNT; k++)
        cand[nc++] = rf_model_key_valid(kind, (rf_key)k) ? rf_model_key_name((rf_key)k) : NULL;
    for (k = 0; k < NDERIVED; k++) cand[nc++] = kind == RF_QUARTER ? derived[k].name : NULL;
    near = rf_text_nearest(name, len, cand, nc);
    rf_errorf(err, errlen, "--param '%s': unknown parameter '%.*s' for a %s model%s%s%s",
              quote(spec, q, sizeof q), (int)len, name, rf_model_kind_name(kind),
              near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
    return RF_EPARSE;
}

rf_status rf_sweep_param_parse(rf_model_kind kind, const char *spec, int log,
                               rf_sweep_param *p, char *err, size_t errlen)
{
    char q[SWEEP_QUOTE_MAX + 8];
    const char *eq, *val;
    size_t klen, k;
    int key;

    if (err && errlen) err[0] = '\0';
    if (!spec || !p || !rf_model_kind_name(kind)) {
        rf_errorf(err, errlen, "--param: invalid argument (NULL or bad model kind)");
        return RF_EINVAL;
    }
    memset(p, 0, sizeof *p);
    quote(spec, q, sizeof q);
    eq = strchr(spec, '=');
    if (!eq || eq == spec) {
        rf_errorf(err, errlen, "--param '%s': expected KEY=v1,v2,... or "
                  "KEY=start:stop:count", q);
        return RF_EPARSE;
    }
    klen = (size_t)(eq - spec);
    if (klen >= RF_NAME_MAX) return unknown_name(kind, spec, klen, spec, err, errlen);
    memcpy(p->name, spec, klen);
    p->name[klen] = '\0';
    if (strcmp(p->name, "model") == 0) {
        rf_errorf(err, errlen, "--param '%s': the model kind cannot be swept", q);
        return RF_EPARSE;
    }
    if (strchr(p->name, ',')) {   /* linked keys */
        const char *n0 = p->name;
        size_t cnt = 0;
        while (1) {
            size_t len = strcspn(n0, ","), j;
            char one[RF_NAME_MAX];
            memcpy(one, n0, len);
            one[len] = '\0';
            key = len ? rf_model_key_find(kind, one) : -1;
            if (key < 0) {
                if (len == 0) {
                    rf_errorf(err, errlen, "--param '%s': empty key in a linked list", q);
                    return RF_EPARSE;
                }
                for (k = 0; k < NDERIVED; k++)
                    if (strcmp(one, derived[k].name) == 0) {
                        rf_errorf(err, errlen, "--param '%s': linked keys are model keys "
                                  "(%s is derived)", q, one);
                        return RF_EPARSE;
                    }
                return unknown_name(kind, one, len, spec, err, errlen);
            }
            if (cnt >= RF_SWEEP_MAX_LINKED) {
                rf_errorf(err, errlen, "--param '%s': at most %d linked keys", q,
                          RF_SWEEP_MAX_LINKED);
                return RF_EPARSE;
            }
            for (j = 0; j < cnt; j++)
                if ((j == 0 ? p->key : p->linked[j - 1]) == (rf_key)key) {
                    rf_errorf(err, errlen, "--param '%s': %s is linked twice", q, one);
                    return RF_EPARSE;
                }
            if (cnt == 0) p->key = (rf_key)key;
            else p->linked[cnt - 1] = (rf_key)key;
            cnt++;
            n0 += len;
            if (*n0 == '\0') break;
            n0++;
        }
        p->kind = RF_SWEEP_KEY;
        p->nlinked = cnt - 1;
    } else if ((key = rf_model_key_find(kind, p->name)) >= 0) {
        p->kind = RF_SWEEP_KEY;
        p->key = (rf_key)key;
    } else {
        for (k = 0; k < NDERIVED; k++)
            if (strcmp(p->name, derived[k].name) == 0) break;
        if (k == NDERIVED) return unknown_name(kind, spec, klen, spec, err, errlen);
        if (kind != RF_QUARTER) {
            rf_errorf(err, errlen, "--param '%s': %s is defined for quarter models "
                      "(on a %s car sweep %s)", q, p->name, rf_model_kind_name(kind),
                      derived[k].others);
            return RF_EPARSE;
        }
        p->kind = derived[k].kind;
        p->key = derived[k].key;
    }

    val = eq + 1;
    if (*val == '\0') {
        rf_errorf(err, errlen, "--param '%s': no values after '='", q);
        return RF_EPARSE;
    }
    if (strchr(val, ':')) {
        const char *c1 = strchr(val, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        double count;
        if (strchr(val, ',') || !c2 || strchr(c2 + 1, ':') ||
            !parse_number(val, (size_t)(c1 - val), &p->start) ||
            !parse_number(c1 + 1, (size_t)(c2 - c1 - 1), &p->stop) ||
            !parse_number(c2 + 1, strlen(c2 + 1), &count)) {
            rf_errorf(err, errlen, "--param '%s': expected KEY=start:stop:count "
                      "with finite numbers", q);
            return RF_EPARSE;
        }
        if (count != floor(count) || count < 1 || count > (double)RF_SWEEP_MAX_COUNT) {
            rf_errorf(err, errlen, "--param '%s': count must be a whole number from 1 "
                      "to %u", q, RF_SWEEP_MAX_COUNT);
            return RF_EPARSE;
        }
        if (log && !(p->start > 0 && p->stop > 0)) {
            rf_errorf(err, errlen, "--param '%s': --log needs start and stop > 0", q);
            return RF_EPARSE;
        }
        p->range = 1;
        p->log = log != 0;
        p->count = (size_t)count;
        return RF_OK;
    }
    while (1) {
        size_t len = strcspn(val, ",");
        if (p->count >= RF_SWEEP_MAX_LIST) {
            rf_errorf(err, errlen, "--param '%s': at most %d listed values (use "
                      "start:stop:count)", q, RF_SWEEP_MAX_LIST);
            return RF_EPARSE;
        }
        if (!parse_number(val, len, &p->list[p->count])) {
            rf_errorf(err, errlen, "--param '%s': value %zu ('%.*s') is not a finite "
                      "number", q, p->count + 1, (int)(len < 40 ? len : 40), val);
            return RF_EPARSE;
        }
        p->count++;
        val += len;
        if (*val == '\0') break;
        val++;   /* the comma; an empty value after it fails above */
    }
    return RF_OK;
}

double rf_sweep_param_value(const rf_sweep_param *p, size_t i)
{
    double t;
    if (!p || i >= p->count) return NAN;
    if (!p->range) return p->list[i];
    if (i == 0) return p->start;
    if (i + 1 == p->count) return p->stop;
    t = (double)i / (double)(p->count - 1);
    if (p->log) return p->start * pow(p->stop / p->start, t);
    return p->start + (p->stop - p->start) * t;
}

rf_status rf_sweep_init(rf_sweep *s, rf_model_kind kind, const char *const *specs,
                        size_t nspec, int log, char *err, size_t errlen)
{
    size_t j;
    rf_status st;
    if (err && errlen) err[0] = '\0';
    if (!s || !specs || nspec == 0 || nspec > RF_SWEEP_MAX_PARAM) {
        rf_errorf(err, errlen, "--param: give one or two parameters");
        return s && specs ? RF_EPARSE : RF_EINVAL;
    }
    s->np = nspec;
    s->npoints = 1;
    for (j = 0; j < nspec; j++) {
        if (!specs[j]) return RF_EINVAL;
        st = rf_sweep_param_parse(kind, specs[j], log, &s->p[j], err, errlen);
        if (st != RF_OK) return st;
    }
    if (nspec == 2) {
        const rf_sweep_param *a = &s->p[0], *b = &s->p[1];
        size_t ia, ib;
        for (ia = 0; ia <= a->nlinked; ia++)
            for (ib = 0; ib <= b->nlinked; ib++) {
                rf_key ka = ia ? a->linked[ia - 1] : a->key, kb = ib ? b->linked[ib - 1] : b->key;
                if ((ia || ib) && ka == kb) {
                    rf_errorf(err, errlen, "--param: %s is swept by both %s and %s",
                              rf_model_key_name(ka), a->name, b->name);
                    return RF_EPARSE;
                }
            }
        if (a->key == b->key) {
            if (strcmp(a->name, b->name) == 0)
                rf_errorf(err, errlen, "--param: %s is swept twice", a->name);
            else
                rf_errorf(err, errlen, "--param: %s sets %s, which --param %s also sweeps",
                          a->kind == RF_SWEEP_KEY ? b->name : a->name,
                          rf_model_key_name(a->key),
                          a->kind == RF_SWEEP_KEY ? a->name : b->name);
            return RF_EPARSE;
        }
        if (a->count > RF_SWEEP_MAX_COUNT / b->count) {
            rf_errorf(err, errlen, "--param: %zu x %zu grid points is more than %u",
                      a->count, b->count, RF_SWEEP_MAX_COUNT);
            return RF_EPARSE;
        }
    }
    for (j = 0; j < nspec; j++) s->npoints *= s->p[j].count;
    return RF_OK;
}

/* Set the key of p from value v and the point's other keys. */
static int apply(rf_model *m, const rf_sweep_param *p, double v, char *why, size_t len)
{
    double *x = m->v;
    size_t i;
    switch (p->kind) {
    case RF_SWEEP_KEY:
        for (i = 0; i < p->nlinked; i++) {
            rf_key k = p->linked[i];
            x[k] = x[p->key] != 0 ? x[k] * (v / x[p->key]) : v;
            m->set[k] = 1;
        }
        x[p->key] = v;
        break;
    case RF_SWEEP_ZETA:
        if (!(v >= 0)) {
            rf_errorf(why, len, "must be >= 0 (it sets cs = 2 zeta sqrt(ks ms))");
            return 0;
        }
        x[RF_K_CS] = 2.0 * v * sqrt(x[RF_K_KS] * x[RF_K_MS]);
        break;
    case RF_SWEEP_MASS_RATIO:
        if (!(v > 0)) {
            rf_errorf(why, len, "must be > 0 (it sets mu = ms/mass_ratio)");
            return 0;
        }
        x[RF_K_MU] = x[RF_K_MS] / v;
        break;
    case RF_SWEEP_STIFFNESS_RATIO:
        if (!(v > 0)) {
            rf_errorf(why, len, "must be > 0 (it sets kt = stiffness_ratio ks)");
            return 0;
        }
        x[RF_K_KT] = v * x[RF_K_KS];
        break;
    }
    m->set[p->key] = 1;
    return 1;
}

rf_status rf_sweep_point(const rf_sweep *s, const rf_model *base, const char *source,
                         size_t idx, rf_model *out, double *values, char *err,
                         size_t errlen)
{
    double v[RF_SWEEP_MAX_PARAM];
    char what[160], why[256], msg[512];
    size_t j, rest = idx, pass;
    int n = 0;

    if (err && errlen) err[0] = '\0';
    if (!s || !base || !out || s->np == 0 || s->np > RF_SWEEP_MAX_PARAM ||
        idx >= s->npoints) {
        rf_errorf(err, errlen, "sweep: invalid argument (NULL or point out of range)");
        return RF_EINVAL;
    }
    for (j = s->np; j-- > 0;) {
        v[j] = rf_sweep_param_value(&s->p[j], rest % s->p[j].count);
        rest /= s->p[j].count;
    }
    for (j = 0; j < s->np && n >= 0 && (size_t)n < sizeof what; j++)
        n += snprintf(what + n, sizeof what - (size_t)n, "%s%s = %.12g", j ? ", " : "",
                      s->p[j].name, v[j]);
    *out = *base;
    /* model keys first, derived parameters after, so that zeta sees the
     * point's ks and ms */
    for (pass = 0; pass < 2; pass++)
        for (j = 0; j < s->np; j++) {
            if ((s->p[j].kind != RF_SWEEP_KEY) != (pass == 1)) continue;
            if (!apply(out, &s->p[j], v[j], why, sizeof why)) {
                rf_errorf(err, errlen, "%s: %s %s", what, s->p[j].name, why);
                return RF_EPARSE;
            }
        }
    if (rf_model_validate(out, source, msg, sizeof msg) != RF_OK) {
        rf_errorf(err, errlen, "%s: %s", what, msg);
        return RF_EPARSE;
    }
    if (values)
        for (j = 0; j < s->np; j++) values[j] = v[j];
    return RF_OK;
}

rf_status rf_sweep_shard(size_t total, size_t i, size_t n, size_t *begin, size_t *end)
{
    size_t q, r, k;
    if (!begin || !end || n == 0 || i < 1 || i > n) return RF_EINVAL;
    q = total / n;
    r = total % n;
    k = i - 1;
    /* the first r shards hold q + 1 items; no product can overflow */
    *begin = k * q + (k < r ? k : r);
    *end = *begin + q + (k < r ? 1u : 0u);
    return RF_OK;
}

static int whole(const char *p, size_t n, size_t *out)
{
    size_t i, v = 0;
    if (n == 0 || n > 10) return 0;
    for (i = 0; i < n; i++) {
        if (p[i] < '0' || p[i] > '9') return 0;
        v = v * 10 + (size_t)(p[i] - '0');
    }
    *out = v;
    return 1;
}

rf_status rf_sweep_shard_parse(const char *text, size_t *i, size_t *n, char *err,
                               size_t errlen)
{
    char q[SWEEP_QUOTE_MAX + 8];
    const char *slash;
    size_t a, b;
    if (err && errlen) err[0] = '\0';
    if (!text || !i || !n) return RF_EINVAL;
    quote(text, q, sizeof q);
    slash = strchr(text, '/');
    if (!slash || !whole(text, (size_t)(slash - text), &a) ||
        !whole(slash + 1, strlen(slash + 1), &b)) {
        rf_errorf(err, errlen, "--shard '%s': expected i/n, whole numbers, shard i "
                  "(1-based) of n", q);
        return RF_EPARSE;
    }
    if (b < 1 || b > RF_SWEEP_MAX_SHARDS) {
        rf_errorf(err, errlen, "--shard '%s': n must be from 1 to %u", q,
                  RF_SWEEP_MAX_SHARDS);
        return RF_EPARSE;
    }
    if (a < 1 || a > b) {
        rf_errorf(err, errlen, "--shard '%s': i must be from 1 to %zu (shards are "
                  "numbered from 1)", q, b);
        return RF_EPARSE;
    }
    *i = a;
    *n = b;
    return RF_OK;
}

rf_status rf_sweep_modes(const rf_system *s, rf_mode *body, rf_mode *hop)
{
    rf_mode md[RF_MAX_MODE];
    size_t nm = 0, k, i, nb;
    int have_body = 0, have_hop = 0;
    rf_status st;

    if (!s || !body || !hop) return RF_EINVAL;
    memset(body, 0, sizeof *body);
    body->fn_hz = body->fd_hz = body->zeta = NAN;
    *hop = *body;
    st = rf_modal_analyze(s, 1, md, &nm);
    if (st != RF_OK) return st;
    nb = rf_system_body_dofs(s);
    for (k = 0; k < nm && !(have_body && have_hop); k++) {
        double eb = 0, ew = 0;
        if (!(md[k].fd_hz > 0)) continue;
        for (i = 0; i < s->n; i++) {
            double e = s->m[i * s->n + i] * creal(md[k].shape[i] * conj(md[k].shape[i]));
            if (i < nb || i >= nb + s->nw) eb += e;   /* the seat rides on the body */
            else ew += e;
        }
        if (!(eb + ew > 0)) continue;
        if (eb > ew && !have_body) {
            *body = md[k];
            have_body = 1;
        } else if (eb < ew && !have_hop) {
            *hop = md[k];
            have_hop = 1;
        }
    }
    return RF_OK;
}
