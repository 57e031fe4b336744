/* ridefrf — closed-form quarter-car transmissibilities (see closed.h). */
#include <math.h>
#include "ridefrf/closed.h"
#include "internal.h"

rf_closed rf_closed_quarter_impedance(double ms, double mu, double complex susp,
                                      double complex tire, double f_hz)
{
    double complex s = CMPLX(0.0, RF_TWO_PI * f_hz);
    double complex body = ms * s * s + susp;
    double complex d = body * (mu * s * s + susp + tire) - susp * susp;
    rf_closed r;
    r.ts = susp * tire / d;
    r.tu = body * tire / d;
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
