/* ridefrf CLI — argument scanning, model loading and number output. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"
#include "ridefrf/fmt.h"
#include "ridefrf/parallel.h"
#include "ridefrf/text.h"

int cli_fail(const char *verb, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "ridefrf %s: ", verb);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return CLI_EXIT_USAGE;
}

int cli_opt(cli_args *a, const char *name, int has_value, const char **value)
{
    const char *arg = a->argv[a->i];
    size_t len = strlen(name);
    if (strncmp(arg, name, len) != 0) return 0;
    if (!has_value) {
        if (arg[len] != '\0') return 0;
        a->i++;
        return 1;
    }
    if (arg[len] == '=') {
        *value = arg + len + 1;
        a->i++;
        return 1;
    }
    if (arg[len] != '\0') return 0;
    if (a->i + 1 >= a->argc) {
        cli_fail(a->verb, "option %s needs a value", name);
        return -1;
    }
    *value = a->argv[a->i + 1];
    a->i += 2;
    return 1;
}

int cli_opt_values(cli_args *a, const cli_opt_value *table)
{
    int r = 0;
    for (; table->name && r == 0; table++) r = cli_opt(a, table->name, 1, table->value);
    return r;
}

int cli_common_arg(cli_args *a, cli_common *c)
{
    const char *arg = a->argv[a->i], *v = NULL;
    int r;
    if (strncmp(arg, "-s", 2) == 0 && strncmp(arg, "--", 2) != 0) {
        if (arg[2] != '\0') v = arg + 2;
        else if (a->i + 1 < a->argc) v = a->argv[++a->i];
        else {
            cli_fail(a->verb, "option -s needs a value key=value");
            return -1;
        }
        if (c->nsets >= CLI_MAX_SETS) {
            cli_fail(a->verb, "at most %d -s options", CLI_MAX_SETS);
            return -1;
        }
        c->sets[c->nsets++] = v;
        a->i++;
        return 1;
    }
    if ((r = cli_opt(a, "--format", 1, &v)) != 0) {
        if (r < 0) return -1;
        if (strcmp(v, "csv") == 0) c->csv = 1;
        else if (strcmp(v, "table") == 0) c->csv = 0;
        else {
            cli_fail(a->verb, "--format '%s': expected 'table' or 'csv'", v);
            return -1;
        }
        return 1;
    }
    if (arg[0] != '-' || arg[1] == '\0') {
        if (c->model_path) {
            cli_fail(a->verb, "unexpected argument '%s' (the model is '%s')", arg,
                     c->model_path);
            return -1;
        }
        c->model_path = arg;
        a->i++;
        return 1;
    }
    return 0;
}

int cli_unknown(const cli_args *a, const char *const *known)
{
    const char *arg = a->argv[a->i], *near;
    size_t n = 0, len = strcspn(arg, "=");
    char name[64];
    while (known[n]) n++;
    snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), arg);
    near = rf_text_nearest(name, strlen(name), known, n);
    if (near)
        return cli_fail(a->verb, "unknown option '%s' (did you mean '%s'?)", name, near);
    return cli_fail(a->verb, "unknown option '%s' (see ridefrf %s --help)", name, a->verb);
}

int cli_load(const char *verb, const cli_common *c, rf_model *m, rf_system *s)
{
    char err[512];
    int i;
    if (!c->model_path) return cli_fail(verb, "no MODEL file given (see ridefrf %s --help)", verb);
    if (rf_model_load(c->model_path, m, err, sizeof err) != RF_OK) {
        fprintf(stderr, "ridefrf %s: %s\n", verb, err);
        return CLI_EXIT_USAGE;
    }
    for (i = 0; i < c->nsets; i++)
        if (rf_model_set(m, c->sets[i], err, sizeof err) != RF_OK) {
            fprintf(stderr, "ridefrf %s: %s\n", verb, err);
            return CLI_EXIT_USAGE;
        }
    if (rf_model_validate(m, c->model_path, err, sizeof err) != RF_OK) {
        fprintf(stderr, "ridefrf %s: %s%s\n", verb, err, c->nsets ? " (after -s overrides)" : "");
        return CLI_EXIT_USAGE;
    }
    if (rf_system_assemble(m, s) != RF_OK)
        return cli_fail(verb, "%s: cannot assemble the model", c->model_path);
    return 0;
}

int cli_number(const char *text, double *out)
{
    char *end;
    *out = strtod(text, &end);
    return end != text && *end == '\0' && isfinite(*out);
}

int cli_speed_ok(double v)
{
    return v >= CLI_SPEED_MIN_MPS && v <= CLI_SPEED_MAX_MPS;
}

int cli_at(const char *verb, const char *text, const rf_model *m, double *x, double *y)
{
    char buf[64];
    const char *comma = strchr(text, ',');
    size_t lx = comma ? (size_t)(comma - text) : strlen(text);
    if (m->kind == RF_QUARTER)
        return cli_fail(verb, "--at '%s': a quarter car has one body point (rms_acc is "
                        "its acceleration); --at needs a half or full car", text);
    if (lx == 0 || lx >= sizeof buf)
        return cli_fail(verb, "--at '%s': expected X,Y (m from the CG, x forward, y left)",
                        text);
    memcpy(buf, text, lx);
    buf[lx] = '\0';
    *y = 0;
    if (!cli_number(buf, x) || fabs(*x) > CLI_AT_MAX_M ||
        (comma && (!cli_number(comma + 1, y) || fabs(*y) > CLI_AT_MAX_M)))
        return cli_fail(verb, "--at '%s': expected X,Y, numbers in m from the CG (x forward, "
                        "y left), at most %g m", text, CLI_AT_MAX_M);
    if (m->kind == RF_HALF && *y != 0)
        return cli_fail(verb, "--at '%s': a half car has no lateral offset (X or X,0)", text);
    return 0;
}

/* 12 significant digits: what the interface promises, and what a double resolves
 * after an LU solve of a well-conditioned system. rf_fmt_g writes exactly
 * what printf("%.12g") would, several times faster (tables of 1e6 rows). */
