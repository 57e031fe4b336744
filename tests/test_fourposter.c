/* Tests for four-poster rigs (src/measure/measured.c pads, src/diagnose/
 * fourposter.c): the pad patterns' signs; the MEASURED input column and its
 * errors; the linear prediction of a pattern against the engine's own
 * multi-wheel input (a pad in antiphase is a pad delayed by half a period)
 * and against static limits; blind diagnoses of half and full cars whose
 * data come from the time-domain simulator (simulate.h, exact
 * discretisation, not the FRF the fit uses) with 1 % / 0.5 deg noise;
 * effects at one corner from the four-poster rig (the right corner and
 * effect, the parameter to 5 %), and a corner the data cannot tell from
 * its mirror said to be unsure because the two corners' fits tie. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "vehicle.h"
#include "ridefrf/fourposter.h"
#include "ridefrf/frf.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/simulate.h"

#define PI 3.14159265358979323846


static rf_model half_car(void)
{
    rf_model m;
    memset(&m, 0, sizeof m);
    m.kind = RF_HALF;
    set_key(&m, RF_K_MS, 640); set_key(&m, RF_K_IY, 980); set_key(&m, RF_K_A, 1.12);
    set_key(&m, RF_K_B, 1.43); set_key(&m, RF_K_MUF, 38); set_key(&m, RF_K_MUR, 33);
    set_key(&m, RF_K_KSF, 19800); set_key(&m, RF_K_KSR, 17400); set_key(&m, RF_K_CSF, 1450);
    set_key(&m, RF_K_CSR, 1320); set_key(&m, RF_K_KTF, 190000); set_key(&m, RF_K_KTR, 185000);
    return m;
}

static unsigned long rng = 12345;
static double unif(void)
{
    rng = rng * 6364136223846793005ul + 1442695040888963407ul;
    return ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(2 * PI * unif()); }

static void test_signs(void)
{
    rf_model m = fourposter_full_car(), h = half_car();
    rf_system s, sh;
    double g[RF_MAX_WHEEL];
    static const double want[4][4] = {{1, 1, 1, 1}, {1, 1, -1, -1}, {1, -1, 1, -1}, {1, -1, -1, 1}};
    int p, w;
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    CHECK(rf_system_assemble(&h, &sh) == RF_OK);
    for (p = 0; p < 4; p++) {
        CHECK(rf_pad_signs(&s, p, g) == RF_OK);
        for (w = 0; w < 4; w++) CHECK(g[w] == want[p][w]);
    }
    CHECK(rf_pad_signs(&s, RF_PAD_WHEEL + 2, g) == RF_OK && g[2] == 1 && g[0] == 0 && g[3] == 0);
    CHECK(strcmp(rf_pad_name(&s, RF_PAD_WHEEL + 3), "rr") == 0);
    CHECK(strcmp(rf_pad_name(&s, RF_PAD_WARP), "warp") == 0);
    CHECK(rf_pad_signs(&sh, RF_PAD_PITCH, g) == RF_OK && g[0] == 1 && g[1] == -1);
    CHECK(rf_pad_signs(&sh, RF_PAD_ROLL, g) == RF_EINVAL);
    CHECK(rf_pad_signs(&sh, RF_PAD_WARP, g) == RF_EINVAL);
    CHECK(rf_pad_signs(&sh, RF_PAD_WHEEL + 2, g) == RF_EINVAL);
    CHECK(rf_pad_name(&sh, RF_PAD_ROLL) == NULL);
    CHECK(rf_pad_signs(&s, -1, g) == RF_EINVAL);
}

static int parse(const rf_model *m, const char *text, rf_measured *out, char *err, size_t errlen)
{
    rf_system s;
    if (rf_system_assemble(m, &s) != RF_OK) return -1;
    return rf_measured_parse(text, strlen(text), "t.tsv", &s, out, err, errlen) == RF_OK;
}

static void expect_error(const rf_model *m, const char *text, const char *want)
{
    rf_measured meas;
    char err[512] = "";
    int ok = parse(m, text, &meas, err, sizeof err);
    CHECK(ok == 0);
    if (!CHECK(strstr(err, want) != NULL)) fprintf(stderr, "  got: %s\n  want: %s\n", err, want);
}

static void test_parse(void)
{
    rf_model m = fourposter_full_car(), h = half_car(), q = quarter_car(300, 40, 18000, 1200, 180000, 0);
    rf_measured meas;
    char err[512];
    CHECK(parse(&m, "# f_hz input road_amp_m output amp phase_deg\n"
                    "1.5 heave 0.003 z_acc 0.4 120\n1.5 roll 0.003 z_acc 0.01 30\n"
                    "1.5 rr 0.003 z_acc 0.1 100\n", &meas, err, sizeof err) == 1);
    CHECK(meas.n == 3 && meas.rows[0].input == RF_PAD_HEAVE && meas.rows[1].input == RF_PAD_ROLL &&
          meas.rows[2].input == RF_PAD_WHEEL + 3 && (meas.has & (1u << RF_COL_INPUT)));
    rf_measured_free(&meas);
    /* without a header: f_hz input road_amp_m output amp phase_deg */
    CHECK(parse(&h, "2 pitch 0.004 travel_r 0.001 10\n2 f 0.004 travel_r 0.001 10\n", &meas, err,
                sizeof err) == 1);
    CHECK(meas.n == 2 && meas.rows[0].input == RF_PAD_PITCH && meas.rows[1].input == RF_PAD_WHEEL);
    rf_measured_free(&meas);
    /* the input column can come anywhere */
    CHECK(parse(&h, "# f_hz road_amp_m output amp input\n2 0.004 z 0.001 heave\n", &meas, err,
                sizeof err) == 1 && meas.rows[0].input == RF_PAD_HEAVE);
    rf_measured_free(&meas);
    expect_error(&h, "# f_hz input road_amp_m output amp\n1 heave 0.003 z 1\n1 roll 0.003 z 1\n",
                 "t.tsv:3: column 'input': 'roll' is not an input of a half car");
    expect_error(&h, "1 fl 0.003 z 1 0\n", "t.tsv:1: column 'input': 'fl' is not an input of a "
                 "half car (pads: f, r; patterns heave, pitch) (did you mean 'f'?)");
    expect_error(&m, "1 heav 0.003 z 1 0\n", "(did you mean 'heave'?)");
    expect_error(&m, "1 f 0.003 z 1 0\n", "'f' is not an input of a full car (pads: fl, fr, rl, "
                 "rr; patterns heave, pitch, roll, warp)");
    expect_error(&m, "# f_hz road_amp_m output amp phase_deg\n1 0.003 z_acc 1 0\n",
                 "t.tsv:1: column 'input': required for a full car");
    expect_error(&q, "# f_hz input road_amp_m output amp\n1 heave 0.003 zs 1\n",
                 "t.tsv:1: column 'input': only for half and full cars");
    expect_error(&m, "1 heave 0.003 z 1 0\n1 heave 0.003 z 2 0\n",
                 "t.tsv:2: duplicated test point (f_hz 1, road_amp_m 0.003, same output and input");
    /* the same point under another input is no duplicate */
    CHECK(parse(&m, "1 heave 0.003 z 1 0\n1 pitch 0.003 z 2 0\n", &meas, err, sizeof err) == 1);
    rf_measured_free(&meas);
}

