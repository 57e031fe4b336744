/* ridefrf — nonlinear effects fitted to records in the time domain: after
 * the linear model updating (update.h), each nonlinear effect of the
 * catalogue (friction_body, friction_susp, damper_asym, damper_topmount,
 * tire_liftoff, tire_stiffening) is a candidate term whose predictor is the
 * rig driven by each record (rf_rig_drive).
 *
 * Method (doc/diagnose.md §9): the loss is update.h's (Σ NRMSE² over the
 * records and outputs, a constant offset per record and output removed);
 * the effect's parameters (log scale within rf_effect_bounds), the kept
 * linear keys (log scale within RF_UPDATE_RANGE) and, with an actuator
 * record, actuator_gain (no longer linear in the outputs, so an ordinary
 * parameter started at the linear fit's value) are fitted together by
 * Levenberg–Marquardt from the best of a log-spaced scan of the effect's
 * first parameter. Each candidate's validation loss is cross-validated as in
 * update.h (leave one record out; alternate time blocks of one record). The
 * best candidate is kept when its validation loss is below (1 −
 * RF_UPDATE_MIN_GAIN) times that of the linear fit and the fall exceeds
 * RF_NLREC_NOISE_SHARE of what sensor noise alone gives. While a gap is
 * left (validation loss above RF_NLREC_SEEK times the noise's), a second
 * effect is sought the same way beside the kept one (both fitted jointly,
 * from the first one's fit) and kept by the same rule against the
 * one-effect model. Candidates run in parallel (rf_parallel_*); each job
 * owns its buffers and the result does not depend on the number of
 * threads. */
#ifndef RIDEFRF_NLRECORDS_H
#define RIDEFRF_NLRECORDS_H

#include <stddef.h>
#include "ridefrf/effects.h"
#include "ridefrf/update.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_NLREC_NCAND 6
/* Nonlinear effects in one model at the most. */
#define RF_NLREC_MAX_EFFECTS 2
/* The fall of the validation loss that keeps an effect must exceed this
 * share of the sensor-noise loss of the validation data. */
#define RF_NLREC_NOISE_SHARE 0.1
/* Effects are sought only while the linear fit's validation loss exceeds
 * the sensor-noise loss by this factor (below it there is no gap left). */
#define RF_NLREC_SEEK 1.2

/* A model fitted without one validation fold. */
typedef struct {
    rf_model m;
    rf_rig_effects fx;
    double gain;
} rf_nlrec_model;

typedef struct {
    rf_effect effect;
    double p[RF_EFFECT_MAX_PARAMS];   /* fitted on all data */
    double train_loss;       /* screening loss: its parameters alone on all data */
    double val_loss;         /* cross-validated loss (inf: not among the best
                                screened, or the rig refused) */
    rf_nlrec_model *fold;    /* rf_update_nfolds(nrec) fits, one per fold left out
                                (owned; rf_nlrec_free) */
} rf_nlrec_candidate;

/* A kept effect. */
typedef struct {
    rf_effect effect;
    double p[RF_EFFECT_MAX_PARAMS], sigma[RF_EFFECT_MAX_PARAMS];
    int at_bound[RF_EFFECT_MAX_PARAMS];
    double importance;                   /* loss increase without it, the rest kept */
} rf_nlrec_effect;

typedef struct {
    int sought;                          /* 0: the linear fit left no gap to explain */
    size_t neffect;                      /* effects kept, 0 .. RF_NLREC_MAX_EFFECTS */
    rf_nlrec_effect eff[RF_NLREC_MAX_EFFECTS];   /* most important first */
    rf_model fitted;                     /* the linear keys refitted with them */
    rf_rig_effects fx;                   /* their rig effects */
    double gain;                         /* actuator gain (1 without a force record) */
    double loss_after;                   /* training loss on all data */
    double val_lin, val_after, noise_val;   /* validation loss: linear, final; noise's */
    rf_nlrec_model *fold;                /* with an effect: the final model's fits
                                            without each fold (owned) */
    size_t ncand;
    rf_nlrec_candidate cand[RF_NLREC_NCAND];   /* each effect alone, best first */
    size_t ncand2;                       /* with one effect kept: each other effect */
    rf_nlrec_candidate cand2[RF_NLREC_NCAND];  /* beside it (effect: the other), best first */
} rf_nlrec_result;

typedef struct {
    unsigned threads;   /* 0: the cores */
} rf_nlrec_options;

/* Seek nonlinear effects (one, then a second beside it) on top of the
 * linear update up (rf_update_fit of model m on the same records, giving
 * lin_fitted; not sought when its validation loss is within RF_NLREC_SEEK
 * of the noise). With an effect kept, the linear keys of up's terms are
 * refitted with it and up->p[] (value, sigma, state, importance) and
 * up->term[] are updated; out->fitted, out->fx and out->gain are the final
 * model either way. The records start at rest.
 * RF_EINVAL for bad arguments or a model that is not a quarter car,
 * RF_ENOMEM. Call rf_nlrec_free(out) afterwards, whatever the status. */
rf_status rf_nlrec_fit(const rf_model *m, const rf_model *lin_fitted, rf_update_result *up,
                       const rf_record *rec, size_t nrec, const rf_nlrec_options *opt,
                       rf_nlrec_result *out);

/* Free the fold models (the result itself is the caller's). */
void rf_nlrec_free(rf_nlrec_result *r);

/* Outputs of model m with rig effects fx, driven by record r (road and
 * gain·actuator) from rest: column j at sample k in y[j * ns + k]; with
 * remove_offsets the best constant per column is added, as
 * rf_update_predict. */
rf_status rf_nlrec_predict(const rf_model *m, const rf_rig_effects *fx, double gain,
                           const rf_record *r, int remove_offsets, double *y);

#ifdef __cplusplus
}
#endif

#endif
