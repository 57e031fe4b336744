/* ridefrf diagnose — locate and explain the model/rig gap (doc/interface.md §12). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "diagnose_batch.h"
#include "diagnose_fourposter.h"
#include "diagnose_report.h"
#include "diagnose_records.h"
#include "extract.h"
#include "ridefrf/diagnose.h"
#include "ridefrf/json.h"
#include "ridefrf/text.h"
#include "ridefrf/timeseries.h"

static const char *const diag_opts[] = {"--json", "--table", "--candidates", "--holdout",
                                        "--holdout-table", "--holdout-series", "--mode",
                                        "--settle", "--min-cycles", "--max-road-noise",
                                        "--max-amp-uncert", "--window", "-j", "--batch", "--shard",
                                        "--help", NULL};
#define DIAG_MAX_DATA 64

static void diag_help(void)
{
    printf("usage: ridefrf diagnose MODEL DATA [DATA ...] [--json] [--table FILE]\n"
           "                        [--candidates e1,e2,...] [--mode M] [-j N] [-s key=value]\n"
           "                        [extraction options of `ridefrf extract`]\n"
           "                        [--holdout DATA] [--holdout-table FILE]\n"
           "                        [--holdout-series FILE]\n"
           "       ridefrf diagnose --batch LIST [--shard i/n] [options for every case]\n\n"
           "Where the gap between a MODEL and rig measurements lies, which\n"
           "unmodelled effect explains it, and how far it shrinks once added.\n\n"
           "MEASURED: whitespace table, '#' comments; the last comment line before the\n"
           "data names the columns (default: f_hz road_amp_m output amp phase_deg);\n"
           "optional columns mean, h2_amp, h3_amp. Several road amplitudes expected.\n"
           "A time series (header '# t zr OUTPUT...') is read as `ridefrf extract` does.\n\n"
           "Records of any excitation (chirps, random, multisine; a time series with an\n"
           "`actuator` column - the recorded force, its sign and gain unknown; several\n"
           "DATA; --holdout; or --mode record) are diagnosed by model updating instead\n"
           "(doc/diagnose.md): the model driven by each record's measured inputs in the\n"
           "time domain, the keys the data determine (QR with column pivoting of the\n"
           "sensitivities; the rest kept at the file's values and said so) added one at\n"
           "a time while the cross-validated loss falls by 5 %%, actuator_gain and\n"
           "sensor offsets eliminated in closed form; gaps in dB against a local\n"
           "polynomial FRF estimate. Effects there are param_KEY and\n"
           "param_actuator_gain, and one nonlinear effect on quarter cars. Half and full\n"
           "cars: a time series with one road column per wheel pad ('# t zr_f zr_r\n"
           "OUTPUT...', '# t zr_fl zr_fr zr_rl zr_rr OUTPUT...') takes this route, every\n"
           "pad an input; gaps per output and pad (JSON 'gaps'). Free-decay records\n"
           "(a drop: the road still, no actuator, every DOF a column, the first row\n"
           "the released state) are fitted from that state; their gaps are the decay's\n"
           "amplitude per half-cycle, with its frequency and decrement (JSON 'decay',\n"
           "'friction_signature').\n"
           "  --mode M          auto (default: detected, and said in the report),\n"
           "                    stepped, sweep: how a single time series is read\n"
           "                    into rows; broadband or record: model updating\n"
           "  --settle, --min-cycles, --max-road-noise, --max-amp-uncert, --window\n"
           "                    as in `ridefrf extract` (see its --help)\n"
           "  --holdout DATA    a record that takes part in no fit, predicted by the\n"
           "                    final model (JSON 'holdout')\n"
           "  --holdout-table FILE   its road FRF: estimate, bare and fitted model\n"
           "                    (a free decay: its amplitude per half-cycle instead)\n"
           "  --holdout-series FILE  the final model driven by its measured inputs\n\n"
           "Method (doc/diagnose.md): the scatter is estimated from the data (second\n"
           "differences across frequency, the harmonic noise floor); the middle road\n"
           "amplitude (the larger of two) and every third frequency of the others are\n"
           "held out of every fit; each effect is fitted on the other rows with a robust\n"
           "loss over the fundamentals, phases, harmonics and mean drift - linear\n"
           "effects exactly in the frequency domain, nonlinear ones with the virtual rig\n"
           "after a describing-function coarse search - and ranked by its held-out loss\n"
           "plus 2 per parameter; among candidates within the scatter of the best the\n"
           "simplest wins, so 'none' wins when nothing beats the bare model.\n\n"
           );
    printf("Half and full cars (four-poster rigs): MEASURED with an `input` column\n"
           "(default: f_hz input road_amp_m output amp phase_deg): a wheel pad alone\n"
           "(f, r; fl, fr, rl, rr) or a pattern of all pads (heave, pitch; full car also\n"
           "roll, warp), phases relative to the fl (f) pad. Each row is predicted as\n"
           "the FRF of its output to its pads; candidates none, param_KEY for every\n"
           "key of the model, tire_damping_f/_r where the model has none and\n"
           "damper_topmount_C at each corner C; when the gap depends on the pad\n"
           "amplitude, or the rows' means and harmonics (mean, h2_amp, h3_amp, read\n"
           "where given) exceed their scatter, also friction_susp_C, friction_body_C,\n"
           "tire_liftoff_C, tire_stiffening_C and damper_asym_C (c_comp, c_reb:\n"
           "the fundamental sees only their mean, the mean and 2nd harmonic their\n"
           "difference), screened by describing functions, the best two fitted with\n"
           "the four-poster rig. Keys the data cannot see (roll inertia,\n"
           "tracks, bars under heave and pitch alone) are listed as undetermined; a\n"
           "corner that bounce and pitch under heave and pitch cannot tell from its\n"
           "mirror is unsure (the two corners' fits tie); gaps per output, input and\n"
           "band.\n\n"
           "--batch LIST: the diagnoses of LIST, one a line: 'MODEL DATA... [options]',\n"
           "the words of a lone run, split at blanks ('#' comments to the end of the\n"
           "line; paths relative to where the batch runs). Options given with --batch\n"
           "apply to every line (a line's own options win). Every line is checked\n"
           "(its model, its data) before any output; a bad one is reported as\n"
           "LIST:LINE. Each report follows a line '# case K (LIST line N): WORDS';\n"
           "with --json one line per case, {\"batch\": {\"case\": K, ...}, the\n"
           "report's keys}.\n"
           "  --shard i/n       only the i-th of n contiguous parts of the cases; the\n"
           "                    shards' outputs concatenated in order equal the whole\n"
           "                    batch's (examples/slurm/diagnose.sbatch)\n\n"
           "Limits: at least %d rows, and fewer than %d are reported as unsure; test\n"
           "frequencies within the rig's 0.01 to 1000 Hz.\n\n"
           "  --json            one JSON object (doc/interface.md §12)\n"
           "  --table FILE      measured, bare and fitted amplitudes and phases per row,\n"
           "                    one gnuplot index per (output, amplitude): see\n"
           "                    scripts/diagnose.gp\n"
           "  -j N              run the virtual rig on N threads (default:\n"
           "                    $RIDEFRF_THREADS, else the number of cores); the output\n"
           "                    is the same byte for byte for every N\n"
           "  --candidates L    only these effects (default: all; half and full cars:\n"
           "                    the names above), quarter car:", RF_DIAG_MIN_ROWS,
           RF_DIAG_FEW_ROWS);
    for (int e = 0; e < RF_EFFECT_COUNT; e++) printf("%s%s", e % 5 ? " " : "\n                      ", rf_effect_name((rf_effect)e));
    printf("\n");
}

typedef struct {
    rf_effect *out;
    size_t n;
} cand_set;

static int add_candidate(void *ctx, const char *name, size_t len)
{
    cand_set *l = ctx;
    int e = rf_effect_find(name);
    if (e < 0) {
        const char *names[RF_EFFECT_COUNT], *near;
        for (int i = 0; i < RF_EFFECT_COUNT; i++) names[i] = rf_effect_name((rf_effect)i);
        near = rf_text_nearest(name, len, names, RF_EFFECT_COUNT);
        return cli_fail("diagnose", "--candidates: unknown effect '%s'%s%s%s", name,
                        near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
    }
    for (size_t i = 0; i < l->n; i++)
        if (l->out[i] == (rf_effect)e)
            return cli_fail("diagnose", "--candidates: '%s' given twice", name);
    l->out[l->n++] = (rf_effect)e;
    return 0;
}

static int parse_candidates(const char *list, rf_effect *out, size_t *n)
{
    cand_set l = {out, 0};
    char name[40];
    int r = cli_diag_candidates(list, name, sizeof name, add_candidate, &l);
    *n = l.n;
    return r;
}

static int write_json(const rf_diagnosis *d, const rf_system *s, const char *mode_note)
{
    rf_json j;
    rf_output o;
    const rf_diag_candidate *best = &d->cand[0];
    size_t i;
    rf_system_output(s, d->gap_output, &o);
    rf_json_init(&j, stdout);
    rf_json_begin_object(&j);
    cli_json_gaps(&j, d->gap_before_db, d->final_gap_after_db, d->heldout_gap_before_db,
                  d->final_heldout_gap_after_db, o.name, NULL, d->gap_f_lo_hz, d->gap_f_hi_hz,
                  d->gap_band);
    /* effect and params are the final model's first term (equal to the
       chosen candidate's refit unless a second term was added) */
    rf_json_key(&j, "effect"); rf_json_string(&j, rf_effect_name(best->effect));
    if (d->neffects) {   /* the final model's first term */
        rf_json_key(&j, "params"); cli_json_effect_params(&j, d->effects[0].effect, d->effects[0].p);
        rf_json_key(&j, "params_sigma");
        cli_json_effect_params(&j, d->effects[0].effect, d->effects_sigma[0]);
    } else {
        rf_json_key(&j, "params"); cli_json_effect_params(&j, best->effect, best->params);
        rf_json_key(&j, "params_sigma"); cli_json_effect_params(&j, best->effect, best->sigma);
    }
    cli_json_unsure(&j, d->unsure, rf_diag_why_text(d->why));
    rf_json_key(&j, "effects");
    rf_json_begin_array(&j);
    for (i = 0; i < d->neffects; i++) {
        const rf_effect_term *t = &d->effects[i];
        rf_json_begin_object(&j);
        rf_json_key(&j, "effect"); rf_json_string(&j, rf_effect_name(t->effect));
        rf_json_key(&j, "params"); cli_json_effect_params(&j, t->effect, t->p);
        rf_json_key(&j, "params_sigma"); cli_json_effect_params(&j, t->effect, d->effects_sigma[i]);
        rf_json_end_object(&j);
    }
    rf_json_end_array(&j);
    rf_json_key(&j, "at_bound");
    rf_json_begin_array(&j);
    for (i = 0; i < d->neffects; i++)
        for (size_t k = 0; (d->neffects > 1 ? d->effects_at_bound : best->at_bound) &&
                           k < rf_effect_nparams(d->effects[i].effect); k++)
            rf_json_string(&j, rf_effect_param_name(d->effects[i].effect, k));
    rf_json_end_array(&j);
    cli_json_band_gaps(&j, d->band_gap_before_db, d->final_band_gap_db);
    rf_json_key(&j, "body_hz"); rf_json_number(&j, d->body_hz);
    rf_json_key(&j, "wheel_hop_hz"); rf_json_number(&j, d->wheel_hop_hz);
    cli_json_scatter(&j, d->amp_dependence_db, d->amp_dependence_z, d->noise_amp_rel,
                     d->noise_phase_deg, (const double[]){d->noise_floor_rel, d->noise_mean_rel},
                     d->scatter_assumed);
    if (mode_note[0]) {   /* a time series: how it was read, "MODE (WHY)" */
        size_t len = strcspn(mode_note, " ");
        char name[16];
        snprintf(name, sizeof name, "%.*s", (int)len, mode_note);
        rf_json_key(&j, "extract_mode");
        rf_json_string(&j, name);
        if (mode_note[len] == ' ' && mode_note[len + 1] == '(') {
            char why[600];
            size_t wl;
            snprintf(why, sizeof why, "%s", mode_note + len + 2);
            wl = strlen(why);
            if (wl && why[wl - 1] == ')') why[wl - 1] = '\0';   /* the closing parenthesis */
            rf_json_key(&j, "extract_why");
            rf_json_string(&j, why);
        }
    }
    cli_json_rows(&j, d->n_rows, d->n_heldout, d->heldout_amp_m);
    rf_json_key(&j, "ranking");
    rf_json_begin_array(&j);
    for (i = 0; i < d->ncand; i++) {
        const rf_diag_candidate *c = &d->cand[i];
        rf_json_begin_object(&j);
        rf_json_key(&j, "effect"); rf_json_string(&j, rf_effect_name(c->effect));
        rf_json_key(&j, "params"); cli_json_effect_params(&j, c->effect, c->params);
        cli_json_rank_scores(&j, c->heldout_gap_after_db, c->gap_after_db, c->score, c->at_bound);
        rf_json_end_object(&j);
    }
    rf_json_end_array(&j);
    rf_json_end_object(&j);
    return rf_json_finish(&j) == RF_OK ? 0 : cli_fail("diagnose", "write error on stdout");
}

