/* Tests for the four-poster rig (src/rig/rig_car.c): without effects against
 * the exact linear FRF (full car with anti-roll bars and tire damping, every
 * output, heave, roll, warp and a wheel alone); with each effect at the
 * front corner of a decoupled half car (iy = ms·a·b: the front is a quarter
 * car of sprung mass ms·b/(a+b)) against the independent quarter-car rig
 * (src/rig/rig.c); a corner effect leaves the far corner linear; bad input.
 * Driven by records (rf_rig_car_drive): without effects against the exact
 * linear simulator (rf_sim_run) with a start state; fed sines, its steady
 * state against rf_rig_car_point's; a drop with body friction loses energy
 * and stops off rest where the friction can hold the suspension's force. */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/frf.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/simulate.h"

#define PI 3.14159265358979323846

/* The four-poster suites' full car with front tire damping. */
static rf_model full_car(void)
{
    rf_model m = fourposter_full_car();
    set_key(&m, RF_K_CTF, 95);
    return m;
}

static void test_linear(void)
{
    rf_model m = full_car();
    rf_system s;
    rf_frf *w;
    static const double signs[4][4] = {{1, 1, 1, 1}, {1, -1, 1, -1}, {1, -1, -1, 1}, {0, 0, 1, 0}};
    static const double freqs[] = {0.61, 1.93, 11.7};
    rf_rig_harmonics h[RF_MAX_OUTPUT];
    size_t p, i, o, no;
    rf_rig_options opt = rf_rig_options_default();
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    no = rf_system_output_count(&s);
    w = rf_frf_alloc(&s);
    for (p = 0; p < 4; p++)
        for (i = 0; i < 3; i++) {
            double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
            double big = 0;
            CHECK(rf_rig_car_point(&m, NULL, 0, &opt, freqs[i], 0.004, signs[p], h) == RF_OK);
            for (o = 0; o < no; o++) {
                rf_output out;
                rf_input in;
                double complex H = 0, hw;
                int q;
                rf_system_output(&s, o, &out);
                for (q = 0; q < 4; q++) {
                    if (signs[p][q] == 0) continue;
                    rf_system_input(&s, s.wheel[q], 0, &in);
                    rf_frf_eval(w, &in, &out, 1, freqs[i], &hw);
                    H += signs[p][q] * hw;
                }
                H *= 0.004;
                big = fmax(big, cabs(H));
                /* outputs the pattern does not move (roll under heave) are round-off */
                if (cabs(H) < 1e-9) { CHECK(h[o].amp < 1e-9); continue; }
                CHECK_CLOSE(h[o].amp, cabs(H), 1e-12, 2e-4);
                CHECK_CLOSE(remainder(h[o].phase_deg - carg(H) * 180 / PI, 360.0), 0, 0.02, 0);
                CHECK(h[o].h2_amp < 1e-6 * cabs(H) + 1e-15 && fabs(h[o].mean) < 1e-6 * cabs(H) + 1e-15);
            }
            (void)x;
            CHECK(big > 0);
        }
    rf_frf_free(w);
}

/* A half car whose front and rear are decoupled, and its front as a quarter car. */
static void decoupled(rf_model *half, rf_model *quarter)
{
    double ms = 612, a = 1.07, b = 1.38;
    memset(half, 0, sizeof *half);
    half->kind = RF_HALF;
    set_key(half, RF_K_MS, ms); set_key(half, RF_K_IY, ms * a * b); set_key(half, RF_K_A, a);
    set_key(half, RF_K_B, b); set_key(half, RF_K_MUF, 39); set_key(half, RF_K_MUR, 35);
    set_key(half, RF_K_KSF, 18700); set_key(half, RF_K_KSR, 16900); set_key(half, RF_K_CSF, 1230);
    set_key(half, RF_K_CSR, 1100); set_key(half, RF_K_KTF, 183000); set_key(half, RF_K_KTR, 178000);
    *quarter = quarter_car(ms * b / (a + b), 39, 18700, 1230, 183000, 0);
}

