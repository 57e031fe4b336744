/* ridefrf comfort — ride comfort and road holding on a road at speed
 * (doc/interface.md §7). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "ridefrf/comfort.h"
#include "ridefrf/fmt.h"
#include "ridefrf/grid.h"
#include "ridefrf/json.h"
#include "ridefrf/profile.h"
#include "ridefrf/road.h"
#include "ridefrf/spectrum.h"

/* A speed list or range longer than this is almost surely a typo. */
#define CLI_COMFORT_MAX_SPEEDS 10000
/* An ISO 8608 fit whose bands scatter by more than a factor e^0.7 = 2 RMS
 * around the waviness-2 line describes the profile poorly: say so. */
#define CLI_COMFORT_FIT_POOR 0.7

static const char *const comfort_opts[] = {"--road", "--speed", "--json", "--format",
                                           "--help", "--at", "--track-coherence", "--psd",
                                           "--grid", NULL};
/* --psd: points of the default grid, geometric over the band */
#define CLI_COMFORT_PSD_POINTS 600

static void comfort_help(void)
{
    printf("usage: ridefrf comfort MODEL --road ROAD --speed V [--json] [options]\n\n"
           "Ride comfort and road holding at speed V (m/s) on a road.\n\n"
           "  --road sine:amp=A,wavelength=L   one sinusoid, A and L in metres;\n"
           "                          excitation f = V/L; RMS = |H(f)| A/sqrt(2)\n"
           "                          (steady state, no band limit)\n"
           "  --road profile:FILE     a measured profile: '# x z' (distance, elevation,\n"
           "                          m; z_mm for mm) or '# x z_left z_right'; uniform\n"
           "                          spacing (uneven: resampled, with a warning); its\n"
           "                          Welch spectrum at each speed, and the ISO 8608\n"
           "                          class it fits (iso8608_class, iso8608_gd_n0)\n"
           "  --road iso8608:C        ISO 8608 class A..H random road,\n"
           "                          Gd(n0) = 16*4^k e-6 m^3, n0 = 0.1 cycle/m, w = 2;\n"
           "                          RMS^2 = integral of |H(f)|^2 Gd(f) df, 0.5-80 Hz\n"
           "  --speed V               m/s, > 0; or a sweep START:STOP:COUNT (linear,\n"
           "                          both ends included) or a list V1,V2,...\n"
           "  --json                  JSON: one object; an array of objects for a sweep\n"
           "  --format table|csv      sweeps: gnuplot table (default) or CSV\n"
           "  --at X,Y                also the body point X m ahead of and Y m left of\n"
           "                          the CG (half car: X or X,0): point_* keys\n"
           "  --track-coherence C     full car, random roads: left and right tracks\n"
           "                          with the road's PSD G each and magnitude-squared\n"
           "                          coherence C (cross-spectrum sqrt(C) G, real);\n"
           "                          0 = independent, 1 = identical (default)\n"
           "  --psd                   random roads, one speed: instead of the keys, the\n"
           "                          table of the PSDs they integrate, per frequency:\n"
           "                          road, CG acceleration (and Wk weighted), travel,\n"
           "                          tire force, wheel, pitch/roll (We), point and seat\n"
           "                          (Wk), and the cumulative Wk RMS from the band's\n"
           "                          lower end; '# mode' lines name the modes\n"
           "  --grid SPEC             with --psd: log:F1:F2:N or lin:F1:F2:N inside the\n"
           "                          band (default log over the band, %d points)\n"
           "  -s key=value            override a model key (repeatable)\n\n"
           "Half and full cars: one road under every wheel, rear axle delayed by\n"
           "(a+b)/V; full car: left and right tracks identical (fully coherent).\n\n",
           CLI_COMFORT_PSD_POINTS);
    printf("Keys (one speed: 'key: value' lines, numbers to 12 significant digits):\n"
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
           "  tracks                'identical', 'partly coherent' or 'independent'\n"
           "                        (full car only, extension)\n"
           "  point_rms_acc, point_rms_acc_wk, point_iso2631   with --at: the body\n"
           "                        point's vertical acceleration, m/s^2 (Wk; label)\n"
           "  seat_rms_acc, seat_rms_acc_wk, seat_iso2631, seat_rms_travel   with a\n"
           "                        seat in the model (seat_m, seat_k, seat_c, seat_x,\n"
           "                        seat_y): the seat DOF, m/s^2; seat minus body, m\n"
           "  rms_pitch_acc_we, rms_roll_acc_we   half/full cars: rad/s^2, ISO 2631-1\n"
           "                        We weighted (0 for a half car's roll)\n"
           "  vtv                   half/full: sqrt(A^2 + (0.4 P)^2 + (0.63 R)^2),\n"
           "                        A the seat's (else the point's, else the CG's)\n"
           "                        Wk RMS; 0.4, 0.63 m/rad: ISO 2631-1 Table 1\n"
           "  track_coherence       with --track-coherence\n\n"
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
    int coherence_given;   /* --track-coherence */
    double coherence;
    const char *tracks;    /* full car: "identical", "independent", ... */
    double at_x, at_y;     /* --at */
    const rf_spectrum_iso_fit *fit;   /* profile roads: the ISO 8608 fit */
} layout;

/* Keys of comfort where people sit after the basic ones: a number, or a label. */
typedef struct {
    const char *key;
    double v;
    const char *label;   /* non-NULL: a label, not a number */
} extra_kv;
#define MAX_EXTRA 16

static size_t extra_keys(const layout *l, const rf_comfort_result *r, extra_kv *kv)
{
    size_t n = 0;
    if (r->has_point) {
        kv[n++] = (extra_kv){"point_rms_acc", r->point_rms_acc, NULL};
        kv[n++] = (extra_kv){"point_rms_acc_wk", r->point_rms_acc_wk, NULL};
        kv[n++] = (extra_kv){"point_iso2631", 0, rf_comfort_reaction_name(r->point_iso2631)};
    }
    if (r->has_seat) {
        kv[n++] = (extra_kv){"seat_rms_acc", r->seat_rms_acc, NULL};
        kv[n++] = (extra_kv){"seat_rms_acc_wk", r->seat_rms_acc_wk, NULL};
        kv[n++] = (extra_kv){"seat_iso2631", 0, rf_comfort_reaction_name(r->seat_iso2631)};
        kv[n++] = (extra_kv){"seat_rms_travel", r->seat_rms_travel, NULL};
    }
    if (r->has_rotation) {
        kv[n++] = (extra_kv){"rms_pitch_acc_we", r->rms_pitch_acc_we, NULL};
        kv[n++] = (extra_kv){"rms_roll_acc_we", r->rms_roll_acc_we, NULL};
        kv[n++] = (extra_kv){"vtv", r->vtv, NULL};
    }
    if (l->coherence_given) kv[n++] = (extra_kv){"track_coherence", l->coherence, NULL};
    if (l->fit) {
        kv[n++] = (extra_kv){"iso8608_class", 0, rf_road_iso8608_name(l->fit->iso_class)};
        kv[n++] = (extra_kv){"iso8608_gd_n0", l->fit->gd_n0, NULL};
        kv[n++] = (extra_kv){"iso8608_fit_n_lo_cpm", l->fit->n_lo_cpm, NULL};
        kv[n++] = (extra_kv){"iso8608_fit_n_hi_cpm", l->fit->n_hi_cpm, NULL};
        kv[n++] = (extra_kv){"f_lo_hz", r->f_lo_hz, NULL};
        kv[n++] = (extra_kv){"f_hi_hz", r->f_hi_hz, NULL};
    }
    return n;
}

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
    if (l->full) printf("tracks: %s\n", l->tracks);
    {
        extra_kv kv[MAX_EXTRA];
        size_t i, n = extra_keys(l, r, kv);
        for (i = 0; i < n; i++) {
            printf("%s: ", kv[i].key);
            if (kv[i].label) fputs(kv[i].label, stdout);
            else cli_put_num(stdout, kv[i].v, 0, 1);
            putchar('\n');
        }
    }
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
    if (l->full) { rf_json_key(j, "tracks"); rf_json_string(j, l->tracks); }
    {
        extra_kv kv[MAX_EXTRA];
        size_t i, n = extra_keys(l, r, kv);
        for (i = 0; i < n; i++) {
            rf_json_key(j, kv[i].key);
            if (kv[i].label) rf_json_string(j, kv[i].label);
            else rf_json_number(j, kv[i].v);
        }
    }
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
    {
        extra_kv kv[MAX_EXTRA];
        size_t i, n = extra_keys(l, r, kv);
        for (i = 0; i < n; i++) {
            if (!kv[i].label) { cli_put_num(stdout, kv[i].v, csv, 0); continue; }
            putchar(sep);
            if (csv) fputs(kv[i].label, stdout);
            else put_token(stdout, kv[i].label);
        }
    }
    putchar('\n');
}

