/* ridefrf — model updating from time-series records (method in update.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/diag_util.h"
#include "diagnose/lm.h"
#include "ridefrf/parallel.h"
#include "ridefrf/simulate.h"
#include "ridefrf/update.h"

/* Records shorter than this cannot hold a transient and a response. */
#define MIN_SAMPLES 64
/* Time blocks of a single record for validation (alternate blocks). */
#define SINGLE_BLOCKS 8
#define LM_MAX_ITER 60
#define LM_TOL 1e-10      /* relative loss change that ends the iteration */
#define LM_LAMBDA_MAX 1e12
#define FD_STEP 1e-5      /* finite-difference step in the fit variables */
#define GAIN_ID (-1)

typedef struct {
    const rf_model *base;
    const rf_record *rec;
    size_t nrec;
    size_t np;                      /* fitted parameters (keys) */
    int key[RF_UPDATE_MAX_PARAMS];  /* rf_key of each */
    double ref[RF_UPDATE_MAX_PARAMS];   /* file value (log) or scale (linear) */
    int lin[RF_UPDATE_MAX_PARAMS];  /* 1: value = ref·θ from 0 */
    double lo[RF_UPDATE_MAX_PARAMS], hi[RF_UPDATE_MAX_PARAMS];
    int has_act;
    double *a, *b;                  /* per record: road part, actuator part */
    size_t *aoff;                   /* offset of record r in a, b */
    size_t nres;                    /* length of a training residual vector */
} fitctx;

size_t rf_update_fold(size_t nrec, size_t ns, size_t r, size_t k)
{
    if (nrec > 1) return r;
    return (k * SINGLE_BLOCKS / ns) % 2;
}

size_t rf_update_nfolds(size_t nrec)
{
    return nrec > 1 ? nrec : 2;
}

static size_t fold_of(const fitctx *c, size_t r, size_t k)
{
    return rf_update_fold(c->nrec, c->rec[r].ns, r, k);
}

static size_t nfolds(const fitctx *c)
{
    return rf_update_nfolds(c->nrec);
}

rf_update_options rf_update_options_default(void)
{
    rf_update_options o;
    memset(&o, 0, sizeof o);
    return o;
}

static void model_at(const fitctx *c, const double *th, rf_model *m)
{
    size_t i;
    *m = *c->base;
    for (i = 0; i < c->np; i++) {
        m->v[c->key[i]] = c->lin[i] ? c->ref[i] * th[i] : c->ref[i] * exp(th[i]);
        m->set[c->key[i]] = 1;
    }
}

static rf_status force_vector(const rf_system *s, size_t wheel, double *f)
{
    rf_input in;
    char name[RF_NAME_MAX + 10];
    if (s->nw == 1) strcpy(name, "actuator");
    else snprintf(name, sizeof name, "actuator_%s", s->wheel[wheel]);
    if (rf_system_input(s, name, 0, &in) != RF_OK) return RF_EINVAL;
    rf_input_force_vector(s, &in, f);
    return RF_OK;
}

/* Road part a and actuator part b (unit gain) of record r's outputs. */
static rf_status sim_parts(const rf_model *m, const rf_record *r, double *a, double *b)
{
    rf_system s;
    rf_sim_plan p;
    rf_output o[RF_UPDATE_MAX_OUT];
    double f[RF_MAX_DOF];
    size_t j;
    rf_status st;
    if (rf_system_assemble(m, &s) != RF_OK) return RF_EINVAL;
    for (j = 0; j < r->nout; j++)
        if (rf_system_output(&s, r->out[j], &o[j]) != RF_OK) return RF_EINVAL;
    if (r->act && (st = force_vector(&s, r->act_wheel, f)) != RF_OK) return st;
    if ((st = rf_sim_plan_make(&s, r->act ? f : NULL, r->dt_s, &p)) != RF_OK) return st;
    if ((st = rf_sim_run(&p, &s, r->u, NULL, r->x0, NULL, r->ns, o, r->nout, a)) != RF_OK)
        return st;
    if (r->act && b)
        return rf_sim_run(&p, &s, NULL, r->act, NULL, NULL, r->ns, o, r->nout, b);
    return RF_OK;
}

