/* ridefrf — stepped-sine and swept-sine fundamentals of a rig time series
 * (see sines.h for the method and its limits; the reader is timeseries.c). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/estimate.h"
#include "ridefrf/sines.h"
#include "internal.h"

#define SN_MAX_COLS (2 + RF_TS_MAX_OUT)
/* Values sampled for the robust (median) noise estimates: enough for a
 * stable median, cheap for 10^7. */
#define SN_NOISE_SAMPLE 100001u
/* MAD of a Gaussian: σ = 1.4826 · median |x − median|. */
#define SN_MAD_TO_SIGMA 1.4826
#define SN_NBASIS (2 * RF_SINES_HARMONICS + 1)
/* Gauss–Newton refinement of the road frequency: iterations and the
 * relative step at which it stops. */
#define SN_GN_ITER 8
#define SN_GN_TOL 1e-13
/* Slack on "a whole number of cycles" when counting the cycles of a window
 * (crossing times carry rounding). */
#define SN_CYCLE_SLACK 1e-6
/* Samples left out at the end of a stepped window (see stepped()); least
 * squares needs no exact whole number of cycles. */
#define SN_EDGE_SAMPLES 2
/* The first sample counts as a rising zero when it is within the
 * hysteresis or within this fraction of the first step of the road. */
#define SN_START_ZERO 0.5
/* Sweep detection (classify): the smallest jitter of ln f taken (below: a
 * plateau, numerically exact), the fewest cycles either side of a trend
 * run (shorter records: a sweep when nearly every cycle-to-cycle change is
 * significant and of one sign), and the share of drifting runs that must
 * go one way. */
#define SN_SWEEP_MIN_STEP 1e-6
#define SN_TREND_MIN_HALF 3
/* A run holds a step only when its residual from the quadratic is also
 * this share of its range of ln f (a quadratic leaves 0.2-0.3 of a step,
 * a few per cent of a smooth curve such as ln f of a fast linear chirp). */
#define SN_STEP_SHARE 0.1
/* Neither drifting nor stepped: fewer than this share of the cycles keep
 * the previous cycle's frequency (within the step tolerance). */
#define SN_HELD_FRACTION 0.5
/* Short runs (2 SN_TREND_MIN_HALF + 1 cycles) drifting in at least this
 * share: a sweep repeated (plateaus of a stepped record hold still or step). */
#define SN_REPEAT_DRIFT 0.4
#define SN_SWEEP_FRACTION 0.8
#define SN_ONE_WAY 0.9
/* Cap of the crossing hysteresis: a fraction of the median |zr − mean|
 * (0.7 A for a sine), so that coarse sampling (a large second-difference
 * "noise") still leaves crossings to find. */
#define SN_HYST_MAX_FRAC 0.3
/* Crossings of a noisy road are found on a centred moving average of L
 * samples, L chosen so that the averaged noise is this fraction of the
 * median |zr − mean| (L = 1 for a clean road; 10 % sample noise on a sine
 * gives L = 8), at most SN_SMOOTH_MAX samples and a 64th of the record. */
#define SN_SMOOTH_TARGET 0.03
#define SN_SMOOTH_MAX 4096
/* ... and at most a sixth of the road's shortest cycles (their 10th
 * percentile, from a first pass): the average keeps sinc(π/6) = 0.95 of a
 * sine of that period. */
#define SN_SMOOTH_CYCLE_DIV 6

rf_sines_options rf_sines_options_default(void)
{
    rf_sines_options o;
    o.mode = RF_SINES_AUTO;
    o.settle_frac = 0.5;
    o.settle_cycles = 2;
    o.min_cycles = 3;
    o.max_road_noise = 0.3;
    o.max_amp_uncert = 0.05;
    o.sweep_window_cycles = 4;
    o.level_tol = 0.02;
    o.freq_tol = 1e-3;
    return o;
}

/* ---- small dense least squares ------------------------------------------ */

/* Solve the symmetric positive definite n-by-n system G x = b in place
 * (Cholesky, G row-major); 0 if G is not positive definite. */
static int chol_solve(double *g, double *b, size_t n)
{
    size_t i, j, k;
    for (j = 0; j < n; j++) {
        double d = g[j * n + j];
        for (k = 0; k < j; k++) d -= g[j * n + k] * g[j * n + k];
        if (!(d > 0)) return 0;
        d = sqrt(d);
        g[j * n + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = g[i * n + j];
            for (k = 0; k < j; k++) s -= g[i * n + k] * g[j * n + k];
            g[i * n + j] = s / d;
        }
    }
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++) s -= g[i * n + k] * b[k];
        b[i] = s / g[i * n + i];
    }
    for (i = n; i-- > 0;) {
        double s = b[i];
        for (k = i + 1; k < n; k++) s -= g[k * n + i] * b[k];
        b[i] = s / g[i * n + i];
    }
    return 1;
}

/* The road's phase model over a window: φ(t) = 2π (f τ + r/2 τ²), τ = t − tc. */
typedef struct {
    double tc, f_hz, rate_hz_s;
} phase_model;

static void basis(const phase_model *pm, double t, double *phi)
{
    double tau = t - pm->tc, ph = RF_TWO_PI * tau * (pm->f_hz + 0.5 * pm->rate_hz_s * tau);
    double s1 = sin(ph), c1 = cos(ph), s = s1, c = c1;
    int m;
    phi[0] = 1;
    for (m = 1; m <= RF_SINES_HARMONICS; m++) {
        double sn, cn;
        phi[2 * m - 1] = s;
        phi[2 * m] = c;
        sn = s * c1 + c * s1;
        cn = c * c1 - s * s1;
        s = sn;
        c = cn;
    }
}

/* Result of fitting one column. */
typedef struct {
    double coef[SN_NBASIS];
    double resid_ms;     /* mean square residual (per degree of freedom) */
} fit_result;

/* Least squares of columns cols[0..nc) over samples [k0, k1) on the basis. */
static int fit_columns(const double *t, const double *const *cols, size_t nc, size_t k0,
                       size_t k1, const phase_model *pm, fit_result *res)
{
    double g[SN_NBASIS * SN_NBASIS] = {0}, phi[SN_NBASIS];
    double b[SN_MAX_COLS][SN_NBASIS], yy[SN_MAX_COLS];
    size_t k, i, j, c, n = k1 - k0;
    if (n <= SN_NBASIS) return 0;
    memset(b, 0, sizeof b);
    memset(yy, 0, sizeof yy);
    for (k = k0; k < k1; k++) {
        basis(pm, t[k], phi);
        for (i = 0; i < SN_NBASIS; i++)
            for (j = 0; j <= i; j++) g[i * SN_NBASIS + j] += phi[i] * phi[j];
        for (c = 0; c < nc; c++) {
            double y = cols[c][k];
            for (i = 0; i < SN_NBASIS; i++) b[c][i] += phi[i] * y;
            yy[c] += y * y;
        }
    }
    for (i = 0; i < SN_NBASIS; i++)
        for (j = i + 1; j < SN_NBASIS; j++) g[i * SN_NBASIS + j] = g[j * SN_NBASIS + i];
    for (c = 0; c < nc; c++) {
        double gc[SN_NBASIS * SN_NBASIS], x[SN_NBASIS], ss = yy[c];
        memcpy(gc, g, sizeof gc);
        memcpy(x, b[c], sizeof x);
        if (!chol_solve(gc, x, SN_NBASIS)) return 0;
        for (i = 0; i < SN_NBASIS; i++) ss -= x[i] * b[c][i];
        memcpy(res[c].coef, x, sizeof x);
        res[c].resid_ms = fmax(ss, 0) / (double)(n - SN_NBASIS);
    }
    return 1;
}

