/* ridefrf CLI — report pieces shared by the diagnosis routes. */
#include <math.h>
#include <string.h>
#include "diagnose_report.h"

void cli_json_gaps(rf_json *j, double before_db, double after_db, double heldout_before_db,
                   double heldout_after_db, const char *output, const char *input,
                   double f_lo_hz, double f_hi_hz, rf_band band)
{
    rf_json_key(j, "gap_before_db"); rf_json_number(j, before_db);
    rf_json_key(j, "gap_after_db"); rf_json_number(j, after_db);
    rf_json_key(j, "heldout_gap_before_db"); rf_json_number(j, heldout_before_db);
    rf_json_key(j, "heldout_gap_after_db"); rf_json_number(j, heldout_after_db);
    rf_json_key(j, "gap");
    rf_json_begin_object(j);
    rf_json_key(j, "output"); rf_json_string(j, output);
    if (input) { rf_json_key(j, "input"); rf_json_string(j, input); }
    rf_json_key(j, "f_lo_hz"); rf_json_number(j, f_lo_hz);
    rf_json_key(j, "f_hi_hz"); rf_json_number(j, f_hi_hz);
    rf_json_key(j, "band"); rf_json_string(j, rf_band_name(band));
    rf_json_end_object(j);
}

void cli_json_effect_params(rf_json *j, rf_effect e, const double *p)
{
    rf_json_begin_object(j);
    for (size_t i = 0; i < rf_effect_nparams(e); i++) {
        rf_json_key(j, rf_effect_param_name(e, i));
        rf_json_number(j, p[i]);
    }
    rf_json_end_object(j);
}

void cli_json_unsure(rf_json *j, int unsure, const char *why)
{
    rf_json_key(j, "unsure"); rf_json_bool(j, unsure);
    if (unsure) { rf_json_key(j, "why"); rf_json_string(j, why); }
}

static void json_bands(rf_json *j, const char *key, const double *db)
{
    rf_json_key(j, key);
    rf_json_begin_object(j);
    for (int b = 0; b < RF_BAND_COUNT; b++) {
        rf_json_key(j, rf_band_name((rf_band)b));
        rf_json_number(j, db[b]);
    }
    rf_json_end_object(j);
}

void cli_json_band_gaps(rf_json *j, const double *before_db, const double *after_db)
{
    json_bands(j, "band_gap_before_db", before_db);
    json_bands(j, "band_gap_after_db", after_db);
}

void cli_json_scatter(rf_json *j, double amp_dep_db, double amp_dep_z, double amp_rel,
                      double phase_deg, const double *floor_mean, int assumed)
{
    rf_json_key(j, "amplitude_dependence_db"); rf_json_number(j, amp_dep_db);
    rf_json_key(j, "amplitude_dependence_z"); rf_json_number(j, amp_dep_z);
    rf_json_key(j, "scatter");
    rf_json_begin_object(j);
    rf_json_key(j, "amp_rel"); rf_json_number(j, amp_rel);
    rf_json_key(j, "phase_deg"); rf_json_number(j, phase_deg);
    if (floor_mean) {
        rf_json_key(j, "harmonic_floor_rel"); rf_json_number(j, floor_mean[0]);
        rf_json_key(j, "mean_rel"); rf_json_number(j, floor_mean[1]);
    }
    rf_json_key(j, "assumed"); rf_json_bool(j, assumed);
    rf_json_end_object(j);
}

void cli_json_rows(rf_json *j, size_t n_rows, size_t n_heldout, double heldout_amp_m)
{
    rf_json_key(j, "rows"); rf_json_number(j, (double)n_rows);
    rf_json_key(j, "heldout_rows"); rf_json_number(j, (double)n_heldout);
    rf_json_key(j, "heldout_road_amp_m"); rf_json_number(j, heldout_amp_m);
}

void cli_json_rank_scores(rf_json *j, double heldout_gap_after_db, double gap_after_db,
                          double score, int at_bound)
{
    rf_json_key(j, "heldout_gap_after_db"); rf_json_number(j, heldout_gap_after_db);
    rf_json_key(j, "gap_after_db"); rf_json_number(j, gap_after_db);
    rf_json_key(j, "score"); rf_json_number(j, score);
    rf_json_key(j, "at_bound"); rf_json_bool(j, at_bound);
}

void cli_diag_print_head(const char *route, const char *model, const char *meas_path)
{
    printf("# ridefrf %s diagnose%s\n# model: %s\n# measured: %s\n", RIDEFRF_VERSION_STRING,
           route, model, meas_path);
}

