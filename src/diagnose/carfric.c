/* ridefrf — half and full cars' suspension friction fitted jointly with the
 * linear keys on free decays (method in carfric.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/carfric.h"
#include "diagnose/diag_util.h"
#include "diagnose/lm.h"
#include "ridefrf/nlrecords.h"
#include "ridefrf/records.h"

#define CF_NF 4            /* friction variables at the most: common, rear/front,
                              left/right, warp */
#define CF_MAX_Q (CF_NF + RF_UPDATE_MAX_PARAMS)
#define CF_SCAN 8          /* log-spaced start values of the common F */
#define CF_GOLDEN 0.02     /* golden-section width in log F between the best one's neighbours */
#define CF_LM_ITER 10      /* iterations of a joint fit on all data */
#define CF_FOLD_ITER 4     /* ... of each fold's fit, from the all-data one */
#define CF_MAX_KEYS 3      /* linear keys added beside friction */
#define CF_FD 1e-3         /* forward difference in the log variables: wide enough
                              to step over stick–slip's small jumps in the loss */
#define CF_TOL 1e-6
#define CF_LAMBDA_MAX 1e10
#define CF_RATIO 10.0      /* the axles' (sides') F within this factor of each other */
#define CF_FLO 5e-4        /* F between these shares of the wheel's static load */
#define CF_FHI 0.3         /* (as rf_effect_bounds) */
#define CF_ALL SIZE_MAX    /* the fold "every sample" */

typedef struct {
    const rf_model *m;
    rf_record *rec;          /* cut at the sliding part's end (owned) */
    size_t nrec, nw, nf;     /* nf: friction variables in use */
    double arm[RF_MAX_WHEEL][CF_NF];   /* log F of wheel w: Σ arm[w][i]·θ[i] */
    double wlo[RF_MAX_WHEEL], whi[RF_MAX_WHEEL];   /* its range in log F */
    size_t nk;
    int key[RF_UPDATE_MAX_PARAMS];     /* the keys the data determine */
    int fric, on[RF_UPDATE_MAX_PARAMS];
    double lo[CF_MAX_Q], hi[CF_MAX_Q];
    double *w, *noise2;      /* per record and column: weight, noise variance */
    double *y;               /* outputs of the longest record */
} cfctx;

/* The model at θ (friction variables, then log key / file value) and its
 * corners; returns their number. */
static size_t model_at(const cfctx *c, const double *th, rf_model *m, rf_corner_effect *fx)
{
    size_t i, w, n = 0;
    *m = *c->m;
    for (i = 0; i < c->nk; i++)
        if (c->on[i]) m->v[c->key[i]] = c->m->v[c->key[i]] * exp(th[CF_NF + i]);
    for (w = 0; c->fric && w < c->nw; w++) {
        double lf = 0;
        for (i = 0; i < c->nf; i++) lf += c->arm[w][i] * th[i];
        fx[n].kind = RF_CORNER_FRICTION_SUSP;
        fx[n].wheel = w;
        fx[n].p[0] = exp(lf);
        fx[n].p[1] = 0;
        n++;
    }
    return n;
}

static int in_set(const cfctx *c, size_t r, size_t k, size_t fold, int train)
{
    return fold == CF_ALL || (rf_update_fold(c->nrec, c->rec[r].ns, r, k) == fold) != train;
}

/* A record none of whose samples are in the set need not be simulated. */
static int rec_in(const cfctx *c, size_t r, size_t fold, int train)
{
    return fold == CF_ALL || c->nrec < 2 || (r == fold) != train;
}

static size_t count_set(const cfctx *c, size_t fold, int train)
{
    size_t r, k, n = 0;
    for (r = 0; r < c->nrec; r++)
        for (k = 0; rec_in(c, r, fold, train) && k < c->rec[r].ns; k++)
            n += c->rec[r].nout * (size_t)in_set(c, r, k, fold, train);
    return n;
}

/* The loss of θ over (fold, train), the weighted residual into res when
 * given; INFINITY when the rig refuses the model. */
