/* ridefrf — closed-form quarter-car transmissibilities (see closed.h). */
#include <math.h>
#include "ridefrf/closed.h"
#include "internal.h"

rf_closed rf_closed_quarter(const rf_model *m, double f_hz)
{
    const double *v = m->v;
    double om = RF_TWO_PI * f_hz;
    double complex s = CMPLX(0.0, om);
    double complex body = v[RF_K_MS] * s * s + v[RF_K_CS] * s + v[RF_K_KS];
    double complex susp = v[RF_K_CS] * s + v[RF_K_KS];
    double complex tire = v[RF_K_CT] * s + v[RF_K_KT];
    double complex d = body * (v[RF_K_MU] * s * s + susp + tire) - susp * susp;
    rf_closed r;
    r.ts = susp * tire / d;
    r.tu = body * tire / d;
    r.ts_acc = s * s * r.ts;
    r.tu_acc = s * s * r.tu;
    /* 1 − Tu and Ts − Tu in forms free of cancellation at low frequency */
    r.travel = -tire * v[RF_K_MS] * s * s / d;
    r.tire_force = tire * s * s * (v[RF_K_MU] * body + v[RF_K_MS] * susp) / d;
    return r;
}