/* Gauss–Newton on zr ≈ c + a sin ωτ + b cos ωτ over [k0, k1): refines pm->f_hz. */
static void refine_frequency(const double *t, const double *zr, size_t k0, size_t k1,
                             phase_model *pm)
{
    int it;
    double a = 0, bb = 0;
    for (it = 0; it < SN_GN_ITER; it++) {
        double g[16] = {0}, r[4] = {0}, w = RF_TWO_PI * pm->f_hz, dw;
        size_t k, i, j;
        int lin = it == 0;   /* first pass: a, b from the linear fit only */
        for (k = k0; k < k1; k++) {
            double tau = t[k] - pm->tc, s = sin(w * tau), c = cos(w * tau);
            double phi[4] = {1, s, c, lin ? 0 : tau * (a * c - bb * s)};
            for (i = 0; i < 4; i++) {
                r[i] += phi[i] * zr[k];
                for (j = 0; j < 4; j++) g[i * 4 + j] += phi[i] * phi[j];
            }
        }
        if (lin) g[15] = 1;   /* δω = 0 */
        if (!chol_solve(g, r, 4)) return;
        a = r[1];
        bb = r[2];
        if (lin) continue;
        dw = r[3];
        if (fabs(dw) > 0.05 * w) return;   /* not converging: keep the crossing estimate */
        pm->f_hz = (w + dw) / RF_TWO_PI;
        if (fabs(dw) < SN_GN_TOL * w) return;
    }
}

/* ---- cycles ------------------------------------------------------------- */

/* Robust noise scale of x[k] from second differences, over [k0, k1). */
static double noise_sigma(const double *x, size_t k0, size_t k1, double *scratch)
{
    size_t n = k1 - k0, m = 0, step, k;
    if (n < 3) return 0;
    step = (n - 2 + SN_NOISE_SAMPLE - 1) / SN_NOISE_SAMPLE;
    if (step == 0) step = 1;
    for (k = k0 + 1; k + 1 < k1 && m < SN_NOISE_SAMPLE; k += step)
        scratch[m++] = fabs(x[k + 1] - 2 * x[k] + x[k - 1]);
    qsort(scratch, m, sizeof *scratch, rf_cmp_double);
    return SN_MAD_TO_SIGMA * scratch[m / 2] / sqrt(6.0);
}

typedef struct {
    double t;      /* crossing time */
    size_t k;      /* first sample at or after it */
} crossing;

/* Upward crossings of zr − offset with hysteresis θ: armed once at or below
 * −θ, counted on reaching +θ; the time is the linear interpolation across
 * the last sign change in between (exact at a step of the road's slope,
 * where a line through the two threshold samples is not). */
static size_t find_crossings(const double *t, const double *zr, size_t n, double offset,
                             double theta, crossing *c)
{
    size_t k, nc = 0, neg = 0;
    int armed = 0;
    double y0 = zr[0] - offset, y1 = zr[1] - offset;
    /* a record that starts on a rising zero (as the rig's does) starts a cycle */
    if (fabs(y0) <= fmax(theta, SN_START_ZERO * fabs(y1 - y0)) && y1 > y0) {
        c[nc].t = t[0] - y0 * (t[1] - t[0]) / (y1 - y0);
        c[nc].k = 0;
        nc++;
        armed = 0;
    }
    for (k = nc ? 1 : 0; k < n; k++) {
        double y = zr[k] - offset;
        if (y < 0 || (y <= -theta)) neg = k;   /* last sample below zero */
        if (y <= -theta) {
            armed = 1;
        } else if (armed && y >= theta) {
            double ya = zr[neg] - offset, yb = zr[neg + 1] - offset;
            c[nc].t = t[neg] + (t[neg + 1] - t[neg]) * (-ya) / (yb - ya);
            c[nc].k = neg + 1;
            nc++;
            armed = 0;
        }
    }
    /* and one that ends just before a rising zero ends one */
    {
        double ya = zr[n - 2] - offset, yb = zr[n - 1] - offset, dt = t[n - 1] - t[n - 2];
        if (armed && yb < 0 && yb > ya && -yb <= (yb - ya) * (1 + SN_CYCLE_SLACK)) {
            c[nc].t = t[n - 1] + dt * (-yb) / (yb - ya);
            c[nc].k = n;
            nc++;
        }
    }
    return nc;
}

/* Robust scatter of x[1..n) − x[0..n−1) second differences (per element). */
static double scatter2(const double *x, size_t n, double *scratch)
{
    size_t i, m = 0;
    if (n < 4) return 0;
    for (i = 1; i + 1 < n; i++) scratch[m++] = fabs(x[i + 1] - 2 * x[i] + x[i - 1]);
    qsort(scratch, m, sizeof *scratch, rf_cmp_double);
    return SN_MAD_TO_SIGMA * scratch[m / 2] / sqrt(6.0);
}

/* One analysis window (stepped segment or sweep window). */
typedef struct {
    size_t k0, k1;          /* samples used */
    size_t kseg;            /* first sample of the segment (for line numbers) */
    double t0, t1;          /* segment time range, for messages */
    double f_hz, rate, amp; /* road */
    double tc;
    size_t first_row;
} window;

typedef struct {
    char *w;
    size_t len, cap;
} warn_buf;

