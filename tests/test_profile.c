/* Tests for measured road profiles: the FFT (src/core/fft.c), the Welch
 * spectrum and ISO 8608 fit (src/ride/spectrum.c), the profile reader
 * (src/measure/profile.c) and comfort on a profile (src/ride/comfort.c).
 * References: a direct DFT; Parseval for a sinusoid (power A²/2); a
 * synthetic profile made from the ISO 8608 class C PSD (random phases,
 * amplitudes √(2 G(n) Δn)), whose class and Gd(n0) the fit must give back
 * and whose comfort through the FRF must equal the ISO road's within the
 * estimate's statistical error; the reader's error messages. Temporary
 * files under $TMPDIR (mkstemp), removed. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "ridefrf/comfort.h"
#include "ridefrf/fft.h"
#include "ridefrf/model.h"
#include "ridefrf/profile.h"
#include "ridefrf/road.h"
#include "ridefrf/spectrum.h"
#include "check.h"
#include "scratch.h"

#ifndef CMPLX
#define CMPLX(x, y) ((double complex)((double)(x) + _Complex_I * (double)(y)))
#endif
#define PI 3.14159265358979323846

static unsigned long long rng = 2385;
static double urand(void)   /* uniform in [0, 1), fixed seed */
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void test_fft(void)
{
    double complex x[64], y[64], d;
    size_t n = 64, j, k;
    double worst = 0;
    for (j = 0; j < n; j++) x[j] = y[j] = CMPLX(urand() - 0.5, urand() - 0.5);
    CHECK(rf_fft(y, n, 0) == RF_OK);
    for (k = 0; k < n; k++) {
        d = 0;
        for (j = 0; j < n; j++) d += x[j] * cexp(CMPLX(0, -2 * PI * (double)(j * k) / (double)n));
        if (cabs(d - y[k]) > worst) worst = cabs(d - y[k]);
    }
    CHECK(worst < 1e-13);
    CHECK(rf_fft(y, n, 1) == RF_OK);
    worst = 0;
    for (j = 0; j < n; j++)
        if (cabs(y[j] / (double)n - x[j]) > worst) worst = cabs(y[j] / (double)n - x[j]);
    CHECK(worst < 1e-15);
    CHECK(rf_fft(y, 48, 0) == RF_EINVAL);
    CHECK(rf_fft(NULL, 64, 0) == RF_EINVAL);
    CHECK(rf_fft(y, 1, 0) == RF_OK);
}

/* A sinusoid's power A²/2 is found in the band around its wavenumber;
 * grade and offset (removed per segment) add nothing. */
static void test_sine_power(void)
{
    const double dx = 0.1, a = 0.0125, nw = 0.0523, n_total = 20000;
    rf_spectrum *sp = rf_spectrum_alloc(1, 1024, dx);
    double pw = 0, dn, nn, g;
    size_t j;
    CHECK(sp != NULL);
    if (!sp) return;
    for (j = 0; j < (size_t)n_total; j++) {
        double x = (double)j * dx, z = 3.0 + 0.02 * x + a * sin(2 * PI * nw * x);
        CHECK(rf_spectrum_push(sp, &z) == RF_OK);
    }
    CHECK(rf_spectrum_finish(sp) == RF_OK);
    CHECK(rf_spectrum_segments(sp) == (size_t)((n_total - 1024) / 512) + 1);
    dn = rf_spectrum_dn(sp);
    CHECK_CLOSE(dn, 1.0 / (1024 * dx), 0, 1e-15);
    CHECK(rf_spectrum_eval(sp, 0, &g, NULL, NULL) == RF_EINVAL);
    /* integral of the PSD over 0.02-0.2 cycle/m from band means of 1/12 octave */
    {
        double lo = 0.02, r = RF_SPECTRUM_SMOOTH;
        for (nn = lo * r; nn / r < 0.2; nn *= r * r) {
            CHECK(rf_spectrum_eval(sp, nn, &g, NULL, NULL) == RF_OK);
            pw += g * (nn * r - nn / r);
        }
    }
    CHECK_CLOSE(pw, a * a / 2, 0, 0.01);
    {
        double z = NAN;
        CHECK(rf_spectrum_push(sp, &z) == RF_EINVAL);   /* finished */
    }
    rf_spectrum_free(sp);
    CHECK(rf_spectrum_alloc(1, 1000, dx) == NULL);
    CHECK(rf_spectrum_alloc(3, 1024, dx) == NULL);
    CHECK(rf_spectrum_alloc(1, 1024, 0) == NULL);
    CHECK(rf_spectrum_segment(100) == 0);
    CHECK(rf_spectrum_segment(128) == 32);
    CHECK(rf_spectrum_segment(40000) == 8192);
    CHECK(rf_spectrum_segment(1u << 24) == RF_SPECTRUM_MAX_SEG);
    CHECK(rf_spectrum_iso8608_class_of(0) == 0);
    CHECK(rf_spectrum_iso8608_class_of(31.9e-6) == 0);
    CHECK(rf_spectrum_iso8608_class_of(32.1e-6) == 1);
    CHECK(rf_spectrum_iso8608_class_of(256e-6) == 2);
    CHECK(rf_spectrum_iso8608_class_of(1.0) == 7);
    CHECK(rf_spectrum_iso8608_class_of(NAN) == -1);
}

