/* Tests for the rig driven by a record (rf_rig_drive, src/rig/rig.c):
 * against the exact linear simulator (rf_sim_run) with road, actuator force,
 * tire damping and a start offset; against the sine rig's steady state
 * (rf_rig_point) with friction and an asymmetric damper; energy
 * conservation of the undamped car; the static actuator deflection; the
 * dead band where body friction stops a released body; refusals. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/rig.h"
#include "ridefrf/simulate.h"
#include "ridefrf/system.h"

#define PI 3.14159265358979323846

static double rms(const double *y, size_t n)
{
    double s = 0;
    size_t k;
    for (k = 0; k < n; k++) s += y[k] * y[k];
    return sqrt(s / (double)n);
}

/* A multisine road and an independent multisine force, both from 0. */
static void inputs(double *zr, double *fa, size_t ns, double dt)
{
    static const double fz[] = {0.7, 1.9, 4.3, 9.1, 13.7}, ff[] = {1.1, 3.3, 7.9, 11.3};
    size_t k, i;
    for (k = 0; k < ns; k++) {
        double t = (double)k * dt, z = 0, f = 0, ramp = fmin(1.0, t / 0.5);
        for (i = 0; i < 5; i++) z += 0.002 * sin(2 * PI * fz[i] * t + (double)i);
        for (i = 0; i < 4; i++) f += 40.0 * sin(2 * PI * ff[i] * t + 0.5 * (double)i);
        zr[k] = ramp * z;
        fa[k] = ramp * f;
    }
}

/* No effect: the rig equals the linear simulator, every output. */
/* A progress callback's calls: how many, and whether done ran 1, 2, ... of total. */
typedef struct {
    size_t calls, total;
    int in_order;
} progress_log;

static void log_progress(void *ctx, size_t done, size_t total)
{
    progress_log *l = ctx;
    l->in_order &= done == l->calls + 1 && total == l->total;
    l->calls++;
}

static void vs_linear(void)
{
    rf_model m = quarter_car(300, 40, 18000, 1200, 180000, 300);
    rf_rig_effects e = rf_rig_effects_none();
    rf_rig_options o = rf_rig_options_default();
    rf_system s;
    rf_sim_plan p;
    rf_input in;
    rf_output outs[RF_RIG_NOUT];
    double f[RF_MAX_DOF], x0[2] = {0.01, -0.002}, v0[2] = {0.05, 0.1}, worst = 0;
    size_t ns = 4000, q, k;
    double dt = 1.0 / 500, *zr = malloc(ns * sizeof *zr), *fa = malloc(ns * sizeof *fa);
    double *yr = malloc(RF_RIG_NOUT * ns * sizeof *yr), *yl = malloc(RF_RIG_NOUT * ns * sizeof *yl);
    const double *u[1];
    rf_rig_record r;
    rf_rig_info info;
    inputs(zr, fa, ns, dt);
    u[0] = zr;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    for (q = 0; q < RF_RIG_NOUT; q++) rf_system_output(&s, q, &outs[q]);
    CHECK(rf_system_input(&s, "actuator", 0, &in) == RF_OK);
    rf_input_force_vector(&s, &in, f);
    CHECK(rf_sim_plan_make(&s, f, dt, &p) == RF_OK);
    CHECK(rf_sim_run(&p, &s, u, fa, x0, v0, ns, outs, RF_RIG_NOUT, yl) == RF_OK);
    memset(&r, 0, sizeof r);
    r.ns = ns;
    r.dt_s = dt;
    r.zr = zr;
    r.act = fa;
    r.zs0 = x0[0];
    r.zu0 = x0[1];
    r.vs0 = v0[0];
    r.vu0 = v0[1];
    o.steps_per_mode = 2000;   /* RK4 error ~ h^4: far below 1e-9 */
    CHECK(rf_rig_drive(&m, &e, &o, &r, yr, &info) == RF_OK);
    CHECK(info.steps_per_cycle > 1);
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double sc = rms(&yl[q * ns], ns), d = 0;
        for (k = 0; k < ns; k++) d = fmax(d, fabs(yr[q * ns + k] - yl[q * ns + k]));
        worst = fmax(worst, d / sc);
    }
    CHECK(worst < 1e-9);
    if (!(worst < 1e-9)) fprintf(stderr, "rig vs linear: %g\n", worst);
    /* default step: the RK4 error at 60 steps per fastest period */
    CHECK(rf_rig_drive(&m, &e, NULL, &r, yr, NULL) == RF_OK);
    worst = 0;
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double sc = rms(&yl[q * ns], ns), d = 0;
        for (k = 0; k < ns; k++) d = fmax(d, fabs(yr[q * ns + k] - yl[q * ns + k]));
        worst = fmax(worst, d / sc);
    }
    CHECK(worst < 1e-5);
    {   /* progress: once per sample, in order, and the outputs unchanged */
        progress_log l = {0, ns, 1};
        o = rf_rig_options_default();
        o.progress = log_progress;
        o.progress_ctx = &l;
        CHECK(rf_rig_drive(&m, &e, &o, &r, yl, NULL) == RF_OK);
        CHECK(l.calls == ns && l.in_order);
        CHECK(memcmp(yl, yr, RF_RIG_NOUT * ns * sizeof *yr) == 0);
    }
    free(zr);
    free(fa);
    free(yr);
    free(yl);
}

