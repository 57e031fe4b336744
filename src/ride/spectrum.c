/* ridefrf — Welch spectrum of a road profile and its ISO 8608 class
 * (include/ridefrf/spectrum.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/fft.h"
#include "ridefrf/road.h"
#include "ridefrf/spectrum.h"
#include "internal.h"

/* Bins per one-third-octave band needed before a band joins the ISO fit:
 * fewer and the band's power is a couple of bins' scatter. */
#define RF_SPECTRUM_FIT_MIN_BINS 2.0

struct rf_spectrum {
    size_t ntrack, seg, fill, since, nseg;
    double dx;
    int done;
    double *ring;            /* ntrack × seg, the last seg samples (circular) */
    size_t head;             /* index of the oldest sample in ring */
    double *win;             /* Hann window */
    double wsum2;
    double complex *buf[RF_SPECTRUM_MAX_TRACKS];   /* one FFT per track */
    double *acc;             /* seg/2+1 bins × (ll, rr, re lr, im lr) */
    double *cum;             /* cumulative bin power, same layout, seg/2+2 rows */
};

size_t rf_spectrum_segment(size_t npoints)
{
    size_t m = RF_SPECTRUM_MIN_SEG;
    if (npoints < 4 * (size_t)RF_SPECTRUM_MIN_SEG) return 0;
    while (m * 2 <= npoints / 4 && m * 2 <= RF_SPECTRUM_MAX_SEG) m *= 2;
    return m;
}

rf_spectrum *rf_spectrum_alloc(size_t ntrack, size_t seg, double dx_m)
{
    rf_spectrum *sp;
    size_t j, nb;
    if (ntrack < 1 || ntrack > RF_SPECTRUM_MAX_TRACKS || seg < 4 || (seg & (seg - 1)) ||
        seg > RF_SPECTRUM_MAX_SEG || !isfinite(dx_m) || !(dx_m > 0))
        return NULL;
    sp = calloc(1, sizeof *sp);
    if (!sp) return NULL;
    nb = seg / 2 + 1;
    sp->ntrack = ntrack;
    sp->seg = seg;
    sp->dx = dx_m;
    sp->ring = calloc(ntrack * seg, sizeof *sp->ring);
    sp->win = calloc(seg, sizeof *sp->win);
    for (j = 0; j < ntrack; j++) sp->buf[j] = calloc(seg, sizeof *sp->buf[j]);
    sp->acc = calloc(4 * nb, sizeof *sp->acc);
    sp->cum = calloc(4 * (nb + 1), sizeof *sp->cum);
    if (!sp->ring || !sp->win || !sp->buf[0] || (ntrack > 1 && !sp->buf[1]) || !sp->acc ||
        !sp->cum) {
        rf_spectrum_free(sp);
        return NULL;
    }
    for (j = 0; j < seg; j++) {   /* periodic Hann */
        double w = 0.5 - 0.5 * cos(RF_TWO_PI * (double)j / (double)seg);
        sp->win[j] = w;
        sp->wsum2 += w * w;
    }
    return sp;
}

void rf_spectrum_free(rf_spectrum *sp)
{
    if (!sp) return;
    free(sp->ring);
    free(sp->win);
    free(sp->buf[0]);
    free(sp->buf[1]);
    free(sp->acc);
    free(sp->cum);
    free(sp);
}

/* Detrend (least-squares line) and window the last seg samples of track t
 * into its buffer, and transform. */
static void segment_fft(rf_spectrum *sp, size_t t)
{
    size_t m = sp->seg, j;
    const double *r = sp->ring + t * m;
    double complex *b = sp->buf[t];
    double sy = 0, sxy = 0, slope, icpt;
    double xm = 0.5 * (double)(m - 1), sxx = 0;
    for (j = 0; j < m; j++) {
        double y = r[(sp->head + j) % m], x = (double)j - xm;
        sy += y;
        sxy += x * y;
        sxx += x * x;
    }
    slope = sxy / sxx;
    icpt = sy / (double)m;
    for (j = 0; j < m; j++) {
        double y = r[(sp->head + j) % m] - (icpt + slope * ((double)j - xm));
        b[j] = y * sp->win[j];
    }
    rf_fft(b, m, 0);
}

