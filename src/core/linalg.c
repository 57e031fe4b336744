/* ridefrf — complex LU with scaled partial pivoting, real eigenvalues by
 * balancing, Householder Hessenberg reduction and Francis double-shift QR.
 * References: Golub & Van Loan, Matrix Computations, 4th ed., 3.4, 7.4, 7.5;
 * Parlett & Reinsch, Numer. Math. 13 (1969) for balancing; the deflation test
 * of Ahues & Tisseur (LAPACK Working Note 122) as used by LAPACK dlahqr. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include "ridefrf/linalg.h"
#include "internal.h"


/* ---------------------------------------------------------------- LU ---- */

rf_status rf_linalg_lu_decomp(size_t n, double complex *a, size_t *perm,
                              double *rcond_est)
{
    double scale[RF_LINALG_MAX_N];
    double umin, umax;
    size_t i, j, k;

    if (rcond_est) *rcond_est = 0.0;
    if (n == 0 || n > RF_LINALG_MAX_N || !a || !perm) return RF_EINVAL;
    for (i = 0; i < n * n; i++)
        if (!isfinite(creal(a[i])) || !isfinite(cimag(a[i]))) return RF_EINVAL;

    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (j = 0; j < n; j++) {
            double m = cabs(a[i * n + j]);
            if (m > s) s = m;
        }
        scale[i] = s;
        perm[i] = i;
    }

    for (k = 0; k < n; k++) {
        double best = 0.0;
        size_t p = k;
        double complex piv;
        for (i = k; i < n; i++) {
            /* A zero original row stays zero under elimination: skip it. */
            double r;
            if (scale[i] == 0.0) continue;
            r = cabs(a[i * n + k]) / scale[i];
            if (r > best) { best = r; p = i; }
        }
        if (best == 0.0) return RF_ESINGULAR;
        if (p != k) {
            double ts = scale[k];
            size_t tp = perm[k];
            for (j = 0; j < n; j++) {
                double complex t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
            scale[k] = scale[p]; scale[p] = ts;
            perm[k] = perm[p]; perm[p] = tp;
        }
        piv = a[k * n + k];
        for (i = k + 1; i < n; i++) {
            double complex l = a[i * n + k];
            if (l == 0.0) continue;
            l /= piv;
            a[i * n + k] = l;
            for (j = k + 1; j < n; j++) a[i * n + j] -= l * a[k * n + j];
        }
    }

    umin = umax = cabs(a[0]);
    for (k = 1; k < n; k++) {
        double u = cabs(a[k * n + k]);
        if (u < umin) umin = u;
        if (u > umax) umax = u;
    }
    if (rcond_est) *rcond_est = umin / umax;
    return RF_OK;
}

void rf_linalg_lu_solve(size_t n, const double complex *lu, const size_t *perm,
                        size_t nrhs, double complex *b)
{
    double complex x[RF_LINALG_MAX_N];
    size_t c, i, j;

    if (n == 0 || n > RF_LINALG_MAX_N || nrhs == 0 || !lu || !perm || !b) return;
    for (c = 0; c < nrhs; c++) {
        for (i = 0; i < n; i++) x[i] = b[perm[i] * nrhs + c];
        for (i = 1; i < n; i++) {
            double complex s = x[i];
            for (j = 0; j < i; j++) s -= lu[i * n + j] * x[j];
            x[i] = s;
        }
        for (i = n; i-- > 0;) {
            double complex s = x[i];
            for (j = i + 1; j < n; j++) s -= lu[i * n + j] * x[j];
            x[i] = s / lu[i * n + i];
        }
        for (i = 0; i < n; i++) b[i * nrhs + c] = x[i];
    }
}

/* ------------------------------------------------------- eigenvalues ---- */

/* Balancing scales by powers of this radix, so it introduces no rounding. */
#define BALANCE_RADIX 2.0
/* A balancing sweep that reduces no row+column norm below this fraction of
 * its old value ends the iteration (Parlett & Reinsch's 0.95). */
