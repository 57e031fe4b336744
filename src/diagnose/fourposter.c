/* ridefrf — four-poster diagnosis of half and full cars (see fourposter.h
 * and doc/diagnose.md). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/fourposter.h"
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "ridefrf/modal.h"
#include "ridefrf/parallel.h"
#include "diagnose/diag_util.h"
#include "internal.h"

/* Ranking as on the quarter-car route (doc/diagnose.md §6): held-out loss in
 * units of the best candidate's reduced loss, plus RF_DIAG_PARAM_COST per
 * parameter; within RF_DIAG_PARSIMONY of the best the simplest wins. */
/* Coarse grid in ln(parameter), then golden section within one step of its
 * best point down to FP_TOL_LOG. */
#define FP_GRID 13
#define FP_TOL_LOG 2e-3
/* A key whose whole search range moves the fit loss by less than this (one
 * squared residual in units of the scatter) is not determined by the data. */
#define FP_UNDETERMINED 1.0
/* A second effect is sought only while the chosen one leaves a held-out
 * loss above this many times its number of terms (noise alone gives 1). */
#define FP_COMPOUND_MIN_REDUCED 3.0
/* Joint fit of a pair: Nelder–Mead in ln of both from steps of FP_PAIR_STEP;
 * a valley along a correlated pair needs more iterations than a round one. */
#define FP_PAIR_STEP 0.1
#define FP_PAIR_MAX_ITER 300
/* Restarts from the best vertex while they lower the loss by FP_PAIR_TOL
 * (a tenth of a squared scatter unit) or more. */
#define FP_PAIR_RESTARTS 8
#define FP_PAIR_TOL 0.1
/* A two-parameter corner effect (an asymmetric damper) on the rig: Newton
 * steps from the describing functions' optimum, at most FP_TWO_NEWTON_ITER
 * (the start is within a few per cent), each at most FP_TWO_MAX_STEP in ln
 * and halved up to FP_TWO_HALVINGS times, derivatives from differences of
 * FP_TWO_H. */
#define FP_TWO_NEWTON_ITER 4
#define FP_TWO_MAX_STEP 0.3
#define FP_TWO_HALVINGS 3
#define FP_TWO_H 0.02
/* Search range of a key the model gives: ×¼ to ×4. Of a key the model
 * leaves at 0: tire damping from 1e-3 to 1 times the wheel's critical
 * damping 2·sqrt(kt·mu), an anti-roll bar from 1e-3 to 3 times the axle's
 * spring. */
#define FP_RANGE 4.0
#define FP_ZERO_LO 1e-3
#define FP_ARB_HI 3.0
/* A model amplitude below this fraction of the measured one counts as
 * this (−120 dB), so the loss stays finite. */
#define FP_AMP_TINY 1e-6
#define FP_HOLD_EVERY 3
/* Scatter taken when it cannot be estimated (as the quarter-car route). */
#define FP_ASSUMED_AMP_REL 0.01
#define FP_ASSUMED_PHASE_DEG 0.5
#define FP_MIN_AMP_REL 1e-4
#define FP_MIN_PHASE_DEG 0.01
/* Nonlinear corner effects: sought when the bare residual's change between
 * the smallest and largest pad amplitude exceeds this many times what the
 * scatter gives (a linear cause gives none); their coarse grid runs on
 * describing functions, which may be off by a factor where an element
 * sticks, so the exact fit with the rig searches FP_DF_REACH grid steps
 * either side of their optimum. */
#define FP_NONLINEAR_Z 3.0
#define FP_DF_REACH 2.0
#define FP_LOCAL_GRID 9
/* Describing-function fixed point: iterations and tolerance on |S|. */
#define FP_DF_ITER 60
#define FP_DF_TOL 1e-7
/* The rig inside the fit: steady to 1e-4 (the data carry ~1 % noise), a
 * point that never settles reported after 40 s (as the quarter-car route). */
#define FP_RIG_STEADY_TOL 1e-4
#define FP_RIG_MAX_TIME_S 40.0

/* ---- candidates ---------------------------------------------------------- */

static int tire_damping_key(int k)
{
    return k == RF_K_CTF || k == RF_K_CTR;
}

size_t rf_fourposter_candidates(const rf_model *m, rf_fp_effect *out, size_t max)
{
    size_t n = 0;
    int k;
    if (!m || !out || max == 0) return 0;
    memset(&out[0], 0, sizeof out[0]);
    snprintf(out[n].name, sizeof out[n].name, "none");
    out[n].corner = -1;
    out[n++].key = -1;
    for (k = 0; k < RF_KEY_COUNT && n < max; k++) {
        rf_fp_effect *e = &out[n];
        int seat = k >= RF_K_SEAT_M;
        if (!rf_model_key_valid(m->kind, (rf_key)k) || k == RF_K_SEAT_X || k == RF_K_SEAT_Y)
            continue;
        if (seat && !rf_model_has_seat(m)) continue;
        memset(e, 0, sizeof *e);
        e->key = k;
        e->corner = -1;
        if (tire_damping_key(k) && m->v[k] == 0) {
            snprintf(e->name, sizeof e->name, "tire_damping_%s", k == RF_K_CTF ? "f" : "r");
            e->param = "ct";
        } else {
            snprintf(e->name, sizeof e->name, "param_%s", rf_model_key_name((rf_key)k));
            e->param = rf_model_key_name((rf_key)k);
        }
        n++;
    }
    /* effects at one corner: the top mount (linear), then the nonlinear ones */
    {
        static const rf_corner_kind kinds[] = {
            RF_CORNER_DAMPER_TOPMOUNT, RF_CORNER_FRICTION_SUSP, RF_CORNER_FRICTION_BODY,
            RF_CORNER_TIRE_LIFTOFF, RF_CORNER_TIRE_STIFFENING, RF_CORNER_DAMPER_ASYM};
        static const char *const pn[] = {"kb", "F", "F", "static_load", "k3", "c_comp"};
        rf_system s;
        size_t i, w;
        if (rf_system_assemble(m, &s) != RF_OK) return n;
        for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
            for (w = 0; w < s.nw && n < max; w++) {
                rf_fp_effect *e = &out[n++];
                memset(e, 0, sizeof *e);
                e->key = -1;
                e->corner = (int)kinds[i];
                e->wheel = (int)w;
                e->param = pn[i];
                if (kinds[i] == RF_CORNER_DAMPER_ASYM) e->param2 = "c_reb";
                snprintf(e->name, sizeof e->name, "%s_%s", rf_corner_kind_name(kinds[i]), s.wheel[w]);
            }
    }
    return n;
}

static int is_none(const rf_fp_effect *e)
{
    return e->key < 0 && e->corner < 0;
}

/* An effect at one corner that makes the model nonlinear. */
static int is_nonlinear(const rf_fp_effect *e)
{
    return e->corner >= 0 && e->corner != RF_CORNER_DAMPER_TOPMOUNT;
}

rf_status rf_fourposter_effect_find(const rf_model *m, const char *name, rf_fp_effect *out)
{
    rf_fp_effect all[RF_FP_MAX_CAND];
    size_t n = rf_fourposter_candidates(m, all, RF_FP_MAX_CAND), i;
    if (!name || !out) return RF_EINVAL;
    for (i = 0; i < n; i++)
        if (strcmp(all[i].name, name) == 0) {
            *out = all[i];
            return RF_OK;
        }
    return RF_EINVAL;
}

/* Corner effects: friction 0.05-30 % of the static load at that wheel,
 * kb 0.3-3000 times the axle's spring, lift-off load 2-300 % of the static
 * load, k3 = kt/d²·[1e-4, 1e4] with d the static tire deflection, both
 * coefficients of an asymmetric damper 0.1-10 times the axle's cs (the
 * quarter-car route's ranges, at the corner). */
static void corner_bounds(const rf_model *m, const rf_fp_effect *e, double *lo, double *hi)
{
    rf_system s;
    double load, kt, ks, cs, d;
    int front;
    rf_system_assemble(m, &s);
    load = s.static_load[e->wheel];
    front = s.wheel_x[e->wheel] > 0;
    kt = m->v[front ? RF_K_KTF : RF_K_KTR];
    ks = m->v[front ? RF_K_KSF : RF_K_KSR];
    cs = m->v[front ? RF_K_CSF : RF_K_CSR];
    d = load / kt;
    switch (e->corner) {
    case RF_CORNER_DAMPER_TOPMOUNT: *lo = 0.3 * ks; *hi = 3000 * ks; break;
    case RF_CORNER_TIRE_LIFTOFF: *lo = 0.02 * load; *hi = 3 * load; break;
    case RF_CORNER_TIRE_STIFFENING: *lo = 1e-4 * kt / (d * d); *hi = 1e4 * kt / (d * d); break;
    case RF_CORNER_DAMPER_ASYM: *lo = 0.1 * cs; *hi = 10 * cs; break;
    default: *lo = 5e-4 * load; *hi = 0.3 * load; break;
    }
}

static void bounds(const rf_model *m, const rf_fp_effect *e, double *lo, double *hi)
{
    const double *v = m->v;
    int k = e->key;
    if (e->corner >= 0) {
        corner_bounds(m, e, lo, hi);
    } else if (v[k] > 0) {
        *lo = v[k] / FP_RANGE;
        *hi = v[k] * FP_RANGE;
    } else if (tire_damping_key(k)) {
        int f = k == RF_K_CTF;
        *hi = 2 * sqrt(v[f ? RF_K_KTF : RF_K_KTR] * v[f ? RF_K_MUF : RF_K_MUR]);
        *lo = FP_ZERO_LO * *hi;
    } else {   /* an anti-roll bar (or a seat damper) the model leaves out */
        double ks = k == RF_K_KARBR ? v[RF_K_KSR] : v[RF_K_KSF];
        if (k == RF_K_SEAT_C) ks = 2 * sqrt(v[RF_K_SEAT_K] * v[RF_K_SEAT_M]);
        *hi = FP_ARB_HI * ks;
        *lo = FP_ZERO_LO * ks;
    }
}

/* ---- the linear predictor ----------------------------------------------- */

