/* ridefrf sweep — frf tables (or one summary row) per parameter value. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"
#include "ridefrf/comfort.h"
#include "ridefrf/frf.h"
#include "ridefrf/grid.h"
#include "ridefrf/modal.h"
#include "ridefrf/parallel.h"
#include "ridefrf/road.h"
#include "ridefrf/sweep.h"

/* Show progress on a terminal when a shard evaluates at least this many
 * frequencies (about a second of work); below it progress is noise. */
#define SWEEP_PROGRESS_MIN_EVALS 2000000u

static const char *const sweep_opts[] = {"--param", "--log", "--grid", "--outputs",
                                         "--input", "--speed", "--format", "--summary",
                                         "--shard", "--road", "-j", "--help", "--at", NULL};

static void sweep_help(void)
{
    printf("usage: ridefrf sweep MODEL --param KEY=SPEC [--param KEY=SPEC] [options]\n\n"
           "The frf table of MODEL once per parameter value (or grid point), one block\n"
           "per value, blocks separated by two blank lines (gnuplot 'index').\n\n"
           "  --param KEY=v1,v2,...        listed values\n"
           "  --param KEY=start:stop:count count values, both ends included\n"
           "                               (count 1 gives start)\n"
           "      KEY is a model key or, for quarter models, a derived parameter:\n"
           "        zeta             cs/(2 sqrt(ks ms)), sets cs\n"
           "        mass_ratio       ms/mu, sets mu\n"
           "        stiffness_ratio  kt/ks, sets kt\n"
           "      KEY1,KEY2,...=VALUES moves linked keys together: KEY1 takes the\n"
           "      values, the others are scaled by the same factor (csf,csr=1000:3000:5\n"
           "      keeps the front/rear balance); a column per key.\n"
           "      Two --param options make a grid: the first is the outer loop.\n"
           "      Model keys are applied before derived ones at each point.\n"
           "  --log                   geometric spacing of start:stop:count ranges\n"
           "  --grid, --outputs, --input, --speed, --format, -s   as for frf\n"
           "  --summary               one row per value: per output the peak |H| over\n"
           "                          the grid and its frequency, then the body and\n"
           "                          wheel-hop modes (fn, zeta), and with --road and\n"
           "                          --speed the comfort keys (as ridefrf comfort;\n"
           "                          labels with '_' for ' ' in the table)\n"
           "  --road ROAD             sine:amp=A,wavelength=L or iso8608:C (--summary)\n"
           "  --at X,Y                with --road: also the comfort at that body point\n"
           "                          (point_*; as ridefrf comfort --at); a model with a\n"
           "                          seat adds seat_*; either adds rms_pitch_acc_we,\n"
           "                          rms_roll_acc_we and vtv on half and full cars\n"
           "  --shard i/n             compute only shard i (1..n) of the values; the\n"
           "                          shards' outputs concatenated in order equal the\n"
           "                          unsharded output byte for byte (only shard 1\n"
           "                          prints the header)\n"
           "  -j N                    compute N curves at a time on N threads (default:\n"
           "                          $RIDEFRF_THREADS, else the number of cores); the\n"
           "                          output is the same byte for byte for every N\n\n"
           "Each block starts '# KEY = value' (and '(SETKEY = value)' for derived\n"
           "parameters), then the column line. CSV: one header row, the parameter\n"
           "values as leading columns, no blank lines.\n"
           "Body mode: the lowest oscillatory mode with most of its kinetic energy in\n"
           "the body DOFs; wheel hop: the lowest with most of it in the wheels.\n\n"
           "Limits: grid N and each count from 1e8 down (N >= 2); --speed from 0.001\n"
           "to 1000 m/s; every point is validated as a model file before output;\n"
           "singular or ill-conditioned frequencies print nan or their best value\n"
           "with a warning on stderr (see ridefrf frf --help).\n");
}