#define BALANCE_GAIN 0.95
/* Safety cap on balancing sweeps; each sweep only moves norms by factors of
 * the radix, so real matrices converge in a handful. */
#define BALANCE_MAX_SWEEPS 100
/* Every this many iterations without deflation, use an exceptional shift to
 * break cycles (e.g. permutation matrices, where the Francis shift stalls). */
#define QR_EXCEPTIONAL_EVERY 10
/* Exceptional shift: eigenvalues of [h h12; s h] with h = H_nn +
 * EXC_DIAG*s, h12 = EXC_OFF*s, s = |H_n,n-1| + |H_n-1,n-2| (LAPACK dlahqr). */
#define QR_EXC_DIAG 0.75
#define QR_EXC_OFF (-0.4375)

#define H(i, j) h[(i) * n + (j)]

/* Parlett-Reinsch balancing of the off-diagonal row and column 1-norms by a
 * diagonal similarity with power-of-two entries; eigenvalues are unchanged. */
static void balance(size_t n, double *h)
{
    int sweep, changed = 1;
    for (sweep = 0; changed && sweep < BALANCE_MAX_SWEEPS; sweep++) {
        size_t i, j;
        changed = 0;
        for (i = 0; i < n; i++) {
            double c = 0.0, r = 0.0, f = 1.0, g, s;
            for (j = 0; j < n; j++) {
                if (j == i) continue;
                c += fabs(H(j, i));
                r += fabs(H(i, j));
            }
            if (c == 0.0 || r == 0.0) continue;
            s = c + r;
            g = r / BALANCE_RADIX;
            while (c < g) { f *= BALANCE_RADIX; c *= BALANCE_RADIX * BALANCE_RADIX; }
            g = r * BALANCE_RADIX;
            while (c >= g) { f /= BALANCE_RADIX; c /= BALANCE_RADIX * BALANCE_RADIX; }
            if ((c + r) / f < BALANCE_GAIN * s) {
                changed = 1;
                for (j = 0; j < n; j++) H(i, j) /= f;
                for (j = 0; j < n; j++) H(j, i) *= f;
            }
        }
    }
}

/* Householder vector for x (m entries, stride apart; overwritten by v):
 * (I - beta v v^T) x = alpha e1. Returns beta; 0 means x is already zero and
 * P = I. v is scaled by 1/max|x_i| against overflow, which leaves P as is. */
static double house(size_t m, double *v, size_t stride, double *alpha)
{
    double xmax = 0.0, nrm = 0.0;
    size_t i;
    for (i = 0; i < m; i++)
        if (fabs(v[i * stride]) > xmax) xmax = fabs(v[i * stride]);
    if (xmax == 0.0) { *alpha = 0.0; return 0.0; }
    for (i = 0; i < m; i++) {
        v[i * stride] /= xmax;
        nrm += v[i * stride] * v[i * stride];
    }
    nrm = copysign(sqrt(nrm), v[0]);
    *alpha = -nrm * xmax;
    v[0] += nrm;
    /* v^T v = 2 |x| (|x| + |x_0|) in scaled units, so beta = 2 / v^T v. */
    return 1.0 / (nrm * v[0]);
}

/* Golub & Van Loan 7.4.2: Hessenberg form by Householder similarities.
 * The reflector for column k is built in place in H(k+1.., k), which it is
 * about to zero, so no workspace is needed. */