static double rms(const double *y, size_t n)
{
    double s = 0;
    size_t k;
    for (k = 0; k < n; k++) s += y[k] * y[k];
    return sqrt(s / (double)(n ? n : 1));
}

/* Sums over the samples of record r, output j, in set `want` of fold f
 * (f = SIZE_MAX: every sample; train = 1: the samples outside the fold). */
typedef struct { double n, y, a, b, yy, ya, yb, aa, ab, bb; } sums;

static int in_set(const fitctx *c, size_t r, size_t k, size_t f, int train)
{
    if (f == SIZE_MAX) return 1;
    return (fold_of(c, r, k) == f) != (train != 0);
}

static sums gather(const fitctx *c, size_t r, size_t j, size_t f, int train)
{
    const rf_record *R = &c->rec[r];
    const double *y = R->y[j], *a = c->a + c->aoff[r] + j * R->ns;
    const double *b = c->has_act && R->act ? c->b + c->aoff[r] + j * R->ns : NULL;
    sums s;
    size_t k;
    memset(&s, 0, sizeof s);
    for (k = 0; k < R->ns; k++) {
        double bk;
        if (!in_set(c, r, k, f, train)) continue;
        bk = b ? b[k] : 0.0;
        s.n += 1; s.y += y[k]; s.a += a[k]; s.b += bk;
        s.yy += y[k] * y[k]; s.ya += y[k] * a[k]; s.yb += y[k] * bk;
        s.aa += a[k] * a[k]; s.ab += a[k] * bk; s.bb += bk * bk;
    }
    return s;
}

/* Weight of record r, output j: 1/(samples · RMS²) over the whole record. */
static double weight(const fitctx *c, size_t r, size_t j, double n)
{
    double v = rms(c->rec[r].y[j], c->rec[r].ns);
    return n > 0 && v > 0 ? 1.0 / (n * v * v) : 0.0;
}

/* Loss Σ w·|y − a − g b − offset|² over set (f, train), with the offsets
 * eliminated and the gain eliminated too when *g is NaN on entry (then set). */
static double loss_of(const fitctx *c, size_t f, int train, double *g)
{
    double num = 0, den = 0, loss = 0, gg;
    size_t r, j;
    if (isnan(*g)) {
        for (r = 0; r < c->nrec; r++)
            for (j = 0; j < c->rec[r].nout; j++) {
                sums s = gather(c, r, j, f, train);
                double w = weight(c, r, j, s.n);
                if (s.n == 0) continue;
                /* centred: <y−a, b> − n·mean(y−a)·mean(b) */
                num += w * ((s.yb - s.ab) - (s.y - s.a) * s.b / s.n);
                den += w * (s.bb - s.b * s.b / s.n);
            }
        *g = den > 0 ? num / den : 1.0;
    }
    gg = *g;
    for (r = 0; r < c->nrec; r++)
        for (j = 0; j < c->rec[r].nout; j++) {
            sums s = gather(c, r, j, f, train);
            double w = weight(c, r, j, s.n), e2, em;
            if (s.n == 0) continue;
            /* Σ(y − a − g b)² − n·mean² */
            e2 = s.yy + s.aa + gg * gg * s.bb - 2 * s.ya - 2 * gg * s.yb + 2 * gg * s.ab;
            em = (s.y - s.a - gg * s.b) / s.n;
            loss += w * (e2 - s.n * em * em);
        }
    return loss;
}

static rf_status simulate_all(fitctx *c, const double *th)
{
    rf_model m;
    size_t r;
    rf_status st;
    model_at(c, th, &m);
    if (rf_model_validate(&m, NULL, NULL, 0) != RF_OK) return RF_EINVAL;
    for (r = 0; r < c->nrec; r++)
        if ((st = sim_parts(&m, &c->rec[r], c->a + c->aoff[r],
                            c->has_act ? c->b + c->aoff[r] : NULL)) != RF_OK)
            return st;
    return RF_OK;
}