/* Parameter columns: each parameter, and after a derived one the key it set. */
static void param_columns(FILE *out, const rf_sweep *sw, int csv)
{
    size_t j;
    for (j = 0; j < sw->np; j++) {
        size_t i;
        fprintf(out, "%s%s", j == 0 ? "" : (csv ? "," : " "),
                sw->p[j].nlinked ? rf_model_key_name(sw->p[j].key) : sw->p[j].name);
        if (sw->p[j].kind != RF_SWEEP_KEY)
            fprintf(out, "%s%s", csv ? "," : " ", rf_model_key_name(sw->p[j].key));
        for (i = 0; i < sw->p[j].nlinked; i++)
            fprintf(out, "%s%s", csv ? "," : " ", rf_model_key_name(sw->p[j].linked[i]));
    }
}

static void param_values(FILE *out, const rf_sweep *sw, const double *v, const rf_model *m,
                         int csv)
{
    size_t j;
    for (j = 0; j < sw->np; j++) {
        size_t i;
        cli_put_num(out, v[j], csv, j == 0);
        if (sw->p[j].kind != RF_SWEEP_KEY) cli_put_num(out, m->v[sw->p[j].key], csv, 0);
        for (i = 0; i < sw->p[j].nlinked; i++) cli_put_num(out, m->v[sw->p[j].linked[i]], csv, 0);
    }
}

static void describe_sweep(FILE *out, const rf_sweep *sw)
{
    size_t j;
    for (j = 0; j < sw->np; j++) {
        const rf_sweep_param *p = &sw->p[j];
        fprintf(out, "# %s: %s, %zu value%s", sw->np == 1 ? "sweep" : (j ? "inner" : "outer"),
                p->name, p->count, p->count == 1 ? "" : "s");
        if (p->range)
            fprintf(out, " from %.12g to %.12g (%s)", p->start, p->stop,
                    p->log ? "geometric" : "linear");
        if (p->kind == RF_SWEEP_ZETA) fprintf(out, "; sets cs = 2 zeta sqrt(ks ms)");
        if (p->kind == RF_SWEEP_MASS_RATIO) fprintf(out, "; sets mu = ms/mass_ratio");
        if (p->kind == RF_SWEEP_STIFFNESS_RATIO)
            fprintf(out, "; sets kt = stiffness_ratio ks");
        if (p->nlinked)
            fprintf(out, "; the values are %s's, the other linked keys scaled by the same "
                    "factor", rf_model_key_name(p->key));
        fputc('\n', out);
    }
    /* units of every key a block title names, for plot legends */
    fputs("# key units:", out);
    for (j = 0; j < sw->np; j++) {
        const rf_sweep_param *p = &sw->p[j];
        size_t k;
        if (p->kind != RF_SWEEP_KEY) fprintf(out, "%s %s 1", j ? ";" : "", p->name);
        fprintf(out, "%s %s %s", j || p->kind != RF_SWEEP_KEY ? ";" : "",
                rf_model_key_name(p->key), rf_model_key_unit(p->key));
        for (k = 0; k < p->nlinked; k++)
            fprintf(out, "; %s %s", rf_model_key_name(p->linked[k]),
                    rf_model_key_unit(p->linked[k]));
    }
    fputc('\n', out);
}

/* A label as one whitespace-free token for the table (as ridefrf comfort). */
static void put_label(FILE *out, const char *label, int csv)
{
    fputc(csv ? ',' : ' ', out);
    for (; *label; label++) fputc(!csv && *label == ' ' ? '_' : *label, out);
}

/* The comfort keys of one point as columns; returns rf_comfort_eval's status
 * (NaN columns when it could not run). */
