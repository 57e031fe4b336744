/* ridefrf rig — the virtual quarter-car rig: stepped-sine measurements in
 * the MEASURED format of doc/interface.md §11, with known effects and noise. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "rig_cli.h"
#include "ridefrf/effects.h"
#include "ridefrf/grid.h"
#include "ridefrf/rig.h"
#include "ridefrf/rig_signal.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"

static const char *const rig_opts[] = {"--effect", "--amps", "--grid", "--freqs", "--outputs",
                                       "--noise", "--seed", "--damper-table", "--timeseries",
                                       "--ts-cycles", "--ts-rate", "--ts-noise", "--format",
                                       "--series", "--release", "--inputs", "--help", NULL};

#define RIG_MAX_LIST CLI_RIG_MAX_LIST
#define RIG_MAX_EFFECTS 16
/* --timeseries: settled cycles written per (f, A) point (the rig's measured
 * block, so the MEASURED rows come from the same cycles) — enough for
 * `ridefrf extract` to drop half as settling and keep 5 — the default
 * sample rate of a multi-point record in samples per cycle of its highest
 * frequency, and the largest record written (a stated limit). */
#define RIG_TS_CYCLES 10
#define RIG_TS_SAMPLES_PER_CYCLE 100
#define RIG_TS_MAX_SAMPLES 10000000.0
/* Offset of the time-series noise stream from the MEASURED one, so that
 * --ts-noise leaves the table's noise unchanged. */
#define RIG_TS_SEED_OFFSET 0x7453ull

static const char *const out_names[RF_RIG_NOUT] = {"zs", "zu", "zs_acc", "zu_acc", "travel",
                                                   "tire_force"};

static void rig_help(void)
{
    printf("usage: ridefrf rig MODEL [options]\n"
           "       ridefrf rig MODEL --series FILE [--release ZS[,ZU]] [--effect ...]\n"
           "           [--outputs ...] [--noise REL[,IN_REL]] [--seed N]   (quarter car)\n\n"
           "Half and full cars: a four-poster rig, pads zr_w = sign_w A sin(2 pi f t)\n"
           "in the patterns of --inputs (default heave,pitch,roll,warp; half car\n"
           "heave,pitch; or wheels alone), effects at one corner C (fl fr rl rr; f r):\n"
           "friction_susp_C:F=, friction_body_C:F=, damper_asym_C:c_comp=,c_reb=,\n"
           "damper_topmount_C:kb=, tire_liftoff_C[:static_load=], tire_stiffening_C:k3=,\n"
           "per axle tire_damping_f|r:ct=, param_KEY:KEY=; a four-poster MEASURED table\n"
           "(# f_hz input road_amp_m output amp phase_deg mean h2_amp h3_amp); default\n"
           "amplitudes 0.003,0.006, outputs the body accelerations, two wheels' and every\n"
           "corner's travel. --damper-table, --timeseries, --series: quarter car only.\n\n");
    printf("Quarter car:\n"
           "Virtual test rig: time-domain simulation of the quarter car on a road\n"
           "actuator zr = A sin(2 pi f t), run to steady state at each (f, A); prints\n"
           "the fundamental (amp, phase_deg), the mean drift and the 2nd/3rd harmonic\n"
           "amplitudes of each output as a MEASURED table (doc/interface.md), rows ordered\n"
           "by amplitude, then output, then frequency.\n\n"
           "  --effect NAME:P=V[,P=V]  add an effect (repeatable; they combine):\n"
           "      friction_body:F=N        Coulomb friction body-rig frame (stick-slip)\n"
           "      friction_susp:F=N        Coulomb friction across the suspension\n"
           "      damper_asym:c_comp=C,c_reb=C   compression/rebound coefficients\n"
           "                               (one may be omitted: it keeps the model cs)\n"
           "      damper_topmount:kb=K     damper in series with a mount of stiffness K\n"
           "      tire_liftoff[:static_load=N]   tire cannot pull; without a value the\n"
           "                               static load is (ms+mu)*9.80665\n"
           "      tire_stiffening:k3=K3    tire force kt x + k3 x^3 (N/m^3)\n"
           "      tire_damping:ct=C        sets the model's ct\n"
           "      param_ms:ms=V (param_mu, param_ks, param_cs, param_kt)  sets that key\n"
           "      none                     nothing\n"
           "  --amps A1,A2,...        road amplitudes, m (default 0.002,0.004,0.007)\n"
           "  --grid log|lin:FMIN:FMAX:N   frequencies (default log:0.5:20:30)\n"
           "  --freqs F1,F2,...       explicit frequencies, Hz (instead of --grid)\n"
           "  --outputs a,b,...       zs zu zs_acc zu_acc travel tire_force\n"
           "                          (default zs_acc,zu_acc,travel,tire_force)\n"
           "  --noise REL[,PHASE_DEG] amp*(1 + REL N(0,1)), phase + PHASE_DEG N(0,1),\n"
           "                          mean and h2/h3 with a 0.1%%-of-amp noise floor\n"
           "                          (default: no noise; PHASE_DEG default 0)\n"
           "  --seed N                seed of the noise generator (default 1)\n"
           "  --damper-table FILE     damper force table: lines 'v_mps F_n', '#'\n"
           "                          comments, v ascending, compression negative;\n"
           "                          replaces cs (and damper_asym)\n"
           "  --timeseries FILE       also write the raw signals of the measured cycles\n"
           "                          (t zr zs zu zs_acc zu_acc travel tire_force), the\n"
           "                          input of `ridefrf extract`. One point: the rig's own\n"
           "                          sample grid, t from the block start. Several points:\n"
           "                          one settled segment per point in table order, t\n"
           "                          continuous, road phase 0 at each segment start,\n"
           "                          resampled to one rate (4-point Lagrange, periodic)\n"
           "  --ts-cycles N           cycles per point in the time series and in the\n"
           "                          measured block (default %d)\n"
           "  --ts-rate HZ            sample rate of the time series (default: the rig's\n"
           "                          grid for one point, else %d samples per cycle of\n"
           "                          the highest frequency)\n"
           "  --ts-noise REL          Gaussian noise on each sample of the time series,\n"
           "                          RMS REL times that signal's fundamental amplitude\n"
           "                          at that point (zr: REL times A); seeded by --seed\n"
           "  --format table|csv      gnuplot table (default) or CSV\n"
           "  -s key=value            override a model key (repeatable)\n\n"
           "Integrator: RK4, h = min(T/100, 1/(60 f_max)), stick-slip, lift-off and\n"
           "damper kinks located inside the step; steady state when two blocks of 3\n"
           "cycles agree to 1e-5 (see src/rig/rig.c). Tire force is the dynamic force.\n"
           "Limits: frequencies from %g to %g Hz, at most %d frequencies and amplitudes;\n"
           "a point that does not settle in 120 s of simulated time (sustained stick-slip,\n"
           "bouncing) is reported from its last cycles with a warning on stderr; a row\n"
           "whose fundamental is exactly zero (an element locked all cycle) is dropped.\n",
           RIG_TS_CYCLES, RIG_TS_SAMPLES_PER_CYCLE, RF_RIG_F_MIN_HZ, RF_RIG_F_MAX_HZ, RIG_MAX_LIST);
    printf("\nDriven by a record:\n"
           "  --series FILE           drive the rig by a recorded road instead: FILE is a\n"
           "                          time series '# t zr [actuator] [outputs...]' (outputs\n"
           "                          in it are ignored); zr and the actuator force (N,\n"
           "                          pushing body and wheel apart) are taken as linear\n"
           "                          between samples. Prints the time series\n"
           "                          't zr [actuator] OUTPUTS' on the record's samples,\n"
           "                          the input of `ridefrf diagnose` (default outputs:\n"
           "                          all six). --amps, --grid, --freqs, --timeseries\n"
           "                          and --ts-* do not apply\n"
           "  --release ZS[,ZU]       with --series: start released from rest at body ZS\n"
           "                          and wheel ZU (m from static equilibrium; ZU default\n"
           "                          ks ZS/(ks+kt), the wheel hanging at rest) - a drop\n"
           "                          or free-decay test (default: from rest at 0)\n"
           "  --noise REL[,IN_REL]    with --series: Gaussian noise on each output sample\n"
           "                          of RMS REL times that output's RMS over the record,\n"
           "                          and IN_REL times the RMS of zr and actuator on those\n"
           "                          columns as printed (the simulation uses the clean ones)\n");
}

