/* ridefrf — ISO 2631-1 Annex A frequency weightings (include/ridefrf/weighting.h). */
#include <math.h>
#include <string.h>
#include "ridefrf/weighting.h"
#include "internal.h"


/* ISO 2631-1:1997 Table A.2; INFINITY marks an absent filter. */
static const rf_weighting_params params[RF_WEIGHT_COUNT] = {
    /*               f1    f2     f3    f4    Q4    f5    Q5    f6    Q6    K */
    [RF_WEIGHT_WK] = {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0},
    [RF_WEIGHT_WD] = {0.4, 100.0, 2.0, 2.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [RF_WEIGHT_WC] = {0.4, 100.0, 8.0, 8.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [RF_WEIGHT_WE] = {0.4, 100.0, 1.0, 1.0, 0.63, INFINITY, 1.0, INFINITY, 1.0, 1.0},
    [RF_WEIGHT_WJ] = {0.4, 100.0, INFINITY, INFINITY, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0},
    [RF_WEIGHT_WF] = {0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.1, 0.80, 1.0},
};

static const char *const names[RF_WEIGHT_COUNT] = {
    [RF_WEIGHT_WK] = "Wk", [RF_WEIGHT_WD] = "Wd", [RF_WEIGHT_WC] = "Wc",
    [RF_WEIGHT_WE] = "We", [RF_WEIGHT_WJ] = "Wj", [RF_WEIGHT_WF] = "Wf",
};

static int valid(rf_weight w)
{
    return (int)w >= 0 && w < RF_WEIGHT_COUNT;
}

rf_status rf_weighting_params_get(rf_weight w, rf_weighting_params *p)
{
    if (!valid(w) || !p) return RF_EINVAL;
    *p = params[w];
    return RF_OK;
}

rf_status rf_weighting_from_name(const char *name, rf_weight *w)
{
    int i;
    if (!name || !w) return RF_EINVAL;
    for (i = 0; i < (int)RF_WEIGHT_COUNT; i++)
        if (strcmp(name, names[i]) == 0) {
            *w = (rf_weight)i;
            return RF_OK;
        }
    return RF_EINVAL;
}

const char *rf_weighting_name(rf_weight w)
{
    return valid(w) ? names[w] : "?";
}

/* Each factor is written in terms of the normalised frequency x = f/fi so
 * that an infinite fi gives the exact limit (x = 0) without inf/inf. */
double complex rf_weighting_response(rf_weight w, double f_hz)
{
    const rf_weighting_params *p;
    double complex hh, hl, ht, hs;
    double complex s1, s2, s3, s4, s5, s6;   /* s/ωi = j f/fi */

    if (!valid(w) || isnan(f_hz) || f_hz < 0.0) return CMPLX(NAN, NAN);
    if (isinf(f_hz) || f_hz == 0.0) return 0.0;
    p = &params[w];

    s1 = CMPLX(0.0, f_hz / p->f1_hz);
    s2 = CMPLX(0.0, f_hz / p->f2_hz);
    s3 = CMPLX(0.0, f_hz / p->f3_hz);
    s4 = CMPLX(0.0, f_hz / p->f4_hz);
    s5 = CMPLX(0.0, f_hz / p->f5_hz);
    s6 = CMPLX(0.0, f_hz / p->f6_hz);

    /* Hh = s²/(s² + √2 ω1 s + ω1²) = s1²/(s1² + √2 s1 + 1) */
    hh = s1 * s1 / (s1 * s1 + sqrt(2.0) * s1 + 1.0);
    hl = 1.0 / (s2 * s2 + sqrt(2.0) * s2 + 1.0);
    ht = (1.0 + s3) / (1.0 + s4 / p->q4 + s4 * s4);
    if (isinf(p->f5_hz) && isinf(p->f6_hz)) {
        hs = 1.0;
    } else {
        double r = p->f5_hz / p->f6_hz;
        hs = (1.0 + s5 / p->q5 + s5 * s5) / (1.0 + s6 / p->q6 + s6 * s6) * (r * r);
    }
    return p->k * hh * hl * ht * hs;
}

double rf_weighting_gain(rf_weight w, double f_hz)
{
    return cabs(rf_weighting_response(w, f_hz));
}
