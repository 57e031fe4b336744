/* ridefrf — entry point: dispatch to a verb. */
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "ridefrf/text.h"
#include "ridefrf/version.h"

static const struct {
    const char *name;
    int (*run)(int, char **);
    const char *what;
} verbs[] = {
    {"frf", cli_frf, "frequency response of outputs to a road or force input"},
    {"modes", cli_modes, "natural frequencies and damping ratios"},
    {"transmissibility", cli_transmissibility, "closed-form quarter-car transmissibility"},
    {"comfort", cli_comfort, "ride comfort and road holding on a sine or ISO 8608 road"},
    {"sweep", cli_sweep, "frf tables or summaries over parameter values"},
    {"compare", cli_compare, "two settings (soft/hard): crossovers, envelope, regions"},
    {"diagnose", cli_diagnose, "why the model and the rig disagree, and which effect fixes it"},
    {"rig", cli_rig, "virtual quarter-car test rig: stepped-sine measurements with effects"},
    {"extract", cli_extract, "fundamentals of a rig time series as a MEASURED table"},
};
#define NVERBS (sizeof verbs / sizeof verbs[0])

static void usage(FILE *f)
{
    size_t i;
    fprintf(f, "usage: ridefrf VERB MODEL [options]   (ridefrf help VERB = ridefrf VERB --help)\n"
               "       ridefrf help | --help | --version\n\nverbs:\n");
    for (i = 0; i < NVERBS; i++) fprintf(f, "  %-17s %s\n", verbs[i].name, verbs[i].what);
    fprintf(f, "\nModel files: see README.md. Exit status 2 on any bad input.\n");
}

/* The verb called name, or NVERBS after saying so (with the nearest name). */
static size_t find_verb(const char *name)
{
    const char *names[NVERBS], *near;
    size_t i;
    for (i = 0; i < NVERBS; i++)
        if (strcmp(name, verbs[i].name) == 0) return i;
    for (i = 0; i < NVERBS; i++) names[i] = verbs[i].name;
    near = rf_text_nearest(name, strlen(name), names, NVERBS);
    fprintf(stderr, "ridefrf: unknown verb '%s'%s%s%s (ridefrf help lists them)\n",
            name, near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
    return NVERBS;
}

int main(int argc, char **argv)
{
    size_t i;
    if (argc < 2) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("ridefrf %s\n", rf_version());
        return 0;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        (strcmp(argv[1], "help") == 0 && argc == 2)) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "help") == 0) {   /* help VERB: that verb's --help */
        char help[] = "--help", *args[3];
        if (argc > 3) {
            fprintf(stderr, "ridefrf help: one verb at most, got %d words (ridefrf help VERB)\n",
                    argc - 2);
            return CLI_EXIT_USAGE;
        }
        if ((i = find_verb(argv[2])) == NVERBS) return CLI_EXIT_USAGE;
        args[0] = argv[2]; args[1] = help; args[2] = NULL;
        return verbs[i].run(2, args);
    }
    if ((i = find_verb(argv[1])) == NVERBS) return CLI_EXIT_USAGE;
    return verbs[i].run(argc - 1, argv + 1);
}
