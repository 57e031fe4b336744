/* ridefrf — frequency response by a dense complex LU per frequency. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "internal.h"

/* Below this reciprocal pivot ratio the solve has lost more than ~12 of the
 * 16 decimal digits, so results are reported as ill-conditioned. */
#define RF_FRF_RCOND_WARN 1e-12

struct rf_frf {
    rf_system s;
    double complex a[RF_MAX_DOF * RF_MAX_DOF];
    double complex x[RF_MAX_DOF * RF_MAX_WHEEL];
    size_t perm[RF_MAX_DOF];
    double rcond;
};

rf_frf *rf_frf_alloc(const rf_system *s)
{
    rf_frf *w;
    if (!s || s->n == 0 || s->n > RF_MAX_DOF || s->nw > RF_MAX_WHEEL) return NULL;
    w = calloc(1, sizeof *w);
    if (w) w->s = *s;
    return w;
}

void rf_frf_free(rf_frf *w) { free(w); }

double rf_frf_rcond(const rf_frf *w) { return w->rcond; }

/* Factor K − ω²M + jωC into the workspace. */
static rf_status factor(rf_frf *w, double om)
{
    const rf_system *s = &w->s;
    size_t i, nn = s->n * s->n;
    rf_status st;
    for (i = 0; i < nn; i++)
        w->a[i] = CMPLX(s->k[i] - om * om * s->m[i], om * s->c[i]);
    st = rf_linalg_lu_decomp(s->n, w->a, w->perm, &w->rcond);
    if (st == RF_OK && w->rcond < RF_FRF_RCOND_WARN) st = RF_EILLCOND;
    return st;
}

rf_status rf_frf_dofs(rf_frf *w, double f_hz, double complex *x)
{
    const rf_system *s = &w->s;
    double om = RF_TWO_PI * f_hz;
    size_t i, n = s->n * s->nw;
    rf_status st = factor(w, om);
    if (st == RF_ESINGULAR) {
        for (i = 0; i < n; i++) x[i] = CMPLX(NAN, NAN);
        return st;
    }
    for (i = 0; i < n; i++) x[i] = CMPLX(s->kr[i], om * s->cr[i]);
    rf_linalg_lu_solve(s->n, w->a, w->perm, s->nw, x);
    return st;
}

rf_status rf_frf_eval(rf_frf *w, const rf_input *in, const rf_output *outs,
                      size_t nout, double f_hz, double complex *h)
{
    const rf_system *s = &w->s;
    double om = RF_TWO_PI * f_hz;
    double complex u[RF_MAX_WHEEL] = {0}, xd[RF_MAX_DOF] = {0};
    size_t i, j, q, n = s->n, nw = s->nw;
    rf_status st;

    if (in->force_dof >= 0) {
        st = factor(w, om);
        if (st != RF_ESINGULAR) {
            xd[in->force_dof] = 1.0;
            rf_linalg_lu_solve(n, w->a, w->perm, 1, xd);
        }
    } else {
        st = rf_frf_dofs(w, f_hz, w->x);
        for (q = 0; q < nw; q++)
            if (in->active[q]) u[q] = cexp(CMPLX(0.0, -om * in->delay_s[q]));
        for (i = 0; i < n; i++)
            for (q = 0; q < nw; q++) xd[i] += w->x[i * nw + q] * u[q];
    }
    for (j = 0; j < nout; j++) {
        const rf_output *o = &outs[j];
        double complex y = 0, jw = CMPLX(0.0, om);
        if (st == RF_ESINGULAR) { h[j] = CMPLX(NAN, NAN); continue; }
        for (i = 0; i < n; i++)
            if (o->ck[i] != 0 || o->cc[i] != 0) y += CMPLX(o->ck[i], om * o->cc[i]) * xd[i];
        for (q = 0; q < nw; q++)
            if (o->dk[q] != 0 || o->dc[q] != 0) y += CMPLX(o->dk[q], om * o->dc[q]) * u[q];
        for (i = 0; i < (size_t)o->deriv; i++) y *= jw;
        h[j] = y;
    }
    return st;
}
