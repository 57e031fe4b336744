/* ridefrf — private helpers (src/internal.h). */
#include <stdio.h>
#include "internal.h"

void rf_errorf(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0) return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}
