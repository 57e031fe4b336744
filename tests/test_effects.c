/* Tests for the effect registry and the mapping of effects onto a model and
 * rig effects (src/rig/effects.c): every effect alone against the fields it
 * must set (written out here, not taken from the library), several combined,
 * the defaults of a parameter not given, and every error path. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/effects.h"
#include "ridefrf/system.h"

/* An unround quarter car. */
static rf_model base_car(void) { return quarter_car(329.5, 31.25, 23622, 2000, 212108, 207); }

static rf_effect_term term(rf_effect e, double p0, double p1)
{
    rf_effect_term t;
    t.effect = e;
    t.p[0] = p0;
    t.p[1] = p1;
    return t;
}

/* fx equal to the no-effect rig but for the fields named. */
static int fx_none_but(const rf_rig_effects *fx, int fb, int fs, int cc, int cr, int kb, int sl,
                       int k3)
{
    return (fb || fx->friction_body_n == 0) && (fs || fx->friction_susp_n == 0) &&
           (cc || isnan(fx->c_comp)) && (cr || isnan(fx->c_reb)) &&
           (kb || (isinf(fx->kb) && fx->kb > 0)) && (sl || isnan(fx->static_load_n)) &&
           (k3 || fx->k3 == 0) && fx->damper == NULL;
}

/* The model equal to base but for key k (RF_KEY_COUNT: none). */
static int model_same_but(const rf_model *m, const rf_model *b, int k)
{
    int i;
    if (m->kind != b->kind) return 0;
    for (i = 0; i < RF_KEY_COUNT; i++)
        if (i != k && (m->v[i] != b->v[i] || m->set[i] != b->set[i])) return 0;
    return 1;
}

/* Each effect alone: rf_effect_apply_terms and rf_effect_apply set exactly
 * the quantity of its parameters. */
static void test_single(void)
{
    rf_model b = base_car(), m, m2;
    rf_rig_effects fx, fx2;
    struct {
        rf_effect e;
        double p0, p1;
        int key;   /* model key changed, or RF_KEY_COUNT */
    } cases[] = {
        {RF_EFFECT_NONE, NAN, NAN, RF_KEY_COUNT},
        {RF_EFFECT_FRICTION_BODY, 41.5, NAN, RF_KEY_COUNT},
        {RF_EFFECT_FRICTION_SUSP, 23.25, NAN, RF_KEY_COUNT},
        {RF_EFFECT_DAMPER_ASYM, 912.5, 2613, RF_KEY_COUNT},
        {RF_EFFECT_DAMPER_TOPMOUNT, 81234, NAN, RF_KEY_COUNT},
        {RF_EFFECT_TIRE_LIFTOFF, 2385.5, NAN, RF_KEY_COUNT},
        {RF_EFFECT_TIRE_STIFFENING, -3.1e8, NAN, RF_KEY_COUNT},
        {RF_EFFECT_TIRE_DAMPING, 311, NAN, RF_K_CT},
        {RF_EFFECT_PARAM_MS, 351.5, NAN, RF_K_MS},
        {RF_EFFECT_PARAM_MU, 29.75, NAN, RF_K_MU},
        {RF_EFFECT_PARAM_KS, 25001, NAN, RF_K_KS},
        {RF_EFFECT_PARAM_CS, 1603, NAN, RF_K_CS},
        {RF_EFFECT_PARAM_KT, 198765, NAN, RF_K_KT},
    };
    size_t i;
    CHECK(sizeof cases / sizeof cases[0] == RF_EFFECT_COUNT);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rf_effect e = cases[i].e;
        rf_effect_term t = term(e, cases[i].p0, cases[i].p1);
        double p[RF_EFFECT_MAX_PARAMS] = {cases[i].p0, cases[i].p1};
        int k = cases[i].key;
        if (!CHECK(rf_effect_apply_terms(&t, 1, &b, &m, &fx) == RF_OK)) continue;
        CHECK(model_same_but(&m, &b, k));
        if (k < RF_KEY_COUNT) CHECK(m.v[k] == cases[i].p0 && m.set[k] == 1);
        CHECK(fx_none_but(&fx, e == RF_EFFECT_FRICTION_BODY, e == RF_EFFECT_FRICTION_SUSP,
                          e == RF_EFFECT_DAMPER_ASYM, e == RF_EFFECT_DAMPER_ASYM,
                          e == RF_EFFECT_DAMPER_TOPMOUNT, e == RF_EFFECT_TIRE_LIFTOFF,
                          e == RF_EFFECT_TIRE_STIFFENING));
        switch (e) {
        case RF_EFFECT_FRICTION_BODY: CHECK(fx.friction_body_n == 41.5); break;
        case RF_EFFECT_FRICTION_SUSP: CHECK(fx.friction_susp_n == 23.25); break;
        case RF_EFFECT_DAMPER_ASYM: CHECK(fx.c_comp == 912.5 && fx.c_reb == 2613); break;
        case RF_EFFECT_DAMPER_TOPMOUNT: CHECK(fx.kb == 81234); break;
        case RF_EFFECT_TIRE_LIFTOFF: CHECK(fx.static_load_n == 2385.5); break;
        case RF_EFFECT_TIRE_STIFFENING: CHECK(fx.k3 == -3.1e8); break;
        default: break;
        }
        /* the single-effect mapping agrees */
        rf_effect_apply(e, p, &b, &m2, &fx2);
        CHECK(memcmp(m.v, m2.v, sizeof m.v) == 0 && memcmp(m.set, m2.set, sizeof m.set) == 0);
        CHECK(fx.friction_body_n == fx2.friction_body_n && fx.kb == fx2.kb && fx.k3 == fx2.k3);
    }
    /* no terms: the base model and no effects */
    CHECK(rf_effect_apply_terms(NULL, 0, &b, &m, &fx) == RF_OK);
    CHECK(model_same_but(&m, &b, RF_KEY_COUNT) && fx_none_but(&fx, 0, 0, 0, 0, 0, 0, 0));
}