/* The header lines that say what was driven on what: model, overrides,
 * road, input, tracks. */
static void put_describe(const layout *l, const cli_common *c, const rf_model *m,
                         const rf_system *s, const rf_road *road, const char *road_spec)
{
    int i;
    printf("# model: %s (%s car)\n", c->model_path, rf_model_kind_name(m->kind));
    for (i = 0; i < c->nsets; i++) printf("# override: %s\n", c->sets[i]);
    if (road->kind == RF_ROAD_SINE)
        printf("# road: %s (sine, amplitude %.12g m, wavelength %.12g m; f = V/L; "
               "RMS = |H(f)| A/sqrt(2), steady state)\n", road_spec, road->amp_m,
               road->wavelength_m);
    else if (road->kind == RF_ROAD_PROFILE)
        printf("# road: %s (measured profile, %zu track%s; Welch spectrum, %zu segments of "
               "%.12g m; RMS over 0.5-80 Hz within the profile's band, per speed: f_lo_hz, "
               "f_hi_hz; fits ISO 8608 class %s, Gd(n0) = %.6g m^3 over %.6g-%.6g cycle/m)\n",
               road_spec, rf_spectrum_tracks(road->spectrum),
               rf_spectrum_tracks(road->spectrum) == 1 ? "" : "s",
               rf_spectrum_segments(road->spectrum), 1.0 / rf_spectrum_dn(road->spectrum),
               rf_road_iso8608_name(l->fit->iso_class), l->fit->gd_n0, l->fit->n_lo_cpm,
               l->fit->n_hi_cpm);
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
    if (l->full && !l->coherence_given)
        printf("# full car: left and right tracks identical (fully coherent)\n");
    else if (l->full)
        printf("# full car: left and right tracks with the road's PSD G each and "
               "magnitude-squared coherence %.12g (cross-spectrum sqrt(C) G)\n", l->coherence);
}