/* A profile of ISO 8608 class cls (Gd(n0) times gd_factor) on ntrack
 * independent tracks: N points every dx, components at k/(N dx) from
 * RF_SPECTRUM_ISO_N_LO/2 to the Nyquist frequency, random phases. */
static int write_iso_profile(const char *path_out, FILE *f, int cls, double gd_factor,
                             size_t N, double dx, size_t ntrack, int mm)
{
    double complex *z[2];
    size_t k, j, t;
    double dn = 1.0 / ((double)N * dx);
    (void)path_out;
    for (t = 0; t < ntrack; t++) {
        z[t] = calloc(N, sizeof *z[t]);
        if (!z[t]) return 0;
        for (k = 1; k < N / 2; k++) {
            double n = (double)k * dn, g, amp, ph = 2 * PI * urand();
            if (n < 0.5 * RF_SPECTRUM_ISO_N_LO) continue;
            g = gd_factor * rf_road_iso8608_psd_n(cls, n);
            amp = sqrt(2 * g * dn);
            z[t][k] = 0.5 * amp * cexp(CMPLX(0, ph));
            z[t][N - k] = conj(z[t][k]);
        }
        rf_fft(z[t], N, 1);
    }
    fprintf(f, "# synthetic ISO 8608 class %s profile\n", rf_road_iso8608_name(cls));
    if (ntrack == 1) fprintf(f, "# x %s\n", mm ? "z_mm" : "z");
    else fprintf(f, "# x z_left z_right\n");
    for (j = 0; j < N; j++) {
        fprintf(f, "%.10g", (double)j * dx);
        for (t = 0; t < ntrack; t++) fprintf(f, " %.10g", creal(z[t][j]) * (mm ? 1e3 : 1));
        fputc('\n', f);
    }
    for (t = 0; t < ntrack; t++) free(z[t]);
    return 1;
}

static rf_spectrum *load_profile(const char *path, rf_profile_info *info)
{
    char err[512];
    rf_spectrum *sp = NULL;
    if (rf_profile_scan(path, info, err, sizeof err) != RF_OK ||
        rf_profile_spectrum(path, info, &sp, err, sizeof err) != RF_OK) {
        fprintf(stderr, "%s\n", err);
        return NULL;
    }
    return sp;
}

static void comfort_pair(const char *model, const rf_road *prof, int cls, double v,
                         rf_comfort_result *rp, rf_comfort_result *ri)
{
    rf_model m;
    rf_system s;
    rf_comfort *w;
    rf_road iso = {RF_ROAD_ISO8608, 0, 0, cls, NULL, NULL};
    char err[256];
    memset(rp, 0, sizeof *rp);
    memset(ri, 0, sizeof *ri);
    if (rf_model_load(model, &m, err, sizeof err) != RF_OK || rf_system_assemble(&m, &s) != RF_OK) {
        CHECK(0);
        return;
    }
    w = rf_comfort_alloc(&s);
    CHECK(w != NULL);
    if (!w) return;
    CHECK(rf_comfort_eval(w, prof, v, 0, rp) == RF_OK);
    CHECK(rf_comfort_eval(w, &iso, v, 0, ri) == RF_OK);
    rf_comfort_free(w);
}

