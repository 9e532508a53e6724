/* tvcert diff -o diff.pdf (issue 6): the revision diff laid out by a diff template
 * (templates/diff.yaml, kind: diff), checked with poppler (pdfinfo, pdffonts, pdftotext).
 *
 * The smoke matrix is run once for revision A and once for revision B (smoke-revB.yaml: step 2
 * spline root 6.0 -> 6.5 mm); a copy of A with one case made to FAIL gives the verdict
 * transitions.  Checked: the PDF of A vs B from the default template (page count as stated and as
 * laid out, every font embedded, the changed parameter's path, the flagged cases, both revisions'
 * labels, every input hash of both stores, the overlay figures), PASS -> FAIL and FAIL -> PASS
 * rows with the exit statuses unchanged (3 and 1), byte-identical reruns with the date from
 * SOURCE_DATE_EPOCH or else from the newer of the stores' input copies, every diff placeholder
 * resolving, block options, an incomparable pair, and bad templates at file:line:column with exit
 * 2 (an unknown block or placeholder, a dossier block or placeholder in a diff template and the
 * reverse, a dossier template given to tvcert diff).  TVCERT_DIFF_KEEP=DIR keeps the PDFs. */
#include "tv_test.h"

#include "diff.h"
#include "diffpdf.h"
#include "diffpdf_int.h"
#include "doc.h"
#include "template.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define DIFF_TPL "templates/diff.yaml"

static char *tmp, *store_a, *store_b, *store_f; /* f: A with p6-n5000 failing */

/* ---- helpers ------------------------------------------------------------------------------- */

static char *path_in(const char *dir, const char *name)
{
    return g_build_filename(dir, name, NULL);
}

static void keep(const char *pdf, const char *name)
{
    const char *dir = getenv("TVCERT_DIFF_KEEP");
    if (!dir || !*dir) return;
    g_mkdir_with_parents(dir, 0755);
    char *dst = path_in(dir, name);
    gchar *bytes = NULL;
    gsize len = 0;
    if (g_file_get_contents(pdf, &bytes, &len, NULL))
        g_file_set_contents(dst, bytes, (gssize)len, NULL);
    g_free(bytes);
    g_free(dst);
}

/* tvcert diff A B -o pdf [--template T]: the exit status; stderr returned (caller frees) */
static int diff_pdf(const char *a, const char *b, const char *pdf, const char *tpl, char **err)
{
    char *out = NULL;
    int rc = tpl ? tvt_run_tvcert(&out, err, "diff", a, b, "-o", pdf, "--template", tpl, NULL)
                 : tvt_run_tvcert(&out, err, "diff", a, b, "-o", pdf, NULL);
    free(out);
    return rc;
}

/* a line of the -layout text where id starts a table row (after the rank column, if any) and
 * that contains needle (NULL: any); the caller g_free()s; NULL if none */
static char *row_of(const char *text, const char *id, const char *needle)
{
    size_t n = strlen(id);
    for (const char *p = strstr(text, id); p; p = strstr(p + 1, id)) {
        if (p[n] != ' ' || (p > text && p[-1] != ' ')) continue;
        const char *ls = p;
        while (ls > text && ls[-1] != '\n')
            ls--;
        /* "   12 p6-n5000   ..." : only a number and spaces before the id */
        int ok = 1;
        for (const char *q = ls; q < p; q++)
            ok &= *q == ' ' || (*q >= '0' && *q <= '9');
        if (!ok) continue;
        const char *e = strchr(p, '\n');
        char *ln = g_strndup(ls, e ? (size_t)(e - ls) : strlen(ls));
        if (!needle || strstr(ln, needle)) return ln;
        g_free(ln);
    }
    return NULL;
}

static json_t *load(const char *dir, const char *rel)
{
    char *p = path_in(dir, rel);
    json_t *j = json_load_file(p, 0, NULL);
    if (!j) print_error("cannot read %s\n", p);
    assert_non_null(j);
    g_free(p);
    return j;
}

