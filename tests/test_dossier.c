/* tvcert report: the certification dossier of a result store, checked with poppler (pdfinfo,
 * pdffonts, pdftotext).
 *
 * The smoke matrix is run once into a fresh store; from it: the regulator dossier (page count as
 * the document states it and as the layout computes it, every font embedded, every case id with
 * its verdict, every input hash, the Campbell diagram), a byte-identical rerun (and a date from
 * SOURCE_DATE_EPOCH), a case whose worker crashes (TVCERT_FAULT_CRASH) shown FAILED-TO-RUN with
 * its reason, template errors at file:line:column (unknown key, unknown placeholder, unknown
 * block, wrong type, YAML syntax), the summary template, and a store extended by hand with a
 * rigid-model twin of a case and a synthetic measurement (rigid/flexible overlay, correlation
 * pages).  Also the two rendering extensions: figure rows (doc_figure_row) and tick steps.
 * Set TVCERT_DOSSIER_KEEP=DIR to keep the PDFs for a look. */
#include "tv_test.h"

#include "doc.h"
#include "dossier.h"
#include "figs.h"
#include "plot.h"
#include "template.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <jansson.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SMOKE "cases/matrices/smoke.yaml"
#define REG "templates/regulator.yaml"

static char *tmp, *store;

/* ---- helpers ------------------------------------------------------------------------------- */

static char *path_in(const char *dir, const char *name)
{
    return g_build_filename(dir, name, NULL);
}

static void keep(const char *pdf, const char *name)
{
    const char *dir = getenv("TVCERT_DOSSIER_KEEP");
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

static void copy_tree(const char *from, const char *to)
{
    char *argv[] = {"/bin/cp", "-r", (char *)from, (char *)to, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
}

static char *report(const char *dir, const char *tpl, const char *pdf, int want_rc)
{
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "report", dir, "--template", tpl, "-o", pdf, NULL);
    if (rc != want_rc) print_error("tvcert report exit %d (want %d)\n%s%s", rc, want_rc, out, err);
    assert_int_equal(rc, want_rc);
    free(out);
    return err;
}

/* the line of the -layout text where id stands as a word at the start of a table row */
static const char *row_of(const char *text, const char *id)
{
    size_t n = strlen(id);
    for (const char *p = strstr(text, id); p; p = strstr(p + 1, id)) {
        int start = p == text || p[-1] == '\n' || p[-1] == ' ';
        if (start && (p[n] == ' ')) {
            const char *ls = p;
            while (ls > text && ls[-1] != '\n')
                ls--;
            int only_space = 1;
            for (const char *q = ls; q < p; q++)
                only_space &= *q == ' ';
            if (only_space) return p;
        }
    }
    return NULL;
}

static char *line_at(const char *p)
{
    const char *e = strchr(p, '\n');
    return g_strndup(p, e ? (size_t)(e - p) : strlen(p));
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

static void save(const char *dir, const char *rel, const json_t *j)
{
    char *p = path_in(dir, rel);
    char *d = g_path_get_dirname(p);
    g_mkdir_with_parents(d, 0755);
    assert_int_equal(json_dump_file(j, p, JSON_INDENT(1) | JSON_SORT_KEYS), 0);
    g_free(d);
    g_free(p);
}

/* ---- fixture: the smoke store, run once ----------------------------------------------------- */

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("dossier");
    store = path_in(tmp, "smoke");
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", SMOKE, "--out", store, "-q", "-j", "2", NULL);
    if (rc) fprintf(stderr, "tvcert run: %d\n%s%s", rc, out, err);
    free(out);
    free(err);
    return rc;
}

static int teardown(void **state)
{
    (void)state;
    if (!getenv("TVCERT_DOSSIER_KEEP")) tvt_rmtree(tmp);
    g_free(store);
    g_free(tmp);
    return 0;
}

/* ---- the regulator dossier of the smoke store --------------------------------------------- */

static void test_regulator_dossier(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "reg.pdf");
    free(report(store, REG, pdf, 0));
    keep(pdf, "smoke-regulator.pdf");
    int pages = tvt_pdf_pages(pdf);
    /* the count the document states in its footers */
    char *p1 = tvt_run_tool("pdftotext", "-f", "1", "-l", "1", pdf, "-");
    char want[64];
    snprintf(want, sizeof want, "Page 1 of %d", pages);
    assert_contains(p1, want);
    free(p1);
    /* and the count the layout computes for the same store and template */
    dos_store *s = NULL;
    tpl_template *t = NULL;
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(dos_store_load(&s, store, &err), 0);
    assert_int_equal(tpl_load(&t, REG, &err), 0);
    char *ttext = tvt_read_file(REG);
    dos_opts o = {.created = 1700000000,
                  .date_source = "test",
                  .template_sha256 = "0"};
    assert_int_equal(dos_build(&d, s, t, &o, &err), 0);
    int laid = 0;
    assert_int_equal(doc_page_count(d, &laid, &err), 0);
    assert_int_equal(laid, pages);
    /* page economy: no page is left less than half full because what came next did not fit
     * (a figure or a table kept with its caption moved on); a page may end short only where the
     * template starts a new chapter */
    int nshort = 0;
    for (int pg = 1; pg <= laid; pg++) {
        double fill = 0;
        int overflow = 0, tail = 0;
        assert_int_equal(doc_page_fill(d, pg, &fill, &overflow, &tail, &err), 0);
        assert_true(fill >= 0 && fill <= 1 + 1e-9);
        if (overflow && fill < 0.5) print_error("page %d ends %.0f %% full\n", pg, 100 * fill);
        nshort += overflow && fill < 0.5;
        /* nor is a page left to the last rows of a table split on the page before */
        if (tail && fill < 0.25) print_error("page %d: a table's tail alone, %.0f %% full\n", pg,
                                             100 * fill);
        nshort += tail && fill < 0.25;
    }
    assert_int_equal(nshort, 0);
    /* and no table wraps a number inside its cell */
    int nwrap = -1;
    char wrap[400];
    assert_int_equal(doc_wrapped_numbers(d, &nwrap, wrap, sizeof wrap, &err), 0);
    if (nwrap) print_error("%d cells wrap a number, the first %s\n", nwrap, wrap);
    assert_int_equal(nwrap, 0);
    double f0 = 0;
    int o0 = 0;
    assert_int_equal(doc_page_fill(d, laid + 1, &f0, &o0, NULL, &err), TV_EINPUT);
    assert_int_equal(dos_store_ncases(s), 6);
    /* the tally: PASS/FAIL with every cylinder firing, the misfire case apart, every case once */
    int np, nf, nfr, nu, npend, mw, mx;
    dos_store_counts(s, &np, &nf, &nfr, &nu, &npend);
    dos_store_misfire_counts(s, &mw, &mx);
    assert_int_equal(mw + mx, 1);
    assert_int_equal(np + nf + nfr + nu + npend + mw + mx, 6);
    {
        /* the count of critical speeds "inside the survey range" is of those whose speed lies in
         * it, not of those whose band over a revolution merely reaches into it (freevib.json) */
        char *fvp = path_in(store, "freevib.json");
        json_error_t je;
        json_t *fv = json_load_file(fvp, 0, &je);
        assert_non_null(fv);
        json_t *cs = json_object_get(fv, "critical_speeds"), *sr = json_object_get(fv, "survey_rpm");
        double lo = json_number_value(json_array_get(sr, 0)), hi = json_number_value(json_array_get(sr, 1));
        int inside = 0;
        for (size_t i = 0; i < json_array_size(cs); i++) {
            double rpm = json_number_value(json_object_get(json_array_get(cs, i), "rpm"));
            inside += rpm >= lo - 0.5 && rpm <= hi + 0.5;
        }
        char *all = tvt_pdf_text(pdf);
        for (char *q = all; *q; q++)
            if (*q == '\n' || *q == '\f') *q = ' ';
        char w[96];
        snprintf(w, sizeof w, "the %d critical speeds inside the survey range", inside);
        if (json_array_size(cs) > 0) assert_contains(all, w);
        if ((int)json_array_size(cs) > inside) assert_contains(all, "just outside it whose band");
        free(all);
        json_decref(fv);
        g_free(fvp);
    }
    doc_free(d);
    tpl_free(t);
    dos_store_free(s);
    free(ttext);
    /* every font embedded */
    char *fonts = tvt_run_tool("pdffonts", pdf, NULL, NULL, NULL, NULL, NULL);
    int nfont = 0;
    char **lines = g_strsplit(fonts, "\n", -1);
    for (int i = 2; lines[i]; i++) {
        if (!*lines[i]) continue;
        char name[128], type[64], emb[8];
        /* name type... encoding emb sub uni id: "yes"/"no" columns after the encoding */
        assert_true(sscanf(lines[i], "%127s %63s", name, type) == 2);
        const char *y = strstr(lines[i], " yes ");
        const char *no = strstr(lines[i], " no ");
        snprintf(emb, sizeof emb, "%s", y && (!no || y < no) ? "yes" : "no");
        if (strcmp(emb, "yes")) print_error("font not embedded: %s\n", lines[i]);
        assert_string_equal(emb, "yes");
        nfont++;
    }
    assert_true(nfont >= 3);
    g_strfreev(lines);
    free(fonts);
    /* every case id with a verdict on its row of the results table; the hashes; Campbell */
    char *text = tvt_pdf_text(pdf);
    json_t *m = load(store, "manifest.json"), *e;
    size_t i;
    int nmis = 0;
    json_array_foreach(json_object_get(m, "cases"), i, e)
    {
        const char *id = json_string_value(json_object_get(e, "id"));
        const char *r = row_of(text, id);
        if (!r) print_error("case %s has no row in the dossier\n", id);
        assert_non_null(r);
        char *ln = line_at(r);
        const char *v =
            json_string_value(json_object_get(json_object_get(e, "assessment"), "verdict"));
        /* a misfire case is no PASS or FAIL (14 CFR 33.43(d)): within / exceeds the allowable */
        if (json_integer_value(json_object_get(json_object_get(e, "settings"), "misfire")) > 0) {
            assert_true(!strcmp(v, "PASS") || !strcmp(v, "FAIL"));
            v = !strcmp(v, "PASS") ? "within allowable" : "exceeds allowable";
            nmis++;
        }
        if (!strstr(ln, v)) print_error("row of %s lacks its verdict %s: %s\n", id, v, ln);
        assert_non_null(strstr(ln, v));
        /* a transient is judged by damage: its ratio labelled beside the verdict, no stress MS
         * (the smoke transient's cycles do no damage: margin +inf, ratio 0) */
        if (!strcmp(json_string_value(json_object_get(json_object_get(e, "settings"), "kind")),
                    "transient")) {
            int found = 0;
            for (const char *q = r; q && !found; q = row_of(q + 1, id)) {
                /* the results table's row: its verdict wraps and the DRAFT watermark splits
                 * lines, so the row spans several text lines */
                const char *end = q;
                for (int k = 0; k < 6 && end && *end; k++)
                    end = strchr(end + 1, '\n');
                char *l2 = g_strndup(q, end ? (size_t)(end - q) : strlen(q));
                if (strstr(l2, "transient") && strstr(l2, "(damage") && strstr(l2, "0.000)"))
                    found = 1, assert_null(strstr(l2, "+∞"));
                g_free(l2);
            }
            assert_true(found);
        }
        g_free(ln);
    }
    /* the smoke matrix's one misfire case (6 in, 3000 rev/min) is out of the PASS/FAIL tally */
    assert_int_equal(nmis, 1);
    assert_contains(text, "6 cases: 4 PASS, 0 FAIL with every cylinder firing, 0 FAILED-TO-RUN, 1 "
                          "UNREACHABLE.");
    assert_contains(text, "not in the PASS/FAIL tally): 1 within the allowable");
    /* the coverage rule: no certification propeller, the 6 in cases reach 5000 < 6050 rev/min */
    assert_contains(text, "No certification propeller is declared; the steady cases reach");
    assert_contains(text, "rev/min is not covered above that speed.");
    json_array_foreach(json_object_get(m, "inputs"), i, e)
        assert_contains(text, json_string_value(json_object_get(e, "sha256")));
    assert_contains(text, "Campbell");
    /* the engine file's notes on single values, after the table that shows them (the text
     * flattened: a paragraph's lines joined) */
    {
        char *flat = g_strdup(text);
        for (char *q = flat; *q; q++)
            if (*q == '\n' || *q == '\f') *q = ' ';
        assert_contains(flat, "(the engine file's notes): The paper's slave-rod inertias");
        assert_contains(flat, "(the engine file's notes): Calibrated: the rotating parts");
        g_free(flat);
    }
    assert_contains(text, "UNREACHABLE");
    assert_contains(text, "Restricted speed ranges: none.");
    /* smoke.yaml attaches one synthetic capture: its section names it and says it is synthetic */
    assert_contains(text, "saito450-p6-2760rpm-synthetic");
    assert_contains(text, "synthetic");
    assert_contains(text, "target 5000 rev/min is above what full throttle reaches");
    json_decref(m);
    free(text);
    g_free(pdf);
}