/* Several effects at once, and the defaults of parameters not given. */
static void test_combined(void)
{
    rf_model b = base_car(), m;
    rf_rig_effects fx;
    rf_effect_term t[6];
    double load = (351.5 + 31.25) * 9.80665;
    char err[256];
    /* lift-off without a load before the mass change: the load of the
     * vehicle as changed by all terms */
    t[0] = term(RF_EFFECT_TIRE_LIFTOFF, NAN, NAN);
    t[1] = term(RF_EFFECT_DAMPER_ASYM, 905, NAN);
    t[2] = term(RF_EFFECT_FRICTION_BODY, 37.5, NAN);
    t[3] = term(RF_EFFECT_PARAM_MS, 351.5, NAN);
    t[4] = term(RF_EFFECT_DAMPER_ASYM, NAN, 2607);   /* the other coefficient: no clash */
    t[5] = term(RF_EFFECT_TIRE_DAMPING, 299, NAN);
    CHECK(rf_effect_terms_check(t, 6, &b, err, sizeof err) == RF_OK);
    if (CHECK(rf_effect_apply_terms(t, 6, &b, &m, &fx) == RF_OK)) {
        CHECK_CLOSE(fx.static_load_n, load, 0, 1e-15);
        CHECK(fx.c_comp == 905 && fx.c_reb == 2607 && fx.friction_body_n == 37.5);
        CHECK(fx_none_but(&fx, 1, 0, 1, 1, 0, 1, 0));
        CHECK(m.v[RF_K_MS] == 351.5 && m.v[RF_K_CT] == 299 && m.set[RF_K_CT] == 1);
        CHECK(m.v[RF_K_KS] == 23622 && m.v[RF_K_CS] == 2000);
        CHECK(b.v[RF_K_MS] == 329.5);   /* base untouched */
    }
    /* damper_asym with one coefficient: the other stays the model cs (NaN) */
    t[0] = term(RF_EFFECT_DAMPER_ASYM, NAN, 2450);
    CHECK(rf_effect_apply_terms(t, 1, &b, &m, &fx) == RF_OK && isnan(fx.c_comp) &&
          fx.c_reb == 2450);
    /* lift-off of the base car without a load */
    t[0] = term(RF_EFFECT_TIRE_LIFTOFF, NAN, NAN);
    CHECK(rf_effect_apply_terms(t, 1, &b, &m, &fx) == RF_OK);
    CHECK_CLOSE(fx.static_load_n, (329.5 + 31.25) * 9.80665, 0, 1e-15);
    /* parameter and damper effects together feed the rig: the combined run
     * equals the run with the fields set by hand */
    {
        rf_rig_harmonics h1[RF_RIG_NOUT], h2[RF_RIG_NOUT];
        rf_rig_effects hand = rf_rig_effects_none();
        rf_model mh = b;
        size_t q;
        t[0] = term(RF_EFFECT_FRICTION_SUSP, 17.5, NAN);
        t[1] = term(RF_EFFECT_PARAM_KS, 24100, NAN);
        hand.friction_susp_n = 17.5;
        mh.v[RF_K_KS] = 24100;
        CHECK(rf_effect_apply_terms(t, 2, &b, &m, &fx) == RF_OK);
        if (CHECK(rf_rig_point(&m, &fx, NULL, 2.385, 0.0043, h1) == RF_OK &&
                  rf_rig_point(&mh, &hand, NULL, 2.385, 0.0043, h2) == RF_OK))
            for (q = 0; q < RF_RIG_NOUT; q++)
                CHECK(h1[q].amp == h2[q].amp && h1[q].phase_deg == h2[q].phase_deg);
    }
}

