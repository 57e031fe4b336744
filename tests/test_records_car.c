/* Blind tests of the records route on half cars (src/diagnose/records.c,
 * update.c): the records come from an independent simulator written here,
 * the half car's Newton equations (body heave and pitch, two wheels)
 * integrated by classical RK4 at a twentieth of the sample step with the
 * pads' inputs evaluated in closed form, plus uniform sensor noise. Pads
 * driven by a chirp and the same chirp delayed (a road at speed), or by two
 * independent multisines. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "records_suite.h"
#include "ridefrf/records.h"

#define PI 3.14159265358979323846
#define FS 200.0
#define DUR 20.0
#define NS 4000   /* FS · DUR */
static double dur = DUR;   /* a record's length (shorter for the rig's friction fits) */
#define NY 4      /* z pitch zu_f zu_r */

/* frf, frr: Coulomb friction across each suspension, F·tanh(v/V0) */
typedef struct { double ms, iy, a, b, muf, mur, ksf, ksr, csf, csr, ktf, ktr, frf, frr; } truth;
#define V0 1e-3
typedef struct {
    int kind;            /* 0: chirp f0..f1 on the front pad, delayed on the rear;
                            1: independent multisines */
    double amp, f0, f1, delay;
    unsigned seed;
} excitation;

static const truth nominal = {420, 310, 1.1, 1.3, 38, 34, 19000, 17000, 1400, 1300, 180000, 170000,
                              0, 0};

static double chirp(const excitation *x, double t)
{
    double k = (x->f1 - x->f0) / dur, env = t < 0.5 ? t / 0.5 : 1.0;
    if (t < 0) return 0;
    return x->amp * env * sin(2 * PI * (x->f0 * t + 0.5 * k * t * t));
}

/* Random-phase multisines on interleaved lines every 0.2 Hz from 0.5 to
 * 16 Hz (pad 0 on one set, pad 1 on the other): independent pads. */
#define NLINE 78
static double ms_ph[2][NLINE];
static void multisine_phases(unsigned seed)
{
    int p, i;
    rng = 0x2545F4914F6CDD1Dull ^ (seed * 0x9E3779B97F4A7C15ull);
    for (p = 0; p < 2; p++)
        for (i = 0; i < NLINE; i++) ms_ph[p][i] = 2 * PI * urand();
}

static double multisine(const excitation *x, double t, int pad)
{
    double s = 0, env = t < 0.5 ? t / 0.5 : 1.0;
    int i;
    for (i = 0; i < NLINE; i++)
        s += sin(2 * PI * (0.5 + 0.2 * i + 0.1 * pad) * t + ms_ph[pad][i]);
    return x->amp * env * s / sqrt(0.5 * NLINE);
}

static double pad_road(const excitation *x, double t, int pad)
{
    if (x->kind == 1) return multisine(x, t, pad);
    return chirp(x, pad ? t - x->delay : t);
}

/* state: z, th, zf, zr, then their rates */
static void deriv(const truth *q, const excitation *x, double t, const double *s, double *d)
{
    double uf = pad_road(x, t, 0), ur = pad_road(x, t, 1);
    double vf = s[4] + q->a * s[5] - s[6], vr = s[4] - q->b * s[5] - s[7];
    double ff = q->ksf * (s[0] + q->a * s[1] - s[2]) + q->csf * vf + q->frf * tanh(vf / V0);
    double fr = q->ksr * (s[0] - q->b * s[1] - s[3]) + q->csr * vr + q->frr * tanh(vr / V0);
    int i;
    for (i = 0; i < 4; i++) d[i] = s[4 + i];
    d[4] = (-ff - fr) / q->ms;
    d[5] = (-q->a * ff + q->b * fr) / q->iy;
    d[6] = (ff - q->ktf * (s[2] - uf)) / q->muf;
    d[7] = (fr - q->ktr * (s[3] - ur)) / q->mur;
}

typedef struct {
    double u[2][NS], y[NY][NS];
    rf_record r;
} rec_buf;

