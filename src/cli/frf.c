/* ridefrf frf — frequency response table (doc/interface.md §4). */
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"
#include "ridefrf/fmt.h"
#include "ridefrf/frf.h"
#include "ridefrf/grid.h"
#include "ridefrf/parallel.h"
#include "ridefrf/sweep.h"
#include "ridefrf/text.h"

static const char *const frf_opts[] = {"--grid", "--outputs", "--input", "--speed",
                                       "--format", "--shard", "-j", "--help", NULL};

static void frf_help(void)
{
    printf("usage: ridefrf frf MODEL [options]\n\n"
           "Frequency response H(f) of outputs to one input, one row per frequency:\n"
           "  X(w) = (K - w^2 M + j w C)^-1 (Kr + j w Cr)\n\n"
           "  --grid log:FMIN:FMAX:N | lin:FMIN:FMAX:N   Hz, N points, ends included\n"
           "                          (default log:0.1:100:500; N from 2 to 1e8)\n"
           "  --outputs a,b,...       output names (default: every DOF); see README\n"
           "  --input NAME            road (default), a wheel (f r | fl fr rl rr),\n"
           "                          force:DOF (unit force or moment on that DOF), or\n"
           "                          actuator (quarter car) | actuator_WHEEL: a unit\n"
           "                          force between the body point above the wheel and\n"
           "                          the wheel, pushing them apart, road still\n"
           "  --speed V               m/s; needed by 'road' on half and full cars\n"
           "                          (rear axle delayed by (a+b)/V)\n"
           "  --format table|csv|binary\n"
           "                          gnuplot table (default), CSV, or gnuplot binary:\n"
           "                          a header-free stream of float64 records in the\n"
           "                          machine's byte order, one per frequency, with the\n"
           "                          table's columns (f_hz, then X_mag X_phase_deg per\n"
           "                          output); the record layout, column names and a\n"
           "                          gnuplot line go to stderr, e.g. for 2 outputs\n"
           "                          plot 'x.bin' binary format='%%5double' using 1:2\n"
           "  -s key=value            override a model key (repeatable)\n"
           "  --shard i/n             only rows of shard i (1..n) of the grid; shards\n"
           "                          concatenated in order equal the whole table\n"
           "                          (only shard 1 prints the header)\n"
           "  -j N                    compute and format blocks of 512 rows on N threads\n"
           "                          (default: $RIDEFRF_THREADS, else the number of\n"
           "                          cores); the output is the same byte for byte\n\n"
           "Columns: f_hz, then X_mag X_phase_deg per output; magnitudes per metre\n"
           "of road (or per newton for force inputs), phase in degrees (-180, 180].\n"
           "Limits: N from 2 to 1e8; --speed from 0.001 to 1000 m/s; model values\n"
           "within 1e15. An undamped model exactly at a resonance prints nan, and an\n"
           "ill-conditioned solve (1-norm rcond < 1e-12, relative error up to\n"
           "1e-16/rcond) its best value, each with a warning on stderr. Below\n"
           "w^2 = 1e-6 max(k/m) road responses are solved in relative coordinates:\n"
           "travel and tire force keep ~1e-10 relative accuracy down to 0 Hz.\n");
}

