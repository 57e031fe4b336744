/* ridefrf — nonlinear effects fitted to records through the rig (method in
 * nlrecords.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/diag_util.h"
#include "diagnose/lm.h"
#include "ridefrf/nlrecords.h"
#include "ridefrf/parallel.h"
#include "ridefrf/rig.h"

#define NL_MAX_Q (RF_EFFECT_MAX_PARAMS + RF_UPDATE_MAX_PARAMS)
#define NL_SCAN 8          /* log-spaced start values of the effect's first parameter */
#define NL_REFINE 10       /* golden-section steps between the best one's neighbours */
#define NL_LM_ITER 12      /* iterations of the joint fit on all data */
#define NL_SCREEN_ITER 8   /* ... of the screening fit */
#define NL_FOLD_ITER 4     /* ... of each fold's fit, from the all-data one */
#define NL_FULL 2          /* candidates fitted jointly and cross-validated */
#define NL_MAX_KEYS 3      /* linear keys added beside an effect */
#define NL_LM_TOL 1e-6     /* relative loss change that ends the iteration */
#define NL_LAMBDA_MAX 1e10
#define NL_FD_STEP 1e-4    /* finite-difference step in the (log) fit variables */
#define NL_ALL SIZE_MAX    /* the fold "every sample" */

static const rf_effect cands[RF_NLREC_NCAND] = {
    RF_EFFECT_FRICTION_BODY, RF_EFFECT_FRICTION_SUSP, RF_EFFECT_DAMPER_ASYM,
    RF_EFFECT_DAMPER_TOPMOUNT, RF_EFFECT_TIRE_LIFTOFF, RF_EFFECT_TIRE_STIFFENING};

typedef struct {
    const rf_model *base, *lin;
    const rf_record *rec;
    size_t nrec, maxns;
    int has_act;
    double lin_gain;
    size_t nkey;
    int key[RF_UPDATE_MAX_PARAMS];       /* the keys the data determine */
} nlctx;

/* One candidate's fit: parameters θ = (log effect parameters, keys (log of
 * value / file value, or value / ref from 0), gain). */
typedef struct {
    const nlctx *c;
    rf_effect e;
    size_t ne, nk, q;
    int on[RF_UPDATE_MAX_PARAMS];        /* key i is fitted (else at the file value) */
    size_t nfree, free_ix[NL_MAX_Q];     /* the fitted parameters */
    int key[RF_UPDATE_MAX_PARAMS], klin[RF_UPDATE_MAX_PARAMS];
    double kref[RF_UPDATE_MAX_PARAMS];
    double lo[NL_MAX_Q], hi[NL_MAX_Q];
    int drop_effect;                     /* simulate without the effect */
    double *y;                           /* RF_RIG_NOUT x ns per record */
    size_t *off;
    double *act;                         /* scaled actuator force */
} fit;

static void model_of(const fit *f, const double *th, rf_model *m, rf_rig_effects *fx,
                     double *gain)
{
    rf_model k = *f->c->base;
    double p[RF_EFFECT_MAX_PARAMS];
    size_t i;
    for (i = 0; i < f->nk; i++) {
        k.v[f->key[i]] = f->klin[i] ? f->kref[i] * th[f->ne + i] : f->kref[i] * exp(th[f->ne + i]);
        k.set[f->key[i]] = 1;
    }
    for (i = 0; i < f->ne; i++) p[i] = exp(th[i]);
    if (f->drop_effect) {
        *m = k;
        *fx = rf_rig_effects_none();
    } else {
        rf_effect_apply(f->e, p, &k, m, fx);
    }
    *gain = f->c->has_act ? th[f->q - 1] : 1.0;
}