/* The class C profile gives back its class, its Gd(n0), and the ISO road's
 * comfort within the estimate's statistical error. For a Gaussian road the
 * K = 15 half-overlapping Hann segments and ~20 bins across the body mode's
 * half-power band (2ζ·fn ≈ 0.5 Hz at 20 m/s) would give about
 * 1/(2√(0.5·15·20)) ≈ 4 % standard deviation on an RMS. The synthetic
 * profile has exact amplitudes and random phases only, so what remains is
 * the interference of the four spectral lines within each Welch bin: over
 * the seeds 2385, 17, 99 and 12345 the largest deviation was 1.7 % (RMS
 * values) and 1.0 % (Gd(n0)); the test allows 5 % and 3 %. */
static void test_iso_profile(void)
{
    char path[512];
    FILE *f = scratch_open("profile", path, sizeof path);
    rf_profile_info info;
    rf_spectrum *sp;
    rf_spectrum_iso_fit fit;
    rf_road prof = {RF_ROAD_PROFILE, 0, 0, 0, NULL, NULL};
    rf_comfort_result rp, ri;
    const int cls = 2;
    CHECK(f != NULL);
    if (!f) return;
    CHECK(write_iso_profile(path, f, cls, 1.0, 1u << 16, 0.05, 1, 0));
    fclose(f);
    sp = load_profile(path, &info);
    CHECK(sp != NULL);
    if (!sp) { remove(path); return; }
    CHECK(info.npoints == 65536 && info.ntrack == 1 && !info.resampled);
    CHECK_CLOSE(info.dx_m, 0.05, 0, 1e-12);
    CHECK(rf_spectrum_iso8608_fit(sp, &fit) == RF_OK);
    CHECK(fit.iso_class == cls);
    CHECK_CLOSE(fit.gd_n0, rf_road_iso8608_gd_n0(cls), 0, 0.03);
    CHECK(fit.n_lo_cpm >= RF_SPECTRUM_ISO_N_LO && fit.n_hi_cpm <= RF_SPECTRUM_ISO_N_HI);
    CHECK(fit.nbands >= 20 && fit.rms_log_dev < 0.1);
    prof.spectrum = sp;
    comfort_pair("examples/hatchback_half.car", &prof, cls, 20.0, &rp, &ri);
    if (getenv("RF_TEST_VERBOSE"))
        fprintf(stderr, "gd %g acc %g wk %g travel %g tire %g pitch %g\n",
                fit.gd_n0 / rf_road_iso8608_gd_n0(cls) - 1, rp.rms_acc / ri.rms_acc - 1,
                rp.rms_acc_wk / ri.rms_acc_wk - 1, rp.rms_travel / ri.rms_travel - 1,
                rp.rms_tire_force_ratio / ri.rms_tire_force_ratio - 1,
                rp.rms_pitch_acc_we / ri.rms_pitch_acc_we - 1);
    CHECK_CLOSE(rp.rms_acc, ri.rms_acc, 0, 0.05);
    CHECK_CLOSE(rp.rms_acc_wk, ri.rms_acc_wk, 0, 0.05);
    CHECK_CLOSE(rp.rms_travel, ri.rms_travel, 0, 0.05);
    CHECK_CLOSE(rp.rms_tire_force_ratio, ri.rms_tire_force_ratio, 0, 0.05);
    CHECK_CLOSE(rp.rms_pitch_acc_we, ri.rms_pitch_acc_we, 0, 0.05);
    CHECK(rp.f_lo_hz == RF_COMFORT_F_LO_HZ && rp.f_hi_hz == RF_COMFORT_F_HI_HZ);
    comfort_pair("examples/sedan_full.car", &prof, cls, 27.0, &rp, &ri);
    CHECK_CLOSE(rp.rms_acc, ri.rms_acc, 0, 0.05);
    CHECK_CLOSE(rp.rms_acc_wk, ri.rms_acc_wk, 0, 0.05);
    CHECK(rp.rms_roll_acc_we == 0);   /* one track on both sides */
    /* at 2 m/s the profile's band (0.0122 cycle/m up) starts at 0.024 Hz but
     * 80 Hz needs 40 cycle/m, beyond the 10 cycle/m Nyquist: cut to 19.4 Hz */
    comfort_pair("examples/hatchback_half.car", &prof, cls, 2.0, &rp, &ri);
    CHECK_CLOSE(rp.f_hi_hz, 2.0 * 10.0 / RF_SPECTRUM_SMOOTH, 0, 1e-12);
    rf_spectrum_free(sp);
    remove(path);
}

