/* The diff document and the CSV export of engine/2 line-survey stores (issue 14 with issue 13's
 * rules; pipeline/linesurvey.h ls_diff / ls_export_tables, reports/linediffpdf.h).  Fixture: the
 * shipped in-line six, revision A and revision B (cases/engines/inline6-diesel-revB.yaml, a
 * lighter flywheel), each with its flywheel shaft renamed `cylinder 6, "rear" - flywheel` (a comma
 * and quotes, so that the CSV must quote and double them), run at two speeds (1000 and
 * 2300 rev/min: idle and the maximum-continuous / take-off speed are computed points).
 *   - export: every file parses with the strict RFC 4180 reader below (CRLF, a header, the same
 *     field count on every row, quotes only around a whole field, doubled inside) and each number
 *     equals the store's (ls_store_load) to 1e-12 relative; the renamed element appears quoted;
 *   - diff -o: page 1 holds the answer (the lowest in-range margin of every section in A and in
 *     B, rounded down to 0.001 as computed here from the stores; idle substantiated with its
 *     margin; the changed input in engineering terms "node flywheel inertia: 2.075 → 1.66
 *     kg·m²"); the Δτ caption's largest increase equals max(τB − τA) rounded up to 0.01 MPa, and
 *     the appendices hold every case and the full engine SHA-256 of both stores; the exit status
 *     is the text diff's, and a second render is the same to the byte; the verdict changes are
 *     counted both ways (PASS → FAIL and FAIL → PASS, counted here from the stores), the running
 *     head holds the report number TVD-<matrix>-A-B, Appendix A's "Changed" is not hyphenated;
 *   - a pair of different matrices gives a one-page "not comparable" PDF and exit 2; --template
 *     and export --case are refused (exit 2). */
#include "tv_test.h"

#include "linesurvey.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OLD_EL "cylinder 6 - flywheel"
#define NEW_EL "cylinder 6, \"rear\" - flywheel"

static char *tmp, *store[2];

/* the engine file with the renamed element (its CSV files copied beside it by setup) */
static char *engine_variant(const char *src, const char *name)
{
    char *text = tvt_read_file(src);
    assert_non_null(text);
    GString *s = g_string_new(text);
    assert_true(g_string_replace(s, "name: " OLD_EL ",", "name: '" NEW_EL "',", 0) == 1);
    assert_true(g_string_replace(s, ", " OLD_EL "]", ", '" NEW_EL "']", 0) == 1);
    char *p = tvt_write_file(tmp, name, s->str);
    g_string_free(s, TRUE);
    free(text);
    return p;
}

