/* ridefrf — the virtual four-poster rig for half and full cars: a
 * time-domain simulator of the linear model (M, C, K, Kr, Cr of system.h,
 * anti-roll bars and tire damping included) with unmodelled effects placed
 * at single corners, driven by wheel pads zr_w = sign_w·A·sin(2π f t).
 *
 * Each effect is an element along one relative coordinate s = gᵀx + hᵀu of
 * corner w, adding a generalised force −g·F_e to M x'' + C x' + K x =
 * Kr u + Cr u':
 *   friction_susp   s = travel_w, F_e = F·sign(s'), exact stick–slip: while
 *                   s' = 0 the element holds any force up to F (the
 *                   constraint force λ from gᵢᵀM⁻¹(f − Σ gⱼλⱼ) = 0 over the
 *                   stuck elements), releasing in the direction of λ;
 *   friction_body   s = the body point above wheel w (against the rig
 *                   frame), the same law;
 *   damper_asym     s = travel_w, F_e = (c(s') − cs_axle)·s', c = c_comp
 *                   for s' < 0 (compression), c_reb otherwise;
 *   damper_topmount the corner's damper cs_axle in series with a mount kb:
 *                   its cs·s' leaves C, F_e = kb·(s − q), q' = kb(s − q)/cs;
 *   tire_liftoff    s = zr_w − zu_w: the tire force kt s + ct s' becomes
 *                   max(0, L + kt s + ct s') − L (L the static load; F_e is
 *                   the difference, on the wheel);
 *   tire_stiffening F_e = k3·s³ on the wheel.
 * Kinks (a friction element sticking or releasing, the damper's zero
 * velocity, the tire leaving the pad) are located inside the RK4 step by
 * bisection; each mode is smooth. On sine pads (rf_rig_car_point) started
 * from the linear model's steady state, run for settle cycles and then
 * blocks of measure cycles until two blocks agree (rf_rig_options, rig.h);
 * harmonics from a DFT over whole cycles of the grid samples. Driven by
 * recorded pads (rf_rig_car_drive) from a given start state. */
#ifndef RIDEFRF_RIG_CAR_H
#define RIDEFRF_RIG_CAR_H

#include <stddef.h>
#include "ridefrf/rig.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RF_CORNER_FRICTION_SUSP = 0, RF_CORNER_FRICTION_BODY, RF_CORNER_DAMPER_ASYM,
    RF_CORNER_DAMPER_TOPMOUNT, RF_CORNER_TIRE_LIFTOFF, RF_CORNER_TIRE_STIFFENING,
    RF_CORNER_KIND_COUNT
} rf_corner_kind;

/* An effect at one corner: p[0] = F (friction, N), c_comp (damper_asym; p[1]
 * c_reb; NaN keeps the axle's cs), kb (N/m), L (lift-off static load, N; NaN:
 * the system's static load at that wheel), k3 (N/m³). */
typedef struct {
    rf_corner_kind kind;
    size_t wheel;            /* index of the system's wheels */
    double p[2];
} rf_corner_effect;

#define RF_RIG_CAR_MAX_EFFECTS 4

/* The effect name without its corner ("friction_susp", ...), or NULL. */
const char *rf_corner_kind_name(rf_corner_kind k);

/* Steady-state harmonics of every output of model m (rf_system_output
 * order, rf_system_output_count entries in out) with pads sign[w]·A·sin(ωt)
 * (sign[] for the system's wheels; rf_pad_signs in measured.h gives the
 * patterns) and the effects fx[0..nfx). Phases relative to sin(ωt). opt NULL
 * means defaults. RF_EINVAL for a quarter car, an invalid model, bad
 * effects (a wheel the model lacks, F < 0, kb <= 0, L <= 0, two top mounts
 * or two asymmetric dampers on one corner, more than
 * RF_RIG_CAR_MAX_EFFECTS), bad options, f_hz outside RF_RIG_F_MIN_HZ..
 * RF_RIG_F_MAX_HZ or A not finite and > 0; RF_ENOCONV when it does not
 * settle within max_time_s (out holds the last block). */
rf_status rf_rig_car_point(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                           const rf_rig_options *opt, double f_hz, double road_amp_m,
                           const double sign[RF_MAX_WHEEL], rf_rig_harmonics *out);

/* Recorded pads: ns samples at dt_s of the pad under each of the system's
 * wheels (zr[w], m; NULL: that pad is still) and the start state at sample
 * 0: displacements x0 and velocities v0 of every DOF (system.h order, from
 * static equilibrium; NULL: 0). */
typedef struct {
    size_t ns;
    double dt_s;
    const double *zr[RF_MAX_WHEEL];
    const double *x0, *v0;
} rf_rig_car_record;

/* The rig with effects fx[0..nfx) driven by record rec, the pads linear
 * between samples as prefiltered by rf_sim_drive_sample (simulate.h), so
 * that with no effect the result is the linear simulator's (rf_sim_run) to
 * the RK4 error; the same integrator and event location as
 * rf_rig_car_point. The step is dt_s / n, n >= 1 the fewest whole steps per
 * sample for opt->steps_per_mode steps per period of the fastest linearised
 * frequency (of the other options only progress is used; opt NULL: defaults). Friction starts
 * stuck where its relative velocity is 0 and it can hold; a top mount's
 * node starts carrying the damper force cs·s'. Output q of
 * rf_system_output order at sample k in y[q * ns + k] (rf_system_output_count
 * rows): states, and accelerations and tire forces from the recorded
 * samples with their central differences as rates (as rf_sim_run). info
 * (may be NULL): h_s, f_max_hz, steps_per_cycle = steps per sample, events.
 * RF_EINVAL for the cases of rf_rig_car_point, ns < 2, dt_s not finite > 0,
 * a sample or start value not finite, or more than RF_RIG_DRIVE_MAX_STEPS
 * steps. Allocates nothing. */
rf_status rf_rig_car_drive(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                           const rf_rig_options *opt, const rf_rig_car_record *rec, double *y,
                           rf_rig_info *info);

#ifdef __cplusplus
}
#endif

#endif