static void put_header(const layout *l, const cli_common *c, const rf_model *m,
                       const rf_system *s, const rf_road *road, const char *road_spec,
                       const rf_comfort_result *r)
{
    printf("# ridefrf %s comfort\n", RIDEFRF_VERSION_STRING);
    put_describe(l, c, m, s, road, road_spec);
    printf("# outputs: rms_acc from %s (Wk weighted for rms_acc_wk); rms_travel from %s; "
           "rms_tire_force_ratio = RMS %s / static load %.12g N; rms_wheel_acc from %s\n",
           r->acc_output, r->travel_output, r->tire_output, r->static_load_n,
           r->wheel_acc_output);
    printf("# band, iso2631: labels with '_' for ' ' (key:value and --json use the "
           "exact strings)\n");
    printf("# units: speed_mps m/s; rms_acc, rms_acc_wk m/s^2; rms_acc_g g; rms_travel m; "
           "rms_tire_force_ratio 1;%s rms_wheel_acc m/s^2\n",
           l->sine ? " f_excitation_hz Hz;" : "");
    {
        extra_kv kv[MAX_EXTRA];
        size_t n = extra_keys(l, r, kv);
        if (n == 0) return;
        printf("# more keys:");
        if (r->has_point)
            printf(" point_* at the body point x = %.12g m, y = %.12g m from the CG "
                   "(m/s^2, Wk);", l->at_x, l->at_y);
        if (r->has_seat) printf(" seat_* on the seat DOF (m/s^2, Wk; seat_rms_travel m);");
        if (r->has_rotation)
            printf(" rms_pitch_acc_we, rms_roll_acc_we rad/s^2 (ISO 2631-1 We);"
                   " vtv m/s^2 = sqrt(A^2 + (0.4 P)^2 + (0.63 R)^2), A = %s Wk RMS;",
                   r->has_seat ? "seat" : r->has_point ? "point" : "CG");
        if (l->coherence_given) printf(" track_coherence 1;");
        if (l->fit) printf(" iso8608_gd_n0 m^3; iso8608_fit_n_*_cpm cycle/m; f_*_hz Hz;");
        putchar('\n');
    }
}

