/* ridefrf — sim-to-real diagnosis (see diagnose.h and doc/diagnose.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/diagnose.h"
#include "ridefrf/modal.h"
#include "diagnose/diag_util.h"
#include "ridefrf/parallel.h"
#include "internal.h"

/* Lower bounds on the estimated scatter, so noise-free data stay finite. */
#define DIAG_MIN_AMP_REL 1e-4
#define DIAG_MIN_PHASE_DEG 0.01
/* A model amplitude below this fraction of the measured one counts as this
 * (−120 dB): a locked element must not make the loss infinite. */
#define DIAG_AMP_TINY 1e-6
/* Ranking: held-out loss (in units of the best candidate's reduced loss)
 * plus RF_DIAG_PARAM_COST per parameter. Candidates within RF_DIAG_PARSIMONY of the
 * best score are indistinguishable on this data: the simplest of them is
 * chosen (fewest parameters, then linear before nonlinear), so `none` wins
 * when nothing beats it clearly, and a wrong linear parameter is not taken
 * for a nonlinearity that reduces to it. */
/* Coarse log-spaced grid for each parameter, then golden-section (1-D) or
 * Nelder–Mead (2-D) refinement to DIAG_TOL_LOG in ln(parameter). */
#define DIAG_GRID_1D 13
#define DIAG_GRID_2D 7
#define DIAG_TOL_LOG 2e-3
#define DIAG_NM_MAX_ITER 80   /* ~2 evaluations each; ample for 2 parameters */
/* The coarse grid runs on describing functions; the exact refinement then
 * searches DIAG_DF_REACH grid steps either side of their optimum. */
#define DIAG_DF_REACH 2.0
#define DIAG_HOLD_EVERY 3
/* Second effects screened by describing functions and then fitted exactly
 * with the chosen one (the rest are dropped at the screening). */
#define DIAG_COMPOUND_EXACT 2
/* Progress steps: each candidate, the refit of the chosen one, each exact
 * pair fit of the compound stage, its end. */
#define DIAG_STEPS(ncand) ((ncand) + 2 + DIAG_COMPOUND_EXACT)
/* A second effect is sought only while the chosen one leaves a held-out
 * loss above this many times its number of terms (each term is one squared
 * residual in units of the scatter: 1 on average for noise alone). */
#define DIAG_COMPOUND_MIN_REDUCED 3.0
#define DIAG_RIG_STEADY_TOL 1e-4
#define DIAG_RIG_MAX_TIME_S 40.0

static const char *const band_names[RF_BAND_COUNT] = {
    "below_body", "body", "between", "wheel_hop", "above_wheel_hop"};

const char *rf_band_name(rf_band b)
{
    return (unsigned)b < RF_BAND_COUNT ? band_names[b] : NULL;
}

rf_diag_options rf_diag_options_default(void)
{
    rf_diag_options o;
    memset(&o, 0, sizeof o);
    o.rig = rf_rig_options_default();
    /* the data carry ~1% noise: settle to 1e-4, and give a point that never
     * settles (sustained stick-slip, bouncing) 40 s before reporting it */
    o.rig.steady_tol = DIAG_RIG_STEADY_TOL;
    o.rig.max_time_s = DIAG_RIG_MAX_TIME_S;
    return o;
}

/* ---- working state ------------------------------------------------------ */

typedef struct {
    const rf_model *m;
    const rf_measured *meas;
    const rf_rig_options *rig;
    size_t npt;
    double *pt_f, *pt_a;          /* unique test points */
    size_t *row_pt;               /* point of each row */
    unsigned char *pt_held;       /* point is held out */
    rf_rig_harmonics *pred;       /* npt × RF_RIG_NOUT */
    double sa, sp, floor, sm;     /* scatter: amp (ln), phase (deg), floor, mean */
    int assumed;                  /* the amplitude or phase scatter could not be estimated */
    rf_effect_term fixed[RF_DIAG_MAX_EFFECTS];   /* held while another term is fitted */
    size_t nfixed;
    int df_only;                  /* fits use describing functions throughout (screening) */
    size_t nterms_held;
    rf_parallel *pool;            /* threads for the rig runs of a prediction (NULL: this one) */
    rf_status *pt_st;             /* npt: status of each point's last prediction */
} diag;

/* Row sets: the fit rows, the held-out rows, all. */
enum { SET_TRAIN, SET_HELD, SET_ALL };

static int pt_in(const diag *d, size_t k, int set)
{
    switch (set) {
    case SET_ALL: return 1;
    case SET_HELD: return d->pt_held[k] != 0;
    default: return d->pt_held[k] == 0;
    }
}

static int in_set(const diag *d, size_t i, int set)
{
    return pt_in(d, d->row_pt[i], set);
}

/* One prediction of every point that rows of set need: the effect e at p
 * after the fixed terms t[0..nfixed), exactly or by describing functions. */
typedef struct {
    const diag *d;
    const rf_effect_term *t;   /* the fixed terms and e, when there are fixed terms */
    size_t nt;
    rf_effect e;
    const double *p;
    int set, df;
} predict_job;

/* Point k of a prediction (a job of rf_parallel_run: points are
 * independent, each written to its own slot of pred and pt_st). */
static int predict_point(void *ctx, size_t k, unsigned thread)
{
    const predict_job *j = ctx;
    const diag *d = j->d;
    rf_rig_harmonics *h = &d->pred[k * RF_RIG_NOUT];
    rf_status st;
    (void)thread;
    if (!pt_in(d, k, j->set)) return 0;
    if (j->nt) st = rf_effect_predict_terms(j->t, j->nt, d->m, d->rig, j->df, d->pt_f[k], d->pt_a[k], h);
    else if (j->df) st = rf_effect_predict_df(j->e, j->p, d->m, d->pt_f[k], d->pt_a[k], h);
    else st = rf_effect_predict(j->e, j->p, d->m, d->rig, d->pt_f[k], d->pt_a[k], h);
    /* a rig that never settles (sustained stick-slip or bouncing that is
     * not periodic) still reports its last cycles: the loss judges them */
    d->pt_st[k] = st == RF_ENOCONV ? RF_OK : st;
    return d->pt_st[k] != RF_OK;
}