static void segment_add(rf_spectrum *sp)
{
    size_t nb = sp->seg / 2 + 1, k, t;
    for (t = 0; t < sp->ntrack; t++) segment_fft(sp, t);
    for (k = 0; k < nb; k++) {
        double complex xl = sp->buf[0][k], xr = sp->ntrack > 1 ? sp->buf[1][k] : xl;
        double complex c = xl * conj(xr);
        sp->acc[4 * k] += creal(xl * conj(xl));
        sp->acc[4 * k + 1] += creal(xr * conj(xr));
        sp->acc[4 * k + 2] += creal(c);
        sp->acc[4 * k + 3] += cimag(c);
    }
    sp->nseg++;
}

rf_status rf_spectrum_push(rf_spectrum *sp, const double *z)
{
    size_t t, m;
    if (!sp || !z || sp->done) return RF_EINVAL;
    for (t = 0; t < sp->ntrack; t++)
        if (!isfinite(z[t])) return RF_EINVAL;
    m = sp->seg;
    if (sp->fill < m) {
        for (t = 0; t < sp->ntrack; t++) sp->ring[t * m + sp->fill] = z[t];
        sp->fill++;
        if (sp->fill == m) {
            sp->head = 0;
            segment_add(sp);
            sp->since = 0;
        }
        return RF_OK;
    }
    /* overwrite the oldest sample */
    for (t = 0; t < sp->ntrack; t++) sp->ring[t * m + sp->head] = z[t];
    sp->head = (sp->head + 1) % m;
    if (++sp->since == m / 2) {
        segment_add(sp);
        sp->since = 0;
    }
    return RF_OK;
}

rf_status rf_spectrum_finish(rf_spectrum *sp)
{
    size_t nb, k, c;
    double scale;
    if (!sp || sp->done || sp->nseg == 0) return RF_EINVAL;
    nb = sp->seg / 2 + 1;
    /* one-sided: 2|X|²·dx/Σw² per segment, averaged */
    scale = 2.0 * sp->dx / (sp->wsum2 * (double)sp->nseg);
    for (k = 0; k < 4 * nb; k++) sp->acc[k] *= scale;
    for (c = 0; c < 4; c++) sp->acc[c] *= 0.5;                 /* n = 0 */
    for (c = 0; c < 4; c++) sp->acc[4 * (nb - 1) + c] *= 0.5;  /* Nyquist */
    /* cum[k] = power below n_k − Δn/2, i.e. of bins 0..k−1 (in units of Δn) */
    for (c = 0; c < 4; c++) sp->cum[c] = 0;
    for (k = 0; k < nb; k++)
        for (c = 0; c < 4; c++) sp->cum[4 * (k + 1) + c] = sp->cum[4 * k + c] + sp->acc[4 * k + c];
    sp->done = 1;
    return RF_OK;
}

size_t rf_spectrum_tracks(const rf_spectrum *sp) { return sp ? sp->ntrack : 0; }
size_t rf_spectrum_segments(const rf_spectrum *sp) { return sp ? sp->nseg : 0; }
double rf_spectrum_dn(const rf_spectrum *sp)
{
    return sp ? 1.0 / ((double)sp->seg * sp->dx) : NAN;
}

void rf_spectrum_band(const rf_spectrum *sp, double *n_lo, double *n_hi)
{
    double dn = rf_spectrum_dn(sp);
    if (n_lo) *n_lo = RF_SPECTRUM_LO_BINS * dn;
    if (n_hi) *n_hi = sp ? 0.5 / sp->dx / RF_SPECTRUM_SMOOTH : NAN;
}

/* Power (× 1/Δn) of the bins below position u (in bins; bin k covers
 * [k − 1/2, k + 1/2)) for column c. */
static double cum_at(const rf_spectrum *sp, double u, size_t c)
{
    size_t nb = sp->seg / 2 + 1, k;
    double lo = u + 0.5;
    if (!(lo > 0)) return 0;
    if (lo >= (double)nb) return sp->cum[4 * nb + c];
    k = (size_t)lo;
    return sp->cum[4 * k + c] + (lo - (double)k) * sp->acc[4 * k + c];
}