static double loss_of(const cfctx *c, const double *th, size_t fold, int train, double *res)
{
    rf_model m;
    rf_corner_effect fx[RF_RIG_CAR_MAX_EFFECTS];
    size_t nfx = model_at(c, th, &m, fx), r, j, k, q = 0;
    double loss = 0;
    for (r = 0; r < c->nrec; r++) {
        const rf_record *R = &c->rec[r];
        if (!rec_in(c, r, fold, train)) continue;
        if (rf_records_car_predict(&m, fx, nfx, R, c->y) != RF_OK) return INFINITY;
        for (j = 0; j < R->nout; j++) {
            const double *ym = c->y + j * R->ns;
            double mean = 0, cnt = 0, e = 0, wt = c->w[r * RF_UPDATE_MAX_OUT + j];
            for (k = 0; k < R->ns; k++)
                if (in_set(c, r, k, fold, train)) { mean += R->y[j][k] - ym[k]; cnt++; }
            mean /= cnt > 0 ? cnt : 1;
            for (k = 0; k < R->ns; k++) {
                double d;
                if (!in_set(c, r, k, fold, train)) continue;
                d = R->y[j][k] - ym[k] - mean;
                e += d * d;
                if (res) res[q++] = sqrt(wt) * d;
            }
            loss += wt * e;
        }
    }
    return loss;
}

/* The free variables' θ indices: friction's when on, the keys switched on. */
static size_t free_cols(const cfctx *c, size_t *col)
{
    size_t i, q = 0;
    for (i = 0; c->fric && i < c->nf; i++) col[q++] = i;
    for (i = 0; i < c->nk; i++)
        if (c->on[i]) col[q++] = CF_NF + i;
    return q;
}

/* One fold's training problem for rf_lm_run. */
typedef struct {
    const cfctx *c;
    size_t fold, q, n, col[CF_MAX_Q];
} cflm;

static rf_status lm_jac(void *ctx, const double *th, double *J, double *r0)
{
    const cflm *p = ctx;
    double t[CF_MAX_Q];
    size_t i, k;
    if (!isfinite(loss_of(p->c, th, p->fold, 1, r0))) return RF_EINVAL;
    for (i = 0; i < p->q; i++) {
        size_t x = p->col[i];
        double h = th[x] + CF_FD <= p->c->hi[x] ? CF_FD : -CF_FD, *Ji = J + i * p->n;
        memcpy(t, th, sizeof t);
        t[x] += h;
        if (!isfinite(loss_of(p->c, t, p->fold, 1, Ji))) return RF_EINVAL;
        for (k = 0; k < p->n; k++) Ji[k] = (Ji[k] - r0[k]) / h;
    }
    return RF_OK;
}

static rf_status lm_loss(void *ctx, const double *th, double *loss)
{
    const cflm *p = ctx;
    *loss = loss_of(p->c, th, p->fold, 1, NULL);
    return isfinite(*loss) ? RF_OK : RF_EINVAL;
}

static void lm_setup(const cfctx *c, size_t fold, cflm *p)
{
    p->c = c;
    p->fold = fold;
    p->q = free_cols(c, p->col);
    p->n = count_set(c, fold, 1);
}

/* Levenberg–Marquardt of the free variables on fold's training set from th
 * (in/out); a model the rig refuses is a step not taken. */
static double lm(const cfctx *c, double *th, size_t fold, size_t maxit, rf_status *st)
{
    cflm p;
    rf_lm_problem pr;
    double l;
    int conv;
    lm_setup(c, fold, &p);
    pr = (rf_lm_problem){.m = CF_MAX_Q, .q = p.q, .col = p.col, .lo = c->lo, .hi = c->hi,
                         .n = p.n, .max_iter = maxit, .tol = CF_TOL, .lambda_max = CF_LAMBDA_MAX,
                         .jacobian = lm_jac, .loss = lm_loss, .ctx = &p};
    l = rf_lm_run(&pr, th, NULL, &conv, st);
    if (*st == RF_EINVAL) *st = RF_OK;
    return l;
}

typedef struct {
    const cfctx *c;
    double *th;
} cfline;

static double line_loss(void *ctx, double x)
{
    cfline *s = ctx;
    s->th[0] = x;
    return loss_of(s->c, s->th, CF_ALL, 1, NULL);
}

/* Start of friction, the keys given: the common F scanned (the splits
 * even), refined by a golden section between the best one's neighbours. */
