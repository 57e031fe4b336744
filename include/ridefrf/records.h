/* ridefrf — diagnosis from records of any excitation (several experiments,
 * an actuator force, a held-out record): model updating (update.h), where
 * the gap lies, how far it shrinks, and whether the data can decide.
 *
 * Gaps in dB compare the frequency response of each output to the road
 * with a non-parametric estimate from the record (estimate.h: the road
 * path with the actuator's part separated), RMS of 20·log10(model/measured)
 * over the bins of the excited band whose estimate is reliable (standard
 * error below RF_REC_BIN_ERR of the estimate). Half and full cars: the
 * estimate is relative to the pad that moves most (the reference pad), or,
 * for a half car whose two pads are independent enough (median condition
 * at most RF_REC_COLLINEAR), to each pad with the other's part separated;
 * the model's side is the same estimator applied to the model's outputs
 * simulated from all the record's pads, so that both sides carry the same
 * part of the pads the estimate does not separate. The "held-out" gaps are
 * cross-validated: each fit record predicted by the model refitted without
 * it (one record: by the model fitted on alternate time blocks). With
 * --holdout, that record takes part in nothing and is predicted by the
 * final model. */
#ifndef RIDEFRF_RECORDS_H
#define RIDEFRF_RECORDS_H

#include "ridefrf/cplx.h"
#include <stddef.h>
#include "ridefrf/diagnose.h"
#include "ridefrf/nlrecords.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/update.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest relative standard error of an estimated bin that counts in a gap
 * (0.02: 0.17 dB). */
#define RF_REC_BIN_ERR 0.02
/* Input condition number above which road and actuator paths are not told
 * apart by the non-parametric estimate (the median over the band). */
#define RF_REC_COLLINEAR 100.0
/* Loss above this multiple of the sensor-noise loss after the fit: a gap
 * remains that no term of the catalogue explains. */
#define RF_REC_UNEXPLAINED 4.0
#define RF_REC_MAX_BINS 20000

/* Free-decay records (a drop or release test: the road still, the first
 * sample the released state at rest, record->x0): no frequency response,
 * so the gap in dB is that of the decay's amplitudes, half-cycle by
 * half-cycle: the measured signal's half-cycles about its final value
 * (sign changes beyond RF_REC_DECAY_HYST of the first extreme), those down
 * to RF_REC_DECAY_FLOOR of the first, and in each −20·log10 g, g the least-
 * squares gain of the model's signal onto the measured one over the
 * half-cycle (each about its own final value; unbiased by noise, unlike
 * extremes; a model out of phase there counts 40 dB). */
#define RF_REC_DECAY_FLOOR 0.05
#define RF_REC_DECAY_HYST 0.01
/* An output whose decay (its first extreme) is below this many noise sigma
 * (rf_diag_noise_sigma) has no half-cycles; a released DOF whose estimated
 * displacement is below this many standard errors is taken as at rest. */
#define RF_REC_DECAY_SNR 10.0
/* Friction's signature: the logarithmic decrement over the last third of the
 * half-cycles above this multiple of that over the first third (viscous
 * damping: equal), or a final value off the rest position by more than
 * RF_REC_DECAY_OFFREST of the first extreme. */
#define RF_REC_DECAY_GROWTH 1.5
#define RF_REC_DECAY_OFFREST 0.01
#define RF_REC_MAX_DECAY 64

/* Sensor noise of each output column (rf_records_diagnosis.noise), from
 * third differences (rf_diag_noise_sigma: they cancel a smooth signal and keep
 * the sample-to-sample noise) of the measured signal, or of the final
 * model's residual where the signal itself reaches them: the residual's
 * below RF_REC_NOISE_NYQUIST of the signal's means content near the Nyquist
 * frequency (a white actuator force on an acceleration) that the model
 * explains. Its estimate is then the noise while the residual is white at
 * that level (RMS about its mean within RF_REC_NOISE_WHITE of it), else an
 * upper bound (the residual holds model error as well). A column whose RMS
 * about its mean is within RF_REC_NOISE_ONLY of its noise does not move
 * above it (a symmetric drop's pitch): not counted in the figure. */
#define RF_REC_NOISE_NYQUIST 0.8
#define RF_REC_NOISE_WHITE 1.5
#define RF_REC_NOISE_ONLY 2.0
typedef enum {
    RF_REC_NOISE_SIGNAL = 0,   /* the measured signal's third differences */
    RF_REC_NOISE_RESIDUAL,     /* the final model's residual (content near Nyquist) */
    RF_REC_NOISE_UPPER,        /* the same, the residual not white: an upper bound */
    RF_REC_NOISE_ONLY_NOISE,   /* no motion above the noise: not counted */
    RF_REC_NOISE_NONE          /* not estimated: the third differences vanish
                                  (noiseless or quantised data); taken as 0 */
} rf_rec_noise;

