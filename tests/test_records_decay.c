/* Blind tests of free-decay (drop) records on the records route
 * (src/diagnose/records.c, update.c, nlrecords.c): the body lifted by a
 * force, held at rest and released, the road still. The records come from
 * an independent simulator written here: Newton's equations of the quarter
 * and the half car by classical RK4 at a fortieth of the sample step,
 * Coulomb friction across the suspension regularised as F·tanh(v/v0) (the
 * rig the fit uses has exact stick–slip), the released state the static
 * equilibrium under the lifting force, uniform sensor noise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/records.h"

#define FS 250.0
#define NS 1500    /* 6 s */
#define SUB 200
#define V0 1e-5    /* friction regularisation velocity, m/s */
#define MAXY 4

static unsigned long long rng;
static double urand(void)
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

/* A car of nd DOFs (quarter: zs zu; half: z th zf zr), velocities after them. */
typedef struct {
    int half;
    double ms, iy, a, b, mu[2], ks[2], cs[2], kt[2], fr[2];
} car;

static void deriv(const car *q, const double *s, double *d)
{
    int nd = q->half ? 4 : 2, w;
    const double *v = s + nd;
    double F[2], body = 0, pitch = 0;
    for (w = 0; w < (q->half ? 2 : 1); w++) {
        double arm = q->half ? (w ? -q->b : q->a) : 0;
        double x = s[0] + arm * (q->half ? s[1] : 0) - s[q->half ? 2 + w : 1];
        double xv = v[0] + arm * (q->half ? v[1] : 0) - v[q->half ? 2 + w : 1];
        F[w] = q->ks[w] * x + q->cs[w] * xv + q->fr[w] * tanh(xv / V0);
        body -= F[w];
        pitch -= arm * F[w];
        d[nd + (q->half ? 2 + w : 1)] = (F[w] - q->kt[w] * s[q->half ? 2 + w : 1]) / q->mu[w];
    }
    for (w = 0; w < nd; w++) d[w] = v[w];
    d[nd] = body / q->ms;
    if (q->half) d[nd + 1] = pitch / q->iy;
}

typedef struct {
    double y[MAXY][NS], x0[4];
    rf_record r;
} rec_buf;

/* Released from the equilibrium under a force P at the CG. */
static void make_drop(const car *q, double lift, unsigned seed, rec_buf *b)
{
    double s[8] = {0}, h = 1.0 / FS / SUB;
    int nd = q->half ? 4 : 2, i, j, w;
    size_t k;
    rng = 0x9E3779B97F4A7C15ull ^ (seed * 0x100000001B3ull);
    if (!q->half) {
        s[1] = lift * q->ks[0] / (q->ks[0] + q->kt[0]);   /* zs = lift by construction */
        s[0] = lift;
    } else {   /* symmetric support: each axle carries P·(other arm)/(a+b) */
        double P = 0, zf, zr;
        /* body heave lift at the CG with pitch from the axles' compliances */
        double cf = 1 / q->ks[0] + 1 / q->kt[0], cr = 1 / q->ks[1] + 1 / q->kt[1];
        double L = q->a + q->b, pf, pr;
        /* the body point displacements zf_b = pf·cf, zr_b = pr·cr with pf + pr = P and
         * pf·a = pr·b; choose P so that the CG rises by lift */
        pf = q->b / L;
        pr = q->a / L;
        P = lift / (pf * cf * q->b / L + pr * cr * q->a / L);
        zf = P * pf * cf;
        zr = P * pr * cr;
        s[0] = (zf * q->b + zr * q->a) / L;
        s[1] = (zf - zr) / L;
        s[2] = P * pf / q->kt[0];
        s[3] = P * pr / q->kt[1];
    }
    for (k = 0; k < NS; k++) {
        for (j = 0; j < nd; j++)
            b->y[j][k] = s[j] + (j == 1 && q->half ? 1e-5 : 2e-5) * (2 * urand() - 1);
        for (i = 0; i < SUB; i++) {
            double k1[8], k2[8], k3[8], k4[8], y[8];
            deriv(q, s, k1);
            for (w = 0; w < 2 * nd; w++) y[w] = s[w] + 0.5 * h * k1[w];
            deriv(q, y, k2);
            for (w = 0; w < 2 * nd; w++) y[w] = s[w] + 0.5 * h * k2[w];
            deriv(q, y, k3);
            for (w = 0; w < 2 * nd; w++) y[w] = s[w] + h * k3[w];
            deriv(q, y, k4);
            for (w = 0; w < 2 * nd; w++) s[w] += h / 6 * (k1[w] + 2 * k2[w] + 2 * k3[w] + k4[w]);
        }
    }
    memset(&b->r, 0, sizeof b->r);
    b->r.ns = NS;
    b->r.dt_s = 1.0 / FS;
    b->r.nout = (size_t)nd;
    for (j = 0; j < nd; j++) {
        b->r.out[j] = (size_t)j;   /* the DOFs */
        b->r.y[j] = b->y[j];
    }
    b->r.name = "drop";
}

static rf_model model_of(const car *q)
{
    rf_model m;
    if (!q->half) return quarter_car(q->ms, q->mu[0], q->ks[0], q->cs[0], q->kt[0], 0);
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    set_key(&m, RF_K_MS, q->ms); set_key(&m, RF_K_IY, q->iy);
    set_key(&m, RF_K_A, q->a); set_key(&m, RF_K_B, q->b);
    set_key(&m, RF_K_MUF, q->mu[0]); set_key(&m, RF_K_MUR, q->mu[1]);
    set_key(&m, RF_K_KSF, q->ks[0]); set_key(&m, RF_K_KSR, q->ks[1]);
    set_key(&m, RF_K_CSF, q->cs[0]); set_key(&m, RF_K_CSR, q->cs[1]);
    set_key(&m, RF_K_KTF, q->kt[0]); set_key(&m, RF_K_KTR, q->kt[1]);
    return m;
}