char *cli_fmt_num(char *p, double x, int csv, int first)
{
    *p = csv ? ',' : ' ';
    p += !first;
    return p + rf_fmt_g(p, x == 0 ? 0.0 : x, 12);  /* no "-0"; nan, inf, -inf */
}

void cli_put_num(FILE *f, double x, int csv, int first)
{
    char buf[RF_FMT_G_MAX + 1];
    const char *end = cli_fmt_num(buf, x, csv, first);
    fwrite(buf, 1, (size_t)(end - buf), f);
}

void cli_magphase(double complex h, double *mag, double *phase_deg)
{
    double ph = carg(h) * (180.0 / 3.14159265358979323846);
    if (ph <= -180.0) ph += 360.0;
    if (isinf(creal(h)) || isinf(cimag(h))) {
        *mag = INFINITY;
        *phase_deg = NAN;
        return;
    }
    {   /* |h|: sqrt(re² + im²) where that cannot overflow or underflow
         * (within an ulp of cabs, three times faster), else hypot */
        double ar = fabs(creal(h)), ai = fabs(cimag(h)), mx = ar > ai ? ar : ai;
        *mag = mx > 0x1p-500 && mx < 0x1p500 ? sqrt(ar * ar + ai * ai) : cabs(h);
    }
    *phase_deg = ph == 0 ? 0.0 : ph;   /* no -0 */
}

char *cli_fmt_magphase(char *p, double complex h, int csv)
{
    double mag, ph;
    cli_magphase(h, &mag, &ph);
    p = cli_fmt_num(p, mag, csv, 0);
    return cli_fmt_num(p, ph, csv, 0);
}

void cli_put_magphase(FILE *f, double complex h, int csv)
{
    char buf[2 * RF_FMT_G_MAX + 2];
    const char *end = cli_fmt_magphase(buf, h, csv);
    fwrite(buf, 1, (size_t)(end - buf), f);
}

