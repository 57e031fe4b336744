/* ridefrf — CMPLX and CMPLXL (C11 7.3.9.3) where <complex.h> lacks them:
 * glibc defines them for gcc only, not for clang. x + I*y is no substitute
 * (an infinite or NaN y makes the real part NaN); __builtin_complex builds
 * the value from its parts exactly, as the standard macros do. Shared by the
 * library (through internal.h) and the tests. */
#ifndef RIDEFRF_CORE_CMPLX_H
#define RIDEFRF_CORE_CMPLX_H

#include <complex.h>

#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif
#ifndef CMPLXL
#define CMPLXL(x, y) __builtin_complex((long double)(x), (long double)(y))
#endif

#endif
