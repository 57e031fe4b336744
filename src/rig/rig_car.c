/* ridefrf — the virtual four-poster rig for half and full cars (see
 * rig_car.h). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "ridefrf/modal.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/simulate.h"
#include "internal.h"

#define RC_MAX_STATE (2 * RF_MAX_DOF + RF_RIG_CAR_MAX_EFFECTS)
/* Event location: bisection of the step fraction down to 2^-RC_BISECT. */
#define RC_BISECT 44
/* An event function counts as crossed below −RC_EVENT_TOL times its scale
 * (the velocity A·ω, the friction limit or the static load), so that a
 * function just switched to zero does not fire again on round-off. */
#define RC_EVENT_TOL 1e-9
/* Most events handled inside one step before it is taken as it is. */
#define RC_MAX_EVENTS_PER_STEP 16
#define RC_MAX_OUT RF_MAX_OUTPUT

static const char *const kind_names[RF_CORNER_KIND_COUNT] = {
    "friction_susp", "friction_body", "damper_asym", "damper_topmount", "tire_liftoff",
    "tire_stiffening"};

const char *rf_corner_kind_name(rf_corner_kind k)
{
    return (unsigned)k < RF_CORNER_KIND_COUNT ? kind_names[k] : NULL;
}

typedef struct {
    rf_corner_kind kind;
    double g[RF_MAX_DOF];    /* s = g·x (+ u_w for the tire) */
    double mg[RF_MAX_DOF];   /* M⁻¹g */
    int tire;
    size_t w;
    double F, c_comp, c_reb, cs, kb, L, kt, ct, k3;
    size_t q;                /* state of the top-mount node */
    int mode;                /* friction: ±1 slipping, 0 stuck; damper_asym: side of
                                s' (−1 compression); lift-off: 1 contact, 0 off */
    double scale;            /* of its event function */
} elem;

typedef struct {
    rf_system s;
    size_t n, nst;
    double c[RF_MAX_DOF * RF_MAX_DOF];    /* C without top-mounted dampers */
    double minv[RF_MAX_DOF * RF_MAX_DOF];
    /* M⁻¹K, M⁻¹C (C without top-mounted dampers), M⁻¹Kr, M⁻¹Cr */
    double mk[RF_MAX_DOF * RF_MAX_DOF], mc[RF_MAX_DOF * RF_MAX_DOF];
    double mkr[RF_MAX_DOF * RF_MAX_WHEEL], mcr[RF_MAX_DOF * RF_MAX_WHEEL];
    double sign[RF_MAX_WHEEL], A, w;     /* sine pads sign·A·sin(w t) */
    int rec;                              /* driven by a record: the pads over one
                                             sample interval, seg_z + seg_v·t */
    double seg_z[RF_MAX_WHEEL], seg_v[RF_MAX_WHEEL];
    double vscale;                        /* velocity scale of the events */
    elem e[RF_RIG_CAR_MAX_EFFECTS];
    size_t ne;
    rf_output out[RC_MAX_OUT];
    size_t nout;
    int tire_out[RF_MAX_WHEEL];           /* output of tire_force_w, or −1 */
    double kt;                            /* the stiffer tire, N/m */
} car;

/* Pad displacements and rates. */
typedef struct {
    double u[RF_MAX_WHEEL], ud[RF_MAX_WHEEL];
} pads;

/* The pads at time t (from the sample interval's start with a record). */
static void pads_at(const car *c, double t, pads *p)
{
    double sn = sin(c->w * t), cs = cos(c->w * t);
    size_t j;
    for (j = 0; j < c->s.nw; j++) {
        if (c->rec) {
            p->u[j] = c->seg_z[j] + c->seg_v[j] * t;
            p->ud[j] = c->seg_v[j];
        } else {
            p->u[j] = c->sign[j] * c->A * sn;
            p->ud[j] = c->sign[j] * c->A * c->w * cs;
        }
    }
}

/* Right-hand side with pads pd: dy, and per element its force fe[] and the
 * constraint force lam[] of stuck friction. */