static void warnf(warn_buf *wb, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warnf(warn_buf *wb, const char *fmt, ...)
{
    va_list ap;
    int r;
    if (!wb->w || wb->cap == 0 || wb->len + 1 >= wb->cap) return;
    va_start(ap, fmt);
    r = vsnprintf(wb->w + wb->len, wb->cap - wb->len, fmt, ap);
    va_end(ap);
    if (r < 0) return;
    if ((size_t)r + 2 > wb->cap - wb->len) {   /* cut: end with "...\n" */
        if (wb->cap >= 5) memcpy(wb->w + wb->cap - 5, "...\n", 5);
        wb->len = wb->cap - 1;
        return;
    }
    wb->len += (size_t)r;
    wb->w[wb->len++] = '\n';
    wb->w[wb->len] = '\0';
}

static size_t lower_bound(const double *t, size_t n, double x)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (t[mid] < x) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static double wrap_deg(double d)
{
    d = fmod(d, 360.0);
    if (d > 180) d -= 360;
    if (d <= -180) d += 360;
    return d;
}

/* The state of one extraction, filled step by step (rf_sines_extract). */
typedef struct {
    const rf_timeseries *ts;
    const rf_system *s;
    const rf_sines_options *o;
    char *err;
    size_t errlen;
    warn_buf wb;
    /* find_cycles: the road's upward crossings, per-cycle ln f and ln amp
     * (la = lf + ncr - 1, one allocation) and their scatter */
    crossing *cr;
    size_t ncr;
    double *lf, *la, sig_f, sig_a, dt;
    /* find_windows */
    window *win;
    size_t nwin;
    /* sweep_estimates: the local polynomial estimates of each output (nest[c]
     * bins from est + c * est_stride) */
    rf_est_bin *est;
    size_t nest[RF_TS_MAX_OUT], est_stride;
    int swept;
    double swept_lo, swept_hi;   /* rows outside: too near the sweep's ends */
    /* fit_windows */
    rf_meas_row *rows;
    size_t nrows;
    /* merge_test_points: each window's amplitude level and frequency
     * (fq = lev + nwin, one allocation) */
    double *lev, *fq;
} extractor;

#define SN_WHERE "%s: t = %.6g-%.6g s (line %zu): "
#define SN_WHERE_ARGS(x, wdw) (x)->ts->source, (wdw)->t0, (wdw)->t1, \
    rf_timeseries_line((x)->ts, (wdw)->kseg)

/* The road-to-output c frequency response at f_hz from the sweep's local
 * polynomial estimates, linear between the two bins around f_hz, and its
 * relative standard error; 0 when f_hz is outside the estimated bins. */
static int sweep_response(const extractor *x, size_t c, double f_hz, double complex *h,
                          double *rel_err)
{
    const rf_est_bin *e = x->est + c * x->est_stride;
    size_t n = x->nest[c], lo = 0, hi;
    double a;
    if (n < 2 || f_hz < e[0].f_hz || f_hz > e[n - 1].f_hz) return 0;
    hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (e[mid].f_hz <= f_hz) lo = mid;
        else hi = mid;
    }
    a = (f_hz - e[lo].f_hz) / (e[hi].f_hz - e[lo].f_hz);
    *h = (1 - a) * e[lo].h[0] + a * e[hi].h[0];
    *rel_err = (1 - a) * e[lo].rel_err[0] + a * e[hi].rel_err[0];
    return isfinite(creal(*h)) && isfinite(cimag(*h));
}

/* Fit the window and append its rows; RF_EPARSE on a noisy road. */
static rf_status analyse(extractor *x, window *wd)
{
    const rf_timeseries *ts = x->ts;
    const double *cols[SN_MAX_COLS];
    fit_result fr[SN_MAX_COLS];
    phase_model pm;
    size_t c, n = wd->k1 - wd->k0;
    double ar, thr, noise;
    pm.tc = wd->tc;
    pm.f_hz = wd->f_hz;
    pm.rate_hz_s = wd->rate;
    cols[0] = ts->zr;
    for (c = 0; c < ts->nout; c++) cols[c + 1] = ts->y[c];
    if (!fit_columns(ts->t, cols, ts->nout + 1, wd->k0, wd->k1, &pm, fr)) {
        rf_errorf(x->err, x->errlen, SN_WHERE "too short: %zu samples in the window, the fit "
                  "needs more than %d", SN_WHERE_ARGS(x, wd), n, SN_NBASIS);
        return RF_EPARSE;
    }
    ar = hypot(fr[0].coef[1], fr[0].coef[2]);
    thr = atan2(fr[0].coef[2], fr[0].coef[1]);
    /* the road's harmonics are measured (a distorted plate), not noise */
    noise = ar > 0 ? sqrt(fr[0].resid_ms) / (ar / sqrt(2.0)) : INFINITY;
    if (!(noise <= x->o->max_road_noise)) {
        rf_errorf(x->err, x->errlen, SN_WHERE "too noisy: the road zr at %.6g Hz is not a sine "
                  "(RMS beyond its fitted harmonics %.3g of the fundamental's RMS, at most %g "
                  "accepted)",
                  SN_WHERE_ARGS(x, wd), wd->f_hz, noise, x->o->max_road_noise);
        return RF_EPARSE;
    }
    wd->amp = ar;
    wd->first_row = x->nrows;
    for (c = 0; c < ts->nout; c++) {
        const double *q = fr[c + 1].coef;
        double amp = hypot(q[1], q[2]), se = amp > 0 ? sqrt(2 * fr[c + 1].resid_ms / (double)n) / amp
                                                     : INFINITY;
        double phase_deg = wrap_deg((atan2(q[2], q[1]) - thr) * (180.0 / RF_PI));
        rf_meas_row *r;
        if (x->swept) {
            double complex h;
            if (wd->f_hz < x->swept_lo || wd->f_hz > x->swept_hi) {
                rf_output o;
                if (rf_system_output(x->s, ts->out[c], &o) != RF_OK)
                    snprintf(o.name, sizeof o.name, "?");
                warnf(&x->wb, SN_WHERE "column '%s': row dropped at %.6g Hz: too near the "
                      "sweep's end (the estimate needs %d DFT bins to either side excited)",
                      SN_WHERE_ARGS(x, wd), o.name, wd->f_hz, 2 * RF_EST_LRM_HALF_WIDTH);
                continue;
            }
            if (!sweep_response(x, c, wd->f_hz, &h, &se)) {
                rf_output o;
                if (rf_system_output(x->s, ts->out[c], &o) != RF_OK)
                    snprintf(o.name, sizeof o.name, "?");
                warnf(&x->wb, SN_WHERE "column '%s': row dropped at %.6g Hz: below the lowest "
                      "frequency the record's length resolves", SN_WHERE_ARGS(x, wd), o.name,
                      wd->f_hz);
                continue;
            }
            amp = cabs(h) * ar;
            phase_deg = wrap_deg(carg(h) * (180.0 / RF_PI));
        }
        if (!(se <= x->o->max_amp_uncert)) {
            rf_output o;
            if (rf_system_output(x->s, ts->out[c], &o) != RF_OK) snprintf(o.name, sizeof o.name, "?");
            if (amp > 0)
                warnf(&x->wb, SN_WHERE "column '%s': row dropped at %.6g Hz: too noisy (relative "
                      "standard error of its amplitude %.3g, at most %g accepted)",
                      SN_WHERE_ARGS(x, wd), o.name, wd->f_hz, se, x->o->max_amp_uncert);
            else
                warnf(&x->wb, SN_WHERE "column '%s': row dropped at %.6g Hz: no fundamental "
                      "(the signal does not move at the road's frequency)",
                      SN_WHERE_ARGS(x, wd), o.name, wd->f_hz);
            continue;
        }
        r = &x->rows[x->nrows++];
        r->f_hz = wd->f_hz;
        r->road_amp_m = ar;
        r->input = RF_PAD_HEAVE;
        r->output = ts->out[c];
        r->amp = amp;
        r->phase_deg = phase_deg;
        r->mean = q[0];
        r->h2_amp = hypot(q[3], q[4]);
        r->h3_amp = hypot(q[5], q[6]);
        r->line = rf_timeseries_line(ts, wd->kseg);
    }
    return RF_OK;
}