/* Frequencies and outputs the rows use, and the per-wheel FRFs there. */
typedef struct {
    const rf_measured *meas;
    rf_system s;                  /* of the base model (geometry of the pads) */
    size_t nf, nuo;
    double *f;                    /* unique frequencies, ascending */
    size_t *row_f, *row_o;        /* each row's frequency and output slot */
    size_t uo[RF_MAX_OUTPUT];     /* the outputs used (system output indices) */
    double sign[RF_PAD_COUNT][RF_MAX_WHEEL];
    double complex *h;            /* nf × nw × nuo, one model's FRFs */
} predictor;

static void predictor_free(predictor *p)
{
    free(p->f);
    free(p->row_f);
    free(p->h);
    p->f = NULL;   /* freeing again (after a failed init) is harmless */
    p->row_f = NULL;
    p->h = NULL;
}

static rf_status predictor_init(predictor *p, const rf_model *m, const rf_measured *meas)
{
    size_t i, j, n = meas->n;
    int used[RF_MAX_OUTPUT];
    rf_status st;
    memset(p, 0, sizeof *p);
    p->meas = meas;
    if (n == 0) return RF_EINVAL;
    if ((st = rf_system_assemble(m, &p->s)) != RF_OK) return st;
    p->f = malloc(n * sizeof *p->f);
    p->row_f = malloc(2 * n * sizeof *p->row_f);
    if (!p->f || !p->row_f) {
        predictor_free(p);
        return RF_ENOMEM;
    }
    p->row_o = p->row_f + n;
    for (i = 0; i < n; i++) p->f[i] = meas->rows[i].f_hz;
    qsort(p->f, n, sizeof *p->f, rf_cmp_double);
    for (i = 0; i < n; i++)
        if (p->nf == 0 || p->f[i] != p->f[p->nf - 1]) p->f[p->nf++] = p->f[i];
    for (i = 0; i < RF_MAX_OUTPUT; i++) used[i] = -1;
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &meas->rows[i];
        size_t lo = 0, hi = p->nf;
        while (hi - lo > 1) {   /* binary search of the row's frequency */
            size_t mid = (lo + hi) / 2;
            if (p->f[mid] <= r->f_hz) lo = mid; else hi = mid;
        }
        p->row_f[i] = lo;
        if (r->output >= RF_MAX_OUTPUT) {
            predictor_free(p);
            return RF_EINVAL;
        }
        if (r->output >= rf_system_output_count(&p->s)) {
            predictor_free(p);
            return RF_EINVAL;
        }
        if (used[r->output] < 0) {
            used[r->output] = (int)p->nuo;
            p->uo[p->nuo++] = r->output;
        }
        p->row_o[i] = (size_t)used[r->output];
        if (rf_pad_signs(&p->s, r->input, p->sign[r->input]) != RF_OK) {
            predictor_free(p);
            return RF_EINVAL;
        }
    }
    j = p->nf * p->s.nw * p->nuo;
    p->h = malloc(j * sizeof *p->h);
    if (!p->h) {
        predictor_free(p);
        return RF_ENOMEM;
    }
    return RF_OK;
}

/* Amplitude and phase of every row for model m. */
static rf_status predictor_run(predictor *p, const rf_model *m, double *amp, double *ph)
{
    rf_system s;
    rf_frf *w;
    rf_output outs[RF_MAX_OUTPUT];
    size_t q, i, nw = p->s.nw, nuo = p->nuo;
    double complex *col;
    rf_status st;
    if ((st = rf_system_assemble(m, &s)) != RF_OK) return st;
    if (s.nw != nw || p->nf == 0 || nuo == 0) return RF_EINVAL;
    /* the outputs of this model: travel reads the body point above the
     * wheel, which moves with a, b, tf, tr */
    for (q = 0; q < nuo; q++)
        if ((st = rf_system_output(&s, p->uo[q], &outs[q])) != RF_OK) return st;
    w = rf_frf_alloc(&s);
    col = malloc(p->nf * nuo * sizeof *col);
    if (!w || !col) {
        rf_frf_free(w);
        free(col);
        return RF_ENOMEM;
    }
    for (q = 0; q < nw; q++) {
        rf_input in;
        size_t k, o;
        if ((st = rf_system_input(&s, s.wheel[q], 0, &in)) != RF_OK) break;
        st = rf_frf_batch_eval(w, &in, outs, nuo, p->f, p->nf, col, NULL);
        if (st == RF_EINVAL) break;
        st = RF_OK;   /* an ill-conditioned or singular frequency is judged by the loss */
        for (k = 0; k < p->nf; k++)
            for (o = 0; o < nuo; o++) p->h[(k * nw + q) * nuo + o] = col[k * nuo + o];
    }
    rf_frf_free(w);
    free(col);
    if (st != RF_OK) return st;
    for (i = 0; i < p->meas->n; i++) {
        const rf_meas_row *r = &p->meas->rows[i];
        const double complex *hk = &p->h[p->row_f[i] * nw * nuo + p->row_o[i]];
        double complex z = 0;
        for (q = 0; q < nw; q++) z += p->sign[r->input][q] * hk[q * nuo];
        amp[i] = cabs(z) * r->road_amp_m;
        ph[i] = carg(z) * (180.0 / RF_PI);
        if (!isfinite(amp[i])) amp[i] = ph[i] = NAN;
    }
    return RF_OK;
}

/* m with the effects applied; RF_EINVAL when the result is not a valid model. */
static rf_status apply(const rf_model *base, const rf_fp_effect *e, const double *v, size_t n,
                       rf_model *m)
{
    size_t i;
    *m = *base;
    for (i = 0; i < n; i++) {
        if (e[i].key < 0) continue;   /* none, or a corner effect: not a key */
        if (e[i].key >= RF_KEY_COUNT || !rf_model_key_valid(base->kind, (rf_key)e[i].key))
            return RF_EINVAL;
        m->v[e[i].key] = v[i];
        m->set[e[i].key] = 1;
    }
    return rf_model_validate(m, NULL, NULL, 0) == RF_OK ? RF_OK : RF_EINVAL;
}


/* ---- the diagnosis's working state --------------------------------------- */

enum { SET_TRAIN, SET_HELD, SET_ALL };

typedef struct {
    const rf_model *m;
    const rf_measured *meas;
    predictor p;
    double *amp, *ph;             /* current prediction of every row */
    double *mean, *h2, *h3;       /* ... its mean and harmonics (0 for a linear model) */
    unsigned char *held;          /* row held out of every fit */
    double sa, sp;                /* scatter: ln amplitude, phase deg */
    double floor, sm;             /* harmonics' noise floor, mean's scatter (of amp) */
    /* the loss reads the rows' means and harmonics: off while describing
     * functions that predict none screen the nonlinear effects */
    int harm;
    /* the effects held fixed while another is fitted */
    rf_fp_effect fixed;
    double fixed_value;
    int nfixed;
    /* the effect being fitted; its second parameter along a 1-D fit equals
     * the first (a damper's c_comp = c_reb) */
    const rf_fp_effect *e;
    int set;
    rf_status st;
    /* test points (input, f, A) for the corner effects' predictors */
    size_t npt, *row_pt;
    int *pt_in;
    double *pt_f, *pt_a;
    int df;                       /* corner effects by describing functions */
    double refine_step;           /* golden-section half width around a start, ln */
    rf_rig_options rig;
    rf_parallel *pool;            /* threads for the rig runs (NULL: this one) */
    rf_rig_harmonics *pt_h;       /* per point, RF_MAX_OUTPUT: the rig's results */
    rf_status *pt_st;
    unsigned char *pt_need;       /* per point: a row of the current set uses it */
} fp;

static int in_set(const fp *d, size_t i, int set)
{
    return set == SET_ALL || (set == SET_HELD) == (d->held[i] != 0);
}

/* Unique (input, f, A) test points of the rows; one rig run gives every
 * output of a point. */
static rf_status make_points(fp *d)
{
    size_t n = d->meas->n, i, k;
    d->row_pt = malloc(n * sizeof *d->row_pt);
    d->pt_in = malloc(n * sizeof *d->pt_in);
    d->pt_f = malloc(2 * n * sizeof *d->pt_f);
    d->pt_st = malloc(n * sizeof *d->pt_st);
    d->pt_need = malloc(n);
    d->pt_h = malloc(n * RF_MAX_OUTPUT * sizeof *d->pt_h);
    if (!d->row_pt || !d->pt_in || !d->pt_f || !d->pt_st || !d->pt_need || !d->pt_h)
        return RF_ENOMEM;
    d->pt_a = d->pt_f + n;
    d->npt = 0;
    for (i = 0; i < n; i++) {   /* rows of one point are usually adjacent: look back first */
        const rf_meas_row *r = &d->meas->rows[i];
        for (k = d->npt; k-- > 0;)
            if (d->pt_in[k] == r->input && d->pt_f[k] == r->f_hz && d->pt_a[k] == r->road_amp_m) break;
        if (k == (size_t)-1) {
            k = d->npt++;
            d->pt_in[k] = r->input;
            d->pt_f[k] = r->f_hz;
            d->pt_a[k] = r->road_amp_m;
        }
        d->row_pt[i] = k;
    }
    return RF_OK;
}

/* The relative coordinate of a corner effect: s = g·x (+ the pad for the tire). */
static int corner_row(const rf_system *s, int corner, int wheel, double complex *g, int *tire)
{
    rf_output o;
    char name[RF_NAME_MAX + 8];
    size_t i;
    memset(g, 0, RF_MAX_DOF * sizeof *g);
    *tire = corner == RF_CORNER_TIRE_LIFTOFF || corner == RF_CORNER_TIRE_STIFFENING;
    if (*tire) {
        g[s->nbody + (size_t)wheel] = -1;
        return 1;
    }
    snprintf(name, sizeof name, "travel_%s", s->wheel[wheel]);
    if (rf_system_output_find(s, name, &o) != RF_OK) return 0;
    for (i = 0; i < s->n; i++) g[i] = o.ck[i];
    if (corner == RF_CORNER_FRICTION_BODY) g[s->nbody + (size_t)wheel] += 1;
    return 1;
}

