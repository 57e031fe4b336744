/* ridefrf rig — the four-poster rig for half and full cars: stepped sines on
 * pad patterns, with effects at single corners, written as a four-poster
 * MEASURED table (doc/interface.md §10, §11.1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rig_cli.h"
#include "ridefrf/measured.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/rig_signal.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"

/* A row whose fundamental is below this fraction of the pads' own scale in
 * its units (A; A·ω² for accelerations; kt·A for tire forces) is an output
 * the pattern does not move (roll under heave of a symmetric car): round-off,
 * dropped as a channel floor would. */
#define RIG_CAR_QUIET 1e-9

/* The parameter names of each corner effect, NULL-terminated. */
static const char *const corner_params[RF_CORNER_KIND_COUNT][3] = {
    {"F", NULL, NULL}, {"F", NULL, NULL}, {"c_comp", "c_reb", NULL}, {"kb", NULL, NULL},
    {"static_load", NULL, NULL}, {"k3", NULL, NULL}};

/* P=V[,P=V] after the colon into p[] (by the names allowed). */
static int parse_params(const char *eff, const char *text, const char *const *names,
                        double *p)
{
    const char *q = text;
    while (q && *q) {
        size_t len = strcspn(q, ","), i;
        const char *eq = memchr(q, '=', len);
        char buf[64];
        if (!eq || len >= sizeof buf)
            return cli_fail("rig", "--effect %s: '%.*s' is not P=V", eff, (int)len, q);
        for (i = 0; names[i] && !(strlen(names[i]) == (size_t)(eq - q) &&
                                  strncmp(names[i], q, (size_t)(eq - q)) == 0); i++) {}
        if (!names[i])
            return cli_fail("rig", "--effect %s: unknown parameter '%.*s' (it takes %s%s%s)", eff,
                            (int)(eq - q), q, names[0], names[1] ? ", " : "",
                            names[1] ? names[1] : "");
        memcpy(buf, eq + 1, len - (size_t)(eq - q) - 1);
        buf[len - (size_t)(eq - q) - 1] = '\0';
        if (!cli_number(buf, &p[i]))
            return cli_fail("rig", "--effect %s: %s '%s' is not a number", eff, names[i], buf);
        q += len;
        if (*q == ',') q++;
    }
    return 0;
}

