/* ridefrf CLI — diagnose on records of any excitation (diagnose_records.c). */
#ifndef RIDEFRF_CLI_DIAGNOSE_RECORDS_H
#define RIDEFRF_CLI_DIAGNOSE_RECORDS_H

#include <stddef.h>
#include "cli.h"
#include "ridefrf/diagnose.h"

/* Diagnose model m on the time series data[0..ndata), predicting holdout
 * (may be NULL) and writing its table and series when those paths are
 * given, the fits on threads threads; returns the exit status (messages
 * printed). */
int cli_diagnose_records(const cli_common *c, const rf_model *m, const rf_system *s,
                         const char *const *data, size_t ndata, const char *holdout,
                         const char *holdout_table, const char *holdout_series, int json,
                         unsigned threads);

#endif
