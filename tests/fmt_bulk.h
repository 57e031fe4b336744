/* Shared by tests/test_fmt_bulk_a.c and tests/test_fmt_bulk_b.c: rf_fmt_g
 * against snprintf on 10^8 doubles in all, in two programs that the test
 * runner overlaps with the rest of the suite (snprintf is the slow part).
 * Each value also goes through rf_fmt_g_row as a row of one.
 * RIDEFRF_FMT_BULK=N scales the count (N values per program, default
 * FMT_BULK_DEFAULT). The first differences are printed; all of them are
 * left in $TMPDIR/ridefrf-fmt-bulk-XXXXXX ("prec %a printf ours row"). */
#ifndef RIDEFRF_FMT_BULK_H
#define RIDEFRF_FMT_BULK_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "check.h"
#include "scratch.h"
#include "ridefrf/fmt.h"

#define FMT_BULK_DEFAULT 50000000L

static uint64_t bulk_rng;
static uint64_t bulk_next(void)   /* xorshift64*, fixed seed per program */
{
    bulk_rng ^= bulk_rng >> 12; bulk_rng ^= bulk_rng << 25; bulk_rng ^= bulk_rng >> 27;
    return bulk_rng * 2685821657736338717ull;
}
static inline double bulk_from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static long bulk_count, bulk_bad;
static FILE *bulk_log;
static char bulk_log_path[512];

/* x through rf_fmt_g and through rf_fmt_g_row (its own fast path at 12
 * digits), both against snprintf */
static void bulk_one(double x, int prec)
{
    char want[64], got[RF_FMT_G_MAX], row[RF_FMT_G_MAX + 1];
    size_t n, nrow;
    snprintf(want, sizeof want, "%.*g", prec, x);
    n = rf_fmt_g(got, x, prec);
    nrow = (size_t)(rf_fmt_g_row(row, &x, 1, prec, ' ') - row);
    bulk_count++;
    if (n == strlen(want) && memcmp(want, got, n + 1) == 0 && nrow == n && memcmp(want, row, n) == 0)
        return;
    row[nrow < sizeof row ? nrow : sizeof row - 1] = '\0';
    if (bulk_bad < 10)
        fprintf(stderr, "FAIL: %%.%dg of %a (%.17g): printf '%s', rf_fmt_g '%s', row '%s'\n", prec,
                x, x, want, got, row);
    if (!bulk_log) bulk_log = scratch_open("fmt-bulk", bulk_log_path, sizeof bulk_log_path);
    if (bulk_log) fprintf(bulk_log, "%d %a %s %s %s\n", prec, x, want, got, row);
    bulk_bad++;
}

static long bulk_budget(void)
{
    const char *s = getenv("RIDEFRF_FMT_BULK");
    long n = s && *s ? atol(s) : FMT_BULK_DEFAULT;
    return n > 1000 ? n : 1000;
}

static double bulk_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int bulk_finish(const char *what, double t0)
{
    printf("%s: rf_fmt_g vs snprintf on %ld values, %ld differ (%.1f s)\n", what, bulk_count,
           bulk_bad, bulk_seconds() - t0);
    if (bulk_log) {
        fclose(bulk_log);
        printf("differences left in %s\n", bulk_log_path);
    }
    CHECK(bulk_bad == 0);
    return check_summary();
}

#endif