static const rf_update_param *param(const rf_records_diagnosis *d, const char *name)
{
    size_t i;
    for (i = 0; i < d->up.nparam; i++)
        if (strcmp(d->up.p[i].name, name) == 0) return &d->up.p[i];
    return NULL;
}

static int is_term(const rf_records_diagnosis *d, const char *name)
{
    size_t i;
    for (i = 0; i < d->up.nterm; i++)
        if (strcmp(d->up.p[d->up.term[i]].name, name) == 0) return 1;
    return 0;
}

static rec_buf bufs[3];

/* Drops of 20 and 40 mm fitted, 30 mm held out; model file `file`. */
static void run(const car *truth, const car *file, rf_records_diagnosis *d)
{
    static const double lift[3] = {0.02, 0.04, 0.03};
    rf_model m = model_of(file);
    rf_record rec[3];
    size_t i;
    for (i = 0; i < 3; i++) {
        make_drop(truth, lift[i], (unsigned)(i + 1), &bufs[i]);
        rec[i] = bufs[i].r;
        if (CHECK(rf_records_release_state(&m, &rec[i], bufs[i].x0, NULL) == RF_OK))
            rec[i].x0 = bufs[i].x0;
    }
    CHECK_CLOSE(bufs[0].x0[0], 0.02, 0, 0.01);
    CHECK(rf_records_diagnose(&m, rec, 2, &rec[2], NULL, d) == RF_OK);
}

static const car quarter = {0, 320, 0, 0, 0, {35, 0}, {21000, 0}, {900, 0}, {190000, 0}, {0, 0}};

/* A wrong damper on a linear car: cs to 5 %; the displacements alone fix
 * only ratios to the masses, so the body mass is kept at the file's value
 * and said so. */
static void test_linear_cs(void)
{
    car t = quarter;
    static rf_records_diagnosis d;
    t.cs[0] = 1350;
    run(&t, &quarter, &d);
    CHECK(is_term(&d, "cs") && d.up.nterm == 1);
    CHECK_CLOSE(param(&d, "cs")->value, 1350, 0, 0.05);
    CHECK(param(&d, "ms")->state == RF_UP_FIXED);
    CHECK(d.nl.neffect == 0);
    CHECK(!d.friction_signature);
    CHECK(d.holdout_gap_before_db > 1 && d.holdout_gap_after_db < 0.2);
    CHECK(d.holdout_nrmse_after[0] < 0.02);
    CHECK(isnan(d.band_lo_hz) && d.ndecay == 6);
    CHECK(!d.unsure);
}

/* The right model: nothing found, not unsure. */
static void test_none(void)
{
    static rf_records_diagnosis d;
    run(&quarter, &quarter, &d);
    CHECK(d.up.nterm == 0 && d.nl.neffect == 0);
    CHECK(!d.friction_signature && !d.unsure);
    CHECK(d.holdout_gap_after_db < 0.2);
}

/* Friction across the suspension of a lightly damped car: its signature
 * seen in the decay, friction_susp fitted through the rig to 10 %. */
static void test_friction(void)
{
    car t = quarter, f = quarter;
    static rf_records_diagnosis d;
    t.cs[0] = f.cs[0] = 400;
    t.fr[0] = 40;
    run(&t, &f, &d);
    CHECK(d.friction_signature);
    CHECK(d.nl.neffect == 1 && d.nl.eff[0].effect == RF_EFFECT_FRICTION_SUSP);
    CHECK_CLOSE(d.nl.eff[0].p[0], 40, 0, 0.1);
    CHECK(d.holdout_nrmse_after[0] < 0.05);
}

static const car half = {1, 300, 55, 0.65, 0.75, {45, 45}, {16000, 17000}, {120, 130},
                         {130000, 130000}, {0, 0}};

/* A half car's rear damper 60 % stiffer: csr to 5 %. */
static void test_half_csr(void)
{
    car t = half;
    static rf_records_diagnosis d;
    t.cs[1] = 1.6 * half.cs[1];
    run(&t, &half, &d);
    CHECK(is_term(&d, "csr"));
    if (param(&d, "csr")) CHECK_CLOSE(param(&d, "csr")->value, t.cs[1], 0, 0.05);
    CHECK(!d.friction_signature);
    CHECK(d.holdout_gap_after_db < 0.3);
}

/* Friction on both axles of a half car (front and rear arms differ): the
 * signature is seen, friction_susp_f and _r fitted through the four-poster
 * rig to 10 %, the linear keys left at the file's values. */
static void test_half_friction(void)
{
    car t = half;
    static rf_records_diagnosis d;
    size_t i;
    t.fr[0] = 15;
    t.fr[1] = 20;
    run(&t, &half, &d);
    CHECK(d.friction_signature);
    CHECK(d.ncorner == 2 && d.up.nterm == 0);
    for (i = 0; i < d.ncorner && i < 2; i++) {
        CHECK(d.corner[i].kind == RF_CORNER_FRICTION_SUSP && d.corner[i].wheel == i);
        CHECK_CLOSE(d.corner[i].p[0], t.fr[i], 0, 0.1);
    }
    CHECK(d.holdout_nrmse_after[0] < 0.03);
    if (!CHECK(!d.unsure)) fprintf(stderr, "  why: %s\n", d.why);
}

int main(void)
{
    test_linear_cs();
    test_none();
    test_friction();
    test_half_csr();
    test_half_friction();
    return check_summary();
}
