/* ridefrf CLI — measured data from a MEASURED table or a time series. */
#ifndef RIDEFRF_CLI_EXTRACT_H
#define RIDEFRF_CLI_EXTRACT_H

#include "ridefrf/measured.h"
#include "ridefrf/sines.h"
#include "ridefrf/system.h"

/* Load path as a time series when its column header starts with `t zr`
 * (extracting the rows with the default options but mode, warnings to stderr as
 * "ridefrf VERB: warning: ..."), else as a MEASURED table: a drop-in for
 * rf_measured_load (same codes, message in err). */
rf_status cli_measured_load(const char *verb, const char *path, const rf_system *s,
                            rf_sines_mode mode, rf_measured *out, char *err, size_t errlen);

#endif
