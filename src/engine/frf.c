/* ridefrf — frequency response: the workspace, and a dense complex LU per
 * frequency (the reference; frf.h). The batch path that eliminates the
 * wheel blocks and vectorises across frequencies is frf_batch.c. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "ridefrf/frf.h"
#include "ridefrf/linalg.h"
#include "frf_impl.h"
#include "internal.h"

/* Below this reciprocal pivot ratio the solve has lost more than ~12 of the
 * 16 decimal digits, so results are reported as ill-conditioned. */
#define RF_FRF_RCOND_WARN 1e-12
/* The pivot ratio of the LU overestimates the reciprocal condition number,
 * by 400 and more next to an undamped resonance (where the error is
 * eps/rcond); below this ratio the true 1-norm rcond, 1/(‖A‖₁‖A⁻¹‖₁), is
 * computed from the explicit inverse (n <= 7: a few hundred flops) and
 * decides the status instead. */
#define RF_FRF_RCOND_EXACT 1e-6
/* Low-frequency regime: for ω² below RF_FRF_LOWFREQ · max_i K_ii/M_ii the
 * road responses are computed in relative coordinates, x = x0 + ξ with
 * x0 = K⁻¹Kr u the static response and
 *     (K − ω²M + jωC) ξ = ω²M x0 + jω(Cr − C K⁻¹Kr) u,
 * so that travel and tire force, which are O(ω²) differences of O(1)
 * displacements there, keep their digits (direct: relative error
 * eps/(ω² m/k), 1e-7 at 1e-4 Hz for a car). Above it the direct form
 * loses at most ~6 digits less than that bound, i.e. stays below ~1e-10. */
#define RF_FRF_LOWFREQ 1e-6
/* A static gain (or G entry) below this fraction of the sum of its terms'
 * magnitudes is an exact zero (a statically determinate load path: travel
 * and tire force under a rigid lift) blurred by the double rounding of the
 * assembled K and C, amplified by K's condition; a genuine static gain,
 * e.g. the warp of a full car under one wheel, is of the order of its terms. */
#define RF_FRF_STATIC_ZERO 1e-11

static void static_build(rf_frf *w);

rf_frf *rf_frf_alloc(const rf_system *s)
{
    rf_frf *w;
    if (!s || s->n == 0 || s->n > RF_MAX_DOF || s->nw > RF_MAX_WHEEL) return NULL;
    w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->s = *s;
    w->arena = aligned_alloc(64, rf_frf_arena_bytes());
    if (!w->arena) { free(w); return NULL; }
    memset(w->arena, 0, rf_frf_arena_bytes());
    rf_frf_plan_build(w);
    static_build(w);
    return w;
}

void rf_frf_free(rf_frf *w)
{
    if (w) free(w->arena);
    free(w);
}

double rf_frf_rcond(const rf_frf *w) { return w->rcond; }

/* 1/(‖A‖₁‖A⁻¹‖₁) for A = K − ω²M + jωC factored in w->a. */
static double rcond_1norm(const rf_frf *w, double om)
{
    const rf_system *s = &w->s;
    double complex x[RF_MAX_DOF * RF_MAX_DOF];
    double an = 0, xn = 0;
    size_t i, j, n = s->n;
    for (i = 0; i < n * n; i++) x[i] = i % (n + 1) == 0 ? 1.0 : 0.0;
    rf_linalg_lu_solve(n, w->a, w->perm, n, x);
    for (j = 0; j < n; j++) {
        double ca = 0, cx = 0;
        for (i = 0; i < n; i++) {
            size_t k = i * n + j;
            ca += cabs(CMPLX(s->k[k] - om * om * s->m[k], om * s->c[k]));
            cx += cabs(x[k]);
        }
        an = ca > an ? ca : an;
        xn = cx > xn ? cx : xn;
    }
    return isfinite(an * xn) && an * xn > 0 ? 1.0 / (an * xn) : 0.0;
}

/* Factor K − ω²M + jωC into the workspace. RF_EINVAL (ω so large that an
 * entry overflows) is reported as RF_ESINGULAR: no usable factorisation. */