/* ---- the front matter: document control, contents, references, nomenclature -------------- */

/* every level-1 entry "N  Title ... P" of the contents page (layout text of page ci) names a page P
 * that shows the heading "N  Title"; returns the number of entries checked */
static int check_contents(char **pages, int npages, int ci)
{
    GRegex *entry = g_regex_new("^[ \\t]*(\\d+)[ \\t]{2,}(\\S.*?\\S)[ \\t]{2,}(\\d+)[ \\t]*$",
                                G_REGEX_MULTILINE, 0, NULL);
    GMatchInfo *mi = NULL;
    int n = 0;
    g_regex_match(entry, pages[ci], 0, &mi);
    while (g_match_info_matches(mi)) {
        char *num = g_match_info_fetch(mi, 1), *title = g_match_info_fetch(mi, 2),
             *pg = g_match_info_fetch(mi, 3);
        int p = atoi(pg);
        assert_true(p >= 1 && p <= npages);
        char *esc = g_regex_escape_string(title, -1);
        char *pat = g_strdup_printf("^[ \\t]*%s[ \\t]+%s[ \\t]*$", num, esc);
        g_free(esc);
        int found = g_regex_match_simple(pat, pages[p - 1], G_REGEX_MULTILINE, 0);
        if (!found) print_error("contents: '%s %s' on page %d, not found there\n", num, title, p);
        assert_true(found);
        n++;
        g_free(pat);
        g_free(num);
        g_free(title);
        g_free(pg);
        g_match_info_next(mi, NULL);
    }
    g_match_info_free(mi);
    g_regex_unref(entry);
    return n;
}

