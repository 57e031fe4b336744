/* ridefrf comfort — ride comfort and road holding on a road at speed
 * (doc/interface.md §7). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "ridefrf/comfort.h"
#include "ridefrf/json.h"
#include "ridefrf/road.h"

/* A speed list or range longer than this is almost surely a typo. */
#define CLI_COMFORT_MAX_SPEEDS 10000

static const char *const comfort_opts[] = {"--road", "--speed", "--json", "--format",
                                           "--help", NULL};

static void comfort_help(void)
{
    printf("usage: ridefrf comfort MODEL --road ROAD --speed V [--json] [options]\n\n"
           "Ride comfort and road holding at speed V (m/s) on a road.\n\n"
           "  --road sine:amp=A,wavelength=L   one sinusoid, A and L in metres;\n"
           "                          excitation f = V/L; RMS = |H(f)| A/sqrt(2)\n"
           "                          (steady state, no band limit)\n"
           "  --road iso8608:C        ISO 8608 class A..H random road,\n"
           "                          Gd(n0) = 16*4^k e-6 m^3, n0 = 0.1 cycle/m, w = 2;\n"
           "                          RMS^2 = integral of |H(f)|^2 Gd(f) df, 0.5-80 Hz\n"
           "  --speed V               m/s, > 0; or a sweep START:STOP:COUNT (linear,\n"
           "                          both ends included) or a list V1,V2,...\n"
           "  --json                  JSON: one object; an array of objects for a sweep\n"
           "  --format table|csv      sweeps: gnuplot table (default) or CSV\n"
           "  -s key=value            override a model key (repeatable)\n\n"
           "Half and full cars: one road under every wheel, rear axle delayed by\n"
           "(a+b)/V; full car: left and right tracks identical (fully coherent).\n\n"
           "Keys (one speed: 'key: value' lines, numbers to 12 significant digits):\n"
           "  speed_mps             m/s (extension)\n"
           "  rms_acc               body vertical acceleration at the CG, m/s^2\n"
           "                        (zs_acc quarter, z_acc half/full), unweighted\n"
           "  rms_acc_wk            the same, ISO 2631-1 Wk weighted, m/s^2\n"
           "  rms_acc_g             rms_acc / 9.80665\n"
           "  band                  smooth (< 0.04 g), medium (0.04 g to 0.06 g\n"
           "                        inclusive), rough (> 0.06 g), on rms_acc_g\n"
           "  iso2631               on rms_acc_wk: not uncomfortable (< 0.315),\n"
           "                        a little uncomfortable [0.315, 0.63),\n"
           "                        fairly uncomfortable [0.63, 1), uncomfortable [1, 1.6),\n"
           "                        very uncomfortable [1.6, 2.5),\n"
           "                        extremely uncomfortable (>= 2.5); m/s^2\n"
           "  rms_travel            suspension travel, m (travel / travel_f / travel_fl)\n"
           "  rms_tire_force_ratio  dynamic tire force RMS / static load, same corner\n"
           "  f_excitation_hz       V/L (sine roads only)\n"
           "  rms_wheel_acc         wheel acceleration at that corner, m/s^2 (extension)\n"
           "  tracks                'identical' (full car only, extension)\n\n"
           "A sweep prints one row per speed, every key a column, after '#' header\n"
           "lines with units; in that table band and iso2631 are single tokens with\n"
           "underscores (a_little_uncomfortable); key:value, JSON and CSV keep the\n"
           "exact strings.\n\n"
           "Accuracy (ISO roads): composite Simpson in ln f on 2^k intervals between\n"
           "0.5 and 80 Hz, at least %u (about %.0f points per decade), refined until\n"
           "every lightly damped mode has %.0f intervals across its half-power\n"
           "width, the wheelbase-delay ripple %.0f per period, and n and n/2\n"
           "intervals agree to %.0e on every RMS^2 (max %u intervals). Doubling\n"
           "the grid then changes each RMS by < 1e-5 relative (required: < 0.1%%).\n"
           "A mode too lightly damped to resolve prints the best result with a\n"
           "warning on stderr.\n\n"
           "Limits: speeds from 0.001 to 1000 m/s (below, the ISO 8608 PSD Gd(f/V)/V\n"
           "underflows and the rear delay's phase is meaningless), at most %d of them.\n",
           (unsigned)RF_COMFORT_N_MIN,
           (double)RF_COMFORT_N_MIN / log10(RF_COMFORT_F_HI_HZ / RF_COMFORT_F_LO_HZ),
           RF_COMFORT_PTS_PER_PEAK, RF_COMFORT_PTS_PER_RIPPLE, RF_COMFORT_REL_TOL,
           (unsigned)RF_COMFORT_N_MAX, CLI_COMFORT_MAX_SPEEDS);
}

