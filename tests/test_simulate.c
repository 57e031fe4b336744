/* Tests for the linear time-domain simulator (src/engine/simulate.c):
 * steady state against the frequency-domain engine (road and actuator
 * inputs, every output), free vibration of an undamped car against its
 * mode, the static gain of a road step. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/frf.h"
#include "ridefrf/simulate.h"
#include "ridefrf/system.h"

#define PI 3.14159265358979323846

/* Least-squares a sin wt + b cos wt + c over samples [k0, ns): a + jb. */
static double complex phasor(const double *y, size_t k0, size_t ns, double w, double dt)
{
    double ss = 0, cc = 0, sc = 0, sy = 0, cy = 0, s1 = 0, c1 = 0, y1 = 0, m = 0;
    size_t k;
    for (k = k0; k < ns; k++) {
        double t = (double)k * dt, sn = sin(w * t), cs = cos(w * t);
        ss += sn * sn; cc += cs * cs; sc += sn * cs; sy += sn * y[k]; cy += cs * y[k];
        s1 += sn; c1 += cs; y1 += y[k]; m += 1;
    }
    /* solve the 3x3 normal equations by Cramer's rule */
    double A[3][3] = {{ss, sc, s1}, {sc, cc, c1}, {s1, c1, m}}, r[3] = {sy, cy, y1}, x[2];
    double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                 A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    int c;
    for (c = 0; c < 2; c++) {
        double B[3][3];
        int i, j;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) B[i][j] = j == c ? r[i] : A[i][j];
        x[c] = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
                B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])) / det;
    }
    return x[0] + I * x[1];
}

/* Drive system s from rest with a unit sine on input name (a wheel, road
 * or an actuator) at f_hz and compare the last whole cycles with the FRF. */
static void steady_vs_frf(const rf_system *s, const char *input, double f_hz, double dt,
                          double tol)
{
    rf_input in;
    rf_output o[2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL];
    double complex h[2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL];
    size_t nout = rf_system_output_count(s), i, k, ns, per;
    double w = 2 * PI * f_hz, fv[RF_MAX_DOF], *u[RF_MAX_WHEEL] = {0}, *sig, *y;
    rf_sim_plan p;
    rf_frf *fw = rf_frf_alloc(s);
    CHECK(rf_system_input(s, input, 10.0, &in) == RF_OK);
    for (i = 0; i < nout; i++) rf_system_output(s, i, &o[i]);
    rf_frf_eval(fw, &in, o, nout, f_hz, h);
    rf_frf_free(fw);
    per = (size_t)lround(1.0 / (f_hz * dt));
    ns = 400 * per;
    sig = calloc(ns, sizeof *sig);
    y = calloc(ns * nout, sizeof *y);
    for (k = 0; k < ns; k++) sig[k] = sin(w * (double)k * dt);
    rf_input_force_vector(s, &in, fv);
    CHECK(rf_sim_plan_make(s, rf_input_is_force(&in) ? fv : NULL, dt, &p) == RF_OK);
    if (!rf_input_is_force(&in))
        for (i = 0; i < s->nw; i++) u[i] = in.active[i] ? sig : NULL;
    CHECK(rf_sim_run(&p, s, (const double *const *)u, rf_input_is_force(&in) ? sig : NULL,
                     NULL, NULL, ns, o, nout, y) == RF_OK);
    for (i = 0; i < nout; i++) {
        double complex got = phasor(y + i * ns, ns - 20 * per, ns, w, dt);
        if (!CHECK(cabs(got - h[i]) <= tol * cabs(h[i]) + 1e-14))
            fprintf(stderr, "  %s by %s at %g Hz: sim %g%+gj frf %g%+gj\n", o[i].name, input,
                    f_hz, creal(got), cimag(got), creal(h[i]), cimag(h[i]));
    }
    free(sig);
    free(y);
}

static rf_model full_car(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_FULL;
    set_key(&m, RF_K_MS, 1385.4); set_key(&m, RF_K_IX, 462.7); set_key(&m, RF_K_IY, 2143.9);
    set_key(&m, RF_K_A, 1.21); set_key(&m, RF_K_B, 1.53); set_key(&m, RF_K_TF, 1.52);
    set_key(&m, RF_K_TR, 1.49); set_key(&m, RF_K_MUF, 41.5); set_key(&m, RF_K_MUR, 38.2);
    set_key(&m, RF_K_KSF, 28150); set_key(&m, RF_K_KSR, 24385); set_key(&m, RF_K_CSF, 2730);
    set_key(&m, RF_K_CSR, 2490); set_key(&m, RF_K_KTF, 201350); set_key(&m, RF_K_KTR, 198720);
    set_key(&m, RF_K_CTF, 95); set_key(&m, RF_K_CTR, 80);
    set_key(&m, RF_K_KARBF, 1.2e4); set_key(&m, RF_K_KARBR, 6e3);
    return m;
}

