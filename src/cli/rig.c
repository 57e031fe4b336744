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
#include "ridefrf/rig.h"
#include "ridefrf/rig_signal.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"

static const char *const rig_opts[] = {"--effect", "--amps", "--grid", "--freqs", "--outputs",
                                       "--noise", "--seed", "--damper-table", "--timeseries",
                                       "--ts-cycles", "--ts-rate", "--ts-noise", "--format",
                                       "--series", "--release", "--inputs", "--help", NULL};

#define RIG_MAX_LIST CLI_RIG_MAX_LIST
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
           "           [--outputs ...] [--noise REL[,IN_REL]] [--seed N]\n\n"
           "Half and full cars: a four-poster rig, pads zr_w = sign_w A sin(2 pi f t)\n"
           "in the patterns of --inputs (default heave,pitch,roll,warp; half car\n"
           "heave,pitch; or wheels alone), effects at one corner C (fl fr rl rr; f r):\n"
           "friction_susp_C:F=, friction_body_C:F=, damper_asym_C:c_comp=,c_reb=,\n"
           "damper_topmount_C:kb=, tire_liftoff_C[:static_load=], tire_stiffening_C:k3=,\n"
           "per axle tire_damping_f|r:ct=, param_KEY:KEY=; a four-poster MEASURED table\n"
           "(# f_hz input road_amp_m output amp phase_deg mean h2_amp h3_amp); default\n"
           "amplitudes 0.003,0.006, outputs the body accelerations, two wheels' and every\n"
           "corner's travel. --series FILE: the same rig driven by the record's pads\n"
           "(# t zr_f zr_r / zr_fl zr_fr zr_rl zr_rr, linear between samples) from rest,\n"
           "printing '# t PADS OUTPUTS' (default every output); --noise REL[,IN_REL] as\n"
           "below; --release ZS[,ZU]: from the body lifted ZS in heave, every wheel at ZU\n"
           "(default hanging at rest, ks ZS/(ks+kt) of its axle). --damper-table,\n"
           "--timeseries: quarter car only.\n\n");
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
           "                          and --ts-* do not apply. On a terminal, stderr\n"
           "                          shows how many samples are done\n"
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