/* First harmonic (a + jb for a sin + b cos) of y over whole cycles [k0, k0 + n). */
static void harmonic(const double *y, size_t k0, size_t n, double w, double dt, double *amp,
                     double *ph_deg)
{
    double a = 0, b = 0;
    size_t k;
    for (k = k0; k < k0 + n; k++) {
        double t = (double)k * dt;
        a += y[k] * sin(w * t);
        b += y[k] * cos(w * t);
    }
    a *= 2.0 / (double)n;
    b *= 2.0 / (double)n;
    *amp = hypot(a, b);
    *ph_deg = atan2(b, a) * 180.0 / PI;
}

/* A sine fed as a record settles to the sine rig's steady state. */
static void vs_point(const rf_rig_effects *e, double f_hz, double amp, double tol)
{
    rf_model m = quarter_car(300, 40, 18000, 1200, 180000, 0);
    size_t per = 400, cycles = 40, ns = per * cycles + 1, k;
    double dt = 1.0 / (f_hz * (double)per), w = 2 * PI * f_hz;
    double *zr = malloc(ns * sizeof *zr), *y = malloc(RF_RIG_NOUT * ns * sizeof *y);
    rf_rig_harmonics h[RF_RIG_NOUT];
    rf_rig_record r;
    int q;
    for (k = 0; k < ns; k++) zr[k] = amp * sin(w * (double)k * dt);
    memset(&r, 0, sizeof r);
    r.ns = ns;
    r.dt_s = dt;
    r.zr = zr;
    CHECK(rf_rig_point(&m, e, NULL, f_hz, amp, h) == RF_OK);
    CHECK(rf_rig_drive(&m, e, NULL, &r, y, NULL) == RF_OK);
    for (q = 0; q < RF_RIG_NOUT; q++) {
        double a, ph, d;
        if (q == RF_RIG_ZS_ACC || q == RF_RIG_ZU_ACC) continue;  /* sampled jumps */
        harmonic(&y[(size_t)q * ns], ns - 1 - 10 * per, 10 * per, w, dt, &a, &ph);
        CHECK_CLOSE(a, h[q].amp, 0, tol);
        d = fmod(ph - h[q].phase_deg + 540.0, 360.0) - 180.0;
        CHECK(fabs(d) < tol * 180 / PI);
    }
    free(zr);
    free(y);
}

/* Undamped car released from an offset: energy is conserved. */
static void energy(void)
{
    double ms = 300, mu = 40, ks = 18000, kt = 180000;
    rf_model m = quarter_car(ms, mu, ks, 0, kt, 0);
    rf_rig_effects e = rf_rig_effects_none();
    size_t ns = 5000, k;
    double dt = 1e-3, *y = malloc(RF_RIG_NOUT * ns * sizeof *y), e0 = 0, worst = 0;
    double vs = 0, vu = 0;
    rf_rig_record r;
    memset(&r, 0, sizeof r);
    r.ns = ns;
    r.dt_s = dt;
    r.zs0 = 0.05;
    r.zu0 = 0.004;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_OK);
    /* velocities by integrating the accelerations (trapezoid, independent of
     * the rig's own velocity states) */
    for (k = 0; k < ns; k++) {
        double zs = y[RF_RIG_ZS * ns + k], zu = y[RF_RIG_ZU * ns + k], en;
        if (k) {
            vs += 0.5 * dt * (y[RF_RIG_ZS_ACC * ns + k] + y[RF_RIG_ZS_ACC * ns + k - 1]);
            vu += 0.5 * dt * (y[RF_RIG_ZU_ACC * ns + k] + y[RF_RIG_ZU_ACC * ns + k - 1]);
        }
        en = 0.5 * ms * vs * vs + 0.5 * mu * vu * vu + 0.5 * ks * (zs - zu) * (zs - zu) +
             0.5 * kt * zu * zu;
        if (k == 0) e0 = en;
        worst = fmax(worst, fabs(en - e0) / e0);
    }
    CHECK(worst < 1e-4);   /* the trapezoid's error, not the rig's */
    free(y);
}

