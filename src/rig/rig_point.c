/* ridefrf — a point of the virtual quarter-car rig (rig.h) on a sine road, to
 * steady state, and its harmonics.
 *
 * Steady state: start from the steady state of a linearised rig (describing
 * functions: damper, friction c_eq = 4F/(πωV), k_eq = kt + ¾k3X², lift-off,
 * and the mean offsets that asymmetric effects cause; a friction element
 * that can hold all cycle starts exactly locked); run settle_cycles (2);
 * then compare the harmonics of consecutive blocks of measure_cycles (3). A
 * transient decaying as exp(−σt) leaves, after a block change δ, a remainder
 * of about δ·r/(1 − r), r = exp(−σ·T_block), σ the slowest decay rate of the
 * linearised rig; the block is accepted when δ/(1 − r) < steady_tol (1e-5;
 * 1e-4 for mean, h2, h3). With no effect this takes 8 cycles; the practice
 * cases' simulator settled >= max(8 s, 10 cycles) and agrees (tests). */
#include <float.h>
#include <math.h>
#include <string.h>
#include "ridefrf/closed.h"
#include "ridefrf/rig.h"
#include "internal.h"
#include "rig_impl.h"

/* Describing-function iterations for the initial state. */
#define RIG_DF_ITER 12
/* Cap on the extrapolation factor 1/(1 − r) of the steady-state test
 * (undamped models: the exact linear start leaves no transient). */
#define RIG_MAX_EXTRAP 1000.0

/* Simulate one cycle from the current state, adding to sums; fn (if set)
 * receives the grid samples. */
static void run_cycle(sim *s, block_sums sums, rf_rig_sample_fn fn, void *ctx, double t0)
{
    double sn = 0, cs = 1, w0[NSUM], wm[NSUM], we[NSUM];
    size_t k;
    rf_rig_weights(sn, cs, w0);
    for (k = 0; k < s->n; k++) {
        double s1, c1, s2, c2;
        if (fn) {
            double o[RF_RIG_NOUT];
            rf_rig_outputs(s->y, s->k1, s->ft, o);
            fn(ctx, t0 + (double)k * s->h, s->r.amp * sn, o);
        }
        s1 = sn * s->cd + cs * s->sd;
        c1 = cs * s->cd - sn * s->sd;
        if (k + 1 == s->n) {
            s2 = 0;
            c2 = 1;
        } else {
            s2 = s1 * s->cd + c1 * s->sd;
            c2 = c1 * s->cd - s1 * s->sd;
        }
        rf_rig_weights(s1, c1, wm);
        rf_rig_weights(s2, c2, we);
        {
            double aw = s->r.amp * s->r.w;
            rig_in i0 = {s->r.amp * sn, aw * cs, 0}, im = {s->r.amp * s1, aw * c1, 0};
            rig_in ie = {s->r.amp * s2, aw * c2, 0};
            rf_rig_step(s, (double)k * s->h, &i0, &im, &ie, w0, wm, we, sums);
        }
        sn = s2;
        cs = c2;
        memcpy(w0, we, sizeof w0);
    }
}

/* Complex amplitude of harmonic k (a_sin + j a_cos) from block integrals
 * over duration dur. */
static double complex harmonic(const double *sum, int k, double dur)
{
    return CMPLX(2.0 * sum[2 * k - 1] / dur, 2.0 * sum[2 * k] / dur);
}

static void harmonics_of(block_sums sums, double dur, rf_rig_harmonics *out)
{
    int q;
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double complex x1 = harmonic(sums[q], 1, dur);
        double ph = atan2(cimag(x1), creal(x1)) * (360.0 / RF_TWO_PI);
        if (ph <= -180.0) ph += 360.0;
        out[q].amp = cabs(x1);
        out[q].phase_deg = out[q].amp > 0 ? ph : 0.0;
        out[q].mean = sums[q][0] / dur;
        out[q].h2_amp = cabs(harmonic(sums[q], 2, dur));
        out[q].h3_amp = cabs(harmonic(sums[q], 3, dur));
    }
}

/* The mean and the 2nd/3rd harmonics are evidence at the 0.1 %-of-the-
 * fundamental level (the practice data's noise floor), so their block
 * change is held to this multiple of steady_tol; the slow mean drift of
 * asymmetric effects would otherwise set the run length. */
#define RIG_OTHER_TOL_FACTOR 10.0

/* Largest change between two blocks' harmonics, relative to each output's
 * fundamental (floor: scale[q], a small part of its linear estimate). */
