/* ridefrf diagnose on records of any excitation: several experiments, an
 * actuator force, a held-out record (the library work is records.c). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "diagnose_records.h"
#include "diagnose_report.h"
#include "ridefrf/json.h"
#include "ridefrf/measured.h"
#include "ridefrf/records.h"
#include "ridefrf/timeseries.h"

typedef struct {
    rf_timeseries ts;
    rf_record rec;
    double x0[RF_MAX_DOF];   /* a free decay's released state */
} loaded;

static int load_record(const char *path, const rf_system *s, loaded *l)
{
    char err[1024];
    size_t j;
    if (rf_timeseries_load(path, s, &l->ts, err, sizeof err) != RF_OK)
        return cli_fail("diagnose", "%s", err);
    memset(&l->rec, 0, sizeof l->rec);
    l->rec.ns = l->ts.n;
    l->rec.dt_s = (l->ts.t[l->ts.n - 1] - l->ts.t[0]) / (double)(l->ts.n - 1);
    for (j = 0; j < l->ts.nroad; j++) l->rec.u[j] = l->ts.road[j];
    l->rec.act = l->ts.act;
    l->rec.nout = l->ts.nout;
    for (j = 0; j < l->ts.nout; j++) {
        l->rec.out[j] = l->ts.out[j];
        l->rec.y[j] = l->ts.y[j];
    }
    l->rec.name = path;
    return 0;
}

/* Column list of a record, for messages: "zs zu (actuator)". */
static void columns(const rf_system *s, const rf_record *r, char *buf, size_t len)
{
    size_t j, n = 0;
    buf[0] = '\0';
    for (j = 0; j < r->nout && n + RF_NAME_MAX + 2 < len; j++) {
        rf_output o;
        rf_system_output(s, r->out[j], &o);
        n += (size_t)snprintf(buf + n, len - n, "%s%s", j ? " " : "", o.name);
    }
    if (r->act && n + 12 < len) snprintf(buf + n, len - n, " actuator");
}

static int same_columns(const rf_record *a, const rf_record *b)
{
    size_t j;
    if (a->nout != b->nout || (a->act != NULL) != (b->act != NULL)) return 0;
    for (j = 0; j < a->nout; j++)
        if (a->out[j] != b->out[j]) return 0;
    return 1;
}

static const char *effect_name(const rf_update_param *p, char *buf, size_t len)
{
    snprintf(buf, len, "param_%s", p->name);
    return buf;
}

/* "effect" and "params" of linear term p (the object left open). */
static void json_param_head(rf_json *j, const rf_update_param *p)
{
    char nm[RF_NAME_MAX + 8];
    rf_json_key(j, "effect"); rf_json_string(j, effect_name(p, nm, sizeof nm));
    rf_json_key(j, "params");
    rf_json_begin_object(j);
    rf_json_key(j, p->name); rf_json_number(j, p->value);
    rf_json_end_object(j);
}

static void json_effect(rf_json *j, const rf_update_param *p)
{
    rf_json_begin_object(j);
    json_param_head(j, p);
    rf_json_key(j, "params_sigma");
    rf_json_begin_object(j);
    rf_json_key(j, p->name); rf_json_number(j, p->sigma);
    rf_json_end_object(j);
    rf_json_key(j, "model_value"); rf_json_number(j, p->file_value);
    rf_json_end_object(j);
}

/* A nonlinear effect as an entry of effects/ranking (left open). */
static void json_nl_effect(rf_json *j, const rf_nlrec_effect *e, int sigma)
{
    rf_json_begin_object(j);
    rf_json_key(j, "effect"); rf_json_string(j, rf_effect_name(e->effect));
    rf_json_key(j, "params"); cli_json_effect_params(j, e->effect, e->p);
    if (sigma) { rf_json_key(j, "params_sigma"); cli_json_effect_params(j, e->effect, e->sigma); }
}

/* The terms of the final model, most important first: nonlinear effects
 * (nl set, i into d->nl.eff) and linear terms (i into d->up.p). */
typedef struct {
    int nl;
    size_t i;
} term_ref;

static size_t terms_of(const rf_records_diagnosis *d, term_ref *t)
{
    size_t a = 0, b = 0, n = 0;
    while (a < d->nl.neffect || b < d->up.nterm) {
        int nl = a < d->nl.neffect &&
                 (b == d->up.nterm || d->nl.eff[a].importance >= d->up.p[d->up.term[b]].importance);
        t[n].nl = nl;
        t[n++].i = nl ? a++ : d->up.term[b++];
    }
    return n;
}

/* A term that is a finding (an at-bound key is not). */
static int is_finding(const rf_records_diagnosis *d, const term_ref *t)
{
    return t->nl || d->up.p[t->i].state == RF_UP_FOUND;
}

static const char *state_name(rf_up_state st)
{
    static const char *const n[] = {"not determined by the data", "not needed", "found",
                                    "agrees with the file", "at a search limit"};
    return n[st];
}

/* A half or full car's friction at one corner: "friction_susp_fl". */
static const char *corner_name(const rf_records_diagnosis *d, const rf_system *s, size_t i,
                               char *buf, size_t len)
{
    snprintf(buf, len, "%s_%s", rf_corner_kind_name(d->corner[i].kind),
             s->wheel[d->corner[i].wheel]);
    return buf;
}