static rf_status put_comfort(FILE *out, const rf_system *s, const rf_road *road, double speed,
                             int csv, const rf_comfort_options *o, int seat_cols)
{
    rf_comfort_result res;
    rf_comfort *w = rf_comfort_alloc_opts(s, o);
    rf_status st = RF_ENOMEM;
    if (w) st = rf_comfort_eval(w, road, speed, 0, &res);
    rf_comfort_free(w);
    if (!w || st == RF_EINVAL) {
        memset(&res, 0, sizeof res);
        res.rms_acc = res.rms_acc_wk = res.rms_acc_g = res.rms_travel = NAN;
        res.rms_tire_force_ratio = res.f_excitation_hz = NAN;
        res.band = RF_COMFORT_BAND_UNDEFINED;
        res.iso2631 = RF_COMFORT_REACTION_UNDEFINED;
    }
    cli_put_num(out, res.rms_acc, csv, 0);
    cli_put_num(out, res.rms_acc_wk, csv, 0);
    cli_put_num(out, res.rms_acc_g, csv, 0);
    put_label(out, rf_comfort_band_name(res.band), csv);
    put_label(out, rf_comfort_reaction_name(res.iso2631), csv);
    cli_put_num(out, res.rms_travel, csv, 0);
    cli_put_num(out, res.rms_tire_force_ratio, csv, 0);
    if (road->kind == RF_ROAD_SINE) cli_put_num(out, res.f_excitation_hz, csv, 0);
    if (!w || st == RF_EINVAL) {
        res.point_rms_acc = res.point_rms_acc_wk = res.seat_rms_acc = res.seat_rms_acc_wk = NAN;
        res.rms_pitch_acc_we = res.rms_roll_acc_we = res.vtv = NAN;
        res.point_iso2631 = res.seat_iso2631 = RF_COMFORT_REACTION_UNDEFINED;
        res.has_rotation = s->nw > 1;
    }
    if (o->at) {
        cli_put_num(out, res.point_rms_acc, csv, 0);
        cli_put_num(out, res.point_rms_acc_wk, csv, 0);
        put_label(out, rf_comfort_reaction_name(res.point_iso2631), csv);
    }
    if (seat_cols) {
        cli_put_num(out, res.seat_rms_acc, csv, 0);
        cli_put_num(out, res.seat_rms_acc_wk, csv, 0);
        put_label(out, rf_comfort_reaction_name(res.seat_iso2631), csv);
    }
    if ((o->at || seat_cols) && res.has_rotation) {
        cli_put_num(out, res.rms_pitch_acc_we, csv, 0);
        cli_put_num(out, res.rms_roll_acc_we, csv, 0);
        cli_put_num(out, res.vtv, csv, 0);
    }
    return st;
}

/* What one point of the study needs; shared read-only by the threads. */
typedef struct {
    const rf_sweep *sw;
    const rf_model *m;
    const cli_common *c;
    const rf_grid *g;
    const char *input;
    double speed;                         /* 0: no --speed */
    const rf_output *outs;                /* as parsed; re-found per point */
    size_t nout;
    const char (*names)[RF_NAME_MAX];
    int summary;
    const rf_road *road;                  /* NULL: no --road */
    const rf_comfort_options *copt;       /* --at */
    int seat_cols;                        /* the model has a seat */
} sweep_ctx;

enum { POINT_OK = 0, POINT_ASSEMBLE, POINT_NOMEM };

/* Point i's block (or summary row) to out; *nsing counts singular
 * frequencies, *comfort_warn is set when the comfort integral failed. */