static void rhs(const car *c, const pads *pd, const double *y, double *dy, double *fe, double *lam)
{
    size_t n = c->n, i, j, k, ns = 0, st[RF_RIG_CAR_MAX_EFFECTS];
    const double *x = y, *v = y + n, *u = pd->u, *ud = pd->ud;
    double a[RF_MAX_DOF];
    for (i = 0; i < n; i++) {   /* x'' = M⁻¹(−K x − C x' + Kr u + Cr u' − Σ g F_e) */
        double r = 0;
        for (j = 0; j < n; j++) r -= c->mk[i * n + j] * x[j] + c->mc[i * n + j] * v[j];
        for (j = 0; j < c->s.nw; j++)
            r += c->mkr[i * c->s.nw + j] * u[j] + c->mcr[i * c->s.nw + j] * ud[j];
        a[i] = r;
    }
    for (k = 0; k < c->ne; k++) {
        const elem *e = &c->e[k];
        double s = 0, sd = 0, F = 0;
        for (i = 0; i < n; i++) {
            s += e->g[i] * x[i];
            sd += e->g[i] * v[i];
        }
        if (e->tire) {
            s += u[e->w];
            sd += ud[e->w];
        }
        switch (e->kind) {
        case RF_CORNER_FRICTION_SUSP:
        case RF_CORNER_FRICTION_BODY:
            if (e->mode == 0) st[ns++] = k;
            F = e->F * e->mode;
            break;
        case RF_CORNER_DAMPER_ASYM: F = ((e->mode < 0 ? e->c_comp : e->c_reb) - e->cs) * sd; break;
        case RF_CORNER_DAMPER_TOPMOUNT:
            F = e->kb * (s - y[e->q]);
            dy[e->q] = F / e->cs;
            break;
        case RF_CORNER_TIRE_LIFTOFF: F = e->mode ? 0 : -e->L - (e->kt * s + e->ct * sd); break;
        default: F = e->k3 * s * s * s; break;
        }
        fe[k] = F;
        lam[k] = 0;
        if (F != 0)
            for (i = 0; i < n; i++) a[i] -= e->mg[i] * F;
    }
    if (ns) {   /* stuck elements: g_i·x'' = 0 by constraint forces along −g */
        double G[RF_RIG_CAR_MAX_EFFECTS][RF_RIG_CAR_MAX_EFFECTS + 1];
        size_t p, q, r;
        for (p = 0; p < ns; p++) {
            double b = 0;
            for (i = 0; i < n; i++) b += c->e[st[p]].g[i] * a[i];
            for (q = 0; q < ns; q++) {
                double z = 0;
                for (i = 0; i < n; i++) z += c->e[st[p]].g[i] * c->e[st[q]].mg[i];
                G[p][q] = z;
            }
            G[p][ns] = b;
        }
        for (p = 0; p < ns; p++) {   /* Gauss–Jordan: G is symmetric positive definite */
            for (q = 0; q < ns; q++) {
                double fct;
                if (q == p || G[p][p] == 0) continue;
                fct = G[q][p] / G[p][p];
                for (r = p; r <= ns; r++) G[q][r] -= fct * G[p][r];
            }
        }
        for (p = 0; p < ns; p++) {
            double l = G[p][p] != 0 ? G[p][ns] / G[p][p] : 0;
            lam[st[p]] = l;
            for (i = 0; i < n; i++) a[i] -= c->e[st[p]].mg[i] * l;
        }
    }
    for (i = 0; i < n; i++) {
        dy[i] = v[i];
        dy[n + i] = a[i];
    }
}

/* The element's relative displacement s and velocity s'. */
static double rel_disp(const car *c, const elem *e, const pads *p, const double *y)
{
    double s = e->tire ? p->u[e->w] : 0;
    size_t i;
    for (i = 0; i < c->n; i++) s += e->g[i] * y[i];
    return s;
}

static double rel_velocity(const car *c, const elem *e, const pads *p, const double *y)
{
    double sd = e->tire ? p->ud[e->w] : 0;
    size_t i;
    for (i = 0; i < c->n; i++) sd += e->g[i] * y[c->n + i];
    return sd;
}

static int is_friction(const elem *e)
{
    return e->kind == RF_CORNER_FRICTION_SUSP || e->kind == RF_CORNER_FRICTION_BODY;
}

/* Event function of element k (>= 0 while its mode holds), scaled. */
static double event(const car *c, size_t k, const pads *p, const double *y, const double *lam)
{
    const elem *e = &c->e[k];
    switch (e->kind) {
    case RF_CORNER_FRICTION_SUSP:
    case RF_CORNER_FRICTION_BODY:
        return e->mode ? e->mode * rel_velocity(c, e, p, y) / e->scale
                       : (e->F - fabs(lam[k])) / e->scale;
    case RF_CORNER_DAMPER_ASYM: return e->mode * rel_velocity(c, e, p, y) / e->scale;
    case RF_CORNER_TIRE_LIFTOFF: {
        double s = (e->L + e->kt * rel_disp(c, e, p, y) + e->ct * rel_velocity(c, e, p, y)) / e->scale;
        return e->mode ? s : -s;
    }
    default: return INFINITY;
    }
}

/* One RK4 step; dy0, fe0 (may be NULL) receive the right-hand side and the
 * element forces at the start. */