/* Segments of a stepped-sine record from the cycles; fills x->win. */
static rf_status stepped(extractor *x)
{
    const rf_timeseries *ts = x->ts;
    const rf_sines_options *o = x->o;
    const crossing *cr = x->cr;
    const double *lf = x->lf, *la = x->la;
    double sig_f = x->sig_f, sig_a = x->sig_a, dt = x->dt;
    size_t ncyc = x->ncr - 1, i = 0;
    while (i < ncyc) {
        size_t j = i + 1;
        double sf = lf[i], sa = la[i];
        while (j < ncyc) {
            double mf = sf / (double)(j - i), ma = sa / (double)(j - i);
            double tolf = fmax(RF_SINES_STEP_FREQ_TOL, 4 * sig_f) + dt * exp(lf[j]);
            double tola = fmax(RF_SINES_STEP_AMP_TOL, 4 * sig_a);
            if (fabs(lf[j] - mf) > tolf || fabs(la[j] - ma) > tola) break;
            sf += lf[j];
            sa += la[j];
            j++;
        }
        {
            window wd;
            size_t nc = j - i;
            double ts0 = cr[i].t, te = cr[j].t, f0, ncycles, settle, use;
            /* frequency from the crossings: least-squares slope of index vs time */
            {
                double st = 0, sk = 0, stt = 0, stk = 0, nn = (double)(nc + 1);
                size_t q;
                for (q = i; q <= j; q++) {
                    double tt = cr[q].t - ts0, kk = (double)(q - i);
                    st += tt;
                    sk += kk;
                    stt += tt * tt;
                    stk += tt * kk;
                }
                f0 = (nn * stk - st * sk) / (nn * stt - st * st);
            }
            memset(&wd, 0, sizeof wd);
            wd.t0 = i == 0 ? ts->t[0] : ts0;   /* the record's start belongs to the first */
            wd.t1 = te;
            wd.kseg = i == 0 ? 0 : cr[i].k;
            if (nc < RF_SINES_MIN_RUN) {
                warnf(&x->wb, SN_WHERE "skipped: %zu cycle%s at %.6g Hz between steps (a "
                      "transition)", SN_WHERE_ARGS(x, &wd), nc, nc == 1 ? "" : "s", f0);
                i = j;
                continue;
            }
            ncycles = (te - ts0) * f0;
            settle = fmax(o->settle_frac * ncycles, o->settle_cycles);
            use = floor(ncycles - settle + SN_CYCLE_SLACK);
            if (use < o->min_cycles) {
                rf_errorf(x->err, x->errlen, SN_WHERE "too short: %.4g cycles at %.6g Hz leave "
                          "%.0f whole cycles after the settle part (%.3g cycles); at least "
                          "%g are needed", SN_WHERE_ARGS(x, &wd), ncycles, f0, fmax(use, 0),
                          settle, o->min_cycles);
                return RF_EPARSE;
            }
            wd.f_hz = f0;
            /* stop SN_EDGE_SAMPLES short of the next segment: its first sample can
             * sit before the crossing (of the mean) that ends this one */
            wd.k1 = lower_bound(ts->t, ts->n, te - SN_EDGE_SAMPLES * dt);
            wd.k0 = lower_bound(ts->t, ts->n, te - use / f0);
            wd.tc = 0.5 * (ts->t[wd.k0] + ts->t[wd.k1 - 1]);
            {
                phase_model pm = {wd.tc, f0, 0};
                refine_frequency(ts->t, ts->zr, wd.k0, wd.k1, &pm);
                if (fabs(pm.f_hz / f0 - 1) < 0.01) {
                    wd.f_hz = pm.f_hz;
                    wd.k0 = lower_bound(ts->t, ts->n, te - use / wd.f_hz);
                    wd.tc = 0.5 * (ts->t[wd.k0] + ts->t[wd.k1 - 1]);
                }
            }
            x->win[x->nwin++] = wd;
        }
        i = j;
    }
    return RF_OK;
}

/* Windows of a sine sweep; fills x->win. */
static rf_status sweep(extractor *x)
{
    const rf_timeseries *ts = x->ts;
    const rf_sines_options *o = x->o;
    const crossing *cr = x->cr;
    size_t W = (size_t)o->sweep_window_cycles, i, ncyc = x->ncr - 1;
    size_t skip = (size_t)ceil(o->settle_cycles);
    if (ncyc < skip + W) {
        window wd;
        memset(&wd, 0, sizeof wd);
        wd.t0 = ts->t[0];
        wd.t1 = ts->t[ts->n - 1];
        rf_errorf(x->err, x->errlen, SN_WHERE "too short for a sweep: %zu whole cycles; the "
                  "settle part (%zu) and one window (%zu cycles) are needed",
                  SN_WHERE_ARGS(x, &wd), ncyc, skip, W);
        return RF_EPARSE;
    }
    for (i = skip; i + W <= ncyc; i += W) {
        window wd;
        double g[9] = {0}, r[3] = {0}, tc = 0.5 * (cr[i].t + cr[i + W].t);
        size_t q, a, b;
        for (q = i; q <= i + W; q++) {
            double tau = cr[q].t - tc, ph[3] = {1, tau, tau * tau}, kk = (double)(q - i);
            for (a = 0; a < 3; a++) {
                r[a] += ph[a] * kk;
                for (b = 0; b < 3; b++) g[a * 3 + b] += ph[a] * ph[b];
            }
        }
        memset(&wd, 0, sizeof wd);
        wd.t0 = cr[i].t;
        wd.t1 = cr[i + W].t;
        wd.kseg = cr[i].k;
        if (!chol_solve(g, r, 3) || !(r[1] > 0)) {
            rf_errorf(x->err, x->errlen, SN_WHERE "the road's crossings do not give a frequency",
                      SN_WHERE_ARGS(x, &wd));
            return RF_EPARSE;
        }
        wd.f_hz = r[1];
        wd.rate = 2 * r[2];
        wd.tc = tc;
        wd.k0 = cr[i].k;
        wd.k1 = cr[i + W].k;
        x->win[x->nwin++] = wd;
    }
    return RF_OK;
}

