/* ridefrf — the linear time-domain response of a vehicle model to sampled
 * inputs: road displacements under the wheels and one force signal along a
 * generalised force vector (an actuator, a force on a DOF).
 *
 *     M x'' + C x' + K x = Kr u + Cr u' + f·F(t)
 *
 * Written in the states z = (x, p) with p = x' − M⁻¹Cr u, so that no input
 * derivative enters the state equation:
 *     x' = p + M⁻¹Cr u
 *     p' = M⁻¹(−K x − C p + (Kr − C M⁻¹Cr) u + f F)
 * and discretised exactly for inputs that vary linearly between samples
 * (first-order hold; Franklin, Powell and Workman, Digital Control of
 * Dynamic Systems, 3rd ed., 6.3.2): with w = (u, F),
 *     z[k+1] = Φ z[k] + Γ1 w[k] + Γ2 (w[k+1] − w[k])
 * where Φ, Γ1, Γ2 are blocks of exp([[A, B, 0], [0, 0, I], [0, 0, 0]]·dt)
 * (the last block row scaled by 1/dt), computed by scaling and squaring of
 * a Taylor series. Outputs y = (jω)^deriv[(ck + jω cc)x + (dk + jω dc)u]
 * (system.h) become ck·x + cc·x' + dk·u + dc·u' and, for accelerations,
 * ck·x''; input rates u' come from central differences of the samples (they
 * matter only with tire damping). The state is driven by the samples
 * prefiltered by 1 − Δ²/12, which undoes the sinc² loss of the linear
 * interpolation, so that the response to a smooth input sampled well above
 * its bandwidth is right to O(dt⁴) (tests/test_simulate.c: 2e-5 relative
 * on every output at 1-2 % of the sample rate). */
#ifndef RIDEFRF_SIMULATE_H
#define RIDEFRF_SIMULATE_H

#include <stddef.h>
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_SIM_MAX_STATE (2 * RF_MAX_DOF)
#define RF_SIM_MAX_INPUT (RF_MAX_WHEEL + 1)

/* The discretised system for one step dt_s. */
typedef struct {
    size_t n, nw;                 /* DOFs, wheels */
    double dt_s;
    double force[RF_MAX_DOF];     /* generalised force vector of the force input */
    double phi[RF_SIM_MAX_STATE * RF_SIM_MAX_STATE];
    double g1[RF_SIM_MAX_STATE * RF_SIM_MAX_INPUT], g2[RF_SIM_MAX_STATE * RF_SIM_MAX_INPUT];
    double minv_cr[RF_MAX_DOF * RF_MAX_WHEEL];   /* M⁻¹Cr */
    double minv[RF_MAX_DOF * RF_MAX_DOF];        /* M⁻¹ */
} rf_sim_plan;

/* Discretise system s for the step dt_s > 0, with the force input along
 * force (n entries; NULL: no force input). RF_EINVAL for bad arguments or a
 * singular mass matrix, RF_ERANGE when the step is so long against the
 * fastest mode that the exponential overflows. */
rf_status rf_sim_plan_make(const rf_system *s, const double *force, double dt_s,
                           rf_sim_plan *p);

/* Simulate ns samples. u[w] (nw rows of ns samples; u or a row may be NULL:
 * that road is still), fsig (ns samples of the force; NULL: none); x0, v0
 * the displacements and velocities at sample 0 (n each; NULL: 0, the static
 * equilibrium at rest). Output j at sample k goes to y[j * ns + k].
 * RF_EINVAL for bad arguments or an acceleration output with velocity or
 * road terms (none of the models' outputs has them). Allocates nothing. */
rf_status rf_sim_run(const rf_sim_plan *p, const rf_system *s, const double *const *u,
                     const double *fsig, const double *x0, const double *v0, size_t ns,
                     const rf_output *outs, size_t nout, double *y);

/* The sample that drives the state: u[k] − Δ²u[k]/12 (u[k] at the ends;
 * u NULL: 0). A piecewise-linear interpolant passes a harmonic at ω with
 * gain sinc²(ω dt/2) ≈ 1 − (ω dt)²/12; this prefilter raises it by
 * (ω dt)²/12, so the driven state is right to O(dt⁴) instead of O(dt²)
 * (which accelerations and tire forces, small differences of large terms,
 * amplify many times). The rig (rig.h) drives its records the same way. */
double rf_sim_drive_sample(const double *u, size_t k, size_t ns);
/* Input rate at sample k by central differences (one-sided at the ends;
 * u NULL or ns < 2: 0), the rate the outputs use. */
double rf_sim_rate(const double *u, size_t k, size_t ns, double dt);

#ifdef __cplusplus
}
#endif

#endif