static void test_front_matter(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "front.pdf");
    free(report(store, REG, pdf, 0));
    char *text = tvt_pdf_text(pdf);
    char **pages = g_strsplit(text, "\f", -1);
    int np = tvt_pdf_pages(pdf), ci = -1;
    /* the smoke matrix has no document data: a draft, on the title page and every page */
    assert_contains(pages[0], "DRAFT");
    assert_contains(pages[0], "DRAFT — the survey matrix");
    for (int i = 1; i < np; i++) assert_contains(pages[i], "DRAFT");
    assert_contains(text, "Approval of this dossier");
    assert_contains(text, "not signed");
    for (int i = 0; i < np && ci < 0; i++)
        if (strstr(pages[i], "Contents\n") && strstr(pages[i], "Nomenclature")) ci = i;
    assert_true(ci > 0);
    assert_true(check_contents(pages, np, ci) >= 10);
    assert_contains(text, "List of figures");
    assert_contains(text, "Journal of Sound and Vibration 319 (2009) 491");
    assert_contains(text, "Peterson Chart 2.84"); /* the matrix's K_t source, as it states it */
    assert_contains(text, "margin of safety");
    /* the executive summary and the compliance matrix, one row per paragraph */
    assert_contains(text, "Executive summary");
    assert_contains(text, "Open items.");
    assert_contains(text, "Compliance matrix");
    const char *paras[] = {"33.43(a)", "33.43(b)", "33.43(c)", "33.43(d)", "CS-E 340"};
    for (int i = 0; i < 5; i++) assert_contains(text, paras[i]);
    /* the mass-elastic data in SI: segment 1 of the reference crankshaft, R 10 mm, L 13 mm,
     * G 80 GPa: k = G·πR⁴/2 / L = 80e9 · π · 1e-8 / 2 / 0.013 = 96664 N·m/rad */
    assert_contains(text, "Equivalent system of the analysis");
    assert_contains(text, "The equivalent system in side view");
    assert_contains(text, "96664");
    assert_contains(text, "Natural frequencies and mode shapes");
    /* the excitation per order, and the orders above the model's series stated with numbers */
    assert_contains(text, "Excitation per engine order");
    assert_contains(text, "Orders above 20.");
    assert_contains(text, "1½ (major)");
    /* the critical speeds ranked by their frequency-domain amplitude */
    assert_contains(text, "ranked by severity");
    g_strfreev(pages);
    free(text);

    /* the same results with a signed, issued document section: no draft mark, the sign-off, the
     * report number and the date of issue from the matrix.  The variant matrix sits beside links
     * to the engine and capture folders so that its relative paths resolve; run into a copy of
     * the store, every case is cached. */
    char *dir = path_in(tmp, "issued"), *mdir = path_in(dir, "matrices");
    g_mkdir_with_parents(mdir, 0755);
    char *cwd = g_get_current_dir();
    const char *links[] = {"engines", "measurements"};
    for (int i = 0; i < 2; i++) {
        char *to = g_build_filename(cwd, "cases", links[i], NULL), *at = path_in(dir, links[i]);
        assert_int_equal(symlink(to, at), 0);
        g_free(to);
        g_free(at);
    }
    char *m = tvt_variant(SMOKE, mdir, "smoke.yaml", "engine: ../engines/saito450.yaml\n",
                          "engine: ../engines/saito450.yaml\n"
                          "document:\n"
                          "  applicant: Example Engines Ltd\n"
                          "  report_number: TVC-TEST-001\n"
                          "  status: issued\n"
                          "  date: 2026-12-18\n"
                          "  prepared: {name: A. Analyst, date: 2026-12-10}\n"
                          "  checked: {name: B. Checker, date: 2026-12-12}\n"
                          "  approved: {name: C. Approver, role: Chief engineer, date: 2026-12-17}\n"
                          "  revisions:\n"
                          "    - {revision: A, date: 2026-12-18, description: First issue}\n"
                          "  distribution: [Authority]\n"
                          "  open_items: [\"torque table < measured & unconfirmed\"]\n");
    char *st = path_in(dir, "store");
    copy_tree(store, st);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", m, "--out", st, "-q", NULL);
    if (rc) print_error("run: %d\n%s%s", rc, out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    char *pdf2 = path_in(dir, "issued.pdf");
    free(report(st, REG, pdf2, 0));
    keep(pdf2, "smoke-issued.pdf");
    text = tvt_pdf_text(pdf2);
    assert_null(strstr(text, "DRAFT"));
    assert_contains(text, "TVC-TEST-001");
    assert_contains(text, "Example Engines Ltd");
    assert_contains(text, "C. Approver");
    assert_contains(text, "Chief engineer");
    assert_contains(text, "2026-12-18 (the date of issue in the survey matrix's document data)");
    assert_contains(text, "First issue");
    assert_null(strstr(text, "not signed"));
    /* the applicant's open item among the executive summary's, verbatim (markup characters too) */
    assert_contains(text, "Stated by the applicant: torque table < measured & unconfirmed");
    free(text);
    g_free(pdf2);
    g_free(st);
    g_free(m);
    g_free(cwd);
    g_free(mdir);
    g_free(dir);
    g_free(pdf);
}

/* ---- templates by name, from any directory ------------------------------------------------ */

static void test_template_by_name(void **state)
{
    (void)state;
    /* from a directory with no templates/: found next to the binary (build/../templates) */
    char *abs_store = g_canonicalize_filename(store, NULL);
    char *exe = g_canonicalize_filename(tvt_tvcert(), NULL);
    char *cmd = g_strdup_printf("cd '%s' && exec '%s' report '%s' -t summary -o by-name.pdf", tmp,
                                exe, abs_store);
    char *argv[] = {"/bin/sh", "-c", cmd, NULL};
    char *out = NULL, *err = NULL;
    int rc = tvt_run_argv(&out, &err, argv);
    if (rc) print_error("%s\n%s%s", cmd, out, err);
    assert_int_equal(rc, 0);
    char *pdf = path_in(tmp, "by-name.pdf");
    assert_true(g_file_test(pdf, G_FILE_TEST_IS_REGULAR));
    free(out);
    free(err);
    g_free(cmd);
    /* an unknown name: exit 2, with the places looked in */
    cmd = g_strdup_printf("cd '%s' && exec '%s' report '%s' -t nosuch -o x.pdf", tmp, exe,
                          abs_store);
    argv[2] = cmd;
    rc = tvt_run_argv(&out, &err, argv);
    assert_int_equal(rc, 2);
    assert_contains(err, "template nosuch not found (looked for it in: templates/nosuch.yaml");
    free(out);
    free(err);
    g_free(cmd);
    g_free(pdf);
    g_free(exe);
    g_free(abs_store);
}

/* ---- every figure alone (tvcert report --figures DIR) ----------------------------------------- */

static void test_figures_alone(void **state)
{
    (void)state;
    char *dir = path_in(tmp, "figures"), *pdf = path_in(tmp, "fig.pdf"), *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "report", store, "-o", pdf, "--figures", dir, NULL);
    if (rc) print_error("%s%s", out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    /* one SVG and one PNG per figure (per panel of a row) of the PDF, listed with its caption */
    char *idx = path_in(dir, "figures.txt"), *list = tvt_read_file(idx), *text = tvt_pdf_text(pdf);
    assert_non_null(list);
    char **lines = g_strsplit(list, "\n", -1);
    int n = 0, maxfig = 0;
    for (char **l = lines; *l && **l; l++, n++) {
        char svg[64], png[64];
        int fig = 0;
        assert_int_equal(sscanf(*l, "%63s %63s\tFigure %d:", svg, png, &fig), 3);
        if (fig > maxfig) maxfig = fig;
        char *ps = path_in(dir, svg), *pp = path_in(dir, png), *head = tvt_read_file(ps);
        assert_non_null(head);
        assert_true(g_str_has_prefix(head, "<?xml"));
        assert_true(g_file_test(pp, G_FILE_TEST_IS_REGULAR));
        free(head);
        g_free(ps);
        g_free(pp);
    }
    char want[32];
    snprintf(want, sizeof want, "Figure %d:", maxfig);
    assert_contains(text, want);
    snprintf(want, sizeof want, "Figure %d:", maxfig + 1);
    assert_null(strstr(text, want));
    assert_true(n >= maxfig);
    g_strfreev(lines);
    free(list);
    free(text);
    g_free(idx);
    /* never into the store it reads */
    char *inside = path_in(store, "cases");
    rc = tvt_run_tvcert(&out, &err, "report", store, "-o", pdf, "--figures", inside, NULL);
    assert_int_equal(rc, 2);
    assert_contains(err, "inside the result store");
    free(out);
    free(err);
    g_free(inside);
    g_free(dir);
    g_free(pdf);
}