static void expect_einval(const rf_effect_term *t, size_t n, const char *want)
{
    rf_model b = base_car(), m;
    rf_rig_effects fx;
    char err[256] = "";
    CHECK(rf_effect_apply_terms(t, n, &b, &m, &fx) == RF_EINVAL);
    if (!CHECK(rf_effect_terms_check(t, n, &b, err, sizeof err) == RF_EINVAL) ||
        !CHECK(strcmp(err, want) == 0))
        fprintf(stderr, "  got '%s', want '%s'\n", err, want);
}

static void test_errors(void)
{
    rf_effect_term t[3];
    rf_model b = base_car(), m;
    rf_rig_effects fx;
    t[0] = term(RF_EFFECT_FRICTION_BODY, -0.5, NAN);
    expect_einval(t, 1, "friction_body: F must be >= 0 (N)");
    t[0] = term(RF_EFFECT_FRICTION_SUSP, NAN, NAN);
    expect_einval(t, 1, "friction_susp: F must be >= 0 (N)");
    t[0] = term(RF_EFFECT_DAMPER_ASYM, 900, -1);
    expect_einval(t, 1, "damper_asym: coefficients must be >= 0 (N s/m)");
    t[0] = term(RF_EFFECT_DAMPER_TOPMOUNT, 0, NAN);
    expect_einval(t, 1, "damper_topmount: kb must be > 0 (N/m)");
    t[0] = term(RF_EFFECT_TIRE_LIFTOFF, -20, NAN);
    expect_einval(t, 1, "tire_liftoff: static_load must be > 0 (N)");
    /* the same quantity twice */
    t[0] = term(RF_EFFECT_PARAM_MS, 350, NAN);
    t[1] = term(RF_EFFECT_FRICTION_BODY, 3, NAN);
    t[2] = term(RF_EFFECT_PARAM_MS, 360, NAN);
    expect_einval(t, 3, "param_ms: ms is set twice (also by param_ms)");
    t[0] = term(RF_EFFECT_DAMPER_ASYM, 900, 2600);
    t[1] = term(RF_EFFECT_DAMPER_ASYM, NAN, 2500);
    expect_einval(t, 2, "damper_asym: c_reb is set twice (also by damper_asym)");
    t[0] = term(RF_EFFECT_TIRE_LIFTOFF, NAN, NAN);
    t[1] = term(RF_EFFECT_TIRE_LIFTOFF, 2000, NAN);
    expect_einval(t, 2, "tire_liftoff: static_load is set twice (also by tire_liftoff)");
    t[0] = term(RF_EFFECT_COUNT, 1, 1);
    expect_einval(t, 1, "effect 13: unknown");
    /* NULL arguments */
    CHECK(rf_effect_apply_terms(NULL, 1, &b, &m, &fx) == RF_EINVAL);
    CHECK(rf_effect_apply_terms(t, 0, NULL, &m, &fx) == RF_EINVAL);
    CHECK(rf_effect_apply_terms(t, 0, &b, NULL, &fx) == RF_EINVAL);
    CHECK(rf_effect_apply_terms(t, 0, &b, &m, NULL) == RF_EINVAL);
    CHECK(rf_effect_terms_check(t, 0, NULL, NULL, 0) == RF_EINVAL);
}

/* The registry: names, parameters and lookup agree. */
static void test_registry(void)
{
    int e;
    for (e = 0; e < RF_EFFECT_COUNT; e++) {
        CHECK(rf_effect_find(rf_effect_name((rf_effect)e)) == e);
        CHECK(rf_effect_nparams((rf_effect)e) <= RF_EFFECT_MAX_PARAMS);
        CHECK(rf_effect_param_name((rf_effect)e, rf_effect_nparams((rf_effect)e)) == NULL);
    }
    CHECK(rf_effect_find("friction") == -1);
    CHECK(rf_effect_name(RF_EFFECT_COUNT) == NULL);
    CHECK(strcmp(rf_effect_param_name(RF_EFFECT_DAMPER_ASYM, 1), "c_reb") == 0);
    CHECK(rf_effect_is_linear(RF_EFFECT_PARAM_KT) && !rf_effect_is_linear(RF_EFFECT_TIRE_LIFTOFF));
}

int main(void)
{
    test_single();
    test_combined();
    test_errors();
    test_registry();
    return check_summary();
}
