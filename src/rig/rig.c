/* ridefrf — the virtual quarter-car rig (equations in rig.h): its equations,
 * the integrator and the linearised rig's step size, shared by its drivers
 * (rig_point.c: a stepped-sine point; rig_series.c: a record).
 *
 * Integrator: classical fixed-step RK4 with h = T/n, n a whole number of
 * steps per cycle, so that every cycle starts on the grid. The road's
 * sin/cos at the half steps come from a rotation recurrence (reset at every
 * cycle start), so a regular step costs four force evaluations and no libm
 * call.
 *
 * Non-smooth forces. A Coulomb element is a discrete mode (slipping in a
 * direction, or stuck); its force jumps at a velocity reversal, which RK4
 * must not step across. After every step the event functions are checked:
 * slipping, dir·v < 0 (the relative velocity reversed); stuck, |λ| > F (the
 * force needed to hold exceeds the limit). Kinks (the tire leaving the
 * road, the damper's compression/rebound switch, table breakpoints) keep
 * the force continuous but cost RK4 two orders (local error O(h³): 2.5e-4
 * relative at 100 steps per cycle, measured), so their crossings are events
 * too. An event is located on the step fraction θ by the Illinois method
 * (each trial is one RK4 step of length θH from the step start), the mode is
 * switched there and the rest of the step is integrated in the new mode.
 *
 * DFT. The harmonics are integrals ∫ y·{1, sin kωt, cos kωt} dt over whole
 * cycles, accumulated with the RK4 stage values (Simpson's weights), i.e.
 * RK4 applied to the quadrature q' = y·w. Sampling the outputs on the grid
 * instead would lose accuracy at every jump of the acceleration (O(h): 0.5 %
 * with friction, measured) and every kink (O(h²)).
 *
 * Defaults, from the halving study in tests/test_rig.c (every effect, the
 * two frictions together, a table with and without a top mount; 0.5–20 Hz,
 * 3 and 15 mm): steps_per_mode 60 (h·|λ|max ≈ 0.1, against the RK4
 * stability limit 2.8) and steps_per_cycle_min 100. Halving h changes the
 * fundamentals by < 2e-6 relative and mean/h2/h3 by < 1e-5 of the
 * fundamental; with no effect the rig matches the closed-form FRF to < 1e-6
 * (amplitude) and < 1e-4 deg (phase). Cost on the practice vehicle: 0.25 ms
 * per (f, A) point linear, 0.5–2 ms with a nonlinear effect (mostly spent
 * settling the slow mean drift of asymmetric effects).
 */
#include <math.h>
#include <string.h>
#include "ridefrf/describing.h"
#include "ridefrf/linalg.h"
#include "ridefrf/rig.h"
#include "internal.h"
#include "rig_impl.h"

/* Largest number of located events within one step; a Zeno-like cascade
 * beyond it finishes the step in the current mode (the next step's check
 * picks it up again). */
#define RIG_MAX_EVENTS_PER_STEP 16
/* Event time resolution as a fraction of the step. */
#define RIG_EVENT_TOL 1e-11


rf_rig_effects rf_rig_effects_none(void)
{
    rf_rig_effects e;
    e.friction_body_n = 0;
    e.friction_susp_n = 0;
    e.c_comp = NAN;
    e.c_reb = NAN;
    e.kb = INFINITY;
    e.static_load_n = NAN;
    e.k3 = 0;
    e.damper = NULL;
    return e;
}

rf_rig_options rf_rig_options_default(void)
{
    rf_rig_options o;
    o.steps_per_cycle_min = 100;
    o.settle_cycles = 2;
    o.measure_cycles = 3;
    o.steps_per_mode = 60;
    o.steady_tol = 1e-5;
    o.max_time_s = 120;
    o.progress = NULL;
    o.progress_ctx = NULL;
    return o;
}

/* ---- damper characteristic ---------------------------------------------- */

static size_t seg_of(const double *x, size_t n, double v)
{
    size_t lo = 0, hi = n - 1;
    if (v <= x[0]) return 0;
    if (v >= x[n - 1]) return n - 2;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] <= v) lo = mid;
        else hi = mid;
    }
    return lo;
}