/* Predict every point that rows of set need: exactly (linear effects in
 * the frequency domain, nonlinear ones by the rig) or, with df, by
 * describing functions. Rig runs go to the pool's threads; the cheap
 * frequency-domain and describing-function points stay on this one. */
static rf_status predict_with(diag *d, rf_effect e, const double *p, int set, int df)
{
    rf_effect_term t[RF_DIAG_MAX_EFFECTS + 1];
    predict_job j = {d, t, 0, e, p, set, df};
    int rig = !df && !rf_effect_is_linear(e);
    size_t i, k;
    if (d->nfixed) {   /* the fixed terms, then this one */
        memcpy(t, d->fixed, d->nfixed * sizeof *t);
        j.nt = d->nfixed;
        if (e != RF_EFFECT_NONE) {
            t[j.nt].effect = e;
            for (i = 0; i < RF_EFFECT_MAX_PARAMS; i++) t[j.nt].p[i] = i < rf_effect_nparams(e) ? p[i] : NAN;
            j.nt++;
        }
        for (i = 0; i < d->nfixed; i++) rig |= !df && !rf_effect_is_linear(d->fixed[i].effect);
    }
    k = rf_parallel_run(rig ? d->pool : NULL, d->npt, predict_point, &j);
    return k < d->npt ? d->pt_st[k] : RF_OK;
}

static rf_status predict(diag *d, rf_effect e, const double *p, int set)
{
    return predict_with(d, e, p, set, 0);
}

/* Robust loss of the current predictions over the rows of set. */
static double loss(const diag *d, int set)
{
    double L = 0;
    size_t i;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        const rf_rig_harmonics *h = &d->pred[d->row_pt[i] * RF_RIG_NOUT + r->output];
        if (!in_set(d, i, set)) continue;
        L += rf_diag_huber(log(fmax(h->amp, DIAG_AMP_TINY * r->amp) / r->amp) / d->sa);
        if (isfinite(r->phase_deg)) L += rf_diag_huber(rf_diag_wrap_deg(h->phase_deg - r->phase_deg) / d->sp);
        L += rf_diag_harmonic_loss(r, h, d->floor, d->sm);
    }
    return isfinite(L) ? L : HUGE_VAL;
}

static size_t count_terms(const diag *d, int set)
{
    size_t i, n = 0;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (!in_set(d, i, set)) continue;
        n += 1u + (isfinite(r->phase_deg) ? 1u : 0u) + rf_diag_harmonic_terms(r);
    }
    return n;
}

/* 20 log10(model/measured) of row i, the model floored at DIAG_AMP_TINY. */
static double res_db(const diag *d, size_t i)
{
    const rf_meas_row *r = &d->meas->rows[i];
    double a = d->pred[d->row_pt[i] * RF_RIG_NOUT + r->output].amp;
    return 20 * log10(fmax(a, DIAG_AMP_TINY * r->amp) / r->amp);
}

/* Phase of the model minus the measured phase of row i, degrees. */
static double res_deg(const diag *d, size_t i)
{
    const rf_meas_row *r = &d->meas->rows[i];
    return rf_diag_wrap_deg(d->pred[d->row_pt[i] * RF_RIG_NOUT + r->output].phase_deg - r->phase_deg);
}

/* RMS of 20 log10(model/measured) over rows of set, optionally one band. */
static double gap_db(const diag *d, int set, const double *band_lo, int band)
{
    double s = 0;
    size_t i, n = 0;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (!in_set(d, i, set)) continue;
        if (band >= 0 && !(r->f_hz >= band_lo[band] && r->f_hz < band_lo[band + 1])) continue;
        s += res_db(d, i) * res_db(d, i);
        n++;
    }
    return n ? sqrt(s / (double)n) : NAN;
}

/* ---- scatter of the data ------------------------------------------------- */

typedef struct {
    size_t output, row;
    double amp, f;
} series_key;

static int series_cmp(const void *pa, const void *pb)
{
    const series_key *a = pa, *b = pb;
    if (a->output != b->output) return a->output < b->output ? -1 : 1;
    if (a->amp != b->amp) return a->amp < b->amp ? -1 : 1;
    return (a->f > b->f) - (a->f < b->f);
}

/* Rows in (output, road amplitude, frequency) order; caller frees. */
static size_t *series_order(const rf_measured *m)
{
    series_key *k = malloc(m->n * sizeof *k);
    size_t *order = malloc(m->n * sizeof *order), i;
    if (!k || !order) {
        free(k);
        free(order);
        return NULL;
    }
    for (i = 0; i < m->n; i++)
        k[i] = (series_key){m->rows[i].output, i, m->rows[i].road_amp_m, m->rows[i].f_hz};
    qsort(k, m->n, sizeof *k, series_cmp);
    for (i = 0; i < m->n; i++) order[i] = k[i].row;
    free(k);
    return order;
}

static int same_series(const rf_meas_row *a, const rf_meas_row *b)
{
    return a->output == b->output && a->road_amp_m == b->road_amp_m;
}

/* Scatter from second differences across frequency of the bare residual:
 * noise is independent from row to row, a model error is smooth, so
 * r_i − (r_{i−1} + r_{i+1})/2 carries the noise (variance 1.5 σ²) and little
 * of the error; the median makes it robust to resonances. */
/* The scatter taken when no three neighbouring rows of one series exist to
 * estimate it (reported as assumed): a good stepped-sine rig's 1 % and 0.5°. */