static void put_columns(const layout *l, const rf_comfort_result *r, int csv)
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
    {
        extra_kv kv[MAX_EXTRA];
        size_t n = extra_keys(l, r, kv);
        for (i = 0; i < n; i++) {
            putchar(csv ? ',' : ' ');
            fputs(kv[i].key, stdout);
        }
    }
    putchar('\n');
}

/* comfort --psd: the PSD table at one speed on grid g (inside the band of
 * *r, checked by the caller). Returns rf_comfort_psd_at's worst status. */
static rf_status put_psd(rf_comfort *w, const layout *l, const cli_common *c,
                         const rf_model *m, const rf_system *s, const rf_road *road,
                         const char *road_spec, double v, const rf_grid *g,
                         const rf_comfort_result *r)
{
    rf_mode md[RF_MAX_MODE];
    size_t nm = 0, i, j;
    double prev[3] = {0}, sum[3] = {0}, fprev = 0;
    rf_status worst = RF_OK;
    char row[16 * (RF_FMT_G_MAX + 1)], *p;
    const char sep = c->csv ? ',' : ' ';

    if (!c->csv) {
        printf("# ridefrf %s comfort --psd\n", RIDEFRF_VERSION_STRING);
        put_describe(l, c, m, s, road, road_spec);
        printf("# speed: %.12g m/s; band %.12g-%.12g Hz (as the comfort keys: rms_acc_wk "
               "%.12g m/s^2", v, r->f_lo_hz, r->f_hi_hz, r->rms_acc_wk);
        if (r->has_point) printf(", point_rms_acc_wk %.12g", r->point_rms_acc_wk);
        if (r->has_seat) printf(", seat_rms_acc_wk %.12g", r->seat_rms_acc_wk);
        printf("); *_cum_rms: sqrt of the trapezoid integral of the PSD from the grid's "
               "first point, on this grid\n");
        if (rf_modal_analyze(s, 1, md, &nm) == RF_OK)
            for (i = 0; i < nm; i++) {
                double share[RF_MAX_DOF];
                size_t dom = cli_mode_energy(s, &md[i], share);
                printf("# mode %zu: fn_hz %.12g zeta %.12g dominant %s\n", i + 1, md[i].fn_hz,
                       md[i].zeta, s->dof[dom]);
            }
        printf("# units: f_hz Hz; road_psd m^2/Hz; acc_psd, acc_wk_psd, wheel_acc_psd, "
               "point_*_psd, seat_*_psd (m/s^2)^2/Hz; travel_psd m^2/Hz; tire_force_psd "
               "N^2/Hz; pitch_acc_we_psd, roll_acc_we_psd (rad/s^2)^2/Hz; *_cum_rms m/s^2\n");
        printf("# ");
    }
    printf("f_hz%croad_psd%cacc_psd%cacc_wk_psd%cacc_wk_cum_rms%ctravel_psd%ctire_force_psd"
           "%cwheel_acc_psd", sep, sep, sep, sep, sep, sep, sep);
    if (r->has_rotation) printf("%cpitch_acc_we_psd%croll_acc_we_psd", sep, sep);
    if (r->has_point) printf("%cpoint_acc_psd%cpoint_acc_wk_psd%cpoint_acc_wk_cum_rms", sep, sep, sep);
    if (r->has_seat) printf("%cseat_acc_psd%cseat_acc_wk_psd%cseat_acc_wk_cum_rms", sep, sep, sep);
    putchar('\n');
    for (i = 0; i < g->n; i++) {
        double f = rf_grid_at(g, i);
        rf_comfort_psd q;
        rf_status st = rf_comfort_psd_at(w, road, v, f, &q);
        const double wk[3] = {q.acc_wk, q.point_acc_wk, q.seat_acc_wk};
        if (st != RF_OK && (worst == RF_OK || st == RF_ESINGULAR)) worst = st;
        for (j = 0; j < 3; j++) {   /* trapezoid in f */
            if (i) sum[j] += 0.5 * (wk[j] + prev[j]) * (f - fprev);
            prev[j] = wk[j];
        }
        fprev = f;
        p = cli_fmt_num(row, f, c->csv, 1);
        p = cli_fmt_num(p, q.road, c->csv, 0);
        p = cli_fmt_num(p, q.acc, c->csv, 0);
        p = cli_fmt_num(p, q.acc_wk, c->csv, 0);
        p = cli_fmt_num(p, sqrt(sum[0]), c->csv, 0);
        p = cli_fmt_num(p, q.travel, c->csv, 0);
        p = cli_fmt_num(p, q.tire_force, c->csv, 0);
        p = cli_fmt_num(p, q.wheel_acc, c->csv, 0);
        if (r->has_rotation) {
            p = cli_fmt_num(p, q.pitch_acc_we, c->csv, 0);
            p = cli_fmt_num(p, q.roll_acc_we, c->csv, 0);
        }
        if (r->has_point) {
            p = cli_fmt_num(p, q.point_acc, c->csv, 0);
            p = cli_fmt_num(p, q.point_acc_wk, c->csv, 0);
            p = cli_fmt_num(p, sqrt(sum[1]), c->csv, 0);
        }
        if (r->has_seat) {
            p = cli_fmt_num(p, q.seat_acc, c->csv, 0);
            p = cli_fmt_num(p, q.seat_acc_wk, c->csv, 0);
            p = cli_fmt_num(p, sqrt(sum[2]), c->csv, 0);
        }
        *p++ = '\n';
        fwrite(row, 1, (size_t)(p - row), stdout);
    }
    return worst;
}