static void make_record(const truth *q, const excitation *x, double noise, rec_buf *b)
{
    double s[8] = {0}, h = 1.0 / FS / 20, t = 0;
    size_t k, j;
    int i, n;
    multisine_phases(x->seed);
    rng = 0x9E3779B97F4A7C15ull ^ (x->seed * 0x100000001B3ull);
    for (k = 0; k < (size_t)(dur * FS); k++) {
        for (j = 0; j < 2; j++) b->u[j][k] = pad_road(x, (double)k / FS, (int)j);
        for (j = 0; j < NY; j++)   /* pitch noise scaled by a typical arm of 1 m */
            b->y[j][k] = s[j] + noise * (2 * urand() - 1);
        for (n = 0; n < 20; n++) {   /* RK4 */
            double k1[8], k2[8], k3[8], k4[8], y[8];
            deriv(q, x, t, s, k1);
            for (i = 0; i < 8; i++) y[i] = s[i] + 0.5 * h * k1[i];
            deriv(q, x, t + 0.5 * h, y, k2);
            for (i = 0; i < 8; i++) y[i] = s[i] + 0.5 * h * k2[i];
            deriv(q, x, t + 0.5 * h, y, k3);
            for (i = 0; i < 8; i++) y[i] = s[i] + h * k3[i];
            deriv(q, x, t + h, y, k4);
            for (i = 0; i < 8; i++) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += h;
        }
    }
    memset(&b->r, 0, sizeof b->r);
    b->r.ns = (size_t)(dur * FS);
    b->r.dt_s = 1.0 / FS;
    b->r.u[0] = b->u[0];
    b->r.u[1] = b->u[1];
    b->r.nout = NY;
    for (j = 0; j < NY; j++) {
        b->r.out[j] = j;   /* the system's DOFs first: z pitch zu_f zu_r */
        b->r.y[j] = b->y[j];
    }
    b->r.name = "synthetic";
}

static rf_model half_model(const truth *q)
{
    rf_model m;
    static const rf_key k[] = {RF_K_MS, RF_K_IY, RF_K_A, RF_K_B, RF_K_MUF, RF_K_MUR, RF_K_KSF,
                               RF_K_KSR, RF_K_CSF, RF_K_CSR, RF_K_KTF, RF_K_KTR};
    const double v[] = {q->ms, q->iy, q->a, q->b, q->muf, q->mur, q->ksf, q->ksr, q->csf,
                        q->csr, q->ktf, q->ktr};
    size_t i;
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    for (i = 0; i < sizeof k / sizeof *k; i++) {
        m.v[k[i]] = v[i];
        m.set[k[i]] = 1;
    }
    return m;
}

static rec_buf bufs[3];

static void run(const truth *q, const excitation *x, size_t n, rf_records_diagnosis *d)
{
    rf_model m = half_model(&nominal);
    rf_record rec[3];
    size_t i;
    CHECK(rf_model_validate(&m, NULL, NULL, 0) == RF_OK);
    for (i = 0; i < n; i++) {
        make_record(q, &x[i], 20e-6, &bufs[i]);
        rec[i] = bufs[i].r;
    }
    CHECK(rf_records_diagnose(&m, rec, n - 1, &rec[n - 1], NULL, d) == RF_OK);
}

/* Rear springs 25 % softer: ksr found to 5 %, nothing else; chirp records
 * of a road at speed (the pads collinear: estimates relative to the front
 * pad), the held-out one at another amplitude and speed. */
static void test_ksr_chirp(void)
{
    truth q = nominal;
    excitation x[3] = {{0, 0.006, 0.5, 16, 0.20, 1}, {0, 0.004, 0.5, 16, 0.12, 2},
                       {0, 0.005, 0.5, 16, 0.16, 3}};
    static rf_records_diagnosis d;
    size_t i, per_z = 0;
    q.ksr = 0.75 * nominal.ksr;
    run(&q, x, 3, &d);
    CHECK(is_term(&d, "ksr"));
    CHECK_CLOSE(param(&d, "ksr")->value, q.ksr, 0, 0.05);
    CHECK(d.up.nterm == 1);
    CHECK(!d.pads_separated && d.ref_pad == 0);
    CHECK(d.holdout_gap_before_db > 3 * d.holdout_gap_after_db);
    CHECK(d.holdout_gap_after_db < 0.3);
    for (i = 0; i < NY; i++) CHECK(d.holdout_nrmse_after[i] < 0.05);
    for (i = 0; i < d.ngaps; i++) {
        CHECK(d.gaps[i].pad == 0);
        per_z += d.gaps[i].output == 0;
    }
    CHECK(per_z >= 2);
    CHECK(!d.unsure);
}