/* "effect" and "params" of corner i. */
static void json_corner_head(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                             size_t i)
{
    char nm[RF_NAME_MAX + 16];
    rf_json_key(j, "effect"); rf_json_string(j, corner_name(d, s, i, nm, sizeof nm));
    rf_json_key(j, "params");
    rf_json_begin_object(j);
    rf_json_key(j, "F"); rf_json_number(j, d->corner[i].p[0]);
    rf_json_end_object(j);
}

static void json_corner(rf_json *j, const rf_records_diagnosis *d, const rf_system *s, size_t i,
                        int sigma)
{
    rf_json_begin_object(j);
    json_corner_head(j, d, s, i);
    if (sigma) {
        rf_json_key(j, "params_sigma");
        rf_json_begin_object(j);
        rf_json_key(j, "F"); rf_json_number(j, d->corner_sigma[i]);
        rf_json_end_object(j);
    } else {
        rf_json_key(j, "heldout_gap_after_db"); rf_json_number(j, d->heldout_gap_after_db);
    }
    rf_json_end_object(j);
}

/* "noise": the figure over the columns that move and per output how. */
static void json_noise(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                       const rf_record *r)
{
    size_t i;
    rf_json_key(j, "noise");
    rf_json_begin_object(j);
    rf_json_key(j, "nrmse"); rf_json_number(j, d->noise_nrmse);
    rf_json_key(j, "outputs");
    rf_json_begin_object(j);
    for (i = 0; i < r->nout; i++) {
        rf_output o;
        rf_system_output(s, r->out[i], &o);
        rf_json_key(j, o.name);
        rf_json_begin_object(j);
        rf_json_key(j, "nrmse"); rf_json_number(j, d->noise[i].nrmse);
        rf_json_key(j, "estimate"); rf_json_string(j, rf_rec_noise_name(d->noise[i].how));
        rf_json_end_object(j);
    }
    rf_json_end_object(j);
    rf_json_end_object(j);
}

static void json_shape(rf_json *j, const char *key, const rf_decay_shape *d)
{
    rf_json_key(j, key);
    rf_json_begin_object(j);
    rf_json_key(j, "half_cycles"); rf_json_number(j, (double)d->nhalf);
    rf_json_key(j, "f_hz"); rf_json_number(j, d->f_hz);
    rf_json_key(j, "decrement_early"); rf_json_number(j, d->decrement_early);
    rf_json_key(j, "decrement_late"); rf_json_number(j, d->decrement_late);
    rf_json_key(j, "first_amp"); rf_json_number(j, d->first_amp);
    rf_json_key(j, "rest"); rf_json_number(j, d->rest);
    rf_json_key(j, "friction_signature"); rf_json_bool(j, rf_decay_friction(d));
    rf_json_end_object(j);
}

/* A half or full car's gaps per output and pad, and the pads the estimate
 * takes. */
static void json_car_gaps(rf_json *j, const rf_records_diagnosis *d, const rf_system *s)
{
    rf_output o;
    size_t i;
    rf_json_key(j, "gaps");
    rf_json_begin_array(j);
    for (i = 0; i < d->ngaps; i++) {
        rf_system_output(s, d->gaps[i].output, &o);
        rf_json_begin_object(j);
        rf_json_key(j, "output"); rf_json_string(j, o.name);
        rf_json_key(j, "input"); rf_json_string(j, s->wheel[d->gaps[i].pad]);
        rf_json_key(j, "band"); rf_json_string(j, rf_band_name(d->gaps[i].band));
        rf_json_key(j, "gap_before_db"); rf_json_number(j, d->gaps[i].before_db);
        rf_json_key(j, "gap_after_db"); rf_json_number(j, d->gaps[i].after_db);
        rf_json_end_object(j);
    }
    rf_json_end_array(j);
    rf_json_key(j, "estimate_inputs");
    rf_json_begin_array(j);
    if (d->pads_separated) {
        rf_json_string(j, s->wheel[0]);
        rf_json_string(j, s->wheel[1]);
    } else {
        rf_json_string(j, s->wheel[d->ref_pad]);
    }
    rf_json_end_array(j);
}

/* The gaps, and the inputs the estimate relative to which they are taken. */
static void json_gaps(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                      const rf_record *rec)
{
    rf_output o;
    rf_system_output(s, d->gap_output, &o);
    cli_json_gaps(j, d->gap_before_db, d->gap_after_db, d->heldout_gap_before_db,
                  d->heldout_gap_after_db, o.name, s->nw > 1 ? s->wheel[d->gap_pad] : NULL,
                  d->gap_f_lo_hz, d->gap_f_hi_hz, d->gap_band);
    if (s->nw == 1 && rec[0].act) {
        rf_json_key(j, "estimate_inputs");
        rf_json_begin_array(j);
        rf_json_string(j, "road");
        if (!d->road_only) rf_json_string(j, "actuator");
        rf_json_end_array(j);
    }
    if (s->nw > 1) json_car_gaps(j, d, s);
}

/* "effect" and "params": the first of "effects" (the corners, then the
 * findings in order). */