static double interp(const double *x, const double *y, size_t n, double v)
{
    size_t i = seg_of(x, n, v);
    return y[i] + (y[i + 1] - y[i]) * (v - x[i]) / (x[i + 1] - x[i]);
}

double rf_rig_damper_force(const rig *r, double v)
{
    switch (r->damp) {
    case DAMP_ASYM: return v < 0 ? r->c_comp * v : r->c_reb * v;
    case DAMP_TABLE: return interp(r->tab->v, r->tab->f, r->tab->n, v) - r->tab_f0;
    default: return r->cs * v;
    }
}

/* Inverse of damper_force (strictly increasing when a mount is present). */
static double damper_rate(const rig *r, double f)
{
    switch (r->damp) {
    case DAMP_ASYM: return f < 0 ? f / r->c_comp : f / r->c_reb;
    case DAMP_TABLE: return interp(r->tab->f, r->tab->v, r->tab->n, f + r->tab_f0);
    default: return f / r->cs;
    }
}

static void damper_slopes(const rig *r, double *lo, double *hi)
{
    size_t i;
    switch (r->damp) {
    case DAMP_ASYM:
        *lo = fmin(r->c_comp, r->c_reb);
        *hi = fmax(r->c_comp, r->c_reb);
        return;
    case DAMP_TABLE:
        *lo = INFINITY;
        *hi = 0;
        for (i = 0; i + 1 < r->tab->n; i++) {
            double s = (r->tab->f[i + 1] - r->tab->f[i]) / (r->tab->v[i + 1] - r->tab->v[i]);
            *lo = fmin(*lo, s);
            *hi = fmax(*hi, s);
        }
        return;
    default:
        *lo = *hi = r->cs;
    }
}

/* Describing function of the damper at velocity amplitude V:
 * c_eq = (1/(πV)) ∫ F(V sin θ) sin θ dθ over one period (midpoint rule). */
double rf_rig_damper_ceq(const rig *r, double V)
{
    double s = 0;
    int i;
    if (r->damp == DAMP_LIN) return r->cs;
    if (r->damp == DAMP_ASYM) return rf_describing_damper_asym(r->c_comp, r->c_reb);
    if (!(V > 0)) {
        size_t k = seg_of(r->tab->v, r->tab->n, 0);
        return (r->tab->f[k + 1] - r->tab->f[k]) / (r->tab->v[k + 1] - r->tab->v[k]);
    }
    for (i = 0; i < RIG_DF_POINTS; i++) {
        double th = RF_TWO_PI * (i + 0.5) / RIG_DF_POINTS, sn = sin(th);
        s += rf_rig_damper_force(r, V * sn) * sn;
    }
    return s * (RF_TWO_PI / RIG_DF_POINTS) / (3.14159265358979323846 * V);
}

/* ---- equations of motion ------------------------------------------------- */

/* Derivatives dy of state y (zs, zs', zu, zu', p) in mode md at inputs in;
 * lam: force held (stuck) or transmitted (slipping) by each friction element,
 * positive when it pushes the body down; *ft: dynamic tire force. */
void rf_rig_eval(const rig *r, const rig_mode *md, const rig_in *in, const double *y,
                 double *dy, double *lam, double *ft)
{
    double d = y[0] - y[2], fd, fsus, x = in->z - y[2], tire, fb, fu, lb, ls, as, au;
    if (r->mount) {
        fd = r->kb * (y[0] - y[4]);
        dy[4] = y[3] + damper_rate(r, fd);
    } else {
        fd = rf_rig_damper_force(r, y[1] - y[3]);
        dy[4] = 0;
    }
    fsus = r->ks * d + fd;
    tire = r->kt * x + r->ct * (in->v - y[3]);
    if (r->k3 != 0) tire += r->k3 * x * x * x;
    if (r->liftoff && r->load + tire < 0) tire = -r->load;
    fb = in->f - fsus;
    fu = fsus + tire - in->f;
    lb = md->stick[0] ? 0 : r->fr[0] * md->dir[0];
    ls = md->stick[1] ? 0 : r->fr[1] * md->dir[1];
    if (!md->stick[0] && !md->stick[1]) {
        as = (fb - lb - ls) / r->ms;
        au = (fu + ls) / r->mu;
    } else if (!md->stick[1]) {          /* body locked to the frame */
        as = 0;
        lb = fb - ls;
        au = (fu + ls) / r->mu;
    } else if (!md->stick[0]) {          /* body and wheel move together */
        as = au = (fb + fu - lb) / (r->ms + r->mu);
        ls = r->mu * au - fu;
    } else {                             /* both locked */
        as = au = 0;
        ls = -fu;
        lb = fb + fu;
    }
    dy[0] = y[1];
    dy[1] = as;
    dy[2] = y[3];
    dy[3] = au;
    lam[0] = lb;
    lam[1] = ls;
    *ft = tire;
}