/* Weighted residual vector over set (f, train) for gain g, offsets removed. */
static void residual_vec(const fitctx *c, size_t f, int train, double g, double *res)
{
    size_t r, j, k, n = 0;
    for (r = 0; r < c->nrec; r++)
        for (j = 0; j < c->rec[r].nout; j++) {
            const rf_record *R = &c->rec[r];
            sums s = gather(c, r, j, f, train);
            const double *y = R->y[j], *a = c->a + c->aoff[r] + j * R->ns;
            const double *b = c->has_act && R->act ? c->b + c->aoff[r] + j * R->ns : NULL;
            double sw = sqrt(weight(c, r, j, s.n)), off;
            if (s.n == 0) continue;
            off = (s.y - s.a - g * s.b) / s.n;
            for (k = 0; k < R->ns; k++)
                if (in_set(c, r, k, f, train))
                    res[n++] = sw * (y[k] - a[k] - (b ? g * b[k] : 0.0) - off);
        }
}

static size_t count_set(const fitctx *c, size_t f, int train)
{
    size_t r, k, n = 0;
    for (r = 0; r < c->nrec; r++)
        for (k = 0; k < c->rec[r].ns; k++)
            if (in_set(c, r, k, f, train)) n += c->rec[r].nout;
    return n;
}


/* The gain eliminated on the training set of fold f for the simulation in
 * c (0 without an actuator record: no actuator part). */
static double gain_at(const fitctx *c, size_t f)
{
    double g = c->has_act ? NAN : 0.0;
    if (c->has_act) loss_of(c, f, 1, &g);
    return g;
}

/* Jacobian of the training residual of fold f at th (columns of length n):
 * keys by forward differences with the gain held at its value at th; with
 * an actuator record the gain column last. r0 receives the residual at th. */
static rf_status jacobian(fitctx *c, const double *th, size_t f, double *J, double *r0, size_t n)
{
    double t2[RF_UPDATE_MAX_PARAMS] = {0}, g;
    size_t i, k;
    rf_status st;
    if ((st = simulate_all(c, th)) != RF_OK) return st;
    g = gain_at(c, f);
    residual_vec(c, f, 1, g, r0);
    if (c->has_act) {
        /* d res / d g = −sw·(b − mean b): the difference of two residuals */
        residual_vec(c, f, 1, g + 1.0, J + c->np * n);
        for (k = 0; k < n; k++) J[c->np * n + k] -= r0[k];
    }
    for (i = 0; i < c->np; i++) {
        double h = FD_STEP * (c->lin[i] ? fmax(1.0, fabs(th[i])) : 1.0);
        memcpy(t2, th, c->np * sizeof *th);
        if (t2[i] + h > c->hi[i]) h = -h;
        t2[i] += h;
        if ((st = simulate_all(c, t2)) != RF_OK) return st;
        residual_vec(c, f, 1, g, J + i * n);
        for (k = 0; k < n; k++) J[i * n + k] = (J[i * n + k] - r0[k]) / h;
    }
    return simulate_all(c, th);
}

/* The LM problem of one fold's training set (rf_lm_run's callbacks). */
typedef struct {
    fitctx *c;
    size_t f;
} fold_fit;

static rf_status fold_jacobian(void *ctx, const double *th, double *J, double *r0)
{
    fold_fit *x = ctx;
    return jacobian(x->c, th, x->f, J, r0, count_set(x->c, x->f, 1));
}

static rf_status fold_loss(void *ctx, const double *th, double *loss)
{
    fold_fit *x = ctx;
    double g = x->c->has_act ? NAN : 0.0;
    rf_status st = simulate_all(x->c, th);
    if (st == RF_OK) *loss = loss_of(x->c, x->f, 1, &g);
    return st;
}

/* Levenberg–Marquardt on the training set of fold f (SIZE_MAX: all data),
 * the gain eliminated at each step. th in/out; returns the training loss;
 * *g the gain (1 without actuator). */
