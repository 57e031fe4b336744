/* libFuzzer harness: rf_model_parse, then -s overrides from the same bytes,
 * validation and assembly of whatever parsed. */
#include <stddef.h>
#include <stdint.h>
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    rf_model m;
    rf_system s;
    rf_status st;
    memset(err, 'x', sizeof err);
    st = rf_model_parse((const char *)data, size, "fuzz.car", &m, err, sizeof err);
    fuzz_check_err(err, sizeof err, st != RF_OK);
    if (st != RF_OK) return 0;
    if (rf_system_assemble(&m, &s) != RF_OK) abort();   /* validated models assemble */
    {   /* the first line as a -s override */
        char line[128];
        size_t n = 0;
        while (n < size && n < sizeof line - 1 && data[n] != '\n') {
            line[n] = (char)data[n];
            n++;
        }
        line[n] = '\0';
        if (!memchr(line, '\0', n)) {
            st = rf_model_set(&m, line, err, sizeof err);
            fuzz_check_err(err, sizeof err, st != RF_OK);
            (void)rf_model_validate(&m, "fuzz.car", err, sizeof err);
        }
    }
    return 0;
}