static void json_first_effect(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                              const term_ref *t, size_t nt)
{
    size_t i;
    for (i = 0; i < nt && !is_finding(d, &t[i]); i++) continue;
    if (d->ncorner) {
        json_corner_head(j, d, s, 0);
    } else if (i < nt && t[i].nl) {
        const rf_nlrec_effect *e = &d->nl.eff[t[i].i];
        rf_json_key(j, "effect"); rf_json_string(j, rf_effect_name(e->effect));
        rf_json_key(j, "params"); cli_json_effect_params(j, e->effect, e->p);
    } else if (i < nt) {
        json_param_head(j, &d->up.p[t[i].i]);
    } else {
        rf_json_key(j, "effect"); rf_json_string(j, "none");
        rf_json_key(j, "params"); rf_json_begin_object(j); rf_json_end_object(j);
    }
}

/* "effects" (the findings) and "ranking" (every term). */
static void json_effects(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                         const term_ref *t, size_t nt)
{
    const rf_update_result *u = &d->up;
    size_t i;
    rf_json_key(j, "effects");
    rf_json_begin_array(j);
    for (i = 0; i < d->ncorner; i++) json_corner(j, d, s, i, 1);
    for (i = 0; i < nt; i++) {
        if (!is_finding(d, &t[i])) continue;
        if (t[i].nl) {
            json_nl_effect(j, &d->nl.eff[t[i].i], 1);
            rf_json_end_object(j);
        } else {
            json_effect(j, &u->p[t[i].i]);
        }
    }
    rf_json_end_array(j);
    rf_json_key(j, "ranking");
    rf_json_begin_array(j);
    for (i = 0; i < d->ncorner; i++) json_corner(j, d, s, i, 0);
    for (i = 0; i < nt; i++) {
        if (t[i].nl) {
            json_nl_effect(j, &d->nl.eff[t[i].i], 0);
        } else {
            rf_json_begin_object(j);
            json_param_head(j, &u->p[t[i].i]);
        }
        rf_json_key(j, "heldout_gap_after_db"); rf_json_number(j, d->heldout_gap_after_db);
        rf_json_key(j, "importance");
        rf_json_number(j, t[i].nl ? d->nl.eff[t[i].i].importance : u->p[t[i].i].importance);
        rf_json_end_object(j);
    }
    rf_json_end_array(j);
}

/* Every fitted parameter at a search limit: keys, effects' parameters,
 * corners. */
static void json_at_bound(rf_json *j, const rf_records_diagnosis *d, const rf_system *s)
{
    const rf_update_result *u = &d->up;
    size_t i, k;
    rf_json_key(j, "at_bound");
    rf_json_begin_array(j);
    for (i = 0; i < u->nparam; i++)
        if (u->p[i].state == RF_UP_AT_BOUND) rf_json_string(j, u->p[i].name);
    for (i = 0; i < d->nl.neffect; i++)
        for (k = 0; k < rf_effect_nparams(d->nl.eff[i].effect); k++)
            if (d->nl.eff[i].at_bound[k])
                rf_json_string(j, rf_effect_param_name(d->nl.eff[i].effect, k));
    for (i = 0; i < d->ncorner; i++)
        if (d->corner_at_bound[i]) {
            char nm[RF_NAME_MAX + 16];
            rf_json_string(j, corner_name(d, s, i, nm, sizeof nm));
        }
    rf_json_end_array(j);
}

/* "parameters", the fit's figures and the modes. */
static void json_fit(rf_json *j, const rf_records_diagnosis *d)
{
    const rf_update_result *u = &d->up;
    size_t i;
    rf_json_key(j, "parameters");
    rf_json_begin_object(j);
    for (i = 0; i < u->nparam; i++) {
        const rf_update_param *p = &u->p[i];
        rf_json_key(j, p->name);
        rf_json_begin_object(j);
        rf_json_key(j, "value"); rf_json_number(j, p->value);
        rf_json_key(j, "sigma"); rf_json_number(j, p->sigma);
        rf_json_key(j, "model_value"); rf_json_number(j, p->file_value);
        rf_json_key(j, "state"); rf_json_string(j, state_name(p->state));
        rf_json_end_object(j);
    }
    rf_json_end_object(j);
    rf_json_key(j, "nrmse_before"); rf_json_number(j, d->nrmse_before);
    rf_json_key(j, "nrmse_after"); rf_json_number(j, d->nrmse_after);
    rf_json_key(j, "noise_nrmse");
    rf_json_number(j, sqrt(u->noise_loss));
    rf_json_key(j, "excited_band_hz");
    rf_json_begin_array(j);
    rf_json_number(j, d->band_lo_hz);
    rf_json_number(j, d->band_hi_hz);
    rf_json_end_array(j);
    rf_json_key(j, "input_condition"); rf_json_number(j, d->input_cond);
    rf_json_key(j, "body_hz"); rf_json_number(j, d->body_hz);
    rf_json_key(j, "wheel_hop_hz"); rf_json_number(j, d->wheel_hop_hz);
    rf_json_key(j, "converged"); rf_json_bool(j, u->converged);
}

/* The free decays' shapes: measured, bare model, fitted model. */
static void json_decays(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                        const rf_record *rec, size_t nrec, const rf_record *hold)
{
    size_t i;
    rf_json_key(j, "friction_signature"); rf_json_bool(j, d->friction_signature);
    rf_json_key(j, "decay");
    rf_json_begin_array(j);
    for (i = 0; i < d->ndecay; i++) {
        const rf_record *R = d->decay[i].record < nrec ? &rec[d->decay[i].record] : hold;
        rf_output o;
        rf_system_output(s, R->out[d->decay[i].column], &o);
        rf_json_begin_object(j);
        rf_json_key(j, "record"); rf_json_string(j, R->name);
        rf_json_key(j, "output"); rf_json_string(j, o.name);
        json_shape(j, "measured", &d->decay[i].meas);
        json_shape(j, "bare", &d->decay[i].before);
        json_shape(j, "fitted", &d->decay[i].after);
        rf_json_end_object(j);
    }
    rf_json_end_array(j);
}