rf_status rf_nlrec_predict(const rf_model *m, const rf_rig_effects *fx, double gain,
                           const rf_record *r, int remove_offsets, double *y)
{
    double *buf, *act = NULL;
    rf_rig_record rr;
    size_t j, k, ns;
    rf_status st;
    if (!m || !fx || !r || !y || r->ns < 2) return RF_EINVAL;
    ns = r->ns;
    buf = malloc(RF_RIG_NOUT * ns * sizeof *buf);
    if (r->act) act = malloc(ns * sizeof *act);
    if (!buf || (r->act && !act)) { free(buf); free(act); return RF_ENOMEM; }
    for (k = 0; act && k < ns; k++) act[k] = gain * r->act[k];
    memset(&rr, 0, sizeof rr);
    rr.ns = ns;
    rr.dt_s = r->dt_s;
    rr.zr = r->u[0];
    rr.act = act;
    if (r->x0) { rr.zs0 = r->x0[0]; rr.zu0 = r->x0[1]; }
    st = rf_rig_drive(m, fx, NULL, &rr, buf, NULL);
    for (j = 0; st == RF_OK && j < r->nout; j++) {
        double d = 0;
        if (r->out[j] >= RF_RIG_NOUT) { st = RF_EINVAL; break; }
        memcpy(&y[j * ns], &buf[r->out[j] * ns], ns * sizeof *y);
        if (!remove_offsets) continue;
        for (k = 0; k < ns; k++) d += r->y[j][k] - y[j * ns + k];
        d /= (double)ns;
        for (k = 0; k < ns; k++) y[j * ns + k] += d;
    }
    free(buf);
    free(act);
    return st;
}

static rf_status simulate(fit *f, const double *th)
{
    rf_model m;
    rf_rig_effects fx;
    double g;
    size_t r, k;
    rf_status st;
    model_of(f, th, &m, &fx, &g);
    if (rf_model_validate(&m, NULL, NULL, 0) != RF_OK) return RF_EINVAL;
    for (r = 0; r < f->c->nrec; r++) {
        const rf_record *R = &f->c->rec[r];
        rf_rig_record rr;
        for (k = 0; R->act && k < R->ns; k++) f->act[k] = g * R->act[k];
        memset(&rr, 0, sizeof rr);
        rr.ns = R->ns;
        rr.dt_s = R->dt_s;
        rr.zr = R->u[0];
        rr.act = R->act ? f->act : NULL;
        if (R->x0) { rr.zs0 = R->x0[0]; rr.zu0 = R->x0[1]; }
        if ((st = rf_rig_drive(&m, &fx, NULL, &rr, f->y + f->off[r], NULL)) != RF_OK) return st;
    }
    return RF_OK;
}

static int in_set(const nlctx *c, size_t r, size_t k, size_t fold, int train)
{
    if (fold == NL_ALL) return 1;
    return (rf_update_fold(c->nrec, c->rec[r].ns, r, k) == fold) != (train != 0);
}

static double rms(const double *y, size_t n)
{
    double s = 0;
    size_t k;
    for (k = 0; k < n; k++) s += y[k] * y[k];
    return sqrt(s / (double)(n ? n : 1));
}

/* Loss over set (fold, train) and, when res is not NULL, the weighted
 * residual vector (offsets removed); *n its length. */
static double loss_of(const fit *f, size_t fold, int train, double *res, size_t *n)
{
    const nlctx *c = f->c;
    double loss = 0;
    size_t r, j, k, m = 0;
    for (r = 0; r < c->nrec; r++)
        for (j = 0; j < c->rec[r].nout; j++) {
            const rf_record *R = &c->rec[r];
            const double *y = R->y[j], *p = f->y + f->off[r] + R->out[j] * R->ns;
            double cnt = 0, se = 0, see = 0, v = rms(y, R->ns), w, mean, sw;
            for (k = 0; k < R->ns; k++)
                if (in_set(c, r, k, fold, train)) {
                    double e = y[k] - p[k];
                    cnt += 1;
                    se += e;
                    see += e * e;
                }
            if (cnt == 0 || v == 0) continue;
            w = 1.0 / (cnt * v * v);
            mean = se / cnt;
            loss += w * (see - se * mean);
            if (!res) continue;
            sw = sqrt(w);
            for (k = 0; k < R->ns; k++)
                if (in_set(c, r, k, fold, train)) res[m++] = sw * (y[k] - p[k] - mean);
        }
    if (n) *n = m;
    return loss;
}

static size_t count_set(const nlctx *c, size_t fold)
{
    size_t r, k, n = 0;
    for (r = 0; r < c->nrec; r++)
        for (k = 0; k < c->rec[r].ns; k++)
            if (in_set(c, r, k, fold, 1)) n += c->rec[r].nout;
    return n;
}


