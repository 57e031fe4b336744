/* Blind tests of nonlinear effects fitted to records (src/diagnose/
 * nlrecords.c through rf_records_diagnose). The records come from an
 * independent simulator written here, not from the rig the fit uses: the
 * quarter car's Newton equations by classical RK4 at a fortieth of the
 * sample step, the inputs in closed form, Coulomb friction regularised as
 * F·tanh(v/v0) (a stiff smooth law where the rig has exact stick–slip),
 * an asymmetric damper as two slopes, and uniform sensor noise. Chirps and a
 * random road (many random-phase sines), two fit records each; and, on 4 s
 * records, the honesty of the search: friction beyond its search limit, and
 * a progressive suspension spring that no effect of the catalogue models. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "records_suite.h"
#include "vehicle.h"
#include "ridefrf/records.h"

#define PI 3.14159265358979323846
#define FS 200.0
#define DUR 15.0
#define NS 3000    /* FS · DUR */
#define SUB 40     /* RK4 steps per sample */
#define V0 1e-3    /* friction regularisation velocity, m/s */

typedef struct {
    double ms, mu, ks, kt;
    double c_comp, c_reb;        /* damper slopes (equal: linear) */
    double f_susp, f_body;       /* friction, N */
    double k3_susp;              /* a progressive suspension spring k3·x³, N/m³ (no
                                    effect of the catalogue) */
} truth;

typedef struct {
    int random;                  /* 0: chirp f0 -> f1; 1: random road */
    double amp, f0, f1;
    unsigned seed;
    double dur;                  /* s (0: DUR) */
} road_spec;


#define NRAND 60
static double rf_[NRAND], ra[NRAND], rp[NRAND];

static void road_init(const road_spec *x)
{
    int i;
    rng = 0x2545F4914F6CDD1Dull ^ (x->seed * 0x9E3779B97F4A7C15ull);
    for (i = 0; x->random && i < NRAND; i++) {   /* 0.5-12 Hz, displacement ~ 1/f */
        rf_[i] = 0.5 * pow(24.0, (i + urand()) / NRAND);
        ra[i] = x->amp / sqrt((double)NRAND) * 2.0 / rf_[i];
        rp[i] = 2 * PI * urand();
    }
}

static void road(const road_spec *x, double t, double *z, double *zd)
{
    double env = t < 1 ? t : 1.0, envd = t < 1 ? 1.0 : 0.0, s = 0, sd = 0;
    int i;
    if (x->random) {
        for (i = 0; i < NRAND; i++) {
            double w = 2 * PI * rf_[i];
            s += ra[i] * sin(w * t + rp[i]);
            sd += ra[i] * w * cos(w * t + rp[i]);
        }
    } else {
        double k = (x->f1 - x->f0) / (x->dur > 0 ? x->dur : DUR), ph = 2 * PI * (x->f0 * t + 0.5 * k * t * t);
        s = x->amp * sin(ph);
        sd = x->amp * cos(ph) * 2 * PI * (x->f0 + k * t);
    }
    *z = env * s;
    *zd = envd * s + env * sd;
}

/* state (zs, zu, vs, vu); acc[2] the accelerations */
static void deriv(const void *qv, const void *xv, double t, const double *s, double *d)
{
    const truth *q = qv;
    const road_spec *x = xv;
    double zr, zrd, vrel = s[2] - s[3], fd, fs, ft;
    road(x, t, &zr, &zrd);
    fd = vrel < 0 ? q->c_comp * vrel : q->c_reb * vrel;
    fs = q->ks * (s[0] - s[1]) + q->k3_susp * pow(s[0] - s[1], 3) + fd +
         q->f_susp * tanh(vrel / V0);
    ft = q->kt * (zr - s[1]);
    d[0] = s[2];
    d[1] = s[3];
    d[2] = (-fs - q->f_body * tanh(s[2] / V0)) / q->ms;
    d[3] = (fs + ft) / q->mu;
}

typedef struct {
    double zr[NS], acc[NS], travel[NS];
    rf_record r;
} rec_buf;

