/* ridefrf transmissibility — closed-form quarter-car Ts, Tu (doc/interface.md §6). */
#include <string.h>
#include "cli.h"
#include "ridefrf/closed.h"
#include "ridefrf/grid.h"

static const char *const tr_opts[] = {"--grid", "--format", "--help", NULL};

static void tr_help(void)
{
    printf("usage: ridefrf transmissibility MODEL [--grid SPEC] [--format table|csv]\n\n"
           "Closed-form quarter-car displacement transmissibilities, s = j 2 pi f:\n"
           "  D  = (ms s^2 + cs s + ks)(mu s^2 + (cs+ct) s + ks + kt) - (cs s + ks)^2\n"
           "  Ts = zs/zr = (cs s + ks)(ct s + kt) / D\n"
           "  Tu = zu/zr = (ms s^2 + cs s + ks)(ct s + kt) / D\n"
           "  --grid   as for frf (default log:0.1:100:500)\n\n"
           "Limits: N from 2 to 1e8; where D = 0 (an undamped resonance hit exactly)\n"
           "the row prints inf with a nan phase, never a finite number.\n");
}

int cli_transmissibility(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "transmissibility"};
    cli_common c = {0};
    const char *grid_spec = "log:0.1:100:500", *v;
    char err[256];
    rf_model m;
    rf_system s;
    rf_grid g;
    size_t i;
    int r;

    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { tr_help(); return 0; }
        if ((r = cli_opt(&a, "--grid", 1, &grid_spec)) || (r = cli_common_arg(&a, &c))) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, tr_opts);
    }
    if (rf_grid_parse(grid_spec, &g, err, sizeof err) != RF_OK)
        return cli_fail("transmissibility", "%s", err);
    if ((r = cli_load("transmissibility", &c, &m, &s)) != 0) return r;
    if (m.kind != RF_QUARTER)
        return cli_fail("transmissibility", "%s: closed forms exist for the quarter car only "
                        "(this is a %s car; use frf)", c.model_path, rf_model_kind_name(m.kind));
    static char buf[1 << 16];
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    if (!c.csv)
        printf("# ridefrf %s transmissibility (closed form)\n# model: %s (quarter car)\n"
               "# grid: %s\n# units: f_hz Hz; Ts_mag m/m; Tu_mag m/m; *_phase_deg deg\n"
               "# f_hz Ts_mag Ts_phase_deg Tu_mag Tu_phase_deg\n",
               RIDEFRF_VERSION_STRING, c.model_path, grid_spec);
    else
        printf("f_hz,Ts_mag,Ts_phase_deg,Tu_mag,Tu_phase_deg\n");
    for (i = 0; i < g.n; i++) {
        double f = rf_grid_at(&g, i);
        rf_closed t = rf_closed_quarter(&m, f);
        cli_put_num(stdout, f, c.csv, 1);
        cli_put_magphase(stdout, t.ts, c.csv);
        cli_put_magphase(stdout, t.tu, c.csv);
        fputc('\n', stdout);
    }
    if (fflush(stdout) != 0) return cli_fail("transmissibility", "write error on stdout");
    return 0;
}