/* The pattern prediction against rf_frf_eval with the engine's own
 * multi-wheel input: a pad in antiphase is that pad delayed by half a
 * period; and static limits (the body follows the pads). */
static void test_predict(void)
{
    rf_model m = fourposter_full_car();
    rf_system s;
    rf_frf *w;
    rf_measured meas;
    char text[8192], err[256];
    size_t len = 0, i, n, o;
    static const char *outs[] = {"z_acc", "pitch", "roll_acc", "zu_fl", "travel_rl", "tire_force_fr"};
    static const double freqs[] = {0.713, 1.47, 3.9, 11.2, 27.3};
    double amp[256], ph[256];
    set_key(&m, RF_K_CTF, 83);   /* tire damping: the road-rate terms count too */
    CHECK(rf_system_assemble(&m, &s) == RF_OK);
    for (i = 0; i < 5; i++)
        for (int p = 0; p < RF_PAD_WHEEL + 4; p++)
            for (o = 0; o < 6; o++)
                len += (size_t)snprintf(text + len, sizeof text - len, "%.12g %s 0.0037 %s 1 0\n",
                                        freqs[i], rf_pad_name(&s, p), outs[o]);
    if (!CHECK(parse(&m, text, &meas, err, sizeof err) == 1)) { fprintf(stderr, "%s\n", err); return; }
    n = meas.n;
    CHECK(rf_fourposter_predict(&m, NULL, NULL, NULL, 0, &meas, 1, amp, ph) == RF_OK);
    w = rf_frf_alloc(&s);
    for (i = 0; i < n; i++) {
        const rf_meas_row *r = &meas.rows[i];
        rf_input in;
        rf_output out;
        double g[RF_MAX_WHEEL];
        double complex h;
        int k;
        CHECK(rf_pad_signs(&s, r->input, g) == RF_OK);
        memset(&in, 0, sizeof in);
        in.force_dof = RF_INPUT_ROAD;
        for (k = 0; k < 4; k++) {
            in.active[k] = g[k] != 0;
            in.delay_s[k] = g[k] < 0 ? 0.5 / r->f_hz : 0;
        }
        /* phases relative to the fl pad or the wheel alone: both undelayed */
        CHECK(rf_system_output(&s, r->output, &out) == RF_OK);
        CHECK(rf_frf_eval(w, &in, &out, 1, r->f_hz, &h) == RF_OK);
        /* outputs the symmetric car does not move under this input are
         * round-off in both: no phase */
        CHECK_CLOSE(amp[i], cabs(h) * 0.0037, 1e-13, 1e-11);
        if (cabs(h) > 1e-9) CHECK_CLOSE(remainder(ph[i] - carg(h) * 180 / PI, 360.0), 0, 1e-8, 0);
    }
    rf_frf_free(w);
    rf_measured_free(&meas);
    /* the body follows slow pads: heave z = A, pitch 2A/(a+b), roll 2A/t (tf = tr) */
    {
        rf_model m2 = fourposter_full_car();
        set_key(&m2, RF_K_TR, 1.55);
        CHECK(parse(&m2, "0.01 heave 0.002 z 1 0\n0.01 pitch 0.002 pitch 1 0\n"
                         "0.01 roll 0.002 roll 1 0\n0.01 warp 0.002 roll 1 0\n", &meas, err,
                    sizeof err) == 1);
        CHECK(rf_fourposter_predict(&m2, NULL, NULL, NULL, 0, &meas, 1, amp, ph) == RF_OK);
        CHECK_CLOSE(amp[0], 0.002, 0, 1e-3);
        CHECK_CLOSE(amp[1], 2 * 0.002 / (1.185 + 1.515), 0, 1e-3);
        CHECK_CLOSE(amp[2], 2 * 0.002 / 1.55, 0, 1e-3);
        CHECK(fabs(ph[0]) < 1 && fabs(ph[1]) < 1 && fabs(ph[2]) < 1);
        rf_measured_free(&meas);
    }
}

