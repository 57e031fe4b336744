/* ridefrf CLI — pieces of `rig` shared by the quarter-car rig (rig.c) and
 * the four-poster rig of half and full cars (rig_car.c), in rig_args.c. */
#ifndef RIDEFRF_CLI_RIG_H
#define RIDEFRF_CLI_RIG_H

#include <stddef.h>
#include "cli.h"
#include "ridefrf/rig.h"
#include "ridefrf/timeseries.h"

#define CLI_RIG_MAX_LIST 4096
#define CLI_RIG_MAX_EFFECTS 16
#define CLI_RIG_GRID "log:0.5:20:30"   /* the default test frequencies */

/* The options of `rig` as given (NULL: not given). */
typedef struct {
    const char *effects[CLI_RIG_MAX_EFFECTS];
    size_t neffects;
    const char *grid, *freqs, *amps, *outputs, *inputs, *noise, *seed;
    const char *series;   /* half and full cars: driven by the record's pads */
    /* quarter car only */
    const char *damper_table, *timeseries, *ts_cycles, *ts_rate, *ts_noise, *release;
} cli_rig_args;

/* A comma-separated list of numbers (> 0 with positive), at most max;
 * prints the error and returns CLI_EXIT_USAGE. */
int cli_rig_list(const char *verb, const char *opt, const char *text, double *v, size_t *n,
                 size_t max, int positive);
/* The test frequencies (--freqs, or --grid, default CLI_RIG_GRID) within the
 * rig's range, and the road amplitudes (--amps, default default_amps), at
 * most CLI_RIG_MAX_LIST each; returns the exit status. */
int cli_rig_points(const cli_rig_args *a, const char *default_amps, double *f_hz, size_t *nf,
                   double *amps, size_t *namps);
/* --noise REL[,PHASE_DEG] of the stepped-sine rigs, both >= 0. */
int cli_rig_noise(const char *text, double *rel, double *phase_deg);
/* --seed N (NULL: leaves *seed). */
int cli_rig_seed(const char *text, unsigned long long *seed);

/* Header lines: "# model: ..." with the overrides; "# amps: ...;
 * frequencies: ..." and "# noise: ...". */
void cli_rig_describe_model(const cli_common *c, const rf_model *m);
void cli_rig_describe_points(const cli_rig_args *a, const double *amps, size_t namps,
                             double noise_rel, double noise_phase_deg, unsigned long long seed);
/* A MEASURED row: f_hz [input] road_amp_m output amp phase_deg mean h2_amp
 * h3_amp (input omitted when NULL). */
void cli_rig_put_row(int csv, double f_hz, const char *input, double amp, const char *output,
                     const rf_rig_harmonics *h);

/* rig --series, for both rigs: --noise REL[,IN_REL] (the outputs' and the
 * inputs' noise, each from 0 to 10 times the signal's RMS; rel[1] left when
 * not given); the record's inputs read from path into ts, dt its mean sample
 * interval; the message when the rig cannot drive it. Each returns the exit
 * status. */
int cli_rig_series_noise(const char *text, double rel[2]);
int cli_rig_series_load(const char *path, const rf_system *s, rf_timeseries *ts, double *dt);
int cli_rig_series_fail(const char *path, size_t ns, double dt, rf_status st);
/* The rig options of --series: the defaults, and progress over the samples
 * on a terminal through p (cli_progress_end after the drive). */
rf_rig_options cli_rig_series_options(cli_progress *p, size_t ns);
/* The header's "# noise: ..." (inputs: what IN_REL applies to) and "#
 * integrator: ..." lines of rig --series (src: the integrator's file). */
void cli_rig_describe_series(const char *noise_text, const double rel[2], const char *inputs,
                             unsigned long long seed, const rf_rig_info *info, const char *src);

/* The rows of rig --series: t, the record's inputs (its road columns, then
 * the actuator force) and the outputs y + outs[q]·ns (ns = ts->n), each plus
 * rel[1] (inputs) or rel[0] (outputs) times its RMS times N(0,1), drawn from
 * seed in that order. */
void cli_rig_series_rows(int csv, const rf_timeseries *ts, const double *y, const int *outs,
                         size_t nout, const double rel[2], unsigned long long seed);

/* `rig` for a half or full car m; returns the exit status. */
int cli_rig_car(const cli_common *c, const rf_model *m, const cli_rig_args *a);

#endif
