/* ridefrf — exact %.Ng formatting (fmt.h).
 *
 * For finite x = m·2^e (m < 2^53) with P significant digits the decimal
 * exponent E = floor(log10 |x|) is one of floor(b·log10 2) and that plus
 * one, b = floor(log2 |x|). With s = P − 1 − floor(b·log10 2) the number
 *     N = |x|·10^s = m·5^s·2^(e+s)        (or m·2^e / 10^−s when s < 0)
 * has P or P + 1 digits before the point; its integer part q and whether
 * the fraction is zero, below, at or above one half are found exactly with
 * integer arithmetic: 128-bit for 0 <= s <= 27 (5^27 < 2^63) and for
 * integers below 2^64, a small bignum otherwise. One extra digit is folded
 * into the fraction class; then q is rounded half to even, which is what
 * glibc's printf does for exact ties in the default rounding mode. */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "ridefrf/fmt.h"

enum { FR_ZERO, FR_BELOW, FR_HALF, FR_ABOVE };   /* fraction of N vs 1/2 */

static const uint64_t pow10_u64[20] = {
    1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
    100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull,
    10000000000000ull, 100000000000000ull, 1000000000000000ull, 10000000000000000ull,
    100000000000000000ull, 1000000000000000000ull, 10000000000000000000ull};

/* 64 × 64 → 128 bits */
static void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *lo = (mid << 32) | (p00 & 0xffffffffu);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* ---- small bignum: little-endian 32-bit limbs ---------------------------- */
#define BIG_LIMBS 40   /* 1280 bits: m·5^(P+324), m·2^971 and 10^325 fit */
typedef struct {
    size_t n;
    uint32_t d[BIG_LIMBS];
} big;

static void big_set(big *a, uint64_t v)
{
    a->d[0] = (uint32_t)v;
    a->d[1] = (uint32_t)(v >> 32);
    a->n = a->d[1] ? 2 : a->d[0] ? 1 : 0;
}