#define DIAG_ASSUMED_AMP_REL 0.01
#define DIAG_ASSUMED_PHASE_DEG 0.5

static rf_status estimate_scatter(diag *d, const size_t *order, double *work)
{
    const rf_measured *m = d->meas;
    size_t i, na = 0, np = 0;
    double *da = work, *dp = work + m->n;
    unsigned char acc[RF_MAX_OUTPUT] = {0};
    for (i = 1; i + 1 < m->n; i++) {
        const rf_meas_row *a = &m->rows[order[i - 1]], *b = &m->rows[order[i]],
                          *c = &m->rows[order[i + 1]];
        if (!same_series(a, b) || !same_series(b, c)) continue;
        double ra = res_db(d, order[i - 1]), rb = res_db(d, order[i]), rc = res_db(d, order[i + 1]);
        da[na++] = fabs(rb - 0.5 * (ra + rc)) * (log(10.0) / 20);   /* ln units */
        if (isfinite(a->phase_deg) && isfinite(b->phase_deg) && isfinite(c->phase_deg)) {
            double pa = res_deg(d, order[i - 1]), pb = res_deg(d, order[i]), pc = res_deg(d, order[i + 1]);
            dp[np++] = fabs(rf_diag_wrap_deg(pb - 0.5 * (pa + pc)));
        }
    }
    d->sa = na ? RF_DIAG_MAD_TO_SIGMA * rf_diag_quantile(da, na, 0.5) / sqrt(1.5) : DIAG_ASSUMED_AMP_REL;
    d->sp = np ? RF_DIAG_MAD_TO_SIGMA * rf_diag_quantile(dp, np, 0.5) / sqrt(1.5) : DIAG_ASSUMED_PHASE_DEG;
    d->assumed = na == 0 || np == 0;
    acc[RF_RIG_ZS_ACC] = acc[RF_RIG_ZU_ACC] = 1;
    rf_diag_harmonic_scatter(m, acc, &d->floor, &d->sm, work + 2 * m->n);
    if (!(d->sa >= DIAG_MIN_AMP_REL)) d->sa = DIAG_MIN_AMP_REL;
    if (!(d->sp >= DIAG_MIN_PHASE_DEG)) d->sp = DIAG_MIN_PHASE_DEG;
    return RF_OK;
}

/* ---- fitting ------------------------------------------------------------ */

typedef struct {
    diag *d;
    rf_effect e;
    int set;
    int df;          /* describing functions instead of the rig */
    rf_status st;
} objective;

/* Parameter count, bounded for the fixed-size arrays below. */
static size_t nparams(rf_effect e)
{
    size_t n = rf_effect_nparams(e);
    return n < RF_EFFECT_MAX_PARAMS ? n : RF_EFFECT_MAX_PARAMS;
}

/* Loss at log-parameters u. */
static double eval_u(objective *o, const double *u)
{
    double p[RF_EFFECT_MAX_PARAMS] = {0};
    size_t i, np = nparams(o->e);
    rf_status st;
    for (i = 0; i < np; i++) p[i] = exp(u[i]);
    st = predict_with(o->d, o->e, p, o->set, o->df);
    if (st != RF_OK) {
        o->st = st;
        return HUGE_VAL;
    }
    return loss(o->d, o->set);
}

/* eval_u in coordinate 0 (the others held) and in two coordinates, for the
 * shared searches of diag_util.h. */
typedef struct {
    objective *o;
    double *u;
} line_ctx;

static double eval_line(void *ctx, double x)
{
    line_ctx *c = ctx;
    c->u[0] = x;
    return eval_u(c->o, c->u);
}

static double eval_plane(void *ctx, const double *u)
{
    return eval_u(ctx, u);
}

/* Golden-section search of eval_u over [a, b] in coordinate 0. */
static double golden(objective *o, double a, double b, double *u)
{
    line_ctx c = {o, u};
    return rf_diag_golden(eval_line, &c, a, b, DIAG_TOL_LOG, &u[0]);
}

/* Nelder–Mead in 2-D from u with initial step h, inside [lo, hi]. */
static double nelder_mead(objective *o, double *u, const double *h, const double *lo,
                          const double *hi)
{
    return rf_diag_nelder_mead2(eval_plane, o, u, h, lo, hi, DIAG_TOL_LOG, DIAG_NM_MAX_ITER);
}

/* Fit effect e on rows of set: coarse grid, then local refinement within
 * one grid step of the best grid point (around start when start != NULL). */