/* Describing-function gain of a corner element at |S| (its force F_e = N·S
 * along −g, on top of the linear model): friction j·4F/(π|S|) (slipping
 * all cycle), the top mount's series impedance minus the damper it
 * replaces (exact), an asymmetric damper jω((c_comp + c_reb)/2 − cs) (its
 * fundamental, any |S|), lift-off (kt + jωct)·(ρ − 1) with ρ = 1/2 +
 * (asin r + r·sqrt(1 − r²))/π, r = L/(|kt + jωct|·|S|) < 1 the tire force's
 * fundamental share in contact, a progressive tire ¾·k3·|S|². */
static double complex df_gain(const rf_model *m, const rf_system *s, const rf_corner_effect *x,
                              double w, double S)
{
    int front = s->wheel_x[x->wheel] > 0;
    double cs = m->v[front ? RF_K_CSF : RF_K_CSR], kt = m->v[front ? RF_K_KTF : RF_K_KTR];
    double ct = m->v[front ? RF_K_CTF : RF_K_CTR], v = x->p[0];
    switch (x->kind) {
    case RF_CORNER_FRICTION_SUSP:
    case RF_CORNER_FRICTION_BODY: return I * 4 * v / (RF_PI * fmax(S, 1e-300));
    case RF_CORNER_DAMPER_TOPMOUNT: {
        double complex z = I * w * cs;
        return z * v / (v + z) - z;
    }
    case RF_CORNER_DAMPER_ASYM: return I * w * (0.5 * (v + x->p[1]) - cs);
    case RF_CORNER_TIRE_LIFTOFF: {
        double complex kc = kt + I * w * ct;
        double r = v / (cabs(kc) * fmax(S, 1e-300));
        return r >= 1 ? 0 : kc * (0.5 + (asin(r) + r * sqrt(1 - r * r)) / RF_PI - 1);
    }
    default: return 0.75 * v * S * S;
    }
}

/* Gains that do not depend on |S|: exact from the first pass. */
static int df_fixed_gain(rf_corner_kind k)
{
    return k == RF_CORNER_DAMPER_TOPMOUNT || k == RF_CORNER_DAMPER_ASYM;
}

/* Output o's response y to DOF motion X and pads U at w (0 for a mean). */
static double complex df_output(const rf_output *o, const rf_system *s, const double complex *X,
                                const double complex *U, double w)
{
    double complex y = 0, jw = I * w;
    size_t i;
    for (i = 0; i < s->n; i++) y += (o->ck[i] + jw * o->cc[i]) * X[i];
    for (i = 0; U && i < s->nw; i++) y += (o->dk[i] + jw * o->dc[i]) * U[i];
    return o->deriv == 2 ? -w * w * y : y;
}

/* The mean and second harmonic of the outputs of point k from an
 * asymmetric damper whose travel moves at velocity amplitude V: its force
 * c_m·s' + (Δ/2)|s'| (Δ = c_reb − c_comp) has the mean ΔV/π and a second
 * harmonic of amplitude 2ΔV/(3π) (|sin| = 2/π − 4cos 2θ/(3π) − ...), each
 * through the linear model (at 0 and 2ω, the damper's own c_m at 2ω) along
 * −g. First order in Δ: a start for the rig's fit. */
static rf_status df_asym_harmonics(fp *d, const rf_system *s, const rf_model *mm,
                                   const rf_corner_effect *x, const double complex *g,
                                   double w, double V, size_t k)
{
    size_t n = s->n, i, j, row, perm[RF_MAX_DOF];
    double complex A[RF_MAX_DOF * RF_MAX_DOF], X0[RF_MAX_DOF], X2[RF_MAX_DOF];
    double complex n2 = df_gain(mm, s, x, 2 * w, V);
    double dlt = x->p[1] - x->p[0], w2 = 2 * w;
    for (i = 0; i < n; i++) {
        X0[i] = -g[i] * dlt * V / RF_PI;
        X2[i] = -g[i] * 2 * dlt * V / (3 * RF_PI);
        for (j = 0; j < n; j++) A[i * n + j] = s->k[i * n + j];
    }
    if (rf_linalg_lu_decomp(n, A, perm, NULL) != RF_OK) return RF_EINVAL;
    rf_linalg_lu_solve(n, A, perm, 1, X0);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            A[i * n + j] = s->k[i * n + j] - w2 * w2 * s->m[i * n + j] +
                           I * w2 * s->c[i * n + j] + n2 * g[i] * g[j];
    if (rf_linalg_lu_decomp(n, A, perm, NULL) != RF_OK) return RF_EINVAL;
    rf_linalg_lu_solve(n, A, perm, 1, X2);
    for (row = 0; row < d->meas->n; row++) {
        rf_output o;
        if (d->row_pt[row] != k) continue;
        rf_system_output(s, d->meas->rows[row].output, &o);
        d->mean[row] += o.deriv == 2 ? 0 : creal(df_output(&o, s, X0, NULL, 0));
        d->h2[row] += cabs(df_output(&o, s, X2, NULL, w2));
    }
    return RF_OK;
}

/* Rows by describing functions (exact for the top mount): at each point the
 * linear system with the elements' gains, iterated on their |S|; the
 * asymmetric damper's mean and second harmonic to first order. */
static rf_status df_run(fp *d, const rf_model *mm, const rf_corner_effect *fx, size_t nce)
{
    rf_system s;
    size_t k, i, j, q, n, nw, row;
    double complex g[2][RF_MAX_DOF];
    int tire[2];
    rf_status st;
    if ((st = rf_system_assemble(mm, &s)) != RF_OK) return st;
    n = s.n;
    nw = s.nw;
    for (q = 0; q < nce; q++)
        if (!corner_row(&s, (int)fx[q].kind, (int)fx[q].wheel, g[q], &tire[q])) return RF_EINVAL;
    for (k = 0; k < d->npt; k++) {
        double w = 2 * RF_PI * d->pt_f[k], sign[RF_MAX_WHEEL], S[2], Snew[2];
        double complex A[RF_MAX_DOF * RF_MAX_DOF], b[RF_MAX_DOF], U[RF_MAX_WHEEL], X[RF_MAX_DOF];
        double complex N[2] = {0, 0}, Sc[2] = {0, 0};
        size_t perm[RF_MAX_DOF];
        int it;
        rf_pad_signs(&s, d->pt_in[k], sign);   /* every point: microseconds each */
        for (j = 0; j < nw; j++) U[j] = sign[j] * d->pt_a[k];
        S[0] = S[1] = -1;   /* first pass: the linear model */
        for (it = 0; it < FP_DF_ITER; it++) {
            for (i = 0; i < n; i++) {
                b[i] = 0;
                for (j = 0; j < n; j++)
                    A[i * n + j] = s.k[i * n + j] - w * w * s.m[i * n + j] + I * w * s.c[i * n + j];
                for (j = 0; j < nw; j++) b[i] += (s.kr[i * nw + j] + I * w * s.cr[i * nw + j]) * U[j];
            }
            for (q = 0; q < nce; q++) {
                N[q] = S[q] >= 0 ? df_gain(mm, &s, &fx[q], w, S[q])
                                 : df_fixed_gain(fx[q].kind) ? df_gain(mm, &s, &fx[q], w, 1) : 0;
                for (i = 0; i < n; i++) {
                    for (j = 0; j < n; j++) A[i * n + j] += N[q] * g[q][i] * g[q][j];
                    if (tire[q]) b[i] -= N[q] * g[q][i] * U[fx[q].wheel];
                }
            }
            if (rf_linalg_lu_decomp(n, A, perm, NULL) != RF_OK) return RF_EINVAL;
            memcpy(X, b, n * sizeof *X);
            rf_linalg_lu_solve(n, A, perm, 1, X);
            {
                int done = it > 0;
                for (q = 0; q < nce; q++) {
                    double complex z = 0;
                    for (i = 0; i < n; i++) z += g[q][i] * X[i];
                    if (tire[q]) z += U[fx[q].wheel];
                    Sc[q] = z;
                    Snew[q] = cabs(z);
                    if (S[q] >= 0 && fabs(Snew[q] - S[q]) > FP_DF_TOL * fmax(Snew[q], 1e-300)) done = 0;
                    /* geometric damping of the fixed point on |S| */
                    S[q] = S[q] < 0 ? Snew[q] : sqrt(fmax(S[q], 1e-300) * fmax(Snew[q], 1e-300));
                }
                if (done || nce == 0) break;
            }
        }
        for (row = 0; row < d->meas->n; row++) {
            const rf_meas_row *r = &d->meas->rows[row];
            rf_output o;
            double complex y;
            if (d->row_pt[row] != k) continue;
            rf_system_output(&s, r->output, &o);
            y = df_output(&o, &s, X, U, w);
            for (q = 0; q < nce; q++)   /* the tire force as the pad feels it */
                if (tire[q] && strncmp(o.name, "tire_force_", 11) == 0 &&
                    strcmp(o.name + 11, s.wheel[fx[q].wheel]) == 0)
                    y += N[q] * Sc[q];
            d->amp[row] = cabs(y);
            d->ph[row] = carg(y) * (180.0 / RF_PI);
            d->mean[row] = d->h2[row] = d->h3[row] = 0;
        }
        for (q = 0; q < nce; q++)
            if (fx[q].kind == RF_CORNER_DAMPER_ASYM &&
                (st = df_asym_harmonics(d, &s, mm, &fx[q], g[q], w, w * cabs(Sc[q]), k)) != RF_OK)
                return st;
    }
    return RF_OK;
}

/* Rows by the four-poster rig, at the points rows of d->set need. */
typedef struct {
    fp *d;
    const rf_model *mm;
    const rf_system *s;
    const rf_corner_effect *fx;
    size_t nfx;
} rig_job;

/* Point k of a rig prediction (a job of rf_parallel_run: each writes its
 * own point's results, so any thread count gives the same). */
static int rig_point(void *ctx, size_t k, unsigned thread)
{
    const rig_job *j = ctx;
    fp *d = j->d;
    double sign[RF_MAX_WHEEL];
    (void)thread;
    if (!d->pt_need[k]) return 0;
    rf_pad_signs(j->s, d->pt_in[k], sign);
    d->pt_st[k] = rf_rig_car_point(j->mm, j->fx, j->nfx, &d->rig, d->pt_f[k], d->pt_a[k], sign,
                                   d->pt_h + k * RF_MAX_OUTPUT);
    return 0;
}

