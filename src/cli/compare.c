/* ridefrf compare — two settings (soft/hard) output by output: crossovers,
 * the envelope of the better one, and the four frequency regions of
 * the dual-damping paper (ASAT-14 2011, sect. 4.3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "ridefrf/compare.h"
#include "ridefrf/frf.h"
#include "ridefrf/grid.h"
#include "ridefrf/modal.h"
#include "ridefrf/sweep.h"

#define COMPARE_MAX_IN 8
/* Crossovers kept per output and input; more are counted and reported. */
#define COMPARE_MAX_CROSS 64

static const char *const compare_opts[] = {"--a", "--b", "--outputs", "--inputs", "--speed",
                                           "--grid", "--table", "--format", "--help", NULL};

static void compare_help(void)
{
    printf("usage: ridefrf compare MODEL -s KEY=A -s KEY=B [options]\n"
           "       ridefrf compare MODEL --a KEY=A --b KEY=B [options]\n"
           "       ridefrf compare MODEL_A MODEL_B [options]\n\n"
           "Compares two settings A and B of a vehicle (e.g. a soft and a hard damper).\n"
           "  -s key=value     applies to both; a key given twice is the A setting\n"
           "                   (first) and the B setting (second)\n"
           "  --a key=value    applies to A only; --b key=value to B only (repeatable)\n"
           "  --outputs a,b,c  default: body acceleration, suspension travel and tire\n"
           "                   force (comfort, travel, road holding; front or front-left\n"
           "                   corner on half and full cars)\n"
           "  --inputs a,b,c   default: road, force on the wheel, force on the body\n"
           "                   (half/full cars: road needs --speed, else the front wheel)\n"
           "  --speed V        m/s, for --inputs road on half and full cars\n"
           "  --grid SPEC      bracketing grid (default log:0.1:100:4000)\n"
           "  --table          print the envelope instead of the report: per input a\n"
           "                   block with |H_A|, |H_B|, min of the two (an ideal switch\n"
           "                   between A and B) and which one gives it\n"
           "  --format table|csv  (csv with --table only)\n\n"
           "Report: every crossover f where |H_A| = |H_B| (bracketed on the grid,\n"
           "refined by bisection), with the better setting below and above it; then\n"
           "the regions of the dual-damping paper (ASAT-14 2011, sect. 4.3):\n"
           "below_body (fmin..fb), between (fb..fw/sqrt2),\n"
           "wheel_hop (fw/sqrt2..fw*sqrt2), above (fw*sqrt2..fmax), fb and fw the\n"
           "body and wheel-hop natural frequencies (geometric mean of A and B), with\n"
           "the winner per output: the smaller mean |H|^2 over the band on a\n"
           "log-frequency axis, and 10 log10(msA/msB) in dB.\n\n"
           "Limits: grid N from 2 to 1e8, at most %d inputs, --speed from 0.001 to\n"
           "1000 m/s; numerics as ridefrf frf --help.\n", COMPARE_MAX_IN);
}

typedef struct {
    cli_common c;          /* path and the -s list of this side */
    rf_model m;
    rf_system s;
    rf_mode body, hop;
    rf_frf *w;
    rf_input in[COMPARE_MAX_IN];
    rf_output out[CLI_MAX_OUT];
} side;

/* Length of the key of a key=value assignment, spaces trimmed. */
static size_t key_len(const char *a, const char **start)
{
    size_t n;
    while (*a == ' ' || *a == '\t') a++;
    n = strcspn(a, "=");
    while (n > 0 && (a[n - 1] == ' ' || a[n - 1] == '\t')) n--;
    *start = a;
    return n;
}

static int same_key(const char *x, const char *y)
{
    const char *kx, *ky;
    size_t nx = key_len(x, &kx), ny = key_len(y, &ky);
    return nx == ny && memcmp(kx, ky, nx) == 0;
}

static int add_set(side *sd, const char *set)
{
    if (sd->c.nsets >= CLI_MAX_SETS)
        return cli_fail("compare", "at most %d settings per side", CLI_MAX_SETS);
    sd->c.sets[sd->c.nsets++] = set;
    return 0;
}

static void describe_side(const char *label, const side *sd)
{
    int i;
    printf("# %s: %s (%s car)", label, sd->c.model_path, rf_model_kind_name(sd->m.kind));
    for (i = 0; i < sd->c.nsets; i++) printf("%s %s", i ? "," : ";", sd->c.sets[i]);
    printf("\n# modes %s: body %.6g Hz (zeta %.4g), wheel hop %.6g Hz (zeta %.4g)\n", label,
           sd->body.fn_hz, sd->body.zeta, sd->hop.fn_hz, sd->hop.zeta);
}

