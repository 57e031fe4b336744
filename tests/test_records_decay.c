/* Blind tests of free-decay (drop) records on the records route
 * (src/diagnose/records.c, update.c, nlrecords.c): the body lifted by a
 * force, held at rest and released, the road still. The records come from
 * an independent simulator written here: Newton's equations of the quarter
 * the half and the full car by classical RK4 at a fortieth of the sample step,
 * Coulomb friction across the suspension regularised as F·tanh(v/v0) (the
 * rig the fit uses has exact stick–slip), the released state the static
 * equilibrium under the lifting force, uniform sensor noise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "records_suite.h"
#include "vehicle.h"
#include "ridefrf/records.h"

#define FS 250.0
#define NS 1500    /* 6 s */
#define SUB 200
#define V0 1e-5    /* friction regularisation velocity, m/s */
#define MAXY 7     /* a full car's DOFs */

/* A car of nb body DOFs (quarter: zs; half: z pitch; full: z pitch roll)
 * and nw wheels, the wheels' DOFs after them, velocities after those. Wheel w
 * sits at (x, y) (forward, left) and carries the axle's ks, cs, kt, mu and
 * its own friction fr[w]. */
typedef struct {
    int half, full;
    double ms, iy, a, b, mu[2], ks[2], cs[2], kt[2], fr[4];
    double ix, tf, tr;
} car;

static size_t nbody(const car *q) { return q->full ? 3 : q->half ? 2 : 1; }
static size_t nwheel(const car *q) { return q->full ? 4 : q->half ? 2 : 1; }

/* Wheel w's axle (0 front) and the body coordinates (1, x, y) of its point. */
static size_t corner_of(const car *q, size_t w, double *g)
{
    size_t ax = q->full ? w / 2 : w;
    g[0] = 1;
    g[1] = q->half || q->full ? (ax ? -q->b : q->a) : 0;
    g[2] = q->full ? 0.5 * (ax ? q->tr : q->tf) * (w % 2 ? -1 : 1) : 0;
    return ax;
}

static void deriv(const car *q, const double *s, double *d)
{
    size_t nb = nbody(q), nw = nwheel(q), nd = nb + nw, w, i;
    const double *v = s + nd;
    double gen[3] = {0, 0, 0};
    for (w = 0; w < nw; w++) {
        double g[3], x = -s[nb + w], xv = -v[nb + w], F;
        size_t ax = corner_of(q, w, g);
        for (i = 0; i < nb; i++) { x += g[i] * s[i]; xv += g[i] * v[i]; }
        F = q->ks[ax] * x + q->cs[ax] * xv + q->fr[w] * tanh(xv / V0);
        for (i = 0; i < nb; i++) gen[i] -= g[i] * F;
        d[nd + nb + w] = (F - q->kt[ax] * s[nb + w]) / q->mu[ax];
    }
    for (i = 0; i < nd; i++) d[i] = v[i];
    d[nd] = gen[0] / q->ms;
    if (nb > 1) d[nd + 1] = gen[1] / q->iy;
    if (nb > 2) d[nd + 2] = gen[2] / q->ix;
}

typedef struct {
    double y[MAXY][NS], x0[MAXY];
    rf_record r;
} rec_buf;

/* The static displacement under a unit force at the body point (px, py)
 * (friction carries nothing at rest): K x = f by Gaussian elimination. */
static void static_state(const car *q, double px, double py, double *x)
{
    size_t nb = nbody(q), nw = nwheel(q), n = nb + nw, w, i, j, k;
    double K[MAXY][MAXY + 1];
    memset(K, 0, sizeof K);
    for (w = 0; w < nw; w++) {
        double g[MAXY] = {0};
        size_t ax = corner_of(q, w, g);
        g[nb + w] = -1;
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) K[i][j] += q->ks[ax] * g[i] * g[j];
        K[nb + w][nb + w] += q->kt[ax];
    }
    K[0][n] = 1;
    if (nb > 1) K[1][n] = px;
    if (nb > 2) K[2][n] = py;
    for (i = 0; i < n; i++)   /* K is positive definite: no pivoting */
        for (k = i + 1; k < n; k++) {
            double f = K[k][i] / K[i][i];
            for (j = i; j <= n; j++) K[k][j] -= f * K[i][j];
        }
    for (i = n; i-- > 0;) {
        x[i] = K[i][n];
        for (j = i + 1; j < n; j++) x[i] -= K[i][j] * x[j];
        x[i] /= K[i][i];
    }
}