/* ---- the survey's tables as RFC 4180 CSV (tvcert export --tables) -------------------------- */

/* the records of an RFC 4180 text (CRLF rows, quoted fields with doubled quotes): each a NULL-
 * terminated field vector; the test fails on a bare LF or an unterminated quote */
static GPtrArray *csv_parse(const char *t)
{
    GPtrArray *rows = g_ptr_array_new_with_free_func((GDestroyNotify)g_strfreev);
    GPtrArray *f = g_ptr_array_new();
    GString *cur = g_string_new(NULL);
    const char *p = t;
    while (*p) {
        if (*p == '"' && cur->len == 0) {
            for (p++; !(*p == '"' && p[1] != '"'); p++) {
                assert_true(*p != '\0');
                if (*p == '"') p++;
                g_string_append_c(cur, *p);
            }
            p++;
            continue;
        }
        if (*p == ',' || *p == '\r') {
            g_ptr_array_add(f, g_strdup(cur->str));
            g_string_truncate(cur, 0);
            if (*p == '\r') {
                assert_int_equal(p[1], '\n');
                g_ptr_array_add(f, NULL);
                g_ptr_array_add(rows, g_ptr_array_free(f, FALSE));
                f = g_ptr_array_new();
                p++;
            }
            p++;
            continue;
        }
        assert_true(*p != '\n'); /* a bare LF: not RFC 4180 */
        g_string_append_c(cur, *p++);
    }
    assert_int_equal(cur->len, 0); /* the last row ends with CRLF */
    g_ptr_array_free(f, TRUE);
    g_string_free(cur, TRUE);
    return rows;
}

static void test_export_tables(void **state)
{
    (void)state;
    char *dir = path_in(tmp, "tables"), *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "export", store, "--tables", "--out", dir, NULL);
    if (rc) print_error("%s%s", out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    const char *files[] = {"cases.csv", "orders.csv", "critical_speeds.csv",
                           "natural_frequencies.csv", "rated_points.csv", "restricted_ranges.csv"};
    json_t *m = load(store, "manifest.json");
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        char *p = path_in(dir, files[k]), *text = tvt_read_file(p);
        assert_non_null(text);
        GPtrArray *rows = csv_parse(text);
        assert_true(rows->len >= 1);
        guint nf = g_strv_length(rows->pdata[0]);
        for (guint i = 1; i < rows->len; i++) assert_int_equal(g_strv_length(rows->pdata[i]), nf);
        if (k == 0) {
            /* one row per case, the verdicts and reasons as in the manifest (a reason with a
             * comma comes back whole through its quotes) */
            assert_int_equal(rows->len - 1, json_array_size(json_object_get(m, "cases")));
            int unr = 0;
            json_t *cs = json_object_get(m, "cases");
            for (guint i = 1; i < rows->len; i++) {
                char **r = rows->pdata[i];
                json_t *e = json_array_get(cs, i - 1);
                assert_string_equal(r[0], json_string_value(json_object_get(e, "id")));
                if (strcmp(r[10], "unreachable")) continue;
                unr++;
                assert_string_equal(r[16], json_string_value(json_object_get(e, "reason")));
            }
            assert_true(unr >= 1);
        }
        g_ptr_array_free(rows, TRUE);
        free(text);
        g_free(p);
    }
    json_decref(m);
    /* a field with a comma, a quote and a line end comes back whole (a copy of the store with
     * such a reason written into its manifest) */
    char *st2 = path_in(tmp, "tables-store"), *dir2 = path_in(tmp, "tables2");
    copy_tree(store, st2);
    json_t *m2 = load(st2, "manifest.json"), *e;
    size_t i;
    const char *odd = "a, \"b\"\r\nc";
    int idx = -1;
    json_array_foreach(json_object_get(m2, "cases"), i, e)
    {
        if (idx < 0 && json_object_get(e, "reason") && json_is_string(json_object_get(e, "reason"))) {
            json_object_set_new(e, "reason", json_string(odd));
            idx = (int)i;
        }
    }
    assert_true(idx >= 0);
    save(st2, "manifest.json", m2);
    json_decref(m2);
    rc = tvt_run_tvcert(&out, &err, "export", st2, "--tables", "--out", dir2, NULL);
    if (rc) print_error("%s%s", out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    char *p2 = path_in(dir2, "cases.csv"), *t2 = tvt_read_file(p2);
    GPtrArray *rows = csv_parse(t2);
    assert_string_equal(((char **)rows->pdata[idx + 1])[16], odd);
    g_ptr_array_free(rows, TRUE);
    free(t2);
    g_free(p2);
    g_free(st2);
    g_free(dir2);
    g_free(dir);
}

/* ---- byte for byte ------------------------------------------------------------------------- */

static void test_reproducible(void **state)
{
    (void)state;
    char *a = path_in(tmp, "a.pdf"), *b = path_in(tmp, "b.pdf");
    free(report(store, REG, a, 0));
    free(report(store, REG, b, 0));
    gchar *x = NULL, *y = NULL;
    gsize nx = 0, ny = 0;
    assert_true(g_file_get_contents(a, &x, &nx, NULL));
    assert_true(g_file_get_contents(b, &y, &ny, NULL));
    assert_int_equal(nx, ny);
    assert_memory_equal(x, y, nx);
    g_free(x);
    g_free(y);
    /* SOURCE_DATE_EPOCH sets the date of issue (and still gives identical bytes) */
    g_setenv("SOURCE_DATE_EPOCH", "1700000000", TRUE);
    free(report(store, REG, a, 0));
    free(report(store, REG, b, 0));
    g_unsetenv("SOURCE_DATE_EPOCH");
    assert_true(g_file_get_contents(a, &x, &nx, NULL));
    assert_true(g_file_get_contents(b, &y, &ny, NULL));
    assert_int_equal(nx, ny);
    assert_memory_equal(x, y, nx);
    g_free(x);
    g_free(y);
    char *text = tvt_pdf_text(a);
    assert_contains(text, "2023-11-14 (SOURCE_DATE_EPOCH)");
    free(text);
    g_free(a);
    g_free(b);
}

/* ---- a case that failed to run ------------------------------------------------------------ */