static void test_vs_quarter(void)
{
    rf_model h, q;
    rf_rig_options opt = rf_rig_options_default();
    static const double sign[RF_MAX_WHEEL] = {1, 0};
    struct {
        rf_corner_kind kind;
        double p0, p1, f, A;
    } cases[] = {
        {RF_CORNER_FRICTION_SUSP, 55, 0, 1.37, 0.004},
        {RF_CORNER_FRICTION_SUSP, 55, 0, 6.1, 0.003},
        {RF_CORNER_FRICTION_BODY, 48, 0, 0.83, 0.006},
        {RF_CORNER_FRICTION_BODY, 48, 0, 2.9, 0.004},
        {RF_CORNER_DAMPER_ASYM, 610, 2170, 1.9, 0.005},
        {RF_CORNER_DAMPER_TOPMOUNT, 9.3e4, 0, 9.7, 0.003},
        {RF_CORNER_TIRE_LIFTOFF, NAN, 0, 11.3, 0.012},
        {RF_CORNER_TIRE_STIFFENING, 4.1e9, 0, 10.4, 0.006},
    };
    size_t c;
    decoupled(&h, &q);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rf_corner_effect fx = {cases[c].kind, 0, {cases[c].p0, cases[c].p1}};
        rf_rig_effects qe = rf_rig_effects_none();
        rf_rig_harmonics hh[RF_MAX_OUTPUT], qh[RF_RIG_NOUT];
        rf_system s;
        static const char *const names[] = {"zu_f", "zu_f_acc", "travel_f", "tire_force_f"};
        static const int qi[] = {RF_RIG_ZU, RF_RIG_ZU_ACC, RF_RIG_TRAVEL, RF_RIG_TIRE_FORCE};
        rf_status s1, s2;
        int k;
        switch (cases[c].kind) {
        case RF_CORNER_FRICTION_SUSP: qe.friction_susp_n = cases[c].p0; break;
        case RF_CORNER_FRICTION_BODY: qe.friction_body_n = cases[c].p0; break;
        case RF_CORNER_DAMPER_ASYM: qe.c_comp = cases[c].p0; qe.c_reb = cases[c].p1; break;
        case RF_CORNER_DAMPER_TOPMOUNT: qe.kb = cases[c].p0; break;
        case RF_CORNER_TIRE_LIFTOFF: qe.static_load_n = (q.v[RF_K_MS] + q.v[RF_K_MU]) * RF_G; break;
        default: qe.k3 = cases[c].p0; break;
        }
        s1 = rf_rig_car_point(&h, &fx, 1, &opt, cases[c].f, cases[c].A, sign, hh);
        s2 = rf_rig_point(&q, &qe, &opt, cases[c].f, cases[c].A, qh);
        CHECK(s1 == RF_OK && s2 == RF_OK);
        rf_system_assemble(&h, &s);
        for (k = 0; k < 4; k++) {
            rf_output o;
            size_t idx = 0, i;
            for (i = 0; i < rf_system_output_count(&s); i++) {
                rf_system_output(&s, i, &o);
                if (strcmp(o.name, names[k]) == 0) idx = i;
            }
            const rf_rig_harmonics *a = &hh[idx], *b = &qh[qi[k]];
            int ok = CHECK_CLOSE(a->amp, b->amp, 0, 2e-3);
            ok &= CHECK_CLOSE(remainder(a->phase_deg - b->phase_deg, 360.0), 0, 0.2, 0);
            ok &= CHECK_CLOSE(a->h2_amp, b->h2_amp, 2e-3 * b->amp, 0.02);
            ok &= CHECK_CLOSE(a->h3_amp, b->h3_amp, 2e-3 * b->amp, 0.02);
            ok &= CHECK_CLOSE(a->mean, b->mean, 2e-3 * b->amp, 0.02);
            if (!ok)
                fprintf(stderr, "  case %zu %s %s: car %g %g %g %g %g, quarter %g %g %g %g %g\n", c,
                        rf_corner_kind_name(cases[c].kind), names[k], a->amp, a->phase_deg,
                        a->mean, a->h2_amp, a->h3_amp, b->amp, b->phase_deg, b->mean, b->h2_amp,
                        b->h3_amp);
        }
    }
}

/* Friction at the front of the decoupled half car, the rear pad alone:
 * the rear stays linear (the frictional front body point does not move). */
static void test_far_corner(void)
{
    rf_model h, q;
    rf_system s;
    rf_frf *w;
    rf_rig_harmonics out[RF_MAX_OUTPUT];
    rf_corner_effect fx = {RF_CORNER_FRICTION_SUSP, 0, {70, 0}};
    static const double rear[RF_MAX_WHEEL] = {0, 1};
    rf_input in;
    size_t o;
    decoupled(&h, &q);
    rf_system_assemble(&h, &s);
    w = rf_frf_alloc(&s);
    rf_system_input(&s, "r", 0, &in);
    CHECK(rf_rig_car_point(&h, &fx, 1, NULL, 1.7, 0.005, rear, out) == RF_OK);
    for (o = 0; o < rf_system_output_count(&s); o++) {
        rf_output op;
        double complex H;
        rf_system_output(&s, o, &op);
        rf_frf_eval(w, &in, &op, 1, 1.7, &H);
        CHECK_CLOSE(out[o].amp, 0.005 * cabs(H), 1e-12, 2e-4);
        CHECK(out[o].h2_amp <= 1e-6 * out[o].amp + 1e-12);
    }
    rf_frf_free(w);
}

