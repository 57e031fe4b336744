/* Tests for src/core/linalg.c: LU reconstruction and residuals, singular and
 * invalid inputs, eigenvalues against closed forms, an independent Jacobi
 * solver, trace/determinant identities and det(A - lambda I) ~ 0. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "check.h"
#include "ridefrf/linalg.h"

/* C11 CMPLX is missing from some libc/compiler pairs (clang with older
 * glibc); the fallback is exact for the finite and NaN values used here. */
#ifndef CMPLX
#define CMPLX(x, y) ((double complex)((double)(x) + _Complex_I * (double)(y)))
#endif

#define PI 3.14159265358979323846
#define NMAX 16

/* xorshift64* with a fixed seed: same numbers on every platform. */
static uint64_t rng_state = 0x9E3779B97F4A7C15u;
static double urand(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717u) >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

static double cmax_abs_row(size_t n, const double complex *a, size_t i)
{
    double m = 0.0;
    size_t j;
    for (j = 0; j < n; j++) if (cabs(a[i * n + j]) > m) m = cabs(a[i * n + j]);
    return m;
}

/* max over rows of |(P A - L U)_i| / |(P A)_i| (row-wise relative, so the
 * check is meaningful when rows are scaled by very different factors). */
static double lu_recon_err(size_t n, const double complex *a,
                           const double complex *lu, const size_t *perm)
{
    double worst = 0.0;
    size_t i, j, k;
    for (i = 0; i < n; i++) {
        double rowmax = cmax_abs_row(n, a, perm[i]), e = 0.0;
        for (j = 0; j < n; j++) {
            double complex s = 0.0;
            for (k = 0; k <= i && k <= j; k++) {
                double complex l = k == i ? 1.0 : lu[i * n + k];
                s += l * lu[k * n + j];
            }
            if (cabs(s - a[perm[i] * n + j]) > e) e = cabs(s - a[perm[i] * n + j]);
        }
        if (e / rowmax > worst) worst = e / rowmax;
    }
    return worst;
}

static int is_permutation(size_t n, const size_t *perm)
{
    int seen[NMAX * 5] = {0};
    size_t i;
    for (i = 0; i < n; i++) {
        if (perm[i] >= n || seen[perm[i]]) return 0;
        seen[perm[i]] = 1;
    }
    return 1;
}

static void test_lu_random(void)
{
    double complex a[NMAX * NMAX], lu[NMAX * NMAX];
    size_t perm[NMAX], n, i;
    double rc, worst = 0.0;
    for (n = 1; n <= 10; n++) {
        int rep;
        for (rep = 0; rep < 5; rep++) {
            for (i = 0; i < n * n; i++) a[i] = CMPLX(2.385 * urand(), 1.17 * urand());
            memcpy(lu, a, n * n * sizeof *a);
            CHECK(rf_linalg_lu_decomp(n, lu, perm, &rc) == RF_OK);
            CHECK(is_permutation(n, perm));
            CHECK(rc > 0.0 && rc <= 1.0);
            if (lu_recon_err(n, a, lu, perm) > worst) worst = lu_recon_err(n, a, lu, perm);
        }
    }
    CHECK_CLOSE(worst, 0.0, 1e-14, 0.0);
}

/* Complex Hilbert-like matrix 1/(i + j + 1 + 0.37j) with rows scaled by
 * 1e8, 1e-8, ...: scaled pivoting must choose the same pivots as unscaled. */
