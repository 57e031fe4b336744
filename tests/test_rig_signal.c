/* Tests for the rig's signal work (src/rig/rig_signal.c): the generator
 * against splitmix64's published outputs and Box–Muller done here, the
 * statistics of its normals and of the MEASURED-row noise with fixed seeds
 * (within 4 standard errors of the formula), the RMS in closed form, and the
 * periodic resampling exact on samples and cubics, close on a sine. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include "check.h"
#include "ridefrf/rig_signal.h"

#define TWO_PI 6.28318530717958647692

static double u53(uint64_t z) { return ((double)(z >> 11) + 0.5) / 9007199254740992.0; }

static void test_generator(void)
{
    /* splitmix64 from seed 0 gives 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4 */
    double u = u53(0xe220a8397b1dcdafull), v = u53(0x6e789e6aa1b965f4ull);
    rf_rng r = rf_rng_init(0), r2 = rf_rng_init(0), r3 = rf_rng_init(1);
    double a = rf_rng_normal(&r), b = rf_rng_normal(&r);
    CHECK(a == sqrt(-2 * log(u)) * cos(TWO_PI * v));
    CHECK(b == sqrt(-2 * log(u)) * sin(TWO_PI * v));
    CHECK(rf_rng_normal(&r2) == a && rf_rng_normal(&r2) == b);   /* one seed, one stream */
    CHECK(rf_rng_normal(&r3) != a);
}

static void test_normal_stats(void)
{
    enum { N = 400000 };
    rf_rng r = rf_rng_init(12345);
    double s = 0, s2 = 0, s4 = 0, in1 = 0, mean, var;
    size_t k;
    for (k = 0; k < N; k++) {
        double x = rf_rng_normal(&r);
        s += x;
        s2 += x * x;
        s4 += x * x * x * x;
        in1 += fabs(x) < 1;
    }
    mean = s / N;
    var = s2 / N - mean * mean;
    CHECK_CLOSE(mean, 0, 4 / sqrt(N), 0);
    CHECK_CLOSE(var, 1, 4 * sqrt(2.0 / N), 0);
    CHECK_CLOSE(s4 / N, 3, 4 * sqrt(96.0 / N), 0);   /* Var(x^4) = 105 - 9 */
    /* P(|x| < 1) = erf(1/sqrt 2), binomial standard error */
    CHECK_CLOSE(in1 / N, erf(sqrt(0.5)), 4 * sqrt(0.25 / N), 0);
}

static void test_row_noise(void)
{
    enum { N = 100000 };
    const double amp = 2.5, rel = 0.02, ph = 0.7, fl = RF_RIG_NOISE_FLOOR * amp;
    rf_rng r = rf_rng_init(7);
    double sa = 0, sa2 = 0, sp = 0, sp2 = 0, sm = 0, sm2 = 0, sh2 = 0, sh3 = 0;
    size_t k;
    int wrapped = 1;
    for (k = 0; k < N; k++) {
        rf_rig_harmonics h = {amp, 10.0, 0.25, 0, 0};
        rf_rig_noise_harmonics(&r, &h, rel, ph);
        sa += h.amp;
        sa2 += (h.amp - amp) * (h.amp - amp);
        sp += h.phase_deg - 10;
        sp2 += (h.phase_deg - 10) * (h.phase_deg - 10);
        sm += h.mean - 0.25;
        sm2 += (h.mean - 0.25) * (h.mean - 0.25);
        sh2 += h.h2_amp * h.h2_amp;
        sh3 += h.h3_amp * h.h3_amp;
    }
    CHECK_CLOSE(sa / N, amp, 4 * rel * amp / sqrt(N), 0);
    CHECK_CLOSE(sqrt(sa2 / N), rel * amp, 4 * rel * amp / sqrt(2.0 * N), 0);
    CHECK_CLOSE(sp / N, 0, 4 * ph / sqrt(N), 0);
    CHECK_CLOSE(sqrt(sp2 / N), ph, 4 * ph / sqrt(2.0 * N), 0);
    CHECK_CLOSE(sm / N, 0, 4 * fl / sqrt(N), 0);
    CHECK_CLOSE(sqrt(sm2 / N), fl, 4 * fl / sqrt(2.0 * N), 0);
    /* h2, h3 from 0: |complex Gaussian of RMS fl|, so E|h|^2 = fl^2 (exponential) */
    CHECK_CLOSE(sh2 / N, fl * fl, 4 * fl * fl / sqrt(N), 0);
    CHECK_CLOSE(sh3 / N, fl * fl, 4 * fl * fl / sqrt(N), 0);
    /* without rel and phase noise the fundamental is untouched; phases wrap
     * into (-180, 180] */
    for (k = 0; k < 1000; k++) {
        rf_rig_harmonics h = {1.0, 180.0, 0, 0.01, 0.002}, g;
        rf_rig_noise_harmonics(&r, &h, 0, 0);
        if (!(h.amp == 1.0 && h.phase_deg == 180.0)) wrapped = 0;
        g.amp = 1.0;
        g.phase_deg = 179.5;
        g.mean = g.h2_amp = g.h3_amp = 0;
        rf_rig_noise_harmonics(&r, &g, 0, 5);
        if (!(g.phase_deg > -180 && g.phase_deg <= 180)) wrapped = 0;
    }
    CHECK(wrapped);
}