/* Name of a noise estimate's kind, as JSON prints it ("signal", "residual",
 * "upper_bound", "noise_only", "not_estimated"). */
const char *rf_rec_noise_name(rf_rec_noise how);

/* The shape of one output's decay. */
typedef struct {
    size_t nhalf;              /* half-cycles counted */
    double f_hz;               /* 1 / (2 · mean half-cycle), from the crossings */
    double decrement_early, decrement_late;   /* mean ln(A_i / A_{i+2}) over the
                                                 first and the last third */
    double first_amp;          /* the first extreme about the final value */
    double rest;               /* final value (mean of the last tenth) */
} rf_decay_shape;

/* The shape of y (ns samples at dt_s); nhalf 0 when it has no half-cycle. */
rf_decay_shape rf_decay_shape_of(const double *y, size_t ns, double dt_s);
/* 1 when shape d carries friction's signature (above). */
int rf_decay_friction(const rf_decay_shape *d);

typedef struct {
    rf_update_result up;
    rf_nlrec_result nl;          /* the nonlinear effects sought on top (their
                                    fold models are freed: the fold pointers are NULL) */
    rf_model fitted;             /* the final model's linear part */
    rf_rig_effects fx;           /* its nonlinear effect (none: linear) */
    double gap_before_db, gap_after_db;
    double heldout_gap_before_db, heldout_gap_after_db;
    size_t gap_output;           /* rf_system output index */
    size_t gap_pad;              /* the pad (wheel index) it is relative to (quarter car: 0) */
    double gap_f_lo_hz, gap_f_hi_hz;
    rf_band gap_band;
    double body_hz, wheel_hop_hz;
    double band_lo_hz, band_hi_hz;   /* excited band (union over the records) */
    double input_cond;               /* median condition number of the estimate's two inputs
                                        (road/actuator, or a half car's pads; 1: one input) */
    int pads_separated;              /* half car: every fit record estimated per pad */
    size_t ref_pad;                  /* else the reference pad (wheel index) of the estimates */
    int road_only;                   /* quarter car: road and actuator collinear, the
                                        estimates relative to the road with the actuator's
                                        part left in, against the same from the models'
                                        simulated outputs */
    double nrmse_before, nrmse_after;    /* RMS over the fit records' outputs */
    int has_holdout;
    double holdout_gap_before_db, holdout_gap_after_db;
    double holdout_nrmse_before[RF_UPDATE_MAX_OUT], holdout_nrmse_after[RF_UPDATE_MAX_OUT];
    size_t ngaps;                /* per (output, pad, band) with reliable bins, fit records */
    struct {
        size_t output, pad;
        rf_band band;
        double before_db, after_db;
    } gaps[RF_UPDATE_MAX_OUT * RF_MAX_WHEEL * RF_BAND_COUNT];
    size_t ndecay;               /* free-decay records' outputs (fit records, then the held-out one) */
    struct {
        size_t record;           /* index among the fit records (nrec: the held-out one) */
        size_t column;           /* index into its columns */
        rf_decay_shape meas, before, after;   /* measured; bare and final model's */
    } decay[RF_REC_MAX_DECAY];
    int friction_signature;      /* a fit record's body output shows it */
    size_t ncorner;              /* half/full cars' free decays: friction_susp per corner,
                                    fitted jointly with the linear keys it needs (up) */
    rf_corner_effect corner[RF_RIG_CAR_MAX_EFFECTS];
    double corner_sigma[RF_RIG_CAR_MAX_EFFECTS];
    int corner_at_bound[RF_RIG_CAR_MAX_EFFECTS];
    int corner_sides;            /* a full car: left and right fitted apart (the decays
                                    roll); else one F per axle */
    struct {                     /* sensor noise per column of the fit records */
        double nrmse;            /* σ / RMS of the column (RMS over the records) */
        rf_rec_noise how;
    } noise[RF_UPDATE_MAX_OUT];
    double noise_nrmse;          /* RMS of noise[].nrmse over the columns where it was
                                    estimated and that move (NAN: none) */
    int unsure;
    char why[256];
} rf_records_diagnosis;

typedef struct {
    unsigned threads;   /* the fits' candidates on this many threads (0: the
                           cores); the result does not depend on it */
    /* called on the caller's thread as each stage starts (model updating,
     * nonlinear effects, cross-validation, the held-out record, free decays
     * and the unsure checks) and at the end, also of a failed run (done ==
     * total); may be NULL */
    void (*progress)(void *ctx, size_t done, size_t total, const char *stage);
    void *ctx;
} rf_records_options;

