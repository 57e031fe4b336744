/* ridefrf — measured rig data (the MEASURED format, doc/interface.md §11).
 *
 * A whitespace table, '#' comments, one row per stepped-sine test point. The
 * last comment line before the first data row names the columns when its
 * first word is a column name; otherwise (or with no comment at all) the
 * columns are `f_hz road_amp_m output amp phase_deg`. */
#ifndef RIDEFRF_MEASURED_H
#define RIDEFRF_MEASURED_H

#include <stddef.h>
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Columns; bit (1u << RF_COL_x) is set in rf_measured.has when present. */
typedef enum {
    RF_COL_F_HZ = 0, RF_COL_ROAD_AMP, RF_COL_OUTPUT, RF_COL_AMP, RF_COL_PHASE,
    RF_COL_MEAN, RF_COL_H2, RF_COL_H3, RF_COL_COUNT
} rf_column;

typedef struct {
    double f_hz, road_amp_m;
    size_t output;        /* index into the system's outputs (rf_system_output) */
    double amp;           /* fundamental amplitude, SI units of the output */
    double phase_deg;     /* NaN when unknown */
    double mean, h2_amp, h3_amp;   /* NaN when the column is absent */
    size_t line;          /* line in the source, for messages */
} rf_meas_row;

typedef struct {
    size_t n;
    rf_meas_row *rows;    /* owned; free with rf_measured_free */
    unsigned has;         /* columns present */
} rf_measured;

/* Largest accepted table: a stated limit, not an allocation failure. */
#define RF_MEASURED_MAX_ROWS 1000000u
#define RF_MEASURED_MAX_LINE 4096u

/* Parse text against system s (output names must be outputs of s). On error
 * returns RF_EPARSE (RF_ENOMEM) and writes "SOURCE:LINE: column 'C': problem"
 * to err; *out is then empty. Checks: column count per row, known columns
 * (nearest name suggested), required columns present, f_hz within the
 * rig's range RF_RIG_F_MIN_HZ..RF_RIG_F_MAX_HZ (rig.h), road_amp_m
 * > 0, amp > 0 and finite, harmonics >= 0, duplicated test points. */
rf_status rf_measured_parse(const char *text, size_t len, const char *source,
                            const rf_system *s, rf_measured *out, char *err,
                            size_t errlen);

/* Read a file (at most RF_MEASURED_MAX_BYTES) and parse it. */
#define RF_MEASURED_MAX_BYTES (64u * 1024u * 1024u)
rf_status rf_measured_load(const char *path, const rf_system *s, rf_measured *out,
                           char *err, size_t errlen);

void rf_measured_free(rf_measured *m);

/* Column name ("f_hz", ...). */
const char *rf_measured_column_name(rf_column c);

#ifdef __cplusplus
}
#endif

#endif