/* ---- parsing ------------------------------------------------------------ */

int cli_rig_list(const char *verb, const char *opt, const char *text, double *v,
                 size_t *n, size_t max, int positive)
{
    const char *p = text;
    *n = 0;
    while (1) {
        size_t len = strcspn(p, ",");
        char buf[64];
        if (len == 0 || len >= sizeof buf)
            return cli_fail(verb, "%s '%s': empty or overlong entry", opt, text);
        memcpy(buf, p, len);
        buf[len] = '\0';
        if (*n >= max) return cli_fail(verb, "%s: at most %zu values", opt, max);
        if (!cli_number(buf, &v[*n]) || (positive && !(v[*n] > 0)))
            return cli_fail(verb, "%s: '%s' is not a number%s", opt, buf,
                            positive ? " > 0" : "");
        (*n)++;
        p += len;
        if (!*p) return 0;
        p++;
    }
}

/* Parse NAME[:P=V[,P=V]] into a term; a parameter not given is NaN. */
static int parse_effect(const char *text, rf_effect_term *t)
{
    const char *colon = strchr(text, ':'), *p;
    size_t len = colon ? (size_t)(colon - text) : strlen(text), i, np;
    char name[64];
    int e, given[RF_EFFECT_MAX_PARAMS] = {0};
    if (len == 0 || len >= sizeof name) return cli_fail("rig", "--effect '%s': no effect name", text);
    memcpy(name, text, len);
    name[len] = '\0';
    e = rf_effect_find(name);
    if (e < 0) {
        const char *names[RF_EFFECT_COUNT], *near;
        for (i = 0; i < RF_EFFECT_COUNT; i++) names[i] = rf_effect_name((rf_effect)i);
        near = rf_text_nearest(name, len, names, RF_EFFECT_COUNT);
        return cli_fail("rig", "--effect: unknown effect '%s'%s%s%s", name,
                        near ? " (did you mean '" : " (see ridefrf rig --help)",
                        near ? near : "", near ? "'?)" : "");
    }
    t->effect = (rf_effect)e;
    for (i = 0; i < RF_EFFECT_MAX_PARAMS; i++) t->p[i] = NAN;
    np = rf_effect_nparams(t->effect);
    for (p = colon ? colon + 1 : NULL; p && *p;) {
        size_t plen = strcspn(p, ","), klen = strcspn(p, "=");
        char key[64], val[64];
        size_t k;
        if (klen >= plen || klen == 0 || klen >= sizeof key || plen - klen - 1 >= sizeof val)
            return cli_fail("rig", "--effect '%s': expected P=V, got '%.*s'", text, (int)plen, p);
        memcpy(key, p, klen);
        key[klen] = '\0';
        memcpy(val, p + klen + 1, plen - klen - 1);
        val[plen - klen - 1] = '\0';
        for (k = 0; k < np && strcmp(rf_effect_param_name(t->effect, k), key) != 0; k++) {}
        if (k == np) {
            const char *names[RF_EFFECT_MAX_PARAMS], *near;
            for (i = 0; i < np; i++) names[i] = rf_effect_param_name(t->effect, i);
            near = np ? rf_text_nearest(key, klen, names, np) : NULL;
            if (np == 0)
                return cli_fail("rig", "--effect %s takes no parameters (got '%s')", name, key);
            return cli_fail("rig", "--effect %s: unknown parameter '%s'%s%s%s", name, key,
                            near ? " (did you mean '" : " (it takes ",
                            near ? near : rf_effect_param_name(t->effect, 0), near ? "'?)" : ")");
        }
        if (given[k]) return cli_fail("rig", "--effect %s: %s given twice", name, key);
        if (!cli_number(val, &t->p[k]))   /* finite: NaN stays "not given" */
            return cli_fail("rig", "--effect %s: %s='%s' is not a number", name, key, val);
        given[k] = 1;
        p += plen;
        if (*p == ',') p++;
    }
    /* required parameters */
    if (t->effect == RF_EFFECT_DAMPER_ASYM) {
        if (!given[0] && !given[1])
            return cli_fail("rig", "--effect damper_asym needs c_comp=... and/or c_reb=...");
    } else if (t->effect != RF_EFFECT_TIRE_LIFTOFF) {
        for (i = 0; i < np; i++)
            if (!given[i])
                return cli_fail("rig", "--effect %s needs %s=VALUE", name,
                                rf_effect_param_name(t->effect, i));
    }
    return 0;
}

