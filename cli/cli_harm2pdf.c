/* cli_harm2pdf: `tvcert report RESULT.harmonic.json [--engine ENGINE.yaml] -o FILE.pdf` — the
 * analysis document of an engine/2 frequency-domain result (reports/harm2pdf.h).  cli_report
 * comes here when its argument is a file, not a result store.  Here: the output checks and the
 * date of issue (SOURCE_DATE_EPOCH, else today: the result file has no date of its own). */
#include "cli.h"

#include "base.h"
#include "harm2_doc.h"
#include "harm2pdf.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int cli_report_harm2(const char *prog, const char *json, const char *engine, const char *out,
                     const char *pngdir, double dpi, int quiet)
{
    if (!out) {
        fprintf(stderr, "%s: %s: give the PDF to write with -o FILE.pdf (the result of tvcert "
                        "harmonic has no directory of its own to write into)\n",
                prog, json);
        return 2;
    }
    tv_err err = {0};
    harm2_doc *h = NULL;
    int rc = 0;
    if (harm2_doc_load(&h, json, engine, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a harmonic result of an engine/2 file that can be shown\n",
                prog, json);
        return err.code == TV_EINPUT || err.code == TV_EIO ? 2 : 1;
    }
    if (h->e->plaw) {
        fprintf(stderr, "%s: %s: its engine's pressure is the parametric law (%s): the harmonic "
                        "analysis document shows only the single-curve form yet; the JSON holds the "
                        "result\n", prog, json, h->engine_path);
        rc = 2;
        goto done;
    }
    if (h->e->pgrid) {
        /* the document's method and identification describe the single full-load curve scaled to
         * the peak-pressure table; a pressure grid's result would be misdescribed */
        fprintf(stderr, "%s: %s: its engine's pressure is a grid of measured curves over speed and "
                        "load (%s): the harmonic analysis document shows only the single-curve form "
                        "yet; the JSON holds the result\n", prog, json, h->engine_path);
        rc = 2;
        goto done;
    }
    if (base_same_file(out, json) || base_same_file(out, h->engine_path) ||
        base_same_file(out, h->e->curve_path) || base_same_file(out, h->e->peak_path)) {
        fprintf(stderr, "%s: -o %s: would overwrite an input\n", prog, out);
        rc = 2;
        goto done;
    }
    if (pngdir && g_mkdir_with_parents(pngdir, 0777)) {
        fprintf(stderr, "%s: --png-dir %s: cannot be created\n", prog, pngdir);
        rc = 2;
        goto done;
    }
    harm2pdf_opts op = {.pdf_path = out, .png_dir = pngdir, .png_dpi = dpi};
    int pages = 0;
    op.pages = &pages;
    if (cli_source_date(&op.created, prog)) {
        op.date_source = "SOURCE_DATE_EPOCH";
    } else {
        op.created = time(NULL);
        op.date_source = "the day it was rendered; SOURCE_DATE_EPOCH not set";
    }
    if (harm2pdf_write(h, &op, &err)) {
        rc = cli_report_error(prog, &err);
        goto done;
    }
    if (!quiet) printf("%s: %d pages, %s (engine/2 harmonic result of %s)\n", out, pages, json, h->engine_path);
done:
    harm2_doc_free(h);
    return rc;
}
