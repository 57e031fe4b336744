/* ridefrf CLI — the report pieces the diagnosis routes share (quarter car,
 * four-poster, records): JSON keys, text lines, --table rows and the
 * --candidates list (diagnose_report.c). */
#ifndef RIDEFRF_CLI_DIAGNOSE_REPORT_H
#define RIDEFRF_CLI_DIAGNOSE_REPORT_H

#include <stdio.h>
#include "cli.h"
#include "ridefrf/diagnose.h"
#include "ridefrf/effects.h"
#include "ridefrf/json.h"
#include "ridefrf/measured.h"

/* The gap keys: gap_before_db, gap_after_db, heldout_gap_before_db,
 * heldout_gap_after_db and the "gap" object (output, input when not NULL,
 * f_lo_hz, f_hi_hz, band). */
void cli_json_gaps(rf_json *j, double before_db, double after_db, double heldout_before_db,
                   double heldout_after_db, const char *output, const char *input,
                   double f_lo_hz, double f_hi_hz, rf_band band);
/* An object of effect e's parameters, keyed by their names, values p. */
void cli_json_effect_params(rf_json *j, rf_effect e, const double *p);
/* "unsure", and "why" when unsure. */
void cli_json_unsure(rf_json *j, int unsure, const char *why);
/* band_gap_before_db and band_gap_after_db, objects keyed by band. */
void cli_json_band_gaps(rf_json *j, const double *before_db, const double *after_db);
/* amplitude_dependence_db, amplitude_dependence_z and the "scatter" object;
 * floor_mean (harmonic_floor_rel, mean_rel) is omitted when NULL. */
void cli_json_scatter(rf_json *j, double amp_dep_db, double amp_dep_z, double amp_rel,
                      double phase_deg, const double *floor_mean, int assumed);
/* rows, heldout_rows, heldout_road_amp_m. */
void cli_json_rows(rf_json *j, size_t n_rows, size_t n_heldout, double heldout_amp_m);
/* A ranking entry's scores: heldout_gap_after_db, gap_after_db, score, at_bound. */
void cli_json_rank_scores(rf_json *j, double heldout_gap_after_db, double gap_after_db,
                          double score, int at_bound);

/* Text report lines (stdout). route: "" or " (four-poster)" and the like. */
void cli_diag_print_head(const char *route, const char *model, const char *meas_path);
/* "rows: ..., held out of every fit: ..." */
void cli_diag_print_rows(size_t n_rows, size_t n_heldout, double heldout_amp_m);
/* "scatter (...): amplitude ... %, phase ... deg", without the newline. */
void cli_diag_print_scatter(int assumed, double amp_rel, double phase_deg);
void cli_diag_print_gap(const char *when, double all_db, double heldout_db);
void cli_diag_print_amp_dependence(double db, double z);
/* The compound line's opening, up to "  effects:". */
void cli_diag_print_compound(void);
/* " BAND BEFORE -> AFTER" for every band with rows (before finite). */
void cli_diag_print_band_pairs(const double *before_db, const double *after_db);
/* "per band (dB RMS, before -> after): ..." */
void cli_diag_print_bands(const double *before_db, const double *after_db);
void cli_diag_print_rank_head(void);
/* A ranking row without its parameters and newline. */
void cli_diag_print_rank(size_t rank, const char *effect, double score,
                         double heldout_gap_after_db, double gap_after_db);

/* Progress on stderr ("\rridefrf diagnose: DONE/TOTAL EFFECT"), the line
 * cleared at the end: the diagnoses' progress callback on a terminal. */
void cli_diag_progress(void *ctx, size_t done, size_t total, const char *effect);

/* --table: the file's first lines (series: "output, road amplitude" or the
 * like), a series' column line after its "# index" line, and one row. */
void cli_diag_table_head(FILE *f, const char *effect, const char *series);
void cli_diag_table_columns(FILE *f);
void cli_diag_table_row(FILE *f, const rf_meas_row *q, double bare_amp, double bare_phase_deg,
                        double fitted_amp, double fitted_phase_deg);

/* Rows enough for a fit; else frees meas, prints the error and returns 2. */
int cli_diag_enough_rows(const char *meas_path, rf_measured *meas);

/* Split the comma-separated --candidates list into names shorter than
 * name_max, copied in turn into name (name_max bytes), calling
 * add(ctx, name, len) for each in order (add returns 0 or an exit status,
 * its message printed). Empty or overlong names, a trailing comma and an
 * empty list are refused; returns the exit status. */
int cli_diag_candidates(const char *list, char *name, size_t name_max,
                        int (*add)(void *ctx, const char *name, size_t len), void *ctx);

#endif
