/* ridefrf — effect registry and prediction (see effects.h). */
#include <math.h>
#include <string.h>
#include "ridefrf/closed.h"
#include "ridefrf/describing.h"
#include "ridefrf/effects.h"
#include "ridefrf/system.h"
#include "internal.h"

static const struct {
    const char *name;
    size_t np;
    const char *param[RF_EFFECT_MAX_PARAMS];
    int linear;
    rf_key key;        /* the model key it changes, for param_* and tire_damping */
} info[RF_EFFECT_COUNT] = {
    {"none", 0, {NULL, NULL}, 1, RF_KEY_COUNT},
    {"friction_body", 1, {"F", NULL}, 0, RF_KEY_COUNT},
    {"friction_susp", 1, {"F", NULL}, 0, RF_KEY_COUNT},
    {"damper_asym", 2, {"c_comp", "c_reb"}, 0, RF_KEY_COUNT},
    {"damper_topmount", 1, {"kb", NULL}, 1, RF_KEY_COUNT},
    {"tire_liftoff", 1, {"static_load", NULL}, 0, RF_KEY_COUNT},
    {"tire_stiffening", 1, {"k3", NULL}, 0, RF_KEY_COUNT},
    {"tire_damping", 1, {"ct", NULL}, 1, RF_K_CT},
    {"param_ms", 1, {"ms", NULL}, 1, RF_K_MS},
    {"param_mu", 1, {"mu", NULL}, 1, RF_K_MU},
    {"param_ks", 1, {"ks", NULL}, 1, RF_K_KS},
    {"param_cs", 1, {"cs", NULL}, 1, RF_K_CS},
    {"param_kt", 1, {"kt", NULL}, 1, RF_K_KT},
};

const char *rf_effect_name(rf_effect e)
{
    return (unsigned)e < RF_EFFECT_COUNT ? info[e].name : NULL;
}

int rf_effect_find(const char *name)
{
    int e;
    for (e = 0; e < RF_EFFECT_COUNT; e++)
        if (strcmp(name, info[e].name) == 0) return e;
    return -1;
}

size_t rf_effect_nparams(rf_effect e) { return info[e].np; }

const char *rf_effect_param_name(rf_effect e, size_t i)
{
    return i < info[e].np ? info[e].param[i] : NULL;
}

int rf_effect_is_linear(rf_effect e) { return info[e].linear; }

/* Search ranges, all relative to the vehicle:
 *  friction F: 0.05% .. 30% of the static tire load (stick-slip appears
 *    well inside; beyond 30% the body barely moves at rig amplitudes);
 *  damper coefficients: cs/10 .. 10 cs;
 *  top-mount kb: 0.3 ks .. 3000 ks (stiffer is indistinguishable from rigid);
 *  lift-off static load: 2% .. 300% of (ms + mu) g;
 *  tire k3: kt/d² · [1e-4, 1e4], d = (ms + mu) g / kt the static tire
 *    deflection (k3 d² = kt doubles the stiffness at that deflection);
 *  ct: 0.1% .. 100% of critical wheel damping 2√(kt mu);
 *  parameter errors: a factor 1/4 .. 4 of the model value. */
void rf_effect_bounds(rf_effect e, const rf_model *m, double lo[RF_EFFECT_MAX_PARAMS],
                      double hi[RF_EFFECT_MAX_PARAMS])
{
    const double *v = m->v;
    double load = (v[RF_K_MS] + v[RF_K_MU]) * RF_G;
    double cs = v[RF_K_CS] > 0 ? v[RF_K_CS] : 0.3 * 2 * sqrt(v[RF_K_KS] * v[RF_K_MS]);
    double dstat = load / v[RF_K_KT];
    switch (e) {
    case RF_EFFECT_FRICTION_BODY:
    case RF_EFFECT_FRICTION_SUSP: lo[0] = 5e-4 * load; hi[0] = 0.3 * load; break;
    case RF_EFFECT_DAMPER_ASYM: lo[0] = lo[1] = 0.1 * cs; hi[0] = hi[1] = 10 * cs; break;
    case RF_EFFECT_DAMPER_TOPMOUNT: lo[0] = 0.3 * v[RF_K_KS]; hi[0] = 3000 * v[RF_K_KS]; break;
    case RF_EFFECT_TIRE_LIFTOFF: lo[0] = 0.02 * load; hi[0] = 3 * load; break;
    case RF_EFFECT_TIRE_STIFFENING:
        lo[0] = 1e-4 * v[RF_K_KT] / (dstat * dstat);
        hi[0] = 1e4 * v[RF_K_KT] / (dstat * dstat);
        break;
    case RF_EFFECT_TIRE_DAMPING:
        lo[0] = 1e-3 * 2 * sqrt(v[RF_K_KT] * v[RF_K_MU]);
        hi[0] = 2 * sqrt(v[RF_K_KT] * v[RF_K_MU]);
        break;
    case RF_EFFECT_NONE: break;
    default: lo[0] = 0.25 * v[info[e].key]; hi[0] = 4 * v[info[e].key]; break;
    }
}