static double block_change(block_sums a, block_sums b, double dur, const double *scale)
{
    double worst = 0;
    int q, k;
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double ref = cabs(harmonic(b[q], 1, dur)) + scale[q], d1, d;
        d1 = cabs(harmonic(a[q], 1, dur) - harmonic(b[q], 1, dur));
        d = fabs(a[q][0] - b[q][0]) / dur;
        for (k = 2; k <= 3; k++) d = fmax(d, cabs(harmonic(a[q], k, dur) - harmonic(b[q], k, dur)));
        d = fmax(d1, d / RIG_OTHER_TOL_FACTOR);
        if (ref > 0) worst = fmax(worst, d / ref);
    }
    return worst;
}

/* ---- linearised rig: the initial state ------------------------------------ */

typedef struct {
    double complex xs, xu, p;   /* complex amplitudes, x(t) = Im(X e^{jωt}) */
    double mean;                /* static offset of zs, zu and p */
    double mean_travel;         /* extra offset of zs and p (damper bias) */
    double cd, cfb, cfs, kt;    /* equivalent coefficients used */
} lin_state;

static void lin_solve(const rig *r, double w, double cd, double cfb, double cfs, double kt,
                      lin_state *ls)
{
    double complex jw = CMPLX(0, w), zd, zs, zt;
    zd = r->mount ? rf_describing_mount(jw * cd, r->kb) : jw * cd;
    zs = r->ks + zd + jw * cfs;
    zt = kt + jw * r->ct;
    (void)rf_closed_quarter_solve(r->ms, r->mu, jw, zs, zt, jw * cfb, r->amp, 0, 0, &ls->xs,
                                  &ls->xu);
    ls->p = r->mount ? (r->kb * ls->xs + jw * cd * ls->xu) / (r->kb + jw * cd) : ls->xs;
    ls->cd = cd;
    ls->cfb = cfb;
    ls->cfs = cfs;
    ls->kt = kt;
}

/* Mean of the damper force at velocity amplitude V (asymmetric dampers
 * push the body off its static position). */
static double damper_bias(const rig *r, double V)
{
    double s = 0;
    int i;
    if (r->damp == DAMP_LIN) return 0;
    if (r->damp == DAMP_ASYM) return (r->c_reb - r->c_comp) * V / 3.14159265358979323846;
    for (i = 0; i < RIG_DF_POINTS; i++)
        s += rf_rig_damper_force(r, V * sin(RF_TWO_PI * (i + 0.5) / RIG_DF_POINTS));
    return s / RIG_DF_POINTS;
}

/* Exactly locked starts: a friction element that can hold through the whole
 * linear locked cycle starts stuck (undamped locked systems would otherwise
 * keep their start-up transient for ever). Returns 1 when used. */
static int lin_locked(const rig *r, lin_state *ls)
{
    double w = r->w;
    double complex jw = CMPLX(0, w), zt = r->kt + jw * r->ct;
    memset(ls, 0, sizeof *ls);
    ls->cd = rf_rig_damper_ceq(r, 0);
    ls->kt = r->kt;
    if (r->liftoff || r->k3 != 0 || r->damp != DAMP_LIN) return 0;
    if (r->fr[1] > 0 && r->fr[0] == 0) {
        double complex x = zt * r->amp / (-w * w * (r->ms + r->mu) + zt);
        double complex hold = -w * w * r->mu * x - zt * (r->amp - x);
        if (cabs(hold) <= r->fr[1] * (1 - 1e-9)) {
            ls->xs = ls->xu = ls->p = x;
            return 1;
        }
    }
    if (r->fr[0] > 0 && r->fr[1] == 0) {
        double cd = r->cs;
        double complex zd = r->mount ? rf_describing_mount(jw * cd, r->kb) : jw * cd;
        double complex xu = zt * r->amp / (-w * w * r->mu + r->ks + zd + zt);
        double complex hold = (r->ks + zd) * xu;
        if (cabs(hold) <= r->fr[0] * (1 - 1e-9)) {
            ls->xs = 0;
            ls->xu = xu;
            ls->p = r->mount ? jw * cd * xu / (r->kb + jw * cd) : 0;
            return 1;
        }
    }
    return 0;
}

/* Fixed point of the describing functions at (ω, A), geometric relaxation
 * for the friction terms (their c_eq ~ 1/V is stiff as a map).
 * Not the loop of rf_describing_point (describing.c), on purpose; they share
 * the describing functions, not the iteration. This one is only the start
 * of the time-domain run, whose steady-state test sets the result, so 12
 * plain steps do (an error here costs settling time, not accuracy); and it
 * covers what the predictor refuses: a damper table (c_eq and the mean
 * force by quadrature), the mount's internal state p, exactly locked starts,
 * a locked element capped at 1e3 c_crit, lift-off with a cubic tire
 * (rf_describing_tire). The predictor is the answer itself: iterated to
 * 1e-10 with its own ENOCONV, a velocity floor instead of the cap, the
 * closed-form lift-off angle. One loop for both would move every rig output
 * by up to its steady tolerance and the predictor's by the cap and floor. */
