/* ridefrf — private helpers shared by library modules. */
#ifndef RIDEFRF_INTERNAL_H
#define RIDEFRF_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>
#include "core/cmplx.h"
#include "ridefrf/status.h"

#define RF_PI 3.14159265358979323846      /* π, not in C11 <math.h> */
#define RF_TWO_PI 6.28318530717958647692   /* 2π */

/* snprintf into err (errlen may be 0, err may be NULL). */
void rf_errorf(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Longest piece of user text quoted in a message. */
#define RF_QUOTE_MAX 40
/* Copy n bytes of user text into out (RF_QUOTE_MAX + 4 bytes) for quoting:
 * non-printable bytes become '?', long text is cut with "...". */
const char *rf_quote(const char *s, size_t n, char *out);

/* Parse the n bytes at s as a plain decimal number (optional sign, digits
 * with an optional point, optional exponent) and nothing else, with
 * |value| <= max_abs. Hex floats, nan and inf are refused even though strtod
 * takes them. On failure writes the problem to why and returns 0. */
int rf_parse_decimal(const char *s, size_t n, double max_abs, double *out,
                     char *why, size_t whylen);

/* Table text: blanks are space, tab and carriage return. rf_words splits
 * [p, end) into whitespace-separated words (w[i], wl[i] bytes) and returns
 * their count, max + 1 when there are more than max. */
int rf_is_blank(char c);
size_t rf_words(const char *p, const char *end, const char **w, size_t *wl, size_t max);

/* qsort comparison of doubles, ascending (NaN-free input). */
int rf_cmp_double(const void *a, const void *b);

/* Read a whole file of at most max bytes into a malloc'd, NUL-terminated
 * buffer (*buf, caller frees). RF_EIO ("PATH: cannot open: ..."), RF_ENOMEM. */
rf_status rf_read_file(const char *path, size_t max, char **buf, size_t *len,
                       char *err, size_t errlen);

#endif
