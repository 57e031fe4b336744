/* rf_fmt_g against snprintf, part B of 10^8 (tests/fmt_bulk.h): the
 * magnitudes a table holds, values that round to 10^k at every precision
 * (and their neighbours), integers, short dyadic fractions (ties at many
 * precisions), random values at every precision; negative zero, inf and
 * -inf as printf spells them, nan as the tables do. */
#include "fmt_bulk.h"

static double urand(double lo, double hi)
{
    return lo + (hi - lo) * (double)(bulk_next() >> 11) / 9007199254740992.0;
}

int main(void)
{
    long n = bulk_budget(), i;
    double t0 = bulk_seconds(), x;
    int p, j;
    bulk_rng = 0xD1B54A32D192ED03ull;
    /* 45%: 1e-30 .. 1e30, log-uniform, both signs, %.12g */
    for (i = 0; i < n / 100 * 45; i++) {
        x = exp(urand(-69.0775527898, 69.0775527898));
        bulk_one(i & 1 ? -x : x, 12);
    }
    /* 15%: just below and above (10^p − 1/2)·10^(k−p), which rounds to
     * 10^k at p digits: the carry into a new leading digit */
    for (i = 0; i < n / 100 * 15 / 9; i++) {
        int k = (int)(bulk_next() % 630) - 320;
        p = bulk_next() % 3 ? 12 : 1 + (int)(bulk_next() % 17);
        x = (pow(10.0, p) - 0.5) * pow(10.0, k - p);
        if (!isfinite(x) || x == 0) continue;
        bulk_one(x, p);
        {
            double lo = x, hi = x;
            for (j = 0; j < 4; j++) {
                lo = nextafter(lo, 0);
                hi = nextafter(hi, INFINITY);
                bulk_one(lo, p);
                if (isfinite(hi)) bulk_one(hi, p);
            }
        }
    }
    /* 10%: integers, small, large, near 2^53 and 2^64 */
    for (i = 0; i < n / 100 * 10 / 4; i++) {
        bulk_one((double)(bulk_next() % 100000), 12);
        bulk_one((double)(bulk_next() >> 11), 12);
        bulk_one((double)(bulk_next() >> (11 + bulk_next() % 50)), 12);
        bulk_one((double)bulk_next(), 1 + (int)(bulk_next() % 17));
    }
    /* 10%: short dyadic fractions: exact ties at every precision */
    for (i = 0; i < n / 100 * 10 / 2; i++) {
        x = ldexp((double)(bulk_next() % 2000000), -(int)(bulk_next() % 24));
        bulk_one(x, 1 + (int)(bulk_next() % 17));
        bulk_one(x, 12);
    }
    /* the rest: table magnitudes at every precision */
    while (bulk_count < n) {
        x = exp(urand(-69.0775527898, 69.0775527898));
        bulk_one(x, 1 + (int)(bulk_next() % 17));
    }
    /* signed zeros, infinities as printf writes them; nan as the tables */
    for (p = 1; p <= 17; p++) {
        char b[RF_FMT_G_MAX];
        bulk_one(0.0, p);
        bulk_one(-0.0, p);
        bulk_one(INFINITY, p);
        bulk_one(-INFINITY, p);
        CHECK(rf_fmt_g(b, NAN, p) == 3 && strcmp(b, "nan") == 0);
        CHECK(rf_fmt_g(b, -NAN, p) == 3 && strcmp(b, "nan") == 0);
    }
    return bulk_finish("test_fmt_bulk_b", t0);
}