int cli_parse_outputs(const char *verb, const rf_system *s, const char *list,
                      rf_output *outs, size_t *nout, size_t max)
{
    const char *p = list;
    *nout = 0;
    if (!*p) return cli_fail(verb, "--outputs: empty list");
    while (*p) {
        size_t len = strcspn(p, ",");
        char name[RF_NAME_MAX + 8];
        if (len == 0 || len >= sizeof name)
            return cli_fail(verb, "--outputs '%s': empty or overlong name", list);
        memcpy(name, p, len);
        name[len] = '\0';
        if (*nout >= max) return cli_fail(verb, "--outputs: at most %zu outputs", max);
        if (rf_system_output_find(s, name, &outs[*nout]) != RF_OK) {
            const char *names[CLI_MAX_OUT], *near;
            rf_output o;
            size_t i, n = rf_system_output_count(s);
            static char keep[CLI_MAX_OUT][RF_NAME_MAX];
            for (i = 0; i < n; i++) {
                rf_system_output(s, i, &o);
                memcpy(keep[i], o.name, RF_NAME_MAX);
                names[i] = keep[i];
            }
            near = rf_text_nearest(name, strlen(name), names, n);
            return cli_fail(verb, "--outputs: unknown output '%s' for this model%s%s%s",
                            name, near ? " (did you mean '" : "", near ? near : "",
                            near ? "'?)" : "");
        }
        (*nout)++;
        p += len;
        if (*p == ',') {
            p++;
            if (!*p) return cli_fail(verb, "--outputs '%s': trailing comma", list);
        }
    }
    return 0;
}

/* The layout of --format binary, for the user (stderr). */
static void frf_binary_note(FILE *out, const rf_output *outs, size_t nout, size_t nrec)
{
    const union { unsigned u; unsigned char b[sizeof(unsigned)]; } probe = {1};
    size_t i;
    fprintf(out, "ridefrf frf: binary: %zu records of %zu float64 (%s-endian), no header:\n"
            "ridefrf frf:   f_hz", nrec, 1 + 2 * nout, probe.b[0] ? "little" : "big");
    for (i = 0; i < nout; i++) fprintf(out, " %s_mag %s_phase_deg", outs[i].name, outs[i].name);
    fprintf(out, "\nridefrf frf:   gnuplot: plot 'FILE' binary format='%%%zudouble' using 1:2\n",
            1 + 2 * nout);
}

/* Frequencies go through the batch path in blocks; a run of
 * FRF_BLOCKS_PER_THREAD blocks per thread is computed and formatted at a
 * time, each block into its own buffer, then written in order: the output
 * is the same for every number of threads, and memory does not grow with
 * the grid. */
enum { FRF_BLOCK = 512, FRF_BLOCKS_PER_THREAD = 2 };

/* Progress on a terminal from this many rows (about a second of a 7-DOF
 * table on one core); below it progress is noise. */
#define FRF_PROGRESS_MIN_ROWS 2000000u

typedef struct {
    const rf_grid *g;
    const rf_input *in;
    const rf_output *outs;
    size_t nout, begin, end, first;   /* rows begin..end; this run's first block */
    int binary, csv;
    rf_frf **w;                       /* a workspace per thread */
    char *text;                       /* a buffer of cap bytes per block of the run */
    size_t cap, *len, *nsing;         /* per block of the run */
    double *f;                        /* FRF_BLOCK frequencies per thread */
    double complex *h;                /* FRF_BLOCK * nout responses per thread */
} frf_run;

/* Block first + index of the run: its rows, table text or float64 records,
 * into its buffer. */
static int frf_block(void *ctx, size_t index, unsigned thread)
{
    const frf_run *x = ctx;
    size_t i0 = x->begin + (x->first + index) * FRF_BLOCK, k, j, nb, ns = 0;
    double *f = x->f + (size_t)thread * FRF_BLOCK;
    double complex *h = x->h + (size_t)thread * FRF_BLOCK * x->nout;
    char *out = x->text + index * x->cap, *p = out;
    rf_status st[FRF_BLOCK];
    if (i0 >= x->end) {   /* past the last block */
        x->len[index] = x->nsing[index] = 0;
        return 0;
    }
    nb = x->end - i0 < FRF_BLOCK ? x->end - i0 : FRF_BLOCK;
    for (k = 0; k < nb; k++) f[k] = rf_grid_at(x->g, i0 + k);
    rf_frf_batch_eval(x->w[thread], x->in, x->outs, x->nout, f, nb, h, st);
    for (k = 0; k < nb; k++) ns += st[k] != RF_OK;
    if (x->binary) {   /* the table's numbers, unrounded */
        double rec[1 + 2 * CLI_MAX_OUT];
        for (k = 0; k < nb; k++, p += sizeof(double) * (1 + 2 * x->nout)) {
            rec[0] = f[k];
            for (j = 0; j < x->nout; j++) cli_magphase(h[k * x->nout + j], &rec[1 + 2 * j], &rec[2 + 2 * j]);
            memcpy(p, rec, sizeof(double) * (1 + 2 * x->nout));
        }
    } else {
        for (k = 0; k < nb; k++) p = cli_frf_fmt_row(p, f[k], h + k * x->nout, x->nout, x->csv);
    }
    x->len[index] = (size_t)(p - out);
    x->nsing[index] = ns;
    return 0;
}

