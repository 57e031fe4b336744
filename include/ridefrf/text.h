/* ridefrf — small text helpers shared by parsers and the CLI. */
#ifndef RIDEFRF_TEXT_H
#define RIDEFRF_TEXT_H

#include <stddef.h>

/* The candidate nearest to name by Levenshtein distance, when that distance
 * is at most 2 and less than the length of name (so "zz" suggests nothing);
 * NULL otherwise. Ties go to the earlier candidate. */
const char *rf_text_nearest(const char *name, const char *const *cand, size_t n);

#endif
