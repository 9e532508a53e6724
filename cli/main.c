/* tvcert: torsional vibration certification of engine–propeller systems.  One binary, one verb. */
#include "cli.h"

#include "cfg.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

typedef int (*verb_fn)(int argc, char **argv);

static const struct {
    const char *name;
    verb_fn fn;
    const char *summary;
} verbs[] = {
    {"check", cli_check, "validate an engine or matrix file and print a summary"},
    {"modes", cli_modes, "strokes, inertia, natural frequencies vs crank angle, mode shapes"},
    {"simulate", cli_simulate, "one operating case to steady state: speeds, spectra, shear stress"},
    {"harmonic", cli_harmonic, "steady-state forced response order by order, a speed sweep in ms"},
    {"encoder", cli_encoder, "rig encoder capture -> angular speed, order spectrum, defects"},
    {"run", cli_run, "a survey matrix in parallel into a result store (cached, resumable)"},
    {"diff", cli_diff, "two result stores (engine revisions) case by case; exit 1/3 on changes"},
    {"report", cli_report, "the certification dossier (PDF) of a result store, by a template;\n"
               "             or the analysis document of an engine/2 harmonic result (JSON)"},
    {"export", cli_export, "the traces of a result store as CSV files"},
    {"migrate", cli_migrate, "an engine/1 file as the engine/2 file of the paper's form"},
};

static void usage(FILE *f)
{
    fprintf(f, "Usage: tvcert VERB [OPTIONS] ...\n\n"
               "Torsional vibration certification of engine-propeller systems (version %s).\n\n"
               "Verbs:\n",
            TV_VERSION);
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
        fprintf(f, "  %-10s %s\n", verbs[i].name, verbs[i].summary);
    fprintf(
        f,
        "\n'tvcert help VERB' (or 'tvcert VERB --help') describes each verb, its options, their\n"
        "ranges and its exit statuses; every verb takes --version.  Exit status: 0 ok, 1 a failed\n"
        "check or case, 2 bad input (diff: 3 a margin turned negative; run: 130 interrupted).\n");
}

static int find_verb(const char *name)
{
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
        if (!strcmp(name, verbs[i].name)) return (int)i;
    return -1;
}

/* "unknown verb" with the nearest verb when one is near: a few edits away or a prefix ("sim") */
static int unknown_verb(const char *name)
{
    int best = -1, dist = 3;
    for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++) {
        int d = cfg_edit_distance(name, verbs[i].name);
        if (*name && !strncmp(verbs[i].name, name, strlen(name))) d = 1;
        if (d < dist) dist = d, best = (int)i;
    }
    if (best >= 0) {
        fprintf(stderr, "tvcert: unknown verb '%s'; did you mean '%s'?\n", name, verbs[best].name);
        fprintf(stderr, "'tvcert help' lists the verbs.\n");
    } else {
        fprintf(stderr, "tvcert: unknown verb '%s'\n\n", name);
        usage(stderr);
    }
    return 2;
}

static int run_verb(int i, int argc, char **argv)
{
    char name[64];
    snprintf(name, sizeof name, "tvcert %s", verbs[i].name);
    argv[0] = name;
    return verbs[i].fn(argc, argv);
}

int main(int argc, char **argv)
{
    /* GSL's default handler aborts the process: one bad case must never kill a batch */
    gsl_set_error_handler_off();
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        (!strcmp(argv[1], "help") && argc == 2)) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("tvcert %s\n", TV_VERSION);
        return 0;
    }
    /* help VERB: the verb's own --help (GOption prints it and exits 0) */
    if (!strcmp(argv[1], "help")) {
        int i = find_verb(argv[2]);
        if (i < 0) return unknown_verb(argv[2]);
        char *hargv[] = {NULL, "--help", NULL};
        return run_verb(i, 2, hargv);
    }
    int i = find_verb(argv[1]);
    if (i < 0) return unknown_verb(argv[1]);
    return run_verb(i, argc - 1, argv + 1);
}
