/* ridefrf — closed-form quarter-car transmissibilities (see closed.h). */
#include <math.h>
#include "ridefrf/closed.h"
#include "internal.h"

double complex rf_closed_quarter_solve(double ms, double mu, double complex s,
                                       double complex zsusp, double complex ztire,
                                       double complex zbody, double complex u,
                                       double complex fb, double complex fw,
                                       double complex *xs, double complex *xu)
{
    double complex a11 = ms * s * s + zsusp + zbody, a12 = -zsusp;
    double complex a22 = mu * s * s + zsusp + ztire;
    double complex b1 = fb, b2 = fw + ztire * u;
    double complex det = a11 * a22 - a12 * a12;
    *xs = (b1 * a22 - a12 * b2) / det;
    *xu = (a11 * b2 - a12 * b1) / det;
    return det;
}

rf_closed rf_closed_quarter_impedance(double ms, double mu, double complex susp,
                                      double complex tire, double f_hz)
{
    double complex s = CMPLX(0.0, RF_TWO_PI * f_hz), body = ms * s * s + susp, d;
    rf_closed r;
    /* unit road: Ts = susp tire / D, Tu = body tire / D */
    d = rf_closed_quarter_solve(ms, mu, s, susp, tire, 0, 1, 0, 0, &r.ts, &r.tu);
    r.ts_acc = s * s * r.ts;
    r.tu_acc = s * s * r.tu;
    /* 1 − Tu and Ts − Tu in forms free of cancellation at low frequency */
    r.travel = -tire * ms * s * s / d;
    r.tire_force = tire * s * s * (mu * body + ms * susp) / d;
    return r;
}

rf_closed rf_closed_quarter(const rf_model *m, double f_hz)
{
    const double *v = m->v;
    double complex s = CMPLX(0.0, RF_TWO_PI * f_hz);
    return rf_closed_quarter_impedance(v[RF_K_MS], v[RF_K_MU], v[RF_K_CS] * s + v[RF_K_KS],
                                       v[RF_K_CT] * s + v[RF_K_KT], f_hz);
}