/* Stepped sines from the time-domain simulator: each pattern of pats at 30
 * frequencies 0.5-20 Hz and road amplitudes 3 and 6 mm, outputs outs; 1 %
 * amplitude and 0.5 deg phase noise. */
#define SIM_PER_CYCLE 64
#define SIM_SETTLE_S 8.0
#define SIM_CYCLES 4
static int simulate(const rf_model *truth, const int *pats, size_t npat, const char *const *outs,
                    size_t nout, int roll, rf_measured *meas)
{
    static const double amps[2] = {0.003, 0.006};
    rf_system s;
    rf_output o[RF_MAX_OUTPUT];
    size_t i, p, q, k, a, cap = 2 * 30 * npat * nout;
    if (rf_system_assemble(truth, &s) != RF_OK) return 0;
    if (!roll) {   /* roll_acc comes third in full_outs */
        static const char *const no_roll[] = {"z_acc", "pitch_acc", "zu_fl_acc", "zu_rr_acc",
                                              "travel_fl", "travel_fr", "travel_rl", "travel_rr"};
        if (nout == 9) { outs = no_roll; nout = 8; }
    }
    for (q = 0; q < nout; q++)
        if (rf_system_output_find(&s, outs[q], &o[q]) != RF_OK) return 0;
    meas->rows = calloc(cap, sizeof *meas->rows);
    meas->n = 0;
    meas->has = (1u << RF_COL_F_HZ) | (1u << RF_COL_ROAD_AMP) | (1u << RF_COL_OUTPUT) |
                (1u << RF_COL_AMP) | (1u << RF_COL_PHASE) | (1u << RF_COL_INPUT);
    if (!meas->rows) return 0;
    for (i = 0; i < 30; i++) {
        double f = 0.5 * pow(40.0, (double)i / 29.0), dt = 1 / (f * SIM_PER_CYCLE);
        size_t ncyc = (size_t)ceil(SIM_SETTLE_S * f) + SIM_CYCLES, ns = ncyc * SIM_PER_CYCLE + 1;
        size_t k0 = ns - 1 - SIM_CYCLES * SIM_PER_CYCLE;
        rf_sim_plan plan;
        double *u = malloc(ns * sizeof *u), *y = malloc(nout * ns * sizeof *y);
        double *neg = malloc(ns * sizeof *neg);
        if (!u || !y || !neg || rf_sim_plan_make(&s, NULL, dt, &plan) != RF_OK) {
            free(u); free(y); free(neg);
            return 0;
        }
        for (k = 0; k < ns; k++) {
            u[k] = sin(2 * PI * f * (double)k * dt);
            neg[k] = -u[k];
        }
        for (p = 0; p < npat; p++) {
            const double *uw[RF_MAX_WHEEL];
            double g[RF_MAX_WHEEL];
            double complex ref = 0;
            rf_pad_signs(&s, pats[p], g);
            for (k = 0; k < s.nw; k++) uw[k] = g[k] > 0 ? u : g[k] < 0 ? neg : NULL;
            if (rf_sim_run(&plan, &s, uw, NULL, NULL, NULL, ns, o, nout, y) != RF_OK) {
                free(u); free(y); free(neg);
                return 0;
            }
            for (k = k0; k < ns - 1; k++) ref += u[k] * cexp(-I * 2 * PI * f * (double)k * dt);
            for (q = 0; q < nout; q++) {
                double complex Y = 0, H;
                for (k = k0; k < ns - 1; k++) Y += y[q * ns + k] * cexp(-I * 2 * PI * f * (double)k * dt);
                H = Y / ref;
                for (a = 0; a < 2; a++) {
                    rf_meas_row *r = &meas->rows[meas->n++];
                    r->f_hz = f;
                    r->input = pats[p];
                    r->road_amp_m = amps[a];
                    r->output = 0;
                    for (k = 0; k < rf_system_output_count(&s); k++) {
                        rf_output ok;
                        rf_system_output(&s, k, &ok);
                        if (strcmp(ok.name, outs[q]) == 0) r->output = k;
                    }
                    r->amp = cabs(H) * amps[a] * (1 + 0.01 * gauss());
                    r->phase_deg = carg(H) * 180 / PI + 0.5 * gauss();
                    r->mean = r->h2_amp = r->h3_amp = NAN;
                    r->line = meas->n;
                }
            }
        }
        free(u);
        free(y);
        free(neg);
    }
    /* a symmetric car does not move some outputs under some patterns (roll
     * under heave): a rig reports no fundamental there, drop those rows */
    {
        double mx[RF_MAX_OUTPUT] = {0};
        size_t keep = 0;
        for (i = 0; i < meas->n; i++)
            mx[meas->rows[i].output] = fmax(mx[meas->rows[i].output], meas->rows[i].amp);
        for (i = 0; i < meas->n; i++)
            if (meas->rows[i].amp > 1e-6 * mx[meas->rows[i].output]) meas->rows[keep++] = meas->rows[i];
        meas->n = keep;
    }
    return 1;
}