static void rk4(const car *c, double t, const double *y, double h, double *out, double *dy0,
                double *fe0)
{
    double k1[RC_MAX_STATE] = {0}, k2[RC_MAX_STATE] = {0}, k3[RC_MAX_STATE] = {0},
        k4[RC_MAX_STATE] = {0}, yt[RC_MAX_STATE] = {0}, fe[RF_RIG_CAR_MAX_EFFECTS],
        lam[RF_RIG_CAR_MAX_EFFECTS];
    size_t i, ns = c->nst;
    pads p0, pm, p1;
    pads_at(c, t, &p0);
    pads_at(c, t + 0.5 * h, &pm);
    pads_at(c, t + h, &p1);
    rhs(c, &p0, y, k1, fe, lam);
    if (dy0) {
        memcpy(dy0, k1, ns * sizeof *dy0);
        memcpy(fe0, fe, c->ne * sizeof *fe0);
    }
    for (i = 0; i < ns; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    rhs(c, &pm, yt, k2, fe, lam);
    for (i = 0; i < ns; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    rhs(c, &pm, yt, k3, fe, lam);
    for (i = 0; i < ns; i++) yt[i] = y[i] + h * k3[i];
    rhs(c, &p1, yt, k4, fe, lam);
    for (i = 0; i < ns; i++) out[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* The smallest event function at (t, y) and its element (ne when none). */
static double min_event(const car *c, double t, const double *y, size_t *which)
{
    double dy[RC_MAX_STATE] = {0}, fe[RF_RIG_CAR_MAX_EFFECTS] = {0}, lam[RF_RIG_CAR_MAX_EFFECTS] = {0};
    double m = INFINITY;
    size_t k;
    pads p;
    pads_at(c, t, &p);
    rhs(c, &p, y, dy, fe, lam);
    *which = c->ne;
    for (k = 0; k < c->ne; k++) {
        double ev = event(c, k, &p, y, lam);
        if (ev < m) { m = ev; *which = k; }
    }
    return m;
}

/* Stuck elements keep s' = 0: remove the velocity along M⁻¹g (one element
 * at a time, in turn; exact for one, converging for several). */
static void project(const car *c, double *y)
{
    size_t k, i, n = c->n;
    for (k = 0; k < c->ne; k++) {
        const elem *e = &c->e[k];
        double gmg = 0, gv = 0;
        if (!is_friction(e) || e->mode) continue;
        for (i = 0; i < n; i++) {
            gmg += e->g[i] * e->mg[i];
            gv += e->g[i] * y[n + i];
        }
        if (gmg > 0)
            for (i = 0; i < n; i++) y[n + i] -= e->mg[i] * gv / gmg;
    }
}

/* Switch element k's mode at an event. */
static void switch_mode(car *c, size_t k, double t, double *y)
{
    elem *e = &c->e[k];
    double dy[RC_MAX_STATE], fe[RF_RIG_CAR_MAX_EFFECTS], lam[RF_RIG_CAR_MAX_EFFECTS];
    pads p;
    pads_at(c, t, &p);
    switch (e->kind) {
    case RF_CORNER_FRICTION_SUSP:
    case RF_CORNER_FRICTION_BODY:
        if (e->mode) {   /* slipping reaches s' = 0: stick if the limit holds it */
            int old = e->mode;
            e->mode = 0;
            rhs(c, &p, y, dy, fe, lam);
            if (fabs(lam[k]) <= e->F) project(c, y);
            else e->mode = lam[k] > 0 ? 1 : lam[k] < 0 ? -1 : -old;
        } else {         /* the holding force reaches the limit: slip its way */
            rhs(c, &p, y, dy, fe, lam);
            e->mode = lam[k] >= 0 ? 1 : -1;
        }
        break;
    case RF_CORNER_DAMPER_ASYM: e->mode = -e->mode; break;
    case RF_CORNER_TIRE_LIFTOFF: e->mode = !e->mode; break;
    default: break;
    }
}

/* One grid step from t by h, with events located inside it; dy0, fe0 as
 * in rk4. */
static size_t step(car *c, double t, double *y, double h, double *dy0, double *fe0)
{
    double y1[RC_MAX_STATE] = {0}, left = h;
    size_t nev = 0, which;
    while (left > 0) {
        rk4(c, t, y, left, y1, nev ? NULL : dy0, fe0);
        if (nev >= RC_MAX_EVENTS_PER_STEP || min_event(c, t + left, y1, &which) >= -RC_EVENT_TOL) {
            memcpy(y, y1, c->nst * sizeof *y);
            break;
        }
        {
            double lo = 0, hi = 1;
            int it;
            for (it = 0; it < RC_BISECT; it++) {
                double mid = 0.5 * (lo + hi);
                size_t wm;
                rk4(c, t, y, mid * left, y1, NULL, NULL);
                if (min_event(c, t + mid * left, y1, &wm) < -RC_EVENT_TOL) hi = mid;
                else lo = mid;
            }
            rk4(c, t, y, hi * left, y1, NULL, NULL);
            min_event(c, t + hi * left, y1, &which);
            memcpy(y, y1, c->nst * sizeof *y);
            t += hi * left;
            left -= hi * left;
            if (which < c->ne) switch_mode(c, which, t, y);
            nev++;
        }
    }
    project(c, y);
    return nev;
}

/* Outputs at state y with pads p, from the right-hand side dy and the
 * element forces fe there. */
static void outputs_of(const car *c, const pads *p, const double *y, const double *dy,
                       const double *fe, double *o)
{
    const double *u = p->u, *ud = p->ud;
    size_t j, i, k, n = c->n;
    for (k = 0; k < c->nout; k++) {
        const rf_output *q = &c->out[k];
        double r = 0;
        if (q->deriv == 2) {
            for (i = 0; i < n; i++) r += q->ck[i] * dy[n + i];
        } else {
            for (i = 0; i < n; i++) r += q->ck[i] * y[i] + q->cc[i] * y[n + i];
            for (j = 0; j < c->s.nw; j++) r += q->dk[j] * u[j] + q->dc[j] * ud[j];
        }
        o[k] = r;
    }
    for (k = 0; k < c->ne; k++)   /* the tire force as the pad feels it */
        if (c->e[k].tire && c->tire_out[c->e[k].w] >= 0) o[c->tire_out[c->e[k].w]] += fe[k];
}

static void outputs(const car *c, const pads *p, const double *y, double *o)
{
    double dy[RC_MAX_STATE] = {0}, fe[RF_RIG_CAR_MAX_EFFECTS], lam[RF_RIG_CAR_MAX_EFFECTS];
    rhs(c, p, y, dy, fe, lam);
    outputs_of(c, p, y, dy, fe, o);
}

typedef struct {
    double complex h[RC_MAX_OUT][3];
    double mean[RC_MAX_OUT];
} block;

/* Run ncyc cycles of N steps from t (a whole number of cycles), summing the
 * DFT of the outputs at the grid points. */
static void run_block(car *c, double *t, double *y, size_t N, size_t ncyc, block *b)
{
    double h = 2 * RF_PI / (c->w * (double)N), o[RC_MAX_OUT], t0 = *t;
    size_t k, j, m, tot = N * ncyc;
    memset(b, 0, sizeof *b);
    for (k = 0; k < tot; k++) {
        double complex e[3];
        double y0[RC_MAX_STATE], dy[RC_MAX_STATE] = {0}, fe[RF_RIG_CAR_MAX_EFFECTS] = {0};
        pads p;
        e[0] = cexp(-I * 2 * RF_PI * (double)(k % N) / (double)N);
        e[1] = e[0] * e[0];
        e[2] = e[1] * e[0];
        memcpy(y0, y, c->nst * sizeof *y);
        pads_at(c, *t, &p);
        step(c, *t, y, h, dy, fe);   /* its first stage is the right-hand side at y0 */
        outputs_of(c, &p, y0, dy, fe, o);
        for (j = 0; j < c->nout; j++) {
            b->mean[j] += o[j];
            for (m = 0; m < 3; m++) b->h[j][m] += o[j] * e[m];
        }
        *t = t0 + (double)(k + 1) * h;   /* on the grid, no drift */
    }
    for (j = 0; j < c->nout; j++) {
        b->mean[j] /= (double)tot;
        for (m = 0; m < 3; m++) b->h[j][m] *= 2.0 / (double)tot;
    }
}

/* The largest change between two blocks, relative to each output's
 * fundamental, or for an output the pattern hardly moves (roll under heave)
 * to RC_QUIET of the pads' own scale in its units (A, A·ω², kt·A). */
#define RC_QUIET 1e-6
static double block_change(const car *c, const block *a, const block *b)
{
    double worst = 0;
    size_t j, m;
    for (j = 0; j < c->nout; j++) {
        double floor = RC_QUIET * c->A * (c->out[j].deriv == 2 ? c->w * c->w : 1);
        double s, d = fabs(a->mean[j] - b->mean[j]);
        if (strncmp(c->out[j].name, "tire_force", 10) == 0) floor *= c->kt;
        s = fmax(cabs(b->h[j][0]), floor);
        for (m = 0; m < 3; m++) d = fmax(d, cabs(a->h[j][m] - b->h[j][m]));
        worst = fmax(worst, d / s);
    }
    return worst;
}

/* Invert the (real, positive definite) mass matrix with the complex LU. */
static rf_status invert_mass(car *c)
{
    size_t n = c->n, i, j, perm[RF_MAX_DOF];
    rf_complex lu[RF_MAX_DOF * RF_MAX_DOF], col[RF_MAX_DOF];
    for (i = 0; i < n * n; i++) lu[i] = c->s.m[i];
    if (rf_linalg_lu_decomp(n, lu, perm, NULL) != RF_OK) return RF_EINVAL;
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++) col[i] = i == j;
        rf_linalg_lu_solve(n, lu, perm, 1, col);
        for (i = 0; i < n; i++) c->minv[i * n + j] = creal(col[i]);
    }
    return RF_OK;
}

static int output_named(const rf_system *s, const char *prefix, size_t w, rf_output *o, size_t *idx)
{
    size_t i, no = rf_system_output_count(s);
    char name[RF_NAME_MAX + 16];
    snprintf(name, sizeof name, "%s_%s", prefix, s->wheel[w]);
    for (i = 0; i < no; i++) {
        rf_system_output(s, i, o);
        if (strcmp(o->name, name) == 0) { *idx = i; return 1; }
    }
    return 0;
}

/* The elements of the effects; RF_EINVAL for bad ones. */
static rf_status setup(car *c, const rf_model *m, const rf_corner_effect *fx, size_t nfx)
{
    size_t k, i, n = c->n, idx;
    int front;
    for (k = 0; k < nfx; k++) {
        const rf_corner_effect *x = &fx[k];
        elem *e = &c->e[c->ne];
        rf_output o;
        size_t kk;
        if (x->wheel >= c->s.nw || (unsigned)x->kind >= RF_CORNER_KIND_COUNT) return RF_EINVAL;
        for (kk = 0; kk < c->ne; kk++)   /* one damper law per corner */
            if (c->e[kk].w == x->wheel && c->e[kk].kind == x->kind &&
                (x->kind == RF_CORNER_DAMPER_ASYM || x->kind == RF_CORNER_DAMPER_TOPMOUNT ||
                 x->kind == RF_CORNER_TIRE_LIFTOFF))
                return RF_EINVAL;
        memset(e, 0, sizeof *e);
        e->kind = x->kind;
        e->w = x->wheel;
        front = c->s.wheel_x[x->wheel] > 0;
        e->cs = m->v[front ? RF_K_CSF : RF_K_CSR];
        e->kt = m->v[front ? RF_K_KTF : RF_K_KTR];
        e->ct = m->v[front ? RF_K_CTF : RF_K_CTR];
        if (!output_named(&c->s, "travel", x->wheel, &o, &idx)) return RF_EINVAL;
        switch (x->kind) {
        case RF_CORNER_FRICTION_SUSP:
        case RF_CORNER_FRICTION_BODY:
            if (!(x->p[0] >= 0 && isfinite(x->p[0]))) return RF_EINVAL;
            e->F = x->p[0];
            memcpy(e->g, o.ck, sizeof e->g);
            if (x->kind == RF_CORNER_FRICTION_BODY) e->g[c->s.nbody + x->wheel] += 1;
            e->mode = 1;
            e->scale = c->vscale;
            break;
        case RF_CORNER_DAMPER_ASYM:
            e->c_comp = isnan(x->p[0]) ? e->cs : x->p[0];
            e->c_reb = isnan(x->p[1]) ? e->cs : x->p[1];
            if (!(e->c_comp >= 0 && e->c_reb >= 0 && isfinite(e->c_comp) && isfinite(e->c_reb)))
                return RF_EINVAL;
            memcpy(e->g, o.ck, sizeof e->g);
            e->mode = 1;
            e->scale = c->vscale;
            break;
        case RF_CORNER_DAMPER_TOPMOUNT:
            if (!(x->p[0] > 0 && isfinite(x->p[0])) || !(e->cs > 0)) return RF_EINVAL;
            e->kb = x->p[0];
            memcpy(e->g, o.ck, sizeof e->g);
            for (i = 0; i < n * n; i++) c->c[i] -= e->cs * e->g[i / n] * e->g[i % n];
            e->q = c->nst++;
            e->scale = 1;
            break;
        case RF_CORNER_TIRE_LIFTOFF:
        case RF_CORNER_TIRE_STIFFENING:
            e->tire = 1;
            e->g[c->s.nbody + x->wheel] = -1;
            if (x->kind == RF_CORNER_TIRE_LIFTOFF) {
                e->L = isnan(x->p[0]) ? c->s.static_load[x->wheel] : x->p[0];
                if (!(e->L > 0 && isfinite(e->L))) return RF_EINVAL;
                e->mode = 1;
                e->scale = e->L;
            } else {
                if (!isfinite(x->p[0])) return RF_EINVAL;
                e->k3 = x->p[0];
            }
            break;
        default: return RF_EINVAL;
        }
        c->ne++;
    }
    return RF_OK;
}

/* The products with M⁻¹ rhs uses, once the elements are set up. */
static void premultiply(car *c)
{
    size_t n = c->n, nw = c->s.nw, i, j, k, q;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            double zk = 0, zc = 0;
            for (q = 0; q < n; q++) {
                zk += c->minv[i * n + q] * c->s.k[q * n + j];
                zc += c->minv[i * n + q] * c->c[q * n + j];
            }
            c->mk[i * n + j] = zk;
            c->mc[i * n + j] = zc;
        }
        for (j = 0; j < nw; j++) {
            double zk = 0, zc = 0;
            for (q = 0; q < n; q++) {
                zk += c->minv[i * n + q] * c->s.kr[q * nw + j];
                zc += c->minv[i * n + q] * c->s.cr[q * nw + j];
            }
            c->mkr[i * nw + j] = zk;
            c->mcr[i * nw + j] = zc;
        }
        for (k = 0; k < c->ne; k++) {
            double z = 0;
            for (q = 0; q < n; q++) z += c->minv[i * n + q] * c->e[k].g[q];
            c->e[k].mg[i] = z;
        }
    }
}