/* Two independent tracks: the full car rolls, and the quarter/half cars
 * see the mean track, (G_ll + G_rr + 2 Re G_lr)/4 = G/2: RMS/√2. Same
 * statistical argument as above (largest deviation over three seeds 1.8 %),
 * 5 % allowed. */
static void test_two_tracks(void)
{
    char path[512];
    FILE *f = scratch_open("profile", path, sizeof path);
    rf_profile_info info;
    rf_spectrum *sp;
    rf_spectrum_iso_fit fit;
    rf_road prof = {RF_ROAD_PROFILE, 0, 0, 0, NULL, NULL};
    rf_comfort_result rp, ri;
    CHECK(f != NULL);
    if (!f) return;
    CHECK(write_iso_profile(path, f, 3, 1.0, 1u << 15, 0.1, 2, 0));
    fclose(f);
    sp = load_profile(path, &info);
    CHECK(sp != NULL);
    if (!sp) { remove(path); return; }
    CHECK(info.ntrack == 2);
    CHECK(rf_spectrum_iso8608_fit(sp, &fit) == RF_OK && fit.iso_class == 3);
    prof.spectrum = sp;
    comfort_pair("examples/rmit_quarter.car", &prof, 3, 15.0, &rp, &ri);
    if (getenv("RF_TEST_VERBOSE"))
        fprintf(stderr, "mean track: wk %g\n", rp.rms_acc_wk * sqrt(2.0) / ri.rms_acc_wk - 1);
    CHECK_CLOSE(rp.rms_acc_wk * sqrt(2.0), ri.rms_acc_wk, 0, 0.05);
    comfort_pair("examples/sedan_full.car", &prof, 3, 15.0, &rp, &ri);
    CHECK(rp.rms_roll_acc_we > 0.1 * rp.rms_pitch_acc_we);
    {   /* the same car on ISO class D with independent tracks (coherence 0) */
        rf_model m;
        rf_system s;
        rf_comfort_options o;
        rf_comfort *w;
        rf_road iso = {RF_ROAD_ISO8608, 0, 0, 3, NULL, NULL};
        rf_comfort_result r0;
        char err[256];
        CHECK(rf_model_load("examples/sedan_full.car", &m, err, sizeof err) == RF_OK);
        CHECK(rf_system_assemble(&m, &s) == RF_OK);
        rf_comfort_options_init(&o);
        o.track_coherence = 0;
        w = rf_comfort_alloc_opts(&s, &o);
        CHECK(w && rf_comfort_eval(w, &iso, 15.0, 0, &r0) == RF_OK);
        if (getenv("RF_TEST_VERBOSE"))
            fprintf(stderr, "two tracks: roll %g wk %g\n", rp.rms_roll_acc_we / r0.rms_roll_acc_we - 1,
                    rp.rms_acc_wk / r0.rms_acc_wk - 1);
        CHECK_CLOSE(rp.rms_roll_acc_we, r0.rms_roll_acc_we, 0, 0.05);
        CHECK_CLOSE(rp.rms_acc_wk, r0.rms_acc_wk, 0, 0.05);
        rf_comfort_free(w);
        /* two measured tracks bring their own coherence */
        o.track_coherence = 0.5;
        w = rf_comfort_alloc_opts(&s, &o);
        CHECK(w && rf_comfort_eval(w, &prof, 15.0, 0, &r0) == RF_EINVAL);
        rf_comfort_free(w);
    }
    rf_spectrum_free(sp);
    remove(path);
}