static void print_params(const rf_diag_candidate *c, int with_sigma)
{
    size_t i, np = rf_effect_nparams(c->effect);
    for (i = 0; i < np; i++) {
        printf(" %s = %.6g", rf_effect_param_name(c->effect, i), c->params[i]);
        if (with_sigma) printf(" +/- %.2g", c->sigma[i]);
    }
}

static void write_text(const rf_diagnosis *d, const rf_system *s, const rf_measured *meas,
                       const char *model, const char *meas_path, const char *mode_note)
{
    const rf_diag_candidate *best = &d->cand[0], *second = d->ncand > 1 ? &d->cand[1] : NULL;
    rf_output o;
    rf_system_output(s, d->gap_output, &o);
    cli_diag_print_head("", model, meas_path);
    if (mode_note[0]) printf("# time series read as: %s\n", mode_note);
    cli_diag_print_rows(d->n_rows, d->n_heldout, d->heldout_amp_m);
    cli_diag_print_scatter(d->scatter_assumed, d->noise_amp_rel, d->noise_phase_deg);
    if (meas->has & ((1u << RF_COL_H2) | (1u << RF_COL_H3)))
        printf(", harmonic floor %.3g %% of the fundamental", 100 * d->noise_floor_rel);
    printf("\n");
    printf("modes: body %.4g Hz, wheel hop %.4g Hz\n", d->body_hz, d->wheel_hop_hz);
    cli_diag_print_gap("before", d->gap_before_db, d->heldout_gap_before_db);
    printf("gap is largest in %s, band %s (%.4g-%.4g Hz)\n", o.name, rf_band_name(d->gap_band),
           d->gap_f_lo_hz, d->gap_f_hi_hz);
    if (isfinite(d->heldout_amp_m) || d->amp_dependence_db > 0)
        cli_diag_print_amp_dependence(d->amp_dependence_db, d->amp_dependence_z);
    else
        printf("amplitude dependence: one road amplitude only, cannot tell linear from "
               "nonlinear causes\n");
    printf("\neffect: %s", rf_effect_name(best->effect));
    print_params(best, 1);
    if (d->why == RF_DIAG_WHY_FEW_ROWS)
        printf("   (UNSURE: only %zu rows; at least %d are needed to estimate the scatter and "
               "separate the candidates)\n", d->n_rows, RF_DIAG_FEW_ROWS);
    else if (d->unsure)
        printf("   (UNSURE: %s)\n", rf_diag_why_text(d->why));
    else
        printf("\n");
    if (best->at_bound && d->why != RF_DIAG_WHY_AT_BOUND)
        printf("  note: a parameter ended on its search bound\n");
    if (d->neffects > 1) {
        cli_diag_print_gap("after it alone", best->gap_after_db, best->heldout_gap_after_db);
        cli_diag_print_compound();
        for (size_t i = 0; i < d->neffects; i++) {
            printf("%s %s", i ? ";" : "", rf_effect_name(d->effects[i].effect));
            for (size_t k = 0; k < rf_effect_nparams(d->effects[i].effect); k++)
                printf(" %s = %.6g +/- %.2g", rf_effect_param_name(d->effects[i].effect, k),
                       d->effects[i].p[k], d->effects_sigma[i][k]);
        }
        printf("\n  (each +/- with the other effect held at its fit)\n");
    }
    cli_diag_print_gap("after", d->final_gap_after_db, d->final_heldout_gap_after_db);
    cli_diag_print_bands(d->band_gap_before_db, d->final_band_gap_db);
    if (second) {
        printf("runner-up: %s", rf_effect_name(second->effect));
        print_params(second, 0);
        printf(", held-out gap %.4g dB (the chosen: %.4g dB)%s\n", second->heldout_gap_after_db,
               best->heldout_gap_after_db,
               second->at_bound ? "; its parameter sits at a search limit: not a finding" : "");
        if (second->score < best->score)
            printf("  it scored better by %.3g, within the parsimony margin, and is no simpler: "
                   "the simpler explanation is preferred\n", best->score - second->score);
        else
            printf("  it lost by %.3g in score (held-out loss in units of the scatter, plus 2 "
                   "per parameter): %s\n", second->score - best->score,
                   second->score - best->score > 100 ? "it fails to predict the rows no fit saw"
                   : "a small margin; see the ranking");
    }
    cli_diag_print_rank_head();
    for (size_t i = 0; i < d->ncand; i++) {
        const rf_diag_candidate *c = &d->cand[i];
        cli_diag_print_rank(i + 1, rf_effect_name(c->effect), c->score, c->heldout_gap_after_db,
                            c->gap_after_db);
        print_params(c, 0);
        printf("\n");
    }
}