static double el_velocity(int i, const double *y) { return i == 0 ? y[1] : y[1] - y[3]; }

/* The outputs (RF_RIG_* order) at a state y with derivative dy. */
void rf_rig_outputs(const double *y, const double *dy, double ft, double *o)
{
    o[RF_RIG_ZS] = y[0];
    o[RF_RIG_ZU] = y[2];
    o[RF_RIG_ZS_ACC] = dy[1];
    o[RF_RIG_ZU_ACC] = dy[3];
    o[RF_RIG_TRAVEL] = y[0] - y[2];
    o[RF_RIG_TIRE_FORCE] = ft;
}

/* Outputs at the RK4 stages of one step: g0 at the start, gm = g2 + g3 at
 * the middle, ge = g4 at the end. Integrating y·w(t) with these is RK4 on
 * the quadrature q' = y·w (Simpson's weights h/6, 4h/6, h/6), so the DFT
 * integrals have the integrator's order, and a located event, which falls
 * on a sub-step boundary, costs them nothing. */
typedef struct {
    double g0[RF_RIG_NOUT], gm[RF_RIG_NOUT], ge[RF_RIG_NOUT];
} stage_out;

/* One RK4 step of length H from y (k1 = f(y), ft1 its tire force, given);
 * inputs at mid and end; stage outputs to g when not NULL. */
static void rk4(const rig *r, const rig_mode *md, const double *y, const double *k1, double ft1,
                double H, const rig_in *im, const rig_in *ie, double *out, stage_out *g)
{
    double k2[NS_MAX], k3[NS_MAX], k4[NS_MAX], t[NS_MAX], lam[NEL], ft2, ft3, ft4;
    size_t i, n = NS_MAX;   /* the unused p state stays 0 */
    for (i = 0; i < n; i++) t[i] = y[i] + 0.5 * H * k1[i];
    rf_rig_eval(r, md, im, t, k2, lam, &ft2);
    if (g) rf_rig_outputs(t, k2, ft2, g->gm);
    for (i = 0; i < n; i++) t[i] = y[i] + 0.5 * H * k2[i];
    rf_rig_eval(r, md, im, t, k3, lam, &ft3);
    if (g) {
        double o[RF_RIG_NOUT];
        int q;
        rf_rig_outputs(t, k3, ft3, o);
        for (q = 0; q < RF_RIG_NOUT; q++) g->gm[q] += o[q];
    }
    for (i = 0; i < n; i++) t[i] = y[i] + H * k3[i];
    rf_rig_eval(r, md, ie, t, k4, lam, &ft4);
    if (g) {
        rf_rig_outputs(t, k4, ft4, g->ge);
        rf_rig_outputs(y, k1, ft1, g->g0);
    }
    for (i = 0; i < n; i++) out[i] = y[i] + H / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}


/* Weights 1, sin φ, cos φ, sin 2φ, cos 2φ, sin 3φ, cos 3φ from sin φ, cos φ. */
void rf_rig_weights(double sn, double cs, double *w)
{
    w[0] = 1;
    w[1] = sn;
    w[2] = cs;
    w[3] = 2 * sn * cs;
    w[4] = cs * cs - sn * sn;
    w[5] = sn * (3 - 4 * sn * sn);
    w[6] = cs * (4 * cs * cs - 3);
}