static const char *const full_outs[] = {"z_acc", "pitch_acc", "roll_acc", "zu_fl_acc", "zu_rr_acc",
                                        "travel_fl", "travel_fr", "travel_rl", "travel_rr"};
static const char *const half_outs[] = {"z_acc", "pitch_acc", "zu_f_acc", "zu_r_acc", "travel_f",
                                        "travel_r"};
static const int all4[] = {RF_PAD_HEAVE, RF_PAD_PITCH, RF_PAD_ROLL, RF_PAD_WARP};

/* Diagnose model against data simulated from truth; the chosen effect
 * must be want (value want_v within 5 %). */
static void blind(const char *label, const rf_model *model, const rf_model *truth,
                  const int *pats, size_t npat, const char *want, double want_v,
                  rf_fp_diagnosis *d)
{
    rf_measured meas;
    int full = model->kind == RF_FULL, roll = 0;
    size_t i;
    for (i = 0; i < npat; i++) roll |= pats[i] == RF_PAD_ROLL || pats[i] == RF_PAD_WARP;
    /* without roll or warp the symmetric car does not roll: no roll sensor */
    if (!CHECK(simulate(truth, pats, npat, full ? full_outs : half_outs, full ? 9 : 6, roll,
                        &meas)))
        return;
    if (CHECK(rf_fourposter_diagnose(model, &meas, NULL, 0, NULL, d) == RF_OK)) {
        int ok = want ? CHECK(strcmp(d->cand[0].effect.name, want) == 0) : 1;
        if (want_v > 0) ok &= CHECK_CLOSE(d->cand[0].value, want_v, 0, 0.05);
        ok &= CHECK(!d->cand[0].at_bound);
        if (want_v > 0) ok &= CHECK(d->final_heldout_gap_after_db < 0.5 * d->heldout_gap_before_db);
        if (!ok || getenv("FP_VERBOSE"))
            fprintf(stderr, "%s: chosen %s = %g (want %s = %g), unsure %d (%s), gap %g -> %g dB, "
                    "runner-up %s\n", label, d->cand[0].effect.name, d->cand[0].value, want ? want : "-",
                    want_v, d->unsure, d->why, d->heldout_gap_before_db,
                    d->final_heldout_gap_after_db, d->ncand > 1 ? d->cand[1].effect.name : "-");
        if (!ok || getenv("FP_VERBOSE"))
            for (size_t k = 0; k < d->neffects; k++)
                fprintf(stderr, "  final effect %s = %g\n", d->effects[k].name, d->effect_value[k]);
    }
    rf_measured_free(&meas);
}

static int undetermined(const rf_fp_diagnosis *d, const char *name)
{
    size_t i;
    for (i = 0; i < d->nundetermined; i++)
        if (strcmp(d->undetermined[i].name, name) == 0) return 1;
    return 0;
}

