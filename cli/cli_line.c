/* cli_line: the verbs for an engine/2 file (a lumped shaft line with crank throws,
 * pipeline/engine2_cfg.h): check, modes and harmonic.  The verbs' own files dispatch here on the
 * file's `tvcert:` after parsing their options. */
#include "cli.h"

#include "engine2_cfg.h"
#include "engine_cfg.h"
#include "engine2_out.h"
#include "harm2.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_is_engine2(const char *path)
{
    tv_err err = {0};
    char *schema = cli_schema_of(path, &err);
    /* the paper's form (a crankshaft element) is the engine/1 model's: engine_doc_load reads it */
    int yes = schema && !strcmp(schema, "engine/2") && !engine_file_is_paper_e2(path);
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

int cli_parse_misfire(const char *prog, const char *text, const engine2_doc *e, int *n, int *cyl)
{
    char **f = g_strsplit(text, ",", -1);
    int rc = 0;
    *n = 0;
    for (int i = 0; f[i] && !rc; i++) {
        char *end = NULL;
        const char *s = g_strstrip(f[i]);
        long v = strtol(s, &end, 10);
        if (!*s || *end || v < 1 || v > e->ncyl || *n >= E2_MAX_CYL) {
            fprintf(stderr, "%s: --misfire: a cylinder number 1 .. %d of %s (got '%s')\n", prog,
                    e->ncyl, e->path, s);
            rc = 2;
            break;
        }
        for (int k = 0; k < *n; k++)
            if (cyl[k] == (int)v) {
                fprintf(stderr, "%s: --misfire: cylinder %ld named twice\n", prog, v);
                rc = 2;
            }
        cyl[(*n)++] = (int)v;
    }
    g_strfreev(f);
    return rc;
}

int cli_parse_load_fraction(const char *prog, const char *text, double *v)
{
    *v = NAN;
    if (!text) return 0;
    char *end = NULL;
    double x = g_ascii_strtod(text, &end);
    if (!*text || *end || !isfinite(x) || x < 0 || x > 2) {
        fprintf(stderr, "%s: --load-fraction: a fraction of full load, 0 .. 2 (1: full load) (got '%s')\n",
                prog, text);
        return 2;
    }
    *v = x;
    return 0;
}

int cli_harmonic_engine2(const char *prog, const char *path, double from, double to, double step,
                         double max_order, int json, const char *csv, const char *misfire,
                         double load_fraction, double pitch)
{
    engine2_doc *ed = NULL;
    int rc = load(prog, path, &ed);
    if (rc) return rc;
    tv_err err = {0};
    harm2_out out = {0};
    harm2_spec hs = {.rpm_from = from, .rpm_to = to, .rpm_step = step, .max_order = max_order,
                     .load_given = !isnan(load_fraction), .load = load_fraction,
                     .pitch_given = !isnan(pitch), .pitch_in = pitch};
    if (misfire && cli_parse_misfire(prog, misfire, ed, &hs.nmisfire, hs.misfire)) {
        engine2_doc_free(ed);
        return 2;
    }
    if (harm2_run(ed, &hs, &out, &err) || (csv && harm2_write_csv(csv, &out, &err)) ||
        (json ? harm2_print_json(stdout, &out, &err) : (harm2_print(stdout, &out), 0)))
        rc = cli_report_error(prog, &err);
    harm2_out_clear(&out);
    engine2_doc_free(ed);
    return rc;
}
