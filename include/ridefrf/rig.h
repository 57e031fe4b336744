/* ridefrf — the virtual quarter-car test rig: a time-domain simulator with
 * the unmodelled effects of doc/interface.md §13, used to make measurements whose
 * cause is known and, inside `diagnose`, as the exact model of a candidate.
 *
 * Body on a vertical guide, wheel, spring, damper, tire on a road actuator
 * zr = A sin(2π f t) (rf_rig_point) or a recorded zr(t), with an actuator
 * force Fa between body and wheel (rf_rig_drive). States are measured from static equilibrium, so gravity
 * only enters through the static tire load (lift-off).
 *
 * Equations (x = zr − zu tire deflection, d = zs − zu suspension travel,
 * compression is d' < 0):
 *     ms zs'' = −ks d − Fd − Ffs − Ffb + Fa
 *     mu zu'' =  ks d + Fd + Ffs + Ft − Fa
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
    /* Records (rf_rig_drive, rf_rig_car_drive): when not NULL, called after
     * every sample with the samples done and their total, for a progress
     * display (NULL by default; the stepped-sine points do not call it). */
    void (*progress)(void *ctx, size_t done, size_t total);
    void *progress_ctx;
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

/* A record that drives the rig: ns samples at dt_s of the road zr (m; NULL:
 * still) and of the actuator force act (N, between the body and the wheel,
 * positive pushing them apart as the actuator input of doc/interface.md
 * §3.2; NULL: none), and the state at sample 0 (displacements zs0, zu0 and
 * velocities vs0, vu0 from static equilibrium; all 0: at rest). */
typedef struct {
    size_t ns;
    double dt_s;
    const double *zr, *act;
    double zs0, zu0, vs0, vu0;
} rf_rig_record;

/* Largest number of integration steps rf_rig_drive takes on one record (a
 * stated limit: 2·10^9 steps are about 10 min). */
#define RF_RIG_DRIVE_MAX_STEPS 2e9

/* Simulate the rig driven by record rec, the inputs linear between the
 * samples as prefiltered by rf_sim_drive_sample (simulate.h), so that with
 * no effect the result is the linear simulator's (rf_sim_run) to the RK4
 * error. The step is dt_s / n with n >= 1 the fewest whole steps per sample
 * for opt->steps_per_mode steps per period of the fastest linearised mode
 * (of the other options only progress is used; opt NULL: defaults); events inside a step
 * are located as on the sine road. Friction elements start stuck when their
 * relative velocity is 0 and they can hold. Outputs at each sample, output
 * q of sample k in y[q * ns + k] (RF_RIG_* order): states, and the
 * accelerations and tire force from the recorded samples with their central
 * differences as rates (as rf_sim_run). info (may be NULL): h_s,
 * f_max_hz, steps_per_cycle = steps per sample, events. RF_EINVAL for the
 * cases of rf_rig_point, ns < 2, dt_s not finite > 0, a sample or start
 * value not finite, or more than RF_RIG_DRIVE_MAX_STEPS steps. Allocates
 * nothing. */
rf_status rf_rig_drive(const rf_model *m, const rf_rig_effects *e, const rf_rig_options *opt,
                       const rf_rig_record *rec, double *y, rf_rig_info *info);

#ifdef __cplusplus
}
#endif

#endif