static void test_lu_illcond(void)
{
    double complex a[NMAX * NMAX], as[NMAX * NMAX], lu[NMAX * NMAX],
        lus[NMAX * NMAX];
    size_t perm[NMAX], perms[NMAX], n = 10, i, j;
    double rc, rcs;
    for (i = 0; i < n; i++) {
        double sc = pow(10.0, i % 2 ? -8.0 : 8.0) * (1.0 + 0.1 * (double)i);
        for (j = 0; j < n; j++) {
            a[i * n + j] = 1.0 / CMPLX((double)(i + j) + 1.0, 0.37);
            as[i * n + j] = sc * a[i * n + j];
        }
    }
    memcpy(lu, a, sizeof a);
    memcpy(lus, as, sizeof as);
    CHECK(rf_linalg_lu_decomp(n, lu, perm, &rc) == RF_OK);
    CHECK(rf_linalg_lu_decomp(n, lus, perms, &rcs) == RF_OK);
    CHECK_CLOSE(lu_recon_err(n, a, lu, perm), 0.0, 1e-13, 0.0);
    CHECK_CLOSE(lu_recon_err(n, as, lus, perms), 0.0, 1e-13, 0.0);
    CHECK(memcmp(perm, perms, n * sizeof *perm) == 0);
    CHECK(rc < 1e-6); /* Hilbert-like: badly conditioned */

    /* Solve with the scaled matrix: x_true known, residual tiny. */
    {
        double complex x[NMAX], b[NMAX];
        double rmax = 0.0, xmax = 0.0;
        for (i = 0; i < n; i++) x[i] = CMPLX(urand(), urand());
        for (i = 0; i < n; i++) {
            b[i] = 0.0;
            for (j = 0; j < n; j++) b[i] += as[i * n + j] * x[j];
        }
        rf_linalg_lu_solve(n, lus, perms, 1, b);
        /* Row-wise backward error: |A x - b|_i / (|A_i| |x|). */
        for (i = 0; i < n; i++) if (cabs(b[i]) > xmax) xmax = cabs(b[i]);
        for (i = 0; i < n; i++) {
            double complex r = 0.0, bi = 0.0;
            for (j = 0; j < n; j++) { r += as[i * n + j] * b[j]; bi += as[i * n + j] * x[j]; }
            r -= bi;
            if (cabs(r) / (cmax_abs_row(n, as, i) * xmax) > rmax)
                rmax = cabs(r) / (cmax_abs_row(n, as, i) * xmax);
        }
        CHECK_CLOSE(rmax, 0.0, 1e-14, 0.0);
    }
}

static void test_lu_solve(void)
{
    enum { NRHS = 3 };
    double complex a[NMAX * NMAX], lu[NMAX * NMAX], b[NMAX * NRHS], x[NMAX * NRHS];
    size_t perm[NMAX], n, i, j, c;
    double worst = 0.0, rc;
    for (n = 1; n <= 12; n++) {
        double anorm = 0.0;
        for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
        for (i = 0; i < n * NRHS; i++) b[i] = x[i] = CMPLX(urand(), 0.5 * urand());
        memcpy(lu, a, n * n * sizeof *a);
        CHECK(rf_linalg_lu_decomp(n, lu, perm, &rc) == RF_OK);
        rf_linalg_lu_solve(n, lu, perm, NRHS, x);
        for (i = 0; i < n; i++) {
            double rs = 0.0;
            for (j = 0; j < n; j++) rs += cabs(a[i * n + j]);
            if (rs > anorm) anorm = rs;
        }
        for (c = 0; c < NRHS; c++) {
            double rmax = 0.0, xmax = 0.0;
            for (i = 0; i < n; i++) {
                double complex r = -b[i * NRHS + c];
                for (j = 0; j < n; j++) r += a[i * n + j] * x[j * NRHS + c];
                if (cabs(r) > rmax) rmax = cabs(r);
                if (cabs(x[i * NRHS + c]) > xmax) xmax = cabs(x[i * NRHS + c]);
            }
            if (rmax / (anorm * xmax) > worst) worst = rmax / (anorm * xmax);
        }
    }
    CHECK_CLOSE(worst, 0.0, 1e-15, 0.0);

    /* Known answer: A = [2.385 1; 0 0.5j], x = [1+j, 2] -> b. */
    {
        double complex a2[4] = {2.385, 1.0, 0.0, CMPLX(0.0, 0.5)};
        double complex b2[2] = {2.385 * CMPLX(1.0, 1.0) + 2.0, CMPLX(0.0, 1.0)};
        size_t p2[2];
        CHECK(rf_linalg_lu_decomp(2, a2, p2, &rc) == RF_OK);
        rf_linalg_lu_solve(2, a2, p2, 1, b2);
        CHECK_CLOSE(creal(b2[0]), 1.0, 1e-15, 0.0);
        CHECK_CLOSE(cimag(b2[0]), 1.0, 1e-15, 0.0);
        CHECK_CLOSE(creal(b2[1]), 2.0, 1e-15, 0.0);
        CHECK_CLOSE(cimag(b2[1]), 0.0, 1e-15, 0.0);
        CHECK_CLOSE(rc, 0.5 / 2.385, 0.0, 1e-15);
    }
}