/* key: {output: value, ...} over the held-out record's outputs. */
static void json_per_output(rf_json *j, const char *key, const rf_system *s,
                            const rf_record *hold, const double *v)
{
    size_t i;
    rf_json_key(j, key);
    rf_json_begin_object(j);
    for (i = 0; i < hold->nout; i++) {
        rf_output o;
        rf_system_output(s, hold->out[i], &o);
        rf_json_key(j, o.name); rf_json_number(j, v[i]);
    }
    rf_json_end_object(j);
}

static void json_holdout(rf_json *j, const rf_records_diagnosis *d, const rf_system *s,
                         const rf_record *hold)
{
    rf_json_key(j, "holdout");
    rf_json_begin_object(j);
    rf_json_key(j, "gap_before_db"); rf_json_number(j, d->holdout_gap_before_db);
    rf_json_key(j, "gap_after_db"); rf_json_number(j, d->holdout_gap_after_db);
    json_per_output(j, "nrmse_before", s, hold, d->holdout_nrmse_before);
    json_per_output(j, "nrmse_after", s, hold, d->holdout_nrmse_after);
    rf_json_end_object(j);
}

static int write_json(const rf_records_diagnosis *d, const rf_system *s, const rf_record *rec,
                      size_t nrec, const rf_record *hold)
{
    rf_json j;
    term_ref t[RF_NLREC_MAX_EFFECTS + RF_UPDATE_MAX_PARAMS];
    size_t nt = terms_of(d, t);
    rf_json_init(&j, stdout);
    rf_json_begin_object(&j);
    rf_json_key(&j, "method"); rf_json_string(&j, "records");
    json_gaps(&j, d, s, rec);
    json_first_effect(&j, d, s, t, nt);
    json_effects(&j, d, s, t, nt);
    cli_json_unsure(&j, d->unsure, d->why);
    json_at_bound(&j, d, s);
    json_fit(&j, d);
    json_noise(&j, d, s, &rec[0]);
    if (d->ndecay) json_decays(&j, d, s, rec, nrec, hold);
    if (d->has_holdout) json_holdout(&j, d, s, hold);
    rf_json_end_object(&j);
    return rf_json_finish(&j) == RF_OK ? 0 : cli_fail("diagnose", "write error on stdout");
}

/* The outputs whose noise estimate is of kind how, after text (none: nothing). */
static void noise_columns(const rf_records_diagnosis *d, const rf_system *s, const rf_record *r,
                          rf_rec_noise how, const char *text)
{
    size_t j, n = 0;
    for (j = 0; j < r->nout; j++)
        if (d->noise[j].how == how) {
            rf_output o;
            rf_system_output(s, r->out[j], &o);
            printf("%s%s", n++ ? ", " : text, o.name);
        }
}

/* The sensor-noise line: the figure over the columns that move, and how it
 * was found where not from the signals' own third differences. */
static void write_noise(const rf_records_diagnosis *d, const rf_system *s, const rf_record *r)
{
    size_t j, upper = 0, only = 0, none = 0;
    for (j = 0; j < r->nout; j++) {
        upper += d->noise[j].how == RF_REC_NOISE_UPPER;
        only += d->noise[j].how == RF_REC_NOISE_ONLY_NOISE;
        none += d->noise[j].how == RF_REC_NOISE_NONE;
    }
    if (only == 0 && none == r->nout)
        printf("sensor noise: not estimated (the third differences vanish: noiseless or "
               "quantised data); taken as 0");
    else if (only + none == r->nout)
        printf("sensor noise (estimated from the data): no output moves above it");
    else if (only + none == 0)
        printf("sensor noise (estimated from the data): NRMSE %s%.3g %% over all outputs",
               upper ? "at most " : "", 100 * d->noise_nrmse);
    else
        printf("sensor noise (estimated from the data): NRMSE %s%.3g %% over %zu of %zu outputs",
               upper ? "at most " : "", 100 * d->noise_nrmse, r->nout - only - none, r->nout);
    noise_columns(d, s, r, RF_REC_NOISE_RESIDUAL, "; from the fitted model's residual (the "
                  "signal has content near the Nyquist frequency, which its third differences "
                  "would count as noise): ");
    noise_columns(d, s, r, RF_REC_NOISE_UPPER, "; an upper bound from the fitted model's "
                  "residual (content near the Nyquist frequency, and the residual is not noise "
                  "alone): ");
    noise_columns(d, s, r, RF_REC_NOISE_ONLY_NOISE, "; noise alone, not counted (no motion "
                  "above it): ");
    if (only || none < r->nout)
        noise_columns(d, s, r, RF_REC_NOISE_NONE, "; not estimated, taken as 0 (the third "
                      "differences vanish): ");
    printf("\n");
}

/* The rest of a line of candidates: name and validation loss each. */
static void candidates(const rf_nlrec_candidate *c, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        if (isfinite(c[i].val_loss)) printf(" %s %.4g", rf_effect_name(c[i].effect), c[i].val_loss);
        else printf(" %s (screened out)", rf_effect_name(c[i].effect));
    }
    printf("\n");
}