static double lm_fit(fitctx *c, double *th, size_t f, double *g, size_t *iters, int *conv,
                     rf_status *status)
{
    fold_fit x = {.c = c, .f = f};
    /* col NULL: the gain's column (last) is past θ */
    rf_lm_problem p = {.m = c->np, .q = c->np ? c->np + (c->has_act ? 1 : 0) : 0, .col = NULL,
                       .lo = c->lo, .hi = c->hi, .n = count_set(c, f, 1),
                       .max_iter = LM_MAX_ITER, .tol = LM_TOL, .lambda_max = LM_LAMBDA_MAX,
                       .jacobian = fold_jacobian, .loss = fold_loss, .ctx = &x};
    double loss = rf_lm_run(&p, th, iters, conv, status);
    if (!isfinite(loss) && *status != RF_OK) return INFINITY;
    simulate_all(c, th);
    *g = c->has_act ? gain_at(c, f) : 1.0;
    return loss;
}

static int key_candidate(const rf_model *m, rf_key k, double *ref, int *lin)
{
    static const struct { rf_key k, scale; } zero_ok[] = {
        {RF_K_CT, RF_K_CS}, {RF_K_CTF, RF_K_CSF}, {RF_K_CTR, RF_K_CSR},
        {RF_K_KARBF, RF_K_KSF}, {RF_K_KARBR, RF_K_KSR}};
    size_t i;
    if (!rf_model_key_valid(m->kind, k)) return 0;
    if (m->v[k] > 0) { *ref = m->v[k]; *lin = 0; return 1; }
    for (i = 0; i < sizeof zero_ok / sizeof *zero_ok; i++)
        if (zero_ok[i].k == k && m->v[zero_ok[i].scale] > 0) {
            /* from 0, in steps of a tenth of the axle's damper (or spring) */
            *ref = 0.1 * m->v[zero_ok[i].scale];
            *lin = 1;
            return 1;
        }
    return 0;
}

static void set_params(fitctx *c, const rf_update_param *all, const size_t *idx, size_t np)
{
    size_t i;
    c->np = 0;
    for (i = 0; i < np; i++) {
        const rf_update_param *q = &all[idx[i]];
        int lin = 0;
        double ref = 0;
        if (q->key < 0) continue;
        key_candidate(c->base, (rf_key)q->key, &ref, &lin);
        c->key[c->np] = q->key;
        c->ref[c->np] = ref;
        c->lin[c->np] = lin;
        c->lo[c->np] = lin ? 0.0 : -log(RF_UPDATE_RANGE);
        c->hi[c->np] = lin ? 10.0 * RF_UPDATE_RANGE : log(RF_UPDATE_RANGE);
        c->np++;
    }
}

/* Validation loss of the parameter set idx: fit on each fold's training
 * part, evaluate on its validation part. */
static double cv_loss(fitctx *c, const rf_update_param *all, const size_t *idx, size_t np,
                      size_t *iters, rf_status *st)
{
    size_t f, nf = nfolds(c);
    double total = 0;
    for (f = 0; f < nf; f++) {
        double th[RF_UPDATE_MAX_PARAMS] = {0}, g;
        int conv;
        set_params(c, all, idx, np);
        lm_fit(c, th, f, &g, iters, &conv, st);
        if (*st != RF_OK) return INFINITY;
        total += loss_of(c, f, 0, &g);   /* gain from the training part */
    }
    return total;
}

/* Sensor noise of a record column as a loss contribution σ²/RMS²
 * (rf_diag_noise_sigma). */
static double noise_share(const double *y, size_t n)
{
    double v = rms(y, n), sigma = rf_diag_noise_sigma(y, n);
    return v > 0 ? sigma * sigma / (v * v) : 0;
}

/* QR with column pivoting of the keys' Jacobian (gain first, forced):
 * marks the keys that the data cannot determine. */
