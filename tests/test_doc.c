/* doc + tbl: a multi-page dossier checked with poppler's pdfinfo, pdffonts and pdftotext;
 * byte-identical reruns; atomic writes; keep-with-next. Set TVCERT_DOC_KEEP=DIR to keep the
 * test document (DIR/test-doc.pdf) for a look. */
#include "tv_test.h"

#include "doc.h"
#include "plot.h"
#include "rpt.h"
#include "tbl.h"

#include <cairo.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const doc_meta META = {.title = "Torsional vibration survey of the Saito FA-450R3",
                              .report_number = "TVC-450-017",
                              .engine = "Saito FA-450R3",
                              .revision = "rev A",
                              .created = 1700000000};

/* run a poppler tool (found on PATH: g_spawn_sync gets no PATH search), return its stdout */
static char *poppler(const char *tool, const char *a1, const char *a2, const char *a3,
                     const char *a4, const char *a5)
{
    char *exe = g_find_program_in_path(tool);
    if (!exe) {
        print_error("%s not found on PATH (poppler-utils)\n", tool);
        fail();
    }
    char *argv[7] = {exe, (char *)a1, (char *)a2, (char *)a3, (char *)a4, (char *)a5, NULL};
    char *out = NULL, *errs = NULL;
    int rc = tvt_run_argv(&out, &errs, argv);
    if (rc != 0) print_error("%s failed (%d): %s\n", tool, rc, errs ? errs : "");
    assert_int_equal(rc, 0);
    free(errs);
    g_free(exe);
    return out;
}

/* pdftotext of one page to stdout */
static char *text_of_page(const char *pdf, int page)
{
    char p[16];
    snprintf(p, sizeof p, "%d", page);
    char *exe = g_find_program_in_path("pdftotext");
    assert_non_null(exe);
    char *argv[] = {exe, "-f", p, "-l", p, (char *)pdf, "-", NULL};
    char *out = NULL;
    assert_int_equal(tvt_run_argv(&out, NULL, argv), 0);
    g_free(exe);
    return out;
}

static plot *figure(int kind)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    double x[80], y1[80], y2[80];
    for (int i = 0; i < 80; i++) {
        x[i] = 1800 + 8500.0 * i / 79;
        y1[i] = 20 + 70 * exp(-pow((x[i] - 9200) / 450, 2)) + 0.002 * x[i];
        y2[i] = 0.75 * y1[i] + 4;
    }
    if (kind == 0) {
        plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, &err);
        plot_set_axis(p, PLOT_Y, "Alternating shear (MPa)", PLOT_LINEAR, &err);
        plot_vspan(p, 8900, 9500, "restricted 8900–9500 rev/min", PLOT_VERMILION, &err);
        plot_line(p, x, y1, 80, &(plot_style){.label = "pitch 12 in", .marker = PLOT_MARK_CIRCLE},
                  &err);
        plot_line(p, x, y2, 80, &(plot_style){.label = "pitch 14 in", .dash = PLOT_DASHED}, &err);
        plot_hline(p, 95, "allowable 95 MPa", NULL, &err);
    } else if (kind == 1) {
        plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, &err);
        plot_set_axis(p, PLOT_Y, "Frequency (Hz)", PLOT_LINEAR, &err);
        plot_set_range(p, PLOT_X, 0, 12000, &err);
        plot_set_range(p, PLOT_Y, 0, 1200, &err);
        plot_vspan(p, 2000, 10500, "operating range", PLOT_GREEN, &err);
        for (int k = 1; k <= 40; k++) {
            char lab[16];
            snprintf(lab, sizeof lab, k % 2 ? "%.1f×" : "%.0f×", 0.5 * k);
            plot_ray(p, 0.5 * k / 60.0, lab, NULL, &err);
        }
        double f[80];
        for (int i = 0; i < 80; i++) f[i] = 926 + 25 * sin(i * 0.2);
        plot_line(p, x, f, 80, &(plot_style){.label = "fundamental", .width = 1.6}, &err);
        plot_annotate(p, 9260, 926, "6× critical 9260 rev/min", PLOT_MARK_CIRCLE, PLOT_VERMILION,
                      &err);
    } else {
        plot_set_axis(p, PLOT_X, "Order", PLOT_LINEAR, &err);
        plot_set_axis(p, PLOT_Y, "Shear amplitude, RMS (MPa)", PLOT_LINEAR, &err);
        double o[40], m[40], s[40];
        for (int k = 0; k < 40; k++) {
            o[k] = 0.5 * (k + 1);
            m[k] = 25.0 / (1 + k) * (k % 2 ? 1 : 0.5);
            s[k] = m[k] * (1.05 + 0.1 * sin(k));
        }
        plot_bars(p, o, m, 40, 0, &(plot_style){.label = "measured"}, &err);
        plot_bars(p, o, s, 40, 0, &(plot_style){.label = "simulated"}, &err);
    }
    assert_int_equal(err.code, 0);
    return p;
}

