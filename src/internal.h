/* ridefrf — private helpers shared by library modules. */
#ifndef RIDEFRF_INTERNAL_H
#define RIDEFRF_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#define RF_TWO_PI 6.28318530717958647692   /* 2π, not in C11 <math.h> */

/* snprintf into err (errlen may be 0, err may be NULL). */
void rf_errorf(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