static rf_status identifiable(fitctx *c, rf_update_param *all, size_t nall)
{
    size_t idx[RF_UPDATE_MAX_PARAMS], i, j, k, n, q, used[RF_UPDATE_MAX_PARAMS] = {0};
    double th[RF_UPDATE_MAX_PARAMS] = {0}, *J, *r0, norm0[RF_UPDATE_MAX_PARAMS] = {0};
    rf_status st;
    for (i = 0; i < nall; i++) idx[i] = i;
    set_params(c, all, idx, nall);
    n = count_set(c, SIZE_MAX, 1);
    q = c->np + (c->has_act ? 1 : 0);
    J = calloc(n * (q ? q : 1), sizeof *J);
    r0 = calloc(n, sizeof *r0);
    if (!J || !r0) { free(J); free(r0); return RF_ENOMEM; }
    if ((st = jacobian(c, th, SIZE_MAX, J, r0, n)) != RF_OK) goto done;
    for (i = 0; i < q; i++) {
        double s = 0;
        for (k = 0; k < n; k++) s += J[i * n + k] * J[i * n + k];
        norm0[i] = sqrt(s);
    }
    for (j = 0; j < q; j++) {
        size_t best = q;
        double bn = -1;
        int pass;
        if (j == 0 && c->has_act) best = c->np;   /* the gain goes first */
        else   /* the body mass last: what a scale ambiguity leaves at the file value */
            for (pass = 0; pass < 2 && !(bn >= RF_UPDATE_COLLINEAR); pass++)
                for (i = 0; i < c->np; i++) {
                    double s = 0;
                    if (used[i] || (c->key[i] == RF_K_MS) != (pass == 1)) continue;
                    for (k = 0; k < n; k++) s += J[i * n + k] * J[i * n + k];
                    s = norm0[i] > 0 ? sqrt(s) / norm0[i] : 0;
                    if (s > bn) { bn = s; best = i; }
                }
        if (best == q) break;
        if (best < c->np && bn < RF_UPDATE_COLLINEAR) break;   /* the rest: not determined */
        used[best] = 1;
        {   /* orthogonalise the remaining columns against this one */
            double nb = 0;
            for (k = 0; k < n; k++) nb += J[best * n + k] * J[best * n + k];
            if (nb > 0)
                for (i = 0; i < q; i++) {
                    double d = 0;
                    if (used[i]) continue;
                    for (k = 0; k < n; k++) d += J[i * n + k] * J[best * n + k];
                    for (k = 0; k < n; k++) J[i * n + k] -= d / nb * J[best * n + k];
                }
        }
    }
    {
        size_t pi = 0;
        for (i = 0; i < nall; i++) {
            if (all[i].key < 0) continue;
            all[i].state = used[pi] ? RF_UP_UNCHANGED : RF_UP_FIXED;
            pi++;
        }
    }
done:
    free(J);
    free(r0);
    return st;
}

static void ctx_free(fitctx *c)
{
    free(c->a);
    free(c->b);
    free(c->aoff);
}

static rf_status ctx_init(fitctx *c, const rf_model *m, const rf_record *rec, size_t nrec)
{
    size_t r, total = 0;
    memset(c, 0, sizeof *c);
    c->base = m;
    c->rec = rec;
    c->nrec = nrec;
    for (r = 0; r < nrec; r++) {
        if (rec[r].nout == 0 || rec[r].ns < MIN_SAMPLES || !(rec[r].dt_s > 0)) return RF_EINVAL;
        if (rec[r].act) c->has_act = 1;
        total += rec[r].nout * rec[r].ns;
    }
    c->a = malloc(total * sizeof *c->a);
    c->b = calloc(total, sizeof *c->b);
    c->aoff = malloc(nrec * sizeof *c->aoff);
    if (!c->a || !c->b || !c->aoff) return RF_ENOMEM;
    for (r = 0, total = 0; r < nrec; r++) {
        c->aoff[r] = total;
        total += rec[r].nout * rec[r].ns;
    }
    return RF_OK;
}

/* Fit contexts for the threads of a pool: ws[0] is the caller's, the
 * others own their simulation buffers. */
typedef struct {
    rf_parallel *pool;
    fitctx *ws;
    unsigned n;
} fit_pool;

static void pool_free(fit_pool *p)
{
    unsigned t;
    for (t = 1; p->ws && t < p->n; t++) ctx_free(&p->ws[t]);
    free(p->ws);
    rf_parallel_free(p->pool);
    memset(p, 0, sizeof *p);
}

