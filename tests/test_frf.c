/* Engine tests: assembly, matrix FRF against the closed forms, limits,
 * symmetry, force inputs. */
#include <math.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "check.h"
#include "vehicle.h"
#include "ridefrf/closed.h"
#include "ridefrf/frf.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ull;
static double urand(double lo, double hi)   /* xorshift64*, fixed seed */
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return lo + (hi - lo) * (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}



static rf_model full(double a, double b, double tf, double tr, double karbf, double karbr)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_FULL;
    set_key(&m, RF_K_MS, 1385.4); set_key(&m, RF_K_IX, 462.7); set_key(&m, RF_K_IY, 2143.9);
    set_key(&m, RF_K_A, a); set_key(&m, RF_K_B, b); set_key(&m, RF_K_TF, tf); set_key(&m, RF_K_TR, tr);
    set_key(&m, RF_K_MUF, 41.5); set_key(&m, RF_K_MUR, 38.2);
    set_key(&m, RF_K_KSF, 28150); set_key(&m, RF_K_KSR, 24385); set_key(&m, RF_K_CSF, 1730);
    set_key(&m, RF_K_CSR, 1490); set_key(&m, RF_K_KTF, 201350); set_key(&m, RF_K_KTR, 198720);
    set_key(&m, RF_K_CTF, 95); set_key(&m, RF_K_CTR, 80);
    set_key(&m, RF_K_KARBF, karbf); set_key(&m, RF_K_KARBR, karbr);
    return m;
}

static double crel(double complex got, double complex want)
{
    return cabs(got - want) / cabs(want);
}

static void eval_names(const rf_system *s, const char *input, double speed, const char **names,
                       size_t n, double f, double complex *h)
{
    rf_output o[16];
    rf_input in;
    size_t i;
    rf_frf *w = rf_frf_alloc(s);
    CHECK(rf_system_input(s, input, speed, &in) == RF_OK);
    for (i = 0; i < n; i++) CHECK(rf_system_output_find(s, names[i], &o[i]) == RF_OK);
    rf_frf_eval(w, &in, o, n, f, h);
    rf_frf_free(w);
}

/* Closed form equals the matrix FRF on random quarter cars, every output. */
static void test_closed_vs_matrix(void)
{
    static const char *names[] = {"zs", "zu", "zs_acc", "zu_acc", "travel", "tire_force"};
    int t, worst_ok = 1;
    for (t = 0; t < 200; t++) {
        rf_model m = quarter_car(urand(150, 900), urand(20, 120), urand(8e3, 6e4), urand(200, 5e3),
                             urand(1e5, 4e5), t % 3 ? urand(0, 800) : 0);
        rf_system s;
        double f = exp(urand(log(0.05), log(200)));
        double complex h[6];
        CHECK(rf_system_assemble(&m, &s) == RF_OK);
        eval_names(&s, "road", 0, names, 6, f, h);
        rf_closed c = rf_closed_quarter(&m, f);
        double complex want[6] = {c.ts, c.tu, c.ts_acc, c.tu_acc, c.travel, c.tire_force};
        for (int k = 0; k < 6; k++)
            if (!(crel(h[k], want[k]) < 1e-10)) {
                worst_ok = 0;
                fprintf(stderr, "closed vs matrix: %s at %g Hz rel %g\n", names[k], f,
                        crel(h[k], want[k]));
            }
    }
    CHECK(worst_ok);
}

/* 0 Hz: every DOF follows a unit heave; travel and tire force vanish. */
static void test_static_gain(void)
{
    rf_model q = quarter_car(329, 31, 23622, 2000, 212108, 207);
    rf_model fm = full(1.185, 1.465, 1.52, 1.49, 21000, 9000);
    rf_system s;
    rf_frf *w;
    double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
    size_t i, q_;

    CHECK(rf_system_assemble(&q, &s) == RF_OK);
    w = rf_frf_alloc(&s);
    rf_frf_dofs(w, 0.0, x);
    CHECK_CLOSE(creal(x[0]), 1.0, 1e-14, 0); CHECK_CLOSE(creal(x[1]), 1.0, 1e-14, 0);
    rf_frf_free(w);

    CHECK(rf_system_assemble(&fm, &s) == RF_OK);
    w = rf_frf_alloc(&s);
    rf_frf_dofs(w, 0.0, x);
    for (i = 0; i < s.n; i++) {   /* sum of the four wheel inputs = unit heave */
        double complex sum = 0;
        for (q_ = 0; q_ < s.nw; q_++) sum += x[i * s.nw + q_];
        CHECK_CLOSE(creal(sum), (i == 1 || i == 2) ? 0.0 : 1.0, 1e-12, 0);
        CHECK_CLOSE(cimag(sum), 0.0, 1e-12, 0);
    }
    rf_frf_free(w);
}

