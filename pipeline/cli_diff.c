/* cli_diff: `tvcert diff RESULTS_A RESULTS_B` — what a design change did to the certification
 * results (diff.h has the rules; reports/diffpdf.h draws the PDF). */
#include "cli.h"

#include "diff.h"
#include "diffpdf.h"
#include "store.h"

#include <errno.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

/* the PDF's date: SOURCE_DATE_EPOCH when set (reproducible builds), else the newer manifest's time,
 * so that the same two stores give the same PDF bytes */
static time_t pdf_time(const char *dir_a, const char *dir_b)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (sde && *sde) {
        char *end = NULL;
        long long t = strtoll(sde, &end, 10);
        if (end && !*end && t >= 0) return (time_t)t;
    }
    time_t t = 0;
    const char *dirs[2] = {dir_a, dir_b};
    for (int i = 0; i < 2; i++) {
        char *p = g_build_filename(dirs[i], "manifest.json", NULL);
        GStatBuf st;
        if (!g_stat(p, &st) && st.st_mtime > t) t = st.st_mtime;
        g_free(p);
    }
    return t;
}

/* the error as one JSON object on stdout (--json: machines always get JSON) */
static void json_error(const char *msg)
{
    json_t *j = json_pack("{s:i, s:s, s:i}", "tvcert_diff", 1, "error", msg, "exit_status", 2);
    char *s = store_json_text(j);
    fputs(s, stdout);
    free(s);
    json_decref(j);
}

int cli_diff(int argc, char **argv)
{
    int json = 0, all = 0;
    double rel = DIF_REL_TOL, abs_mpa = DIF_ABS_TOL_MPA;
    char *pdf = NULL;
    GOptionEntry entries[] = {{"output", 'o', 0, G_OPTION_ARG_FILENAME, &pdf,
                               "also write the diff as a PDF (overlay plots, change tables)",
                               "FILE.pdf"},
                              {"json", 0, 0, G_OPTION_ARG_NONE, &json,
                               "one JSON object on stdout instead of the text", NULL},
                              {"rel-tol", 0, 0, G_OPTION_ARG_DOUBLE, &rel,
                               "relative tolerance (default 0.01 = 1 %)", "X"},
                              {"abs-tol-mpa", 0, 0, G_OPTION_ARG_DOUBLE, &abs_mpa,
                               "absolute tolerance of stresses in MPa (default 0.1)", "Y"},
                              {"all", 'a', 0, G_OPTION_ARG_NONE, &all,
                               "text: list every matched case, not only the changed ones", NULL},
                              {NULL, 0, 0, 0, NULL, NULL, NULL}};
    GOptionContext *ctx = g_option_context_new(
        "RESULTS_A RESULTS_B - what changed between two result stores of the same matrix");
    g_option_context_add_main_entries(ctx, entries, NULL);
    g_option_context_set_summary(
        ctx,
        "Compares two complete result stores (tvcert run) of the same survey matrix, usually two\n"
        "engine revisions: the input parameters that differ (engine and matrix data, key by key),\n"
        "then case by case, matched by settings: verdict, mean speed, max and alternating shear,\n"
        "margin, dominant orders, natural frequencies; restricted speed ranges that appeared,\n"
        "vanished or moved; moved critical speeds.  Most significant first: PASS -> FAIL, other\n"
        "verdict changes, worse negative margins, then the largest relative stress changes.\n"
        "A stress has changed when |d| > rel-tol x |A| and |d| > abs-tol-mpa; a speed or a\n"
        "frequency when |d| > rel-tol x |A|.\n"
        "Exit status: 0 no change beyond tolerance; 1 changes beyond tolerance; 3 a case PASS in "
        "A\n"
        "is FAIL in B (a margin turned negative); 2 bad input, an incomplete store, or result "
        "sets\n"
        "that are not comparable (different matrices, limits or model: what differs is listed).");
    int rc = cli_parse(ctx, &argc, &argv, NULL);
    g_option_context_free(ctx);
    dif_result *r = NULL;
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 3) {
        fprintf(stderr, "%s: give two result directories (see --help)\n", argv[0]);
        if (json) json_error("give two result directories");
        goto done;
    }
    dif_opts o = {.rel_tol = rel, .abs_tol_mpa = abs_mpa};
    if (dif_new(&r, argv[1], argv[2], &o, &err)) {
        fprintf(stderr, "%s: %s\n", argv[0], err.msg);
        if (json) json_error(err.msg);
        goto done;
    }
    if (json) {
        json_t *j = dif_json(r);
        char *s = store_json_text(j);
        fputs(s, stdout);
        free(s);
        json_decref(j);
    } else {
        dif_print_text(r, stdout, all);
    }
    fflush(stdout);
    if (!r->comparable) {
        GString *m = g_string_new(NULL);
        for (int i = 0; i < r->nincomp && i < 8; i++)
            g_string_append_printf(m, "%s%s %s: %s → %s", i ? "; " : "", r->incomp[i].source,
                                   r->incomp[i].path, r->incomp[i].a ? r->incomp[i].a : "(absent)",
                                   r->incomp[i].b ? r->incomp[i].b : "(absent)");
        if (r->nincomp > 8) g_string_append_printf(m, "; and %d more", r->nincomp - 8);
        fprintf(stderr,
                "%s: incomparable result sets: %s and %s come from different matrices: %s\n",
                argv[0], argv[1], argv[2], m->str);
        g_string_free(m, TRUE);
    }
    if (pdf) {
        char *d = g_path_get_dirname(pdf);
        if (g_mkdir_with_parents(d, 0755)) {
            fprintf(stderr, "%s: cannot create %s: %s\n", argv[0], d, g_strerror(errno));
            g_free(d);
            goto done;
        }
        g_free(d);
        if (dpdf_write(r, pdf, pdf_time(argv[1], argv[2]), &err)) {
            fprintf(stderr, "%s: %s\n", argv[0], err.msg);
            goto done;
        }
        if (!json) printf("PDF: %s\n", pdf);
    }
    rc = r->exit_status;
done:
    dif_free(r);
    g_free(pdf);
    return rc;
}
