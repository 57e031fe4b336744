/* ridefrf — describing-function solution of the quarter-car rig
 * (see describing.h). Phasors: x(t) = Re(X e^{jωt}); the road is
 * A sin ωt = Re(−jA e^{jωt}), and phases are reported relative to it. */
#include <math.h>
#include <string.h>
#include "ridefrf/closed.h"
#include "ridefrf/describing.h"
#include "internal.h"

#define DF_MAX_ITER 400
/* Relative change of the equivalent coefficients that ends the iteration. */
#define DF_TOL 1e-10
/* Relaxation of the fixed point in log space: friction's c_eq ∝ 1/V makes
 * the plain iteration oscillate. */
#define DF_RELAX 0.5
/* Smallest relative velocity used in c_eq = 4F/(πV), as a fraction of the
 * road velocity amplitude: keeps a locked element finite. */
#define DF_V_FLOOR 1e-9

typedef struct {
    double ms, mu, ks, kt, ct, kb;
} quarter;

double rf_describing_friction(double force_n, double v_amp_mps)
{
    return 4 * force_n / (RF_PI * v_amp_mps);
}

double rf_describing_damper_asym(double c_comp, double c_reb) { return 0.5 * (c_comp + c_reb); }

double rf_describing_progressive(double kt, double k3, double x_amp_m)
{
    return kt + 0.75 * k3 * x_amp_m * x_amp_m;
}

double complex rf_describing_mount(double complex damper, double kb)
{
    return damper * kb / (kb + damper);
}

void rf_describing_tire(double load_n, double kt, double k3, double x_amp_m, double *offset_m,
                        double *keq)
{
    double X = x_amp_m, lo = -X - 1.0, hi = X + 1.0, s = 0;
    int it, i;
    for (it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi), mean = 0;
        for (i = 0; i < RF_DESCRIBING_POINTS; i++) {
            double x = mid + X * sin(RF_TWO_PI * (i + 0.5) / RF_DESCRIBING_POINTS);
            mean += fmax(0.0, load_n + kt * x + k3 * x * x * x) - load_n;
        }
        if (mean > 0) hi = mid;
        else lo = mid;
    }
    *offset_m = 0.5 * (lo + hi);
    if (!(X > 0)) {
        *keq = kt;
        return;
    }
    for (i = 0; i < RF_DESCRIBING_POINTS; i++) {
        double sn = sin(RF_TWO_PI * (i + 0.5) / RF_DESCRIBING_POINTS), x = *offset_m + X * sn;
        s += (fmax(0.0, load_n + kt * x + k3 * x * x * x) - load_n) * sn;
    }
    *keq = s * 2.0 / (RF_DESCRIBING_POINTS * X);
}

/* The linearised 2-DOF system at s = jw: suspension impedance zsus (spring,
 * damper and friction equivalents), body-to-ground damping cb, tire
 * stiffness kt. Responses to road phasor u, body force fb, wheel force fw. */
static void solve(const quarter *q, double w, double c_damper, double cb, double c_fric,
                  double kt, double complex u, double complex fb, double complex fw,
                  double complex *zs, double complex *zu)
{
    double complex s = CMPLX(0.0, w), d = c_damper * s;
    if (isfinite(q->kb)) d = rf_describing_mount(d, q->kb);   /* elastic mount in series */
    double complex zsus = q->ks + d + c_fric * s;
    double complex zt = kt + q->ct * s;
    (void)rf_closed_quarter_solve(q->ms, q->mu, s, zsus, zt, cb * s, u, fb, fw, zs, zu);
}

/* Unilateral tire with dynamic deflection x0 + X cos θ and static deflection
 * d = W/kt: contact is lost for |θ − π| < β, where X cos β = d + x0, and the
 * mean tire force equals the static load when x0 = −(X/π)(sin β − β cos β).
 * Returns β (0: no lift-off) and x0. */
