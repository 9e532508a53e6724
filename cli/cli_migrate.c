/* cli_migrate: `tvcert migrate ENGINE/1-FILE [-o OUT] [--reference TEXT]` — the engine/1 file
 * rewritten as the engine/2 file of the paper's form (pipeline/engine_migrate.h: what moves where,
 * and the check that the result reads back to the same model bit for bit). */
#include "cli.h"

#include "engine_migrate.h"

#include <glib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_migrate(int argc, char **argv)
{
    char *out = NULL, *ref = NULL, *text = NULL, *dir = NULL;
    const GOptionEntry entries[] = {
        {"output", 'o', 0, G_OPTION_ARG_FILENAME, &out, "write the engine/2 file here (default: stdout)",
         "OUT"},
        {"reference", 0, 0, G_OPTION_ARG_STRING, &ref,
         "the publication !paper stands for (default: the paper of the engine/1 model, Zhang & Yu "
         "2009)",
         "TEXT"},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    GOptionContext *ctx = g_option_context_new("ENGINE/1-FILE - the engine file as engine/2");
    g_option_context_set_summary(
        ctx,
        "Rewrites an engine/1 file as the engine/2 file of the paper's form: one radial throw at\n"
        "the crank node, a `kind: crankshaft` element to the propeller node, the parametric\n"
        "pressure law, the propeller at its node, the damping rules and the simulation settings.\n"
        "Every value keeps its text, its source tag and the comment above it; notes keep their\n"
        "text with their keys moved.  The result is read back before it is written: it must give\n"
        "the engine/1 file's model bit for bit (every number models/ uses), else nothing is\n"
        "written.  Relative file names in the engine (blade-element polars) resolve against OUT's\n"
        "directory, so write OUT beside the engine/1 file or copy them.\n"
        "Exit status: 0 written; 2 bad input (not a valid engine/1 file) or a file that cannot be\n"
        "written; 1 the migrated file would not give the same numbers (a defect: please report).");
    int rc = cli_parse(ctx, &argc, &argv, entries, NULL);
    g_option_context_free(ctx);
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one engine/1 file (see --help)\n", argv[0]);
        goto done;
    }
    dir = out ? g_path_get_dirname(out) : g_path_get_dirname(argv[1]);
    int r = engine_migrate(argv[1], ref ? ref : ENGINE_MIGRATE_REFERENCE, dir, &text, &err);
    if (r) {
        fprintf(stderr, "%s\n", err.msg);
        rc = strstr(err.msg, "gives other numbers") || strstr(err.msg, "view differs") ||
                     strstr(err.msg, "does not load")
                 ? 1
                 : 2;
        goto done;
    }
    if (out) {
        GError *ge = NULL;
        if (!g_file_set_contents(out, text, -1, &ge)) {
            fprintf(stderr, "%s: %s: %s\n", argv[0], out, ge->message);
            g_error_free(ge);
            goto done;
        }
        fprintf(stderr, "%s: %s written (engine/2, the paper's form; the same model as %s)\n", argv[0],
                out, argv[1]);
    } else {
        fputs(text, stdout);
    }
    rc = 0;
done:
    g_free(text);
    g_free(dir);
    g_free(out);
    g_free(ref);
    return rc;
}