/* Default inputs and outputs, per model kind. */
static const char *default_inputs(rf_model_kind k, int have_speed)
{
    if (k == RF_QUARTER) return "road,force:zu,force:zs";
    if (k == RF_HALF) return have_speed ? "road,force:zu_f,force:z" : "f,force:zu_f,force:z";
    return have_speed ? "road,force:zu_fl,force:z" : "fl,force:zu_fl,force:z";
}

static const char *default_outputs(rf_model_kind k)
{
    if (k == RF_QUARTER) return "zs_acc,travel,tire_force";
    if (k == RF_HALF) return "z_acc,travel_f,tire_force_f";
    return "z_acc,travel_fl,tire_force_fl";
}

static int models_equal(const rf_model *x, const rf_model *y)
{
    int k;
    if (x->kind != y->kind) return 0;
    for (k = 0; k < RF_KEY_COUNT; k++)
        if (rf_model_key_valid(x->kind, (rf_key)k) && x->v[k] != y->v[k]) return 0;
    return 1;
}

static const char *ab(int which) { return which ? "B" : "A"; }

int cli_compare(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "compare"};
    cli_common c = {0};
    const char *grid_spec = "log:0.1:100:4000", *outputs = NULL, *inputs = NULL,
               *speed_text = NULL, *v, *paths[2] = {NULL, NULL}, *only[2][CLI_MAX_SETS];
    const char *in_names[COMPARE_MAX_IN], *role[CLI_MAX_OUT];
    char in_buf[256], err[256];
    int nonly[2] = {0, 0}, table = 0, r, i, j, defaults_out;
    double speed = 0;
    static side sd[2];
    rf_grid g;
    size_t nout = 0, nout_b = 0, nin = 0, k, q;

    while (a.i < argc) {
        const char *arg = argv[a.i];
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { compare_help(); return 0; }
        if (arg[0] != '-' || arg[1] == '\0') {
            if (paths[1])
                return cli_fail("compare", "unexpected argument '%s' (the models are '%s' "
                                "and '%s')", arg, paths[0], paths[1]);
            paths[paths[0] ? 1 : 0] = arg;
            a.i++;
            continue;
        }
        if ((r = cli_opt(&a, "--a", 1, &v)) != 0 || (r = cli_opt(&a, "--b", 1, &v)) != 0) {
            int which = strncmp(arg, "--b", 3) == 0;
            if (r < 0) return CLI_EXIT_USAGE;
            if (nonly[which] >= CLI_MAX_SETS)
                return cli_fail("compare", "at most %d --%s options", CLI_MAX_SETS,
                                which ? "b" : "a");
            only[which][nonly[which]++] = v;
            continue;
        }
        if ((r = cli_opt(&a, "--table", 0, &v)) > 0) { table = 1; continue; }
        if ((r = cli_opt(&a, "--grid", 1, &grid_spec)) ||
            (r = cli_opt(&a, "--outputs", 1, &outputs)) ||
            (r = cli_opt(&a, "--inputs", 1, &inputs)) ||
            (r = cli_opt(&a, "--speed", 1, &speed_text)) ||
            (r = cli_common_arg(&a, &c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, compare_opts);
    }
    if (rf_grid_parse(grid_spec, &g, err, sizeof err) != RF_OK)
        return cli_fail("compare", "%s", err);
    if (speed_text && !(cli_number(speed_text, &speed) && speed > 0 && cli_speed_ok(speed)))
        return cli_fail("compare", "--speed '%s': must be a number > 0 (m/s), from %g to %g",
                        speed_text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
    if (c.csv && !table) return cli_fail("compare", "--format csv needs --table");
    if (!paths[0]) return cli_fail("compare", "no MODEL file given (see ridefrf compare --help)");

    /* -s: a key given once applies to both sides; twice, first A then B */
    memset(sd, 0, sizeof sd);
    for (i = 0; i < 2; i++) {
        sd[i].c.model_path = paths[i] ? paths[i] : paths[0];
        sd[i].c.csv = c.csv;
    }
    for (i = 0; i < c.nsets; i++) {
        int count = 0, rank = 0;
        for (j = 0; j < c.nsets; j++)
            if (same_key(c.sets[i], c.sets[j])) {
                if (j < i) rank++;
                count++;
            }
        if (count > 2) {
            const char *kk;
            size_t n = key_len(c.sets[i], &kk);
            return cli_fail("compare", "-s %.*s given %d times: compare takes one setting "
                            "for A and one for B", (int)n, kk, count);
        }
        if (count == 1 || rank == 0)
            if ((r = add_set(&sd[0], c.sets[i])) != 0) return r;
        if (count == 1 || rank == 1)
            if ((r = add_set(&sd[1], c.sets[i])) != 0) return r;
    }
    for (i = 0; i < 2; i++)
        for (j = 0; j < nonly[i]; j++)
            if ((r = add_set(&sd[i], only[i][j])) != 0) return r;
    for (i = 0; i < 2; i++) {
        if ((r = cli_load("compare", &sd[i].c, &sd[i].m, &sd[i].s)) != 0) return r;
        if (rf_sweep_modes(&sd[i].s, &sd[i].body, &sd[i].hop) != RF_OK)
            return cli_fail("compare", "modal analysis of setting %s failed", ab(i));
    }
    if (sd[0].m.kind != sd[1].m.kind)
        return cli_fail("compare", "A is a %s model and B a %s model: compare settings of "
                        "one kind", rf_model_kind_name(sd[0].m.kind),
                        rf_model_kind_name(sd[1].m.kind));
    if (models_equal(&sd[0].m, &sd[1].m))
        return cli_fail("compare", "settings A and B are identical (give -s KEY=A -s KEY=B, "
                        "--a/--b, or two models)");

    defaults_out = outputs == NULL;
    if (!outputs) outputs = default_outputs(sd[0].m.kind);
    if (!inputs) inputs = default_inputs(sd[0].m.kind, speed_text != NULL);
    if ((r = cli_parse_outputs("compare", &sd[0].s, outputs, sd[0].out, &nout, CLI_MAX_OUT)) ||
        (r = cli_parse_outputs("compare", &sd[1].s, outputs, sd[1].out, &nout_b, CLI_MAX_OUT)))
        return r;
    for (k = 0; k < nout; k++)
        role[k] = !defaults_out ? sd[0].out[k].name
                  : k == 0 ? "comfort" : k == 1 ? "travel" : "road_holding";
    if (strlen(inputs) >= sizeof in_buf) return cli_fail("compare", "--inputs: list too long");
    strcpy(in_buf, inputs);
    for (char *p = in_buf; *p;) {
        size_t len = strcspn(p, ",");
        if (len == 0) return cli_fail("compare", "--inputs '%s': empty name", inputs);
        if (nin >= COMPARE_MAX_IN)
            return cli_fail("compare", "--inputs: at most %d inputs", COMPARE_MAX_IN);
        in_names[nin++] = p;
        p += len;
        if (*p == ',') {
            *p++ = '\0';
            if (!*p) return cli_fail("compare", "--inputs '%s': trailing comma", inputs);
        }
    }
    for (i = 0; i < 2; i++)
        for (k = 0; k < nin; k++)
            if ((r = cli_input("compare", &sd[i].m, &sd[i].s, in_names[k],
                               speed_text ? speed : 0, &sd[i].in[k])) != 0)
                return r;
    for (i = 0; i < 2; i++)
        if (!(sd[i].w = rf_frf_alloc(&sd[i].s))) {
            if (i) rf_frf_free(sd[0].w);
            return cli_fail("compare", "out of memory");
        }

    static char buf[1 << 16];
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    if (!c.csv) {
        printf("# ridefrf %s compare%s\n", RIDEFRF_VERSION_STRING, table ? " --table" : "");
        describe_side("A", &sd[0]);
        describe_side("B", &sd[1]);
        printf("# grid: %s\n# outputs:", grid_spec);
        for (k = 0; k < nout; k++)
            printf(" %s = %s%s", role[k], sd[0].out[k].name, k + 1 < nout ? "," : "\n");
        printf("# inputs:");
        for (k = 0; k < nin; k++)
            printf(" %s (%s)%s", in_names[k],
                   sd[0].in[k].force_dof >= 0 ? "unit force, outputs per N or N m"
                                              : "road displacement, outputs per m",
                   k + 1 < nin ? "," : "\n");
    }

    if (table) {
        if (!c.csv)
            printf("# X_env_mag = min(|H_A|, |H_B|): an ideal switch between A and B; "
                   "X_best = the setting that gives it (A on a tie)\n"
                   "# one block per input, separated by two blank lines (gnuplot index)\n");
        for (k = 0; k < nin; k++) {
            if (c.csv && k == 0) {
                fputs("input,f_hz", stdout);
                for (q = 0; q < nout; q++)
                    printf(",%s_A_mag,%s_B_mag,%s_env_mag,%s_best", role[q], role[q],
                           role[q], role[q]);
                fputc('\n', stdout);
            }
            if (!c.csv) {
                if (k) fputs("\n\n", stdout);
                printf("# input: %s\n# f_hz", in_names[k]);
                for (q = 0; q < nout; q++)
                    printf(" %s_A_mag %s_B_mag %s_env_mag %s_best", role[q], role[q],
                           role[q], role[q]);
                fputc('\n', stdout);
            }
            for (size_t n = 0; n < g.n; n++) {
                double f = rf_grid_at(&g, n);
                double complex ha[CLI_MAX_OUT], hb[CLI_MAX_OUT];
                rf_frf_eval(sd[0].w, &sd[0].in[k], sd[0].out, nout, f, ha);
                rf_frf_eval(sd[1].w, &sd[1].in[k], sd[1].out, nout, f, hb);
                if (c.csv) printf("%s,", in_names[k]);
                cli_put_num(stdout, f, c.csv, 1);
                for (q = 0; q < nout; q++) {
                    double ma = cabs(ha[q]), mb = cabs(hb[q]);
                    int best = mb < ma;
                    cli_put_num(stdout, ma, c.csv, 0);
                    cli_put_num(stdout, mb, c.csv, 0);
                    cli_put_num(stdout, best ? mb : ma, c.csv, 0);
                    printf("%s%s", c.csv ? "," : " ", ab(best));
                }
                fputc('\n', stdout);
            }
        }
    } else {
        double fb = sqrt(sd[0].body.fn_hz * sd[1].body.fn_hz);
        double fw = sqrt(sd[0].hop.fn_hz * sd[1].hop.fn_hz);
        double e[RF_COMPARE_NREGION + 1];
        int regions_ok;
        printf("#\n# Crossovers: |H_A| = |H_B| at f_hz; below/above = the setting with the "
               "smaller |H| just below and just above f_hz\n# input output f_hz below above\n");
        for (k = 0; k < nin; k++)
            for (q = 0; q < nout; q++) {
                rf_compare_side xa = {sd[0].w, &sd[0].in[k], &sd[0].out[q]};
                rf_compare_side xb = {sd[1].w, &sd[1].in[k], &sd[1].out[q]};
                rf_compare_cross cr[COMPARE_MAX_CROSS];
                size_t nc = 0, t;
                int first = -1;
                rf_compare_crossings(&xa, &xb, &g, cr, COMPARE_MAX_CROSS, &nc, &first);
                for (t = 0; t < nc && t < COMPARE_MAX_CROSS; t++) {
                    printf("%s %s ", in_names[k], role[q]);
                    cli_put_num(stdout, cr[t].f_hz, 0, 1);
                    printf(" %s %s\n", ab(cr[t].below), ab(!cr[t].below));
                }
                if (nc > COMPARE_MAX_CROSS)
                    printf("# %s %s: %zu more crossovers not shown\n", in_names[k], role[q],
                           nc - COMPARE_MAX_CROSS);
                if (nc == 0) {
                    if (first < 0)
                        printf("# %s %s: no crossover, A and B tie everywhere on the grid\n",
                               in_names[k], role[q]);
                    else
                        printf("# %s %s: no crossover, %s smaller everywhere on the grid\n",
                               in_names[k], role[q], ab(first));
                }
            }

        regions_ok = rf_compare_regions(&g, fb, fw, e);
        printf("\n\n# Regions (dual-damping paper 2011, sect. 4.3), edges from the modes: fb = %.6g Hz, "
               "fw = %.6g Hz (geometric means of A and B)\n", fb, fw);
        if (!regions_ok) {
            printf("# regions not available: no oscillatory body and wheel-hop modes "
                   "half an octave apart\n");
        } else {
            printf("# winner = the setting with the smaller mean |H|^2 over the band "
                   "(log-frequency axis); X_db = 10 log10(ms_A/ms_B), negative when A is "
                   "smaller\n# input region f_lo_hz f_hi_hz");
            for (q = 0; q < nout; q++) printf(" %s %s_db", role[q], role[q]);
            fputc('\n', stdout);
            for (k = 0; k < nin; k++)
                for (size_t rg = 0; rg < RF_COMPARE_NREGION; rg++) {
                    double lo = e[rg] > e[0] ? e[rg] : e[0];
                    double hi = e[rg + 1] < e[4] ? e[rg + 1] : e[4];
                    printf("%s %s ", in_names[k], rf_compare_region_name(rg));
                    cli_put_num(stdout, lo, 0, 1);
                    cli_put_num(stdout, hi, 0, 0);
                    for (q = 0; q < nout; q++) {
                        rf_compare_side xa = {sd[0].w, &sd[0].in[k], &sd[0].out[q]};
                        rf_compare_side xb = {sd[1].w, &sd[1].in[k], &sd[1].out[q]};
                        double db = rf_compare_band_db(&xa, &xb, lo, hi);
                        if (!isfinite(db)) printf(" -");
                        else printf(" %s", fabs(db) <= 1e-9 ? "tie" : ab(db > 0));
                        cli_put_num(stdout, db, 0, 0);
                    }
                    fputc('\n', stdout);
                }
        }
    }
    rf_frf_free(sd[0].w);
    rf_frf_free(sd[1].w);
    if (fflush(stdout) != 0) return cli_fail("compare", "write error on stdout");
    return 0;
}
