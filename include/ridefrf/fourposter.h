/* ridefrf — four-poster diagnosis: half and full cars on a rig with a pad
 * under each wheel (doc/diagnose.md, four-poster rigs).
 *
 * The rows of a MEASURED table (measured.h) each name the pads they drive
 * (a wheel alone, or heave, pitch, roll, warp). The linear prediction of a
 * row is the FRF of its output to that pad pattern,
 *     H(ω) = Σ_w sign_w · H_w(ω),
 * H_w the response to wheel w's pad alone (frf.h) and sign_w from
 * rf_pad_signs, times road_amp_m.
 *
 * The diagnosis follows the quarter-car route (diagnose.h): the scatter
 * estimated from the data, rows held out of every fit (the middle road
 * amplitude, every third frequency), each candidate fitted on the other rows
 * by a bounded search in ln(parameter) with a robust loss over amplitudes
 * and phases, predicted exactly, ranked by held-out loss plus 2 per
 * parameter with parsimony; a second effect when the pair predicts the
 * held-out rows clearly better. Candidates: `param_KEY` for every key of the
 * model (the seat's position excepted), `tire_damping_f` / `_r` where the
 * model has no tire damping on that axle and `damper_topmount_C` at each
 * corner C (linear: exact in the frequency domain); when the residual
 * depends on the pad amplitude (more than 3 times what the scatter gives)
 * or the rows' means and harmonics exceed their scatter 3 times
 * (harmonic_z), also the nonlinear effects at each corner, screened by
 * describing functions and the best RF_FP_EXACT of them fitted with the
 * four-poster rig (rig_car.h). The loss reads the rows' mean and 2nd and 3rd
 * harmonics where the table gives them, as the quarter-car route does; an
 * asymmetric damper (damper_asym_C, c_comp and c_reb) is screened along
 * c_comp = c_reb (the fundamental sees only their mean), then fitted to the
 * mean and second harmonic by describing functions and Newton steps on the
 * rig. A key the data barely depend on (roll inertia or an
 * anti-roll bar under heave and pitch alone) is listed as undetermined
 * instead of ranked. */
#ifndef RIDEFRF_FOURPOSTER_H
#define RIDEFRF_FOURPOSTER_H

#include <stddef.h>
#include "ridefrf/diagnose.h"
#include "ridefrf/measured.h"
#include "ridefrf/rig_car.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RF_FP_NAME_MAX 24
#define RF_FP_MAX_CAND 56
/* Nonlinear corner candidates fitted with the rig after the screening. */
#define RF_FP_EXACT 2
#define RF_FP_MAX_EFFECTS 2
/* Series (output, input) whose gaps are reported per band. */
#define RF_FP_MAX_SERIES (RF_PAD_COUNT * RF_MAX_OUTPUT)

/* An effect: none, one model key set to a value (param_KEY; tire damping
 * missing on one axle, tire_damping_f / tire_damping_r, sets ctf / ctr), or
 * an effect at one corner (rig_car.h: friction_susp_fl, friction_body_rr,
 * damper_topmount_f, tire_liftoff_rl, tire_stiffening_fr, one parameter;
 * damper_asym_rl, two: c_comp and c_reb). */
typedef struct {
    char name[RF_FP_NAME_MAX];    /* "none", "param_ksr", "tire_damping_r", "friction_susp_fl" */
    int key;                      /* rf_key it sets, -1 otherwise */
    int corner;                   /* rf_corner_kind at one corner, -1 otherwise */
    int wheel;                    /* that corner's wheel */
    const char *param;            /* its parameter's name ("ksr", "ct", "F"), NULL for none */
    const char *param2;           /* its second parameter's ("c_reb"), NULL for one */
} rf_fp_effect;

typedef struct {
    rf_fp_effect effect;
    double value, sigma;          /* fitted on all rows (rank 1) or = train_value */
    double train_value;           /* fitted without the held-out rows */
    double lo, hi;                /* search range (of both parameters) */
    /* the second parameter (damper_asym's c_reb; NaN for one-parameter effects) */
    double value2, sigma2, train_value2;
    double loss_heldout, score;
    double gap_after_db, heldout_gap_after_db;
    double band_gap_db[RF_BAND_COUNT];
    int at_bound;
} rf_fp_candidate;

/* The gap of one (output, input) series per band, dB RMS of
 * 20 log10(model/measured), bare and with the final model (NaN: no rows). */
typedef struct {
    size_t output;
    int input;
    double before_db[RF_BAND_COUNT], after_db[RF_BAND_COUNT];
    size_t nrows;
} rf_fp_series;