static rf_status rig_run(fp *d, const rf_model *mm, const rf_corner_effect *fx, size_t nce)
{
    rf_system s;
    size_t k, i;
    rf_status st;
    if ((st = rf_system_assemble(mm, &s)) != RF_OK) return st;
    memset(d->pt_need, 0, d->npt);
    for (i = 0; i < d->meas->n; i++)
        if (in_set(d, i, d->set)) d->pt_need[d->row_pt[i]] = 1;
    {
        rig_job j = {d, mm, &s, fx, nce};
        rf_parallel_run(d->pool, d->npt, rig_point, &j);
    }
    for (k = 0; k < d->npt; k++) {
        const rf_rig_harmonics *h = d->pt_h + k * RF_MAX_OUTPUT;
        if (!d->pt_need[k]) continue;
        /* a point that never settles still reports its last cycles */
        if ((st = d->pt_st[k]) != RF_OK && st != RF_ENOCONV) return st;
        for (i = 0; i < d->meas->n; i++)
            if (d->row_pt[i] == k) {
                const rf_rig_harmonics *ho = &h[d->meas->rows[i].output];
                d->amp[i] = ho->amp;
                d->ph[i] = ho->phase_deg;
                d->mean[i] = ho->mean;
                d->h2[i] = ho->h2_amp;
                d->h3[i] = ho->h3_amp;
            }
    }
    return RF_OK;
}

/* The rows' prediction with the fixed term and e at (v, v2): the linear
 * model by its FRF; corner effects by describing functions (d->df, and the
 * linear top mount always) or by the rig. v2 is the second parameter of a
 * two-parameter effect (ignored otherwise). */
static rf_status predict(fp *d, const rf_fp_effect *e, double v, double v2)
{
    rf_fp_effect t[2];
    rf_corner_effect fx[2];
    double tv[2] = {0, 0}, tv2[2] = {NAN, NAN};
    size_t n = 0, nce = 0, i;
    int nonlin = 0;
    rf_model mm;
    rf_status st;
    memset(t, 0, sizeof t);
    if (d->nfixed) { t[n] = d->fixed; tv[n++] = d->fixed_value; }
    if (e && !is_none(e)) { t[n] = *e; tv2[n] = v2; tv[n++] = v; }
    for (i = 0; i < n; i++)
        if (t[i].corner >= 0) {
            fx[nce].kind = (rf_corner_kind)t[i].corner;
            fx[nce].wheel = (size_t)t[i].wheel;
            fx[nce].p[0] = tv[i];
            fx[nce++].p[1] = t[i].param2 ? tv2[i] : NAN;
            nonlin |= is_nonlinear(&t[i]);
        }
    if ((st = apply(d->m, t, tv, n, &mm)) != RF_OK) return st;
    if (nce == 0) {
        memset(d->mean, 0, 3 * d->meas->n * sizeof *d->mean);
        return predictor_run(&d->p, &mm, d->amp, d->ph);
    }
    return d->df || !nonlin ? df_run(d, &mm, fx, nce) : rig_run(d, &mm, fx, nce);
}

/* The loss of row i's mean and harmonics, where its table gives them. */
static double harmonic_loss(const fp *d, size_t i)
{
    rf_rig_harmonics h;
    h.mean = d->mean[i];
    h.h2_amp = d->h2[i];
    h.h3_amp = d->h3[i];
    return rf_diag_harmonic_loss(&d->meas->rows[i], &h, d->floor, d->sm);
}

static double loss(const fp *d, int set)
{
    double L = 0;
    size_t i;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (!in_set(d, i, set)) continue;
        if (!isfinite(d->amp[i])) return HUGE_VAL;
        L += rf_diag_huber(log(fmax(d->amp[i], FP_AMP_TINY * r->amp) / r->amp) / d->sa);
        if (isfinite(r->phase_deg))
            L += rf_diag_huber(rf_diag_wrap_deg(d->ph[i] - r->phase_deg) / d->sp);
        if (d->harm) L += harmonic_loss(d, i);
    }
    return isfinite(L) ? L : HUGE_VAL;
}

static size_t count_terms(const fp *d, int set)
{
    size_t i, n = 0;
    for (i = 0; i < d->meas->n; i++)
        if (in_set(d, i, set))
            n += 1u + (isfinite(d->meas->rows[i].phase_deg) ? 1u : 0u) +
                 (d->harm ? rf_diag_harmonic_terms(&d->meas->rows[i]) : 0u);
    return n;
}

static double res_db(const fp *d, size_t i)
{
    double a = d->meas->rows[i].amp;
    return 20 * log10(fmax(d->amp[i], FP_AMP_TINY * a) / a);
}

/* RMS dB gap over rows of set, within band b (−1: all), of one series (−1: all). */
static double gap_db(const fp *d, int set, const double *band_lo, int b, long series_out,
                     int series_in)
{
    double s = 0;
    size_t i, n = 0;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (!in_set(d, i, set)) continue;
        if (b >= 0 && !(r->f_hz >= band_lo[b] && r->f_hz < band_lo[b + 1])) continue;
        if (series_out >= 0 && (r->output != (size_t)series_out || r->input != series_in)) continue;
        s += res_db(d, i) * res_db(d, i);
        n++;
    }
    return n ? sqrt(s / (double)n) : NAN;
}

/* ---- scatter, hold-out, bands ---------------------------------------------- */

typedef struct {
    size_t row;
    size_t output;
    int input;
    double amp, f;
} row_key;

static int by_series(const void *pa, const void *pb)
{
    const row_key *a = pa, *b = pb;
    if (a->output != b->output) return a->output < b->output ? -1 : 1;
    if (a->input != b->input) return a->input < b->input ? -1 : 1;
    if (a->amp != b->amp) return a->amp < b->amp ? -1 : 1;
    return (a->f > b->f) - (a->f < b->f);
}

/* Scatter from second differences of the bare residual along each
 * (output, input, amplitude) series (diag_util.h). */
static rf_status estimate_scatter(fp *d)
{
    size_t n = d->meas->n, i, *sid = malloc(n * sizeof *sid);
    row_key *k = malloc(n * sizeof *k);
    double *ra = malloc(3 * n * sizeof *ra), *rp = ra ? ra + n : NULL, *w = ra ? ra + 2 * n : NULL;
    unsigned char acc[RF_MAX_OUTPUT] = {0};
    if (!sid || !k || !ra) {
        free(sid);
        free(k);
        free(ra);
        return RF_ENOMEM;
    }
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        k[i] = (row_key){i, r->output, r->input, r->road_amp_m, r->f_hz};
    }
    qsort(k, n, sizeof *k, by_series);
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &d->meas->rows[k[i].row];
        sid[i] = i && k[i - 1].output == k[i].output && k[i - 1].input == k[i].input &&
                         k[i - 1].amp == k[i].amp ? sid[i - 1] : i;
        ra[i] = log(fmax(d->amp[k[i].row], FP_AMP_TINY * r->amp) / r->amp);
        rp[i] = isfinite(r->phase_deg) ? rf_diag_wrap_deg(d->ph[k[i].row] - r->phase_deg) : NAN;
    }
    d->sa = rf_diag_second_diff_sigma(ra, sid, n, 0, w);
    d->sp = rf_diag_second_diff_sigma(rp, sid, n, 1, w);
    for (i = 0; i < d->p.nuo; i++) {
        rf_output o;
        if (rf_system_output(&d->p.s, d->p.uo[i], &o) == RF_OK) acc[d->p.uo[i]] = o.deriv == 2;
    }
    rf_diag_harmonic_scatter(d->meas, acc, &d->floor, &d->sm, ra);
    free(sid);
    free(k);
    free(ra);
    return RF_OK;
}

/* The bare model's RMS harmonic residual in scatter units (NaN when the
 * rows have no mean or harmonic columns). */
static double harmonic_z(const fp *d)
{
    size_t i, nt = 0;
    double L = 0;
    for (i = 0; i < d->meas->n; i++) {
        L += harmonic_loss(d, i);
        nt += rf_diag_harmonic_terms(&d->meas->rows[i]);
    }
    return nt ? sqrt(L / (double)nt) : NAN;
}

/* Hold out the middle road amplitude whole (the larger of two) and every
 * FP_HOLD_EVERY-th test frequency of the others; returns the whole
 * amplitude held or NaN. */
static double hold_out(fp *d)
{
    size_t n = d->meas->n, i, nl = 0, nf = d->p.nf;
    double *lev = malloc(n * sizeof *lev), held = NAN;
    if (!lev) return NAN;
    for (i = 0; i < n; i++) lev[i] = d->meas->rows[i].road_amp_m;
    qsort(lev, n, sizeof *lev, rf_cmp_double);
    for (i = 0; i < n; i++)
        if (nl == 0 || lev[i] != lev[nl - 1]) lev[nl++] = lev[i];
    if (nl >= 2) held = nl == 2 ? lev[1] : lev[nl / 2];
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        d->held[i] = r->road_amp_m == held || (nf >= FP_HOLD_EVERY && d->p.row_f[i] % FP_HOLD_EVERY == 1);
    }
    free(lev);
    return held;
}

/* Body modes (named by the body DOF that moves most, pitch and roll scaled
 * to the body points above the wheels) and the wheel-hop range. */