static void test_lu_errors(void)
{
    static double complex big[(RF_LINALG_MAX_N + 1) * (RF_LINALG_MAX_N + 1)];
    static size_t bigperm[RF_LINALG_MAX_N + 1];
    double complex a[NMAX * NMAX];
    size_t perm[NMAX], n = 5, i;
    double rc = 1.0;

    /* Two identical rows: elimination gives an exactly zero pivot. */
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    for (i = 0; i < n; i++) a[3 * n + i] = a[1 * n + i];
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_ESINGULAR);
    CHECK(rc == 0.0);
    /* A row that is twice another (power-of-two multiple: exact). */
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    for (i = 0; i < n; i++) a[4 * n + i] = 2.0 * a[0 * n + i];
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_ESINGULAR);
    /* Zero row, zero column, zero 1x1. */
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    for (i = 0; i < n; i++) a[2 * n + i] = 0.0;
    CHECK(rf_linalg_lu_decomp(n, a, perm, NULL) == RF_ESINGULAR);
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    for (i = 0; i < n; i++) a[i * n + 2] = 0.0;
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_ESINGULAR);
    CHECK(rc == 0.0);
    a[0] = 0.0;
    CHECK(rf_linalg_lu_decomp(1, a, perm, &rc) == RF_ESINGULAR);

    /* Near-singular: rows differ by 1e-12 relative. */
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    for (i = 0; i < n; i++) a[3 * n + i] = a[1 * n + i] * (1.0 + 1e-12 * urand());
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_OK);
    CHECK(rc < 1e-10 && rc > 0.0);

    /* Invalid arguments. */
    for (i = 0; i < n * n; i++) a[i] = CMPLX(urand(), urand());
    CHECK(rf_linalg_lu_decomp(0, a, perm, &rc) == RF_EINVAL);
    CHECK(rf_linalg_lu_decomp(n, NULL, perm, &rc) == RF_EINVAL);
    CHECK(rf_linalg_lu_decomp(n, a, NULL, &rc) == RF_EINVAL);
    CHECK(rf_linalg_lu_decomp(RF_LINALG_MAX_N + 1, big, bigperm, &rc) == RF_EINVAL);
    a[7] = CMPLX(1.0, NAN);
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_EINVAL);
    a[7] = INFINITY;
    CHECK(rf_linalg_lu_decomp(n, a, perm, &rc) == RF_EINVAL);
    /* lu_solve with bad arguments must not crash or write. */
    a[0] = 3.0;
    rf_linalg_lu_solve(0, a, perm, 1, a);
    rf_linalg_lu_solve(n, NULL, perm, 1, a);
    rf_linalg_lu_solve(n, a, perm, 0, a);
    CHECK(a[0] == 3.0);

    /* Largest allowed order works: diagonally dominant random. */
    {
        size_t N = RF_LINALG_MAX_N, j;
        for (i = 0; i < N; i++)
            for (j = 0; j < N; j++)
                big[i * N + j] = i == j ? CMPLX(10.0, 1.0) : CMPLX(urand(), urand()) * 0.1;
        CHECK(rf_linalg_lu_decomp(N, big, bigperm, &rc) == RF_OK);
    }
}

/* ------------------------------------------------------ eigenvalues ---- */

/* Match computed eigenvalues to expected ones (greedy nearest, each used
 * once); return max |got - want| / max(|want|, floor). */
static double eig_match(size_t n, const double complex *got,
                        const double complex *want, double floor_abs)
{
    int used[5 * NMAX] = {0};
    double worst = 0.0;
    size_t i, j;
    for (i = 0; i < n; i++) {
        size_t best = n;
        double d = INFINITY, den;
        for (j = 0; j < n; j++)
            if (!used[j] && cabs(got[j] - want[i]) < d) { d = cabs(got[j] - want[i]); best = j; }
        if (best == n) return INFINITY;
        used[best] = 1;
        den = cabs(want[i]) > floor_abs ? cabs(want[i]) : floor_abs;
        if (d / den > worst) worst = d / den;
    }
    return worst;
}

/* Conjugate pairs adjacent, positive imaginary part first, exactly conj. */
static int pairs_ok(size_t n, const double complex *e)
{
    size_t i = 0;
    while (i < n) {
        if (cimag(e[i]) == 0.0) { i++; continue; }
        if (cimag(e[i]) < 0.0 || i + 1 >= n || e[i + 1] != conj(e[i])) return 0;
        i += 2;
    }
    return 1;
}

/* rcond_est of A - lambda I at a computed eigenvalue: min|u_ii|/max|u_ii| is
 * a heuristic, observed up to ~5e-13 here for eigenvalues accurate to 1e-15
 * (checked against mpmath); a shift 1e-6 away from an eigenvalue gives
 * about 1e-7, so 1e-11 still separates "singular" from "not". */
#define RCOND_SINGULAR 1e-11

/* rcond_est of the complex matrix A - z I (0 when exactly singular). */
static double shifted_rcond(size_t n, const double *a, double complex z)
{
    double complex m[5 * NMAX * NMAX];
    size_t perm[5 * NMAX], i, j;
    double rc = 0.0;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) m[i * n + j] = a[i * n + j] - (i == j ? z : 0.0);
    if (rf_linalg_lu_decomp(n, m, perm, &rc) != RF_OK) rc = 0.0;
    return rc;
}

