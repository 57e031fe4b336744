/* The version macros agree with each other and with the library linked in. */
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "ridefrf/version.h"

int main(void)
{
    char want[32];
    snprintf(want, sizeof want, "%d.%d.%d", RIDEFRF_VERSION_MAJOR, RIDEFRF_VERSION_MINOR,
             RIDEFRF_VERSION_PATCH);
    CHECK(strcmp(RIDEFRF_VERSION_STRING, want) == 0);
    CHECK(strcmp(rf_version(), RIDEFRF_VERSION_STRING) == 0);
    return check_summary();
}