static double fd_step(const fit *f, size_t i, const double *th)
{
    double h = NL_FD_STEP * (f->c->has_act && i == f->q - 1 ? fmax(1.0, fabs(th[i])) : 1.0);
    return th[i] + h > f->hi[i] ? -h : h;
}

/* The fitted parameters: the effect's, the keys switched on, the gain. */
static void set_free(fit *f)
{
    size_t i;
    f->nfree = 0;
    for (i = 0; i < f->ne; i++) f->free_ix[f->nfree++] = i;
    for (i = 0; i < f->nk; i++)
        if (f->on[i]) f->free_ix[f->nfree++] = f->ne + i;
    if (f->c->has_act) f->free_ix[f->nfree++] = f->q - 1;
}

/* Jacobian (one column of length n per free parameter) and residual r0 of
 * the training set at th. */
static rf_status jacobian(fit *f, const double *th, size_t fold, double *J, double *r0, size_t n)
{
    double t2[NL_MAX_Q] = {0};
    size_t i, k, m;
    rf_status st;
    for (i = 0; i < f->nfree; i++) {
        double h = fd_step(f, f->free_ix[i], th);
        memcpy(t2, th, f->q * sizeof *th);
        t2[f->free_ix[i]] += h;
        if ((st = simulate(f, t2)) != RF_OK) return st;
        loss_of(f, fold, 1, J + i * n, &m);
        for (k = 0; k < n; k++) J[i * n + k] /= h;
    }
    if ((st = simulate(f, th)) != RF_OK) return st;
    loss_of(f, fold, 1, r0, &m);
    for (i = 0; i < f->nfree; i++)
        for (k = 0; k < n; k++) J[i * n + k] -= r0[k] / fd_step(f, f->free_ix[i], th);
    return RF_OK;
}

/* The LM problem of one fold's training set (rf_lm_run's callbacks). */
typedef struct {
    fit *f;
    size_t fold, n;
} fold_fit;

static rf_status fold_jacobian(void *ctx, const double *th, double *J, double *r0)
{
    fold_fit *x = ctx;
    return jacobian(x->f, th, x->fold, J, r0, x->n);
}

static rf_status fold_loss(void *ctx, const double *th, double *loss)
{
    fold_fit *x = ctx;
    rf_status st = simulate(x->f, th);
    if (st == RF_OK) *loss = loss_of(x->f, x->fold, 1, NULL, NULL);
    return st;
}

/* Levenberg–Marquardt on the training set of fold over the free
 * parameters, at most maxit iterations; th in/out; the loss. */
static double lm(fit *f, double *th, size_t fold, size_t maxit, rf_status *st)
{
    fold_fit x;
    rf_lm_problem p;
    double loss;
    int conv;
    x.f = f;
    x.fold = fold;
    x.n = count_set(f->c, fold);
    memset(&p, 0, sizeof p);
    p.m = f->q;
    p.q = f->nfree;
    p.col = f->free_ix;
    p.lo = f->lo;
    p.hi = f->hi;
    p.n = x.n;
    p.max_iter = maxit;
    p.tol = NL_LM_TOL;
    p.lambda_max = NL_LAMBDA_MAX;
    p.jacobian = fold_jacobian;
    p.loss = fold_loss;
    p.ctx = &x;
    loss = rf_lm_run(&p, th, NULL, &conv, st);
    if (*st == RF_OK) *st = simulate(f, th);
    return loss;
}

/* The training loss at th (INFINITY when the rig refuses it). */
static double start_loss(fit *f, const double *th, size_t fold, rf_status *st)
{
    *st = simulate(f, th);
    return *st == RF_OK ? loss_of(f, fold, 1, NULL, NULL) : INFINITY;
}

/* Start values: keys and gain at the linear fit, the effect's first
 * parameter the best of a log-spaced scan over its range (damper_asym:
 * both coefficients at the fitted cs, where the loss is the linear one). */
