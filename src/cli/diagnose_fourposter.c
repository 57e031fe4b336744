/* ridefrf diagnose — half and full cars on a four-poster rig (fourposter.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "diagnose_fourposter.h"
#include "diagnose_report.h"
#include "ridefrf/json.h"
#include "ridefrf/text.h"

typedef struct {
    const rf_model *m;
    rf_fp_effect *out;
    size_t n;
} cand_set;

/* A --candidates name for a half or full car: one rf_fourposter_candidates gives. */
static int add_candidate(void *ctx, const char *name, size_t len)
{
    cand_set *l = ctx;
    size_t i;
    if (rf_fourposter_effect_find(l->m, name, &l->out[l->n]) != RF_OK) {
        rf_fp_effect all[RF_FP_MAX_CAND];
        const char *names[RF_FP_MAX_CAND], *near;
        size_t nall = rf_fourposter_candidates(l->m, all, RF_FP_MAX_CAND);
        for (i = 0; i < nall; i++) names[i] = all[i].name;
        near = rf_text_nearest(name, len, names, nall);
        return cli_fail("diagnose", "--candidates: '%s' is not an effect of this %s car%s%s%s",
                        name, rf_model_kind_name(l->m->kind), near ? " (did you mean '" : "",
                        near ? near : "", near ? "'?)" : "");
    }
    for (i = 0; i < l->n; i++)
        if (strcmp(l->out[i].name, name) == 0)
            return cli_fail("diagnose", "--candidates: '%s' given twice", name);
    l->n++;
    return 0;
}

static int parse_candidates(const rf_model *m, const char *list, rf_fp_effect *out, size_t *n)
{
    cand_set l = {m, out, 0};
    char name[RF_FP_NAME_MAX];
    int r = cli_diag_candidates(list, name, sizeof name, add_candidate, &l);
    *n = l.n;
    return r;
}

static void json_param(rf_json *j, const rf_fp_effect *e, double v, double v2)
{
    rf_json_begin_object(j);
    if (e->param) {
        rf_json_key(j, e->param);
        rf_json_number(j, v);
    }
    if (e->param2) {
        rf_json_key(j, e->param2);
        rf_json_number(j, v2);
    }
    rf_json_end_object(j);
}

/* " P = V[ +/- S][, P2 = V2[ +/- S2]]" of an effect's parameters. */
static void print_params(const rf_fp_effect *e, double v, double s, double v2, double s2,
                         int sigma)
{
    if (!e->param) return;
    printf(" %s = %.6g", e->param, v);
    if (sigma) printf(" +/- %.2g", s);
    if (!e->param2) return;
    printf(", %s = %.6g", e->param2, v2);
    if (sigma) printf(" +/- %.2g", s2);
}

static const char *out_name(const rf_system *s, size_t i, rf_output *o)
{
    return rf_system_output(s, i, o) == RF_OK ? o->name : "?";
}