/* ---- output ------------------------------------------------------------- */

/* The measured block of one point, collected sample by sample. */
typedef struct {
    double *v;          /* per sample: t, zr, then the RF_RIG_NOUT outputs */
    size_t n, cap;
    int oom;
} ts_block;

#define TS_STRIDE (2 + RF_RIG_NOUT)

static void ts_sample(void *ctx, double t, double zr, const double y[RF_RIG_NOUT])
{
    ts_block *b = ctx;
    if (b->oom) return;
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 4096;
        double *nv = nc < SIZE_MAX / (TS_STRIDE * sizeof *nv) ? realloc(b->v, nc * TS_STRIDE * sizeof *nv)
                                                             : NULL;
        if (!nv) { b->oom = 1; return; }
        b->v = nv;
        b->cap = nc;
    }
    b->v[b->n * TS_STRIDE] = t;
    b->v[b->n * TS_STRIDE + 1] = zr;
    memcpy(&b->v[b->n * TS_STRIDE + 2], y, RF_RIG_NOUT * sizeof *y);
    b->n++;
}

/* One row of the time series, with noise of RMS rel times each signal's
 * fundamental amplitude (zr: the road amplitude). */
static void ts_row(FILE *f, int csv, double t, double zr, const double *y,
                   const rf_rig_harmonics *h, double road_amp, double rel, rf_rng *g)
{
    int q;
    cli_put_num(f, t, csv, 1);
    cli_put_num(f, zr + (rel > 0 ? rel * road_amp * rf_rng_normal(g) : 0), csv, 0);
    for (q = 0; q < RF_RIG_NOUT; q++)
        cli_put_num(f, y[q] + (rel > 0 ? rel * h[q].amp * rf_rng_normal(g) : 0), csv, 0);
    fputc('\n', f);
}

/* Write the block of one point: on its own grid (rate <= 0, t from the
 * block start) or resampled at rate over [t_off, t_off + cycles/f), with
 * the block taken as periodic (it is a steady state over whole cycles). */
static void ts_write_point(FILE *f, int csv, const ts_block *b, double f_hz, double amp,
                           double cycles, double t_off, double rate,
                           const rf_rig_harmonics *h, double rel, rf_rng *g)
{
    size_t k, M = b->n;
    if (rate <= 0) {
        for (k = 0; k < M; k++)
            ts_row(f, csv, b->v[k * TS_STRIDE], b->v[k * TS_STRIDE + 1], &b->v[k * TS_STRIDE + 2],
                   h, amp, rel, g);
        return;
    }
    {
        double dur = cycles / f_hz, hb = dur / (double)M, y[RF_RIG_NOUT];
        double k0 = ceil(t_off * rate), tk;
        for (k = (size_t)k0; (tk = (double)k / rate) < t_off + dur; k++) {
            double tau = fmax(tk - t_off, 0);
            rf_resample_periodic(&b->v[2], M, TS_STRIDE, RF_RIG_NOUT, hb, tau, y);
            ts_row(f, csv, tk, amp * sin(6.28318530717958647692 * f_hz * tau), y, h, amp, rel, g);
        }
    }
}