/* Mean PSD of column c over [a, b] cycle/m. */
static double band_mean(const rf_spectrum *sp, double a, double b, size_t c)
{
    double dn = rf_spectrum_dn(sp);
    return (cum_at(sp, b / dn, c) - cum_at(sp, a / dn, c)) / ((b - a) / dn);
}

rf_status rf_spectrum_eval(const rf_spectrum *sp, double n_cpm, double *g_ll, double *g_rr,
                           double complex *g_lr)
{
    double a, b, ll, rr, re, im;
    if (!sp || !sp->done || !(n_cpm > 0) || !isfinite(n_cpm)) return RF_EINVAL;
    a = n_cpm / RF_SPECTRUM_SMOOTH;
    b = n_cpm * RF_SPECTRUM_SMOOTH;
    ll = band_mean(sp, a, b, 0);
    rr = band_mean(sp, a, b, 1);
    re = band_mean(sp, a, b, 2);
    im = band_mean(sp, a, b, 3);
    if (g_ll) *g_ll = ll;
    if (g_rr) *g_rr = rr;
    if (g_lr) *g_lr = CMPLX(re, im);
    return RF_OK;
}

int rf_spectrum_iso8608_class_of(double gd_n0)
{
    int k;
    if (isnan(gd_n0) || gd_n0 < 0) return -1;
    for (k = 0; k < RF_ROAD_ISO8608_NCLASS; k++)
        if (gd_n0 < 2.0 * rf_road_iso8608_gd_n0(k)) return k;   /* 32·4^k e-6 */
    return RF_ROAD_ISO8608_NCLASS;
}

rf_status rf_spectrum_iso8608_fit(const rf_spectrum *sp, rf_spectrum_iso_fit *fit)
{
    const double n0 = RF_ROAD_ISO8608_N0, edge = pow(2.0, 1.0 / 6.0);
    double lo, hi, dn, sum = 0, sum2 = 0, est[64];
    int b;
    size_t nbands = 0, i;
    if (!sp || !sp->done || !fit) return RF_EINVAL;
    memset(fit, 0, sizeof *fit);
    rf_spectrum_band(sp, &lo, &hi);
    dn = rf_spectrum_dn(sp);
    if (lo < RF_SPECTRUM_ISO_N_LO) lo = RF_SPECTRUM_ISO_N_LO;
    if (hi > RF_SPECTRUM_ISO_N_HI) hi = RF_SPECTRUM_ISO_N_HI;
    fit->n_lo_cpm = fit->n_hi_cpm = NAN;
    /* one-third-octave bands centred on 10^(b/10) cycle/m (ISO 266) */
    for (b = -30; b <= 10 && nbands < sizeof est / sizeof est[0]; b++) {
        double nc = pow(10.0, (double)b / 10.0), a = nc / edge, c = nc * edge, pw, unit;
        if (a < lo || c > hi || (c - a) / dn < RF_SPECTRUM_FIT_MIN_BINS) continue;
        /* measured power over [a, c] (mean of both tracks) and a unit road's */
        pw = 0.5 * (band_mean(sp, a, c, 0) + band_mean(sp, a, c, 1)) * (c - a);
        unit = n0 * n0 * (1.0 / a - 1.0 / c);
        if (!(pw > 0)) continue;
        est[nbands++] = log(pw / unit);
        if (isnan(fit->n_lo_cpm)) fit->n_lo_cpm = a;
        fit->n_hi_cpm = c;
    }
    if (nbands == 0) return RF_EINVAL;
    for (i = 0; i < nbands; i++) sum += est[i];
    sum /= (double)nbands;
    for (i = 0; i < nbands; i++) sum2 += (est[i] - sum) * (est[i] - sum);
    fit->gd_n0 = exp(sum);
    fit->nbands = nbands;
    fit->rms_log_dev = sqrt(sum2 / (double)nbands);
    fit->iso_class = rf_spectrum_iso8608_class_of(fit->gd_n0);
    return RF_OK;
}
