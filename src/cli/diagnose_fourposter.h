/* ridefrf CLI — diagnose half and full cars on a four-poster rig
 * (diagnose_fourposter.c). */
#ifndef RIDEFRF_CLI_DIAGNOSE_FOURPOSTER_H
#define RIDEFRF_CLI_DIAGNOSE_FOURPOSTER_H

#include "cli.h"
#include "ridefrf/fourposter.h"

/* Diagnose half or full car m on the MEASURED table at meas_path, with the
 * candidates of cand_list (NULL: all), a --table (may be NULL) and the rig
 * runs on nthreads threads (0: every core); returns the exit status
 * (messages printed). */
int cli_diagnose_fourposter(const cli_common *c, const rf_model *m, const rf_system *s,
                            const char *meas_path, const char *cand_list, const char *table,
                            int json, unsigned nthreads);

/* Checks cand_list as cli_diagnose_fourposter would (diagnose --batch does
 * before any case runs); returns the exit status (message printed). */
int cli_diagnose_fourposter_candidates(const rf_model *m, const char *cand_list);

#endif