static rf_status bands(const rf_model *m, const rf_system *s, rf_fp_diagnosis *out)
{
    rf_mode modes[RF_MAX_MODE];
    size_t nm, i, j;
    double body_lo = INFINITY, body_hi = -INFINITY;
    double lever[RF_MAX_DOF];
    rf_status st = rf_modal_analyze(s, 1, modes, &nm);
    if (st != RF_OK) return st;
    out->heave_hz = out->pitch_hz = out->roll_hz = NAN;
    out->wheel_hop_lo_hz = INFINITY;
    out->wheel_hop_hi_hz = -INFINITY;
    for (j = 0; j < s->n; j++) lever[j] = 1;
    if (s->nbody >= 2) lever[1] = 0.5 * (m->v[RF_K_A] + m->v[RF_K_B]);
    if (s->nbody >= 3) lever[2] = 0.25 * (m->v[RF_K_TF] + m->v[RF_K_TR]);
    for (i = 0; i < nm; i++) {
        double bmax = 0, wmax = 0;
        size_t jb = 0;
        for (j = 0; j < s->n; j++) {
            double a = cabs(modes[i].shape[j]) * lever[j];
            if (j < s->nbody) {
                if (a > bmax) { bmax = a; jb = j; }
            } else if (j < s->nbody + s->nw && a > wmax) {
                wmax = a;
            }
        }
        if (bmax >= wmax) {
            double *slot = jb == 0 ? &out->heave_hz : jb == 1 ? &out->pitch_hz : &out->roll_hz;
            if (!isfinite(*slot)) *slot = modes[i].fn_hz;
            body_lo = fmin(body_lo, modes[i].fn_hz);
            body_hi = fmax(body_hi, modes[i].fn_hz);
        } else {
            out->wheel_hop_lo_hz = fmin(out->wheel_hop_lo_hz, modes[i].fn_hz);
            out->wheel_hop_hi_hz = fmax(out->wheel_hop_hi_hz, modes[i].fn_hz);
        }
    }
    if (!isfinite(body_lo) || !isfinite(out->wheel_hop_lo_hz)) {   /* degenerate: by order */
        body_lo = modes[0].fn_hz;
        body_hi = fmax(body_lo, isfinite(body_hi) ? body_hi : body_lo);
        out->wheel_hop_lo_hz = fmin(out->wheel_hop_lo_hz, modes[nm - 1].fn_hz);
        out->wheel_hop_hi_hz = fmax(out->wheel_hop_lo_hz, modes[nm - 1].fn_hz);
    }
    out->band_lo[RF_BAND_BELOW_BODY] = -INFINITY;
    out->band_lo[RF_BAND_BODY] = body_lo / sqrt(2.0);
    out->band_lo[RF_BAND_BETWEEN] = body_hi * sqrt(2.0);
    out->band_lo[RF_BAND_WHEEL_HOP] = fmax(out->band_lo[RF_BAND_BETWEEN],
                                           out->wheel_hop_lo_hz / sqrt(2.0));
    out->band_lo[RF_BAND_ABOVE_WHEEL_HOP] = fmax(out->band_lo[RF_BAND_WHEEL_HOP],
                                                 out->wheel_hop_hi_hz * sqrt(2.0));
    out->band_lo[RF_BAND_COUNT] = INFINITY;
    return RF_OK;
}

/* The (output, input, band) with the largest share of the squared residual. */
static void locate(const fp *d, rf_fp_diagnosis *out)
{
    size_t i, j, n = d->meas->n;
    double best = -1;
    out->gap_output = d->meas->rows[0].output;
    out->gap_input = d->meas->rows[0].input;
    out->gap_band = RF_BAND_BELOW_BODY;
    for (i = 0; i < n; i++) {   /* each (output, input, band) once, from its first row */
        const rf_meas_row *r = &d->meas->rows[i];
        rf_band b = rf_band_of(r->f_hz, out->band_lo);
        double ss = 0;
        size_t cnt = 0, first = n;
        for (j = 0; j < n; j++) {
            const rf_meas_row *q = &d->meas->rows[j];
            if (q->output != r->output || q->input != r->input || rf_band_of(q->f_hz, out->band_lo) != b)
                continue;
            if (first == n) first = j;
            ss += res_db(d, j) * res_db(d, j);
            cnt++;
        }
        if (first != i || cnt < 2 || ss <= best) continue;
        best = ss;
        out->gap_output = r->output;
        out->gap_input = r->input;
        out->gap_band = b;
    }
    out->gap_f_lo_hz = INFINITY;
    out->gap_f_hi_hz = -INFINITY;
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        if (r->output != out->gap_output || r->input != out->gap_input ||
            rf_band_of(r->f_hz, out->band_lo) != out->gap_band)
            continue;
        out->gap_f_lo_hz = fmin(out->gap_f_lo_hz, r->f_hz);
        out->gap_f_hi_hz = fmax(out->gap_f_hi_hz, r->f_hz);
    }
}

/* The bare residual at the largest road amplitude minus that at the
 * smallest, matched by (output, input, frequency). */
static void amplitude_dependence(const fp *d, rf_fp_diagnosis *out)
{
    size_t n = d->meas->n, i, j, cnt = 0;
    double amin = INFINITY, amax = -INFINITY, s = 0;
    for (i = 0; i < n; i++) {
        amin = fmin(amin, d->meas->rows[i].road_amp_m);
        amax = fmax(amax, d->meas->rows[i].road_amp_m);
    }
    out->amp_dependence_db = out->amp_dependence_z = 0;
    if (!(amax > amin)) return;
    for (i = 0; i < n; i++) {
        const rf_meas_row *a = &d->meas->rows[i];
        if (a->road_amp_m != amin) continue;
        for (j = 0; j < n; j++) {
            const rf_meas_row *b = &d->meas->rows[j];
            if (b->road_amp_m != amax || b->output != a->output || b->input != a->input ||
                b->f_hz != a->f_hz)
                continue;
            s += (res_db(d, j) - res_db(d, i)) * (res_db(d, j) - res_db(d, i));
            cnt++;
            break;
        }
    }
    if (!cnt) return;
    out->amp_dependence_db = sqrt(s / (double)cnt);
    out->amp_dependence_z = out->amp_dependence_db / (sqrt(2.0) * d->sa * 20 / log(10.0));
}

/* ---- fitting ------------------------------------------------------------- */

static double eval_at(fp *d, double v, double v2)
{
    rf_status st = predict(d, d->e, v, v2);
    if (st == RF_EINVAL) return HUGE_VAL;   /* outside the valid models */
    if (st != RF_OK) {
        d->st = st;
        return HUGE_VAL;
    }
    return loss(d, d->set);
}

static double eval_u(void *ctx, double u)
{
    return eval_at(ctx, exp(u), exp(u));
}

/* Loss at (ln v, ln v2) of d->e's two parameters. */
static double eval_u2(void *ctx, const double *u)
{
    return eval_at(ctx, exp(u[0]), exp(u[1]));
}

/* Nelder–Mead in two dimensions restarted from its best vertex while that
 * lowers the loss by FP_PAIR_TOL (a collapsed simplex); returns the loss. */
static double nelder_mead_restarts(double (*f)(void *ctx, const double *u), void *ctx, double *u,
                                   const double *h, const double *lo, const double *hi)
{
    double L = rf_diag_nelder_mead2(f, ctx, u, h, lo, hi, FP_TOL_LOG, FP_PAIR_MAX_ITER);
    int r;
    for (r = 0; r < FP_PAIR_RESTARTS; r++) {
        double L2 = rf_diag_nelder_mead2(f, ctx, u, h, lo, hi, FP_TOL_LOG, FP_PAIR_MAX_ITER);
        if (L - L2 < FP_PAIR_TOL) return fmin(L, L2);
        L = L2;
    }
    return L;
}

/* Fit both parameters of a two-parameter effect on set from (*v, *v2) by
 * Nelder–Mead in their logarithms, first steps step; returns the loss. */
static double fit_two(fp *d, const rf_fp_candidate *c, int set, double step, double *v,
                      double *v2, int *at_bound)
{
    double u[2], h[2], lo[2], hi[2], L;
    d->e = &c->effect;
    d->set = set;
    u[0] = log(*v);
    u[1] = log(*v2);
    h[0] = h[1] = step;
    lo[0] = lo[1] = log(c->lo);
    hi[0] = hi[1] = log(c->hi);
    L = nelder_mead_restarts(eval_u2, d, u, h, lo, hi);
    *v = exp(u[0]);
    *v2 = exp(u[1]);
    *at_bound = u[0] - lo[0] < 2 * FP_TOL_LOG || hi[0] - u[0] < 2 * FP_TOL_LOG ||
                u[1] - lo[1] < 2 * FP_TOL_LOG || hi[1] - u[1] < 2 * FP_TOL_LOG;
    return L;
}

/* Fit e on set from a coarse grid (or around start), golden section after;
 * *spread receives the grid's loss range (HUGE_VAL when refining). */
static double fit(fp *d, const rf_fp_candidate *c, int set, const double *start, double *v,
                  int *at_bound, double *spread)
{
    double ulo = log(c->lo), uhi = log(c->hi), step = (uhi - ulo) / (FP_GRID - 1);
    double best = 0, Lbest = HUGE_VAL, Lmax = -HUGE_VAL, u, reach = 1;
    size_t i;
    int df = d->df;
    d->e = &c->effect;
    d->set = set;
    if (is_none(&c->effect)) {
        *v = 0;
        *at_bound = 0;
        if (spread) *spread = 0;
        return eval_u(d, 0);
    }
    if (start) {
        best = log(*start);
        step = d->refine_step;   /* a refit on more rows moves the optimum little */
        if (is_nonlinear(&c->effect) && !d->df) {
            /* the rig's loss has steps where elements start to stick: a local
             * grid first, so that the golden section starts in the right dip */
            double b0 = best, h = 2 * step / (FP_LOCAL_GRID - 1);
            for (i = 0; i < FP_LOCAL_GRID; i++) {
                double L;
                u = fmin(uhi, fmax(ulo, b0 - step + h * (double)i));
                L = eval_u(d, u);
                if (L < Lbest) { Lbest = L; best = u; }
            }
            step = h;
        }
    } else {
        /* the coarse grid of a nonlinear effect by describing functions */
        if (is_nonlinear(&c->effect)) {
            d->df = 1;
            reach = FP_DF_REACH;
        }
        for (i = 0; i < FP_GRID; i++) {
            double L;
            u = ulo + step * (double)i;
            L = eval_u(d, u);
            if (L < Lbest) { Lbest = L; best = u; }
            if (L < HUGE_VAL) Lmax = fmax(Lmax, L);
        }
        d->df = df;
        if (df) reach = 1;   /* screening: the describing functions throughout */
    }
    if (spread) *spread = start ? HUGE_VAL : Lmax - Lbest;
    Lbest = rf_diag_golden(eval_u, d, fmax(ulo, best - reach * step),
                           fmin(uhi, best + reach * step), FP_TOL_LOG, &u);
    *v = exp(u);
    *at_bound = u - ulo < 2 * FP_TOL_LOG || uhi - u < 2 * FP_TOL_LOG;
    return Lbest;
}