static int write_json(const rf_fp_diagnosis *d, const rf_system *s)
{
    rf_json j;
    rf_output o;
    const rf_fp_candidate *best = &d->cand[0];
    size_t i, k;
    int b;
    rf_json_init(&j, stdout);
    rf_json_begin_object(&j);
    cli_json_gaps(&j, d->gap_before_db, d->final_gap_after_db, d->heldout_gap_before_db,
                  d->final_heldout_gap_after_db, out_name(s, d->gap_output, &o),
                  rf_pad_name(s, d->gap_input), d->gap_f_lo_hz, d->gap_f_hi_hz, d->gap_band);
    rf_json_key(&j, "effect"); rf_json_string(&j, best->effect.name);
    /* the final model's first term (the chosen candidate unless a pair was refitted) */
    rf_json_key(&j, "params");
    json_param(&j, &best->effect, d->neffects ? d->effect_value[0] : best->value, best->value2);
    rf_json_key(&j, "params_sigma");
    json_param(&j, &best->effect, d->neffects ? d->effect_sigma[0] : best->sigma, best->sigma2);
    cli_json_unsure(&j, d->unsure, d->why);
    rf_json_key(&j, "effects");
    rf_json_begin_array(&j);
    for (i = 0; i < d->neffects; i++) {
        rf_json_begin_object(&j);
        rf_json_key(&j, "effect"); rf_json_string(&j, d->effects[i].name);
        rf_json_key(&j, "params");
        json_param(&j, &d->effects[i], d->effect_value[i], d->effect_value2[i]);
        rf_json_key(&j, "params_sigma");
        json_param(&j, &d->effects[i], d->effect_sigma[i], d->effect_sigma2[i]);
        rf_json_end_object(&j);
    }
    rf_json_end_array(&j);
    rf_json_key(&j, "at_bound");
    rf_json_begin_array(&j);
    for (i = 0; d->effects_at_bound && i < d->neffects; i++) {
        rf_json_string(&j, d->effects[i].param);
        if (d->effects[i].param2) rf_json_string(&j, d->effects[i].param2);
    }
    rf_json_end_array(&j);
    rf_json_key(&j, "undetermined");
    rf_json_begin_array(&j);
    for (i = 0; i < d->nundetermined; i++) rf_json_string(&j, d->undetermined[i].name);
    rf_json_end_array(&j);
    rf_json_key(&j, "screened"); rf_json_number(&j, (double)d->nscreened);
    cli_json_band_gaps(&j, d->band_gap_before_db, d->final_band_gap_db);
    rf_json_key(&j, "gaps");
    rf_json_begin_array(&j);
    for (k = 0; k < d->nseries; k++)
        for (b = 0; b < RF_BAND_COUNT; b++) {
            const rf_fp_series *sr = &d->series[k];
            if (!isfinite(sr->before_db[b])) continue;
            rf_json_begin_object(&j);
            rf_json_key(&j, "output"); rf_json_string(&j, out_name(s, sr->output, &o));
            rf_json_key(&j, "input"); rf_json_string(&j, rf_pad_name(s, sr->input));
            rf_json_key(&j, "band"); rf_json_string(&j, rf_band_name((rf_band)b));
            rf_json_key(&j, "gap_before_db"); rf_json_number(&j, sr->before_db[b]);
            rf_json_key(&j, "gap_after_db"); rf_json_number(&j, sr->after_db[b]);
            rf_json_end_object(&j);
        }
    rf_json_end_array(&j);
    rf_json_key(&j, "body_hz");
    rf_json_number(&j, fmin(d->heave_hz, fmin(d->pitch_hz, d->roll_hz)));
    rf_json_key(&j, "heave_hz"); rf_json_number(&j, d->heave_hz);
    rf_json_key(&j, "pitch_hz"); rf_json_number(&j, d->pitch_hz);
    rf_json_key(&j, "roll_hz"); rf_json_number(&j, d->roll_hz);
    rf_json_key(&j, "wheel_hop_hz"); rf_json_number(&j, d->wheel_hop_lo_hz);
    rf_json_key(&j, "wheel_hop_hi_hz"); rf_json_number(&j, d->wheel_hop_hi_hz);
    {   /* the harmonics' scatter where the rows give means or harmonics */
        const double fm[2] = {d->noise_floor_rel, d->noise_mean_rel};
        int harm = isfinite(d->harmonic_z);
        cli_json_scatter(&j, d->amp_dependence_db, d->amp_dependence_z, d->noise_amp_rel,
                         d->noise_phase_deg, harm ? fm : NULL, d->scatter_assumed);
        if (harm) {
            rf_json_key(&j, "harmonic_z");
            rf_json_number(&j, d->harmonic_z);
        }
    }
    cli_json_rows(&j, d->n_rows, d->n_heldout, d->heldout_amp_m);
    rf_json_key(&j, "ranking");
    rf_json_begin_array(&j);
    for (i = 0; i < d->ncand; i++) {
        const rf_fp_candidate *c = &d->cand[i];
        rf_json_begin_object(&j);
        rf_json_key(&j, "effect"); rf_json_string(&j, c->effect.name);
        rf_json_key(&j, "params"); json_param(&j, &c->effect, c->value, c->value2);
        cli_json_rank_scores(&j, c->heldout_gap_after_db, c->gap_after_db, c->score, c->at_bound);
        rf_json_end_object(&j);
    }
    rf_json_end_array(&j);
    rf_json_end_object(&j);
    return rf_json_finish(&j) == RF_OK ? 0 : cli_fail("diagnose", "write error on stdout");
}