static void hessenberg(size_t n, double *h)
{
    size_t i, j, k, m;
    for (k = 0; k + 2 < n; k++) {
        double *v = &H(k + 1, k);
        double beta, alpha;
        m = n - k - 1;
        beta = house(m, v, n, &alpha);
        if (beta == 0.0) continue;
        for (j = k + 1; j < n; j++) {
            double s = 0.0;
            for (i = 0; i < m; i++) s += v[i * n] * H(k + 1 + i, j);
            s *= beta;
            for (i = 0; i < m; i++) H(k + 1 + i, j) -= s * v[i * n];
        }
        for (i = 0; i < n; i++) {
            double s = 0.0;
            for (j = 0; j < m; j++) s += H(i, k + 1 + j) * v[j * n];
            s *= beta;
            for (j = 0; j < m; j++) H(i, k + 1 + j) -= s * v[j * n];
        }
        H(k + 1, k) = alpha;
        for (i = 1; i < m; i++) H(k + 1 + i, k) = 0.0;
    }
}

/* Apply I - beta v v^T (v of length m at rows r..r+m-1) from the left to
 * columns c0..c1, and from the right (columns r..r+m-1) to rows r0..r1. */
static void reflect(size_t n, double *h, const double *v, size_t m, double beta,
                    size_t r, size_t c0, size_t c1, size_t r0, size_t r1)
{
    size_t i, j, q;
    for (j = c0; j <= c1; j++) {
        double s = 0.0;
        for (q = 0; q < m; q++) s += v[q] * H(r + q, j);
        s *= beta;
        for (q = 0; q < m; q++) H(r + q, j) -= s * v[q];
    }
    for (i = r0; i <= r1; i++) {
        double s = 0.0;
        for (q = 0; q < m; q++) s += H(i, r + q) * v[q];
        s *= beta;
        for (q = 0; q < m; q++) H(i, r + q) -= s * v[q];
    }
}

/* One Francis double-shift step (Golub & Van Loan 7.5.1) on the unreduced
 * Hessenberg block rows/columns lo..hi (hi - lo >= 2), with shifts the roots
 * of z^2 - tr z + det. Only the block is updated: for eigenvalues alone the
 * coupling to the rest of the matrix is irrelevant. */
static void francis_step(size_t n, double *h, size_t lo, size_t hi,
                         double tr, double det)
{
    double v[3], beta, alpha;
    size_t k;

    /* First column of (H - s1 I)(H - s2 I). */
    v[0] = H(lo, lo) * H(lo, lo) + H(lo, lo + 1) * H(lo + 1, lo)
           - tr * H(lo, lo) + det;
    v[1] = H(lo + 1, lo) * (H(lo, lo) + H(lo + 1, lo + 1) - tr);
    v[2] = H(lo + 1, lo) * H(lo + 2, lo + 1);

    for (k = lo; k + 2 <= hi; k++) {
        beta = house(3, v, 1, &alpha);
        if (beta != 0.0) {
            size_t rmax = k + 3 < hi ? k + 3 : hi;
            reflect(n, h, v, 3, beta, k, k, hi, lo, rmax);
            if (k > lo) {
                /* The reflector maps the bulge column k-1 to alpha e1. */
                H(k, k - 1) = alpha;
                H(k + 1, k - 1) = 0.0;
                H(k + 2, k - 1) = 0.0;
            }
        }
        v[0] = H(k + 1, k);
        v[1] = H(k + 2, k);
        v[2] = k + 3 <= hi ? H(k + 3, k) : 0.0;
    }
    /* Final 2-by-2 reflector chasing the bulge off the bottom. */
    k = hi - 1;
    beta = house(2, v, 1, &alpha);
    if (beta != 0.0) {
        reflect(n, h, v, 2, beta, k, k, hi, lo, hi);
        H(k, k - 1) = alpha;
        H(k + 1, k - 1) = 0.0;
    }
}

/* Eigenvalues of the real 2-by-2 block [a b; c d], stably:
 * lambda = (a+d)/2 +- sqrt(((a-d)/2)^2 + bc), the second real root from the
 * product ad - bc to avoid cancellation. */
