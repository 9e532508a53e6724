/* cli_line: the verbs for an engine/2 file (a lumped shaft line with in-line throws,
 * pipeline/engine2_cfg.h): check, modes and harmonic.  The verbs' own files dispatch here on the
 * file's `tvcert:` after parsing their options. */
#include "cli.h"

#include "engine2_cfg.h"
#include "engine2_out.h"
#include "harm2.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int cli_is_engine2(const char *path)
{
    tv_err err = {0};
    char *schema = cli_schema_of(path, &err);
    int yes = schema && !strcmp(schema, "engine/2");
    g_free(schema);
    return yes;
}

static int load(const char *prog, const char *path, engine2_doc **ed)
{
    tv_err err = {0};
    if (engine2_doc_load(ed, path, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid engine file\n", prog, path);
        return 2;
    }
    return 0;
}

int cli_check_engine2(const char *prog, const char *path)
{
    engine2_doc *ed = NULL;
    int rc = load(prog, path, &ed);
    if (rc) return rc;
    tv_err err = {0};
    if (e2_check_print(stdout, ed, &err)) rc = cli_report_error(prog, &err);
    engine2_doc_free(ed);
    return rc;
}

int cli_modes_engine2(const char *prog, const char *path, int npos, int nmodes, int json)
{
    engine2_doc *ed = NULL;
    int rc = load(prog, path, &ed);
    if (rc) return rc;
    tv_err err = {0};
    if (e2_modes_print(stdout, ed, npos, nmodes, json, &err)) rc = cli_report_error(prog, &err);
    engine2_doc_free(ed);
    return rc;
}

int cli_harmonic_engine2(const char *prog, const char *path, double from, double to, double step,
                         double max_order, int json, const char *csv)
{
    engine2_doc *ed = NULL;
    int rc = load(prog, path, &ed);
    if (rc) return rc;
    tv_err err = {0};
    harm2_out out = {0};
    harm2_spec hs = {.rpm_from = from, .rpm_to = to, .rpm_step = step, .max_order = max_order};
    if (harm2_run(ed, &hs, &out, &err) || (csv && harm2_write_csv(csv, &out, &err)) ||
        (json ? harm2_print_json(stdout, &out, &err) : (harm2_print(stdout, &out), 0)))
        rc = cli_report_error(prog, &err);
    harm2_out_clear(&out);
    engine2_doc_free(ed);
    return rc;
}