static void test_blind(void)
{
    static rf_fp_diagnosis d;
    rf_model m = fourposter_full_car(), t;
    rf_model h = half_car();
    static const int hp[] = {RF_PAD_HEAVE, RF_PAD_PITCH};

    t = m; set_key(&t, RF_K_KSR, 0.82 * 23100);
    blind("full ksr", &m, &t, all4, 4, "param_ksr", 0.82 * 23100, &d);
    CHECK(d.neffects == 1 && !d.unsure && d.nundetermined == 0);
    t = m; set_key(&t, RF_K_KARBF, 1.63 * 9100);
    blind("full karbf", &m, &t, all4, 4, "param_karbf", 1.63 * 9100, &d);
    CHECK(d.gap_input == RF_PAD_ROLL || d.gap_input == RF_PAD_WARP);   /* the bar acts in roll */
    t = m; set_key(&t, RF_K_IY, 1.27 * 2140);
    blind("full iy", &m, &t, all4, 4, "param_iy", 1.27 * 2140, &d);
    t = m; set_key(&t, RF_K_A, 1.262); set_key(&t, RF_K_B, 2.7 - 1.262);   /* CG moved rearward */
    blind("full CG", &m, &t, all4, 4, NULL, 0, &d);   /* a and b move together: a pair */
    if (CHECK(d.neffects == 2)) {
        int ia = strcmp(d.effects[0].name, "param_a") == 0 ? 0 : 1;
        CHECK(strcmp(d.effects[ia].name, "param_a") == 0 && strcmp(d.effects[1 - ia].name, "param_b") == 0);
        CHECK_CLOSE(d.effect_value[ia], 1.262, 0, 0.01);
        CHECK_CLOSE(d.effect_value[1 - ia], 2.7 - 1.262, 0, 0.01);
        CHECK(d.final_heldout_gap_after_db < 0.15 && !d.effects_at_bound);
        for (int k = 0; k < 2; k++)   /* each term's standard error: finite, below the 1 % */
            CHECK(d.effect_sigma[k] > 0 && d.effect_sigma[k] < 0.01 * d.effect_value[k]);
    }
    t = m;
    blind("full none", &m, &t, all4, 4, "none", 0, &d);
    CHECK(!d.unsure && d.neffects == 0);
    /* heave and pitch alone: a left-right symmetric car never rolls, so roll
     * inertia, tracks and bars are not determined, and are said to be so */
    blind("full heave+pitch", &m, &t, hp, 2, "none", 0, &d);
    CHECK(undetermined(&d, "param_ix") && undetermined(&d, "param_karbf") &&
          undetermined(&d, "param_karbr") && undetermined(&d, "param_tf"));
    CHECK(!undetermined(&d, "param_ksr"));
    /* ... and roll data determine them */
    t = m; set_key(&t, RF_K_IX, 0.75 * 512);
    blind("full ix", &m, &t, all4, 4, "param_ix", 0.75 * 512, &d);

    t = h; set_key(&t, RF_K_CSR, 0.71 * 1320);
    blind("half csr", &h, &t, hp, 2, "param_csr", 0.71 * 1320, &d);
    t = h; set_key(&t, RF_K_MS, 1.18 * 640);
    blind("half ms", &h, &t, hp, 2, "param_ms", 1.18 * 640, &d);
    t = h; set_key(&t, RF_K_CTR, 260);
    blind("half tire damping", &h, &t, hp, 2, "tire_damping_r", 260, &d);
    t = h;
    blind("half none", &h, &t, hp, 2, "none", 0, &d);
}

/* A harmonic as a DFT reads it: the true one plus complex noise of RMS
 * 0.5 % of the fundamental amp. */
static double noisy_harmonic(double h, double amp)
{
    double re = h + 0.005 * amp * gauss() / sqrt(2.0), im = 0.005 * amp * gauss() / sqrt(2.0);
    return sqrt(re * re + im * im);
}

/* Stepped sines from the four-poster rig with an effect at one corner:
 * nf frequencies 0.5-20 Hz, pads amps[0..2), the patterns and outputs
 * given; 1 % / 0.5 deg noise on the fundamentals; with harm, the mean and
 * the 2nd and 3rd harmonics too, with noise of 0.5 % of the fundamental
 * (without, the fit reads fundamentals). */