static void test_bad(void)
{
    rf_model h, q;
    rf_rig_harmonics out[RF_MAX_OUTPUT];
    static const double sign[RF_MAX_WHEEL] = {1, 1};
    rf_corner_effect bad_wheel = {RF_CORNER_FRICTION_SUSP, 2, {10, 0}};
    rf_corner_effect neg = {RF_CORNER_FRICTION_BODY, 0, {-1, 0}};
    rf_corner_effect kb0 = {RF_CORNER_DAMPER_TOPMOUNT, 1, {0, 0}};
    rf_corner_effect two[2] = {{RF_CORNER_DAMPER_ASYM, 1, {500, 900}}, {RF_CORNER_DAMPER_ASYM, 1, {600, 900}}};
    decoupled(&h, &q);
    CHECK(rf_rig_car_point(&q, NULL, 0, NULL, 1, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, &bad_wheel, 1, NULL, 1, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, &neg, 1, NULL, 1, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, &kb0, 1, NULL, 1, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, two, 2, NULL, 1, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, NULL, 0, NULL, 2000, 0.003, sign, out) == RF_EINVAL);
    CHECK(rf_rig_car_point(&h, NULL, 0, NULL, 1, -0.003, sign, out) == RF_EINVAL);
    CHECK(strcmp(rf_corner_kind_name(RF_CORNER_TIRE_LIFTOFF), "tire_liftoff") == 0);
    CHECK(rf_corner_kind_name(RF_CORNER_KIND_COUNT) == NULL);
}

/* Smooth pad w at time t: three sines, different per pad. */
static double pad_signal(size_t w, double t)
{
    double z = 0, fw = (double)w;
    z += 0.003 * sin(2 * PI * (0.9 + 0.3 * fw) * t + 0.4 * fw);
    z += 0.0015 * sin(2 * PI * (4.3 - 0.5 * fw) * t + 1.1);
    z += 0.0004 * sin(2 * PI * (13.1 + 0.7 * fw) * t - 0.3 * fw);
    return z;
}

/* Progress calls: n[0] counts them, SIZE_MAX from the first that is out of
 * order (done not the count so far + 1) or names a total other than n[1]. */
static void count_samples(void *ctx, size_t done, size_t total)
{
    size_t *n = ctx;
    n[0] = n[0] != SIZE_MAX && done == n[0] + 1 && total == n[1] ? done : SIZE_MAX;
}

static void test_drive_linear(void)
{
    rf_model m = full_car();
    rf_system s;
    rf_sim_plan plan;
    rf_output outs[RF_MAX_OUTPUT];
    enum { NS = 1500 };
    static double zr[RF_MAX_WHEEL][NS], yr[RF_MAX_OUTPUT * NS], yl[RF_MAX_OUTPUT * NS];
    const double *u[RF_MAX_WHEEL];
    double x0[RF_MAX_DOF] = {0.004, -0.002, 0.003, 0.001, -0.001, 0.0005, 0.002};
    double v0[RF_MAX_DOF] = {0.02, 0.01, -0.015, 0.03, -0.02, 0.01, 0.04};
    double dt = 0.002;
    rf_rig_car_record rec;
    rf_rig_options opt = rf_rig_options_default();
    rf_rig_info info;
    size_t w, k, q, no;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    no = rf_system_output_count(&s);
    for (q = 0; q < no; q++) rf_system_output(&s, q, &outs[q]);
    memset(&rec, 0, sizeof rec);
    for (w = 0; w < s.nw; w++) {
        for (k = 0; k < NS; k++) zr[w][k] = pad_signal(w, (double)k * dt);
        u[w] = rec.zr[w] = zr[w];
    }
    rec.ns = NS;
    rec.dt_s = dt;
    rec.x0 = x0;
    rec.v0 = v0;
    opt.steps_per_mode = 400;
    CHECK(rf_rig_car_drive(&m, NULL, 0, &opt, &rec, yr, &info) == RF_OK);
    CHECK(info.steps_per_cycle >= 2 && info.events == 0);
    CHECK(rf_sim_plan_make(&s, NULL, dt, &plan) == RF_OK);
    CHECK(rf_sim_run(&plan, &s, u, NULL, x0, v0, NS, outs, no, yl) == RF_OK);
    for (q = 0; q < no; q++) {
        double big = 0, err = 0;
        for (k = 0; k < NS; k++) {
            big = fmax(big, fabs(yl[q * NS + k]));
            err = fmax(err, fabs(yr[q * NS + k] - yl[q * NS + k]));
        }
        if (!CHECK(big > 0 && err <= 1e-8 * big))
            fprintf(stderr, "  %s: err %g of %g\n", outs[q].name, err, big);
    }
    {   /* progress: once per sample, in order, and the outputs unchanged */
        size_t n[2] = {0, NS};
        opt.progress = count_samples;
        opt.progress_ctx = n;
        CHECK(rf_rig_car_drive(&m, NULL, 0, &opt, &rec, yl, NULL) == RF_OK);
        CHECK(n[0] == NS);
        CHECK(memcmp(yl, yr, no * NS * sizeof *yr) == 0);
    }
}

