/* Tests for road excitation (src/ride/road.c): ISO 8608 class values and PSD
 * scaling (closed forms), spec parsing with every error path, and the
 * log-grid Simpson integrator on closed-form integrals. */
#include <math.h>
#include <string.h>
#include "ridefrf/road.h"
#include "check.h"

static void test_classes(void)
{
    static const char *const names[] = {"A", "B", "C", "D", "E", "F", "G", "H"};
    static const double gd[] = {16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6,
                                16384e-6, 65536e-6, 262144e-6};
    int k, i;
    for (i = 0; i < 8; i++) {
        k = -1;
        CHECK(rf_road_iso8608_class(names[i], &k) == RF_OK);
        CHECK(k == i);
        CHECK(strcmp(rf_road_iso8608_name(i), names[i]) == 0);
        CHECK_CLOSE(rf_road_iso8608_gd_n0(i), gd[i], 0, 1e-15);
        /* at n0 the spatial PSD is Gd(n0) */
        CHECK_CLOSE(rf_road_iso8608_psd_n(i, RF_ROAD_ISO8608_N0), gd[i], 0, 1e-15);
    }
    k = 42;
    CHECK(rf_road_iso8608_class("a", &k) == RF_EINVAL);
    CHECK(rf_road_iso8608_class("I", &k) == RF_EINVAL);
    CHECK(rf_road_iso8608_class("AB", &k) == RF_EINVAL);
    CHECK(rf_road_iso8608_class("", &k) == RF_EINVAL);
    CHECK(rf_road_iso8608_class(NULL, &k) == RF_EINVAL);
    CHECK(rf_road_iso8608_class("A", NULL) == RF_EINVAL);
    CHECK(k == 42);
    CHECK(strcmp(rf_road_iso8608_name(8), "?") == 0);
    CHECK(strcmp(rf_road_iso8608_name(-1), "?") == 0);
    CHECK(isnan(rf_road_iso8608_gd_n0(-1)));
    CHECK(isnan(rf_road_iso8608_gd_n0(8)));
}

static void test_psd(void)
{
    int k = 2;  /* class C */
    double gd0 = 256e-6, n0 = 0.1;
    double v, f;
    /* spatial: waviness 2 */
    CHECK_CLOSE(rf_road_iso8608_psd_n(k, 0.385), gd0 * (n0 / 0.385) * (n0 / 0.385), 0, 1e-14);
    CHECK_CLOSE(rf_road_iso8608_psd_n(k, 0.2) * 4.0, gd0, 0, 1e-14);
    /* temporal: Gd(f) = Gd(n0) n0² V / f², linear in V at fixed f */
    for (v = 7.3; v < 60.0; v *= 1.9)
        for (f = 0.5; f <= 80.0; f *= 2.385) {
            CHECK_CLOSE(rf_road_iso8608_psd_hz(k, v, f), gd0 * n0 * n0 * v / (f * f), 0, 1e-14);
            CHECK_CLOSE(rf_road_iso8608_psd_hz(k, v, f) / v,
                        rf_road_iso8608_psd_n(k, f / v) / (v * v), 0, 1e-14);
        }
    CHECK_CLOSE(rf_road_iso8608_psd_hz(k, 2.0 * 13.7, 3.3),
                2.0 * rf_road_iso8608_psd_hz(k, 13.7, 3.3), 0, 1e-15);
    /* neighbouring classes differ by a factor 4 */
    CHECK_CLOSE(rf_road_iso8608_psd_hz(5, 22.2, 1.7),
                4.0 * rf_road_iso8608_psd_hz(4, 22.2, 1.7), 0, 1e-15);
    /* domain */
    CHECK(isnan(rf_road_iso8608_psd_hz(k, 0.0, 1.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, -3.0, 1.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, INFINITY, 1.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, NAN, 1.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, 20.0, 0.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, 20.0, -1.0)));
    CHECK(isnan(rf_road_iso8608_psd_hz(k, 20.0, NAN)));
    CHECK(isnan(rf_road_iso8608_psd_hz(9, 20.0, 1.0)));
    CHECK(rf_road_iso8608_psd_hz(k, 20.0, INFINITY) == 0.0);
    CHECK(isnan(rf_road_iso8608_psd_n(k, 0.0)));
}

