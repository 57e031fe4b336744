/* ridefrf — frequency grids. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/grid.h"
#include "internal.h"

static int parse_field(const char *p, char **end, double *out)
{
    *out = strtod(p, end);
    return *end != p && isfinite(*out);
}

rf_status rf_grid_parse(const char *spec, rf_grid *g, char *err, size_t errlen)
{
    const char *p;
    char *end;
    double n;
    if (!spec || !g) return RF_EINVAL;
    if (strncmp(spec, "log:", 4) == 0) g->log = 1;
    else if (strncmp(spec, "lin:", 4) == 0) g->log = 0;
    else {
        rf_errorf(err, errlen, "--grid '%s': must start with 'log:' or 'lin:' "
                  "(form log:FMIN:FMAX:N)", spec);
        return RF_EPARSE;
    }
    p = spec + 4;
    if (!parse_field(p, &end, &g->fmin_hz) || *end != ':' ||
        !parse_field(end + 1, &end, &g->fmax_hz) || *end != ':' ||
        !parse_field(end + 1, &end, &n) || *end != '\0') {
        rf_errorf(err, errlen, "--grid '%s': expected %s:FMIN:FMAX:N with finite "
                  "numbers", spec, g->log ? "log" : "lin");
        return RF_EPARSE;
    }
    if (n != floor(n) || n < 2 || n > (double)RF_GRID_MAX_N) {
        rf_errorf(err, errlen, "--grid '%s': N must be a whole number from 2 to %u",
                  spec, RF_GRID_MAX_N);
        return RF_EPARSE;
    }
    if (!(g->fmin_hz < g->fmax_hz)) {
        rf_errorf(err, errlen, "--grid '%s': FMIN must be below FMAX", spec);
        return RF_EPARSE;
    }
    if (g->fmin_hz < 0 || (g->log && g->fmin_hz <= 0)) {
        rf_errorf(err, errlen, "--grid '%s': FMIN must be %s", spec,
                  g->log ? "> 0 on a log grid" : ">= 0");
        return RF_EPARSE;
    }
    g->n = (size_t)n;
    return RF_OK;
}

double rf_grid_at(const rf_grid *g, size_t i)
{
    double t;
    if (i == 0) return g->fmin_hz;
    if (i + 1 >= g->n) return g->fmax_hz;
    t = (double)i / (double)(g->n - 1);
    if (g->log) return g->fmin_hz * pow(g->fmax_hz / g->fmin_hz, t);
    return g->fmin_hz + (g->fmax_hz - g->fmin_hz) * t;
}
