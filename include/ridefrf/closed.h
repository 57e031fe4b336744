/* ridefrf — closed-form quarter-car transmissibilities (doc/models.md §1).
 *
 * With s = jω, body ms, wheel mu, suspension ks, cs, tire kt, ct:
 *   D(s)  = (ms s² + cs s + ks)(mu s² + (cs+ct) s + ks + kt) − (cs s + ks)²
 *   Ts(s) = zs/zr = (cs s + ks)(ct s + kt) / D
 *   Tu(s) = zu/zr = (ms s² + cs s + ks)(ct s + kt) / D
 * The model must be a validated quarter car. */
#ifndef RIDEFRF_CLOSED_H
#define RIDEFRF_CLOSED_H

#include "ridefrf/cplx.h"
#include "ridefrf/model.h"

#ifdef __cplusplus
extern "C" {
#endif
RF_CPLX_RETURNS_BEGIN

typedef struct {
    rf_complex ts, tu;   /* body and wheel displacement per road, m/m */
    rf_complex ts_acc, tu_acc; /* accelerations, (m/s²)/m */
    rf_complex travel;   /* zs − zu per road, m/m */
    rf_complex tire_force; /* (kt + jω ct)(1 − Tu), N/m */
} rf_closed;

/* Evaluate at f_hz. Returns infinities (never garbage) where D = 0. */
rf_closed rf_closed_quarter(const rf_model *m, double f_hz);

/* The same with general suspension and tire impedances (force per unit
 * deflection, N/m) at s = j2πf: zsusp replaces cs s + ks (e.g. a damper on an
 * elastic top mount, ks + cs s kb/(kb + cs s)) and ztire replaces ct s + kt. */
rf_closed rf_closed_quarter_impedance(double ms, double mu, rf_complex zsusp,
                                      rf_complex ztire, double f_hz);

/* The two-mass system behind every quarter-car solve (this one, the rig's
 * start state, the describing functions): body ms and wheel mu at s, joined
 * by the suspension impedance zsusp, the wheel on the tire impedance ztire
 * to the road displacement u, the body on zbody to the ground (a rig's
 * friction equivalent; 0 on a vehicle), forces fb on the body and fw on the
 * wheel (all phasors, SI units):
 *   [ms s² + zsusp + zbody   −zsusp               ] [xs]   [fb          ]
 *   [−zsusp                  mu s² + zsusp + ztire] [xu] = [fw + ztire u]
 * by Cramer's rule. Returns the determinant D; xs, xu are infinite or NaN
 * where D = 0. */
rf_complex rf_closed_quarter_solve(double ms, double mu, rf_complex s,
                                   rf_complex zsusp, rf_complex ztire,
                                   rf_complex zbody, rf_complex u,
                                   rf_complex fb, rf_complex fw,
                                   rf_complex *xs, rf_complex *xu);

RF_CPLX_RETURNS_END

#ifdef __cplusplus
}
#endif

#endif