static tbl *survey_table(int nrows)
{
    tbl *t = NULL;
    tv_err err = {0};
    assert_int_equal(tbl_new(&t, 7, &err), 0);
    tbl_set_caption(t, "Survey matrix: alternating shear at the torque plate, τ<sub>alt</sub>", &err);
    tbl_set_column(t, 0, "Case", TBL_LEFT, 0, &err);
    tbl_set_column(t, 1, "Pitch (in)", TBL_RIGHT, 0, &err);
    tbl_set_column(t, 2, "Mean speed (rev/min)", TBL_RIGHT, 0, &err);
    tbl_set_column(t, 3, "τ<sub>alt</sub> (MPa)", TBL_RIGHT, 0, &err);
    tbl_set_column(t, 4, "Margin of safety", TBL_RIGHT, 0, &err);
    tbl_set_column(t, 5, "Verdict", TBL_LEFT, 0, &err);
    tbl_set_column(t, 6, "Remarks", TBL_LEFT, 0, &err);
    for (int r = 0; r < nrows; r++) {
        char c0[32], c1[16], c2[16], c3[16], c4[16];
        double rpm = 1800 + 8500.0 * (r % 40) / 39, tau = 25 + 75 * exp(-pow((rpm - 9200) / 500, 2));
        snprintf(c0, sizeof c0, "case-%03d", r + 1);
        snprintf(c1, sizeof c1, "%d", 12 + 2 * (r / 40));
        snprintf(c2, sizeof c2, "%.0f", rpm);
        int failed_run = (r == 77);
        snprintf(c3, sizeof c3, failed_run ? "—" : "%.1f", tau);
        snprintf(c4, sizeof c4, failed_run ? "—" : "%+.2f", 95 / tau - 1);
        const char *verdict = failed_run ? "FAILED-TO-RUN" : tau > 95 ? "FAIL" : "PASS";
        const char *remark = failed_run ? "integrator did not reach a steady state within 4 s of "
                                          "simulated time (CVODE flag -4)"
                           : (rpm > 8900 && rpm < 9500) ? "restricted speed range" : "";
        const char *row[7] = {c0, c1, c2, c3, c4, verdict, remark};
        assert_int_equal(tbl_add_row(t, row, &err), 0);
        tbl_set_cell_style(t, -1, 5, strcmp(verdict, "PASS") ? TBL_FAIL : TBL_PASS, &err);
        if (rpm > 8900 && rpm < 9500) tbl_set_row_style(t, -1, TBL_SHADE, &err);
    }
    tbl_set_cell_style(t, 0, 0, TBL_MONO, &err);
    assert_int_equal(err.code, 0);
    return t;
}

static char *verbatim_text(int nlines)
{
    GString *s = g_string_new(NULL);
    g_string_append(s, "# cases/engines/saito450.yaml\n");
    for (int i = 1; i < nlines; i++) {
        if (i % 37 == 0)
            g_string_append_printf(s, "  comment%d: \"a long line that goes on and on past the right "
                                      "margin of the page, so that the dossier must wrap it and mark "
                                      "the continuation visibly, item %d\"\n",
                                   i, i);
        else if (i % 50 == 0)
            g_string_append_printf(s, "\tkey_%d:\t%d\t# tab separated\n", i, i * 7);
        else if (i == 123)
            g_string_append(s, "  bad_byte: \"\xff\" # invalid UTF-8 shows as U+FFFD\n");
        else
            g_string_append_printf(s, "  segment_%03d: {length: %.3f mm, radius: %.2f mm}\n", i,
                                   2.385 + 0.01 * i, 6.0 + 0.001 * i);
    }
    return g_string_free(s, FALSE);
}

#define NROWS 120
#define NVERB 300

