/* cli_diff: `tvcert diff RESULTS_A RESULTS_B [-o diff.pdf [--template T]]` — what a design change
 * did to the certification results (diff.h has the rules; reports/diffpdf.h lays the PDF out by a
 * diff template, templates/diff.yaml by default; two line-survey stores: linesurvey.h's ls_diff
 * and reports/linediffpdf.h's document, which has no template).  The PDF's date:
 * SOURCE_DATE_EPOCH when set, else today (never a file's time, which a checkout moves), so that
 * the same two stores give the same bytes on the same day.  The exit status is the diff's (0, 1,
 * 3); 2 for bad input, an incomparable pair, a bad template or a PDF that cannot be written. */
#include "cli.h"

#include "base.h"
#include "diff.h"
#include "diffpdf.h"
#include "docctl.h"
#include "linediffpdf.h"
#include "linesurvey.h"
#include "store.h"
#include "template.h"

#include <errno.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

/* the error as one JSON object on stdout (--json: machines always get JSON) */
static void json_error(const char *msg)
{
    json_t *j = json_pack("{s:i, s:s, s:i}", "tvcert_diff", 1, "error", msg, "exit_status", 2);
    char *s = store_json_text(j);
    fputs(s, stdout);
    free(s);
    json_decref(j);
}

/* two line-survey stores (linesurvey.h ls_diff): text or JSON, and with -o the PDF
 * (linediffpdf.h; it has no template: --template is refused) */