static int rig_data_h(const rf_model *m, const rf_corner_effect *fx, size_t nf, const double *amps,
                      const int *pats, size_t npat, const char *const *outs, size_t nout,
                      int harm, rf_measured *meas)
{
    rf_system s;
    size_t i, p, q, a, k, idx[RF_MAX_OUTPUT];
    if (rf_system_assemble(m, &s) != RF_OK) return 0;
    for (q = 0; q < nout; q++)
        for (k = 0; k < rf_system_output_count(&s); k++) {
            rf_output o;
            rf_system_output(&s, k, &o);
            if (strcmp(o.name, outs[q]) == 0) idx[q] = k;
        }
    meas->rows = calloc(2 * nf * npat * nout, sizeof *meas->rows);
    meas->n = 0;
    meas->has = (1u << RF_COL_F_HZ) | (1u << RF_COL_ROAD_AMP) | (1u << RF_COL_OUTPUT) |
                (1u << RF_COL_AMP) | (1u << RF_COL_PHASE) | (1u << RF_COL_INPUT);
    if (harm) meas->has |= (1u << RF_COL_MEAN) | (1u << RF_COL_H2) | (1u << RF_COL_H3);
    if (!meas->rows) return 0;
    for (a = 0; a < 2; a++)
        for (p = 0; p < npat; p++)
            for (i = 0; i < nf; i++) {
                double f = 0.5 * pow(40.0, (double)i / (double)(nf - 1)), g[RF_MAX_WHEEL];
                rf_rig_harmonics h[RF_MAX_OUTPUT];
                rf_status st;
                rf_pad_signs(&s, pats[p], g);
                st = rf_rig_car_point(m, fx, fx ? 1 : 0, NULL, f, amps[a], g, h);
                if (st != RF_OK && st != RF_ENOCONV) return 0;
                for (q = 0; q < nout; q++) {
                    rf_meas_row *r = &meas->rows[meas->n];
                    if (!(h[idx[q]].amp > 1e-9 * amps[a])) continue;   /* not moved */
                    r->f_hz = f;
                    r->input = pats[p];
                    r->road_amp_m = amps[a];
                    r->output = idx[q];
                    r->amp = h[idx[q]].amp * (1 + 0.01 * gauss());
                    r->phase_deg = h[idx[q]].phase_deg + 0.5 * gauss();
                    r->mean = r->h2_amp = r->h3_amp = NAN;
                    if (harm) {
                        r->mean = h[idx[q]].mean + 0.005 * h[idx[q]].amp * gauss();
                        r->h2_amp = noisy_harmonic(h[idx[q]].h2_amp, h[idx[q]].amp);
                        r->h3_amp = noisy_harmonic(h[idx[q]].h3_amp, h[idx[q]].amp);
                    }
                    r->line = ++meas->n;
                }
            }
    return 1;
}

static int rig_data(const rf_model *m, const rf_corner_effect *fx, size_t nf, const double *amps,
                    const int *pats, size_t npat, const char *const *outs, size_t nout,
                    rf_measured *meas)
{
    return rig_data_h(m, fx, nf, amps, pats, npat, outs, nout, 0, meas);
}

/* The final model as rf_fourposter_predict gives it (what --table draws):
 * its RMS dB gap over every row is the diagnosis's, corner effects included. */
static int final_prediction(const rf_model *m, const rf_measured *meas, const rf_fp_diagnosis *d)
{
    size_t n = meas->n, i;
    double *amp = malloc(2 * n * sizeof *amp), s = 0;
    int ok = CHECK(amp != NULL) &&
             CHECK(rf_fourposter_predict(m, d->effects, d->effect_value, d->effect_value2,
                                         d->neffects, meas, 0, amp, amp + n) == RF_OK);
    if (ok) {
        for (i = 0; i < n; i++) {
            double r = 20 * log10(amp[i] / meas->rows[i].amp);
            s += r * r;
        }
        ok = CHECK_CLOSE(sqrt(s / (double)n), d->final_gap_after_db, 1e-12, 1e-9);
    }
    free(amp);
    return ok;
}

/* Diagnose m against rig data with effect fx: the chosen effect must be
 * want, its value want_v within 5 %, sure, the held-out gap at least halved. */
static void corner_case(const char *want, const rf_model *m, const rf_corner_effect *fx,
                        size_t nf, const double *amps, const int *pats, size_t npat,
                        const char *const *outs, size_t nout, double want_v)
{
    static rf_fp_diagnosis d;
    rf_measured meas;
    if (CHECK(rig_data(m, fx, nf, amps, pats, npat, outs, nout, &meas)) &&
        CHECK(rf_fourposter_diagnose(m, &meas, NULL, 0, NULL, &d) == RF_OK)) {
        int ok = CHECK(strcmp(d.cand[0].effect.name, want) == 0);
        ok &= CHECK_CLOSE(d.cand[0].value, want_v, 0, 0.05);
        ok &= CHECK(!d.unsure && !d.cand[0].at_bound);
        ok &= CHECK(d.final_heldout_gap_after_db < 0.5 * d.heldout_gap_before_db);
        ok &= final_prediction(m, &meas, &d);
        if (!ok || getenv("FP_VERBOSE"))
            fprintf(stderr, "%s: chosen %s = %g (want %g), unsure %d (%s), z %g, gap %g -> %g dB, "
                    "runner-up %s\n", want, d.cand[0].effect.name, d.cand[0].value, want_v,
                    d.unsure, d.why, d.amp_dependence_z, d.heldout_gap_before_db,
                    d.final_heldout_gap_after_db, d.ncand > 1 ? d.cand[1].effect.name : "-");
    }
    rf_measured_free(&meas);
}