static void test_steady_state(void)
{
    rf_model q = quarter_car(312.5, 41.3, 21850, 1735, 193200, 155);
    rf_model f = full_car();
    rf_system s;
    rf_system_assemble(&q, &s);
    steady_vs_frf(&s, "road", 1.37, 1e-3, 2e-5);
    steady_vs_frf(&s, "road", 9.85, 5e-4, 2e-5);
    steady_vs_frf(&s, "actuator", 3.1, 1e-3, 2e-5);
    rf_system_assemble(&f, &s);
    steady_vs_frf(&s, "actuator_rl", 1.9, 1e-3, 2e-5);
    steady_vs_frf(&s, "fr", 7.3, 5e-4, 2e-5);
}

/* Undamped quarter car released from a mode shape: x(t) = x0 cos(ω t). */
static void test_free_vibration(void)
{
    double ms = 287.0, mu = 38.5, ks = 19650, kt = 178300, dt = 2e-3;
    rf_model q = quarter_car(ms, mu, ks, 0, kt, 0);
    rf_system s;
    rf_sim_plan p;
    rf_output o[2];
    double y[2 * 2000], x0[2];
    /* det(K − ω²M) = 0: ms mu ω⁴ − (ms(ks+kt) + mu ks) ω² + ks kt = 0 */
    double bq = ms * (ks + kt) + mu * ks, w2 = (bq - sqrt(bq * bq - 4 * ms * mu * ks * kt)) / (2 * ms * mu);
    size_t k;
    rf_system_assemble(&q, &s);
    x0[0] = 0.01;
    x0[1] = 0.01 * (ks - w2 * ms) / ks;   /* first row: (ks − ω²ms) zs − ks zu = 0 */
    rf_system_output(&s, 0, &o[0]);
    rf_system_output(&s, 1, &o[1]);
    CHECK(rf_sim_plan_make(&s, NULL, dt, &p) == RF_OK);
    CHECK(rf_sim_run(&p, &s, NULL, NULL, x0, NULL, 2000, o, 2, y) == RF_OK);
    for (k = 0; k < 2000; k += 37) {
        double c = cos(sqrt(w2) * (double)k * dt);
        CHECK_CLOSE(y[k], x0[0] * c, 1e-12, 0);
        CHECK_CLOSE(y[2000 + k], x0[1] * c, 1e-12, 0);
    }
}

/* A road ramped to 1 cm and held: the car settles at the road (static gain
 * 1), travel and tire force return to 0. */
static void test_static_gain(void)
{
    rf_model q = quarter_car(312.5, 41.3, 21850, 1735, 193200, 155);
    rf_system s;
    rf_sim_plan p;
    rf_output o[6];
    static double u[20000], y[6 * 20000];
    const double *uu[1] = {u};
    size_t k, i;
    for (k = 0; k < 20000; k++) u[k] = k < 100 ? 1e-4 * (double)k : 0.01;
    rf_system_assemble(&q, &s);
    for (i = 0; i < 6; i++) rf_system_output(&s, i, &o[i]);
    CHECK(rf_sim_plan_make(&s, NULL, 1e-3, &p) == RF_OK);
    CHECK(rf_sim_run(&p, &s, uu, NULL, NULL, NULL, 20000, o, 6, y) == RF_OK);
    CHECK_CLOSE(y[19999], 0.01, 1e-12, 0);           /* zs */
    CHECK_CLOSE(y[20000 + 19999], 0.01, 1e-12, 0);   /* zu */
    CHECK_CLOSE(y[4 * 20000 + 19999], 0, 1e-12, 0);  /* travel */
    CHECK_CLOSE(y[5 * 20000 + 19999], 0, 1e-8, 0);   /* tire force, N */
}

static void test_errors(void)
{
    rf_model q = quarter_car(312.5, 41.3, 21850, 1735, 193200, 155);
    rf_system s;
    rf_sim_plan p;
    rf_output o;
    double y[4];
    rf_system_assemble(&q, &s);
    CHECK(rf_sim_plan_make(&s, NULL, 0, &p) == RF_EINVAL);
    CHECK(rf_sim_plan_make(&s, NULL, NAN, &p) == RF_EINVAL);
    CHECK(rf_sim_plan_make(NULL, NULL, 1e-3, &p) == RF_EINVAL);
    CHECK(rf_sim_plan_make(&s, NULL, 1e-3, &p) == RF_OK);
    rf_system_output(&s, 2, &o);
    o.cc[0] = 1;   /* an acceleration with a velocity term */
    CHECK(rf_sim_run(&p, &s, NULL, NULL, NULL, NULL, 4, &o, 1, y) == RF_EINVAL);
    CHECK(rf_sim_run(&p, &s, NULL, NULL, NULL, NULL, 0, &o, 1, y) == RF_EINVAL);
}

int main(void)
{
    test_steady_state();
    test_free_vibration();
    test_static_gain();
    test_errors();
    return check_summary();
}