/* The fastest linearised frequency, Hz: the fastest linear mode, a top
 * mount's pole and a progressive tire's tangent stiffness at twice its
 * static deflection plus the pad travel A. */
static double f_fastest(const car *c, const rf_model *m)
{
    rf_mode modes[RF_MAX_MODE];
    size_t nm, k;
    double fm = 0;
    if (rf_modal_analyze(&c->s, 0, modes, &nm) == RF_OK && nm) fm = modes[nm - 1].fn_hz;
    for (k = 0; k < c->ne; k++) {
        const elem *e = &c->e[k];
        int front = c->s.wheel_x[e->w] > 0;
        double mu = m->v[front ? RF_K_MUF : RF_K_MUR], ks = m->v[front ? RF_K_KSF : RF_K_KSR];
        if (e->kind == RF_CORNER_DAMPER_TOPMOUNT) fm = fmax(fm, e->kb / e->cs / (2 * RF_PI));
        if (e->kind == RF_CORNER_TIRE_STIFFENING) {
            double d = 2 * c->s.static_load[e->w] / e->kt + 2 * c->A;
            double kk = e->kt + 3 * fabs(e->k3) * d * d;
            fm = fmax(fm, sqrt((ks + kk) / mu) / (2 * RF_PI));
        }
    }
    return fm;
}