static void test_parse_ok(void)
{
    rf_road r;
    char err[256] = "";
    CHECK(rf_road_parse("sine:amp=0.01,wavelength=2.385", &r, err, sizeof err) == RF_OK);
    CHECK(r.kind == RF_ROAD_SINE);
    CHECK(r.amp_m == 0.01 && r.wavelength_m == 2.385);
    CHECK_CLOSE(rf_road_sine_f_hz(&r, 23.85), 10.0, 0, 1e-15);
    CHECK(rf_road_parse("sine:wavelength=5,amp=2.5e-3", &r, err, sizeof err) == RF_OK);
    CHECK(r.kind == RF_ROAD_SINE && r.amp_m == 2.5e-3 && r.wavelength_m == 5.0);
    CHECK(rf_road_parse("iso8608:C", &r, err, sizeof err) == RF_OK);
    CHECK(r.kind == RF_ROAD_ISO8608 && r.iso_class == 2);
    CHECK(r.amp_m == 0.0 && r.wavelength_m == 0.0);
    CHECK(isnan(rf_road_sine_f_hz(&r, 20.0)));
    CHECK(isnan(rf_road_sine_f_hz(NULL, 20.0)));
    CHECK(rf_road_parse("iso8608:H", &r, NULL, 0) == RF_OK);
    CHECK(r.iso_class == 7);
}

/* spec must fail with RF_EPARSE, leave r alone, and say `want`. */
static void parse_fails(const char *spec, const char *want)
{
    rf_road r;
    char err[256] = "";
    memset(&r, 0x5a, sizeof r);
    {
        rf_road before = r;
        CHECK(rf_road_parse(spec, &r, err, sizeof err) == RF_EPARSE);
        CHECK(memcmp(&before, &r, sizeof r) == 0);
    }
    if (!CHECK(strstr(err, want) != NULL))
        fprintf(stderr, "  spec '%s': message '%s' lacks '%s'\n", spec, err, want);
}

static void test_parse_errors(void)
{
    rf_road r;
    char err[16];
    parse_fails("sine:amp=0.01", "--road 'sine:amp=0.01': missing 'wavelength'");
    parse_fails("sine:wavelength=3", "missing 'amp'");
    parse_fails("sine:", "missing 'amp'");
    parse_fails("sine", "unknown road kind 'sine'");
    parse_fails("bump:h=1", "unknown road kind 'bump'");
    parse_fails("", "unknown road kind ''");
    parse_fails("Sine:amp=1,wavelength=1", "unknown road kind 'Sine'");
    parse_fails("sine:amp=0,wavelength=1", "positive finite");
    parse_fails("sine:amp=-0.01,wavelength=1", "positive finite");
    parse_fails("sine:amp=0.01,wavelength=inf", "positive finite");
    parse_fails("sine:amp=nan,wavelength=1", "positive finite");
    parse_fails("sine:amp=1e999,wavelength=1", "positive finite");
    parse_fails("sine:amp=0.01x,wavelength=1", "got '0.01x'");
    parse_fails("sine:amp=,wavelength=1", "got ''");
    parse_fails("sine:amp= 0.01,wavelength=1", "got ' 0.01'");
    parse_fails("sine:amp=0.01,wavelength=1,", "trailing ','");
    parse_fails("sine:amp=0.01,,wavelength=1", "empty item");
    parse_fails("sine:amp=0.01,wavelength=1,amp=0.02", "duplicate key 'amp'");
    parse_fails("sine:amp=0.01,wavelength=1,phase=0", "unknown key 'phase'");
    parse_fails("sine:amp0.01,wavelength=1", "'amp0.01' is not key=value");
    parse_fails("iso8608:I", "unknown ISO 8608 class 'I' (valid: A B C D E F G H)");
    parse_fails("iso8608:c", "class 'c'");
    parse_fails("iso8608:", "class ''");
    parse_fails("iso8608:CD", "class 'CD'");
    parse_fails("iso8608:C,", "class 'C,'");
    parse_fails("iso8608:C ", "class 'C '");
    CHECK(rf_road_parse(NULL, &r, NULL, 0) == RF_EINVAL);
    CHECK(rf_road_parse("iso8608:A", NULL, NULL, 0) == RF_EINVAL);
    /* a short buffer truncates, still terminated */
    CHECK(rf_road_parse("sine:amp=0.01", &r, err, sizeof err) == RF_EPARSE);
    CHECK(strlen(err) == sizeof err - 1);
}

