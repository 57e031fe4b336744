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

/* |X_db| at or below this prints "tie": the two band means agree to the
 * Simpson sums' rounding (1e-9 dB is a ratio of 2e-10). */
#define COMPARE_TIE_DB 1e-9

/* The command line. */
typedef struct {
    cli_common c;              /* -s (both sides), --format */
    const char *grid_spec, *outputs, *inputs, *speed_text, *paths[2];
    const char *only[2][CLI_MAX_SETS];   /* --a, --b */
    int nonly[2], table, help;
    double speed;
    rf_grid g;
} compare_args;

/* The two sides with their inputs and outputs. */
typedef struct {
    side sd[2];
    const char *in_names[COMPARE_MAX_IN], *role[CLI_MAX_OUT];
    char in_buf[256];
    size_t nout, nin;
} compare_job;

static int parse_args(int argc, char **argv, compare_args *o)
{
    cli_args a = {argc, 1, argv, "compare"};
    const char *v;
    int r;
    while (a.i < argc) {
        const char *arg = argv[a.i];
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { o->help = 1; return 0; }
        if (arg[0] != '-' || arg[1] == '\0') {
            if (o->paths[1])
                return cli_fail("compare", "unexpected argument '%s' (the models are '%s' "
                                "and '%s')", arg, o->paths[0], o->paths[1]);
            o->paths[o->paths[0] ? 1 : 0] = arg;
            a.i++;
            continue;
        }
        if ((r = cli_opt(&a, "--a", 1, &v)) != 0 || (r = cli_opt(&a, "--b", 1, &v)) != 0) {
            int which = strncmp(arg, "--b", 3) == 0;
            if (r < 0) return CLI_EXIT_USAGE;
            if (o->nonly[which] >= CLI_MAX_SETS)
                return cli_fail("compare", "at most %d --%s options", CLI_MAX_SETS,
                                which ? "b" : "a");
            o->only[which][o->nonly[which]++] = v;
            continue;
        }
        if ((r = cli_opt(&a, "--table", 0, &v)) > 0) { o->table = 1; continue; }
        if ((r = cli_opt(&a, "--grid", 1, &o->grid_spec)) ||
            (r = cli_opt(&a, "--outputs", 1, &o->outputs)) ||
            (r = cli_opt(&a, "--inputs", 1, &o->inputs)) ||
            (r = cli_opt(&a, "--speed", 1, &o->speed_text)) ||
            (r = cli_common_arg(&a, &o->c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, compare_opts);
    }
    return 0;
}

static int check_args(compare_args *o)
{
    char err[256];
    if (rf_grid_parse(o->grid_spec, &o->g, err, sizeof err) != RF_OK)
        return cli_fail("compare", "%s", err);
    if (o->speed_text &&
        !(cli_number(o->speed_text, &o->speed) && o->speed > 0 && cli_speed_ok(o->speed)))
        return cli_fail("compare", "--speed '%s': must be a number > 0 (m/s), from %g to %g",
                        o->speed_text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
    if (o->c.csv && !o->table) return cli_fail("compare", "--format csv needs --table");
    if (!o->paths[0])
        return cli_fail("compare", "no MODEL file given (see ridefrf compare --help)");
    return 0;
}

/* -s: a key given once applies to both sides; twice, first A then B. Then
 * --a and --b. */
static int assign_sets(const compare_args *o, side *sd)
{
    int i, j, r;
    for (i = 0; i < 2; i++) {
        sd[i].c.model_path = o->paths[i] ? o->paths[i] : o->paths[0];
        sd[i].c.csv = o->c.csv;
    }
    for (i = 0; i < o->c.nsets; i++) {
        int count = 0, rank = 0;
        for (j = 0; j < o->c.nsets; j++)
            if (same_key(o->c.sets[i], o->c.sets[j])) {
                if (j < i) rank++;
                count++;
            }
        if (count > 2) {
            const char *kk;
            size_t n = key_len(o->c.sets[i], &kk);
            return cli_fail("compare", "-s %.*s given %d times: compare takes one setting "
                            "for A and one for B", (int)n, kk, count);
        }
        if (count == 1 || rank == 0)
            if ((r = add_set(&sd[0], o->c.sets[i])) != 0) return r;
        if (count == 1 || rank == 1)
            if ((r = add_set(&sd[1], o->c.sets[i])) != 0) return r;
    }
    for (i = 0; i < 2; i++)
        for (j = 0; j < o->nonly[i]; j++)
            if ((r = add_set(&sd[i], o->only[i][j])) != 0) return r;
    return 0;
}

static int load_sides(side *sd)
{
    int i, r;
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
    return 0;
}

/* Split the --inputs list into j->in_names (in j->in_buf). */
static int split_inputs(compare_job *j, const char *inputs)
{
    if (strlen(inputs) >= sizeof j->in_buf)
        return cli_fail("compare", "--inputs: list too long");
    strcpy(j->in_buf, inputs);
    for (char *p = j->in_buf; *p;) {
        size_t len = strcspn(p, ",");
        if (len == 0) return cli_fail("compare", "--inputs '%s': empty name", inputs);
        if (j->nin >= COMPARE_MAX_IN)
            return cli_fail("compare", "--inputs: at most %d inputs", COMPARE_MAX_IN);
        j->in_names[j->nin++] = p;
        p += len;
        if (*p == ',') {
            *p++ = '\0';
            if (!*p) return cli_fail("compare", "--inputs '%s': trailing comma", inputs);
        }
    }
    return 0;
}

/* Outputs (with their roles), inputs and an FRF workspace on each side. */
static int build_io(const compare_args *o, compare_job *j)
{
    const char *outputs = o->outputs ? o->outputs : default_outputs(j->sd[0].m.kind);
    const char *inputs = o->inputs ? o->inputs
                                   : default_inputs(j->sd[0].m.kind, o->speed_text != NULL);
    size_t nout_b = 0, k;
    int i, r;
    if ((r = cli_parse_outputs("compare", &j->sd[0].s, outputs, j->sd[0].out, &j->nout,
                               CLI_MAX_OUT)) ||
        (r = cli_parse_outputs("compare", &j->sd[1].s, outputs, j->sd[1].out, &nout_b,
                               CLI_MAX_OUT)))
        return r;
    for (k = 0; k < j->nout; k++)
        j->role[k] = o->outputs ? j->sd[0].out[k].name
                     : k == 0 ? "comfort" : k == 1 ? "travel" : "road_holding";
    if ((r = split_inputs(j, inputs)) != 0) return r;
    for (i = 0; i < 2; i++)
        for (k = 0; k < j->nin; k++)
            if ((r = cli_input("compare", &j->sd[i].m, &j->sd[i].s, j->in_names[k],
                               o->speed_text ? o->speed : 0, &j->sd[i].in[k])) != 0)
                return r;
    for (i = 0; i < 2; i++)
        if (!(j->sd[i].w = rf_frf_alloc(&j->sd[i].s))) {
            if (i) rf_frf_free(j->sd[0].w);
            return cli_fail("compare", "out of memory");
        }
    return 0;
}

static void print_header(const compare_args *o, const compare_job *j)
{
    size_t k;
    printf("# ridefrf %s compare%s\n", RIDEFRF_VERSION_STRING, o->table ? " --table" : "");
    describe_side("A", &j->sd[0]);
    describe_side("B", &j->sd[1]);
    printf("# grid: %s\n# outputs:", o->grid_spec);
    for (k = 0; k < j->nout; k++)
        printf(" %s = %s%s", j->role[k], j->sd[0].out[k].name, k + 1 < j->nout ? "," : "\n");
    printf("# inputs:");
    for (k = 0; k < j->nin; k++)
        printf(" %s (%s)%s", j->in_names[k],
               j->sd[0].in[k].force_dof >= 0 ? "unit force, outputs per N or N m"
                                             : "road displacement, outputs per m",
               k + 1 < j->nin ? "," : "\n");
}

/* The column names of input k's block of the envelope table. */
static void print_table_columns(const compare_job *j, size_t k, int csv)
{
    size_t q;
    if (csv && k == 0) {
        fputs("input,f_hz", stdout);
        for (q = 0; q < j->nout; q++)
            printf(",%s_A_mag,%s_B_mag,%s_env_mag,%s_best", j->role[q], j->role[q],
                   j->role[q], j->role[q]);
        fputc('\n', stdout);
    }
    if (!csv) {
        if (k) fputs("\n\n", stdout);
        printf("# input: %s\n# f_hz", j->in_names[k]);
        for (q = 0; q < j->nout; q++)
            printf(" %s_A_mag %s_B_mag %s_env_mag %s_best", j->role[q], j->role[q],
                   j->role[q], j->role[q]);
        fputc('\n', stdout);
    }
}

/* --table: per input, |H_A|, |H_B|, their minimum and which gives it. */
static void print_table(const compare_args *o, const compare_job *j)
{
    const side *sd = j->sd;
    int csv = o->c.csv;
    size_t k, q;
    if (!csv)
        printf("# X_env_mag = min(|H_A|, |H_B|): an ideal switch between A and B; "
               "X_best = the setting that gives it (A on a tie)\n"
               "# one block per input, separated by two blank lines (gnuplot index)\n");
    for (k = 0; k < j->nin; k++) {
        print_table_columns(j, k, csv);
        for (size_t n = 0; n < o->g.n; n++) {
            double f = rf_grid_at(&o->g, n);
            double complex ha[CLI_MAX_OUT], hb[CLI_MAX_OUT];
            rf_frf_eval(sd[0].w, &sd[0].in[k], sd[0].out, j->nout, f, ha);
            rf_frf_eval(sd[1].w, &sd[1].in[k], sd[1].out, j->nout, f, hb);
            if (csv) printf("%s,", j->in_names[k]);
            cli_put_num(stdout, f, csv, 1);
            for (q = 0; q < j->nout; q++) {
                double ma = cabs(ha[q]), mb = cabs(hb[q]);
                int best = mb < ma;
                cli_put_num(stdout, ma, csv, 0);
                cli_put_num(stdout, mb, csv, 0);
                cli_put_num(stdout, best ? mb : ma, csv, 0);
                printf("%s%s", csv ? "," : " ", ab(best));
            }
            fputc('\n', stdout);
        }
    }
}

/* The crossovers of input k and output q. */
static void print_crossings(const compare_job *j, const rf_grid *g, size_t k, size_t q)
{
    rf_compare_side xa = {j->sd[0].w, &j->sd[0].in[k], &j->sd[0].out[q]};
    rf_compare_side xb = {j->sd[1].w, &j->sd[1].in[k], &j->sd[1].out[q]};
    rf_compare_cross cr[COMPARE_MAX_CROSS];
    const char *in = j->in_names[k], *out = j->role[q];
    size_t nc = 0, t;
    int first = -1;
    rf_compare_crossings(&xa, &xb, g, cr, COMPARE_MAX_CROSS, &nc, &first);
    for (t = 0; t < nc && t < COMPARE_MAX_CROSS; t++) {
        printf("%s %s ", in, out);
        cli_put_num(stdout, cr[t].f_hz, 0, 1);
        printf(" %s %s\n", ab(cr[t].below), ab(!cr[t].below));
    }
    if (nc > COMPARE_MAX_CROSS)
        printf("# %s %s: %zu more crossovers not shown\n", in, out, nc - COMPARE_MAX_CROSS);
    if (nc == 0 && first < 0)
        printf("# %s %s: no crossover, A and B tie everywhere on the grid\n", in, out);
    else if (nc == 0)
        printf("# %s %s: no crossover, %s smaller everywhere on the grid\n", in, out,
               ab(first));
}

/* One row of the regions table: input k, region rg within the edges e. */
static void print_region(const compare_job *j, size_t k, size_t rg, const double *e)
{
    double lo = e[rg] > e[0] ? e[rg] : e[0];
    double hi = e[rg + 1] < e[4] ? e[rg + 1] : e[4];
    size_t q;
    printf("%s %s ", j->in_names[k], rf_compare_region_name(rg));
    cli_put_num(stdout, lo, 0, 1);
    cli_put_num(stdout, hi, 0, 0);
    for (q = 0; q < j->nout; q++) {
        rf_compare_side xa = {j->sd[0].w, &j->sd[0].in[k], &j->sd[0].out[q]};
        rf_compare_side xb = {j->sd[1].w, &j->sd[1].in[k], &j->sd[1].out[q]};
        double db = rf_compare_band_db(&xa, &xb, lo, hi);
        if (!isfinite(db)) printf(" -");
        else printf(" %s", fabs(db) <= COMPARE_TIE_DB ? "tie" : ab(db > 0));
        cli_put_num(stdout, db, 0, 0);
    }
    fputc('\n', stdout);
}

/* The report: crossovers, then the regions of the dual-damping paper. */
static void print_report(const compare_args *o, const compare_job *j)
{
    double fb = sqrt(j->sd[0].body.fn_hz * j->sd[1].body.fn_hz);
    double fw = sqrt(j->sd[0].hop.fn_hz * j->sd[1].hop.fn_hz);
    double e[RF_COMPARE_NREGION + 1];
    size_t k, q;
    printf("#\n# Crossovers: |H_A| = |H_B| at f_hz; below/above = the setting with the "
           "smaller |H| just below and just above f_hz\n# input output f_hz below above\n");
    for (k = 0; k < j->nin; k++)
        for (q = 0; q < j->nout; q++) print_crossings(j, &o->g, k, q);
    int regions_ok = rf_compare_regions(&o->g, fb, fw, e);
    printf("\n\n# Regions (dual-damping paper 2011, sect. 4.3), edges from the modes: fb = %.6g Hz, "
           "fw = %.6g Hz (geometric means of A and B)\n", fb, fw);
    if (!regions_ok) {
        printf("# regions not available: no oscillatory body and wheel-hop modes "
               "half an octave apart\n");
        return;
    }
    printf("# winner = the setting with the smaller mean |H|^2 over the band "
           "(log-frequency axis); X_db = 10 log10(ms_A/ms_B), negative when A is "
           "smaller\n# input region f_lo_hz f_hi_hz");
    for (q = 0; q < j->nout; q++) printf(" %s %s_db", j->role[q], j->role[q]);
    fputc('\n', stdout);
    for (k = 0; k < j->nin; k++)
        for (size_t rg = 0; rg < RF_COMPARE_NREGION; rg++) print_region(j, k, rg, e);
}

int cli_compare(int argc, char **argv)
{
    static compare_args o;
    static compare_job j;
    static char buf[1 << 16];
    int r;
    memset(&o, 0, sizeof o);
    memset(&j, 0, sizeof j);
    o.grid_spec = "log:0.1:100:4000";
    if ((r = parse_args(argc, argv, &o)) != 0) return r;
    if (o.help) { compare_help(); return 0; }
    if ((r = check_args(&o)) || (r = assign_sets(&o, j.sd)) || (r = load_sides(j.sd)) ||
        (r = build_io(&o, &j)))
        return r;
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    if (!o.c.csv) print_header(&o, &j);
    if (o.table) print_table(&o, &j);
    else print_report(&o, &j);
    rf_frf_free(j.sd[0].w);
    rf_frf_free(j.sd[1].w);
    if (fflush(stdout) != 0) return cli_fail("compare", "write error on stdout");
    return 0;
}