static int diff_line(const char *prog, const char *a, const char *b, const char *pdf,
                     const char *tpath, int json, int all, double rel, double abs_mpa)
{
    if (tpath) {
        fprintf(stderr, "%s: --template: the diff of two line surveys has one fixed layout (the "
                        "answer, the Δτ figures, the appendices): no template\n", prog);
        if (json) json_error("the diff of two line surveys takes no template");
        return 2;
    }
    if (!ls_is_store(a) || !ls_is_store(b)) {
        fprintf(stderr, "%s: incomparable result sets: %s is a line survey, %s is not\n", prog,
                ls_is_store(a) ? a : b, ls_is_store(a) ? b : a);
        if (json) json_error("one store is a line survey, the other is not");
        return 2;
    }
    ls_store *sa = NULL, *sb = NULL;
    ls_diff *d = NULL;
    tv_err err = {0};
    int rc = 2;
    if (ls_store_load(&sa, a, &err) || ls_store_load(&sb, b, &err) ||
        ls_diff_new(&d, sa, sb, rel, abs_mpa, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        if (json) json_error(err.msg);
        goto done;
    }
    if (json) {
        json_t *j = ls_diff_json(d, sa, sb);
        char *s = store_json_text(j);
        fputs(s, stdout);
        free(s);
        json_decref(j);
    } else {
        ls_diff_print(stdout, d, sa, sb, all);
    }
    if (!d->comparable)
        fprintf(stderr, "%s: incomparable result sets %s and %s: %d difference%s (listed above)\n",
                prog, a, b, d->nincomp, d->nincomp == 1 ? "" : "s");
    if (pdf) {
        char *dir = g_path_get_dirname(pdf);
        int made = !g_mkdir_with_parents(dir, 0755);
        if (!made) fprintf(stderr, "%s: cannot create %s: %s\n", prog, dir, g_strerror(errno));
        g_free(dir);
        if (!made) goto done;
        /* SOURCE_DATE_EPOCH, else today: never a file's time, which a checkout or copy moves */
        time_t created = 0;
        const char *date_source = NULL;
        long long sde = cli_source_date(&created, prog) ? (long long)created : -1;
        created = docctl_issue_date(NULL, sde, time(NULL), &date_source);
        linediffpdf_opts po = {.pdf_path = pdf, .created = created, .date_source = date_source};
        if (linediffpdf_write(d, sa, sb, &po, &err)) {
            fprintf(stderr, "%s: %s\n", prog, err.msg);
            if (json) json_error(err.msg);
            rc = 2;
            goto done;
        }
        if (!json) printf("PDF: %s\n", pdf);
    }
    rc = d->exit_status;
done:
    ls_diff_free(d);
    ls_store_free(sa);
    ls_store_free(sb);
    return rc;
}

int cli_diff(int argc, char **argv)
{
    int json = 0, all = 0;
    double rel = DIF_REL_TOL, abs_mpa = DIF_ABS_TOL_MPA;
    char *pdf = NULL, *tpath = NULL;
    GOptionEntry entries[] = {{"output", 'o', 0, G_OPTION_ARG_FILENAME, &pdf,
                               "also write the diff as a PDF (overlay plots, change tables)",
                               "FILE.pdf"},
                              {"template", 't', 0, G_OPTION_ARG_FILENAME, &tpath,
                               "diff template of the PDF (kind: diff): a file, or a name found "
                               "in $TVCERT_TEMPLATES, ./templates or the installed templates "
                               "(default diff)",
                               "T"},
                              {"json", 0, 0, G_OPTION_ARG_NONE, &json,
                               "one JSON object on stdout instead of the text", NULL},
                              CLI_NUM("rel-tol", 0, "relative tolerance (default 0.01 = 1 %)", "X"),
                              CLI_NUM("abs-tol-mpa", 0,
                                      "absolute tolerance of stresses in MPa (default 0.1)", "Y"),
                              {"all", 'a', 0, G_OPTION_ARG_NONE, &all,
                               "text: list every matched case, not only the changed ones", NULL},
                              {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {
        {LIM_REL_TOL, &rel, NULL}, {LIM_ABS_TOL_MPA, &abs_mpa, NULL}, {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx = g_option_context_new(
        "RESULTS_A RESULTS_B - what changed between two result stores of the same matrix");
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
        "With -o, the PDF is laid out by a diff template (templates/diff.yaml, or --template),\n"
        "dated SOURCE_DATE_EPOCH when set, else today (UTC).  Two line-survey stores (engine/2):\n"
        "the line diff document instead (page 1 the answer, the delta-tau figures, appendices; no\n"
        "template).\n"
        "Output: the text (or --json) on stdout; the PDF only with -o FILE.\n"
        "Exit status: 0 no change beyond tolerance; 1 changes beyond tolerance; 3 a case PASS in "
        "A\n"
        "is FAIL in B (a margin turned negative); 2 bad input, an incomplete store, or result "
        "sets\n"
        "that are not comparable (different matrices, limits or model: what differs is listed),\n"
        "a bad template (file:line:column) or a PDF that cannot be written.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    dif_result *r = NULL;
    tpl_template *t = NULL;
    doc *d = NULL;
    char *ttext = NULL, *tsha = NULL, *tres = NULL;
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 3) {
        fprintf(stderr, "%s: give two result directories (see --help)\n", argv[0]);
        if (json) json_error("give two result directories");
        goto done;
    }
    if (tpath && !pdf) {
        fprintf(stderr, "%s: --template needs -o FILE.pdf\n", argv[0]);
        if (json) json_error("--template needs -o FILE.pdf");
        goto done;
    }
    if (pdf && (store_path_in_data(argv[1], pdf) || store_path_in_data(argv[2], pdf))) {
        fprintf(stderr,
                "%s: -o %s is inside the result store %s it reads (its manifest, cases/, inputs/ "
                "or measurements/): refusing to overwrite it\n",
                argv[0], pdf, store_path_in_data(argv[1], pdf) ? argv[1] : argv[2]);
        if (json) json_error("-o is inside a result store it reads: refusing to overwrite it");
        goto done;
    }
    if (ls_is_store(argv[1]) || ls_is_store(argv[2])) {
        rc = diff_line(argv[0], argv[1], argv[2], pdf, tpath, json, all, rel, abs_mpa);
        goto done;
    }
    /* a template by path or by name (cli_template_path: ./templates, then next to the binary) */
    char *tried = NULL;
    tres = cli_template_path(tpath, "diff", &tried);
    if (pdf && !g_file_test(tres, G_FILE_TEST_EXISTS)) {
        fprintf(stderr, "%s: template %s not found%s%s%s\n", argv[0], tres,
                tried ? " (looked for it in: " : "", tried ? tried : "", tried ? ")" : "");
        if (json) json_error("template not found");
        g_free(tried);
        goto done;
    }
    g_free(tried);
    if (pdf && base_same_file(pdf, tres)) {
        fprintf(stderr, "%s: -o %s is the template it reads: refusing to overwrite an input\n",
                argv[0], pdf);
        if (json) json_error("-o is the template it reads: refusing to overwrite it");
        goto done;
    }
    /* the template first: a bad one is reported before the stores are read */
    const char *tp = tres;
    if (pdf && tpl_load(&t, tp, &err)) {
        fprintf(stderr, "%s\n%s: %s is not a valid diff template\n", err.msg, argv[0], tp);
        if (json) json_error(err.msg);
        goto done;
    }
    if (t && t->kind != TPL_KIND_DIFF) {
        fprintf(stderr,
                "%s:1:1: kind: a %s template; tvcert diff needs a diff template (kind: diff), "
                "e.g. templates/diff.yaml\n",
                tp, tpl_kind_name(t->kind));
        if (json) json_error("not a diff template");
        goto done;
    }
    gsize tlen = 0;
    if (t && g_file_get_contents(tp, &ttext, &tlen, NULL))
        tsha = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)ttext, tlen);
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
        char *dir = g_path_get_dirname(pdf);
        if (g_mkdir_with_parents(dir, 0755)) {
            fprintf(stderr, "%s: cannot create %s: %s\n", argv[0], dir, g_strerror(errno));
            g_free(dir);
            goto done;
        }
        g_free(dir);
        /* SOURCE_DATE_EPOCH, else today: never a file's time, which a checkout or copy moves */
        time_t created = 0;
        const char *date_source = NULL;
        long long sde = cli_source_date(&created, argv[0]) ? (long long)created : -1;
        created = docctl_issue_date(NULL, sde, time(NULL), &date_source);
        dpdf_opts po = {.created = created, .date_source = date_source, .template_sha256 = tsha};
        if (dpdf_build(&d, r, t, &po, &err) || doc_write(d, pdf, &err)) {
            fprintf(stderr, "%s: %s\n", argv[0], err.msg);
            goto done;
        }
        int nwrap = 0;
        char wrap[400];
        if (!doc_wrapped_numbers(d, &nwrap, wrap, sizeof wrap, &err) && nwrap > 0)
            fprintf(stderr, "%s: warning: %d table cell(s) wrap a number, the first %s\n",
                    argv[0], nwrap, wrap);
        if (!json) printf("PDF: %s\n", pdf);
    }
    rc = r->exit_status;
done:
    doc_free(d);
    tpl_free(t);
    dif_free(r);
    g_free(ttext);
    g_free(tsha);
    g_free(tres);
    g_free(pdf);
    g_free(tpath);
    return rc;
}