static double fit(diag *d, rf_effect e, int set, const double *start, double *p_out,
                  int *at_bound, rf_status *st)
{
    /* the coarse grid by describing functions: they may be off by a factor
     * where elements stick, so the exact refinement searches two grid steps
     * either side of their optimum */
    int nonlinear = !rf_effect_is_linear(e);
    size_t t;
    for (t = 0; t < d->nfixed; t++) nonlinear |= !rf_effect_is_linear(d->fixed[t].effect);
    objective coarse = {d, e, set, nonlinear, RF_OK};
    double reach = nonlinear ? DIAG_DF_REACH : 1.0;
    double lo[RF_EFFECT_MAX_PARAMS], hi[RF_EFFECT_MAX_PARAMS], ulo[2], uhi[2], u[2] = {0, 0}, best[2] = {0, 0};
    double L, Lbest = HUGE_VAL;
    size_t np = rf_effect_nparams(e), i, j;
    objective o = {d, e, set, d->df_only && nonlinear, RF_OK};
    rf_effect_bounds(e, d->m, lo, hi);
    for (i = 0; i < np; i++) {
        ulo[i] = log(lo[i]);
        uhi[i] = log(hi[i]);
    }
    if (np == 0) {
        Lbest = eval_u(&o, u);
        *st = o.st;
        *at_bound = 0;
        return Lbest;
    }
    if (np == 1) {
        double step = (uhi[0] - ulo[0]) / (DIAG_GRID_1D - 1), a, b;
        if (start) {
            best[0] = log(start[0]);
            step = 0.25;   /* a refit on more rows moves the optimum little */
        } else {
            for (i = 0; i < DIAG_GRID_1D; i++) {
                u[0] = ulo[0] + step * (double)i;
                L = eval_u(&coarse, u);
                if (L < Lbest) { Lbest = L; best[0] = u[0]; }
            }
        }
        a = fmax(ulo[0], best[0] - reach * step);
        b = fmin(uhi[0], best[0] + reach * step);
        u[0] = best[0];
        Lbest = golden(&o, a, b, u);
        p_out[0] = exp(u[0]);
        *at_bound = u[0] - ulo[0] < 2 * DIAG_TOL_LOG || uhi[0] - u[0] < 2 * DIAG_TOL_LOG;
    } else {
        double step[2] = {(uhi[0] - ulo[0]) / (DIAG_GRID_2D - 1),
                          (uhi[1] - ulo[1]) / (DIAG_GRID_2D - 1)};
        if (start) {
            best[0] = log(start[0]);
            best[1] = log(start[1]);
            step[0] = step[1] = 0.25;
        } else {
            for (i = 0; i < DIAG_GRID_2D; i++)
                for (j = 0; j < DIAG_GRID_2D; j++) {
                    u[0] = ulo[0] + step[0] * (double)i;
                    u[1] = ulo[1] + step[1] * (double)j;
                    L = eval_u(&coarse, u);
                    if (L < Lbest) { Lbest = L; best[0] = u[0]; best[1] = u[1]; }
                }
        }
        double h[2] = {0.5 * reach * step[0], 0.5 * reach * step[1]};
        Lbest = nelder_mead(&o, best, h, ulo, uhi);
        for (i = 0; i < 2; i++) p_out[i] = exp(best[i]);
        *at_bound = 0;
        for (i = 0; i < 2; i++)
            if (best[i] - ulo[i] < 2 * DIAG_TOL_LOG || uhi[i] - best[i] < 2 * DIAG_TOL_LOG)
                *at_bound = 1;
    }
    *st = o.st != RF_OK ? o.st : coarse.st;
    return Lbest;
}

/* 1-sigma uncertainty of each parameter from the curvature of the loss in
 * ln p at the optimum (the loss is a χ² in scatter units, scaled by its
 * reduced value when the fit is worse than the scatter). */
static void uncertainty(diag *d, rf_effect e, const double *p, double L0, double scale,
                        double *sigma)
{
    size_t i, np = nparams(e);
    objective o = {d, e, SET_ALL, 0, RF_OK};
    const double h = 0.02;
    double u0[2] = {0, 0};
    for (i = 0; i < np; i++) u0[i] = log(p[i]);
    for (i = 0; i < np; i++) {
        double u[2] = {u0[0], u0[1]}, up, um, c;
        u[i] += h; up = eval_u(&o, u);
        u[i] -= 2 * h; um = eval_u(&o, u);
        c = (up - 2 * L0 + um) / (h * h);
        sigma[i] = c > 0 ? p[i] * sqrt(2.0 * scale / c) : INFINITY;
    }
}

/* ---- the diagnosis ------------------------------------------------------ */

typedef struct {
    double amp, f;
    size_t row;
} point_key;

static int point_cmp(const void *pa, const void *pb)
{
    const point_key *a = pa, *b = pb;
    if (a->amp != b->amp) return a->amp < b->amp ? -1 : 1;
    return (a->f > b->f) - (a->f < b->f);
}

/* Unique (road amplitude, frequency) points; the rig gives every output of
 * a point in one run. */
static rf_status make_points(diag *d)
{
    const rf_measured *m = d->meas;
    point_key *k = malloc(m->n * sizeof *k);
    size_t i;
    if (!k) return RF_ENOMEM;
    for (i = 0; i < m->n; i++) k[i] = (point_key){m->rows[i].road_amp_m, m->rows[i].f_hz, i};
    qsort(k, m->n, sizeof *k, point_cmp);
    d->npt = 0;
    for (i = 0; i < m->n; i++) {
        if (i == 0 || k[i].amp != k[i - 1].amp || k[i].f != k[i - 1].f) {
            d->pt_f[d->npt] = k[i].f;
            d->pt_a[d->npt] = k[i].amp;
            d->npt++;
        }
        d->row_pt[k[i].row] = d->npt - 1;
    }
    free(k);
    return RF_OK;
}

/* Held-out points: the middle road amplitude whole (the larger of two), and
 * every DIAG_HOLD_EVERY-th test frequency of the other amplitudes, so that an
 * effect seen only at the largest amplitude (lift-off) is still tested on
 * rows no fit has seen. With one amplitude, only the frequencies. Returns the
 * whole held amplitude or NaN. */
static double hold_out(diag *d)
{
    double held = NAN;
    size_t nlev = 0, k, j = 0;
    double *amps = malloc(d->npt * sizeof *amps);
    if (!amps) return NAN;
    for (k = 0; k < d->npt; k++)   /* points are sorted by amplitude, then f */
        if (k == 0 || d->pt_a[k] != d->pt_a[k - 1]) amps[nlev++] = d->pt_a[k];
    if (nlev >= 2) held = nlev == 2 ? amps[1] : amps[nlev / 2];
    for (k = 0; k < d->npt; k++) {
        j = (k == 0 || d->pt_a[k] != d->pt_a[k - 1]) ? 0 : j + 1;
        d->pt_held[k] = d->pt_a[k] == held || j % DIAG_HOLD_EVERY == 1;
    }
    free(amps);
    return held;
}

rf_band rf_band_of(double f_hz, const double *band_lo)
{
    int b;
    for (b = RF_BAND_COUNT - 1; b > 0; b--)
        if (f_hz >= band_lo[b]) return (rf_band)b;
    return RF_BAND_BELOW_BODY;
}