static void accumulate(block_sums sums, const stage_out *g, double H, const double *w0,
                       const double *wm, const double *we)
{
    int q, j;
    double c = H / 6.0;
    if (!sums) return;   /* a record: no DFT */
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double a = c * g->g0[q], b = 2 * c * g->gm[q], e = c * g->ge[q];
        for (j = 0; j < NSUM; j++) sums[q][j] += a * w0[j] + b * wm[j] + e * we[j];
    }
}

/* ---- simulation state ---------------------------------------------------- */


/* Inputs at time tau: from the cycle start on a sine road, from the
 * sample interval's start when driven by a record. */
void rf_rig_road_at(const rig *r, double tau, rig_in *in)
{
    double ph = r->w * tau;
    if (r->rec) {
        in->z = r->seg_z + r->seg_v * tau;
        in->v = r->seg_v;
        in->f = r->seg_f + r->seg_fv * tau;
        return;
    }
    in->z = r->amp * sin(ph);
    in->v = r->amp * r->w * cos(ph);
    in->f = 0;
}

static void clamp_stuck(const rig *r, const rig_mode *md, double *y)
{
    if (md->stick[0] && md->stick[1]) {
        y[1] = y[3] = 0;
    } else if (md->stick[0]) {
        y[1] = 0;
    } else if (md->stick[1]) {
        double v = (r->ms * y[1] + r->mu * y[3]) / (r->ms + r->mu);
        y[1] = y[3] = v;
    }
}

/* Release stuck elements whose holding force exceeds their limit (largest
 * excess first), then refresh f at the state. */
void rf_rig_resolve(sim *s, const rig_in *in)
{
    int it;
    for (it = 0; it <= NEL; it++) {
        int i, worst = -1;
        double excess = 1;
        rf_rig_eval(&s->r, &s->md, in, s->y, s->k1, s->lam, &s->ft);
        for (i = 0; i < NEL; i++)
            if (s->md.stick[i] && fabs(s->lam[i]) > excess * s->r.fr[i]) {
                excess = fabs(s->lam[i]) / s->r.fr[i];
                worst = i;
            }
        if (worst < 0) return;
        s->md.stick[worst] = 0;
        s->md.dir[worst] = s->lam[worst] > 0 ? 1.0 : -1.0;
    }
    rf_rig_eval(&s->r, &s->md, in, s->y, s->k1, s->lam, &s->ft);
}

/* Event function of friction element i: >= 0 while its mode holds. */
static double event_g(const rig *r, const rig_mode *md, int i, const double *y,
                      const double *lam)
{
    if (r->fr[i] <= 0) return 1;
    if (md->stick[i]) return r->fr[i] - fabs(lam[i]);
    return md->dir[i] * el_velocity(i, y);
}

/* Kinks: where a force is continuous but its slope jumps (the tire leaving
 * the road, the damper's compression/rebound switch or table breakpoints).
 * RK4 across a kink loses two orders (local error O(h³)), so crossings are
 * located like friction events, without a mode change. Kink variable j:
 * 0 the total tire force (breakpoint 0), 1 the damper's argument (travel
 * rate, or the force through a top mount). */
#define NKINK 2
static const double zero_break = 0;

static const double *kink_breaks(const rig *r, int j, size_t *nb)
{
    *nb = 0;
    if (j == 0) {
        if (!r->liftoff) return NULL;
        *nb = 1;
        return &zero_break;
    }
    if (r->damp == DAMP_ASYM) {
        *nb = 1;
        return &zero_break;
    }
    if (r->damp == DAMP_TABLE && r->tab->n > 2) {
        *nb = r->tab->n - 2;
        return r->mount ? r->tab->f + 1 : r->tab->v + 1;
    }
    return NULL;
}

static double kink_u(const rig *r, int j, const double *y, const rig_in *in)
{
    if (j == 0) {
        double x = in->z - y[2];
        return r->load + r->kt * x + r->k3 * x * x * x + r->ct * (in->v - y[3]);
    }
    if (r->mount) return r->kb * (y[0] - y[4]) + (r->damp == DAMP_TABLE ? r->tab_f0 : 0);
    return y[1] - y[3];
}