static void fric_start(const cfctx *c, double *th)
{
    double best = INFINITY, bx = 0.5 * (c->lo[0] + c->hi[0]), step, x, l;
    size_t i;
    cfline s;
    for (i = 1; i < CF_NF; i++) th[i] = 0;
    step = (c->hi[0] - c->lo[0]) / (CF_SCAN - 1);
    for (i = 0; i < CF_SCAN; i++) {
        th[0] = c->lo[0] + step * (double)i;
        if ((l = loss_of(c, th, CF_ALL, 1, NULL)) < best) { best = l; bx = th[0]; }
    }
    s.c = c;
    s.th = th;
    l = rf_diag_golden(line_loss, &s, fmax(c->lo[0], bx - step), fmin(c->hi[0], bx + step),
                       CF_GOLDEN, &x);
    th[0] = l < best ? x : bx;
}

/* Cross-validated loss of the free set, each fold's fit from th0; the fold
 * fits to thf (CF_MAX_Q each) when not NULL. */
static double cv_of(const cfctx *c, const double *th0, double *thf, rf_status *st)
{
    size_t f, nf = rf_update_nfolds(c->nrec);
    double total = 0, th[CF_MAX_Q];
    for (f = 0; f < nf; f++) {
        memcpy(th, th0, sizeof th);
        lm(c, th, f, CF_FOLD_ITER, st);
        if (*st != RF_OK) return INFINITY;
        total += loss_of(c, th, f, 0, NULL);
        if (thf) memcpy(thf + f * CF_MAX_Q, th, sizeof th);
    }
    return total;
}

/* The two keys not yet on whose Jacobian columns promise the largest fall
 * of the all-data loss at th (Gauss–Newton, each alone): b[0], b[1]
 * (c->nk where there is none). */
static void best_keys(const cfctx *c, const double *th, size_t *b, rf_status *st)
{
    size_t n = count_set(c, CF_ALL, 1), i, k;
    double *r0 = calloc(2 * (n ? n : 1), sizeof *r0), *r1, bs[2] = {0, 0};
    b[0] = b[1] = c->nk;
    if (!r0) { *st = RF_ENOMEM; return; }
    r1 = r0 + (n ? n : 1);
    if (!isfinite(loss_of(c, th, CF_ALL, 1, r0))) { free(r0); return; }
    for (i = 0; i < c->nk; i++) {
        double t[CF_MAX_Q], jr = 0, jj = 0, g;
        if (c->on[i]) continue;
        memcpy(t, th, sizeof t);
        t[CF_NF + i] += CF_FD;
        if (!isfinite(loss_of(c, t, CF_ALL, 1, r1))) continue;
        for (k = 0; k < n; k++) {
            double d = (r1[k] - r0[k]) / CF_FD;
            jr += d * r0[k];
            jj += d * d;
        }
        if (!(jj > 0)) continue;
        g = jr * jr / jj;
        if (g > bs[0]) { bs[1] = bs[0]; b[1] = b[0]; bs[0] = g; b[0] = i; }
        else if (g > bs[1]) { bs[1] = g; b[1] = i; }
    }
    free(r0);
}

/* A new term is kept when the cross-validated loss falls from cur to l by
 * RF_UPDATE_MIN_GAIN of itself and beyond the noise's scatter. */
static int better(double l, double cur, double noise)
{
    return l < (1 - RF_UPDATE_MIN_GAIN) * cur && cur - l > RF_NLREC_NOISE_SHARE * noise;
}

/* Keys added beside friction one at a time (the better by training loss of
 * the two most promising), each kept while better(); th the all-data fit,
 * cur its cross-validated loss (updated). */
static void add_keys(cfctx *c, double *th, double *cur, double noise, rf_status *st)
{
    size_t nadd, t;
    for (nadd = 0; *st == RF_OK && nadd < CF_MAX_KEYS; nadd++) {
        size_t bk[2], b = c->nk;
        double lt = INFINITY, tt[CF_MAX_Q], tb[CF_MAX_Q], l;
        best_keys(c, th, bk, st);
        for (t = 0; *st == RF_OK && t < 2 && bk[t] < c->nk; t++) {
            double lk;
            memcpy(tt, th, sizeof tt);
            c->on[bk[t]] = 1;
            lk = lm(c, tt, CF_ALL, CF_LM_ITER, st);
            c->on[bk[t]] = 0;
            if (lk < lt) { lt = lk; b = bk[t]; memcpy(tb, tt, sizeof tb); }
        }
        if (*st != RF_OK || b == c->nk) return;
        c->on[b] = 1;
        l = cv_of(c, tb, NULL, st);
        if (*st != RF_OK || !better(l, *cur, noise)) { c->on[b] = 0; return; }
        *cur = l;
        memcpy(th, tb, sizeof tb);
    }
}