static rf_status pool_init(fit_pool *p, fitctx *c, unsigned threads)
{
    unsigned t;
    rf_status st = RF_OK;
    memset(p, 0, sizeof *p);
    p->pool = rf_parallel_alloc(threads);
    p->n = rf_parallel_threads(p->pool);
    if (!(p->ws = calloc(p->n, sizeof *p->ws))) { p->n = 0; return RF_ENOMEM; }
    p->ws[0] = *c;
    for (t = 1; t < p->n && st == RF_OK; t++) st = ctx_init(&p->ws[t], c->base, c->rec, c->nrec);
    return st;
}

/* One forward-selection candidate: the selected terms and cand[index]. */
typedef struct {
    fitctx *ws;
    const rf_update_param *all;
    const size_t *sel, *cand;
    size_t nsel;
    double *loss;
    size_t *iters;
    rf_status *st;
} sel_jobs;

static int sel_job(void *ctx, size_t index, unsigned thread)
{
    sel_jobs *x = ctx;
    size_t s[RF_UPDATE_MAX_PARAMS];
    memcpy(s, x->sel, x->nsel * sizeof *s);
    s[x->nsel] = x->cand[index];
    x->iters[index] = 0;
    x->loss[index] = cv_loss(&x->ws[thread], x->all, s, x->nsel + 1, &x->iters[index],
                             &x->st[index]);
    return x->st[index] != RF_OK;
}