static int sweep_point_write(const sweep_ctx *x, size_t i, FILE *out, size_t *nsing,
                             int *comfort_warn)
{
    const rf_sweep *sw = x->sw;
    double pv[RF_SWEEP_MAX_PARAM], peak[CLI_MAX_OUT], peak_f[CLI_MAX_OUT];
    rf_output outs[CLI_MAX_OUT];
    rf_model pm;
    rf_system ps;
    rf_input in;
    rf_frf *w;
    size_t j, k, nout = x->nout;
    int csv = x->c->csv;
    char err[768];
    memcpy(outs, x->outs, nout * sizeof outs[0]);
    rf_sweep_point(sw, x->m, x->c->model_path, i, &pm, pv, err, sizeof err);
    if (rf_system_assemble(&pm, &ps) != RF_OK || rf_system_input(&ps, x->input, x->speed, &in) != RF_OK)
        return POINT_ASSEMBLE;
    for (k = 0; k < nout; k++) {
        rf_system_output_find(&ps, x->names[k], &outs[k]);
        peak[k] = NAN;
        peak_f[k] = NAN;
    }
    if (!(w = rf_frf_alloc(&ps))) return POINT_NOMEM;
    if (!x->summary && !csv) {
        if (i > 0) fputs("\n\n", out);
        fputs("# ", out);
        for (j = 0; j < sw->np; j++) {
            fprintf(out, "%s%s = %.12g", j ? "; " : "", sw->p[j].name, pv[j]);
            if (sw->p[j].kind != RF_SWEEP_KEY)
                fprintf(out, " (%s = %.12g)", rf_model_key_name(sw->p[j].key), pm.v[sw->p[j].key]);
            for (k = 0; k < sw->p[j].nlinked; k++)
                fprintf(out, " (%s = %.12g)", rf_model_key_name(sw->p[j].linked[k]),
                        pm.v[sw->p[j].linked[k]]);
        }
        fputc('\n', out);
        cli_frf_columns(out, outs, nout, 0);
    }
    for (j = 0; j < x->g->n; j++) {
        double f = rf_grid_at(x->g, j);
        double complex h[CLI_MAX_OUT];
        if (rf_frf_eval(w, &in, outs, nout, f, h) != RF_OK) ++*nsing;
        if (x->summary) {
            for (k = 0; k < nout; k++) {
                double mag = cabs(h[k]);
                if (mag > peak[k] || (isnan(peak[k]) && !isnan(mag))) {
                    peak[k] = mag;
                    peak_f[k] = f;
                }
            }
        } else {
            if (csv) {
                param_values(out, sw, pv, &pm, 1);
                fputc(',', out);
            }
            cli_frf_row(out, f, h, nout, csv);
        }
    }
    rf_frf_free(w);
    if (x->summary) {
        rf_mode body, hop;
        rf_sweep_modes(&ps, &body, &hop);
        param_values(out, sw, pv, &pm, csv);
        for (k = 0; k < nout; k++) {
            cli_put_num(out, peak[k], csv, 0);
            cli_put_num(out, peak_f[k], csv, 0);
        }
        cli_put_num(out, body.fn_hz, csv, 0);
        cli_put_num(out, body.zeta, csv, 0);
        cli_put_num(out, hop.fn_hz, csv, 0);
        cli_put_num(out, hop.zeta, csv, 0);
        if (x->road && put_comfort(out, &ps, x->road, x->speed, csv, x->copt, x->seat_cols) != RF_OK)
            *comfort_warn = 1;
        fputc('\n', out);
    }
    return POINT_OK;
}

/* A batch of points [first, first + n) for the pool: each job writes its
 * point into its own memory stream, the caller writes them out in order. */
typedef struct {
    const sweep_ctx *x;
    size_t first;
    char **text;
    size_t *len, *nsing;
    int *rc, *comfort_warn;
} sweep_batch;

static int sweep_job(void *ctx, size_t index, unsigned thread)
{
    sweep_batch *b = ctx;
    FILE *f = open_memstream(&b->text[index], &b->len[index]);
    (void)thread;
    b->nsing[index] = 0;
    b->comfort_warn[index] = 0;
    if (!f) {
        b->text[index] = NULL;
        return b->rc[index] = POINT_NOMEM;
    }
    b->rc[index] = sweep_point_write(b->x, b->first + index, f, &b->nsing[index],
                                     &b->comfort_warn[index]);
    if (fclose(f) != 0 && b->rc[index] == POINT_OK) b->rc[index] = POINT_NOMEM;
    return b->rc[index];
}

/* Points per thread in one batch: enough to keep the threads busy, few
 * enough that the batch's text (held in memory until written) stays small. */
#define SWEEP_BATCH_PER_THREAD 4