/* Quarter-car asymptotes: Ts ~ (cs s + ks) kt / (ms mu s^4) → cs kt /(ms mu ω³),
 * Tu ~ kt / (mu s²) for ct = 0. */
static void test_high_frequency(void)
{
    rf_model m = quarter_car(240, 43, 12000, 950, 200000, 0);
    double f = 3e3, om = 2 * 3.14159265358979323846 * f;
    rf_closed c = rf_closed_quarter(&m, f);
    CHECK_CLOSE(cabs(c.ts), 950.0 * 200000 / (240.0 * 43 * om * om * om), 0, 2e-3);
    CHECK_CLOSE(cabs(c.tu), 200000 / (43.0 * om * om), 0, 2e-3);
    CHECK_CLOSE(cabs(c.tire_force), 200000.0, 0, 2e-3);  /* wheel stands still */
}

/* Symmetric full car: equal left/right inputs excite no roll; a = b with
 * equal axles: heave input excites no pitch on the half car. */
static void test_symmetry(void)
{
    rf_model fm = full(1.3, 1.3, 1.5, 1.5, 15000, 15000);
    rf_system s;
    static const char *out[] = {"roll", "roll_acc", "z"};
    double complex h[3];
    double f;
    fm.v[RF_K_MUR] = fm.v[RF_K_MUF]; fm.v[RF_K_KSR] = fm.v[RF_K_KSF];
    fm.v[RF_K_CSR] = fm.v[RF_K_CSF]; fm.v[RF_K_KTR] = fm.v[RF_K_KTF]; fm.v[RF_K_CTR] = fm.v[RF_K_CTF];
    CHECK(rf_system_assemble(&fm, &s) == RF_OK);
    for (f = 0.3; f < 60; f *= 1.7) {
        eval_names(&s, "road", 13.9, out, 3, f, h);
        CHECK(cabs(h[0]) < 1e-13 * cabs(h[2]));
    }
    /* half car a = b, equal axles: both wheels in phase -> no pitch */
    rf_model hm;
    memset(&hm, 0, sizeof hm);
    hm.kind = RF_HALF;
    set_key(&hm, RF_K_MS, 690); set_key(&hm, RF_K_IY, 1222); set_key(&hm, RF_K_A, 1.3); set_key(&hm, RF_K_B, 1.3);
    set_key(&hm, RF_K_MUF, 40); set_key(&hm, RF_K_MUR, 40); set_key(&hm, RF_K_KSF, 18000);
    set_key(&hm, RF_K_KSR, 18000); set_key(&hm, RF_K_CSF, 1200); set_key(&hm, RF_K_CSR, 1200);
    set_key(&hm, RF_K_KTF, 180000); set_key(&hm, RF_K_KTR, 180000);
    CHECK(rf_system_assemble(&hm, &s) == RF_OK);
    {
        rf_frf *w = rf_frf_alloc(&s);
        double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
        rf_frf_dofs(w, 1.37, x);
        CHECK(cabs(x[1 * 2 + 0] + x[1 * 2 + 1]) < 1e-14 * cabs(x[0]));
        /* reciprocity of the symmetric dynamic stiffness: force on z → pitch
         * equals moment on pitch → z */
        rf_input fz, fp;
        rf_output oz, op;
        double complex a1, a2;
        rf_system_input(&s, "force:z", 0, &fz);
        rf_system_input(&s, "force:pitch", 0, &fp);
        rf_system_output_find(&s, "pitch", &op);
        rf_system_output_find(&s, "z", &oz);
        hm.v[RF_K_A] = 1.1; /* break the symmetry first */
        rf_system_assemble(&hm, &s);
        rf_frf_free(w);
        w = rf_frf_alloc(&s);
        rf_frf_eval(w, &fz, &op, 1, 2.2, &a1);
        rf_frf_eval(w, &fp, &oz, 1, 2.2, &a2);
        CHECK(cabs(a1) > 1e-9);
        CHECK(crel(a1, a2) < 1e-12);
        rf_frf_free(w);
    }
}

/* A wheel's road input on a half car delayed by (a+b)/V: 'road' equals
 * f + r·exp(−jω(a+b)/V). */