/* 1-σ of the value from the curvature of the loss in ln v (a χ² in scatter
 * units, scaled by its reduced value when worse than the scatter). */
static double uncertainty(fp *d, const rf_fp_candidate *c, double v, double L0, double scale)
{
    const double h = 0.02;
    double up, um, curv;
    d->e = &c->effect;
    d->set = SET_ALL;
    up = eval_u(d, log(v) + h);
    um = eval_u(d, log(v) - h);
    curv = (up - 2 * L0 + um) / (h * h);
    return curv > 0 ? v * sqrt(2.0 * scale / curv) : INFINITY;
}

/* The loss's gradient and Hessian in (ln v, ln v2) at u, where it is L0, by
 * central differences of FP_TWO_H (the cross term from the diagonal pair);
 * best receives the lowest of the stencil's points, *Lbest its loss. */
static void hessian2(fp *d, const double *u, double L0, double *g, double *H, double *best,
                     double *Lbest)
{
    static const double dir[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};
    double L[6];
    int k;
    *Lbest = L0;
    best[0] = u[0];
    best[1] = u[1];
    for (k = 0; k < 6; k++) {
        double t[2] = {u[0] + FP_TWO_H * dir[k][0], u[1] + FP_TWO_H * dir[k][1]};
        L[k] = eval_u2(d, t);
        if (L[k] < *Lbest) {
            *Lbest = L[k];
            best[0] = t[0];
            best[1] = t[1];
        }
    }
    g[0] = (L[0] - L[1]) / (2 * FP_TWO_H);
    g[1] = (L[2] - L[3]) / (2 * FP_TWO_H);
    H[0] = (L[0] - 2 * L0 + L[1]) / (FP_TWO_H * FP_TWO_H);
    H[3] = (L[2] - 2 * L0 + L[3]) / (FP_TWO_H * FP_TWO_H);
    H[1] = H[2] = (L[4] + L[5] - L[0] - L[1] - L[2] - L[3] + 2 * L0) / (2 * FP_TWO_H * FP_TWO_H);
}

/* Fit both parameters of a two-parameter candidate on set from (*v, *v2)
 * by Newton steps in their logarithms (each rig run costs: from a close
 * start a few steps of seven runs, where Nelder–Mead needs dozens), halved
 * while they raise the loss, until one would lower it by less than
 * FP_PAIR_TOL or move less than FP_TOL_LOG; where the loss is not convex,
 * to the best point of the difference stencil. H receives the last
 * Hessian (for the uncertainty). Returns the loss. */
static double newton_two(fp *d, const rf_fp_candidate *c, int set, double *v, double *v2,
                         int *at_bound, double *H)
{
    double u[2] = {log(*v), log(*v2)}, lo = log(c->lo), hi = log(c->hi), L, g[2];
    int it;
    d->e = &c->effect;
    d->set = set;
    L = eval_u2(d, u);
    for (it = 0; it < FP_TWO_NEWTON_ITER && d->st == RF_OK; it++) {
        double det, du[2], t[2], Lt = HUGE_VAL, sz, best[2], Lb;
        int half;
        hessian2(d, u, L, g, H, best, &Lb);
        det = H[0] * H[3] - H[1] * H[2];
        if (!(det > 0 && H[0] > 0)) {
            if (!(Lb < L)) break;
            u[0] = best[0];
            u[1] = best[1];
            L = Lb;
            continue;
        }
        du[0] = -(H[3] * g[0] - H[1] * g[1]) / det;
        du[1] = -(H[0] * g[1] - H[2] * g[0]) / det;
        sz = fmax(fabs(du[0]), fabs(du[1]));
        if (sz < FP_TOL_LOG || -0.5 * (g[0] * du[0] + g[1] * du[1]) < FP_PAIR_TOL) break;
        for (half = 0; half < FP_TWO_HALVINGS; half++) {
            double k = fmin(1.0, FP_TWO_MAX_STEP / sz) / (double)(1 << half);
            t[0] = fmin(hi, fmax(lo, u[0] + k * du[0]));
            t[1] = fmin(hi, fmax(lo, u[1] + k * du[1]));
            if ((Lt = eval_u2(d, t)) < L) break;
        }
        if (!(Lt < L) && !(Lb < L)) break;
        if (!(Lt <= Lb)) { t[0] = best[0]; t[1] = best[1]; Lt = Lb; }
        u[0] = t[0];
        u[1] = t[1];
        L = Lt;
    }
    *v = exp(u[0]);
    *v2 = exp(u[1]);
    *at_bound = u[0] - lo < 2 * FP_TOL_LOG || hi - u[0] < 2 * FP_TOL_LOG ||
                u[1] - lo < 2 * FP_TOL_LOG || hi - u[1] < 2 * FP_TOL_LOG;
    return L;
}

/* Both parameters' 1-σ from the Hessian H of the loss in their logarithms:
 * covariance 2·scale·H⁻¹ (the loss a χ² in scatter units). */
static void uncertainty2(rf_fp_candidate *c, const double *H, double scale)
{
    double det = H[0] * H[3] - H[1] * H[2];
    c->sigma = det > 0 && H[3] > 0 ? c->value * sqrt(2.0 * scale * H[3] / det) : INFINITY;
    c->sigma2 = det > 0 && H[0] > 0 ? c->value2 * sqrt(2.0 * scale * H[0] / det) : INFINITY;
}

static int by_score(const void *pa, const void *pb)
{
    const rf_fp_candidate *a = pa, *b = pb;
    return (a->score > b->score) - (a->score < b->score);
}

static size_t nparams(const rf_fp_candidate *c)
{
    return is_none(&c->effect) ? 0 : c->effect.param2 ? 2 : 1;
}

/* a is simpler than b: fewer parameters, then linear before nonlinear. */
static int simpler(const rf_fp_candidate *a, const rf_fp_candidate *b)
{
    if (nparams(a) != nparams(b)) return nparams(a) < nparams(b);
    return !is_nonlinear(&a->effect) && is_nonlinear(&b->effect);
}

typedef struct {
    fp *d;
    const rf_fp_candidate *a, *b;
} pair_ctx;

/* Loss at (ln va, ln vb). */
static double eval_pair(void *ctx, const double *u)
{
    pair_ctx *c = ctx;
    c->d->fixed = c->a->effect;
    c->d->fixed_value = exp(u[0]);
    c->d->e = &c->b->effect;
    return eval_u(c->d, u[1]);
}

/* Fit b beside a on set: b with a fixed at *va (from *vb when > 0, else
 * from a coarse grid), then both by Nelder–Mead (two parameters of one
 * body, as a and b, can be strongly correlated). Returns the loss. */
static double fit_pair(fp *d, const rf_fp_candidate *a, double *va, const rf_fp_candidate *b,
                       double *vb, int set, int *at_bound)
{
    pair_ctx c = {d, a, b};
    double u[2], h[2] = {FP_PAIR_STEP, FP_PAIR_STEP}, lo[2], hi[2], L;
    int bb = 0;
    d->nfixed = 1;
    d->fixed = a->effect;
    d->fixed_value = *va;
    fit(d, b, set, *vb > 0 ? vb : NULL, vb, &bb, NULL);
    u[0] = log(*va);
    u[1] = log(*vb);
    lo[0] = log(a->lo); hi[0] = log(a->hi);
    lo[1] = log(b->lo); hi[1] = log(b->hi);
    d->set = set;
    L = nelder_mead_restarts(eval_pair, &c, u, h, lo, hi);
    *va = exp(u[0]);
    *vb = exp(u[1]);
    d->fixed_value = *va;
    *at_bound = u[0] - lo[0] < 2 * FP_TOL_LOG || hi[0] - u[0] < 2 * FP_TOL_LOG ||
                u[1] - lo[1] < 2 * FP_TOL_LOG || hi[1] - u[1] < 2 * FP_TOL_LOG;
    return L;
}

/* A second effect beside the chosen one: every other ranked candidate
 * fitted jointly with it on the train rows, the best pair kept when its
 * held-out score beats the single effect's by more than the parsimony
 * margin, then refitted on every row. */
static rf_status compound(fp *d, rf_fp_diagnosis *out, double scale, size_t nterms_held)
{
    rf_fp_candidate *c0 = &out->cand[0];
    double best_score = c0->score - RF_DIAG_PARSIMONY, b1 = 0, b2 = 0;
    size_t c, best = 0;
    int ab;
    out->neffects = is_none(&c0->effect) ? 0 : 1;
    out->effects[0] = c0->effect;
    out->effect_value[0] = c0->value;
    out->effect_sigma[0] = c0->sigma;
    out->effect_value2[0] = c0->value2;
    out->effect_sigma2[0] = c0->sigma2;
    out->effect_value2[1] = out->effect_sigma2[1] = NAN;   /* pairs are of linear keys */
    out->effects_at_bound = c0->at_bound;
    out->final_gap_after_db = c0->gap_after_db;
    out->final_heldout_gap_after_db = c0->heldout_gap_after_db;
    /* pairs of linear effects (a nonlinear pair would need the rig throughout) */
    if (is_none(&c0->effect) || is_nonlinear(&c0->effect) ||
        c0->loss_heldout <= FP_COMPOUND_MIN_REDUCED * (double)nterms_held)
        return RF_OK;
    for (c = 1; c < out->ncand; c++) {
        rf_fp_candidate *c2 = &out->cand[c];
        double v1 = c0->train_value, v2 = 0, score;
        if (is_none(&c2->effect) || is_nonlinear(&c2->effect) ||
            strcmp(c2->effect.name, c0->effect.name) == 0 ||
            (c2->effect.key >= 0 && c2->effect.key == c0->effect.key))
            continue;
        fit_pair(d, c0, &v1, c2, &v2, SET_TRAIN, &ab);
        if (d->st != RF_OK) break;
        d->fixed_value = v1;
        if ((d->st = predict(d, &c2->effect, v2, NAN)) != RF_OK) break;
        score = loss(d, SET_HELD) / scale + RF_DIAG_PARAM_COST * 2;
        if (score < best_score) {
            best_score = score;
            best = c;
            b1 = v1;
            b2 = v2;
            out->final_heldout_gap_after_db = gap_db(d, SET_HELD, out->band_lo, -1, -1, 0);
        }
    }
    if (d->st == RF_OK && best) {
        fit_pair(d, c0, &b1, &out->cand[best], &b2, SET_ALL, &ab);
        d->fixed_value = b1;
        if (d->st == RF_OK && (d->st = predict(d, &out->cand[best].effect, b2, NAN)) == RF_OK) {
            out->neffects = 2;
            out->effect_value[0] = b1;
            out->effects[1] = out->cand[best].effect;
            out->effect_value[1] = b2;
            out->effects_at_bound = ab;
            out->final_gap_after_db = gap_db(d, SET_ALL, out->band_lo, -1, -1, 0);
            {   /* each term's uncertainty with the other held at its fit */
                double Lall = loss(d, SET_ALL);
                double sc = fmax(1.0, Lall / (double)count_terms(d, SET_ALL));
                out->effect_sigma[1] = uncertainty(d, &out->cand[best], b2, Lall, sc);
                d->fixed = out->cand[best].effect;
                d->fixed_value = b2;
                out->effect_sigma[0] = uncertainty(d, c0, b1, Lall, sc);
            }
        }
    }
    d->nfixed = 0;
    return d->st;
}