/* One gnuplot index per (output, amplitude) series. */
static int write_table(const char *path, const rf_model *m, const rf_system *s,
                       const rf_measured *meas, const rf_diagnosis *d, const rf_rig_options *rig)
{
    double *amp0 = malloc(2 * meas->n * sizeof *amp0), *ph0 = amp0 ? amp0 + meas->n : NULL;
    double *amp1 = malloc(2 * meas->n * sizeof *amp1), *ph1 = amp1 ? amp1 + meas->n : NULL;
    FILE *f = NULL;
    size_t o, i;
    int rc = 0;
    if (!amp0 || !amp1) { rc = cli_fail("diagnose", "out of memory"); goto out; }
    if (rf_diagnose_predict(m, meas, RF_EFFECT_NONE, NULL, rig, amp0, ph0) != RF_OK ||
        rf_diagnose_predict(m, meas, d->cand[0].effect, d->cand[0].params, rig, amp1, ph1) != RF_OK) {
        rc = cli_fail("diagnose", "prediction failed for the table");
        goto out;
    }
    f = fopen(path, "w");
    if (!f) { rc = cli_fail("diagnose", "--table %s: cannot write", path); goto out; }
    cli_diag_table_head(f, rf_effect_name(d->cand[0].effect), "output, road amplitude");
    int block = 0;
    for (o = 0; o < rf_system_output_count(s); o++) {
        double done_amp[64];
        size_t ndone = 0;
        rf_output out;
        rf_system_output(s, o, &out);
        for (i = 0; i < meas->n; i++) {
            const rf_meas_row *r = &meas->rows[i];
            size_t k, j;
            if (r->output != o) continue;
            for (k = 0; k < ndone && done_amp[k] != r->road_amp_m; k++) {}
            if (k < ndone || ndone == 64) continue;
            done_amp[ndone++] = r->road_amp_m;
            if (block++) fputs("\n\n", f);
            fprintf(f, "# index %d: output %s, road_amp_m %.12g\n", block - 1, out.name,
                    r->road_amp_m);
            cli_diag_table_columns(f);
            for (j = i; j < meas->n; j++) {   /* rows of the series, in file order */
                const rf_meas_row *q = &meas->rows[j];
                if (q->output != o || q->road_amp_m != r->road_amp_m) continue;
                cli_diag_table_row(f, q, amp0[j], ph0[j], amp1[j], ph1[j]);
            }
        }
    }
    if (fclose(f) != 0) rc = cli_fail("diagnose", "--table %s: write error", path);
out:
    free(amp0);
    free(amp1);
    return rc;
}