static void eig2(double a, double b, double c, double d,
                 double complex *e1, double complex *e2)
{
    double p = 0.5 * (a - d);
    double bc = b * c;
    double q = p * p + bc;
    if (q >= 0.0) {
        double z = p + copysign(sqrt(q), p);
        *e1 = d + z;
        *e2 = z != 0.0 ? d - bc / z : d;
    } else {
        double re = d + p, im = sqrt(-q);
        *e1 = CMPLX(re, im);
        *e2 = CMPLX(re, -im);
    }
}

/* Is the subdiagonal H(k, k-1) negligible (k > lo)? Golub & Van Loan 7.5.1
 * test |h_k,k-1| <= eps (|h_kk| + |h_k-1,k-1|), refined as in LAPACK dlahqr
 * (Ahues & Tisseur) so that graded matrices keep their small eigenvalues. */
static int negligible(size_t n, const double *h, size_t lo, size_t hi, size_t k)
{
    const double ulp = DBL_EPSILON, smlnum = DBL_MIN / DBL_EPSILON;
    double sub = fabs(H(k, k - 1));
    double tst = fabs(H(k - 1, k - 1)) + fabs(H(k, k));
    if (sub <= smlnum) return 1;
    if (tst == 0.0) {
        if (k >= lo + 2) tst += fabs(H(k - 1, k - 2));
        if (k + 1 <= hi) tst += fabs(H(k + 1, k));
    }
    if (sub <= ulp * tst) {
        double sup = fabs(H(k - 1, k));
        double ab = sub > sup ? sub : sup, ba = sub > sup ? sup : sub;
        double dd = fabs(H(k - 1, k - 1) - H(k, k)), hkk = fabs(H(k, k));
        double aa = hkk > dd ? hkk : dd, bb = hkk > dd ? dd : hkk;
        double s = aa + ab;
        double rhs = ulp * (bb * (aa / s));
        if (rhs < smlnum) rhs = smlnum;
        if (ba * (ab / s) <= rhs) return 1;
    }
    return 0;
}

rf_status rf_linalg_eig_real(size_t n, double *h, double complex *eig)
{
    size_t i, lo, hi;
    int its;

    if (n == 0 || !h || !eig || n > SIZE_MAX / n) return RF_EINVAL;
    for (i = 0; i < n * n; i++) if (!isfinite(h[i])) return RF_EINVAL;

    balance(n, h);
    hessenberg(n, h);

    hi = n - 1;
    its = 0;
    for (;;) {
        /* Find the top lo of the unreduced block ending at row hi. */
        for (lo = hi; lo > 0; lo--) {
            if (negligible(n, h, 0, hi, lo)) { H(lo, lo - 1) = 0.0; break; }
        }
        if (lo == hi) {
            eig[hi] = H(hi, hi);
            if (hi == 0) break;
            hi--;
            its = 0;
            continue;
        }
        if (lo + 1 == hi) {
            eig2(H(hi - 1, hi - 1), H(hi - 1, hi), H(hi, hi - 1), H(hi, hi),
                 &eig[hi - 1], &eig[hi]);
            if (hi < 2) break;
            hi -= 2;
            its = 0;
            continue;
        }
        if (its >= RF_LINALG_QR_MAX_ITER) {
            for (i = 0; i <= hi; i++) eig[i] = CMPLX(NAN, NAN);
            return RF_ENOCONV;
        }
        its++;
        if (its % QR_EXCEPTIONAL_EVERY == 0) {
            double s = fabs(H(hi, hi - 1)) + fabs(H(hi - 1, hi - 2));
            double d = H(hi, hi) + QR_EXC_DIAG * s;
            francis_step(n, h, lo, hi, 2.0 * d, d * d - QR_EXC_OFF * s * s);
        } else {
            double a = H(hi - 1, hi - 1), b = H(hi - 1, hi);
            double c = H(hi, hi - 1), d = H(hi, hi);
            francis_step(n, h, lo, hi, a + d, a * d - b * c);
        }
    }
    return RF_OK;
}