static void describe_truth(FILE *out, const rf_effect_term *t, size_t ne,
                           const rf_rig_effects *fx, const char *table)
{
    size_t i, k;
    fprintf(out, "# truth:");
    if (ne == 0 && !table) fprintf(out, " none (the linear model)");
    for (i = 0; i < ne; i++) {
        size_t np = rf_effect_nparams(t[i].effect);
        fprintf(out, " %s", rf_effect_name(t[i].effect));
        for (k = 0; k < np; k++) {
            int given = !isnan(t[i].p[k]);
            if (!given && t[i].effect != RF_EFFECT_TIRE_LIFTOFF) continue;
            fprintf(out, "%s%s=%.12g%s", k ? "," : ":", rf_effect_param_name(t[i].effect, k),
                    given ? t[i].p[k] : fx->static_load_n,
                    given ? "" : " (the model's static load)");
        }
        if (i + 1 < ne) fputc(';', out);
    }
    if (table) fprintf(out, "%s damper table %s", ne ? ";" : "", table);
    fputc('\n', out);
}

/* rig --series: the model m with effects fx driven by the record in path. */
static int rig_series(const cli_common *c, const rf_model *m, const rf_system *s,
                      const rf_rig_effects *fx, const rf_effect_term *terms, size_t ne,
                      const char *table_path, const char *path, const char *release,
                      const int *outsel, size_t nout, const char *noise_text,
                      unsigned long long seed)
{
    rf_timeseries ts;
    rf_rig_record rec;
    rf_rig_info info;
    double rel[2] = {0, 0}, dt, *y, sc[RF_RIG_NOUT], sz, sa;
    char err[512];
    size_t k, q, nn = 0;
    int r;
    rf_rng gen;
    rf_status st;
    memset(&rec, 0, sizeof rec);
    if (noise_text) {
        if ((r = cli_rig_list("rig", "--noise", noise_text, rel, &nn, 2, 0)) != 0) return r;
        if (!(rel[0] >= 0 && rel[1] >= 0 && rel[0] <= 10 && rel[1] <= 10))
            return cli_fail("rig", "--noise '%s': REL and IN_REL must be from 0 to 10", noise_text);
    }
    if (release) {
        double v[2];
        size_t nv;
        if ((r = cli_rig_list("rig", "--release", release, v, &nv, 2, 0)) != 0) return r;
        rec.zs0 = v[0];
        rec.zu0 = nv > 1 ? v[1] : m->v[RF_K_KS] * v[0] / (m->v[RF_K_KS] + m->v[RF_K_KT]);
        if (!(fabs(rec.zs0) <= 10 && fabs(rec.zu0) <= 10))
            return cli_fail("rig", "--release '%s': offsets must be within 10 m", release);
    }
    if (rf_timeseries_load_inputs(path, s, &ts, err, sizeof err) != RF_OK)
        return cli_fail("rig", "--series %s", err);
    dt = (ts.t[ts.n - 1] - ts.t[0]) / (double)(ts.n - 1);
    rec.ns = ts.n;
    rec.dt_s = dt;
    rec.zr = ts.zr;
    rec.act = ts.act;
    y = malloc(RF_RIG_NOUT * ts.n * sizeof *y);
    if (!y) {
        rf_timeseries_free(&ts);
        return cli_fail("rig", "--series %s: out of memory", path);
    }
    st = rf_rig_drive(m, fx, NULL, &rec, y, &info);
    if (st != RF_OK) {
        free(y);
        rf_timeseries_free(&ts);
        return cli_fail("rig", "--series %s: cannot simulate %zu samples at %.6g Hz (%s; at "
                        "most %.0f integration steps)", path, rec.ns, 1.0 / dt, rf_strerror(st),
                        RF_RIG_DRIVE_MAX_STEPS);
    }
    for (q = 0; q < RF_RIG_NOUT; q++) sc[q] = rf_rms(&y[q * ts.n], ts.n);
    sz = rf_rms(ts.zr, ts.n);
    sa = ts.act ? rf_rms(ts.act, ts.n) : 0;
    gen = rf_rng_init(seed);
    if (!c->csv) {
        printf("# ridefrf %s rig driven by the record %s: %zu samples at %.12g Hz, road and "
               "actuator force linear between samples\n", RIDEFRF_VERSION_STRING, path, ts.n, 1.0 / dt);
        printf("# model: %s (quarter car)\n", c->model_path);
        for (k = 0; k < (size_t)c->nsets; k++) printf("# override: %s\n", c->sets[k]);
        describe_truth(stdout, terms, ne, fx, table_path);
        printf("# simulated vehicle: ms=%.12g mu=%.12g ks=%.12g cs=%.12g kt=%.12g ct=%.12g; static "
               "tire load %.12g N\n", m->v[RF_K_MS], m->v[RF_K_MU], m->v[RF_K_KS], m->v[RF_K_CS],
               m->v[RF_K_KT], m->v[RF_K_CT], (m->v[RF_K_MS] + m->v[RF_K_MU]) * RF_G);
        if (release)
            printf("# start: released from rest at zs = %.12g m, zu = %.12g m (free decay)\n",
                   rec.zs0, rec.zu0);
        else
            printf("# start: at rest in static equilibrium\n");
        if (noise_text)
            printf("# noise: outputs + %.12g x their RMS N(0,1), zr and actuator + %.12g x their "
                   "RMS N(0,1); seed %llu\n", rel[0], rel[1], seed);
        else
            printf("# noise: none\n");
        printf("# integrator: RK4, %zu steps per sample (h = %.6g s, fastest linearised mode "
               "%.6g Hz), %zu located stick-slip and kink events (src/rig/rig.c)\n",
               info.steps_per_cycle, info.h_s, info.f_max_hz, info.events);
        printf("# units: t s; zr zs zu travel m; zs_acc zu_acc m/s^2; tire_force N (dynamic); "
               "actuator N; all from static equilibrium\n");
        printf("# t zr%s", ts.act ? " actuator" : "");
        for (q = 0; q < nout; q++) printf(" %s", out_names[outsel[q]]);
        putchar('\n');
    } else {
        printf("t,zr%s", ts.act ? ",actuator" : "");
        for (q = 0; q < nout; q++) printf(",%s", out_names[outsel[q]]);
        putchar('\n');
    }
    for (k = 0; k < ts.n; k++) {
        cli_put_num(stdout, ts.t[k], c->csv, 1);
        cli_put_num(stdout, ts.zr[k] + (rel[1] > 0 ? rel[1] * sz * rf_rng_normal(&gen) : 0), c->csv, 0);
        if (ts.act)
            cli_put_num(stdout, ts.act[k] + (rel[1] > 0 ? rel[1] * sa * rf_rng_normal(&gen) : 0),
                        c->csv, 0);
        for (q = 0; q < nout; q++) {
            size_t o = (size_t)outsel[q];
            cli_put_num(stdout, y[o * ts.n + k] + (rel[0] > 0 ? rel[0] * sc[o] * rf_rng_normal(&gen) : 0),
                        c->csv, 0);
        }
        putchar('\n');
    }
    free(y);
    rf_timeseries_free(&ts);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}