/* Each key on dropped again (the rest refitted from th) when it no longer
 * earns its place by better(): a key the linear update took to stand in
 * for friction. */
static void prune_keys(cfctx *c, double *th, double *cur, double noise, rf_status *st)
{
    size_t i;
    for (i = 0; *st == RF_OK && i < c->nk; i++) {
        double tt[CF_MAX_Q], l;
        if (!c->on[i]) continue;
        memcpy(tt, th, sizeof tt);
        tt[CF_NF + i] = 0;
        c->on[i] = 0;
        lm(c, tt, CF_ALL, CF_LM_ITER, st);
        l = *st == RF_OK ? cv_of(c, tt, NULL, st) : INFINITY;
        if (*st != RF_OK || better(*cur, l, noise)) { c->on[i] = 1; continue; }
        *cur = l;
        memcpy(th, tt, sizeof tt);
    }
}

/* Friction's start and fit: from the keys at the file's values, and from
 * the linear update's terms at its values (a wrong spring makes friction
 * alone stop the body), the one of lower training loss. */
static void fric_fit(cfctx *c, double *th, const double *tl, const int *on_lin, rf_status *st)
{
    double t2[CF_MAX_Q], l1, l2;
    size_t i;
    int any = 0;
    fric_start(c, th);
    l1 = lm(c, th, CF_ALL, CF_LM_ITER, st);
    for (i = 0; i < c->nk; i++) any |= on_lin[i];
    if (!any || *st != RF_OK) return;
    memcpy(t2, tl, sizeof t2);
    memcpy(c->on, on_lin, sizeof c->on);
    fric_start(c, t2);
    l2 = lm(c, t2, CF_ALL, CF_LM_ITER, st);
    if (l2 < l1) memcpy(th, t2, sizeof t2);
    else memset(c->on, 0, sizeof c->on);
}

/* The residual's integrated correlation time 1 + 2Σρ (in samples), ρ its
 * autocorrelation pooled over the segments (each record's column) and
 * summed up to its first non-positive lag. */
static double corr_time(const cfctx *c, const double *r, size_t n)
{
    double s0 = 0, tau = 1;
    size_t k, lag, maxlen = 0, q;
    for (k = 0; k < n; k++) s0 += r[k] * r[k];
    for (q = 0; q < c->nrec; q++) maxlen = c->rec[q].ns > maxlen ? c->rec[q].ns : maxlen;
    if (!(s0 > 0)) return 1;
    for (lag = 1; lag < maxlen / 2; lag++) {
        double s = 0, rho;
        const double *seg = r;
        for (q = 0; q < c->nrec; q++) {
            size_t len = c->rec[q].ns, j;
            for (j = 0; j < c->rec[q].nout; j++, seg += len)
                for (k = 0; k + lag < len; k++) s += seg[k] * seg[k + lag];
        }
        if (!((rho = s / s0) > 0)) break;
        tau += 2 * rho;
    }
    return tau;
}

/* How many times over the columns of a record repeat one misfit (the body
 * mode seen in its heave, travels and acceleration alike): the number of
 * columns over the participation ratio (tr C)²/tr C² of their residuals'
 * covariance C, pooled over the records by residual energy; 1 for
 * independent columns. */
static double column_repeat(const cfctx *c, const double *r)
{
    double num = 0, den = 0;
    size_t q, i, j, k;
    for (q = 0; q < c->nrec; q++) {
        size_t len = c->rec[q].ns, no = c->rec[q].nout;
        double tr = 0, tr2 = 0;
        for (i = 0; i < no; i++)
            for (j = 0; j < no; j++) {
                double s = 0;
                for (k = 0; k < len; k++) s += r[i * len + k] * r[j * len + k];
                tr += i == j ? s : 0;
                tr2 += s * s;
            }
        if (tr2 > 0) {
            num += tr * (double)no * tr2 / (tr * tr);
            den += tr;
        }
        r += no * len;
    }
    return den > 0 ? num / den : 1;
}

/* Covariance of the q free variables col[] at th: Gauss–Newton with the
 * residual variance times its correlation time to cg, the jackknife of the
 * fold fits thf to cj (both q×q). */
