/* Shared by the libFuzzer harnesses: a quarter-car system to parse against,
 * and a check that an error message is one NUL-terminated line. */
#ifndef RIDEFRF_FUZZ_COMMON_H
#define RIDEFRF_FUZZ_COMMON_H

#include <stdlib.h>
#include <string.h>
#include "ridefrf/model.h"
#include "ridefrf/system.h"

static const rf_system *fuzz_quarter(void)
{
    static rf_system s;
    static int ready;
    if (!ready) {
        static const char text[] = "model = quarter\nms = 329\nmu = 31\nks = 23622\n"
                                   "cs = 2000\nkt = 212108\nct = 207\n";
        rf_model m;
        if (rf_model_parse(text, sizeof text - 1, "fuzz", &m, NULL, 0) != RF_OK ||
            rf_system_assemble(&m, &s) != RF_OK)
            abort();
        ready = 1;
    }
    return &s;
}

/* On failure a parser's message must be non-empty and terminated inside
 * its buffer. */
static void fuzz_check_err(const char *err, size_t len, int failed)
{
    if (!failed) return;
    if (!memchr(err, '\0', len) || err[0] == '\0') abort();
}

#endif
