/* ridefrf CLI — pieces of `rig` shared by the quarter-car rig (rig.c) and
 * the four-poster rig of half and full cars (rig_car.c). */
#ifndef RIDEFRF_CLI_RIG_H
#define RIDEFRF_CLI_RIG_H

#include <stddef.h>
#include "cli.h"
#include "ridefrf/rig.h"

#define CLI_RIG_MAX_LIST 4096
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