/* One --effect: a corner effect (into fx), a model change (into mm). */
static int parse_effect(const char *text, const rf_system *s, rf_model *mm,
                        rf_corner_effect *fx, size_t *nfx)
{
    const char *colon = strchr(text, ':');
    size_t len = colon ? (size_t)(colon - text) : strlen(text), k, w;
    char name[64];
    if (len == 0 || len >= sizeof name) return cli_fail("rig", "--effect '%s': bad name", text);
    memcpy(name, text, len);
    name[len] = '\0';
    if (strcmp(name, "none") == 0) return 0;
    if (strncmp(name, "param_", 6) == 0 || strncmp(name, "tire_damping_", 13) == 0) {
        int tire = name[0] == 't', key;
        const char *kn = tire ? (strcmp(name + 13, "f") == 0 ? "ctf" : strcmp(name + 13, "r") == 0
                                 ? "ctr" : NULL) : name + 6;
        double v = NAN;
        const char *pn[2] = {tire ? "ct" : kn, NULL};
        key = kn ? rf_model_key_find(mm->kind, kn) : -1;
        if (key < 0)
            return cli_fail("rig", "--effect %s: %s", name, tire ? "the axle is f or r"
                            : "not a key of this model");
        if (!colon || parse_params(name, colon + 1, pn, &v) != 0 || isnan(v))
            return colon ? CLI_EXIT_USAGE : cli_fail("rig", "--effect %s needs %s=V", name, pn[0]);
        mm->v[key] = v;
        mm->set[key] = 1;
        return 0;
    }
    for (k = 0; k < RF_CORNER_KIND_COUNT; k++) {
        const char *kn = rf_corner_kind_name((rf_corner_kind)k);
        size_t kl = strlen(kn);
        if (len > kl + 1 && strncmp(name, kn, kl) == 0 && name[kl] == '_') break;
    }
    if (k == RF_CORNER_KIND_COUNT) {
        static const char *const known[] = {"none", "friction_susp_", "friction_body_",
                                            "damper_asym_", "damper_topmount_", "tire_liftoff_",
                                            "tire_stiffening_", "tire_damping_", "param_"};
        const char *near = rf_text_nearest(name, len, known, sizeof known / sizeof known[0]);
        return cli_fail("rig", "--effect '%s': unknown effect for a %s car; effects at one corner "
                        "are NAME_CORNER (friction_susp_%s, ...)%s%s%s", name,
                        rf_model_kind_name(mm->kind), s->wheel[0], near ? " (did you mean '" : "",
                        near ? near : "", near ? "...'?)" : "");
    }
    {
        const char *wn = name + strlen(rf_corner_kind_name((rf_corner_kind)k)) + 1;
        char list[64] = "";
        for (w = 0; w < s->nw && strcmp(s->wheel[w], wn) != 0; w++) {}
        if (w == s->nw) {
            for (w = 0; w < s->nw; w++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", w ? ", " : "",
                         s->wheel[w]);
            return cli_fail("rig", "--effect %s: '%s' is not a corner of a %s car (corners: %s)",
                            name, wn, rf_model_kind_name(mm->kind), list);
        }
    }
    if (*nfx >= RF_RIG_CAR_MAX_EFFECTS)
        return cli_fail("rig", "at most %d corner effects", RF_RIG_CAR_MAX_EFFECTS);
    fx[*nfx].kind = (rf_corner_kind)k;
    fx[*nfx].wheel = w;
    fx[*nfx].p[0] = fx[*nfx].p[1] = NAN;
    if (colon && parse_params(name, colon + 1, corner_params[k], fx[*nfx].p) != 0)
        return CLI_EXIT_USAGE;
    if (k != RF_CORNER_TIRE_LIFTOFF && k != RF_CORNER_DAMPER_ASYM && isnan(fx[*nfx].p[0]))
        return cli_fail("rig", "--effect %s needs %s=V", name, corner_params[k][0]);
    if (k == RF_CORNER_DAMPER_ASYM && isnan(fx[*nfx].p[0]) && isnan(fx[*nfx].p[1]))
        return cli_fail("rig", "--effect %s needs c_comp=C and/or c_reb=C", name);
    (*nfx)++;
    return 0;
}