typedef struct {
    double gap_before_db, heldout_gap_before_db;
    double band_gap_before_db[RF_BAND_COUNT];
    /* where the bare residual concentrates: the (output, input, band) with the
     * largest share of the squared dB residual (at least two rows) */
    size_t gap_output;
    int gap_input;
    rf_band gap_band;
    double gap_f_lo_hz, gap_f_hi_hz;
    /* modes of the bare model: the body's heave, pitch and roll (NaN when the
     * model lacks one) and the range of its wheel-hop modes; bands: body from
     * the lowest body mode /√2 to the highest ·√2, wheel hop likewise */
    double heave_hz, pitch_hz, roll_hz, wheel_hop_lo_hz, wheel_hop_hi_hz;
    double band_lo[RF_BAND_COUNT + 1];
    double noise_amp_rel, noise_phase_deg;
    int scatter_assumed;
    double amp_dependence_db, amp_dependence_z;   /* as in rf_diagnosis */
    /* rows with mean or harmonic columns: the noise floor of the harmonics and
     * the scatter of the mean relative to the fundamental (as in
     * rf_diagnosis), and the bare model's RMS harmonic residual in those
     * units, sqrt(loss / terms) (NaN without such columns; noise alone ~1) */
    double noise_floor_rel, noise_mean_rel, harmonic_z;
    double heldout_amp_m;                         /* NaN when only frequencies */
    size_t n_rows, n_heldout;
    size_t ncand;
    rf_fp_candidate cand[RF_FP_MAX_CAND];         /* ranked, best first */
    /* keys the data do not determine: moving them over their whole search
     * range changes the fit loss by less than one scatter unit */
    size_t nundetermined;
    rf_fp_effect undetermined[RF_FP_MAX_CAND];
    int unsure;
    char why[240];                                /* one sentence when unsure */
    size_t nscreened;             /* nonlinear corner candidates dropped at the
                                     describing-function screening */
    /* the final model */
    size_t neffects;
    rf_fp_effect effects[RF_FP_MAX_EFFECTS];
    double effect_value[RF_FP_MAX_EFFECTS];
    double effect_sigma[RF_FP_MAX_EFFECTS];   /* 1-sigma, the other term held at its fit */
    double effect_value2[RF_FP_MAX_EFFECTS];  /* second parameters (NaN: none), */
    double effect_sigma2[RF_FP_MAX_EFFECTS];  /* as rf_fp_candidate's */
    int effects_at_bound;
    double final_gap_after_db, final_heldout_gap_after_db;
    double final_band_gap_db[RF_BAND_COUNT];
    size_t nseries;
    rf_fp_series series[RF_FP_MAX_SERIES];
} rf_fp_diagnosis;

/* The candidates for model m (none first, the linear ones, then the
 * nonlinear corner effects); returns their count. */
size_t rf_fourposter_candidates(const rf_model *m, rf_fp_effect *out, size_t max);
/* The candidate called name for model m; RF_EINVAL when m has none such. */
rf_status rf_fourposter_effect_find(const rf_model *m, const char *name, rf_fp_effect *out);

/* Amplitude (SI units of the output) and phase (deg, relative to the pads'
 * reference, measured.h) of every row of meas predicted by model m with the
 * effects e[0..n), n <= 2, at values v (second parameters v2, NULL when
 * none): linear ones by the FRF, corner effects by the rig on nthreads
 * threads (0: the number of cores), as the diagnosis predicts its final
 * model (rf_fp_diagnosis's effects, effect_value, effect_value2). RF_EINVAL
 * for a quarter car or a model the effects make invalid; RF_ENOMEM. */
rf_status rf_fourposter_predict(const rf_model *m, const rf_fp_effect *e, const double *v,
                                const double *v2, size_t n, const rf_measured *meas,
                                unsigned nthreads, double *amp, double *phase_deg);

typedef struct {
    /* threads for the rig runs of a prediction: 0 = the number of cores, 1
     * = the caller's only; the diagnosis is the same for every value */
    unsigned nthreads;
    /* called on the caller's thread after each candidate's fit, each exact
     * refit and at the end (done == total), e.g. for progress; may be NULL */
    void (*progress)(void *ctx, size_t done, size_t total, const char *effect);
    void *ctx;
} rf_fp_options;

/* Diagnose half or full car m (without a seat's position keys varied)
 * against meas (parsed against m's system). cands (NULL: every candidate)
 * as rf_fourposter_candidates gives them; opt NULL: one thread, no
 * progress. RF_EINVAL for a quarter car, fewer than RF_DIAG_MIN_ROWS rows;
 * RF_ENOMEM. */
rf_status rf_fourposter_diagnose(const rf_model *m, const rf_measured *meas,
                                 const rf_fp_effect *cands, size_t ncand,
                                 const rf_fp_options *opt, rf_fp_diagnosis *out);

#ifdef __cplusplus
}
#endif

#endif
