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

#define NL_MAX_Q (RF_NLREC_MAX_EFFECTS * RF_EFFECT_MAX_PARAMS + RF_UPDATE_MAX_PARAMS)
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

/* One candidate's fit: parameters θ = (log parameters of each effect, keys
 * (log of value / file value, or value / ref from 0), gain). */
typedef struct {
    const nlctx *c;
    size_t neff;
    rf_effect e[RF_NLREC_MAX_EFFECTS];
    size_t e0[RF_NLREC_MAX_EFFECTS + 1]; /* effect i's parameters at θ[e0[i] .. e0[i + 1]) */
    size_t ne, nk, q;
    int on[RF_UPDATE_MAX_PARAMS];        /* key i is fitted (else at the file value) */
    size_t nfree, free_ix[NL_MAX_Q];     /* the fitted parameters */
    int key[RF_UPDATE_MAX_PARAMS], klin[RF_UPDATE_MAX_PARAMS];
    double kref[RF_UPDATE_MAX_PARAMS];
    double lo[NL_MAX_Q], hi[NL_MAX_Q];
    size_t drop;                         /* simulate without this effect (SIZE_MAX: none) */
    double *y;                           /* RF_RIG_NOUT x ns per record */
    size_t *off;
    double *act;                         /* scaled actuator force */
} fit;

static rf_status model_of(const fit *f, const double *th, rf_model *m, rf_rig_effects *fx,
                          double *gain)
{
    rf_model k = *f->c->base;
    rf_effect_term t[RF_NLREC_MAX_EFFECTS];
    size_t i, j, n = 0;
    for (i = 0; i < f->nk; i++) {
        k.v[f->key[i]] = f->klin[i] ? f->kref[i] * th[f->ne + i] : f->kref[i] * exp(th[f->ne + i]);
        k.set[f->key[i]] = 1;
    }
    for (i = 0; i < f->neff; i++) {
        if (i == f->drop) continue;
        t[n].effect = f->e[i];
        for (j = f->e0[i]; j < f->e0[i + 1]; j++) t[n].p[j - f->e0[i]] = exp(th[j]);
        n++;
    }
    *gain = f->c->has_act ? th[f->q - 1] : 1.0;
    return rf_effect_apply_terms(t, n, &k, m, fx);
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
    if (model_of(f, th, &m, &fx, &g) != RF_OK || rf_model_validate(&m, NULL, NULL, 0) != RF_OK)
        return RF_EINVAL;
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
    fold_fit x = {.f = f, .fold = fold, .n = count_set(f->c, fold)};
    rf_lm_problem p = {.m = f->q, .q = f->nfree, .col = f->free_ix, .lo = f->lo, .hi = f->hi,
                       .n = x.n, .max_iter = maxit, .tol = NL_LM_TOL,
                       .lambda_max = NL_LAMBDA_MAX, .jacobian = fold_jacobian,
                       .loss = fold_loss, .ctx = &x};
    int conv;
    double loss = rf_lm_run(&p, th, NULL, &conv, st);
    if (*st == RF_OK) *st = simulate(f, th);
    return loss;
}

/* The training loss at th (INFINITY when the rig refuses it). */
static double start_loss(fit *f, const double *th, size_t fold, rf_status *st)
{
    *st = simulate(f, th);
    return *st == RF_OK ? loss_of(f, fold, 1, NULL, NULL) : INFINITY;
}

/* Start values of the last effect, the rest of th given: its first
 * parameter the best of a log-spaced scan over its range (damper_asym:
 * both coefficients at cs0, the damper of the fit it joins, where the loss
 * is that fit's). */
