/* rf_fmt_g against snprintf("%.*g"): byte-identical on millions of doubles
 * (random bit patterns over every binade and the subnormals, typical table
 * magnitudes, integers, powers of ten and their neighbours, signed zeros,
 * exact ties constructed to round half to even), at 12 digits and at every
 * precision 1..17; non-finite values; and its speed next to snprintf. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include "check.h"
#include "ridefrf/fmt.h"

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next64(void)   /* xorshift64*, fixed seed */
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return rng * 2685821657736338717ull;
}
static double urand(double lo, double hi)
{
    return lo + (hi - lo) * (double)(next64() >> 11) / 9007199254740992.0;
}

static long nbad;
static FILE *bad_log;

static void one(double x, int prec)
{
    char want[64], got[RF_FMT_G_MAX];
    size_t n;
    snprintf(want, sizeof want, "%.*g", prec, x);
    n = rf_fmt_g(got, x, prec);
    if (strcmp(want, got) != 0 || n != strlen(want)) {
        if (nbad < 10)
            fprintf(stderr, "FAIL: %%.%dg of %a (%.17g): printf '%s', rf_fmt_g '%s'\n", prec, x,
                    x, want, got);
        if (bad_log) fprintf(bad_log, "%d %a %s %s\n", prec, x, want, got);
        nbad++;
    }
}

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

