/* ridefrf modes — modal analysis table (doc/interface.md §5). */
#include <math.h>
#include <string.h>
#include "cli.h"
#include "ridefrf/modal.h"

static const char *const modes_opts[] = {"--shapes", "--format", "--help", NULL};

static void modes_help(void)
{
    printf("usage: ridefrf modes MODEL [--shapes] [--format table|csv] [-s key=value]\n\n"
           "Eigenvalues lambda of the free damped system (road held still), one row\n"
           "per complex pair or real pole, sorted by fn_hz:\n"
           "  fn_hz = |lambda|/2pi   fd_hz = |Im lambda|/2pi   zeta = -Re lambda/|lambda|\n"
           "An overdamped real pole is its own row with fd_hz = 0 and zeta = 1.\n"
           "  --shapes   add, per DOF, the mode-shape amplitude (largest = 1) and phase\n"
           "             in degrees, the dominant DOF (largest kinetic energy) and\n"
           "             each DOF's share X_ke of the kinetic energy m_jj |x_j|^2\n\n"
           "Limits: model values finite and within 1e15, masses, inertias, lengths\n"
           "and stiffnesses > 0, damping >= 0 (else exit 2 naming file, line, key).\n");
}

int cli_modes(int argc, char **argv)
{
    cli_args a = {argc, 1, argv, "modes"};
    cli_common c = {0};
    const char *v;
    int shapes = 0, r;
    rf_model m;
    rf_system s;
    rf_mode md[RF_MAX_MODE];
    size_t nm, i, j;
    rf_status st;

    while (a.i < argc) {
        if (cli_opt(&a, "--help", 0, &v) > 0) { modes_help(); return 0; }
        if (cli_opt(&a, "--shapes", 0, &v) > 0) { shapes = 1; continue; }
        if ((r = cli_common_arg(&a, &c)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        return cli_unknown(&a, modes_opts);
    }
    if ((r = cli_load("modes", &c, &m, &s)) != 0) return r;
    st = rf_modal_analyze(&s, shapes, md, &nm);
    if (st != RF_OK) return cli_fail("modes", "%s: %s", c.model_path, rf_strerror(st));
    const char sep = c.csv ? ',' : ' ';
    if (!c.csv) printf("# ridefrf %s modes\n# model: %s (%s car)\n# units: fn_hz Hz; fd_hz Hz; zeta 1%s\n# ",
                       RIDEFRF_VERSION_STRING, c.model_path, rf_model_kind_name(m.kind),
                       shapes ? "; X_amp 1 (largest = 1); X_phase_deg deg; X_ke 1 (share of the "
                       "mode's kinetic energy)" : "");
    printf("mode%cfn_hz%cfd_hz%czeta", sep, sep, sep);
    if (shapes) {
        for (j = 0; j < s.n; j++) printf("%c%s_amp%c%s_phase_deg", sep, s.dof[j], sep, s.dof[j]);
        printf("%cdominant", sep);
        for (j = 0; j < s.n; j++) printf("%c%s_ke", sep, s.dof[j]);
    }
    printf("\n");
    for (i = 0; i < nm; i++) {
        printf("%zu", i + 1);
        cli_put_num(stdout, md[i].fn_hz, c.csv, 0);
        cli_put_num(stdout, md[i].fd_hz, c.csv, 0);
        cli_put_num(stdout, md[i].zeta, c.csv, 0);
        if (shapes) {
            double share[RF_MAX_DOF];
            size_t dom = cli_mode_energy(&s, &md[i], share);
            for (j = 0; j < s.n; j++) cli_put_magphase(stdout, md[i].shape[j], c.csv);
            printf("%c%s", sep, s.dof[dom]);
            for (j = 0; j < s.n; j++) cli_put_num(stdout, share[j], c.csv, 0);
        }
        printf("\n");
    }
    return 0;
}