static rf_status start(fit *f, double *th, size_t fold)
{
    size_t i;
    double best = INFINITY, bv = 0;
    rf_status st;
    for (i = 0; i < f->nk; i++) th[f->ne + i] = 0;   /* the file values */
    if (f->c->has_act) th[f->q - 1] = f->c->lin_gain;
    if (f->e == RF_EFFECT_DAMPER_ASYM) {
        th[0] = th[1] = log(f->c->lin->v[RF_K_CS]);   /* the linear fit's damper */
        return RF_OK;
    }
    for (i = 0; i < f->ne; i++) th[i] = 0.5 * (f->lo[i] + f->hi[i]);
    for (i = 0; i < NL_SCAN; i++) {
        double l;
        th[0] = f->lo[0] + (f->hi[0] - f->lo[0]) * (double)i / (NL_SCAN - 1);
        if ((l = start_loss(f, th, fold, &st)) < best) { best = l; bv = th[0]; }
        if (st == RF_ENOMEM) return st;
    }
    if (!isfinite(best)) return RF_EINVAL;
    {   /* golden section between the best point's neighbours: the loss of a
         * stick-slip effect is rough (a free decay's stop), and LM from a
         * scan point a factor 2.5 away can end in the wrong dip */
        const double g = 0.6180339887498949, step = (f->hi[0] - f->lo[0]) / (NL_SCAN - 1);
        double a = fmax(f->lo[0], bv - step), b = fmin(f->hi[0], bv + step);
        double x1 = b - g * (b - a), x2 = a + g * (b - a), l1, l2;
        th[0] = x1;
        l1 = start_loss(f, th, fold, &st);
        th[0] = x2;
        l2 = start_loss(f, th, fold, &st);
        for (i = 0; i < NL_REFINE && st != RF_ENOMEM; i++) {
            if (l1 < l2) { b = x2; x2 = x1; l2 = l1; x1 = b - g * (b - a); th[0] = x1; l1 = start_loss(f, th, fold, &st); }
            else { a = x1; x1 = x2; l1 = l2; x2 = a + g * (b - a); th[0] = x2; l2 = start_loss(f, th, fold, &st); }
        }
        if (st == RF_ENOMEM) return st;
        if (fmin(l1, l2) < best) bv = l1 < l2 ? x1 : x2;
    }
    th[0] = bv;
    return RF_OK;
}

static rf_status fit_init(fit *f, const nlctx *c, rf_effect e)
{
    double lo[RF_EFFECT_MAX_PARAMS], hi[RF_EFFECT_MAX_PARAMS];
    size_t i, r, tot = 0;
    memset(f, 0, sizeof *f);
    f->c = c;
    f->e = e;
    f->ne = rf_effect_nparams(e);
    if (f->ne == 0 || f->ne > RF_EFFECT_MAX_PARAMS) return RF_EINVAL;
    rf_effect_bounds(e, c->lin, lo, hi);
    for (i = 0; i < f->ne; i++) {
        f->lo[i] = log(lo[i]);
        f->hi[i] = log(hi[i]);
    }
    for (i = 0; i < c->nkey; i++) {
        int k = c->key[i];
        double file = c->base->v[k];
        if (e == RF_EFFECT_DAMPER_ASYM && k == RF_K_CS) continue;   /* replaced by the effect */
        f->key[f->nk] = k;
        if (file > 0) {
            f->kref[f->nk] = file;
            f->lo[f->ne + f->nk] = -log(RF_UPDATE_RANGE);
            f->hi[f->ne + f->nk] = log(RF_UPDATE_RANGE);
        } else {   /* from 0 (tire damping), in tenths of the damper */
            f->klin[f->nk] = 1;
            f->kref[f->nk] = 0.1 * c->base->v[RF_K_CS];
            f->lo[f->ne + f->nk] = 0;
            f->hi[f->ne + f->nk] = 10.0 * RF_UPDATE_RANGE;
        }
        f->nk++;
    }
    f->q = f->ne + f->nk + (c->has_act ? 1 : 0);
    set_free(f);
    if (c->has_act) {
        f->lo[f->q - 1] = -RF_UPDATE_RANGE;
        f->hi[f->q - 1] = RF_UPDATE_RANGE;
    }
    f->off = malloc(c->nrec * sizeof *f->off);
    for (r = 0; f->off && r < c->nrec; r++) {
        f->off[r] = tot;
        tot += RF_RIG_NOUT * c->rec[r].ns;
    }
    f->y = malloc((tot ? tot : 1) * sizeof *f->y);
    f->act = malloc(c->maxns * sizeof *f->act);
    return f->off && f->y && f->act ? RF_OK : RF_ENOMEM;
}

