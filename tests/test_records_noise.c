/* The records route's sensor-noise figure and its honesty
 * (src/diagnose/records.c: rf_records_diagnosis.noise), and a held-out
 * drop's decay table (rf_records_decay_table). Records from an
 * independent simulator written here: the quarter car's Newton equations by
 * classical RK4 at a twentieth of the sample step, uniform sensor noise of
 * known size (σ = half-width/√3), against which each estimate is checked:
 * - a free decay (drop): the signals' own third differences hold the noise;
 * - a white actuator force with the body acceleration measured: the
 *   acceleration has content up to the Nyquist frequency, so its third
 *   differences read several times the noise (checked here with our own
 *   median); the estimate comes from the fitted model's residual, and is
 *   within 15 % of the truth;
 * - the decay table of a held-out drop against the simulator's noiseless
 *   trace, read by our own peak finder. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "records_suite.h"
#include "vehicle.h"
#include "ridefrf/records.h"

#define PI 3.14159265358979323846
#define FS 250.0
#define NS 2000   /* 8 s */
#define DROP_NS 750   /* 3 s: the body at rest after 2 s */
#define SUB 20

typedef struct { double ms, mu, ks, cs, kt; } truth;
static const truth rig = {4.2, 0.93, 1850, 17.5, 4100};

/* Excitation: road chirp amplitude (m) and a white force sequence (N at the
 * samples, linear between them); both zero: a free decay. */
typedef struct {
    double road_amp;
    const double *force;
} excitation;

static void road(const excitation *x, double t, double *z, double *zd)
{
    double f0 = 1.0, k = 12.0 / (NS / FS), ph = 2 * PI * (f0 * t + 0.5 * k * t * t);
    *z = x->road_amp * sin(ph);
    *zd = x->road_amp * cos(ph) * 2 * PI * (f0 + k * t);
}

static double force(const excitation *x, double t)
{
    double u = t * FS;
    size_t k = (size_t)u;
    if (!x->force) return 0;
    if (k + 1 >= NS) return x->force[NS - 1];
    return x->force[k] + (u - (double)k) * (x->force[k + 1] - x->force[k]);
}

/* state (zs, zu, vs, vu) */
static void deriv(const void *qv, const void *xv, double t, const double *s, double *d)
{
    const truth *q = qv;
    const excitation *x = xv;
    double zr, zrd, F = force(x, t), fs;
    road(x, t, &zr, &zrd);
    fs = q->ks * (s[0] - s[1]) + q->cs * (s[2] - s[3]);
    d[0] = s[2];
    d[1] = s[3];
    d[2] = (-fs + F) / q->ms;
    d[3] = (fs - F + q->kt * (zr - s[1])) / q->mu;
}

typedef struct {
    double zr[NS], act[NS], y[3][NS], x0[2];
    rf_record r;
} rec_buf;

/* Outputs zs, zu (noise ±nd m) and, with a force, zs_acc (noise ±na m/s²),
 * from s0 at t = 0. */
static void make_record(const excitation *x, const double *s0, size_t ns, double nd, double na,
                        unsigned seed, rec_buf *b)
{
    double s[4] = {s0[0], s0[1], 0, 0}, h = 1.0 / FS / SUB, t = 0, d[4];
    size_t k;
    int j;
    rng = 0x9E3779B97F4A7C15ull ^ (seed * 0x100000001B3ull);
    for (k = 0; k < ns; k++) {
        double zr, zrd;
        road(x, t, &zr, &zrd);
        b->zr[k] = zr;
        b->act[k] = force(x, t);
        deriv(&rig, x, t, s, d);
        b->y[0][k] = s[0] + nd * (2 * urand() - 1);
        b->y[1][k] = s[1] + nd * (2 * urand() - 1);
        b->y[2][k] = d[2] + na * (2 * urand() - 1);
        for (j = 0; j < SUB; j++) {
            qsim_rk4(deriv, &rig, x, t, h, s);
            t += h;
        }
        t = (double)(k + 1) / FS;
    }
    memset(&b->r, 0, sizeof b->r);
    b->r.ns = ns;
    b->r.dt_s = 1.0 / FS;
    b->r.nout = x->force ? 3 : 2;
    for (j = 0; j < 3; j++) {
        b->r.out[j] = (size_t)(j < 2 ? j : 2);   /* zs, zu, zs_acc */
        b->r.y[j] = b->y[j];
    }
    if (x->force) {
        b->r.u[0] = b->zr;
        b->r.act = b->act;
    } else {
        b->x0[0] = s0[0];
        b->x0[1] = s0[1];
        b->r.x0 = b->x0;
    }
    b->r.name = "synthetic";
}