static void test_rms(void)
{
    double y[1000];
    size_t k;
    for (k = 0; k < 1000; k++) y[k] = 3 * sin(TWO_PI * 7 * (double)k / 1000 + 0.3);
    CHECK_CLOSE(rf_rms(y, 1000), 3 / sqrt(2.0), 1e-13, 0);   /* whole cycles */
    CHECK(rf_rms(y, 0) == 0);
    y[0] = -2;
    CHECK(rf_rms(y, 1) == 2);
}

static void test_resample(void)
{
    enum { N = 64, S = 3 };
    double x[N * S], y[2], h = 1.0 / 64;   /* exact: the sample times are k h */
    size_t k;
    int exact = 1;
    /* channel 0 linear, channel 1 cubic; a third column (stride) not read */
    for (k = 0; k < N; k++) {
        double t = (double)k * h;
        x[k * S] = 0.5 - 2 * t;
        x[k * S + 1] = 1 + t - 3 * t * t + 4 * t * t * t;
        x[k * S + 2] = NAN;
    }
    for (k = 0; k < N; k++) {   /* on the samples, every sample, the wrap included */
        rf_resample_periodic(x, N, S, 2, h, (double)k * h, y);
        if (!(y[0] == x[k * S] && y[1] == x[k * S + 1])) exact = 0;
    }
    CHECK(exact);
    for (k = 0; k < 1000; k++) {   /* between samples away from the wrap: exact cubic */
        double t = h * (1 + (double)k * (N - 4) / 1000.0);
        rf_resample_periodic(x, N, S, 2, h, t, y);
        if (fabs(y[0] - (0.5 - 2 * t)) > 1e-14 || fabs(y[1] - (1 + t - 3 * t * t + 4 * t * t * t)) > 1e-14)
            exact = 0;
    }
    CHECK(exact);
    {   /* a sine of period N h, across the wrap too: the Lagrange remainder
         * max|f| h^4 / 4! times max |(mu+1) mu (mu-1) (mu-2)| = 9/16 */
        double e = 0;
        for (k = 0; k < N; k++) x[k * S] = sin(TWO_PI * (double)k / N);
        for (k = 0; k < 2000; k++) {
            double t = (double)k * N * h / 2000;
            rf_resample_periodic(x, N, S, 1, h, t, y);
            e = fmax(e, fabs(y[0] - sin(TWO_PI * t / (N * h))));
        }
        CHECK(e > 0 && e <= pow(TWO_PI / N, 4) * 9.0 / 16 / 24 + 1e-15);
    }
}

int main(void)
{
    test_generator();
    test_normal_stats();
    test_row_noise();
    test_rms();
    test_resample();
    return check_summary();
}