static doc *build_doc(void)
{
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &META, &err), 0);
    const char *subs[2] = {"Certification dossier, overnight survey", "Propeller pitch 12–16 in"};
    assert_int_equal(doc_title_page(d, "Torsional vibration survey", subs, 2, &err), 0);
    assert_int_equal(doc_heading(d, 1, "Summary", &err), 0);
    GString *para = g_string_new(NULL);
    for (int i = 0; i < 70; i++)
        g_string_append_printf(para,
                               "Sentence %d of the long paragraph: the alternating shear "
                               "τ<sub>alt</sub> at the torque plate is compared with the "
                               "<b>allowable</b> stress, and the <i>margin of safety</i> is "
                               "allowable / computed − 1. ",
                               i + 1);
    assert_int_equal(doc_paragraph(d, para->str, DOC_JUSTIFY, &err), 0);
    g_string_free(para, TRUE);
    const char *k[4] = {"Engine", "Revision", "Matrix", "Result"};
    const char *v[4] = {"Saito FA-450R3 three-cylinder radial", "rev A",
                        "cases/matrices/saito450-survey.yaml (120 cases)",
                        "restricted speed range 8900–9500 rev/min at pitch 12 in"};
    assert_int_equal(doc_keyvalue(d, k, v, 4, &err), 0);
    assert_int_equal(doc_heading(d, 1, "Results", &err), 0);
    assert_int_equal(doc_heading(d, 2, "Survey matrix", &err), 0);
    assert_int_equal(doc_paragraph(d, "Every case of the matrix, including those that failed to "
                                      "run, is listed.", DOC_LEFT, &err), 0);
    assert_int_equal(doc_table(d, survey_table(NROWS), &err), 0);
    assert_int_equal(doc_heading(d, 2, "Figures", &err), 0);
    assert_int_equal(doc_figure(d, figure(0), 85, "Alternating shear against mean speed", &err), 0);
    assert_int_equal(doc_figure(d, figure(1), 95, "Campbell diagram, orders 0.5 to 20", &err), 0);
    assert_int_equal(doc_heading(d, 3, "Order spectrum", &err), 0);
    assert_int_equal(doc_figure(d, figure(2), 70, "Measured and simulated order spectra", &err), 0);
    assert_int_equal(doc_heading(d, 1, "Appendix A: input files", &err), 0);
    char *vt = verbatim_text(NVERB);
    assert_int_equal(doc_verbatim(d, vt, 1, &err), 0);
    g_free(vt);
    assert_int_equal(doc_page_break(d, &err), 0);
    assert_int_equal(doc_heading(d, 1, "End of dossier", &err), 0);
    assert_int_equal(err.code, 0);
    return d;
}

static int fonts_all_embedded(const char *fonts, int *nfonts)
{
    /* header: "name  type  encoding  emb sub uni object ID", then a dashed line */
    const char *hdr = strstr(fonts, "emb");
    const char *line0 = fonts;
    assert_non_null(hdr);
    size_t col = (size_t)(hdr - line0);
    char **lines = g_strsplit(fonts, "\n", -1);
    int ok = 1, n = 0;
    for (int i = 2; lines[i]; i++) {
        if (!lines[i][0]) continue;
        n++;
        if (strlen(lines[i]) < col + 3 || strncmp(lines[i] + col, "yes", 3) != 0) {
            print_error("font not embedded: %s\n", lines[i]);
            ok = 0;
        }
    }
    g_strfreev(lines);
    *nfonts = n;
    return ok;
}

