/* ridefrf rig — the four-poster rig for half and full cars: stepped sines on
 * pad patterns, with effects at single corners, written as a four-poster
 * MEASURED table (doc/interface.md §10, §11.1). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rig_cli.h"
#include "ridefrf/grid.h"
#include "ridefrf/measured.h"
#include "ridefrf/rig_car.h"
#include "ridefrf/rig_signal.h"
#include "ridefrf/text.h"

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

int cli_rig_car(const cli_common *c, const rf_model *model, const cli_rig_args *a)
{
    static double amps[CLI_RIG_MAX_LIST], flist[CLI_RIG_MAX_LIST];
    rf_model m = *model;
    rf_system s;
    rf_corner_effect fx[RF_RIG_CAR_MAX_EFFECTS];
    size_t nfx = 0, nf = 0, namps = 0, i, j, q, ni, no, nsys, ndropped = 0, nunsettled = 0;
    int inputs[RF_PAD_COUNT], outs[RF_MAX_OUTPUT], r, n;
    double noise_rel = 0, noise_ph = 0;
    unsigned long long seed = 1;
    rf_rig_harmonics *res;
    rf_grid g;
    char err[512];
    rf_rng gen;
    int full = m.kind == RF_FULL;
    const char *outputs = a->outputs ? a->outputs
        : full ? "z_acc,pitch_acc,roll_acc,zu_fl_acc,zu_rr_acc,travel_fl,travel_fr,travel_rl,travel_rr"
               : "z_acc,pitch_acc,zu_f_acc,zu_r_acc,travel_f,travel_r";
    const char *ins = a->inputs ? a->inputs : full ? "heave,pitch,roll,warp" : "heave,pitch";

    if (rf_system_assemble(&m, &s) != RF_OK) return cli_fail("rig", "%s: cannot assemble", c->model_path);
    for (i = 0; i < a->neffects; i++)
        if ((r = parse_effect(a->effects[i], &s, &m, fx, &nfx)) != 0) return r;
    if (rf_model_validate(&m, c->model_path, err, sizeof err) != RF_OK)
        return cli_fail("rig", "%s (after --effect)", err);
    if (rf_system_assemble(&m, &s) != RF_OK) return cli_fail("rig", "%s: cannot assemble", c->model_path);
    if (a->grid && a->freqs) return cli_fail("rig", "give --grid or --freqs, not both");
    if (a->freqs) {
        if ((r = cli_rig_list("rig", "--freqs", a->freqs, flist, &nf, CLI_RIG_MAX_LIST, 1)) != 0) return r;
    } else {
        if (rf_grid_parse(a->grid ? a->grid : "log:0.5:20:30", &g, err, sizeof err) != RF_OK)
            return cli_fail("rig", "%s", err);
        if (g.n > CLI_RIG_MAX_LIST) return cli_fail("rig", "--grid: at most %d frequencies", CLI_RIG_MAX_LIST);
        nf = g.n;
        for (i = 0; i < nf; i++) flist[i] = rf_grid_at(&g, i);
    }
    for (i = 0; i < nf; i++)
        if (!(flist[i] >= RF_RIG_F_MIN_HZ && flist[i] <= RF_RIG_F_MAX_HZ))
            return cli_fail("rig", "frequency %.12g Hz outside the rig's range %g to %g Hz",
                            flist[i], RF_RIG_F_MIN_HZ, RF_RIG_F_MAX_HZ);
    if ((r = cli_rig_list("rig", "--amps", a->amps ? a->amps : "0.003,0.006", amps, &namps,
                          CLI_RIG_MAX_LIST, 1)) != 0)
        return r;
    if ((n = parse_names("--inputs", ins, &s, 1, inputs, RF_PAD_COUNT)) < 0) return CLI_EXIT_USAGE;
    ni = (size_t)n;
    if ((n = parse_names("--outputs", outputs, &s, 0, outs, RF_MAX_OUTPUT)) < 0) return CLI_EXIT_USAGE;
    no = (size_t)n;
    if (a->noise) {
        double nv[2];
        size_t nn;
        if ((r = cli_rig_list("rig", "--noise", a->noise, nv, &nn, 2, 0)) != 0) return r;
        noise_rel = nv[0];
        noise_ph = nn > 1 ? nv[1] : 0;
        if (!(noise_rel >= 0 && noise_ph >= 0))
            return cli_fail("rig", "--noise '%s': REL and PHASE_DEG must be >= 0", a->noise);
    }
    if (a->seed) {
        char *end;
        if (a->seed[0] == '-' || !(seed = strtoull(a->seed, &end, 10), *end == '\0' && end != a->seed))
            return cli_fail("rig", "--seed '%s': must be a non-negative integer", a->seed);
    }
    nsys = rf_system_output_count(&s);
    res = malloc(nf * nsys * sizeof *res);
    if (!res) return cli_fail("rig", "out of memory");
    gen = rf_rng_init(seed);
    if (!c->csv) {
        printf("# ridefrf %s rig\n", RIDEFRF_VERSION_STRING);
        printf("# virtual four-poster rig: every wheel pad driven with amplitude road_amp_m in the "
               "pattern `input`, zr_w = sign_w road_amp_m sin(2 pi f t)\n");
        printf("# (heave + + + +, pitch + + - -, roll + - + -, warp + - - + for fl fr rl rr; half "
               "car: heave + +, pitch + -; a wheel alone)\n");
        printf("# model: %s (%s car)\n", c->model_path, rf_model_kind_name(m.kind));
        for (i = 0; i < (size_t)c->nsets; i++) printf("# override: %s\n", c->sets[i]);
        printf("# truth:");
        for (i = 0; i < a->neffects; i++) printf(" %s", a->effects[i]);
        printf("%s\n", a->neffects ? "" : " the linear model");
        printf("# amps:");
        for (i = 0; i < namps; i++) printf("%s%.12g", i ? "," : " ", amps[i]);
        printf(" m; frequencies: %s%s\n", a->freqs ? a->freqs : a->grid ? a->grid : "log:0.5:20:30",
               a->freqs ? " Hz" : "");
        if (a->noise)
            printf("# noise: amp*(1 + %.12g N(0,1)), phase + %.12g deg N(0,1); mean + 0.1%% amp "
                   "N(0,1), h2/h3 with a complex noise floor of 0.1%% amp; seed %llu\n", noise_rel,
                   noise_ph, seed);
        else
            printf("# noise: none\n");
        printf("# integrator: RK4 with located stick-slip and kink events; DFT over whole cycles "
               "at steady state (src/rig/rig_car.c)\n");
        printf("# amp: fundamental amplitude (SI units of the output; tire_force dynamic); "
               "phase_deg: relative to the fl (half car: f) pad, or to the wheel driven alone\n");
        printf("# f_hz input road_amp_m output amp phase_deg mean h2_amp h3_amp\n");
    } else {
        printf("f_hz,input,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp\n");
    }
    for (j = 0; j < namps; j++)
        for (i = 0; i < ni; i++) {
            double sign[RF_MAX_WHEEL];
            size_t k;
            rf_pad_signs(&s, inputs[i], sign);
            for (k = 0; k < nf; k++) {
                rf_status st = rf_rig_car_point(&m, fx, nfx, NULL, flist[k], amps[j], sign,
                                                &res[k * nsys]);
                if (st == RF_ENOCONV) {
                    fprintf(stderr, "ridefrf rig: warning: f = %.12g Hz, A = %.12g m, input %s did "
                            "not settle to a periodic response; its rows report the last cycles\n",
                            flist[k], amps[j], rf_pad_name(&s, inputs[i]));
                    nunsettled++;
                    st = RF_OK;
                }
                if (st != RF_OK) {
                    fflush(stdout);
                    fprintf(stderr, "ridefrf rig: f = %.12g Hz, A = %.12g m: %s\n", flist[k],
                            amps[j], rf_strerror(st));
                    free(res);
                    return CLI_EXIT_USAGE;
                }
            }
            for (q = 0; q < no; q++) {
                rf_output o;
                rf_system_output(&s, (size_t)outs[q], &o);
                for (k = 0; k < nf; k++) {
                    rf_rig_harmonics h = res[k * nsys + (size_t)outs[q]];
                    double w = 2 * 3.14159265358979323846 * flist[k];
                    double scale = amps[j] * (o.deriv == 2 ? w * w : 1) *
                                   (strncmp(o.name, "tire_force", 10) == 0
                                        ? fmax(m.v[RF_K_KTF], m.v[RF_K_KTR]) : 1);
                    if (!(h.amp > RIG_CAR_QUIET * scale)) {
                        ndropped++;
                        continue;
                    }
                    if (a->noise) rf_rig_noise_harmonics(&gen, &h, noise_rel, noise_ph);
                    cli_put_num(stdout, flist[k], c->csv, 1);
                    printf(c->csv ? ",%s" : " %s", rf_pad_name(&s, inputs[i]));
                    cli_put_num(stdout, amps[j], c->csv, 0);
                    printf(c->csv ? ",%s" : " %s", o.name);
                    cli_put_num(stdout, h.amp, c->csv, 0);
                    cli_put_num(stdout, h.phase_deg, c->csv, 0);
                    cli_put_num(stdout, h.mean, c->csv, 0);
                    cli_put_num(stdout, h.h2_amp, c->csv, 0);
                    cli_put_num(stdout, h.h3_amp, c->csv, 0);
                    putchar('\n');
                }
            }
        }
    if (ndropped && !c->csv)
        printf("# dropped %zu rows whose output the pattern does not move (below %g of the pads' "
               "scale), as a channel floor would\n", ndropped, RIG_CAR_QUIET);
    if (nunsettled) fprintf(stderr, "ridefrf rig: %zu test points did not settle\n", nunsettled);
    free(res);
    if (fflush(stdout) != 0) return cli_fail("rig", "write error on stdout");
    return 0;
}
