/* libFuzzer harness: rf_rig_table_parse (damper force-velocity tables). */
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include "fuzz_common.h"
#include "ridefrf/rig.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static rf_damper_table t;
    char err[512];
    rf_status st;
    size_t i;
    memset(err, 'x', sizeof err);
    st = rf_rig_table_parse((const char *)data, size, "fuzz.tab", &t, err, sizeof err);
    fuzz_check_err(err, sizeof err, st != RF_OK);
    if (st != RF_OK) return 0;
    if (t.n < 2 || t.n > RF_RIG_TABLE_MAX) abort();
    for (i = 0; i + 1 < t.n; i++)   /* the documented invariants */
        if (!(t.v[i + 1] > t.v[i]) || !(t.f[i + 1] >= t.f[i]) || !isfinite(t.f[i])) abort();
    return 0;
}
