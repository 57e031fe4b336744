/* ridefrf — the unmodelled effects of doc/interface.md §13: names, parameters,
 * bounds, and the prediction of a measured test point with an effect added
 * to a quarter-car model.
 *
 * Linear effects (tire damping, an elastic damper mount, a wrong parameter)
 * are predicted exactly in the frequency domain; nonlinear ones (friction,
 * asymmetric damper, lift-off, progressive tire) either by the virtual rig
 * (exact, the reference) or by describing functions (fast, approximate;
 * see rf_effect_predict_df for where they hold). */
#ifndef RIDEFRF_EFFECTS_H
#define RIDEFRF_EFFECTS_H

#include <stddef.h>
#include "ridefrf/model.h"
#include "ridefrf/rig.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RF_EFFECT_NONE = 0,
    RF_EFFECT_FRICTION_BODY, RF_EFFECT_FRICTION_SUSP, RF_EFFECT_DAMPER_ASYM,
    RF_EFFECT_DAMPER_TOPMOUNT, RF_EFFECT_TIRE_LIFTOFF, RF_EFFECT_TIRE_STIFFENING,
    RF_EFFECT_TIRE_DAMPING, RF_EFFECT_PARAM_MS, RF_EFFECT_PARAM_MU,
    RF_EFFECT_PARAM_KS, RF_EFFECT_PARAM_CS, RF_EFFECT_PARAM_KT,
    RF_EFFECT_COUNT
} rf_effect;

#define RF_EFFECT_MAX_PARAMS 2

const char *rf_effect_name(rf_effect e);
/* The effect called name, or -1. */
int rf_effect_find(const char *name);
size_t rf_effect_nparams(rf_effect e);
const char *rf_effect_param_name(rf_effect e, size_t i);
/* 1 when the effect keeps the model linear (amplitude-independent). */
int rf_effect_is_linear(rf_effect e);

/* Search range of each parameter for a quarter-car model m, [lo, hi] > 0,
 * scaled from the vehicle (documented in effects.c) so that it carries over
 * to other vehicles and magnitudes. */
void rf_effect_bounds(rf_effect e, const rf_model *m, double lo[RF_EFFECT_MAX_PARAMS],
                      double hi[RF_EFFECT_MAX_PARAMS]);

/* Turn an effect with parameters p into a changed model and rig effects
 * (*m = base with the key of a linear param_* / tire_damping effect set, *fx
 * the rig effect; p[i] taken as they are, unchecked). */
void rf_effect_apply(rf_effect e, const double *p, const rf_model *base, rf_model *m,
                     rf_rig_effects *fx);

/* One effect with its parameters (p[i] for rf_effect_param_name(effect, i);
 * the rest unused). */
typedef struct {
    rf_effect effect;
    double p[RF_EFFECT_MAX_PARAMS];
} rf_effect_term;

/* Several effects combined: *m = base and *fx = rf_rig_effects_none(), then
 * each term in order sets its quantities: a model-changing term
 * (tire_damping, param_*) the model key of its parameter's name, a rig term
 * its field of *fx (friction_body -> friction_body_n, damper_asym ->
 * c_comp, c_reb, ...). A NaN parameter means "not given": damper_asym then
 * leaves that coefficient to the model cs, tire_liftoff takes the static
 * load (ms + mu) g of the model as changed by all the terms. Values are
 * checked: friction F >= 0, damper coefficients >= 0, kb > 0, static load > 0
 * (N); model keys are not (rf_model_validate the result). Returns RF_OK,
 * RF_EINVAL for NULL arguments (t may be NULL when n = 0), an unknown effect,
 * a bad value, or two terms setting the same quantity; *m and *fx are then
 * unspecified. */
rf_status rf_effect_apply_terms(const rf_effect_term *t, size_t n, const rf_model *base,
                                rf_model *m, rf_rig_effects *fx);

/* The checks of rf_effect_apply_terms alone, with the first problem as
 * "EFFECT: problem" in err (e.g. "friction_body: F must be >= 0 (N)",
 * "param_ms: ms is set twice (also by param_ms)"). */
rf_status rf_effect_terms_check(const rf_effect_term *t, size_t n, const rf_model *base,
                                char *err, size_t errlen);

/* Steady-state harmonics of every quarter-car output at road amplitude
 * road_amp_m and f_hz with the effect added: exact frequency-domain
 * solution for linear effects, the virtual rig (opt) for the others. */
rf_status rf_effect_predict(rf_effect e, const double *p, const rf_model *base,
                            const rf_rig_options *opt, double f_hz, double road_amp_m,
                            rf_rig_harmonics out[RF_RIG_NOUT]);

/* The harmonics with several effects combined (rf_effect_apply_terms):
 * exact in the frequency domain when every term is linear, else by the rig
 * (opt) or, with df, by describing functions. RF_EINVAL as
 * rf_effect_apply_terms. */
rf_status rf_effect_predict_terms(const rf_effect_term *t, size_t n, const rf_model *base,
                                  const rf_rig_options *opt, int df, double f_hz,
                                  double road_amp_m, rf_rig_harmonics out[RF_RIG_NOUT]);

/* The same by describing functions (describing.h) for nonlinear effects:
 * microseconds instead of milliseconds, approximate where elements stick or
 * contact is lost for much of the cycle. */
rf_status rf_effect_predict_df(rf_effect e, const double *p, const rf_model *base,
                               double f_hz, double road_amp_m,
                               rf_rig_harmonics out[RF_RIG_NOUT]);

#ifdef __cplusplus
}
#endif

#endif