static void test_dossier(void **state)
{
    (void)state;
    const char *keep = getenv("TVCERT_DOC_KEEP");
    char *dir = keep && *keep ? strdup(keep) : tvt_tmpdir("doc");
    g_mkdir_with_parents(dir, 0755);
    char *pdf = g_build_filename(dir, "test-doc.pdf", NULL);
    char *pdf2 = g_build_filename(dir, "test-doc-again.pdf", NULL);
    tv_err err = {0};

    gint64 t0 = g_get_monotonic_time();
    doc *d = build_doc();
    int pages = 0;
    assert_int_equal(doc_page_count(d, &pages, &err), 0);
    assert_int_equal(doc_write(d, pdf, &err), 0);
    gint64 t1 = g_get_monotonic_time();
    printf("# test document: %d pages, built, laid out and written in %.0f ms\n", pages,
           (double)(t1 - t0) / 1000);
    assert_true(pages >= 8);

    /* a second document from scratch: byte-identical */
    doc *d2 = build_doc();
    assert_int_equal(doc_write(d2, pdf2, &err), 0);
    gsize n1 = 0, n2 = 0;
    gchar *b1 = NULL, *b2 = NULL;
    assert_true(g_file_get_contents(pdf, &b1, &n1, NULL));
    assert_true(g_file_get_contents(pdf2, &b2, &n2, NULL));
    assert_int_equal(n1, n2);
    assert_true(memcmp(b1, b2, n1) == 0);
    /* and a third from another process (fresh font caches, other addresses: ASLR) */
    char *self = g_file_read_link("/proc/self/exe", NULL);
    assert_non_null(self);
    char *pdf3 = g_build_filename(dir, "test-doc-process.pdf", NULL);
    char *argv[] = {self, "--write-doc", pdf3, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
    gsize n3 = 0;
    gchar *b3 = NULL;
    assert_true(g_file_get_contents(pdf3, &b3, &n3, NULL));
    assert_int_equal(n1, n3);
    assert_true(memcmp(b1, b3, n1) == 0);
    g_free(b3);
    g_free(pdf3);
    g_free(self);
    /* and writing the same document again too */
    assert_int_equal(doc_write(d, pdf2, &err), 0);
    g_free(b2);
    assert_true(g_file_get_contents(pdf2, &b2, &n2, NULL));
    assert_int_equal(n1, n2);
    assert_true(memcmp(b1, b2, n1) == 0);
    /* meta.created, 2023-11-14 22:13:20 UTC (cairo 1.16 writes it without the "D:" prefix) */
    assert_non_null(memmem(b1, n1, "/CreationDate (", strlen("/CreationDate (")));
    assert_non_null(memmem(b1, n1, "20231114221320", strlen("20231114221320")));
    assert_non_null(memmem(b1, n1, "/Outlines", 9)); /* headings are bookmarks */
    g_free(b1);
    g_free(b2);

    char *info = poppler("pdfinfo", pdf, NULL, NULL, NULL, NULL);
    assert_contains(info, "Pages:");
    assert_int_equal(atoi(strstr(info, "Pages:") + 6), pages);
    assert_contains(info, "Torsional vibration survey of the Saito FA-450R3");
    assert_contains(info, "595.276 x 841.89 pts (A4)");
    free(info);

    char *fonts = poppler("pdffonts", pdf, NULL, NULL, NULL, NULL);
    int nf = 0;
    assert_true(fonts_all_embedded(fonts, &nf));
    assert_true(nf >= 3);
    assert_contains(fonts, "DejaVuSans-Bold");
    assert_contains(fonts, "DejaVuSansMono");
    free(fonts);

    char *all = poppler("pdftotext", "-layout", pdf, "-", NULL, NULL);
    char want[64];
    snprintf(want, sizeof want, "Page 1 of %d", pages);
    assert_contains(all, want);
    snprintf(want, sizeof want, "Page %d of %d", pages, pages);
    assert_contains(all, want);
    assert_contains(all, "TVC-450-017 · Saito FA-450R3 · rev A"); /* -layout squeezes the gaps */
    assert_contains(all, "case-120");
    assert_contains(all, "Survey matrix");
    assert_contains(all, "Appendix A: input files");
    assert_contains(all, "Figure 2: Campbell diagram");
    assert_contains(all, "FAILED-TO-RUN");
    assert_contains(all, "segment_299");
    assert_contains(all, "Mean speed (rev/min)"); /* in the figures: text, not paths */
    free(all);

    /* the table splits; every page it continues on repeats the header */
    int first = 0, cont = 0;
    for (int p = 1; p <= pages; p++) {
        char *tx = text_of_page(pdf, p);
        if (!first && strstr(tx, "Table 1: Survey matrix")) first = p;
        if (strstr(tx, "Table 1 (continued)")) {
            if (!cont) cont = p;
            assert_contains(tx, "Verdict");
            assert_contains(tx, "Margin of");
            assert_contains(tx, "Case");
        }
        snprintf(want, sizeof want, "Page %d of %d", p, pages);
        assert_contains(tx, want);
        if (p > 1) assert_contains(tx, "TVC-450-017");
        free(tx);
    }
    assert_true(first > 0);
    assert_int_equal(cont, first + 1);

    /* PNG pages through cairo */
    char *pngdir = g_build_filename(dir, "png", NULL);
    g_mkdir_with_parents(pngdir, 0755);
    t0 = g_get_monotonic_time();
    assert_int_equal(doc_write_png(d, pngdir, 30, &err), 0);
    t1 = g_get_monotonic_time();
    printf("# %d PNG pages at 30 dpi in %.0f ms\n", pages, (double)(t1 - t0) / 1000);
    for (int p = 1; p <= pages + 1; p++) {
        char name[32];
        snprintf(name, sizeof name, "page-%03d.png", p);
        char *path = g_build_filename(pngdir, name, NULL);
        if (p <= pages) {
            cairo_surface_t *s = cairo_image_surface_create_from_png(path);
            assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
            assert_int_equal(cairo_image_surface_get_width(s), 249); /* 210 mm at 30 dpi */
            assert_int_equal(cairo_image_surface_get_height(s), 351);
            cairo_surface_destroy(s);
        } else {
            assert_false(g_file_test(path, G_FILE_TEST_EXISTS));
        }
        g_free(path);
    }
    g_free(pngdir);

    doc_free(d);
    doc_free(d2);
    if (!(keep && *keep)) tvt_rmtree(dir);
    g_free(pdf);
    g_free(pdf2);
    free(dir);
}

/* a file that cannot be written is TV_EIO naming the path, and leaves nothing behind */
static void test_write_errors(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("docerr");
    char *missing = g_build_filename(dir, "no-such-dir", "dossier.pdf", NULL);
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &META, &err), 0);
    assert_int_equal(doc_heading(d, 1, "Only a heading", &err), 0);
    assert_int_equal(doc_write(d, missing, &err), TV_EIO);
    assert_contains(err.msg, missing);
    assert_false(g_file_test(missing, G_FILE_TEST_EXISTS));
    char *sub = g_build_filename(dir, "no-such-dir", NULL);
    assert_false(g_file_test(sub, G_FILE_TEST_EXISTS));
    g_free(sub);
    /* the target is a directory: the temporary file is written, the rename fails; the temporary
     * must be gone */
    char *isdir = g_build_filename(dir, "dossier.pdf", NULL);
    assert_int_equal(g_mkdir(isdir, 0755), 0);
    tv_err e2 = {0};
    assert_int_equal(doc_write(d, isdir, &e2), TV_EIO);
    assert_contains(e2.msg, isdir);
    GDir *gd = g_dir_open(dir, 0, NULL);
    int entries = 0;
    for (const char *n; (n = g_dir_read_name(gd));) {
        entries++;
        assert_string_equal(n, "dossier.pdf");
    }
    g_dir_close(gd);
    assert_int_equal(entries, 1);
    /* PNG pages into a missing directory */
    tv_err e3 = {0};
    char *nodir = g_build_filename(dir, "nope", NULL);
    assert_int_equal(doc_write_png(d, nodir, 30, &e3), TV_EIO);
    assert_contains(e3.msg, nodir);
    g_free(nodir);
    doc_free(d);
    g_free(isdir);
    g_free(missing);
    tvt_rmtree(dir);
    free(dir);
}

