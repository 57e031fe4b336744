/* ridefrf — text helpers (see text.h). */
#include <string.h>
#include "ridefrf/text.h"

/* Longest name compared; longer names are never "near" anything. */
#define RF_TEXT_NEAR_MAX 64
#define RF_TEXT_NEAR_DIST 2

static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j;
    size_t row[RF_TEXT_NEAR_MAX + 1];
    if (la > RF_TEXT_NEAR_MAX || lb > RF_TEXT_NEAR_MAX) return (size_t)-1;
    for (j = 0; j <= lb; j++) row[j] = j;
    for (i = 1; i <= la; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (j = 1; j <= lb; j++) {
            size_t up = row[j], best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            diag = up;
            row[j] = best;
        }
    }
    return row[lb];
}

const char *rf_text_nearest(const char *name, const char *const *cand, size_t n)
{
    const char *best = NULL;
    size_t bd = (size_t)-1, i, len = strlen(name);
    for (i = 0; i < n; i++) {
        size_t d = edit_distance(name, cand[i]);
        if (d < bd) { bd = d; best = cand[i]; }
    }
    return (bd <= RF_TEXT_NEAR_DIST && bd < len) ? best : NULL;
}