rf_status rf_diag_bands(const rf_model *m, double *body_hz, double *wheel_hop_hz,
                        double band_lo[RF_BAND_COUNT + 1])
{
    rf_system sys;
    rf_mode modes[RF_MAX_MODE];
    size_t nmodes;
    rf_status st;
    if ((st = rf_system_assemble(m, &sys)) != RF_OK) return st;
    if ((st = rf_modal_analyze(&sys, 0, modes, &nmodes)) != RF_OK) return st;
    *body_hz = modes[0].fn_hz;
    *wheel_hop_hz = modes[nmodes - 1].fn_hz;
    band_lo[RF_BAND_BELOW_BODY] = -INFINITY;
    band_lo[RF_BAND_BODY] = *body_hz / sqrt(2.0);
    band_lo[RF_BAND_BETWEEN] = *body_hz * sqrt(2.0);
    band_lo[RF_BAND_WHEEL_HOP] = fmax(band_lo[RF_BAND_BETWEEN], *wheel_hop_hz / sqrt(2.0));
    band_lo[RF_BAND_ABOVE_WHEEL_HOP] = *wheel_hop_hz * sqrt(2.0);
    band_lo[RF_BAND_COUNT] = INFINITY;
    return RF_OK;
}

/* Where the bare residual concentrates: the (output, band) holding the
 * largest share of the squared dB residual, over at least two rows. */
static void locate(const diag *d, const double *band_lo, rf_diagnosis *out)
{
    double ss[RF_MAX_OUTPUT][RF_BAND_COUNT] = {{0}};
    size_t cnt[RF_MAX_OUTPUT][RF_BAND_COUNT] = {{0}};
    double best = -1;
    size_t i, o, b;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        double x = res_db(d, i);
        b = rf_band_of(r->f_hz, band_lo);
        ss[r->output][b] += x * x;
        cnt[r->output][b]++;
    }
    for (o = 0; o < RF_RIG_NOUT; o++)
        for (b = 0; b < RF_BAND_COUNT; b++)
            if (cnt[o][b] >= 2 && ss[o][b] > best) {
                best = ss[o][b];
                out->gap_output = o;
                out->gap_band = (rf_band)b;
            }
    out->gap_f_lo_hz = INFINITY;
    out->gap_f_hi_hz = -INFINITY;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (r->output != out->gap_output || rf_band_of(r->f_hz, band_lo) != out->gap_band) continue;
        out->gap_f_lo_hz = fmin(out->gap_f_lo_hz, r->f_hz);
        out->gap_f_hi_hz = fmax(out->gap_f_hi_hz, r->f_hz);
    }
}

/* Difference of the bare residual between the largest and the smallest road
 * amplitude at matched (output, frequency): zero for a linear cause. */
static void amplitude_dependence(const diag *d, const size_t *order, rf_diagnosis *out)
{
    const rf_measured *m = d->meas;
    double amin = INFINITY, amax = -INFINITY, s = 0;
    size_t i, j, n = 0;
    for (i = 0; i < m->n; i++) {
        amin = fmin(amin, m->rows[i].road_amp_m);
        amax = fmax(amax, m->rows[i].road_amp_m);
    }
    out->amp_dependence_db = out->amp_dependence_z = 0;
    if (!(amax > amin)) return;
    for (i = 0; i < m->n; i++) {
        const rf_meas_row *a = &m->rows[order[i]];
        if (a->road_amp_m != amin) continue;
        for (j = 0; j < m->n; j++) {   /* rows of one output are contiguous */
            const rf_meas_row *b = &m->rows[order[j]];
            if (b->output != a->output || b->road_amp_m != amax || b->f_hz != a->f_hz) continue;
            double ra = res_db(d, order[i]), rb = res_db(d, order[j]);
            s += (rb - ra) * (rb - ra);
            n++;
            break;
        }
    }
    if (!n) return;
    out->amp_dependence_db = sqrt(s / (double)n);
    out->amp_dependence_z = out->amp_dependence_db / (sqrt(2.0) * d->sa * 20 / log(10.0));
}

static int one_amplitude(const rf_measured *m)
{
    size_t i;
    for (i = 1; i < m->n; i++)
        if (m->rows[i].road_amp_m != m->rows[0].road_amp_m) return 0;
    return 1;
}

/* Does a candidate of the other kind (linear vs nonlinear) score within the
 * parsimony margin of the chosen one? With one road amplitude a nonlinear
 * effect acts as an amplitude-specific linear change, and only the harmonics
 * or the frequency shape can tell them apart. */
static int other_kind_explains(const rf_diagnosis *out)
{
    const rf_diag_candidate *best = &out->cand[0];
    size_t c;
    if (best->effect == RF_EFFECT_NONE) return 0;
    for (c = 1; c < out->ncand; c++) {
        const rf_diag_candidate *o = &out->cand[c];
        if (o->effect != RF_EFFECT_NONE &&
            rf_effect_is_linear(o->effect) != rf_effect_is_linear(best->effect) &&
            o->score <= best->score + RF_DIAG_PARSIMONY)
            return 1;
    }
    return 0;
}

const char *rf_diag_why_text(rf_diag_why w)
{
    switch (w) {
    case RF_DIAG_WHY_NONE: return "";
    case RF_DIAG_WHY_FEW_ROWS: return "too few rows to estimate the scatter and separate the candidates";
    case RF_DIAG_WHY_RUNNER_UP: return "the runner-up explains the data as well, within the scatter";
    case RF_DIAG_WHY_AT_BOUND: return "the chosen effect's parameter sits at a search limit: not a finding";
    case RF_DIAG_WHY_ONE_AMPLITUDE:
        return "one road amplitude only: a cause of the other kind (linear or nonlinear) "
               "explains the data as well, within the scatter; a second amplitude or the "
               "harmonics would separate them";
    }
    return "";
}