static void test_failed_case(void **state)
{
    (void)state;
    char *copy = path_in(tmp, "crashed");
    copy_tree(store, copy);
    char *res = g_build_filename(copy, "cases", "p6-n5000", "result.json", NULL);
    assert_int_equal(g_unlink(res), 0);
    g_free(res);
    /* the worker of that case aborts: the batch records it failed with the reason */
    g_setenv("TVCERT_FAULT_CRASH", "p6-n5000", TRUE);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", SMOKE, "--out", copy, "-q", NULL);
    g_unsetenv("TVCERT_FAULT_CRASH");
    assert_int_equal(rc, 3); /* a case failed to run: the survey is incomplete */
    free(out);
    free(err);
    json_t *m = load(copy, "manifest.json"), *e;
    size_t i;
    const char *reason = NULL;
    json_array_foreach(json_object_get(m, "cases"), i,
                       e) if (!strcmp(json_string_value(json_object_get(e, "id")), "p6-n5000"))
        reason = json_string_value(json_object_get(e, "reason"));
    assert_non_null(reason);
    char *pdf = path_in(tmp, "crashed.pdf");
    free(report(copy, REG, pdf, 0));
    keep(pdf, "smoke-crashed.pdf");
    char *text = tvt_pdf_text(pdf);
    const char *r = row_of(text, "p6-n5000");
    assert_non_null(r);
    char *ln = line_at(r);
    assert_contains(ln, "FAILED-TO-RUN");
    g_free(ln);
    /* the reason in the notes (pdftotext may break a long reason over lines: its first words) */
    char head[40];
    snprintf(head, sizeof head, "%.30s", reason);
    assert_contains(text, head);
    assert_contains(text, "The survey is incomplete");
    assert_contains(text, "cannot be assessed");
    free(text);
    json_decref(m);
    g_free(pdf);
    g_free(copy);
}

/* ---- templates ------------------------------------------------------------------------------ */

static void expect_error(const char *text, const char *want)
{
    tpl_template *t = NULL;
    tv_err err = {0};
    int rc = tpl_load_string(&t, "bad.yaml", text, &err);
    assert_int_equal(rc, TV_EINPUT);
    assert_null(t);
    assert_contains(err.msg, want);
}

#define HEAD "tvcert: template/1\ntitle: \"T {engine.name}\"\nreport_number: \"N-{matrix.name}\"\n"

static void test_template_errors(void **state)
{
    (void)state;
    /* an unknown key, with a hint */
    expect_error(HEAD "sections:\n  - title: A\n    blokcs: [campbell]\n",
                 "bad.yaml:6:5: sections[0].blokcs: unknown key (did you mean 'blocks'?)");
    /* an unknown placeholder, at the column of its brace, with a hint */
    expect_error(
        HEAD "sections:\n  - title: A\n    text: |\n      first line\n      the {engine.nmae} x\n",
        "bad.yaml:8:11: sections[0].text: unknown placeholder {engine.nmae} (did you mean "
        "{engine.name}?)");
    expect_error("tvcert: template/1\ntitle: \"Survey {foo.bar}\"\nreport_number: x\nsections: "
                 "[{title: A}]\n",
                 "bad.yaml:2:16: title: unknown placeholder {foo.bar}");
    /* unknown block, block options of the wrong type, a bad case kind */
    expect_error(
        HEAD "sections:\n  - title: A\n    blocks: [campbel]\n",
        "bad.yaml:6:14: sections[0].blocks[0]: unknown block 'campbel' (did you mean 'campbell'?)");
    expect_error(HEAD "sections:\n  - title: A\n    level: deep\n",
                 "bad.yaml:6:12: sections[0].level");
    expect_error(HEAD
                 "sections:\n  - title: A\n    blocks:\n      - case-pages: {kinds: [sweep]}\n",
                 "sections[0].blocks[0].case-pages.kinds[0]: must be one of speed_sweep");
    expect_error(HEAD "sections:\n  - title: A\n    blocks:\n      - campbell: {colour: red}\n",
                 "sections[0].blocks[0].campbell.colour: unknown key");
    expect_error(HEAD "sections:\n  - title: A\n    text: \"a { brace\"\n",
                 "'{' without a closing '}'");
    /* YAML syntax */
    expect_error(HEAD "sections:\n  - title: [A\n", "bad.yaml:");
    /* every problem at once */
    tpl_template *t = NULL;
    tv_err err = {0};
    assert_int_equal(
        tpl_load_string(&t, "bad.yaml",
                        "tvcert: template/1\ntitle: \"{x.y}\"\nreport_number: \"{z}\"\n"
                        "sectoins: []\n",
                        &err),
        TV_EINPUT);
    assert_contains(err.msg, "{x.y}");
    assert_contains(err.msg, "{z}");
    assert_contains(err.msg, "sectoins: unknown key");
    assert_contains(err.msg, "sections: missing required key");
    /* the CLI: exit 2 with the message */
    char *bad = tvt_write_file(tmp, "bad.yaml", HEAD "sections:\n  - title: \"{summary.fial}\"\n");
    char *pdf = path_in(tmp, "never.pdf");
    char *e2 = report(store, bad, pdf, 2);
    char want[512];
    snprintf(want, sizeof want,
             "%s:5:13: sections[0].title: unknown placeholder {summary.fial} (did you "
             "mean {summary.fail}?)",
             bad);
    assert_contains(e2, want);
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    free(e2);
    free(bad);
    g_free(pdf);
    /* the shipped templates load; every documented key is known */
    assert_int_equal(tpl_load(&t, REG, &err), 0);
    tpl_free(t);
    assert_int_equal(tpl_load(&t, "templates/summary.yaml", &err), 0);
    tpl_free(t);
    const tpl_key *keys;
    int nk = tpl_keys(&dos_registry, &keys);
    assert_true(nk > 40);
    for (int i = 0; i < nk; i++)
        assert_true(tpl_key_known(&dos_registry, keys[i].name));
}

/* the loader against a registry of its own: no dossier or diff in sight (template.h) */
typedef struct toy_opt {
    int all, count, mode, flag;
    double scale;
    unsigned tags;
    char **names;
} toy_opt;

static void toy_render(struct rpt *R, const tpl_block *b, void *ctx)
{
    (void)R, (void)b, (void)ctx;
}

static const char *const TOY_MODES[] = {"fast", "exact", NULL};
static const char *const TOY_TAGS[] = {"red", "green", "blue", NULL};
static const tpl_opt TOY_OPTS[] = {
    {"all", TPL_OPT_WORD, offsetof(toy_opt, all), 0, 0, 0, NULL, NULL},
    {"count", TPL_OPT_INT, offsetof(toy_opt, count), 3, 1, 5, NULL, NULL},
    {"scale", TPL_OPT_DOUBLE, offsetof(toy_opt, scale), 2.385, 0.5, 9.5, NULL, NULL},
    {"mode", TPL_OPT_ENUM, offsetof(toy_opt, mode), 1, 0, 0, TOY_MODES, NULL},
    {"flag", TPL_OPT_BOOL, offsetof(toy_opt, flag), 1, 0, 0, NULL, NULL},
    {"tags", TPL_OPT_ENUM_SET, offsetof(toy_opt, tags), 0, 0, 0, TOY_TAGS, "tag"},
    {"names", TPL_OPT_TEXTS, offsetof(toy_opt, names), 0, 0, 0, NULL, "name"},
    {NULL}};
static const tpl_block_spec TOY_BLOCKS[] = {{"draw", toy_render, TOY_OPTS, NULL},
                                            {"plain", toy_render, NULL, NULL}};
static const tpl_key TOY_KEYS[] = {{"x.y", "a key"}, {"side.zeta.q", "a prefixed key"}};
static const tpl_block_spec OTHER_BLOCKS[] = {{"sketch", toy_render, NULL, "draw"}};
static const tpl_key OTHER_KEYS[] = {{"zeta.q", "a key of the other kind"}};
static const tpl_registry TOY = {"toy", TOY_BLOCKS, 2, TOY_KEYS, 2, sizeof(toy_opt),
                                 "it is the other kind's", "side.", "the toy test"};
static const tpl_registry OTHER = {"other", OTHER_BLOCKS, 1, OTHER_KEYS, 1, 0,
                                   "it draws something else", NULL, "the other test"};

