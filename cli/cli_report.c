/* cli_report: `tvcert report RESULTS_DIR [--template T] [-o FILE.pdf] [--png-dir DIR]` — the
 * certification dossier of a result store (reports/dossier.h, laid out by templates/NAME.yaml);
 * `tvcert report RESULT.harmonic.json [--engine ENGINE.yaml] -o FILE.pdf` — a file instead of a
 * store: the analysis document of an engine/2 harmonic result (cli_harm2pdf.c).
 *
 * Here: option parsing and SOURCE_DATE_EPOCH; the work is reports/dossier_job.h (the date of
 * issue: the matrix's document: section, else SOURCE_DATE_EPOCH, else today; the template's SHA-256, the blade-element
 * torque curves from reports/dossier_prop.h).  Nothing is simulated. */
#include "docctl.h"
#include "cli.h"

#include "dossier_job.h"
#include "linepdf.h"
#include "store.h"

#include <glib.h>
#include <stdio.h>

/* a line-survey store (linesurvey.h): its document (linepdf.h) */
static int report_line(const char *prog, const char *dir, const char *out, const char *pngdir,
                       double dpi, int quiet)
{
    ls_store *s = NULL;
    tv_err err = {0};
    char *pdf = out ? g_strdup(out) : g_build_filename(dir, "dossier.pdf", NULL);
    int rc = 2;
    if (store_path_in_data(dir, pdf)) {
        fprintf(stderr, "%s: %s is a file of the store %s: refused (choose another -o)\n", prog,
                pdf, dir);
        goto done;
    }
    if (ls_store_load(&s, dir, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        goto done;
    }
    linepdf_opts o = {.pdf_path = pdf, .png_dir = pngdir, .png_dpi = dpi};
    /* the date of issue as the dossier's rule (docctl.h): SOURCE_DATE_EPOCH, else the day it is
     * rendered — never a file's time (a fresh copy of the store would date the document to it) */
    time_t sde = 0;
    o.created = cli_source_date(&sde, prog) ? docctl_issue_date(NULL, (long long)sde, time(NULL), &o.date_source)
                                            : docctl_issue_date(NULL, -1, time(NULL), &o.date_source);
    if (pngdir) g_mkdir_with_parents(pngdir, 0777);
    int pages = 0;
    o.pages = &pages;
    if (linepdf_write(s, &o, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        goto done;
    }
    if (!quiet)
        printf("%s: %d pages, line survey of %d cases%s\n", pdf, pages, s->ncase,
               s->complete ? "" : " (INCOMPLETE: the run did not finish every case)");
    rc = s->complete ? 0 : 1;
done:
    ls_store_free(s);
    g_free(pdf);
    return rc;
}

int cli_report(int argc, char **argv)
{
    char *tpath = NULL, *out = NULL, *pngdir = NULL, *figdir = NULL, *engine = NULL;
    double dpi = 50;
    int quiet = 0;
    GOptionEntry entries[] = {{"template", 't', 0, G_OPTION_ARG_STRING, &tpath,
                               "dossier template: a file, or a name found in $TVCERT_TEMPLATES, "
                               "./templates or the templates installed with tvcert (default "
                               "regulator)",
                               "T"},
                              {"output", 'o', 0, G_OPTION_ARG_STRING, &out,
                               "PDF to write (default RESULTS_DIR/dossier.pdf)", "FILE.pdf"},
                              {"png-dir", 0, 0, G_OPTION_ARG_STRING, &pngdir,
                               "also write every page as DIR/page-NNN.png (created if needed)",
                               "DIR"},
                              CLI_NUM("png-dpi", 0, "resolution of the PNG pages (default 50)", "N"),
                              {"figures", 0, 0, G_OPTION_ARG_STRING, &figdir,
                               "also write every figure alone as DIR/figure-NNN.svg and .png "
                               "(150 dpi or --png-dpi if higher) with DIR/figures.txt",
                               "DIR"},
                              {"engine", 0, 0, G_OPTION_ARG_STRING, &engine,
                               "with a harmonic result file: the engine/2 file it was computed "
                               "from (default: the result's name with .harmonic.json replaced by "
                               ".yaml); its SHA-256 must be the result's",
                               "ENGINE.yaml"},
                              {"quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no summary line", NULL},
                              {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {{LIM_PNG_DPI, &dpi, NULL}, {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx =
        g_option_context_new("RESULTS_DIR | RESULT.harmonic.json - the certification dossier of a "
                             "result store, or the document of an engine/2 harmonic result");
    g_option_context_set_summary(
        ctx,
        "Lays out the results of 'tvcert run' (RESULTS_DIR/manifest.json, cases/, freevib.json,\n"
        "inputs/) as a PDF dossier following a template (templates/regulator.yaml: the full\n"
        "certification dossier; templates/summary.yaml: a short engineering summary).  Every case\n"
        "of the store is listed with its verdict; nothing is simulated.  The date of issue is\n"
        "the matrix's document.date, else SOURCE_DATE_EPOCH, else today (UTC; never a file's\n"
        "time), so rendering the same store twice gives byte-identical PDFs.  Output: the PDF to\n"
        "-o FILE (default RESULTS_DIR/dossier.pdf), PNG pages into --png-dir DIR, a summary line\n"
        "on stdout.\n"
        "The whole store is checked first: every damaged file (a result, trace, freevib or\n"
        "measurement file missing, truncated or not valid JSON; an input copy missing or edited)\n"
        "is named on its own line on stderr, and the dossier marks it.  A store that a run is\n"
        "writing is waited for a few seconds, then refused.\n"
        "Exit status: 0 written, 1 written but the store is incomplete (an interrupted run) or\n"
        "damaged, 2 bad input: a bad template (file:line:column), an unreadable store, a store\n"
        "being written by tvcert run, an output not writable or over an input (a file of the\n"
        "store, the template).\n"
        "\n"
        "A line-survey store (tvcert run of a matrix naming an engine/2 file): its DRAFT survey\n"
        "document (the system, the stress at every critical section against speed with its\n"
        "allowable, the verdicts, restricted ranges, limits and sources, every case) to -o FILE\n"
        "(default STORE/dossier.pdf); date SOURCE_DATE_EPOCH, else the input copies' date.\n"
        "\n"
        "A file instead of a directory: the JSON of 'tvcert harmonic ENGINE.yaml --json' for an\n"
        "engine/2 file (e.g. cases/engines/inline6-diesel.harmonic.json, 'make inline6-harmonic')\n"
        "rendered as a DRAFT analysis document to -o FILE.pdf (required): identification with\n"
        "SHA-256s, source, the shaft line drawn and tabulated with each value's source tag, the\n"
        "damping, natural frequencies (mean inertia and over a revolution), critical speeds with\n"
        "a Campbell diagram, every element's vibratory torque against speed with its maximum,\n"
        "the per-order torque next to the flywheel, method and limits; no stress and no verdict\n"
        "(no allowable).  The engine file is --engine, else the result's name with .yaml; a\n"
        "result of another version of it is refused.  Date of issue: SOURCE_DATE_EPOCH, else\n"
        "today.  Exit status 2 for a damaged or non-engine/2 result (file:line:column), a\n"
        "missing or changed engine file, no -o, an output over an input.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one result directory (see --help)\n", argv[0]);
        goto done;
    }
    if (g_file_test(argv[1], G_FILE_TEST_IS_REGULAR)) {
        if (tpath || figdir) {
            fprintf(stderr, "%s: %s: --template and --figures are for a result store, not a "
                            "harmonic result file\n", argv[0], argv[1]);
            goto done;
        }
        rc = cli_report_harm2(argv[0], argv[1], engine, out, pngdir, dpi, quiet);
        goto done;
    }
    if (engine) {
        fprintf(stderr, "%s: --engine is for a harmonic result file, not a result store\n", argv[0]);
        goto done;
    }
    if (ls_is_store(argv[1])) {
        if (tpath || figdir) {
            fprintf(stderr, "%s: %s: --template and --figures are for an engine/1 dossier, not a "
                            "line survey\n", argv[0], argv[1]);
            goto done;
        }
        rc = report_line(argv[0], argv[1], out, pngdir, dpi, quiet);
        goto done;
    }
    char *tried = NULL, *tres = cli_template_path(tpath, "regulator", &tried);
    if (!g_file_test(tres, G_FILE_TEST_EXISTS)) {
        fprintf(stderr, "%s: template %s not found%s%s%s\n", argv[0], tres,
                tried ? " (looked for it in: " : "", tried ? tried : "", tried ? ")" : "");
        g_free(tres);
        g_free(tried);
        goto done;
    }
    g_free(tried);
    dos_job j = {.prog = argv[0],
                 .store_dir = argv[1],
                 .template_path = tres,
                 .output = out,
                 .png_dir = pngdir,
                 .figures_dir = figdir,
                 .png_dpi = dpi,
                 .quiet = quiet};
    j.have_date = cli_source_date(&j.date, argv[0]);
    rc = dos_job_run(&j);
    g_free(tres);
done:
    g_free(tpath);
    g_free(out);
    g_free(pngdir);
    g_free(figdir);
    g_free(engine);
    return rc;
}

/* Under SAN=1: fontconfig (below pango) keeps font patterns where LeakSanitizer cannot see them
 * (tests/test_doc.c has the same hook).  Suppress leaks whose stacks run through libfontconfig
 * only; everything allocated by tvcert, glib, pango and cairo is still checked.  The hook is the
 * sanitizer's documented interface (sanitizer/lsan_interface.h) and is inert without it. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\n";
}