void cli_diag_print_rows(size_t n_rows, size_t n_heldout, double heldout_amp_m)
{
    printf("rows: %zu, held out of every fit: %zu", n_rows, n_heldout);
    if (isfinite(heldout_amp_m))
        printf(" (road amplitude %.6g m, and every third frequency of the others)\n",
               heldout_amp_m);
    else printf(" (every third frequency)\n");
}

void cli_diag_print_scatter(int assumed, double amp_rel, double phase_deg)
{
    printf("scatter (%s): amplitude %.3g %%, phase %.3g deg",
           assumed ? "ASSUMED: too few neighbouring rows to estimate it"
                   : "estimated from the data",
           100 * amp_rel, phase_deg);
}

void cli_diag_print_gap(const char *when, double all_db, double heldout_db)
{
    printf("gap %s: %.4g dB RMS over all rows, %.4g dB on held-out rows\n", when, all_db,
           heldout_db);
}

void cli_diag_print_amp_dependence(double db, double z)
{
    printf("amplitude dependence: %.3g dB between the smallest and largest road amplitude "
           "(%.3g times the scatter): %s\n", db, z,
           z > 3 ? "the cause is nonlinear" : "consistent with a linear cause");
}

void cli_diag_print_compound(void)
{
    printf("compound: with a second effect the held-out rows are predicted better than the "
           "parsimony margin:\n  effects:");
}

void cli_diag_print_band_pairs(const double *before_db, const double *after_db)
{
    for (int b = 0; b < RF_BAND_COUNT; b++)
        if (isfinite(before_db[b]))
            printf(" %s %.3g -> %.3g", rf_band_name((rf_band)b), before_db[b], after_db[b]);
}

void cli_diag_print_bands(const double *before_db, const double *after_db)
{
    printf("per band (dB RMS, before -> after):");
    cli_diag_print_band_pairs(before_db, after_db);
    printf("\n");
}

void cli_diag_print_rank_head(void)
{
    printf("\n# rank effect score heldout_gap_after_db gap_after_db params\n");
}

void cli_diag_print_rank(size_t rank, const char *effect, double score,
                         double heldout_gap_after_db, double gap_after_db)
{
    printf("%zu %s %.6g %.6g %.6g", rank, effect, score, heldout_gap_after_db, gap_after_db);
}

void cli_diag_table_head(FILE *f, const char *effect, const char *series)
{
    fprintf(f, "# ridefrf %s diagnose table: effect %s\n# blocks: one per (%s), gnuplot index "
            "in the order below\n", RIDEFRF_VERSION_STRING, effect, series);
}

void cli_diag_table_columns(FILE *f)
{
    fputs("# f_hz measured_amp measured_phase_deg bare_amp bare_phase_deg fitted_amp "
          "fitted_phase_deg\n", f);
}

void cli_diag_table_row(FILE *f, const rf_meas_row *q, double bare_amp, double bare_phase_deg,
                        double fitted_amp, double fitted_phase_deg)
{
    cli_put_num(f, q->f_hz, 0, 1);
    cli_put_num(f, q->amp, 0, 0);
    cli_put_num(f, q->phase_deg, 0, 0);
    cli_put_num(f, bare_amp, 0, 0);
    cli_put_num(f, bare_phase_deg, 0, 0);
    cli_put_num(f, fitted_amp, 0, 0);
    cli_put_num(f, fitted_phase_deg, 0, 0);
    fputc('\n', f);
}

int cli_diag_enough_rows(const char *meas_path, rf_measured *meas)
{
    size_t n = meas->n;
    if (n >= RF_DIAG_MIN_ROWS) return 0;
    rf_measured_free(meas);
    return cli_fail("diagnose", "%s: %zu rows; the fit needs at least %d", meas_path, n,
                    RF_DIAG_MIN_ROWS);
}

int cli_diag_candidates(const char *list, char *name, size_t name_max,
                        int (*add)(void *ctx, const char *name, size_t len), void *ctx)
{
    const char *p = list;
    int r, n = 0;
    while (*p) {
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= name_max)
            return cli_fail("diagnose", "--candidates '%s': empty or overlong name", list);
        memcpy(name, p, len);
        name[len] = '\0';
        if ((r = add(ctx, name, len)) != 0) return r;
        n++;
        p += len;
        if (*p == ',' && !*++p) return cli_fail("diagnose", "--candidates: trailing comma");
    }
    return n ? 0 : cli_fail("diagnose", "--candidates: empty list");
}

void cli_diag_progress(void *ctx, size_t done, size_t total, const char *effect)
{
    (void)ctx;
    fprintf(stderr, "\rridefrf diagnose: %zu/%zu %-20s", done, total, effect);
    if (done == total) fputs("\r\033[K", stderr);
}