static void test_wheelbase_delay(void)
{
    rf_model hm;
    rf_system s;
    static const char *out[] = {"z", "pitch", "tire_force_r"};
    double complex hf[3], hr[3], hroad[3];
    double f = 2.385, V = 13.7;
    memset(&hm, 0, sizeof hm);
    hm.kind = RF_HALF;
    set_key(&hm, RF_K_MS, 690); set_key(&hm, RF_K_IY, 1222); set_key(&hm, RF_K_A, 1.3); set_key(&hm, RF_K_B, 1.5);
    set_key(&hm, RF_K_MUF, 40); set_key(&hm, RF_K_MUR, 45); set_key(&hm, RF_K_KSF, 18000);
    set_key(&hm, RF_K_KSR, 22000); set_key(&hm, RF_K_CSF, 1200); set_key(&hm, RF_K_CSR, 1000);
    set_key(&hm, RF_K_KTF, 180000); set_key(&hm, RF_K_KTR, 190000);
    CHECK(rf_system_assemble(&hm, &s) == RF_OK);
    eval_names(&s, "f", 0, out, 3, f, hf);
    eval_names(&s, "r", 0, out, 3, f, hr);
    eval_names(&s, "road", V, out, 3, f, hroad);
    double complex d = cexp(CMPLX(0, -2 * 3.14159265358979323846 * f * 2.8 / V));
    for (int k = 0; k < 3; k++) CHECK(crel(hroad[k], hf[k] + d * hr[k]) < 1e-13);
    rf_input in;
    CHECK(rf_system_input(&s, "road", 0, &in) == RF_EINVAL);   /* needs a speed */
    CHECK(rf_system_input(&s, "fl", 10, &in) == RF_EINVAL);
    CHECK(rf_system_input(&s, "force:zs", 10, &in) == RF_EINVAL);
}

/* An anti-roll bar changes nothing for an in-phase (heave) input. */
static void test_antiroll_heave(void)
{
    rf_model a0 = full(1.185, 1.465, 1.52, 1.49, 0, 0), a1 = a0;
    rf_system s0, s1;
    static const char *out[] = {"z", "pitch", "travel_fl", "roll"};
    double complex h0[4], h1[4];
    set_key(&a1, RF_K_KARBF, 30000); set_key(&a1, RF_K_KARBR, 12000);
    rf_system_assemble(&a0, &s0);
    rf_system_assemble(&a1, &s1);
    eval_names(&s0, "road", 20, out, 3, 1.7, h0);
    eval_names(&s1, "road", 20, out, 3, 1.7, h1);
    for (int k = 0; k < 3; k++) CHECK(crel(h1[k], h0[k]) < 1e-13);
    /* but a one-wheel input rolls the body less with the bar */
    eval_names(&s0, "fl", 0, out, 4, 1.7, h0);
    eval_names(&s1, "fl", 0, out, 4, 1.7, h1);
    CHECK(cabs(h1[3]) < cabs(h0[3]));
}

/* Undamped quarter car exactly at a resonance is reported singular (NaN). */
static void test_singular(void)
{
    rf_model m = quarter_car(1, 1, 1, 0, 1, 0);   /* ω² = (3 ± √5)/2 */
    rf_system s;
    rf_frf *w;
    double complex x[2];
    rf_system_assemble(&m, &s);
    w = rf_frf_alloc(&s);
    /* at ω = 1 the dynamic stiffness [[0,-1],[-1,1]] is regular */
    CHECK(rf_frf_dofs(w, 1 / (2 * 3.14159265358979323846), x) == RF_OK);
    CHECK_CLOSE(creal(x[0]), -1.0, 1e-14, 0);
    rf_frf_free(w);
    m = quarter_car(1, 1, 2, 0, 2, 0);   /* K − ω²M = [[0,-2],[-2,2]] at ω² = 2 */
    rf_system_assemble(&m, &s);
    m.v[RF_K_KS] = 1; m.v[RF_K_KT] = 1;
    s.k[0] = 1; s.k[1] = 0; s.k[2] = 0; s.k[3] = 1;  /* two uncoupled unit oscillators */
    w = rf_frf_alloc(&s);
    CHECK(rf_frf_dofs(w, 1 / (2 * 3.14159265358979323846), x) != RF_OK);
    rf_frf_free(w);
}

/* The actuator input (a unit force between the body point above a wheel and
 * the wheel): the quarter car against its 2x2 dynamic stiffness solved by
 * hand, static limits, superposition of force:DOF inputs, reciprocity
 * (travel_i per actuator_j equals travel_j per actuator_i: M, C, K are
 * symmetric and the actuator's force vector is the travel row), and the
 * batch engine equal to the per-frequency one. */