static void fit_free(fit *f)
{
    free(f->y);
    free(f->off);
    free(f->act);
}

/* The candidates' work: screening (the effect's parameters alone, keys
 * and gain at the linear fit, on all data), then for the best ones the
 * joint fit on all data and the cross-validated loss. */
typedef struct {
    const nlctx *c;
    rf_nlrec_candidate *out;
    double *th;                 /* NL_MAX_Q per candidate: the all-data fit */
    double *screen;             /* screening loss per candidate */
    int *on;                    /* RF_UPDATE_MAX_PARAMS per candidate: keys kept */
    rf_status *st;
} nl_jobs;

static int screen_job(void *ctx, size_t index, unsigned thread)
{
    nl_jobs *j = ctx;
    double *th = j->th + index * NL_MAX_Q;
    fit f;
    rf_status st;
    (void)thread;
    j->out[index].effect = cands[index];
    j->out[index].val_loss = INFINITY;
    j->screen[index] = INFINITY;
    if ((st = fit_init(&f, j->c, cands[index])) == RF_OK &&
        (st = start(&f, th, NL_ALL)) == RF_OK) {
        j->screen[index] = lm(&f, th, NL_ALL, NL_SCREEN_ITER, &st);
    }
    if (st == RF_EINVAL) st = RF_OK;   /* the rig refused every start: not a candidate */
    fit_free(&f);
    j->st[index] = st;
    return st == RF_OK ? 0 : 1;
}

/* Cross-validated loss of the free set, each fold's fit from th0 (the
 * all-data fit); the fold models to fm when not NULL. */
static double cv_of(fit *f, const double *th0, rf_nlrec_model *fm, rf_status *st)
{
    size_t fold, nf = rf_update_nfolds(f->c->nrec);
    double total = 0, th[NL_MAX_Q];
    for (fold = 0; fold < nf; fold++) {
        memcpy(th, th0, f->q * sizeof *th);
        lm(f, th, fold, NL_FOLD_ITER, st);
        if (*st != RF_OK) return INFINITY;
        if (fm) model_of(f, th, &fm[fold].m, &fm[fold].fx, &fm[fold].gain);
        total += loss_of(f, fold, 0, NULL, NULL);
    }
    return total;
}

/* The two keys not yet fitted whose Jacobian columns promise the largest
 * fall of the all-data loss at th (Gauss–Newton, each alone): b[0], b[1]
 * (f->nk where there is none). */
static void best_keys(fit *f, const double *th, size_t *b, rf_status *st)
{
    size_t n = count_set(f->c, NL_ALL), i, k, m;
    double *r0 = calloc(n ? n : 1, sizeof *r0), *r1 = calloc(n ? n : 1, sizeof *r1), bs[2] = {0, 0};
    b[0] = b[1] = f->nk;
    if (!r0 || !r1) { free(r0); free(r1); *st = RF_ENOMEM; return; }
    if ((*st = simulate(f, th)) == RF_OK) loss_of(f, NL_ALL, 1, r0, &m);
    for (i = 0; *st == RF_OK && i < f->nk; i++) {
        double t2[NL_MAX_Q], h, jr = 0, jj = 0;
        if (f->on[i]) continue;
        memcpy(t2, th, f->q * sizeof *th);
        h = fd_step(f, f->ne + i, th);
        t2[f->ne + i] += h;
        if ((*st = simulate(f, t2)) != RF_OK) break;
        loss_of(f, NL_ALL, 1, r1, &m);
        for (k = 0; k < n; k++) {
            double j = (r1[k] - r0[k]) / h;
            jr += j * r0[k];
            jj += j * j;
        }
        if (!(jj > 0)) continue;
        if (jr * jr / jj > bs[0]) {
            bs[1] = bs[0];
            b[1] = b[0];
            bs[0] = jr * jr / jj;
            b[0] = i;
        } else if (jr * jr / jj > bs[1]) {
            bs[1] = jr * jr / jj;
            b[1] = i;
        }
    }
    free(r0);
    free(r1);
}

/* One candidate: the effect fitted on all data from its screening, then
 * keys added one at a time (the most promising) while the cross-validated
 * loss falls by RF_UPDATE_MIN_GAIN. */