static rf_status start(fit *f, double *th, size_t fold, double cs0)
{
    size_t i, a = f->e0[f->neff - 1];
    double best = INFINITY, bv = 0;
    rf_status st;
    if (f->e[f->neff - 1] == RF_EFFECT_DAMPER_ASYM) {
        th[a] = th[a + 1] = log(cs0);
        return RF_OK;
    }
    for (i = a; i < f->ne; i++) th[i] = 0.5 * (f->lo[i] + f->hi[i]);
    for (i = 0; i < NL_SCAN; i++) {
        double l;
        th[a] = f->lo[a] + (f->hi[a] - f->lo[a]) * (double)i / (NL_SCAN - 1);
        if ((l = start_loss(f, th, fold, &st)) < best) { best = l; bv = th[a]; }
        if (st == RF_ENOMEM) return st;
    }
    if (!isfinite(best)) return RF_EINVAL;
    {   /* golden section between the best point's neighbours: the loss of a
         * stick-slip effect is rough (a free decay's stop), and LM from a
         * scan point a factor 2.5 away can end in the wrong dip */
        const double g = 0.6180339887498949, step = (f->hi[a] - f->lo[a]) / (NL_SCAN - 1);
        double u = fmax(f->lo[a], bv - step), v = fmin(f->hi[a], bv + step);
        double x1 = v - g * (v - u), x2 = u + g * (v - u), l1, l2;
        th[a] = x1;
        l1 = start_loss(f, th, fold, &st);
        th[a] = x2;
        l2 = start_loss(f, th, fold, &st);
        for (i = 0; i < NL_REFINE && st != RF_ENOMEM; i++) {
            if (l1 < l2) { v = x2; x2 = x1; l2 = l1; x1 = v - g * (v - u); th[a] = x1; l1 = start_loss(f, th, fold, &st); }
            else { u = x1; x1 = x2; l1 = l2; x2 = u + g * (v - u); th[a] = x2; l2 = start_loss(f, th, fold, &st); }
        }
        if (st == RF_ENOMEM) return st;
        if (fmin(l1, l2) < best) bv = l1 < l2 ? x1 : x2;
    }
    th[a] = bv;
    return RF_OK;
}

