/* ridefrf — pieces shared by the diagnosis routes (diagnose.c, the
 * stepped-sine quarter car; fourposter.c, half and full cars): robust loss,
 * phase wrapping, quantiles, the scatter from second differences, a
 * golden-section search. Private to src/diagnose. */
#ifndef RIDEFRF_DIAG_UTIL_H
#define RIDEFRF_DIAG_UTIL_H

#include <stddef.h>
#include "ridefrf/measured.h"
#include "ridefrf/rig.h"

/* Huber threshold, in units of the scatter: quadratic within, linear beyond,
 * so a few outliers cannot drag a fit. */
#define RF_DIAG_HUBER 3.0
/* Ranking cost of one fitted parameter, in units of the best candidate's
 * reduced held-out loss (the margin is RF_DIAG_PARSIMONY, diagnose.h). */
#define RF_DIAG_PARAM_COST 2.0
/* Median absolute deviation to the standard deviation of a normal law. */
#define RF_DIAG_MAD_TO_SIGMA 1.482602

/* r² within RF_DIAG_HUBER, 2·H·|r| − H² beyond. */
double rf_diag_huber(double r);
/* x in degrees wrapped to (−180, 180]. */
double rf_diag_wrap_deg(double x);
/* The q-quantile (nearest rank) of v[0..n); sorts v. NaN for n = 0. */
double rf_diag_quantile(double *v, size_t n, double q);

/* Scatter of a residual from its second differences along a series,
 * r_i − (r_{i−1} + r_{i+1})/2 over consecutive entries with equal series[]:
 * noise independent from row to row keeps variance 1.5σ² while a smooth
 * model error cancels; the median makes it robust to resonances. With wrap
 * the differences are wrapped as phases in degrees. work holds n doubles.
 * Returns σ, or NaN when no three neighbours share a series. */
double rf_diag_second_diff_sigma(const double *r, const size_t *series, size_t n, int wrap,
                                 double *work);

/* Golden-section search of f(ctx, x) over [a, b] down to width tol; *x
 * receives the best abscissa evaluated, the return value its f. */
double rf_diag_golden(double (*f)(void *ctx, double x), void *ctx, double a, double b,
                      double tol, double *x);

/* Nelder–Mead in two dimensions of f(ctx, u) from u with initial steps h,
 * kept inside [lo, hi], until the simplex is within tol in both
 * coordinates or after max_iter iterations; u receives the best vertex,
 * the return value its f. */
double rf_diag_nelder_mead2(double (*f)(void *ctx, const double *u), void *ctx, double *u,
                            const double *h, const double *lo, const double *hi, double tol,
                            int max_iter);

/* Solve the q-by-q system A x = b (Gaussian elimination with partial
 * pivoting; A and b destroyed, x in b). Returns 0 when singular. */
int rf_diag_solve(size_t q, double *A, double *b);

/* Sensor noise σ of a sampled signal: the MAD of its third differences (a
 * band-limited response contributes (ω dt)³ of itself, white noise √20 σ);
 * 0 for fewer than 11 samples. */
double rf_diag_noise_sigma(const double *y, size_t n);

/* Gauss–Newton normal equations of q Jacobian columns J[i·n ..] and residual
 * r (n entries): A = JᵀJ (q×q), rhs = −Jᵀr. */
void rf_diag_normal_eq(const double *J, const double *r, size_t n, size_t q, double *A,
                       double *rhs);

/* The mean and the harmonics of a row (those its table gives) against a
 * prediction h: the mean in units of mean_rel·amp, each harmonic's
 * amplitude in ln over the noise floor fl = floor_rel·amp,
 * ½·ln((h² + fl²)/(r² + fl²)), in units of RF_DIAG_SIGMA_HARM (harmonics are
 * small differences of large signals and less repeatable than fundamentals).
 * Returns their robust loss. */
#define RF_DIAG_SIGMA_HARM 0.5
double rf_diag_harmonic_loss(const rf_meas_row *r, const rf_rig_harmonics *h, double floor_rel,
                             double mean_rel);
/* How many such terms row r has (0 to 3). */
size_t rf_diag_harmonic_terms(const rf_meas_row *r);
/* The harmonics' noise floor relative to the fundamental (their 25th
 * percentile over a Rayleigh law's, since noise alone gives a Rayleigh
 * amplitude) and the mean's scatter relative to it (the MAD of the means of
 * accelerations, zero in any periodic steady state; the floor when no
 * acceleration has one), each at least 1e-6. acc[o] != 0 marks output o
 * an acceleration; work holds 3·m->n doubles. */
void rf_diag_harmonic_scatter(const rf_measured *m, const unsigned char *acc, double *floor_rel,
                              double *mean_rel, double *work);

#endif