static int save(const char *dir, const char *rel, json_t *j)
{
    char *p = path_in(dir, rel);
    int rc = json_dump_file(j, p, JSON_INDENT(1) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
    g_free(p);
    return rc;
}

static void assert_same_bytes(const char *x, const char *y)
{
    gchar *a = NULL, *b = NULL;
    gsize na = 0, nb = 0;
    assert_true(g_file_get_contents(x, &a, &na, NULL));
    assert_true(g_file_get_contents(y, &b, &nb, NULL));
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    g_free(a);
    g_free(b);
}

/* ---- fixtures ------------------------------------------------------------------------------- */

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("diffreport");
    if (!tmp) return -1;
    store_a = path_in(tmp, "smoke-A");
    store_b = path_in(tmp, "smoke-B");
    store_f = path_in(tmp, "smoke-A-fail");
    char *e = NULL;
    int rc = tvt_run_tvcert(NULL, &e, "run", "cases/matrices/smoke.yaml", "--out", store_a, "-q", NULL);
    if (rc == 0) {
        free(e);
        rc =
            tvt_run_tvcert(NULL, &e, "run", "cases/matrices/smoke-revB.yaml", "--out", store_b, "-q", NULL);
    }
    if (rc) {
        fprintf(stderr, "# setup: tvcert run failed (%d): %s\n", rc, e);
        free(e);
        return -1;
    }
    free(e);
    /* A with p6-n5000 at 1.1 × the allowable: PASS in A, FAIL here */
    char *argv[] = {"/bin/cp", "-a", store_a, store_f, NULL};
    if (tvt_run_argv(NULL, NULL, argv)) return -1;
    char *mp = path_in(store_a, "manifest.json");
    json_t *m = json_load_file(mp, 0, NULL);
    g_free(mp);
    char *rp = path_in(store_f, "cases/p6-n5000/result.json");
    json_t *r = json_load_file(rp, 0, NULL);
    if (!m || !r) return -1;
    double allow = json_number_value(
        json_object_get(json_object_get(m, "limits"), "allowable_alternating_mpa"));
    json_t *sh = json_object_get(r, "shear_mpa");
    json_object_set_new(sh, "alternating", json_real(1.10 * allow));
    rc = save(store_f, "cases/p6-n5000/result.json", r);
    json_decref(m);
    json_decref(r);
    g_free(rp);
    return rc ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    if (!getenv("TVCERT_DIFF_KEEP")) tvt_rmtree(tmp);
    free(tmp);
    g_free(store_a);
    g_free(store_b);
    g_free(store_f);
    return 0;
}

/* ---- the diff PDF of revision A against revision B ------------------------------------------ */