/* Per (output, input) series: the gap per band, bare and final. */
static void series_gaps(fp *d, rf_fp_diagnosis *out, int after)
{
    size_t i, k;
    int b;
    for (i = 0; i < d->meas->n; i++) {
        const rf_meas_row *r = &d->meas->rows[i];
        rf_fp_series *s = NULL;
        for (k = 0; k < out->nseries; k++)
            if (out->series[k].output == r->output && out->series[k].input == r->input) {
                s = &out->series[k];
                break;
            }
        if (!s) {
            if (after || out->nseries == RF_FP_MAX_SERIES) continue;
            s = &out->series[out->nseries++];
            s->output = r->output;
            s->input = r->input;
            s->nrows = 0;
        }
        if (after) continue;
        s->nrows++;
    }
    for (k = 0; k < out->nseries; k++) {
        rf_fp_series *s = &out->series[k];
        for (b = 0; b < RF_BAND_COUNT; b++)
            (after ? s->after_db : s->before_db)[b] =
                gap_db(d, SET_ALL, out->band_lo, b, (long)s->output, s->input);
    }
}

/* Progress steps: every candidate, the exact refits, the final refit and
 * the compound stage. */
#define FP_STEPS(ncand) ((ncand) + RF_FP_EXACT + 2)

static void report(const rf_fp_options *opt, size_t done, size_t ncand, const char *name)
{
    if (opt && opt->progress) opt->progress(opt->ctx, done, FP_STEPS(ncand), name);
}

/* The held-out loss and the gaps of candidate cd at its train values. */
static rf_status score_train(fp *d, rf_fp_candidate *cd, const rf_fp_diagnosis *out)
{
    rf_status st;
    size_t i;
    d->set = SET_ALL;
    if ((st = predict(d, &cd->effect, cd->train_value, cd->train_value2)) != RF_OK) return st;
    cd->loss_heldout = loss(d, SET_HELD);
    cd->heldout_gap_after_db = gap_db(d, SET_HELD, out->band_lo, -1, -1, 0);
    cd->value = cd->train_value;
    cd->value2 = cd->train_value2;
    cd->gap_after_db = gap_db(d, SET_ALL, out->band_lo, -1, -1, 0);
    for (i = 0; i < RF_BAND_COUNT; i++)
        cd->band_gap_db[i] = gap_db(d, SET_ALL, out->band_lo, (int)i, -1, 0);
    return RF_OK;
}

/* Candidate e fitted on the train rows (a nonlinear one by describing
 * functions, reading fundamentals only, a two-parameter one along equal
 * parameters) and appended to the ranking, or to the undetermined keys. */
static rf_status screen(fp *d, const rf_fp_effect *e, rf_fp_diagnosis *out)
{
    rf_fp_candidate *cd = &out->cand[out->ncand];
    double spread;
    rf_status st;
    memset(cd, 0, sizeof *cd);
    cd->effect = *e;
    cd->sigma = cd->sigma2 = NAN;
    if (!is_none(e)) bounds(d->m, e, &cd->lo, &cd->hi);
    d->df = is_nonlinear(e);
    d->harm = !d->df;
    fit(d, cd, SET_TRAIN, NULL, &cd->train_value, &cd->at_bound, &spread);
    d->harm = 1;
    cd->train_value2 = e->param2 ? cd->train_value : NAN;
    if (d->st != RF_OK || (!is_none(e) && spread < FP_UNDETERMINED)) {
        d->df = 0;
        if (d->st == RF_OK) out->undetermined[out->nundetermined++] = *e;
        return d->st;
    }
    st = score_train(d, cd, out);
    d->df = 0;
    if (st == RF_OK) out->ncand++;
    return st;
}

/* A nonlinear candidate refitted on the train rows with the rig, from its
 * describing-function optimum: a one-parameter one by a local grid and
 * golden section; a two-parameter one first by describing functions with
 * its mean and second harmonic (which the fundamental leaves free), then by
 * Nelder–Mead on the rig. */
static double refit_train(fp *d, rf_fp_candidate *cd)
{
    double H[4], L = HUGE_VAL;
    if (cd->effect.param2) {
        d->df = 1;
        fit_two(d, cd, SET_TRAIN, FP_PAIR_STEP, &cd->train_value, &cd->train_value2, &cd->at_bound);
        d->df = 0;
        if (d->st == RF_OK)
            L = newton_two(d, cd, SET_TRAIN, &cd->train_value, &cd->train_value2, &cd->at_bound, H);
        return L;
    }
    d->refine_step = FP_DF_REACH * (log(cd->hi) - log(cd->lo)) / (FP_GRID - 1);
    L = fit(d, cd, SET_TRAIN, &cd->train_value, &cd->train_value, &cd->at_bound, NULL);
    d->refine_step = 0.25;
    return L;
}

/* The exact fits as starts for each other: candidate b of the same kind as
 * a (another corner) at a's train values, kept when its train loss is lower
 * there. The rig's loss is rough (steps where an element sticks), so two
 * searches can end in different dips where the data cannot tell the
 * corners apart (a mirror corner of a symmetric car has the same loss); so
 * such corners end tied and the ranking says it is unsure. */
static rf_status cross_starts(fp *d, rf_fp_diagnosis *out, const size_t *ix, double *Ltrain,
                              size_t nx)
{
    size_t i, j;
    rf_status st = RF_OK;
    for (i = 0; i < nx && st == RF_OK; i++)
        for (j = 0; j < nx && st == RF_OK; j++) {
            rf_fp_candidate *a = &out->cand[ix[i]], *b = &out->cand[ix[j]];
            double L;
            if (i == j || a->effect.corner != b->effect.corner) continue;
            d->e = &b->effect;
            d->set = SET_TRAIN;
            L = eval_at(d, a->train_value, a->train_value2);
            if ((st = d->st) != RF_OK || !(L < Ltrain[j])) continue;
            b->train_value = a->train_value;
            b->train_value2 = a->train_value2;
            Ltrain[j] = L;
            st = score_train(d, b, out);
        }
    return st;
}

/* The best RF_FP_EXACT nonlinear candidates refitted with the rig; the
 * others leave the ranking (counted in nscreened). */
static rf_status refit_exact(fp *d, rf_fp_diagnosis *out, const rf_fp_options *opt, size_t ncand)
{
    unsigned char picked[RF_FP_MAX_CAND] = {0};
    size_t k, c, w = 0, nrefit = 0, ix[RF_FP_EXACT];
    double Ltrain[RF_FP_EXACT];
    rf_status st = RF_OK;
    for (k = 0; k < RF_FP_EXACT; k++) {
        size_t b = out->ncand;
        for (c = 0; c < out->ncand; c++)
            if (is_nonlinear(&out->cand[c].effect) && !picked[c] &&
                (b == out->ncand || out->cand[c].loss_heldout < out->cand[b].loss_heldout))
                b = c;
        if (b == out->ncand) break;
        picked[b] = 1;
    }
    for (c = 0; c < out->ncand && st == RF_OK; c++) {
        rf_fp_candidate cd = out->cand[c];
        if (is_nonlinear(&cd.effect)) {
            if (!picked[c]) {
                out->nscreened++;
                continue;
            }
            report(opt, ncand + nrefit, ncand, cd.effect.name);
            Ltrain[nrefit] = refit_train(d, &cd);
            ix[nrefit++] = w;
            if ((st = d->st) == RF_OK) st = score_train(d, &cd, out);
        }
        out->cand[w++] = cd;
    }
    out->ncand = w;
    return st == RF_OK ? cross_starts(d, out, ix, Ltrain, nrefit) : st;
}

/* The chosen candidate refitted on every row, with its uncertainty, and
 * left predicted. */
static rf_status refit_chosen(fp *d, rf_fp_diagnosis *out)
{
    rf_fp_candidate *cd = &out->cand[0];
    int has = !is_none(&cd->effect);
    double L, H[4];
    rf_status st;
    size_t i;
    if (cd->effect.param2) {
        L = newton_two(d, cd, SET_ALL, &cd->value, &cd->value2, &cd->at_bound, H);
    } else {
        if (is_nonlinear(&cd->effect)) d->refine_step = 0.1;   /* the rig: each step costs */
        L = fit(d, cd, SET_ALL, has ? &cd->train_value : NULL, &cd->value, &cd->at_bound, NULL);
        d->refine_step = 0.25;
    }
    d->set = SET_ALL;
    if ((st = d->st) != RF_OK) return st;
    if ((st = predict(d, &cd->effect, cd->value, cd->value2)) != RF_OK) return st;
    cd->gap_after_db = gap_db(d, SET_ALL, out->band_lo, -1, -1, 0);
    for (i = 0; i < RF_BAND_COUNT; i++)
        cd->band_gap_db[i] = gap_db(d, SET_ALL, out->band_lo, (int)i, -1, 0);
    if (has) {
        double sc = fmax(1.0, L / (double)count_terms(d, SET_ALL));
        if (cd->effect.param2)
            uncertainty2(cd, H, sc);
        else
            cd->sigma = uncertainty(d, cd, cd->value, L, sc);
    }
    if ((st = d->st) != RF_OK) return st;
    return predict(d, &cd->effect, cd->value, cd->value2);
}