/* Short records (fewer than 2 SN_TREND_MIN_HALF + 1 cycles): a sweep when
 * nearly every cycle's frequency differs from the previous cycle's beyond
 * its noise, in one direction. */
static rf_sines_mode classify_short(const double *lf, size_t ncyc, double sig_f)
{
    size_t i, sig = 0, up = 0;
    double thr = fmax(4 * sqrt(2.0) * sig_f, SN_SWEEP_MIN_STEP);
    if (ncyc < 4) return RF_SINES_STEPPED;
    for (i = 0; i + 1 < ncyc; i++) {
        double d = lf[i + 1] - lf[i];
        if (fabs(d) > thr) {
            sig++;
            up += d > 0;
        }
    }
    if ((double)sig < SN_SWEEP_FRACTION * (double)(ncyc - 1)) return RF_SINES_STEPPED;
    if ((double)up < SN_SWEEP_FRACTION * (double)sig &&
        (double)(sig - up) < SN_SWEEP_FRACTION * (double)sig)
        return RF_SINES_STEPPED;
    return RF_SINES_SWEEP;
}

/* The runs of 2h + 1 cycles (sines.h): each fitted by a quadratic in time
 * to ln f; counts those that drift up, down and hold a step; returns the
 * number of runs. */
static size_t trend_runs(const double *lf, const double *tm, size_t ncyc, size_t h,
                         double sigma, size_t *up, size_t *down, size_t *nstep)
{
    size_t i, j, nrun = 0;
    *up = *down = *nstep = 0;
    for (i = h; i + h < ncyc; i++) {
        /* least squares lf ≈ a + b τ + c τ², τ = (tm − tm[i]) / span, by the
         * normal equations (3x3, Cholesky) */
        double g[9] = {0}, r[3] = {0}, gc[9], x[3], e1[3] = {0, 1, 0};
        double span = tm[i + h] - tm[i - h], ss = 0, rr, se, lmin = lf[i], lmax = lf[i];
        size_t a, b;
        if (!(span > 0)) continue;
        for (j = i - h; j <= i + h; j++) {
            double tau = (tm[j] - tm[i]) / span, ph[3] = {1, tau, tau * tau};
            lmin = fmin(lmin, lf[j]);
            lmax = fmax(lmax, lf[j]);
            for (a = 0; a < 3; a++) {
                r[a] += ph[a] * lf[j];
                for (b = 0; b < 3; b++) g[a * 3 + b] += ph[a] * ph[b];
            }
        }
        memcpy(gc, g, sizeof gc);
        memcpy(x, r, sizeof x);
        if (!chol_solve(gc, x, 3)) continue;
        for (j = i - h; j <= i + h; j++) {
            double tau = (tm[j] - tm[i]) / span, e = lf[j] - (x[0] + x[1] * tau + x[2] * tau * tau);
            ss += e * e;
        }
        rr = sqrt(ss / (double)(2 * h + 1 - 3));
        memcpy(gc, g, sizeof gc);   /* var b = σ² [G⁻¹]_11 */
        if (!chol_solve(gc, e1, 3)) continue;
        se = sigma * sqrt(e1[1]);
        nrun++;
        if (rr > RF_SINES_TREND_RESID * sigma && rr > SN_STEP_SHARE * (lmax - lmin)) (*nstep)++;
        else if (fabs(x[1]) > RF_SINES_TREND_Z * se) {
            if (x[1] > 0) (*up)++;
            else (*down)++;
        }
    }
    return nrun;
}

/* Stepped, sweep or broadband from the runs (sines.h): ln f of cycle i is
 * lf[i] at its middle time tm[i]. */
static rf_sines_mode classify(const double *lf, const double *tm, size_t ncyc, double sig_f,
                              double dt, char *why, size_t whylen)
{
    size_t h = RF_SINES_TREND_HALF, i, nrun, up, down, nstep, held = 0;
    double sigma = fmax(sig_f, SN_SWEEP_MIN_STEP);
    if (ncyc < 2 * h + 1) h = (ncyc - 1) / 2;
    if (h < SN_TREND_MIN_HALF) {
        rf_sines_mode m = classify_short(lf, ncyc, sig_f);
        rf_errorf(why, whylen, "%zu cycles, %s", ncyc,
                  m == RF_SINES_SWEEP ? "nearly every one at a new frequency"
                                      : "too few to show a drift");
        return m;
    }
    nrun = trend_runs(lf, tm, ncyc, h, sigma, &up, &down, &nstep);
    if (nrun == 0) return RF_SINES_STEPPED;
    for (i = 0; i + 1 < ncyc; i++)   /* the step tolerance of stepped() */
        held += fabs(lf[i + 1] - lf[i]) <=
                fmax(RF_SINES_STEP_FREQ_TOL, 4 * sig_f) + dt * exp(lf[i + 1]);
    rf_errorf(why, whylen, "of %zu runs of %zu cycles, %zu drift up, %zu down, %zu hold "
              "still, %zu hold a step; %zu of %zu cycles keep the previous one's frequency "
              "(cycle jitter of ln f %.3g)", nrun, 2 * h + 1, up, down,
              nrun - up - down - nstep, nstep, held, ncyc - 1, sig_f);
    if ((double)(up + down) >= RF_SINES_DRIFT_FRACTION * (double)nrun &&
        (double)(up > down ? up : down) >= SN_ONE_WAY * (double)(up + down))
        return RF_SINES_SWEEP;
    if ((double)held < SN_HELD_FRACTION * (double)(ncyc - 1)) return RF_SINES_BROADBAND;
    if (h > SN_TREND_MIN_HALF) {
        /* short runs that drift where long ones hold steps: a sweep over and
         * over (a periodic chirp, a Schroeder multisine), no test points */
        size_t u2, d2, s2, n2 = trend_runs(lf, tm, ncyc, SN_TREND_MIN_HALF, sigma, &u2, &d2, &s2);
        if (n2 && (double)(u2 + d2) >= SN_REPEAT_DRIFT * (double)n2) {
            rf_errorf(why, whylen, "the frequency sweeps over and over: of %zu runs of %d "
                      "cycles %zu drift, of %zu runs of %zu cycles %zu hold a step", n2,
                      2 * SN_TREND_MIN_HALF + 1, u2 + d2, nrun, 2 * h + 1, nstep);
            return RF_SINES_BROADBAND;
        }
    }
    return RF_SINES_STEPPED;
}

/* Median over pairs of consecutive cycles of the RMS of zr beyond a fitted
 * offset and sine at the pair's frequency, relative to zr's RMS about its
 * mean there (1 where the fit fails). */