static void test_template_registry(void **state)
{
    (void)state;
    const tpl_registry *const regs[] = {&TOY, &OTHER, NULL};
    tpl_template *t = NULL;
    tv_err err = {0};
    const char *head = "tvcert: template/1\ntitle: \"{x.y}\"\nreport_number: N\nsections:\n";
    char *y = g_strconcat(head, "  - title: A\n    blocks:\n      - draw\n      - draw: all\n"
                          "      - draw: {count: 5, scale: 0.75, mode: fast, flag: false,\n"
                          "               tags: [blue, red], names: [p, q]}\n      - plain\n",
                          NULL);
    assert_int_equal(tpl_read_string(&t, "toy.yaml", y, regs, &err), 0);
    assert_ptr_equal(t->reg, &TOY);
    assert_int_equal(t->kind, 0);
    assert_int_equal(t->sec[0].nblocks, 4);
    const toy_opt *o = t->sec[0].blocks[0].opts; /* no options: the defaults and the word */
    assert_int_equal(o->all, 1);
    assert_int_equal(o->count, 3);
    assert_true(fabs(o->scale - 2.385) < 1e-12);
    assert_int_equal(o->mode, 1);
    assert_int_equal(o->flag, 1);
    assert_int_equal(o->tags, 0);
    assert_null(o->names);
    o = t->sec[0].blocks[1].opts;
    assert_int_equal(o->all, 1);
    o = t->sec[0].blocks[2].opts;
    assert_int_equal(o->all, 0);
    assert_int_equal(o->count, 5);
    assert_true(fabs(o->scale - 0.75) < 1e-12);
    assert_int_equal(o->mode, 0);
    assert_int_equal(o->flag, 0);
    assert_int_equal(o->tags, 5u); /* red (bit 0) and blue (bit 2) */
    assert_string_equal(o->names[0], "p");
    assert_string_equal(o->names[1], "q");
    assert_null(o->names[2]);
    assert_ptr_equal(t->sec[0].blocks[3].spec, &TOY_BLOCKS[1]);
    tpl_free(t);
    g_free(y);
    /* every message at its position, against the registries only */
    y = g_strconcat(head, "  - title: \"{zeta.q} {x.z}\"\n    blocks:\n      - drwa\n"
                    "      - plain: {a: 1}\n",
                    NULL);
    assert_int_equal(tpl_read_string(&t, "toy.yaml", y, regs, &err), TV_EINPUT);
    assert_null(t);
    assert_contains(err.msg, "toy.yaml:5:13: sections[0].title: unknown placeholder {zeta.q} in a "
                             "toy template ({zeta.q} is a other placeholder) (did you mean "
                             "{side.zeta.q}?)");
    assert_contains(err.msg, "toy.yaml:5:22: sections[0].title: unknown placeholder {x.z} (did you "
                             "mean {x.y}?)");
    assert_contains(err.msg, "toy.yaml:7:9: sections[0].blocks[0]: unknown block 'drwa' (did you "
                             "mean 'draw'?)");
    assert_contains(err.msg, "sections[0].blocks[1].plain.a: unknown key");
    g_free(y);
    err = (tv_err){0};
    y = g_strconcat(head, "  - title: A\n    blocks:\n      - sketch\n      - draw: some\n"
                    "      - draw: {count: 6, tags: [pink], names: p}\n",
                    NULL);
    assert_int_equal(tpl_read_string(&t, "toy.yaml", y, regs, &err), TV_EINPUT);
    assert_contains(err.msg, "sections[0].blocks[0]: block 'sketch' is a other block: it cannot be "
                             "used in a toy template (it draws something else) (did you mean "
                             "'draw'?)");
    assert_contains(err.msg, "sections[0].blocks[1].draw: must be 'all' or a mapping {count, "
                             "scale, mode, flag, tags, names} (got 'some')");
    assert_contains(err.msg, "sections[0].blocks[2].draw.count: must be between 1 and 5 (got 6)");
    assert_contains(err.msg, "sections[0].blocks[2].draw.tags[0]: must be one of red, green, blue "
                             "(got 'pink')");
    assert_contains(err.msg, "sections[0].blocks[2].draw.names: must be a list of names");
    g_free(y);
    /* kind: selects the registry */
    y = g_strconcat("tvcert: template/1\nkind: other\ntitle: \"{zeta.q}\"\nreport_number: N\n"
                    "sections: [{title: A, blocks: [sketch]}]\n",
                    NULL);
    assert_int_equal(tpl_read_string(&t, "other.yaml", y, regs, &err), 0);
    assert_ptr_equal(t->reg, &OTHER);
    assert_int_equal(t->kind, 1);
    tpl_free(t);
    g_free(y);
}

static const char *lk(const char *key, void *ctx)
{
    (void)ctx;
    return !strcmp(key, "a.b") ? "2.385" : NULL;
}

static void test_template_expand(void **state)
{
    (void)state;
    char *out = NULL;
    tv_err err = {0};
    assert_int_equal(tpl_expand("x {a.b} {{literal}} }} y", lk, NULL, "t", &out, &err), 0);
    assert_string_equal(out, "x 2.385 {literal} } y");
    g_free(out);
    assert_int_equal(tpl_expand("{c.d}", lk, NULL, "t", &out, &err), TV_EINPUT);
    assert_contains(err.msg, "placeholder {c.d} has no value");
}

static void test_summary_template(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "summary.pdf");
    free(report(store, "templates/summary.yaml", pdf, 0));
    keep(pdf, "smoke-summary.pdf");
    int pages = tvt_pdf_pages(pdf);
    assert_true(pages >= 2 && pages <= 6);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "Torsional vibration survey summary");
    assert_contains(text, "Finding");
    assert_contains(text, "1 UNREACHABLE"); /* counted, not listed: no case FAILS */
    assert_contains(text, "none FAILS");
    assert_null(strstr(text, "Appendix"));
    free(text);
    g_free(pdf);
}

/* ---- rigid twin and a synthetic measurement, added by hand -------------------------------- */

static json_t *array_scaled(const json_t *a, double k, double phase)
{
    json_t *o = json_array();
    size_t i;
    json_t *e;
    json_array_foreach((json_t *)a, i, e) json_array_append_new(
        o, json_real(json_number_value(e) * k * (1 + 0.05 * sin(0.3 * (double)i + phase))));
    return o;
}

