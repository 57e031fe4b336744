/* Describing functions against the virtual rig (the exact reference):
 * where they are documented to hold (describing.h, doc/diagnose.md), the
 * fundamentals, mean drift and harmonics must agree; at vanishing magnitude
 * every effect must reduce to the linear closed form. */
#include <math.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "check.h"
#include "ridefrf/closed.h"
#include "ridefrf/describing.h"
#include "ridefrf/effects.h"

static rf_model vehicle(void)
{
    static const double v[6] = {300, 40, 18000, 1200, 180000, 0};
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    for (int k = 0; k < 6; k++) { m.v[k] = v[k]; m.set[k] = 1; }
    return m;
}

static double db(double a, double b) { return fabs(20 * log10(a / b)); }

/* Compare DF with the rig for effect e at amplitude A over [f_lo, f_hi]:
 * fundamentals of the four measured outputs within tol_db; the chosen
 * evidence (output q: mean, h2 or h3) within tol_rel where the rig's value
 * exceeds 1e-3 of the fundamental. */
enum { EV_NONE, EV_MEAN, EV_H2, EV_H3 };
static void agree(rf_effect e, double p0, double p1, double A, double f_lo, double f_hi,
                  double tol_db, int ev, int q, double tol_rel)
{
    rf_model m = vehicle();
    rf_rig_options o = rf_rig_options_default();
    double p[2] = {p0, p1}, f;
    static const int outs[4] = {RF_RIG_ZS_ACC, RF_RIG_ZU_ACC, RF_RIG_TRAVEL, RF_RIG_TIRE_FORCE};
    for (f = f_lo; f <= f_hi * 1.0001; f *= 1.25) {
        rf_rig_harmonics a[RF_RIG_NOUT], b[RF_RIG_NOUT];
        CHECK(rf_effect_predict(e, p, &m, &o, f, A, a) == RF_OK);
        rf_effect_predict_df(e, p, &m, f, A, b);
        for (int k = 0; k < 4; k++)
            if (!CHECK(db(b[outs[k]].amp, a[outs[k]].amp) <= tol_db))
                fprintf(stderr, "%s f %g A %g output %d: DF %g rig %g\n", rf_effect_name(e), f, A,
                        outs[k], b[outs[k]].amp, a[outs[k]].amp);
        if (ev == EV_NONE) continue;
        double ra = ev == EV_MEAN ? a[q].mean : ev == EV_H2 ? a[q].h2_amp : a[q].h3_amp;
        double rb = ev == EV_MEAN ? b[q].mean : ev == EV_H2 ? b[q].h2_amp : b[q].h3_amp;
        if (fabs(ra) < 1e-3 * a[q].amp) continue;
        if (!CHECK_CLOSE(rb, ra, 0, tol_rel))
            fprintf(stderr, "%s f %g A %g: evidence %d of output %d DF %g rig %g\n",
                    rf_effect_name(e), f, A, ev, q, rb, ra);
    }
}

