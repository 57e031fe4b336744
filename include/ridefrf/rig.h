/* ridefrf — the virtual quarter-car test rig: a time-domain simulator with
 * the unmodelled effects of contract §2.5, used to make measurements whose
 * cause is known and, inside `diagnose`, as the exact model of a candidate.
 *
 * Body on a vertical guide, wheel, spring, damper, tire on a road actuator
 * zr = A sin(2π f t). States are measured from static equilibrium, so gravity
 * only enters through the static tire load (lift-off). */
#ifndef RIDEFRF_RIG_H
#define RIDEFRF_RIG_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/status.h"

/* Damper force–velocity table: v [m/s] ascending, F [N], piecewise linear,
 * linear extrapolation beyond the ends; compression (travel rate < 0) has
 * negative v and F. */
#define RF_RIG_TABLE_MAX 256
typedef struct {
    size_t n;
    double v[RF_RIG_TABLE_MAX], f[RF_RIG_TABLE_MAX];
} rf_damper_table;

/* Effects added to a quarter-car model; rf_rig_effects_none() gives none. */
typedef struct {
    double friction_body_n;  /* Coulomb friction body–rig frame, N (0: none) */
    double friction_susp_n;  /* Coulomb friction across the suspension, N */
    double c_comp, c_reb;    /* damper coefficients, N s/m (NaN: model cs) */
    double kb;               /* damper top-mount stiffness, N/m (inf: rigid) */
    double static_load_n;    /* tire lift-off: force max(0, load + kt x + ct x');
                                NaN: bonded tire that can pull */
    double k3;               /* progressive tire: kt x + k3 x^3, N/m^3 */
    const rf_damper_table *damper; /* replaces cs, c_comp, c_reb when set */
} rf_rig_effects;

rf_rig_effects rf_rig_effects_none(void);

/* Quarter-car outputs, in rf_system_output order. */
enum { RF_RIG_ZS, RF_RIG_ZU, RF_RIG_ZS_ACC, RF_RIG_ZU_ACC, RF_RIG_TRAVEL,
       RF_RIG_TIRE_FORCE, RF_RIG_NOUT };

/* Steady-state harmonics of one output, from a DFT over whole cycles. */
typedef struct {
    double amp, phase_deg;   /* fundamental, phase relative to the road's sin */
    double mean;             /* mean minus the static value */
    double h2_amp, h3_amp;   /* 2nd and 3rd harmonic amplitudes */
} rf_rig_harmonics;

typedef struct {
    double steps_per_cycle_min;   /* integrator resolution, see rig.c */
    double settle_cycles, measure_cycles;
} rf_rig_options;

rf_rig_options rf_rig_options_default(void);

/* Simulate road amplitude road_amp_m at f_hz to steady state and return the
 * harmonics of every output. Returns RF_EINVAL for a non-quarter model or bad
 * arguments, RF_ENOCONV if the response does not settle. */
rf_status rf_rig_point(const rf_model *m, const rf_rig_effects *e,
                       const rf_rig_options *opt, double f_hz, double road_amp_m,
                       rf_rig_harmonics out[RF_RIG_NOUT]);

#endif