static int options_ok(const rf_rig_options *o)
{
    return o->steps_per_cycle_min >= 8 && o->steps_per_mode >= 8 && o->measure_cycles >= 1 &&
           o->settle_cycles >= 0 && o->steady_tol > 0 && o->max_time_s > 0;
}

/* The system, M⁻¹ and the outputs of model m (not a quarter car). */
static rf_status car_system(car *c, const rf_model *m)
{
    size_t j, k, idx;
    rf_status st;
    if (m->kind == RF_QUARTER || rf_model_validate(m, NULL, NULL, 0) != RF_OK) return RF_EINVAL;
    if ((st = rf_system_assemble(m, &c->s)) != RF_OK) return st;
    c->n = c->s.n;
    c->nst = 2 * c->n;
    memcpy(c->c, c->s.c, sizeof c->c);
    c->kt = fmax(m->v[RF_K_KTF], m->v[RF_K_KTR]);
    if ((st = invert_mass(c)) != RF_OK) return st;
    c->nout = rf_system_output_count(&c->s);
    for (k = 0; k < c->nout; k++) rf_system_output(&c->s, k, &c->out[k]);
    for (j = 0; j < c->s.nw; j++) {
        rf_output tmp;
        c->tire_out[j] = output_named(&c->s, "tire_force", j, &tmp, &idx) ? (int)idx : -1;
    }
    return RF_OK;
}

