/* ridefrf — two settings compared (see compare.h). */
#include <math.h>
#include "ridefrf/compare.h"
#include "ridefrf/road.h"

double rf_compare_mag(const rf_compare_side *x, double f_hz)
{
    double complex h;
    if (!x || !x->frf || !x->in || !x->out) return NAN;
    if (rf_frf_eval(x->frf, x->in, x->out, 1, f_hz, &h) == RF_ESINGULAR) return NAN;
    return cabs(h);
}

double rf_compare_log_ratio(const rf_compare_side *a, const rf_compare_side *b,
                            double f_hz)
{
    double ha = rf_compare_mag(a, f_hz), hb = rf_compare_mag(b, f_hz);
    if (!(ha > 0 && hb > 0) || isinf(ha) || isinf(hb)) return NAN;
    return log(ha) - log(hb);
}

/* -1: A better, +1: B better, 0: tie, 2: undefined */
static int sign_of(double d)
{
    if (isnan(d)) return 2;
    if (fabs(d) <= RF_COMPARE_TIE) return 0;
    return d < 0 ? -1 : 1;
}

/* Refine a sign change of d between lo (sign slo) and hi. */
static double bisect(const rf_compare_side *a, const rf_compare_side *b, double lo,
                     double hi, int slo)
{
    int it;
    for (it = 0; it < RF_COMPARE_MAX_BISECT && hi - lo > RF_COMPARE_XTOL * hi; it++) {
        double mid = 0.5 * (lo + hi);
        int s = sign_of(rf_compare_log_ratio(a, b, mid));
        if (s == 0) return mid;
        if (s == 2) break;
        if (s == slo) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

rf_status rf_compare_crossings(const rf_compare_side *a, const rf_compare_side *b,
                               const rf_grid *g, rf_compare_cross *cross, size_t max,
                               size_t *ncross, int *first)
{
    size_t i, n = 0;
    int last = 0;        /* last non-tied sign */
    double flast = 0;    /* where it was seen */
    if (!a || !b || !g || !ncross || (max && !cross) || g->n < 2) return RF_EINVAL;
    if (first) *first = -1;
    for (i = 0; i < g->n; i++) {
        double f = rf_grid_at(g, i);
        int s = sign_of(rf_compare_log_ratio(a, b, f));
        if (s == 0 || s == 2) continue;
        if (last == 0 && first) *first = s < 0 ? 0 : 1;
        if (last != 0 && s != last) {
            if (n < max) {
                cross[n].f_hz = bisect(a, b, flast, f, last);
                cross[n].below = last < 0 ? 0 : 1;
            }
            n++;
        }
        last = s;
        flast = f;
    }
    *ncross = n;
    return RF_OK;
}

typedef struct {
    const rf_compare_side *x;
} band_ctx;

static double band_integrand(double f_hz, void *ctx)
{
    double h = rf_compare_mag(((band_ctx *)ctx)->x, f_hz);
    return h * h / f_hz;   /* |H|² d(ln f) = |H|²/f df */
}

double rf_compare_band_ms(const rf_compare_side *x, double f_lo_hz, double f_hi_hz,
                          size_t n)
{
    band_ctx c;
    if (!x || !(f_lo_hz > 0 && f_hi_hz > f_lo_hz) || !isfinite(f_hi_hz)) return NAN;
    c.x = x;
    return rf_road_integrate_log(band_integrand, &c, f_lo_hz, f_hi_hz, n) /
           log(f_hi_hz / f_lo_hz);
}

int rf_compare_regions(const rf_grid *g, double fb_hz, double fw_hz,
                       double edge[RF_COMPARE_NREGION + 1])
{
    edge[0] = g->fmin_hz > 0 ? g->fmin_hz : rf_grid_at(g, 1);
    edge[1] = fb_hz;
    edge[2] = fw_hz / RF_COMPARE_HOP_HALF_WIDTH;
    edge[3] = fw_hz * RF_COMPARE_HOP_HALF_WIDTH;
    edge[4] = g->fmax_hz;
    return isfinite(fb_hz) && isfinite(fw_hz) && edge[1] < edge[2];
}

const char *rf_compare_region_name(size_t i)
{
    static const char *const name[RF_COMPARE_NREGION] = {"below_body", "between", "wheel_hop",
                                                         "above"};
    return i < RF_COMPARE_NREGION ? name[i] : NULL;
}

double rf_compare_band_db(const rf_compare_side *a, const rf_compare_side *b, double f_lo_hz,
                          double f_hi_hz)
{
    double ma = f_hi_hz > f_lo_hz ? rf_compare_band_ms(a, f_lo_hz, f_hi_hz, RF_COMPARE_BAND_N)
                                  : NAN;
    double mb = f_hi_hz > f_lo_hz ? rf_compare_band_ms(b, f_lo_hz, f_hi_hz, RF_COMPARE_BAND_N)
                                  : NAN;
    return 10.0 * log10(ma / mb);
}