/* The records, the band and modes, the inputs, the noise and the gap before. */
static void text_head(const rf_records_diagnosis *d, const rf_system *s, const char *model,
                      const loaded *l, size_t n, const loaded *hold)
{
    rf_output o;
    size_t i;
    rf_system_output(s, d->gap_output, &o);
    printf("# ridefrf %s diagnose (records of any excitation)\n# model: %s\n", RIDEFRF_VERSION_STRING, model);
    for (i = 0; i < n; i++)
        printf("# fit record: %s (%zu samples, %.6g s)\n", l[i].rec.name, l[i].rec.ns,
               l[i].rec.dt_s * (double)(l[i].rec.ns - 1));
    if (hold) printf("# held-out record: %s\n", hold->rec.name);
    if (isnan(d->band_lo_hz))
        printf("free decays (no excited band); modes: body %.4g Hz, wheel hop %.4g Hz\n",
               d->body_hz, d->wheel_hop_hz);
    else
        printf("excited band: %.4g-%.4g Hz; modes: body %.4g Hz, wheel hop %.4g Hz\n",
               d->band_lo_hz, d->band_hi_hz, d->body_hz, d->wheel_hop_hz);
    if (l[0].rec.act)
        printf("inputs: road and actuator force, condition %.3g of their cross-spectral matrix "
               "(median over the band; 1 = independent)%s\n", d->input_cond,
               d->road_only ? "; nearly collinear: gaps from the response relative to the road "
               "with the actuator's part left in, the models' side from their outputs simulated "
               "from both" : "");
    if (s->nw > 1 && isnan(d->band_lo_hz))
        ;   /* free decays only: no input */
    else if (s->nw > 1 && d->pads_separated)
        printf("inputs: pads %s and %s, condition %.3g of their cross-spectral matrix (median "
               "over the band); gaps per pad\n", s->wheel[0], s->wheel[1], d->input_cond);
    else if (s->nw > 1)
        printf("inputs: %zu pads, fitted together in time; gaps from the response relative to "
               "pad %s (the model's side from its outputs simulated from every pad)\n", s->nw,
               s->wheel[d->ref_pad]);
    write_noise(d, s, &l[0].rec);
    printf("gap before: %.4g dB RMS (%s), NRMSE %.4g %% in time\n", d->gap_before_db,
           d->ndecay ? "road FRF against the estimate; free decays: amplitude per half-cycle"
                     : "road FRF against the estimate", 100 * d->nrmse_before);
    printf("gap is largest in %s%s%s, band %s (%.4g-%.4g Hz)\n\n", o.name,
           s->nw > 1 ? " relative to pad " : "", s->nw > 1 ? s->wheel[d->gap_pad] : "",
           rf_band_name(d->gap_band), d->gap_f_lo_hz, d->gap_f_hi_hz);
}

/* The effects, most important first, then the keys that are no finding. */
static void text_effects(const rf_records_diagnosis *d, const rf_system *s)
{
    const rf_update_result *u = &d->up;
    term_ref t[RF_NLREC_MAX_EFFECTS + RF_UPDATE_MAX_PARAMS];
    size_t i, nt;
    printf("effects (most important first):%s\n",
           u->nterm || d->nl.neffect || d->ncorner ? "" : " none");
    for (i = 0; i < d->ncorner; i++) {
        char nm[RF_NAME_MAX + 16];
        printf("  %s: F = %.6g +/- %.2g%s  (fitted through the four-poster rig on the free "
               "decays' sliding part, %s)\n",
               corner_name(d, s, i, nm, sizeof nm), d->corner[i].p[0], d->corner_sigma[i],
               d->corner_at_bound[i] ? " AT A SEARCH LIMIT" : "",
               u->nterm ? "jointly with the keys below" : "the linear keys at the file's values");
    }
    nt = terms_of(d, t);
    for (i = 0; i < nt; i++) {
        const rf_update_param *p;
        if (t[i].nl) {
            const rf_nlrec_effect *e = &d->nl.eff[t[i].i];
            size_t k, np = rf_effect_nparams(e->effect);
            printf("  %s:", rf_effect_name(e->effect));
            for (k = 0; k < np; k++)
                printf("%s %s = %.6g +/- %.2g%s", k ? "," : "", rf_effect_param_name(e->effect, k),
                       e->p[k], e->sigma[k], e->at_bound[k] ? " AT A SEARCH LIMIT" : "");
            printf("  (fitted through the rig on the records)\n");
            continue;
        }
        p = &u->p[t[i].i];
        printf("  param_%s: %s = %.6g +/- %.2g (model file %.6g)%s\n", p->name, p->name,
               p->value, p->sigma, p->file_value,
               p->state == RF_UP_AT_BOUND ? "  AT A SEARCH LIMIT: not a finding" : "");
    }
    for (i = 0; i < u->nparam; i++) {
        const rf_update_param *p = &u->p[i];
        if (p->state == RF_UP_FIXED)
            printf("  %s: kept at the model file's %.6g (the data do not determine it)\n",
                   p->name, p->file_value);
        else if (p->state == RF_UP_AGREES)
            printf("  %s: %.6g +/- %.2g, agrees with the model file\n", p->name, p->value,
                   p->sigma);
        else if (p->state == RF_UP_UNCHANGED)
            printf("  %s: kept at the model file's %.6g (freeing it does not lower the "
                   "cross-validated loss by %g %%)\n", p->name, p->file_value,
                   100 * RF_UPDATE_MIN_GAIN);
    }
}