static void test_actuator(void)
{
    int t;
    for (t = 0; t < 50; t++) {
        double ms = urand(150, 900), mu = urand(20, 120), ks = urand(8e3, 6e4);
        double cs = urand(200, 5e3), kt = urand(1e5, 4e5), ct = urand(0, 300);
        double f = exp(urand(log(0.05), log(80))), w = 2 * 3.14159265358979323846 * f;
        rf_model m = quarter_car(ms, mu, ks, cs, kt, ct);
        rf_system s;
        static const char *names[] = {"zs", "zu", "travel", "tire_force"};
        double complex h[4], zsp = ks + I * w * cs, d11, d22, det, xs, xu;
        rf_system_assemble(&m, &s);
        eval_names(&s, "actuator", 0, names, 4, f, h);
        d11 = zsp - w * w * ms;
        d22 = zsp + kt + I * w * ct - w * w * mu;
        det = d11 * d22 - zsp * zsp;
        xs = (d22 * 1.0 + zsp * -1.0) / det;   /* RHS (+1 body, -1 wheel) */
        xu = (zsp * 1.0 + d11 * -1.0) / det;
        CHECK(crel(h[0], xs) < 1e-11);
        CHECK(crel(h[1], xu) < 1e-11);
        CHECK(crel(h[2], xs - xu) < 1e-11);
        CHECK(crel(h[3], -(kt + I * w * ct) * xu) < 1e-11);
        eval_names(&s, "actuator", 0, names, 4, 1e-7, h);   /* static: zs = 1/ks, zu = 0 */
        CHECK_CLOSE(cabs(h[0]), 1 / ks, 0, 1e-9);
        CHECK(cabs(h[1]) < 1e-9 / ks);
    }
    {
        rf_model m = full(1.21, 1.53, 1.52, 1.49, 1.2e4, 6e3);
        rf_system s;
        static const char *trav[] = {"travel_fl", "travel_fr", "travel_rl", "travel_rr"};
        static const char *act[] = {"actuator_fl", "actuator_fr", "actuator_rl", "actuator_rr"};
        static const char *all[] = {"z", "pitch", "roll", "zu_fl", "zu_rr", "z_acc", "travel_rl",
                                    "tire_force_fr"};
        double complex h[4][4], a[8], sup[8], tmp[8];
        rf_output o[8];
        rf_input in;
        double fs[37];
        double complex hb[37 * 8];
        size_t i, j, k, nb = 3;
        rf_frf *w;
        rf_system_assemble(&m, &s);
        for (i = 0; i < 4; i++) eval_names(&s, act[i], 0, trav, 4, 3.7, h[i]);
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) CHECK(crel(h[i][j], h[j][i]) < 1e-11);
        CHECK(rf_system_input(&s, "actuator", 0, &in) == RF_EINVAL);
        CHECK(rf_system_input(&s, "actuator_f", 0, &in) == RF_EINVAL);
        for (k = 0; k < 4; k++) {   /* superposition: g_k = (1, x, y) on the body, -1 on zu_k */
            const char *body[] = {"force:z", "force:pitch", "force:roll"};
            char zu[32];
            double g[3] = {1, s.wheel_x[k], s.wheel_y[k]};
            eval_names(&s, act[k], 0, all, 8, 2.9, a);
            for (j = 0; j < 8; j++) sup[j] = 0;
            for (i = 0; i < nb; i++) {
                eval_names(&s, body[i], 0, all, 8, 2.9, tmp);
                for (j = 0; j < 8; j++) sup[j] += g[i] * tmp[j];
            }
            snprintf(zu, sizeof zu, "force:zu_%s", s.wheel[k]);
            eval_names(&s, zu, 0, all, 8, 2.9, tmp);
            for (j = 0; j < 8; j++) CHECK(crel(a[j], sup[j] - tmp[j]) < 1e-10);
        }
        for (i = 0; i < 37; i++) fs[i] = 0.05 * pow(1.25, (double)i);
        CHECK(rf_system_input(&s, "actuator_rr", 0, &in) == RF_OK);
        for (j = 0; j < 8; j++) CHECK(rf_system_output_find(&s, all[j], &o[j]) == RF_OK);
        w = rf_frf_alloc(&s);
        CHECK(rf_frf_batch_eval(w, &in, o, 8, fs, 37, hb, NULL) == RF_OK);
        for (i = 0; i < 37; i++) {
            rf_frf_eval(w, &in, o, 8, fs[i], a);
            for (j = 0; j < 8; j++) CHECK(crel(hb[i * 8 + j], a[j]) < 1e-11);
        }
        rf_frf_free(w);
    }
}

int main(void)
{
    test_closed_vs_matrix();
    test_static_gain();
    test_high_frequency();
    test_symmetry();
    test_wheelbase_delay();
    test_antiroll_heave();
    test_singular();
    test_actuator();
    return check_summary();
}
