/* ridefrf — model updating from time-series records: which linear
 * parameters of a model the records determine, their values and standard
 * errors, and how much of the gap they close.
 *
 * Method (doc/diagnose.md, "Records of any excitation"):
 *  - output error in the time domain: each record's measured inputs (road,
 *    and the recorded actuator force times actuator_gain) drive the model
 *    from rest (rf_sim_run); the residual of each output is normalised by
 *    that output's RMS, so the loss is the sum over records and outputs of
 *    NRMSE² (NRMSE = RMS(measured − model) / RMS(measured));
 *  - a constant offset per record and output (transducers zeroed elsewhere,
 *    records given as deviations from their mean) and actuator_gain are
 *    linear in the outputs and are eliminated in closed form at each step
 *    (variable projection), so a gain of −1 is found as easily as +1;
 *  - the model keys are fitted in log scale (a key the file sets to 0, such
 *    as tire damping, linearly from 0) by Levenberg–Marquardt within bounds
 *    of RF_UPDATE_RANGE times the file value;
 *  - which keys the data determine: a QR factorisation with column pivoting
 *    of the loss Jacobian at the model file's values; a key whose column is
 *    within RF_UPDATE_COLLINEAR of the span of the keys before it (road-only
 *    records fix only ratios to the masses; a free actuator gain takes away
 *    the mass scale) is kept at the file's value and reported as such;
 *  - terms are added one at a time, each the candidate that lowers the
 *    validation loss most (leave-one-record-out with two or more records,
 *    alternate time blocks of one record otherwise), and kept only while
 *    that loss falls by more than RF_UPDATE_MIN_GAIN of itself;
 *  - standard errors from the Gauss–Newton covariance scaled by the
 *    residual variance, with the effective number of samples reduced by the
 *    residual's correlation time (residuals of a band-limited test are not
 *    white). */
#ifndef RIDEFRF_UPDATE_H
#define RIDEFRF_UPDATE_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/status.h"
#include "ridefrf/system.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_UPDATE_MAX_OUT (2 * RF_MAX_DOF + 2 * RF_MAX_WHEEL)
#define RF_UPDATE_MAX_PARAMS (RF_KEY_COUNT + 1)
/* Search range: a key between file/RANGE and file·RANGE (a real rig's
 * nominal values can be several times off; wider ranges make the fit
 * wander into physically absurd models). */
#define RF_UPDATE_RANGE 20.0
/* Relative size of a Jacobian column's part outside the span of the columns
 * before it below which the key is taken as not determined by the data. */
#define RF_UPDATE_COLLINEAR 1e-3
/* Smallest relative fall of the validation loss that keeps a new term. */
#define RF_UPDATE_MIN_GAIN 0.05
/* A fitted value that differs from the file's by less than this many
 * standard errors, or less than RF_UPDATE_MIN_CHANGE relative, is no finding. */
#define RF_UPDATE_SIGNIFICANT 3.0
#define RF_UPDATE_MIN_CHANGE 0.02

/* One experiment: ns samples at dt_s, from rest at sample 0: the static
 * equilibrium, or, for a free-decay record (road still, no actuator), the
 * displaced state x0 at rest. */
typedef struct {
    size_t ns;
    double dt_s;
    const double *x0;                /* displacement of each DOF at sample 0 (NULL: 0) */
    const double *u[RF_MAX_WHEEL];   /* road under each wheel, m (NULL: still) */
    const double *act;               /* recorded actuator force, N (NULL: none) */
    size_t act_wheel;                /* the wheel whose actuator it is */
    size_t nout;
    size_t out[RF_UPDATE_MAX_OUT];   /* rf_system output index of each column */
    const double *y[RF_UPDATE_MAX_OUT];
    const char *name;                /* for messages */
} rf_record;

typedef enum {
    RF_UP_FIXED = 0,   /* not determined by the data: kept at the file value */
    RF_UP_UNCHANGED,   /* could be fitted, but no term for it was kept */
    RF_UP_FOUND,       /* fitted and different from the file value */
    RF_UP_AGREES,      /* fitted, within its uncertainty of the file value */
    RF_UP_AT_BOUND     /* fitted to a search limit: not a finding */
} rf_up_state;

typedef struct {
    char name[RF_NAME_MAX];   /* model key, or "actuator_gain" */
    int key;                  /* rf_key, or -1 for actuator_gain */
    double file_value, value, sigma;
    double importance;        /* loss increase when reset to the file value */
    rf_up_state state;
} rf_update_param;

typedef struct {
    size_t nparam;
    rf_update_param p[RF_UPDATE_MAX_PARAMS];
    size_t nterm;                          /* terms kept, most important first */
    size_t term[RF_UPDATE_MAX_PARAMS];     /* indices into p */
    double loss_before, loss_after;        /* Σ NRMSE² over the records and outputs */
    double val_loss_before, val_loss_after;/* the same on validation data */
    double noise_loss;                     /* what sensor noise alone would give */
    double gain;                           /* actuator gain (1 without a force record) */
    size_t iterations;
    int converged;
    double offsets_note;                   /* largest fitted offset / output RMS */
} rf_update_result;

typedef struct {
    const char *const *candidates;   /* names to consider (NULL: every key + gain) */
    size_t ncandidates;
    size_t max_terms;                /* at most this many terms (0: no limit) */
    unsigned threads;                /* the candidates of each term on this many
                                        threads (0: the cores); the result does not
                                        depend on it */
} rf_update_options;

rf_update_options rf_update_options_default(void);

/* The validation fold of sample k of record r (of ns samples) among nrec
 * records: the record itself with two or more, else alternate eighths of
 * the record (folds 0 and 1); and the number of folds. */
size_t rf_update_fold(size_t nrec, size_t ns, size_t r, size_t k);
size_t rf_update_nfolds(size_t nrec);

/* Fit model m to the records. The fitted model (file values with the kept
 * terms) goes to *fitted. RF_EINVAL for bad arguments (no record, a record
 * without outputs or with fewer than 64 samples, records of another dt are
 * fine), RF_ENOMEM. */
rf_status rf_update_fit(const rf_model *m, const rf_record *rec, size_t nrec,
                        const rf_update_options *opt, rf_update_result *res,
                        rf_model *fitted);

/* Fit only the named keys (no selection; "actuator_gain" is always fitted
 * when a record has an actuator) on all samples of the records. */
rf_status rf_update_refit(const rf_model *m, const rf_record *rec, size_t nrec,
                          const char *const *names, size_t nnames, rf_model *fitted,
                          double *gain);

/* Outputs of model m driven by record r (road and gain·actuator) from rest
 * (at r->x0):
 * column j of the record at sample k goes to y[j * ns + k]. With
 * remove_offsets the constant that best fits each measured column is added
 * (for comparisons; 0 for what a rig would show from rest). */
rf_status rf_update_predict(const rf_model *m, double gain, const rf_record *r,
                            int remove_offsets, double *y);

/* NRMSE of each output of record r for model m with its best offsets. */
rf_status rf_update_nrmse(const rf_model *m, double gain, const rf_record *r, double *nrmse);

#ifdef __cplusplus
}
#endif

#endif