/* The quantities the effects set: the rig effects' fields, then the model
 * keys (FX_KEY + key). */
enum { FX_FRICTION_BODY, FX_FRICTION_SUSP, FX_C_COMP, FX_C_REB, FX_KB, FX_STATIC_LOAD, FX_K3,
       FX_KEY, FX_COUNT = FX_KEY + RF_KEY_COUNT };

/* The quantity set by parameter i of effect e (i < its nparams) and its id. */
static double *field(rf_effect e, size_t i, rf_model *m, rf_rig_effects *fx, size_t *id)
{
    switch (e) {
    case RF_EFFECT_FRICTION_BODY: *id = FX_FRICTION_BODY; return &fx->friction_body_n;
    case RF_EFFECT_FRICTION_SUSP: *id = FX_FRICTION_SUSP; return &fx->friction_susp_n;
    case RF_EFFECT_DAMPER_ASYM:
        *id = i == 0 ? FX_C_COMP : FX_C_REB;
        return i == 0 ? &fx->c_comp : &fx->c_reb;
    case RF_EFFECT_DAMPER_TOPMOUNT: *id = FX_KB; return &fx->kb;
    case RF_EFFECT_TIRE_LIFTOFF: *id = FX_STATIC_LOAD; return &fx->static_load_n;
    case RF_EFFECT_TIRE_STIFFENING: *id = FX_K3; return &fx->k3;
    default:   /* tire_damping and param_*: a model key */
        *id = FX_KEY + (size_t)info[e].key;
        m->set[info[e].key] = 1;
        return &m->v[info[e].key];
    }
}

void rf_effect_apply(rf_effect e, const double *p, const rf_model *base, rf_model *m,
                     rf_rig_effects *fx)
{
    size_t i;
    *m = *base;
    *fx = rf_rig_effects_none();
    for (i = 0; i < info[e].np; i++) {
        size_t id;
        *field(e, i, m, fx, &id) = p[i];
    }
}

/* The static tire load of a model, N. */
static double static_load(const rf_model *m) { return (m->v[RF_K_MS] + m->v[RF_K_MU]) * RF_G; }

/* What is wrong with the value p (after the defaults) of a parameter of
 * effect e, or NULL. */
static const char *value_problem(rf_effect e, double p)
{
    switch (e) {
    case RF_EFFECT_FRICTION_BODY:
    case RF_EFFECT_FRICTION_SUSP: return p >= 0 ? NULL : "F must be >= 0 (N)";
    case RF_EFFECT_DAMPER_ASYM: return p >= 0 ? NULL : "coefficients must be >= 0 (N s/m)";
    case RF_EFFECT_DAMPER_TOPMOUNT: return p > 0 ? NULL : "kb must be > 0 (N/m)";
    case RF_EFFECT_TIRE_LIFTOFF: return p > 0 ? NULL : "static_load must be > 0 (N)";
    default: return NULL;   /* k3 of either sign; model keys: rf_model_validate */
    }
}

/* Map the terms in order (see rf_effect_apply_terms); the first problem
 * in err. */
static rf_status map_terms(const rf_effect_term *t, size_t n, const rf_model *base,
                           rf_model *m, rf_rig_effects *fx, char *err, size_t errlen)
{
    size_t by[FX_COUNT] = {0};   /* which term set each quantity, + 1 (0: none yet) */
    size_t i, k;
    *m = *base;
    *fx = rf_rig_effects_none();
    if (n > 0 && !t) return RF_EINVAL;
    for (i = 0; i < n; i++) {
        rf_effect e = t[i].effect;
        if ((unsigned)e >= RF_EFFECT_COUNT) {
            rf_errorf(err, errlen, "effect %d: unknown", (int)e);
            return RF_EINVAL;
        }
        for (k = 0; k < info[e].np; k++) {
            double v = t[i].p[k], *f;
            const char *why;
            size_t id;
            if (isnan(v)) {   /* not given: keep the model cs, or take its static load */
                if (e == RF_EFFECT_DAMPER_ASYM) continue;
                if (e == RF_EFFECT_TIRE_LIFTOFF) v = static_load(m);
            }
            f = field(e, k, m, fx, &id);
            if (by[id]) {
                rf_errorf(err, errlen, "%s: %s is set twice (also by %s)", info[e].name,
                          info[e].param[k], info[t[by[id] - 1].effect].name);
                return RF_EINVAL;
            }
            if ((why = value_problem(e, v)) != NULL) {
                rf_errorf(err, errlen, "%s: %s", info[e].name, why);
                return RF_EINVAL;
            }
            by[id] = i + 1;
            *f = v;
        }
    }
    /* a lift-off without a load takes the static load of the vehicle as changed */
    for (i = 0; i < n; i++)
        if (t[i].effect == RF_EFFECT_TIRE_LIFTOFF && isnan(t[i].p[0]))
            fx->static_load_n = static_load(m);
    return RF_OK;
}