/* Modes that the state y with pads p allows: a lift-off tire by the sign of
 * its contact force, an asymmetric damper by its travel rate (when moving),
 * and stuck friction released where it cannot hold (the largest excess
 * first). At the start and where a record's rates jump. */
static void refresh_modes(car *c, const pads *p, double *y)
{
    size_t k, it;
    for (k = 0; k < c->ne; k++) {
        elem *e = &c->e[k];
        double sd = rel_velocity(c, e, p, y);
        if (e->kind == RF_CORNER_DAMPER_ASYM && sd != 0) e->mode = sd < 0 ? -1 : 1;
        if (e->kind == RF_CORNER_TIRE_LIFTOFF)
            e->mode = e->L + e->kt * rel_disp(c, e, p, y) + e->ct * sd >= 0;
    }
    for (it = 0; it < c->ne; it++) {
        double dy[RC_MAX_STATE] = {0}, fe[RF_RIG_CAR_MAX_EFFECTS], lam[RF_RIG_CAR_MAX_EFFECTS];
        double excess = 1;
        size_t worst = c->ne;
        rhs(c, p, y, dy, fe, lam);
        for (k = 0; k < c->ne; k++)
            if (is_friction(&c->e[k]) && c->e[k].mode == 0 && fabs(lam[k]) > excess * c->e[k].F) {
                excess = c->e[k].F > 0 ? fabs(lam[k]) / c->e[k].F : INFINITY;
                worst = k;
            }
        if (worst == c->ne) break;
        c->e[worst].mode = lam[worst] > 0 ? 1 : -1;
    }
}

