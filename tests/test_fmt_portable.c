/* tests/test_fmt.c on the formatter's plain-C paths (no 128-bit integers,
 * no little-endian word tricks): src/core/fmt.c compiled into this program
 * with RF_FMT_PORTABLE, in place of the library's copy. */
#define RF_FMT_PORTABLE 1
#include "core/fmt.c"
#include "test_fmt.c"