static double sine_residual(const rf_timeseries *ts, const crossing *cr, size_t ncr,
                            double *scratch)
{
    size_t i, m = 0;
    for (i = 0; i + 2 < ncr; i++) {
        size_t k0 = cr[i].k, k1 = cr[i + 2].k, k;
        phase_model pm;
        double g[9] = {0}, r[3] = {0}, yy = 0, sum = 0, ss, var;
        size_t a, b;
        if (k1 > ts->n) k1 = ts->n;
        if (k1 < k0 + 8 || !(cr[i + 2].t > cr[i].t)) {
            scratch[m++] = 1;
            continue;
        }
        pm.tc = 0.5 * (cr[i].t + cr[i + 2].t);
        pm.f_hz = 2 / (cr[i + 2].t - cr[i].t);
        pm.rate_hz_s = 0;
        for (k = k0; k < k1; k++) {
            double ph = RF_TWO_PI * pm.f_hz * (ts->t[k] - pm.tc);
            double phi[3] = {1, sin(ph), cos(ph)}, y = ts->zr[k];
            for (a = 0; a < 3; a++) {
                r[a] += phi[a] * y;
                for (b = 0; b < 3; b++) g[a * 3 + b] += phi[a] * phi[b];
            }
            yy += y * y;
            sum += y;
        }
        {
            double rc[3];
            memcpy(rc, r, sizeof rc);
            if (!chol_solve(g, rc, 3)) {
                scratch[m++] = 1;
                continue;
            }
            ss = yy;
            for (a = 0; a < 3; a++) ss -= rc[a] * r[a];
        }
        var = yy - sum * sum / (double)(k1 - k0);
        scratch[m++] = var > 0 ? sqrt(fmax(ss, 0) / var) : 1;
    }
    if (m == 0) return 1;
    qsort(scratch, m, sizeof *scratch, rf_cmp_double);
    return scratch[m / 2];
}

/* Merge values within a relative tolerance into their mean (levels). */
typedef struct {
    double v;
    size_t i;
} vi;

static int cmp_vi(const void *a, const void *b)
{
    const vi *p = a, *q = b;
    return p->v < q->v ? -1 : p->v > q->v;
}

static void merge_levels(vi *v, size_t n, double tol, double *out)
{
    size_t i = 0, j, k;
    qsort(v, n, sizeof *v, cmp_vi);
    while (i < n) {
        double sum = v[i].v;
        for (j = i + 1; j < n && v[j].v <= (sum / (double)(j - i)) * (1 + tol); j++) sum += v[j].v;
        for (k = i; k < j; k++) out[v[k].i] = sum / (double)(j - i);
        i = j;
    }
}

/* A window's test point, for finding repeats by sorting. */
typedef struct {
    double f, a;
    size_t i;
} point;

static int cmp_point(const void *pa, const void *pb)
{
    const point *p = pa, *q = pb;
    if (p->f != q->f) return p->f < q->f ? -1 : 1;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return p->i < q->i ? -1 : (p->i > q->i);
}

static rf_status out_of_memory(extractor *x)
{
    rf_errorf(x->err, x->errlen, "%s: out of memory", x->ts->source);
    return RF_ENOMEM;
}

static int options_valid(const rf_sines_options *o)
{
    return o->settle_frac >= 0 && o->settle_frac < 1 && o->settle_cycles >= 0 &&
           o->min_cycles >= 1 && o->max_road_noise > 0 && o->max_amp_uncert > 0 &&
           o->sweep_window_cycles >= 2 && o->sweep_window_cycles <= 1e6 &&
           o->level_tol >= 0 && o->level_tol < 0.5 &&
           o->freq_tol >= 0 && o->freq_tol < 0.5 && o->settle_cycles <= 1e9 &&
           (o->mode == RF_SINES_AUTO || o->mode == RF_SINES_STEPPED ||
            o->mode == RF_SINES_SWEEP || o->mode == RF_SINES_BROADBAND);
}

static int cmp_size(const void *a, const void *b)
{
    size_t p = *(const size_t *)a, q = *(const size_t *)b;
    return p < q ? -1 : p > q;
}

/* Centred moving average of len samples (fewer at the ends). */
static void moving_average(const double *x, size_t n, size_t len, double *out)
{
    size_t h = len / 2, k, lo = 0, hi = 0;
    double sum = 0;
    for (k = 0; k < n; k++) {
        size_t want_lo = k >= h ? k - h : 0, want_hi = k + h + 1 < n ? k + h + 1 : n;
        while (hi < want_hi) sum += x[hi++];
        while (lo < want_lo) sum -= x[lo++];
        out[k] = sum / (double)(hi - lo);
    }
}

/* Step 1: the road's cycles (x->cr, ncr >= 3), their log frequency and
 * amplitude (x->lf, x->la) and the scatter of both; x->dt. */
