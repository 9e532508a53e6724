/* cli_engine: `tvcert check` (engine or matrix file) and `tvcert modes`. */
#include "cli.h"

#include "engine_cfg.h"
#include "line.h"
#include "summary.h"

#include <glib.h>
#include <stdio.h>
#include <string.h>

int cli_check_engine(const char *prog, const char *path)
{
    tv_err err = {0};
    engine_doc *ed = NULL;
    if (engine_doc_load(&ed, path, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid engine file\n", prog, path);
        return 2;
    }
    int rc = sum_check_engine(stdout, ed, &err);
    if (rc) fprintf(stderr, "%s: %s\n", path, err.msg);
    engine_doc_free(ed);
    return rc ? 2 : 0;
}

int cli_check(int argc, char **argv)
{
    GOptionContext *ctx = g_option_context_new("FILE.yaml... - validate engine and matrix files");
    g_option_context_set_summary(
        ctx, "Checks each file in turn (an engine file, or a matrix file with its engine) and\n"
             "reports every problem as file:line:column: key: what (got X); prints a summary\n"
             "of each valid file on stdout.\n"
             "Exit status: 0 every file valid, 2 bad input (some file is not valid).");
    int rc = cli_parse(ctx, &argc, &argv, NULL, NULL);
    g_option_context_free(ctx);
    if (rc) return rc;
    if (argc < 2) {
        fprintf(stderr, "%s: give one or more files (see --help)\n", argv[0]);
        return 2;
    }
    /* every file, even after a bad one: the exit status is the worst */
    int printed = 0; /* a blank line between the summaries of valid files */
    for (int i = 1; i < argc; i++) {
        if (printed) printf("\n");
        tv_err err = {0};
        char *schema = cli_schema_of(argv[i], &err);
        int r;
        if (err.code) {
            fprintf(stderr, "%s\n", err.msg);
            r = 2;
        } else {
            int is_matrix =
                schema && !strncmp(schema, "matrix/", 7); /* matrix/1, or a version it rejects */
            r = is_matrix                            ? cli_check_matrix(argv[0], argv[i])
                : cli_is_engine2(argv[i])                ? cli_check_engine2(argv[0], argv[i])
                                                         : cli_check_engine(argv[0], argv[i]);
        }
        g_free(schema);
        fflush(stdout);
        printed |= r == 0;
        if (r > rc) rc = r;
    }
    return rc;
}

int cli_modes(int argc, char **argv)
{
    int nel = 0, npos = 72, nmodes = -1, json = 0; /* modes: 3 (engine/1), all (engine/2) */
    const GOptionEntry entries[] = {
        CLI_NUM("elements-per-segment", 'e',
                "elements per crankshaft segment (default: the file's)", "N"),
        CLI_NUM("positions", 'p', "crank positions over a revolution (default 72)", "N"),
        CLI_NUM("modes", 'k', "elastic modes to report (default 3)", "K"),
        {"json", 0, 0, G_OPTION_ARG_NONE, &json, "one JSON object on stdout instead of the text",
         NULL},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {{LIM_ELEMENTS, NULL, &nel},
                            {LIM_POSITIONS, NULL, &npos},
                            {LIM_REPORT_MODES, NULL, &nmodes},
                            {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx = g_option_context_new(
        "ENGINE.yaml - strokes, inertia, natural frequencies vs crank angle, mode shapes");
    g_option_context_set_summary(
        ctx, "Free vibration of the coupled engine-crankshaft-propeller system with the\n"
             "engine inertia frozen at each crank angle (paper Fig. 11), on stdout.\n"
             "An engine/2 file (lumped shaft line with crank throws): the natural frequencies\n"
             "with the throws at their mean inertia and over one revolution with each throw\n"
             "frozen at I(theta); --modes defaults to every elastic mode there.\n"
             "Exit status: 0 ok, 1 the eigenproblem failed, 2 bad input.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    if (rc) return rc;
    if (argc != 2) {
        fprintf(stderr, "%s: give one engine file (see --help)\n", argv[0]);
        return 2;
    }
    if (cli_is_engine2(argv[1])) {
        if (nel) {
            fprintf(stderr, "%s: --elements-per-segment: an engine/2 shaft line is lumped (it has "
                            "no finite-element segments)\n", argv[0]);
            return 2;
        }
        return cli_modes_engine2(argv[0], argv[1], npos, nmodes < 0 ? LINE_MAX_NODES : nmodes, json);
    }
    if (nmodes < 0) nmodes = 3;
    tv_err err = {0};
    engine_doc *ed = NULL;
    if (engine_doc_load(&ed, argv[1], &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    sum_modes_opts o = {.elements = nel, .positions = npos, .modes = nmodes, .json = json};
    if (sum_modes(stdout, ed, &o, &err)) rc = cli_report_error(argv[0], &err);
    engine_doc_free(ed);
    return rc;
}
