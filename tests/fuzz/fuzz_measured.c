/* libFuzzer harness: rf_measured_parse against a quarter-car system. */
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include "fuzz_common.h"
#include "ridefrf/measured.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    rf_measured m;
    rf_status st;
    size_t i;
    memset(err, 'x', sizeof err);
    st = rf_measured_parse((const char *)data, size, "fuzz.tsv", fuzz_quarter(), &m, err,
                           sizeof err);
    fuzz_check_err(err, sizeof err, st != RF_OK);
    if (st != RF_OK) {
        if (m.n != 0 || m.rows != NULL) abort();   /* *out empty on error */
        return 0;
    }
    for (i = 0; i < m.n; i++)   /* the documented ranges hold for every row */
        if (!(m.rows[i].f_hz > 0 && m.rows[i].road_amp_m > 0 && m.rows[i].amp > 0 &&
              isfinite(m.rows[i].amp) && m.rows[i].output < rf_system_output_count(fuzz_quarter())))
            abort();
    rf_measured_free(&m);
    return 0;
}
