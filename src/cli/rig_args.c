/* ridefrf rig — argument checking and output pieces shared by the
 * quarter-car and the four-poster rig. */
#include <stdlib.h>
#include <string.h>
#include "rig_cli.h"
#include "ridefrf/grid.h"
#include "ridefrf/rig_signal.h"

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

int cli_rig_points(const cli_rig_args *a, const char *default_amps, double *f_hz, size_t *nf,
                   double *amps, size_t *namps)
{
    size_t i;
    int r;
    if (a->grid && a->freqs) return cli_fail("rig", "give --grid or --freqs, not both");
    if (a->freqs) {
        if ((r = cli_rig_list("rig", "--freqs", a->freqs, f_hz, nf, CLI_RIG_MAX_LIST, 1)) != 0)
            return r;
    } else {
        rf_grid g;
        char err[512];
        if (rf_grid_parse(a->grid ? a->grid : CLI_RIG_GRID, &g, err, sizeof err) != RF_OK)
            return cli_fail("rig", "%s", err);
        if (g.n > CLI_RIG_MAX_LIST)
            return cli_fail("rig", "--grid: at most %d frequencies", CLI_RIG_MAX_LIST);
        *nf = g.n;
        for (i = 0; i < *nf; i++) f_hz[i] = rf_grid_at(&g, i);
    }
    for (i = 0; i < *nf; i++)   /* checked before any output: nothing partial on stdout */
        if (!(f_hz[i] >= RF_RIG_F_MIN_HZ && f_hz[i] <= RF_RIG_F_MAX_HZ))
            return cli_fail("rig", "frequency %.12g Hz outside the rig's range %g to %g Hz",
                            f_hz[i], RF_RIG_F_MIN_HZ, RF_RIG_F_MAX_HZ);
    return cli_rig_list("rig", "--amps", a->amps ? a->amps : default_amps, amps, namps,
                        CLI_RIG_MAX_LIST, 1);
}

int cli_rig_noise(const char *text, double *rel, double *phase_deg)
{
    double v[2];
    size_t n;
    int r;
    if ((r = cli_rig_list("rig", "--noise", text, v, &n, 2, 0)) != 0) return r;
    *rel = v[0];
    *phase_deg = n > 1 ? v[1] : 0;
    if (!(*rel >= 0 && *phase_deg >= 0))
        return cli_fail("rig", "--noise '%s': REL and PHASE_DEG must be >= 0", text);
    return 0;
}

int cli_rig_seed(const char *text, unsigned long long *seed)
{
    char *end;
    if (!text) return 0;
    if (text[0] == '-' || !(*seed = strtoull(text, &end, 10), *end == '\0' && end != text))
        return cli_fail("rig", "--seed '%s': must be a non-negative integer", text);
    return 0;
}

void cli_rig_describe_model(const cli_common *c, const rf_model *m)
{
    printf("# model: %s (%s car)\n", c->model_path, rf_model_kind_name(m->kind));
    for (int i = 0; i < c->nsets; i++) printf("# override: %s\n", c->sets[i]);
}

void cli_rig_describe_points(const cli_rig_args *a, const double *amps, size_t namps,
                             double noise_rel, double noise_phase_deg, unsigned long long seed)
{
    printf("# amps:");
    for (size_t i = 0; i < namps; i++) printf("%s%.12g", i ? "," : " ", amps[i]);
    printf(" m; frequencies: %s%s\n", a->freqs ? a->freqs : a->grid ? a->grid : CLI_RIG_GRID,
           a->freqs ? " Hz" : "");
    if (a->noise)
        printf("# noise: amp*(1 + %.12g N(0,1)), phase + %.12g deg N(0,1); mean + 0.1%% amp "
               "N(0,1), h2/h3 with a complex noise floor of 0.1%% amp; seed %llu\n", noise_rel,
               noise_phase_deg, seed);
    else
        printf("# noise: none\n");
}