/* A comma list of names, each found by find(); returns the count or -1. */
static int parse_names(const char *opt, const char *text, const rf_system *s, int pads,
                       int *out, size_t max)
{
    const char *p = text, *cand[RF_MAX_OUTPUT + RF_PAD_COUNT];
    size_t n = 0, nc = 0, i;
    rf_output o;
    if (pads) {
        for (i = 0; i < RF_PAD_COUNT; i++)
            if (rf_pad_name(s, (int)i)) cand[nc++] = rf_pad_name(s, (int)i);
    } else {
        static char names[RF_MAX_OUTPUT][RF_NAME_MAX];
        for (i = 0; i < rf_system_output_count(s); i++) {
            rf_system_output(s, i, &o);
            memcpy(names[i], o.name, RF_NAME_MAX);
            cand[nc++] = names[i];
        }
    }
    while (*p) {
        size_t len = strcspn(p, ","), k;
        int id = -1;
        for (k = 0; k < nc; k++)
            if (strlen(cand[k]) == len && strncmp(cand[k], p, len) == 0) break;
        if (k < nc) {
            if (pads) {
                for (i = 0; i < RF_PAD_COUNT; i++)
                    if (rf_pad_name(s, (int)i) == cand[k]) id = (int)i;
            } else {
                id = (int)k;
            }
        }
        if (id < 0) {
            const char *near = rf_text_nearest(p, len, cand, nc);
            cli_fail("rig", "%s: '%.*s' is not %s of this %s car%s%s%s", opt, (int)len, p,
                     pads ? "a pad or pattern" : "an output", s->nw == 2 ? "half" : "full",
                     near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
            return -1;
        }
        if (n >= max) {
            cli_fail("rig", "%s: at most %zu names", opt, max);
            return -1;
        }
        out[n++] = id;
        p += len;
        if (*p == ',' && !*++p) {
            cli_fail("rig", "%s '%s': trailing comma", opt, text);
            return -1;
        }
    }
    if (n == 0) cli_fail("rig", "%s: empty list", opt);
    return n ? (int)n : -1;
}

/* --release ZS[,ZU] on a half or full car: the body lifted ZS in heave (no
 * pitch, no roll, a seat with it), every wheel at ZU or hanging at rest
 * under it, ks·ZS/(ks + kt) with its axle's spring and tire; x0 in system
 * DOF order. */
static int release_state(const rf_model *m, const rf_system *s, const char *text, double *x0)
{
    double v[2];
    size_t nv, w;
    int r;
    if ((r = cli_rig_list("rig", "--release", text, v, &nv, 2, 0)) != 0) return r;
    memset(x0, 0, s->n * sizeof *x0);
    x0[0] = v[0];
    for (w = 0; w < s->nw; w++) {
        int front = s->wheel_x[w] > 0;
        double ks = m->v[front ? RF_K_KSF : RF_K_KSR], kt = m->v[front ? RF_K_KTF : RF_K_KTR];
        x0[s->nbody + w] = nv > 1 ? v[1] : ks * v[0] / (ks + kt);
        if (!(fabs(x0[s->nbody + w]) <= 10)) break;
    }
    if (s->nseat) x0[s->nbody + s->nw] = v[0];
    if (!(fabs(v[0]) <= 10) || w < s->nw)
        return cli_fail("rig", "--release '%s': offsets must be within 10 m", text);
    return 0;
}

/* rig --series on a half or full car: m with effects fx driven by the pads
 * of the record in path, outputs outs[0..no), noise REL[,IN_REL]. */
static int rig_car_series(const cli_common *c, const rf_model *m, const rf_system *s,
                          const cli_rig_args *a, const rf_corner_effect *fx, size_t nfx,
                          const int *outs, size_t no, unsigned long long seed)
{
    rf_timeseries ts;
    rf_rig_car_record rec;
    rf_rig_info info;
    double rel[2] = {0, 0}, *y, dt, x0[RF_MAX_DOF];
    size_t k, q, w, nsys = rf_system_output_count(s);
    rf_status st;
    rf_rig_options opt;
    cli_progress prog;
    int r;
    if (a->noise && (r = cli_rig_series_noise(a->noise, rel)) != 0) return r;
    if (a->release && (r = release_state(m, s, a->release, x0)) != 0) return r;
    if ((r = cli_rig_series_load(a->series, s, &ts, &dt)) != 0) return r;
    memset(&rec, 0, sizeof rec);
    rec.ns = ts.n;
    rec.dt_s = dt;
    for (w = 0; w < s->nw; w++) rec.zr[w] = ts.road[w];
    rec.x0 = a->release ? x0 : NULL;
    y = malloc(nsys * ts.n * sizeof *y);
    if (!y) {
        rf_timeseries_free(&ts);
        return cli_fail("rig", "--series %s: out of memory", a->series);
    }
    opt = cli_rig_series_options(&prog, rec.ns);
    st = rf_rig_car_drive(m, fx, nfx, &opt, &rec, y, &info);
    cli_progress_end(&prog);
    if (st != RF_OK) {
        free(y);
        rf_timeseries_free(&ts);
        return cli_rig_series_fail(a->series, rec.ns, dt, st);
    }
    if (!c->csv) {
        printf("# ridefrf %s rig driven by the record %s: %zu samples at %.12g Hz, every pad "
               "linear between samples\n", RIDEFRF_VERSION_STRING, a->series, ts.n, 1.0 / dt);
        cli_rig_describe_model(c, m);
        printf("# truth:");
        for (k = 0; k < a->neffects; k++) printf(" %s", a->effects[k]);
        printf("%s\n", a->neffects ? "" : " the linear model");
        if (a->release) {
            printf("# start: released from rest at z = %.12g m", x0[0]);
            for (w = 0; w < s->nw; w++) printf(", zu_%s = %.12g m", s->wheel[w], x0[s->nbody + w]);
            printf(" (no pitch or roll; free decay)\n");
        } else {
            printf("# start: at rest in static equilibrium\n");
        }
        cli_rig_describe_series(a->noise, rel, "pads", seed, &info, "src/rig/rig_car.c");
        printf("# units: t s; pads and displacements m; pitch, roll rad; accelerations m/s^2 "
               "(rad/s^2); tire_force N (dynamic); all from static equilibrium\n");
        printf("# t");
    } else {
        printf("t");
    }
    for (w = 0; w < s->nw; w++) printf(c->csv ? ",zr_%s" : " zr_%s", s->wheel[w]);
    for (q = 0; q < no; q++) {
        rf_output o;
        rf_system_output(s, (size_t)outs[q], &o);
        printf(c->csv ? ",%s" : " %s", o.name);
    }
    putchar('\n');
    cli_rig_series_rows(c->csv, &ts, y, outs, no, rel, seed);
    free(y);
    rf_timeseries_free(&ts);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}

/* The stepped-sine four-poster: its model, effects, points and channels. */
typedef struct {
    rf_model m;
    rf_system s;
    rf_corner_effect fx[RF_RIG_CAR_MAX_EFFECTS];
    size_t nfx, nf, namps, ni, no, nsys;
    double *f_hz, *amps, noise_rel, noise_ph;
    int inputs[RF_PAD_COUNT], outs[RF_MAX_OUTPUT];
    unsigned long long seed;
} car_run;

/* The model with the --effect changes (into r->m, r->s) and the corner
 * effects (into r->fx). */
static int setup_car(const cli_common *c, const cli_rig_args *a, car_run *r)
{
    char err[512];
    size_t i;
    int rc;
    if (rf_system_assemble(&r->m, &r->s) != RF_OK)
        return cli_fail("rig", "%s: cannot assemble", c->model_path);
    for (i = 0; i < a->neffects; i++)
        if ((rc = parse_effect(a->effects[i], &r->s, &r->m, r->fx, &r->nfx)) != 0) return rc;
    if (rf_model_validate(&r->m, c->model_path, err, sizeof err) != RF_OK)
        return cli_fail("rig", "%s (after --effect)", err);
    if (rf_system_assemble(&r->m, &r->s) != RF_OK)
        return cli_fail("rig", "%s: cannot assemble", c->model_path);
    return 0;
}

/* rig --series: its options checked, every output by default. */
static int car_series(const cli_common *c, const cli_rig_args *a, car_run *r)
{
    int n, rc;
    if (a->grid || a->freqs || a->amps || a->inputs)
        return cli_fail("rig", "--series drives the pads by a record: --amps, --grid, --freqs "
                        "and --inputs do not apply");
    if (a->outputs) {
        if ((n = parse_names("--outputs", a->outputs, &r->s, 0, r->outs, RF_MAX_OUTPUT)) < 0)
            return CLI_EXIT_USAGE;
        r->no = (size_t)n;
    } else {
        for (r->no = 0; r->no < rf_system_output_count(&r->s); r->no++) r->outs[r->no] = (int)r->no;
    }
    if ((rc = cli_rig_seed(a->seed, &r->seed)) != 0) return rc;
    return rig_car_series(c, &r->m, &r->s, a, r->fx, r->nfx, r->outs, r->no, r->seed);
}

/* The test points, the patterns and outputs (defaults per model kind), the noise. */
static int car_points(const cli_rig_args *a, car_run *r)
{
    int full = r->m.kind == RF_FULL, n, rc;
    const char *outputs = a->outputs ? a->outputs
        : full ? "z_acc,pitch_acc,roll_acc,zu_fl_acc,zu_rr_acc,travel_fl,travel_fr,travel_rl,travel_rr"
               : "z_acc,pitch_acc,zu_f_acc,zu_r_acc,travel_f,travel_r";
    const char *ins = a->inputs ? a->inputs : full ? "heave,pitch,roll,warp" : "heave,pitch";
    if ((rc = cli_rig_points(a, "0.003,0.006", r->f_hz, &r->nf, r->amps, &r->namps)) != 0)
        return rc;
    if ((n = parse_names("--inputs", ins, &r->s, 1, r->inputs, RF_PAD_COUNT)) < 0)
        return CLI_EXIT_USAGE;
    r->ni = (size_t)n;
    if ((n = parse_names("--outputs", outputs, &r->s, 0, r->outs, RF_MAX_OUTPUT)) < 0)
        return CLI_EXIT_USAGE;
    r->no = (size_t)n;
    if (a->noise && (rc = cli_rig_noise(a->noise, &r->noise_rel, &r->noise_ph)) != 0) return rc;
    return cli_rig_seed(a->seed, &r->seed);
}

static void car_header(const cli_common *c, const cli_rig_args *a, const car_run *r)
{
    size_t i;
    if (c->csv) {
        printf("f_hz,input,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp\n");
        return;
    }
    printf("# ridefrf %s rig\n", RIDEFRF_VERSION_STRING);
    printf("# virtual four-poster rig: every wheel pad driven with amplitude road_amp_m in the "
           "pattern `input`, zr_w = sign_w road_amp_m sin(2 pi f t)\n");
    printf("# (heave + + + +, pitch + + - -, roll + - + -, warp + - - + for fl fr rl rr; half "
           "car: heave + +, pitch + -; a wheel alone)\n");
    cli_rig_describe_model(c, &r->m);
    printf("# truth:");
    for (i = 0; i < a->neffects; i++) printf(" %s", a->effects[i]);
    printf("%s\n", a->neffects ? "" : " the linear model");
    cli_rig_describe_points(a, r->amps, r->namps, r->noise_rel, r->noise_ph, r->seed);
    printf("# integrator: RK4 with located stick-slip and kink events; DFT over whole cycles "
           "at steady state (src/rig/rig_car.c)\n");
    printf("# amp: fundamental amplitude (SI units of the output; tire_force dynamic); "
           "phase_deg: relative to the fl (half car: f) pad, or to the wheel driven alone\n");
    printf("# f_hz input road_amp_m output amp phase_deg mean h2_amp h3_amp\n");
}

/* Every frequency of amplitude j and pattern i into res (nf blocks of nsys
 * harmonics); a point that does not settle is reported and counted. */
static int run_pattern(const car_run *r, size_t j, size_t i, rf_rig_harmonics *res,
                       cli_progress *prog, size_t *nunsettled)
{
    double sign[RF_MAX_WHEEL];
    size_t k;
    rf_pad_signs(&r->s, r->inputs[i], sign);
    for (k = 0; k < r->nf; k++) {
        rf_status st;
        cli_progress_step(prog, (j * r->ni + i) * r->nf + k);
        st = rf_rig_car_point(&r->m, r->fx, r->nfx, NULL, r->f_hz[k], r->amps[j], sign,
                              &res[k * r->nsys]);
        if (st == RF_ENOCONV) {
            cli_progress_end(prog);
            fprintf(stderr, "ridefrf rig: warning: f = %.12g Hz, A = %.12g m, input %s did "
                    "not settle to a periodic response; its rows report the last cycles\n",
                    r->f_hz[k], r->amps[j], rf_pad_name(&r->s, r->inputs[i]));
            (*nunsettled)++;
            st = RF_OK;
        }
        if (st != RF_OK) {
            fflush(stdout);
            cli_progress_end(prog);
            fprintf(stderr, "ridefrf rig: f = %.12g Hz, A = %.12g m: %s\n", r->f_hz[k],
                    r->amps[j], rf_strerror(st));
            return CLI_EXIT_USAGE;
        }
    }
    return 0;
}

/* The rows of amplitude j and pattern i from res, with noise when asked;
 * rows the pattern does not move are counted in *ndropped. */
static void put_pattern(const cli_common *c, const cli_rig_args *a, const car_run *r,
                        size_t j, size_t i, const rf_rig_harmonics *res, rf_rng *gen,
                        size_t *ndropped)
{
    size_t q, k;
    for (q = 0; q < r->no; q++) {
        rf_output o;
        rf_system_output(&r->s, (size_t)r->outs[q], &o);
        for (k = 0; k < r->nf; k++) {
            rf_rig_harmonics h = res[k * r->nsys + (size_t)r->outs[q]];
            double w = 2 * 3.14159265358979323846 * r->f_hz[k];
            double scale = r->amps[j] * (o.deriv == 2 ? w * w : 1) *
                           (strncmp(o.name, "tire_force", 10) == 0
                                ? fmax(r->m.v[RF_K_KTF], r->m.v[RF_K_KTR]) : 1);
            if (!(h.amp > RIG_CAR_QUIET * scale)) {
                (*ndropped)++;
                continue;
            }
            if (a->noise) rf_rig_noise_harmonics(gen, &h, r->noise_rel, r->noise_ph);
            cli_rig_put_row(c->csv, r->f_hz[k], rf_pad_name(&r->s, r->inputs[i]), r->amps[j],
                            o.name, &h);
        }
    }
}

int cli_rig_car(const cli_common *c, const rf_model *model, const cli_rig_args *a)
{
    static double amps[CLI_RIG_MAX_LIST], flist[CLI_RIG_MAX_LIST];
    static car_run r;
    size_t i, j, ndropped = 0, nunsettled = 0;
    int rc = 0;
    rf_rig_harmonics *res;
    cli_progress prog;
    rf_rng gen;
    memset(&r, 0, sizeof r);
    r.m = *model;
    r.f_hz = flist;
    r.amps = amps;
    r.seed = 1;
    if ((rc = setup_car(c, a, &r)) != 0) return rc;
    if (a->release && !a->series) return cli_fail("rig", "--release needs --series FILE");
    if (a->series) return car_series(c, a, &r);
    if ((rc = car_points(a, &r)) != 0) return rc;
    r.nsys = rf_system_output_count(&r.s);
    res = malloc(r.nf * r.nsys * sizeof *res);
    if (!res) return cli_fail("rig", "out of memory");
    gen = rf_rng_init(r.seed);
    car_header(c, a, &r);
    cli_progress_start(&prog, "rig", "points", r.namps * r.ni * r.nf);
    for (j = 0; j < r.namps && rc == 0; j++)
        for (i = 0; i < r.ni && rc == 0; i++)
            if ((rc = run_pattern(&r, j, i, res, &prog, &nunsettled)) == 0)
                put_pattern(c, a, &r, j, i, res, &gen, &ndropped);
    free(res);
    if (rc) return rc;
    cli_progress_end(&prog);
    if (ndropped && !c->csv)
        printf("# dropped %zu rows whose output the pattern does not move (below %g of the pads' "
               "scale), as a channel floor would\n", ndropped, RIG_CAR_QUIET);
    if (nunsettled) fprintf(stderr, "ridefrf rig: %zu test points did not settle\n", nunsettled);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}