/* headings stay with the text after them, whatever the page position */
static void test_keep_with_next(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("keep");
    char *pdf = g_build_filename(dir, "keep.pdf", NULL);
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &(doc_meta){.title = "Keep test", .created = 0}, &err), 0);
    enum { NSEC = 45 };
    for (int k = 1; k <= NSEC; k++) {
        char h[32];
        snprintf(h, sizeof h, "Section %d title", k);
        assert_int_equal(doc_heading(d, 1 + k % 2, h, &err), 0);
        GString *s = g_string_new(NULL);
        g_string_append_printf(s, "Body%dbegins here. ", k);
        for (int i = 0; i < (k * 7) % 23 + 1; i++)
            g_string_append(s, "Filler words to make the paragraph a few lines long. ");
        assert_int_equal(doc_paragraph(d, s->str, DOC_LEFT, &err), 0);
        g_string_free(s, TRUE);
    }
    assert_int_equal(doc_write(d, pdf, &err), 0);
    int pages = 0;
    assert_int_equal(doc_page_count(d, &pages, &err), 0);
    assert_true(pages >= 3);
    int *hpage = calloc(NSEC + 1, sizeof *hpage), *bpage = calloc(NSEC + 1, sizeof *bpage);
    for (int p = 1; p <= pages; p++) {
        char *tx = text_of_page(pdf, p);
        for (int k = 1; k <= NSEC; k++) {
            char h[32], b[32];
            snprintf(h, sizeof h, "Section %d title", k);
            snprintf(b, sizeof b, "Body%dbegins", k);
            if (strstr(tx, h)) hpage[k] = p;
            if (strstr(tx, b)) bpage[k] = p;
        }
        free(tx);
    }
    for (int k = 1; k <= NSEC; k++) {
        if (hpage[k] != bpage[k]) print_error("section %d: heading on page %d, body on %d\n", k,
                                              hpage[k], bpage[k]);
        assert_int_equal(hpage[k], bpage[k]);
        assert_true(hpage[k] > 0);
    }
    free(hpage);
    free(bpage);
    doc_free(d);
    g_free(pdf);
    tvt_rmtree(dir);
    free(dir);
}

/* A table whose last rows would stand alone on a page that a page break then closes (the
 * compliance matrix's last row on a page of its own) starts on a new page instead, or for one
 * longer than a page splits earlier: for filler of every length from 10 to 70 lines before a
 * 14-row or a 70-row table and a page break, no page holds only a table's tail in less than a
 * quarter of it, and where the short table moved the page it left is at least half full; with a paragraph after the table instead of the break the table still splits
 * (the rows that do not fit go on with what follows). */