rf_status rf_update_fit(const rf_model *m, const rf_record *rec, size_t nrec,
                        const rf_update_options *opt, rf_update_result *res,
                        rf_model *fitted)
{
    fitctx c;
    fit_pool pool = {NULL, NULL, 0};
    rf_update_options o = opt ? *opt : rf_update_options_default();
    rf_update_param *all;
    size_t r, j, nall = 0, sel[RF_UPDATE_MAX_PARAMS] = {0}, nsel = 0;
    rf_status st = RF_OK;
    double cur;
    int kk;
    if (!m || !rec || nrec == 0 || !res || !fitted) return RF_EINVAL;
    memset(res, 0, sizeof *res);
    if ((st = ctx_init(&c, m, rec, nrec)) != RF_OK) goto out;
    /* candidates: the keys of the model (or the requested ones), then the gain */
    all = res->p;
    for (kk = 0; kk < RF_KEY_COUNT; kk++) {
        double ref;
        int lin;
        const char *nm = rf_model_key_name((rf_key)kk);
        if (!key_candidate(m, (rf_key)kk, &ref, &lin)) continue;
        if (o.candidates) {
            size_t i, found = 0;
            for (i = 0; i < o.ncandidates; i++) found |= strcmp(o.candidates[i], nm) == 0;
            if (!found) continue;
        }
        snprintf(all[nall].name, RF_NAME_MAX, "%s", nm);
        all[nall].key = kk;
        all[nall].file_value = all[nall].value = m->v[kk];
        all[nall].sigma = NAN;
        nall++;
    }
    if (c.has_act) {
        snprintf(all[nall].name, RF_NAME_MAX, "actuator_gain");
        all[nall].key = GAIN_ID;
        all[nall].file_value = 1.0;
        all[nall].sigma = NAN;
        nall++;
    }
    res->nparam = nall;
    if ((st = identifiable(&c, all, nall)) != RF_OK) goto out;
    /* noise floor and the bare model */
    for (r = 0; r < nrec; r++)
        for (j = 0; j < rec[r].nout; j++) res->noise_loss += noise_share(rec[r].y[j], rec[r].ns);
    {
        double g = c.has_act ? NAN : 1.0;
        set_params(&c, all, sel, 0);
        if ((st = simulate_all(&c, NULL)) != RF_OK) goto out;
        if (!c.has_act) g = 0.0;
        res->loss_before = loss_of(&c, SIZE_MAX, 1, &g);
    }
    cur = cv_loss(&c, all, sel, 0, &res->iterations, &st);
    res->val_loss_before = cur;
    if (st != RF_OK) goto out;
    /* forward selection, one term at a time, the candidates on the pool */
    if ((st = pool_init(&pool, &c, o.threads)) != RF_OK) goto out;
    for (;;) {
        size_t best = nall, i, ncand = 0, cand[RF_UPDATE_MAX_PARAMS], it[RF_UPDATE_MAX_PARAMS];
        double bl = INFINITY, l[RF_UPDATE_MAX_PARAMS];
        rf_status sts[RF_UPDATE_MAX_PARAMS];
        sel_jobs x;
        if (o.max_terms && nsel >= o.max_terms) break;
        for (i = 0; i < nall; i++) {
            size_t t;
            int dup = 0;
            if (all[i].key < 0 || all[i].state == RF_UP_FIXED) continue;
            for (t = 0; t < nsel; t++) dup |= sel[t] == i;
            if (!dup) cand[ncand++] = i;
        }
        x.ws = pool.ws;
        x.all = all;
        x.sel = sel;
        x.nsel = nsel;
        x.cand = cand;
        x.loss = l;
        x.iters = it;
        x.st = sts;
        rf_parallel_run(pool.pool, ncand, sel_job, &x);
        for (i = 0; i < ncand; i++) {
            res->iterations += it[i];
            if ((st = sts[i]) != RF_OK) goto out;
            if (l[i] < bl) { bl = l[i]; best = cand[i]; }
        }
        if (best == nall || !(bl < (1 - RF_UPDATE_MIN_GAIN) * cur)) break;
        sel[nsel++] = best;
        cur = bl;
    }
    res->val_loss_after = cur;
    /* final fit on every record */
    {
        double th[RF_UPDATE_MAX_PARAMS] = {0}, g, *J, *r0;
        double cov[RF_UPDATE_MAX_PARAMS * RF_UPDATE_MAX_PARAMS];
        size_t n, q, i, t;
        int conv;
        set_params(&c, all, sel, nsel);
        res->loss_after = lm_fit(&c, th, SIZE_MAX, &g, &res->iterations, &conv, &st);
        if (st != RF_OK) goto out;
        res->converged = conv;
        res->gain = g;
        model_at(&c, th, fitted);
        /* standard errors */
        n = count_set(&c, SIZE_MAX, 1);
        q = c.np + (c.has_act ? 1 : 0);
        J = calloc(n * (q ? q : 1), sizeof *J);
        r0 = calloc(n, sizeof *r0);
        if (!J || !r0) { free(J); free(r0); st = RF_ENOMEM; goto out; }
        if (q && (st = jacobian(&c, th, SIZE_MAX, J, r0, n)) == RF_OK &&
            (st = rf_lm_covariance(J, r0, n, q, cov)) == RF_OK) {
            for (i = 0; i < c.np; i++) {
                size_t pi;
                for (pi = 0; pi < nall; pi++)
                    if (all[pi].key == c.key[i]) break;
                all[pi].value = fitted->v[c.key[i]];
                all[pi].sigma = sqrt(cov[i * q + i]) * (c.lin[i] ? c.ref[i] : all[pi].value);
                rf_lm_param_state(&all[pi], rf_lm_at_bound(th[i], c.lo[i], c.hi[i]),
                                  c.lin[i] ? c.ref[i] : 0);
            }
            if (c.has_act) {
                rf_update_param *gp = &all[nall - 1];
                gp->value = g;
                gp->sigma = sqrt(cov[c.np * q + c.np]);
                rf_lm_param_state(gp, 0, 1.0);
            }
        }
        free(J);
        free(r0);
        if (st != RF_OK) goto out;
        /* importance: the loss with the term back at its file value */
        for (i = 0; i < nall; i++) {
            double t2[RF_UPDATE_MAX_PARAMS], gg = all[i].key < 0 ? 1.0 : g, l;
            size_t pi = c.np;
            if (all[i].state != RF_UP_FOUND && all[i].state != RF_UP_AT_BOUND) continue;
            memcpy(t2, th, c.np * sizeof *th);
            for (t = 0; t < c.np; t++)
                if (c.key[t] == all[i].key) pi = t;
            if (pi < c.np) t2[pi] = 0;
            if ((st = simulate_all(&c, t2)) != RF_OK) goto out;
            l = loss_of(&c, SIZE_MAX, 1, &gg);
            all[i].importance = l - res->loss_after;
        }
        simulate_all(&c, th);
        /* terms: found (and at-bound) entries, most important first */
        for (i = 0; i < nall; i++)
            if (all[i].state == RF_UP_FOUND || all[i].state == RF_UP_AT_BOUND)
                res->term[res->nterm++] = i;
        for (i = 1; i < res->nterm; i++)
            for (t = i; t > 0 && all[res->term[t]].importance > all[res->term[t - 1]].importance; t--) {
                size_t x = res->term[t]; res->term[t] = res->term[t - 1]; res->term[t - 1] = x;
            }
    }
out:
    pool_free(&pool);
    ctx_free(&c);
    return st;
}