/* Largest rcond_est of (A - lambda I) over the eigenvalues: each should be
 * singular to working precision. */
static double worst_shifted_rcond(size_t n, const double *a, const double complex *e)
{
    double worst = 0.0;
    size_t k;
    for (k = 0; k < n; k++)
        if (shifted_rcond(n, a, e[k]) > worst) worst = shifted_rcond(n, a, e[k]);
    return worst;
}

/* Smallest rcond_est of (A - z I) over the shifts z. */
static double best_shifted_rcond(size_t n, const double *a, const double complex *z)
{
    double best = INFINITY;
    size_t k;
    for (k = 0; k < n; k++)
        if (shifted_rcond(n, a, z[k]) < best) best = shifted_rcond(n, a, z[k]);
    return best;
}

static int run_eig(size_t n, const double *a, double complex *e)
{
    double w[5 * NMAX * NMAX];
    memcpy(w, a, n * n * sizeof *a);
    return rf_linalg_eig_real(n, w, e) == RF_OK;
}

static void test_eig_small(void)
{
    double complex e[4], want[4];
    double a[16];

    a[0] = -2.385;
    CHECK(run_eig(1, a, e));
    CHECK(e[0] == -2.385);

    /* Rotation-scaling 2x2: r [cos t, -sin t; sin t, cos t] -> r e^{+-jt}. */
    {
        double r = 1.73, t = 0.617;
        a[0] = r * cos(t); a[1] = -r * sin(t); a[2] = r * sin(t); a[3] = r * cos(t);
        CHECK(run_eig(2, a, e));
        want[0] = r * cexp(CMPLX(0.0, t)); want[1] = conj(want[0]);
        CHECK_CLOSE(eig_match(2, e, want, 0.0), 0.0, 1e-15, 0.0);
        CHECK(pairs_ok(2, e));
    }
    /* Real 2x2 with distinct roots 3.25 and -0.75: [1.25 2; 2 1.25]. */
    a[0] = 1.25; a[1] = 2.0; a[2] = 2.0; a[3] = 1.25;
    CHECK(run_eig(2, a, e));
    want[0] = 3.25; want[1] = -0.75;
    CHECK_CLOSE(eig_match(2, e, want, 0.0), 0.0, 1e-15, 0.0);

    /* 1-DOF damped oscillator: lambda = -zeta wn +- j wn sqrt(1 - zeta^2). */
    {
        double wn = 2.0 * PI * 1.37, zeta = 0.235;
        a[0] = 0.0; a[1] = 1.0; a[2] = -wn * wn; a[3] = -2.0 * zeta * wn;
        CHECK(run_eig(2, a, e));
        want[0] = CMPLX(-zeta * wn, wn * sqrt(1.0 - zeta * zeta));
        want[1] = conj(want[0]);
        CHECK_CLOSE(eig_match(2, e, want, 0.0), 0.0, 1e-14, 0.0);
        CHECK(pairs_ok(2, e));
        /* Undamped: exactly +-j wn. */
        a[3] = 0.0;
        CHECK(run_eig(2, a, e));
        CHECK(creal(e[0]) == 0.0 && creal(e[1]) == 0.0);
        CHECK_CLOSE(fabs(cimag(e[0])), wn, 0.0, 1e-15);
    }
    /* Zero 2x2 and a 3x3 with a zero row. */
    memset(a, 0, sizeof a);
    CHECK(run_eig(2, a, e));
    CHECK(e[0] == 0.0 && e[1] == 0.0);
    {
        double b[9] = {1.5, 2.0, -0.5, 0.0, 0.0, 0.0, 0.25, 3.0, -1.0};
        /* Zero middle row: eigenvalue 0, the others from [1.5 -0.5; 0.25 -1]. */
        double complex e1, e2, w3[3];
        double p = 0.5 * (1.5 + 1.0), q = p * p + (-0.5) * 0.25;
        e1 = 0.25 + sqrt(q); e2 = 0.25 - sqrt(q);
        w3[0] = 0.0; w3[1] = e1; w3[2] = e2;
        CHECK(run_eig(3, b, e));
        CHECK_CLOSE(eig_match(3, e, w3, 1.0), 0.0, 1e-15, 0.0);
    }
    /* Invalid input. */
    CHECK(rf_linalg_eig_real(0, a, e) == RF_EINVAL);
    CHECK(rf_linalg_eig_real(2, NULL, e) == RF_EINVAL);
    CHECK(rf_linalg_eig_real(2, a, NULL) == RF_EINVAL);
    a[3] = NAN;
    CHECK(rf_linalg_eig_real(2, a, e) == RF_EINVAL);
    a[3] = -INFINITY;
    CHECK(rf_linalg_eig_real(2, a, e) == RF_EINVAL);
}