static double inv_sq(double f, void *ctx)
{
    (void)ctx;
    return 1.0 / (f * f);
}

typedef struct { double f0, g; } lorentz;

static double lorentzian(double f, void *ctx)
{
    const lorentz *l = ctx;
    double x = (f - l->f0) / l->g;
    return 1.0 / (1.0 + x * x);
}

static double iso_c(double f, void *ctx)
{
    return rf_road_iso8608_psd_hz(2, *(const double *)ctx, f);
}

static double one(double f, void *ctx)
{
    (void)f;
    (void)ctx;
    return 1.0;
}

static void test_integrate(void)
{
    lorentz l = {1.37, 0.2385};
    double v = 23.85, got, want, e1, e2;
    /* ∫ f^-2 df = 1/a − 1/b */
    CHECK_CLOSE(rf_road_integrate_log(inv_sq, NULL, 0.5, 80.0, 400), 1 / 0.5 - 1 / 80.0, 0, 1e-9);
    /* ∫ 1 df */
    CHECK_CLOSE(rf_road_integrate_log(one, NULL, 0.385, 42.0, 400), 42.0 - 0.385, 0, 1e-9);
    /* Lorentzian: g [atan((b−f0)/g) − atan((a−f0)/g)] */
    want = l.g * (atan((80.0 - l.f0) / l.g) - atan((0.5 - l.f0) / l.g));
    CHECK_CLOSE(rf_road_integrate_log(lorentzian, &l, 0.5, 80.0, 2000), want, 0, 1e-8);
    /* ISO 8608 class C, 0.5–80 Hz: Gd(n0) n0² V (1/0.5 − 1/80), i.e. the
     * displacement variance seen by a wheel in the comfort band. */
    want = 256e-6 * 0.01 * v * (1 / 0.5 - 1 / 80.0);
    CHECK_CLOSE(rf_road_integrate_log(iso_c, &v, 0.5, 80.0, 400), want, 0, 1e-9);
    /* fourth-order convergence: doubling n divides the error by ~16 (on a
     * smooth integrand; the Lorentzian needs n large before it is asymptotic) */
    want = 1 / 0.5 - 1 / 80.0;
    e1 = fabs(rf_road_integrate_log(inv_sq, NULL, 0.5, 80.0, 20) - want);
    e2 = fabs(rf_road_integrate_log(inv_sq, NULL, 0.5, 80.0, 40) - want);
    if (!CHECK(e2 < e1 / 14.0 && e2 > e1 / 18.0))
        fprintf(stderr, "  e1 %g e2 %g\n", e1, e2);
    /* argument errors */
    got = rf_road_integrate_log(inv_sq, NULL, 0.5, 80.0, 201);
    CHECK(isnan(got));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, 0.5, 80.0, 0)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, 0.0, 80.0, 10)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, -1.0, 80.0, 10)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, 80.0, 0.5, 10)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, 0.5, 0.5, 10)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, 0.5, INFINITY, 10)));
    CHECK(isnan(rf_road_integrate_log(inv_sq, NULL, NAN, 1.0, 10)));
    CHECK(isnan(rf_road_integrate_log(NULL, NULL, 0.5, 80.0, 10)));
}

int main(void)
{
    test_classes();
    test_psd();
    test_parse_ok();
    test_parse_errors();
    test_integrate();
    return check_summary();
}