static rf_status find_cycles(extractor *x)
{
    const rf_timeseries *ts = x->ts;
    double *scratch, *smooth = NULL, mean = 0, sig, theta, med;
    int pass;
    size_t i, nscr = ts->n < SN_NOISE_SAMPLE ? ts->n : SN_NOISE_SAMPLE;
    scratch = malloc(nscr * sizeof *scratch);
    x->cr = malloc((ts->n / 2 + 3) * sizeof *x->cr);
    if (!scratch || !x->cr) {
        free(scratch);
        return out_of_memory(x);
    }
    for (i = 0; i < ts->n; i++) mean += ts->zr[i];
    mean /= (double)ts->n;
    sig = noise_sigma(ts->zr, 0, ts->n, scratch);
    {   /* the median |zr − mean|; smoothing against noise; the hysteresis, at
         * most SN_HYST_MAX_FRAC of the median (coarse sampling) */
        size_t m = 0, step = (ts->n + nscr - 1) / nscr, len = 1;
        for (i = 0; i < ts->n && m < nscr; i += step) scratch[m++] = fabs(ts->zr[i] - mean);
        qsort(scratch, m, sizeof *scratch, rf_cmp_double);
        med = scratch[m / 2];
        if (med > 0 && sig > SN_SMOOTH_TARGET * med) {
            double l = ceil(pow(sig / (SN_SMOOTH_TARGET * med), 2));
            len = (size_t)fmin(fmin(l, SN_SMOOTH_MAX), (double)(ts->n / 64 + 1));
        }
        free(scratch);
        x->dt = (ts->t[ts->n - 1] - ts->t[0]) / (double)(ts->n - 1);
        for (pass = 0; pass < 2; pass++) {
            if (len > 1) {
                if (!smooth && !(smooth = malloc(ts->n * sizeof *smooth))) return out_of_memory(x);
                moving_average(ts->zr, ts->n, len, smooth);
            }
            theta = fmin(RF_SINES_HYST_SIGMA * sig / sqrt((double)len), SN_HYST_MAX_FRAC * med);
            x->ncr = find_crossings(ts->t, len > 1 ? smooth : ts->zr, ts->n, mean, theta, x->cr);
            /* a moving average longer than a sixth of the shortest cycles (their
             * 10th percentile) eats the signal: once more, shorter */
            if (pass == 0 && len > 1 && x->ncr >= 4) {
                size_t *cl = malloc((x->ncr - 1) * sizeof *cl), p10;
                if (!cl) {
                    free(smooth);
                    return out_of_memory(x);
                }
                for (i = 0; i + 1 < x->ncr; i++) cl[i] = x->cr[i + 1].k - x->cr[i].k;
                qsort(cl, x->ncr - 1, sizeof *cl, cmp_size);
                p10 = cl[(x->ncr - 1) / 10];
                free(cl);
                if (len <= p10 / SN_SMOOTH_CYCLE_DIV) break;
                len = p10 / SN_SMOOTH_CYCLE_DIV > 1 ? p10 / SN_SMOOTH_CYCLE_DIV : 1;
            } else {
                break;
            }
        }
    }
    free(smooth);
    if (x->ncr < 3) {
        rf_errorf(x->err, x->errlen, "%s: t = %.6g-%.6g s: too short: the road zr completes %zu "
                  "cycle%s (upward crossings of its mean %.6g m with hysteresis %.3g m)",
                  ts->source, ts->t[0], ts->t[ts->n - 1], x->ncr ? x->ncr - 1 : 0,
                  x->ncr == 2 ? "" : "s", mean, theta);
        return RF_EPARSE;
    }
    x->lf = malloc(2 * (x->ncr - 1) * sizeof *x->lf);
    if (!x->lf) return out_of_memory(x);
    x->la = x->lf + (x->ncr - 1);
    for (i = 0; i + 1 < x->ncr; i++) {
        size_t k, k0 = x->cr[i].k, k1 = x->cr[i + 1].k;
        double ss = 0;
        for (k = k0; k < k1; k++) ss += (ts->zr[k] - mean) * (ts->zr[k] - mean);
        x->lf[i] = -log(x->cr[i + 1].t - x->cr[i].t);
        x->la[i] = k1 > k0 ? 0.5 * log(2 * ss / (double)(k1 - k0) + 1e-300) : -690;
    }
    {
        double *sc2 = malloc((x->ncr + 1) * sizeof *sc2);
        if (!sc2) return out_of_memory(x);
        x->sig_f = scatter2(x->lf, x->ncr - 1, sc2);
        x->sig_a = scatter2(x->la, x->ncr - 1, sc2);
        free(sc2);
    }
    return RF_OK;
}

/* The road's excitation from its cycles (after find_cycles). */
static rf_status detect(extractor *x, rf_sines_mode *mode, char *why, size_t whylen)
{
    size_t i, ncyc = x->ncr - 1;
    double *tm = malloc((ncyc + 1) * sizeof *tm), res;
    char trend[200];
    if (!tm) return out_of_memory(x);
    res = sine_residual(x->ts, x->cr, x->ncr, tm);
    if (res > RF_SINES_BROADBAND_RESID) {
        *mode = RF_SINES_BROADBAND;
        rf_errorf(why, whylen, "the road is no sine from crossing to crossing (median RMS "
                  "beyond a sine over two cycles %.3g of its RMS, more than %g)", res,
                  RF_SINES_BROADBAND_RESID);
        free(tm);
        return RF_OK;
    }
    for (i = 0; i < ncyc; i++) tm[i] = 0.5 * (x->cr[i].t + x->cr[i + 1].t);
    *mode = classify(x->lf, tm, ncyc, x->sig_f, x->dt, trend, sizeof trend);
    rf_errorf(why, whylen, "median RMS beyond a sine over two cycles %.3g of the road's; %s",
              res, trend);
    free(tm);
    return RF_OK;
}

/* Local rational estimates road (and actuator) -> every output over the
 * windows' band (x->est), for the sweep's fundamentals. */
static rf_status sweep_estimates(extractor *x)
{
    const rf_timeseries *ts = x->ts;
    const double *u[2] = {ts->zr, ts->act};
    double lo = INFINITY, hi = 0, df = 1 / (x->dt * (double)ts->n);
    size_t i, c, ni = ts->act ? 2 : 1;
    rf_status st;
    for (i = 0; i < x->nwin; i++) {
        lo = fmin(lo, x->win[i].f_hz);
        hi = fmax(hi, x->win[i].f_hz);
    }
    /* the estimate at f needs the sweep on the bins either side of f: within
     * the road's cycle frequencies (the windows start after the settle part) */
    {
        double cmin = INFINITY, cmax = 0;
        for (i = 0; i + 1 < x->ncr; i++) {
            cmin = fmin(cmin, exp(x->lf[i]));
            cmax = fmax(cmax, exp(x->lf[i]));
        }
        /* twice the window: the record's end transient sits at the sweep's
         * last frequencies, its start at the first */
        x->swept_lo = cmin + 2 * RF_EST_LRM_HALF_WIDTH * df;
        x->swept_hi = cmax - 2 * RF_EST_LRM_HALF_WIDTH * df;
    }
    lo = fmax(lo - df, (RF_EST_LRM_HALF_WIDTH + 1) * df);
    hi = fmin(hi + df, 0.5 / x->dt);
    x->swept = 1;
    if (!(hi > lo)) return RF_OK;   /* every window below the lowest bin: rows dropped */
    x->est_stride = (size_t)((hi - lo) / df) + 3;
    if (x->est_stride > SIZE_MAX / sizeof *x->est / ts->nout) return out_of_memory(x);
    x->est = malloc(x->est_stride * ts->nout * sizeof *x->est);
    if (!x->est) return out_of_memory(x);
    for (c = 0; c < ts->nout; c++) {
        st = rf_estimate_lrm(u, ni, ts->y[c], ts->n, x->dt, lo, hi, x->est + c * x->est_stride,
                             x->est_stride, &x->nest[c]);
        if (st == RF_ENOMEM) return out_of_memory(x);
        if (st != RF_OK) x->nest[c] = 0;   /* no bin in the band: rows dropped */
    }
    return RF_OK;
}

/* Step 2: the analysis windows (stepped segments or sweep windows). */
static rf_status find_windows(extractor *x)
{
    rf_sines_mode mode = x->o->mode;
    rf_status st;
    x->win = malloc(x->ncr * sizeof *x->win);
    if (!x->win) return out_of_memory(x);
    if (mode == RF_SINES_AUTO && (st = detect(x, &mode, NULL, 0)) != RF_OK) return st;
    if (mode == RF_SINES_BROADBAND) {
        rf_errorf(x->err, x->errlen, "%s: the road is broadband (random or multisine): no sine "
                  "test points to tabulate; estimate its frequency response instead",
                  x->ts->source);
        return RF_EPARSE;
    }
    x->nwin = 0;
    if (mode == RF_SINES_STEPPED && x->ts->act)
        warnf(&x->wb, "%s: the actuator column is not separated from the road in stepped "
              "sines (one frequency at a time: the rows hold both paths' sum; diagnose "
              "reads such a record as a record)", x->ts->source);
    st = mode == RF_SINES_STEPPED ? stepped(x) : sweep(x);
    if (st != RF_OK) return st;
    if (x->nwin == 0) {
        rf_errorf(x->err, x->errlen, "%s: no usable segment (every run of cycles is a "
                  "transition)", x->ts->source);
        return RF_EPARSE;
    }
    return mode == RF_SINES_SWEEP ? sweep_estimates(x) : RF_OK;
}

