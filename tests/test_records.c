/* Blind tests of the diagnosis from records of any excitation
 * (src/diagnose/records.c, update.c, src/measure/estimate.c). The records
 * come from an independent simulator written here: the quarter car's
 * Newton equations integrated by classical RK4 at a twentieth of the
 * sample step with the inputs evaluated in closed form (not the sampled,
 * interpolated inputs of the fit's predictor), plus uniform sensor noise
 * (the fit assumes nothing about its distribution). A small laboratory rig
 * (4.2 kg body) with a voice-coil actuator whose recorded force has a gain
 * error; chirps and a multisine. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "records_suite.h"
#include "vehicle.h"
#include "ridefrf/records.h"

#define PI 3.14159265358979323846
#define FS 250.0
#define DUR 16.0
#define NS 4000   /* FS · DUR */

typedef struct { double ms, mu, ks, cs, kt, ct; } truth;
typedef struct {
    double road_amp, f0, f1;   /* road chirp amp (m) from f0 to f1 Hz over the record */
    double force_amp;          /* actuator multisine amplitude, N (0: none) */
    double gain;               /* true force = gain · recorded */
    double collinear;          /* > 0: the force is this times the road (N/m) */
    unsigned seed;
} excitation;


static void road(const excitation *x, double t, double *z, double *zd)
{
    double k = (x->f1 - x->f0) / DUR, ph = 2 * PI * (x->f0 * t + 0.5 * k * t * t);
    double env = t < 0.5 ? t / 0.5 : 1.0, envd = t < 0.5 ? 1 / 0.5 : 0.0;
    *z = x->road_amp * env * sin(ph);
    *zd = x->road_amp * (envd * sin(ph) + env * cos(ph) * 2 * PI * (x->f0 + k * t));
}

static double force(const excitation *x, double t)
{
    static const double f[5] = {1.7, 3.1, 4.9, 7.3, 11.2}, p[5] = {0.3, 2.1, 4.0, 1.2, 5.5};
    double s = 0, z, zd;
    int i;
    if (x->collinear > 0) { road(x, t, &z, &zd); return x->collinear * z; }
    if (x->force_amp == 0) return 0;
    for (i = 0; i < 5; i++) s += sin(2 * PI * f[i] * t + p[i] + 0.1 * x->seed);
    return x->force_amp * (t < 0.5 ? t / 0.5 : 1.0) * s / 2.2;
}

/* state (zs, zu, vs, vu) */
static void deriv(const void *qv, const void *xv, double t, const double *s, double *d)
{
    const truth *q = qv;
    const excitation *x = xv;
    double zr, zrd, F = force(x, t);
    double fs, ft;
    road(x, t, &zr, &zrd);
    fs = q->ks * (s[0] - s[1]) + q->cs * (s[2] - s[3]);
    ft = q->kt * (zr - s[1]) + q->ct * (zrd - s[3]);
    d[0] = s[2];
    d[1] = s[3];
    d[2] = (-fs + F) / q->ms;
    d[3] = (fs - F + ft) / q->mu;
}

typedef struct {
    double zr[NS], act[NS], zs[NS], zu[NS];
    rf_record r;
} rec_buf;

static void make_record(const truth *q, const excitation *x, double noise, rec_buf *b)
{
    double s[4] = {0, 0, 0, 0}, h = 1.0 / FS / 20, t = 0;
    size_t k;
    int j;
    rng = 0x9E3779B97F4A7C15ull ^ (x->seed * 0x100000001B3ull);
    for (k = 0; k < NS; k++) {
        double zr, zrd;
        road(x, (double)k / FS, &zr, &zrd);
        b->zr[k] = zr + noise * (2 * urand() - 1);
        b->act[k] = force(x, (double)k / FS) / (x->collinear > 0 ? 1.0 : x->gain) +
                    0.005 * (2 * urand() - 1);
        b->zs[k] = s[0] + noise * (2 * urand() - 1);
        b->zu[k] = s[1] + noise * (2 * urand() - 1);
        for (j = 0; j < 20; j++) {   /* RK4 */
            qsim_rk4(deriv, q, x, t, h, s);
            t += h;
        }
    }
    memset(&b->r, 0, sizeof b->r);
    b->r.ns = NS;
    b->r.dt_s = 1.0 / FS;
    b->r.u[0] = b->zr;
    b->r.act = x->force_amp > 0 || x->collinear > 0 ? b->act : NULL;
    b->r.nout = 2;
    b->r.out[0] = 0;   /* zs */
    b->r.out[1] = 1;   /* zu */
    b->r.y[0] = b->zs;
    b->r.y[1] = b->zu;
    b->r.name = "synthetic";
}

static rec_buf bufs[3];
static const truth nominal = {4.2, 0.93, 1850, 17.5, 4100, 4.5};