/* The fundamental of samples y[0..n) over whole cycles of n samples. */
static double complex fundamental(const double *y, size_t n)
{
    double complex h = 0;
    size_t k;
    for (k = 0; k < n; k++) h += y[k] * cexp(-I * 2 * PI * (double)k / (double)n);
    return h * 2.0 / (double)n;
}

static void test_drive_vs_point(void)
{
    rf_model m = full_car();
    rf_system s;
    enum { PER = 400, CYC = 26, NS = PER * CYC + 1 };
    static double zr[RF_MAX_WHEEL][NS], y[RF_MAX_OUTPUT * NS];
    static const double heave[RF_MAX_WHEEL] = {1, 1, 1, 1};
    rf_corner_effect fx[2] = {{RF_CORNER_FRICTION_SUSP, 2, {60, 0}},
                              {RF_CORNER_DAMPER_ASYM, 1, {900, 2600}}};
    rf_rig_harmonics h[RF_MAX_OUTPUT];
    rf_rig_car_record rec;
    rf_rig_info info;
    rf_rig_options opt = rf_rig_options_default();
    double f = 2.3, A = 0.004;
    size_t w, k, q, no;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    no = rf_system_output_count(&s);
    memset(&rec, 0, sizeof rec);
    for (w = 0; w < s.nw; w++) {
        for (k = 0; k < NS; k++) zr[w][k] = A * sin(2 * PI * (double)k / PER);
        rec.zr[w] = zr[w];
    }
    rec.ns = NS;
    rec.dt_s = 1 / (f * PER);
    opt.steps_per_cycle_min = PER;   /* both on the same grid, one step per sample */
    CHECK(rf_rig_car_point(&m, fx, 2, &opt, f, A, heave, h) == RF_OK);
    CHECK(rf_rig_car_drive(&m, fx, 2, &opt, &rec, y, &info) == RF_OK);
    CHECK(info.steps_per_cycle == 1);
    CHECK(info.events > 4 * CYC);   /* the damper switches and the friction sticks */
    for (q = 0; q < no; q++) {
        rf_output o;
        double complex H = 0;
        const double *yq = y + q * NS + (NS - 1 - 3 * PER);
        size_t c;
        int ok;
        rf_system_output(&s, q, &o);
        for (c = 0; c < 3; c++) H += fundamental(yq + c * PER, PER) / 3;
        if (h[q].amp < 1e-6 * A) continue;   /* roll under heave */
        ok = CHECK_CLOSE(cabs(H), h[q].amp, 0, 1e-4);
        ok &= CHECK_CLOSE(remainder(carg(H * I) * 180 / PI - h[q].phase_deg, 360.0), 0, 0.005, 0);
        if (!ok)
            fprintf(stderr, "  %s: drive %g %g, point %g %g\n", o.name, cabs(H),
                    carg(H * I) * 180 / PI, h[q].amp, h[q].phase_deg);
    }
}

/* A half car lifted 30 mm and let go on still pads, body friction at both
 * corners: the energy ½vᵀMv + ½xᵀKx falls, the body stops off its rest
 * position, each wheel settles where its suspension force ks·kt/(ks + kt)·zb
 * on the held body point is at most that corner's friction. */