/* Records of any excitation go to model updating: several DATA, a hold-out,
 * --mode record or broadband, a time series with an actuator column, or one
 * whose road is broadband (detected with --mode auto). Returns 1 for that
 * route; *rc is non-zero when a file could not be read. */
static int records_route(const char *const *data, size_t ndata, int holdout,
                         const cli_extract_options *xo, const rf_system *s, int *rc)
{
    int yes = 0;
    char err[512];
    rf_timeseries ts;
    rf_sines_mode mode = xo->sines.mode;
    *rc = 0;
    if (ndata > 1 || holdout || xo->record || mode == RF_SINES_BROADBAND) return 1;
    if (rf_timeseries_sniff_file(data[0], &yes, err, sizeof err) != RF_OK || !yes) return 0;
    if (s->nw > 1) return 1;   /* a half or full car's record: no sines extraction */
    if (rf_timeseries_load(data[0], s, &ts, err, sizeof err) != RF_OK) {
        *rc = cli_fail("diagnose", "%s", err);
        return 1;
    }
    yes = ts.act != NULL || rf_timeseries_road_still(&ts);   /* forced, or a free decay */
    if (!yes && mode == RF_SINES_AUTO && rf_sines_detect(&ts, &mode, NULL, 0, err, sizeof err) == RF_OK)
        yes = mode == RF_SINES_BROADBAND;
    rf_timeseries_free(&ts);
    return yes;
}