/* The first breakpoint crossed going from u0 to u1 (crossing b: u0 < b <= u1
 * upward, u1 < b <= u0 downward); 0 if none. */
static int kink_cross(const double *bp, size_t nb, double u0, double u1, double *b)
{
    size_t lo, hi;
    if (nb == 0 || u0 == u1) return 0;
    /* lo = number of breakpoints <= u0 */
    lo = 0;
    hi = nb;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (bp[mid] <= u0) lo = mid + 1;
        else hi = mid;
    }
    if (u1 > u0) {
        if (lo >= nb || bp[lo] > u1) return 0;
        *b = bp[lo];
        return 1;
    }
    if (lo == 0 || !(bp[lo - 1] > u1)) return 0;
    *b = bp[lo - 1];
    return 1;
}

typedef struct {
    const sim *s;
    const double *y0, *k1;
    double tau0, H;
    int el;              /* friction element, or NEL + kink variable */
    double kb, kdir;     /* kink: breakpoint and crossing direction */
    double y[NS_MAX], lam[NEL];
} trial;

static double trial_g(trial *t, double th)
{
    double dy[NS_MAX], ft;
    rig_in im, ie;
    const rig *r = &t->s->r;
    rf_rig_road_at(r, t->tau0 + 0.5 * th * t->H, &im);
    rf_rig_road_at(r, t->tau0 + th * t->H, &ie);
    rk4(r, &t->s->md, t->y0, t->k1, 0, th * t->H, &im, &ie, t->y, NULL);
    if (t->el >= NEL) return t->kdir * (t->kb - kink_u(r, t->el - NEL, t->y, &ie));
    if (t->s->md.stick[t->el]) rf_rig_eval(r, &t->s->md, &ie, t->y, dy, t->lam, &ft);
    return event_g(r, &t->s->md, t->el, t->y, t->lam);
}

/* Smallest θ in (0, 1] where the event function turns negative, given
 * g(0) = g0 >= 0 (or about) and g(1) = g1 < 0: Illinois regula falsi,
 * bisecting while the lower end sits at g = 0. Returns the upper bracket. */
static double locate(trial *t, double g0, double g1)
{
    double lo = 0, hi = 1, glo = g0, ghi = g1;
    int side = 0, it;
    for (it = 0; it < 200 && hi - lo > RIG_EVENT_TOL; it++) {
        double th, g;
        if (glo <= 0 || ghi >= 0) th = 0.5 * (lo + hi);
        else th = lo + glo * (hi - lo) / (glo - ghi);
        if (!(th > lo && th < hi)) th = 0.5 * (lo + hi);
        g = trial_g(t, th);
        if (g < 0) {
            hi = th;
            ghi = g;
            if (side == -1) glo *= 0.5;
            side = -1;
        } else {
            lo = th;
            glo = g;
            if (side == 1) ghi *= 0.5;
            side = 1;
        }
    }
    return hi;
}

/* Whether anything happens between state y0 (inputs i0) and ye (inputs
 * ie; lame its friction forces). */
static int any_event(const sim *s, const double *y0, const rig_in *i0, const double *ye,
                     const rig_in *ie, const double *lame)
{
    int i;
    for (i = 0; i < NEL; i++)
        if (event_g(&s->r, &s->md, i, ye, lame) < 0) return 1;
    for (i = 0; i < NKINK; i++) {
        size_t nb;
        const double *bp = kink_breaks(&s->r, i, &nb);
        double b;
        if (nb && kink_cross(bp, nb, kink_u(&s->r, i, y0, i0), kink_u(&s->r, i, ye, ie), &b))
            return 1;
    }
    return 0;
}

static void weights_at(const rig *r, double tau, double *w)
{
    double ph = r->w * tau;
    if (!r->rec) rf_rig_weights(sin(ph), cos(ph), w);
}

/* Advance one grid step from time tau0 (inputs at start, mid and end and,
 * on a sine road, the DFT weights there given), adding to sums (NULL: none). */