/* The fit of effects e[0..neff) with the keys c determines. */
static rf_status fit_init(fit *f, const nlctx *c, const rf_effect *e, size_t neff)
{
    double lo[RF_EFFECT_MAX_PARAMS], hi[RF_EFFECT_MAX_PARAMS];
    size_t i, j, r, tot = 0;
    int asym = 0;
    memset(f, 0, sizeof *f);
    f->c = c;
    f->drop = SIZE_MAX;
    if (neff == 0 || neff > RF_NLREC_MAX_EFFECTS) return RF_EINVAL;
    for (f->neff = 0; f->neff < neff; f->neff++) {
        size_t np = rf_effect_nparams(e[f->neff]);
        if (np == 0 || np > RF_EFFECT_MAX_PARAMS) return RF_EINVAL;
        f->e[f->neff] = e[f->neff];
        f->e0[f->neff] = f->ne;
        rf_effect_bounds(e[f->neff], c->lin, lo, hi);
        for (j = 0; j < np; j++) {
            f->lo[f->ne + j] = log(lo[j]);
            f->hi[f->ne + j] = log(hi[j]);
        }
        f->ne += np;
        asym |= e[f->neff] == RF_EFFECT_DAMPER_ASYM;
    }
    f->e0[neff] = f->ne;
    for (i = 0; i < c->nkey; i++) {
        int k = c->key[i];
        double file = c->base->v[k];
        if (asym && k == RF_K_CS) continue;   /* replaced by the effect */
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

/* A round of candidates: each effect of cands[] alone (neff 1) or beside
 * the kept one (neff 2), screened (the effects' parameters and the gain,
 * the rest at the start), then for the best ones the joint fit on all data
 * and the cross-validated loss. */
typedef struct {
    const nlctx *c;
    size_t neff;
    rf_effect first;            /* neff 2: the kept effect; its fit: */
    const double *th1;          /*   its θ (its parameters first) */
    const rf_model *m1;         /*   its model (the keys' start; NULL: the file's) */
    const int *on1;             /*   the keys it fits, by rf_key (NULL: none) */
    double g1, cs0;             /* the start gain; the damper damper_asym starts from */
    rf_nlrec_candidate *out;
    double *th;                 /* NL_MAX_Q per candidate: the all-data fit */
    double *screen;             /* screening loss per candidate */
    int *on;                    /* RF_UPDATE_MAX_PARAMS per candidate: keys kept */
    rf_status *st;
} nl_jobs;

/* Candidate index's effects; 0 when it is no candidate of this round (the
 * kept effect itself, or one that sets what the kept one sets). */
static size_t effects_of(const nl_jobs *j, size_t index, rf_effect *e)
{
    rf_effect_term t[2] = {{RF_EFFECT_NONE, {1, 1}}, {RF_EFFECT_NONE, {1, 1}}};
    rf_model m;
    rf_rig_effects fx;
    e[j->neff - 1] = cands[index];
    if (j->neff == 1) return 1;
    e[0] = t[0].effect = j->first;
    t[1].effect = cands[index];
    return rf_effect_apply_terms(t, 2, j->c->base, &m, &fx) == RF_OK ? 2 : 0;
}

/* The keys fitted from the start: those of the kept effect's fit. */
static void keys_on(fit *f, const nl_jobs *j)
{
    size_t i;
    for (i = 0; i < f->nk; i++) f->on[i] = j->on1 && j->on1[f->key[i]];
    set_free(f);
}

static int screen_job(void *ctx, size_t index, unsigned thread)
{
    nl_jobs *j = ctx;
    double *th = j->th + index * NL_MAX_Q;
    rf_effect e[RF_NLREC_MAX_EFFECTS];
    size_t ne = effects_of(j, index, e), i;
    fit f;
    rf_status st = RF_EINVAL;
    (void)thread;
    j->out[index].effect = cands[index];
    j->out[index].val_loss = INFINITY;
    j->screen[index] = INFINITY;
    memset(&f, 0, sizeof f);
    if (ne && (st = fit_init(&f, j->c, e, ne)) == RF_OK) {
        keys_on(&f, j);
        for (i = 0; i < f.nk; i++) {   /* the keys at the kept fit's values */
            double v = j->m1 ? j->m1->v[f.key[i]] : j->c->base->v[f.key[i]];
            th[f.ne + i] = f.klin[i] ? v / f.kref[i] : log(v / f.kref[i]);
        }
        if (j->th1) memcpy(th, j->th1, f.e0[1] * sizeof *th);
        if (j->c->has_act) th[f.q - 1] = j->g1;
        if ((st = start(&f, th, NL_ALL, j->cs0)) == RF_OK)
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
        if (fm && (*st = model_of(f, th, &fm[fold].m, &fm[fold].fx, &fm[fold].gain)) != RF_OK)
            return INFINITY;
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
    rf_effect e[RF_NLREC_MAX_EFFECTS];
    size_t nadd, i, ne = effects_of(j, index, e);
    fit f;
    rf_status st;
    (void)thread;
    if ((st = fit_init(&f, j->c, e, ne)) != RF_OK) goto done;
    keys_on(&f, j);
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
    for (i = f.e0[f.neff - 1]; i < f.ne; i++) o->p[i - f.e0[f.neff - 1]] = exp(th0[i]);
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

/* The final fit of the kept effects on all data, standard errors, the
 * linear parameters' new states and every term's importance; the effects
 * to out->eff, most important first. */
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
    if ((st = model_of(f, th, &out->fitted, &out->fx, &g)) != RF_OK) return st;
    out->gain = g;
    J = calloc((n ? n : 1) * (q ? q : 1), sizeof *J);
    r0 = calloc(n ? n : 1, sizeof *r0);
    if (!J || !r0) { st = RF_ENOMEM; goto done; }
    if ((st = jacobian(f, th, NL_ALL, J, r0, n)) != RF_OK) goto done;
    if ((st = rf_lm_covariance(J, r0, n, q, cov)) != RF_OK) goto done;
    out->neffect = f->neff;
    for (t = 0; t < f->neff; t++) {
        rf_nlrec_effect *e = &out->eff[t];
        memset(e, 0, sizeof *e);
        e->effect = f->e[t];
        for (i = f->e0[t]; i < f->e0[t + 1]; i++) {
            e->p[i - f->e0[t]] = exp(th[i]);
            e->sigma[i - f->e0[t]] = exp(th[i]) * sqrt(VAR(i));
            e->at_bound[i - f->e0[t]] = rf_lm_at_bound(th[i], f->lo[i], f->hi[i]);
        }
    }
    for (i = 0; i < up->nparam; i++) {   /* a key the effects replace (cs by damper_asym) */
        rf_update_param *p = &up->p[i];
        size_t k;
        int in = 0;
        for (k = 0; k < f->nk; k++) in |= f->key[k] == p->key;
        if (p->key < 0 || p->state == RF_UP_FIXED || in) continue;
        p->value = p->file_value;
        p->sigma = NAN;
        p->state = RF_UP_UNCHANGED;
    }
    for (i = 0; i < f->nk; i++) {
        size_t c = f->ne + i;
        int pi = up_index(up, f->key[i]);
        rf_update_param *p;
        if (pi < 0) continue;
        p = &up->p[pi];
        p->value = out->fitted.v[f->key[i]];
        if (!f->on[i]) {   /* not needed beside the effects */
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
    /* importance: the loss with the term undone (a key at its file value,
     * an effect left out), the rest kept */
    for (i = 0; i < f->nk + f->neff; i++) {
        double t2[NL_MAX_Q], l;
        if (i < f->nk && !f->on[i]) continue;
        memcpy(t2, th, f->q * sizeof *th);
        if (i >= f->nk) f->drop = i - f->nk;
        else t2[f->ne + i] = 0;   /* the file value */
        st = simulate(f, t2);
        f->drop = SIZE_MAX;
        if (st != RF_OK) goto done;
        l = loss_of(f, NL_ALL, 1, NULL, NULL) - out->loss_after;
        if (i >= f->nk) out->eff[i - f->nk].importance = l;
        else {
            int pi = up_index(up, f->key[i]);
            if (pi >= 0) up->p[pi].importance = l;
        }
    }
    st = simulate(f, th);
    for (i = 1; i < out->neffect; i++)
        for (t = i; t > 0 && out->eff[t].importance > out->eff[t - 1].importance; t--) {
            rf_nlrec_effect x = out->eff[t]; out->eff[t] = out->eff[t - 1]; out->eff[t - 1] = x;
        }
    /* terms: found (and at-bound) linear entries, most important first */
    rf_lm_terms(up);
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
        free(r->cand2[i].fold);
        r->cand[i].fold = r->cand2[i].fold = NULL;
    }
    free(r->fold);
    r->fold = NULL;
}

/* One round of jobs j over every candidate on pool: screening, then the
 * NL_FULL best whose screening loss is below (1 − RF_UPDATE_MIN_GAIN)
 * ref_loss fitted in full and cross-validated; *best the lowest validation
 * loss among them (RF_NLREC_NCAND: none). */
static rf_status round_of(nl_jobs *j, rf_parallel *pool, double ref_loss, size_t *best)
{
    size_t order[RF_NLREC_NCAND], nfull = 0, i, t;
    full_ctx fc;
    *best = RF_NLREC_NCAND;
    rf_parallel_run(pool, RF_NLREC_NCAND, screen_job, j);
    for (i = 0; i < RF_NLREC_NCAND; i++)
        if (j->st[i] != RF_OK) return j->st[i];
    for (i = 0; i < RF_NLREC_NCAND; i++) order[i] = i;
    for (i = 1; i < RF_NLREC_NCAND; i++)
        for (t = i; t > 0 && j->screen[order[t]] < j->screen[order[t - 1]]; t--) {
            size_t x = order[t]; order[t] = order[t - 1]; order[t - 1] = x;
        }
    for (i = 0; i < NL_FULL; i++)
        if (j->screen[order[i]] < (1 - RF_UPDATE_MIN_GAIN) * ref_loss) nfull++;
    fc.j = j;
    fc.order = order;
    rf_parallel_run(pool, nfull, full_job_of, &fc);
    for (i = 0; i < nfull; i++)
        if (j->st[order[i]] != RF_OK) return j->st[order[i]];
    for (i = 0; i < nfull; i++)
        if (*best == RF_NLREC_NCAND || j->out[order[i]].val_loss < j->out[*best].val_loss)
            *best = order[i];
    for (i = 0; i < RF_NLREC_NCAND; i++) j->out[i].train_loss = j->screen[i];
    return RF_OK;
}

/* Candidate best of a round is kept against the validation loss ref: below
 * (1 − RF_UPDATE_MIN_GAIN) ref, by more than RF_NLREC_NOISE_SHARE of the
 * noise's. */
static int kept(const rf_nlrec_candidate *cand, size_t best, double ref, double noise_val)
{
    return best < RF_NLREC_NCAND && cand[best].val_loss < (1 - RF_UPDATE_MIN_GAIN) * ref &&
           ref - cand[best].val_loss > RF_NLREC_NOISE_SHARE * noise_val;
}

/* The final fit of round j's candidate best (its all-data θ, its keys) and
 * its fold models to out. */
static rf_status keep(const nl_jobs *j, size_t best, rf_update_result *up, rf_nlrec_result *out,
                      fit *f)
{
    rf_effect e[RF_NLREC_MAX_EFFECTS];
    size_t ne = effects_of(j, best, e), i;
    rf_status st = fit_init(f, j->c, e, ne);
    if (st != RF_OK) return st;
    for (i = 0; i < f->nk; i++) f->on[i] = j->on[best * RF_UPDATE_MAX_PARAMS + i];
    set_free(f);
    out->val_after = j->out[best].val_loss;
    free(out->fold);
    out->fold = j->out[best].fold;
    j->out[best].fold = NULL;
    return final_fit(f, &j->th[best * NL_MAX_Q], up, out);
}

rf_status rf_nlrec_fit(const rf_model *m, const rf_model *lin_fitted, rf_update_result *up,
                       const rf_record *rec, size_t nrec, const rf_nlrec_options *opt,
                       rf_nlrec_result *out)
{
    nlctx c;
    rf_status st = RF_OK;
    size_t r, i;
    if (!out) return RF_EINVAL;
    memset(out, 0, sizeof *out);
    if (!m || !lin_fitted || !up || !rec || !nrec) return RF_EINVAL;
    if (m->kind != RF_QUARTER || rf_model_has_seat(m)) return RF_EINVAL;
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
        double th[2][RF_NLREC_NCAND * NL_MAX_Q], screen[2][RF_NLREC_NCAND];
        int on[2][RF_NLREC_NCAND * RF_UPDATE_MAX_PARAMS], onkey[RF_KEY_COUNT] = {0};
        rf_status sts[2][RF_NLREC_NCAND];
        size_t best;
        nl_jobs j1, j2;
        rf_parallel *pool = rf_parallel_alloc(opt ? opt->threads : 0);
        memset(th, 0, sizeof th);
        memset(on, 0, sizeof on);
        memset(&j1, 0, sizeof j1);
        j1.c = &c;
        j1.neff = 1;
        j1.g1 = c.lin_gain;
        j1.cs0 = lin_fitted->v[RF_K_CS];   /* the linear fit's damper */
        j1.out = out->cand;
        j1.th = th[0];
        j1.screen = screen[0];
        j1.on = on[0];
        j1.st = sts[0];
        out->ncand = RF_NLREC_NCAND;
        st = round_of(&j1, pool, up->loss_before, &best);
        if (st == RF_OK && kept(out->cand, best, out->val_lin, out->noise_val)) {
            fit f;
            double val1;
            st = keep(&j1, best, up, out, &f);
            /* a second effect beside it, while a gap is left */
            if (st == RF_OK && out->val_after > RF_NLREC_SEEK * out->noise_val) {
                size_t best2;
                for (i = 0; i < f.nk; i++) onkey[f.key[i]] = f.on[i];
                j2 = j1;
                j2.neff = 2;
                j2.first = cands[best];
                j2.th1 = &th[0][best * NL_MAX_Q];
                j2.m1 = &out->fitted;
                j2.on1 = onkey;
                j2.g1 = out->gain;
                j2.cs0 = out->fitted.v[RF_K_CS];
                j2.out = out->cand2;
                j2.th = th[1];
                j2.screen = screen[1];
                j2.on = on[1];
                j2.st = sts[1];
                val1 = out->val_after;
                st = round_of(&j2, pool, out->loss_after, &best2);
                if (st == RF_OK && kept(out->cand2, best2, val1, out->noise_val)) {
                    fit f2;
                    st = keep(&j2, best2, up, out, &f2);
                    fit_free(&f2);
                }
                /* the second round's candidates: those that could join */
                for (i = 0; i < RF_NLREC_NCAND; i++) {
                    rf_effect e[RF_NLREC_MAX_EFFECTS];
                    if (effects_of(&j2, i, e)) out->cand2[out->ncand2++] = out->cand2[i];
                    else free(out->cand2[i].fold);
                }
                for (i = out->ncand2; i < RF_NLREC_NCAND; i++) out->cand2[i].fold = NULL;
                qsort(out->cand2, out->ncand2, sizeof *out->cand2, candidate_cmp);
            }
            fit_free(&f);
        }
        rf_parallel_free(pool);
        /* candidates best first (the screened-out ones by screening loss, after) */
        qsort(out->cand, out->ncand, sizeof *out->cand, candidate_cmp);
    }
    return st;
}