/* Uneven spacing is resampled: a 20 m sinusoid on jittered distances keeps
 * its power A²/2. */
static void test_resample(void)
{
    char path[512], err[512];
    FILE *f = scratch_open("profile", path, sizeof path);
    rf_profile_info info;
    rf_spectrum *sp = NULL;
    const double a = 0.008, lw = 20.0;
    size_t j;
    double pw = 0, nn, g, r = RF_SPECTRUM_SMOOTH;
    CHECK(f != NULL);
    if (!f) return;
    fprintf(f, "# x_m z_mm\n");
    for (j = 0; j < 8000; j++) {
        double x = (double)j * 0.1 + (j % 3 == 1 ? 0.02 : 0.0);
        fprintf(f, "%.9g %.9g\n", x, 1e3 * a * sin(2 * PI * x / lw));
    }
    fclose(f);
    CHECK(rf_profile_scan(path, &info, err, sizeof err) == RF_OK);
    CHECK(info.resampled && info.npoints == 8000 && info.z_scale == 1e-3);
    CHECK(rf_profile_spectrum(path, &info, &sp, err, sizeof err) == RF_OK);
    if (sp) {
        for (nn = 0.02 * r; nn / r < 0.2; nn *= r * r) {
            rf_spectrum_eval(sp, nn, &g, NULL, NULL);
            pw += g * (nn * r - nn / r);
        }
        CHECK_CLOSE(pw, a * a / 2, 0, 0.01);
    }
    rf_spectrum_free(sp);
    remove(path);
}

/* Malformed files: each refused with the file and line. */
static void test_errors(void)
{
    static const struct { const char *text, *want; } bad[] = {
        {"# x z\n0 0\n0.1 nan\n", ":3: column 'z': "},
        {"# x z\n0 0\n0.1 0\n0.05 0\n", ":4: distance 0.05 m is not greater than 0.1 m on line 3"},
        {"# x z\n0 0\n0 0\n", ":3: distance 0 m is not greater"},
        {"# x z\n0 0.001\n", "one point: a profile needs at least 128 points"},
        {"# x z_left_mm z_right_m\n0 1 0.001\n", ":1: columns 'z_left_mm' and 'z_right_m': mixed units"},
        {"# x zz\n0 1\n", ":1: column 'zz': unknown column (did you mean 'z'?)"},
        {"0 1\n0.1 2\n", ":1: no header line"},
        {"# x z\n0 1 2\n", ":2: more than 2 values"},
        {"# z x\n0 1\n", ":1: header 'z x': expected"},
        {"# x z\n", "no data rows"},
        {"# x z\n0 1e400\n", ":2: column 'z': "},
    };
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[512], err[512];
        FILE *f = scratch_open("profile", path, sizeof path);
        rf_profile_info info;
        CHECK(f != NULL);
        if (!f) continue;
        fputs(bad[i].text, f);
        fclose(f);
        CHECK(rf_profile_scan(path, &info, err, sizeof err) == RF_EPARSE);
        if (!strstr(err, bad[i].want) || strncmp(err, path, strlen(path)) != 0) {
            fprintf(stderr, "case %zu: got '%s', want '%s'\n", i, err, bad[i].want);
            CHECK(0);
        }
        remove(path);
    }
    {   /* a gap of 5 mean steps, and too few points */
        char path[512], err[512];
        FILE *f = scratch_open("profile", path, sizeof path);
        rf_profile_info info;
        size_t j;
        CHECK(f != NULL);
        if (!f) return;
        fprintf(f, "# x z\n");
        for (j = 0; j < 200; j++) fprintf(f, "%g 0\n", j < 100 ? 0.1 * (double)j : 0.1 * (double)j + 0.5);
        fclose(f);
        CHECK(rf_profile_scan(path, &info, err, sizeof err) == RF_EPARSE && strstr(err, "gap"));
        remove(path);
        CHECK(rf_profile_scan("/nonexistent/profile.txt", &info, err, sizeof err) == RF_EIO);
    }
}

int main(void)
{
    test_fft();
    test_sine_power();
    test_iso_profile();
    test_two_tracks();
    test_resample();
    test_errors();
    return check_summary();
}