rf_status rf_update_refit(const rf_model *m, const rf_record *rec, size_t nrec,
                          const char *const *names, size_t nnames, rf_model *fitted,
                          double *gain)
{
    fitctx c;
    rf_update_param all[RF_UPDATE_MAX_PARAMS];
    size_t idx[RF_UPDATE_MAX_PARAMS], i, n = 0, it = 0;
    double th[RF_UPDATE_MAX_PARAMS] = {0}, g;
    int conv;
    rf_status st;
    if (!m || !rec || !nrec || (nnames && !names) || !fitted || !gain ||
        nnames > RF_UPDATE_MAX_PARAMS)
        return RF_EINVAL;
    for (i = 0; i < nnames; i++) {
        int k = rf_model_key_find(m->kind, names[i]);
        double ref;
        int lin;
        if (strcmp(names[i], "actuator_gain") == 0) continue;   /* always eliminated */
        if (k < 0 || !key_candidate(m, (rf_key)k, &ref, &lin)) return RF_EINVAL;
        memset(&all[n], 0, sizeof all[n]);
        all[n].key = k;
        idx[n] = n;
        n++;
    }
    if ((st = ctx_init(&c, m, rec, nrec)) != RF_OK) goto out;
    set_params(&c, all, idx, n);
    lm_fit(&c, th, SIZE_MAX, &g, &it, &conv, &st);
    if (st == RF_OK) {
        model_at(&c, th, fitted);
        *gain = g;
    }
out:
    ctx_free(&c);
    return st;
}

rf_status rf_update_predict(const rf_model *m, double gain, const rf_record *r,
                            int remove_offsets, double *y)
{
    double *b;
    size_t j, k, n;
    rf_status st;
    if (!m || !r || !y) return RF_EINVAL;
    n = r->nout * r->ns;
    b = calloc(n ? n : 1, sizeof *b);
    if (!b) return RF_ENOMEM;
    if ((st = sim_parts(m, r, y, r->act ? b : NULL)) == RF_OK) {
        for (k = 0; r->act && k < n; k++) y[k] += gain * b[k];
        for (j = 0; remove_offsets && j < r->nout; j++) {
            double d = 0;
            for (k = 0; k < r->ns; k++) d += r->y[j][k] - y[j * r->ns + k];
            d /= (double)r->ns;
            for (k = 0; k < r->ns; k++) y[j * r->ns + k] += d;
        }
    }
    free(b);
    return st;
}

rf_status rf_update_nrmse(const rf_model *m, double gain, const rf_record *r, double *nrmse)
{
    double *y;
    size_t j, k;
    rf_status st;
    if (!m || !r || !nrmse) return RF_EINVAL;
    y = malloc((r->nout * r->ns > 0 ? r->nout * r->ns : 1) * sizeof *y);
    if (!y) return RF_ENOMEM;
    if ((st = rf_update_predict(m, gain, r, 1, y)) == RF_OK)
        for (j = 0; j < r->nout; j++) {
            double e = 0, v = rms(r->y[j], r->ns);
            for (k = 0; k < r->ns; k++) {
                double d = r->y[j][k] - y[j * r->ns + k];
                e += d * d;
            }
            nrmse[j] = v > 0 ? sqrt(e / (double)r->ns) / v : NAN;
        }
    free(y);
    return st;
}