/* --speed V | START:STOP:COUNT | V1,V2,... into speeds[]; returns the count,
 * 0 after printing an error. *sweep is set for a range or a list. */
static size_t parse_speeds(const char *text, double *speeds, int *sweep)
{
    char buf[64];
    const char *p;
    size_t n = 0;
    double v;

    *sweep = strchr(text, ':') != NULL || strchr(text, ',') != NULL;
    if (strchr(text, ':')) {
        double a, b, c;
        const char *c1 = strchr(text, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        size_t la, lb;
        if (!c2 || strchr(c2 + 1, ':')) {
            cli_fail("comfort", "--speed '%s': expected START:STOP:COUNT", text);
            return 0;
        }
        la = (size_t)(c1 - text);
        lb = (size_t)(c2 - c1 - 1);
        if (la >= sizeof buf || lb >= sizeof buf) {
            cli_fail("comfort", "--speed '%s': number too long", text);
            return 0;
        }
        memcpy(buf, text, la);
        buf[la] = '\0';
        if (!cli_number(buf, &a) || !(a > 0 && cli_speed_ok(a))) {
            cli_fail("comfort", "--speed '%s': START must be a number > 0 (m/s), from %g to %g",
                     text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
            return 0;
        }
        memcpy(buf, c1 + 1, lb);
        buf[lb] = '\0';
        if (!cli_number(buf, &b) || !(b > 0 && cli_speed_ok(b))) {
            cli_fail("comfort", "--speed '%s': STOP must be a number > 0 (m/s), from %g to %g",
                     text, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
            return 0;
        }
        if (!cli_number(c2 + 1, &c) || c != floor(c) || c < 2 || c > CLI_COMFORT_MAX_SPEEDS) {
            cli_fail("comfort", "--speed '%s': COUNT must be a whole number from 2 to %d",
                     text, CLI_COMFORT_MAX_SPEEDS);
            return 0;
        }
        n = (size_t)c;
        for (size_t i = 0; i < n; i++)   /* ends exact */
            speeds[i] = i == n - 1 ? b : a + (b - a) * (double)i / (double)(n - 1);
        return n;
    }
    p = text;
    for (;;) {
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof buf) {
            cli_fail("comfort", "--speed '%s': %s", text,
                     len ? "number too long" : "empty item in the list");
            return 0;
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        if (!cli_number(buf, &v) || !(v > 0 && cli_speed_ok(v))) {
            cli_fail("comfort", "--speed '%s': '%s' must be a number > 0 (m/s), from %g to %g", text,
                     buf, CLI_SPEED_MIN_MPS, CLI_SPEED_MAX_MPS);
            return 0;
        }
        if (n >= CLI_COMFORT_MAX_SPEEDS) {
            cli_fail("comfort", "--speed '%s': at most %d speeds", text, CLI_COMFORT_MAX_SPEEDS);
            return 0;
        }
        speeds[n++] = v;
        p += len;
        if (*p == '\0') break;
        p++;   /* ',' */
        if (*p == '\0') {
            cli_fail("comfort", "--speed '%s': trailing comma", text);
            return 0;
        }
    }
    return n;
}

/* A label as one whitespace-free token for the gnuplot table. */
static void put_token(FILE *f, const char *s)
{
    for (; *s; s++) fputc(*s == ' ' ? '_' : *s, f);
}

typedef struct {
    int sine, full;
} layout;

static void put_keyvalue(const layout *l, double v, const rf_comfort_result *r)
{
    printf("speed_mps: ");
    cli_put_num(stdout, v, 0, 1);
    printf("\nrms_acc: ");
    cli_put_num(stdout, r->rms_acc, 0, 1);
    printf("\nrms_acc_wk: ");
    cli_put_num(stdout, r->rms_acc_wk, 0, 1);
    printf("\nrms_acc_g: ");
    cli_put_num(stdout, r->rms_acc_g, 0, 1);
    printf("\nband: %s\niso2631: %s\nrms_travel: ", rf_comfort_band_name(r->band),
           rf_comfort_reaction_name(r->iso2631));
    cli_put_num(stdout, r->rms_travel, 0, 1);
    printf("\nrms_tire_force_ratio: ");
    cli_put_num(stdout, r->rms_tire_force_ratio, 0, 1);
    if (l->sine) {
        printf("\nf_excitation_hz: ");
        cli_put_num(stdout, r->f_excitation_hz, 0, 1);
    }
    printf("\nrms_wheel_acc: ");
    cli_put_num(stdout, r->rms_wheel_acc, 0, 1);
    putchar('\n');
    if (l->full) printf("tracks: identical\n");
}

static void put_json(rf_json *j, const layout *l, double v, const rf_comfort_result *r)
{
    rf_json_begin_object(j);
    rf_json_key(j, "speed_mps"); rf_json_number(j, v);
    rf_json_key(j, "rms_acc"); rf_json_number(j, r->rms_acc);
    rf_json_key(j, "rms_acc_wk"); rf_json_number(j, r->rms_acc_wk);
    rf_json_key(j, "rms_acc_g"); rf_json_number(j, r->rms_acc_g);
    rf_json_key(j, "band"); rf_json_string(j, rf_comfort_band_name(r->band));
    rf_json_key(j, "iso2631"); rf_json_string(j, rf_comfort_reaction_name(r->iso2631));
    rf_json_key(j, "rms_travel"); rf_json_number(j, r->rms_travel);
    rf_json_key(j, "rms_tire_force_ratio"); rf_json_number(j, r->rms_tire_force_ratio);
    if (l->sine) { rf_json_key(j, "f_excitation_hz"); rf_json_number(j, r->f_excitation_hz); }
    rf_json_key(j, "rms_wheel_acc"); rf_json_number(j, r->rms_wheel_acc);
    if (l->full) { rf_json_key(j, "tracks"); rf_json_string(j, "identical"); }
    rf_json_end_object(j);
}

static void put_row(const layout *l, double v, const rf_comfort_result *r, int csv)
{
    char sep = csv ? ',' : ' ';
    cli_put_num(stdout, v, csv, 1);
    cli_put_num(stdout, r->rms_acc, csv, 0);
    cli_put_num(stdout, r->rms_acc_wk, csv, 0);
    cli_put_num(stdout, r->rms_acc_g, csv, 0);
    putchar(sep);
    if (csv) fputs(rf_comfort_band_name(r->band), stdout);
    else put_token(stdout, rf_comfort_band_name(r->band));
    putchar(sep);
    if (csv) fputs(rf_comfort_reaction_name(r->iso2631), stdout);
    else put_token(stdout, rf_comfort_reaction_name(r->iso2631));
    cli_put_num(stdout, r->rms_travel, csv, 0);
    cli_put_num(stdout, r->rms_tire_force_ratio, csv, 0);
    if (l->sine) cli_put_num(stdout, r->f_excitation_hz, csv, 0);
    cli_put_num(stdout, r->rms_wheel_acc, csv, 0);
    putchar('\n');
}

static void put_header(const layout *l, const cli_common *c, const rf_model *m,
                       const rf_system *s, const rf_road *road, const char *road_spec,
                       const rf_comfort_result *r)
{
    int i;
    printf("# ridefrf %s comfort\n", RF_VERSION);
    printf("# model: %s (%s car)\n", c->model_path, rf_model_kind_name(m->kind));
    for (i = 0; i < c->nsets; i++) printf("# override: %s\n", c->sets[i]);
    if (road->kind == RF_ROAD_SINE)
        printf("# road: %s (sine, amplitude %.12g m, wavelength %.12g m; f = V/L; "
               "RMS = |H(f)| A/sqrt(2), steady state)\n", road_spec, road->amp_m,
               road->wavelength_m);
    else
        printf("# road: %s (ISO 8608 class %s, Gd(n0) = %.12g m^3, n0 = 0.1 cycle/m, "
               "w = 2; RMS over %.12g-%.12g Hz, Simpson in ln f, grid refined to "
               "< %.0e change in RMS^2 between n/2 and n intervals)\n",
               road_spec, rf_road_iso8608_name(road->iso_class),
               rf_road_iso8608_gd_n0(road->iso_class), RF_COMFORT_F_LO_HZ,
               RF_COMFORT_F_HI_HZ, RF_COMFORT_REL_TOL);
    if (s->nw > 1)
        printf("# input: one road under every wheel, rear axle delayed by (a+b)/V = "
               "%.12g m / V\n", s->wheelbase);
    if (l->full)
        printf("# full car: left and right tracks identical (fully coherent)\n");
    printf("# outputs: rms_acc from %s (Wk weighted for rms_acc_wk); rms_travel from %s; "
           "rms_tire_force_ratio = RMS %s / static load %.12g N; rms_wheel_acc from %s\n",
           r->acc_output, r->travel_output, r->tire_output, r->static_load_n,
           r->wheel_acc_output);
    printf("# band, iso2631: labels with '_' for ' ' (key:value and --json use the "
           "exact strings)\n");
    printf("# units: speed_mps m/s; rms_acc, rms_acc_wk m/s^2; rms_acc_g g; rms_travel m; "
           "rms_tire_force_ratio 1;%s rms_wheel_acc m/s^2\n",
           l->sine ? " f_excitation_hz Hz;" : "");
}

static void put_columns(const layout *l, int csv)
{
    static const char *const cols[] = {"speed_mps", "rms_acc", "rms_acc_wk", "rms_acc_g",
                                       "band", "iso2631", "rms_travel",
                                       "rms_tire_force_ratio", "f_excitation_hz",
                                       "rms_wheel_acc"};
    size_t i;
    if (!csv) fputs("# ", stdout);
    for (i = 0; i < sizeof cols / sizeof cols[0]; i++) {
        if (!l->sine && strcmp(cols[i], "f_excitation_hz") == 0) continue;
        if (i) putchar(csv ? ',' : ' ');
        fputs(cols[i], stdout);
    }
    putchar('\n');
}

int cli_comfort(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "comfort"};
    cli_common c = {0};
    const char *road_spec = NULL, *speed_text = NULL, *v;
    static double speeds[CLI_COMFORT_MAX_SPEEDS];
    size_t nspeed, i, nwarn = 0;
    int json = 0, sweep = 0, r;
    rf_status worst = RF_OK;
    rf_model m;
    rf_system s;
    rf_road road;
    rf_comfort *w;
    rf_json j;
    layout l;
    char err[256];

    while (a.i < argc) {
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { comfort_help(); return 0; }
        if ((r = cli_opt(&a, "--json", 0, &v)) > 0) { json = 1; continue; }
        if ((r = cli_opt(&a, "--road", 1, &road_spec)) ||
            (r = cli_opt(&a, "--speed", 1, &speed_text)) ||
            (r = cli_common_arg(&a, &c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, comfort_opts);
    }
    if (!road_spec)
        return cli_fail("comfort", "--road ROAD is required (sine:amp=A,wavelength=L or "
                        "iso8608:A..H)");
    if (!speed_text) return cli_fail("comfort", "--speed V (m/s) is required");
    if (rf_road_parse(road_spec, &road, err, sizeof err) != RF_OK)
        return cli_fail("comfort", "%s", err);
    if ((nspeed = parse_speeds(speed_text, speeds, &sweep)) == 0) return CLI_EXIT_USAGE;
    if (json && c.csv)
        return cli_fail("comfort", "--json and --format csv exclude each other");
    if ((r = cli_load("comfort", &c, &m, &s)) != 0) return r;

    w = rf_comfort_alloc(&s);
    if (!w) return cli_fail("comfort", "out of memory");
    l.sine = road.kind == RF_ROAD_SINE;
    l.full = m.kind == RF_FULL;
    if (c.csv) sweep = 1;   /* CSV is always the table form */
    rf_json_init(&j, stdout);
    if (json && sweep) rf_json_begin_array(&j);
    for (i = 0; i < nspeed; i++) {
        rf_comfort_result res;
        rf_status st = rf_comfort_eval(w, &road, speeds[i], 0, &res);
        if (st == RF_EINVAL) {   /* cannot happen after the checks above */
            rf_comfort_free(w);
            return cli_fail("comfort", "invalid road or speed");
        }
        if (st != RF_OK) {
            nwarn++;
            if (worst == RF_OK || st == RF_ESINGULAR) worst = st;
        }
        if (json) {
            put_json(&j, &l, speeds[i], &res);
        } else if (!sweep) {
            put_keyvalue(&l, speeds[i], &res);
        } else {
            if (i == 0) {
                if (!c.csv) put_header(&l, &c, &m, &s, &road, road_spec, &res);
                put_columns(&l, c.csv);
            }
            put_row(&l, speeds[i], &res, c.csv);
        }
    }
    rf_comfort_free(w);
    if (json) {
        if (sweep) rf_json_end_array(&j);
        if (rf_json_finish(&j) != RF_OK) return cli_fail("comfort", "write error on stdout");
    }
    if (fflush(stdout) != 0) return cli_fail("comfort", "write error on stdout");
    if (nwarn)
        fprintf(stderr, "ridefrf comfort: warning: %zu of %zu speeds: %s%s\n", nwarn, nspeed,
                rf_strerror(worst),
                worst == RF_ENOCONV ? " (the grid limit was reached before the accuracy "
                                      "target: a very lightly damped mode or a very low "
                                      "speed; the values are unreliable, and infinite in "
                                      "truth for an undamped resonance)"
                                    : " (undamped resonance? values may be nan)");
    return 0;
}