static char *matrix_variant(const char *engine, const char *name)
{
    char *text = tvt_read_file("cases/matrices/inline6-survey.yaml");
    assert_non_null(text);
    char *eng = g_strdup_printf("engine: %s", engine);
    GString *s = g_string_new(text);
    assert_true(g_string_replace(s, "engine: ../engines/inline6-diesel.yaml", eng, 1) == 1);
    assert_true(g_string_replace(s, "speeds_rpm: {from: 1000, to: 2550, step: 25}",
                                 "speeds_rpm: [1000, 2300]", 1) == 1);
    assert_true(g_string_replace(s, "element: " OLD_EL, "element: '" NEW_EL "'", 1) == 1);
    char *p = tvt_write_file(tmp, name, s->str);
    g_string_free(s, TRUE);
    g_free(eng), free(text);
    return p;
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    setenv("SOURCE_DATE_EPOCH", "1766361600", 1);
    tmp = tvt_tmpdir("linediff");
    if (!tmp) return -1;
    char *cp = g_strdup_printf("cp -r cases/engines/inline6-diesel '%s/'", tmp);
    int cprc = system(cp);
    g_free(cp);
    if (cprc) return -1;
    const char *eng[2] = {"cases/engines/inline6-diesel.yaml",
                          "cases/engines/inline6-diesel-revB.yaml"};
    for (int k = 0; k < 2; k++) {
        char en[32], mn[32], sn[32];
        snprintf(en, sizeof en, "engine-%c.yaml", 'A' + k);
        snprintf(mn, sizeof mn, "matrix-%c.yaml", 'A' + k);
        snprintf(sn, sizeof sn, "store-%c", 'A' + k);
        char *e = engine_variant(eng[k], en), *m = matrix_variant(e, mn);
        store[k] = g_build_filename(tmp, sn, NULL);
        char *out = NULL, *er = NULL;
        int rc = tvt_run_tvcert(&out, &er, "run", m, "-j", "2", "-q", "--out", store[k], NULL);
        if (rc != 0 && rc != 1) fprintf(stderr, "run %s: %d\n%s\n%s\n", m, rc, out, er);
        free(out), free(er), free(e), free(m);
        if (rc != 0 && rc != 1) return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    g_free(store[0]), g_free(store[1]);
    return 0;
}

/* ---- a strict RFC 4180 reader: rows of fields; fails the test on anything else ---- */

typedef struct csv_table {
    int nrow, ncol;
    char ***cell; /* [nrow][ncol], row 0 the header */
} csv_table;

static void csv_table_free(csv_table *t)
{
    for (int r = 0; r < t->nrow; r++)
        g_strfreev(t->cell[r]);
    g_free(t->cell);
}

static void csv_parse(const char *path, csv_table *t)
{
    char *text = tvt_read_file(path);
    if (!text) fail_msg("%s: unreadable", path);
    memset(t, 0, sizeof *t);
    GPtrArray *rows = g_ptr_array_new();
    GPtrArray *row = g_ptr_array_new();
    GString *f = g_string_new(NULL);
    const char *p = text;
    int line = 1;
    while (*p) {
        if (*p == '"') { /* a quoted field: up to the closing quote, "" a quote */
            for (p++;; p++) {
                if (!*p) fail_msg("%s:%d: unterminated quoted field", path, line);
                if (*p == '"' && p[1] == '"')
                    g_string_append_c(f, '"'), p++;
                else if (*p == '"')
                    break;
                else
                    g_string_append_c(f, *p);
            }
            p++;
            if (*p != ',' && !(p[0] == '\r' && p[1] == '\n'))
                fail_msg("%s:%d: text after a closing quote", path, line);
        } else {
            for (; *p && *p != ',' && *p != '\r' && *p != '\n'; p++) {
                if (*p == '"') fail_msg("%s:%d: a quote inside an unquoted field", path, line);
                g_string_append_c(f, *p);
            }
            if (*p == '\n' || (*p == '\r' && p[1] != '\n'))
                fail_msg("%s:%d: a line end that is not CRLF", path, line);
            if (!*p) fail_msg("%s:%d: the last row has no CRLF", path, line);
        }
        g_ptr_array_add(row, g_string_free(f, FALSE));
        f = g_string_new(NULL);
        if (*p == ',') {
            p++;
            continue;
        }
        p += 2; /* CRLF */
        g_ptr_array_add(row, NULL);
        char **cells = (char **)g_ptr_array_free(row, FALSE);
        int n = (int)g_strv_length(cells);
        if (rows->len == 0)
            t->ncol = n;
        else if (n != t->ncol)
            fail_msg("%s:%d: %d fields, the header has %d", path, line, n, t->ncol);
        g_ptr_array_add(rows, cells);
        row = g_ptr_array_new();
        line++;
    }
    g_ptr_array_free(row, TRUE);
    g_string_free(f, TRUE);
    t->nrow = (int)rows->len;
    t->cell = (char ***)g_ptr_array_free(rows, FALSE);
    free(text);
    if (t->nrow < 1) fail_msg("%s: no header", path);
}

static int col(const csv_table *t, const char *name)
{
    for (int c = 0; c < t->ncol; c++)
        if (!strcmp(t->cell[0][c], name)) return c;
    fail_msg("no column %s", name);
    return -1;
}

/* a field as a number (an empty field: NaN); '.' decimals only */
static double fnum(const csv_table *t, int r, const char *name)
{
    const char *s = t->cell[r][col(t, name)];
    if (!*s) return NAN;
    char *end = NULL;
    double v = g_ascii_strtod(s, &end);
    if (*end) fail_msg("%s: '%s' is not a number", name, s);
    return v;
}

static void same(double got, double want)
{
    if (isnan(want))
        assert_true(isnan(got));
    else
        assert_close(got, want, 1e-12, 0);
}

static void test_export(void **state)
{
    (void)state;
    ls_store *s = NULL;
    tv_err err = {0};
    assert_int_equal(ls_store_load(&s, store[0], &err), 0);
    char *dir = g_build_filename(tmp, "export-A", NULL), *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "export", store[0], "-o", dir, NULL), 0);
    free(out), free(er);
    char path[1024];
    csv_table t;
    const crit_limits *l = &s->limits;
    /* cases: per case and section */
    snprintf(path, sizeof path, "%s/cases.csv", dir);
    csv_parse(path, &t);
    assert_int_equal(t.nrow - 1, s->ncase * l->nsec);
    int seen_comma = 0;
    for (int i = 0, r = 1; i < s->ncase; i++)
        for (int k = 0; k < l->nsec; k++, r++) {
            const ls_result *c = &s->cases[i];
            assert_string_equal(t.cell[r][col(&t, "id")], c->id);
            assert_string_equal(t.cell[r][col(&t, "section")], l->sec[k].name);
            assert_string_equal(t.cell[r][col(&t, "element")],
                                s->line->e->elem[l->sec[k].segment].name);
            seen_comma += !strcmp(t.cell[r][col(&t, "element")], NEW_EL);
            same(fnum(&t, r, "rpm"), c->rpm);
            same(fnum(&t, r, "rpm_mean"), c->rpm_mean);
            same(fnum(&t, r, "vibratory_torque_nm"), c->sec_vib_nm[k]);
            same(fnum(&t, r, "mean_torque_nm"), c->sec_mean_nm[k]);
            same(fnum(&t, r, "nominal_vibratory_mpa"), c->sec_nom_vib[k]);
            same(fnum(&t, r, "nominal_mean_mpa"), c->sec_nom_mean[k]);
            same(fnum(&t, r, "notch_vibratory_mpa"), c->sec_notch_vib[k]);
            same(fnum(&t, r, "allowable_mpa"), c->a[k].allowable_mpa);
            same(fnum(&t, r, "margin"), c->a[k].margin);
            assert_string_equal(t.cell[r][col(&t, "verdict")], c->a[k].verdict);
            same(fnum(&t, r, "governing"), c->governing == k);
        }
    assert_int_equal(seen_comma, s->ncase);
    csv_table_free(&t);
    /* element torques: every element of every case */
    snprintf(path, sizeof path, "%s/element_torques.csv", dir);
    char *raw = tvt_read_file(path);
    assert_contains(raw, ",\"cylinder 6, \"\"rear\"\" - flywheel\",shaft,");
    free(raw);
    csv_parse(path, &t);
    assert_int_equal(t.nrow - 1, s->ncase * s->line->e->nelem);
    for (int i = 0, r = 1; i < s->ncase; i++)
        for (int j = 0; j < s->line->e->nelem; j++, r++) {
            const ls_elem *x = &s->cases[i].elem[j];
            assert_string_equal(t.cell[r][col(&t, "element")], s->line->e->elem[j].name);
            same(fnum(&t, r, "vibratory_torque_nm"), x->vib);
            same(fnum(&t, r, "mean_torque_nm"), x->mean);
            same(fnum(&t, r, "max_torque_nm"), x->max);
            same(fnum(&t, r, "min_torque_nm"), x->min);
            same(fnum(&t, r, "nominal_vibratory_mpa"),
                 isfinite(x->stress_per_nm) ? x->vib * x->stress_per_nm * 1e-6 : NAN);
        }
    csv_table_free(&t);
    /* orders per section */
    snprintf(path, sizeof path, "%s/orders.csv", dir);
    csv_parse(path, &t);
    int nh = s->cases[0].nharm;
    assert_true(nh > 0);
    assert_int_equal(t.nrow - 1, s->ncase * l->nsec * nh);
    for (int i = 0, r = 1; i < s->ncase; i++)
        for (int k = 0; k < l->nsec; k++)
            for (int q = 0; q < nh; q++, r++) {
                const ls_result *c = &s->cases[i];
                same(fnum(&t, r, "order"), (q + 1) * c->nu);
                same(fnum(&t, r, "torque_amplitude_nm"), c->elem[l->sec[k].segment].amp[q]);
                same(fnum(&t, r, "nominal_shear_amplitude_mpa"),
                     c->elem[l->sec[k].segment].amp[q] * l->sec[k].stress_per_nm * 1e-6);
            }
    csv_table_free(&t);
    /* natural frequencies and restricted ranges */
    snprintf(path, sizeof path, "%s/natural_frequencies.csv", dir);
    csv_parse(path, &t);
    assert_int_equal(t.nrow - 1, s->line->m.nmodes);
    for (int m = 0; m < s->line->m.nmodes; m++) {
        same(fnum(&t, m + 1, "f_at_mean_inertia_hz"), s->line->m.f_at_mean[m]);
        same(fnum(&t, m + 1, "f_min_hz"), s->line->m.f_min[m]);
        same(fnum(&t, m + 1, "f_max_hz"), s->line->m.f_max[m]);
    }
    csv_table_free(&t);
    snprintf(path, sizeof path, "%s/restricted_ranges.csv", dir);
    csv_parse(path, &t);
    assert_true(s->nband >= 1);
    assert_int_equal(t.nrow - 1, s->nband);
    for (int b = 0; b < s->nband; b++) {
        const crit_band *x = &s->bands[b];
        assert_string_equal(t.cell[b + 1][col(&t, "section")], l->sec[(int)x->pitch_in].name);
        same(fnum(&t, b + 1, "rpm_lo"), x->rpm_lo);
        same(fnum(&t, b + 1, "rpm_hi_widened"), x->rpm_hi_w);
        same(fnum(&t, b + 1, "margin_min"), x->margin_min);
    }
    csv_table_free(&t);
    /* a line survey has no traces: --case is refused */
    assert_int_equal(tvt_run_tvcert(NULL, &er, "export", store[0], "--case", "n1000", NULL), 2);
    assert_contains(er, "line survey");
    free(er);
    ls_store_free(s);
    g_free(dir);
}

