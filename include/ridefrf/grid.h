/* ridefrf — frequency grids "lin:FMIN:FMAX:N" and "log:FMIN:FMAX:N". */
#ifndef RIDEFRF_GRID_H
#define RIDEFRF_GRID_H

#include <stddef.h>
#include "ridefrf/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_GRID_MAX_N 100000000u  /* stated limit: 1e8 points */

typedef struct {
    int log;            /* 1: geometric spacing */
    double fmin_hz, fmax_hz;
    size_t n;           /* >= 2, both ends included */
} rf_grid;

/* Parse a grid spec; RF_EPARSE with a message on error (N < 2, N above
 * RF_GRID_MAX_N, FMIN >= FMAX, FMIN <= 0 on a log grid, non-finite). */
rf_status rf_grid_parse(const char *spec, rf_grid *g, char *err, size_t errlen);

/* The i-th frequency, Hz; exact at both ends. */
double rf_grid_at(const rf_grid *g, size_t i);

#ifdef __cplusplus
}
#endif

#endif