/* Rows begin..end of grid g to stdout on nthreads threads; *nsing gets the
 * number of singular frequencies. 0, or the exit status after a message. */
static int frf_rows(const rf_system *s, const rf_grid *g, const rf_input *in,
                    const rf_output *outs, size_t nout, size_t begin, size_t end, int binary,
                    int csv, unsigned nthreads, size_t *nsing)
{
    size_t nblocks = (end - begin + FRF_BLOCK - 1) / FRF_BLOCK, nrun, t, k;
    frf_run x = {g, in, outs, nout, begin, end, 0, binary, csv, NULL, NULL, 0, NULL, NULL, NULL, NULL};
    rf_parallel *pool = NULL;
    int r = 0, progress = isatty(STDERR_FILENO) && end - begin >= FRF_PROGRESS_MIN_ROWS;
    time_t shown = time(NULL);
    if (nthreads > 1 && nblocks > 1 && !(pool = rf_parallel_alloc(nthreads)))
        return cli_fail("frf", "cannot start %u threads", nthreads);
    nthreads = rf_parallel_threads(pool);
    nrun = (size_t)nthreads * FRF_BLOCKS_PER_THREAD;
    x.cap = FRF_BLOCK * (binary ? sizeof(double) * (1 + 2 * nout) : CLI_FRF_ROW_BYTES(nout));
    x.w = calloc(nthreads, sizeof *x.w);
    x.text = malloc(nrun * x.cap);
    x.len = calloc(nrun, sizeof *x.len);
    x.nsing = calloc(nrun, sizeof *x.nsing);
    x.f = malloc((size_t)nthreads * FRF_BLOCK * sizeof *x.f);
    x.h = malloc((size_t)nthreads * FRF_BLOCK * (nout ? nout : 1) * sizeof *x.h);
    for (t = 0; x.w && t < nthreads; t++)
        if (!(x.w[t] = rf_frf_alloc(s))) break;
    if (!x.w || t < nthreads || !x.text || !x.len || !x.nsing || !x.f || !x.h) {
        r = cli_fail("frf", "out of memory");
        goto out;
    }
    *nsing = 0;
    for (x.first = 0; x.first < nblocks; x.first += nrun) {
        rf_parallel_run(pool, nrun, frf_block, &x);
        for (k = 0; k < nrun; k++) {
            fwrite(x.text + k * x.cap, 1, x.len[k], stdout);
            *nsing += x.nsing[k];
        }
        if (progress && time(NULL) != shown) {
            size_t done = (x.first + nrun) * FRF_BLOCK;
            shown = time(NULL);
            fprintf(stderr, "\rridefrf frf: %zu/%zu rows", done < end - begin ? done : end - begin,
                    end - begin);
        }
    }
    if (progress) fprintf(stderr, "\rridefrf frf: %zu/%zu rows\n", end - begin, end - begin);
out:
    for (t = 0; x.w && t < nthreads; t++) rf_frf_free(x.w[t]);
    free(x.w);
    free(x.text);
    free(x.len);
    free(x.nsing);
    free(x.f);
    free(x.h);
    rf_parallel_free(pool);
    return r;
}

