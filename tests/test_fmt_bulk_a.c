/* rf_fmt_g against snprintf, part A of 10^8 (tests/fmt_bulk.h): random bit
 * patterns over the whole exponent range (both signs), subnormals, exact
 * ties at 12 digits, powers of ten and two and their neighbours at every
 * precision, random values at every precision. */
#include "fmt_bulk.h"

int main(void)
{
    long n = bulk_budget(), i;
    double t0 = bulk_seconds(), x;
    int k, p, j;
    bulk_rng = 0x9E3779B97F4A7C15ull;
    /* 55%: random bit patterns, %.12g */
    for (i = 0; i < n / 100 * 55; i++) {
        x = bulk_from_bits(bulk_next());
        if (isfinite(x)) bulk_one(x, 12);
    }
    /* 10%: subnormals and the smallest normals, both signs */
    for (i = 0; i < n / 100 * 5; i++) {
        x = bulk_from_bits(bulk_next() >> (12 + bulk_next() % 42));
        bulk_one(x, 12);
        bulk_one(-x, 12);
    }
    /* 10%: exact ties at 12 digits, (Q + 1/2)·10^k with Q of 12 digits */
    for (i = 0; i < n / 100 * 10; i++) {
        uint64_t q = 100000000000ull + bulk_next() % 900000000000ull, p5 = 1, o;
        int kk = (int)(bulk_next() % 8) - 3;
        if (kk >= 0) {
            x = (double)(2 * q + 1) * pow(10.0, kk) / 2;
            if (x < 9007199254740992.0) bulk_one(x, 12);
        } else {   /* = o·2^(k−1) with o odd when 5^−k divides 2Q + 1 */
            for (j = 0; j < -kk; j++) p5 *= 5;
            o = ((2 * q + 1) / p5) | 1u;
            bulk_one(ldexp((double)o, kk - 1), 12);
        }
    }
    /* powers of ten and of two, and 4 neighbours each side, every precision */
    for (k = -325; k <= 308; k++)
        for (p = 1; p <= 17; p++) {
            double y = pow(10.0, k), lo = y, hi = y;
            bulk_one(y, p);
            for (j = 0; j < 4; j++) {
                lo = nextafter(lo, 0);
                hi = nextafter(hi, INFINITY);
                bulk_one(lo, p);
                if (isfinite(hi)) bulk_one(hi, p);
            }
        }
    for (k = -1074; k <= 1023; k++)
        for (p = 1; p <= 17; p += 4) {
            x = ldexp(1.0, k);
            bulk_one(x, p);
            bulk_one(nextafter(x, 0), p);
            bulk_one(-nextafter(x, INFINITY), p);
        }
    /* the rest: random bit patterns at every precision */
    while (bulk_count < n) {
        x = bulk_from_bits(bulk_next());
        if (isfinite(x)) bulk_one(x, 1 + (int)(bulk_next() % 17));
    }
    return bulk_finish("test_fmt_bulk_a", t0);
}
