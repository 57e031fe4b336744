/* ridefrf — local polynomial and local rational FRF estimates (method in
 * estimate.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/estimate.h"
#include "ridefrf/fft.h"
#include "ridefrf/linalg.h"
#include "internal.h"

/* Segment length of the band search's averaged spectra. */
#define BAND_SEGMENT 256
#define NPOLY (RF_EST_DEGREE + 1)
/* Largest window and unknowns of either method (two inputs). */
#define MAXWIN (2 * (RF_EST_LRM_HALF_WIDTH > RF_EST_HALF_WIDTH ? RF_EST_LRM_HALF_WIDTH \
                                                            : RF_EST_HALF_WIDTH) + 1)
#define MAXQ (3 * NPOLY + RF_EST_LRM_DEN)
/* Bins by direct sums up to this many multiply-adds (a few tens of ms),
 * beyond by the chirp z-transform, whose FFTs are at most CZT_MAX_FFT long
 * (2^23: two buffers of 128 MiB; longer records go back to direct sums). */
#define DFT_DIRECT_MAX 1.6e7
#define CZT_MAX_FFT ((size_t)1 << 23)

/* X(k) = Σ x[n] e^{−j2πkn/N} for bins k0 .. k0 + nk − 1 (rotating phasors,
 * renormalised every 1024 samples so that the rounding does not grow). */
static void dft_direct(const double *x, size_t ns, size_t k0, size_t nk, double complex *out)
{
    size_t k, n;
    for (k = 0; k < nk; k++) {
        double w = -RF_TWO_PI * (double)(k0 + k) / (double)ns;
        double complex step = CMPLX(cos(w), sin(w)), ph = 1.0, acc = 0;
        for (n = 0; n < ns; n++) {
            acc += x[n] * ph;
            ph *= step;
            if ((n & 1023) == 1023) {
                double a = w * (double)(n + 1);
                ph = CMPLX(cos(a), sin(a));
            }
        }
        out[k] = acc;
    }
}

/* e^{jπ m²/N}, the phase reduced exactly (m² mod 2N in integers). */
static double complex chirp(long long m, size_t ns)
{
    unsigned long long mm = (unsigned long long)(m < 0 ? -m : m), n2 = 2ull * ns;
    double a;
    if (n2 == 0) return 1;
    a = RF_PI * (double)((mm % n2) * (mm % n2) % n2) / (double)ns;
    return CMPLX(cos(a), sin(a));
}

/* The same bins by the chirp z-transform (Bluestein 1970; Rabiner, Schafer and
 * Rader 1969): 2kn = k² + n² − (k − n)², so X(k0 + p) = c*(k0 + p) ·
 * (a ∗ b)(N − 1 + p) with a_n = x_n c*(n), b_i = c(k0 − N + 1 + i), c(m) =
 * e^{jπ m²/N}: one convolution by power-of-two FFTs of M >= 2N + nk − 2.
 * 0 when M would exceed CZT_MAX_FFT or memory is short (then direct). */
static int dft_czt(const double *x, size_t ns, size_t k0, size_t nk, double complex *out)
{
    size_t m = 1, i, need = 2 * ns + nk - 2;
    double complex *a, *b;
    while (m < need) m *= 2;
    if (m > CZT_MAX_FFT) return 0;
    a = calloc(m, sizeof *a);
    b = calloc(m, sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return 0;
    }
    for (i = 0; i < ns; i++) a[i] = x[i] * conj(chirp((long long)i, ns));
    for (i = 0; i < ns + nk - 1; i++) b[i] = chirp((long long)k0 - (long long)ns + 1 + (long long)i, ns);
    rf_fft(a, m, 0);
    rf_fft(b, m, 0);
    for (i = 0; i < m; i++) a[i] *= b[i];
    rf_fft(a, m, 1);
    for (i = 0; i < nk; i++)
        out[i] = conj(chirp((long long)(k0 + i), ns)) * a[ns - 1 + i] / (double)m;
    free(a);
    free(b);
    return 1;
}

static void dft_bins(const double *x, size_t ns, size_t k0, size_t nk, double complex *out)
{
    if ((double)ns * (double)nk > DFT_DIRECT_MAX && dft_czt(x, ns, k0, nk, out)) return;
    dft_direct(x, ns, k0, nk, out);
}