/* A constant actuator force from rest: the body rises by F/ks, the wheel
 * stays (the force is internal); a released body with body friction stops
 * dead inside its dead band |zs| <= F (ks + kt)/(ks kt), off its rest. */
static void statics(void)
{
    rf_model m = quarter_car(300, 40, 18000, 3000, 180000, 0);
    rf_rig_effects e = rf_rig_effects_none();
    size_t ns = 8000, k;
    double dt = 1e-3, *y = malloc(RF_RIG_NOUT * ns * sizeof *y), *fa = malloc(ns * sizeof *fa);
    double F = 150, band;
    rf_rig_record r;
    rf_rig_info info;
    for (k = 0; k < ns; k++) fa[k] = 90.0;
    memset(&r, 0, sizeof r);
    r.ns = ns;
    r.dt_s = dt;
    r.act = fa;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_OK);
    CHECK_CLOSE(y[RF_RIG_TRAVEL * ns + ns - 1], 90.0 / 18000, 1e-9, 1e-6);
    CHECK_CLOSE(y[RF_RIG_ZU * ns + ns - 1], 0, 1e-9, 0);
    CHECK_CLOSE(y[RF_RIG_TIRE_FORCE * ns + ns - 1], 0, 1e-5, 0);

    e.friction_body_n = F;
    r.act = NULL;
    r.zs0 = 0.03;
    r.zu0 = 0.03 * 18000 / (18000 + 180000);   /* wheel at rest under the offset */
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, &info) == RF_OK);
    band = F * (18000 + 180000) / (18000.0 * 180000.0);
    CHECK(info.events > 0);
    CHECK(fabs(y[RF_RIG_ZS * ns + ns - 1]) <= band * (1 + 1e-9));
    CHECK(fabs(y[RF_RIG_ZS * ns + ns - 1]) > 1e-4);   /* off its rest position */
    /* stopped dead: the body does not move over the last second */
    CHECK(fabs(y[RF_RIG_ZS * ns + ns - 1] - y[RF_RIG_ZS * ns + ns - 1001]) < 1e-12);
    for (k = 1; k < ns; k++)   /* and never overshoots the release offset */
        if (!(fabs(y[RF_RIG_ZS * ns + k]) <= 0.03 + 1e-12)) break;
    CHECK(k == ns);
    free(y);
    free(fa);
}

static void refusals(void)
{
    rf_model m = quarter_car(300, 40, 18000, 1200, 180000, 0), h;
    rf_rig_effects e = rf_rig_effects_none();
    double zr[4] = {0, 0, NAN, 0}, y[4 * RF_RIG_NOUT];
    rf_rig_record r;
    memset(&r, 0, sizeof r);
    r.ns = 4;
    r.dt_s = 0.01;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_OK);
    CHECK(rf_rig_drive(&m, &e, NULL, NULL, y, NULL) == RF_EINVAL);
    CHECK(rf_rig_drive(&m, &e, NULL, &r, NULL, NULL) == RF_EINVAL);
    r.zr = zr;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    r.zr = NULL;
    r.ns = 1;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    r.ns = 4;
    r.dt_s = 0;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    r.dt_s = 1e9;   /* 1e9 s per sample: over the step limit */
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    r.dt_s = 0.01;
    r.vs0 = INFINITY;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    r.vs0 = 0;
    e.friction_susp_n = -1;
    CHECK(rf_rig_drive(&m, &e, NULL, &r, y, NULL) == RF_EINVAL);
    e = rf_rig_effects_none();
    memset(&h, 0, sizeof h);
    h.kind = RF_HALF;
    CHECK(rf_rig_drive(&h, &e, NULL, &r, y, NULL) == RF_EINVAL);
}

int main(void)
{
    rf_rig_effects e = rf_rig_effects_none();
    vs_linear();
    e.friction_susp_n = 120;
    vs_point(&e, 1.5, 0.01, 2e-4);
    e = rf_rig_effects_none();
    e.friction_body_n = 80;
    vs_point(&e, 3.0, 0.006, 2e-4);
    e = rf_rig_effects_none();
    e.c_comp = 600;
    e.c_reb = 2400;
    vs_point(&e, 2.0, 0.01, 2e-4);
    energy();
    statics();
    refusals();
    return check_summary();
}