static void test_eig_structured(void)
{
    double a[NMAX * NMAX];
    double complex e[NMAX], want[NMAX];
    size_t n, i, j;

    /* Diagonal with unround entries. */
    n = 7;
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) { a[i * n + i] = 2.385 * (double)i - 5.1; want[i] = a[i * n + i]; }
    CHECK(run_eig(n, a, e));
    CHECK_CLOSE(eig_match(n, e, want, 1.0), 0.0, 1e-15, 0.0);

    /* Upper triangular: eigenvalues are the diagonal. */
    n = 8;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            a[i * n + j] = j < i ? 0.0 : (i == j ? 0.731 * (double)(i + 1) - 2.9 : urand());
    for (i = 0; i < n; i++) want[i] = a[i * n + i];
    CHECK(run_eig(n, a, e));
    CHECK_CLOSE(eig_match(n, e, want, 1.0), 0.0, 1e-12, 0.0);

    /* Companion matrix of prod (z - r_k). */
    {
        double complex roots[6] = {1.5, -2.25, CMPLX(0.5, 1.2), CMPLX(0.5, -1.2),
                                   3.1, CMPLX(-0.8, 0.0)};
        double complex c[7] = {1.0, 0, 0, 0, 0, 0, 0}; /* c[k] coeff of z^k */
        size_t deg = 6, k;
        for (k = 0; k < deg; k++) {
            /* multiply by (z - r_k) */
            for (j = k + 1; j > 0; j--) c[j] = c[j - 1] - roots[k] * c[j];
            c[0] = -roots[k] * c[0];
        }
        memset(a, 0, sizeof a);
        for (j = 0; j < deg; j++) a[0 * deg + j] = -creal(c[deg - 1 - j]);
        for (i = 1; i < deg; i++) a[i * deg + i - 1] = 1.0;
        CHECK(run_eig(deg, a, e));
        CHECK_CLOSE(eig_match(deg, e, roots, 1.0), 0.0, 1e-12, 0.0);
        CHECK(pairs_ok(deg, e));
    }

    /* Cyclic permutation: eigenvalues the n-th roots of unity; plain
     * Francis shifts stall here, exceptional shifts must break the cycle. */
    n = 5;
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) a[i * n + (i + 1) % n] = 1.0;
    for (i = 0; i < n; i++) want[i] = cexp(CMPLX(0.0, 2.0 * PI * (double)i / (double)n));
    CHECK(run_eig(n, a, e));
    CHECK_CLOSE(eig_match(n, e, want, 1.0), 0.0, 1e-13, 0.0);
    CHECK(pairs_ok(n, e));
    n = 6;
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) a[i * n + (i + 1) % n] = 1.0;
    for (i = 0; i < n; i++) want[i] = cexp(CMPLX(0.0, 2.0 * PI * (double)i / (double)n));
    CHECK(run_eig(n, a, e));
    CHECK_CLOSE(eig_match(n, e, want, 1.0), 0.0, 1e-13, 0.0);

    /* Defective: 4x4 Jordan block at 2.385 with one extra entry above. Eigenvalues are perturbed by ~eps^(1/4); their mean is
     * the trace/4 to full precision. */
    n = 4;
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) { a[i * n + i] = 2.385; if (i + 1 < n) a[i * n + i + 1] = 1.0; }
    a[0 * n + 3] = 0.4;
    CHECK(run_eig(n, a, e));
    {
        double complex s = 0.0;
        for (i = 0; i < n; i++) { s += e[i]; CHECK(cabs(e[i] - 2.385) < 1e-3); }
        CHECK_CLOSE(creal(s) / 4.0, 2.385, 0.0, 1e-14);
        CHECK_CLOSE(cimag(s), 0.0, 1e-14, 0.0);
        CHECK(pairs_ok(n, e));
    }

    /* Zero matrix and a matrix with two zero rows. */
    n = 5;
    memset(a, 0, sizeof a);
    CHECK(run_eig(n, a, e));
    for (i = 0; i < n; i++) CHECK(e[i] == 0.0);
    for (i = 0; i < n * n; i++) a[i] = urand();
    for (j = 0; j < n; j++) a[1 * n + j] = a[3 * n + j] = 0.0;
    CHECK(run_eig(n, a, e));
    {
        int zeros = 0;
        for (i = 0; i < n; i++) if (cabs(e[i]) < 1e-14) zeros++;
        CHECK(zeros >= 2);
        CHECK_CLOSE(worst_shifted_rcond(n, a, e), 0.0, RCOND_SINGULAR, 0.0);
    }
}