rf_status rf_estimate_band(const double *const *u, size_t ni, size_t ns, double dt_s,
                           double *f_lo_hz, double *f_hi_hz)
{
    double p[BAND_SEGMENT / 2 + 1] = {0}, pmax = 0;
    size_t seg = BAND_SEGMENT, i, s, k, lo = 0, hi = 0;
    double complex X[BAND_SEGMENT / 2 + 1];
    if (!u || ni == 0 || ni > 2 || !(dt_s > 0) || ns < seg || !f_lo_hz || !f_hi_hz)
        return RF_EINVAL;
    for (i = 0; i < ni; i++) {
        double q[BAND_SEGMENT / 2 + 1] = {0}, qmax = 0;
        if (!u[i]) return RF_EINVAL;
        for (s = 0; s + seg <= ns; s += seg / 2) {
            double buf[BAND_SEGMENT], mean = 0;
            for (k = 0; k < seg; k++) mean += u[i][s + k];
            mean /= (double)seg;
            for (k = 0; k < seg; k++)   /* Hann window against leakage */
                buf[k] = (u[i][s + k] - mean) * (0.5 - 0.5 * cos(RF_TWO_PI * (double)k / (double)seg));
            dft_bins(buf, seg, 0, seg / 2 + 1, X);
            for (k = 1; k <= seg / 2; k++) q[k] += creal(X[k] * conj(X[k]));
        }
        for (k = 1; k <= seg / 2; k++) qmax = fmax(qmax, q[k]);
        if (!(qmax > 0)) return RF_EINVAL;
        for (k = 1; k <= seg / 2; k++) p[k] = fmax(p[k], q[k] / qmax);   /* each input counts */
    }
    for (k = 1; k <= seg / 2; k++) pmax = fmax(pmax, p[k]);
    for (k = 1; k <= seg / 2; k++)
        if (p[k] >= RF_EST_BAND_FLOOR * pmax) {
            if (!lo) lo = k;
            hi = k;
        }
    /* a segment bin spans ±1 bin of the Hann window's main lobe */
    *f_lo_hz = (double)(lo > 1 ? lo - 1 : lo) / ((double)seg * dt_s);
    *f_hi_hz = (double)(hi + 1) / ((double)seg * dt_s);
    if (*f_lo_hz <= 0) *f_lo_hz = 1.0 / ((double)ns * dt_s);
    return RF_OK;
}

/* The local fit at every bin of [f_lo, f_hi]: hw bins either side, nden
 * denominator coefficients (0: the local polynomial method). */