void rf_rig_step(sim *s, double tau0, const rig_in *i0, const rig_in *im, const rig_in *ie,
                 const double *w0, const double *wm, const double *we, block_sums sums)
{
    double ye[NS_MAX], ke[NS_MAX], lame[NEL], fte;
    double y0[NS_MAX], lam0[NEL], tau = tau0, tend = tau0 + s->h, H = s->h;
    int nev, i;
    size_t j, n = NS_MAX;
    stage_out g;

    rk4(&s->r, &s->md, s->y, s->k1, s->ft, H, im, ie, ye, &g);
    rf_rig_eval(&s->r, &s->md, ie, ye, ke, lame, &fte);
    if (s->r.has_events && any_event(s, s->y, i0, ye, ie, lame)) {
        double wa[NSUM] = {0}, wb[NSUM] = {0}, wc[NSUM] = {0};
        memcpy(y0, s->y, sizeof y0);
        memcpy(lam0, s->lam, sizeof lam0);
        for (nev = 0;; nev++) {
            double th = 1;
            int which = -1;
            rig_in is0, im2, ie2, ir;
            trial t;
            rf_rig_road_at(&s->r, tau, &is0);
            t.s = s;
            t.y0 = y0;
            t.k1 = s->k1;
            t.tau0 = tau;
            t.H = H;
            for (i = 0; i < NEL; i++) {
                double g1 = event_g(&s->r, &s->md, i, ye, lame), gz, thi;
                if (!(g1 < 0)) continue;
                gz = event_g(&s->r, &s->md, i, y0, lam0);
                t.el = i;
                thi = locate(&t, gz, g1);
                if (thi < th || which < 0) {
                    th = thi;
                    which = i;
                }
            }
            for (i = 0; i < NKINK; i++) {
                size_t nb;
                const double *bp = kink_breaks(&s->r, i, &nb);
                double u0, u1, thi;
                if (!nb) continue;
                u0 = kink_u(&s->r, i, y0, &is0);
                u1 = kink_u(&s->r, i, ye, ie);
                if (!kink_cross(bp, nb, u0, u1, &t.kb)) continue;
                t.kdir = u1 > u0 ? 1.0 : -1.0;
                t.el = NEL + i;
                thi = locate(&t, t.kdir * (t.kb - u0), t.kdir * (t.kb - u1));
                if (thi < th || which < 0) {
                    th = thi;
                    which = NEL + i;
                }
            }
            /* integrate to the event, then switch the mode there */
            rf_rig_road_at(&s->r, tau + 0.5 * th * H, &im2);
            rf_rig_road_at(&s->r, tau + th * H, &ie2);
            rk4(&s->r, &s->md, y0, s->k1, s->ft, th * H, &im2, &ie2, s->y, &g);
            weights_at(&s->r, tau, wa);
            weights_at(&s->r, tau + 0.5 * th * H, wb);
            tau += th * H;
            weights_at(&s->r, tau, wc);
            accumulate(sums, &g, th * H, wa, wb, wc);
            ir = ie2;
            if (which >= NEL) {
                /* a kink: nothing switches */
            } else if (s->md.stick[which]) {
                rf_rig_eval(&s->r, &s->md, &ir, s->y, s->k1, s->lam, &s->ft);
                s->md.stick[which] = 0;
                s->md.dir[which] = s->lam[which] > 0 ? 1.0 : -1.0;
            } else {
                s->md.stick[which] = 1;
                clamp_stuck(&s->r, &s->md, s->y);
            }
            rf_rig_resolve(s, &ir);
            s->events++;
            memcpy(y0, s->y, sizeof y0);
            memcpy(lam0, s->lam, sizeof lam0);
            H = tend - tau;
            if (H <= RIG_EVENT_TOL * s->h) {
                memcpy(ye, s->y, sizeof ye);
                break;
            }
            rf_rig_road_at(&s->r, tau + 0.5 * H, &im2);
            rk4(&s->r, &s->md, y0, s->k1, s->ft, H, &im2, ie, ye, &g);
            rf_rig_eval(&s->r, &s->md, ie, ye, ke, lame, &fte);
            if (nev + 1 >= RIG_MAX_EVENTS_PER_STEP || !any_event(s, y0, &ir, ye, ie, lame)) {
                weights_at(&s->r, tau, wa);
                weights_at(&s->r, tau + 0.5 * H, wb);
                accumulate(sums, &g, H, wa, wb, we);
                break;
            }
        }
        clamp_stuck(&s->r, &s->md, ye);
        rf_rig_eval(&s->r, &s->md, ie, ye, ke, lame, &fte);
    } else {
        accumulate(sums, &g, H, w0, wm, we);
    }
    for (j = 0; j < n; j++) {
        s->y[j] = ye[j];
        s->k1[j] = ke[j];
    }
    s->lam[0] = lame[0];
    s->lam[1] = lame[1];
    s->ft = fte;
}