/* Parameters and all-rows gaps of a candidate from the current predictions. */
static void summarize(const diag *d, rf_diag_candidate *cd, const double *p,
                      const double *band_lo)
{
    size_t i;
    for (i = 0; i < RF_EFFECT_MAX_PARAMS; i++) cd->params[i] = i < rf_effect_nparams(cd->effect) ? p[i] : 0;
    cd->gap_after_db = gap_db(d, SET_ALL, band_lo, -1);
    for (i = 0; i < RF_BAND_COUNT; i++) cd->band_gap_db[i] = gap_db(d, SET_ALL, band_lo, (int)i);
}

/* Whether effect a is simpler than b: fewer parameters, then linear. */
static int simpler(rf_effect a, rf_effect b)
{
    size_t na = rf_effect_nparams(a), nb = rf_effect_nparams(b);
    if (na != nb) return na < nb;
    return rf_effect_is_linear(a) && !rf_effect_is_linear(b);
}

static int by_score(const void *pa, const void *pb)
{
    const rf_diag_candidate *a = pa, *b = pb;
    return (a->score > b->score) - (a->score < b->score);
}

static rf_effect_term term_of(rf_effect e, const double *p)
{
    rf_effect_term t;
    size_t i;
    t.effect = e;
    for (i = 0; i < RF_EFFECT_MAX_PARAMS; i++) t.p[i] = i < rf_effect_nparams(e) ? p[i] : NAN;
    return t;
}

/* Fit a (held fixed at p1) and b together on set: b with a fixed, then a
 * with b fixed, then b again, from the starts given. */
static void fit_pair(diag *d, rf_effect a, double *pa, rf_effect b, double *pb, int set,
                     int *at_bound, rf_status *st)
{
    int ab = 0, bb = 0;
    d->nfixed = 1;
    d->fixed[0] = term_of(a, pa);
    fit(d, b, set, rf_effect_nparams(b) && pb[0] > 0 ? pb : NULL, pb, &bb, st);
    if (*st != RF_OK) goto out;
    d->fixed[0] = term_of(b, pb);
    if (rf_effect_nparams(a)) fit(d, a, set, pa, pa, &ab, st);
    if (*st != RF_OK) goto out;
    d->fixed[0] = term_of(a, pa);
    fit(d, b, set, pb, pb, &bb, st);
out:
    *at_bound = ab || bb;
}

/* A second effect beside the chosen one (doc/diagnose.md, compound gaps):
 * every other candidate is screened with the chosen one held, by describing
 * functions; the best two are fitted jointly with it exactly; the pair is
 * kept only when its held-out score beats the single effect's by more than
 * the parsimony margin. */
static rf_status compound(diag *d, rf_diagnosis *out, const rf_effect *cands, size_t ncand,
                          const double *band_lo, double scale, const rf_diag_options *opt)
{
    rf_diag_candidate *c0 = &out->cand[0];
    rf_effect e1 = c0->effect;
    size_t c, k, np1 = rf_effect_nparams(e1);
    rf_effect top[DIAG_COMPOUND_EXACT];
    double topL[DIAG_COMPOUND_EXACT], best_score = c0->score - RF_DIAG_PARSIMONY;
    double p1[RF_EFFECT_MAX_PARAMS], p2[RF_EFFECT_MAX_PARAMS] = {0}, b1[RF_EFFECT_MAX_PARAMS] = {0};
    double b2[RF_EFFECT_MAX_PARAMS] = {0};
    rf_effect best = RF_EFFECT_NONE;
    rf_status st = RF_OK;
    int ab;
    out->neffects = e1 == RF_EFFECT_NONE ? 0 : 1;
    out->effects[0] = term_of(e1, c0->params);
    memcpy(out->effects_sigma[0], c0->sigma, sizeof c0->sigma);
    memcpy(out->final_band_gap_db, c0->band_gap_db, sizeof c0->band_gap_db);
    out->final_gap_after_db = c0->gap_after_db;
    out->final_heldout_gap_after_db = c0->heldout_gap_after_db;
    if (e1 == RF_EFFECT_NONE) return RF_OK;
    /* nothing can improve beyond the scatter once the held-out rows are at it */
    if (c0->loss_heldout <= DIAG_COMPOUND_MIN_REDUCED * (double)d->nterms_held) return RF_OK;
    for (k = 0; k < DIAG_COMPOUND_EXACT; k++) { top[k] = RF_EFFECT_NONE; topL[k] = HUGE_VAL; }
    /* screening, train rows, the chosen effect at its train fit */
    d->df_only = 1;
    for (c = 0; c < ncand; c++) {
        rf_effect e2 = cands[c];
        rf_effect_term t[2];
        double L;
        if (e2 == RF_EFFECT_NONE || e2 == e1) continue;
        t[0] = term_of(e1, c0->train_params);
        t[1] = term_of(e2, c0->train_params);   /* parameters do not matter for the check */
        for (k = 0; k < RF_EFFECT_MAX_PARAMS; k++) t[1].p[k] = 1.0;
        if (rf_effect_terms_check(t, 2, d->m, NULL, 0) != RF_OK) continue;
        d->nfixed = 1;
        d->fixed[0] = t[0];
        fit(d, e2, SET_TRAIN, NULL, p2, &ab, &st);
        if (st != RF_OK) break;
        if ((st = predict_with(d, e2, p2, SET_HELD, 1)) != RF_OK) break;
        L = loss(d, SET_HELD);
        for (k = 0; k < DIAG_COMPOUND_EXACT; k++)
            if (L < topL[k]) {
                memmove(&top[k + 1], &top[k], (DIAG_COMPOUND_EXACT - 1 - k) * sizeof *top);
                memmove(&topL[k + 1], &topL[k], (DIAG_COMPOUND_EXACT - 1 - k) * sizeof *topL);
                top[k] = e2;
                topL[k] = L;
                break;
            }
    }
    d->df_only = 0;
    /* the best screened, fitted jointly and exactly on the train rows */
    for (k = 0; st == RF_OK && k < DIAG_COMPOUND_EXACT && top[k] != RF_EFFECT_NONE; k++) {
        double score;
        memcpy(p1, c0->train_params, sizeof p1);
        memset(p2, 0, sizeof p2);
        fit_pair(d, e1, p1, top[k], p2, SET_TRAIN, &ab, &st);
        if (st != RF_OK) break;
        d->fixed[0] = term_of(e1, p1);
        if ((st = predict(d, top[k], p2, SET_ALL)) != RF_OK) break;
        score = loss(d, SET_HELD) / scale +
                RF_DIAG_PARAM_COST * (double)(np1 + rf_effect_nparams(top[k]));
        if (score < best_score) {
            best_score = score;
            best = top[k];
            memcpy(b1, p1, sizeof b1);
            memcpy(b2, p2, sizeof b2);
            out->final_heldout_gap_after_db = gap_db(d, SET_HELD, band_lo, -1);
        }
        if (opt->progress)
            opt->progress(opt->ctx, ncand + 2 + k, DIAG_STEPS(ncand), rf_effect_name(top[k]));
    }
    if (st == RF_OK && best != RF_EFFECT_NONE) {   /* refit the pair on every row */
        fit_pair(d, e1, b1, best, b2, SET_ALL, &ab, &st);
        if (st == RF_OK) {
            d->fixed[0] = term_of(e1, b1);
            st = predict(d, best, b2, SET_ALL);
        }
        if (st == RF_OK) {
            double Lall = loss(d, SET_ALL);
            double sc = fmax(1.0, Lall / (double)count_terms(d, SET_ALL));
            out->neffects = 2;
            out->effects[0] = term_of(e1, b1);
            out->effects[1] = term_of(best, b2);
            out->effects_at_bound = ab;
            out->final_gap_after_db = gap_db(d, SET_ALL, band_lo, -1);
            for (k = 0; k < RF_BAND_COUNT; k++)
                out->final_band_gap_db[k] = gap_db(d, SET_ALL, band_lo, (int)k);
            /* each term's uncertainty with the other held at its fit */
            uncertainty(d, best, b2, Lall, sc, out->effects_sigma[1]);
            d->fixed[0] = term_of(best, b2);
            uncertainty(d, e1, b1, Lall, sc, out->effects_sigma[0]);
        }
    }
    d->nfixed = 0;
    return st;
}

