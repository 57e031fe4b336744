/* ridefrf — pieces shared by the diagnosis routes (see diag_util.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/diag_util.h"
#include "internal.h"

double rf_diag_huber(double r)
{
    double a = fabs(r);
    return a <= RF_DIAG_HUBER ? r * r : 2 * RF_DIAG_HUBER * a - RF_DIAG_HUBER * RF_DIAG_HUBER;
}

double rf_diag_wrap_deg(double x)
{
    x = fmod(x, 360.0);
    if (x > 180) x -= 360;
    if (x <= -180) x += 360;
    return x;
}

double rf_diag_quantile(double *v, size_t n, double q)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, rf_cmp_double);
    return v[(size_t)(q * (double)(n - 1) + 0.5)];
}

double rf_diag_second_diff_sigma(const double *r, const size_t *series, size_t n, int wrap,
                                 double *work)
{
    size_t i, k = 0;
    for (i = 1; i + 1 < n; i++) {
        double d;
        if (series[i - 1] != series[i] || series[i + 1] != series[i]) continue;
        if (!isfinite(r[i - 1]) || !isfinite(r[i]) || !isfinite(r[i + 1])) continue;
        d = r[i] - 0.5 * (r[i - 1] + r[i + 1]);
        work[k++] = fabs(wrap ? rf_diag_wrap_deg(d) : d);
    }
    return k ? RF_DIAG_MAD_TO_SIGMA * rf_diag_quantile(work, k, 0.5) / sqrt(1.5) : NAN;
}

double rf_diag_golden(double (*f)(void *ctx, double x), void *ctx, double a, double b,
                      double tol, double *x)
{
    const double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(ctx, x1), f2 = f(ctx, x2);
    while (b - a > tol) {
        if (f1 <= f2) {
            b = x2; x2 = x1; f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(ctx, x1);
        } else {
            a = x1; x1 = x2; f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(ctx, x2);
        }
    }
    *x = f1 <= f2 ? x1 : x2;
    return f1 <= f2 ? f1 : f2;
}

double rf_diag_nelder_mead2(double (*fun)(void *ctx, const double *u), void *ctx, double *u,
                            const double *h, const double *lo, const double *hi, double tol,
                            int max_iter)
{
    double x[3][2], f[3];
    size_t i, j;
    int it;
    for (i = 0; i < 3; i++) {
        x[i][0] = u[0] + (i == 1 ? h[0] : 0);
        x[i][1] = u[1] + (i == 2 ? h[1] : 0);
        for (j = 0; j < 2; j++) x[i][j] = fmin(hi[j], fmax(lo[j], x[i][j]));
        f[i] = fun(ctx, x[i]);
    }
    for (it = 0; it < max_iter; it++) {
        size_t b = 0, w = 0, s;
        for (i = 1; i < 3; i++) {
            if (f[i] < f[b]) b = i;
            if (f[i] > f[w]) w = i;
        }
        s = 3 - b - w;
        if (s == b || s == w) s = (b + 1) % 3 == w ? (b + 2) % 3 : (b + 1) % 3;
        if (fabs(x[w][0] - x[b][0]) < tol && fabs(x[w][1] - x[b][1]) < tol &&
            fabs(x[s][0] - x[b][0]) < tol && fabs(x[s][1] - x[b][1]) < tol)
            break;
        double c[2], r[2], fr;
        for (j = 0; j < 2; j++) {
            c[j] = 0.5 * (x[b][j] + x[s][j]);
            r[j] = fmin(hi[j], fmax(lo[j], 2 * c[j] - x[w][j]));
        }
        fr = fun(ctx, r);
        if (fr < f[b]) {
            double e2[2], fe;
            for (j = 0; j < 2; j++) e2[j] = fmin(hi[j], fmax(lo[j], 3 * c[j] - 2 * x[w][j]));
            fe = fun(ctx, e2);
            if (fe < fr) { memcpy(x[w], e2, sizeof e2); f[w] = fe; }
            else { memcpy(x[w], r, sizeof r); f[w] = fr; }
        } else if (fr < f[s]) {
            memcpy(x[w], r, sizeof r);
            f[w] = fr;
        } else {
            double k[2], fk;
            for (j = 0; j < 2; j++) k[j] = 0.5 * (c[j] + x[w][j]);
            fk = fun(ctx, k);
            if (fk < f[w]) { memcpy(x[w], k, sizeof k); f[w] = fk; }
            else {
                for (i = 0; i < 3; i++)
                    if (i != b) {
                        for (j = 0; j < 2; j++) x[i][j] = 0.5 * (x[i][j] + x[b][j]);
                        f[i] = fun(ctx, x[i]);
                    }
            }
        }
    }
    j = 0;
    for (i = 1; i < 3; i++)
        if (f[i] < f[j]) j = i;
    u[0] = x[j][0];
    u[1] = x[j][1];
    return f[j];
}

int rf_diag_solve(size_t q, double *A, double *b)
{
    size_t i, j, k;
    for (k = 0; k < q; k++) {
        size_t piv = k;
        for (i = k + 1; i < q; i++)
            if (fabs(A[i * q + k]) > fabs(A[piv * q + k])) piv = i;
        if (A[piv * q + k] == 0) return 0;
        if (piv != k) {
            for (j = 0; j < q; j++) { double t = A[k * q + j]; A[k * q + j] = A[piv * q + j]; A[piv * q + j] = t; }
            { double t = b[k]; b[k] = b[piv]; b[piv] = t; }
        }
        for (i = k + 1; i < q; i++) {
            double l = A[i * q + k] / A[k * q + k];
            for (j = k; j < q; j++) A[i * q + j] -= l * A[k * q + j];
            b[i] -= l * b[k];
        }
    }
    for (k = q; k-- > 0;) {
        double s = b[k];
        for (j = k + 1; j < q; j++) s -= A[k * q + j] * b[j];
        b[k] = s / A[k * q + k];
    }
    return 1;
}

void rf_diag_normal_eq(const double *J, const double *r, size_t n, size_t q, double *A,
                       double *rhs)
{
    size_t i, j, k;
    for (i = 0; i < q; i++) {
        double s = 0;
        for (k = 0; k < n; k++) s += J[i * n + k] * r[k];
        rhs[i] = -s;
        for (j = 0; j <= i; j++) {
            double t = 0;
            for (k = 0; k < n; k++) t += J[i * n + k] * J[j * n + k];
            A[i * q + j] = A[j * q + i] = t;
        }
    }
}

double rf_diag_noise_sigma(const double *y, size_t n)
{
    double *d, med;
    size_t k, m = n > 3 ? n - 3 : 0;
    if (!y || m < 8) return 0;
    if (!(d = malloc(m * sizeof *d))) return 0;
    for (k = 0; k < m; k++) d[k] = fabs(y[k + 3] - 3 * y[k + 2] + 3 * y[k + 1] - y[k]);
    qsort(d, m, sizeof *d, rf_cmp_double);
    med = d[m / 2];
    free(d);
    return med / 0.6744897501960817 / sqrt(20.0);
}

double rf_diag_harmonic_loss(const rf_meas_row *r, const rf_rig_harmonics *h, double floor_rel,
                             double mean_rel)
{
    double L = 0, fl = floor_rel * r->amp;
    if (isfinite(r->mean)) L += rf_diag_huber((h->mean - r->mean) / (mean_rel * r->amp));
    if (isfinite(r->h2_amp))
        L += rf_diag_huber(0.5 * log((h->h2_amp * h->h2_amp + fl * fl) /
                                     (r->h2_amp * r->h2_amp + fl * fl)) / RF_DIAG_SIGMA_HARM);
    if (isfinite(r->h3_amp))
        L += rf_diag_huber(0.5 * log((h->h3_amp * h->h3_amp + fl * fl) /
                                     (r->h3_amp * r->h3_amp + fl * fl)) / RF_DIAG_SIGMA_HARM);
    return L;
}

size_t rf_diag_harmonic_terms(const rf_meas_row *r)
{
    return (isfinite(r->mean) ? 1u : 0u) + (isfinite(r->h2_amp) ? 1u : 0u) +
           (isfinite(r->h3_amp) ? 1u : 0u);
}

/* Rayleigh quantile: the 25th percentile of |complex noise| of RMS s is
 * s·sqrt(−ln 0.75). */