static void test_diff_pdf(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "AB.pdf"), *err = NULL;
    int rc = diff_pdf(store_a, store_b, pdf, NULL, &err);
    if (rc != 1) print_error("tvcert diff -o: exit %d\n%s", rc, err);
    assert_int_equal(rc, 1); /* the diff's own exit status: changes beyond tolerance */
    free(err);
    keep(pdf, "smoke-diff.pdf");
    int pages = tvt_pdf_pages(pdf);
    assert_true(pages >= 5 && pages <= 14);
    char *p1 = tvt_run_tool("pdftotext", "-f", "1", "-l", "1", pdf, "-");
    char want[64];
    snprintf(want, sizeof want, "Page 1 of %d", pages);
    assert_contains(p1, want);
    free(p1);
    /* the count the layout computes through the library, for the same stores and template */
    dif_result *r = NULL;
    tpl_template *t = NULL;
    doc *d = NULL;
    tv_err e2 = {0};
    assert_int_equal(dif_new(&r, store_a, store_b, NULL, &e2), 0);
    assert_int_equal(tpl_load(&t, DIFF_TPL, &e2), 0);
    assert_int_equal(t->kind, TPL_KIND_DIFF);
    dpdf_opts o = {.created = 1700000000, .date_source = "test"};
    assert_int_equal(dpdf_build(&d, r, t, &o, &e2), 0);
    int laid = 0;
    assert_int_equal(doc_page_count(d, &laid, &e2), 0);
    assert_int_equal(laid, pages);
    /* no table of the diff wraps a number inside its cell */
    int nwrap = -1;
    char wrap[400];
    assert_int_equal(doc_wrapped_numbers(d, &nwrap, wrap, sizeof wrap, &e2), 0);
    if (nwrap) print_error("%d cells wrap a number, the first %s\n", nwrap, wrap);
    assert_int_equal(nwrap, 0);
    /* the flagged cases, from the diff itself */
    GPtrArray *flagged = g_ptr_array_new();
    for (int i = 0; i < r->ncase; i++)
        if (r->cases[i].flagged) g_ptr_array_add(flagged, r->a.cases[r->cases[i].ia].id);
    assert_true(flagged->len > 0);
    /* every font embedded */
    char *fonts = tvt_run_tool("pdffonts", pdf, NULL, NULL, NULL, NULL, NULL);
    char **lines = g_strsplit(fonts, "\n", -1);
    int nfont = 0;
    for (int i = 2; lines[i]; i++) {
        if (!*lines[i]) continue;
        const char *y = strstr(lines[i], " yes "), *no = strstr(lines[i], " no ");
        if (!(y && (!no || y < no))) print_error("font not embedded: %s\n", lines[i]);
        assert_true(y && (!no || y < no));
        nfont++;
    }
    assert_true(nfont >= 3);
    g_strfreev(lines);
    free(fonts);
    char *text = tvt_pdf_text(pdf);
    /* the changed parameter by its path, both revisions' labels, the result */
    assert_contains(text, "crankshaft.segments[1].radius_stiffness_mm");
    assert_contains(text, "Revision diff: Saito");
    assert_contains(text, "revision A → B");
    /* the revisions by name in the tables and legends, not "A: rev A" / "A (rev A)" */
    assert_contains(text, "Revision A");
    assert_contains(text, "Revision B");
    assert_null(strstr(text, "A (rev A)"));
    assert_null(strstr(text, "A: rev A"));
    assert_contains(text, "Result: "); /* the exit status 1 is the program's, not the document's */
    assert_null(strstr(text, "exit status"));
    /* the engineering answer on page 1, with the document control folded into it (no cover):
     * the findings of both, the changed parameter by the engine's own segment name with its unit
     * and change (6.0 → 6.5 mm: +8.33 %, the segment's stiffness (6.5/6)⁴ = 1.377: +37.7 %),
     * Δτ against speed; page 1 names no exit status */
    char **pg = g_strsplit(text, "\f", -1);
    assert_null(strstr(pg[0], "exit status"));
    assert_contains(pg[0], "The answer");
    assert_contains(pg[0], "Report number");
    assert_contains(pg[0], "Applicant");
    assert_contains(pg[0], "DRAFT, not a certification document");
    assert_contains(pg[0], "Revision A ");
    assert_contains(pg[0], "Crankshaft step 2 (spline): stiffness radius");
    assert_contains(pg[0], "×1.377 (+37.7 %)");
    assert_contains(pg[0], "+8.33 %");
    assert_null(strstr(text, "Crankshaft segment 2"));
    assert_contains(text, "Change of the alternating shear at the torque plate, B − A");
    g_strfreev(pg);
    /* each flagged case on a row of the case table, marked beyond tolerance */
    for (guint k = 0; k < flagged->len; k++) {
        char *ln = row_of(text, flagged->pdata[k], NULL);
        if (!ln) print_error("flagged case %s has no row\n", (char *)flagged->pdata[k]);
        assert_non_null(ln);
        g_free(ln);
    }
    /* every input hash of both stores (and the engine's in the document control) */
    for (int k = 0; k < 2; k++) {
        json_t *m = load(k ? store_b : store_a, "manifest.json"), *e;
        size_t i;
        json_array_foreach(json_object_get(m, "inputs"), i, e)
            assert_contains(text, json_string_value(json_object_get(e, "sha256")));
        json_decref(m);
    }
    /* the overlay figures and the tables around them */
    assert_contains(text, "Pitch 6 in: alternating shear");
    assert_contains(text, "Campbell diagram of revisions A and B");
    assert_contains(text, "Natural frequencies");
    /* document control: neither smoke matrix has a document: section, so the diff is a DRAFT
     * and says why; each side's revision history is its own, not a key diff */
    assert_contains(text, "DRAFT");
    assert_contains(text, "the survey matrix has no document data");
    assert_contains(text, "The matrix of survey A lists no revision of its dossier");
    /* the comparability says whether the limits derived from each engine are the same (the
     * smoke matrix's sections do not follow the changed segment: they are) */
    assert_false(r->limits_differ);
    assert_contains(text, "the same limits derived from it");
    assert_null(strstr(text, "limits derived anew from the engine"));
    /* engineering names in the changed-parameters table, the full key in the appendix */
    assert_contains(text, "changed input values by key");
    assert_contains(text, "Critical speeds in the survey range");
    assert_contains(text, "No case changed its verdict");
    assert_contains(text, "Conclusion: Revision B changes 2 cases beyond tolerance");
    /* p8-n5000 is unreachable on both sides: said in one sentence, not a row of dashes */
    assert_contains(text, "UNREACHABLE in both A and B");
    free(text);
    g_ptr_array_free(flagged, TRUE);
    doc_free(d);
    tpl_free(t);
    dif_free(r);
    g_free(pdf);
}