/* --track-coherence of a full car on a random road, into opt and l. */
static int parse_coherence(const char *text, const rf_model *m, const rf_road *road,
                           rf_comfort_options *opt, layout *l)
{
    double coh;
    if (m->kind != RF_FULL)
        return cli_fail("comfort", "--track-coherence: a %s car has one track "
                        "(left and right tracks need a full car)", rf_model_kind_name(m->kind));
    if (!cli_number(text, &coh) || !(coh >= 0 && coh <= 1))
        return cli_fail("comfort", "--track-coherence '%s': must be a number from 0 "
                        "(independent tracks) to 1 (identical)", text);
    if (road->kind == RF_ROAD_SINE)
        return cli_fail("comfort", "--track-coherence: a sine road is the same "
                        "sinusoid on both tracks; coherence applies to random roads");
    opt->track_coherence = coh;
    l->coherence_given = 1;
    l->coherence = coh;
    l->tracks = coh == 1 ? "identical" : coh == 0 ? "independent" : "partly coherent";
    return 0;
}

/* A profile road: its spectrum (into road->spectrum and *spec, the caller
 * frees it), the ISO 8608 fit, and the band it covers at every speed. */
static int load_profile(rf_road *road, int coherence_given, const rf_model *m,
                        const double *speeds, size_t nspeed, rf_spectrum **spec,
                        rf_spectrum_iso_fit *fit, layout *l)
{
    rf_profile_info info;
    rf_status st;
    double n_lo, n_hi;
    char err[256];
    size_t i;
    int band_warned = 0;
    if ((st = rf_profile_scan(road->profile_path, &info, err, sizeof err)) != RF_OK ||
        (st = rf_profile_spectrum(road->profile_path, &info, spec, err, sizeof err)) != RF_OK)
        return cli_fail("comfort", "%s", st == RF_ENOMEM ? "out of memory" : err);
    if (info.resampled)
        fprintf(stderr, "ridefrf comfort: warning: %s: uneven spacing (steps %.6g to "
                "%.6g m): resampled every %.6g m by linear interpolation\n",
                road->profile_path, info.step_min_m, info.step_max_m, info.dx_m);
    road->spectrum = *spec;
    if (rf_spectrum_iso8608_fit(*spec, fit) != RF_OK)
        return cli_fail("comfort", "%s: no one-third-octave band of 0.011-2.83 cycle/m "
                        "lies in the profile's band: too short or too coarse for an "
                        "ISO 8608 class", road->profile_path);
    l->fit = fit;
    if (fit->rms_log_dev > CLI_COMFORT_FIT_POOR)
        fprintf(stderr, "ridefrf comfort: warning: %s: the spectrum departs from an ISO "
                "8608 slope (waviness 2) by a factor %.3g RMS over the fitted bands; "
                "class %s is nominal\n", road->profile_path, exp(fit->rms_log_dev),
                rf_road_iso8608_name(fit->iso_class));
    if (rf_spectrum_tracks(*spec) == 2 && coherence_given)
        return cli_fail("comfort", "--track-coherence: the profile's two tracks give "
                        "their own coherence");
    if (rf_spectrum_tracks(*spec) == 2 && m->kind == RF_FULL) l->tracks = "measured";
    rf_spectrum_band(*spec, &n_lo, &n_hi);
    for (i = 0; i < nspeed; i++) {
        double lo = fmax(RF_COMFORT_F_LO_HZ, n_lo * speeds[i]);
        double hi = fmin(RF_COMFORT_F_HI_HZ, n_hi * speeds[i]);
        if (!(lo < hi))
            return cli_fail("comfort", "%s: at %.12g m/s the profile's band %.6g-%.6g "
                            "cycle/m is %.6g-%.6g Hz, outside 0.5-80 Hz", road->profile_path,
                            speeds[i], n_lo, n_hi, n_lo * speeds[i], n_hi * speeds[i]);
        if ((lo > RF_COMFORT_F_LO_HZ || hi < RF_COMFORT_F_HI_HZ) && !band_warned) {
            fprintf(stderr, "ridefrf comfort: warning: %s: the profile resolves "
                    "%.6g-%.6g cycle/m, so at %.12g m/s the RMS covers %.6g-%.6g Hz "
                    "of 0.5-80 Hz (f_lo_hz, f_hi_hz)\n", road->profile_path, n_lo, n_hi,
                    speeds[i], lo, hi);
            band_warned = 1;
        }
    }
    return 0;
}

