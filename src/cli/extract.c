/* ridefrf extract — the fundamentals of a rig time series as a MEASURED
 * table (doc/interface.md §11; method in include/ridefrf/sines.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "extract.h"
#include "ridefrf/sines.h"
#include "ridefrf/timeseries.h"

static const char *const extract_opts[] = {"--mode", "--settle", "--min-cycles",
                                           "--max-road-noise", "--max-amp-uncert", "--window",
                                           "--format", "--help", NULL};

/* Room for the warnings of one extraction (cut with "..." beyond). */
#define EXTRACT_WARN_MAX 16384

static void extract_help(void)
{
    rf_sines_options o = rf_sines_options_default();
    printf("usage: ridefrf extract MODEL TIMESERIES [options]\n\n"
           "Fundamentals of a rig time series, printed as a MEASURED table (the input of\n"
           "`ridefrf diagnose`, which also reads time series directly with these\n"
           "defaults).\n\n"
           "TIMESERIES: whitespace table, '#' comments; the last comment line before the\n"
           "data names the columns: 't zr' (s, m) then outputs of MODEL (zs_acc travel\n"
           "tire_force ...). Uniform sampling; values from static equilibrium (the mean\n"
           "column is the signal's mean). `ridefrf rig --timeseries` writes this format.\n\n"
           "Stepped sine: cycles are found from the upward zero crossings of zr; a new\n"
           "segment starts where the road's frequency or amplitude changes (more than\n"
           "0.2%% + one sample per cycle, 3%% in amplitude, or 4 times their scatter);\n"
           "single cycles between steps are skipped with a warning. Each segment drops\n"
           "its settle part, then over the largest whole number of cycles left (ending\n"
           "at the segment's end) the frequency is refined on zr and every column is\n"
           "fitted by least squares with harmonics 0..%d: amp, phase_deg (relative to\n"
           "the road, response = amp sin(2 pi f t + phase) for zr = A sin 2 pi f t),\n"
           "mean, h2_amp, h3_amp; road_amp_m is the fitted road amplitude, merged into\n"
           "levels within 2%% (rows rescaled to the level).\n"
           "Sine sweep: windows of a few cycles at the local frequency (quasi-steady;\n"
           "a sweep faster than a fraction of 4 pi zeta^2 fn^2 of the model's modes is\n"
           "refused).\n\n"
           "  --mode auto|stepped|sweep  (default auto: a sweep when the frequency never\n"
           "                          holds still)\n"
           "  --settle FRAC[,CYCLES]  settle part dropped from each segment: the larger\n"
           "                          of FRAC of its cycles and CYCLES (default %g,%g;\n"
           "                          0,0 for data already at steady state)\n"
           "  --min-cycles N          whole cycles needed after it (default %g): fewer is\n"
           "                          an error, 'too short'\n"
           "  --max-road-noise R      largest RMS of zr beyond its sine fit, relative to\n"
           "                          the fundamental's RMS (default %g): above, 'too noisy'\n"
           "  --max-amp-uncert R      largest relative standard error of an output's\n"
           "                          amplitude (default %g): above, that row is dropped\n"
           "                          with a warning\n"
           "  --window N              cycles per sweep window (default %g)\n"
           "  --format table|csv      gnuplot table (default) or CSV\n"
           "  -s key=value            override a model key (the modes bound the sweep rate)\n\n"
           "Errors (exit 2, nothing on stdout) name the file, the time range and the\n"
           "line: a segment too short or too noisy, a sweep too fast, a bad file.\n",
           RF_SINES_HARMONICS, o.settle_frac, o.settle_cycles, o.min_cycles, o.max_road_noise,
           o.max_amp_uncert, o.sweep_window_cycles);
}

static void print_warnings(const char *verb, const char *w)
{
    while (*w) {
        size_t len = strcspn(w, "\n");
        fprintf(stderr, "ridefrf %s: warning: %.*s\n", verb, (int)len, w);
        w += len;
        if (*w) w++;
    }
}

static rf_status extract_rows(const char *verb, const char *path, const rf_system *s,
                              const rf_sines_options *o, rf_measured *out, char *err,
                              size_t errlen)
{
    rf_timeseries ts;
    char *warn = malloc(EXTRACT_WARN_MAX);
    rf_status st;
    if (!warn) {
        snprintf(err, errlen, "%s: out of memory", path);
        return RF_ENOMEM;
    }
    st = rf_timeseries_load(path, s, &ts, err, errlen);
    if (st == RF_OK) {
        st = rf_sines_extract(&ts, s, o, out, err, errlen, warn, EXTRACT_WARN_MAX);
        rf_timeseries_free(&ts);
        if (st == RF_OK) print_warnings(verb, warn);
    }
    free(warn);
    return st;
}

rf_status cli_measured_load(const char *verb, const char *path, const rf_system *s,
                            rf_sines_mode mode, rf_measured *out, char *err, size_t errlen)
{
    int yes = 0;
    rf_sines_options o = rf_sines_options_default();
    rf_status st = rf_timeseries_sniff_file(path, &yes, err, errlen);
    o.mode = mode;
    if (st != RF_OK) return st;
    if (yes) return extract_rows(verb, path, s, &o, out, err, errlen);
    return rf_measured_load(path, s, out, err, errlen);
}

