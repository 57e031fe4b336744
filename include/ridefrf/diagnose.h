/* ridefrf — sim-to-real diagnosis (doc/interface.md §12): where the gap between a
 * quarter-car model and rig measurements lies, which unmodelled effect
 * explains it, and how far the gap shrinks once it is added.
 *
 * Method (doc/diagnose.md):
 *  1. residuals 20·log10(model/measured) per row; the scatter of the data
 *     estimated from the data themselves (second differences across
 *     frequency, the harmonic noise floor, the mean of accelerations);
 *  2. held-out rows: the middle road amplitude when there are three or more,
 *     the largest of two, every third frequency when there is one;
 *  3. each candidate effect fitted on the other rows (bounded search in log
 *     parameters, robust Huber loss over fundamentals, phases, harmonics and
 *     mean drift, each in units of its scatter), predicted exactly (linear
 *     effects in the frequency domain, nonlinear ones by the virtual rig);
 *  4. ranked by held-out loss plus a penalty per parameter and for adding an
 *     effect at all; `none` wins when no effect beats the bare model by more
 *     than the scatter allows. */
#ifndef RIDEFRF_DIAGNOSE_H
#define RIDEFRF_DIAGNOSE_H

#include <stddef.h>
#include "ridefrf/effects.h"
#include "ridefrf/measured.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Effects in one final model (the chosen one and at most one more). */
#define RF_DIAG_MAX_EFFECTS 2

typedef enum {
    RF_BAND_BELOW_BODY = 0, RF_BAND_BODY, RF_BAND_BETWEEN, RF_BAND_WHEEL_HOP,
    RF_BAND_ABOVE_WHEEL_HOP, RF_BAND_COUNT
} rf_band;

const char *rf_band_name(rf_band b);

/* The bands of model m from its modes: body_hz the lowest natural
 * frequency, wheel_hop_hz the highest; band b starts at band_lo[b] (body
 * from body/√2 to body·√2, wheel hop from hop/√2 to hop·√2), band_lo[0] =
 * −inf, band_lo[RF_BAND_COUNT] = +inf. */
rf_status rf_diag_bands(const rf_model *m, double *body_hz, double *wheel_hop_hz,
                        double band_lo[RF_BAND_COUNT + 1]);
/* The band holding f_hz. */
rf_band rf_band_of(double f_hz, const double *band_lo);

typedef struct {
    rf_effect effect;
    double params[RF_EFFECT_MAX_PARAMS];   /* the chosen effect (rank 1): fitted
                                              on all rows; the others: = train_params */
    double sigma[RF_EFFECT_MAX_PARAMS];    /* 1-sigma uncertainty (rank 1; NaN else) */
    double train_params[RF_EFFECT_MAX_PARAMS]; /* fitted without the held-out rows */
    double loss_heldout;      /* robust loss on held-out rows (train fit) */
    double score;             /* ranking score (lower is better) */
    double gap_after_db;      /* RMS dB over all rows, with params */
    double heldout_gap_after_db; /* RMS dB on held-out rows, train fit */
    double band_gap_db[RF_BAND_COUNT];  /* the same per band (NaN: no rows) */
    int at_bound;             /* a parameter ended on its search bound */
} rf_diag_candidate;

/* Candidates whose ranking scores (held-out loss in units of the best
 * reduced loss, plus a cost per parameter) differ by less than this are
 * indistinguishable on the data. */
#define RF_DIAG_PARSIMONY 8.0

/* Why a diagnosis is unsure (RF_DIAG_WHY_NONE: it is not), in the order
 * they are tested. */
typedef enum {
    RF_DIAG_WHY_NONE = 0,
    RF_DIAG_WHY_FEW_ROWS,   /* fewer than RF_DIAG_FEW_ROWS rows */
    RF_DIAG_WHY_RUNNER_UP,  /* a no simpler runner-up scores within the margin */
    RF_DIAG_WHY_AT_BOUND,   /* the chosen effect's parameter sits at a search limit */
    RF_DIAG_WHY_ONE_AMPLITUDE /* one road amplitude, and a cause of the other kind
                                 (linear vs nonlinear) scores within the margin */
} rf_diag_why;

/* One sentence for each reason ("" for RF_DIAG_WHY_NONE). */
const char *rf_diag_why_text(rf_diag_why w);

typedef struct {
    double gap_before_db, heldout_gap_before_db;
    double band_gap_before_db[RF_BAND_COUNT];
    size_t gap_output;            /* index of rf_system outputs */
    double gap_f_lo_hz, gap_f_hi_hz;
    rf_band gap_band;
    double body_hz, wheel_hop_hz; /* modal fn of the bare model */
    /* scatter of the data, estimated from the data */
    double noise_amp_rel, noise_phase_deg, noise_floor_rel, noise_mean_rel;
    int scatter_assumed;          /* too few neighbouring rows: amplitude and phase
                                     scatter taken as 1 % and 0.5 deg, not estimated */
    /* amplitude dependence of the bare residual: RMS over matched (output,
     * f) of the difference between the largest and smallest amplitude, dB,
     * and its ratio to what the scatter alone would give */
    double amp_dependence_db, amp_dependence_z;
    double heldout_amp_m;         /* NaN when frequencies were held out */
    size_t n_rows, n_heldout;
    size_t ncand;
    rf_diag_candidate cand[RF_EFFECT_COUNT];  /* ranked, best first */
    int unsure;                   /* see why */
    rf_diag_why why;              /* the first reason that applies */
    /* the final model: the chosen effect (refitted), and a second one when
     * the pair predicts the held-out rows better than the parsimony margin */
    size_t neffects;
    rf_effect_term effects[RF_DIAG_MAX_EFFECTS];
    /* 1-sigma of each term's parameters, the other terms held at their fit
     * (so they leave out the terms' correlation) */
    double effects_sigma[RF_DIAG_MAX_EFFECTS][RF_EFFECT_MAX_PARAMS];
    int effects_at_bound;
    double final_gap_after_db, final_heldout_gap_after_db;
    double final_band_gap_db[RF_BAND_COUNT];   /* all rows, by the final model */
} rf_diagnosis;

typedef struct {
    const rf_effect *candidates;  /* NULL: every effect */
    size_t ncandidates;
    rf_rig_options rig;
    /* threads for the rig runs of the fits: 0 = the number of cores, 1 =
     * the caller's only; the diagnosis is the same for every value */
    unsigned nthreads;
    /* called after each candidate, the refit of the chosen one and each
     * step of the compound stage, on the caller's thread (may be NULL), e.g.
     * for progress; done == total at the end */
    void (*progress)(void *ctx, size_t done, size_t total, const char *effect);
    void *ctx;
} rf_diag_options;

rf_diag_options rf_diag_options_default(void);

/* Diagnose quarter-car model m against meas (parsed against m's system).
 * RF_EINVAL for a non-quarter model, fewer than RF_DIAG_MIN_ROWS rows. */
#define RF_DIAG_MIN_ROWS 4
/* Below this many rows a diagnosis is reported as unsure whatever the
 * scores: the scatter cannot be estimated and one held-out row decides. */
#define RF_DIAG_FEW_ROWS 24
rf_status rf_diagnose(const rf_model *m, const rf_measured *meas,
                      const rf_diag_options *opt, rf_diagnosis *out);

/* Model amplitude and phase of every row with an effect (for tables). */
rf_status rf_diagnose_predict(const rf_model *m, const rf_measured *meas,
                              rf_effect e, const double *params,
                              const rf_rig_options *rig, double *amp, double *phase_deg);

#ifdef __cplusplus
}
#endif

#endif
