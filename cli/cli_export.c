/* cli_export: `tvcert export STORE [--case ID ...|--all] [-o|--out DIR]` — the traces of a result
 * store (cases/<id>/trace.bin, trace.h) as CSV files for other tools: DIR/<id>/trace.csv (the
 * recorded samples, the header the store's trace.csv had), phase_plane.csv, poincare.csv and
 * spectrum_hz.csv (store_rd_export_case).  `tvcert export TRACE [--out DIR]`: one trace file, or the
 * directory of `tvcert simulate --out` holding one, its CSV files straight into DIR.  Reads only:
 * no lock, nothing simulated.  Exit status: 0 every selected case exported; 1 some case has no
 * trace (not run yet, failed, unreachable) or one that cannot be read, the others are exported;
 * 2 bad input (neither a store nor a trace, an unknown case id, an output not writable).
 * A line-survey store (linesurvey.h): its tables as CSV (ls_export_tables), exit 0 or 2. */
#include "cli.h"

#include "linesurvey.h"

#include "export_tables.h"
#include "store.h"
#include "trace.h"

#include <errno.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <stdio.h>
#include <string.h>

/* the trace file src names when it is not a result store: src itself, or src/trace.bin of a
 * directory without a manifest (simulate --out); NULL for anything else (caller g_free()s) */
static char *single_trace(const char *src)
{
    if (g_file_test(src, G_FILE_TEST_IS_REGULAR)) return g_strdup(src);
    char *mp = g_build_filename(src, "manifest.json", NULL),
         *tb = g_build_filename(src, STORE_TRACE_FILE, NULL);
    int single = !g_file_test(mp, G_FILE_TEST_EXISTS) && g_file_test(tb, G_FILE_TEST_IS_REGULAR);
    g_free(mp);
    if (single) return tb;
    g_free(tb);
    return NULL;
}

