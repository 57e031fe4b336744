/* ridefrf — the complex type of the public interface.
 *
 * rf_complex is double _Complex in C and std::complex<double> in C++. The
 * two have the same size, alignment and layout (C11 6.2.5p13: an array of
 * two doubles, real part first; C++11 [complex.numbers]p4 guarantees the
 * same), so arrays and struct members are shared as they are. By value they
 * travel the same way on the ABIs ridefrf is built for (x86-64 System V:
 * two SSE registers; AArch64: a homogeneous pair of doubles). */
#ifndef RIDEFRF_CPLX_H
#define RIDEFRF_CPLX_H

#ifdef __cplusplus
#include <complex>
typedef std::complex<double> rf_complex;
#else
#ifdef __STDC_NO_COMPLEX__
#error "ridefrf needs C99 complex arithmetic (<complex.h>)"
#endif
#include <complex.h>
typedef double _Complex rf_complex;
#endif

/* Around declarations that return rf_complex (or a struct of them) by value
 * with C linkage: clang++ warns that std::complex is not a C type
 * (-Wreturn-type-c-linkage), which the paragraph above answers. */
#if defined(__cplusplus) && defined(__clang__)
#define RF_CPLX_RETURNS_BEGIN _Pragma("clang diagnostic push") \
    _Pragma("clang diagnostic ignored \"-Wreturn-type-c-linkage\"")
#define RF_CPLX_RETURNS_END _Pragma("clang diagnostic pop")
#else
#define RF_CPLX_RETURNS_BEGIN
#define RF_CPLX_RETURNS_END
#endif

#endif