/* the text of page 1 with its line breaks and runs of spaces as one space (a word broken at a
 * hyphen joined again), so that a sentence is found however the page wraps it */
static char *page1_flat(const char *pdf)
{
    char *raw = tvt_run_tool("pdftotext", "-f", "1", "-l", "1", pdf, "-");
    assert_non_null(raw);
    GString *g = g_string_new(NULL);
    for (const char *p = raw; *p; p++) {
        if (*p == '-' && p[1] == '\n') {
            g_string_append_c(g, '-');
            while (p[1] == '\n' || p[1] == ' ')
                p++;
        } else if (*p == '\n' || *p == ' ' || *p == '\t') {
            if (g->len && g->str[g->len - 1] != ' ') g_string_append_c(g, ' ');
        } else {
            g_string_append_c(g, *p);
        }
    }
    free(raw);
    return g_string_free(g, FALSE);
}

/* a copy of a smoke store as certification-propeller results: 6 in declared, and rated points
 * (idle at p6-n3000's margin, maximum continuous at p6-n5000's) written into its findings; in B
 * p6-n5000's alternating shear is the allowable / 1.02, so its margin is +0.020 exactly */
static char *rated_store(const char *src, const char *name, int thin, double *rpm5000)
{
    char *dst = path_in(tmp, name);
    char *argv[] = {"/bin/cp", "-a", (char *)src, dst, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
    json_t *m = load(dst, "manifest.json");
    json_t *lim = json_object_get(m, "limits");
    const double allow = json_number_value(json_object_get(lim, "allowable_alternating_mpa"));
    json_object_set_new(lim, "certification_propeller",
                        json_pack("{s:f, s:s}", "pitch_in", 6.0, "source", "test"));
    json_t *r5 = load(dst, "cases/p6-n5000/result.json");
    json_t *sh = json_object_get(r5, "shear_mpa");
    if (thin) {
        json_object_set_new(sh, "alternating", json_real(allow / 1.02));
        assert_int_equal(save(dst, "cases/p6-n5000/result.json", r5), 0);
    }
    const double m5 = allow / json_number_value(json_object_get(sh, "alternating")) - 1;
    *rpm5000 = json_number_value(json_object_get(r5, "mean_rpm"));
    json_t *r3 = load(dst, "cases/p6-n3000/result.json");
    const double m3 = allow / json_number_value(json_object_get(json_object_get(r3, "shear_mpa"),
                                                                "alternating")) -
                      1;
    json_t *f = json_object_get(m, "findings");
    json_object_set_new(
        f, "rated_points",
        json_pack("[{s:s, s:f, s:f, s:s, s:f, s:s, s:s}, {s:s, s:f, s:f, s:s, s:f, s:s, s:s}]",
                  "name", "idle", "rpm", 3000.0, "pitch_in", 6.0, "status", "substantiated",
                  "margin", m3, "case", "p6-n3000", "reason", "test", "name", "max_continuous",
                  "rpm", 5000.0, "pitch_in", 6.0, "status", "substantiated", "margin", m5, "case",
                  "p6-n5000", "reason", "test"));
    json_object_set_new(f, "compliance", json_string("shows compliance"));
    assert_int_equal(save(dst, "manifest.json", m), 0);
    json_decref(m);
    json_decref(r5);
    json_decref(r3);
    return dst;
}

/* issue 13: page 1 carries the answer — the rated points of A and B, what governs B's sweep, the
 * thin margin of B (|MS| < 0.05) and the rating that hinges on the allowable: MS +0.020 turns
 * with an allowable lower by 1 − 1/1.02 = 1.96 %, stated rounded up, 2.0 % */
static void test_answer_page(void **state)
{
    (void)state;
    double rpm_a, rpm_b;
    char *ra = rated_store(store_a, "rated-A", 0, &rpm_a);
    char *rb = rated_store(store_b, "rated-B", 1, &rpm_b);
    char *pdf = path_in(tmp, "rated.pdf"), *err = NULL;
    int rc = diff_pdf(ra, rb, pdf, NULL, &err);
    if (rc == 2) print_error("%s", err);
    assert_true(rc == 1 || rc == 3);
    free(err);
    keep(pdf, "smoke-diff-rated.pdf");
    char *p1 = page1_flat(pdf);
    assert_contains(p1, "The answer");
    assert_contains(p1, "Rated points on the 6 in certification propeller");
    assert_contains(p1, "Maximum continuous");
    assert_contains(p1, "substantiated (MS +0.020)");
    assert_contains(p1, "2.0 % lower");
    /* governs: the smoke limits' critical section, the setting of B's lowest in-range margin */
    char want[200];
    snprintf(want, sizeof want,
             "Governs in B's speed sweep: 6 in at %.0f rev/min, the spline root at the torque "
             "plate (12 mm root diameter), allowable 49.56 MPa (the same in A)",
             rpm_b);
    assert_contains(p1, want);
    assert_contains(p1, "MS +0.020");
    assert_contains(p1, "Warning — thin margins in B (|MS| < 0.05");
    assert_contains(p1, "6 in: 1 case, p6-n5000 +0.020");
    assert_contains(p1, "Warning — the rating hinges on the allowable (within 5 %): maximum "
                        "continuous (MS +0.020: an allowable 2.0 % lower would fail it)");
    assert_null(strstr(p1, "No survey case of B has a margin"));
    free(p1);
    /* and the warnings section counts them: the one thin case, the one rating */
    char *all = tvt_pdf_text(pdf);
    assert_contains(all, "1 survey case of B has a margin of safety within ±0.05");
    assert_contains(all, "1 rating of B turns");
    free(all);
    /* and without the thin case: no warning, and said so */
    char *pdf2 = path_in(tmp, "rated-AA.pdf");
    rc = diff_pdf(ra, ra, pdf2, NULL, &err);
    free(err);
    p1 = page1_flat(pdf2);
    assert_null(strstr(p1, "Warning — the rating hinges"));
    assert_contains(p1, "No rating of B hinges on the allowable within 5 %");
    free(p1);
    g_free(pdf2);
    g_free(pdf);
    g_free(ra);
    g_free(rb);
}

/* PASS -> FAIL (exit 3) and back (exit 1): the transitions on their rows */
static void test_verdict_transitions(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "AF.pdf"), *err = NULL;
    assert_int_equal(diff_pdf(store_a, store_f, pdf, NULL, &err), 3);
    free(err);
    keep(pdf, "smoke-diff-pass-to-fail.pdf");
    char *text = tvt_pdf_text(pdf);
    char *ln = row_of(text, "p6-n5000", "PASS → FAIL"); /* the case table */
    if (!ln) print_error("no row of p6-n5000 with PASS → FAIL in\n%s", text);
    assert_non_null(ln);
    g_free(ln);
    ln = row_of(text, "p6-n5000", "6 in, 5000 rev/min"); /* the transitions table */
    assert_non_null(ln);
    assert_contains(ln, "PASS");
    /* B's verdict on the row, or on the line below it where the layout text splits the row
     * (the DRAFT mark's letters and the repeated column heads in between) */
    const char *at = strstr(text, ln);
    assert_non_null(at);
    char *after = g_strndup(at, 400);
    char *nx = strstr(after + strlen(ln), "\n");
    for (int k = 0; k < 3 && nx; k++)
        nx = strstr(nx + 1, "\n");
    if (nx) *nx = '\0'; /* the row and the three lines below it (a split row's headers) */
    assert_contains(after, "FAIL");
    g_free(after);
    g_free(ln);
    assert_contains(text, "Result: "); /* the exit status 3 is the program's, not the document's */
    assert_null(strstr(text, "exit status"));
    assert_contains(text, "1 case that passes with result set A fails with result set B");
    assert_contains(text, "appeared"); /* its restricted range */
    free(text);
    assert_int_equal(diff_pdf(store_f, store_a, pdf, NULL, &err), 1);
    free(err);
    text = tvt_pdf_text(pdf);
    ln = row_of(text, "p6-n5000", "FAIL → PASS");
    assert_non_null(ln);
    g_free(ln);
    assert_contains(text, "vanished");
    free(text);
    g_free(pdf);
}