/* Nonlinear effects at one corner, from the rig: the right corner and
 * effect, the parameter to 5 %; and a symmetric car seen only through
 * symmetric outputs under heave and pitch cannot tell left from right. */
static void test_corner(void)
{
    static rf_fp_diagnosis d;
    static const int hp[] = {RF_PAD_HEAVE, RF_PAD_PITCH};
    static const double amps_f[2] = {0.003, 0.006}, amps_h[2] = {0.004, 0.009};
    static const char *const sym[] = {"z_acc", "pitch_acc"};
    rf_model m = fourposter_full_car(), h = half_car();
    rf_measured meas;
    rf_corner_effect fr = {RF_CORNER_FRICTION_SUSP, 2, {64, 0}};   /* rl */
    rf_corner_effect st = {RF_CORNER_TIRE_STIFFENING, 1, {1.5e9, 0}};   /* r */
    rf_corner_effect fr2 = {RF_CORNER_FRICTION_SUSP, 2, {140, 0}};
    rf_corner_effect fb = {RF_CORNER_FRICTION_BODY, 1, {90, 0}};       /* fr */
    rf_corner_effect tm = {RF_CORNER_DAMPER_TOPMOUNT, 3, {9e4, 0}};    /* rr */
    rf_corner_effect lo = {RF_CORNER_TIRE_LIFTOFF, 0, {NAN, 0}};       /* f, at the static load */
    static const double amps_lo[2] = {0.015, 0.025};
    rf_fp_effect lr[3];
    rf_system hs;
    double load_f;
    rf_system_assemble(&h, &hs);
    load_f = hs.static_load[0];
    /* with the means and harmonics, which damper_asym_C also explains in part */
    if (CHECK(rig_data_h(&m, &fr, 8, amps_f, all4, 4, full_outs, 9, 1, &meas)) &&
        CHECK(rf_fourposter_diagnose(&m, &meas, NULL, 0, NULL, &d) == RF_OK)) {
        CHECK(strcmp(d.cand[0].effect.name, "friction_susp_rl") == 0);
        CHECK_CLOSE(d.cand[0].value, 64, 0, 0.05);
        CHECK(!d.unsure && d.amp_dependence_z > 3 && d.nscreened > 0);
        CHECK(d.final_heldout_gap_after_db < 0.3 * d.heldout_gap_before_db);
        if (getenv("FP_VERBOSE"))
            fprintf(stderr, "friction_susp_rl: %s = %g, harmonic z %g, floor %g, runner-up %s\n",
                    d.cand[0].effect.name, d.cand[0].value, d.harmonic_z, d.noise_floor_rel,
                    d.cand[1].effect.name);
    }
    rf_measured_free(&meas);
    if (CHECK(rig_data(&h, &st, 8, amps_h, hp, 2, half_outs, 6, &meas)) &&
        CHECK(rf_fourposter_diagnose(&h, &meas, NULL, 0, NULL, &d) == RF_OK)) {
        CHECK(strcmp(d.cand[0].effect.name, "tire_stiffening_r") == 0);
        CHECK_CLOSE(d.cand[0].value, 1.5e9, 0, 0.05);
        if (getenv("FP_VERBOSE"))
            fprintf(stderr, "tire_stiffening_r: %s = %g, z %g, runner-up %s\n",
                    d.cand[0].effect.name, d.cand[0].value, d.amp_dependence_z, d.cand[1].effect.name);
    }
    rf_measured_free(&meas);
    corner_case("friction_body_fr", &m, &fb, 8, amps_f, all4, 4, full_outs, 9, 90);
    corner_case("damper_topmount_rr", &m, &tm, 8, amps_f, all4, 4, full_outs, 9, 9e4);
    /* the tire leaves the pad near wheel hop at both amplitudes */
    corner_case("tire_liftoff_f", &h, &lo, 10, amps_lo, hp, 2, half_outs, 6, load_f);
    /* rl or rr: heave and pitch, body accelerations only (asked for by
     * name: the body accelerations hardly depend on the pad amplitude, so the
     * automatic search would not try nonlinear effects) */
    if (CHECK(rig_data(&m, &fr2, 8, amps_f, hp, 2, sym, 2, &meas)) &&
        CHECK(rf_fourposter_effect_find(&m, "none", &lr[0]) == RF_OK &&
              rf_fourposter_effect_find(&m, "friction_susp_rl", &lr[1]) == RF_OK &&
              rf_fourposter_effect_find(&m, "friction_susp_rr", &lr[2]) == RF_OK) &&
        CHECK(rf_fourposter_diagnose(&m, &meas, lr, 3, NULL, &d) == RF_OK)) {
        CHECK(strcmp(d.cand[0].effect.name, "friction_susp_rl") == 0 ||
              strcmp(d.cand[0].effect.name, "friction_susp_rr") == 0);
        CHECK(d.unsure && strstr(d.why, "other side of the axle") != NULL);
        /* ... because the fits tie: the other corner next, within the scatter */
        CHECK(d.ncand == 3 && strncmp(d.cand[1].effect.name, "friction_susp_r", 15) == 0 &&
              strcmp(d.cand[1].effect.name, d.cand[0].effect.name) != 0 &&
              d.cand[1].score <= d.cand[0].score + RF_DIAG_PARSIMONY);
        if (getenv("FP_VERBOSE"))
            fprintf(stderr, "symmetric: %s, unsure: %s\n", d.cand[0].effect.name, d.why);
    }
    rf_measured_free(&meas);
}