static void test_table_tail(void **state)
{
    (void)state;
    int moved = 0, split_before_text = 0;
    for (int nl = 10; nl <= 70; nl++)
        for (int big = 0; big < 2; big++)
        for (int brk = 0; brk < 2; brk++) {
            doc *d = NULL;
            tv_err err = {0};
            assert_int_equal(doc_new(&d, &(doc_meta){.title = "Tail", .created = 0}, &err), 0);
            for (int i = 0; i < nl; i++) /* one line each */
                assert_int_equal(doc_paragraph(d, "Filler line of the test document.", DOC_LEFT,
                                               &err),
                                 0);
            assert_int_equal(doc_table(d, survey_table(big ? 70 : 14), &err), 0);
            if (brk) assert_int_equal(doc_page_break(d, &err), 0);
            assert_int_equal(doc_paragraph(d, "After the table.", DOC_LEFT, &err), 0);
            int pages = 0;
            assert_int_equal(doc_page_count(d, &pages, &err), 0);
            for (int p = 1; p <= pages; p++) {
                double fill = 0, f1 = 0;
                int over = 0, tail = 0, o1 = 0;
                assert_int_equal(doc_page_fill(d, p, &fill, &over, &tail, &err), 0);
                if (tail && fill < 0.25)
                    print_error("%d filler lines, %d rows, break %d: page %d holds a table's "
                                "tail alone (%.0f %%)\n", nl, big ? 70 : 14, brk, p, 100 * fill);
                assert_false(tail && fill < 0.25);
                if (p == 1 && pages >= 2) {
                    int t2 = 0;
                    assert_int_equal(doc_page_fill(d, 2, &f1, &o1, &t2, &err), 0);
                    /* page 1 ended before the table although it had room for some rows */
                    if (!big && brk && over && fill < 0.85) {
                        assert_true(fill >= 0.5);
                        moved++;
                    }
                    if (!big && !brk && t2 == 0 && over == 1 && fill > 0.85) split_before_text++;
                }
            }
            doc_free(d);
        }
    assert_true(moved > 0);
    assert_true(split_before_text > 0);
}

/* No table wraps a number: in six narrow columns of ranges, signed margins and decimals the
 * lines break between words, never inside "4905 – ≥ 6168", "−0.218" or "1800–6050", nor
 * inside a column requested narrower than "+0.00008" (it is widened); the same text as markup
 * (not kept whole: a fixed text's author places its breaks) does break there, which is what
 * doc_wrapped_numbers counts (so the check can fail). */
static void test_numbers_not_wrapped(void **state)
{
    (void)state;
    static const char *const TEXT =
        "restricted 4905 – ≥ 6168 rev/min, lowest margin −0.218 at 5850 rev/min (computed "
        "5175 – ≥ 5850; survey 1800–6050 rev/min; 99 % reliability, z = 2.3263, 1 − 0.08·z)";
    for (int markup = 0; markup < 2; markup++) {
        doc *d = NULL;
        tv_err err = {0};
        assert_int_equal(doc_new(&d, &(doc_meta){.title = "Wrap", .created = 0}, &err), 0);
        tbl *t = NULL;
        assert_int_equal(tbl_new(&t, 7, &err), 0);
        for (int c = 0; c < 7; c++)
            assert_int_equal(tbl_set_column(t, c, "Col", TBL_LEFT, c == 6 ? 6 : 0, &err), 0);
        const char *row[7];
        for (int c = 0; c < 6; c++) row[c] = TEXT;
        row[6] = "+0.00008";
        for (int r = 0; r < 3; r++) {
            assert_int_equal(tbl_add_row(t, row, &err), 0);
            if (markup) tbl_set_row_style(t, -1, TBL_MARKUP, &err);
        }
        assert_int_equal(doc_table(d, t, &err), 0);
        int n = -1;
        char where[200];
        assert_int_equal(doc_wrapped_numbers(d, &n, where, sizeof where, &err), 0);
        if (!markup) {
            if (n) print_error("%d cells wrap a number: %s\n", n, where);
            assert_int_equal(n, 0);
        } else {
            assert_true(n > 0);
            assert_contains(where, "Table 1 (page 1), row 1, column ");
        }
        doc_free(d);
    }
}

/* A case page: a heading, its key–value metadata and the first figure stay on one page wherever
 * the filler before them ends (the reviewer found heading 15.2 and its metadata at a page foot,
 * the figure on the next page). */