/* the diff's number formats: four figures with a typeset exponent, margins that keep their sign */
static void test_number_formats(void **state)
{
    (void)state;
    char b[64];
    assert_string_equal(dpdf_num4(7.6e-07, b, sizeof b), "7.6 × 10⁻⁷");
    assert_string_equal(dpdf_num4(8.27e-07, b, sizeof b), "8.27 × 10⁻⁷");
    assert_string_equal(dpdf_num4(79.1538515430522, b, sizeof b), "79.15");
    assert_string_equal(dpdf_num4(0.950493807648861, b, sizeof b), "0.9505");
    assert_string_equal(dpdf_num4(-2.385e6, b, sizeof b), "−2.385 × 10⁶");
    assert_string_equal(dpdf_num4(9.99996e-7, b, sizeof b), "1 × 10⁻⁶");
    assert_string_equal(dpdf_margin(-0.0954, b, sizeof b), "−0.095");
    assert_string_equal(dpdf_margin(-0.00041, b, sizeof b), "−0.0004");
    assert_string_equal(dpdf_margin(0.000049, b, sizeof b), "+0.00005");
    assert_string_equal(dpdf_margin(0.2386, b, sizeof b), "+0.239");
    char buf[64];
    assert_string_equal(dpdf_param_value("6.5", buf, sizeof buf), "6.5");
    assert_string_equal(dpdf_param_value("\"B\"", buf, sizeof buf), "\"B\"");
}

