/* Tiny test harness: CHECK, CHECK_CLOSE, CHECK_SKIP and a summary line.
 * Each test program ends with `return check_summary();`, which prints
 * "N passed, M failed" (", K skipped" when K > 0) and returns non-zero on
 * any failure. */
#ifndef RIDEFRF_CHECK_H
#define RIDEFRF_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed, check_failed, check_skipped;

#define CHECK(cond) check_true((cond) ? 1 : 0, #cond, __FILE__, __LINE__)
/* |got - want| <= abs + rel*|want|; NaN equals NaN, inf equals same inf. */
#define CHECK_CLOSE(got, want, abs, rel) \
    check_close((got), (want), (abs), (rel), #got, __FILE__, __LINE__)

/* A check that cannot run here (a missing tool): counted and said, never
 * passed silently. */
#define CHECK_SKIP(reason) check_skip((reason), __FILE__, __LINE__)

static inline void check_skip(const char *reason, const char *file, int line)
{
    check_skipped++;
    printf("skipped: %s (%s:%d)\n", reason, file, line);
}

static inline int check_true(int ok, const char *what, const char *file, int line)
{
    if (ok) { check_passed++; return 1; }
    check_failed++;
    fprintf(stderr, "%s:%d: FAIL: %s\n", file, line, what);
    return 0;
}

static inline int check_close(double got, double want, double abs_tol,
                              double rel_tol, const char *what,
                              const char *file, int line)
{
    int ok;
    if (isnan(want)) ok = isnan(got) != 0;
    else if (isinf(want)) ok = got == want;
    else ok = isfinite(got) && fabs(got - want) <= abs_tol + rel_tol * fabs(want);
    if (ok) { check_passed++; return 1; }
    check_failed++;
    fprintf(stderr, "%s:%d: FAIL: %s = %.17g, want %.17g (abs %g, rel %g)\n",
            file, line, what, got, want, abs_tol, rel_tol);
    return 0;
}

static inline int check_summary(void)
{
    if (check_skipped)
        printf("%d passed, %d failed, %d skipped\n", check_passed, check_failed, check_skipped);
    else
        printf("%d passed, %d failed\n", check_passed, check_failed);
    return check_failed ? 1 : 0;
}

#endif