/* Sum = trace, product = det (from the complex LU), and every eigenvalue
 * makes A - lambda I singular to working precision. */
static void check_random_identities(size_t n, int reps)
{
    double a[NMAX * NMAX];
    double complex e[NMAX], m[NMAX * NMAX];
    size_t perm[NMAX], i, j;
    int rep;
    for (rep = 0; rep < reps; rep++) {
        double trace = 0.0, anorm = 0.0, rc;
        double complex sum = 0.0, prod = 1.0, det = 1.0;
        int sign = 1;
        for (i = 0; i < n * n; i++) a[i] = urand();
        for (i = 0; i < n; i++) trace += a[i * n + i];
        for (i = 0; i < n * n; i++) if (fabs(a[i]) > anorm) anorm = fabs(a[i]);
        CHECK(run_eig(n, a, e));
        CHECK(pairs_ok(n, e));
        for (i = 0; i < n; i++) { sum += e[i]; prod *= e[i]; }
        for (i = 0; i < n * n; i++) m[i] = a[i];
        CHECK(rf_linalg_lu_decomp(n, m, perm, &rc) == RF_OK);
        for (i = 0; i < n; i++) {
            det *= m[i * n + i];
            for (j = i + 1; j < n; j++) if (perm[j] < perm[i]) sign = -sign;
        }
        det *= sign;
        CHECK_CLOSE(creal(sum), trace, 1e-13 * (double)n * anorm, 0.0);
        CHECK_CLOSE(cimag(sum), 0.0, 1e-13 * (double)n * anorm, 0.0);
        CHECK_CLOSE(creal(prod), creal(det), 0.0, 1e-10);
        CHECK_CLOSE(cimag(prod), 0.0, 1e-10 * cabs(det), 0.0);
        CHECK_CLOSE(worst_shifted_rcond(n, a, e), 0.0, RCOND_SINGULAR, 0.0);
    }
}