int cli_frf(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "frf"};
    cli_common c = {0};
    const char *grid_spec = "log:0.1:100:500", *outputs = NULL, *input = "road",
               *speed_text = NULL, *shard_text = NULL, *format = NULL, *jobs_text = NULL, *v;
    double speed = 0;
    rf_model m;
    rf_system s;
    rf_grid g;
    rf_input in;
    rf_output outs[CLI_MAX_OUT];
    size_t nout = 0, nsing = 0, shard = 1, nshard = 1, begin, end;
    char err[256];
    int r, binary = 0;
    unsigned nthreads = 1;

    while (a.i < argc) {
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { frf_help(); return 0; }
        if ((r = cli_opt(&a, "--grid", 1, &grid_spec)) ||
            (r = cli_opt(&a, "--outputs", 1, &outputs)) ||
            (r = cli_opt(&a, "--input", 1, &input)) ||
            (r = cli_opt(&a, "--speed", 1, &speed_text)) ||
            (r = cli_opt(&a, "--shard", 1, &shard_text)) ||
            (r = cli_opt(&a, "--format", 1, &format)) ||
            (r = cli_opt(&a, "-j", 1, &jobs_text)) ||
            (r = cli_common_arg(&a, &c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, frf_opts);
    }
    if (format) {   /* frf adds 'binary' to the common table and csv */
        if (strcmp(format, "binary") == 0) binary = 1;
        else if (strcmp(format, "csv") == 0) c.csv = 1;
        else if (strcmp(format, "table") != 0)
            return cli_fail("frf", "--format '%s': expected 'table' or 'csv' or 'binary'", format);
    }
    if (binary && isatty(STDOUT_FILENO))
        return cli_fail("frf", "--format binary: stdout is a terminal; redirect it to a file");
    if (rf_grid_parse(grid_spec, &g, err, sizeof err) != RF_OK) return cli_fail("frf", "%s", err);
    if ((r = cli_threads("frf", jobs_text, &nthreads)) != 0) return r;
    if (speed_text && !(cli_number(speed_text, &speed) && speed > 0 && cli_speed_ok(speed)))
        return cli_fail("frf", "--speed '%s': must be a number > 0 (m/s), from %g to %g",
                        speed_text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
    if (shard_text && rf_sweep_shard_parse(shard_text, &shard, &nshard, err, sizeof err) != RF_OK)
        return cli_fail("frf", "%s", err);
    if ((r = cli_load("frf", &c, &m, &s)) != 0) return r;
    if ((r = cli_input("frf", &m, &s, input, speed_text ? speed : 0, &in)) != 0) return r;
    if (outputs) {
        if ((r = cli_parse_outputs("frf", &s, outputs, outs, &nout, sizeof outs / sizeof outs[0])) != 0)
            return r;
    } else {
        for (nout = 0; nout < s.n; nout++) rf_system_output(&s, nout, &outs[nout]);
    }

    static char buf[1 << 16];
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    rf_sweep_shard(g.n, shard, nshard, &begin, &end);
    if (binary) {
        frf_binary_note(stderr, outs, nout, end - begin);
    } else {
        if (!c.csv && shard == 1) {
            printf("# ridefrf %s frf\n", RIDEFRF_VERSION_STRING);
            cli_frf_describe(stdout, &c, &m, &s, &in, grid_spec, outs, nout);
        }
        if (shard == 1) cli_frf_columns(stdout, outs, nout, c.csv);
    }
    if ((r = frf_rows(&s, &g, &in, outs, nout, begin, end, binary, c.csv, nthreads, &nsing)) != 0)
        return r;
    if (fflush(stdout) != 0) return cli_fail("frf", "write error on stdout");
    if (nsing)
        fprintf(stderr, "ridefrf frf: warning: %zu of %zu frequencies hit a singular or "
                "ill-conditioned system (undamped resonance?); see --help\n", nsing, g.n);
    return 0;
}

int cli_input(const char *verb, const rf_model *m, const rf_system *s, const char *name,
              double speed_mps, rf_input *in)
{
    char names[64] = "";
    size_t i;
    if (rf_system_input(s, name, speed_mps, in) == RF_OK) return 0;
    if (strcmp(name, "road") == 0)
        return cli_fail(verb, "--input road on a %s car needs --speed V (m/s)",
                        rf_model_kind_name(m->kind));
    for (i = 0; s->nw > 1 && i < s->nw; i++) {
        strcat(names, s->wheel[i]);
        strcat(names, ", ");
    }
    return cli_fail(verb, "--input '%s': not an input of this %s model "
                    "(use road, %sforce:DOF or %s)", name, rf_model_kind_name(m->kind), names,
                    s->nw > 1 ? "actuator_WHEEL" : "actuator");
}

void cli_frf_describe(FILE *out, const cli_common *c, const rf_model *m, const rf_system *s,
                      const rf_input *in, const char *grid_spec, const rf_output *outs,
                      size_t nout)
{
    size_t i;
    fprintf(out, "# model: %s (%s car)\n", c->model_path, rf_model_kind_name(m->kind));
    for (i = 0; i < (size_t)c->nsets; i++) fprintf(out, "# override: %s\n", c->sets[i]);
    if (in->force_dof == RF_INPUT_FORCES) {
        fprintf(out, "# input: %s (unit harmonic force 1 N between the body and the wheel, "
                "pushing them apart, road still)\n", in->name);
    } else if (in->force_dof >= 0) {
        const char *d = s->dof[in->force_dof];
        fprintf(out, "# input: %s (unit harmonic %s on %s, road still)\n", in->name,
                strcmp(d, "pitch") == 0 || strcmp(d, "roll") == 0 ? "moment 1 N m" : "force 1 N", d);
    } else if (strcmp(in->name, "road") == 0 && s->nw > 1) {
        double delay = 0;
        for (i = 0; i < s->nw; i++) delay = in->delay_s[i] > delay ? in->delay_s[i] : delay;
        fprintf(out, "# input: road (same road under every wheel, rear delayed by "
                "(a+b)/V = %.12g s)\n", delay);
    } else {
        fprintf(out, "# input: %s (unit road displacement under that wheel, m)\n", in->name);
    }
    fprintf(out, "# grid: %s\n# units: f_hz Hz", grid_spec);
    for (i = 0; i < nout; i++)
        fprintf(out, "; %s_mag %s", outs[i].name, cli_output_unit(s, &outs[i], in));
    fprintf(out, "; *_phase_deg deg\n");
}

void cli_frf_columns(FILE *out, const rf_output *outs, size_t nout, int csv)
{
    size_t i;
    fputs(csv ? "f_hz" : "# f_hz", out);
    for (i = 0; i < nout; i++)
        fprintf(out, csv ? ",%s_mag,%s_phase_deg" : " %s_mag %s_phase_deg", outs[i].name,
                outs[i].name);
    fputc('\n', out);
}

char *cli_frf_fmt_row(char *p, double f_hz, const double complex *h, size_t nout, int csv)
{
    double v[1 + 2 * CLI_MAX_OUT];
    size_t i, n = 1;
    if (nout > CLI_MAX_OUT) nout = CLI_MAX_OUT;
    v[0] = f_hz == 0 ? 0.0 : f_hz;   /* no "-0" (cli_magphase gives none) */
    for (i = 0; i < nout; i++, n += 2) cli_magphase(h[i], &v[n], &v[n + 1]);
    p = rf_fmt_g_row(p, v, n, 12, csv ? ',' : ' ');
    *p++ = '\n';
    return p;
}

void cli_frf_row(FILE *out, double f_hz, const double complex *h, size_t nout, int csv)
{
    /* the whole row in one buffer, one fwrite: nothing allocated */
    char row[CLI_FRF_ROW_MAX];
    const char *end = cli_frf_fmt_row(row, f_hz, h, nout, csv);
    fwrite(row, 1, (size_t)(end - row), out);
}
