/* ridefrf — modal analysis (see modal.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/linalg.h"
#include "ridefrf/modal.h"
#include "internal.h"

/* Relative shift of λ for inverse iteration: small enough that the shifted
 * dynamic stiffness stays dominated by the mode, large enough that the LU
 * does not hit an exact zero pivot. */
#define RF_MODAL_SHIFT 1e-9
/* A pole whose |Im λ| is below this fraction of |λ| is real (overdamped). */
#define RF_MODAL_REAL_TOL 1e-12

static int by_fn(const void *pa, const void *pb)
{
    const rf_mode *a = pa, *b = pb;
    if (a->fn_hz != b->fn_hz) return a->fn_hz < b->fn_hz ? -1 : 1;
    return (a->zeta < b->zeta) ? -1 : (a->zeta > b->zeta);
}

/* Mode shape: null vector of K + λC + λ²M by two steps of inverse iteration. */
static void shape(const rf_system *s, double complex lam, double complex *v)
{
    size_t n = s->n, i, it, imax = 0;
    double complex a[RF_MAX_DOF * RF_MAX_DOF], l = lam * (1.0 + RF_MODAL_SHIFT);
    size_t perm[RF_MAX_DOF];
    double big = 0;
    for (i = 0; i < n * n; i++) a[i] = s->k[i] + l * s->c[i] + l * l * s->m[i];
    if (rf_linalg_lu_decomp(n, a, perm, NULL) != RF_OK) {
        for (i = 0; i < n; i++) v[i] = CMPLX(NAN, NAN);
        return;
    }
    for (i = 0; i < n; i++) v[i] = 1.0 + 0.1 * (double)i;  /* generic start */
    for (it = 0; it < 3; it++) {
        rf_linalg_lu_solve(n, a, perm, 1, v);
        big = 0;
        for (i = 0; i < n; i++)
            if (cabs(v[i]) > big) { big = cabs(v[i]); imax = i; }
        double complex piv = v[imax];
        for (i = 0; i < n; i++) v[i] /= piv;
    }
}

rf_status rf_modal_analyze(const rf_system *s, int want_shapes,
                           rf_mode *modes, size_t *nmodes)
{
    size_t n, N, i, j, count = 0;
    double a[4 * RF_MAX_DOF * RF_MAX_DOF];
    double complex eig[2 * RF_MAX_DOF];
    double complex mlu[RF_MAX_DOF * RF_MAX_DOF], rhs[RF_MAX_DOF * 2 * RF_MAX_DOF];
    size_t perm[RF_MAX_DOF];
    rf_status st;

    if (!s || !modes || !nmodes || s->n == 0 || s->n > RF_MAX_DOF) return RF_EINVAL;
    n = s->n;
    N = 2 * n;
    /* rhs = [K C]; solve M·[A21 A22] = −[K C] */
    for (i = 0; i < n * n; i++) mlu[i] = s->m[i];
    st = rf_linalg_lu_decomp(n, mlu, perm, NULL);
    if (st != RF_OK) return st;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            rhs[i * N + j] = -s->k[i * n + j];
            rhs[i * N + n + j] = -s->c[i * n + j];
        }
    rf_linalg_lu_solve(n, mlu, perm, N, rhs);
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) {
        a[i * N + n + i] = 1.0;
        for (j = 0; j < N; j++) a[(n + i) * N + j] = creal(rhs[i * N + j]);
    }
    st = rf_linalg_eig_real(N, a, eig);
    if (st != RF_OK) return st;

    for (i = 0; i < N; i++) {
        double complex l = eig[i];
        double mag = cabs(l);
        rf_mode *md;
        int real = fabs(cimag(l)) <= RF_MODAL_REAL_TOL * mag;
        if (!real && cimag(l) < 0) continue;   /* keep one of each pair */
        md = &modes[count++];
        memset(md, 0, sizeof *md);
        md->lambda = real ? CMPLX(creal(l), 0.0) : l;
        md->fn_hz = mag / RF_TWO_PI;
        md->fd_hz = real ? 0.0 : fabs(cimag(l)) / RF_TWO_PI;
        md->zeta = real ? 1.0 : (mag > 0 ? -creal(l) / mag : 0.0);
        if (want_shapes) shape(s, md->lambda, md->shape);
    }
    qsort(modes, count, sizeof *modes, by_fn);
    *nmodes = count;
    return RF_OK;
}
