/* ridefrf — status strings. */
#include "ridefrf/status.h"

const char *rf_strerror(rf_status s)
{
    switch (s) {
    case RF_OK:        return "success";
    case RF_EINVAL:    return "invalid argument";
    case RF_ENOMEM:    return "out of memory or size overflow";
    case RF_EIO:       return "input/output error";
    case RF_EPARSE:    return "malformed input";
    case RF_ESINGULAR: return "singular system (undamped resonance)";
    case RF_EILLCOND:  return "ill-conditioned system: digits lost";
    case RF_ENOCONV:   return "iteration did not converge";
    case RF_ERANGE:    return "result out of range";
    }
    return "unknown status";
}
