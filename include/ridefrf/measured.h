/* ridefrf — measured rig data (the MEASURED format, doc/interface.md §11).
 *
 * A whitespace table, '#' comments, one row per stepped-sine test point. The
 * last comment line before the first data row names the columns when its
 * first word is a column name; otherwise (or with no comment at all) the
 * columns are `f_hz road_amp_m output amp phase_deg`, and for half and full
 * cars (four-poster rigs) `f_hz input road_amp_m output amp phase_deg`. */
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
    RF_COL_MEAN, RF_COL_H2, RF_COL_H3, RF_COL_INPUT, RF_COL_COUNT
} rf_column;

/* The pads a row drives (the `input` column, half and full cars only): a
 * pattern of every wheel pad, each with amplitude road_amp_m and the sign
 * rf_pad_signs gives, or one wheel pad alone (RF_PAD_WHEEL + the wheel's
 * index in the system). A quarter car's rows are RF_PAD_HEAVE: its one pad. */
typedef enum {
    RF_PAD_HEAVE = 0, RF_PAD_PITCH, RF_PAD_ROLL, RF_PAD_WARP, RF_PAD_WHEEL
} rf_pad;
#define RF_PAD_COUNT (RF_PAD_WHEEL + RF_MAX_WHEEL)

/* Sign of each wheel's pad under input (s->nw entries): heave +1, pitch the
 * sign of the wheel's x (front +), roll the sign of its y (left +), warp
 * their product (fl fr rl rr: + - - +), a wheel alone 1 there and 0
 * elsewhere. RF_EINVAL when s has no such input (roll or warp on a half car,
 * a wheel it lacks, pitch on a quarter car). */
rf_status rf_pad_signs(const rf_system *s, int input, double sign[RF_MAX_WHEEL]);
/* The input's name ("heave", ..., "fl") for system s; NULL when s lacks it. */
const char *rf_pad_name(const rf_system *s, int input);

typedef struct {
    double f_hz, road_amp_m;
    int input;            /* rf_pad: the pads driven (RF_PAD_HEAVE without an input column) */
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
 * > 0, amp > 0 and finite, harmonics >= 0, duplicated test points; the
 * `input` column required for half and full cars (a pattern or wheel the
 * model has: "column 'input': 'roll' is not an input of a half car ...")
 * and refused for the quarter car. Phases of a pattern are relative to the
 * first wheel's pad (fl, half car f), of a wheel alone to its own pad. */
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
