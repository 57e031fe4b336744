/* ridefrf CLI — diagnose on records of any excitation (diagnose_records.c). */
#ifndef RIDEFRF_CLI_DIAGNOSE_RECORDS_H
#define RIDEFRF_CLI_DIAGNOSE_RECORDS_H

#include <stddef.h>
#include "cli.h"
#include "ridefrf/diagnose.h"
#include "ridefrf/json.h"

/* Diagnose model m on the time series data[0..ndata), predicting holdout
 * (may be NULL) and writing its table and series when those paths are
 * given; returns the exit status (messages printed). */
int cli_diagnose_records(const cli_common *c, const rf_model *m, const rf_system *s,
                         const char *const *data, size_t ndata, const char *holdout,
                         const char *holdout_table, const char *holdout_series, int json);

/* The gap keys shared by both diagnosis routes' JSON: gap_before_db,
 * gap_after_db, heldout_gap_before_db, heldout_gap_after_db and the "gap"
 * object (output, input when not NULL, f_lo_hz, f_hi_hz, band). */
void cli_json_gaps(rf_json *j, double before_db, double after_db, double heldout_before_db,
                   double heldout_after_db, const char *output, const char *input,
                   double f_lo_hz, double f_hi_hz, rf_band band);

#endif