int cli_rig(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "rig"};
    cli_common c = {0};
    const char *grid_spec = NULL, *freqs_text = NULL, *amps_text = NULL, *outputs = NULL,
               *inputs = NULL, *noise_text = NULL,
               *seed_text = NULL, *table_path = NULL, *ts_path = NULL, *ts_cycles_text = NULL,
               *ts_rate_text = NULL, *ts_noise_text = NULL, *series = NULL, *release = NULL, *v;
    const char *effects_text[RIG_MAX_EFFECTS];
    rf_effect_term terms[RIG_MAX_EFFECTS];
    size_t ne = 0, namps = 0, nf = 0, nout = 0, i, j, q;
    static double amps[RIG_MAX_LIST], flist[RIG_MAX_LIST];
    double noise_rel = 0, noise_ph = 0, noise[2];
    unsigned long long seed = 1;
    double ts_cycles = RIG_TS_CYCLES, ts_rate = 0, ts_noise = 0, t_off = 0;
    size_t ndropped = 0, nunsettled = 0;
    FILE *tsf = NULL;
    ts_block blk = {NULL, 0, 0, 0};
    rf_rig_options ropt = rf_rig_options_default();
    rf_rng tsgen;
    int outsel[RF_RIG_NOUT], r;
    rf_model m, base;
    rf_system s;
    rf_grid g;
    rf_rig_effects fx = rf_rig_effects_none();
    static rf_damper_table table;
    rf_rig_harmonics *res;
    char err[512];
    rf_rng gen;

    while (a.i < argc) {
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { rig_help(); return 0; }
        if ((r = cli_opt(&a, "--effect", 1, &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if (ne >= RIG_MAX_EFFECTS) return cli_fail("rig", "at most %d --effect options", RIG_MAX_EFFECTS);
            effects_text[ne++] = v;
            continue;
        }
        if ((r = cli_opt(&a, "--grid", 1, &grid_spec)) ||
            (r = cli_opt(&a, "--freqs", 1, &freqs_text)) ||
            (r = cli_opt(&a, "--amps", 1, &amps_text)) ||
            (r = cli_opt(&a, "--outputs", 1, &outputs)) ||
            (r = cli_opt(&a, "--noise", 1, &noise_text)) ||
            (r = cli_opt(&a, "--seed", 1, &seed_text)) ||
            (r = cli_opt(&a, "--damper-table", 1, &table_path)) ||
            (r = cli_opt(&a, "--timeseries", 1, &ts_path)) ||
            (r = cli_opt(&a, "--ts-cycles", 1, &ts_cycles_text)) ||
            (r = cli_opt(&a, "--ts-rate", 1, &ts_rate_text)) ||
            (r = cli_opt(&a, "--ts-noise", 1, &ts_noise_text)) ||
            (r = cli_opt(&a, "--series", 1, &series)) ||
            (r = cli_opt(&a, "--release", 1, &release)) ||
            (r = cli_opt(&a, "--inputs", 1, &inputs)) ||
            (r = cli_common_arg(&a, &c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, rig_opts);
    }
    if ((r = cli_load("rig", &c, &m, &s)) != 0) return r;
    if (m.kind != RF_QUARTER) {   /* the four-poster rig */
        cli_rig_args ra = {effects_text, ne, grid_spec, freqs_text, amps_text, outputs, inputs,
                           noise_text, seed_text};
        const char *qonly = table_path ? "--damper-table" : ts_path ? "--timeseries"
                          : ts_cycles_text ? "--ts-cycles" : ts_rate_text ? "--ts-rate"
                          : ts_noise_text ? "--ts-noise" : series ? "--series"
                          : release ? "--release" : NULL;
        if (qonly) return cli_fail("rig", "%s: quarter car only (this is a %s car)", qonly,
                                   rf_model_kind_name(m.kind));
        return cli_rig_car(&c, &m, &ra);
    }
    if (inputs) return cli_fail("rig", "--inputs: pads of half and full cars; a quarter car has one");

    /* everything is checked before the first point is simulated */
    for (i = 0; i < ne; i++)
        if ((r = parse_effect(effects_text[i], &terms[i])) != 0) return r;
    if (series && (grid_spec || freqs_text || amps_text || ts_path))
        return cli_fail("rig", "--series drives the rig by a record: --amps, --grid, --freqs "
                        "and --timeseries do not apply");
    if (release && !series) return cli_fail("rig", "--release needs --series FILE");
    if (!outputs) outputs = series ? "zs,zu,zs_acc,zu_acc,travel,tire_force"
                                   : "zs_acc,zu_acc,travel,tire_force";
    if (!amps_text) amps_text = "0.002,0.004,0.007";
    if (grid_spec && freqs_text) return cli_fail("rig", "give --grid or --freqs, not both");
    if (freqs_text) {
        if ((r = cli_rig_list("rig", "--freqs", freqs_text, flist, &nf, RIG_MAX_LIST, 1)) != 0) return r;
    } else {
        if (!grid_spec) grid_spec = "log:0.5:20:30";
        if (rf_grid_parse(grid_spec, &g, err, sizeof err) != RF_OK) return cli_fail("rig", "%s", err);
        if (g.n > RIG_MAX_LIST) return cli_fail("rig", "--grid: at most %d frequencies", RIG_MAX_LIST);
        if (!(g.fmin_hz > 0)) return cli_fail("rig", "--grid: frequencies must be > 0");
        nf = g.n;
        for (i = 0; i < nf; i++) flist[i] = rf_grid_at(&g, i);
    }
    for (i = 0; i < nf; i++)   /* checked before any output: nothing partial on stdout */
        if (!(flist[i] >= RF_RIG_F_MIN_HZ && flist[i] <= RF_RIG_F_MAX_HZ))
            return cli_fail("rig", "frequency %.12g Hz outside the rig's range %g to %g Hz",
                            flist[i], RF_RIG_F_MIN_HZ, RF_RIG_F_MAX_HZ);
    if ((r = cli_rig_list("rig", "--amps", amps_text, amps, &namps, RIG_MAX_LIST, 1)) != 0) return r;
    {
        const char *p = outputs;
        while (*p) {
            size_t len = strcspn(p, ",");
            for (q = 0; q < RF_RIG_NOUT && !(strlen(out_names[q]) == len &&
                                            strncmp(out_names[q], p, len) == 0); q++) {}
            if (q == RF_RIG_NOUT) {
                const char *near = rf_text_nearest(p, len, out_names, RF_RIG_NOUT);
                return cli_fail("rig", "--outputs: unknown output '%.*s'%s%s%s", (int)len, p,
                                near ? " (did you mean '" : " (see ridefrf rig --help)",
                                near ? near : "", near ? "'?)" : "");
            }
            if (nout >= RF_RIG_NOUT) return cli_fail("rig", "--outputs: at most %d outputs", RF_RIG_NOUT);
            outsel[nout++] = (int)q;
            p += len;
            if (*p == ',' && !*++p) return cli_fail("rig", "--outputs '%s': trailing comma", outputs);
        }
        if (nout == 0) return cli_fail("rig", "--outputs: empty list");
    }
    if (noise_text && !series) {
        size_t nn;
        if ((r = cli_rig_list("rig", "--noise", noise_text, noise, &nn, 2, 0)) != 0) return r;
        noise_rel = noise[0];
        noise_ph = nn > 1 ? noise[1] : 0;
        if (!(noise_rel >= 0 && noise_ph >= 0))
            return cli_fail("rig", "--noise '%s': REL and PHASE_DEG must be >= 0", noise_text);
    }
    if (seed_text) {
        char *end;
        if (seed_text[0] == '-' || !(seed = strtoull(seed_text, &end, 10), *end == '\0' && end != seed_text))
            return cli_fail("rig", "--seed '%s': must be a non-negative integer", seed_text);
    }
    if (!ts_path && (ts_cycles_text || ts_rate_text || ts_noise_text))
        return cli_fail("rig", "--ts-cycles, --ts-rate and --ts-noise need --timeseries FILE");
    if (ts_cycles_text && !(cli_number(ts_cycles_text, &ts_cycles) && ts_cycles >= 1 &&
                            ts_cycles <= 1000 && ts_cycles == floor(ts_cycles)))
        return cli_fail("rig", "--ts-cycles '%s': must be a whole number from 1 to 1000", ts_cycles_text);
    if (ts_rate_text && !(cli_number(ts_rate_text, &ts_rate) && ts_rate > 0 && ts_rate <= 1e7))
        return cli_fail("rig", "--ts-rate '%s': must be a number > 0 (Hz, at most 1e7)", ts_rate_text);
    if (ts_noise_text && !(cli_number(ts_noise_text, &ts_noise) && ts_noise >= 0 && ts_noise <= 10))
        return cli_fail("rig", "--ts-noise '%s': must be a number from 0 to 10", ts_noise_text);
    if (ts_path) {
        double fhi = 0, dur = 0;
        for (i = 0; i < nf; i++) {
            fhi = fmax(fhi, flist[i]);
            dur += ts_cycles / flist[i];
        }
        dur *= (double)namps;
        if (!ts_rate_text && (nf > 1 || namps > 1)) ts_rate = RIG_TS_SAMPLES_PER_CYCLE * fhi;
        if (ts_rate > 0 && ts_rate < 4 * fhi)
            return cli_fail("rig", "--ts-rate %g Hz: fewer than 4 samples per cycle at %g Hz",
                            ts_rate, fhi);
        if (ts_rate > 0 && dur * ts_rate > RIG_TS_MAX_SAMPLES)
            return cli_fail("rig", "--timeseries: %.3g samples (%.6g s at %g Hz); at most %.0f "
                            "(fewer points, --ts-cycles or --ts-rate)", dur * ts_rate, dur,
                            ts_rate, RIG_TS_MAX_SAMPLES);
    }
    if (rf_model_has_seat(&m))
        return cli_fail("rig", "%s: the rig simulates the quarter car without a seat "
                        "(remove seat_m, seat_k, seat_c)", c.model_path);
    if (rf_effect_terms_check(terms, ne, &m, err, sizeof err) != RF_OK)
        return cli_fail("rig", "--effect %s", err);
    base = m;
    if (rf_effect_apply_terms(terms, ne, &base, &m, &fx) != RF_OK)
        return cli_fail("rig", "--effect: cannot be combined");
    if (rf_model_validate(&m, c.model_path, err, sizeof err) != RF_OK)
        return cli_fail("rig", "%s (after --effect)", err);
    if (table_path) {
        if (rf_rig_table_load(table_path, &table, err, sizeof err) != RF_OK)
            return cli_fail("rig", "--damper-table: %s", err);
        fx.damper = &table;
        if (isfinite(fx.kb)) {
            for (i = 0; i + 1 < table.n; i++)
                if (!(table.f[i + 1] > table.f[i]))
                    return cli_fail("rig", "--damper-table %s: with damper_topmount the force "
                                    "must rise strictly with v (rows %zu-%zu are flat)",
                                    table_path, i + 1, i + 2);
        }
    }
    if (isfinite(fx.kb) && !fx.damper) {
        double cc = isnan(fx.c_comp) ? m.v[RF_K_CS] : fx.c_comp, cr = isnan(fx.c_reb) ? m.v[RF_K_CS] : fx.c_reb;
        if (!(cc > 0 && cr > 0))
            return cli_fail("rig", "--effect damper_topmount needs a damper coefficient > 0");
    }

    if (series)
        return rig_series(&c, &m, &s, &fx, terms, ne, table_path, series, release, outsel, nout,
                          noise_text, seed);
    res = malloc(nf * RF_RIG_NOUT * sizeof *res);
    if (!res) return cli_fail("rig", "out of memory");
    gen = rf_rng_init(seed);
    static char buf[1 << 16];
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    if (!c.csv) {
        printf("# ridefrf %s rig\n", RIDEFRF_VERSION_STRING);
        printf("# virtual quarter-car rig, stepped-sine road input zr = road_amp_m * sin(2 pi f t)\n");
        printf("# model: %s (quarter car)\n", c.model_path);
        for (i = 0; i < (size_t)c.nsets; i++) printf("# override: %s\n", c.sets[i]);
        describe_truth(stdout, terms, ne, &fx, table_path);
        printf("# simulated vehicle: ms=%.12g mu=%.12g ks=%.12g cs=%.12g kt=%.12g ct=%.12g; static "
               "tire load %.12g N\n", m.v[RF_K_MS], m.v[RF_K_MU], m.v[RF_K_KS], m.v[RF_K_CS],
               m.v[RF_K_KT], m.v[RF_K_CT], (m.v[RF_K_MS] + m.v[RF_K_MU]) * RF_G);
        printf("# amps:");
        for (i = 0; i < namps; i++) printf("%s%.12g", i ? "," : " ", amps[i]);
        printf(" m; frequencies: ");
        if (freqs_text) printf("%s Hz\n", freqs_text);
        else printf("%s\n", grid_spec);
        if (noise_text)
            printf("# noise: amp*(1 + %.12g N(0,1)), phase + %.12g deg N(0,1); mean + 0.1%% amp N(0,1), "
                   "h2/h3 with a complex noise floor of 0.1%% amp; seed %llu\n", noise_rel,
                   noise_ph, seed);
        else
            printf("# noise: none\n");
        printf("# integrator: RK4 with located stick-slip and kink events; DFT over whole cycles "
               "at steady state (src/rig/rig.c)\n");
        printf("# amp: fundamental amplitude (zs, zu, travel m; *_acc m/s^2; tire_force N, dynamic);"
               " phase_deg: relative to the road displacement, (-180, 180]\n");
        printf("# mean: response mean minus its static value; h2_amp, h3_amp: 2nd/3rd harmonic "
               "amplitudes\n");
        printf("# f_hz road_amp_m output amp phase_deg mean h2_amp h3_amp\n");
    } else {
        printf("f_hz,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp\n");
    }
    tsgen = rf_rng_init(seed + RIG_TS_SEED_OFFSET);
    if (ts_path) {
        ropt.measure_cycles = ts_cycles;
        tsf = fopen(ts_path, "w");
        if (!tsf) {
            free(res);
            return cli_fail("rig", "--timeseries %s: cannot open for writing", ts_path);
        }
        if (!c.csv) {
            if (ts_rate <= 0) {
                fprintf(tsf, "# ridefrf %s rig time series: %.12g settled cycles at f = %.12g Hz, "
                        "road_amp_m = %.12g; t from the block start (s), on the rig's grid\n",
                        RIDEFRF_VERSION_STRING, ts_cycles, flist[0], amps[0]);
            } else {
                double t0 = 0;
                fprintf(tsf, "# ridefrf %s rig time series: %zu stepped-sine segments, each %.12g "
                        "settled cycles at steady state, road phase 0 at its start; t continuous;\n"
                        "# resampled at %.12g Hz (4-point Lagrange on the rig's grid)\n",
                        RIDEFRF_VERSION_STRING, nf * namps, ts_cycles, ts_rate);
                for (j = 0; j < namps; j++)
                    for (i = 0; i < nf; i++) {
                        fprintf(tsf, "# segment %zu: t = %.12g s, f = %.12g Hz, road_amp_m = %.12g\n",
                                j * nf + i + 1, t0, flist[i], amps[j]);
                        t0 += ts_cycles / flist[i];
                    }
            }
            describe_truth(tsf, terms, ne, &fx, table_path);
            if (ts_noise > 0)
                fprintf(tsf, "# noise: %.12g times each signal's fundamental amplitude (RMS) on "
                        "each sample; seed %llu\n", ts_noise, seed);
            fprintf(tsf, "# units: t s; zr zs zu travel m; zs_acc zu_acc m/s^2; tire_force N "
                    "(dynamic); all from static equilibrium\n"
                    "# t zr zs zu zs_acc zu_acc travel tire_force\n");
        } else {
            fprintf(tsf, "t,zr,zs,zu,zs_acc,zu_acc,travel,tire_force\n");
        }
    }
    for (j = 0; j < namps; j++) {
        for (i = 0; i < nf; i++) {
            rf_status st;
            if (tsf) {
                blk.n = 0;
                st = rf_rig_point_ex(&m, &fx, &ropt, flist[i], amps[j], &res[i * RF_RIG_NOUT], NULL,
                                     ts_sample, &blk);
                if (blk.oom) {
                    fclose(tsf);
                    free(blk.v);
                    free(res);
                    return cli_fail("rig", "--timeseries: out of memory");
                }
                if (st == RF_OK)
                    ts_write_point(tsf, c.csv, &blk, flist[i], amps[j], ts_cycles, t_off, ts_rate,
                                   &res[i * RF_RIG_NOUT], ts_noise, &tsgen);
                t_off += ts_cycles / flist[i];
            } else {
                st = rf_rig_point(&m, &fx, NULL, flist[i], amps[j], &res[i * RF_RIG_NOUT]);
            }
            if (st == RF_ENOCONV) {   /* not periodic: the last cycles are still data */
                fprintf(stderr, "ridefrf rig: warning: f = %.12g Hz, A = %.12g m did not settle "
                        "to a periodic response; its row reports the last cycles\n", flist[i],
                        amps[j]);
                nunsettled++;
                st = RF_OK;
            }
            if (st != RF_OK) {
                fflush(stdout);
                fprintf(stderr, "ridefrf rig: f = %.12g Hz, A = %.12g m: %s\n", flist[i], amps[j],
                        rf_strerror(st));
                if (tsf) fclose(tsf);
                free(blk.v);
                free(res);
                return CLI_EXIT_USAGE;
            }
        }
        for (q = 0; q < nout; q++)
            for (i = 0; i < nf; i++) {
                rf_rig_harmonics h = res[i * RF_RIG_NOUT + (size_t)outsel[q]];
                if (!(h.amp > 0)) {   /* a locked element: no fundamental to measure */
                    ndropped++;
                    continue;
                }
                if (noise_text) rf_rig_noise_harmonics(&gen, &h, noise_rel, noise_ph);
                cli_put_num(stdout, flist[i], c.csv, 1);
                cli_put_num(stdout, amps[j], c.csv, 0);
                printf(c.csv ? ",%s" : " %s", out_names[outsel[q]]);
                cli_put_num(stdout, h.amp, c.csv, 0);
                cli_put_num(stdout, h.phase_deg, c.csv, 0);
                cli_put_num(stdout, h.mean, c.csv, 0);
                cli_put_num(stdout, h.h2_amp, c.csv, 0);
                cli_put_num(stdout, h.h3_amp, c.csv, 0);
                putchar('\n');
            }
    }
    if (ndropped && !c.csv)
        printf("# dropped %zu rows whose fundamental is exactly zero (an element locked all "
               "cycle), as a channel floor would\n", ndropped);
    if (nunsettled)
        fprintf(stderr, "ridefrf rig: %zu test points did not settle\n", nunsettled);
    free(res);
    free(blk.v);
    if (tsf && fclose(tsf) != 0) return cli_fail("rig", "--timeseries %s: write error", ts_path);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}