/* Released from the equilibrium under a force at the body point (px, py),
 * the CG lifted by lift. */
static size_t ns_drop = NS;   /* samples of a drop (a full car's: shorter, to stay quick) */

static void make_drop_at(const car *q, double lift, double px, double py, unsigned seed,
                         rec_buf *b)
{
    double s[2 * MAXY] = {0}, h = 1.0 / FS / SUB;
    size_t nd = nbody(q) + nwheel(q), i, j, w, k;
    rng = 0x9E3779B97F4A7C15ull ^ (seed * 0x100000001B3ull);
    static_state(q, px, py, s);
    for (w = nd; w-- > 0;) s[w] *= lift / s[0];
    for (k = 0; k < ns_drop; k++) {
        for (j = 0; j < nd; j++)
            b->y[j][k] = s[j] + (j == 1 || (j == 2 && q->full) ? 1e-5 : 2e-5) * (2 * urand() - 1);
        for (i = 0; i < SUB; i++) {
            double k1[2 * MAXY], k2[2 * MAXY], k3[2 * MAXY], k4[2 * MAXY], y[2 * MAXY];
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
    b->r.ns = ns_drop;
    b->r.dt_s = 1.0 / FS;
    b->r.nout = nd;
    for (j = 0; j < nd; j++) {
        b->r.out[j] = j;   /* the DOFs */
        b->r.y[j] = b->y[j];
    }
    b->r.name = "drop";
}

static rf_model model_of(const car *q)
{
    rf_model m;
    if (!q->half && !q->full) return quarter_car(q->ms, q->mu[0], q->ks[0], q->cs[0], q->kt[0], 0);
    memset(&m, 0, sizeof m);
    m.kind = q->full ? RF_FULL : RF_HALF;
    if (q->full) {
        set_key(&m, RF_K_IX, q->ix); set_key(&m, RF_K_TF, q->tf); set_key(&m, RF_K_TR, q->tr);
    }
    set_key(&m, RF_K_MS, q->ms); set_key(&m, RF_K_IY, q->iy);
    set_key(&m, RF_K_A, q->a); set_key(&m, RF_K_B, q->b);
    set_key(&m, RF_K_MUF, q->mu[0]); set_key(&m, RF_K_MUR, q->mu[1]);
    set_key(&m, RF_K_KSF, q->ks[0]); set_key(&m, RF_K_KSR, q->ks[1]);
    set_key(&m, RF_K_CSF, q->cs[0]); set_key(&m, RF_K_CSR, q->cs[1]);
    set_key(&m, RF_K_KTF, q->kt[0]); set_key(&m, RF_K_KTR, q->kt[1]);
    return m;
}

static rec_buf bufs[3];

/* Drops of 20 and 40 mm fitted, 30 mm held out, released from a lift at the
 * body point (px, py), noise seeds from seed; model file `file`. */
static void run_at(const car *truth, const car *file, unsigned seed, double px, double py,
                   rf_records_diagnosis *d)
{
    static const double lift[3] = {0.02, 0.04, 0.03};
    rf_model m = model_of(file);
    rf_record rec[3];
    size_t i;
    for (i = 0; i < 3; i++) {
        make_drop_at(truth, lift[i], px, py, seed + (unsigned)i, &bufs[i]);
        rec[i] = bufs[i].r;
        if (CHECK(rf_records_release_state(&m, &rec[i], bufs[i].x0, NULL) == RF_OK))
            rec[i].x0 = bufs[i].x0;
    }
    CHECK_CLOSE(bufs[0].x0[0], 0.02, 0, 0.01);
    CHECK(rf_records_diagnose(&m, rec, 2, &rec[2], NULL, d) == RF_OK);
}

static void run(const car *truth, const car *file, rf_records_diagnosis *d)
{
    run_at(truth, file, 1, 0, 0, d);
}

static const car quarter = {0, 0, 320, 0, 0, 0, {35, 0}, {21000, 0}, {900, 0}, {190000, 0},
                            {0, 0, 0, 0}, 0, 0, 0};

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

static const car half = {1, 0, 300, 55, 0.65, 0.75, {45, 45}, {16000, 17000}, {120, 130},
                         {130000, 130000}, {0, 0, 0, 0}, 0, 0, 0};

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

/* Friction on both axles and a front spring 10 % stiffer in the file: the
 * two fitted jointly (the friction alone would stop the body; the spring
 * alone leaves friction's signature), each to 5 %, the held-out drop
 * predicted. */
static void test_half_compound(void)
{
    car t = half, f = half;
    static rf_records_diagnosis d;
    size_t i;
    t.fr[0] = 15;
    t.fr[1] = 20;
    f.ks[0] = 1.1 * half.ks[0];
    run(&t, &f, &d);
    CHECK(d.ncorner == 2);
    for (i = 0; i < d.ncorner && i < 2; i++) CHECK_CLOSE(d.corner[i].p[0], t.fr[i], 0, 0.05);
    CHECK(is_term(&d, "ksf") && d.up.nterm == 1);
    if (param(&d, "ksf")) CHECK_CLOSE(param(&d, "ksf")->value, t.ks[0], 0, 0.05);
    CHECK(d.holdout_gap_before_db > 3 && d.holdout_gap_after_db < 0.3);
    CHECK(d.holdout_nrmse_after[0] < 0.03);
    if (!CHECK(!d.unsure)) fprintf(stderr, "  why: %s\n", d.why);
}

/* The friction's standard errors cover the truth on other noise seeds (the
 * fit's bias from the simulator's regularised law included): all of six
 * errors within 4 sigma, five within 2 sigma, and sigma below 1 % of the
 * force (the errors are a few hundredths of a percent); the held-out gap of
 * the fit records is cross-validated (not the fit's own). */
static void test_half_sigma(void)
{
    car t = half;
    static rf_records_diagnosis d;
    unsigned seed;
    size_t i, within2 = 0;
    t.fr[0] = 15;
    t.fr[1] = 20;
    for (seed = 11; seed <= 31; seed += 10) {
        run_at(&t, &half, seed, 0, 0, &d);
        CHECK(d.ncorner == 2);
        for (i = 0; i < d.ncorner && i < 2; i++) {
            double e = fabs(d.corner[i].p[0] - t.fr[i]), s = d.corner_sigma[i];
            within2 += e <= 2 * s;
            if (!CHECK(e <= 4 * s && s < 0.01 * t.fr[i]))
                fprintf(stderr, "  seed %u corner %zu: F %.6g sigma %.3g\n", seed, i,
                        d.corner[i].p[0], s);
        }
        CHECK(d.heldout_gap_after_db != d.gap_after_db);
    }
    CHECK(within2 >= 5);
}

static const car full = {0, 1, 600, 400, 1.0, 1.2, {40, 40}, {16000, 15000}, {150, 140},
                         {150000, 150000}, {0, 0, 0, 0}, 120, 1.4, 1.4};

/* A full car dropped at its CG: no roll, so friction is fitted per axle
 * (to 10 %) and the report is unsure, naming the mirror corners. */
static void test_full_mirror(void)
{
    car t = full;
    static rf_records_diagnosis d;
    size_t i;
    t.fr[0] = t.fr[1] = 15;
    t.fr[2] = t.fr[3] = 20;
    ns_drop = NS / 2;
    run(&t, &full, &d);
    ns_drop = NS;
    CHECK(d.friction_signature);
    CHECK(d.ncorner == 4 && !d.corner_sides && d.up.nterm == 0);
    for (i = 0; i < d.ncorner && i < 4; i++) CHECK_CLOSE(d.corner[i].p[0], t.fr[i], 0, 0.1);
    CHECK(d.holdout_nrmse_after[0] < 0.03);
    CHECK(d.unsure && strstr(d.why, "mirror"));
}

/* A full car lifted off its centre line: the decays roll, so each corner's
 * friction is fitted apart (to 10 %), not unsure. */
static void test_full_sides(void)
{
    static const double fr[4] = {12, 18, 16, 24};
    static rf_records_diagnosis d;
    car t = full;
    size_t i;
    memcpy(t.fr, fr, sizeof fr);
    ns_drop = NS / 2;
    run_at(&t, &full, 1, 0.3, 0.4, &d);
    ns_drop = NS;
    CHECK(d.ncorner == 4 && d.corner_sides);
    for (i = 0; i < d.ncorner && i < 4; i++) CHECK_CLOSE(d.corner[i].p[0], t.fr[i], 0, 0.1);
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
    test_half_compound();
    test_half_sigma();
    test_full_mirror();
    test_full_sides();
    return check_summary();
}