static void make_record(const truth *q, const road_spec *x, rec_buf *b)
{
    double s[4] = {0, 0, 0, 0}, h = 1.0 / FS / SUB, t = 0;
    size_t k, ns = x->dur > 0 ? (size_t)(x->dur * FS) : NS;
    int j;
    road_init(x);
    for (k = 0; k < ns; k++) {
        double zr, zrd, d[4];
        road(x, (double)k / FS, &zr, &zrd);
        deriv(q, x, t, s, d);
        b->zr[k] = zr + 5e-6 * (2 * urand() - 1);
        b->acc[k] = d[2] + 0.01 * (2 * urand() - 1);
        b->travel[k] = s[0] - s[1] + 10e-6 * (2 * urand() - 1);
        for (j = 0; j < SUB; j++) {
            qsim_rk4(deriv, q, x, t, h, s);
            t += h;
        }
    }
    memset(&b->r, 0, sizeof b->r);
    b->r.ns = ns;
    b->r.dt_s = 1.0 / FS;
    b->r.u[0] = b->zr;
    b->r.nout = 2;
    b->r.out[0] = 2;   /* zs_acc */
    b->r.out[1] = 4;   /* travel */
    b->r.y[0] = b->acc;
    b->r.y[1] = b->travel;
    b->r.name = "synthetic";
}

static rec_buf bufs[2];
static const truth nominal = {300, 40, 18000, 180000, 1200, 1200, 0, 0, 0};

static void run(const truth *q, const road_spec *x, rf_records_diagnosis *d)
{
    rf_model m = quarter_car(nominal.ms, nominal.mu, nominal.ks, 1200, nominal.kt, 0);
    rf_record rec[2];
    size_t i;
    for (i = 0; i < 2; i++) {
        make_record(q, &x[i], &bufs[i]);
        rec[i] = bufs[i].r;
    }
    CHECK(rf_records_diagnose(&m, rec, 2, NULL, NULL, d) == RF_OK);
}

/* No linear term found besides the ones named (a ',' separated list). */
static int only_terms(const rf_records_diagnosis *d, const char *allowed)
{
    size_t i;
    for (i = 0; i < d->up.nterm; i++)
        if (!strstr(allowed, d->up.p[d->up.term[i]].name)) {
            fprintf(stderr, "unexpected term %s = %g\n", d->up.p[d->up.term[i]].name,
                    d->up.p[d->up.term[i]].value);
            return 0;
        }
    return 1;
}

static const road_spec chirps[2] = {{0, 0.006, 0.5, 20, 1, 0}, {0, 0.010, 0.5, 20, 2, 0}};

static void test_friction_susp(void)
{
    static rf_records_diagnosis d;
    truth q = nominal;
    q.f_susp = 150;
    run(&q, chirps, &d);
    CHECK(d.nl.neffect == 1);   /* one effect, no second one beside it */
    CHECK(d.nl.eff[0].effect == RF_EFFECT_FRICTION_SUSP);
    CHECK_CLOSE(d.nl.eff[0].p[0], 150, 0, 0.05);
    CHECK(only_terms(&d, ""));
    CHECK(!d.nl.eff[0].at_bound[0]);
    CHECK(!d.unsure);
    CHECK(d.nrmse_after < 0.5 * d.nrmse_before);
}

static void test_friction_body_random(void)
{
    static rf_records_diagnosis d;
    static const road_spec x[2] = {{1, 0.004, 0, 0, 3, 0}, {1, 0.007, 0, 0, 4, 0}};
    truth q = nominal;
    q.f_body = 100;
    run(&q, x, &d);
    CHECK(d.nl.neffect == 1);
    CHECK(d.nl.eff[0].effect == RF_EFFECT_FRICTION_BODY);
    CHECK_CLOSE(d.nl.eff[0].p[0], 100, 0, 0.05);
    CHECK(only_terms(&d, ""));
}

static void test_damper_asym(void)
{
    static rf_records_diagnosis d;
    truth q = nominal;
    q.c_comp = 600;
    q.c_reb = 1800;
    run(&q, chirps, &d);
    CHECK(d.nl.neffect == 1);
    CHECK(d.nl.eff[0].effect == RF_EFFECT_DAMPER_ASYM);
    CHECK_CLOSE(d.nl.eff[0].p[0], 600, 0, 0.05);
    CHECK_CLOSE(d.nl.eff[0].p[1], 1800, 0, 0.05);
    CHECK(only_terms(&d, ""));
}