static double ms_of(const double *y, size_t n)
{
    double s = 0;
    size_t k;
    for (k = 0; k < n; k++) s += y[k] * y[k];
    return s / (double)n;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Our own reading of the third differences: median |Δ³y| / (0.6745·√20). */
static double third_diff_sigma(const double *y, size_t n)
{
    static double d[NS];
    size_t k;
    for (k = 0; k + 3 < n; k++) d[k] = fabs(y[k + 3] - 3 * y[k + 2] + 3 * y[k + 1] - y[k]);
    qsort(d, n - 3, sizeof *d, cmp);
    return d[(n - 3) / 2] / 0.6744897501960817 / sqrt(20.0);
}

static rec_buf bufs[2];

/* The noise NRMSE a column of uniform noise ±half gives over records 0..n). */
static double true_nrmse(size_t j, double half, size_t n)
{
    double s = 0;
    size_t r;
    for (r = 0; r < n; r++) s += half * half / 3 / ms_of(bufs[r].y[j], bufs[r].r.ns);
    return sqrt(s / (double)n);
}

static void test_drop(void)
{
    static rf_records_diagnosis d;
    rf_model m = quarter_car(rig.ms, rig.mu, rig.ks, rig.cs, rig.kt, 0);
    excitation x = {0, NULL};
    double s0[2][2] = {{0.02, 0.02 * rig.ks / (rig.ks + rig.kt)},
                       {0.012, 0.012 * rig.ks / (rig.ks + rig.kt)}};
    rf_record rec[2];
    size_t r;
    for (r = 0; r < 2; r++) {
        make_record(&x, s0[r], DROP_NS, 2e-5, 0, 7 + (unsigned)r, &bufs[r]);
        rec[r] = bufs[r].r;
    }
    CHECK(rf_records_diagnose(&m, rec, 2, NULL, NULL, &d) == RF_OK);
    CHECK(d.noise[0].how == RF_REC_NOISE_SIGNAL && d.noise[1].how == RF_REC_NOISE_SIGNAL);
    CHECK_CLOSE(d.noise[0].nrmse, true_nrmse(0, 2e-5, 2), 0, 0.15);
    CHECK_CLOSE(d.noise[1].nrmse, true_nrmse(1, 2e-5, 2), 0, 0.15);
    CHECK_CLOSE(d.noise_nrmse, sqrt(0.5 * (d.noise[0].nrmse * d.noise[0].nrmse +
                                           d.noise[1].nrmse * d.noise[1].nrmse)), 0, 1e-12);
    CHECK(!d.unsure);
    CHECK(strcmp(rf_rec_noise_name(RF_REC_NOISE_NONE), "not_estimated") == 0);
}

static void test_white_force(void)
{
    static rf_records_diagnosis d;
    static double w[2][NS];
    rf_model m = quarter_car(rig.ms, rig.mu, 1.3 * rig.ks, rig.cs, rig.kt, 0);
    double s0[2] = {0, 0}, raw, truth_acc;
    rf_record rec[2];
    size_t r, k;
    rng = 0x2545F4914F6CDD1Dull;
    for (r = 0; r < 2; r++) {
        excitation x = {0.002 + 0.001 * (double)r, w[r]};
        for (k = 0; k < NS; k++) w[r][k] = 2.0 * (2 * urand() - 1) * (k < 25 ? (double)k / 25.0 : 1.0);
        make_record(&x, s0, NS, 1e-5, 0.01, 11 + (unsigned)r, &bufs[r]);
        rec[r] = bufs[r].r;
    }
    CHECK(rf_records_diagnose(&m, rec, 2, NULL, NULL, &d) == RF_OK);
    CHECK_CLOSE(param(&d, "ks")->value, rig.ks, 0, 0.01);   /* the model found the truth */
    truth_acc = true_nrmse(2, 0.01, 2);
    raw = third_diff_sigma(bufs[0].y[2], NS) / sqrt(ms_of(bufs[0].y[2], NS));
    CHECK(raw > 3 * truth_acc);   /* the signal's third differences are no noise estimate */
    CHECK(d.noise[2].how == RF_REC_NOISE_RESIDUAL);
    CHECK_CLOSE(d.noise[2].nrmse, truth_acc, 0, 0.15);
    CHECK(d.noise[0].how == RF_REC_NOISE_SIGNAL);
    CHECK_CLOSE(d.noise[0].nrmse, true_nrmse(0, 1e-5, 2), 0, 0.15);
    CHECK(!d.unsure);
}

/* Extremes about the final value (mean of the last tenth) between sign
 * changes beyond 1 % of the first, down to 5 % of it: our own reading of a
 * noiseless trace. */
static size_t extremes(const double *y, size_t n, double *amp, size_t cap)
{
    double rest = 0, a0 = 0;
    size_t k, m = 0;
    int sign = 0;
    for (k = n - n / 10; k < n; k++) rest += y[k];
    rest /= (double)(n / 10);
    for (k = 0; k < n; k++) a0 = fmax(a0, fabs(y[k] - rest));
    for (k = 0; k < n; k++) {
        double v = y[k] - rest;
        int sg = v > 0.01 * a0 ? 1 : v < -0.01 * a0 ? -1 : 0;
        if (sg && sg != sign) {
            if (m && amp[m - 1] < 0.05 * amp[0]) break;
            if (m == cap) break;
            amp[m++] = 0;
            sign = sg;
        }
        if (m && sg == sign) amp[m - 1] = fmax(amp[m - 1], fabs(v));
    }
    while (m > 1 && amp[m - 1] < 0.05 * amp[0]) m--;
    return m;
}

/* The held-out drop's decay table: the measured amplitudes are the
 * simulator's (to its noise), the final model's follow them, the bare
 * model's (damper twice the truth) fall faster; decrements ln(A_i/A_i+2). */
static void test_decay_table(void)
{
    static rf_records_diagnosis d;
    static rec_buf drop[4];   /* two to fit, the held-out one, and it without noise */
    rf_model m = quarter_car(rig.ms, rig.mu, rig.ks, 2 * rig.cs, rig.kt, 0);
    excitation x = {0, NULL};
    double amp[64];
    rf_record rec[2];
    rf_records_decay_row *rows;
    size_t r, n, i, na, nz = 0, nb = 0;
    for (r = 0; r < 4; r++) {
        double s0[2], lift = r < 3 ? 0.01 * (1.0 + 0.7 * (double)r) : 0.024;
        s0[0] = lift;
        s0[1] = lift * rig.ks / (rig.ks + rig.kt);
        make_record(&x, s0, DROP_NS, r < 3 ? 2e-5 : 0, 0, 21 + (unsigned)(r % 3), &drop[r]);
    }
    rec[0] = drop[0].r;
    rec[1] = drop[1].r;
    CHECK(rf_records_diagnose(&m, rec, 2, &drop[2].r, NULL, &d) == RF_OK);
    CHECK_CLOSE(param(&d, "cs")->value, rig.cs, 0, 0.05);
    CHECK(rf_records_decay_table(&m, &d, &drop[2].r, &rows, &n) == RF_OK);
    na = extremes(drop[3].y[0], DROP_NS, amp, 64);
    CHECK(na >= 4);
    for (i = 0; i < n; i++) {
        const rf_records_decay_row *q = &rows[i];
        if (q->output != 0) continue;
        CHECK(q->half == nz++);
        if (q->half < na && isfinite(q->amp[0])) {
            CHECK_CLOSE(q->amp[0], amp[q->half], 6e-5, 0);
            CHECK_CLOSE(q->amp[2], amp[q->half], 1e-4, 0.01);
            if (q->half + 2 < na)
                CHECK_CLOSE(q->decrement[2], log(amp[q->half] / amp[q->half + 2]), 0.02, 0);
            if (q->half >= 1) nb += q->amp[1] < 0.8 * amp[q->half];
            CHECK(q->t_s > 0 || q->half == 0);
        }
    }
    CHECK(nz >= na && nb >= 1);
    free(rows);
    drop[2].r.x0 = NULL;   /* no free decay: refused */
    CHECK(rf_records_decay_table(&m, &d, &drop[2].r, &rows, &n) == RF_EINVAL);
}

int main(void)
{
    test_drop();
    test_white_force();
    test_decay_table();
    return check_summary();
}