static void lin_describe(const rig *r, lin_state *ls)
{
    double w = r->w, cd = rf_rig_damper_ceq(r, 0), cfb = 0, cfs = 0, kt = r->kt, m = 0, bias = 0;
    double ccrit = 2.0 * sqrt((r->ks + r->kt) * (r->ms + r->mu));
    double cap = 1e3 * ccrit;  /* a locked element, numerically */
    int it;
    if (lin_locked(r, ls)) return;
    if (r->damp == DAMP_TABLE) cd = rf_rig_damper_ceq(r, 0.1);
    lin_solve(r, w, cd, cfb, cfs, kt, ls);
    for (it = 0; it < RIG_DF_ITER; it++) {
        double complex jw = CMPLX(0, w);
        double vd = cabs(jw * (ls->p - ls->xu)), vb = cabs(jw * ls->xs);
        double vs = cabs(jw * (ls->xs - ls->xu)), x = cabs(r->amp - ls->xu), t;
        cd = rf_rig_damper_ceq(r, vd);
        bias = damper_bias(r, vd);
        if (r->liftoff) {
            rf_describing_tire(r->load, r->kt, r->k3, x, &m, &kt);
        } else {
            kt = rf_describing_progressive(r->kt, r->k3, x);
        }
        if (kt < 0.05 * r->kt) kt = 0.05 * r->kt;
        if (r->fr[0] > 0) {
            t = vb > 0 ? fmin(rf_describing_friction(r->fr[0], vb), cap) : cap;
            cfb = cfb > 0 ? sqrt(cfb * t) : t;
        }
        if (r->fr[1] > 0) {
            t = vs > 0 ? fmin(rf_describing_friction(r->fr[1], vs), cap) : cap;
            cfs = cfs > 0 ? sqrt(cfs * t) : t;
        }
        lin_solve(r, w, cd, cfb, cfs, kt, ls);
    }
    /* mean tire deflection m: zu (and all above it) sits m lower; the
     * damper's bias shortens the suspension by bias/ks (and the mount by
     * bias/kb) */
    ls->mean = -m;
    ls->mean_travel = -bias / r->ks;
}


/* ---- the point ----------------------------------------------------------- */