/* Step 3: fit every window; its rows in x->rows. */
static rf_status fit_windows(extractor *x)
{
    size_t i;
    rf_status st;
    if (x->nwin > SIZE_MAX / sizeof(rf_meas_row) / x->ts->nout) return out_of_memory(x);
    x->rows = malloc(x->nwin * x->ts->nout * sizeof *x->rows);
    if (!x->rows) return out_of_memory(x);
    for (i = 0; i < x->nwin; i++)
        if ((st = analyse(x, &x->win[i])) != RF_OK) return st;
    if (x->nrows == 0) {
        rf_errorf(x->err, x->errlen, "%s: every output is too noisy in every segment",
                  x->ts->source);
        return RF_EPARSE;
    }
    return RF_OK;
}

/* Step 4: amplitude levels and shared frequencies (x->lev, x->fq); each
 * row takes its window's and is scaled to the level. */
static rf_status merge_test_points(extractor *x)
{
    size_t i, nw = x->nwin;
    vi *vv = malloc(nw * sizeof *vv);
    x->lev = malloc(2 * nw * sizeof *x->lev);
    if (!vv || !x->lev) {
        free(vv);
        return out_of_memory(x);
    }
    x->fq = x->lev + nw;
    for (i = 0; i < nw; i++) vv[i] = (vi){x->win[i].amp, i};
    merge_levels(vv, nw, x->o->level_tol, x->lev);
    for (i = 0; i < nw; i++) vv[i] = (vi){x->win[i].f_hz, i};
    merge_levels(vv, nw, x->o->freq_tol, x->fq);
    free(vv);
    for (i = 0; i < nw; i++) {
        size_t r, rend = i + 1 < nw ? x->win[i + 1].first_row : x->nrows;
        double sc = x->lev[i] / x->win[i].amp;
        for (r = x->win[i].first_row; r < rend; r++) {
            rf_meas_row *q = &x->rows[r];
            q->road_amp_m = x->lev[i];
            q->f_hz = x->fq[i];
            q->amp *= sc;
            q->mean *= sc;
            q->h2_amp *= sc;
            q->h3_amp *= sc;
        }
    }
    return RF_OK;
}

/* Step 5: a repeated test point is refused: sort the windows by
 * (frequency, level). */
static rf_status check_repeats(extractor *x)
{
    const rf_timeseries *ts = x->ts;
    size_t i;
    point *pt = malloc(x->nwin * sizeof *pt);
    if (!pt) return out_of_memory(x);
    for (i = 0; i < x->nwin; i++) pt[i] = (point){x->fq[i], x->lev[i], i};
    qsort(pt, x->nwin, sizeof *pt, cmp_point);
    for (i = 1; i < x->nwin; i++)
        if (pt[i - 1].f == pt[i].f && pt[i - 1].a == pt[i].a) {
            const window *wa = &x->win[pt[i - 1].i], *wb = &x->win[pt[i].i];
            rf_errorf(x->err, x->errlen, "%s: t = %.6g s (line %zu) and t = %.6g s (line %zu): "
                      "the same test point twice (%.6g Hz, road amplitude %.6g m); cut one of "
                      "them", ts->source, wa->t0, rf_timeseries_line(ts, wa->kseg), wb->t0,
                      rf_timeseries_line(ts, wb->kseg), pt[i].f, pt[i].a);
            free(pt);
            return RF_EPARSE;
        }
    free(pt);
    return RF_OK;
}

const char *rf_sines_mode_name(rf_sines_mode m)
{
    switch (m) {
    case RF_SINES_AUTO: return "auto";
    case RF_SINES_STEPPED: return "stepped";
    case RF_SINES_SWEEP: return "sweep";
    case RF_SINES_BROADBAND: return "broadband";
    }
    return NULL;
}

rf_status rf_sines_detect(const rf_timeseries *ts, rf_sines_mode *mode, char *why,
                          size_t whylen, char *err, size_t errlen)
{
    extractor x;
    rf_sines_options o = rf_sines_options_default();
    rf_status st;
    if (why && whylen) why[0] = '\0';
    if (!ts || !mode || ts->n < RF_TS_MIN_SAMPLES || !ts->t || !ts->zr) return RF_EINVAL;
    memset(&x, 0, sizeof x);
    x.ts = ts;
    x.o = &o;
    x.err = err;
    x.errlen = errlen;
    if ((st = find_cycles(&x)) == RF_OK) st = detect(&x, mode, why, whylen);
    free(x.cr);
    free(x.lf);
    return st;
}

rf_status rf_sines_extract(const rf_timeseries *ts, const rf_system *s,
                           const rf_sines_options *opt, rf_measured *out, char *err,
                           size_t errlen, char *warn, size_t warnlen)
{
    rf_sines_options o = opt ? *opt : rf_sines_options_default();
    extractor x;
    rf_status st;

    if (!out) return RF_EINVAL;
    memset(out, 0, sizeof *out);
    if (warn && warnlen) warn[0] = '\0';
    if (!ts || !s || ts->n < RF_TS_MIN_SAMPLES || ts->nout == 0 || !ts->t || !ts->zr)
        return RF_EINVAL;
    if (!options_valid(&o)) {
        rf_errorf(err, errlen, "%s: invalid extraction options", ts->source);
        return RF_EINVAL;
    }
    memset(&x, 0, sizeof x);
    x.ts = ts;
    x.s = s;
    x.o = &o;
    x.err = err;
    x.errlen = errlen;
    x.wb.w = warn;
    x.wb.cap = warnlen;
    if ((st = find_cycles(&x)) == RF_OK && (st = find_windows(&x)) == RF_OK &&
        (st = fit_windows(&x)) == RF_OK && (st = merge_test_points(&x)) == RF_OK &&
        (st = check_repeats(&x)) == RF_OK) {
        out->n = x.nrows;
        out->rows = x.rows;
        out->has = ((1u << RF_COL_COUNT) - 1) & ~(1u << RF_COL_INPUT);
        x.rows = NULL;
    }
    free(x.cr);
    free(x.lf);
    free(x.win);
    free(x.est);
    free(x.rows);
    free(x.lev);
    return st;
}