/* The header (shard 1 only): comments, and the column line of --summary or CSV. */
static void print_header(const sweep_ctx *x, const rf_system *s, const rf_input *in,
                         const char *grid_spec, const char *road_text, const char *speed_text)
{
    const rf_sweep *sw = x->sw;
    const cli_common *c = x->c;
    size_t k;
    if (!c->csv) {
        printf("# ridefrf %s sweep%s\n", RIDEFRF_VERSION_STRING, x->summary ? " --summary" : "");
        cli_frf_describe(stdout, c, x->m, s, in, grid_spec, x->outs, x->nout);
        describe_sweep(stdout, sw);
        if (x->summary)
            printf("# per output X: X_peak = max |H| over the grid (units as X_mag), "
                   "X_peak_f_hz its frequency; body_*/hop_*: body and wheel-hop modes "
                   "(Hz, damping ratio)\n");
        if (x->summary && road_text)
            printf("# comfort keys as ridefrf comfort --road %s --speed %s (road input, "
                   "RMS in SI units); band, iso2631: labels with '_' for ' '\n",
                   road_text, speed_text);
        else if (!x->summary)   /* summary rows are contiguous, one per point */
            printf("# %zu blocks, one per %s, separated by two blank lines "
                   "(gnuplot index)\n", sw->npoints, sw->np == 1 ? "value" : "grid point");
    }
    if (x->summary) {
        if (!c->csv) fputs("# ", stdout);
        param_columns(stdout, sw, c->csv);
        for (k = 0; k < x->nout; k++)
            printf(c->csv ? ",%s_peak,%s_peak_f_hz" : " %s_peak %s_peak_f_hz", x->names[k],
                   x->names[k]);
        fputs(c->csv ? ",body_fn_hz,body_zeta,hop_fn_hz,hop_zeta"
                     : " body_fn_hz body_zeta hop_fn_hz hop_zeta", stdout);
        if (x->road) {
            static const char *const ck[] = {"rms_acc", "rms_acc_wk", "rms_acc_g", "band",
                                             "iso2631", "rms_travel",
                                             "rms_tire_force_ratio", "f_excitation_hz"};
            size_t nck = x->road->kind == RF_ROAD_SINE ? 8 : 7;
            for (k = 0; k < nck; k++) printf("%s%s", c->csv ? "," : " ", ck[k]);
            if (x->copt->at)
                printf(c->csv ? ",point_rms_acc,point_rms_acc_wk,point_iso2631"
                              : " point_rms_acc point_rms_acc_wk point_iso2631");
            if (x->seat_cols)
                printf(c->csv ? ",seat_rms_acc,seat_rms_acc_wk,seat_iso2631"
                              : " seat_rms_acc seat_rms_acc_wk seat_iso2631");
            if ((x->copt->at || x->seat_cols) && x->m->kind != RF_QUARTER)
                printf(c->csv ? ",rms_pitch_acc_we,rms_roll_acc_we,vtv"
                              : " rms_pitch_acc_we rms_roll_acc_we vtv");
        }
        fputc('\n', stdout);
    } else if (c->csv) {
        param_columns(stdout, sw, 1);
        fputc(',', stdout);
        cli_frf_columns(stdout, x->outs, x->nout, 1);
    }
}

/* Points [begin, end) to stdout in order, computed on nthreads threads;
 * counts singular frequencies and failed comfort integrals. */
static int run_points(const sweep_ctx *x, size_t begin, size_t end, unsigned nthreads,
                      size_t *nsing, size_t *ncomfort_warn)
{
    enum { MAXB = SWEEP_BATCH_PER_THREAD * RF_PARALLEL_MAX_THREADS };
    static char *text[MAXB];
    static size_t len[MAXB], bsing[MAXB];
    static int rc[MAXB], bwarn[MAXB];
    rf_parallel *pool = NULL;
    size_t nbatch = 1, npts = end - begin, i;
    time_t shown = 0;
    int progress = isatty(fileno(stderr)) &&
                   (double)npts * (double)x->g->n >= (double)SWEEP_PROGRESS_MIN_EVALS;
    if (nthreads > 1 && npts > 1) {
        if (!(pool = rf_parallel_alloc(nthreads)))
            return cli_fail("sweep", "cannot start %u threads", nthreads);
        nbatch = SWEEP_BATCH_PER_THREAD * rf_parallel_threads(pool);
    }
    for (i = begin; i < end;) {
        size_t nb = end - i < nbatch ? end - i : nbatch, q;
        int bad_rc = POINT_OK;
        if (!pool) {   /* one thread: straight to stdout */
            int cw = 0;
            bad_rc = sweep_point_write(x, i, stdout, nsing, &cw);
            *ncomfort_warn += (size_t)cw;
            if (bad_rc == POINT_OK) i++;
        } else {
            sweep_batch bt = {x, i, text, len, bsing, rc, bwarn};
            rf_parallel_run(pool, nb, sweep_job, &bt);
            for (q = 0; q < nb; q++) {   /* in order, up to the first failure */
                if (bad_rc == POINT_OK && rc[q] == POINT_OK) {
                    fwrite(text[q], 1, len[q], stdout);
                    *nsing += bsing[q];
                    *ncomfort_warn += (size_t)bwarn[q];
                    i++;
                } else if (bad_rc == POINT_OK) {
                    bad_rc = rc[q];
                }
                free(text[q]);
                text[q] = NULL;
            }
        }
        if (bad_rc != POINT_OK) {
            rf_parallel_free(pool);
            if (bad_rc == POINT_NOMEM) return cli_fail("sweep", "out of memory");
            return cli_fail("sweep", "cannot assemble the model at point %zu", i + 1);
        }
        if (progress && time(NULL) != shown) {
            shown = time(NULL);
            fprintf(stderr, "\rridefrf sweep: %zu/%zu points", i - begin, npts);
        }
    }
    rf_parallel_free(pool);
    if (progress) fprintf(stderr, "\rridefrf sweep: %zu/%zu points\n", npts, npts);
    return 0;
}

