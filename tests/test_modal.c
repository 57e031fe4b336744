/* Modal analysis against closed forms and published values. */
#include <math.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/modal.h"

#define PI 3.14159265358979323846


static size_t modes_of(rf_model *m, rf_mode *md, int shapes)
{
    rf_system s;
    size_t n = 0;
    CHECK(rf_system_assemble(m, &s) == RF_OK);
    CHECK(rf_modal_analyze(&s, shapes, md, &n) == RF_OK);
    return n;
}

static rf_model quarter(double ms, double mu, double ks, double cs, double kt)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    set_key(&m, RF_K_MS, ms); set_key(&m, RF_K_MU, mu); set_key(&m, RF_K_KS, ks);
    set_key(&m, RF_K_CS, cs); set_key(&m, RF_K_KT, kt); set_key(&m, RF_K_CT, 0);
    return m;
}

/* Undamped 2-DOF: ms mu w^4 − (ms(ks+kt) + mu ks) w^2 + ks kt = 0. */
static void test_undamped_2dof(void)
{
    double ms = 329, mu = 31, ks = 23622, kt = 212108;
    rf_model m = quarter(ms, mu, ks, 0, kt);
    rf_mode md[RF_MAX_MODE];
    double b = ms * (ks + kt) + mu * ks, disc = sqrt(b * b - 4 * ms * mu * ks * kt);
    double w1 = sqrt((b - disc) / (2 * ms * mu)), w2 = sqrt((b + disc) / (2 * ms * mu));
    CHECK(modes_of(&m, md, 1) == 2);
    CHECK_CLOSE(md[0].fn_hz, w1 / (2 * PI), 0, 1e-12);
    CHECK_CLOSE(md[1].fn_hz, w2 / (2 * PI), 0, 1e-12);
    CHECK_CLOSE(md[0].zeta, 0, 1e-12, 0);
    CHECK_CLOSE(md[0].fd_hz, md[0].fn_hz, 0, 1e-12);
    /* body mode shape: zu/zs = (ks − ms w1²)/ks, in phase */
    CHECK_CLOSE(cabs(md[0].shape[0]), 1.0, 1e-12, 0);
    CHECK_CLOSE(creal(md[0].shape[1]), (ks - ms * w1 * w1) / ks, 1e-9, 0);
    CHECK_CLOSE(cimag(md[0].shape[1]), 0, 1e-9, 0);
    /* wheel-hop shape: zs/zu = ks/(ks − ms w2²) */
    CHECK_CLOSE(creal(md[1].shape[0]), ks / (ks - ms * w2 * w2), 1e-9, 0);
}

/* Damped 1-DOF limit: a very stiff tyre and a light wheel leave the body on
 * ks, cs: λ = −ζωn ± jωn√(1−ζ²), ωn = √(ks/ms), ζ = cs/(2√(ks ms)). */
static void test_damped_1dof(void)
{
    double ms = 287.3, ks = 17450, cs = 1630;
    rf_model m = quarter(ms, 1e-3, ks, cs, 1e12);
    rf_mode md[RF_MAX_MODE];
    modes_of(&m, md, 0);
    CHECK_CLOSE(md[0].fn_hz, sqrt(ks / ms) / (2 * PI), 0, 1e-6);
    CHECK_CLOSE(md[0].zeta, cs / (2 * sqrt(ks * ms)), 0, 1e-6);
    /* overdamped: real poles become their own rows, zeta = 1, fd = 0 */
    rf_model o = quarter(ms, 1e-3, ks, 8 * sqrt(ks * ms), 1e12);
    size_t n = modes_of(&o, md, 0), i, real = 0;
    for (i = 0; i < n; i++)
        if (md[i].fd_hz == 0) {
            real++;
            CHECK(md[i].zeta == 1.0);
        }
    CHECK(real >= 2);
}

/* The ADAMS paper (doc/references.md: adamsride), its quarter car: undamped body and wheel-hop frequencies. */
static void test_seed003(void)
{
    rf_model m = quarter(250, 25, 20000, 0, 100000);  /* Table 1, undamped */
    rf_mode md[RF_MAX_MODE];
    CHECK(modes_of(&m, md, 0) == 2);
    CHECK_CLOSE(md[0].fn_hz, 1.2977, 0, 1e-4);   /* issue: 1.30 Hz */
    CHECK_CLOSE(md[1].fn_hz, 11.042, 0, 1e-4);   /* issue: 11.04 Hz */
}