int main(void)
{
    long i, count = 0;
    int p, k;
    double x;
    bad_log = NULL;

    /* random bit patterns: every exponent, both signs, subnormals */
    for (i = 0; i < 1000000; i++) {
        x = from_bits(next64());
        if (!isfinite(x)) continue;
        one(x, 12); count++;
    }
    /* subnormals and the smallest normals */
    for (i = 0; i < 200000; i++) {
        x = from_bits(next64() >> (12 + next64() % 40));
        one(x, 12); one(-x, 12); count += 2;
    }
    /* magnitudes a table holds, 1e-30 .. 1e30 */
    for (i = 0; i < 800000; i++) {
        x = exp(urand(log(1e-30), log(1e30)));
        if (i & 1) x = -x;
        one(x, 12); count++;
    }
    /* integers: small, large, near 2^53 */
    for (i = 0; i < 300000; i++) {
        one((double)(next64() % 100000), 12);
        one((double)(next64() >> 11), 12);
        one((double)(next64() >> (11 + next64() % 50)), 12);
        count += 3;
    }
    /* powers of ten and two, their neighbours */
    for (k = -325; k <= 308; k++) {
        x = pow(10.0, k);
        one(x, 12); one(nextafter(x, 0), 12); one(nextafter(x, INFINITY), 12);
        count += 3;
    }
    for (k = -1074; k <= 1023; k++) {
        x = ldexp(1.0, k);
        one(x, 12); one(nextafter(x, 0), 12); one(nextafter(x, INFINITY), 12);
        count += 3;
    }
    /* exact ties at 12 digits: (Q + 1/2)·10^k with Q of 12 digits */
    for (i = 0; i < 300000; i++) {
        uint64_t q = 100000000000ull + next64() % 900000000000ull;
        int kk = (int)(next64() % 8) - 3;
        if (kk >= 0) {
            double v = (double)(2 * q + 1) * pow(10.0, kk) / 2;   /* exact below 2^53 */
            if (v < 9007199254740992.0) { one(v, 12); count++; }
        } else {
            /* (Q + 1/2)·10^k = o·2^(k−1) needs 5^−k | 2Q + 1: pick o odd */
            uint64_t p5 = 1, o;
            int j;
            for (j = 0; j < -kk; j++) p5 *= 5;
            o = ((2 * q + 1) / p5) | 1u;
            x = ldexp((double)o, kk - 1);
            one(x, 12); one(-x, 12); count += 2;
        }
    }
    /* short dyadic fractions: many exact ties at every precision */
    for (i = 0; i < 300000; i++) {
        x = ldexp((double)(next64() % 2000000), -(int)(next64() % 24));
        p = 1 + (int)(next64() % 17);
        one(x, p); one(x, 12); count += 2;
    }
    /* every precision on random values */
    for (i = 0; i < 400000; i++) {
        x = i % 3 ? exp(urand(log(1e-30), log(1e30))) : from_bits(next64());
        if (!isfinite(x)) continue;
        one(x, 1 + (int)(i % 17)); count++;
    }
    /* fixed values */
    {
        static const double v[] = {0.0, 1.0, -1.0, 0.1, 0.5, 1.5, 2.5, 9.9999999999995,
                                   99999999999.95, 999999999999.5, 1e-5, 9.99999999999e-5,
                                   0.0001, 0.00010000000000005, 123456789012.5, 1e12, 1e15,
                                   DBL_MAX, -DBL_MAX, DBL_MIN, DBL_TRUE_MIN, 4.9e-324,
                                   2.2250738585072009e-308, 1e-320, 179.99999999999997,
                                   -180.0, 6.02214076e23};
        for (i = 0; i < (long)(sizeof v / sizeof v[0]); i++)
            for (p = 1; p <= 17; p++) { one(v[i], p); one(-v[i], p); count += 2; }
    }
    printf("rf_fmt_g vs snprintf: %ld values, %ld differ\n", count, nbad);
    CHECK(nbad == 0);

    /* negative zero as printf; non-finite as the CLI prints them */
    {
        char b[RF_FMT_G_MAX];
        CHECK(rf_fmt_g(b, -0.0, 12) == 2 && strcmp(b, "-0") == 0);
        CHECK(rf_fmt_g(b, NAN, 12) == 3 && strcmp(b, "nan") == 0);
        CHECK(rf_fmt_g(b, -NAN, 12) == 3 && strcmp(b, "nan") == 0);
        CHECK(rf_fmt_g(b, INFINITY, 12) == 3 && strcmp(b, "inf") == 0);
        CHECK(rf_fmt_g(b, -INFINITY, 12) == 4 && strcmp(b, "-inf") == 0);
        /* out-of-range precisions are clamped */
        CHECK(rf_fmt_g(b, 1.25, 0) == 1 && strcmp(b, "1") == 0);
        rf_fmt_g(b, 0.1, 40);
        CHECK(strcmp(b, "0.10000000000000001") == 0);
    }

    /* rf_fmt_g_row against the snprintf texts joined by sep: rows of 1 to
     * 15 values mixing table magnitudes, random bit patterns (subnormals
     * too), zeros, infinities and nan, at 12 digits and at other
     * precisions; nothing written past n·(RF_FMT_G_MAX + 1) bytes */
    {
        enum { ROWMAX = 15, ROWBYTES = ROWMAX * (RF_FMT_G_MAX + 1) };
        static const double odd[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, 1e-320, 1.0};
        char got[ROWBYTES + 16], want[ROWMAX * 64];
        double v[ROWMAX];
        long rows_bad = 0;
        for (i = 0; i < 200000; i++) {
            size_t n = 1 + (size_t)(next64() % ROWMAX), j, w = 0;
            int prec = i % 4 ? 12 : 1 + (int)(next64() % 17);
            char sep = i & 1 ? ',' : ' ', *end;
            for (j = 0; j < n; j++) {
                uint64_t r = next64() % 8;
                v[j] = r < 5 ? exp(urand(log(1e-12), log(1e6))) * (r & 1 ? -1 : 1)
                       : r < 7 ? from_bits(next64()) : odd[next64() % 7];
                if (isnan(v[j])) v[j] = NAN;   /* the tables' "nan", not "-nan" */
                w += (size_t)snprintf(want + w, sizeof want - w, "%s%.*g", j ? (sep == ',' ? "," : " ") : "",
                                      prec, v[j]);
            }
            memset(got, 'X', sizeof got);
            end = rf_fmt_g_row(got, v, n, prec, sep);
            for (j = n * (RF_FMT_G_MAX + 1); j < sizeof got && got[j] == 'X'; j++) {}
            if ((size_t)(end - got) != w || memcmp(got, want, w) != 0 || j < sizeof got) {
                if (rows_bad < 5)
                    fprintf(stderr, "FAIL: rf_fmt_g_row at prec %d: '%.*s', snprintf '%s'\n", prec,
                            (int)(end - got), got, want);
                rows_bad++;
            }
        }
        printf("rf_fmt_g_row vs snprintf: 200000 rows, %ld differ\n", rows_bad);
        CHECK(rows_bad == 0);
    }

    /* speed, for the record (not checked: machines differ) */
    {
        static double vals[200000];
        char b[64];
        double t0, t1, t2, sink = 0;
        size_t len = 0;
        for (i = 0; i < 200000; i++) vals[i] = exp(urand(log(1e-8), log(1e6)));
        t0 = (double)clock();
        for (i = 0; i < 200000; i++) len += rf_fmt_g(b, vals[i], 12);
        t1 = (double)clock();
        for (i = 0; i < 200000; i++) len += (size_t)snprintf(b, sizeof b, "%.12g", vals[i]);
        t2 = (double)clock();
        sink = (double)len;
        printf("rf_fmt_g %.0f ns per number, snprintf %.0f ns (%.1fx) [%g]\n",
               (t1 - t0) / CLOCKS_PER_SEC / 200000 * 1e9, (t2 - t1) / CLOCKS_PER_SEC / 200000 * 1e9,
               (t2 - t1) / (t1 - t0 > 0 ? t1 - t0 : 1), sink > 0 ? 1.0 : 0.0);
    }
    return check_summary();
}
