/* ridefrf — the Levenberg–Marquardt driver of the record fits (update.c:
 * linear keys; nlrecords.c: nonlinear effects with keys) and their
 * Gauss–Newton covariance. Private to src/diagnose.
 *
 * The problem gives its loss and its Jacobian through callbacks; the driver
 * solves (JᵀJ + λ diag JᵀJ) d = −Jᵀr, moves the parameters within their
 * bounds, lowers λ threefold on a step that lowers the loss and raises it
 * tenfold on one that does not (or that the problem cannot evaluate). */
#ifndef RIDEFRF_LM_H
#define RIDEFRF_LM_H

#include <stddef.h>
#include "ridefrf/status.h"
#include "ridefrf/update.h"

typedef struct {
    size_t m;              /* parameters θ */
    size_t q;              /* Jacobian columns, 0: nothing to fit */
    const size_t *col;     /* θ index that column i moves; SIZE_MAX: a column that
                              shapes the step but moves no θ (a gain the loss
                              eliminates); NULL: column i moves θ[i]
                              (columns past m move none) */
    const double *lo, *hi; /* bounds of θ */
    size_t n;              /* residual length */
    size_t max_iter;       /* Jacobians at the most */
    double tol;            /* relative fall of the loss that ends the fit */
    double lambda_max;     /* the damping at which a step is given up */
    /* The Jacobian J (q columns of n) and residual r0 at th. */
    rf_status (*jacobian)(void *ctx, const double *th, double *J, double *r0);
    /* The loss at th; not RF_OK: th cannot be evaluated. */
    rf_status (*loss)(void *ctx, const double *th, double *loss);
    void *ctx;
} rf_lm_problem;

/* Minimise from th (in/out, p->m entries); returns the loss at th. *iters
 * (when not NULL) grows by the Jacobians computed; *conv is 1 when the loss
 * stopped falling within max_iter (or q = 0). *st: the status of the first
 * loss or of a Jacobian that failed (then th is the last accepted point),
 * RF_ENOMEM. The problem's state after the call is not that of th. */
double rf_lm_run(const rf_lm_problem *p, double *th, size_t *iters, int *conv, rf_status *st);

/* Covariance of q parameters from the Jacobian J (q columns of n) and the
 * residual r0 at the fit: (JᵀJ)⁻¹ s², s² the residual variance inflated by
 * its lag-one correlation ρ as (1 + ρ)/(1 − ρ) (the residual of a
 * band-limited test is not white). cov is q×q (NaN columns where JᵀJ is
 * singular). RF_ENOMEM. */
rf_status rf_lm_covariance(const double *J, const double *r0, size_t n, size_t q, double *cov);

/* 1 when the fitted θ sits at a bound (within 1e-6 of lo or hi). */
int rf_lm_at_bound(double th, double lo, double hi);

/* The state of a fitted parameter (value, file_value, sigma set): at_bound,
 * else found when it differs from the file value by more than
 * RF_UPDATE_SIGNIFICANT sigma and RF_UPDATE_MIN_CHANGE of the larger of
 * |file value| and ref (the scale of a key fitted from 0), else agrees. */
void rf_lm_param_state(rf_update_param *p, int at_bound, double ref);

/* up's terms: its found and at-bound entries, most important first. */
void rf_lm_terms(rf_update_result *up);

#endif