rf_status rf_effect_apply_terms(const rf_effect_term *t, size_t n, const rf_model *base,
                                rf_model *m, rf_rig_effects *fx)
{
    if (!base || !m || !fx) return RF_EINVAL;
    return map_terms(t, n, base, m, fx, NULL, 0);
}

rf_status rf_effect_terms_check(const rf_effect_term *t, size_t n, const rf_model *base,
                                char *err, size_t errlen)
{
    rf_model m;
    rf_rig_effects fx;
    if (!base) return RF_EINVAL;
    return map_terms(t, n, base, &m, &fx, err, errlen);
}

static void put(rf_rig_harmonics *h, double complex x, double amp)
{
    double ph = carg(x) * (360.0 / RF_TWO_PI);
    h->amp = cabs(x) * amp;
    h->phase_deg = ph <= -180.0 ? ph + 360.0 : ph;
    h->mean = h->h2_amp = h->h3_amp = 0.0;
}

/* Exact frequency-domain solution of model m with linear rig effects (an
 * elastic damper mount kb, infinite when rigid). */
static void predict_linear(const rf_model *m, const rf_rig_effects *fx, double f_hz,
                           double road_amp_m, rf_rig_harmonics out[RF_RIG_NOUT])
{
    const double *v = m->v;
    double complex s = CMPLX(0.0, RF_TWO_PI * f_hz), damper = v[RF_K_CS] * s;
    if (isfinite(fx->kb)) damper = damper * fx->kb / (fx->kb + damper);
    rf_closed c = rf_closed_quarter_impedance(v[RF_K_MS], v[RF_K_MU], v[RF_K_KS] + damper,
                                              v[RF_K_KT] + v[RF_K_CT] * s, f_hz);
    /* phases are relative to the road's sin, as the rig reports them */
    put(&out[RF_RIG_ZS], c.ts, road_amp_m);
    put(&out[RF_RIG_ZU], c.tu, road_amp_m);
    put(&out[RF_RIG_ZS_ACC], c.ts_acc, road_amp_m);
    put(&out[RF_RIG_ZU_ACC], c.tu_acc, road_amp_m);
    put(&out[RF_RIG_TRAVEL], c.travel, road_amp_m);
    put(&out[RF_RIG_TIRE_FORCE], c.tire_force, road_amp_m);
}

rf_status rf_effect_predict(rf_effect e, const double *p, const rf_model *base,
                            const rf_rig_options *opt, double f_hz, double road_amp_m,
                            rf_rig_harmonics out[RF_RIG_NOUT])
{
    rf_model m;
    rf_rig_effects fx;
    if ((unsigned)e >= RF_EFFECT_COUNT || base->kind != RF_QUARTER) return RF_EINVAL;
    rf_effect_apply(e, p, base, &m, &fx);
    if (!info[e].linear) return rf_rig_point(&m, &fx, opt, f_hz, road_amp_m, out);
    predict_linear(&m, &fx, f_hz, road_amp_m, out);
    return RF_OK;
}

rf_status rf_effect_predict_df(rf_effect e, const double *p, const rf_model *base,
                               double f_hz, double road_amp_m,
                               rf_rig_harmonics out[RF_RIG_NOUT])
{
    rf_model m;
    rf_rig_effects fx;
    if ((unsigned)e >= RF_EFFECT_COUNT || base->kind != RF_QUARTER) return RF_EINVAL;
    rf_effect_apply(e, p, base, &m, &fx);
    if (!info[e].linear) return rf_describing_point(&m, &fx, f_hz, road_amp_m, out);
    predict_linear(&m, &fx, f_hz, road_amp_m, out);
    return RF_OK;
}

rf_status rf_effect_predict_terms(const rf_effect_term *t, size_t n, const rf_model *base,
                                  const rf_rig_options *opt, int df, double f_hz,
                                  double road_amp_m, rf_rig_harmonics out[RF_RIG_NOUT])
{
    rf_model m;
    rf_rig_effects fx;
    size_t i;
    int linear = 1;
    rf_status st;
    if (!base || base->kind != RF_QUARTER || (n && !t)) return RF_EINVAL;
    if ((st = rf_effect_apply_terms(t, n, base, &m, &fx)) != RF_OK) return st;
    for (i = 0; i < n; i++) linear &= info[t[i].effect].linear;
    if (linear) {
        predict_linear(&m, &fx, f_hz, road_amp_m, out);
        return RF_OK;
    }
    return df ? rf_describing_point(&m, &fx, f_hz, road_amp_m, out)
              : rf_rig_point(&m, &fx, opt, f_hz, road_amp_m, out);
}