static void test_overlay_and_measurements(void **state)
{
    (void)state;
    char *copy = path_in(tmp, "extended");
    copy_tree(store, copy);
    /* the rigid model of p6-n3000, as a per-case model override would record it */
    char *dir = g_build_filename(copy, "cases", "p6-n3000-rigid", NULL);
    char *out = NULL, *err = NULL;
    int rc =
        tvt_run_tvcert(&out, &err, "simulate", "cases/engines/saito450.yaml", "--pitch", "6",
                       "--rpm", "3000", "--model", "rigid", "--cycles", "2", "--out", dir, NULL);
    if (rc) print_error("simulate: %s%s", out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    json_t *m = load(copy, "manifest.json"), *cases = json_object_get(m, "cases"), *e, *twin = NULL;
    size_t i;
    json_array_foreach(cases, i, e) if (!strcmp(json_string_value(json_object_get(e, "id")),
                                                "p6-n3000")) twin = json_deep_copy(e);
    assert_non_null(twin);
    json_t *rr = load(dir, "result.json");
    json_object_set_new(twin, "id", json_string("p6-n3000-rigid"));
    json_t *st = json_object_get(twin, "settings");
    json_object_set_new(st, "model", json_string("rigid"));
    json_object_del(st, "modes");
    json_object_set_new(st, "group", json_string("extra"));
    json_object_set(twin, "mean_rpm", json_object_get(rr, "mean_rpm"));
    /* the store's result of a case names it (the reader checks id and hash against the manifest) */
    json_object_set_new(rr, "id", json_string("p6-n3000-rigid"));
    json_object_set(rr, "hash", json_object_get(twin, "hash"));
    save(copy, "cases/p6-n3000-rigid/result.json", rr);
    json_array_append_new(cases, twin);
    /* a synthetic capture correlated with p6-n3000 */
    json_t *r = load(copy, "cases/p6-n3000/result.json");
    json_t *cyc = json_object_get(r, "cycle");
    json_t *ords = json_object_get(r, "orders");
    json_t *so = json_array(), *sm = json_array(), *ss = json_array(), *tab = json_array();
    json_array_foreach(ords, i, e)
    {
        double o = json_number_value(json_object_get(e, "order"));
        double v = json_number_value(json_object_get(e, "rms_rad_s"));
        if (o > 16) break;
        json_array_append_new(so, json_real(o));
        json_array_append_new(ss, json_real(v));
        json_array_append_new(sm, json_real(v * (1.1 + 0.1 * sin(o))));
        if (o == 1 || o == 1.5 || o == 2 || o == 3)
            json_array_append_new(tab,
                                  json_pack("{s:f, s:f, s:f, s:f}", "order", o,
                                            "measured_rms_rad_s", v * (1.1 + 0.1 * sin(o)),
                                            "simulated_rms_rad_s", v, "ratio", 1.1 + 0.1 * sin(o)));
    }
    /* the measurement file as the run writes it (results.h): the encoder's numbers, the
     * correlation with the case */
    json_t *mres = json_pack(
        "{s:s, s:s, s:s, s:s, s:b, s:s, s:n, s:n, "
        "s:{s:f, s:i, s:f, s:f, s:[]}, "
        "s:{s:o, s:{s:O, s:o, s:O, s:f}, s:{s:o, s:o, s:o}}}",
        "capture", "cases/measurements/saito450-p6-2760rpm-synthetic.csv", "sha256",
        "5e1f0c1d2b3a49586776859a0b1c2d3e4f5061728394a5b6c7d8e9f0a1b2c3d4", "case", "p6-n3000",
        "status", "ok", "synthetic", 1, "hash", "0", "reason", "warning", "encoder", "mean_rpm",
        3001.5, "teeth", 64, "order_limit", 32.0, "display_order_limit", 16.0, "defects",
        "correlation", "orders", tab, "cycle", "crank_deg", json_object_get(cyc, "crank_deg"),
        "measured_dw_rad_s", array_scaled(json_object_get(cyc, "dw_rad_s"), 1.05, 0.7),
        "simulated_dw_rad_s", json_object_get(cyc, "dw_rad_s"), "shift_deg", 12.5, "spectra",
        "order", so, "measured", sm, "simulated", ss);
    assert_non_null(mres);
    save(copy, "measurements/saito450-p6-2760rpm-synthetic.json", mres);
    json_object_set_new(
        m, "measurements",
        json_pack("[{s:s, s:s, s:s, s:s, s:b, s:s}]", "capture",
                  "cases/measurements/saito450-p6-2760rpm-synthetic.csv", "sha256",
                  "5e1f0c1d2b3a49586776859a0b1c2d3e4f5061728394a5b6c7d8e9f0a1b2c3d4", "copy",
                  "measurements/saito450-p6-2760rpm-synthetic.csv", "case", "p6-n3000", "synthetic",
                  1, "result", "measurements/saito450-p6-2760rpm-synthetic.json"));
    save(copy, "manifest.json", m);
    /* a template with the case pages of the twins only and the measurements */
    char *tpl =
        tvt_write_file(tmp, "twins.yaml",
                       "tvcert: template/1\ntitle: Twins\nreport_number: \"R-{report.inputs_id}\"\n"
                       "sections:\n  - title: Cases\n    blocks:\n      - case-pages: {ids: "
                       "[p6-n3000, nonexistent-case]}\n"
                       "  - title: Measurements\n    blocks: [measurements, summary-table]\n");
    char *pdf = path_in(tmp, "extended.pdf");
    free(report(copy, tpl, pdf, 0));
    keep(pdf, "smoke-extended.pdf");
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "p6-n3000-rigid (rigid model)"); /* named on the flexible case's page */
    assert_contains(text, "dashed grey: rigid model of the same operating");
    /* the flexible case's page names its rigid twin as drawn: dashed grey (the rigid case has no
     * page of its own in this dossier) */
    {
        char *flat = g_strdup(text); /* phrases may wrap: lines joined by single spaces */
        char *w = flat;
        for (const char *q = flat; *q; q++) {
            char ch = *q == '\n' || *q == '\f' ? ' ' : *q;
            if (ch == ' ' && w > flat && w[-1] == ' ') continue;
            *w++ = ch;
        }
        *w = '\0';
        assert_contains(flat, "drawn dashed grey on the figures");
        g_free(flat);
    }
    assert_contains(text, "nonexistent-case, which is not in this store");
    assert_contains(text, "SYNTHETIC");
    assert_contains(text, "Ratio measured / simulated");
    assert_contains(text, "1.184"); /* order 1: 1.1 + 0.1 sin 1 */
    assert_contains(text, "5e1f0c1d2b3a49586776859a0b1c2d3e4f5061728394a5b6c7d8e9f0a1b2c3d4");
    const char *row = row_of(text, "p6-n3000-rigid");
    assert_non_null(row);
    char *ln = line_at(row);
    assert_contains(ln, "extra, rigid");
    assert_contains(ln, "PASS");
    g_free(ln);
    free(text);
    json_decref(mres);
    json_decref(r);
    json_decref(rr);
    json_decref(m);
    free(tpl);
    g_free(pdf);
    g_free(dir);
    g_free(copy);
}

/* ---- a blade-element propeller: the derived table and its torque curves -------------------- */

static void test_blade_element_store(void **state)
{
    (void)state;
    char *cwd = g_get_current_dir();
    char *mx =
        g_strdup_printf("tvcert: matrix/1\nname: bem\nengine: %s/cases/engines/saito450-bem.yaml\n"
                        "model: {kind: rigid, zeta_fundamental: 0.02, samples_per_rev: 256}\n"
                        "record_cycles: 2\n"
                        "limits: {allowable_alternating_mpa: 52.0, allowable_source: a test value, "
                        "rated_rpm: {idle: 1800, max_continuous: 5500, takeoff: 5800, source: "
                        "assumed}}\n"
                        "axes: {pitches_in: [6], speeds_rpm: [3000]}\n",
                        cwd);
    char *mxp = tvt_write_file(tmp, "bem.yaml", mx);
    char *bs = path_in(tmp, "bem");
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", mxp, "--out", bs, "-q", NULL);
    if (rc) print_error("run: %s%s", out, err);
    assert_int_equal(rc, 0);
    free(out);
    free(err);
    char *tpl =
        tvt_write_file(tmp, "prop.yaml",
                       "tvcert: template/1\ntitle: Propeller\nreport_number: P\n"
                       "sections:\n  - title: Propeller\n    blocks: [configuration-propeller, "
                       "criterion, compliance]\n");
    char *pdf = path_in(tmp, "bem.pdf");
    free(report(bs, tpl, pdf, 0));
    keep(pdf, "bem-propeller.pdf");
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "derived by the blade-element method");
    assert_contains(text, "Fit RMS / max");
    assert_contains(text, "given in the survey matrix");
    free(text);
    free(tpl);
    g_free(pdf);
    g_free(bs);
    free(mxp);
    g_free(mx);
    g_free(cwd);
}