/* The nonlinear candidates and the free decays' shapes. */
static void text_search(const rf_records_diagnosis *d, const rf_system *s, const loaded *l,
                        size_t n, const loaded *hold)
{
    size_t i;
    if (d->nl.sought) {
        printf("nonlinear candidates (through the rig; cross-validated loss, linear fit %.4g):",
               d->nl.val_lin);
        candidates(d->nl.cand, d->nl.ncand);
        if (d->nl.ncand2) {
            printf("second effect beside %s (cross-validated loss, %s alone %.4g):",
                   rf_effect_name(d->nl.cand[0].effect), rf_effect_name(d->nl.cand[0].effect),
                   d->nl.cand[0].val_loss);
            candidates(d->nl.cand2, d->nl.ncand2);
        }
    }
    for (i = 0; i < d->ndecay; i++) {
        const rf_decay_shape *a = &d->decay[i].meas, *b = &d->decay[i].before,
                             *c = &d->decay[i].after;
        const loaded *R = d->decay[i].record < n ? &l[d->decay[i].record] : hold;
        rf_output o;
        rf_system_output(s, R->rec.out[d->decay[i].column], &o);
        printf("decay %s %s: %zu half-cycles, %.4g Hz, decrement %.3g -> %.3g, rest %.3g%s "
               "(bare model %.4g Hz, %.3g -> %.3g; fitted %.4g Hz, %.3g -> %.3g)\n", R->rec.name,
               o.name, a->nhalf, a->f_hz, a->decrement_early, a->decrement_late, a->rest,
               rf_decay_friction(a) ? ": friction's signature" : "", b->f_hz,
               b->decrement_early, b->decrement_late, c->f_hz, c->decrement_early,
               c->decrement_late);
    }
}

/* The gaps after, per series and on the held-out record. */
static void text_after(const rf_records_diagnosis *d, const rf_system *s, const loaded *hold)
{
    rf_output o;
    size_t i;
    printf("\ngap after: %.4g dB RMS, NRMSE %.4g %%; cross-validated (each record predicted "
           "without it): %.4g dB\n", d->gap_after_db, 100 * d->nrmse_after,
           d->heldout_gap_after_db);
    if (s->nw > 1) {
        printf("gaps per series (output, pad: band before -> after, dB):\n");
        for (i = 0; i < d->ngaps; i++) {
            rf_system_output(s, d->gaps[i].output, &o);
            printf("  %s %s: %s %.3g -> %.3g\n", o.name, s->wheel[d->gaps[i].pad],
                   rf_band_name(d->gaps[i].band), d->gaps[i].before_db, d->gaps[i].after_db);
        }
    }
    if (hold) {
        printf("held-out record: %.4g dB before, %.4g dB after; NRMSE per output:",
               d->holdout_gap_before_db, d->holdout_gap_after_db);
        for (i = 0; i < hold->rec.nout; i++) {
            rf_system_output(s, hold->rec.out[i], &o);
            printf(" %s %.3g %% -> %.3g %%", o.name, 100 * d->holdout_nrmse_before[i],
                   100 * d->holdout_nrmse_after[i]);
        }
        printf("\n");
    }
}

static void write_text(const rf_records_diagnosis *d, const rf_system *s, const char *model,
                       const loaded *l, size_t n, const loaded *hold)
{
    text_head(d, s, model, l, n, hold);
    text_effects(d, s);
    text_search(d, s, l, n, hold);
    if (d->unsure) printf("UNSURE: %s\n", d->why);
    text_after(d, s, hold);
    if (!d->up.converged) printf("note: the fit did not converge\n");
}

/* --holdout-table for a held-out free decay: its amplitude per half-cycle. */
static int write_decay_table(const char *path, const rf_model *bare,
                             const rf_records_diagnosis *d, const rf_system *s,
                             const rf_record *r)
{
    rf_records_decay_row *rows;
    size_t n, i, e;
    FILE *f;
    rf_status st = rf_records_decay_table(bare, d, r, &rows, &n);
    if (st != RF_OK) return cli_fail("diagnose", "--holdout-table: %s", rf_strerror(st));
    if (!(f = fopen(path, "w"))) {
        free(rows);
        return cli_fail("diagnose", "--holdout-table %s: cannot write", path);
    }
    fprintf(f, "# ridefrf %s diagnose: held-out free decay %s, amplitude per half-cycle (each "
            "signal's extremes about its final value, from the release)\n# units: t_s s (the "
            "measured extreme); amplitudes in the output's units; decrement = ln(A_i / "
            "A_i+2) 1; bare = the model file, fitted = the final model, both from the "
            "released state\n# output half t_s meas_amp bare_amp fitted_amp meas_decrement "
            "bare_decrement fitted_decrement\n", RIDEFRF_VERSION_STRING, r->name);
    for (i = 0; i < n; i++) {
        rf_output o;
        rf_system_output(s, r->out[rows[i].output], &o);
        fprintf(f, "%s %zu", o.name, rows[i].half);
        cli_put_num(f, rows[i].t_s, 0, 0);
        for (e = 0; e < 3; e++) cli_put_num(f, rows[i].amp[e], 0, 0);
        for (e = 0; e < 3; e++) cli_put_num(f, rows[i].decrement[e], 0, 0);
        fputc('\n', f);
    }
    free(rows);
    return fclose(f) == 0 ? 0 : cli_fail("diagnose", "--holdout-table %s: write error", path);
}