/* An asymmetric damper at one corner: its fundamental sees only the mean
 * of c_comp and c_reb, its mean and second harmonic tell them apart; data
 * from the rig with noise on all of them. The right corner, both
 * coefficients to 5 %. */
static void test_damper_asym(void)
{
    static rf_fp_diagnosis d;
    static const double amps[2] = {0.003, 0.006};
    rf_model m = fourposter_full_car();
    rf_corner_effect da = {RF_CORNER_DAMPER_ASYM, 2, {1210, 3170}};   /* rl */
    rf_measured meas;
    if (CHECK(rig_data_h(&m, &da, 8, amps, all4, 4, full_outs, 9, 1, &meas)) &&
        CHECK(rf_fourposter_diagnose(&m, &meas, NULL, 0, NULL, &d) == RF_OK)) {
        int ok = CHECK(strcmp(d.cand[0].effect.name, "damper_asym_rl") == 0);
        ok &= CHECK_CLOSE(d.cand[0].value, 1210, 0, 0.05);
        ok &= CHECK_CLOSE(d.cand[0].value2, 3170, 0, 0.05);
        ok &= CHECK(!d.unsure && !d.cand[0].at_bound && d.harmonic_z > 3);
        ok &= CHECK(d.final_heldout_gap_after_db < 0.5 * d.heldout_gap_before_db);
        for (size_t k = 1; k < d.ncand; k++)   /* the other corners fit worse */
            if (strncmp(d.cand[k].effect.name, "damper_asym_", 12) == 0)
                ok &= CHECK(d.cand[k].score > d.cand[0].score + 10);
        if (!ok || getenv("FP_VERBOSE"))
            fprintf(stderr, "damper_asym_rl: %s = %g, %g (+/- %g, %g), z %g, hz %g, gap %g -> %g dB, "
                    "runner-up %s\n", d.cand[0].effect.name, d.cand[0].value, d.cand[0].value2,
                    d.cand[0].sigma, d.cand[0].sigma2, d.amp_dependence_z, d.harmonic_z,
                    d.heldout_gap_before_db, d.final_heldout_gap_after_db,
                    d.ncand > 1 ? d.cand[1].effect.name : "-");
    }
    rf_measured_free(&meas);
    /* no effect: the harmonics at the noise floor do not call for the
     * nonlinear search, and asked for by name, equal coefficients fit no
     * better than none */
    {
        rf_model h = half_car();
        static const int hp[] = {RF_PAD_HEAVE, RF_PAD_PITCH};
        rf_fp_effect c[3];
        if (CHECK(rig_data_h(&h, NULL, 8, amps, hp, 2, half_outs, 6, 1, &meas)) &&
            CHECK(rf_fourposter_diagnose(&h, &meas, NULL, 0, NULL, &d) == RF_OK)) {
            CHECK(strcmp(d.cand[0].effect.name, "none") == 0 && d.harmonic_z < 3 && !d.unsure);
            CHECK(rf_fourposter_effect_find(&h, "none", &c[0]) == RF_OK &&
                  rf_fourposter_effect_find(&h, "damper_asym_f", &c[1]) == RF_OK &&
                  rf_fourposter_effect_find(&h, "damper_asym_r", &c[2]) == RF_OK);
            if (CHECK(rf_fourposter_diagnose(&h, &meas, c, 3, NULL, &d) == RF_OK) &&
                (!CHECK(strcmp(d.cand[0].effect.name, "none") == 0) || getenv("FP_VERBOSE")))
                fprintf(stderr, "asym none: %s = %g, %g; runner-up %s = %g, %g, score +%g\n",
                        d.cand[0].effect.name, d.cand[0].value, d.cand[0].value2,
                        d.cand[1].effect.name, d.cand[1].value, d.cand[1].value2,
                        d.cand[1].score - d.cand[0].score);
        }
        rf_measured_free(&meas);
    }
}

int main(void)
{
    test_signs();
    test_parse();
    test_predict();
    test_blind();
    test_corner();
    test_damper_asym();
    return check_summary();
}
