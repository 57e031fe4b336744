/* ridefrf — exact, fast decimal formatting of doubles for tables.
 *
 * rf_fmt_g writes what printf("%.*g", prec, x) writes in the C locale with
 * round-to-nearest (glibc: correctly rounded from the exact binary value,
 * ties to even), byte for byte, for every finite double, many times
 * faster than glibc's snprintf (make bench: fmt_g12). tests/test_fmt.c
 * and tests/test_fmt_bulk_a.c, _b.c compare it with snprintf on over 10^8
 * doubles (every binade, subnormals, integers, powers of ten and their
 * neighbours, values that round to 10^k, signed zeros, exact ties), and
 * rf_fmt_g_row with snprintf's texts joined. */
#ifndef RIDEFRF_FMT_H
#define RIDEFRF_FMT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Room rf_fmt_g needs: the longest output, "-1.2345678901234567e-308"
 * (24 characters), and the NUL fit in 25 bytes; the rest is scratch that
 * the fast path may overwrite past the NUL (fixed-size copies instead of
 * loops). */
#define RF_FMT_G_MAX 48

/* Format x with prec significant digits, 1 <= prec <= RF_FMT_G_PREC_MAX
 * (another prec is taken as the nearest of those), into buf (at least
 * RF_FMT_G_MAX bytes), NUL-terminated; returns the length. Non-finite
 * values give "nan", "inf" or "-inf" (printf may write "-nan"); -0 gives
 * "-0" as printf does. Uses no global state; thread-safe.
 *
 * Method (src/core/fmt.c): |x|·10^(prec−1−E), E = floor(log10 |x|), from
 * one 64 × 128-bit product (64 × 64 at prec <= 12) with a table of powers
 * of ten, rounded half to even; when the product's error could decide the rounding (ties and
 * values within 2^−62 of one), exact integer and bignum arithmetic
 * decides. */
#define RF_FMT_G_PREC_MAX 17
size_t rf_fmt_g(char *buf, double x, int prec);

/* The n numbers x[0..n) as rf_fmt_g writes them, separated by sep (none
 * before the first or after the last), at out; returns the end (not
 * NUL-terminated). out needs n·(RF_FMT_G_MAX + 1) bytes. The tables' row
 * writer: one call per row, no allocation. */
char *rf_fmt_g_row(char *out, const double *x, size_t n, int prec, char sep);

#ifdef __cplusplus
}
#endif

#endif