static void big_mul_small(big *a, uint32_t m)
{
    uint64_t carry = 0;
    size_t i;
    for (i = 0; i < a->n; i++) {
        uint64_t t = (uint64_t)a->d[i] * m + carry;
        a->d[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry && a->n < BIG_LIMBS) a->d[a->n++] = (uint32_t)carry;
}

static void big_mul_pow5(big *a, int k)
{
    static const uint32_t p5[14] = {1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u,
                                    390625u, 1953125u, 9765625u, 48828125u, 244140625u,
                                    1220703125u};
    for (; k >= 13; k -= 13) big_mul_small(a, p5[13]);
    if (k > 0) big_mul_small(a, p5[k]);
}

static void big_shl(big *a, int k)
{
    size_t w = (size_t)k / 32, i;
    unsigned b = (unsigned)k % 32;
    if (a->n == 0) return;
    if (b) {
        uint32_t carry = 0;
        for (i = 0; i < a->n; i++) {
            uint32_t t = a->d[i];
            a->d[i] = (t << b) | carry;
            carry = t >> (32 - b);
        }
        if (carry && a->n < BIG_LIMBS) a->d[a->n++] = carry;
    }
    if (w) {
        if (a->n + w > BIG_LIMBS) w = BIG_LIMBS - a->n;
        memmove(a->d + w, a->d, a->n * sizeof a->d[0]);
        memset(a->d, 0, w * sizeof a->d[0]);
        a->n += w;
    }
}

static int big_bit(const big *a, size_t k)
{
    return k / 32 < a->n ? (int)(a->d[k / 32] >> (k % 32) & 1u) : 0;
}

/* any bit below position k set? */
static int big_low_nonzero(const big *a, size_t k)
{
    size_t i;
    for (i = 0; i < k / 32 && i < a->n; i++)
        if (a->d[i]) return 1;
    if (k % 32 && k / 32 < a->n && (a->d[k / 32] & ((1u << (k % 32)) - 1u))) return 1;
    return 0;
}

static int big_cmp(const big *a, const big *b)
{
    size_t i;
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (i = a->n; i-- > 0;)
        if (a->d[i] != b->d[i]) return a->d[i] < b->d[i] ? -1 : 1;
    return 0;
}

static void big_sub(big *a, const big *b)   /* a −= b, a >= b */
{
    uint64_t borrow = 0;
    size_t i;
    for (i = 0; i < a->n; i++) {
        uint64_t t = (uint64_t)a->d[i] - (i < b->n ? b->d[i] : 0) - borrow;
        a->d[i] = (uint32_t)t;
        borrow = (t >> 32) & 1u;
    }
    while (a->n && a->d[a->n - 1] == 0) a->n--;
}

static void big_shr1(big *a)
{
    size_t i;
    for (i = 0; i < a->n; i++)
        a->d[i] = (a->d[i] >> 1) | (i + 1 < a->n ? a->d[i + 1] << 31 : 0);
    while (a->n && a->d[a->n - 1] == 0) a->n--;
}

/* q = floor(m·5^s·2^k) and its fraction class, s >= 0 */
static uint64_t digits_big_up(uint64_t m, int s, int k, int *fr)
{
    big a;
    uint64_t q = 0;
    size_t sh, i;
    big_set(&a, m);
    big_mul_pow5(&a, s);
    if (k >= 0) {
        big_shl(&a, k);
        *fr = FR_ZERO;
        return (uint64_t)a.d[0] | (a.n > 1 ? (uint64_t)a.d[1] << 32 : 0);
    }
    sh = (size_t)-k;
    for (i = 0; i < 64; i++) q |= (uint64_t)big_bit(&a, sh + i) << i;
    if (!big_bit(&a, sh - 1)) *fr = big_low_nonzero(&a, sh - 1) ? FR_BELOW : FR_ZERO;
    else *fr = big_low_nonzero(&a, sh - 1) ? FR_ABOVE : FR_HALF;
    return q;
}

/* q = floor(m·2^e / 10^t) and its fraction class, t >= 1, by binary long
 * division (q < 2^64 by construction) */
static uint64_t digits_big_down(uint64_t m, int e, int t, int *fr)
{
    big num, den, dd;
    uint64_t q = 0;
    int i, c;
    big_set(&num, m);
    if (e > 0) big_shl(&num, e);
    big_set(&dd, 1);
    big_mul_pow5(&dd, t);
    big_shl(&dd, t + (e < 0 ? -e : 0));   /* the divisor 10^t·2^max(−e, 0) */
    den = dd;
    big_shl(&den, 63);
    for (i = 63; i >= 0; i--) {
        if (big_cmp(&num, &den) >= 0) {
            big_sub(&num, &den);
            q |= 1ull << i;
        }
        big_shr1(&den);
    }
    if (num.n == 0) {   /* num is the remainder */
        *fr = FR_ZERO;
        return q;
    }
    big_shl(&num, 1);
    c = big_cmp(&num, &dd);
    *fr = c < 0 ? FR_BELOW : c == 0 ? FR_HALF : FR_ABOVE;
    return q;
}

/* The integer part of |x|·10^s and its fraction class. */
static uint64_t scaled(uint64_t m, int e, int s, int *fr)
{
    if (s >= 0 && s <= 27) {
        static const uint64_t p5[28] = {
            1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull,
            1953125ull, 9765625ull, 48828125ull, 244140625ull, 1220703125ull,
            6103515625ull, 30517578125ull, 152587890625ull, 762939453125ull,
            3814697265625ull, 19073486328125ull, 95367431640625ull, 476837158203125ull,
            2384185791015625ull, 11920928955078125ull, 59604644775390625ull,
            298023223876953125ull, 1490116119384765625ull, 7450580596923828125ull};
        uint64_t hi, lo;
        int k = e + s;
        mul64(m, p5[s], &hi, &lo);
        if (k >= 0) {   /* N is an integer (small by construction) */
            *fr = FR_ZERO;
            return lo << k;
        }
        if (k > -128) {
            unsigned sh = (unsigned)-k;
            uint64_t q, rh, rl, hh, hl;   /* remainder (rh:rl), half (hh:hl) */
            if (sh < 64) {
                q = (lo >> sh) | (sh ? hi << (64 - sh) : 0);
                rh = 0; rl = lo & ((1ull << sh) - 1);
                hh = 0; hl = 1ull << (sh - 1);   /* NOLINT: k < 0 here, so sh >= 1 */
            } else {
                q = sh == 64 ? hi : hi >> (sh - 64);
                rh = sh == 64 ? 0 : hi & ((1ull << (sh - 64)) - 1);
                rl = lo;
                hh = sh == 64 ? 0 : 1ull << (sh - 65);
                hl = sh == 64 ? 1ull << 63 : 0;
            }
            if (rh == 0 && rl == 0) *fr = FR_ZERO;
            else if (rh < hh || (rh == hh && rl < hl)) *fr = FR_BELOW;
            else if (rh == hh && rl == hl) *fr = FR_HALF;
            else *fr = FR_ABOVE;
            return q;
        }
    }
    if (s < 0 && s >= -19 && e >= 0 && (e <= 11 || (e < 64 && (m >> (64 - e)) == 0))) {
        uint64_t a = m << e, p = pow10_u64[-s], r = a % p;
        *fr = r == 0 ? FR_ZERO : r < p - r ? FR_BELOW : r == p - r ? FR_HALF : FR_ABOVE;
        return a / p;
    }
    if (s < 0 && s >= -19 && e < 0 && e > -64) {
        /* x = a + f (a integer, 0 <= f < 1): q = floor(a/p), fraction
         * (r + f)/p vs 1/2, i.e. 2r + 2f vs p; p = 10^t is even, so 2r < p
         * means 2r + 2f < p */
        uint64_t f = m & ((1ull << -e) - 1), a = m >> -e, p = pow10_u64[-s], r = a % p;
        if (r == 0 && f == 0) *fr = FR_ZERO;
        else if (r < p - r) *fr = FR_BELOW;
        else if (r == p - r) *fr = f ? FR_ABOVE : FR_HALF;
        else *fr = FR_ABOVE;
        return a / p;
    }
    if (s >= 0) return digits_big_up(m, s, e + s, fr);
    return digits_big_down(m, e, -s, fr);
}

/* The prec (<= 18) decimal digits of q < 10^prec, zero-padded, two at a
 * time in 32-bit arithmetic. */
static void put_digits(char *dig, uint64_t q, int prec)
{
    static const char pairs[201] =
        "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
        "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
        "8081828384858687888990919293949596979899";
    char t[24];
    uint32_t blk[3];
    int i, j;
    blk[2] = (uint32_t)(q % 100000000u);
    q /= 100000000u;
    blk[1] = (uint32_t)(q % 100000000u);
    blk[0] = (uint32_t)(q / 100000000u);
    for (i = 0; i < 3; i++) {   /* 8 digits each: t[0..24) */
        uint32_t a = blk[i] / 10000u, b = blk[i] % 10000u;
        memcpy(t + 8 * i, pairs + 2 * (a / 100u), 2);
        memcpy(t + 8 * i + 2, pairs + 2 * (a % 100u), 2);
        memcpy(t + 8 * i + 4, pairs + 2 * (b / 100u), 2);
        memcpy(t + 8 * i + 6, pairs + 2 * (b % 100u), 2);
    }
    for (j = 0; j < prec; j++) dig[j] = t[24 - prec + j];
}

size_t rf_fmt_g(char *buf, double x, int prec)
{
    uint64_t bits, m, q, lim;
    int e, b, E, fr, neg, s, i, nd;
    char dig[24], *p = buf;
    if (prec < 1) prec = 1;
    if (prec > RF_FMT_G_PREC_MAX) prec = RF_FMT_G_PREC_MAX;
    if (isnan(x)) { memcpy(buf, "nan", 4); return 3; }
    if (isinf(x)) {
        if (x > 0) { memcpy(buf, "inf", 4); return 3; }
        memcpy(buf, "-inf", 5);
        return 4;
    }
    memcpy(&bits, &x, sizeof bits);
    neg = (int)(bits >> 63);
    if (neg) *p++ = '-';
    e = (int)(bits >> 52 & 0x7ff);
    m = bits & ((1ull << 52) - 1);
    if (e == 0 && m == 0) { *p++ = '0'; *p = '\0'; return (size_t)(p - buf); }
    if (e) { m |= 1ull << 52; e -= 1075; } else e = -1074;
    for (b = 63; !(m >> b & 1u); b--) {}
    b += e;   /* floor(log2 |x|) */
    E = (int)floor((double)b * 0.30102999566398119521);   /* never exactly integral for b != 0 */
    s = prec - 1 - E;
    q = scaled(m, e, s, &fr);
    lim = pow10_u64[prec];
    if (q >= lim) {   /* one digit too many: fold it into the fraction */
        int d = (int)(q % 10);
        q /= 10;
        E++;
        if (d > 5 || (d == 5 && fr != FR_ZERO)) fr = FR_ABOVE;
        else if (d == 5) fr = FR_HALF;
        else fr = (d == 0 && fr == FR_ZERO) ? FR_ZERO : FR_BELOW;
    }
    if (fr == FR_ABOVE || (fr == FR_HALF && (q & 1u))) q++;
    if (q == lim) { q /= 10; E++; }
    put_digits(dig, q, prec);
    nd = prec;
    while (nd > 1 && dig[nd - 1] == '0') nd--;   /* %g drops trailing zeros */
    if (E < -4 || E >= prec) {
        int ae = E < 0 ? -E : E;
        *p++ = dig[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, dig + 1, (size_t)(nd - 1));
            p += nd - 1;
        }
        *p++ = 'e';
        *p++ = E < 0 ? '-' : '+';
        if (ae >= 100) *p++ = (char)('0' + ae / 100);
        *p++ = (char)('0' + ae / 10 % 10);
        *p++ = (char)('0' + ae % 10);
    } else if (E >= 0) {
        memcpy(p, dig, (size_t)(E + 1 < nd ? E + 1 : nd));
        p += E + 1 < nd ? E + 1 : nd;
        for (i = nd; i < E + 1; i++) *p++ = '0';
        if (nd > E + 1) {
            *p++ = '.';
            memcpy(p, dig + E + 1, (size_t)(nd - E - 1));
            p += nd - E - 1;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (i = 0; i < -E - 1; i++) *p++ = '0';
        memcpy(p, dig, (size_t)nd);
        p += nd;
    }
    *p = '\0';
    return (size_t)(p - buf);
}