static double liftoff_beta(double X, double d, double *x0)
{
    double lo = 0, hi = RF_PI, b = 0;
    int i;
    *x0 = 0;
    if (!(X > d)) return 0;
    for (i = 0; i < 80; i++) {   /* h(β) = X cos β + x0(β) − d decreases */
        b = 0.5 * (lo + hi);
        double h = X * cos(b) + (X / RF_PI) * (sin(b) - b * cos(b)) - d;
        if (h > 0) lo = b; else hi = b;
    }
    *x0 = -(X / RF_PI) * (sin(b) - b * cos(b));
    return b;
}

static void put(rf_rig_harmonics *h, double complex y, double complex road)
{
    double ph = carg(y / road) * (360.0 / RF_TWO_PI);
    h->amp = cabs(y);
    h->phase_deg = ph <= -180.0 ? ph + 360.0 : ph;
}

/* Harmonic amplitudes of every output for a k-th harmonic force pair:
 * fb on the body, fw on the wheel, tire_extra added to the tire force. */
static void harmonic(const quarter *q, double w, double c_damper, double kt, double complex fb,
                     double complex fw, double complex tire_extra, double *amp)
{
    double complex zs, zu;
    solve(q, w, c_damper, 0, 0, kt, 0, fb, fw, &zs, &zu);
    amp[RF_RIG_ZS] = cabs(zs);
    amp[RF_RIG_ZU] = cabs(zu);
    amp[RF_RIG_ZS_ACC] = w * w * cabs(zs);
    amp[RF_RIG_ZU_ACC] = w * w * cabs(zu);
    amp[RF_RIG_TRAVEL] = cabs(zs - zu);
    amp[RF_RIG_TIRE_FORCE] = cabs(-(kt + CMPLX(0.0, w * q->ct)) * zu + tire_extra);
}

/* The rig's start state (lin_describe in rig_point.c) iterates the same describing
 * functions its own way: why there are two loops is said there. */