/* ---- rendering extensions: figure rows, tick steps, figure builders ------------------------ */

static void test_figure_row_and_ticks(void **state)
{
    (void)state;
    tv_err err = {0};
    doc *d = NULL;
    doc_meta meta = {.title = "Rows", .created = 1700000000};
    assert_int_equal(doc_new(&d, &meta, &err), 0);
    double x[73], y[73];
    for (int i = 0; i < 73; i++) {
        x[i] = 10.0 * i;
        y[i] = 2.385 * sin(3 * x[i] * M_PI / 360);
    }
    fig_xy c = {.label = "curve", .x = x, .y = y, .n = 73};
    plot *p[3] = {NULL, NULL, NULL};
    assert_int_equal(fig_cycle(&p[0], &c, 1, "Left axis (rad/s)", NAN, NULL, &err), 0);
    double o[4] = {0.5, 1, 1.5, 2}, v[4] = {0.1, 0.2, 2.385, 0.05};
    fig_bars b = {"bars", o, v, 4, PLOT_AUTO};
    assert_int_equal(fig_order_spectrum(&p[1], &b, 1, "Right axis (MPa)", 1, 4, 0, &err), 0);
    assert_int_equal(doc_figure_row(d, p, 2, 60, "two panels", &err), 0);
    /* full width: the 4π cycle axis ticks every 90°; half width (above): every 360° */
    plot *full = NULL;
    assert_int_equal(fig_cycle(&full, &c, 1, "Full-width axis (rad/s)", 1.5, "limit 1.5", &err), 0);
    assert_int_equal(doc_figure(d, full, 60, "one panel", &err), 0);
    /* a row of more than DOC_ROW_MAX panels is refused (and its panels freed) */
    plot *many[DOC_ROW_MAX + 1];
    for (int i = 0; i <= DOC_ROW_MAX; i++)
        assert_int_equal(plot_new(&many[i], &err), 0);
    assert_int_equal(doc_figure_row(d, many, DOC_ROW_MAX + 1, 60, "too many", &err), TV_EINPUT);
    err = (tv_err){0};
    char *pdf = path_in(tmp, "rows.pdf");
    assert_int_equal(doc_write(d, pdf, &err), 0);
    doc_free(d);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "Left axis (rad/s)");
    assert_contains(text, "Right axis (MPa)");
    assert_contains(text, "Full-width axis (rad/s)");
    assert_contains(text, "limit 1.5");
    assert_contains(text, "630");
    free(text);
    assert_int_equal(plot_new(&p[2], &err), 0);
    assert_int_equal(plot_set_tick_step(p[2], PLOT_X, -1, &err), TV_EINPUT);
    plot_free(p[2]);
    char buf[16];
    assert_string_equal(fig_order_text(0.5, buf, sizeof buf), "½");
    assert_string_equal(fig_order_text(13.5, buf, sizeof buf), "13½");
    assert_string_equal(fig_order_text(14, buf, sizeof buf), "14");
    g_free(pdf);
}

/* every documented placeholder resolves against a real store */
static void test_every_key_resolves(void **state)
{
    (void)state;
    const tpl_key *keys;
    int nk = tpl_keys(&dos_registry, &keys);
    GString *y = g_string_new("tvcert: template/1\ntitle: K\nreport_number: N\nsections:\n"
                              "  - title: Keys\n    text: |\n");
    for (int i = 0; i < nk; i++)
        g_string_append_printf(y, "      %s = [{%s}]\n\n", keys[i].name, keys[i].name);
    tpl_template *t = NULL;
    dos_store *s = NULL;
    doc *d = NULL;
    tv_err err = {0};
    assert_int_equal(tpl_load_string(&t, "keys.yaml", y->str, &err), 0);
    assert_int_equal(dos_store_load(&s, store, &err), 0);
    dos_opts o = {.created = 1700000000, .date_source = "test"};
    int rc = dos_build(&d, s, t, &o, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    char *pdf = path_in(tmp, "keys.pdf");
    assert_int_equal(doc_write(d, pdf, &err), 0);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "engine.revision = [A]");
    assert_contains(text, "limits.survey_rpm.1 = [6050]");
    assert_contains(text, "summary.unreachable = [1]");
    assert_contains(text, "report.date = [2023-11-14]");
    assert_contains(text, "restricted.text = [none]");
    free(text);
    g_free(pdf);
    doc_free(d);
    dos_store_free(s);
    tpl_free(t);
    g_string_free(y, TRUE);
}

/* an interrupted run (a pending case) and an input copy edited after the run: both said plainly */
static void test_incomplete_and_altered_store(void **state)
{
    (void)state;
    char *copy = path_in(tmp, "altered");
    copy_tree(store, copy);
    json_t *m = load(copy, "manifest.json"), *e;
    size_t i;
    json_array_foreach(json_object_get(m, "cases"), i,
                       e) if (!strcmp(json_string_value(json_object_get(e, "id")), "p8-n3000"))
        json_object_set_new(e, "status", json_string("pending"));
    json_object_set_new(m, "complete", json_false());
    save(copy, "manifest.json", m);
    char *inp = g_build_filename(copy, "inputs", "smoke.yaml", NULL);
    char *txt = tvt_read_file(inp);
    assert_non_null(txt);
    char *edited = g_strconcat(txt, "# edited after the run\n", NULL);
    assert_true(g_file_set_contents(inp, edited, -1, NULL));
    char *pdf = path_in(tmp, "altered.pdf");
    char *err = report(copy, REG, pdf, 1);
    assert_contains(err, "incomplete");
    free(err);
    char *text = tvt_pdf_text(pdf);
    const char *r = row_of(text, "p8-n3000");
    assert_non_null(r);
    /* the row and the next text line: the DRAFT watermark's letters can split a row's text into
     * two lines (pdftotext), the verdict on the second */
    const char *e1 = strchr(r, '\n'), *e2 = e1 ? strchr(e1 + 1, '\n') : NULL;
    char *ln = g_strndup(r, e2 ? (size_t)(e2 - r) : strlen(r));
    assert_contains(ln, "PENDING");
    g_free(ln);
    assert_contains(text, "INCOMPLETE");
    assert_contains(text, "not match the SHA-256 recorded");
    assert_contains(text, "(the copy does not match: its SHA-256 is");
    free(text);
    g_free(pdf);
    g_free(edited);
    free(txt);
    g_free(inp);
    json_decref(m);
    g_free(copy);
}

static void test_not_a_store(void **state)
{
    (void)state;
    char *pdf = path_in(tmp, "none.pdf");
    char *e = report(tmp, REG, pdf, 2); /* tmp has no manifest.json */
    assert_contains(e, "manifest.json");
    free(e);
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
        cmocka_unit_test(test_regulator_dossier),
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_front_matter),
        cmocka_unit_test(test_template_by_name),
        cmocka_unit_test(test_export_tables),
        cmocka_unit_test(test_figures_alone),
        cmocka_unit_test(test_failed_case),
        cmocka_unit_test(test_template_errors),
        cmocka_unit_test(test_template_registry),
        cmocka_unit_test(test_template_expand),
        cmocka_unit_test(test_summary_template),
        cmocka_unit_test(test_overlay_and_measurements),
        cmocka_unit_test(test_blade_element_store),
        cmocka_unit_test(test_figure_row_and_ticks),
        cmocka_unit_test(test_every_key_resolves),
        cmocka_unit_test(test_incomplete_and_altered_store),
        cmocka_unit_test(test_not_a_store),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