static rf_status covariance(const cfctx *c, const double *th, const double *thf, double *cg,
                            double *cj)
{
    cflm p;
    size_t i, t, f, nf = rf_update_nfolds(c->nrec);
    double *J, *r0, *A, *Ac, *e, s2 = 0, mean[CF_MAX_Q] = {0};
    rf_status st;
    lm_setup(c, CF_ALL, &p);
    J = calloc(p.n * (p.q + 1) + 2 * p.q * p.q + 2 * p.q, sizeof *J);
    if (!J) return RF_ENOMEM;
    r0 = J + p.n * p.q;
    A = r0 + p.n;
    Ac = A + p.q * p.q;
    e = Ac + p.q * p.q;
    if ((st = lm_jac(&p, th, J, r0)) != RF_OK) { free(J); return st; }
    for (i = 0; i < p.n; i++) s2 += r0[i] * r0[i];
    s2 = s2 / (double)(p.n > p.q ? p.n - p.q : 1) * corr_time(c, r0, p.n) * column_repeat(c, r0);
    rf_diag_normal_eq(J, r0, p.n, p.q, A, e + p.q);
    for (i = 0; i < p.q; i++) {   /* column i of the inverse */
        int ok;
        memcpy(Ac, A, p.q * p.q * sizeof *A);
        memset(e, 0, p.q * sizeof *e);
        e[i] = 1;
        ok = rf_diag_solve(p.q, Ac, e);
        for (t = 0; t < p.q; t++) cg[t * p.q + i] = ok ? e[t] * s2 : NAN;
    }
    for (f = 0; f < nf; f++)
        for (i = 0; i < p.q; i++) mean[i] += thf[f * CF_MAX_Q + p.col[i]] / (double)nf;
    for (i = 0; i < p.q; i++)
        for (t = 0; t < p.q; t++) {
            double s = 0;
            for (f = 0; f < nf; f++)
                s += (thf[f * CF_MAX_Q + p.col[i]] - mean[i]) * (thf[f * CF_MAX_Q + p.col[t]] - mean[t]);
            cj[i * p.q + t] = s * (double)(nf - 1) / (double)nf;
        }
    free(J);
    return RF_OK;
}

/* gᵀ·C·g over the q free variables, the larger of the two covariances. */
static double var_of(const double *cg, const double *cj, const double *g, size_t q)
{
    double a = 0, b = 0;
    size_t i, t;
    for (i = 0; i < q; i++)
        for (t = 0; t < q; t++) {
            a += g[i] * cg[i * q + t] * g[t];
            b += g[i] * cj[i * q + t] * g[t];
        }
    return isnan(a) ? a : fmax(a, b);
}

static int up_index(const rf_update_result *up, int key)
{
    size_t i;
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].key == key) return (int)i;
    return -1;
}

/* The kept keys' values, standard errors, states and importance into up
 * (keys not kept beside friction back at the file's values), its terms the
 * found ones, most important first. */
static void keys_to(const cfctx *c, const double *th, const double *cg, const double *cj,
                    size_t q, rf_update_result *up, double loss)
{
    size_t i, col = c->fric ? c->nf : 0;
    for (i = 0; i < up->nparam; i++) {
        rf_update_param *p = &up->p[i];
        if (p->key < 0 || p->state == RF_UP_FIXED) continue;
        p->value = p->file_value;
        p->sigma = NAN;
        p->state = RF_UP_UNCHANGED;
    }
    for (i = 0; i < c->nk; i++) {
        int pi = up_index(up, c->key[i]);
        double g[CF_MAX_Q] = {0}, t0[CF_MAX_Q];
        rf_update_param *p;
        if (!c->on[i]) continue;
        g[col] = 1;
        if (pi >= 0) {
            p = &up->p[pi];
            p->value = c->m->v[c->key[i]] * exp(th[CF_NF + i]);
            p->sigma = p->value * sqrt(var_of(cg, cj, g, q));
            rf_lm_param_state(p, rf_lm_at_bound(th[CF_NF + i], c->lo[CF_NF + i], c->hi[CF_NF + i]), 0);
            memcpy(t0, th, sizeof t0);
            t0[CF_NF + i] = 0;
            p->importance = loss_of(c, t0, CF_ALL, 1, NULL) - loss;
        }
        col++;
    }
    rf_lm_terms(up);
}

/* The final model at th (the fold fits thf): corners, their standard
 * errors and limits, the fold models, the keys into up. */