static void test_heading_metadata_figure(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("keepkv");
    char *pdf = g_build_filename(dir, "keepkv.pdf", NULL);
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &(doc_meta){.title = "Keep metadata", .created = 0}, &err), 0);
    enum { NCASE = 9 };
    for (int k = 1; k <= NCASE; k++) {
        GString *s = g_string_new(NULL);
        for (int i = 0; i < (k * 5) % 13 + 2; i++)
            g_string_append(s, "Filler words to make the paragraph a few lines long. ");
        assert_int_equal(doc_paragraph(d, s->str, DOC_LEFT, &err), 0);
        g_string_free(s, TRUE);
        char h[32], v[32], cap[32];
        snprintf(h, sizeof h, "Case %d heading", k);
        snprintf(v, sizeof v, "Meta%dvalue", k);
        snprintf(cap, sizeof cap, "Caption%dof the case", k);
        assert_int_equal(doc_heading(d, 2, h, &err), 0);
        const char *keys[] = {"Settings", "Result", "Model"};
        const char *vals[] = {"pitch 6 in", "alternating 41.3 MPa", v};
        assert_int_equal(doc_keyvalue(d, keys, vals, 3, &err), 0);
        assert_int_equal(doc_figure(d, figure(0), 80, cap, &err), 0);
    }
    assert_int_equal(doc_write(d, pdf, &err), 0);
    int pages = 0;
    assert_int_equal(doc_page_count(d, &pages, &err), 0);
    assert_true(pages >= 4);
    int hp[NCASE + 1] = {0}, vp[NCASE + 1] = {0}, fp[NCASE + 1] = {0};
    for (int p = 1; p <= pages; p++) {
        char *tx = text_of_page(pdf, p);
        for (int k = 1; k <= NCASE; k++) {
            char h[32], v[32], cap[32];
            snprintf(h, sizeof h, "Case %d heading", k);
            snprintf(v, sizeof v, "Meta%dvalue", k);
            snprintf(cap, sizeof cap, "Caption%dof", k);
            if (strstr(tx, h)) hp[k] = p;
            if (strstr(tx, v)) vp[k] = p;
            if (strstr(tx, cap)) fp[k] = p;
        }
        free(tx);
    }
    for (int k = 1; k <= NCASE; k++) {
        if (hp[k] != fp[k] || vp[k] != fp[k])
            print_error("case %d: heading p. %d, metadata p. %d, figure p. %d\n", k, hp[k], vp[k],
                        fp[k]);
        assert_true(hp[k] > 0);
        assert_int_equal(hp[k], vp[k]);
        assert_int_equal(hp[k], fp[k]);
    }
    doc_free(d);
    g_free(pdf);
    tvt_rmtree(dir);
    free(dir);
}

/* The list of figures shows a caption up to its first sentence's end: not at a full stop, colon
 * or semicolon inside parentheses, nor at an abbreviation's full stop before a lower-case word. */
static void test_list_first_sentence(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("lof");
    char *pdf = g_build_filename(dir, "lof.pdf", NULL);
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &(doc_meta){.title = "List test", .created = 0}, &err), 0);
    assert_int_equal(doc_list(d, DOC_LIST_FIGURES, 1, &err), 0);
    assert_int_equal(doc_page_break(d, &err), 0); /* page 1: the list alone */
    assert_int_equal(doc_figure(d, figure(0), 60,
                                "Natural frequency against angle (paper Eq. 11; solid blue: mode "
                                "1) as in fig. seven of it. Second sentence here",
                                &err),
                     0);
    assert_int_equal(doc_write(d, pdf, &err), 0);
    char *tx = text_of_page(pdf, 1);
    char *flat = g_strdup(tx);
    for (char *q = flat; *q; q++)
        if (*q == '\n') *q = ' ';
    if (!strstr(flat, "mode 1) as in fig. seven of it")) print_error("list page: %s\n", flat);
    assert_non_null(strstr(flat, "(paper Eq. 11; solid blue: mode 1) as in fig. seven of it"));
    assert_null(strstr(flat, "Second sentence"));
    g_free(flat);
    free(tx);
    doc_free(d);
    g_free(pdf);
    tvt_rmtree(dir);
    free(dir);
}

/* Numbers typeset for a reader: a real minus, powers of ten with superscripts, never "e-04". */
static void test_sci_numbers(void **state)
{
    (void)state;
    char b[64];
    assert_string_equal(RPT_SCI(b, 3, 1.8789e-4), "1.88\u202f×\u202f10⁻⁴");
    assert_string_equal(RPT_SCI(b, 3, -1.0412e-5), "−1.04\u202f×\u202f10⁻⁵");
    /* the mantissa as printed: 9.996e-5 to three figures is 1.00 × 10⁻⁴, not 10.0 × 10⁻⁵ */
    assert_string_equal(RPT_SCI(b, 3, 9.996e-5), "1.00\u202f×\u202f10⁻⁴");
    assert_string_equal(RPT_SCI(b, 3, 2.385e10), "2.38\u202f×\u202f10¹⁰");
    assert_string_equal(RPT_SCI(b, 3, 0.0638), "0.0638");
    assert_string_equal(RPT_SCI(b, 3, -49.19), "−49.2");
    assert_string_equal(RPT_SCI(b, 3, 0), "0");
    assert_string_equal(RPT_SCI(b, 3, NAN), "—");
    assert_string_equal(RPT_F(b, "%.2f", -49.19), "−49.19");
    /* a margin of −0.00031 is not "−0.000", +0.00042 not "+0.000"; an exact zero stays 0.000 */
    assert_string_equal(RPT_F(b, "%+.3f", -3.1e-4), "−0.0003");
    assert_string_equal(RPT_F(b, "%+.3f", 4.2e-4), "+0.0004");
    assert_string_equal(RPT_F(b, "%+.3f", -4.8e-5), "−0.00005");
    assert_string_equal(RPT_F(b, "%+.3f", 0.0), "+0.000");
    assert_string_equal(RPT_F(b, "%+.3f", -0.0123), "−0.012");
}