/* Diagnose model m (any kind) on nrec records, predicting holdout (may be
 * NULL); opt may be NULL (the cores). RF_EINVAL for bad arguments or records
 * the model cannot take (an output it does not have), RF_ENOMEM. */
rf_status rf_records_diagnose(const rf_model *m, const rf_record *rec, size_t nrec,
                              const rf_record *holdout, const rf_records_options *opt,
                              rf_records_diagnosis *out);

/* Samples over which a free-decay record's released state is estimated
 * (at least 4): x(t) = x0 + c·t² by least squares (at rest at the release, so
 * no linear term; the t⁴ term of a 2 Hz mode is 2e-4 of x0 by 10 ms). */
#define RF_REC_RELEASE_S 0.01

/* The released state of free-decay record r for model m: x0 (one entry per
 * DOF) from the record's DOF columns. RF_EINVAL for bad arguments or a DOF
 * without a column (*missing set to the DOF's index when missing is not
 * NULL). */
rf_status rf_records_release_state(const rf_model *m, const rf_record *r, double *x0,
                                   size_t *missing);

/* Outputs of half or full car m with corner effects fx[0..nfx) on record r
 * (its pads, from its released state x0 or rest), column j at sample k in
 * y[j * ns + k] (rf_rig_car_drive). */
rf_status rf_records_car_predict(const rf_model *m, const rf_corner_effect *fx, size_t nfx,
                                 const rf_record *r, double *y);

/* Outputs of diagnosis d's final model (its corner friction, nonlinear
 * effect or linear part, actuator times its gain) on record r from rest or
 * r->x0, column j at sample k in y[j * ns + k]. */
rf_status rf_records_final_predict(const rf_records_diagnosis *d, const rf_record *r, double *y);

/* One row of the held-out table: the estimate and both models' road FRF. */
typedef struct {
    double f_hz;
    size_t output;     /* index into the record's columns */
    size_t pad;        /* the pad (wheel index) the response is relative to (quarter car: 0) */
    rf_complex meas, bare, fitted;
    double coherence;
    double rel_err;    /* standard error of meas / |meas| (gaps count <= RF_REC_BIN_ERR) */
} rf_records_row;

/* The rows for record r (every bin of its band, each column; a half
 * car's two independent pads: each column per pad): *rows malloc'd (caller
 * frees), *n set. With a nonlinear effect fx (NULL: none), and for half and
 * full cars, the model columns are the estimates from the model's outputs
 * driven by the record (actuator times gain), by the same estimator as meas;
 * else the model's exact road response. */
rf_status rf_records_table(const rf_model *bare, const rf_model *fitted,
                           const rf_rig_effects *fx, double gain, const rf_record *r,
                           rf_records_row **rows, size_t *n);

/* rf_records_table for a half or full car whose fitted model carries the
 * corner effects fx[0..nfx) (rf_records_diagnosis.corner): its column is the
 * estimate from its outputs on the four-poster rig (rf_records_car_predict). */
rf_status rf_records_table_car(const rf_model *bare, const rf_model *fitted,
                               const rf_corner_effect *fx, size_t nfx, const rf_record *r,
                               rf_records_row **rows, size_t *n);
/* One row of a free decay's table: half-cycle `half` (0: the first, from
 * the release) of one output, each signal's own half-cycles (as the gaps
 * count them: about its final value, down to RF_REC_DECAY_FLOOR of its
 * first extreme). */
typedef struct {
    size_t output;          /* index into the record's columns */
    size_t half;
    double t_s;             /* time of the measured extreme (NAN beyond the measured
                               half-cycles) */
    double amp[3];          /* the extreme about the final value: measured, bare model,
                               final model (NAN beyond that signal's half-cycles) */
    double decrement[3];    /* ln(A_half / A_half+2) of each (NAN for its last two) */
} rf_records_decay_row;

/* The rows of free-decay record r (r->x0 set) for the model file bare and
 * diagnosis d's final model, both from the record's released state: per
 * column, as many rows as the longest of the three signals has half-cycles,
 * columns in the record's order. *rows malloc'd (caller frees), *n set.
 * RF_EINVAL for bad arguments or a record that is no free decay, RF_ENOMEM. */
rf_status rf_records_decay_table(const rf_model *bare, const rf_records_diagnosis *d,
                                 const rf_record *r, rf_records_decay_row **rows, size_t *n);

#ifdef __cplusplus
}
#endif

#endif