static int parse_ratio(const char *opt, const char *text, double *v, double lo, double hi)
{
    if (!cli_number(text, v) || !(*v >= lo && *v <= hi))
        return cli_fail("extract", "%s '%s': must be a number from %g to %g", opt, text, lo, hi);
    return 0;
}

int cli_extract(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "extract"};
    cli_common c = {0};
    const char *ts_path = NULL, *mode = NULL, *settle = NULL, *minc = NULL, *noise = NULL,
               *uncert = NULL, *window = NULL, *v;
    rf_sines_options o = rf_sines_options_default();
    rf_model m;
    rf_system s;
    rf_measured meas;
    size_t i;
    int r;
    char err[1024];

    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { extract_help(); return 0; }
        if ((r = cli_opt(&a, "--mode", 1, &mode)) || (r = cli_opt(&a, "--settle", 1, &settle)) ||
            (r = cli_opt(&a, "--min-cycles", 1, &minc)) ||
            (r = cli_opt(&a, "--max-road-noise", 1, &noise)) ||
            (r = cli_opt(&a, "--max-amp-uncert", 1, &uncert)) ||
            (r = cli_opt(&a, "--window", 1, &window))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        if (c.model_path && !ts_path && argv[a.i][0] != '-') {
            ts_path = argv[a.i++];
            continue;
        }
        if ((r = cli_common_arg(&a, &c)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, extract_opts);
    }
    if (mode) {
        if (strcmp(mode, "auto") == 0) o.mode = RF_SINES_AUTO;
        else if (strcmp(mode, "stepped") == 0) o.mode = RF_SINES_STEPPED;
        else if (strcmp(mode, "sweep") == 0) o.mode = RF_SINES_SWEEP;
        else return cli_fail("extract", "--mode '%s': auto, stepped or sweep", mode);
    }
    if (settle) {
        const char *comma = strchr(settle, ',');
        char buf[64];
        size_t len = comma ? (size_t)(comma - settle) : strlen(settle);
        if (len == 0 || len >= sizeof buf)
            return cli_fail("extract", "--settle '%s': expected FRAC[,CYCLES]", settle);
        memcpy(buf, settle, len);
        buf[len] = '\0';
        if ((r = parse_ratio("--settle", buf, &o.settle_frac, 0, 0.95)) != 0) return r;
        if (comma && (r = parse_ratio("--settle CYCLES", comma + 1, &o.settle_cycles, 0, 1e6)) != 0)
            return r;
    }
    if (minc && (r = parse_ratio("--min-cycles", minc, &o.min_cycles, 1, 1e6)) != 0) return r;
    if (noise && (r = parse_ratio("--max-road-noise", noise, &o.max_road_noise, 1e-9, 10)) != 0) return r;
    if (uncert && (r = parse_ratio("--max-amp-uncert", uncert, &o.max_amp_uncert, 1e-9, 10)) != 0) return r;
    if (window) {
        if ((r = parse_ratio("--window", window, &o.sweep_window_cycles, 2, 1000)) != 0) return r;
        if (o.sweep_window_cycles != floor(o.sweep_window_cycles))
            return cli_fail("extract", "--window '%s': a whole number of cycles", window);
    }
    if ((r = cli_load("extract", &c, &m, &s)) != 0) return r;
    if (!ts_path) return cli_fail("extract", "no TIMESERIES file given (see ridefrf extract --help)");
    if (extract_rows("extract", ts_path, &s, &o, &meas, err, sizeof err) != RF_OK) {
        fprintf(stderr, "ridefrf extract: %s\n", err);
        return CLI_EXIT_USAGE;
    }

    if (!c.csv) {
        printf("# ridefrf %s extract\n# model: %s\n# time series: %s\n", RF_VERSION,
               c.model_path, ts_path);
        printf("# settle: %g of each segment, at least %g cycles; then >= %g whole cycles; "
               "least squares with harmonics 0..%d\n", o.settle_frac, o.settle_cycles,
               o.min_cycles, RF_SINES_HARMONICS);
        printf("# amp: fundamental amplitude (SI units of the output); phase_deg: relative to "
               "the road displacement, (-180, 180]\n");
        printf("# mean: response mean (the series are taken from static equilibrium); h2_amp, "
               "h3_amp: 2nd/3rd harmonic amplitudes\n");
        printf("# f_hz road_amp_m output amp phase_deg mean h2_amp h3_amp\n");
    } else {
        printf("f_hz,road_amp_m,output,amp,phase_deg,mean,h2_amp,h3_amp\n");
    }
    for (i = 0; i < meas.n; i++) {
        const rf_meas_row *q = &meas.rows[i];
        rf_output out;
        rf_system_output(&s, q->output, &out);
        cli_put_num(stdout, q->f_hz, c.csv, 1);
        cli_put_num(stdout, q->road_amp_m, c.csv, 0);
        printf(c.csv ? ",%s" : " %s", out.name);
        cli_put_num(stdout, q->amp, c.csv, 0);
        cli_put_num(stdout, q->phase_deg, c.csv, 0);
        cli_put_num(stdout, q->mean, c.csv, 0);
        cli_put_num(stdout, q->h2_amp, c.csv, 0);
        cli_put_num(stdout, q->h3_amp, c.csv, 0);
        putchar('\n');
    }
    rf_measured_free(&meas);
    return fflush(stdout) == 0 ? 0 : cli_fail("extract", "write error on stdout");
}