/* one trace file into out (default: its directory/export); exit status 0 or 2 */
static int export_one(const char *prog, const char *path, const char *out)
{
    char *base = g_path_get_dirname(path), *names = NULL;
    char *dir = out ? g_strdup(out) : g_build_filename(base, "export", NULL);
    trace_file *t = NULL;
    tv_err err = {0};
    int rc = 0;
    if (trace_read(&t, path, &err) || trace_export_csv(t, path, dir, &names, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        rc = 2;
    } else {
        printf("%s: %s/{%s}\n", path, dir, names);
    }
    trace_free(t);
    g_free(names);
    g_free(dir);
    g_free(base);
    return rc;
}

/* a line-survey store (linesurvey.h): its tables as CSV (ls_export_tables); exit status 0 or 2 */
static int export_line(const char *prog, const char *src, const char *out, int selected)
{
    if (selected) {
        fprintf(stderr, "%s: %s is a line survey (engine/2): it has no traces, its export is the "
                        "survey's tables (no --case or --all)\n", prog, src);
        return 2;
    }
    if (out && store_path_in_data(src, out)) {
        fprintf(stderr, "%s: --out %s is inside the result store %s it reads (its manifest, cases/ "
                        "or inputs/): refusing to write there\n", prog, out, src);
        return 2;
    }
    ls_store *s = NULL;
    char *dir = out ? g_strdup(out) : g_build_filename(src, "export", NULL), *names = NULL;
    tv_err err = {0};
    int rc = 0;
    if (ls_store_load(&s, src, &err) || ls_export_tables(s, dir, &names, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        rc = 2;
    } else {
        printf("%s/{%s}\n", dir, names);
    }
    ls_store_free(s);
    g_free(names);
    g_free(dir);
    return rc;
}

int cli_export(int argc, char **argv)
{
    char **cases = NULL, *out = NULL;
    int all = 0, tables = 0;
    const GOptionEntry entries[] = {
        {"case", 'c', 0, G_OPTION_ARG_STRING_ARRAY, &cases, "export this case (repeat for more)",
         "ID"},
        {"all", 'a', 0, G_OPTION_ARG_NONE, &all, "export every case (the default)", NULL},
        {"tables", 0, 0, G_OPTION_ARG_NONE, &tables,
         "the survey's tables instead of the traces: cases, orders, critical speeds, natural "
         "frequencies, rated points, restricted ranges (RFC 4180 CSV)",
         NULL},
        {"out", 'o', 0, G_OPTION_ARG_FILENAME, &out, "output directory (default STORE/export)",
         "DIR"},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    GOptionContext *ctx =
        g_option_context_new("STORE|TRACE - the traces of a result store as CSV files");
    g_option_context_set_summary(
        ctx,
        "Writes, for each selected case of a result store (tvcert run), DIR/<id>/trace.csv: the\n"
        "recorded samples, header t_s,theta1_rad,omega1_rad_s,thetap_rad,omegap_rad_s,shear_mpa,\n"
        "twist_rad; and for steady cases phase_plane.csv, poincare.csv and spectrum_hz.csv.\n"
        "Comma-separated, a header row of column names (units in the names), LF line ends; the\n"
        "values as cases/<id>/trace.bin stores them: time and frequency float64, 17 digits; the\n"
        "rest float32, 9 digits (each reads back as the stored float).  Without --case, every\n"
        "case.  TRACE: one trace file, or a directory of 'tvcert simulate --out' holding\n"
        "trace.bin: its CSV files straight into DIR (default: the trace's directory/export).\n"
        "A line-survey store (engine/2, tvcert run of a shaft line): its tables, always (--tables\n"
        "implied): cases.csv (per case and section: torque, nominal and notch shear, allowable,\n"
        "margin, verdict), element_torques.csv, orders.csv (per section and order),\n"
        "natural_frequencies.csv, restricted_ranges.csv; RFC 4180, 17 significant digits.\n"
        "With --tables, the survey's tables instead, as RFC 4180 CSV (CRLF, quoted fields) for a\n"
        "spreadsheet: DIR/cases.csv (settings, status, speed, stress, allowable, margin, verdict),\n"
        "orders.csv (shear amplitude per case and order), critical_speeds.csv,\n"
        "natural_frequencies.csv, rated_points.csv, restricted_ranges.csv.\n"
        "Exit status: 0 exported; 1 a selected case has no trace (not run yet, failed,\n"
        "unreachable) or an unreadable one (the others are exported); 2 bad input: neither a\n"
        "result store nor a trace, an unknown case id, an output that cannot be written.");
    int rc = cli_parse(ctx, &argc, &argv, entries, NULL);
    g_option_context_free(ctx);
    char *dir = NULL, *one = NULL;
    store_rd *rd = NULL;
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one result store or trace file (see --help)\n", argv[0]);
        goto done;
    }
    if (tables && (all || cases)) {
        fprintf(stderr, "%s: --tables exports the whole survey: no --case or --all\n", argv[0]);
        goto done;
    }
    if (all && cases) {
        fprintf(stderr, "%s: give --case ID ... or --all, not both\n", argv[0]);
        goto done;
    }
    const char *src = argv[1];
    if ((one = single_trace(src))) {
        if (all || cases)
            fprintf(stderr, "%s: %s is one trace, not a result store: no --case or --all\n",
                    argv[0], src);
        else
            rc = export_one(argv[0], one, out);
        goto done;
    }
    if (ls_is_store(src)) {
        rc = export_line(argv[0], src, out, all || cases);
        goto done;
    }
    if (out && store_path_in_data(src, out)) {
        fprintf(stderr,
                "%s: --out %s is inside the result store %s it reads (its manifest, cases/, "
                "inputs/ or measurements/): refusing to write there\n",
                argv[0], out, src);
        goto done;
    }
    if (store_rd_open(&rd, src, 0, &err)) {
        fprintf(stderr, "%s: %s\n", argv[0], err.msg);
        goto done;
    }
    const res_manifest *mf = store_rd_manifest(rd);
    /* every id checked before anything is written */
    for (int i = 0; cases && cases[i]; i++) {
        if (res_manifest_find(mf, cases[i]) < 0) {
            fprintf(stderr, "%s: %s has no case %s (%d cases, e.g. %s)\n", argv[0], src, cases[i],
                    mf->ncase, mf->ncase ? mf->cases[0].id : "none");
            goto done;
        }
    }
    dir = out ? g_strdup(out) : g_build_filename(src, "export", NULL);
    if (g_mkdir_with_parents(dir, 0755)) {
        fprintf(stderr, "%s: cannot create %s: %s\n", argv[0], dir, g_strerror(errno));
        goto done;
    }
    if (tables) {
        char *names = NULL;
        if (exp_tables_write(rd, dir, &names, &err)) {
            fprintf(stderr, "%s: %s\n", argv[0], err.msg);
        } else {
            printf("%s/{%s}\n", dir, names);
            rc = 0;
        }
        g_free(names);
        goto done;
    }
    int n = cases ? (int)g_strv_length(cases) : mf->ncase, exported = 0;
    rc = 0;
    for (int i = 0; i < n; i++) {
        int ci = cases ? res_manifest_find(mf, cases[i]) : i;
        const char *id = mf->cases[ci].id;
        char *names = NULL;
        tv_err ce = {0};
        if (store_rd_export_case(rd, ci, dir, &names, &ce)) {
            fprintf(stderr, "%s: %s\n", argv[0], ce.msg);
            rc = 1;
        } else {
            printf("%s: %s/%s/{%s}\n", id, dir, id, names);
            exported++;
        }
        g_free(names);
    }
    printf("exported %d of %d case%s to %s\n", exported, n, n == 1 ? "" : "s", dir);
done:
    store_rd_free(rd);
    g_strfreev(cases);
    g_free(one);
    g_free(out);
    g_free(dir);
    return rc;
}