/* Friction and a wrong tire at once. */
static void test_compound(void)
{
    static rf_records_diagnosis d;
    truth q = nominal;
    q.f_susp = 120;
    q.kt = 1.3 * nominal.kt;
    run(&q, chirps, &d);
    CHECK(d.nl.neffect == 1);
    CHECK(d.nl.eff[0].effect == RF_EFFECT_FRICTION_SUSP);
    CHECK_CLOSE(d.nl.eff[0].p[0], 120, 0, 0.05);
    CHECK(param(&d, "kt")->state == RF_UP_FOUND);
    CHECK_CLOSE(param(&d, "kt")->value, q.kt, 0, 0.05);
    if (!CHECK(only_terms(&d, "kt"))) {
        size_t i;
        for (i = 0; i < d.up.nparam; i++)
            fprintf(stderr, "%s %g state %d\n", d.up.p[i].name, d.up.p[i].value, (int)d.up.p[i].state);
    }
}

/* Two nonlinear effects at once: suspension friction and an asymmetric
 * damper, both found (the one alone leaves a gap the other closes). */
static void test_two_effects(void)
{
    static rf_records_diagnosis d;
    const rf_nlrec_effect *fr = NULL, *da = NULL;
    size_t i;
    truth q = nominal;
    q.f_susp = 140;
    q.c_comp = 700;
    q.c_reb = 1700;
    run(&q, chirps, &d);
    CHECK(d.nl.neffect == 2);
    for (i = 0; i < d.nl.neffect; i++) {
        if (d.nl.eff[i].effect == RF_EFFECT_FRICTION_SUSP) fr = &d.nl.eff[i];
        if (d.nl.eff[i].effect == RF_EFFECT_DAMPER_ASYM) da = &d.nl.eff[i];
    }
    if (CHECK(fr && da)) {
        CHECK_CLOSE(fr->p[0], 140, 0, 0.05);
        CHECK_CLOSE(da->p[0], 700, 0, 0.05);
        CHECK_CLOSE(da->p[1], 1700, 0, 0.05);
    } else {
        for (i = 0; i < d.nl.neffect; i++)
            fprintf(stderr, "effect %s %g %g\n", rf_effect_name(d.nl.eff[i].effect),
                    d.nl.eff[i].p[0], d.nl.eff[i].p[1]);
    }
    CHECK(d.nl.eff[0].importance >= d.nl.eff[1].importance);
    CHECK(only_terms(&d, ""));
    CHECK(d.nl.val_after < d.nl.cand[0].val_loss);   /* below the best single effect */
    CHECK(!d.unsure);
}

/* The model is right: no effect, no term. */
static void test_none(void)
{
    static rf_records_diagnosis d;
    run(&nominal, chirps, &d);
    CHECK(d.nl.neffect == 0);
    CHECK(d.up.nterm == 0);
    CHECK(!d.unsure);
}

/* Honesty on short records (4 s): suspension friction of 1400 N, beyond
 * its search limit (30 % of the static tire load, 1000 N here), slipping
 * near wheel hop: reported at the limit, not as a finding, and the report
 * unsure saying so. */
static void test_friction_at_bound(void)
{
    static rf_records_diagnosis d;
    static const road_spec x[2] = {{0, 0.008, 0.5, 15, 5, 4}, {0, 0.012, 0.5, 15, 6, 4}};
    truth q = nominal;
    q.f_susp = 1400;
    run(&q, x, &d);
    if (CHECK(d.nl.neffect >= 1)) {
        CHECK(d.nl.eff[0].effect == RF_EFFECT_FRICTION_SUSP);
        CHECK(d.nl.eff[0].at_bound[0]);
        CHECK_CLOSE(d.nl.eff[0].p[0], 0.3 * 340 * 9.80665, 0, 0.01);
    }
    CHECK(d.unsure);
    CHECK(strstr(d.why, "friction_susp: F ended at its search limit") != NULL);
}

/* A progressive suspension spring, which no effect of the catalogue models
 * (tire_stiffening acts on the tire): the search is made and a gap is left,
 * named as such. */
static void test_unmodelled(void)
{
    static rf_records_diagnosis d;
    static const road_spec x[2] = {{0, 0.010, 0.5, 15, 7, 4}, {0, 0.016, 0.5, 15, 8, 4}};
    truth q = nominal;
    q.k3_susp = 4e8;
    run(&q, x, &d);
    CHECK(d.nl.sought);
    CHECK(d.unsure);
    CHECK(strstr(d.why, "a gap remains that neither the model's linear parameters nor up to "
                        "two effects of the catalogue explain") != NULL);
}

int main(void)
{
    test_friction_susp();
    test_friction_body_random();
    test_damper_asym();
    test_compound();
    test_two_effects();
    test_none();
    test_friction_at_bound();
    test_unmodelled();
    return check_summary();
}
