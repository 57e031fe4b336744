/* ridefrf — the quarter-car rig's state and integrator, shared by its
 * drivers: rig.c (the equations, RK4 with located events, the linearised
 * rig's step size), rig_point.c (a stepped-sine point to steady state) and
 * rig_series.c (a record). Private to src/rig. */
#ifndef RIDEFRF_RIG_IMPL_H
#define RIDEFRF_RIG_IMPL_H

#include <stddef.h>
#include "ridefrf/describing.h"
#include "ridefrf/rig.h"

enum { DAMP_LIN, DAMP_ASYM, DAMP_TABLE };
#define NS_MAX 5
#define NEL 2   /* friction elements: body, suspension */

/* Quadrature points of the damper's describing function. */
#define RIG_DF_POINTS RF_DESCRIBING_POINTS
/* Steps per cycle above which a point is refused (about 1e-5 Hz). */
#define RIG_MAX_STEPS_PER_CYCLE 100000000.0
/* Safety margin on the expected tire deflection for the tangent stiffness
 * kt + 3 k3 X² used in the step choice. */
#define RIG_DEFLECTION_MARGIN 1.5

typedef struct {
    double ms, mu, ks, kt, ct, k3;
    int damp;
    double cs, c_comp, c_reb;
    const rf_damper_table *tab;
    double tab_f0;
    int mount;
    double kb;
    int liftoff;
    double load;
    double fr[NEL];   /* friction limits, N (0: element absent) */
    double amp, w;
    int rec;          /* driven by a record: the road and actuator force are
                         linear over the current sample interval */
    double seg_z, seg_v, seg_f, seg_fv;   /* their values at its start and slopes */
    size_t ns;
    int has_events;   /* friction or kinks present */
} rig;

/* The inputs at one instant: road displacement and rate, actuator force
 * (positive pushing body and wheel apart). */
typedef struct {
    double z, v, f;
} rig_in;

typedef struct {
    int stick[NEL];
    double dir[NEL];  /* slip direction ±1 while not stuck */
} rig_mode;

/* DFT integrals of one output over a block: ∫y dt, then ∫y·sin kφ dt,
 * ∫y·cos kφ dt for k = 1, 2, 3 (φ = ωt from the block start). */
#define NSUM 7
typedef double block_sums[RF_RIG_NOUT][NSUM];

typedef struct {
    rig r;
    rig_mode md;
    double y[NS_MAX], k1[NS_MAX], lam[NEL], ft;  /* k1, lam, ft: f at y */
    size_t n;        /* steps per cycle */
    double h, cd, sd;  /* step; rotation by ω h / 2 */
    size_t events;
} sim;

/* The rig of model m with effects e (no input set); the options checked. */
rf_status rf_rig_setup(const rf_model *m, const rf_rig_effects *e, rig *r);
int rf_rig_options_ok(const rf_rig_options *o);
/* The damper force at velocity v, and its describing function at velocity
 * amplitude V: c_eq = (1/(πV)) ∫ F(V sin θ) sin θ dθ over one period. */
double rf_rig_damper_force(const rig *r, double v);
double rf_rig_damper_ceq(const rig *r, double V);
/* Derivatives dy of state y (zs, zs', zu, zu', p) in mode md at inputs in;
 * lam: force held (stuck) or transmitted (slipping) by each friction element,
 * positive when it pushes the body down; *ft: dynamic tire force. */
void rf_rig_eval(const rig *r, const rig_mode *md, const rig_in *in, const double *y,
                 double *dy, double *lam, double *ft);
/* The outputs (RF_RIG_* order) at a state y with derivative dy. */
void rf_rig_outputs(const double *y, const double *dy, double ft, double *o);
/* DFT weights 1, sin φ, cos φ, sin 2φ, cos 2φ, sin 3φ, cos 3φ from sin φ, cos φ. */
void rf_rig_weights(double sn, double cs, double *w);
/* Inputs at time tau: from the cycle start on a sine road, from the
 * sample interval's start when driven by a record. */
void rf_rig_road_at(const rig *r, double tau, rig_in *in);
/* The modes at the start state: an element at zero relative velocity
 * sticks unless its holding force exceeds its limit. */
void rf_rig_init_modes(sim *s, const rig_in *in);
/* Release stuck elements whose holding force exceeds their limit (largest
 * excess first), then refresh f at the state. */
void rf_rig_resolve(sim *s, const rig_in *in);
/* Advance one grid step from time tau0 (inputs at start, mid and end and,
 * on a sine road, the DFT weights there given), adding to sums (NULL: none). */
void rf_rig_step(sim *s, double tau0, const rig_in *i0, const rig_in *im, const rig_in *ie,
                 const double *w0, const double *wm, const double *we, block_sums sums);
/* Eigenvalues of the free linearised rig with damper slope c and tire
 * stiffness kt: largest |λ| and smallest decay rate −Re λ. */
rf_status rf_rig_lin_eig(const rig *r, double c, double kt, double *lmax, double *sigma);
/* The step of the linearised rig's fastest mode: f_max from both damper
 * slopes (and c_mount, the node's slope with a top mount) at tire tangent
 * stiffness kt_tan. */
rf_status rf_rig_fmax(const rig *r, double c_mount, double kt_tan, double *fmax_hz);

#endif