static rf_status final_of(const cfctx *c, const double *th, const double *thf,
                          rf_update_result *up, rf_carfric_result *out)
{
    size_t q, w, i, f, col[CF_MAX_Q];
    double cg[CF_MAX_Q * CF_MAX_Q] = {0}, cj[CF_MAX_Q * CF_MAX_Q] = {0};
    rf_status st;
    q = free_cols(c, col);
    if ((st = covariance(c, th, thf, cg, cj)) != RF_OK) return st;
    out->loss_after = loss_of(c, th, CF_ALL, 1, NULL);
    out->final.nfx = model_at(c, th, &out->final.m, out->final.fx);
    for (w = 0; w < out->final.nfx; w++) {
        double g[CF_MAX_Q] = {0}, lf = log(out->final.fx[w].p[0]);
        int b = lf <= c->wlo[w] + 1e-3 || lf >= c->whi[w] - 1e-3;
        for (i = 0; i < c->nf; i++) {
            g[i] = c->arm[w][i];
            b |= rf_lm_at_bound(th[i], c->lo[i], c->hi[i]);
        }
        out->sigma[w] = out->final.fx[w].p[0] * sqrt(var_of(cg, cj, g, q));
        out->at_bound[w] = b;
    }
    out->nfold = rf_update_nfolds(c->nrec);
    if (!(out->fold = calloc(out->nfold, sizeof *out->fold))) return RF_ENOMEM;
    for (f = 0; f < out->nfold; f++)
        out->fold[f].nfx = model_at(c, thf + f * CF_MAX_Q, &out->fold[f].m, out->fold[f].fx);
    keys_to(c, th, cg, cj, q, up, out->loss_after);
    return RF_OK;
}

static void ctx_free(cfctx *c)
{
    free(c->rec);
    free(c->w);
    free(c->y);
}

/* A full car's decays roll when a record's roll column moves beyond its
 * noise: then left and right are told apart. */
static int rolls(const rf_model *m, const rf_record *rec, size_t nrec)
{
    size_t r, j, k;
    if (m->kind != RF_FULL) return 0;
    for (r = 0; r < nrec; r++)
        for (j = 0; j < rec[r].nout; j++) {
            double a = 0;
            if (rec[r].out[j] != 2) continue;   /* the DOFs z, pitch, roll first */
            for (k = 0; k < rec[r].ns; k++) a = fmax(a, fabs(rec[r].y[j][k]));
            if (a > RF_REC_DECAY_SNR * rf_diag_noise_sigma(rec[r].y[j], rec[r].ns)) return 1;
        }
    return 0;
}

static rf_status ctx_init(cfctx *c, const rf_model *m, const rf_record *rec, size_t nrec,
                          const size_t *kend, const rf_update_result *up)
{
    rf_system s;
    rf_record *cut;
    size_t w, r, j, k, i, nmax = 0;
    if (rf_system_assemble(m, &s) != RF_OK || s.nw < 2) return RF_EINVAL;
    c->m = m;
    c->nrec = nrec;
    c->nw = s.nw;
    c->nf = rolls(m, rec, nrec) ? 4 : 2;
    c->lo[0] = INFINITY;
    c->hi[0] = -INFINITY;
    for (w = 0; w < s.nw; w++) {
        double ax = s.wheel_x[w] < 0 ? 1 : -1, sd = s.wheel_y[w] > 0 ? 1 : -1;
        c->arm[w][0] = 1;
        c->arm[w][1] = 0.5 * ax;
        c->arm[w][2] = c->nf == 4 ? 0.5 * sd : 0;
        c->arm[w][3] = c->nf == 4 ? 0.5 * ax * sd : 0;
        c->wlo[w] = log(CF_FLO * s.static_load[w]);
        c->whi[w] = log(CF_FHI * s.static_load[w]);
        c->lo[0] = fmin(c->lo[0], c->wlo[w]);
        c->hi[0] = fmax(c->hi[0], c->whi[w]);
    }
    for (i = 1; i < CF_NF; i++) {
        c->lo[i] = -log(CF_RATIO);
        c->hi[i] = log(CF_RATIO);
    }
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].key >= 0 && up->p[i].state != RF_UP_FIXED && up->p[i].file_value > 0) {
            c->lo[CF_NF + c->nk] = -log(RF_UPDATE_RANGE);
            c->hi[CF_NF + c->nk] = log(RF_UPDATE_RANGE);
            c->key[c->nk++] = up->p[i].key;
        }
    cut = malloc(nrec * sizeof *cut);
    c->w = calloc(2 * nrec * RF_UPDATE_MAX_OUT, sizeof *c->w);
    c->rec = cut;
    if (!cut || !c->w) return RF_ENOMEM;
    c->noise2 = c->w + nrec * RF_UPDATE_MAX_OUT;
    for (r = 0; r < nrec; r++) {
        cut[r] = rec[r];
        cut[r].ns = kend[r] >= 64 && kend[r] < rec[r].ns ? kend[r] : rec[r].ns;
        nmax = cut[r].nout * cut[r].ns > nmax ? cut[r].nout * cut[r].ns : nmax;
        for (j = 0; j < rec[r].nout; j++) {
            double sg = rf_diag_noise_sigma(rec[r].y[j], rec[r].ns), v = 0, fl;
            for (k = 0; k < cut[r].ns; k++) v += rec[r].y[j][k] * rec[r].y[j][k];
            fl = (double)cut[r].ns * RF_REC_DECAY_SNR * sg * RF_REC_DECAY_SNR * sg;
            v = fmax(v, fl);
            c->w[r * RF_UPDATE_MAX_OUT + j] = v > 0 ? 1 / v : 0;
            c->noise2[r * RF_UPDATE_MAX_OUT + j] = sg * sg;
        }
    }
    return (c->y = malloc((nmax ? nmax : 1) * sizeof *c->y)) ? RF_OK : RF_ENOMEM;
}

