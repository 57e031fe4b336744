/* ridefrf — exact, fast decimal formatting of doubles for tables.
 *
 * rf_fmt_g writes what printf("%.*g", prec, x) writes in the C locale with
 * round-to-nearest (glibc: correctly rounded from the exact binary value,
 * ties to even), byte for byte, for every finite double, about ten times
 * faster. tests/test_fmt.c compares it with snprintf on millions of
 * doubles (every binade, subnormals, integers, signed zeros, exact ties). */
#ifndef RIDEFRF_FMT_H
#define RIDEFRF_FMT_H

#include <stddef.h>

/* Longest output plus the NUL: "-1.2345678901234567e-308". */
#define RF_FMT_G_MAX 32

/* Format x with prec significant digits, 1 <= prec <= RF_FMT_G_PREC_MAX
 * (another prec is taken as the nearest of those), into buf (at least
 * RF_FMT_G_MAX bytes), NUL-terminated; returns the length. Non-finite
 * values give "nan", "inf" or "-inf" (printf may write "-nan"). Uses no
 * global state; thread-safe. */
#define RF_FMT_G_PREC_MAX 17
size_t rf_fmt_g(char *buf, double x, int prec);

#endif