/* margin text as the document prints it: rounded down to 0.001, a sign, a real minus */
static char *margin_text(double m)
{
    char b[32];
    snprintf(b, sizeof b, "%+.3f", floor(1000 * m + 1e-9) / 1000);
    GString *g = g_string_new(b);
    g_string_replace(g, "-", "−", 0);
    return g_string_free(g, FALSE);
}

/* whitespace collapsed, so that a wrapped sentence is found */
static char *flat(char *t)
{
    GString *g = g_string_new(NULL);
    int sp = 0;
    for (const char *p = t; *p; p++) {
        int w = *p == ' ' || *p == '\n' || *p == '\f' || *p == '\t';
        if (w && !sp) g_string_append_c(g, ' ');
        if (!w) g_string_append_c(g, *p);
        sp = w;
    }
    free(t);
    return g_string_free(g, FALSE);
}

static void test_diff_pdf(void **state)
{
    (void)state;
    ls_store *s[2] = {NULL, NULL};
    tv_err err = {0};
    for (int k = 0; k < 2; k++)
        assert_int_equal(ls_store_load(&s[k], store[k], &err), 0);
    char *pdf = g_build_filename(tmp, "diff", "diff.pdf", NULL), *out = NULL, *er = NULL;
    int text_rc = tvt_run_tvcert(&out, &er, "diff", store[0], store[1], NULL);
    free(out), free(er);
    assert_true(text_rc == 1 || text_rc == 3);
    assert_int_equal(tvt_run_tvcert(&out, &er, "diff", store[0], store[1], "-o", pdf, NULL),
                     text_rc);
    assert_contains(out, "PDF: ");
    free(out), free(er);
    char *p1 = flat(tvt_run_tool("pdftotext", "-f", "1", "-l", "1", pdf, "-"));
    assert_contains(p1, "The answer");
    assert_contains(p1, "node flywheel inertia: 2.075 → 1.66 kg·m²");
    assert_contains(p1, "engine revision: A → B");
    const crit_limits *l = &s[0]->limits;
    /* the lowest margin in the survey range of each section, by hand */
    for (int k = 0; k < l->nsec; k++) {
        assert_contains(p1, l->sec[k].name);
        for (int j = 0; j < 2; j++) {
            double m = INFINITY, at = NAN;
            for (int i = 0; i < s[j]->ncase; i++) {
                const ls_result *r = &s[j]->cases[i];
                if (r->rpm < l->survey_lo_rpm || r->rpm > l->survey_hi_rpm) continue;
                if (r->a[k].margin < m) m = r->a[k].margin, at = r->rpm;
            }
            char *mt = margin_text(m), *want = g_strdup_printf("%s (%.1f)", mt, at);
            assert_contains(p1, want);
            g_free(want), g_free(mt);
        }
    }
    /* idle (1000 rev/min, a computed point outside every band): substantiated with its margin */
    const ls_result *idle = &s[0]->cases[0];
    assert_close(idle->rpm, l->idle_rpm, 0, 1e-9);
    assert_true(idle->verdict.margin > 0);
    char *mt = margin_text(idle->verdict.margin);
    char *want = g_strdup_printf("substantiated: margin %s (%s)", mt, l->sec[idle->governing].name);
    assert_contains(p1, want);
    g_free(want), g_free(mt);
    /* maximum continuous (2300 rev/min): its case fails in A, so it cannot be substantiated */
    assert_true(s[0]->cases[1].verdict.margin < 0);
    assert_contains(p1, "NOT substantiated");
    /* the verdict changes both ways (review (3)), counted here from the two stores */
    int npf = 0, nfp = 0;
    for (int i = 0; i < s[0]->ncase; i++)
        for (int k = 0; k < l->nsec; k++) {
            enum crit_verdict va = s[0]->cases[i].a[k].v, vb = s[1]->cases[i].a[k].v;
            npf += va == CRIT_V_PASS && vb == CRIT_V_FAIL;
            nfp += va == CRIT_V_FAIL && vb == CRIT_V_PASS;
        }
    want = g_strdup_printf("%d from PASS to FAIL", npf);
    assert_contains(p1, want);
    g_free(want);
    want = g_strdup_printf("%d from FAIL to PASS", nfp);
    assert_contains(p1, want);
    g_free(want);
    /* a report number, not a store's name, in the running head */
    want = g_strdup_printf("TVD-%s-A-B ·", s[0]->matrix_name);
    assert_contains(p1, want);
    g_free(want);
    free(p1);
    /* Appendix A's header: "Changed" whole, not hyphenated over two lines */
    char *lay = tvt_pdf_text(pdf);
    assert_contains(lay, "Changed");
    assert_null(strstr(lay, "Chang-"));
    free(lay);
    /* the whole document: the Δτ caption of the first section and the appendices */
    char *all = flat(tvt_pdf_text(pdf));
    double up = -INFINITY, at = NAN;
    for (int i = 0; i < s[0]->ncase; i++) {
        double d = s[1]->cases[i].sec_nom_vib[0] - s[0]->cases[i].sec_nom_vib[0];
        if (d > up) up = d, at = s[0]->cases[i].rpm;
    }
    char b[32];
    snprintf(b, sizeof b, "%+.2f", ceil(100 * up - 1e-9) / 100);
    GString *g = g_string_new(b);
    g_string_replace(g, "-", "−", 0);
    want = g_strdup_printf("Largest increase %s MPa at %.1f rev/min", g->str, at);
    assert_contains(all, want);
    g_free(want), g_string_free(g, TRUE);
    assert_contains(all, "Appendix A: every case and section");
    assert_contains(all, "Appendix B");
    assert_contains(all, s[0]->engine_sha256);
    assert_contains(all, s[1]->engine_sha256);
    for (int i = 0; i < s[0]->ncase; i++)
        assert_contains(all, s[0]->cases[i].id);
    free(all);
    /* the same two stores and SOURCE_DATE_EPOCH: the same bytes */
    char *pdf2 = g_build_filename(tmp, "diff", "diff2.pdf", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, NULL, "diff", store[0], store[1], "-o", pdf2, NULL),
                     text_rc);
    gchar *b1 = NULL, *b2 = NULL;
    gsize n1 = 0, n2 = 0;
    assert_true(g_file_get_contents(pdf, &b1, &n1, NULL) &&
                g_file_get_contents(pdf2, &b2, &n2, NULL));
    assert_int_equal(n1, n2);
    assert_memory_equal(b1, b2, n1);
    g_free(b1), g_free(b2), g_free(pdf2);
    /* --template: no template for a line diff */
    assert_int_equal(
        tvt_run_tvcert(NULL, &er, "diff", store[0], store[1], "-o", pdf, "-t", "diff", NULL), 2);
    assert_contains(er, "no template");
    free(er);
    ls_store_free(s[0]), ls_store_free(s[1]);
    g_free(pdf);
}

