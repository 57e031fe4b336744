/* ridefrf — small text helpers shared by parsers and the CLI. */
#ifndef RIDEFRF_TEXT_H
#define RIDEFRF_TEXT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The candidate nearest to the len bytes at name, for "did you mean"
 * messages: a case-insensitive match wins outright; otherwise the smallest
 * optimal-string-alignment distance (Levenshtein plus adjacent swaps, so
 * "cfs" is one edit from "csf") that is at most RF_TEXT_NEAR_DIST or half the
 * name's length, and less than the longer length (so "xy" suggests nothing).
 * NULL entries of cand are skipped; ties go to the earlier candidate.
 * Returns NULL when nothing is near. */
#define RF_TEXT_NEAR_DIST 2
const char *rf_text_nearest(const char *name, size_t len, const char *const *cand,
                            size_t count);

#ifdef __cplusplus
}
#endif

#endif
