/* ridefrf CLI — measured data from a MEASURED table or a time series, and
 * the extraction options that extract and diagnose share. */
#ifndef RIDEFRF_CLI_EXTRACT_H
#define RIDEFRF_CLI_EXTRACT_H

#include "cli.h"
#include "ridefrf/measured.h"
#include "ridefrf/sines.h"
#include "ridefrf/system.h"

enum { CLI_EST_NONE = 0, CLI_EST_LPM, CLI_EST_H1, CLI_EST_H2, CLI_EST_LRM };

typedef struct {
    rf_sines_options sines;        /* --mode, --settle, --min-cycles, ... */
    int estimator;                 /* CLI_EST_* (--estimator) */
    double band_lo_hz, band_hi_hz; /* --band (NaN: from the inputs' power) */
    size_t segment;                /* --segment (0: rf_welch_segment) */
    int record;                    /* diagnose --mode record */
} cli_extract_options;

cli_extract_options cli_extract_defaults(void);

/* Consume one extraction option at a (--mode, --settle, --min-cycles,
 * --max-road-noise, --max-amp-uncert, --window; with with_estimator also
 * --estimator, --band, --segment, and no --mode record): 1 consumed, 0 not
 * one of them, -1 bad value (message printed as "ridefrf VERB: ..."). */
int cli_extract_arg(cli_args *a, cli_extract_options *o, int with_estimator);

/* Load path as a time series when its column header starts with `t zr`
 * (the rows extracted with options o, the mode detected when o says auto
 * and written with its reason to mode_note; warnings to stderr as
 * "ridefrf VERB: warning: ..."), else as a MEASURED table (mode_note
 * empty): a drop-in for rf_measured_load (same codes, message in err). */
rf_status cli_measured_load(const char *verb, const char *path, const rf_system *s,
                            const rf_sines_options *o, rf_measured *out, char *mode_note,
                            size_t notelen, char *err, size_t errlen);

#endif