/* The modes at the start state: friction at zero relative velocity sticks
 * (released by refresh_modes if it cannot hold), a top mount's node moves
 * with its travel (the mount carries the damper force cs·s'). */
static void start_modes(car *c, const pads *p, double *y)
{
    size_t k;
    for (k = 0; k < c->ne; k++) {
        elem *e = &c->e[k];
        double sd = rel_velocity(c, e, p, y);
        if (e->kind == RF_CORNER_DAMPER_TOPMOUNT) y[e->q] = rel_disp(c, e, p, y) - e->cs * sd / e->kb;
        if (is_friction(e)) e->mode = sd < 0 ? -1 : sd > 0 ? 1 : 0;
        if (e->kind == RF_CORNER_DAMPER_ASYM) e->mode = sd < 0 ? -1 : 1;
    }
    refresh_modes(c, p, y);
    project(c, y);
}

rf_status rf_rig_car_point(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                           const rf_rig_options *opt, double f_hz, double road_amp_m,
                           const double sign[RF_MAX_WHEEL], rf_rig_harmonics *out)
{
    static car zero;
    car c = zero;
    rf_rig_options o = opt ? *opt : rf_rig_options_default();
    double y[RC_MAX_STATE] = {0}, t = 0, change = INFINITY, N;
    rf_complex x[RF_MAX_DOF * RF_MAX_WHEEL];
    rf_frf *fw;
    block b0, b1;
    pads p0;
    size_t i, j, k, Ns, cycles = 0;
    rf_status st;
    if (!m || !sign || !out || (nfx && !fx) || nfx > RF_RIG_CAR_MAX_EFFECTS) return RF_EINVAL;
    if (!(f_hz >= RF_RIG_F_MIN_HZ && f_hz <= RF_RIG_F_MAX_HZ) || !(road_amp_m > 0) ||
        !isfinite(road_amp_m) || !options_ok(&o))
        return RF_EINVAL;
    if ((st = car_system(&c, m)) != RF_OK) return st;
    for (j = 0; j < c.s.nw; j++) c.sign[j] = sign[j];
    c.A = road_amp_m;
    c.w = 2 * RF_PI * f_hz;
    c.vscale = c.A * c.w;
    if ((st = setup(&c, m, fx, nfx)) != RF_OK) return st;
    premultiply(&c);

    /* start from the bare linear model's steady state */
    fw = rf_frf_alloc(&c.s);
    if (!fw) return RF_ENOMEM;
    st = rf_frf_dofs(fw, f_hz, x);
    rf_frf_free(fw);
    if (st == RF_ESINGULAR) return RF_EINVAL;
    for (i = 0; i < c.n; i++) {
        rf_complex h = 0;
        for (j = 0; j < c.s.nw; j++) h += c.sign[j] * x[i * c.s.nw + j];
        y[i] = road_amp_m * cimag(h);
        y[c.n + i] = road_amp_m * c.w * creal(h);
    }
    pads_at(&c, 0, &p0);
    start_modes(&c, &p0, y);
    N = ceil(o.steps_per_mode * f_fastest(&c, m) / f_hz);
    Ns = (size_t)fmax(N, ceil(o.steps_per_cycle_min));
    {
        size_t settle = (size_t)ceil(o.settle_cycles), meas = (size_t)ceil(o.measure_cycles);
        size_t max_cycles = (size_t)fmax((double)(settle + 2 * meas), ceil(o.max_time_s * f_hz));
        if (settle) run_block(&c, &t, y, Ns, settle, &b0);
        cycles = settle;
        run_block(&c, &t, y, Ns, meas, &b0);
        cycles += meas;
        for (;;) {
            run_block(&c, &t, y, Ns, meas, &b1);
            cycles += meas;
            change = block_change(&c, &b0, &b1);
            b0 = b1;
            if (change < o.steady_tol || cycles + meas > max_cycles) break;
        }
    }
    for (k = 0; k < c.nout; k++) {
        rf_complex h1 = b0.h[k][0];
        out[k].amp = cabs(h1);
        out[k].phase_deg = carg(h1 * I) * (180.0 / RF_PI);   /* amp·sin(ωt + φ) */
        out[k].mean = b0.mean[k];
        out[k].h2_amp = cabs(b0.h[k][1]);
        out[k].h3_amp = cabs(b0.h[k][2]);
    }
    return change < o.steady_tol ? RF_OK : RF_ENOCONV;
}