/* Vanishing magnitudes reduce to the linear model exactly. */
static void linear_limit(void)
{
    rf_model m = vehicle();
    struct { rf_effect e; double p[2]; } t[] = {
        {RF_EFFECT_FRICTION_BODY, {1e-12, 0}}, {RF_EFFECT_FRICTION_SUSP, {1e-12, 0}},
        {RF_EFFECT_DAMPER_ASYM, {1200, 1200}}, {RF_EFFECT_TIRE_LIFTOFF, {1e9, 0}},
        {RF_EFFECT_TIRE_STIFFENING, {1e-6, 0}}, {RF_EFFECT_DAMPER_TOPMOUNT, {1e14, 0}}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        for (double f = 0.37; f < 30; f *= 1.9) {
            rf_rig_harmonics b[RF_RIG_NOUT];
            rf_closed c = rf_closed_quarter(&m, f);
            rf_effect_predict_df(t[i].e, t[i].p, &m, f, 0.0042, b);
            CHECK_CLOSE(b[RF_RIG_ZS_ACC].amp, cabs(c.ts_acc) * 0.0042, 0, 1e-8);
            CHECK_CLOSE(b[RF_RIG_TRAVEL].amp, cabs(c.travel) * 0.0042, 0, 1e-8);
            CHECK_CLOSE(b[RF_RIG_TIRE_FORCE].amp, cabs(c.tire_force) * 0.0042, 0, 1e-8);
        }
}

/* The describing functions against the fundamental of the nonlinear force
 * computed here by a fine quadrature (2·10^5 phases), and closed forms. */
static void element_functions(void)
{
    const double pi = 3.14159265358979323846;
    const int n = 200000;
    double F = 41.3, V = 0.237, kt = 212108, k3 = 3.1e9, X = 0.0123, s1 = 0, s2 = 0, s3 = 0;
    double m, keq, load = 1500, beta, cosb;
    double complex d = CMPLX(0, 2 * pi * 3.7 * 1850.0);
    int i;
    for (i = 0; i < n; i++) {
        double th = 2 * pi * (i + 0.5) / n, sn = sin(th);
        s1 += (sn > 0 ? F : -F) * sn;                      /* Coulomb on V sin θ */
        s2 += (kt * X * sn + k3 * pow(X * sn, 3)) * sn;      /* progressive tire */
        s3 += (sn > 0 ? 600 : 1800) * V * sn * sn;             /* asymmetric damper */
    }
    /* fundamental coefficient: (1/π)∫ f sin θ dθ over the amplitude */
    CHECK_CLOSE(rf_describing_friction(F, V), s1 * (2 * pi / n) / pi / V, 0, 1e-9);
    CHECK_CLOSE(rf_describing_progressive(kt, k3, X), s2 * (2 * pi / n) / pi / X, 0, 1e-9);
    CHECK_CLOSE(rf_describing_damper_asym(600, 1800), s3 * (2 * pi / n) / pi / V, 0, 1e-9);
    /* a mount in series: 1/(1/d + 1/kb) */
    {
        double complex z = rf_describing_mount(d, 81234), want = 1 / (1 / d + 1 / 81234.0);
        CHECK_CLOSE(creal(z), creal(want), 0, 1e-12);
        CHECK_CLOSE(cimag(z), cimag(want), 0, 1e-12);
    }
    /* tire that never leaves the road: no offset, keq = kt */
    rf_describing_tire(1e9, kt, 0, X, &m, &keq);
    CHECK_CLOSE(m, 0, 1e-12, 0);
    CHECK_CLOSE(keq, kt, 0, 1e-9);
    rf_describing_tire(load, kt, 0, 0, &m, &keq);
    CHECK(keq == kt);
    /* lift-off, k3 = 0: the closed-form describing function (the one
     * rf_describing_point uses, apart from this quadrature): contact lost for |θ - 3π/2| < β, X cos β = d + m with the mean
     * condition m = -(X/π)(sin β - β cos β), keq = kt (1 - (β - sin β cos β)/π) */
    rf_describing_tire(load, kt, 0, X, &m, &keq);
    {
        double lo = 0, hi = pi, dst = load / kt;
        for (i = 0; i < 200; i++) {
            double b = 0.5 * (lo + hi);
            if (X * cos(b) + (X / pi) * (sin(b) - b * cos(b)) - dst > 0) lo = b;
            else hi = b;
        }
        beta = 0.5 * (lo + hi);
        cosb = cos(beta);
        CHECK(beta > 0.3);   /* a real lift-off case */
        CHECK_CLOSE(m, -(X / pi) * (sin(beta) - beta * cosb), 1e-3 * X, 0);
        CHECK_CLOSE(keq, kt * (1 - (beta - sin(beta) * cosb) / pi), 0, 2e-3);
    }
}

int main(void)
{
    element_functions();
    linear_limit();
    /* asymmetric damper: the fundamental, the jacking-down drift of the
     * travel and its 2nd harmonic, at every amplitude and frequency */
    agree(RF_EFFECT_DAMPER_ASYM, 600, 1800, 0.01, 0.5, 20, 0.5, EV_MEAN, RF_RIG_TRAVEL, 0.06);
    agree(RF_EFFECT_DAMPER_ASYM, 600, 1800, 0.01, 0.5, 20, 0.5, EV_H2, RF_RIG_ZS_ACC, 0.05);
    /* Coulomb friction while it slips all cycle (above the body mode at 1 cm) */
    agree(RF_EFFECT_FRICTION_BODY, 40, 0, 0.01, 1.25, 20, 0.1, EV_H3, RF_RIG_ZS_ACC, 0.02);
    agree(RF_EFFECT_FRICTION_SUSP, 40, 0, 0.02, 1.25, 20, 0.1, EV_NONE, 0, 0);
    /* progressive tire below the wheel-hop band */
    agree(RF_EFFECT_TIRE_STIFFENING, 3e9, 0, 0.01, 0.5, 12.5, 0.2, EV_H3, RF_RIG_TIRE_FORCE, 0.3);
    /* lift-off: fundamental everywhere; harmonics and drift within a factor */
    agree(RF_EFFECT_TIRE_LIFTOFF, 1500, 0, 0.01, 0.5, 20, 0.5, EV_H2, RF_RIG_TIRE_FORCE, 0.5);
    agree(RF_EFFECT_TIRE_LIFTOFF, 1500, 0, 0.01, 0.5, 20, 0.5, EV_MEAN, RF_RIG_ZS, 0.5);
    return check_summary();
}