static int full_job(void *ctx, size_t index, unsigned thread)
{
    nl_jobs *j = ctx;
    rf_nlrec_candidate *o = &j->out[index];
    double *th0 = j->th + index * NL_MAX_Q, th[NL_MAX_Q], cur;
    size_t nadd, i;
    fit f;
    rf_status st;
    (void)thread;
    if ((st = fit_init(&f, j->c, cands[index])) != RF_OK) goto done;
    lm(&f, th0, NL_ALL, NL_LM_ITER, &st);
    if (st != RF_OK) goto done;
    cur = cv_of(&f, th0, NULL, &st);
    for (nadd = 0; st == RF_OK && nadd < NL_MAX_KEYS; nadd++) {
        size_t bk[2], b = f.nk, t;
        double l, lt = INFINITY, tt[NL_MAX_Q];
        best_keys(&f, th0, bk, &st);
        for (t = 0; st == RF_OK && t < 2 && bk[t] < f.nk; t++) {   /* the better fit of the two */
            double lk;
            memcpy(tt, th0, f.q * sizeof *th);
            f.on[bk[t]] = 1;
            set_free(&f);
            lk = lm(&f, tt, NL_ALL, NL_LM_ITER, &st);
            f.on[bk[t]] = 0;
            if (st == RF_OK && lk < lt) {
                lt = lk;
                b = bk[t];
                memcpy(th, tt, f.q * sizeof *th);
            }
        }
        if (st != RF_OK || b == f.nk) break;
        f.on[b] = 1;
        set_free(&f);
        l = cv_of(&f, th, NULL, &st);
        if (st != RF_OK) break;
        if (!(l < (1 - RF_UPDATE_MIN_GAIN) * cur)) {
            f.on[b] = 0;
            set_free(&f);
            break;
        }
        cur = l;
        memcpy(th0, th, f.q * sizeof *th);
    }
    if (st != RF_OK) goto done;
    for (i = 0; i < f.ne; i++) o->p[i] = exp(th0[i]);
    for (i = 0; i < f.nk; i++) j->on[index * RF_UPDATE_MAX_PARAMS + i] = f.on[i];
    o->fold = calloc(rf_update_nfolds(j->c->nrec), sizeof *o->fold);
    if (!o->fold) { st = RF_ENOMEM; goto done; }
    o->val_loss = cv_of(&f, th0, o->fold, &st);
done:
    if (st == RF_EINVAL) st = RF_OK;
    fit_free(&f);
    j->st[index] = st;
    return st == RF_OK ? 0 : 1;
}

/* The i-th of the candidates chosen for the joint fit. */
typedef struct {
    nl_jobs *j;
    const size_t *order;
} full_ctx;

static int full_job_of(void *ctx, size_t index, unsigned thread)
{
    full_ctx *fc = ctx;
    return full_job(fc->j, fc->order[index], thread);
}

static int candidate_cmp(const void *a, const void *b)
{
    const rf_nlrec_candidate *x = a, *y = b;
    if (x->val_loss < y->val_loss) return -1;
    if (x->val_loss > y->val_loss) return 1;
    if (x->train_loss < y->train_loss) return -1;
    if (x->train_loss > y->train_loss) return 1;
    return (x->effect > y->effect) - (x->effect < y->effect);
}

static int up_index(const rf_update_result *up, int key)
{
    size_t i;
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].key == key) return (int)i;
    return -1;
}

/* The final fit of the kept effect on all data, standard errors, the
 * linear parameters' new states and every term's importance. */