/* The command line, and what the checks before loading the model make of it. */
typedef struct {
    cli_common c;
    const char *grid_spec, *outputs, *input, *speed_text, *shard_text, *road_text, *jobs_text,
        *at_text, *specs[RF_SWEEP_MAX_PARAM];
    size_t nspec, shard, nshard;
    int log_spacing, summary, help;
    unsigned nthreads;
    double speed;
    rf_grid g;
    rf_road road;
} sweep_args;

static int parse_args(int argc, char **argv, sweep_args *o)
{
    cli_args a = {argc, 1, argv, "sweep"};
    const cli_opt_value values[] = {
        {"-j", &o->jobs_text}, {"--grid", &o->grid_spec}, {"--outputs", &o->outputs},
        {"--input", &o->input}, {"--speed", &o->speed_text}, {"--shard", &o->shard_text},
        {"--road", &o->road_text}, {"--at", &o->at_text}, {NULL, NULL}};
    const char *v;
    int r;
    while (a.i < argc) {
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { o->help = 1; return 0; }
        if ((r = cli_opt(&a, "--param", 1, &v)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            if (o->nspec >= RF_SWEEP_MAX_PARAM)
                return cli_fail("sweep", "at most %d --param options (a grid of two)",
                                RF_SWEEP_MAX_PARAM);
            o->specs[o->nspec++] = v;
            continue;
        }
        if ((r = cli_opt(&a, "--log", 0, &v)) > 0) { o->log_spacing = 1; continue; }
        if ((r = cli_opt(&a, "--summary", 0, &v)) > 0) { o->summary = 1; continue; }
        if ((r = cli_opt_values(&a, values)) || (r = cli_common_arg(&a, &o->c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, sweep_opts);
    }
    return 0;
}

/* The grid, threads, speed, shard and road. */
static int check_args(sweep_args *o)
{
    char err[768];
    int r;
    if (rf_grid_parse(o->grid_spec, &o->g, err, sizeof err) != RF_OK)
        return cli_fail("sweep", "%s", err);
    if ((r = cli_threads("sweep", o->jobs_text, &o->nthreads)) != 0) return r;
    if (o->speed_text &&
        !(cli_number(o->speed_text, &o->speed) && o->speed > 0 && cli_speed_ok(o->speed)))
        return cli_fail("sweep", "--speed '%s': must be a number > 0 (m/s), from %g to %g",
                        o->speed_text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
    if (o->shard_text &&
        rf_sweep_shard_parse(o->shard_text, &o->shard, &o->nshard, err, sizeof err) != RF_OK)
        return cli_fail("sweep", "%s", err);
    if (o->road_text) {
        if (!o->summary) return cli_fail("sweep", "--road goes with --summary (comfort columns)");
        if (!o->speed_text) return cli_fail("sweep", "--road needs --speed V (m/s)");
        if (rf_road_parse(o->road_text, &o->road, err, sizeof err) != RF_OK)
            return cli_fail("sweep", "%s", err);
    }
    return 0;
}

int cli_sweep(int argc, char **argv)
{
    static sweep_args o;
    char names[CLI_MAX_OUT][RF_NAME_MAX];
    size_t nout = 0, i, k, begin, end, nsing = 0;
    int r;
    static rf_sweep sw;   /* 64 kB of listed values: not on the stack */
    rf_model m, pm;
    rf_system s;
    rf_input in;
    rf_output outs[CLI_MAX_OUT];
    char err[768];
    rf_comfort_options copt;
    size_t ncomfort_warn = 0;

    memset(&o, 0, sizeof o);
    o.grid_spec = "log:0.1:100:500";
    o.input = "road";
    o.nthreads = 1;
    o.shard = o.nshard = 1;
    if ((r = parse_args(argc, argv, &o)) != 0) return r;
    if (o.help) { sweep_help(); return 0; }
    if ((r = check_args(&o)) != 0 || (r = cli_load("sweep", &o.c, &m, &s)) != 0) return r;
    rf_comfort_options_init(&copt);
    if (o.road_text && o.road.kind == RF_ROAD_PROFILE)
        return cli_fail("sweep", "--road profile:FILE is for ridefrf comfort; sweep takes "
                        "sine or iso8608 roads");
    if (o.at_text) {
        if (!o.road_text) return cli_fail("sweep", "--at goes with --summary --road (comfort "
                                          "at a body point)");
        if ((r = cli_at("sweep", o.at_text, &m, &copt.at_x_m, &copt.at_y_m)) != 0) return r;
        copt.at = 1;
    }
    if (o.nspec == 0)
        return cli_fail("sweep", "no --param KEY=SPEC given (see ridefrf sweep --help)");
    if (rf_sweep_init(&sw, m.kind, o.specs, o.nspec, o.log_spacing, err, sizeof err) != RF_OK)
        return cli_fail("sweep", "%s", err);
    if ((r = cli_input("sweep", &m, &s, o.input, o.speed_text ? o.speed : 0, &in)) != 0) return r;
    if (o.outputs) {
        if ((r = cli_parse_outputs("sweep", &s, o.outputs, outs, &nout, CLI_MAX_OUT)) != 0) return r;
    } else {
        for (nout = 0; nout < s.n; nout++) rf_system_output(&s, nout, &outs[nout]);
    }
    for (k = 0; k < nout; k++) memcpy(names[k], outs[k].name, RF_NAME_MAX);
    /* every point valid before any output, in every shard alike */
    for (i = 0; i < sw.npoints; i++)
        if (rf_sweep_point(&sw, &m, o.c.model_path, i, &pm, NULL, err, sizeof err) != RF_OK)
            return cli_fail("sweep", "%s", err);
    rf_sweep_shard(sw.npoints, o.shard, o.nshard, &begin, &end);
    {
        static char buf[1 << 16];
        sweep_ctx x = {&sw, &m, &o.c, &o.g, o.input, o.speed_text ? o.speed : 0, outs, nout,
                       (const char (*)[RF_NAME_MAX])names, o.summary,
                       o.road_text ? &o.road : NULL, &copt, o.road_text && rf_model_has_seat(&m)};
        setvbuf(stdout, buf, _IOFBF, sizeof buf);
        if (o.shard == 1) print_header(&x, &s, &in, o.grid_spec, o.road_text, o.speed_text);
        if ((r = run_points(&x, begin, end, o.nthreads, &nsing, &ncomfort_warn)) != 0) return r;
    }
    if (fflush(stdout) != 0) return cli_fail("sweep", "write error on stdout");
    if (ncomfort_warn)
        fprintf(stderr, "ridefrf sweep: warning: the comfort integral of %zu points did not "
                "converge or hit a singular solve (see ridefrf comfort)\n", ncomfort_warn);
    if (nsing)
        fprintf(stderr, "ridefrf sweep: warning: %zu frequencies hit a singular or "
                "ill-conditioned system (undamped resonance?)\n", nsing);
    return 0;
}