static rf_status factor(rf_frf *w, double om)
{
    const rf_system *s = &w->s;
    size_t i, nn = s->n * s->n;
    rf_status st;
    for (i = 0; i < nn; i++)
        w->a[i] = CMPLX(s->k[i] - om * om * s->m[i], om * s->c[i]);
    st = rf_linalg_lu_decomp(s->n, w->a, w->perm, &w->rcond);
    if (st == RF_EINVAL) st = RF_ESINGULAR;
    if (st == RF_OK && w->rcond < RF_FRF_RCOND_EXACT) w->rcond = rcond_1norm(w, om);
    if (st == RF_OK && w->rcond < RF_FRF_RCOND_WARN) st = RF_EILLCOND;
    return st;
}

/* R = K⁻¹Kr by Gaussian elimination with partial pivoting in long double,
 * G = Cr − C R, and the low-frequency threshold (RF_FRF_LOWFREQ). */
static void static_build(rf_frf *w)
{
    const rf_system *s = &w->s;
    size_t n = s->n, nw = s->nw, i, j, k, p, q;
    long double a[RF_MAX_DOF * RF_MAX_DOF] = {0}, *r = w->r0l, pmin = INFINITY, pmax = 0;
    double kmax = 0;
    w->om2_low = 0;
    for (i = 0; i < n * n; i++) a[i] = s->k[i];
    for (i = 0; i < n * nw; i++) r[i] = s->kr[i];
    for (k = 0; k < n; k++) {
        p = k;
        for (i = k + 1; i < n; i++)
            if (fabsl(a[i * n + k]) > fabsl(a[p * n + k])) p = i;
        if (!(fabsl(a[p * n + k]) > 0)) return;
        for (j = 0; j < n && p != k; j++) {
            long double t = a[k * n + j]; a[k * n + j] = a[p * n + j]; a[p * n + j] = t;
        }
        for (q = 0; q < nw && p != k; q++) {
            long double t = r[k * nw + q]; r[k * nw + q] = r[p * nw + q]; r[p * nw + q] = t;
        }
        for (i = k + 1; i < n; i++) {
            long double l = a[i * n + k] / a[k * n + k];
            for (j = k; j < n; j++) a[i * n + j] -= l * a[k * n + j];
            for (q = 0; q < nw; q++) r[i * nw + q] -= l * r[k * nw + q];
        }
        pmin = fminl(pmin, fabsl(a[k * n + k]));
        pmax = fmaxl(pmax, fabsl(a[k * n + k]));
    }
    if (!(pmin >= RF_FRF_RCOND_EXACT * pmax)) return;   /* K itself near-singular */
    for (k = n; k-- > 0;)
        for (q = 0; q < nw; q++) {
            for (j = k + 1; j < n; j++) r[k * nw + q] -= a[k * n + j] * r[j * nw + q];
            r[k * nw + q] /= a[k * n + k];
        }
    for (i = 0; i < n; i++)
        for (q = 0; q < nw; q++) {
            long double g = s->cr[i * nw + q], t = fabsl(g);
            for (j = 0; j < n; j++) {
                g -= (long double)s->c[i * n + j] * r[j * nw + q];
                t += fabsl((long double)s->c[i * n + j] * r[j * nw + q]);
            }
            w->g0[i * nw + q] = fabsl(g) <= RF_FRF_STATIC_ZERO * t ? 0.0 : (double)g;
            w->r0[i * nw + q] = (double)r[i * nw + q];
            if (!isfinite(w->r0[i * nw + q]) || !isfinite(w->g0[i * nw + q])) return;
        }
    for (i = 0; i < n; i++)
        if (s->m[i * n + i] > 0 && s->k[i * n + i] / s->m[i * n + i] > kmax)
            kmax = s->k[i * n + i] / s->m[i * n + i];
    w->om2_low = RF_FRF_LOWFREQ * kmax;
}

/* ξ = x − x0 for nrhs road-input vectors u (nw-by-nrhs), A factored:
 * A ξ = ω²M x0 + jω G u with x0 = R u (also returned, n-by-nrhs). */