static void write_text(const rf_fp_diagnosis *d, const rf_system *s, const char *model,
                       const char *meas_path)
{
    const rf_fp_candidate *best = &d->cand[0], *second = d->ncand > 1 ? &d->cand[1] : NULL;
    rf_output o;
    size_t i, k;
    cli_diag_print_head(" (four-poster)", model, meas_path);
    cli_diag_print_rows(d->n_rows, d->n_heldout, d->heldout_amp_m);
    cli_diag_print_scatter(d->scatter_assumed, d->noise_amp_rel, d->noise_phase_deg);
    printf("\n");
    printf("modes: heave %.4g Hz", d->heave_hz);
    if (isfinite(d->pitch_hz)) printf(", pitch %.4g Hz", d->pitch_hz);
    if (isfinite(d->roll_hz)) printf(", roll %.4g Hz", d->roll_hz);
    printf(", wheel hop %.4g-%.4g Hz\n", d->wheel_hop_lo_hz, d->wheel_hop_hi_hz);
    cli_diag_print_gap("before", d->gap_before_db, d->heldout_gap_before_db);
    printf("gap is largest in %s under %s, band %s (%.4g-%.4g Hz)\n",
           out_name(s, d->gap_output, &o), rf_pad_name(s, d->gap_input),
           rf_band_name(d->gap_band), d->gap_f_lo_hz, d->gap_f_hi_hz);
    if (isfinite(d->heldout_amp_m))
        cli_diag_print_amp_dependence(d->amp_dependence_db, d->amp_dependence_z);
    if (isfinite(d->harmonic_z))
        printf("means and harmonics: the bare model's residual %.3g times their scatter\n",
               d->harmonic_z);
    printf("\neffect: %s", best->effect.name);
    print_params(&best->effect, best->value, best->sigma, best->value2, best->sigma2, 1);
    if (d->unsure) printf("   (UNSURE: %s)", d->why);
    printf("\n");
    if (best->at_bound) printf("  note: its parameter ended on its search bound: not a finding\n");
    if (d->neffects > 1) {
        cli_diag_print_compound();
        for (i = 0; i < d->neffects; i++) {
            printf("%s %s", i ? ";" : "", d->effects[i].name);
            print_params(&d->effects[i], d->effect_value[i], d->effect_sigma[i],
                         d->effect_value2[i], d->effect_sigma2[i], 1);
        }
        printf("\n  (each +/- with the other effect held at its fit)\n");
    }
    cli_diag_print_gap("after", d->final_gap_after_db, d->final_heldout_gap_after_db);
    cli_diag_print_bands(d->band_gap_before_db, d->final_band_gap_db);
    if (d->nundetermined) {
        printf("not determined by these data (their whole range moves the fit by less than the "
               "scatter; drive roll, warp or single wheels to see them):");
        for (i = 0; i < d->nundetermined; i++) printf(" %s", d->undetermined[i].name);
        printf("\n");
    }
    if (d->nscreened)
        printf("nonlinear effects at one corner: %zu screened out by describing functions, the "
               "best fitted with the four-poster rig\n", d->nscreened);
    if (second) {
        printf("runner-up: %s", second->effect.name);
        print_params(&second->effect, second->value, 0, second->value2, 0, 0);
        printf(", held-out gap %.4g dB (the chosen: %.4g dB), score %.4g higher\n",
               second->heldout_gap_after_db, best->heldout_gap_after_db,
               second->score - best->score);
    }
    printf("\n# gaps per output and input: band gap_before_db gap_after_db\n");
    for (k = 0; k < d->nseries; k++) {
        const rf_fp_series *sr = &d->series[k];
        printf("%s %s:", out_name(s, sr->output, &o), rf_pad_name(s, sr->input));
        cli_diag_print_band_pairs(sr->before_db, sr->after_db);
        printf("\n");
    }
    cli_diag_print_rank_head();
    for (i = 0; i < d->ncand; i++) {
        const rf_fp_candidate *c = &d->cand[i];
        cli_diag_print_rank(i + 1, c->effect.name, c->score, c->heldout_gap_after_db,
                            c->gap_after_db);
        print_params(&c->effect, c->value, 0, c->value2, 0, 0);
        printf("\n");
    }
}

