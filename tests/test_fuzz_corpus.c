/* Regression test of the fuzz harnesses (tests/fuzz/): every file of the
 * seed corpus tests/fuzz/corpus/<target>/ -- small valid and invalid inputs,
 * and every input a fuzzer ever crashed on -- goes through the same harness
 * the fuzzer runs (which aborts on a broken invariant), here under the
 * ordinary and the sanitizer build without clang. Run from the source root. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"

#define LLVMFuzzerTestOneInput fuzz_model_one
#include "fuzz/fuzz_model.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_measured_one
#include "fuzz/fuzz_measured.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_table_one
#include "fuzz/fuzz_table.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_timeseries_one
#include "fuzz/fuzz_timeseries.c"
#undef LLVMFuzzerTestOneInput

/* Largest corpus file read (seeds are a few kB). */
#define CORPUS_MAX_BYTES (1u << 20)

static size_t run_dir(const char *target, int (*one)(const uint8_t *, size_t))
{
    char path[512];
    static char buf[CORPUS_MAX_BYTES];
    size_t count = 0;
    DIR *d;
    struct dirent *e;
    snprintf(path, sizeof path, "tests/fuzz/corpus/%s", target);
    d = opendir(path);
    if (!CHECK(d != NULL)) return 0;
    while ((e = readdir(d)) != NULL) {
        FILE *f;
        size_t n;
        if (e->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "tests/fuzz/corpus/%s/%s", target, e->d_name);
        f = fopen(path, "rb");
        if (!CHECK(f != NULL)) continue;
        n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        CHECK(one((const uint8_t *)buf, n) == 0);   /* aborts on a broken invariant */
        count++;
    }
    closedir(d);
    return count;
}

int main(void)
{
    CHECK(run_dir("model", fuzz_model_one) >= 3);
    CHECK(run_dir("measured", fuzz_measured_one) >= 3);
    CHECK(run_dir("table", fuzz_table_one) >= 2);
    CHECK(run_dir("timeseries", fuzz_timeseries_one) >= 2);
    return check_summary();
}