/* the same stores twice: the same bytes; the date from SOURCE_DATE_EPOCH, else the inputs' */
static void test_reproducible(void **state)
{
    (void)state;
    char *x = path_in(tmp, "x.pdf"), *y = path_in(tmp, "y.pdf"), *err = NULL;
    assert_int_equal(diff_pdf(store_a, store_b, x, NULL, &err), 1);
    free(err);
    assert_int_equal(diff_pdf(store_a, store_b, y, NULL, &err), 1);
    free(err);
    assert_same_bytes(x, y);
    /* the date: today (UTC) without SOURCE_DATE_EPOCH — never a file's time, which a checkout
     * moves (the test may straddle midnight: either day) */
    char d0[64], d1[64];
    struct tm tm;
    time_t now = time(NULL);
    gmtime_r(&now, &tm);
    strftime(d0, sizeof d0, "%Y-%m-%d — the day this document was rendered", &tm);
    now -= 120;
    gmtime_r(&now, &tm);
    strftime(d1, sizeof d1, "%Y-%m-%d — the day this document was rendered", &tm);
    char *text = tvt_pdf_text(x);
    if (!strstr(text, d0)) assert_contains(text, d1);
    free(text);
    g_setenv("SOURCE_DATE_EPOCH", "1700000000", TRUE);
    assert_int_equal(diff_pdf(store_a, store_b, x, NULL, &err), 1);
    free(err);
    assert_int_equal(diff_pdf(store_a, store_b, y, NULL, &err), 1);
    free(err);
    g_unsetenv("SOURCE_DATE_EPOCH");
    assert_same_bytes(x, y);
    text = tvt_pdf_text(x);
    assert_contains(text, "2023-11-14 — SOURCE_DATE_EPOCH");
    free(text);
    g_free(x);
    g_free(y);
}

