/* ridefrf — describing functions: the quarter-car rig of rig.h solved
 * approximately in the frequency domain by harmonic balance.
 *
 * The fundamental comes from a one-harmonic balance in which each nonlinear
 * element is replaced by its describing function, iterated to a fixed point
 * at each (f, A):
 *   Coulomb friction F on relative velocity amplitude V: c_eq = 4F/(πV);
 *   asymmetric damper: c_eq = (c_comp + c_reb)/2;
 *   progressive tire kt x + k3 x³: k_eq = kt + ¾ k3 X²;
 *   tire lift-off (unilateral contact, static load W): k_eq = kt (1 − (β −
 *     sin β cos β)/π), cos β = (W/kt + x0)/X, with the mean deflection x0
 *     that keeps the mean tire force equal to the static load;
 *   damper top mount (linear): cs s·kb/(kb + cs s) in place of cs s.
 * The mean drift and the 2nd and 3rd harmonics are the response of the
 * linearised system at 0, 2ω and 3ω to the mean and harmonic parts of the
 * nonlinear forces (one iteration of a multi-harmonic balance).
 *
 * Where this holds: friction while the element slips through most of the
 * cycle (it fails where the body or suspension sticks: small amplitudes,
 * near and below the body mode); lift-off and a progressive tire while the
 * distortion is moderate. tests/test_describing.c measures the error
 * against the rig over amplitude and frequency; doc/diagnose.md has the map. */
#ifndef RIDEFRF_DESCRIBING_H
#define RIDEFRF_DESCRIBING_H

#include "ridefrf/cplx.h"
#include "ridefrf/rig.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The describing functions themselves (SI units), shared by
 * rf_describing_point and the rig's start state (rig.c):
 *   friction: equivalent viscous coefficient of a Coulomb force F at
 *     velocity amplitude V > 0, 4F/(πV) (N s/m);
 *   asymmetric damper: (c_comp + c_reb)/2;
 *   progressive tire kt x + k3 x³ at deflection amplitude X: kt + ¾ k3 X²;
 *   damper impedance d (N/m) in series with a top mount kb: d kb/(kb + d);
 *   unilateral tire max(0, W + kt x + k3 x³) − W (static load W) under
 *     deflection m + X sin θ: the offset m that keeps the mean dynamic force
 *     zero (bisection) and the equivalent stiffness of the fundamental
 *     (midpoint rule over RF_DESCRIBING_POINTS phases; X = 0 gives kt). */
#define RF_DESCRIBING_POINTS 64
double rf_describing_friction(double force_n, double v_amp_mps);
double rf_describing_damper_asym(double c_comp, double c_reb);
double rf_describing_progressive(double kt, double k3, double x_amp_m);
RF_CPLX_RETURNS_BEGIN
rf_complex rf_describing_mount(rf_complex damper, double kb);
RF_CPLX_RETURNS_END
void rf_describing_tire(double load_n, double kt, double k3, double x_amp_m,
                        double *offset_m, double *keq);

/* Same outputs as rf_rig_point, by harmonic balance. RF_ENOCONV if the fixed
 * point is not reached (out is then the last iterate). */
rf_status rf_describing_point(const rf_model *m, const rf_rig_effects *e, double f_hz,
                              double road_amp_m, rf_rig_harmonics out[RF_RIG_NOUT]);

#ifdef __cplusplus
}
#endif

#endif