/* --psd: the table at one speed over grid (NULL: the band the keys
 * integrate, CLI_COMFORT_PSD_POINTS points). */
static int run_psd(rf_comfort *w, const layout *l, const cli_common *c, const rf_model *m,
                   const rf_system *s, const rf_road *road, const char *road_spec, double speed,
                   const char *grid_text, rf_grid *grid)
{
    rf_comfort_result res;
    rf_status st = rf_comfort_eval(w, road, speed, 0, &res);
    if (st == RF_OK || st == RF_ENOCONV || st == RF_EILLCOND) {
        if (!grid_text) {
            grid->log = 1;
            grid->fmin_hz = res.f_lo_hz;
            grid->fmax_hz = res.f_hi_hz;
            grid->n = CLI_COMFORT_PSD_POINTS;
        } else if (grid->fmin_hz < res.f_lo_hz || grid->fmax_hz > res.f_hi_hz) {
            return cli_fail("comfort", "--grid '%s': outside the band %.12g-%.12g Hz "
                            "the comfort keys integrate at %.12g m/s", grid_text,
                            res.f_lo_hz, res.f_hi_hz, speed);
        }
        st = put_psd(w, l, c, m, s, road, road_spec, speed, grid, &res);
    }
    if (st == RF_EINVAL) return cli_fail("comfort", "invalid road or speed");
    if (fflush(stdout) != 0) return cli_fail("comfort", "write error on stdout");
    if (st != RF_OK)
        fprintf(stderr, "ridefrf comfort: warning: --psd: %s (undamped resonance? values "
                "may be nan)\n", rf_strerror(st));
    return 0;
}

