/* ridefrf — suspension friction of half and full cars fitted to free
 * decays through the four-poster rig (rf_rig_car_drive), jointly with the
 * linear keys the records determine. Private to src/diagnose (records.c).
 *
 * The loss is records.c's decay loss: Σ over records and columns of the
 * squared residual over the decay's sliding part, a constant offset per
 * column removed, each column normalised by its mean square (at least
 * (RF_REC_DECAY_SNR·σ)², so a column of noise alone says "no motion").
 * Friction is one F per axle, searched as the axles' common log F and the
 * log of the rear's over the front's (a drop at the CG sees their sum far
 * better than their split); on a full car whose decays roll, also the log
 * of the left's over the right's. Terms are built up one at a time as in
 * nlrecords.h: friction alone (a log-spaced scan of the common F refined by
 * a golden section, then Levenberg–Marquardt), then the key whose Jacobian
 * column promises the largest fall (the better of two), refitted jointly,
 * kept while the cross-validated loss (leave one record out; alternate
 * time blocks of one record) falls by RF_UPDATE_MIN_GAIN and by more than
 * RF_NLREC_NOISE_SHARE of the noise's. The same search without friction
 * over the linear update's terms is the reference friction must beat.
 * Standard errors: the Gauss–Newton covariance with the residual variance
 * scaled by the residual's integrated correlation time (the misfit of a
 * decay is a slow wave, not white), and at least the jackknife spread of
 * the fold fits (records that disagree widen it). */
#ifndef RIDEFRF_CARFRIC_H
#define RIDEFRF_CARFRIC_H

#include <stddef.h>
#include "ridefrf/rig_car.h"
#include "ridefrf/update.h"

/* A model fitted without one validation fold. */
typedef struct {
    rf_model m;
    size_t nfx;
    rf_corner_effect fx[RF_RIG_CAR_MAX_EFFECTS];
} rf_carfric_model;

typedef struct {
    int kept;                  /* friction beats the linear model */
    int sides;                 /* left and right fitted apart (a full car that rolls) */
    rf_carfric_model final;    /* the linear keys refitted beside friction, its corners */
    double sigma[RF_RIG_CAR_MAX_EFFECTS];
    int at_bound[RF_RIG_CAR_MAX_EFFECTS];
    double loss_after;         /* all data */
    double val_lin, val_after, noise_val;   /* cross-validated: linear, with friction;
                                               what sensor noise alone gives */
    size_t nfold;
    rf_carfric_model *fold;    /* the final terms fitted without each fold (owned;
                                  NULL unless kept) */
} rf_carfric_result;

/* Fit friction on the free decays rec[0..nrec) of half or full car m, each
 * counted up to kend[r] (the sliding part), beside the keys of up that the
 * data determine; up (the linear update on the same records) gives the
 * reference's terms and, when friction is kept, receives the keys' new
 * values, standard errors, states and terms. RF_EINVAL, RF_ENOMEM. Call
 * rf_carfric_free(out) afterwards, whatever the status. */
rf_status rf_carfric_fit(const rf_model *m, const rf_record *rec, size_t nrec, const size_t *kend,
                         rf_update_result *up, rf_carfric_result *out);

void rf_carfric_free(rf_carfric_result *r);

#endif
