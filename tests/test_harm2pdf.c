/* The analysis document of the in-line six's frequency-domain result (issue 15, reports/harm2pdf.h):
 * the committed result reads back into its struct with the values the file holds; `tvcert report
 * RESULT.harmonic.json` renders it, and pdftotext finds the title, the DRAFT mark, the largest
 * torque of the element between cylinder 6 and the flywheel with its speed as the JSON has them
 * (rounded up to 0.1 N·m, the speed to 0.1 rev/min), and every natural frequency; a damaged, a
 * non-engine/2 or a foreign result is refused with file:line:column, exit 2; the same
 * SOURCE_DATE_EPOCH gives the same bytes.  Review (4): the crossings above the computed orders are
 * named as not assessed, the damping text has no contradiction, no CLI text or key path; the
 * Campbell diagram's integer order labels sit at their own rays' exits (from pdftotext -bbox). */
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
    assert_string_equal(ds, "paper (damper to ground entry 1)"); /* words, not a key path */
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
    /* review (4): the crossings above the computed orders named as not assessed — mode 2 by the
     * order 15 at 60·f₂/15 rev/min, f₂ from the JSON — the global damping said absent beside the
     * local dampers, k typeset, no CLI line, key path or project history */
    {
        char *ft = g_strdup(text), *p;
        for (p = ft; *p; p++)
            if (*p == '\n') *p = ' ';
        GRegex *ws = g_regex_new(" +", 0, 0, NULL);
        gchar *fl = g_regex_replace_literal(ws, ft, -1, 0, " ", 0, NULL);
        g_regex_unref(ws);
        double f2 = json_real_value(json_array_get(json_object_get(j, "natural_frequencies_hz"), 1));
        char w15[64];
        snprintf(w15, sizeof w15, "15 at %.0f rev/min", 60 * f2 / 15);
        assert_contains(fl, "Not assessed.");
        assert_contains(fl, w15);
        assert_contains(fl, "No global damping of the whole line");
        assert_contains(fl, "1.976 × 10⁶ N·m/rad");
        assert_null(strstr(fl, "e+06"));
        assert_null(strstr(fl, "tvcert harmonic"));
        assert_null(strstr(fl, "engine/2"));
        assert_null(strstr(fl, "!paper"));
        assert_null(strstr(fl, "(damping."));
        g_free(fl), g_free(ft);
    }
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

/* a word of pdftotext -bbox: its box (pt, y down) and text */
typedef struct bword {
    double x0, y0, x1, y1;
    char t[16];
} bword;

/* the words of the first page of pdf whose text holds both markers (at most cap) */
static int page_words(const char *pdf, const char *marker, const char *marker2, bword *w, int cap)
{
    char *html = tvt_run_tool("pdftotext", "-bbox", pdf, "-", NULL, NULL, NULL);
    assert_non_null(html);
    gchar **pages = g_strsplit(html, "<page ", -1);
    GRegex *re = g_regex_new("<word xMin=\"([0-9.]+)\" yMin=\"([0-9.]+)\" xMax=\"([0-9.]+)\" "
                             "yMax=\"([0-9.]+)\">([^<]*)</word>", 0, 0, NULL);
    int n = 0;
    for (int p = 1; pages[p] && !n; p++) {
        if (!strstr(pages[p], marker) || !strstr(pages[p], marker2)) continue;
        GMatchInfo *mi = NULL;
        g_regex_match(re, pages[p], 0, &mi);
        while (g_match_info_matches(mi) && n < cap) {
            double v[4];
            for (int k = 0; k < 4; k++) {
                gchar *x = g_match_info_fetch(mi, k + 1);
                v[k] = g_ascii_strtod(x, NULL);
                g_free(x);
            }
            gchar *t = g_match_info_fetch(mi, 5);
            w[n] = (bword){v[0], v[1], v[2], v[3], ""};
            g_strlcpy(w[n].t, t, sizeof w[n].t);
            g_free(t);
            n++;
            g_match_info_next(mi, NULL);
        }
        g_match_info_free(mi);
    }
    g_regex_unref(re);
    g_strfreev(pages);
    free(html);
    return n;
}

/* The Campbell diagram's order labels at the right frame (review (4): order 12's ray was read as
 * "11½"): each integer order's label sits at its own ray's exit.  From the page's text boxes: the
 * frequency axis is calibrated by its tick labels "0" and "600" (right-aligned left of the frame,
 * centred on their value), the right-frame column is the order labels' rightmost x; the centre of
 * the label "k" must map to k·rpm_max/60 Hz (the ray f = k·n/60 at the frame's right end, rpm_max
 * = 2900: 1.1 × 2550 rounded up to 100) within 4 Hz — a label one ray off is 24 Hz away. */
static void test_campbell_labels(void **state)
{
    (void)state;
    char *pdf = g_build_filename(tmp, "campbell.pdf", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, NULL, "report", RES, "-o", pdf, "-q", NULL), 0);
    static bword w[4000];
    int n = page_words(pdf, ">Campbell<", ">600<", w, 4000); /* the figure's page */
    assert_true(n > 50);
    /* the frequency axis: "600" and the "0" right-aligned with it */
    int i600 = -1, i0 = -1;
    for (int i = 0; i < n; i++)
        if (!strcmp(w[i].t, "600") && (i600 < 0 || w[i].x1 < w[i600].x1)) i600 = i;
    assert_true(i600 >= 0);
    for (int i = 0; i < n; i++)
        if (!strcmp(w[i].t, "0") && fabs(w[i].x1 - w[i600].x1) < 0.6 && w[i].y0 > w[i600].y0) i0 = i;
    assert_true(i0 >= 0);
    double yz = 0.5 * (w[i0].y0 + w[i0].y1), y6 = 0.5 * (w[i600].y0 + w[i600].y1);
    /* the right-frame column: the rightmost x of an order label within the frame's height (the
     * table above the figure has numbers further right) */
    double xr = 0, ytop = w[i600].y0 - 30, ybot = w[i0].y1;
#define ORDER_WORD(i) (w[i].y0 > ytop && w[i].y1 < ybot && g_regex_match_simple("^[0-9]+(½)?$", w[i].t, 0, 0))
    for (int i = 0; i < n; i++)
        if (ORDER_WORD(i)) xr = fmax(xr, w[i].x0);
    int seen = 0;
    for (int i = 0; i < n; i++) {
        if (fabs(w[i].x0 - xr) > 0.6 || !ORDER_WORD(i)) continue;
        double k = g_ascii_strtod(w[i].t, NULL) + (strstr(w[i].t, "½") ? 0.5 : 0);
        double f = 600 * (yz - 0.5 * (w[i].y0 + w[i].y1)) / (yz - y6);
        assert_close(f, k * 2900 / 60, 0, 4.0);
        seen |= k == 12 ? 1 : k == 9 ? 2 : k == 6 ? 4 : k == 3 ? 8 : 0;
    }
#undef ORDER_WORD
    assert_int_equal(seen, 15); /* the major orders 12, 9, 6, 3 are all labelled at the frame */
    g_free(pdf);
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
        cmocka_unit_test(test_campbell_labels),
        cmocka_unit_test(test_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