/* A diagnose command line, parsed. */
typedef struct {
    cli_common c;
    const char *table, *cand_list, *holdout, *htable, *hseries, *jobs_text, *data[DIAG_MAX_DATA];
    size_t ndata;
    cli_extract_options xo;
    int json;
} diag_args;

/* Returns 0 when parsed, -1 after --help, else the exit status (message printed). */
static int parse_args(int argc, char **argv, diag_args *p)
{
    cli_args a = {argc, 1, argv, "diagnose"};
    const char *v;
    int r;
    memset(p, 0, sizeof *p);
    p->xo = cli_extract_defaults();
    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { diag_help(); return -1; }
        if (cli_opt(&a, "--json", 0, &v) > 0) { p->json = 1; continue; }
        if ((r = cli_opt(&a, "--table", 1, &p->table)) ||
            (r = cli_opt(&a, "--candidates", 1, &p->cand_list)) ||
            (r = cli_opt(&a, "--holdout", 1, &p->holdout)) ||
            (r = cli_opt(&a, "--holdout-table", 1, &p->htable)) ||
            (r = cli_opt(&a, "--holdout-series", 1, &p->hseries)) ||
            (r = cli_opt(&a, "-j", 1, &p->jobs_text)) || (r = cli_extract_arg(&a, &p->xo, 0))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        if (cli_opt(&a, "--shard", 1, &v))
            return cli_fail("diagnose", "--shard i/n applies to --batch LIST");
        if (p->c.model_path && argv[a.i][0] != '-') {
            if (p->ndata == DIAG_MAX_DATA)
                return cli_fail("diagnose", "more than %d DATA files", DIAG_MAX_DATA);
            p->data[p->ndata++] = argv[a.i++];
            continue;
        }
        if ((r = cli_common_arg(&a, &p->c)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, diag_opts);
    }
    return 0;
}

/* --batch checks a case's records before any case runs: each loads, and
 * measures the outputs (and actuator) of the first. */
static int check_records(const diag_args *p, const rf_system *s)
{
    char err[1024];
    rf_timeseries ts;
    size_t nout = 0, out[RF_TS_MAX_OUT];
    int act = 0;
    if ((p->htable || p->hseries) && !p->holdout)
        return cli_fail("diagnose", "%s needs --holdout DATA",
                        p->htable ? "--holdout-table" : "--holdout-series");
    for (size_t i = 0; i <= p->ndata; i++) {
        const char *path = i < p->ndata ? p->data[i] : p->holdout;
        int same;
        if (!path) continue;
        if (i < p->ndata && p->holdout && strcmp(path, p->holdout) == 0)
            return cli_fail("diagnose", "%s: given both as a fit record and as --holdout", path);
        if (rf_timeseries_load(path, s, &ts, err, sizeof err) != RF_OK)
            return cli_fail("diagnose", "%s", err);
        if (i == 0) {
            nout = ts.nout;
            memcpy(out, ts.out, nout * sizeof *out);
            act = ts.act != NULL;
        }
        same = ts.nout == nout && (ts.act != NULL) == act &&
               memcmp(ts.out, out, nout * sizeof *out) == 0;
        rf_timeseries_free(&ts);
        if (!same)
            return cli_fail("diagnose", "%s: other columns than %s: every record must measure "
                            "the same outputs", path, p->data[0]);
    }
    return 0;
}

/* Loads a MEASURED table; with check (diagnose --batch) frees it again. */
static int load_table(const char *path, const rf_system *s, const rf_sines_options *so,
                      rf_measured *meas, char *note, size_t note_len, int check)
{
    char err[512];
    int r;
    if (cli_measured_load("diagnose", path, s, so, meas, note, note_len, err, sizeof err) !=
        RF_OK) {
        fprintf(stderr, "ridefrf diagnose: %s\n", err);
        return CLI_EXIT_USAGE;
    }
    r = cli_diag_enough_rows(path, meas);
    if (check || r) rf_measured_free(meas);
    return r;
}

/* Stepped or swept sines on a quarter car. */
static int diagnose_quarter(const diag_args *p, const rf_model *m, const rf_system *s,
                            rf_diag_options *opt, int check)
{
    rf_effect cands[RF_EFFECT_COUNT];
    size_t ncand = 0;
    rf_measured meas;
    rf_diagnosis d;
    char note[600];
    rf_status st;
    int r;
    if (p->cand_list && (r = parse_candidates(p->cand_list, cands, &ncand)) != 0) return r;
    if (rf_model_has_seat(m))
        return cli_fail("diagnose", "%s: diagnosis works on models without a seat for now "
                        "(remove seat_m, seat_k, seat_c)", p->c.model_path);
    if ((r = load_table(p->data[0], s, &p->xo.sines, &meas, note, sizeof note, check)) != 0 || check)
        return r;
    if (ncand) {
        opt->candidates = cands;
        opt->ncandidates = ncand;
    }
    if (isatty(STDERR_FILENO)) opt->progress = cli_diag_progress;
    st = rf_diagnose(m, &meas, opt, &d);
    if (st != RF_OK) {
        rf_measured_free(&meas);
        return cli_fail("diagnose", "%s: %s", p->data[0], rf_strerror(st));
    }
    if (p->table && (r = write_table(p->table, m, s, &meas, &d, &opt->rig)) != 0) {
        rf_measured_free(&meas);
        return r;
    }
    if (p->json) r = write_json(&d, s, note);
    else write_text(&d, s, &meas, p->c.model_path, p->data[0], note);
    rf_measured_free(&meas);
    if (p->json) return r;
    return fflush(stdout) == 0 ? 0 : cli_fail("diagnose", "write error on stdout");
}

/* The options of --batch's command line apply to every case: no MODEL,
 * DATA or file one case writes. */
static int batch_options(const diag_args *p)
{
    const char *per_case = p->table ? "--table" : p->htable ? "--holdout-table"
                           : p->hseries ? "--holdout-series" : NULL;
    if (p->c.model_path)
        return cli_fail("diagnose", "--batch: '%s': MODEL and DATA come from the lines of "
                        "the list", p->c.model_path);
    if (per_case)
        return cli_fail("diagnose", "--batch: %s names a file of one case: give it on "
                        "that case's line", per_case);
    return 0;
}

int cli_diagnose_case(int argc, char **argv, cli_diag_stage stage)
{
    diag_args p;
    rf_model m;
    rf_system s;
    rf_diag_options opt = rf_diag_options_default();
    int check = stage == CLI_DIAG_CHECK, r = parse_args(argc, argv, &p);
    if (r) return r < 0 ? 0 : r;
    if (stage == CLI_DIAG_ARGS) return batch_options(&p);
    if ((r = cli_threads("diagnose", p.jobs_text, &opt.nthreads)) != 0) return r;
    if ((r = cli_load("diagnose", &p.c, &m, &s)) != 0) return r;
    if (!p.ndata) return cli_fail("diagnose", "no MEASURED file given (see ridefrf diagnose --help)");
    if (records_route(p.data, p.ndata, p.holdout || p.htable || p.hseries, &p.xo, &s, &r)) {
        if (r) return r;
        if (p.cand_list || p.table)
            return cli_fail("diagnose", "%s only apply to MEASURED tables and stepped or swept "
                            "sines, not to records of any excitation",
                            p.cand_list ? "--candidates" : "--table");
        if (check) return check_records(&p, &s);
        return cli_diagnose_records(&p.c, &m, &s, p.data, p.ndata, p.holdout, p.htable,
                                    p.hseries, p.json, opt.nthreads);
    }
    if (p.ndata > 1) return cli_fail("diagnose", "several DATA files: only time series");
    if (m.kind == RF_QUARTER) return diagnose_quarter(&p, &m, &s, &opt, check);
    if (p.xo.sines.mode != RF_SINES_AUTO || p.xo.record)
        return cli_fail("diagnose", "--mode applies to time series, not to a "
                              "four-poster MEASURED table");
    if (check) {
        rf_measured meas;
        char note[600];
        if (p.cand_list && (r = cli_diagnose_fourposter_candidates(&m, p.cand_list)) != 0)
            return r;
        return load_table(p.data[0], &s, &p.xo.sines, &meas, note, sizeof note, 1);
    }
    return cli_diagnose_fourposter(&p.c, &m, &s, p.data[0], p.cand_list, p.table, p.json,
                                   opt.nthreads);
}

int cli_diagnose(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--batch") == 0 || strncmp(argv[i], "--batch=", 8) == 0)
            return cli_diagnose_batch(argc, argv);
    return cli_diagnose_case(argc, argv, CLI_DIAG_RUN);
}
