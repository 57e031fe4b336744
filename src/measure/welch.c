/* ridefrf — windowed H1 and H2 estimates with coherence (method in welch.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/fft.h"
#include "ridefrf/welch.h"
#include "internal.h"

size_t rf_welch_segment(size_t ns)
{
    size_t m = RF_WELCH_MIN_SEG;
    if (ns < 8 * RF_WELCH_MIN_SEG) return 0;
    while (2 * m <= ns / 8 && 2 * m <= RF_WELCH_MAX_SEG) m *= 2;
    return m;
}

/* Accumulated spectra of one bin: G[a][b] = Σ conj(X_a) X_b over the
 * channels u1, (u2,) y. */
typedef struct {
    double complex g[3][3];
} spec;

rf_status rf_welch_frf(const double *const *u, size_t ni, const double *y, size_t ns,
                       double dt_s, size_t seg, rf_welch_kind kind, double f_lo_hz,
                       double f_hi_hz, rf_welch_bin *out, size_t max, size_t *nbins)
{
    const double *ch[3];
    double complex *buf = NULL;
    double *win = NULL, df;
    spec *sp = NULL;
    size_t nc = ni + 1, k_lo, k_hi, nk, s0, k, a, b, c, nd = 0, i;
    rf_status st = RF_OK;
    if (!u || ni == 0 || ni > 2 || !y || !out || !nbins || !(dt_s > 0) ||
        seg < RF_WELCH_MIN_SEG || seg > RF_WELCH_MAX_SEG || (seg & (seg - 1)) != 0 ||
        ns < seg || (ns - seg) / (seg / 2) + 1 < RF_WELCH_MIN_AVG || !(f_lo_hz >= 0) ||
        !(f_hi_hz >= f_lo_hz) || (kind != RF_WELCH_H1 && kind != RF_WELCH_H2) ||
        (kind == RF_WELCH_H2 && ni != 1))
        return RF_EINVAL;
    for (i = 0; i < ni; i++)
        if (!u[i]) return RF_EINVAL;
    df = 1.0 / ((double)seg * dt_s);
    k_lo = (size_t)fmax(ceil(f_lo_hz / df), 1);
    k_hi = (size_t)fmin(floor(f_hi_hz / df), (double)(seg / 2 - 1));
    if (k_hi < k_lo) return RF_EINVAL;
    nk = k_hi - k_lo + 1;
    if (nk > max) return RF_ERANGE;
    for (i = 0; i < ni; i++) ch[i] = u[i];
    ch[ni] = y;
    buf = malloc(nc * seg * sizeof *buf);
    win = malloc(seg * sizeof *win);
    sp = calloc(nk, sizeof *sp);
    if (!buf || !win || !sp) { st = RF_ENOMEM; goto out; }
    for (k = 0; k < seg; k++) win[k] = 0.5 - 0.5 * cos(RF_TWO_PI * (double)k / (double)seg);
    for (s0 = 0; s0 + seg <= ns; s0 += seg / 2, nd++) {
        for (c = 0; c < nc; c++) {
            double complex *x = buf + c * seg;
            double mean = 0;
            for (k = 0; k < seg; k++) mean += ch[c][s0 + k];
            mean /= (double)seg;
            for (k = 0; k < seg; k++) x[k] = (ch[c][s0 + k] - mean) * win[k];
            rf_fft(x, seg, 0);
        }
        for (k = 0; k < nk; k++)
            for (a = 0; a < nc; a++)
                for (b = 0; b < nc; b++)
                    sp[k].g[a][b] += conj(buf[a * seg + k_lo + k]) * buf[b * seg + k_lo + k];
    }
    for (k = 0; k < nk; k++) {
        rf_welch_bin *o = &out[k];
        const spec *q = &sp[k];
        double gyy = creal(q->g[ni][ni]);
        o->f_hz = (double)(k_lo + k) * df;
        o->h[0] = o->h[1] = CMPLX(NAN, NAN);
        o->rel_err[0] = o->rel_err[1] = NAN;
        o->partial[0] = o->partial[1] = NAN;
        o->coherence = 0;
        o->cond = 1;
        if (ni == 1) {
            double guu = creal(q->g[0][0]), g2;
            double complex guy = q->g[0][1];
            if (!(guu > 0) || !(gyy > 0)) continue;
            g2 = creal(guy * conj(guy)) / (guu * gyy);
            if (g2 > 1) g2 = 1;
            o->h[0] = kind == RF_WELCH_H1 ? guy / guu : gyy / conj(guy);
            o->coherence = o->partial[0] = g2;
            o->rel_err[0] = g2 > 0 ? sqrt((1 - g2) / (2 * (double)nd * g2)) : INFINITY;
        } else {
            double g11 = creal(q->g[0][0]), g22 = creal(q->g[1][1]), det, gnn;
            double complex g12 = q->g[0][1], g1y = q->g[0][2], g2y = q->g[1][2];
            if (!(g11 > 0) || !(g22 > 0) || !(gyy > 0)) continue;
            det = g11 * g22 - creal(g12 * conj(g12));
            {   /* of G_uu scaled to unit diagonal (the inputs' units do not count):
                 * eigenvalues 1 ± |ρ|, ρ = G_12 / √(G_11 G_22) */
                double rho = fmin(cabs(g12) / sqrt(g11 * g22), 1);
                o->cond = rho < 1 ? (1 + rho) / (1 - rho) : INFINITY;
            }
            if (!(det > 1e-14 * g11 * g22)) continue;   /* collinear: no separation */
            /* Y ≈ H1 U1 + H2 U2: normal equations G_uu h = G_uy (G_ij = Σ conj(U_i) U_j) */
            o->h[0] = (g22 * g1y - g12 * g2y) / det;
            o->h[1] = (g11 * g2y - conj(g12) * g1y) / det;
            gnn = gyy - creal(conj(o->h[0]) * g1y + conj(o->h[1]) * g2y);
            o->coherence = fmin(fmax(1 - gnn / gyy, 0), 1);
            for (i = 0; i < 2; i++) {
                size_t j = 1 - i;
                double gjj = creal(q->g[j][j]);
                double gii_j = creal(q->g[i][i]) - creal(q->g[i][j] * q->g[j][i]) / gjj;
                double gyy_j = gyy - creal(q->g[2][j] * q->g[j][2]) / gjj;
                double complex giy_j = q->g[i][2] - q->g[i][j] * q->g[j][2] / gjj;
                double p = gii_j > 0 && gyy_j > 0 ? creal(giy_j * conj(giy_j)) / (gii_j * gyy_j) : 0;
                o->partial[i] = fmin(p, 1);
                /* least squares: var h_i = σ² [G_uu⁻¹]_ii = σ² / G_ii·j, σ² = G_nn/(n_d − 2) */
                o->rel_err[i] = gii_j > 0 && nd > 2 && cabs(o->h[i]) > 0
                                    ? sqrt(fmax(gnn, 0) / (2 * (double)(nd - 2) * gii_j)) /
                                          cabs(o->h[i])
                                    : INFINITY;
            }
        }
    }
    *nbins = nk;
out:
    free(buf);
    free(win);
    free(sp);
    return st;
}
