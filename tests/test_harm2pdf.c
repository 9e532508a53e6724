/* The analysis document of the in-line six's frequency-domain result (issue 15, reports/harm2pdf.h):
 * the committed result reads back into its struct with the values the file holds; `tvcert report
 * RESULT.harmonic.json` renders it, and pdftotext finds the title, the DRAFT mark, the largest
 * torque of the element between cylinder 6 and the flywheel with its speed as the JSON has them
 * (rounded up to 0.1 N·m, the speed to 0.1 rev/min), and every natural frequency; a damaged, a
 * non-engine/2 or a foreign result is refused with file:line:column, exit 2; the same
 * SOURCE_DATE_EPOCH gives the same bytes. */
#include "tv_test.h"

#include "harm2_doc.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RES "cases/engines/inline6-diesel.harmonic.json"
#define ENG "cases/engines/inline6-diesel.yaml"
#define KEY "cylinder 6 - flywheel"

static char *tmp;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    setenv("SOURCE_DATE_EPOCH", "1766361600", 1); /* 2025-12-22 */
    tmp = tvt_tmpdir("h2pdf");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

/* the key section's object in the committed JSON, read with jansson (not the reader under test) */
static json_t *key_section(json_t *root)
{
    size_t i;
    json_t *s;
    json_array_foreach(json_object_get(root, "sections"), i, s)
        if (!strcmp(json_string_value(json_object_get(s, "name")), KEY)) return s;
    fail_msg("no section %s in %s", KEY, RES);
    return NULL;
}

static void test_reads_back(void **state)
{
    (void)state;
    json_error_t je;
    json_t *j = json_load_file(RES, 0, &je);
    assert_non_null(j);
    harm2_doc *h = NULL;
    tv_err err = {0};
    int rc = harm2_doc_load(&h, RES, NULL, &err);
    if (rc) fail_msg("%s", err.msg);
    assert_int_equal(h->h.nrpm, (int)json_array_size(json_object_get(j, "rpm")));
    assert_int_equal(h->h.nsec, 8);
    assert_int_equal(h->h.norders, 24);
    assert_string_equal(h->engine_path, ENG);
    const harm2_section *k = &h->h.sec[7];
    json_t *ks = key_section(j);
    assert_string_equal(k->name, KEY);
    /* the reader's numbers are the file's to the last digit it prints */
    assert_close(k->max_torque_nm, json_real_value(json_object_get(ks, "max_vibratory_torque_nm")), 1e-15, 0);
    assert_close(k->rpm_at_max, json_real_value(json_object_get(ks, "rpm_at_max")), 1e-15, 0);
    json_t *o6 = json_array_get(json_object_get(ks, "orders"), 11); /* order 6 */
    assert_close(json_real_value(json_object_get(o6, "order")), 6.0, 0, 0);
    assert_close(k->amp[11 * (size_t)h->h.nrpm + 47],
                 json_real_value(json_array_get(json_object_get(o6, "torque_nm"), 47)), 1e-15, 0);
    assert_close(h->h.peak_p[0], 1e6 * json_real_value(json_array_get(json_object_get(j, "peak_pressure_mpa"), 0)), 1e-15, 0);
    /* the free vibration over a revolution brackets the mean-inertia fundamental: README
     * 212.4 – 220.8 Hz around 216.6 */
    assert_close(h->m.f_at_mean[0], h->h.f_hz[0], 1e-9, 0);
    assert_close(h->m.f_min[0], 212.4, 0, 0.05);
    assert_close(h->m.f_max[0], 220.8, 0, 0.05);
    /* the source tags as the engine file writes them: a tagged flow map gives its tag to its keys */
    assert_string_equal(harm2_doc_source(h, "shaft_line.nodes[8].inertia_kg_m2"), "paper");
    assert_string_equal(harm2_doc_source(h, "pressure.crankcase_pressure_pa"), "assumption");
    assert_string_equal(harm2_doc_source(h, "excitation.samples_per_cycle"), "assumption");
    assert_string_equal(harm2_doc_source(h, "shaft_line.reference_node"), "not tagged");
    char ds[256];
    harm2_doc_damping_source(h, "absolute", "node", "nodes", "c_nm_s_per_rad", "cylinder 4", ds, sizeof ds);
    assert_string_equal(ds, "paper (damping.absolute[0])");
    harm2_doc_damping_source(h, "absolute", "node", "nodes", "c_nm_s_per_rad", "flywheel", ds, sizeof ds);
    assert_string_equal(ds, "");
    harm2_doc_free(h);
    json_decref(j);
}

/* one line of the text holding every needle */
static int line_with(const char *text, const char *a, const char *b, const char *c)
{
    gchar **lines = g_strsplit(text, "\n", -1);
    int found = 0;
    for (int i = 0; lines[i] && !found; i++)
        found = strstr(lines[i], a) && strstr(lines[i], b) && strstr(lines[i], c);
    g_strfreev(lines);
    return found;
}