/* every documented diff placeholder has a value for a real pair of stores */
static void test_every_key_resolves(void **state)
{
    (void)state;
    const tpl_key *keys;
    int nk = tpl_keys(&dpdf_registry, &keys);
    assert_true(nk > 60);
    GString *yml = g_string_new("tvcert: template/1\nkind: diff\ntitle: K\nreport_number: N\n"
                                "sections:\n  - title: Keys\n    text: |\n");
    for (int i = 0; i < nk; i++) {
        assert_true(tpl_key_known(&dpdf_registry, keys[i].name));
        g_string_append_printf(yml, "      %s = [{%s}]\n\n", keys[i].name, keys[i].name);
    }
    tpl_template *t = NULL;
    dif_result *r = NULL;
    doc *d = NULL;
    tv_err err = {0};
    int rc = tpl_load_string(&t, "keys.yaml", yml->str, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(dif_new(&r, store_a, store_f, NULL, &err), 0);
    dpdf_opts o = {.created = 1700000000, .date_source = "test"};
    rc = dpdf_build(&d, r, t, &o, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    char *pdf = path_in(tmp, "keys.pdf");
    assert_int_equal(doc_write(d, pdf, &err), 0);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "a.engine.revision = [A]");
    assert_contains(text, "b.engine.revision = [A]"); /* the edited copy of A */
    assert_contains(text, "diff.exit_status = [3]");
    assert_contains(text, "diff.summary.pass_to_fail = [1]");
    assert_contains(text, "diff.tolerance.rel_pct = [1]");
    assert_contains(text, "diff.top.id = [p6-n5000]");
    assert_contains(text, "report.date = [2023-11-14]");
    assert_contains(text, "a.summary.unreachable = [1]");
    free(text);
    g_free(pdf);
    doc_free(d);
    dif_free(r);
    tpl_free(t);
    g_string_free(yml, TRUE);
}

/* block options: every case, the first rows only, without the documentary parameters */
static void test_block_options(void **state)
{
    (void)state;
    char *tp = tvt_write_file(tmp, "short.yaml",
                              "tvcert: template/1\nkind: diff\ntitle: \"Short {a.matrix.name}\"\n"
                              "report_number: \"S-{report.inputs_id}\"\nsections:\n"
                              "  - title: Cases\n    blocks:\n"
                              "      - case-changes: {rows: all, max_rows: 3}\n"
                              "      - changed-parameters: {documentary: false}\n"
                              "      - campbell-overlay: {max_order: 12}\n"
                              "      - page-break\n      - conclusion\n");
    char *pdf = path_in(tmp, "short.pdf"), *err = NULL;
    int rc = diff_pdf(store_a, store_b, pdf, tp, &err);
    if (rc != 1) print_error("%s", err);
    assert_int_equal(rc, 1);
    free(err);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "Every matched case, most significant first");
    assert_contains(text, "the first 3 of 6");
    /* the changed parameter by its engineering name and unit; its key only in parameter-keys */
    assert_contains(text, "Crankshaft step 2 (spline): stiffness radius");
    assert_null(strstr(text, "crankshaft.segments[1].radius_stiffness_mm"));
    assert_null(strstr(text, "\"smoke-revB\"")); /* the matrix name is documentary */
    assert_contains(text, "engine-order lines ½ to 12");
    free(text);
    free(tp);
    g_free(pdf);
}

/* stores of different model settings: the PDF says why, exit 2 as before */
static void test_incomparable(void **state)
{
    (void)state;
    char *mo = path_in(tmp, "model");
    tvt_rmtree(mo);
    char *argv[] = {"/bin/cp", "-a", store_a, mo, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
    json_t *m = load(mo, "manifest.json");
    json_object_set_new(json_object_get(m, "model"), "zeta_fundamental", json_real(0.03));
    assert_int_equal(save(mo, "manifest.json", m), 0);
    json_decref(m);
    char *pdf = path_in(tmp, "incomparable.pdf"), *err = NULL;
    assert_int_equal(diff_pdf(store_a, mo, pdf, NULL, &err), 2);
    assert_contains(err, "incomparable");
    free(err);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "A and B are not comparable");
    assert_contains(text, "model.zeta_fundamental");
    assert_contains(text, "Result: "); /* the exit status 2 is the program's, not the document's */
    assert_null(strstr(text, "exit status"));
    free(text);
    tvt_rmtree(mo);
    g_free(mo);
    g_free(pdf);
}

/* ---- bad templates: file:line:column, exit 2, no PDF ---------------------------------------- */

#define DHEAD "tvcert: template/1\nkind: diff\ntitle: \"T {a.engine.name}\"\nreport_number: N\n"

/* tvcert diff with the template text: exit 2, the message contains want at file:line:col */
static void expect_cli_error(const char *name, const char *yaml, const char *want)
{
    char *tp = tvt_write_file(tmp, name, yaml);
    char *pdf = path_in(tmp, "never.pdf"), *err = NULL;
    g_unlink(pdf);
    int rc = diff_pdf(store_a, store_b, pdf, tp, &err);
    if (rc != 2) print_error("exit %d\n%s", rc, err);
    assert_int_equal(rc, 2);
    char *full = g_strdup_printf("%s:%s", tp, want);
    assert_contains(err, full);
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    g_free(full);
    free(err);
    free(tp);
    g_free(pdf);
}

