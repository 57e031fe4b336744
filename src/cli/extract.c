/* ridefrf extract — the fundamentals of a rig time series as a MEASURED
 * table (doc/interface.md §11; method in include/ridefrf/sines.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "extract.h"
#include "ridefrf/estimate.h"
#include "ridefrf/sines.h"
#include "ridefrf/timeseries.h"
#include "ridefrf/welch.h"

static const char *const extract_opts[] = {"--mode", "--settle", "--min-cycles",
                                           "--max-road-noise", "--max-amp-uncert", "--window",
                                           "--estimator", "--band", "--segment", "--format",
                                           "--help", NULL};

/* Room for the warnings of one extraction (cut with "..." beyond). */
#define EXTRACT_WARN_MAX 16384

static void extract_help(void)
{
    rf_sines_options o = rf_sines_options_default();
    printf("usage: ridefrf extract MODEL TIMESERIES [options]\n\n"
           "Fundamentals of a rig time series, printed as a MEASURED table (the input of\n"
           "`ridefrf diagnose`, which also reads time series directly), or with\n"
           "--estimator (and for random or multisine roads) its frequency response.\n\n"
           "TIMESERIES: whitespace table, '#' comments; the last comment line before the\n"
           "data names the columns: 't zr' (s, m) then outputs of MODEL (zs_acc travel\n"
           "tire_force ...) and optionally 'actuator' (the measured actuator force, N).\n"
           "Uniform sampling; values from static equilibrium (the mean column is the\n"
           "signal's mean). `ridefrf rig --timeseries` writes this format.\n\n"
           "Mode (--mode auto, the default, detects it from the road and prints which it\n"
           "chose, and why, in the header): broadband when the road is no sine from\n"
           "crossing to crossing; a sweep when the cycle frequencies drift one way (a\n"
           "quadratic in time fits runs of 25 cycles with a significant slope); else\n"
           "stepped.\n"
           "Stepped sine: cycles are found from the upward zero crossings of zr; a new\n"
           "segment starts where the road's frequency or amplitude changes (more than\n"
           "0.2%% + one sample per cycle, 3%% in amplitude, or 4 times their scatter);\n"
           "single cycles between steps are skipped with a warning. Each segment drops\n"
           "its settle part, then over the largest whole number of cycles left (ending\n"
           "at the segment's end) the frequency is refined on zr and every column is\n"
           "fitted by least squares with harmonics 0..%d: amp, phase_deg (relative to\n"
           "the road, response = amp sin(2 pi f t + phase) for zr = A sin 2 pi f t),\n"
           "mean, h2_amp, h3_amp; road_amp_m is the fitted road amplitude, merged into\n"
           "levels within 2%% (rows rescaled to the level). The road's harmonics (a\n"
           "distorted plate) are measured, not noise.\n"
           "Sine sweep, any rate: windows of a few cycles give the local frequency, the\n"
           "road amplitude, mean and harmonics; amp and phase_deg come from the local\n"
           "rational estimate of the frequency response on the whole record's DFT\n"
           "(no quasi-steady assumption; an actuator column is separated as a second\n"
           "input).\n"
           "Broadband (random, multisine): the frequency response table below (lrm).\n\n",
           RF_SINES_HARMONICS);
    printf("  --mode auto|stepped|sweep|broadband\n"
           "  --settle FRAC[,CYCLES]  settle part dropped from each segment: the larger\n"
           "                          of FRAC of its cycles and CYCLES (default %g,%g;\n"
           "                          0,0 for data already at steady state)\n"
           "  --min-cycles N          whole cycles needed after it (default %g): fewer is\n"
           "                          an error, 'too short'\n"
           "  --max-road-noise R      largest RMS of zr beyond its fitted harmonics,\n"
           "                          relative to the fundamental's RMS (default %g):\n"
           "                          above, 'too noisy'\n"
           "  --max-amp-uncert R      largest relative standard error of an output's\n"
           "                          amplitude (default %g): above, that row is dropped\n"
           "                          with a warning\n"
           "  --window N              cycles per sweep window (default %g)\n"
           "  --estimator lrm|lpm|h1|h2  write the frequency response of every output\n"
           "                          to each input instead: lrm, lpm = local rational\n"
           "                          or polynomial method on the record's DFT (no\n"
           "                          window, transient modelled; lrm also follows a\n"
           "                          resonance sharper than its 17 bins); h1, h2 =\n"
           "                          Welch, Hann, 50%% overlap (h2:\n"
           "                          one input only). Columns: f_hz input output amp\n"
           "                          phase_deg coherence partial_coherence rel_err cond\n"
           "                          (amp per metre of road or per newton of actuator;\n"
           "                          coherence: ordinary with one input, multiple with\n"
           "                          two; cond: condition number of the inputs'\n"
           "                          cross-spectral matrix); one gnuplot index per\n"
           "                          (output, input)\n"
           "  --band F1:F2            Hz, the estimate's band (default: where the inputs\n"
           "                          carry power above 1%% of their peak)\n"
           "  --segment N             h1/h2 segment length in samples, a power of two\n"
           "                          (default: the largest with >= 15 segments)\n"
           "  --format table|csv      gnuplot table (default) or CSV\n"
           "  -s key=value            override a model key\n\n"
           "Errors (exit 2, nothing on stdout) name the file, the time range and the\n"
           "line: a segment too short or too noisy, a bad file or option.\n",
           o.settle_frac, o.settle_cycles, o.min_cycles, o.max_road_noise,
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

cli_extract_options cli_extract_defaults(void)
{
    cli_extract_options o;
    o.sines = rf_sines_options_default();
    o.estimator = CLI_EST_NONE;
    o.band_lo_hz = o.band_hi_hz = NAN;
    o.segment = 0;
    o.record = 0;
    return o;
}

static int parse_ratio(const char *verb, const char *opt, const char *text, double *v,
                       double lo, double hi)
{
    if (!cli_number(text, v) || !(*v >= lo && *v <= hi))
        return cli_fail(verb, "%s '%s': must be a number from %g to %g", opt, text, lo, hi);
    return 0;
}

int cli_extract_arg(cli_args *a, cli_extract_options *o, int with_estimator)
{
    const char *v, *verb = a->verb;
    rf_sines_options *so = &o->sines;
    int r;
    if ((r = cli_opt(a, "--mode", 1, &v)) != 0) {
        if (r < 0) return -1;
        if (strcmp(v, "auto") == 0) so->mode = RF_SINES_AUTO;
        else if (strcmp(v, "stepped") == 0) so->mode = RF_SINES_STEPPED;
        else if (strcmp(v, "sweep") == 0) so->mode = RF_SINES_SWEEP;
        else if (strcmp(v, "broadband") == 0) so->mode = RF_SINES_BROADBAND;
        else if (!with_estimator && strcmp(v, "record") == 0) o->record = 1;
        else {
            cli_fail(verb, "--mode '%s': auto, stepped, sweep%s", v,
                     with_estimator ? " or broadband" : ", broadband or record");
            return -1;
        }
        return 1;
    }
    if ((r = cli_opt(a, "--settle", 1, &v)) != 0) {
        const char *comma;
        char buf[64];
        size_t len;
        if (r < 0) return -1;
        comma = strchr(v, ',');
        len = comma ? (size_t)(comma - v) : strlen(v);
        if (len == 0 || len >= sizeof buf) {
            cli_fail(verb, "--settle '%s': expected FRAC[,CYCLES]", v);
            return -1;
        }
        memcpy(buf, v, len);
        buf[len] = '\0';
        if (parse_ratio(verb, "--settle", buf, &so->settle_frac, 0, 0.95) ||
            (comma && parse_ratio(verb, "--settle CYCLES", comma + 1, &so->settle_cycles, 0, 1e6)))
            return -1;
        return 1;
    }
    if ((r = cli_opt(a, "--min-cycles", 1, &v)) != 0)
        return r < 0 || parse_ratio(verb, "--min-cycles", v, &so->min_cycles, 1, 1e6) ? -1 : 1;
    if ((r = cli_opt(a, "--max-road-noise", 1, &v)) != 0)
        return r < 0 || parse_ratio(verb, "--max-road-noise", v, &so->max_road_noise, 1e-9, 10)
                   ? -1 : 1;
    if ((r = cli_opt(a, "--max-amp-uncert", 1, &v)) != 0)
        return r < 0 || parse_ratio(verb, "--max-amp-uncert", v, &so->max_amp_uncert, 1e-9, 10)
                   ? -1 : 1;
    if ((r = cli_opt(a, "--window", 1, &v)) != 0) {
        if (r < 0 || parse_ratio(verb, "--window", v, &so->sweep_window_cycles, 2, 1000)) return -1;
        if (so->sweep_window_cycles != floor(so->sweep_window_cycles)) {
            cli_fail(verb, "--window '%s': a whole number of cycles", v);
            return -1;
        }
        return 1;
    }
    if (!with_estimator) return 0;
    if ((r = cli_opt(a, "--estimator", 1, &v)) != 0) {
        if (r < 0) return -1;
        if (strcmp(v, "lrm") == 0) o->estimator = CLI_EST_LRM;
        else if (strcmp(v, "lpm") == 0) o->estimator = CLI_EST_LPM;
        else if (strcmp(v, "h1") == 0) o->estimator = CLI_EST_H1;
        else if (strcmp(v, "h2") == 0) o->estimator = CLI_EST_H2;
        else {
            cli_fail(verb, "--estimator '%s': lrm, lpm, h1 or h2", v);
            return -1;
        }
        return 1;
    }
    if ((r = cli_opt(a, "--band", 1, &v)) != 0) {
        const char *colon;
        char buf[64];
        size_t len;
        if (r < 0) return -1;
        colon = strchr(v, ':');
        len = colon ? (size_t)(colon - v) : 0;
        if (!colon || len == 0 || len >= sizeof buf) {
            cli_fail(verb, "--band '%s': expected F1:F2 (Hz)", v);
            return -1;
        }
        memcpy(buf, v, len);
        buf[len] = '\0';
        if (!cli_number(buf, &o->band_lo_hz) || !cli_number(colon + 1, &o->band_hi_hz) ||
            !(o->band_lo_hz > 0) || !(o->band_hi_hz > o->band_lo_hz) || !isfinite(o->band_hi_hz)) {
            cli_fail(verb, "--band '%s': F1:F2 with 0 < F1 < F2 (Hz)", v);
            return -1;
        }
        return 1;
    }
    if ((r = cli_opt(a, "--segment", 1, &v)) != 0) {
        double n;
        if (r < 0) return -1;
        if (!cli_number(v, &n) || !(n >= RF_WELCH_MIN_SEG && n <= RF_WELCH_MAX_SEG) ||
            n != floor(n) || ((size_t)n & ((size_t)n - 1)) != 0) {
            cli_fail(verb, "--segment '%s': a power of two from %d to %d samples", v,
                     RF_WELCH_MIN_SEG, RF_WELCH_MAX_SEG);
            return -1;
        }
        o->segment = (size_t)n;
        return 1;
    }
    return 0;
}

/* The mode of ts: o's, or detected (*why set) for auto. */
static rf_status series_mode(const rf_timeseries *ts, const rf_sines_options *o,
                             rf_sines_mode *mode, char *why, size_t whylen, char *err,
                             size_t errlen)
{
    *mode = o->mode;
    if (o->mode != RF_SINES_AUTO) {
        snprintf(why, whylen, "as asked (--mode)");
        return RF_OK;
    }
    return rf_sines_detect(ts, mode, why, whylen, err, errlen);
}

static rf_status extract_rows(const char *verb, const rf_timeseries *ts, const rf_system *s,
                              const rf_sines_options *o, rf_measured *out, char *err,
                              size_t errlen)
{
    char *warn = malloc(EXTRACT_WARN_MAX);
    rf_status st;
    if (!warn) {
        snprintf(err, errlen, "%s: out of memory", ts->source);
        return RF_ENOMEM;
    }
    st = rf_sines_extract(ts, s, o, out, err, errlen, warn, EXTRACT_WARN_MAX);
    if (st == RF_OK) print_warnings(verb, warn);
    free(warn);
    return st;
}

rf_status cli_measured_load(const char *verb, const char *path, const rf_system *s,
                            const rf_sines_options *o, rf_measured *out, char *mode_note,
                            size_t notelen, char *err, size_t errlen)
{
    int yes = 0;
    rf_timeseries ts;
    rf_sines_options so = *o;
    char why[512];
    rf_status st = rf_timeseries_sniff_file(path, &yes, err, errlen);
    if (mode_note && notelen) mode_note[0] = '\0';
    if (st != RF_OK) return st;
    if (!yes) return rf_measured_load(path, s, out, err, errlen);
    if ((st = rf_timeseries_load(path, s, &ts, err, errlen)) != RF_OK) return st;
    st = series_mode(&ts, o, &so.mode, why, sizeof why, err, errlen);
    if (st == RF_OK) {
        if (mode_note) snprintf(mode_note, notelen, "%s (%s)", rf_sines_mode_name(so.mode), why);
        st = extract_rows(verb, &ts, s, &so, out, err, errlen);
    }
    rf_timeseries_free(&ts);
    return st;
}

/* ---- the frequency-response table (--estimator, broadband roads) ------- */

static const char *const est_names[] = {"none", "lpm", "h1", "h2", "lrm"};

/* One estimate per (output, bin): h, coherence, partial, rel_err, cond of
 * either estimator in one layout. */
typedef struct {
    double f_hz, coherence, partial[2], rel_err[2], cond;
    double complex h[2];
} est_row;

static rf_status estimate_output(const cli_extract_options *o, const rf_timeseries *ts,
                                 size_t c, double lo, double hi, size_t seg, est_row *rows,
                                 size_t max, size_t *n)
{
    const double *u[2] = {ts->zr, ts->act};
    size_t ni = ts->act ? 2 : 1, i;
    double dt = (ts->t[ts->n - 1] - ts->t[0]) / (double)(ts->n - 1);
    rf_status st;
    if (o->estimator == CLI_EST_LPM || o->estimator == CLI_EST_LRM) {
        rf_est_bin *b = malloc(max * sizeof *b);
        if (!b) return RF_ENOMEM;
        st = (o->estimator == CLI_EST_LRM ? rf_estimate_lrm : rf_estimate_lpm)(
            u, ni, ts->y[c], ts->n, dt, lo, hi, b, max, n);
        for (i = 0; st == RF_OK && i < *n; i++) {
            rows[i].f_hz = b[i].f_hz;
            rows[i].h[0] = b[i].h[0];
            rows[i].h[1] = b[i].h[1];
            rows[i].coherence = b[i].coherence;
            rows[i].partial[0] = rows[i].partial[1] = NAN;
            rows[i].rel_err[0] = b[i].rel_err[0];
            rows[i].rel_err[1] = b[i].rel_err[1];
            rows[i].cond = b[i].cond;
        }
        free(b);
        return st;
    }
    {
        rf_welch_bin *b = malloc(max * sizeof *b);
        if (!b) return RF_ENOMEM;
        st = rf_welch_frf(u, ni, ts->y[c], ts->n, dt, seg,
                          o->estimator == CLI_EST_H2 ? RF_WELCH_H2 : RF_WELCH_H1, lo, hi, b, max, n);
        for (i = 0; st == RF_OK && i < *n; i++) {
            rows[i].f_hz = b[i].f_hz;
            rows[i].h[0] = b[i].h[0];
            rows[i].h[1] = b[i].h[1];
            rows[i].coherence = b[i].coherence;
            rows[i].partial[0] = b[i].partial[0];
            rows[i].partial[1] = b[i].partial[1];
            rows[i].rel_err[0] = b[i].rel_err[0];
            rows[i].rel_err[1] = b[i].rel_err[1];
            rows[i].cond = b[i].cond;
        }
        free(b);
        return st;
    }
}

static int write_estimate(const cli_common *c, const cli_extract_options *o,
                          const rf_system *s, const rf_timeseries *ts, const char *mode_note)
{
    const double *u[2] = {ts->zr, ts->act};
    size_t ni = ts->act ? 2 : 1, seg = 0, max, out_i, in_i, i, block = 0, n[RF_TS_MAX_OUT];
    double dt = (ts->t[ts->n - 1] - ts->t[0]) / (double)(ts->n - 1), lo = o->band_lo_hz,
           hi = o->band_hi_hz;
    est_row *rows;
    if (o->estimator == CLI_EST_H2 && ts->act)
        return cli_fail("extract", "%s: --estimator h2 needs one input; the record has an "
                        "actuator column too (use h1 or lpm)", ts->source);
    int local = o->estimator == CLI_EST_LPM || o->estimator == CLI_EST_LRM;
    if (!local) {
        seg = o->segment ? o->segment : rf_welch_segment(ts->n);
        if (seg == 0 || ts->n < seg || (ts->n - seg) / (seg / 2) + 1 < RF_WELCH_MIN_AVG)
            return cli_fail("extract", "%s: %zu samples are too few for %s (segments of %zu "
                            "samples, at least %d of them)", ts->source, ts->n,
                            est_names[o->estimator], seg ? seg : (size_t)RF_WELCH_MIN_SEG,
                            RF_WELCH_MIN_AVG);
    }
    if (isnan(lo) && rf_estimate_band(u, ni, ts->n, dt, &lo, &hi) != RF_OK)
        return cli_fail("extract", "%s: the inputs carry no power to estimate from",
                        ts->source);
    max = local ? ts->n / 2 + 1 : seg / 2 + 1;
    if (max > SIZE_MAX / sizeof *rows / ts->nout) return cli_fail("extract", "out of memory");
    rows = malloc(max * ts->nout * sizeof *rows);
    if (!rows) return cli_fail("extract", "out of memory");
    for (out_i = 0; out_i < ts->nout; out_i++) {   /* every estimate before any output */
        rf_status st = estimate_output(o, ts, out_i, lo, hi, seg, rows + out_i * max, max,
                                       &n[out_i]);
        if (st != RF_OK) {
            free(rows);
            return cli_fail("extract", "%s: %s", ts->source,
                            st == RF_EINVAL ? "no frequency bin in the band" : rf_strerror(st));
        }
    }
    if (!c->csv) {
        printf("# ridefrf %s extract: frequency response estimate\n# model: %s\n# time series: "
               "%s\n", RIDEFRF_VERSION_STRING, c->model_path, ts->source);
        if (mode_note) printf("# mode: %s\n", mode_note);
        if (o->estimator == CLI_EST_LPM)
            printf("# estimator: lpm (local polynomial method on the record's DFT, %d bins "
                   "either side, degree %d); band %.6g-%.6g Hz\n", RF_EST_HALF_WIDTH,
                   RF_EST_DEGREE, lo, hi);
        else if (o->estimator == CLI_EST_LRM)
            printf("# estimator: lrm (local rational method on the record's DFT, %d bins "
                   "either side, numerators of degree %d, denominator of degree %d); band "
                   "%.6g-%.6g Hz\n", RF_EST_LRM_HALF_WIDTH, RF_EST_DEGREE, RF_EST_LRM_DEN, lo, hi);
        else
            printf("# estimator: %s (Welch, Hann, 50%% overlap, segments of %zu samples = "
                   "%.6g s, %zu averaged); band %.6g-%.6g Hz\n", est_names[o->estimator], seg,
                   (double)seg * dt, (ts->n - seg) / (seg / 2) + 1, lo, hi);
        printf("# inputs: road (m)%s; amp per unit input (SI units of the output per m or "
               "per N), phase_deg (-180, 180]\n", ts->act ? ", actuator (N, as recorded)" : "");
        printf("# coherence: %s; partial_coherence per input (nan for lrm, lpm); rel_err: "
               "standard error of amp / amp; cond: condition number of the inputs' "
               "cross-spectral matrix\n", ni == 2 ? "multiple" : "ordinary");
    } else {
        printf("f_hz,input,output,amp,phase_deg,coherence,partial_coherence,rel_err,cond\n");
    }
    for (out_i = 0; out_i < ts->nout; out_i++) {
        rf_output oo;
        rf_system_output(s, ts->out[out_i], &oo);
        for (in_i = 0; in_i < ni; in_i++) {
            const char *iname = in_i ? "actuator" : "road";
            if (!c->csv) {
                if (block) fputs("\n\n", stdout);
                printf("# index %zu: output %s, input %s\n# f_hz input output amp phase_deg "
                       "coherence partial_coherence rel_err cond\n", block, oo.name, iname);
            }
            block++;
            for (i = 0; i < n[out_i]; i++) {
                const est_row *q = &rows[out_i * max + i];
                cli_put_num(stdout, q->f_hz, c->csv, 1);
                printf(c->csv ? ",%s,%s" : " %s %s", iname, oo.name);
                cli_put_magphase(stdout, q->h[in_i], c->csv);
                cli_put_num(stdout, q->coherence, c->csv, 0);
                cli_put_num(stdout, q->partial[in_i], c->csv, 0);
                cli_put_num(stdout, q->rel_err[in_i], c->csv, 0);
                cli_put_num(stdout, q->cond, c->csv, 0);
                putchar('\n');
            }
        }
    }
    free(rows);
    return fflush(stdout) == 0 ? 0 : cli_fail("extract", "write error on stdout");
}

int cli_extract(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "extract"};
    cli_common c = {0};
    const char *ts_path = NULL, *v;
    cli_extract_options o = cli_extract_defaults();
    rf_model m;
    rf_system s;
    rf_measured meas;
    rf_timeseries ts;
    rf_sines_options so;
    size_t i;
    int r;
    char err[1024], why[512], note[600];

    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { extract_help(); return 0; }
        if ((r = cli_extract_arg(&a, &o, 1)) != 0) {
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
    if ((r = cli_load("extract", &c, &m, &s)) != 0) return r;
    if (!ts_path) return cli_fail("extract", "no TIMESERIES file given (see ridefrf extract --help)");
    if (rf_timeseries_load(ts_path, &s, &ts, err, sizeof err) != RF_OK)
        return cli_fail("extract", "%s", err);
    if (ts.nroad > 1) {
        rf_timeseries_free(&ts);
        return cli_fail("extract", "%s: a %s car's record (one road per wheel pad): extract "
                        "reads quarter-car time series; diagnose takes this record as it is",
                        ts_path, rf_model_kind_name(m.kind));
    }
    so = o.sines;
    if (series_mode(&ts, &o.sines, &so.mode, why, sizeof why, err, sizeof err) != RF_OK) {
        rf_timeseries_free(&ts);
        return cli_fail("extract", "%s", err);
    }
    snprintf(note, sizeof note, "%s (%s)", rf_sines_mode_name(so.mode), why);
    if (o.estimator != CLI_EST_NONE || so.mode == RF_SINES_BROADBAND) {
        if (o.estimator == CLI_EST_NONE) o.estimator = CLI_EST_LRM;
        r = write_estimate(&c, &o, &s, &ts, note);
        rf_timeseries_free(&ts);
        return r;
    }
    if (extract_rows("extract", &ts, &s, &so, &meas, err, sizeof err) != RF_OK) {
        rf_timeseries_free(&ts);
        return cli_fail("extract", "%s", err);
    }
    rf_timeseries_free(&ts);

    if (!c.csv) {
        printf("# ridefrf %s extract\n# model: %s\n# time series: %s\n", RIDEFRF_VERSION_STRING,
               c.model_path, ts_path);
        printf("# mode: %s\n", note);
        printf("# settle: %g of each segment, at least %g cycles; then >= %g whole cycles; "
               "least squares with harmonics 0..%d\n", so.settle_frac, so.settle_cycles,
               so.min_cycles, RF_SINES_HARMONICS);
        if (so.mode == RF_SINES_SWEEP)
            printf("# sweep: amp, phase_deg from the local rational estimate on the record's "
                   "DFT%s; mean, h2_amp, h3_amp from windows of %g cycles\n",
                   ts.act ? " (actuator separated)" : "", so.sweep_window_cycles);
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