rf_status rf_describing_point(const rf_model *m, const rf_rig_effects *e, double f_hz,
                              double road_amp_m, rf_rig_harmonics out[RF_RIG_NOUT])
{
    const double *v = m->v;
    quarter q = {v[RF_K_MS], v[RF_K_MU], v[RF_K_KS], v[RF_K_KT], v[RF_K_CT], e->kb};
    double w = RF_TWO_PI * f_hz, cs = v[RF_K_CS], c_damper, cb = 0, cf = 0, kt = q.kt;
    double complex u = CMPLX(0.0, -road_amp_m), zs = 0, zu = 0;
    double vfloor = DF_V_FLOOR * w * road_amp_m, x0 = 0, beta = 0, X = 0;
    int liftoff = isfinite(e->static_load_n), it, converged = 0;
    double h2[RF_RIG_NOUT] = {0}, h3[RF_RIG_NOUT] = {0};
    size_t k;

    if (m->kind != RF_QUARTER || !(f_hz > 0) || !(road_amp_m > 0) || e->damper) return RF_EINVAL;
    c_damper = isfinite(e->c_comp) && isfinite(e->c_reb)
                   ? rf_describing_damper_asym(e->c_comp, e->c_reb) : cs;
    for (it = 0; it < DF_MAX_ITER; it++) {
        double cb_new = 0, cf_new = 0, kt_new, change = 0;
        solve(&q, w, c_damper, cb, cf, kt, u, 0, 0, &zs, &zu);
        X = cabs(u - zu);
        if (e->friction_body_n > 0)
            cb_new = rf_describing_friction(e->friction_body_n, fmax(w * cabs(zs), vfloor));
        if (e->friction_susp_n > 0)
            cf_new = rf_describing_friction(e->friction_susp_n, fmax(w * cabs(zs - zu), vfloor));
        kt_new = rf_describing_progressive(q.kt, e->k3, X);
        if (liftoff) {
            beta = liftoff_beta(X, e->static_load_n / q.kt, &x0);
            kt_new *= 1 - (beta - sin(beta) * cos(beta)) / RF_PI;
        }
        /* relaxed in log space; zero stays zero */
        if (cb_new > 0) { double t = cb > 0 ? exp((1 - DF_RELAX) * log(cb) + DF_RELAX * log(cb_new)) : cb_new; change = fmax(change, fabs(t - cb) / t); cb = t; }
        if (cf_new > 0) { double t = cf > 0 ? exp((1 - DF_RELAX) * log(cf) + DF_RELAX * log(cf_new)) : cf_new; change = fmax(change, fabs(t - cf) / t); cf = t; }
        if (kt_new > 0) { double t = exp((1 - DF_RELAX) * log(kt) + DF_RELAX * log(kt_new)); change = fmax(change, fabs(t - kt) / t); kt = t; }
        if (change < DF_TOL) { converged = 1; break; }
    }
    solve(&q, w, c_damper, cb, cf, kt, u, 0, 0, &zs, &zu);
    X = cabs(u - zu);
    put(&out[RF_RIG_ZS], zs, u);
    put(&out[RF_RIG_ZU], zu, u);
    put(&out[RF_RIG_ZS_ACC], -w * w * zs, u);
    put(&out[RF_RIG_ZU_ACC], -w * w * zu, u);
    put(&out[RF_RIG_TRAVEL], zs - zu, u);
    put(&out[RF_RIG_TIRE_FORCE], (kt + CMPLX(0.0, w * q.ct)) * (u - zu), u);
    for (k = 0; k < RF_RIG_NOUT; k++) out[k].mean = 0;

    /* harmonics: the non-fundamental parts of each nonlinear force through
     * the linearised system at 2ω and 3ω; amplitudes add (phases unknown to
     * this order, and only one mechanism is active in practice) */
    {
        double a[RF_RIG_NOUT];
        double vb = w * cabs(zs), vs = w * cabs(zs - zu);
        if (e->friction_body_n > 0) {        /* square wave: 4F/(3π) at 3ω */
            harmonic(&q, 3 * w, c_damper, q.kt, 4 * e->friction_body_n / (3 * RF_PI), 0, 0, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h3[k] += a[k];
        }
        if (e->friction_susp_n > 0) {
            double f3 = 4 * e->friction_susp_n / (3 * RF_PI);
            harmonic(&q, 3 * w, c_damper, q.kt, -f3, f3, 0, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h3[k] += a[k];
        }
        if (isfinite(e->c_comp) && isfinite(e->c_reb)) {
            /* F = c_mean v + (Δ/2)|v|, Δ = c_reb − c_comp: mean ΔV/π pulls the
             * suspension short by ΔV/(π ks); 2nd harmonic 2ΔV/(3π) */
            double dlt = e->c_reb - e->c_comp, mean = -dlt * vs / (RF_PI * q.ks);
            double f2 = 2 * dlt * vs / (3 * RF_PI);
            out[RF_RIG_ZS].mean = mean;
            out[RF_RIG_TRAVEL].mean = mean;
            harmonic(&q, 2 * w, c_damper, q.kt, -f2, f2, 0, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h2[k] += a[k];
        }
        if (e->k3 != 0) {                     /* k3 X³/4 at 3ω, on the wheel */
            double g3 = 0.25 * e->k3 * X * X * X;
            harmonic(&q, 3 * w, c_damper, q.kt, 0, g3, g3, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h3[k] += a[k];
        }
        if (liftoff && beta > 0) {
            /* correction g = −kt X (cos φ − cos β) on the lost-contact arc */
            double b = beta, cb_ = cos(b);
            double g2 = q.kt * X / RF_PI * (sin(3 * b) / 3 + sin(b) - cb_ * sin(2 * b));
            double g3 = q.kt * X / RF_PI * (sin(4 * b) / 4 + sin(2 * b) / 2 - 2.0 / 3 * cb_ * sin(3 * b));
            harmonic(&q, 2 * w, c_damper, q.kt, 0, g2, g2, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h2[k] += a[k];
            harmonic(&q, 3 * w, c_damper, q.kt, 0, g3, g3, a);
            for (k = 0; k < RF_RIG_NOUT; k++) h3[k] += a[k];
            out[RF_RIG_ZS].mean = -x0;        /* the car rides higher: mean zu = −x0 */
            out[RF_RIG_ZU].mean = -x0;
        }
        (void)vb;
    }
    for (k = 0; k < RF_RIG_NOUT; k++) {
        out[k].h2_amp = h2[k];
        out[k].h3_amp = h3[k];
    }
    return converged ? RF_OK : RF_ENOCONV;
}