static void test_bad_templates(void **state)
{
    (void)state;
    expect_cli_error("b1.yaml", DHEAD "sections:\n  - title: A\n    blocks: [case-change]\n",
                     "7:14: sections[0].blocks[0]: unknown block 'case-change' (did you mean "
                     "'case-changes'?)");
    expect_cli_error(
        "b2.yaml",
        DHEAD "sections:\n  - title: A\n    text: |\n      x {diff.sumary.flagged} y\n",
        "8:9: sections[0].text: unknown placeholder {diff.sumary.flagged} (did you mean "
        "{diff.summary.flagged}?)");
    /* a dossier block and a dossier placeholder in a diff template */
    expect_cli_error("b3.yaml", DHEAD "sections:\n  - title: A\n    blocks: [campbell]\n",
                     "7:14: sections[0].blocks[0]: block 'campbell' is a dossier block: it "
                     "cannot be used in a diff template (it draws from one result store; a diff "
                     "has two) (did you mean 'campbell-overlay'?)");
    expect_cli_error("b5.yaml", DHEAD "sections:\n  - title: \"{engine.revision}\"\n",
                     "6:13: sections[0].title: unknown placeholder {engine.revision} in a diff "
                     "template ({engine.revision} is a dossier placeholder) (did you mean "
                     "{a.engine.revision}?)");
    expect_cli_error("b6.yaml", DHEAD "sections:\n  - title: A\n    blocks:\n"
                                      "      - case-changes: {rows: some}\n",
                     "8:30: sections[0].blocks[0].case-changes.rows: must be one of flagged, all, within");
    /* a dossier template given to tvcert diff, a diff template given to tvcert report */
    char *pdf = path_in(tmp, "never.pdf"), *err = NULL;
    assert_int_equal(diff_pdf(store_a, store_b, pdf, "templates/regulator.yaml", &err), 2);
    assert_contains(err, "templates/regulator.yaml:1:1: kind: a dossier template; tvcert diff "
                         "needs a diff template");
    free(err);
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    assert_int_equal(
        tvt_run_tvcert(NULL, &err, "report", store_a, "--template", DIFF_TPL, "-o", pdf, NULL), 2);
    assert_contains(err, "a diff template, not a dossier template");
    free(err);
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    /* a diff block in a dossier template */
    tpl_template *t = NULL;
    tv_err e = {0};
    assert_int_equal(tpl_load_string(&t, "dos.yaml",
                                     "tvcert: template/1\ntitle: T\nreport_number: N\nsections:\n"
                                     "  - title: A\n    blocks: [stress-overlay]\n",
                                     &e),
                     TV_EINPUT);
    assert_null(t);
    assert_contains(e.msg, "dos.yaml:6:14: sections[0].blocks[0]: block 'stress-overlay' is a "
                           "diff block: it cannot be used in a dossier template");
    assert_contains(e.msg, "(did you mean 'stress-vs-speed'?)");
    e = (tv_err){0};
    assert_int_equal(tpl_load_string(&t, "kind.yaml",
                                     "tvcert: template/1\nkind: dif\ntitle: T\nreport_number: N\n"
                                     "sections: []\n",
                                     &e),
                     TV_EINPUT);
    assert_contains(e.msg, "kind.yaml:2:7: kind");
    g_free(pdf);
}

/* Under SAN=1: fontconfig's font patterns (below pango) are invisible to LeakSanitizer; the same
 * documented hook as tests/test_doc.c suppresses leaks whose stacks run through it only. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\n";
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diff_pdf),           cmocka_unit_test(test_verdict_transitions),
        cmocka_unit_test(test_reproducible),       cmocka_unit_test(test_number_formats),
        cmocka_unit_test(test_every_key_resolves), cmocka_unit_test(test_block_options),
        cmocka_unit_test(test_incomparable),       cmocka_unit_test(test_bad_templates),
        cmocka_unit_test(test_answer_page),
    };
    return cmocka_run_group_tests_name("diffreport", tests, setup, teardown);
}