/* The keys at every speed: JSON, key = value lines (one speed) or a table. */
static int run_speeds(rf_comfort *w, const layout *l, const cli_common *c, const rf_model *m,
                      const rf_system *s, const rf_road *road, const char *road_spec,
                      const double *speeds, size_t nspeed, int json, int sweep)
{
    rf_status worst = RF_OK;
    size_t i, nwarn = 0;
    rf_json j;
    if (c->csv) sweep = 1;   /* CSV is always the table form */
    rf_json_init(&j, stdout);
    if (json && sweep) rf_json_begin_array(&j);
    for (i = 0; i < nspeed; i++) {
        rf_comfort_result res;
        rf_status st = rf_comfort_eval(w, road, speeds[i], 0, &res);
        if (st == RF_EINVAL)   /* cannot happen after the checks above */
            return cli_fail("comfort", "invalid road or speed");
        if (st != RF_OK) {
            nwarn++;
            if (worst == RF_OK || st == RF_ESINGULAR) worst = st;
        }
        if (json) {
            put_json(&j, l, speeds[i], &res);
        } else if (!sweep) {
            put_keyvalue(l, speeds[i], &res);
        } else {
            if (i == 0) {
                if (!c->csv) put_header(l, c, m, s, road, road_spec, &res);
                put_columns(l, &res, c->csv);
            }
            put_row(l, speeds[i], &res, c->csv);
        }
    }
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

int cli_comfort(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "comfort"};
    cli_common c = {0};
    const char *road_spec = NULL, *speed_text = NULL, *v, *at_text = NULL, *coh_text = NULL;
    const char *grid_text = NULL;
    const cli_opt_value values[] = {
        {"--road", &road_spec}, {"--speed", &speed_text}, {"--at", &at_text},
        {"--track-coherence", &coh_text}, {"--grid", &grid_text}, {NULL, NULL}};
    rf_grid grid;
    int psd = 0;
    rf_comfort_options opt;
    rf_spectrum *spec = NULL;
    rf_spectrum_iso_fit fit;
    static double speeds[CLI_COMFORT_MAX_SPEEDS];
    size_t nspeed;
    int json = 0, sweep = 0, r;
    rf_model m;
    rf_system s;
    rf_road road;
    rf_comfort *w;
    layout l;
    char err[256];

    while (a.i < argc) {
        if ((r = cli_opt(&a, "--help", 0, &v)) > 0) { comfort_help(); return 0; }
        if ((r = cli_opt(&a, "--json", 0, &v)) > 0) { json = 1; continue; }
        if ((r = cli_opt(&a, "--psd", 0, &v)) > 0) { psd = 1; continue; }
        if ((r = cli_opt_values(&a, values)) || (r = cli_common_arg(&a, &c))) {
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
    if (grid_text && !psd) return cli_fail("comfort", "--grid goes with --psd (the PSD table)");
    if (psd && json) return cli_fail("comfort", "--psd writes a table; --json does not apply");
    if (psd && sweep)
        return cli_fail("comfort", "--psd needs one speed (got '%s'): the table is per "
                        "frequency at that speed", speed_text);
    if (psd && road.kind == RF_ROAD_SINE)
        return cli_fail("comfort", "--psd: a sine road has a line spectrum (one frequency, "
                        "V/L); --psd needs an iso8608 or profile road");
    if (grid_text && rf_grid_parse(grid_text, &grid, err, sizeof err) != RF_OK)
        return cli_fail("comfort", "%s", err);
    if ((r = cli_load("comfort", &c, &m, &s)) != 0) return r;

    memset(&l, 0, sizeof l);
    rf_comfort_options_init(&opt);
    if (at_text) {
        if ((r = cli_at("comfort", at_text, &m, &opt.at_x_m, &opt.at_y_m)) != 0) return r;
        opt.at = 1;
        l.at_x = opt.at_x_m;
        l.at_y = opt.at_y_m;
    }
    l.tracks = "identical";
    if (coh_text && (r = parse_coherence(coh_text, &m, &road, &opt, &l)) != 0) return r;
    if (road.kind == RF_ROAD_PROFILE &&
        (r = load_profile(&road, coh_text != NULL, &m, speeds, nspeed, &spec, &fit, &l)) != 0) {
        rf_spectrum_free(spec);
        return r;
    }
    w = rf_comfort_alloc_opts(&s, &opt);
    if (!w) {
        rf_spectrum_free(spec);
        return cli_fail("comfort", "out of memory");
    }
    l.sine = road.kind == RF_ROAD_SINE;
    l.full = m.kind == RF_FULL;
    r = psd ? run_psd(w, &l, &c, &m, &s, &road, road_spec, speeds[0], grid_text, &grid)
            : run_speeds(w, &l, &c, &m, &s, &road, road_spec, speeds, nspeed, json, sweep);
    rf_comfort_free(w);
    rf_spectrum_free(spec);
    return r;
}