static rf_status final_fit(fit *f, const double *th0, rf_update_result *up,
                           rf_nlrec_result *out)
{
    size_t n = count_set(f->c, NL_ALL), q = f->nfree, i, t, pos[NL_MAX_Q] = {0};
    double th[NL_MAX_Q] = {0}, *J = NULL, *r0 = NULL, cov[NL_MAX_Q * NL_MAX_Q] = {0}, g;
    rf_status st;
    memcpy(th, th0, f->q * sizeof *th);
    for (i = 0; i < f->q; i++) pos[i] = SIZE_MAX;
    for (i = 0; i < q; i++) pos[f->free_ix[i]] = i;
#define VAR(x) (pos[x] < q ? cov[pos[x] * q + pos[x]] : NAN)
    if ((st = simulate(f, th)) != RF_OK) return st;
    out->loss_after = loss_of(f, NL_ALL, 1, NULL, NULL);
    model_of(f, th, &out->fitted, &out->fx, &g);
    out->gain = g;
    J = calloc((n ? n : 1) * (q ? q : 1), sizeof *J);
    r0 = calloc(n ? n : 1, sizeof *r0);
    if (!J || !r0) { st = RF_ENOMEM; goto done; }
    if ((st = jacobian(f, th, NL_ALL, J, r0, n)) != RF_OK) goto done;
    if ((st = rf_lm_covariance(J, r0, n, q, cov)) != RF_OK) goto done;
    for (i = 0; i < f->ne; i++) {
        out->p[i] = exp(th[i]);
        out->sigma[i] = out->p[i] * sqrt(VAR(i));
        out->at_bound[i] = rf_lm_at_bound(th[i], f->lo[i], f->hi[i]);
    }
    for (i = 0; i < f->nk; i++) {
        size_t c = f->ne + i;
        int pi = up_index(up, f->key[i]);
        rf_update_param *p;
        if (pi < 0) continue;
        p = &up->p[pi];
        p->value = out->fitted.v[f->key[i]];
        if (!f->on[i]) {   /* not needed beside the effect */
            p->value = p->file_value;
            p->sigma = NAN;
            p->state = RF_UP_UNCHANGED;
            continue;
        }
        p->sigma = sqrt(VAR(c)) * (f->klin[i] ? f->kref[i] : p->value);
        rf_lm_param_state(p, rf_lm_at_bound(th[c], f->lo[c], f->hi[c]),
                          f->klin[i] ? f->kref[i] : 0);
    }
    if (f->c->has_act) {
        int pi = up_index(up, -1);
        if (pi >= 0) {
            rf_update_param *p = &up->p[pi];
            p->value = g;
            p->sigma = sqrt(VAR(f->q - 1));
            rf_lm_param_state(p, 0, 1.0);
        }
    }
#undef VAR
    /* importance: the loss with the term undone, the rest kept */
    for (i = 0; i <= f->nk; i++) {
        double t2[NL_MAX_Q], l;
        if (i < f->nk && !f->on[i]) continue;
        memcpy(t2, th, f->q * sizeof *th);
        if (i == f->nk) f->drop_effect = 1;
        else t2[f->ne + i] = 0;   /* the file value */
        st = simulate(f, t2);
        f->drop_effect = 0;
        if (st != RF_OK) goto done;
        l = loss_of(f, NL_ALL, 1, NULL, NULL) - out->loss_after;
        if (i == f->nk) out->importance = l;
        else {
            int pi = up_index(up, f->key[i]);
            if (pi >= 0) up->p[pi].importance = l;
        }
    }
    st = simulate(f, th);
    /* terms: found (and at-bound) linear entries, most important first */
    up->nterm = 0;
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].state == RF_UP_FOUND || up->p[i].state == RF_UP_AT_BOUND)
            up->term[up->nterm++] = i;
    for (i = 1; i < up->nterm; i++)
        for (t = i; t > 0 && up->p[up->term[t]].importance > up->p[up->term[t - 1]].importance; t--) {
            size_t x = up->term[t]; up->term[t] = up->term[t - 1]; up->term[t - 1] = x;
        }
    up->loss_after = out->loss_after;
    up->gain = g;
done:
    free(J);
    free(r0);
    return st;
}

void rf_nlrec_free(rf_nlrec_result *r)
{
    size_t i;
    if (!r) return;
    for (i = 0; i < RF_NLREC_NCAND; i++) {
        free(r->cand[i].fold);
        r->cand[i].fold = NULL;
    }
}