static void test_drop(void)
{
    rf_model h, q;
    rf_system s;
    enum { NS = 8001 };
    static double y[RF_MAX_OUTPUT * NS];
    double dt = 0.0005, x0[RF_MAX_DOF] = {0.03, 0, 0.0, 0.0}, F = 140, e_prev = INFINITY, e0 = 0;
    rf_corner_effect fx[2] = {{RF_CORNER_FRICTION_BODY, 0, {F, 0}}, {RF_CORNER_FRICTION_BODY, 1, {F, 0}}};
    rf_rig_car_record rec;
    rf_rig_info info;
    size_t k, i, j, n;
    int rising = 0;
    decoupled(&h, &q);
    set_key(&h, RF_K_IY, 700);   /* coupled front and rear */
    CHECK(rf_system_assemble(&h, &s) == RF_OK);
    n = s.n;
    for (i = 0; i < n; i++) {   /* outputs 0..n-1 are the DOFs */
        rf_output o;
        rf_system_output(&s, i, &o);
        for (j = 0; j < n; j++) CHECK(o.deriv == 0 && o.ck[j] == (i == j) && o.cc[j] == 0);
    }
    memset(&rec, 0, sizeof rec);
    rec.ns = NS;
    rec.dt_s = dt;
    rec.x0 = x0;
    CHECK(rf_rig_car_drive(&h, fx, 2, NULL, &rec, y, &info) == RF_OK);
    CHECK(info.events > 0);
    for (k = 1; k + 1 < NS; k += 20) {   /* energy, velocities by central differences */
        double x[RF_MAX_DOF], v[RF_MAX_DOF], e = 0;
        for (i = 0; i < n; i++) {
            x[i] = y[i * NS + k];
            v[i] = (y[i * NS + k + 1] - y[i * NS + k - 1]) / (2 * dt);
        }
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) e += 0.5 * (s.m[i * n + j] * v[i] * v[j] + s.k[i * n + j] * x[i] * x[j]);
        if (k == 1) e0 = e;
        rising |= e > e_prev + 1e-4 * e0;
        e_prev = e;
    }
    CHECK(!rising && e_prev < 0.5 * e0);
    {
        double zb[2], ks[2] = {h.v[RF_K_KSF], h.v[RF_K_KSR]}, kt[2] = {h.v[RF_K_KTF], h.v[RF_K_KTR]};
        double arm[2] = {h.v[RF_K_A], -h.v[RF_K_B]};
        size_t last = NS - 1, w;
        for (w = 0; w < 2; w++) {
            double hold;
            zb[w] = y[last] + arm[w] * y[NS + last];   /* z + x·pitch (system.h) */
            hold = ks[w] * kt[w] / (ks[w] + kt[w]) * fabs(zb[w]);
            CHECK(fabs(zb[w]) > 1e-4 && hold <= F * (1 + 1e-3));
            CHECK_CLOSE(y[(2 + w) * NS + last], ks[w] * zb[w] / (ks[w] + kt[w]), 1e-7, 0);
            /* the body point holds still over the last second */
            CHECK(fabs(y[last] - y[last - 2000]) < 1e-12 && fabs(y[NS + last] - y[NS + last - 2000]) < 1e-12);
        }
    }
}

static void test_drive_bad(void)
{
    rf_model h, q;
    double zr[3] = {0, 0.001, NAN}, y[RF_MAX_OUTPUT * 3], bad[RF_MAX_DOF] = {INFINITY, 0, 0, 0};
    rf_rig_car_record rec;
    decoupled(&h, &q);
    memset(&rec, 0, sizeof rec);
    rec.ns = 3;
    rec.dt_s = 0.01;
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, y, NULL) == RF_OK);
    CHECK(rf_rig_car_drive(&q, NULL, 0, NULL, &rec, y, NULL) == RF_EINVAL);
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, NULL, y, NULL) == RF_EINVAL);
    rec.zr[1] = zr;
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, y, NULL) == RF_EINVAL);
    rec.zr[1] = NULL;
    rec.x0 = bad;
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, y, NULL) == RF_EINVAL);
    rec.x0 = NULL;
    rec.ns = 1;
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, y, NULL) == RF_EINVAL);
    rec.ns = 3;
    rec.dt_s = 0;
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, y, NULL) == RF_EINVAL);
    rec.dt_s = 1e6;
    rec.ns = 3000;   /* more than RF_RIG_DRIVE_MAX_STEPS steps */
    CHECK(rf_rig_car_drive(&h, NULL, 0, NULL, &rec, NULL, NULL) == RF_EINVAL);
}

int main(void)
{
    test_linear();
    test_vs_quarter();
    test_far_corner();
    test_bad();
    test_drive_linear();
    test_drive_vs_point();
    test_drop();
    test_drive_bad();
    return check_summary();
}
