/* dossier_job: `tvcert report` below the command line (dossier_job.h): the template, the store,
 * the date of issue, the blade-element curves, the build, the PDF and the PNG pages, the summary
 * line and the messages. */
#include "dossier_job.h"

#include "base.h"
#include "docctl.h"
#include "store.h"
#include "dossier_prop.h"
#include "pages.h"
#include "template.h"

#include <errno.h>
#include <glib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int report_error(const char *prog, const tv_err *err)
{
    fprintf(stderr, "%s: %s\n", prog, err->msg);
    return err->code == TV_EINPUT || err->code == TV_EIO ? 2 : 1;
}

int dos_job_run(const dos_job *j)
{
    const char *prog = j->prog, *out = j->output, *pngdir = j->png_dir, *store_dir = j->store_dir;
    const char *tpath = j->template_path;
    double dpi = j->png_dpi;
    int quiet = j->quiet, rc = 2;
    tpl_template *t = NULL;
    dos_store *s = NULL;
    doc *d = NULL;
    char *ttext = NULL, *tsha = NULL, *pdf = NULL;
    dprop *pd = NULL;
    tv_err err = {0};
    const char *tp = tpath ? tpath : "templates/regulator.yaml";
    const char *figdir = j->figures_dir;
    if (figdir && store_path_in_data(store_dir, figdir)) {
        fprintf(stderr,
                "%s: --figures %s is inside the result store %s it reads: refusing to write "
                "there\n",
                prog, figdir, store_dir);
        goto done;
    }
    if ((out && store_path_in_data(store_dir, out)) || (pngdir && store_path_in_data(store_dir, pngdir))) {
        fprintf(stderr,
                "%s: %s %s is inside the result store %s it reads (its manifest, cases/, inputs/ "
                "or measurements/): refusing to overwrite it\n",
                prog, out && store_path_in_data(store_dir, out) ? "-o" : "--png-dir",
                out && store_path_in_data(store_dir, out) ? out : pngdir, store_dir);
        goto done;
    }
    if (out && base_same_file(out, tp)) {
        fprintf(stderr, "%s: -o %s is the template %s it reads: refusing to overwrite an input\n",
                prog, out, tp);
        goto done;
    }
    if (tpl_load(&t, tp, &err)) {
        fprintf(stderr, "%s\n%s: %s is not a valid template\n", err.msg, prog, tp);
        goto done;
    }
    gsize tlen = 0;
    if (g_file_get_contents(tp, &ttext, &tlen, NULL))
        tsha = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)ttext, tlen);
    if (dos_store_load(&s, store_dir, &err)) {
        rc = report_error(prog, &err);
        goto done;
    }
    /* every damaged file, one line each, before anything is rendered */
    const store_rd *rd = dos_store_reader(s);
    int ndamage = store_rd_ndamage(rd);
    for (int i = 0; i < ndamage; i++)
        fprintf(stderr, "%s\n", store_rd_damage(rd, i));
    const docctl *dc = dos_store_docctl(s);
    const char *date_source = NULL;
    time_t created = docctl_issue_date(dc, j->have_date ? (long long)j->date : -1, time(NULL),
                                       &date_source);
    if (dprop_new(&pd, s, &err)) {
        rc = report_error(prog, &err);
        goto done;
    }
    dos_opts o = {.created = created,
                  .date_source = date_source,
                  .template_sha256 = tsha,
                  .extra = dprop_extra(pd)};
    gint64 t0 = g_get_monotonic_time();
    if (dos_build(&d, s, t, &o, &err)) {
        rc = report_error(prog, &err);
        goto done;
    }
    pdf = out ? g_strdup(out) : g_build_filename(store_dir, "dossier.pdf", NULL);
    if (doc_write(d, pdf, &err)) {
        rc = report_error(prog, &err);
        goto done;
    }
    int nfig = 0;
    if (figdir && (g_mkdir_with_parents(figdir, 0755) ? (tv_err_set(&err, TV_EIO, "%s: %s", figdir,
                                                                     g_strerror(errno)), 1)
                                                      : doc_write_figures(d, figdir, dpi < 150 ? 150 : dpi,
                                                                          &nfig, &err) != 0)) {
        rc = report_error(prog, &err);
        goto done;
    }
    if (figdir && !quiet) printf("%s: %d figures (SVG and PNG), figures.txt\n", figdir, nfig);
    if (pngdir && pages_write_png_dir(d, pngdir, dpi, &err)) {
        rc = report_error(prog, &err);
        goto done;
    }
    int pages = 0, pass, fail, failed, unr, pend, nwrap = 0;
    char wrap[400];
    doc_page_count(d, &pages, &err);
    if (!doc_wrapped_numbers(d, &nwrap, wrap, sizeof wrap, &err) && nwrap > 0)
        fprintf(stderr, "%s: warning: %d table cell(s) wrap a number, the first %s\n", prog,
                nwrap, wrap);
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    int mwithin, mexceeds;
    dos_store_misfire_counts(s, &mwithin, &mexceeds);
    if (!quiet)
        printf("%s: %d pages, %d cases (%d PASS, %d FAIL, %d FAILED-TO-RUN, %d UNREACHABLE%s; "
               "misfiring %d within, %d exceeding the allowable), template %s, %.1f s\n",
               pdf, pages, dos_store_ncases(s), pass, fail, failed, unr,
               pend ? ", some PENDING" : "", mwithin, mexceeds, t->name, (double)(g_get_monotonic_time() - t0) / 1e6);
    rc = dos_store_complete(s) && !ndamage ? 0 : 1;
    if (!dos_store_complete(s))
        fprintf(stderr,
                "%s: %s is incomplete (%d %s pending): the dossier says so; finish the run "
                "with 'tvcert run' first\n",
                prog, store_dir, pend, pend == 1 ? "case" : "cases");
    if (ndamage)
        fprintf(stderr,
                "%s: %s is damaged (%d %s, above): the dossier marks what it could not read "
                "or verify; rerun the matrix into it to repair the results\n",
                prog, store_dir, ndamage, ndamage == 1 ? "file" : "files");
done:
    doc_free(d);
    dos_store_free(s);
    tpl_free(t);
    dprop_free(pd);
    g_free(ttext);
    g_free(tsha);
    g_free(pdf);
    return rc;
}