/* One gnuplot index per (output, input, road amplitude), as diagnose.gp reads. */
static int write_table(const char *path, const rf_model *m, const rf_system *s,
                       const rf_measured *meas, const rf_fp_diagnosis *d, unsigned nthreads)
{
    size_t n = meas->n, i, j, o;
    double *v = malloc(4 * n * sizeof *v);
    unsigned char *done = malloc(n);
    FILE *f = NULL;
    int rc = 0, block = 0;
    if (!v || !done) { rc = cli_fail("diagnose", "out of memory"); goto out; }
    if (rf_fourposter_predict(m, NULL, NULL, NULL, 0, meas, nthreads, v, v + n) != RF_OK ||
        rf_fourposter_predict(m, d->effects, d->effect_value, d->effect_value2, d->neffects,
                              meas, nthreads, v + 2 * n, v + 3 * n) != RF_OK) {
        rc = cli_fail("diagnose", "prediction failed for the table");
        goto out;
    }
    f = fopen(path, "w");
    if (!f) { rc = cli_fail("diagnose", "--table %s: cannot write", path); goto out; }
    cli_diag_table_head(f, d->neffects ? d->effects[0].name : "none",
                        "output, input, road amplitude");
    memset(done, 0, n);
    for (o = 0; o < rf_system_output_count(s); o++)
        for (i = 0; i < n; i++) {
            const rf_meas_row *r = &meas->rows[i];
            rf_output out;
            if (r->output != o || done[i]) continue;
            if (block++) fputs("\n\n", f);
            fprintf(f, "# index %d: output %s, road_amp_m %.12g, input %s\n", block - 1,
                    out_name(s, o, &out), r->road_amp_m, rf_pad_name(s, r->input));
            cli_diag_table_columns(f);
            for (j = i; j < n; j++) {   /* the series, in file order */
                const rf_meas_row *q = &meas->rows[j];
                if (q->output != o || q->input != r->input || q->road_amp_m != r->road_amp_m)
                    continue;
                done[j] = 1;
                cli_diag_table_row(f, q, v[j], v[n + j], v[2 * n + j], v[3 * n + j]);
            }
        }
    if (fclose(f) != 0) rc = cli_fail("diagnose", "--table %s: write error", path);
out:
    free(v);
    free(done);
    return rc;
}

int cli_diagnose_fourposter(const cli_common *c, const rf_model *m, const rf_system *s,
                            const char *meas_path, const char *cand_list, const char *table,
                            int json, unsigned nthreads)
{
    rf_fp_options opt = {nthreads, NULL, NULL};
    rf_fp_effect cands[RF_FP_MAX_CAND];
    size_t ncand = 0;
    rf_measured meas;
    rf_fp_diagnosis *d;
    char err[512];
    rf_status st;
    int r;
    if (cand_list && (r = parse_candidates(m, cand_list, cands, &ncand)) != 0) return r;
    if (rf_measured_load(meas_path, s, &meas, err, sizeof err) != RF_OK) {
        fprintf(stderr, "ridefrf diagnose: %s\n", err);
        return CLI_EXIT_USAGE;
    }
    if ((r = cli_diag_enough_rows(meas_path, &meas)) != 0) return r;
    d = malloc(sizeof *d);
    if (!d) {
        rf_measured_free(&meas);
        return cli_fail("diagnose", "out of memory");
    }
    if (isatty(STDERR_FILENO)) opt.progress = cli_diag_progress;
    st = rf_fourposter_diagnose(m, &meas, ncand ? cands : NULL, ncand, &opt, d);
    if (st != RF_OK) {
        r = cli_fail("diagnose", "%s: %s", meas_path, rf_strerror(st));
    } else if (table && (r = write_table(table, m, s, &meas, d, nthreads)) != 0) {
        /* message printed */
    } else if (json) {
        r = write_json(d, s);
    } else {
        write_text(d, s, c->model_path, meas_path);
        r = fflush(stdout) == 0 ? 0 : cli_fail("diagnose", "write error on stdout");
    }
    free(d);
    rf_measured_free(&meas);
    return r;
}

int cli_diagnose_fourposter_candidates(const rf_model *m, const char *cand_list)
{
    rf_fp_effect cands[RF_FP_MAX_CAND];
    size_t n;
    return parse_candidates(m, cand_list, cands, &n);
}
