/* Diagnosis tests: the practice cases of an independent simulator (answers
 * in tests/data/cases/<case>/truth.json), and a blind suite whose data the
 * virtual rig generates with an effect that diagnose is not told. Checks the
 * top-ranked effect, its parameters (within 25%) and the held-out shrinkage
 * (>= 70%, or down to the scatter of the data). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/cmplx.h"   /* CMPLX under clang */
#include "check.h"
#include "ridefrf/diagnose.h"

#define CASES "tests/data/cases"

static unsigned long long rng;
static double urand(void)
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return ((double)((rng * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}
static double nrand(void) { return sqrt(-2 * log(urand())) * cos(6.283185307179586 * urand()); }

/* The held-out gap must shrink by 70%, or to within 1.3 times the gap the
 * scatter alone gives (RMS of 20 log10(1 + noise) for the estimated noise). */
static void check_shrink(const rf_diagnosis *d, const char *name)
{
    double after = d->cand[0].heldout_gap_after_db, before = d->heldout_gap_before_db;
    double scatter_db = 20 / log(10.0) * d->noise_amp_rel;
    int ok = after <= 0.3 * before || after <= 1.3 * scatter_db;
    if (!CHECK(ok))
        fprintf(stderr, "%s: held-out gap %.4g -> %.4g dB (scatter %.4g dB)\n", name, before,
                after, scatter_db);
}

static void check_effect(const rf_diagnosis *d, const char *name, rf_effect want,
                         const double *params)
{
    const rf_diag_candidate *c = &d->cand[0];
    size_t i;
    if (!CHECK(c->effect == want)) {
        fprintf(stderr, "%s: diagnosed %s (%g, %g), truth %s\n", name, rf_effect_name(c->effect),
                c->params[0], c->params[1], rf_effect_name(want));
        return;
    }
    for (i = 0; i < rf_effect_nparams(want); i++)
        if (!CHECK_CLOSE(c->params[i], params[i], 0, 0.05))
            fprintf(stderr, "%s: %s = %g, truth %g\n", name, rf_effect_param_name(want, i),
                    c->params[i], params[i]);
    if (want != RF_EFFECT_NONE) check_shrink(d, name);
    /* one cause: no second effect claimed */
    if (!CHECK(d->neffects == (want == RF_EFFECT_NONE ? 0u : 1u)))
        fprintf(stderr, "%s: %zu effects in the final model (second: %s)\n", name, d->neffects,
                d->neffects > 1 ? rf_effect_name(d->effects[1].effect) : "-");
}

/* Two causes at once: both effects in the final model, each within 10 %,
 * and the held-out gap down to the scatter. */
static void check_pair(const rf_diagnosis *d, const char *name, rf_effect e1, double p1,
                       rf_effect e2, double p2)
{
    size_t i, found = 0;
    double scatter_db = 20 / log(10.0) * d->noise_amp_rel;
    if (!CHECK(d->neffects == 2)) {
        fprintf(stderr, "%s: %zu effects (first %s)\n", name, d->neffects,
                rf_effect_name(d->cand[0].effect));
        return;
    }
    for (i = 0; i < 2; i++) {
        const rf_effect_term *t = &d->effects[i];
        if (t->effect == e1) { found++; CHECK_CLOSE(t->p[0], p1, 0, 0.10); }
        if (t->effect == e2) { found++; CHECK_CLOSE(t->p[0], p2, 0, 0.10); }
        fprintf(stderr, "%s: %s %g\n", name, rf_effect_name(t->effect), t->p[0]);
    }
    CHECK(found == 2);
    CHECK(d->final_heldout_gap_after_db <= 2 * scatter_db);
}

/* The reason for unsure follows its definition (diagnose.h), recomputed
 * here from the ranked candidates. */
static void check_why(const rf_diagnosis *d, size_t namps)
{
    const rf_diag_candidate *b = &d->cand[0];
    int other = 0;
    size_t c;
    for (c = 1; c < d->ncand; c++)   /* the margin: the runner-up rule's, as printed */
        if (d->cand[c].effect != RF_EFFECT_NONE && b->effect != RF_EFFECT_NONE &&
            rf_effect_is_linear(d->cand[c].effect) != rf_effect_is_linear(b->effect) &&
            d->cand[c].score <= b->score + RF_DIAG_PARSIMONY)
            other = 1;
    CHECK(d->unsure == (d->why != RF_DIAG_WHY_NONE));
    CHECK(strlen(rf_diag_why_text(d->why)) > 0 || d->why == RF_DIAG_WHY_NONE);
    if (d->why == RF_DIAG_WHY_NONE) CHECK(!b->at_bound && !(namps == 1 && other));
    if (d->why == RF_DIAG_WHY_AT_BOUND) CHECK(b->at_bound);
    if (d->why == RF_DIAG_WHY_ONE_AMPLITUDE) CHECK(namps == 1 && other && !b->at_bound);
}

/* Practice case: effect and first parameter from truth.json. */
static void practice(const char *name)
{
    char path[256], err[512], *text, effect[64] = "";
    size_t len;
    double p[2] = {0, 0};
    rf_model m;
    rf_system s;
    rf_measured meas;
    rf_diagnosis d;
    FILE *f;
    snprintf(path, sizeof path, CASES "/%s/truth.json", name);
    f = fopen(path, "rb");
    if (!CHECK(f != NULL)) return;
    text = calloc(1, 65536);
    len = fread(text, 1, 65535, f);
    fclose(f);
    (void)len;
    {
        char *e = strstr(text, "\"effect\": \""), *q = strstr(text, "\"params\": {");
        if (e) sscanf(e + 11, "%63[^\"]", effect);
        if (q) {
            char *colon = strchr(q + 11, ':');
            char *close = strchr(q, '}');
            if (colon && close && colon < close) p[0] = strtod(colon + 1, NULL);
        }
    }
    free(text);
    snprintf(path, sizeof path, CASES "/%s/model.car", name);
    CHECK(rf_model_load(path, &m, err, sizeof err) == RF_OK);
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    snprintf(path, sizeof path, CASES "/%s/measured.tsv", name);
    if (!CHECK(rf_measured_load(path, &s, &meas, err, sizeof err) == RF_OK)) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    rf_diag_options opt = rf_diag_options_default();
    CHECK(rf_diagnose(&m, &meas, &opt, &d) == RF_OK);
    if (strcmp(name, "compound_friction_cs") == 0)   /* truth.json lists two effects */
        check_pair(&d, name, RF_EFFECT_FRICTION_BODY, 30, RF_EFFECT_PARAM_CS, 1000);
    else
        check_effect(&d, name, (rf_effect)rf_effect_find(effect), p);
    rf_measured_free(&meas);
}

typedef struct {
    double ms, mu, ks, cs, kt;
} vehicle;

/* Stepped-sine data like the practice cases: 30 log-spaced frequencies
 * 0.5–20 Hz at three road amplitudes, outputs zs_acc zu_acc travel
 * tire_force, 1% amplitude and 0.5 deg phase noise, harmonics and mean with
 * a noise floor of 0.1% of the fundamental; rows below a channel floor of
 * 1e-4 of the output's largest amplitude are dropped. */
static void blind_terms(const char *name, vehicle v, const rf_effect_term *t, size_t nt,
                        const double *amps, size_t namps, unsigned long long seed);

static void blind(const char *name, vehicle v, rf_effect e, double p0, double p1,
                  const double *amps, unsigned long long seed)
{
    rf_effect_term t = {e, {p0, p1}};
    blind_terms(name, v, &t, e == RF_EFFECT_NONE ? 0 : 1, amps, 3, seed);
}

static void blind_terms(const char *name, vehicle v, const rf_effect_term *t, size_t nt,
                        const double *amps, size_t namps, unsigned long long seed)
{
    static const int outs[4] = {RF_RIG_ZS_ACC, RF_RIG_ZU_ACC, RF_RIG_TRAVEL, RF_RIG_TIRE_FORCE};
    rf_model m;
    rf_measured meas;
    rf_diagnosis d;
    rf_rig_options ro = rf_rig_options_default();
    double mx[RF_RIG_NOUT] = {0};
    size_t ia, i, q, k = 0;
    memset(&m, 0, sizeof m);
    m.kind = RF_QUARTER;
    m.v[RF_K_MS] = v.ms; m.v[RF_K_MU] = v.mu; m.v[RF_K_KS] = v.ks;
    m.v[RF_K_CS] = v.cs; m.v[RF_K_KT] = v.kt;
    for (i = 0; i <= RF_K_CT; i++) m.set[i] = 1;
    rng = seed;
    meas.rows = calloc(360, sizeof *meas.rows);
    meas.n = 0;
    meas.has = 0xffu;
    for (ia = 0; ia < namps; ia++)
        for (i = 0; i < 30; i++) {
            double f = 0.5 * pow(40.0, (double)i / 29.0);
            rf_rig_harmonics h[RF_RIG_NOUT];
            rf_status st = rf_effect_predict_terms(t, nt, &m, &ro, 0, f, amps[ia], h);
            CHECK(st == RF_OK || st == RF_ENOCONV);
            for (q = 0; q < 4; q++) {
                rf_meas_row *r = &meas.rows[meas.n++];
                const rf_rig_harmonics *x = &h[outs[q]];
                double fl = 1e-3 * x->amp;
                r->f_hz = f;
                r->road_amp_m = amps[ia];
                r->output = (size_t)outs[q];
                r->amp = x->amp * (1 + 0.01 * nrand());
                r->phase_deg = x->phase_deg + 0.5 * nrand();
                r->mean = x->mean + fl * nrand();
                r->h2_amp = cabs(x->h2_amp + fl / sqrt(2.0) * CMPLX(nrand(), nrand()));
                r->h3_amp = cabs(x->h3_amp + fl / sqrt(2.0) * CMPLX(nrand(), nrand()));
                r->line = meas.n;
                if (r->amp > mx[r->output]) mx[r->output] = r->amp;
            }
        }
    for (i = 0; i < meas.n; i++)
        if (meas.rows[i].amp > 1e-4 * mx[meas.rows[i].output]) meas.rows[k++] = meas.rows[i];
    meas.n = k;
    rf_diag_options opt = rf_diag_options_default();
    CHECK(rf_diagnose(&m, &meas, &opt, &d) == RF_OK);
    check_why(&d, namps);
    if (nt == 2) check_pair(&d, name, t[0].effect, t[0].p[0], t[1].effect, t[1].p[0]);
    else check_effect(&d, name, nt ? t[0].effect : RF_EFFECT_NONE, nt ? t[0].p : NULL);
    rf_measured_free(&meas);
}

int main(void)
{
    /* two vehicles unlike the practice one, magnitudes from clear to faint */
    const vehicle v1 = {420, 55, 26000, 1900, 240000}, v2 = {250, 32, 14500, 900, 160000};
    const double a1[3] = {0.003, 0.008, 0.016}, a2[3] = {0.002, 0.006, 0.012};
    practice("friction_body");
    practice("tire_damping");
    practice("none");
    practice("compound_friction_cs");
    blind("none v1", v1, RF_EFFECT_NONE, 0, 0, a1, 7);
    blind("none v2", v2, RF_EFFECT_NONE, 0, 0, a2, 8);
    blind("friction_body v1", v1, RF_EFFECT_FRICTION_BODY, 25, 0, a1, 9);
    blind("friction_susp v2", v2, RF_EFFECT_FRICTION_SUSP, 15, 0, a2, 10);
    /* mean coefficient equal to the model's: only h2 and drift tell */
    blind("damper_asym v1", v1, RF_EFFECT_DAMPER_ASYM, 1140, 2660, a1, 11);
    blind("damper_topmount v2", v2, RF_EFFECT_DAMPER_TOPMOUNT, 150000, 0, a2, 12);
    /* lift-off only at the largest amplitude */
    blind("tire_liftoff v1", v1, RF_EFFECT_TIRE_LIFTOFF, 4660, 0, a1, 13);
    blind("tire_stiffening v2", v2, RF_EFFECT_TIRE_STIFFENING, 5e8, 0, a2, 14);
    blind("tire_damping v2 (faint)", v2, RF_EFFECT_TIRE_DAMPING, 80, 0, a2, 15);
    blind("param_ks v1", v1, RF_EFFECT_PARAM_KS, 29900, 0, a1, 16);
    blind("param_cs v1", v1, RF_EFFECT_PARAM_CS, 2400, 0, a1, 17);
    {   /* compound: suspension friction and a softer tire at once */
        const rf_effect_term pair[2] = {{RF_EFFECT_FRICTION_SUSP, {18, 0}},
                                        {RF_EFFECT_PARAM_KT, {128000, 0}}};
        blind_terms("friction_susp + param_kt v2", v2, pair, 2, a2, 3, 18);
    }
    {   /* one road amplitude: where the frequency shape and the harmonics
         * decide, the diagnosis is right and sure (not ONE_AMPLITUDE) */
        const rf_effect_term fb = {RF_EFFECT_FRICTION_BODY, {25, 0}};
        const double one[1] = {0.004};
        blind_terms("friction_body v1, one amplitude", v1, &fb, 1, one, 1, 19);
    }
    return check_summary();
}
