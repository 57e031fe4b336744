/* ridefrf — the virtual quarter-car test rig: a time-domain simulator with
 * the unmodelled effects of doc/interface.md §13, used to make measurements whose
 * cause is known and, inside `diagnose`, as the exact model of a candidate.
 *
 * Body on a vertical guide, wheel, spring, damper, tire on a road actuator
 * zr = A sin(2π f t). States are measured from static equilibrium, so gravity
 * only enters through the static tire load (lift-off).
 *
 * Equations (x = zr − zu tire deflection, d = zs − zu suspension travel,
 * compression is d' < 0):
 *     ms zs'' = −ks d − Fd − Ffs − Ffb
 *     mu zu'' =  ks d + Fd + Ffs + Ft
 *     Ft = kt x + k3 x³ + ct x'             (dynamic tire force)
 *     Ft = max(0, L + kt x + k3 x³ + ct x') − L   with lift-off, L = static load
 *     Fd = F(d')                           (cs d', c_comp/c_reb d', or table)
 *        = kb (zs − p),  F(p' − zu') = kb (zs − p)   with a top mount kb:
 *          the damper runs between a massless node p and the wheel
 * Coulomb friction is exact stick–slip: Ffb = Fb·sign(zs') on the body
 * (against the rig frame), Ffs = Fs·sign(d') across the suspension; while
 * the relative velocity is zero the element holds any force up to its
 * limit (the body is locked to the frame, or body and wheel move together).
 * Velocity reversals and releases are located inside the step. */
#ifndef RIDEFRF_RIG_H
#define RIDEFRF_RIG_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Excitation frequencies the rig simulates (a stated limit; outside it
 * rf_rig_point returns RF_EINVAL before any work): a cycle below 0.01 Hz
 * takes millions of steps, and above 1 kHz the max_time_s budget means
 * 1e7 steps and more per point (1e7 Hz would run for hours). */
#define RF_RIG_F_MIN_HZ 0.01
#define RF_RIG_F_MAX_HZ 1000.0

/* Damper force–velocity table: v [m/s] ascending, F [N], piecewise linear,
 * linear extrapolation beyond the ends; compression (travel rate < 0) has
 * negative v and F. v must be strictly increasing and F non-decreasing
 * (strictly increasing with a top mount, whose node equation inverts F).
 * The rig uses F(v) − F(0): a force at zero velocity (gas charge) is static
 * and belongs to the static equilibrium. */
#define RF_RIG_TABLE_MAX 256
typedef struct {
    size_t n;
    double v[RF_RIG_TABLE_MAX], f[RF_RIG_TABLE_MAX];
} rf_damper_table;

/* Parse a table from text: two numbers per line (v m/s, F N), '#' starts a
 * comment, blank lines ignored, at least 2 rows, v strictly increasing and F
 * non-decreasing. On failure returns RF_EPARSE (RF_EINVAL for NULL) with
 * "SOURCE:LINE: what is wrong" in err (source NULL -> "table"). */
rf_status rf_rig_table_parse(const char *text, size_t len, const char *source,
                             rf_damper_table *t, char *err, size_t errlen);
/* Read (at most 1 MiB) and parse a file; RF_EIO "PATH: cannot open: ...". */
rf_status rf_rig_table_load(const char *path, rf_damper_table *t, char *err,
                            size_t errlen);

/* Effects added to a quarter-car model; rf_rig_effects_none() gives none.
 * Tire damping and wrong linear parameters are changes of the model itself
 * (its ct, ms, ...), not fields here. */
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
    double amp, phase_deg;   /* fundamental, phase relative to the road's sin:
                                response ≈ amp·sin(2πft + phase), (−180, 180] */
    double mean;             /* mean minus the static value */
    double h2_amp, h3_amp;   /* 2nd and 3rd harmonic amplitudes */
} rf_rig_harmonics;

/* Integrator and steady-state settings (rf_rig_options_default(); see rig.c
 * for how the defaults were verified). The step is
 *     h = min(T / steps_per_cycle_min, 1 / (steps_per_mode · f_max))
 * rounded down to a whole number of steps per cycle T, where f_max is the
 * highest |λ|/2π of the linearised rig (tire tangent stiffness at the
 * expected deflection, top-mount node pole kb/c, both damper slopes). */
typedef struct {
    double steps_per_cycle_min;   /* >= 8 */
    double settle_cycles;         /* cycles run before the first measured block */
    double measure_cycles;        /* whole cycles per measured block, >= 1 */
    double steps_per_mode;        /* steps per period of f_max, >= 8 */
    double steady_tol;            /* steady when the estimated remaining change
                                     of every harmonic, relative to the output's
                                     fundamental, is below this, > 0 */
    double max_time_s;            /* give up (RF_ENOCONV) after this much
                                     simulated time (or settle + 2 blocks) */
} rf_rig_options;

rf_rig_options rf_rig_options_default(void);

/* What one rf_rig_point_ex run did. */
typedef struct {
    double h_s;               /* integration step */
    double f_max_hz;          /* highest linearised rig frequency used for h */
    size_t steps_per_cycle;
    size_t cycles;            /* simulated cycles in total */
    size_t events;            /* located stick/slip transitions, all cycles */
    double change;            /* last block-to-block change estimate */
} rf_rig_info;

/* Receives every sample of the measured block: time from the block start
 * (s), road displacement (m) and the outputs in RF_RIG_* order. */
typedef void (*rf_rig_sample_fn)(void *ctx, double t_s, double zr_m,
                                 const double y[RF_RIG_NOUT]);

/* Simulate road amplitude road_amp_m at f_hz to steady state and return the
 * harmonics of every output. Starts from the steady state of a linearised
 * rig (describing functions for the nonlinear parts), runs settle_cycles,
 * then blocks of measure_cycles until two consecutive blocks agree; the
 * last block is reported. opt NULL means defaults. Returns RF_EINVAL for a
 * non-quarter or invalid model, bad effects (negative friction, kb <= 0,
 * a top mount on a damper that is not strictly increasing, ...), bad options
 * or f_hz, road_amp_m not finite and > 0; RF_ENOCONV if the response does not
 * settle within max_time_s (out then holds the last block, still usable as
 * an estimate of a response that is not periodic). Allocates nothing. */
rf_status rf_rig_point(const rf_model *m, const rf_rig_effects *e,
                       const rf_rig_options *opt, double f_hz, double road_amp_m,
                       rf_rig_harmonics out[RF_RIG_NOUT]);

/* The same, also filling *info (may be NULL) and, when fn is not NULL,
 * replaying the reported block sample by sample to fn (the samples are the
 * ones the harmonics were computed from). */
rf_status rf_rig_point_ex(const rf_model *m, const rf_rig_effects *e,
                          const rf_rig_options *opt, double f_hz, double road_amp_m,
                          rf_rig_harmonics out[RF_RIG_NOUT], rf_rig_info *info,
                          rf_rig_sample_fn fn, void *ctx);

#ifdef __cplusplus
}
#endif

#endif