/* ---- linearised rig: step size and decay rate ----------------------------- */

/* Eigenvalues of the free linearised rig with damper slope c and tire
 * stiffness kt: largest |λ| and smallest decay rate −Re λ. */
rf_status rf_rig_lin_eig(const rig *r, double c, double kt, double *lmax, double *sigma)
{
    double a[NS_MAX * NS_MAX];
    double complex ev[NS_MAX];
    size_t n = r->mount ? 5 : 4, i;
    rf_status st;
    memset(a, 0, sizeof a);
#define A(i, j) a[(i) * n + (j)]
    A(0, 1) = 1;
    A(2, 3) = 1;
    A(1, 0) = -r->ks / r->ms;
    A(1, 2) = r->ks / r->ms;
    A(3, 0) = r->ks / r->mu;
    A(3, 2) = -(r->ks + kt) / r->mu;
    A(3, 3) = -r->ct / r->mu;
    if (r->mount) {
        A(1, 0) -= r->kb / r->ms;
        A(1, 4) = r->kb / r->ms;
        A(3, 0) += r->kb / r->mu;
        A(3, 4) = -r->kb / r->mu;
        A(4, 3) = 1;
        A(4, 0) = r->kb / c;
        A(4, 4) = -r->kb / c;
    } else {
        A(1, 1) = -c / r->ms;
        A(1, 3) = c / r->ms;
        A(3, 1) += c / r->mu;
        A(3, 3) -= c / r->mu;
    }
#undef A
    st = rf_linalg_eig_real(n, a, ev);
    if (st != RF_OK) return st;
    *lmax = 0;
    *sigma = INFINITY;
    for (i = 0; i < n; i++) {
        *lmax = fmax(*lmax, cabs(ev[i]));
        *sigma = fmin(*sigma, -creal(ev[i]));
    }
    return RF_OK;
}

/* ---- validation ---------------------------------------------------------- */

static int table_ok(const rf_damper_table *t, int strict)
{
    size_t i;
    if (t->n < 2 || t->n > RF_RIG_TABLE_MAX) return 0;
    for (i = 0; i < t->n; i++)
        if (!isfinite(t->v[i]) || !isfinite(t->f[i])) return 0;
    for (i = 0; i + 1 < t->n; i++) {
        if (!(t->v[i + 1] > t->v[i])) return 0;
        if (strict ? !(t->f[i + 1] > t->f[i]) : !(t->f[i + 1] >= t->f[i])) return 0;
    }
    return 1;
}