/* A figure row whose caption cites (c) and (d) gets those letters drawn beside its panels; a row
 * whose caption cites none gets none. */
static void test_panel_letters(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("panels");
    char *pdf = g_build_filename(dir, "panels.pdf", NULL);
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &(doc_meta){.title = "Panels", .created = 0}, &err), 0);
    plot *row[2] = {figure(0), figure(0)};
    assert_int_equal(doc_figure_row(d, row, 2, 60, "Envelope (c) against time and (d) against speed",
                                    &err),
                     0);
    assert_int_equal(doc_page_break(d, &err), 0);
    plot *row2[2] = {figure(0), figure(0)};
    assert_int_equal(doc_figure_row(d, row2, 2, 60, "Two panels cited by no letter", &err), 0);
    assert_int_equal(doc_write(d, pdf, &err), 0);
    char *p1 = text_of_page(pdf, 1), *p2 = text_of_page(pdf, 2);
    int nc = 0, nd = 0;
    for (const char *q = p1; (q = strstr(q, "(c)")); q++) nc++;
    for (const char *q = p1; (q = strstr(q, "(d)")); q++) nd++;
    assert_int_equal(nc, 2); /* the caption's and the panel's */
    assert_int_equal(nd, 2);
    assert_null(strstr(p1, "(a)"));
    assert_null(strstr(p2, "(a)"));
    assert_null(strstr(p2, "(b)"));
    free(p1);
    free(p2);
    doc_free(d);
    g_free(pdf);
    tvt_rmtree(dir);
    free(dir);
}

static void test_bad_blocks(void **state)
{
    (void)state;
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(doc_new(&d, &META, &err), 0);
    assert_int_equal(doc_paragraph(d, "unclosed <b>bold", DOC_LEFT, &err), TV_EINPUT);
    assert_contains(err.msg, "invalid markup");
    tv_err_clear(&err);
    assert_int_equal(doc_heading(d, 4, "too deep", &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(doc_figure(d, figure(0), 5, "too small", &err), TV_EINPUT); /* frees the plot */
    tv_err_clear(&err);
    tbl *t = NULL;
    assert_int_equal(tbl_new(&t, 0, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(tbl_new(&t, 2, &err), 0);
    assert_int_equal(tbl_set_column(t, 2, "x", TBL_LEFT, 0, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(tbl_set_column(t, 0, "<i>x", TBL_LEFT, 0, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(tbl_set_row_style(t, 0, TBL_SHADE, &err), TV_EINPUT); /* no rows yet */
    tbl_free(t);
    tbl_free(NULL);
    doc_free(d);
    doc_free(NULL);
}

/* Under SAN=1: fontconfig (below pango) keeps font patterns where LeakSanitizer cannot see them;
 * a five-line pango program "leaks" the same way. Suppress leaks whose stacks run through
 * libfontconfig only: our own pango/cairo objects are allocated by glib and still checked. The
 * hook is the sanitizer's documented interface (sanitizer/lsan_interface.h). */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--write-doc") == 0) { /* child of test_dossier */
        doc *d = build_doc();
        tv_err err = {0};
        int rc = doc_write(d, argv[2], &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        doc_free(d);
        return rc ? 1 : 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dossier),
        cmocka_unit_test(test_write_errors),
        cmocka_unit_test(test_keep_with_next),
        cmocka_unit_test(test_table_tail),
        cmocka_unit_test(test_numbers_not_wrapped),
        cmocka_unit_test(test_heading_metadata_figure),
        cmocka_unit_test(test_list_first_sentence),
        cmocka_unit_test(test_sci_numbers),
        cmocka_unit_test(test_panel_letters),
        cmocka_unit_test(test_bad_blocks),
    };
    return cmocka_run_group_tests_name("doc", tests, NULL, NULL);
}