/* Half car, a = b, equal axles: bounce and pitch decouple (each mode's shape
 * has zero pitch or zero bounce); iy sets the pitch frequency alone. */
static void test_half_decoupled(void)
{
    rf_model m;
    rf_mode md[RF_MAX_MODE];
    size_t n, i;
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    set_key(&m, RF_K_MS, 690); set_key(&m, RF_K_IY, 1222); set_key(&m, RF_K_A, 1.3); set_key(&m, RF_K_B, 1.3);
    set_key(&m, RF_K_MUF, 40); set_key(&m, RF_K_MUR, 40); set_key(&m, RF_K_KSF, 18000);
    set_key(&m, RF_K_KSR, 18000); set_key(&m, RF_K_CSF, 1200); set_key(&m, RF_K_CSR, 1200);
    set_key(&m, RF_K_KTF, 180000); set_key(&m, RF_K_KTR, 180000);
    n = modes_of(&m, md, 1);
    CHECK(n == 4);
    for (i = 0; i < n; i++) {
        double z = cabs(md[i].shape[0]), p = cabs(md[i].shape[1]) * 1.3;
        CHECK(fmin(z, p) < 1e-6 * fmax(z, p));
    }
}

/* Full car: an anti-roll bar moves only the roll mode and the wheel modes in
 * which left and right wheels move in opposition. */
static void test_antiroll_modes(void)
{
    rf_model m;
    rf_mode a[RF_MAX_MODE], b[RF_MAX_MODE];
    size_t na, nb, i, moved = 0, roll_moved = 0;
    memset(&m, 0, sizeof m);
    m.kind = RF_FULL;
    set_key(&m, RF_K_MS, 1385.4); set_key(&m, RF_K_IX, 462.7); set_key(&m, RF_K_IY, 2143.9);
    set_key(&m, RF_K_A, 1.185); set_key(&m, RF_K_B, 1.465); set_key(&m, RF_K_TF, 1.52); set_key(&m, RF_K_TR, 1.52);
    set_key(&m, RF_K_MUF, 41.5); set_key(&m, RF_K_MUR, 38.2);
    set_key(&m, RF_K_KSF, 28150); set_key(&m, RF_K_KSR, 24385); set_key(&m, RF_K_CSF, 1730);
    set_key(&m, RF_K_CSR, 1490); set_key(&m, RF_K_KTF, 201350); set_key(&m, RF_K_KTR, 198720);
    na = modes_of(&m, a, 1);
    set_key(&m, RF_K_KARBF, 30000); set_key(&m, RF_K_KARBR, 12000);
    nb = modes_of(&m, b, 1);
    CHECK(na == 7 && nb == 7);
    /* match modes by their symmetric/antisymmetric character: in a
     * left-right symmetric car every mode is one or the other */
    for (i = 0; i < nb; i++) {
        double sym = cabs(b[i].shape[3] - b[i].shape[4]) + cabs(b[i].shape[5] - b[i].shape[6]) +
                     cabs(b[i].shape[2]);
        int anti = sym > 1e-6;
        size_t j, best = 0;
        double d = INFINITY;
        for (j = 0; j < na; j++)
            if (fabs(a[j].fn_hz - b[i].fn_hz) < d) { d = fabs(a[j].fn_hz - b[i].fn_hz); best = j; }
        if (!anti) CHECK_CLOSE(b[i].fn_hz, a[best].fn_hz, 0, 1e-10);
        else {
            moved++;
            if (cabs(b[i].shape[2]) * 0.76 > 0.5 * cabs(b[i].shape[3])) roll_moved++;
        }
    }
    CHECK(moved == 3);      /* roll and the two axle tramp modes */
    CHECK(roll_moved == 1);
}

int main(void)
{
    test_undamped_2dof();
    test_damped_1dof();
    test_seed003();
    test_half_decoupled();
    test_antiroll_modes();
    return check_summary();
}