static double max_abs(const double *u, size_t n)
{
    double a = 0;
    size_t k;
    for (k = 0; u && k < n; k++) a = fmax(a, fabs(u[k]));
    return a;
}

static int all_finite(const double *u, size_t n)
{
    size_t k;
    for (k = 0; u && k < n; k++)
        if (!isfinite(u[k])) return 0;
    return 1;
}

rf_status rf_rig_car_drive(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                           const rf_rig_options *opt, const rf_rig_car_record *rec, double *y,
                           rf_rig_info *info)
{
    static car zero;
    car c = zero;
    rf_rig_options o = opt ? *opt : rf_rig_options_default();
    double st_y[RC_MAX_STATE] = {0}, dt, nd, fmax_hz, x0 = 0, v0 = 0, vr = 0;
    rf_mode modes[RF_MAX_MODE];
    size_t ns, i, j, k, q, nm, events = 0;
    rf_status st;
    if (!m || !rec || !y || (nfx && !fx) || nfx > RF_RIG_CAR_MAX_EFFECTS || !options_ok(&o))
        return RF_EINVAL;
    ns = rec->ns;
    dt = rec->dt_s;
    if (ns < 2 || !(isfinite(dt) && dt > 0)) return RF_EINVAL;
    if ((st = car_system(&c, m)) != RF_OK) return st;
    for (j = 0; j < c.s.nw; j++) {
        if (!all_finite(rec->zr[j], ns)) return RF_EINVAL;
        c.A = fmax(c.A, max_abs(rec->zr[j], ns));
        for (k = 0; rec->zr[j] && k + 1 < ns; k++) vr = fmax(vr, fabs(rec->zr[j][k + 1] - rec->zr[j][k]) / dt);
    }
    if (!all_finite(rec->x0, rec->x0 ? c.n : 0) || !all_finite(rec->v0, rec->v0 ? c.n : 0))
        return RF_EINVAL;
    x0 = rec->x0 ? max_abs(rec->x0, c.n) : 0;
    v0 = rec->v0 ? max_abs(rec->v0, c.n) : 0;
    c.rec = 1;
    c.A += x0;   /* the travel the record can plausibly cause, for the step */
    /* event velocity scale: the pads' rates, the start velocities and the
     * start displacements at the lowest mode */
    c.vscale = fmax(vr, v0);
    if (rf_modal_analyze(&c.s, 0, modes, &nm) == RF_OK && nm)
        c.vscale = fmax(c.vscale, x0 * 2 * RF_PI * modes[0].fn_hz);
    if (!(c.vscale > 0)) c.vscale = 1;
    if ((st = setup(&c, m, fx, nfx)) != RF_OK) return st;
    premultiply(&c);
    fmax_hz = f_fastest(&c, m);
    nd = fmax(1.0, ceil(o.steps_per_mode * fmax_hz * dt - 1e-9));
    if (!(nd * (double)(ns - 1) <= RF_RIG_DRIVE_MAX_STEPS)) return RF_EINVAL;

    for (i = 0; i < c.n; i++) {
        st_y[i] = rec->x0 ? rec->x0[i] : 0;
        st_y[c.n + i] = rec->v0 ? rec->v0[i] : 0;
    }
    for (k = 0; k < ns; k++) {
        double out[RC_MAX_OUT], h = dt / nd;
        pads p0, raw = {{0}, {0}};
        /* the pads over [k, k + 1]: linear between the prefiltered samples */
        for (j = 0; j < c.s.nw; j++) {
            const double *u = rec->zr[j];
            c.seg_z[j] = rf_sim_drive_sample(u, k, ns);
            c.seg_v[j] = k + 1 < ns ? (rf_sim_drive_sample(u, k + 1, ns) - c.seg_z[j]) / dt : 0;
            raw.u[j] = u ? u[k] : 0;
            raw.ud[j] = rf_sim_rate(u, k, ns, dt);
        }
        pads_at(&c, 0, &p0);
        if (k == 0) start_modes(&c, &p0, st_y);
        else refresh_modes(&c, &p0, st_y);   /* the pad rates jump at a sample */
        outputs(&c, &raw, st_y, out);
        for (q = 0; q < c.nout; q++) y[q * ns + k] = out[q];
        if (o.progress) o.progress(o.progress_ctx, k + 1, ns);
        if (k + 1 == ns) break;
        for (i = 0; i < (size_t)nd; i++) {
            double t0 = (double)i * h;
            events += step(&c, t0, st_y, i + 1 == (size_t)nd ? dt - t0 : h, NULL, NULL);
        }
    }
    if (info) {
        memset(info, 0, sizeof *info);
        info->h_s = dt / nd;
        info->f_max_hz = fmax_hz;
        info->steps_per_cycle = (size_t)nd;
        info->events = events;
    }
    return RF_OK;
}
