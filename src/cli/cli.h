/* ridefrf command-line tool — shared helpers for the verbs. */
#ifndef RIDEFRF_CLI_H
#define RIDEFRF_CLI_H

#include <complex.h>
#include <stdio.h>
#include "ridefrf/fmt.h"
#include "ridefrf/modal.h"
#include "ridefrf/model.h"
#include "ridefrf/system.h"
#include "ridefrf/version.h"

#define CLI_MAX_SETS 64
#define CLI_EXIT_USAGE 2

/* What every verb accepts besides its own options. */
typedef struct {
    const char *model_path;
    const char *sets[CLI_MAX_SETS];
    int nsets;
    int csv;        /* --format csv */
} cli_common;

/* Argument scanner: long options as "--name VALUE" or "--name=VALUE". */
typedef struct {
    int argc, i;
    char **argv;
    const char *verb;
} cli_args;

/* If argv[i] is option name (taking a value when has_value), consume it and
 * set *value; returns 1 on match, 0 if not this option, -1 on a missing
 * value (message printed). */
int cli_opt(cli_args *a, const char *name, int has_value, const char **value);

/* Options that take a value, in a table ending with {NULL, NULL}: if
 * argv[i] is one of them, consume it and set its value; returns as cli_opt. */
typedef struct {
    const char *name;
    const char **value;
} cli_opt_value;
int cli_opt_values(cli_args *a, const cli_opt_value *table);

/* Handle -s, --format and the MODEL positional; returns 1 if consumed,
 * 0 if unknown, -1 on error (message printed). */
int cli_common_arg(cli_args *a, cli_common *c);

/* Report an unknown argument (with the nearest option name) and return 2. */
int cli_unknown(const cli_args *a, const char *const *known);

/* Print "ridefrf VERB: message" to stderr and return CLI_EXIT_USAGE. */
int cli_fail(const char *verb, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Load MODEL, apply -s overrides, validate, assemble. Prints the error and
 * returns CLI_EXIT_USAGE on failure, 0 on success. */
int cli_load(const char *verb, const cli_common *c, rf_model *m, rf_system *s);

/* Parse a whole decimal/float number (for --speed and the like). */
int cli_number(const char *text, double *out);

/* Vehicle speeds accepted by --speed (a stated limit): below 1 mm/s the
 * rear-axle delay (a+b)/V makes the road phase ω(a+b)/V meaningless in
 * double, and the ISO 8608 PSD Gd(f/V)/V underflows (comfort prints 0);
 * above 1000 m/s is no road vehicle. */
#define CLI_SPEED_MIN_MPS 1e-3
#define CLI_SPEED_MAX_MPS 1e3
int cli_speed_ok(double v);

/* --at X[,Y] of comfort and sweep: a body point of a half or full car, X m
 * ahead of and Y m left of the CG, into *x, *y (0 without Y). Prints the
 * error and returns CLI_EXIT_USAGE, else 0. A point farther than
 * CLI_AT_MAX_M from the CG is no point of a road vehicle. */
#define CLI_AT_MAX_M 100.0
int cli_at(const char *verb, const char *text, const rf_model *m, double *x, double *y);

/* A table number (%.12g, 0 for -0): cli_put_num writes it to f, preceded
 * by the column separator unless first; cli_fmt_num writes the same into p
 * (room for RF_FMT_G_MAX + 1 bytes, some past the end used as scratch) and
 * returns the end, so that a row goes out in one fwrite. */
void cli_put_num(FILE *f, double x, int csv, int first);
char *cli_fmt_num(char *p, double x, int csv, int first);
/* Each DOF's share of a mode's kinetic energy, m_jj |x_j|² over the sum
 * (amplitudes in m and rad do not compare; energies do), into share[]
 * (s->n entries); returns the dominant DOF, the one with the largest. */
size_t cli_mode_energy(const rf_system *s, const rf_mode *md, double *share);
/* Magnitude and phase (degrees, in (−180, 180]) as two table columns. */
void cli_put_magphase(FILE *f, double complex h, int csv);
char *cli_fmt_magphase(char *p, double complex h, int csv);
/* The same magnitude and phase as numbers (inf and nan for an infinite h;
 * never -0: the magnitude is >= +0 and a zero phase is +0). */
void cli_magphase(double complex h, double *mag, double *phase_deg);

/* Unit of an output per unit of input, for header comments. */
const char *cli_output_unit(const rf_system *s, const rf_output *o,
                            const rf_input *in);

/* Shared by frf-like verbs (frf, sweep): resolve --input (prints the error,
 * returns 2), parse --outputs, and write the table's header and rows. */
#define CLI_MAX_OUT RF_MAX_OUTPUT
int cli_input(const char *verb, const rf_model *m, const rf_system *s, const char *name,
              double speed_mps, rf_input *in);
int cli_parse_outputs(const char *verb, const rf_system *s, const char *list,
                      rf_output *outs, size_t *nout, size_t max);
void cli_frf_describe(FILE *out, const cli_common *c, const rf_model *m, const rf_system *s,
                      const rf_input *in, const char *grid_spec, const rf_output *outs,
                      size_t nout);
void cli_frf_columns(FILE *out, const rf_output *outs, size_t nout, int csv);
void cli_frf_row(FILE *out, double f_hz, const double complex *h, size_t nout, int csv);
/* The same row at p (room for CLI_FRF_ROW_BYTES(nout) bytes); returns its end. */
#define CLI_FRF_ROW_BYTES(nout) ((1 + 2 * (nout)) * (RF_FMT_G_MAX + 1) + 1)
#define CLI_FRF_ROW_MAX CLI_FRF_ROW_BYTES(CLI_MAX_OUT)
char *cli_frf_fmt_row(char *p, double f_hz, const double complex *h, size_t nout, int csv);

/* Threads for a verb's parallel work: -j N when given (jobs_text), else
 * $RIDEFRF_THREADS, else the number of cores; 1..RF_PARALLEL_MAX_THREADS.
 * Prints the error and returns CLI_EXIT_USAGE for anything else. */
int cli_threads(const char *verb, const char *jobs_text, unsigned *nthreads);

/* An anonymous temporary file in $TMPDIR (default /tmp), open for reading
 * and writing, gone when closed; NULL on failure. */
FILE *cli_tmpfile(void);

/* Progress of a loop over points on stderr when it is a terminal: at most
 * one "\rridefrf VERB: DONE/TOTAL UNIT" a second (so runs under a second
 * show nothing), the line cleared by cli_progress_end. */
typedef struct {
    const char *verb, *unit;
    size_t total;
    int on, shown;
    long last;
} cli_progress;
void cli_progress_start(cli_progress *p, const char *verb, const char *unit, size_t total);
void cli_progress_step(cli_progress *p, size_t done);
void cli_progress_end(cli_progress *p);

int cli_frf(int argc, char **argv);
int cli_diagnose(int argc, char **argv);
int cli_modes(int argc, char **argv);
int cli_transmissibility(int argc, char **argv);
int cli_comfort(int argc, char **argv);
int cli_sweep(int argc, char **argv);
int cli_compare(int argc, char **argv);
int cli_rig(int argc, char **argv);
int cli_extract(int argc, char **argv);

#endif
