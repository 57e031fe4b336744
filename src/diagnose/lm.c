/* ridefrf — the Levenberg–Marquardt driver of the record fits (see lm.h). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "diagnose/diag_util.h"
#include "diagnose/lm.h"

#define LAMBDA0 1e-3
#define LAMBDA_MIN 1e-9

double rf_lm_run(const rf_lm_problem *p, double *th, size_t *iters, int *conv, rf_status *st)
{
    size_t n = p->n, q = p->q, i, it;
    double lambda = LAMBDA0, loss = INFINITY;
    double *J, *r0, *A, *A2, *rhs, *d, *t2;
    *conv = 1;
    if ((*st = p->loss(p->ctx, th, &loss)) != RF_OK) return INFINITY;
    if (q == 0) return loss;
    J = calloc((n ? n : 1) * q, sizeof *J);
    r0 = calloc(n ? n : 1, sizeof *r0);
    A = malloc(2 * q * q * sizeof *A);
    rhs = malloc((2 * q + p->m) * sizeof *rhs);
    if (!J || !r0 || !A || !rhs) {
        free(J); free(r0); free(A); free(rhs);
        *st = RF_ENOMEM;
        return loss;
    }
    A2 = A + q * q;
    d = rhs + q;
    t2 = d + q;
    *conv = 0;
    for (it = 0; it < p->max_iter; it++) {
        int improved = 0;
        if ((*st = p->jacobian(p->ctx, th, J, r0)) != RF_OK) break;
        if (iters) (*iters)++;
        rf_diag_normal_eq(J, r0, n, q, A, rhs);
        while (lambda < p->lambda_max) {
            double l2;
            memcpy(A2, A, q * q * sizeof *A);
            memcpy(d, rhs, q * sizeof *d);
            for (i = 0; i < q; i++) A2[i * q + i] = A2[i * q + i] * (1 + lambda) + 1e-300;
            if (!rf_diag_solve(q, A2, d)) { lambda *= 10; continue; }
            memcpy(t2, th, p->m * sizeof *th);
            for (i = 0; i < q; i++) {
                size_t x = p->col ? p->col[i] : i < p->m ? i : SIZE_MAX;
                if (x != SIZE_MAX) t2[x] = fmin(fmax(th[x] + d[i], p->lo[x]), p->hi[x]);
            }
            if (p->loss(p->ctx, t2, &l2) != RF_OK) { lambda *= 10; continue; }
            if (l2 < loss) {
                if ((loss - l2) / (loss > 0 ? loss : 1) < p->tol) *conv = 1;
                memcpy(th, t2, p->m * sizeof *th);
                loss = l2;
                lambda = fmax(lambda / 3, LAMBDA_MIN);
                improved = 1;
                break;
            }
            lambda *= 10;
        }
        if (!improved) { *conv = 1; break; }
        if (*conv) break;
    }
    free(J);
    free(r0);
    free(A);
    free(rhs);
    return loss;
}

rf_status rf_lm_covariance(const double *J, const double *r0, size_t n, size_t q, double *cov)
{
    double s2 = 0, r1 = 0, rho, infl, *A, *Ac, *e;
    size_t i, t, k;
    A = malloc((2 * q * q + 2 * q + 1) * sizeof *A);
    if (!A) return RF_ENOMEM;
    Ac = A + q * q;
    e = Ac + q * q;
    for (k = 0; k < n; k++) {
        s2 += r0[k] * r0[k];
        if (k) r1 += r0[k] * r0[k - 1];
    }
    rho = s2 > 0 ? fmin(r1 / s2, 0.999) : 0;
    infl = rho > 0 ? (1 + rho) / (1 - rho) : 1.0;
    s2 = s2 / (double)(n > q ? n - q : 1) * infl;
    rf_diag_normal_eq(J, r0, n, q, A, e + q);   /* e + q: Jᵀr, not needed */
    for (i = 0; i < q; i++) {   /* column i of the inverse */
        memcpy(Ac, A, q * q * sizeof *A);
        memset(e, 0, q * sizeof *e);
        e[i] = 1;
        if (rf_diag_solve(q, Ac, e))
            for (t = 0; t < q; t++) cov[t * q + i] = e[t] * s2;
        else
            for (t = 0; t < q; t++) cov[t * q + i] = NAN;
    }
    free(A);
    return RF_OK;
}

int rf_lm_at_bound(double th, double lo, double hi)
{
    return th <= lo + 1e-6 || th >= hi - 1e-6;
}

void rf_lm_param_state(rf_update_param *p, int at_bound, double ref)
{
    double d = fabs(p->value - p->file_value);
    if (at_bound) p->state = RF_UP_AT_BOUND;
    else if (d > RF_UPDATE_SIGNIFICANT * p->sigma &&
             d > RF_UPDATE_MIN_CHANGE * fmax(fabs(p->file_value), ref))
        p->state = RF_UP_FOUND;
    else
        p->state = RF_UP_AGREES;
}

void rf_lm_terms(rf_update_result *up)
{
    size_t i, t;
    up->nterm = 0;
    for (i = 0; i < up->nparam; i++)
        if (up->p[i].state == RF_UP_FOUND || up->p[i].state == RF_UP_AT_BOUND)
            up->term[up->nterm++] = i;
    for (i = 1; i < up->nterm; i++)
        for (t = i; t > 0 && up->p[up->term[t]].importance > up->p[up->term[t - 1]].importance; t--) {
            size_t x = up->term[t]; up->term[t] = up->term[t - 1]; up->term[t - 1] = x;
        }
}