/* The rig of model m with effects e (no input set). */
rf_status rf_rig_setup(const rf_model *m, const rf_rig_effects *e, rig *r)
{
    const double *v;
    memset(r, 0, sizeof *r);
    if (!m || !e || m->kind != RF_QUARTER || rf_model_has_seat(m)) return RF_EINVAL;
    if (rf_model_validate(m, NULL, NULL, 0) != RF_OK) return RF_EINVAL;
    v = m->v;
    r->ms = v[RF_K_MS];
    r->mu = v[RF_K_MU];
    r->ks = v[RF_K_KS];
    r->cs = v[RF_K_CS];
    r->kt = v[RF_K_KT];
    r->ct = v[RF_K_CT];
    r->k3 = e->k3;
    if (!isfinite(e->k3)) return RF_EINVAL;
    if (!(isfinite(e->friction_body_n) && e->friction_body_n >= 0 &&
          isfinite(e->friction_susp_n) && e->friction_susp_n >= 0))
        return RF_EINVAL;
    r->fr[0] = e->friction_body_n;
    r->fr[1] = e->friction_susp_n;
    if (!(e->kb > 0)) return RF_EINVAL;   /* also NaN */
    r->mount = isfinite(e->kb);
    r->kb = e->kb;
    if (!isnan(e->static_load_n)) {
        if (!(isfinite(e->static_load_n) && e->static_load_n > 0)) return RF_EINVAL;
        r->liftoff = 1;
        r->load = e->static_load_n;
    }
    if (e->damper) {
        if (!table_ok(e->damper, r->mount)) return RF_EINVAL;
        r->damp = DAMP_TABLE;
        r->tab = e->damper;
        r->tab_f0 = interp(e->damper->v, e->damper->f, e->damper->n, 0);
    } else if (!isnan(e->c_comp) || !isnan(e->c_reb)) {
        r->c_comp = isnan(e->c_comp) ? r->cs : e->c_comp;
        r->c_reb = isnan(e->c_reb) ? r->cs : e->c_reb;
        if (!(isfinite(r->c_comp) && r->c_comp >= 0 && isfinite(r->c_reb) && r->c_reb >= 0))
            return RF_EINVAL;
        r->damp = DAMP_ASYM;
        if (r->mount && !(r->c_comp > 0 && r->c_reb > 0)) return RF_EINVAL;
    } else {
        r->damp = DAMP_LIN;
        if (r->mount && !(r->cs > 0)) return RF_EINVAL;
    }
    r->has_events = r->fr[0] > 0 || r->fr[1] > 0 || r->liftoff || r->damp != DAMP_LIN;
    r->ns = r->mount ? 5 : 4;
    return RF_OK;
}

int rf_rig_options_ok(const rf_rig_options *o)
{
    return isfinite(o->steps_per_cycle_min) && o->steps_per_cycle_min >= 8 &&
           o->steps_per_cycle_min <= RIG_MAX_STEPS_PER_CYCLE &&
           isfinite(o->settle_cycles) && o->settle_cycles >= 0 && o->settle_cycles <= 1e9 &&
           isfinite(o->measure_cycles) && o->measure_cycles >= 1 && o->measure_cycles <= 1e9 &&
           isfinite(o->steps_per_mode) && o->steps_per_mode >= 8 && o->steps_per_mode <= 1e6 &&
           isfinite(o->steady_tol) && o->steady_tol > 0 &&
           isfinite(o->max_time_s) && o->max_time_s > 0;
}

/* The modes at the start state: an element at zero relative velocity
 * sticks unless its holding force exceeds its limit. */
void rf_rig_init_modes(sim *s, const rig_in *in)
{
    int i;
    for (i = 0; i < NEL; i++) {
        double vel = el_velocity(i, s->y);
        if (s->r.fr[i] <= 0) continue;
        if (vel != 0) s->md.dir[i] = vel > 0 ? 1.0 : -1.0;
        else s->md.stick[i] = 1;
    }
    clamp_stuck(&s->r, &s->md, s->y);
    rf_rig_resolve(s, in);
}

/* The step of the linearised rig's fastest mode: f_max from both damper
 * slopes (and c_mount, the node's slope with a top mount) at tire tangent
 * stiffness kt_tan. */
rf_status rf_rig_fmax(const rig *r, double c_mount, double kt_tan, double *fmax_hz)
{
    double clo, chi, l1, s1, lmax = 0;
    rf_status st;
    damper_slopes(r, &clo, &chi);
    if (r->mount) clo = fmin(clo, c_mount);
    if ((st = rf_rig_lin_eig(r, clo, kt_tan, &l1, &s1)) != RF_OK) return st;
    lmax = fmax(lmax, l1);
    if ((st = rf_rig_lin_eig(r, chi, kt_tan, &l1, &s1)) != RF_OK) return st;
    lmax = fmax(lmax, l1);
    *fmax_hz = lmax / RF_TWO_PI;
    return RF_OK;
}