static void rel_solve(rf_frf *w, double om, const double complex *u, size_t nrhs,
                      double complex *x0, double complex *xi)
{
    const rf_system *s = &w->s;
    size_t n = s->n, nw = s->nw, i, j, q, c;
    for (i = 0; i < n; i++)
        for (c = 0; c < nrhs; c++) {
            double complex v = 0;
            for (q = 0; q < nw; q++) v += w->r0[i * nw + q] * u[q * nrhs + c];
            x0[i * nrhs + c] = v;
        }
    for (i = 0; i < n; i++)
        for (c = 0; c < nrhs; c++) {
            double complex v = 0;
            for (j = 0; j < n; j++) v += om * om * s->m[i * n + j] * x0[j * nrhs + c];
            for (q = 0; q < nw; q++) v += CMPLX(0.0, om * w->g0[i * nw + q]) * u[q * nrhs + c];
            xi[i * nrhs + c] = v;
        }
    rf_linalg_lu_solve(n, w->a, w->perm, nrhs, xi);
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
    if (rf_frf_lowfreq(w, om)) {   /* x = R + ξ, column by column */
        double complex u[RF_MAX_WHEEL * RF_MAX_WHEEL], x0[RF_MAX_DOF * RF_MAX_WHEEL];
        for (i = 0; i < s->nw * s->nw; i++) u[i] = i % (s->nw + 1) == 0 ? 1.0 : 0.0;
        rel_solve(w, om, u, s->nw, x0, x);
        for (i = 0; i < n; i++) x[i] += x0[i];
        return st;
    }
    for (i = 0; i < n; i++) x[i] = CMPLX(s->kr[i], om * s->cr[i]);
    rf_linalg_lu_solve(s->n, w->a, w->perm, s->nw, x);
    return st;
}

/* Outputs in relative coordinates: y = (jω)^deriv [Σ_q (Sk_q + jω Sc_q) u_q
 * + (ck + jω cc)·ξ] with the static gains Sk = ck·R + dk, Sc = cc·R + dc
 * summed in long double and taken as 0 where they vanish but for the
 * rounding of the assembly (travel, tire force on determinate suspensions). */
static rf_status eval_rel(const rf_frf *w, const rf_output *outs, size_t nout, double om,
                          const double complex *u, const double complex *xi,
                          double complex *h, rf_status st)
{
    const rf_system *s = &w->s;
    size_t n = s->n, nw = s->nw, i, j, q;
    for (j = 0; j < nout; j++) {
        const rf_output *o = &outs[j];
        double complex y = 0, jw = CMPLX(0.0, om);
        for (q = 0; q < nw; q++) {
            long double sk = o->dk[q], sc = o->dc[q], tk = fabsl(sk), tc = fabsl(sc);
            for (i = 0; i < n; i++) {
                long double r = w->r0l[i * nw + q];
                sk += (long double)o->ck[i] * r;
                sc += (long double)o->cc[i] * r;
                tk += fabsl((long double)o->ck[i] * r);
                tc += fabsl((long double)o->cc[i] * r);
            }
            if (fabsl(sk) <= RF_FRF_STATIC_ZERO * tk) sk = 0;
            if (fabsl(sc) <= RF_FRF_STATIC_ZERO * tc) sc = 0;
            if (sk != 0 || sc != 0) y += CMPLX((double)sk, om * (double)sc) * u[q];
        }
        for (i = 0; i < n; i++)
            if (o->ck[i] != 0 || o->cc[i] != 0) y += CMPLX(o->ck[i], om * o->cc[i]) * xi[i];
        for (i = 0; i < (size_t)o->deriv; i++) y *= jw;
        h[j] = y;
    }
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

    if (rf_input_is_force(in)) {
        st = factor(w, om);
        if (st != RF_ESINGULAR) {
            double fv[RF_MAX_DOF];
            rf_input_force_vector(s, in, fv);
            for (i = 0; i < n; i++) xd[i] = fv[i];
            rf_linalg_lu_solve(n, w->a, w->perm, 1, xd);
        }
    } else if (rf_frf_lowfreq(w, om)) {
        double complex x0[RF_MAX_DOF];
        for (q = 0; q < nw; q++)
            if (in->active[q]) u[q] = cexp(CMPLX(0.0, -om * in->delay_s[q]));
        st = factor(w, om);
        if (st != RF_ESINGULAR) {
            rel_solve(w, om, u, 1, x0, xd);
            return eval_rel(w, outs, nout, om, u, xd, h, st);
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
