/* libFuzzer harness: rf_timeseries_parse against a quarter-car system, then
 * rf_sines_extract on what parsed (small inputs only: extraction is
 * linear in the samples, the fuzzer's inputs are a few kB). */
#include <stddef.h>
#include <stdint.h>
#include "fuzz_common.h"
#include "ridefrf/measured.h"
#include "ridefrf/sines.h"
#include "ridefrf/timeseries.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512], warn[512];
    rf_timeseries ts;
    rf_measured m;
    rf_sines_options opt = rf_sines_options_default();
    rf_status st;
    memset(err, 'x', sizeof err);
    (void)rf_timeseries_sniff((const char *)data, size);
    st = rf_timeseries_parse((const char *)data, size, "fuzz.ts", fuzz_quarter(), &ts, err,
                             sizeof err);
    fuzz_check_err(err, sizeof err, st != RF_OK);
    if (st != RF_OK) return 0;
    memset(err, 'x', sizeof err);
    st = rf_sines_extract(&ts, fuzz_quarter(), &opt, &m, err, sizeof err, warn, sizeof warn);
    fuzz_check_err(err, sizeof err, st != RF_OK);
    if (st == RF_OK) rf_measured_free(&m);
    rf_timeseries_free(&ts);
    return 0;
}