/* Cyclic Jacobi for a symmetric matrix (independent reference). */
static void jacobi_eig(size_t n, double *s, double *w)
{
    int sweep;
    size_t p, q, k;
    for (sweep = 0; sweep < 100; sweep++) {
        double off = 0.0, diag = 0.0;
        for (p = 0; p < n; p++)
            for (q = 0; q < n; q++) {
                if (p != q) off += s[p * n + q] * s[p * n + q];
                else diag += s[p * n + q] * s[p * n + q];
            }
        if (off <= 1e-32 * diag) break;
        for (p = 0; p < n; p++)
            for (q = p + 1; q < n; q++) {
                double apq = s[p * n + q], theta, t, c, sn;
                if (apq == 0.0) continue;
                theta = (s[q * n + q] - s[p * n + p]) / (2.0 * apq);
                t = copysign(1.0, theta) / (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                sn = t * c;
                for (k = 0; k < n; k++) { /* columns p, q */
                    double kp = s[k * n + p], kq = s[k * n + q];
                    s[k * n + p] = c * kp - sn * kq;
                    s[k * n + q] = sn * kp + c * kq;
                }
                for (k = 0; k < n; k++) { /* rows p, q */
                    double pk = s[p * n + k], qk = s[q * n + k];
                    s[p * n + k] = c * pk - sn * qk;
                    s[q * n + k] = sn * pk + c * qk;
                }
            }
    }
    for (p = 0; p < n; p++) w[p] = s[p * n + p];
}

/* Add spring k between DOF i and j (j == SIZE_MAX: ground) to K (ndof^2). */
static void add_spring(size_t ndof, double *kk, size_t i, size_t j, double k)
{
    kk[i * ndof + i] += k;
    if (j != SIZE_MAX) {
        kk[j * ndof + j] += k;
        kk[i * ndof + j] -= k;
        kk[j * ndof + i] -= k;
    }
}

/* A = [0 I; -M^-1 K, -M^-1 C] for diagonal M. */
static void state_matrix(size_t ndof, const double *mass, const double *kk,
                         const double *cc, double *a)
{
    size_t n = 2 * ndof, i, j;
    memset(a, 0, n * n * sizeof *a);
    for (i = 0; i < ndof; i++) {
        a[i * n + ndof + i] = 1.0;
        for (j = 0; j < ndof; j++) {
            a[(ndof + i) * n + j] = -kk[i * ndof + j] / mass[i];
            a[(ndof + i) * n + ndof + j] = -cc[i * ndof + j] / mass[i];
        }
    }
}

/* Undamped: eigenvalues +-j sqrt(mu), mu the eigenvalues of the symmetric
 * M^-1/2 K M^-1/2, computed by Jacobi. */
static void check_undamped(size_t ndof, const double *mass, const double *kk,
                           double tol_rel)
{
    double s[NMAX * NMAX / 4], mu[NMAX / 2], a[NMAX * NMAX], cc[NMAX * NMAX / 4];
    double complex e[NMAX], want[NMAX];
    size_t n = 2 * ndof, i, j;
    double worst_re = 0.0;
    for (i = 0; i < ndof; i++)
        for (j = 0; j < ndof; j++)
            s[i * ndof + j] = kk[i * ndof + j] / sqrt(mass[i] * mass[j]);
    jacobi_eig(ndof, s, mu);
    for (i = 0; i < ndof; i++) {
        want[2 * i] = CMPLX(0.0, sqrt(mu[i]));
        want[2 * i + 1] = CMPLX(0.0, -sqrt(mu[i]));
    }
    memset(cc, 0, sizeof cc);
    state_matrix(ndof, mass, kk, cc, a);
    CHECK(run_eig(n, a, e));
    CHECK(pairs_ok(n, e));
    CHECK_CLOSE(eig_match(n, e, want, 0.0), 0.0, tol_rel, 0.0);
    for (i = 0; i < n; i++)
        if (fabs(creal(e[i])) / cabs(e[i]) > worst_re) worst_re = fabs(creal(e[i])) / cabs(e[i]);
    CHECK_CLOSE(worst_re, 0.0, tol_rel, 0.0);
}

static void test_eig_vibration(void)
{
    /* Quarter car, undamped: unsprung 40 kg on a 2e5 N/m tyre, sprung 300 kg
     * on a 2e4 N/m spring. Closed form: m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2
     * + k1 k2 = 0. */
    {
        double m1 = 40.0, m2 = 300.0, k1 = 2e5, k2 = 2e4;
        double mass[2] = {m1, m2}, kk[4] = {k1 + k2, -k2, -k2, k2}, cc[4] = {0};
        double a[16], bq = m1 * k2 + m2 * (k1 + k2), disc, w1, w2;
        double complex e[4], want[4];
        size_t i;
        disc = sqrt(bq * bq - 4.0 * m1 * m2 * k1 * k2);
        w2 = sqrt((bq + disc) / (2.0 * m1 * m2));
        w1 = sqrt(2.0 * k1 * k2 / (bq + disc)); /* product form: no cancellation */
        want[0] = CMPLX(0.0, w1); want[1] = CMPLX(0.0, -w1);
        want[2] = CMPLX(0.0, w2); want[3] = CMPLX(0.0, -w2);
        state_matrix(2, mass, kk, cc, a);
        CHECK(run_eig(4, a, e));
        CHECK_CLOSE(eig_match(4, e, want, 0.0), 0.0, 1e-12, 0.0);
        CHECK(pairs_ok(4, e));
        for (i = 0; i < 4; i++) CHECK_CLOSE(creal(e[i]), 0.0, 1e-12 * cabs(e[i]), 0.0);

        /* Damped: 1500 N s/m suspension damper; A - lambda I singular. */
        cc[0] = 1500.0; cc[1] = -1500.0; cc[2] = -1500.0; cc[3] = 1500.0;
        state_matrix(2, mass, kk, cc, a);
        CHECK(run_eig(4, a, e));
        CHECK(pairs_ok(4, e));
        CHECK_CLOSE(worst_shifted_rcond(4, a, e), 0.0, RCOND_SINGULAR, 0.0);
        /* Reference: mpmath eig at 40 digits on the same model. */
        want[0] = CMPLX(-19.133653479544771, 70.542193637182006);
        want[1] = CMPLX(-2.1163465204552286, 7.6102694821486982);
        want[2] = conj(want[0]);
        want[3] = conj(want[1]);
        CHECK_CLOSE(eig_match(4, e, want, 0.0), 0.0, 1e-13, 0.0);
    }

    /* 7-DOF full car (n = 14): body heave, pitch, roll; four wheels. */
    {
        enum { ND = 7 };
        double mass[ND] = {1200.0, 1800.0, 450.0, 40.0, 40.0, 45.0, 45.0};
        double xs[4] = {1.2, 1.2, -1.45, -1.45}, ys[4] = {0.78, -0.78, 0.76, -0.76};
        double ks[4] = {2.1e4, 2.1e4, 1.9e4, 1.9e4}, cs[4] = {1650.0, 1650.0, 1400.0, 1400.0};
        double kk[ND * ND] = {0}, cc[ND * ND] = {0}, a[4 * ND * ND];
        double complex e[2 * ND];
        size_t c, i, j;
        for (c = 0; c < 4; c++) {
            /* spring elongation g . q = z - x theta + y phi - w_c */
            double g[ND] = {0};
            g[0] = 1.0; g[1] = -xs[c]; g[2] = ys[c]; g[3 + c] = -1.0;
            for (i = 0; i < ND; i++)
                for (j = 0; j < ND; j++) {
                    kk[i * ND + j] += ks[c] * g[i] * g[j];
                    cc[i * ND + j] += cs[c] * g[i] * g[j];
                }
            add_spring(ND, kk, 3 + c, SIZE_MAX, 2.0e5); /* tyre */
        }
        check_undamped(ND, mass, kk, 1e-10);
        /* Reference: mpmath eig at 40 digits on the same model (upper
         * half-plane; the conjugates complete the set). */
        static const double ref[ND][2] = {
            {-2.1538406020660038, 7.5507554875238386},
            {-2.5150199745784905, 8.2423626722145947},
            {-3.4674749615852869, 9.4262081759042389},
            {-15.961865605502734, 66.807493097040473},
            {-15.976243084176148, 67.219432317395353},
            {-21.046773817852772, 69.964529420797224},
            {-20.764615287571899, 70.18064166355716}};
        double complex want[2 * ND];
        for (i = 0; i < ND; i++) {
            want[2 * i] = CMPLX(ref[i][0], ref[i][1]);
            want[2 * i + 1] = conj(want[2 * i]);
        }
        state_matrix(ND, mass, kk, cc, a);
        CHECK(run_eig(2 * ND, a, e));
        CHECK(pairs_ok(2 * ND, e));
        CHECK_CLOSE(eig_match(2 * ND, e, want, 0.0), 0.0, 1e-13, 0.0);
        CHECK_CLOSE(worst_shifted_rcond(2 * ND, a, e), 0.0, RCOND_SINGULAR, 0.0);
        {
            double complex sum = 0.0;
            double trace = 0.0;
            for (i = 0; i < 2 * ND; i++) { sum += e[i]; trace += a[i * 2 * ND + i]; }
            CHECK_CLOSE(creal(sum), trace, 0.0, 1e-12);
            CHECK_CLOSE(cimag(sum), 0.0, 1e-12 * fabs(trace), 0.0);
        }
        /* ...and the test discriminates: shifts 1e-6 (relative) off. */
        for (i = 0; i < 2 * ND; i++) e[i] *= 1.0 + 1e-6;
        CHECK(best_shifted_rcond(2 * ND, a, e) > 1000.0 * RCOND_SINGULAR);
    }

    /* 7-mass chain with stiffness ratio 1e4 (2e5 tyre ... 20 N/m) and mass
     * ratio 7.5: small and large frequencies to 1e-10 relative. */
    {
        enum { ND = 7 };
        double mass[ND] = {40.0, 300.0, 40.0, 300.0, 120.0, 40.0, 300.0};
        double ksp[ND] = {2e5, 2e4, 2e5, 20.0, 2e4, 2e5, 2e4};
        double kk[ND * ND] = {0};
        size_t i;
        add_spring(ND, kk, 0, SIZE_MAX, ksp[0]);
        for (i = 1; i < ND; i++) add_spring(ND, kk, i - 1, i, ksp[i]);
        check_undamped(ND, mass, kk, 1e-10);
    }

    /* Undamped chains of 2..7 DOF with random masses and springs. */
    {
        int rep;
        for (rep = 0; rep < 20; rep++) {
            size_t nd = 2 + (size_t)rep % 6, i;
            double mass[7], kk[49] = {0};
            for (i = 0; i < nd; i++) mass[i] = 40.0 * pow(7.5, 0.5 + 0.5 * urand());
            add_spring(nd, kk, 0, SIZE_MAX, 2e5 * pow(10.0, 0.5 * urand()));
            for (i = 1; i < nd; i++) add_spring(nd, kk, i - 1, i, 2e4 * pow(10.0, 1.5 * urand()));
            check_undamped(nd, mass, kk, 1e-10);
        }
    }
}

int main(void)
{
    test_lu_random();
    test_lu_illcond();
    test_lu_solve();
    test_lu_errors();
    test_eig_small();
    test_eig_structured();
    test_eig_vibration();
    check_random_identities(3, 10);
    check_random_identities(8, 10);
    check_random_identities(14, 10);
    return check_summary();
}