/* two different matrices (B's name changed in its manifest): exit 2, a one-page PDF that says so */
static void test_incomparable(void **state)
{
    (void)state;
    char *c = g_build_filename(tmp, "store-C", NULL);
    char *cmd = g_strdup_printf("cp -r '%s' '%s'", store[1], c);
    assert_int_equal(system(cmd), 0);
    char *mp = g_build_filename(c, "manifest.json", NULL);
    json_error_t je;
    json_t *j = json_load_file(mp, 0, &je);
    assert_non_null(j);
    json_object_set_new(json_object_get(j, "matrix"), "name", json_string("another-survey"));
    assert_int_equal(json_dump_file(j, mp, JSON_INDENT(1) | JSON_SORT_KEYS), 0);
    json_decref(j);
    char *pdf = g_build_filename(tmp, "incomparable.pdf", NULL), *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "diff", store[0], c, "-o", pdf, NULL), 2);
    free(out), free(er);
    assert_int_equal(tvt_pdf_pages(pdf), 1);
    char *t = flat(tvt_pdf_text(pdf));
    assert_contains(t, "A and B are not comparable");
    assert_contains(t, "matrix: 'inline6-survey' → 'another-survey'");
    free(t);
    g_free(pdf), g_free(mp), g_free(cmd), g_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_export),
        cmocka_unit_test(test_diff_pdf),
        cmocka_unit_test(test_incomparable),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