static int write_holdout_table(const char *path, const rf_model *bare,
                               const rf_records_diagnosis *d, const rf_system *s,
                               const rf_record *r)
{
    rf_records_row *rows;
    size_t n, i;
    FILE *f;
    rf_status st;
    if (r->x0) return write_decay_table(path, bare, d, s, r);
    st = d->ncorner ? rf_records_table_car(bare, &d->fitted, d->corner, d->ncorner, r, &rows, &n)
                    : rf_records_table(bare, &d->fitted, &d->fx, d->up.gain, r, &rows, &n);
    if (st != RF_OK) return cli_fail("diagnose", "--holdout-table: %s", rf_strerror(st));
    if (!(f = fopen(path, "w"))) {
        free(rows);
        return cli_fail("diagnose", "--holdout-table %s: cannot write", path);
    }
    if (s->nw > 1)
        fprintf(f, "# ridefrf %s diagnose: held-out record %s, response to the pad named in "
                "`input` (per pad when the pads are independent enough, else relative to the "
                "reference pad)\n# units: amplitudes per metre of that pad; phases deg; meas = "
                "local rational estimate from the record; bare, fitted = the same estimate from "
                "each model's outputs simulated from every pad of the record\n"
                "# f_hz output input meas_amp meas_phase_deg bare_amp bare_phase_deg fitted_amp "
                "fitted_phase_deg coherence\n", RIDEFRF_VERSION_STRING, r->name);
    else
        fprintf(f, "# ridefrf %s diagnose: held-out record %s, response to the road (%s)\n"
                "# units: amplitudes per metre of road; phases deg; meas = local rational "
                "estimate from the record%s\n"
                "# f_hz output meas_amp meas_phase_deg bare_amp bare_phase_deg fitted_amp "
                "fitted_phase_deg coherence\n", RIDEFRF_VERSION_STRING, r->name,
                !r->act ? "no actuator" : d->road_only ? "road and actuator nearly collinear: "
                "the actuator's part left in" : "the actuator's part separated",
                r->act && d->road_only ? "; bare, fitted = the same estimate from each model's "
                "outputs simulated from the record's road and actuator" : "");
    for (i = 0; i < n; i++) {
        rf_output o;
        rf_system_output(s, r->out[rows[i].output], &o);
        cli_put_num(f, rows[i].f_hz, 0, 1);
        fprintf(f, " %s", o.name);
        if (s->nw > 1) fprintf(f, " %s", s->wheel[rows[i].pad]);
        cli_put_magphase(f, rows[i].meas, 0);
        cli_put_magphase(f, rows[i].bare, 0);
        cli_put_magphase(f, rows[i].fitted, 0);
        cli_put_num(f, rows[i].coherence, 0, 0);
        fputc('\n', f);
    }
    free(rows);
    return fclose(f) == 0 ? 0 : cli_fail("diagnose", "--holdout-table %s: write error", path);
}

static int write_holdout_series(const char *path, const rf_records_diagnosis *d,
                                const rf_system *s, const loaded *h)
{
    const rf_record *r = &h->rec;
    double *y = malloc(r->nout * r->ns * sizeof *y);
    FILE *f;
    size_t i, k;
    rf_status st;
    if (!y) return cli_fail("diagnose", "out of memory");
    if ((st = rf_records_final_predict(d, r, y)) != RF_OK) {
        free(y);
        return cli_fail("diagnose", "--holdout-series: %s", rf_strerror(st));
    }
    if (!(f = fopen(path, "w"))) {
        free(y);
        return cli_fail("diagnose", "--holdout-series %s: cannot write", path);
    }
    if (s->nw > 1)
        fprintf(f, "# ridefrf %s diagnose: the final model driven by %s's measured pads from "
                "rest\n# t", RIDEFRF_VERSION_STRING, r->name);
    else
        fprintf(f, "# ridefrf %s diagnose: the final model driven by %s's measured inputs (zr, "
                "and actuator times %.12g) from rest\n# t", RIDEFRF_VERSION_STRING, r->name,
                d->up.gain);
    for (i = 0; i < r->nout; i++) {
        rf_output o;
        rf_system_output(s, r->out[i], &o);
        fprintf(f, " %s", o.name);
    }
    fputc('\n', f);
    for (k = 0; k < r->ns; k++) {
        cli_put_num(f, h->ts.t[k], 0, 1);
        for (i = 0; i < r->nout; i++) cli_put_num(f, y[i * r->ns + k], 0, 0);
        fputc('\n', f);
    }
    free(y);
    return fclose(f) == 0 ? 0 : cli_fail("diagnose", "--holdout-series %s: write error", path);
}

/* DATA path p may be a fit record: not the held-out one, and a time
 * series (a MEASURED table is refused; anything else gets the reader's word). */