/* Independent pads: estimated per pad; a right model gives no term. */
static void test_none_independent(void)
{
    excitation x[3] = {{1, 0.003, 0, 0, 0, 4}, {1, 0.002, 0, 0, 0, 5}, {1, 0.0025, 0, 0, 0, 6}};
    static rf_records_diagnosis d;
    size_t i, rear = 0;
    run(&nominal, x, 3, &d);
    CHECK(d.up.nterm == 0);
    CHECK(d.pads_separated);
    CHECK(d.input_cond < RF_REC_COLLINEAR);
    for (i = 0; i < d.ngaps; i++) rear += d.gaps[i].pad == 1;
    CHECK(rear > 0);
    CHECK(d.holdout_gap_after_db < 0.3);
    CHECK(!d.unsure);
}

/* The held-out table with the corners (rf_records_table_car): its fitted
 * column over the reliable rows gives the held-out gap after, its bare column
 * the gap before. */
static void table_gap(const rf_records_diagnosis *d, const rf_record *r)
{
    rf_model bare = half_model(&nominal);
    rf_records_row *rows = NULL;
    size_t n = 0, i;
    double sb = 0, sf = 0, c = 0;
    CHECK(rf_records_table_car(&bare, &d->fitted, d->corner, d->ncorner, r, &rows, &n) == RF_OK);
    for (i = 0; i < n; i++) {
        double b = 20 * log10(cabs(rows[i].bare) / cabs(rows[i].meas));
        double f = 20 * log10(cabs(rows[i].fitted) / cabs(rows[i].meas));
        if (!(rows[i].rel_err <= RF_REC_BIN_ERR) || !isfinite(b) || !isfinite(f)) continue;
        sb += b * b;
        sf += f * f;
        c++;
    }
    free(rows);
    CHECK(c > 0);
    CHECK_CLOSE(sqrt(sf / c), d->holdout_gap_after_db, 1e-9, 1e-9);
    CHECK_CLOSE(sqrt(sb / c), d->holdout_gap_before_db, 1e-9, 1e-9);
}

/* Friction across both suspensions on chirp records (no free decay, no
 * signature to see): the linear fit leaves a gap, friction_susp_f and _r
 * are fitted through the four-poster rig to 5 % (the simulator's law is
 * regularised, the rig's exact), the held-out record predicted; 10 s
 * records. */
static void test_friction_chirp(void)
{
    truth q = nominal;
    excitation x[3] = {{0, 0.006, 0.5, 16, 0.20, 1}, {0, 0.003, 0.5, 16, 0.12, 2},
                       {0, 0.0045, 0.5, 16, 0.16, 3}};
    static rf_records_diagnosis d;
    q.frf = 40;
    q.frr = 30;
    dur = 0.5 * DUR;
    run(&q, x, 3, &d);
    dur = DUR;
    CHECK(!d.friction_signature);
    CHECK(d.ncorner == 2);
    if (d.ncorner == 2) {
        CHECK_CLOSE(d.corner[0].p[0], q.frf, 0, 0.05);
        CHECK_CLOSE(d.corner[1].p[0], q.frr, 0, 0.05);
    }
    CHECK(d.up.nterm == 0);
    CHECK(d.holdout_gap_before_db > 2 * d.holdout_gap_after_db);
    CHECK(d.holdout_nrmse_after[0] < 0.05);
    table_gap(&d, &bufs[2].r);
}

int main(void)
{
    test_ksr_chirp();
    test_none_independent();
    test_friction_chirp();
    return check_summary();
}