#define DIAG_RAYLEIGH_Q25 0.536328
#define DIAG_MIN_FLOOR_REL 1e-6

void rf_diag_harmonic_scatter(const rf_measured *m, const unsigned char *acc, double *floor_rel,
                              double *mean_rel, double *work)
{
    size_t i, nh = 0, nm = 0;
    double *hv = work, *mv = work + 2 * m->n;
    for (i = 0; i < m->n; i++) {
        const rf_meas_row *r = &m->rows[i];
        if (isfinite(r->h2_amp)) hv[nh++] = r->h2_amp / r->amp;
        if (isfinite(r->h3_amp)) hv[nh++] = r->h3_amp / r->amp;
        if (isfinite(r->mean) && acc[r->output]) mv[nm++] = fabs(r->mean / r->amp);
    }
    *floor_rel = nh ? rf_diag_quantile(hv, nh, 0.25) / DIAG_RAYLEIGH_Q25 : DIAG_MIN_FLOOR_REL;
    *mean_rel = nm ? RF_DIAG_MAD_TO_SIGMA * rf_diag_quantile(mv, nm, 0.5) : *floor_rel;
    if (!(*floor_rel >= DIAG_MIN_FLOOR_REL)) *floor_rel = DIAG_MIN_FLOOR_REL;
    if (!(*mean_rel >= DIAG_MIN_FLOOR_REL)) *mean_rel = DIAG_MIN_FLOOR_REL;
}