void cli_rig_put_row(int csv, double f_hz, const char *input, double amp, const char *output,
                     const rf_rig_harmonics *h)
{
    cli_put_num(stdout, f_hz, csv, 1);
    if (input) printf(csv ? ",%s" : " %s", input);
    cli_put_num(stdout, amp, csv, 0);
    printf(csv ? ",%s" : " %s", output);
    cli_put_num(stdout, h->amp, csv, 0);
    cli_put_num(stdout, h->phase_deg, csv, 0);
    cli_put_num(stdout, h->mean, csv, 0);
    cli_put_num(stdout, h->h2_amp, csv, 0);
    cli_put_num(stdout, h->h3_amp, csv, 0);
    putchar('\n');
}

int cli_rig_series_noise(const char *text, double rel[2])
{
    size_t n = 0;
    int r;
    if ((r = cli_rig_list("rig", "--noise", text, rel, &n, 2, 0)) != 0) return r;
    if (!(rel[0] >= 0 && rel[1] >= 0 && rel[0] <= 10 && rel[1] <= 10))
        return cli_fail("rig", "--noise '%s': REL and IN_REL must be from 0 to 10", text);
    return 0;
}

int cli_rig_series_load(const char *path, const rf_system *s, rf_timeseries *ts, double *dt)
{
    char err[512];
    if (rf_timeseries_load_inputs(path, s, ts, err, sizeof err) != RF_OK)
        return cli_fail("rig", "--series %s", err);
    *dt = (ts->t[ts->n - 1] - ts->t[0]) / (double)(ts->n - 1);
    return 0;
}

static void series_progress(void *ctx, size_t done, size_t total)
{
    (void)total;
    cli_progress_step(ctx, done);
}

rf_rig_options cli_rig_series_options(cli_progress *p, size_t ns)
{
    rf_rig_options o = rf_rig_options_default();
    cli_progress_start(p, "rig", "samples", ns);
    if (p->on) {
        o.progress = series_progress;
        o.progress_ctx = p;
    }
    return o;
}

int cli_rig_series_fail(const char *path, size_t ns, double dt, rf_status st)
{
    return cli_fail("rig", "--series %s: cannot simulate %zu samples at %.6g Hz (%s; at most "
                    "%.0f integration steps)", path, ns, 1.0 / dt, rf_strerror(st),
                    RF_RIG_DRIVE_MAX_STEPS);
}

void cli_rig_describe_series(const char *noise_text, const double rel[2], const char *inputs,
                             unsigned long long seed, const rf_rig_info *info, const char *src)
{
    if (noise_text)
        printf("# noise: outputs + %.12g x their RMS N(0,1), %s + %.12g x their RMS N(0,1); "
               "seed %llu\n", rel[0], inputs, rel[1], seed);
    else
        printf("# noise: none\n");
    printf("# integrator: RK4, %zu steps per sample (h = %.6g s, fastest linearised mode "
           "%.6g Hz), %zu located stick-slip and kink events (%s)\n",
           info->steps_per_cycle, info->h_s, info->f_max_hz, info->events, src);
}

/* x plus rel times scale times N(0,1) (no draw when rel is 0). */
static double noisy(double x, double rel, double scale, rf_rng *gen)
{
    return x + (rel > 0 ? rel * scale * rf_rng_normal(gen) : 0);
}

void cli_rig_series_rows(int csv, const rf_timeseries *ts, const double *y, const int *outs,
                         size_t nout, const double rel[2], unsigned long long seed)
{
    const double *in[RF_MAX_WHEEL + 1];
    double rms_in[RF_MAX_WHEEL + 1], rms_out[RF_MAX_OUTPUT];
    size_t nin = 0, k, q, ns = ts->n;
    rf_rng gen = rf_rng_init(seed);
    for (q = 0; q < ts->nroad; q++) in[nin++] = ts->road[q];
    if (ts->act) in[nin++] = ts->act;
    for (q = 0; q < nin; q++) rms_in[q] = rf_rms(in[q], ns);
    for (q = 0; q < nout; q++) rms_out[q] = rf_rms(&y[(size_t)outs[q] * ns], ns);
    for (k = 0; k < ns; k++) {
        cli_put_num(stdout, ts->t[k], csv, 1);
        for (q = 0; q < nin; q++) cli_put_num(stdout, noisy(in[q][k], rel[1], rms_in[q], &gen), csv, 0);
        for (q = 0; q < nout; q++)
            cli_put_num(stdout, noisy(y[(size_t)outs[q] * ns + k], rel[0], rms_out[q], &gen), csv, 0);
        putchar('\n');
    }
}