static void test_renders(void **state)
{
    (void)state;
    char *pdf = g_build_filename(tmp, "a.pdf", NULL), *pdf2 = g_build_filename(tmp, "b.pdf", NULL);
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "report", RES, "-o", pdf, NULL);
    if (rc) fail_msg("exit %d: %s", rc, er);
    free(out);
    free(er);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "Frequency-domain torsional response: In-line six diesel + flywheel");
    assert_contains(text, "DRAFT");
    assert_contains(text, "2025-12-22 (UTC; SOURCE_DATE_EPOCH)");
    json_error_t je;
    json_t *j = json_load_file(RES, 0, &je);
    assert_non_null(j);
    assert_contains(text, json_string_value(json_object_get(j, "engine_sha256")));
    json_t *ks = key_section(j);
    double mx = json_real_value(json_object_get(ks, "max_vibratory_torque_nm"));
    double at = json_real_value(json_object_get(ks, "rpm_at_max"));
    /* the README's 8088 N·m at 2168 rev/min, as the document rounds them */
    char tm[32], ts[32];
    snprintf(tm, sizeof tm, "%.1f", ceil(10 * mx - 1e-9) / 10);
    snprintf(ts, sizeof ts, "%.1f", at);
    assert_string_equal(tm, "8088.2");
    assert_string_equal(ts, "2168.1");
    if (!line_with(text, KEY, tm, ts))
        fail_msg("no line of the torque table with %s, %s and %s", KEY, tm, ts);
    /* every natural frequency at the mean inertia, as the table prints it */
    size_t i;
    json_t *f;
    json_array_foreach(json_object_get(j, "natural_frequencies_hz"), i, f)
    {
        char b[32];
        snprintf(b, sizeof b, "%.1f", json_real_value(f));
        assert_contains(text, b);
    }
    /* the fundamental's band over a revolution and the order-6 critical speed */
    assert_contains(text, "212.4 – 220.8");
    assert_contains(text, "6 (major)");
    assert_contains(text, "inertia paper; range derived");
    assert_contains(text, "2165.8");
    free(text);
    /* the same SOURCE_DATE_EPOCH: the same bytes */
    rc = tvt_run_tvcert(NULL, NULL, "report", RES, "-o", pdf2, "-q", NULL);
    assert_int_equal(rc, 0);
    gchar *a = NULL, *b = NULL;
    gsize na = 0, nb = 0;
    assert_true(g_file_get_contents(pdf, &a, &na, NULL));
    assert_true(g_file_get_contents(pdf2, &b, &nb, NULL));
    assert_true(na == nb && !memcmp(a, b, na));
    g_free(a);
    g_free(b);
    json_decref(j);
    g_free(pdf);
    g_free(pdf2);
}

/* a variant of the result must be refused, exit 2, the message holding want */
static void refused(const char *name, const char *from, const char *to, const char *want)
{
    char *v = from ? tvt_variant(RES, tmp, name, from, to) : NULL;
    if (!v) {
        /* a truncated file */
        char *all = tvt_read_file(RES);
        all[4000] = 0;
        v = tvt_write_file(tmp, name, all);
        free(all);
    }
    char *pdf = g_build_filename(tmp, "refused.pdf", NULL);
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "report", v, "--engine", ENG, "-o", pdf, NULL);
    assert_int_equal(rc, 2);
    assert_contains(er, want);
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    free(out);
    free(er);
    g_free(pdf);
    free(v);
}

static void test_refuses(void **state)
{
    (void)state;
    char want[256];
    int line = tvt_line_of(RES, "\"schema\"");
    snprintf(want, sizeof want, "/s.json:%d:12: schema: must be \"engine/2\" (got engine/1)", line);
    refused("s.json", "\"schema\": \"engine/2\"", "\"schema\": \"engine/1\"", want);
    snprintf(want, sizeof want, "schema: missing: not the result of an engine/2 file");
    refused("n.json", "\"schema\": \"engine/2\",\n", "", want);
    line = tvt_line_of(RES, "\"max_vibratory_torque_nm\": 8088.18301831");
    snprintf(want, sizeof want, "/m.json:%d:", line);
    refused("m.json", "\"max_vibratory_torque_nm\": 8088.18301831", "\"max_vibratory_torque_nm\": \"big\"", want);
    refused("m.json", "\"max_vibratory_torque_nm\": 8088.18301831", "\"max_vibratory_torque_nm\": \"big\"",
            "sections[7].max_vibratory_torque_nm");
    refused("t.json", NULL, NULL, "/t.json:");
    /* any other hash (the first two digits swapped for 00: not the engine file's) */
    char *rj = tvt_read_file(RES);
    assert_non_null(rj);
    const char *at = strstr(rj, "\"engine_sha256\": \"");
    assert_non_null(at);
    char from[40], to[40];
    snprintf(from, sizeof from, "%.*s", 20, at);
    snprintf(to, sizeof to, "%.*s%s", 18, at, from[18] == '0' && from[19] == '0' ? "11" : "00");
    free(rj);
    refused("h.json", from, to,
            "computed from another version of the engine file");
    /* a result store's place: a directory is the dossier's, a file without -o is refused */
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "report", RES, NULL);
    assert_int_equal(rc, 2);
    assert_contains(er, "give the PDF to write with -o");
    free(out);
    free(er);
    rc = tvt_run_tvcert(&out, &er, "report", RES, "-o", ENG, NULL);
    assert_int_equal(rc, 2);
    assert_contains(er, "would overwrite an input");
    free(out);
    free(er);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_back),
        cmocka_unit_test(test_renders),
        cmocka_unit_test(test_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