rf_status rf_diagnose(const rf_model *m, const rf_measured *meas, const rf_diag_options *opt,
                      rf_diagnosis *out)
{
    static const rf_effect all[] = {
        RF_EFFECT_NONE, RF_EFFECT_FRICTION_BODY, RF_EFFECT_FRICTION_SUSP, RF_EFFECT_DAMPER_ASYM,
        RF_EFFECT_DAMPER_TOPMOUNT, RF_EFFECT_TIRE_LIFTOFF, RF_EFFECT_TIRE_STIFFENING,
        RF_EFFECT_TIRE_DAMPING, RF_EFFECT_PARAM_MS, RF_EFFECT_PARAM_MU, RF_EFFECT_PARAM_KS,
        RF_EFFECT_PARAM_CS, RF_EFFECT_PARAM_KT};
    const rf_effect *cands = opt && opt->candidates ? opt->candidates : all;
    size_t ncand = opt && opt->candidates ? opt->ncandidates : sizeof all / sizeof all[0];
    rf_diag_options dflt = rf_diag_options_default();
    size_t i, c, n;
    double band_lo[RF_BAND_COUNT + 1], *work = NULL, scale, scale_held = 1;
    size_t *order = NULL;
    diag d;
    rf_status st;

    if (!m || !meas || !out || m->kind != RF_QUARTER || meas->n < RF_DIAG_MIN_ROWS ||
        ncand == 0 || ncand > RF_EFFECT_COUNT)
        return RF_EINVAL;
    if (!opt) opt = &dflt;
    memset(out, 0, sizeof *out);
    memset(&d, 0, sizeof d);
    d.m = m;
    d.meas = meas;
    d.rig = &opt->rig;
    n = meas->n;
    d.pt_f = malloc(n * sizeof *d.pt_f);
    d.pt_a = malloc(n * sizeof *d.pt_a);
    d.row_pt = malloc(n * sizeof *d.row_pt);
    d.pt_held = malloc(n);
    d.pred = malloc(n * RF_RIG_NOUT * sizeof *d.pred);
    d.pt_st = malloc(n * sizeof *d.pt_st);
    work = malloc(5 * n * sizeof *work);
    order = series_order(meas);
    st = RF_ENOMEM;
    if (!d.pt_f || !d.pt_a || !d.row_pt || !d.pt_held || !d.pred || !d.pt_st || !work || !order)
        goto done;
    /* without threads (none wanted, or none to be had) on this one: the
     * result is the same */
    if (opt->nthreads != 1) d.pool = rf_parallel_alloc(opt->nthreads);
    if ((st = make_points(&d)) != RF_OK) goto done;
    out->heldout_amp_m = hold_out(&d);
    out->n_rows = n;
    for (i = 0; i < n; i++) out->n_heldout += d.pt_held[d.row_pt[i]];

    /* bands from the bare model's modes */
    if ((st = rf_diag_bands(m, &out->body_hz, &out->wheel_hop_hz, band_lo)) != RF_OK) goto done;

    /* the bare model: gap, scatter, location, amplitude dependence */
    if ((st = predict(&d, RF_EFFECT_NONE, NULL, SET_ALL)) != RF_OK) goto done;
    out->gap_before_db = gap_db(&d, SET_ALL, band_lo, -1);
    out->heldout_gap_before_db = gap_db(&d, SET_HELD, band_lo, -1);
    for (i = 0; i < RF_BAND_COUNT; i++) out->band_gap_before_db[i] = gap_db(&d, SET_ALL, band_lo, (int)i);
    estimate_scatter(&d, order, work);
    out->noise_amp_rel = d.sa;
    out->scatter_assumed = d.assumed;
    out->noise_phase_deg = d.sp;
    out->noise_floor_rel = d.floor;
    out->noise_mean_rel = d.sm;
    locate(&d, band_lo, out);
    amplitude_dependence(&d, order, out);
    d.nterms_held = count_terms(&d, SET_HELD);

    for (c = 0; c < ncand; c++) {
        rf_diag_candidate *cd = &out->cand[c];
        rf_effect e = cands[c];
        memset(cd, 0, sizeof *cd);
        cd->effect = e;
        fit(&d, e, SET_TRAIN, NULL, cd->train_params, &cd->at_bound, &st);
        if (st != RF_OK) goto done;
        if ((st = predict(&d, e, cd->train_params, SET_ALL)) != RF_OK) goto done;
        cd->loss_heldout = loss(&d, SET_HELD);
        cd->heldout_gap_after_db = gap_db(&d, SET_HELD, band_lo, -1);
        summarize(&d, cd, cd->train_params, band_lo);
        for (i = 0; i < RF_EFFECT_MAX_PARAMS; i++) cd->sigma[i] = NAN;
        if (opt->progress) opt->progress(opt->ctx, c + 1, DIAG_STEPS(ncand), rf_effect_name(e));
    }
    /* rank: held-out loss in units of the best held-out reduced loss, plus
     * penalties per parameter and for claiming an effect */
    {
        double best = HUGE_VAL;
        for (c = 0; c < ncand; c++) best = fmin(best, out->cand[c].loss_heldout);
        scale = fmax(1.0, best / (double)(d.nterms_held ? d.nterms_held : 1));
        scale_held = scale;
        for (c = 0; c < ncand; c++) {
            rf_diag_candidate *cd = &out->cand[c];
            cd->score = cd->loss_heldout / scale +
                        RF_DIAG_PARAM_COST * (double)rf_effect_nparams(cd->effect);
        }
        qsort(out->cand, ncand, sizeof out->cand[0], by_score);
        out->ncand = ncand;
        /* parsimony among the indistinguishable: move the simplest first */
        {
            size_t pick = 0;
            for (c = 1; c < ncand && out->cand[c].score <= out->cand[0].score + RF_DIAG_PARSIMONY; c++)
                if (simpler(out->cand[c].effect, out->cand[pick].effect)) pick = c;
            rf_diag_candidate chosen = out->cand[pick];
            memmove(&out->cand[1], &out->cand[0], pick * sizeof out->cand[0]);
            out->cand[0] = chosen;
        }
        /* unsure: another explanation no more complex fits as well */
        out->why = n < RF_DIAG_FEW_ROWS ? RF_DIAG_WHY_FEW_ROWS : RF_DIAG_WHY_NONE;
        for (c = 1; c < ncand && !out->why; c++)
            if (out->cand[c].score <= out->cand[0].score + RF_DIAG_PARSIMONY &&
                !simpler(out->cand[0].effect, out->cand[c].effect))
                out->why = RF_DIAG_WHY_RUNNER_UP;
    }
    /* the chosen effect, refitted on every row, with its uncertainty */
    {
        rf_diag_candidate *cd = &out->cand[0];
        size_t np = rf_effect_nparams(cd->effect);
        double Lall = fit(&d, cd->effect, SET_ALL, np ? cd->train_params : NULL, cd->params,
                          &cd->at_bound, &st);
        if (st != RF_OK) goto done;
        if ((st = predict(&d, cd->effect, cd->params, SET_ALL)) != RF_OK) goto done;
        summarize(&d, cd, cd->params, band_lo);
        scale = fmax(1.0, Lall / (double)count_terms(&d, SET_ALL));
        uncertainty(&d, cd->effect, cd->params, Lall, scale, cd->sigma);
        if (!out->why && cd->at_bound) out->why = RF_DIAG_WHY_AT_BOUND;
        if (!out->why && one_amplitude(meas) && other_kind_explains(out))
            out->why = RF_DIAG_WHY_ONE_AMPLITUDE;
        out->unsure = out->why != RF_DIAG_WHY_NONE;
        if (opt->progress) opt->progress(opt->ctx, ncand + 1, DIAG_STEPS(ncand), rf_effect_name(cd->effect));
    }
    if ((st = compound(&d, out, cands, ncand, band_lo, scale_held, opt)) != RF_OK) goto done;
    if (opt->progress)
        opt->progress(opt->ctx, DIAG_STEPS(ncand), DIAG_STEPS(ncand), rf_effect_name(out->cand[0].effect));
    st = RF_OK;
done:
    free(d.pt_f);
    free(d.pt_a);
    free(d.row_pt);
    free(d.pt_held);
    free(d.pred);
    free(d.pt_st);
    rf_parallel_free(d.pool);
    free(work);
    free(order);
    return st;
}

rf_status rf_diagnose_predict(const rf_model *m, const rf_measured *meas, rf_effect e,
                              const double *params, const rf_rig_options *rig, double *amp,
                              double *phase_deg)
{
    size_t i;
    rf_rig_harmonics h[RF_RIG_NOUT];
    for (i = 0; i < meas->n; i++) {
        const rf_meas_row *r = &meas->rows[i];
        rf_status st = rf_effect_predict(e, params, m, rig, r->f_hz, r->road_amp_m, h);
        if (st != RF_OK && st != RF_ENOCONV) return st;   /* as in predict() */
        amp[i] = h[r->output].amp;
        phase_deg[i] = h[r->output].phase_deg;
    }
    return RF_OK;
}