rf_status rf_rig_point_ex(const rf_model *m, const rf_rig_effects *e,
                          const rf_rig_options *opt, double f_hz, double road_amp_m,
                          rf_rig_harmonics out[RF_RIG_NOUT], rf_rig_info *info,
                          rf_rig_sample_fn fn, void *ctx)
{
    rf_rig_options o = opt ? *opt : rf_rig_options_default();
    sim s;
    lin_state ls;
    double sigma = INFINITY, l1, x, kt_tan, fmax_hz, T, nd, tblock;
    double scale[RF_RIG_NOUT], extrap, change = INFINITY, maxc;
    rig_in in0;
    double complex jw, lin[RF_RIG_NOUT];
    size_t settle, meas, cyc, c, q, i;
    int settled = 1;
    block_sums prev, cur;
    double y_start[NS_MAX], k_start[NS_MAX], lam_start[NEL], ft_start;
    rig_mode md_start;
    rf_status st;

    if (!out || !rf_rig_options_ok(&o)) return RF_EINVAL;
    memset(&s, 0, sizeof s);
    if (!(f_hz >= RF_RIG_F_MIN_HZ && f_hz <= RF_RIG_F_MAX_HZ && isfinite(road_amp_m) &&
          road_amp_m > 0))
        return RF_EINVAL;
    if ((st = rf_rig_setup(m, e, &s.r)) != RF_OK) return st;
    s.r.amp = road_amp_m;
    s.r.w = RF_TWO_PI * f_hz;

    /* linearised rig: initial state, step, decay rate */
    lin_describe(&s.r, &ls);
    x = cabs(s.r.amp - ls.xu) * RIG_DEFLECTION_MARGIN;
    kt_tan = s.r.kt + 3.0 * fabs(s.r.k3) * x * x;
    if ((st = rf_rig_fmax(&s.r, ls.cd, kt_tan, &fmax_hz)) != RF_OK) return st;
    if ((st = rf_rig_lin_eig(&s.r, ls.cd, s.r.kt, &l1, &sigma)) != RF_OK) return st;
    fmax_hz = fmax(fmax_hz, l1 / RF_TWO_PI);
    T = 1.0 / f_hz;
    nd = ceil(fmax(o.steps_per_cycle_min, o.steps_per_mode * fmax_hz * T) - 1e-9);
    if (!(nd <= RIG_MAX_STEPS_PER_CYCLE)) return RF_EINVAL;
    s.n = (size_t)nd;
    s.h = T / nd;
    s.cd = cos(0.5 * s.r.w * s.h);
    s.sd = sin(0.5 * s.r.w * s.h);

    /* initial state and modes */
    jw = CMPLX(0, s.r.w);
    s.y[0] = cimag(ls.xs) + ls.mean + ls.mean_travel;
    s.y[1] = s.r.w * creal(ls.xs);   /* x'(0) = Im(jωX) */
    s.y[2] = cimag(ls.xu) + ls.mean;
    s.y[3] = s.r.w * creal(ls.xu);
    s.y[4] = cimag(ls.p) + ls.mean + ls.mean_travel -
             (s.r.mount ? damper_bias(&s.r, cabs(jw * (ls.p - ls.xu))) / s.r.kb : 0);
    rf_rig_road_at(&s.r, 0, &in0);
    rf_rig_init_modes(&s, &in0);

    /* floors for the relative change: a millionth of the linear estimate */
    lin[RF_RIG_ZS] = ls.xs;
    lin[RF_RIG_ZU] = ls.xu;
    lin[RF_RIG_ZS_ACC] = -s.r.w * s.r.w * ls.xs;
    lin[RF_RIG_ZU_ACC] = -s.r.w * s.r.w * ls.xu;
    lin[RF_RIG_TRAVEL] = ls.xs - ls.xu;
    lin[RF_RIG_TIRE_FORCE] = (s.r.kt + jw * s.r.ct) * (s.r.amp - ls.xu);
    for (q = 0; q < RF_RIG_NOUT; q++) scale[q] = 1e-6 * cabs(lin[q]) + DBL_MIN;

    settle = (size_t)ceil(o.settle_cycles);
    meas = (size_t)ceil(o.measure_cycles);
    tblock = (double)meas * T;
    extrap = sigma > 0 ? 1.0 / (1.0 - exp(-sigma * tblock)) : RIG_MAX_EXTRAP;
    if (!(extrap <= RIG_MAX_EXTRAP)) extrap = RIG_MAX_EXTRAP;
    maxc = fmax((double)(settle + 2 * meas), ceil(o.max_time_s * f_hz));

    for (cyc = 0; cyc < settle; cyc++) {
        memset(cur, 0, sizeof cur);
        run_cycle(&s, cur, NULL, NULL, 0);
    }
    memset(prev, 0, sizeof prev);
    for (c = 0;; c++) {
        memcpy(y_start, s.y, sizeof y_start);
        memcpy(k_start, s.k1, sizeof k_start);
        memcpy(lam_start, s.lam, sizeof lam_start);
        ft_start = s.ft;
        md_start = s.md;
        memset(cur, 0, sizeof cur);
        for (i = 0; i < meas; i++) run_cycle(&s, cur, NULL, NULL, 0);
        cyc += meas;
        if (c > 0) {
            change = block_change(cur, prev, tblock, scale) * extrap;
            if (change < o.steady_tol) break;
        }
        memcpy(prev, cur, sizeof prev);
        if ((double)(cyc + meas) > maxc) {
            settled = 0;   /* report the last block anyway */
            break;
        }
    }
    harmonics_of(cur, tblock, out);
    if (info) {
        info->h_s = s.h;
        info->f_max_hz = fmax_hz;
        info->steps_per_cycle = s.n;
        info->cycles = cyc;
        info->events = s.events;
        info->change = change;
    }
    if (fn) {  /* replay the reported block exactly */
        memcpy(s.y, y_start, sizeof y_start);
        memcpy(s.k1, k_start, sizeof k_start);
        memcpy(s.lam, lam_start, sizeof lam_start);
        s.ft = ft_start;
        s.md = md_start;
        memset(cur, 0, sizeof cur);
        for (i = 0; i < meas; i++) run_cycle(&s, cur, fn, ctx, (double)i * T);
    }
    return settled ? RF_OK : RF_ENOCONV;
}

rf_status rf_rig_point(const rf_model *m, const rf_rig_effects *e,
                       const rf_rig_options *opt, double f_hz, double road_amp_m,
                       rf_rig_harmonics out[RF_RIG_NOUT])
{
    return rf_rig_point_ex(m, e, opt, f_hz, road_amp_m, out, NULL, NULL, NULL);
}