static void describe_vehicle(const rf_model *m)
{
    printf("# simulated vehicle: ms=%.12g mu=%.12g ks=%.12g cs=%.12g kt=%.12g ct=%.12g; static "
           "tire load %.12g N\n", m->v[RF_K_MS], m->v[RF_K_MU], m->v[RF_K_KS], m->v[RF_K_CS],
           m->v[RF_K_KT], m->v[RF_K_CT], (m->v[RF_K_MS] + m->v[RF_K_MU]) * RF_G);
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
    double rel[2] = {0, 0}, dt, *y;
    size_t q;
    int r;
    rf_status st;
    rf_rig_options opt;
    cli_progress prog;
    memset(&rec, 0, sizeof rec);
    if (noise_text && (r = cli_rig_series_noise(noise_text, rel)) != 0) return r;
    if (release) {
        double v[2];
        size_t nv;
        if ((r = cli_rig_list("rig", "--release", release, v, &nv, 2, 0)) != 0) return r;
        rec.zs0 = v[0];
        rec.zu0 = nv > 1 ? v[1] : m->v[RF_K_KS] * v[0] / (m->v[RF_K_KS] + m->v[RF_K_KT]);
        if (!(fabs(rec.zs0) <= 10 && fabs(rec.zu0) <= 10))
            return cli_fail("rig", "--release '%s': offsets must be within 10 m", release);
    }
    if ((r = cli_rig_series_load(path, s, &ts, &dt)) != 0) return r;
    rec.ns = ts.n;
    rec.dt_s = dt;
    rec.zr = ts.zr;
    rec.act = ts.act;
    y = malloc(RF_RIG_NOUT * ts.n * sizeof *y);
    if (!y) {
        rf_timeseries_free(&ts);
        return cli_fail("rig", "--series %s: out of memory", path);
    }
    opt = cli_rig_series_options(&prog, rec.ns);
    st = rf_rig_drive(m, fx, &opt, &rec, y, &info);
    cli_progress_end(&prog);
    if (st != RF_OK) {
        free(y);
        rf_timeseries_free(&ts);
        return cli_rig_series_fail(path, rec.ns, dt, st);
    }
    if (!c->csv) {
        printf("# ridefrf %s rig driven by the record %s: %zu samples at %.12g Hz, road and "
               "actuator force linear between samples\n", RIDEFRF_VERSION_STRING, path, ts.n, 1.0 / dt);
        cli_rig_describe_model(c, m);
        describe_truth(stdout, terms, ne, fx, table_path);
        describe_vehicle(m);
        if (release)
            printf("# start: released from rest at zs = %.12g m, zu = %.12g m (free decay)\n",
                   rec.zs0, rec.zu0);
        else
            printf("# start: at rest in static equilibrium\n");
        cli_rig_describe_series(noise_text, rel, "zr and actuator", seed, &info,
                                "src/rig/rig.c");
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
    cli_rig_series_rows(c->csv, &ts, y, outsel, nout, rel, seed);
    free(y);
    rf_timeseries_free(&ts);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}

/* ---- the stepped-sine quarter-car rig ------------------------------------ */

/* A run of the quarter-car rig, its options checked. */
typedef struct {
    rf_effect_term terms[CLI_RIG_MAX_EFFECTS];
    size_t ne, nf, namps, nout;
    double *f_hz, *amps;
    int outsel[RF_RIG_NOUT];
    double noise_rel, noise_ph, ts_cycles, ts_rate, ts_noise;
    unsigned long long seed;
    rf_rig_effects fx;
} rig_plan;

/* --outputs: names of out_names into p->outsel. */
static int parse_outputs(const char *outputs, rig_plan *p)
{
    const char *s = outputs;
    size_t q;
    while (*s) {
        size_t len = strcspn(s, ",");
        for (q = 0; q < RF_RIG_NOUT && !(strlen(out_names[q]) == len &&
                                        strncmp(out_names[q], s, len) == 0); q++) {}
        if (q == RF_RIG_NOUT) {
            const char *near = rf_text_nearest(s, len, out_names, RF_RIG_NOUT);
            return cli_fail("rig", "--outputs: unknown output '%.*s'%s%s%s", (int)len, s,
                            near ? " (did you mean '" : " (see ridefrf rig --help)",
                            near ? near : "", near ? "'?)" : "");
        }
        if (p->nout >= RF_RIG_NOUT) return cli_fail("rig", "--outputs: at most %d outputs", RF_RIG_NOUT);
        p->outsel[p->nout++] = (int)q;
        s += len;
        if (*s == ',' && !*++s) return cli_fail("rig", "--outputs '%s': trailing comma", outputs);
    }
    return p->nout ? 0 : cli_fail("rig", "--outputs: empty list");
}

/* --timeseries and its --ts-* options. */
static int check_timeseries(const cli_rig_args *a, rig_plan *p)
{
    size_t i;
    if (!a->timeseries && (a->ts_cycles || a->ts_rate || a->ts_noise))
        return cli_fail("rig", "--ts-cycles, --ts-rate and --ts-noise need --timeseries FILE");
    if (a->ts_cycles && !(cli_number(a->ts_cycles, &p->ts_cycles) && p->ts_cycles >= 1 &&
                          p->ts_cycles <= 1000 && p->ts_cycles == floor(p->ts_cycles)))
        return cli_fail("rig", "--ts-cycles '%s': must be a whole number from 1 to 1000", a->ts_cycles);
    if (a->ts_rate && !(cli_number(a->ts_rate, &p->ts_rate) && p->ts_rate > 0 && p->ts_rate <= 1e7))
        return cli_fail("rig", "--ts-rate '%s': must be a number > 0 (Hz, at most 1e7)", a->ts_rate);
    if (a->ts_noise && !(cli_number(a->ts_noise, &p->ts_noise) && p->ts_noise >= 0 &&
                         p->ts_noise <= 10))
        return cli_fail("rig", "--ts-noise '%s': must be a number from 0 to 10", a->ts_noise);
    if (a->timeseries) {
        double fhi = 0, dur = 0;
        for (i = 0; i < p->nf; i++) {
            fhi = fmax(fhi, p->f_hz[i]);
            dur += p->ts_cycles / p->f_hz[i];
        }
        dur *= (double)p->namps;
        if (!a->ts_rate && (p->nf > 1 || p->namps > 1)) p->ts_rate = RIG_TS_SAMPLES_PER_CYCLE * fhi;
        if (p->ts_rate > 0 && p->ts_rate < 4 * fhi)
            return cli_fail("rig", "--ts-rate %g Hz: fewer than 4 samples per cycle at %g Hz",
                            p->ts_rate, fhi);
        if (p->ts_rate > 0 && dur * p->ts_rate > RIG_TS_MAX_SAMPLES)
            return cli_fail("rig", "--timeseries: %.3g samples (%.6g s at %g Hz); at most %.0f "
                            "(fewer points, --ts-cycles or --ts-rate)", dur * p->ts_rate, dur,
                            p->ts_rate, RIG_TS_MAX_SAMPLES);
    }
    return 0;
}

/* The effects, the damper table and the model they make: into *m and p->fx. */
static int apply_effects(const cli_common *c, const cli_rig_args *a, rf_model *m,
                         rf_damper_table *table, rig_plan *p)
{
    rf_model base = *m;
    char err[512];
    size_t i;
    if (rf_model_has_seat(m))
        return cli_fail("rig", "%s: the rig simulates the quarter car without a seat "
                        "(remove seat_m, seat_k, seat_c)", c->model_path);
    if (rf_effect_terms_check(p->terms, p->ne, m, err, sizeof err) != RF_OK)
        return cli_fail("rig", "--effect %s", err);
    if (rf_effect_apply_terms(p->terms, p->ne, &base, m, &p->fx) != RF_OK)
        return cli_fail("rig", "--effect: cannot be combined");
    if (rf_model_validate(m, c->model_path, err, sizeof err) != RF_OK)
        return cli_fail("rig", "%s (after --effect)", err);
    if (a->damper_table) {
        if (rf_rig_table_load(a->damper_table, table, err, sizeof err) != RF_OK)
            return cli_fail("rig", "--damper-table: %s", err);
        p->fx.damper = table;
        if (isfinite(p->fx.kb)) {
            for (i = 0; i + 1 < table->n; i++)
                if (!(table->f[i + 1] > table->f[i]))
                    return cli_fail("rig", "--damper-table %s: with damper_topmount the force "
                                    "must rise strictly with v (rows %zu-%zu are flat)",
                                    a->damper_table, i + 1, i + 2);
        }
    }
    if (isfinite(p->fx.kb) && !p->fx.damper) {
        double cc = isnan(p->fx.c_comp) ? m->v[RF_K_CS] : p->fx.c_comp;
        double cr = isnan(p->fx.c_reb) ? m->v[RF_K_CS] : p->fx.c_reb;
        if (!(cc > 0 && cr > 0))
            return cli_fail("rig", "--effect damper_topmount needs a damper coefficient > 0");
    }
    return 0;
}

/* Every option of the quarter-car rig, checked before the first point is
 * simulated; the effects applied to *m. */
static int rig_check(const cli_common *c, const cli_rig_args *a, rf_model *m,
                     rf_damper_table *table, rig_plan *p)
{
    size_t i;
    int r;
    if (a->inputs) return cli_fail("rig", "--inputs: pads of half and full cars; a quarter car has one");
    for (i = 0; i < a->neffects; i++)
        if ((r = parse_effect(a->effects[i], &p->terms[i])) != 0) return r;
    p->ne = a->neffects;
    if (a->series && (a->grid || a->freqs || a->amps || a->timeseries))
        return cli_fail("rig", "--series drives the rig by a record: --amps, --grid, --freqs "
                        "and --timeseries do not apply");
    if (a->release && !a->series) return cli_fail("rig", "--release needs --series FILE");
    if ((r = cli_rig_points(a, "0.002,0.004,0.007", p->f_hz, &p->nf, p->amps, &p->namps)) != 0)
        return r;
    if ((r = parse_outputs(a->outputs ? a->outputs : a->series ? "zs,zu,zs_acc,zu_acc,travel,tire_force"
                                                               : "zs_acc,zu_acc,travel,tire_force",
                           p)) != 0)
        return r;
    if (a->noise && !a->series && (r = cli_rig_noise(a->noise, &p->noise_rel, &p->noise_ph)) != 0)
        return r;
    if ((r = cli_rig_seed(a->seed, &p->seed)) != 0) return r;
    if ((r = check_timeseries(a, p)) != 0) return r;
    return apply_effects(c, a, m, table, p);
}

static void print_header(const cli_common *c, const rf_model *m, const cli_rig_args *a,
                         const rig_plan *p)
{
    if (c->csv) {
        printf("f_hz,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp\n");
        return;
    }
    printf("# ridefrf %s rig\n", RIDEFRF_VERSION_STRING);
    printf("# virtual quarter-car rig, stepped-sine road input zr = road_amp_m * sin(2 pi f t)\n");
    cli_rig_describe_model(c, m);
    describe_truth(stdout, p->terms, p->ne, &p->fx, a->damper_table);
    describe_vehicle(m);
    cli_rig_describe_points(a, p->amps, p->namps, p->noise_rel, p->noise_ph, p->seed);
    printf("# integrator: RK4 with located stick-slip and kink events; DFT over whole cycles "
           "at steady state (src/rig/rig.c)\n");
    printf("# amp: fundamental amplitude (zs, zu, travel m; *_acc m/s^2; tire_force N, dynamic);"
           " phase_deg: relative to the road displacement, (-180, 180]\n");
    printf("# mean: response mean minus its static value; h2_amp, h3_amp: 2nd/3rd harmonic "
           "amplitudes\n");
    printf("# f_hz road_amp_m output amp phase_deg mean h2_amp h3_amp\n");
}

/* Open --timeseries and write its header; NULL (message printed) on failure. */
static FILE *ts_open(const cli_common *c, const cli_rig_args *a, const rig_plan *p)
{
    FILE *tsf = fopen(a->timeseries, "w");
    size_t i, j;
    if (!tsf) {
        cli_fail("rig", "--timeseries %s: cannot open for writing", a->timeseries);
        return NULL;
    }
    if (c->csv) {
        fprintf(tsf, "t,zr,zs,zu,zs_acc,zu_acc,travel,tire_force\n");
        return tsf;
    }
    if (p->ts_rate <= 0) {
        fprintf(tsf, "# ridefrf %s rig time series: %.12g settled cycles at f = %.12g Hz, "
                "road_amp_m = %.12g; t from the block start (s), on the rig's grid\n",
                RIDEFRF_VERSION_STRING, p->ts_cycles, p->f_hz[0], p->amps[0]);
    } else {
        double t0 = 0;
        fprintf(tsf, "# ridefrf %s rig time series: %zu stepped-sine segments, each %.12g "
                "settled cycles at steady state, road phase 0 at its start; t continuous;\n"
                "# resampled at %.12g Hz (4-point Lagrange on the rig's grid)\n",
                RIDEFRF_VERSION_STRING, p->nf * p->namps, p->ts_cycles, p->ts_rate);
        for (j = 0; j < p->namps; j++)
            for (i = 0; i < p->nf; i++) {
                fprintf(tsf, "# segment %zu: t = %.12g s, f = %.12g Hz, road_amp_m = %.12g\n",
                        j * p->nf + i + 1, t0, p->f_hz[i], p->amps[j]);
                t0 += p->ts_cycles / p->f_hz[i];
            }
    }
    describe_truth(tsf, p->terms, p->ne, &p->fx, a->damper_table);
    if (p->ts_noise > 0)
        fprintf(tsf, "# noise: %.12g times each signal's fundamental amplitude (RMS) on "
                "each sample; seed %llu\n", p->ts_noise, p->seed);
    fprintf(tsf, "# units: t s; zr zs zu travel m; zs_acc zu_acc m/s^2; tire_force N "
            "(dynamic); all from static equilibrium\n"
            "# t zr zs zu zs_acc zu_acc travel tire_force\n");
    return tsf;
}

/* The stepped sines: every (f, A) point simulated, its rows printed, its
 * measured block written to --timeseries. */
static int rig_stepped(const cli_common *c, const rf_model *m, const cli_rig_args *a,
                       const rig_plan *p)
{
    static char buf[1 << 16];
    size_t i, j, q, ndropped = 0, nunsettled = 0;
    double t_off = 0;
    FILE *tsf = NULL;
    ts_block blk = {NULL, 0, 0, 0};
    rf_rig_options ropt = rf_rig_options_default();
    rf_rng gen = rf_rng_init(p->seed), tsgen = rf_rng_init(p->seed + RIG_TS_SEED_OFFSET);
    rf_rig_harmonics *res = malloc(p->nf * RF_RIG_NOUT * sizeof *res);
    cli_progress prog;
    int rc = 0;
    if (!res) return cli_fail("rig", "out of memory");
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    print_header(c, m, a, p);
    if (a->timeseries) {
        ropt.measure_cycles = p->ts_cycles;
        if (!(tsf = ts_open(c, a, p))) {
            free(res);
            return CLI_EXIT_USAGE;
        }
    }
    cli_progress_start(&prog, "rig", "points", p->namps * p->nf);
    for (j = 0; j < p->namps && !rc; j++) {
        for (i = 0; i < p->nf && !rc; i++) {
            rf_rig_harmonics *h = &res[i * RF_RIG_NOUT];
            rf_status st;
            cli_progress_step(&prog, j * p->nf + i);
            if (tsf) {
                blk.n = 0;
                st = rf_rig_point_ex(m, &p->fx, &ropt, p->f_hz[i], p->amps[j], h, NULL,
                                     ts_sample, &blk);
                if (blk.oom) {
                    rc = cli_fail("rig", "--timeseries: out of memory");
                    break;
                }
                if (st == RF_OK)
                    ts_write_point(tsf, c->csv, &blk, p->f_hz[i], p->amps[j], p->ts_cycles, t_off,
                                   p->ts_rate, h, p->ts_noise, &tsgen);
                t_off += p->ts_cycles / p->f_hz[i];
            } else {
                st = rf_rig_point(m, &p->fx, NULL, p->f_hz[i], p->amps[j], h);
            }
            if (st == RF_ENOCONV) {   /* not periodic: the last cycles are still data */
                cli_progress_end(&prog);
                fprintf(stderr, "ridefrf rig: warning: f = %.12g Hz, A = %.12g m did not settle "
                        "to a periodic response; its row reports the last cycles\n", p->f_hz[i],
                        p->amps[j]);
                nunsettled++;
                st = RF_OK;
            }
            if (st != RF_OK) {
                fflush(stdout);
                cli_progress_end(&prog);
                fprintf(stderr, "ridefrf rig: f = %.12g Hz, A = %.12g m: %s\n", p->f_hz[i],
                        p->amps[j], rf_strerror(st));
                rc = CLI_EXIT_USAGE;
            }
        }
        for (q = 0; q < p->nout && !rc; q++)
            for (i = 0; i < p->nf; i++) {
                rf_rig_harmonics h = res[i * RF_RIG_NOUT + (size_t)p->outsel[q]];
                if (!(h.amp > 0)) {   /* a locked element: no fundamental to measure */
                    ndropped++;
                    continue;
                }
                if (a->noise) rf_rig_noise_harmonics(&gen, &h, p->noise_rel, p->noise_ph);
                cli_rig_put_row(c->csv, p->f_hz[i], NULL, p->amps[j], out_names[p->outsel[q]], &h);
            }
    }
    cli_progress_end(&prog);
    free(res);
    free(blk.v);
    if (rc) {
        if (tsf) fclose(tsf);
        return rc;
    }
    if (ndropped && !c->csv)
        printf("# dropped %zu rows whose fundamental is exactly zero (an element locked all "
               "cycle), as a channel floor would\n", ndropped);
    if (nunsettled)
        fprintf(stderr, "ridefrf rig: %zu test points did not settle\n", nunsettled);
    if (tsf && fclose(tsf) != 0) return cli_fail("rig", "--timeseries %s: write error", a->timeseries);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}

/* ---- the verb ------------------------------------------------------------ */

static int parse_args(int argc, char **argv, cli_common *c, cli_rig_args *ra)
{
    cli_args a = {argc, 1, argv, "rig"};
    const cli_opt_value values[] = {
        {"--grid", &ra->grid}, {"--freqs", &ra->freqs}, {"--amps", &ra->amps},
        {"--outputs", &ra->outputs}, {"--noise", &ra->noise}, {"--seed", &ra->seed},
        {"--damper-table", &ra->damper_table}, {"--timeseries", &ra->timeseries},
        {"--ts-cycles", &ra->ts_cycles}, {"--ts-rate", &ra->ts_rate},
        {"--ts-noise", &ra->ts_noise}, {"--series", &ra->series}, {"--release", &ra->release},
        {"--inputs", &ra->inputs}, {NULL, NULL}};
    const char *v;
    int r;
    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { rig_help(); return -1; }
        if ((r = cli_opt(&a, "--effect", 1, &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if (ra->neffects >= CLI_RIG_MAX_EFFECTS)
                return cli_fail("rig", "at most %d --effect options", CLI_RIG_MAX_EFFECTS);
            ra->effects[ra->neffects++] = v;
            continue;
        }
        if ((r = cli_opt_values(&a, values)) || (r = cli_common_arg(&a, c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, rig_opts);
    }
    return 0;
}

int cli_rig(int argc, char **argv)
{
    static double amps[RIG_MAX_LIST], flist[RIG_MAX_LIST];
    static rf_damper_table table;
    rig_plan p = {0};
    cli_common c = {0};
    cli_rig_args ra = {0};
    rf_model m;
    rf_system s;
    int r;
    if ((r = parse_args(argc, argv, &c, &ra)) != 0) return r < 0 ? 0 : r;
    if ((r = cli_load("rig", &c, &m, &s)) != 0) return r;
    if (m.kind != RF_QUARTER) {   /* the four-poster rig */
        const char *qonly = ra.damper_table ? "--damper-table" : ra.timeseries ? "--timeseries"
                          : ra.ts_cycles ? "--ts-cycles" : ra.ts_rate ? "--ts-rate"
                          : ra.ts_noise ? "--ts-noise" : NULL;
        if (qonly) return cli_fail("rig", "%s: quarter car only (this is a %s car)", qonly,
                                   rf_model_kind_name(m.kind));
        return cli_rig_car(&c, &m, &ra);
    }
    p.f_hz = flist;
    p.amps = amps;
    p.seed = 1;
    p.ts_cycles = RIG_TS_CYCLES;
    p.fx = rf_rig_effects_none();
    if ((r = rig_check(&c, &ra, &m, &table, &p)) != 0) return r;
    if (ra.series)
        return rig_series(&c, &m, &s, &p.fx, p.terms, p.ne, ra.damper_table, ra.series,
                          ra.release, p.outsel, p.nout, ra.noise, p.seed);
    return rig_stepped(&c, &m, &ra, &p);
}