static void run(const truth *q, const excitation *x, size_t n, double noise,
                rf_records_diagnosis *d)
{
    rf_model m = quarter_car(nominal.ms, nominal.mu, nominal.ks, nominal.cs, nominal.kt,
                             nominal.ct);
    rf_record rec[3];
    size_t i;
    for (i = 0; i < n; i++) {
        make_record(q, &x[i], noise, &bufs[i]);
        rec[i] = bufs[i].r;
    }
    CHECK(rf_records_diagnose(&m, rec, n - 1, &rec[n - 1], NULL, d) == RF_OK);
}

/* Two wrong parameters and a wrong actuator gain, held-out record at
 * another amplitude. */
static void test_compound_linear(void)
{
    truth q = nominal;
    excitation x[3] = {{0.004, 1.2, 14, 0.8, 0.8, 0, 1}, {0.0025, 1.2, 14, 1.4, 0.8, 0, 2},
                       {0.0032, 1.2, 14, 1.1, 0.8, 0, 3}};
    static rf_records_diagnosis d;
    q.ks = 1.45 * nominal.ks;
    q.cs = 0.7 * nominal.cs;
    run(&q, x, 3, 10e-6, &d);
    CHECK(is_term(&d, "ks"));
    CHECK(is_term(&d, "cs"));
    CHECK(is_term(&d, "actuator_gain"));
    CHECK_CLOSE(param(&d, "ks")->value, q.ks, 0, 0.05);
    CHECK_CLOSE(param(&d, "cs")->value, q.cs, 0, 0.05);
    CHECK_CLOSE(param(&d, "actuator_gain")->value, 0.8, 0, 0.05);
    CHECK(!is_term(&d, "kt") && !is_term(&d, "mu") && !is_term(&d, "ct"));
    CHECK(d.holdout_gap_after_db < 0.5);
    CHECK(d.holdout_gap_before_db > 1.0);
    CHECK(d.holdout_nrmse_after[0] < 0.05 && d.holdout_nrmse_after[1] < 0.05);
    CHECK(!d.unsure);
}

/* The model is right: no term, not unsure. */
static void test_none(void)
{
    excitation x[3] = {{0.004, 1.0, 15, 0.8, 1.0, 0, 4}, {0.002, 1.0, 15, 1.5, 1.0, 0, 5},
                       {0.003, 1.0, 15, 1.0, 1.0, 0, 6}};
    static rf_records_diagnosis d;
    run(&nominal, x, 3, 10e-6, &d);
    CHECK(d.up.nterm == 0);
    CHECK(!d.unsure);
    CHECK(d.holdout_gap_after_db < 0.3);
}

/* Road-only records fix only ratios to the masses: one key is not
 * determined and is kept at the file's value; the tire found. */
static void test_road_only(void)
{
    truth q = nominal;
    excitation x[3] = {{0.004, 1.0, 15, 0, 1, 0, 7}, {0.002, 1.0, 15, 0, 1, 0, 8},
                       {0.003, 1.0, 15, 0, 1, 0, 9}};
    static rf_records_diagnosis d;
    size_t i, fixed = 0;
    q.kt = 1.6 * nominal.kt;
    run(&q, x, 3, 10e-6, &d);
    for (i = 0; i < d.up.nparam; i++) fixed += d.up.p[i].state == RF_UP_FIXED;
    CHECK(fixed == 1);
    CHECK(is_term(&d, "kt"));
    CHECK_CLOSE(param(&d, "kt")->value, q.kt, 0, 0.05);
    CHECK(param(&d, "actuator_gain") == NULL);
}

/* An actuator force proportional to the road: the two paths cannot be
 * told apart, and the report says so. */
static void test_collinear(void)
{
    excitation x[2] = {{0.004, 1.0, 15, 0, 1, 300, 10}, {0.003, 1.0, 15, 0, 1, 300, 11}};
    static rf_records_diagnosis d;
    run(&nominal, x, 2, 10e-6, &d);
    CHECK(d.unsure);
    CHECK(strstr(d.why, "collinear") != NULL);
}

/* A tire 30 times stiffer than the file (beyond the search range): the
 * value at the limit is reported as such, not as a finding. */
static void test_at_bound(void)
{
    truth q = nominal;
    excitation x[2] = {{0.004, 1.0, 15, 0.8, 1.0, 0, 12}, {0.003, 1.0, 15, 1.2, 1.0, 0, 13}};
    static rf_records_diagnosis d;
    q.kt = 30 * nominal.kt;
    run(&q, x, 2, 10e-6, &d);
    CHECK(param(&d, "kt")->state == RF_UP_AT_BOUND);
    CHECK(d.unsure);
    CHECK(strstr(d.why, "search limit") != NULL);
}

int main(void)
{
    test_compound_linear();
    test_none();
    test_road_only();
    test_collinear();
    test_at_bound();
    return check_summary();
}