const char *cli_output_unit(const rf_system *s, const rf_output *o,
                            const rf_input *in)
{
    static const char *road[3][3] = {
        {"m/m", "(m/s^2)/m", "N/m"}, {"rad/m", "(rad/s^2)/m", "N/m"}, {"", "", ""}};
    static const char *force[2][3] = {
        {"m/N", "(m/s^2)/N", "N/N"}, {"rad/N", "(rad/s^2)/N", "N/N"}};
    static const char *moment[2][3] = {
        {"m/(N m)", "(m/s^2)/(N m)", "N/(N m)"}, {"rad/(N m)", "(rad/s^2)/(N m)", "N/(N m)"}};
    int rot = strncmp(o->name, "pitch", 5) == 0 || strncmp(o->name, "roll", 4) == 0;
    int kind = strncmp(o->name, "tire_force", 10) == 0 ? 2 : (o->deriv ? 1 : 0);
    if (kind == 2) rot = 0;
    if (in->force_dof == RF_INPUT_ROAD) return road[rot][kind];
    if (in->force_dof == RF_INPUT_FORCES) return force[rot][kind];
    const char *d = s->dof[in->force_dof];
    if (strcmp(d, "pitch") == 0 || strcmp(d, "roll") == 0) return moment[rot][kind];
    return force[rot][kind];
}

int cli_threads(const char *verb, const char *jobs_text, unsigned *nthreads)
{
    const char *env = getenv("RIDEFRF_THREADS"), *text = jobs_text ? jobs_text : env;
    char *end;
    unsigned long n;
    if (!text || !*text) {
        *nthreads = rf_parallel_ncores();
        return 0;
    }
    n = strtoul(text, &end, 10);
    if (*end != '\0' || text[0] < '0' || text[0] > '9' || n < 1 || n > RF_PARALLEL_MAX_THREADS)
        return cli_fail(verb, "%s '%s': must be a whole number from 1 to %d (threads)",
                        jobs_text ? "-j" : "RIDEFRF_THREADS", text, RF_PARALLEL_MAX_THREADS);
    *nthreads = (unsigned)n;
    return 0;
}

size_t cli_mode_energy(const rf_system *s, const rf_mode *md, double *share)
{
    size_t j, dom = 0;
    double sum = 0;
    for (j = 0; j < s->n; j++) {
        share[j] = s->m[j * s->n + j] * cabs(md->shape[j]) * cabs(md->shape[j]);
        sum += share[j];
        if (share[j] > share[dom]) dom = j;
    }
    for (j = 0; j < s->n; j++) share[j] = sum > 0 ? share[j] / sum : 0;
    return dom;
}

void cli_progress_start(cli_progress *p, const char *verb, const char *unit, size_t total)
{
    p->verb = verb;
    p->unit = unit;
    p->total = total;
    p->on = isatty(STDERR_FILENO);
    p->shown = 0;
    p->last = (long)time(NULL);
}

void cli_progress_step(cli_progress *p, size_t done)
{
    long now;
    if (!p->on || (now = (long)time(NULL)) == p->last) return;
    p->last = now;
    p->shown = 1;
    fprintf(stderr, "\rridefrf %s: %zu/%zu %s", p->verb, done, p->total, p->unit);
}

void cli_progress_end(cli_progress *p)
{
    if (p->shown) fputs("\r\033[K", stderr);
    p->shown = 0;
}

FILE *cli_tmpfile(void)
{
    const char *dir = getenv("TMPDIR");
    char path[4096];
    FILE *f;
    int fd;
    if (!dir || !*dir) dir = "/tmp";
    if (snprintf(path, sizeof path, "%s/ridefrf.XXXXXX", dir) >= (int)sizeof path) return NULL;
    if ((fd = mkstemp(path)) < 0) return NULL;
    unlink(path);   /* anonymous: nothing is left behind, whatever happens next */
    if (!(f = fdopen(fd, "w+"))) close(fd);
    return f;
}