static rf_status local_fit(const double *const *u, size_t ni, const double *y, size_t ns,
                           double dt_s, double f_lo_hz, double f_hi_hz, size_t hw, size_t nden,
                           rf_est_bin *out, size_t max, size_t *nbins)
{
    double df;
    size_t k_lo, k_hi, k0, nk, k, i, r, c, nwin = 2 * hw + 1;
    rf_complex *U[2] = {NULL, NULL}, *Y = NULL;
    size_t q = (ni + 1) * NPOLY + nden;
    rf_status st = RF_OK;
    if (!u || ni == 0 || ni > 2 || !y || !out || !nbins || !(dt_s > 0) || ns < 4 * nwin ||
        !(f_lo_hz > 0) || !(f_hi_hz >= f_lo_hz))
        return RF_EINVAL;
    for (i = 0; i < ni; i++)
        if (!u[i]) return RF_EINVAL;
    df = 1.0 / ((double)ns * dt_s);
    k_lo = (size_t)ceil(f_lo_hz / df);
    k_hi = (size_t)floor(f_hi_hz / df);
    if (k_hi >= ns / 2 - hw) k_hi = ns / 2 - hw - 1;
    if (k_lo < hw + 1) k_lo = hw + 1;
    if (k_hi < k_lo) return RF_EINVAL;
    if (k_hi - k_lo + 1 > max) return RF_ERANGE;
    k0 = k_lo - hw;
    nk = k_hi - k_lo + 1 + 2 * hw;
    Y = malloc(nk * sizeof *Y);
    for (i = 0; i < ni; i++) U[i] = malloc(nk * sizeof *U[i]);
    if (!Y || !U[0] || (ni > 1 && !U[1])) { st = RF_ENOMEM; goto out; }
    dft_bins(y, ns, k0, nk, Y);
    for (i = 0; i < ni; i++) dft_bins(u[i], ns, k0, nk, U[i]);
    *nbins = 0;
    for (k = k_lo; k <= k_hi; k++) {
        rf_complex K[MAXWIN][MAXQ], G[MAXQ * MAXQ], b[MAXQ];
        double scale[MAXQ] = {0}, e2 = 0, y2 = 0;
        size_t perm[MAXQ], j = k - k0;
        rf_est_bin *o = &out[(*nbins)++];
        o->f_hz = (double)k * df;
        o->h[0] = o->h[1] = CMPLX(NAN, NAN);
        o->coherence = 0;
        o->cond = 1;
        for (r = 0; r < nwin; r++) {
            double x = ((double)r - (double)hw) / (double)hw, xp = 1;
            size_t s2;
            for (s2 = 0; s2 < NPOLY; s2++, xp *= x) {
                for (i = 0; i < ni; i++) K[r][i * NPOLY + s2] = xp * U[i][j - hw + r];
                K[r][ni * NPOLY + s2] = xp;
            }
            /* Levy's linearisation of Y·(1 + Σ d_s x^s) = N(x)·U + T(x) */
            for (s2 = 0, xp = x; s2 < nden; s2++, xp *= x)
                K[r][(ni + 1) * NPOLY + s2] = -xp * Y[j - hw + r];
        }
        for (c = 0; c < q; c++) {
            double sum = 0;
            for (r = 0; r < nwin; r++) sum += creal(K[r][c] * conj(K[r][c]));
            scale[c] = sum > 0 ? 1 / sqrt(sum) : 0;
        }
        for (c = 0; c < q; c++) {
            rf_complex sum = 0;
            size_t d;
            for (r = 0; r < nwin; r++) sum += conj(K[r][c]) * Y[j - hw + r];
            b[c] = sum * scale[c];
            for (d = 0; d < q; d++) {
                rf_complex g = 0;
                for (r = 0; r < nwin; r++) g += conj(K[r][c]) * K[r][d];
                G[c * q + d] = g * scale[c] * scale[d];
            }
        }
        o->rel_err[0] = o->rel_err[1] = NAN;
        if (rf_linalg_lu_decomp(q, G, perm, NULL) != RF_OK) continue;
        rf_linalg_lu_solve(q, G, perm, 1, b);
        for (c = 0; c < q; c++) b[c] *= scale[c];
        for (r = 0; r < nwin; r++) {
            rf_complex yr = Y[j - hw + r], mdl = 0;
            for (c = 0; c < q; c++) mdl += K[r][c] * b[c];
            e2 += creal((yr - mdl) * conj(yr - mdl));
            y2 += creal(yr * conj(yr));
        }
        for (i = 0; i < ni; i++) {   /* var h_i = σ² [(KᴴK)⁻¹]_ii, σ² = e2/(m − q) */
            rf_complex e[MAXQ] = {0};
            e[i * NPOLY] = 1.0;
            rf_linalg_lu_solve(q, G, perm, 1, e);
            o->h[i] = b[i * NPOLY];   /* at x = 0 the denominator is 1 */
            o->rel_err[i] = sqrt(fabs(creal(e[i * NPOLY])) * e2 / (double)(nwin - q)) *
                            scale[i * NPOLY] / cabs(o->h[i]);
        }
        /* noise per bin e2/(m − q), output power y2/m */
        o->coherence = y2 > 0 ? 1 - (e2 / (double)(nwin - q)) / (y2 / (double)nwin) : 0;
        if (o->coherence < 0) o->coherence = 0;
        if (ni == 2) {
            rf_complex x12 = 0;
            double p1 = 0, p2 = 0, rho;
            for (r = 0; r < nwin; r++) {
                rf_complex a = U[0][j - hw + r], d = U[1][j - hw + r];
                p1 += creal(a * conj(a));
                p2 += creal(d * conj(d));
                x12 += a * conj(d);
            }
            rho = p1 > 0 && p2 > 0 ? cabs(x12) / sqrt(p1 * p2) : 1;
            o->cond = rho < 1 ? (1 + rho) / (1 - rho) : INFINITY;
        }
    }
out:
    free(Y);
    free(U[0]);
    free(U[1]);
    return st;
}

rf_status rf_estimate_lpm(const double *const *u, size_t ni, const double *y, size_t ns,
                          double dt_s, double f_lo_hz, double f_hi_hz, rf_est_bin *out,
                          size_t max, size_t *nbins)
{
    return local_fit(u, ni, y, ns, dt_s, f_lo_hz, f_hi_hz, RF_EST_HALF_WIDTH, 0, out, max,
                     nbins);
}

rf_status rf_estimate_lrm(const double *const *u, size_t ni, const double *y, size_t ns,
                          double dt_s, double f_lo_hz, double f_hi_hz, rf_est_bin *out,
                          size_t max, size_t *nbins)
{
    return local_fit(u, ni, y, ns, dt_s, f_lo_hz, f_hi_hz, RF_EST_LRM_HALF_WIDTH,
                     RF_EST_LRM_DEN, out, max, nbins);
}