/* What sensor noise alone gives the cross-validated loss (every sample is
 * validated once). */
static double noise_of(const cfctx *c)
{
    double s = 0;
    size_t r, j;
    for (r = 0; r < c->nrec; r++)
        for (j = 0; j < c->rec[r].nout; j++)
            s += c->w[r * RF_UPDATE_MAX_OUT + j] * c->noise2[r * RF_UPDATE_MAX_OUT + j] *
                 (double)c->rec[r].ns;
    return s;
}

rf_status rf_carfric_fit(const rf_model *m, const rf_record *rec, size_t nrec, const size_t *kend,
                         rf_update_result *up, rf_carfric_result *out)
{
    cfctx c;
    double th[CF_MAX_Q] = {0}, tl[CF_MAX_Q] = {0}, *thf;
    int on_lin[RF_UPDATE_MAX_PARAMS];
    size_t i, t;
    rf_status st = RF_OK;
    if (!out) return RF_EINVAL;
    memset(out, 0, sizeof *out);
    memset(&c, 0, sizeof c);
    if (!m || !rec || !nrec || !kend || !up) return RF_EINVAL;
    thf = malloc(rf_update_nfolds(nrec) * CF_MAX_Q * sizeof *thf);
    if (!thf || (st = ctx_init(&c, m, rec, nrec, kend, up)) != RF_OK) goto done;
    out->sides = c.nf == 4;
    out->noise_val = noise_of(&c);
    for (i = 0; i < c.nk; i++)   /* the reference: the linear update's terms */
        for (t = 0; t < up->nterm; t++) c.on[i] |= up->p[up->term[t]].key == c.key[i];
    if (up->nterm) lm(&c, tl, CF_ALL, CF_LM_ITER, &st);
    if (st == RF_OK) out->val_lin = cv_of(&c, tl, NULL, &st);
    memcpy(on_lin, c.on, sizeof on_lin);
    memset(c.on, 0, sizeof c.on);
    c.fric = 1;
    if (st == RF_OK) fric_fit(&c, th, tl, on_lin, &st);
    if (st == RF_OK) out->val_after = cv_of(&c, th, NULL, &st);
    if (st == RF_OK) add_keys(&c, th, &out->val_after, out->noise_val, &st);
    if (st == RF_OK) prune_keys(&c, th, &out->val_after, out->noise_val, &st);
    if (st != RF_OK) goto done;
    out->kept = better(out->val_after, out->val_lin, out->noise_val);
    if (out->kept && isfinite(cv_of(&c, th, thf, &st)))
        st = final_of(&c, th, thf, up, out);
done:
    free(thf);
    ctx_free(&c);
    return st;
}

void rf_carfric_free(rf_carfric_result *r)
{
    if (!r) return;
    free(r->fold);
    r->fold = NULL;
}
