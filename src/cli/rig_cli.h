/* ridefrf CLI — pieces of `rig` shared by the quarter-car rig (rig.c) and
 * the four-poster rig of half and full cars (rig_car.c). */
#ifndef RIDEFRF_CLI_RIG_H
#define RIDEFRF_CLI_RIG_H

#include <stddef.h>
#include <stdint.h>
#include "cli.h"
#include "ridefrf/rig.h"

#define CLI_RIG_MAX_LIST 4096
/* Harmonic and mean noise floor with --noise: complex Gaussian of RMS
 * 0.1 % of the fundamental on h2 and h3, N(0, 0.1 %) on the mean, as in the
 * practice cases (tests/data/cases/README.md). */
#define RIG_NOISE_FLOOR 1e-3

/* Deterministic noise: splitmix64 and Box–Muller. */
typedef struct {
    uint64_t s;
    int have;
    double spare;
} cli_rng;

double cli_rng_normal(cli_rng *r);
/* --noise on one row: amp·(1 + rel·N), phase + phase_deg·N, the mean and
 * h2/h3 with the RIG_NOISE_FLOOR floor. */
void cli_rig_noise(cli_rng *gen, rf_rig_harmonics *h, double rel, double phase_deg);
/* A comma-separated list of numbers (> 0 with positive), at most max;
 * prints the error and returns CLI_EXIT_USAGE. */
int cli_rig_list(const char *verb, const char *opt, const char *text, double *v, size_t *n,
                 size_t max, int positive);

/* The options of `rig` as given (NULL: not given), for the four-poster rig. */
typedef struct {
    const char *const *effects;
    size_t neffects;
    const char *grid, *freqs, *amps, *outputs, *inputs, *noise, *seed;
} cli_rig_args;

/* `rig` for a half or full car m; returns the exit status. */
int cli_rig_car(const cli_common *c, const rf_model *m, const cli_rig_args *a);

#endif