static void fp_close(fp *d)
{
    predictor_free(&d->p);
    free(d->amp);
    free(d->held);
    free(d->row_pt);
    free(d->pt_in);
    free(d->pt_f);
    free(d->pt_st);
    free(d->pt_need);
    free(d->pt_h);
    rf_parallel_free(d->pool);
}

/* The working state for model m and the rows of meas, every row in the
 * set; fp_close frees it, also after a failure. */
static rf_status fp_open(fp *d, const rf_model *m, const rf_measured *meas, unsigned nthreads)
{
    size_t n = meas->n;
    rf_status st;
    memset(d, 0, sizeof *d);
    d->m = m;
    d->meas = meas;
    if ((st = predictor_init(&d->p, m, meas)) != RF_OK) return st;
    d->amp = malloc(5 * n * sizeof *d->amp);
    d->held = malloc(n);
    if (!d->amp || !d->held) return RF_ENOMEM;
    d->ph = d->amp + n;
    d->mean = d->amp + 2 * n;
    d->h2 = d->amp + 3 * n;
    d->h3 = d->amp + 4 * n;
    d->harm = 1;
    memset(d->held, 0, n);
    if ((st = make_points(d)) != RF_OK) return st;
    /* without threads (none wanted, or none to be had) on this one: the
     * result is the same */
    if (nthreads != 1) d->pool = rf_parallel_alloc(nthreads);
    d->set = SET_ALL;
    d->refine_step = 0.25;
    d->rig = rf_rig_options_default();
    d->rig.steady_tol = FP_RIG_STEADY_TOL;
    d->rig.max_time_s = FP_RIG_MAX_TIME_S;
    return RF_OK;
}

rf_status rf_fourposter_predict(const rf_model *m, const rf_fp_effect *e, const double *v,
                                const double *v2, size_t n, const rf_measured *meas,
                                unsigned nthreads, double *amp, double *phase_deg)
{
    fp d;
    rf_status st;
    if (!m || !meas || !amp || !phase_deg || (n && (!e || !v)) || n > 2 ||
        m->kind == RF_QUARTER)
        return RF_EINVAL;
    if ((st = fp_open(&d, m, meas, nthreads)) == RF_OK) {
        d.nfixed = n == 2;
        if (n == 2) {
            d.fixed = e[0];
            d.fixed_value = v[0];
        }
        st = predict(&d, n ? &e[n - 1] : NULL, n ? v[n - 1] : 0, n && v2 ? v2[n - 1] : NAN);
    }
    if (st == RF_OK) {
        memcpy(amp, d.amp, meas->n * sizeof *amp);
        memcpy(phase_deg, d.ph, meas->n * sizeof *phase_deg);
    }
    fp_close(&d);
    return st;
}

rf_status rf_fourposter_diagnose(const rf_model *m, const rf_measured *meas,
                                 const rf_fp_effect *cands, size_t ncand,
                                 const rf_fp_options *opt, rf_fp_diagnosis *out)
{
    rf_fp_effect all[RF_FP_MAX_CAND];
    size_t n, c, nterms_held, i;
    double scale = 1;
    int auto_cands = 0, nonlinear_ok;
    fp d;
    rf_status st;
    if (!m || !meas || !out || m->kind == RF_QUARTER || meas->n < RF_DIAG_MIN_ROWS ||
        ncand > RF_FP_MAX_CAND || (cands && ncand == 0))
        return RF_EINVAL;
    if (!cands) {
        ncand = rf_fourposter_candidates(m, all, RF_FP_MAX_CAND);
        cands = all;
        auto_cands = 1;
    }
    memset(out, 0, sizeof *out);
    n = meas->n;
    if ((st = fp_open(&d, m, meas, opt ? opt->nthreads : 0)) != RF_OK) goto done;
    out->n_rows = n;
    out->heldout_amp_m = hold_out(&d);
    for (i = 0; i < n; i++) out->n_heldout += d.held[i];
    if ((st = bands(m, &d.p.s, out)) != RF_OK) goto done;

    /* the bare model */
    if ((st = predict(&d, NULL, 0, NAN)) != RF_OK) goto done;
    out->gap_before_db = gap_db(&d, SET_ALL, out->band_lo, -1, -1, 0);
    out->heldout_gap_before_db = gap_db(&d, SET_HELD, out->band_lo, -1, -1, 0);
    for (i = 0; i < RF_BAND_COUNT; i++)
        out->band_gap_before_db[i] = gap_db(&d, SET_ALL, out->band_lo, (int)i, -1, 0);
    if ((st = estimate_scatter(&d)) != RF_OK) goto done;
    out->scatter_assumed = !isfinite(d.sa) || !isfinite(d.sp);
    if (!isfinite(d.sa)) d.sa = FP_ASSUMED_AMP_REL;
    if (!isfinite(d.sp)) d.sp = FP_ASSUMED_PHASE_DEG;
    d.sa = fmax(d.sa, FP_MIN_AMP_REL);
    d.sp = fmax(d.sp, FP_MIN_PHASE_DEG);
    out->noise_amp_rel = d.sa;
    out->noise_phase_deg = d.sp;
    out->noise_floor_rel = d.floor;
    out->noise_mean_rel = d.sm;
    out->harmonic_z = harmonic_z(&d);
    locate(&d, out);
    amplitude_dependence(&d, out);
    series_gaps(&d, out, 0);
    nterms_held = count_terms(&d, SET_HELD);

    /* each candidate on the train rows; nonlinear corner effects screened by
     * describing functions, and only when the residual depends on the pad
     * amplitude or the rows' harmonics exceed the scatter (unless asked for
     * by name) */
    nonlinear_ok = !auto_cands || (isfinite(out->heldout_amp_m) &&
                                   out->amp_dependence_z > FP_NONLINEAR_Z) ||
                   out->harmonic_z > FP_NONLINEAR_Z;
    for (c = 0; c < ncand; c++) {
        report(opt, c, ncand, cands[c].name);
        if (is_nonlinear(&cands[c]) && !nonlinear_ok) continue;
        if ((st = screen(&d, &cands[c], out)) != RF_OK) goto done;
    }
    if ((st = refit_exact(&d, out, opt, ncand)) != RF_OK) goto done;
    if (out->ncand == 0) { st = RF_EINVAL; goto done; }

    /* rank; the simplest among the indistinguishable first */
    {
        double best = HUGE_VAL;
        size_t pick = 0;
        rf_fp_candidate chosen;
        for (c = 0; c < out->ncand; c++) best = fmin(best, out->cand[c].loss_heldout);
        scale = fmax(1.0, best / (double)(nterms_held ? nterms_held : 1));
        for (c = 0; c < out->ncand; c++)
            out->cand[c].score = out->cand[c].loss_heldout / scale +
                                 RF_DIAG_PARAM_COST * (double)nparams(&out->cand[c]);
        qsort(out->cand, out->ncand, sizeof out->cand[0], by_score);
        for (c = 1; c < out->ncand && out->cand[c].score <= out->cand[0].score + RF_DIAG_PARSIMONY; c++)
            if (simpler(&out->cand[c], &out->cand[pick])) pick = c;
        chosen = out->cand[pick];
        memmove(&out->cand[1], &out->cand[0], pick * sizeof out->cand[0]);
        out->cand[0] = chosen;
        out->unsure = n < RF_DIAG_FEW_ROWS;
        if (out->unsure)
            rf_errorf(out->why, sizeof out->why,
                     "too few rows to estimate the scatter and separate the candidates");
        for (c = 1; !out->unsure && c < out->ncand; c++)
            if (out->cand[c].score <= out->cand[0].score + RF_DIAG_PARSIMONY &&
                !simpler(&out->cand[0], &out->cand[c])) {
                const rf_fp_effect *a = &out->cand[0].effect, *b = &out->cand[c].effect;
                out->unsure = 1;
                if (a->corner >= 0 && a->corner == b->corner &&
                    d.p.s.wheel_x[a->wheel] == d.p.s.wheel_x[b->wheel])
                    rf_errorf(out->why, sizeof out->why, "%s and %s (the other side of the "
                              "axle) explain the data equally: a left-right symmetric car under "
                              "these inputs and outputs cannot tell them apart; roll or warp rows, "
                              "or outputs on both sides, would", a->name, b->name);
                else
                    rf_errorf(out->why, sizeof out->why, "%s explains the data as well as %s, "
                              "within the scatter", b->name, a->name);
            }
    }
    report(opt, ncand + RF_FP_EXACT, ncand, out->cand[0].effect.name);
    if ((st = refit_chosen(&d, out)) != RF_OK) goto done;
    report(opt, ncand + RF_FP_EXACT + 1, ncand, "compound");
    if ((st = compound(&d, out, scale, nterms_held)) != RF_OK) goto done;
    /* the final model's prediction, for the gaps per series */
    d.set = SET_ALL;
    d.nfixed = out->neffects == 2;
    d.fixed = out->effects[0];
    d.fixed_value = out->effect_value[0];
    if ((st = predict(&d, out->neffects ? &out->effects[out->neffects - 1] : NULL,
                      out->neffects ? out->effect_value[out->neffects - 1] : 0,
                      out->neffects ? out->effect_value2[out->neffects - 1] : NAN)) != RF_OK)
        goto done;
    for (i = 0; i < RF_BAND_COUNT; i++)
        out->final_band_gap_db[i] = gap_db(&d, SET_ALL, out->band_lo, (int)i, -1, 0);
    series_gaps(&d, out, 1);
    report(opt, FP_STEPS(ncand), ncand, "");
    st = RF_OK;
done:
    fp_close(&d);
    return st;
}