static int check_fit_path(const char *p, const char *holdout, const rf_system *s)
{
    int yes = 0;
    char err[512];
    rf_measured t;
    if (holdout && strcmp(p, holdout) == 0)
        return cli_fail("diagnose", "%s: given both as a fit record and as --holdout: a "
                        "held-out record takes part in no fit", holdout);
    if (rf_timeseries_sniff_file(p, &yes, err, sizeof err) != RF_OK)
        return cli_fail("diagnose", "%s", err);
    if (!yes && rf_measured_load(p, s, &t, err, sizeof err) == RF_OK) {
        rf_measured_free(&t);
        return cli_fail("diagnose", "%s: a MEASURED table; several experiments and "
                        "--holdout take time series ('# t zr ...') for now", p);
    }
    return 0;
}

/* The fit records into l[0..ndata-1], the held-out one (when given) into
 * l[ndata]; every record measures the same columns. */
static int load_all(const rf_system *s, const char *const *data, size_t ndata,
                    const char *holdout, loaded *l)
{
    char a[256], b[256];
    size_t i;
    int r;
    for (i = 0; i < ndata; i++) {
        if ((r = check_fit_path(data[i], holdout, s)) != 0 ||
            (r = load_record(data[i], s, &l[i])) != 0)
            return r;
        if (i > 0 && !same_columns(&l[0].rec, &l[i].rec)) {
            columns(s, &l[0].rec, a, sizeof a);
            columns(s, &l[i].rec, b, sizeof b);
            return cli_fail("diagnose", "%s: columns '%s' differ from %s's '%s': every record "
                            "must measure the same outputs", data[i], b, data[0], a);
        }
    }
    if (!holdout) return 0;
    if ((r = load_record(holdout, s, &l[ndata])) != 0) return r;
    if (!same_columns(&l[0].rec, &l[ndata].rec)) {
        columns(s, &l[0].rec, a, sizeof a);
        columns(s, &l[ndata].rec, b, sizeof b);
        return cli_fail("diagnose", "%s: columns '%s' differ from the fit records' '%s'",
                        holdout, b, a);
    }
    return 0;
}

/* A free decay (the road still, no actuator) starts from its released
 * state and has no road. */
static int set_release(const rf_model *m, const rf_system *s, loaded *x)
{
    size_t miss = 0, w;
    if (!rf_timeseries_road_still(&x->ts) || x->ts.act) return 0;
    if (rf_records_release_state(m, &x->rec, x->x0, &miss) != RF_OK)
        return cli_fail("diagnose", "%s: a free-decay record (the road is still, no "
                        "actuator) needs a column for every DOF of the model, its first "
                        "row the released state: '%s' is missing", x->rec.name, s->dof[miss]);
    x->rec.x0 = x->x0;
    for (w = 0; w < RF_MAX_WHEEL; w++) x->rec.u[w] = NULL;
    return 0;
}

static int write_outputs(const cli_common *c, const rf_model *m, const rf_system *s,
                         const rf_records_diagnosis *d, const loaded *l, const rf_record *rec,
                         size_t n, const loaded *hold, const char *holdout_table,
                         const char *holdout_series, int json)
{
    int r;
    if (holdout_table && (r = write_holdout_table(holdout_table, m, d, s, &hold->rec)) != 0)
        return r;
    if (holdout_series && (r = write_holdout_series(holdout_series, d, s, hold)) != 0)
        return r;
    if (json) return write_json(d, s, rec, n, hold ? &hold->rec : NULL);
    write_text(d, s, c->model_path, l, n, hold);
    return fflush(stdout) == 0 ? 0 : cli_fail("diagnose", "write error on stdout");
}

int cli_diagnose_records(const cli_common *c, const rf_model *m, const rf_system *s,
                         const char *const *data, size_t ndata, const char *holdout,
                         const char *holdout_table, const char *holdout_series, int json,
                         unsigned threads)
{
    rf_records_options ro;
    loaded *l = calloc(ndata + 1, sizeof *l), *hold = NULL;
    rf_records_diagnosis *d = malloc(sizeof *d);
    rf_record *rec = calloc(ndata ? ndata : 1, sizeof *rec);
    size_t i;
    int r = 0;
    rf_status st;
    if (!l || !d || !rec) { r = cli_fail("diagnose", "out of memory"); goto out; }
    if ((r = load_all(s, data, ndata, holdout, l)) != 0) goto out;
    if (holdout) hold = &l[ndata];
    if ((holdout_table || holdout_series) && !hold) {
        r = cli_fail("diagnose", "--holdout-table and --holdout-series need --holdout DATA");
        goto out;
    }
    for (i = 0; i < ndata; i++)
        if ((r = set_release(m, s, &l[i])) != 0) goto out;
    if (hold && (r = set_release(m, s, hold)) != 0) goto out;
    for (i = 0; i < ndata; i++) {
        rec[i] = l[i].rec;
        if (rec[i].ns < 64) {
            r = cli_fail("diagnose", "%s: %zu samples; a record needs at least 64", data[i],
                         rec[i].ns);
            goto out;
        }
    }
    ro.threads = threads;
    ro.progress = isatty(STDERR_FILENO) ? cli_diag_progress : NULL;
    ro.ctx = NULL;
    st = rf_records_diagnose(m, rec, ndata, hold ? &hold->rec : NULL, &ro, d);
    if (st != RF_OK) r = cli_fail("diagnose", "%s: %s", data[0], rf_strerror(st));
    else r = write_outputs(c, m, s, d, l, rec, ndata, hold, holdout_table, holdout_series, json);
out:
    for (i = 0; l && i <= ndata; i++) rf_timeseries_free(&l[i].ts);
    free(l);
    free(d);
    free(rec);
    return r;
}
