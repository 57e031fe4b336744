/* ridefrf — text helpers (see text.h). */
#include <string.h>
#include "ridefrf/text.h"

/* Longest candidate compared; longer names are never "near" anything. */
#define TEXT_CAND_MAX 31

static int lower_ascii(int c)
{
    return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c;
}

static size_t edit_distance(const char *name, size_t n, const char *cand)
{
    size_t m = strlen(cand), r0[TEXT_CAND_MAX + 1], r1[TEXT_CAND_MAX + 1],
           r2[TEXT_CAND_MAX + 1], i, j;
    size_t *prev2 = r0, *prev = r1, *cur = r2, *tmp;
    if (m > TEXT_CAND_MAX) return (size_t)-1;
    for (j = 0; j <= m; j++) prev[j] = j;
    for (i = 1; i <= n; i++) {
        cur[0] = i;
        for (j = 1; j <= m; j++) {
            size_t best = prev[j - 1] + (name[i - 1] == cand[j - 1] ? 0u : 1u);
            if (prev[j] + 1 < best) best = prev[j] + 1;
            if (cur[j - 1] + 1 < best) best = cur[j - 1] + 1;
            if (i > 1 && j > 1 && name[i - 1] == cand[j - 2]
                && name[i - 2] == cand[j - 1] && prev2[j - 2] + 1 < best)
                best = prev2[j - 2] + 1;
            cur[j] = best;
        }
        tmp = prev2; prev2 = prev; prev = cur; cur = tmp;
    }
    return prev[m];
}

static int equal_nocase(const char *a, size_t n, const char *b)
{
    size_t i;
    if (strlen(b) != n) return 0;
    for (i = 0; i < n; i++)
        if (lower_ascii((unsigned char)a[i]) != lower_ascii((unsigned char)b[i]))
            return 0;
    return 1;
}

const char *rf_text_nearest(const char *name, size_t n, const char *const *cand,
                            size_t count)
{
    const char *best = NULL;
    size_t best_d = (size_t)-1, i;
    for (i = 0; i < count; i++)
        if (cand[i] && equal_nocase(name, n, cand[i])) return cand[i];
    for (i = 0; i < count; i++) {
        size_t d, m, longest;
        if (!cand[i]) continue;
        d = edit_distance(name, n, cand[i]);
        m = strlen(cand[i]);
        longest = n > m ? n : m;
        if ((d <= RF_TEXT_NEAR_DIST || d <= n / 2) && d < longest && d < best_d) {
            best = cand[i];
            best_d = d;
        }
    }
    return best;
}
