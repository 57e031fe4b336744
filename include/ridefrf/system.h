/* ridefrf — the linear system of a vehicle model (doc/models.md):
 *
 *     M x'' + C x' + K x = Kr u + Cr u' + F
 *
 * x: DOF displacements (n <= RF_MAX_DOF), u: road displacement under each
 * wheel (nw <= RF_MAX_WHEEL), F: generalised force on the DOFs.
 * Outputs (doc/interface.md §3) are linear in x and u:
 *
 *     y = (jω)^deriv · [ (ck + jω·cc)·x + (dk + jω·dc)·u ]
 */
#ifndef RIDEFRF_SYSTEM_H
#define RIDEFRF_SYSTEM_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_MAX_DOF 8      /* full car (7) plus a seat */
#define RF_MAX_WHEEL 4
#define RF_NAME_MAX 24
/* Most outputs a system offers: each DOF and its acceleration, travel and
 * tire force per wheel, seat_travel. */
#define RF_MAX_OUTPUT (2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL + 1)

typedef struct {
    size_t n, nw;
    double m[RF_MAX_DOF * RF_MAX_DOF];   /* row-major n-by-n */
    double c[RF_MAX_DOF * RF_MAX_DOF];
    double k[RF_MAX_DOF * RF_MAX_DOF];
    double kr[RF_MAX_DOF * RF_MAX_WHEEL]; /* row-major n-by-nw */
    double cr[RF_MAX_DOF * RF_MAX_WHEEL];
    char dof[RF_MAX_DOF][RF_NAME_MAX];     /* "zs", "z", "pitch", ... */
    char wheel[RF_MAX_WHEEL][RF_NAME_MAX]; /* "road" (quarter), "f", "fl", ... */
    double wheel_x[RF_MAX_WHEEL];          /* longitudinal offset, front +a, m */
    double wheel_y[RF_MAX_WHEEL];          /* lateral offset, left +t/2, m */
    double static_load[RF_MAX_WHEEL];      /* static tire load, N (g = RF_G) */
    double wheelbase;                      /* a + b (0 for quarter car), m */
    /* DOF order: the body (z, pitch, roll as the kind has them; zs for the
     * quarter car), the wheels, then the seat when nseat = 1 */
    size_t nbody;                          /* body DOFs: 1, 2 or 3 */
    size_t nseat;                          /* 0 or 1 */
    double seat_x, seat_y;                 /* seat position on the body, m */
} rf_system;

#define RF_G 9.80665   /* standard gravity, m/s^2 (doc/interface.md §7) */

typedef struct {
    char name[RF_NAME_MAX];
    double ck[RF_MAX_DOF], cc[RF_MAX_DOF];
    double dk[RF_MAX_WHEEL], dc[RF_MAX_WHEEL];
    int deriv;  /* 0 displacement-like, 2 acceleration */
} rf_output;

/* An excitation: road inputs u_w = exp(-jω·delay_w) on the wheels with
 * active[w] (force_dof = RF_INPUT_ROAD), a unit force on one DOF
 * (force_dof >= 0, "force:X"), or a unit force with the generalised force
 * vector force[] (force_dof = RF_INPUT_FORCES: an actuator between the body
 * point above wheel w and that wheel, force[] = its travel row g_w, so that
 * the force does work on the travel; doc/interface.md, inputs). */
#define RF_INPUT_ROAD (-1)
#define RF_INPUT_FORCES (-2)
typedef struct {
    char name[RF_NAME_MAX];
    int force_dof;
    unsigned char active[RF_MAX_WHEEL];
    double delay_s[RF_MAX_WHEEL];
    double force[RF_MAX_DOF];   /* RF_INPUT_FORCES only */
} rf_input;

/* 1 when the input is a force (road held still), 0 for road inputs. */
int rf_input_is_force(const rf_input *in);
/* The input's generalised force vector (n entries; zero for road inputs). */
void rf_input_force_vector(const rf_system *s, const rf_input *in, double *f);

/* Assemble M, C, K, Kr, Cr from a validated model. A seat (doc/interface.md, comfort where people sit)
 * is a mass seat_m on a cushion (seat_k, seat_c) between it and the body
 * point z + seat_x·pitch + seat_y·roll below it; its weight is carried to
 * the static tire loads by the lever rule (front share (b + seat_x)/(a+b),
 * left share 1/2 + seat_y/t on each axle; quarter car: all of it). */
rf_status rf_system_assemble(const rf_model *m, rf_system *s);

/* Body DOFs: s->nbody, or for a system built by hand with nbody left 0,
 * n − nw − nseat. */
size_t rf_system_body_dofs(const rf_system *s);

/* Number of outputs the model offers and the i-th of them (doc/interface.md §3 order:
 * DOFs, then _acc of each, then travel..., then tire_force..., then
 * seat_travel (seat minus the body point below it) with a seat). */
size_t rf_system_output_count(const rf_system *s);
rf_status rf_system_output(const rf_system *s, size_t i, rf_output *out);

/* Look an output up by name; RF_EINVAL if the model has no such output. */
rf_status rf_system_output_find(const rf_system *s, const char *name,
                                rf_output *out);

/* The vertical displacement (deriv 0) or acceleration (deriv 2) of the body
 * point at x_m (forward) and y_m (left) from the CG: z + x·pitch + y·roll
 * over the DOFs the model has (quarter car: zs). Named "point" or
 * "point_acc". RF_EINVAL for NULL pointers or a bad deriv. */
rf_status rf_system_point_output(const rf_system *s, double x_m, double y_m, int deriv,
                                 rf_output *out);

/* Build an input from its name (doc/interface.md §3): a wheel name, "road"
 * (rear axle delayed by wheelbase/speed_mps; speed ignored for the quarter
 * car), "force:X", or an actuator: "actuator" (quarter car), "actuator_W"
 * for a wheel W of a half or full car. RF_EINVAL for an unknown name or a
 * missing/invalid speed. */
rf_status rf_system_input(const rf_system *s, const char *name,
                          double speed_mps, rf_input *in);

#ifdef __cplusplus
}
#endif

#endif
