/* ridefrf — the version of the library linked in. */
#include "ridefrf/version.h"

const char *rf_version(void)
{
    return RIDEFRF_VERSION_STRING;
}