rf_status rf_nlrec_fit(const rf_model *m, const rf_model *lin_fitted, rf_update_result *up,
                       const rf_record *rec, size_t nrec, const rf_nlrec_options *opt,
                       rf_nlrec_result *out)
{
    nlctx c;
    rf_status st = RF_OK, sts[RF_NLREC_NCAND];
    size_t r, i;
    if (!out) return RF_EINVAL;
    memset(out, 0, sizeof *out);
    if (!m || !lin_fitted || !up || !rec || !nrec) return RF_EINVAL;
    if (m->kind != RF_QUARTER || rf_model_has_seat(m)) return RF_EINVAL;
    out->effect = RF_EFFECT_NONE;
    out->fitted = *lin_fitted;
    out->fx = rf_rig_effects_none();
    out->gain = up->gain;
    out->loss_after = up->loss_after;
    out->val_lin = out->val_after = up->val_loss_after;
    out->noise_val = up->noise_loss * (nrec > 1 ? 1.0 : (double)rf_update_nfolds(nrec));
    if (!(out->val_lin > RF_NLREC_SEEK * out->noise_val)) return RF_OK;

    out->sought = 1;
    memset(&c, 0, sizeof c);
    c.base = m;
    c.lin = lin_fitted;
    c.rec = rec;
    c.nrec = nrec;
    c.lin_gain = up->gain;
    for (r = 0; r < nrec; r++) {
        if (rec[r].ns < 2 || (!rec[r].u[0] && !rec[r].x0)) return RF_EINVAL;
        if (rec[r].act) c.has_act = 1;
        if (rec[r].ns > c.maxns) c.maxns = rec[r].ns;
    }
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].key >= 0 && up->p[i].state != RF_UP_FIXED) c.key[c.nkey++] = up->p[i].key;
    {
        double th[RF_NLREC_NCAND * NL_MAX_Q], screen[RF_NLREC_NCAND];
        int on[RF_NLREC_NCAND * RF_UPDATE_MAX_PARAMS];
        size_t order[RF_NLREC_NCAND], nfull = 0, best = RF_NLREC_NCAND, t;
        nl_jobs jobs;
        rf_parallel *pool;
        memset(th, 0, sizeof th);
        memset(on, 0, sizeof on);
        jobs.on = on;
        jobs.c = &c;
        jobs.out = out->cand;
        jobs.th = th;
        jobs.screen = screen;
        jobs.st = sts;
        pool = rf_parallel_alloc(opt ? opt->threads : 0);
        rf_parallel_run(pool, RF_NLREC_NCAND, screen_job, &jobs);
        for (i = 0; i < RF_NLREC_NCAND; i++)
            if (sts[i] != RF_OK) { rf_parallel_free(pool); return sts[i]; }
        /* the best NL_FULL by screening loss that beat the linear fit */
        for (i = 0; i < RF_NLREC_NCAND; i++) order[i] = i;
        for (i = 1; i < RF_NLREC_NCAND; i++)
            for (t = i; t > 0 && screen[order[t]] < screen[order[t - 1]]; t--) {
                size_t x = order[t]; order[t] = order[t - 1]; order[t - 1] = x;
            }
        for (i = 0; i < NL_FULL; i++)
            if (screen[order[i]] < (1 - RF_UPDATE_MIN_GAIN) * up->loss_before) nfull++;
        {
            full_ctx fc;
            fc.j = &jobs;
            fc.order = order;
            rf_parallel_run(pool, nfull, full_job_of, &fc);
        }
        rf_parallel_free(pool);
        for (i = 0; i < nfull; i++)
            if (sts[order[i]] != RF_OK) return sts[order[i]];
        for (i = 0; i < nfull; i++)
            if (best == RF_NLREC_NCAND || out->cand[order[i]].val_loss < out->cand[best].val_loss)
                best = order[i];
        out->ncand = RF_NLREC_NCAND;
        for (i = 0; i < RF_NLREC_NCAND; i++) out->cand[i].train_loss = screen[i];
        if (best < RF_NLREC_NCAND &&
            out->cand[best].val_loss < (1 - RF_UPDATE_MIN_GAIN) * out->val_lin &&
            out->val_lin - out->cand[best].val_loss > RF_NLREC_NOISE_SHARE * out->noise_val) {
            fit f;
            if ((st = fit_init(&f, &c, cands[best])) == RF_OK) {
                for (i = 0; i < f.nk; i++) f.on[i] = on[best * RF_UPDATE_MAX_PARAMS + i];
                set_free(&f);
                out->effect = cands[best];
                out->val_after = out->cand[best].val_loss;
                st = final_fit(&f, &th[best * NL_MAX_Q], up, out);
            }
            fit_free(&f);
        }
        /* candidates best first (the screened-out ones by screening loss, after) */
        qsort(out->cand, out->ncand, sizeof *out->cand, candidate_cmp);
    }
    return st;
}
