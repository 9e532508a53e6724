/* The time-domain survey of an engine/2 line (issue 14, pipeline/linesurvey.h, reports/linepdf.h):
 * the shipped cases/matrices/inline6-survey.yaml cut to two speeds runs end to end through `tvcert
 * run`; every stored section stress equals T·(D/2)/J·K_f from the stored element torque with D and
 * K_f = 1 + q(K_t − 1) computed here by hand from the matrix's numbers (1e-12), every allowable
 * τe′·k_a·k_b·k_e/(K_f·SF) from the material by hand (1e-12) and the verdict its margin's sign; the
 * stiffness-only elements carry "no stress: stiffness only" and no stress number; the vibratory
 * torque at 1500 rev/min equals `tvcert simulate --rpm 1500 --json` (1e-9); `tvcert report`
 * writes a PDF whose text has the schematic's caption, the node/element tables, the verdict
 * table with each section and the restricted ranges; a run SIGKILLed after its first case (a
 * stale temporary left) resumes: the rest run, the first cached with unchanged bytes, every
 * result as the uninterrupted run's but for cpu_s; keys
 * an engine/2 line cannot use, a section without a stress and a speed outside the peak-pressure
 * table are refused at file:line:column, exit 2. */
#include "tv_test.h"

#include "engine2_out.h"
#include "linesurvey.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#define MX "cases/matrices/inline6-survey.yaml"
#define ENG "cases/engines/inline6-diesel.yaml"

static char *tmp, *mx, *store;

/* the shipped matrix with its engine given absolutely and the speeds replaced (and one more
 * textual change when from is not NULL) */
static char *variant(const char *name, const char *speeds, const char *from, const char *to)
{
    char *text = tvt_read_file(MX);
    assert_non_null(text);
    char *cwd = g_get_current_dir(), *abs = g_strdup_printf("engine: %s/%s", cwd, ENG);
    GString *s = g_string_new(text);
    assert_true(g_string_replace(s, "engine: ../engines/inline6-diesel.yaml", abs, 1) == 1);
    assert_true(g_string_replace(s, "speeds_rpm: {from: 1000, to: 2550, step: 25}", speeds, 1) == 1);
    if (from) assert_true(g_string_replace(s, from, to, 1) == 1);
    char *p = tvt_write_file(tmp, name, s->str);
    g_string_free(s, TRUE);
    g_free(abs), g_free(cwd), free(text);
    return p;
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    setenv("SOURCE_DATE_EPOCH", "1766361600", 1);
    tmp = tvt_tmpdir("linesurvey");
    if (!tmp) return -1;
    mx = variant("inline6-two.yaml", "speeds_rpm: [1500, 2175]", NULL, NULL);
    store = g_build_filename(tmp, "store", NULL);
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "run", mx, "-j", "2", "-q", "--out", store, NULL);
    if (rc != 0 && rc != 1) fprintf(stderr, "run: %d\n%s\n%s\n", rc, out, er);
    free(out), free(er);
    return rc == 0 || rc == 1 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    g_free(store);
    free(mx);
    return 0;
}

static json_t *load(const char *rel)
{
    char *p = g_build_filename(store, rel, NULL);
    json_error_t je;
    json_t *j = json_load_file(p, 0, &je);
    if (!j) fail_msg("%s: %s", p, je.text);
    g_free(p);
    return j;
}

static json_t *elem(json_t *res, const char *name)
{
    size_t i;
    json_t *o;
    json_array_foreach(json_object_get(res, "elements"), i, o)
        if (!strcmp(json_string_value(json_object_get(o, "name")), name)) return o;
    fail_msg("no element %s", name);
    return NULL;
}

static double num(const json_t *o, const char *k)
{
    const json_t *v = json_object_get(o, k);
    if (!json_is_number(v)) fail_msg("%s: not a number", k);
    return json_number_value(v);
}

/* the matrix's sections by hand: element, solid diameter (mm), K_t, q, k_b */
static const struct {
    const char *name, *elem;
    double d_mm, kt, q, kb;
} SEC[] = {{"crankpin oil hole, throw 4", "cylinder 4 - cylinder 5", 70, 2.0, 0.95, 0.77},
           {"rear main journal fillet", "cylinder 6 - flywheel", 85, 1.55, 0.95, 0.75},
           {"front nose keyway", "gear train - cylinder 1", 60, 2.2, 0.9, 0.79}};

static void test_stress_and_verdict(void **state)
{
    (void)state;
    json_t *m = load("manifest.json");
    assert_string_equal(json_string_value(json_object_get(m, "schema")), "line-survey/1");
    assert_true(json_is_true(json_object_get(m, "complete")));
    /* the material by hand: 900 MPa, 0.5 × 0.577, ground k_a = 1.58·900^−0.085, 99 % k_e = 1 −
     * 0.08·2.3263479 (Φ⁻¹(0.99)), SF 1.5 */
    const double te = 900 * 0.5 * 0.577, ka = 1.58 * pow(900, -0.085),
                 ke = 1 - 0.08 * 2.326347874040841, sf = 1.5;
    json_t *cs = json_object_get(m, "cases");
    assert_int_equal(json_array_size(cs), 2);
    int nfail = 0;
    for (size_t i = 0; i < 2; i++) {
        json_t *c = json_array_get(cs, i);
        const char *id = json_string_value(json_object_get(c, "id"));
        assert_string_equal(json_string_value(json_object_get(c, "status")), "ok");
        char *rel = g_build_filename("cases", id, "result.json", NULL);
        json_t *r = load(rel);
        g_free(rel);
        for (size_t k = 0; k < 3; k++) {
            json_t *s = json_array_get(json_object_get(c, "sections"), k);
            assert_string_equal(json_string_value(json_object_get(s, "name")), SEC[k].name);
            double T = num(elem(r, SEC[k].elem), "vibratory_torque_nm");
            double D = SEC[k].d_mm * 1e-3, J = M_PI * pow(D, 4) / 32, kf = 1 + SEC[k].q * (SEC[k].kt - 1);
            double tau = T * (D / 2) / J * 1e-6;
            assert_close(num(s, "nominal_vibratory_mpa"), tau, 1e-12, 0);
            assert_close(num(s, "notch_vibratory_mpa"), tau * kf, 1e-12, 0);
            double allow = te * ka * SEC[k].kb * ke / (kf * sf);
            assert_close(num(s, "allowable_mpa"), allow, 1e-12, 0);
            assert_close(num(s, "margin"), allow / tau - 1, 1e-12, 0);
            const char *v = json_string_value(json_object_get(s, "verdict"));
            assert_string_equal(v, allow / tau - 1 >= 0 ? "PASS" : "FAIL");
            nfail += !strcmp(v, "FAIL");
        }
        /* the engine's shafts are given by stiffness only: torque, no stress */
        size_t q;
        json_t *o;
        json_array_foreach(json_object_get(r, "elements"), q, o) {
            assert_string_equal(json_string_value(json_object_get(o, "stress")),
                                "no stress: stiffness only");
            assert_true(json_is_null(json_object_get(o, "vibratory_stress_mpa")));
            assert_true(num(o, "vibratory_torque_nm") > 0);
        }
        json_decref(r);
    }
    /* at 2175 rev/min the line is at a resonance: the crankpin fails there (the shipped data) */
    assert_true(nfail >= 1);
    json_decref(m);
}

static void test_equals_simulate(void **state)
{
    (void)state;
    char *out = NULL;
    assert_int_equal(tvt_run_tvcert(&out, NULL, "simulate", ENG, "--rpm", "1500", "--json", NULL), 0);
    json_error_t je;
    json_t *sim = json_loads(out, 0, &je);
    assert_non_null(sim);
    json_t *r = load("cases/n1500/result.json");
    size_t i;
    json_t *s;
    int n = 0;
    json_array_foreach(json_object_get(sim, "sections"), i, s) {
        const char *name = json_string_value(json_object_get(s, "name"));
        assert_close(num(elem(r, name), "vibratory_torque_nm"), num(s, "vibratory_torque_nm"), 1e-9, 0);
        assert_close(num(elem(r, name), "mean_torque_nm"), num(s, "mean_torque_nm"), 1e-9, 1e-9);
        n++;
    }
    assert_int_equal(n, 8);
    assert_close(num(r, "rpm_mean"), num(sim, "rpm_mean"), 1e-9, 0);
    json_decref(r);
    json_decref(sim);
    free(out);
}

static void test_report(void **state)
{
    (void)state;
    char *pdf = g_build_filename(tmp, "survey.pdf", NULL), *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "report", store, "-o", pdf, NULL);
    if (rc) fprintf(stderr, "%s\n%s\n", out, er);
    assert_int_equal(rc, 0);
    assert_true(tvt_pdf_pages(pdf) >= 6);
    char *t = tvt_pdf_text(pdf);
    assert_contains(t, "Torsional vibration survey (time domain)");
    assert_contains(t, "lumped shaft");
    assert_contains(t, "The shaft line as the engine file gives it"); /* the schematic */
    assert_contains(t, "Nodes, SI units");                           /* the node table */
    assert_contains(t, "Elements, SI units");                        /* the element table */
    assert_contains(t, "Verdict per critical section");
    for (int k = 0; k < 3; k++) assert_contains(t, SEC[k].name);
    assert_contains(t, "no stress: stiffness only");
    assert_contains(t, "Restricted speed ranges");
    assert_contains(t, "FAIL");
    assert_contains(t, "What is not shown");
    /* the same store and SOURCE_DATE_EPOCH give the same bytes */
    char *pdf2 = g_build_filename(tmp, "survey2.pdf", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, NULL, "report", store, "-o", pdf2, "-q", NULL), 0);
    gchar *b1 = NULL, *b2 = NULL;
    gsize n1 = 0, n2 = 0;
    assert_true(g_file_get_contents(pdf, &b1, &n1, NULL) && g_file_get_contents(pdf2, &b2, &n2, NULL));
    assert_int_equal(n1, n2);
    assert_memory_equal(b1, b2, n1);
    g_free(b1), g_free(b2), g_free(pdf2);
    /* export of a line survey: its tables (--tables implied; test_linediff checks their numbers) */
    char *xo = NULL, *xd = g_build_filename(tmp, "line-export", NULL);
    assert_int_equal(tvt_run_tvcert(&xo, NULL, "export", store, "--tables", "-o", xd, NULL), 0);
    assert_contains(xo, "cases.csv");
    free(xo), g_free(xd);
    /* an output over the store's own files is refused */
    char *bad = g_build_filename(store, "manifest.json", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, NULL, "report", store, "-o", bad, NULL), 2);
    g_free(bad);
    free(t), free(out), free(er);
    g_free(pdf);
}

/* the text with every run of white space one space (a paragraph's line breaks gone) */
static char *flat(const char *t)
{
    GString *s = g_string_new(NULL);
    for (const char *c = t; *c; c++) {
        int ws = *c == ' ' || *c == '\n' || *c == '\t' || *c == '\f' || *c == '\r';
        if (!ws) g_string_append_c(s, *c);
        else if (s->len && s->str[s->len - 1] != ' ') g_string_append_c(s, ' ');
    }
    return g_string_free(s, FALSE);
}

/* a margin as the document prints it: sign, 3 decimals, U+2212 for minus */
static void margin_text(char *b, size_t cap, double m)
{
    double d = floor(1000 * m + 1e-9) / 1000;
    snprintf(b, cap, "%s%.3f", d < 0 ? "−" : "+", fabs(d));
}

/* The Result section (review (2)): first after the cover; its governing margin is the lowest of
 * the store, taken as the allowable rounded down to 0.01 MPa over the shear rounded up to 0.01
 * MPa, less 1, rounded down (computed here from manifest.json, so the shown numbers reproduce);
 * the finding's count of failing cases is the manifest's; the three ratings are listed; the
 * excitation carries the pressure files' SHA-256 (computed here from the files' bytes) and the
 * peak-pressure table's first row from the CSV; the report number is TVS-<matrix>-<rev>;
 * no CLI text, key path or "propeller" label on a line without a propeller. */
static void test_result_section(void **state)
{
    (void)state;
    char *pdf = g_build_filename(tmp, "result.pdf", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, NULL, "report", store, "-o", pdf, "-q", NULL), 0);
    char *raw = tvt_pdf_text(pdf), *t = flat(raw);
    json_t *m = load("manifest.json");
    size_t i, j;
    json_t *c, *x;
    double gmin = INFINITY, g_al = NAN, g_st = NAN, g_rpm = NAN;
    const char *g_sec = NULL;
    int nfail = 0, nthin = 0;
    json_array_foreach(json_object_get(m, "cases"), i, c) {
        int fails = 0;
        double cmin = INFINITY;
        json_array_foreach(json_object_get(c, "sections"), j, x) {
            double mg = num(x, "margin");
            fails |= mg < 0;
            cmin = fmin(cmin, mg);
            if (mg < gmin)
                gmin = mg, g_al = num(x, "allowable_mpa"), g_st = num(x, "nominal_vibratory_mpa"),
                g_rpm = num(c, "rpm"), g_sec = json_string_value(json_object_get(x, "name"));
        }
        nfail += fails;
        nthin += cmin >= 0 && cmin < 0.05;
    }
    assert_non_null(g_sec);
    /* the section order: Result before Identification */
    const char *res = strstr(t, "1 Result"), *idn = strstr(t, "2 Identification");
    assert_non_null(res);
    assert_non_null(idn);
    assert_true(res < idn);
    char want[400], mg[32];
    double shown = floor(100 * g_al + 1e-9) / 100 / (ceil(100 * g_st - 1e-9) / 100) - 1;
    margin_text(mg, sizeof mg, fmin(gmin, shown));
    snprintf(want, sizeof want, "margin %s at %.1f rev/min", mg, g_rpm);
    if (nfail) {
        char f[600];
        snprintf(f, sizeof f, "The survey does not show compliance: %d of 2 cases fail (lowest %s",
                 nfail, want);
        assert_contains(t, f);
    }
    snprintf(want, sizeof want, "Governs. %s", g_sec);
    assert_contains(t, want);
    snprintf(want, sizeof want, "shear %.2f MPa, margin %s", ceil(100 * g_st - 1e-9) / 100, mg);
    assert_contains(t, want);
    assert_contains(t, "Idle");
    assert_contains(t, "(MCS)");
    assert_contains(t, "Take-off");
    assert_contains(t, nthin ? "Thin margins (warning)" : "Thin margins. None");
    /* the excitation: the pressure files' SHA-256 of their bytes, the peak table's first row */
    const char *csv[] = {"cases/engines/inline6-diesel/pressure-curve.csv",
                         "cases/engines/inline6-diesel/peak-pressure.csv"};
    for (int k = 0; k < 2; k++) {
        gchar *b = NULL;
        gsize n = 0;
        assert_true(g_file_get_contents(csv[k], &b, &n, NULL));
        gchar *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)b, n);
        snprintf(want, sizeof want, "SHA-256 %s", h);
        assert_contains(t, want);
        if (k == 1) { /* the first data row: speed to 0.1 rev/min, pressure to 0.001 MPa */
            double rpm = 0, p = 0;
            assert_int_equal(sscanf(strchr(b, '\n') + 1, "%lf,%lf", &rpm, &p), 2);
            snprintf(want, sizeof want, "%.1f %.3f", rpm, p);
            assert_contains(t, want);
        }
        g_free(h), g_free(b);
    }
    assert_contains(t, "Bore 105.0 mm (paper)");
    assert_contains(t, "Reciprocating mass 2.521 kg per cylinder (paper)");
    /* the report number and the cover */
    json_t *jm = json_object_get(m, "matrix");
    snprintf(want, sizeof want, "Report number TVS-%s-A ",
             json_string_value(json_object_get(jm, "name")));
    assert_contains(t, want);
    assert_null(strstr(t, "Engine and propeller"));
    assert_null(strstr(t, "engine/2"));
    assert_contains(t, "2 speeds 1500 – 2175 rev/min"); /* a list's speeds, not 0 – 0 */
    assert_null(strstr(t, "tvcert simulate"));
    assert_null(strstr(t, "1e-08"));
    assert_null(strstr(t, "(damping."));
    assert_contains(t, "relative tolerance 1.0 × 10⁻⁸");
    json_decref(m);
    free(raw), g_free(t), g_free(pdf);
}

/* a result's text without its "cpu_s" line (the one value that differs between runs) */
static char *drop_cpu(const char *t)
{
    GString *s = g_string_new(NULL);
    gchar **l = g_strsplit(t, "\n", -1);
    for (int i = 0; l[i]; i++)
        if (!strstr(l[i], "\"cpu_s\"")) g_string_append(g_string_append(s, l[i]), "\n");
    g_strfreev(l);
    return g_string_free(s, FALSE);
}

/* a real kill: the run (one worker) SIGKILLed with its workers as soon as its first result is
 * there, a stale temporary beside; the rerun finishes the rest and the store equals the one of the
 * uninterrupted run (setup's) but for cpu_s */
static void test_killed(void **state)
{
    (void)state;
    char *dir = g_build_filename(tmp, "killed", NULL);
    char *first = g_build_filename(dir, "cases", "n1500", "result.json", NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        setpgid(0, 0);
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        execl(tvt_tvcert(), "tvcert", "run", mx, "-j", "1", "-q", "--out", dir, (char *)NULL);
        _exit(127);
    }
    for (int i = 0; i < 3000 && !g_file_test(first, G_FILE_TEST_EXISTS); i++) g_usleep(2000);
    kill(-pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    assert_true(WIFSIGNALED(st));
    assert_true(g_file_test(first, G_FILE_TEST_EXISTS));
    char *second = g_build_filename(dir, "cases", "n2175", "result.json", NULL);
    int done = g_file_test(second, G_FILE_TEST_EXISTS);
    char *kept = tvt_read_file(first);
    char *stale = g_build_filename(dir, "cases", "n1500", "result.json.tmp-999998", NULL);
    g_file_set_contents(stale, "{", -1, NULL);
    char *out = NULL, *want = g_strdup_printf("(%d run now, %d cached)", 1 - done, 1 + done);
    int rc = tvt_run_tvcert(&out, NULL, "run", mx, "-j", "1", "--out", dir, NULL);
    assert_true(rc == 0 || rc == 1);
    assert_contains(out, want);
    assert_false(g_file_test(stale, G_FILE_TEST_EXISTS));
    char *k2 = tvt_read_file(first); /* a cached case is not rewritten */
    assert_string_equal(k2, kept);
    free(k2), free(kept), g_free(second);
    const char *ids[] = {"n1500", "n2175"};
    for (int i = 0; i < 2; i++) {
        char *a = g_build_filename(store, "cases", ids[i], "result.json", NULL),
             *b = g_build_filename(dir, "cases", ids[i], "result.json", NULL);
        char *ta = tvt_read_file(a), *tb = tvt_read_file(b);
        assert_non_null(ta);
        assert_non_null(tb);
        char *da = drop_cpu(ta), *db = drop_cpu(tb);
        assert_string_equal(da, db);
        g_free(da), g_free(db), free(ta), free(tb), g_free(a), g_free(b);
    }
    free(out);
    g_free(want), g_free(stale), g_free(first), g_free(dir);
}

/* SIGINT to the run (one worker) after its first case: it stops the worker, writes the manifest
 * of what finished (complete false, the other case pending unless it had finished) and exits 130 */
static void test_interrupted(void **state)
{
    (void)state;
    char *dir = g_build_filename(tmp, "interrupted", NULL);
    char *first = g_build_filename(dir, "cases", "n1500", "result.json", NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        execl(tvt_tvcert(), "tvcert", "run", mx, "-j", "1", "-q", "--out", dir, (char *)NULL);
        _exit(127);
    }
    for (int i = 0; i < 3000 && !g_file_test(first, G_FILE_TEST_EXISTS); i++) g_usleep(2000);
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    assert_true(WIFEXITED(st));
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    json_error_t je;
    json_t *m = json_load_file(mp, 0, &je);
    assert_non_null(m);
    json_t *c1 = json_array_get(json_object_get(m, "cases"), 1);
    int finished = !strcmp(json_string_value(json_object_get(c1, "status")), "ok");
    if (!finished) {
        assert_int_equal(WEXITSTATUS(st), 130);
        assert_false(json_is_true(json_object_get(m, "complete")));
        assert_string_equal(json_string_value(json_object_get(c1, "status")), "pending");
    }
    assert_string_equal(json_string_value(json_object_get(json_array_get(json_object_get(m, "cases"), 0), "status")), "ok");
    json_decref(m);
    g_free(mp), g_free(first), g_free(dir);
}

/* the diff: a store against itself has no change (exit 0); a copy whose crankpin torque at 2175
 * rev/min is 1.25 times larger (an edited result, as a stiffer revision might give) shows that
 * case and section changed by +25 % (1e-9), the others not, exit 1 */
static void test_diff(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "diff", store, store, NULL), 0);
    assert_contains(out, "0 changed, 0 PASS → FAIL: exit 0");
    free(out), free(er);
    char *b = g_build_filename(tmp, "storeB", NULL);
    char *cmd = g_strdup_printf("cp -r '%s' '%s'", store, b);
    assert_int_equal(system(cmd), 0);
    char *rp = g_build_filename(b, "cases", "n2175", "result.json", NULL);
    json_error_t je;
    json_t *r = json_load_file(rp, 0, &je);
    assert_non_null(r);
    json_t *o = elem(r, "cylinder 4 - cylinder 5");
    const double t = num(o, "vibratory_torque_nm");
    json_object_set_new(o, "vibratory_torque_nm", json_real(1.25 * t));
    assert_int_equal(json_dump_file(r, rp, JSON_INDENT(1) | JSON_REAL_PRECISION(17)), 0);
    json_decref(r);
    assert_int_equal(tvt_run_tvcert(&out, &er, "diff", store, b, "--json", NULL), 1);
    json_t *d = json_loads(out, 0, &je);
    assert_non_null(d);
    assert_int_equal(json_integer_value(json_object_get(d, "changed")), 1);
    size_t i;
    json_t *row;
    int seen = 0;
    json_array_foreach(json_object_get(d, "cases"), i, row) {
        int ch = json_is_true(json_object_get(row, "changed"));
        const char *sec = json_string_value(json_object_get(row, "section"));
        const char *id = json_string_value(json_object_get(row, "id"));
        int want = !strcmp(id, "n2175") && !strcmp(sec, "crankpin oil hole, throw 4");
        assert_int_equal(ch, want);
        if (want) assert_close(num(row, "rel_change"), 0.25, 1e-9, 0), seen = 1;
    }
    assert_true(seen);
    json_decref(d);
    free(out), free(er);
    /* a foreign pair: a line survey against a folder that is not one */
    assert_int_equal(tvt_run_tvcert(NULL, &er, "diff", store, tmp, NULL), 2);
    assert_contains(er, "is a line survey");
    free(er);
    g_free(rp), g_free(cmd), g_free(b);
}

/* a shaft given by geometry (the flywheel shaft of the in-line six as a hollow 85/30 mm shaft):
 * its element stress in result.json is T·(D/2)/J with J = π(D⁴ − d⁴)/32 (1e-12), and a section
 * on it without diameter_mm takes those diameters */
static void test_geometry(void **state)
{
    (void)state;
    char *cmd = g_strdup_printf("cp -r cases/engines/inline6-diesel '%s/'", tmp);
    assert_int_equal(system(cmd), 0);
    g_free(cmd);
    char *eng = tvt_variant(ENG, tmp, "geo.yaml",
                            "to: flywheel, stiffness_nm_per_rad: 1.976e6}",
                            "to: flywheel, geometry: {length_mm: 204.26, outer_diameter_mm: 85, "
                            "inner_diameter_mm: 30, shear_modulus_gpa: 80}}");
    char *text = tvt_read_file(MX);
    GString *g = g_string_new(text);
    char *e = g_strdup_printf("engine: %s", eng);
    assert_true(g_string_replace(g, "engine: ../engines/inline6-diesel.yaml", e, 1) == 1);
    assert_true(g_string_replace(g, "speeds_rpm: {from: 1000, to: 2550, step: 25}", "speeds_rpm: [1500]", 1) == 1);
    assert_true(g_string_replace(g, "      element: cylinder 6 - flywheel\n      diameter_mm:\n        outer: 85\n"
                                    "        inner: 0\n", "      element: cylinder 6 - flywheel\n      not_here:\n", 1) == 1);
    assert_true(g_string_replace(g, "      not_here:\n        source: >-\n          [assumption: no drawing] main journal 85 mm, solid: 0.81 x bore, typical of 100 - 110 mm\n"
                                    "          bore truck diesels\n", "", 1) == 1);
    char *m = tvt_write_file(tmp, "geo-matrix.yaml", g->str);
    char *dir = g_build_filename(tmp, "geo-store", NULL), *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "run", m, "-q", "--out", dir, NULL);
    if (rc != 0 && rc != 1) fprintf(stderr, "%s\n%s\n", out, er);
    assert_true(rc == 0 || rc == 1);
    char *rp = g_build_filename(dir, "cases", "n1500", "result.json", NULL),
         *mp = g_build_filename(dir, "manifest.json", NULL);
    json_error_t je;
    json_t *r = json_load_file(rp, 0, &je), *mf = json_load_file(mp, 0, &je);
    assert_non_null(r);
    assert_non_null(mf);
    const double D = 0.085, d = 0.030, J = M_PI * (pow(D, 4) - pow(d, 4)) / 32;
    json_t *o = elem(r, "cylinder 6 - flywheel");
    const double T = num(o, "vibratory_torque_nm"), Tm = num(o, "mean_torque_nm");
    assert_close(num(o, "stress_per_nm_mpa"), (D / 2) / J * 1e-6, 1e-12, 0);
    assert_close(num(o, "vibratory_stress_mpa"), T * (D / 2) / J * 1e-6, 1e-12, 0);
    assert_close(num(o, "mean_stress_mpa"), Tm * (D / 2) / J * 1e-6, 1e-12, 0);
    assert_null(json_object_get(o, "stress"));
    /* the section on it: the element's diameters, K_f 1 + 0.95·0.55 */
    json_t *s = json_array_get(json_object_get(json_array_get(json_object_get(mf, "cases"), 0), "sections"), 1);
    assert_string_equal(json_string_value(json_object_get(s, "name")), "rear main journal fillet");
    assert_close(num(s, "notch_vibratory_mpa"), T * (D / 2) / J * 1e-6 * (1 + 0.95 * 0.55), 1e-12, 0);
    /* the other elements are still given by stiffness only */
    assert_string_equal(json_string_value(json_object_get(elem(r, "cylinder 5 - cylinder 6"), "stress")),
                        "no stress: stiffness only");
    json_decref(r), json_decref(mf);
    free(out), free(er), free(m), free(text), free(eng);
    g_free(rp), g_free(mp), g_free(dir), g_free(e);
    g_string_free(g, TRUE);
}

/* restricted ranges and their cause on hand-made results (no simulation): one section of 1 MPa
 * per N·m and a 10 MPa allowable, vibratory 8, 12, 8 N·m at 2150, 2175, 2200 rev/min: the band
 * is 2162.5 – 2187.5 by linear interpolation (1e-12); order 6 dominating with a mode of 215 –
 * 220 Hz over a revolution (216.6 at the mean inertia): a resonance of mode 1 at 60·216.6/6
 * rev/min; with order 4.5 dominating (no critical speed of it there: 2867 – 2933) resonance + load
 * while order 6 keeps 10 % of the allowable, a load band once it does not */
static void test_bands(void **state)
{
    (void)state;
    crit_limits l = tvt_hand_limits();
    l.nsec = 1;
    memset(&l.sec[0], 0, sizeof l.sec[0]);
    snprintf(l.sec[0].name, sizeof l.sec[0].name, "hand");
    l.sec[0].segment = 0, l.sec[0].stress_per_nm = 1e6, l.sec[0].kf_notch = 1, l.sec[0].k_size = 1;
    l.sec[0].allowable_mpa = 10;
    l.mean_stress = CRIT_MEAN_NONE, l.tach_rpm = 0, l.freq_pct = 0;
    ls_result *c = calloc(3, sizeof *c);
    const double rpm[] = {2150, 2175, 2200}, vib[] = {8, 12, 8};
    for (int i = 0; i < 3; i++) {
        c[i].rpm = rpm[i], c[i].status = LS_OK, c[i].nelem = 1, c[i].nharm = 24, c[i].nu = 0.5;
        c[i].elem[0].vib = vib[i], c[i].elem[0].mean = 0;
        c[i].elem[0].amp[11] = 5, c[i].elem[0].amp[8] = 1; /* orders 6 and 4.5 */
        ls_assess(&l, &c[i]);
    }
    assert_string_equal(c[1].verdict.verdict, "FAIL");
    assert_close(c[1].a[0].margin, 10.0 / 12 - 1, 1e-12, 0);
    double fmin = 215, fmax = 220, fmean = 216.6;
    e2_modes m = {.nmodes = 1, .f_min = &fmin, .f_max = &fmax, .f_at_mean = &fmean};
    crit_band b[4];
    assert_int_equal(ls_bands(&l, c, 3, &m, b, 4), 1);
    assert_close(b[0].rpm_lo, 2162.5, 1e-12, 0);
    assert_close(b[0].rpm_hi, 2187.5, 1e-12, 0);
    assert_int_equal(b[0].kind, CRIT_BAND_RESONANCE);
    assert_close(b[0].order, 6, 1e-12, 0);
    assert_int_equal(b[0].mode, 1);
    assert_close(b[0].crit_rpm, 60 * 216.6 / 6, 1e-12, 0);
    assert_false(b[0].load_too);
    /* order 4.5 now dominates, but order 6 (5 MPa, 50 % of the allowable 10) is still resonant:
     * resonance + load */
    for (int i = 0; i < 3; i++)
        c[i].elem[0].amp[8] = 9;
    assert_int_equal(ls_bands(&l, c, 3, &m, b, 4), 1);
    assert_int_equal(b[0].kind, CRIT_BAND_RESONANCE);
    assert_true(b[0].load_too);
    assert_close(b[0].order, 6, 1e-12, 0);
    assert_close(b[0].res_mpa[0], 5, 1e-12, 0);
    assert_close(b[0].dom_order, 4.5, 1e-12, 0);
    /* order 6 at 0.9 MPa, below 10 % of the allowable: load, dominated by 4.5 */
    for (int i = 0; i < 3; i++)
        c[i].elem[0].amp[11] = 0.9;
    assert_int_equal(ls_bands(&l, c, 3, &m, b, 4), 1);
    assert_int_equal(b[0].kind, CRIT_BAND_LOAD);
    assert_close(b[0].order, 4.5, 1e-12, 0);
    free(c);
}

static void refused(const char *name, const char *speeds, const char *from, const char *to,
                    const char *needle)
{
    char *p = variant(name, speeds, from, to), *er = NULL;
    assert_int_equal(tvt_run_tvcert(NULL, &er, "check", p, NULL), 2);
    char *where = g_strdup_printf("%s:", p);
    assert_contains(er, where);
    assert_contains(er, needle);
    g_free(where);
    free(er), free(p);
}

/* a line whose loads include a propeller: the survey's one pitch reaches every case (its result
 * records it, its hash covers it), and a matrix without it — or with two — is refused */
static void test_propeller_pitch(void **state)
{
    (void)state;
    char *sub = g_build_filename(tmp, "prop", NULL);
    const char *csv[] = {"inline6-diesel/pressure-curve.csv", "boxer4-gearbox-example/peak-pressure.csv"};
    for (int i = 0; i < 2; i++) {
        char *src = g_build_filename("cases/engines", csv[i], NULL), *t = tvt_read_file(src);
        assert_non_null(t);
        char *dst = g_build_filename(sub, csv[i], NULL), *dd = g_path_get_dirname(dst);
        g_mkdir_with_parents(dd, 0755);
        assert_true(g_file_set_contents(dst, t, -1, NULL));
        g_free(src), free(t), g_free(dst), g_free(dd);
    }
    /* the boxer four (propeller pitch table at its propeller) with a dynamometer at the alternator */
    char *eng = tvt_read_file("cases/engines/boxer4-gearbox-example.yaml");
    GString *e = g_string_new(eng);
    g_string_append(e, "  - {name: dynamometer, node: alternator, law: balance}\n");
    free(tvt_write_file(sub, "e.yaml", e->str));
    g_string_free(e, TRUE), free(eng);
    char *mt = tvt_read_file(MX);
    const char *pitches[] = {"[66]", "[60]", "[60, 66]", NULL};
    char hash[2][65] = {"", ""};
    for (int k = 0; k < 4; k++) {
        GString *m = g_string_new(mt);
        assert_true(g_string_replace(m, "engine: ../engines/inline6-diesel.yaml", "engine: e.yaml", 1) == 1);
        char sp[96];
        snprintf(sp, sizeof sp, "speeds_rpm: [5000]%s%s", pitches[k] ? "\n  pitches_in: " : "",
                 pitches[k] ? pitches[k] : "");
        assert_true(g_string_replace(m, "speeds_rpm: {from: 1000, to: 2550, step: 25}", sp, 1) == 1);
        g_string_replace(m, "element: cylinder 4 - cylinder 5", "element: throw 2 - throw 3", 1);
        g_string_replace(m, "element: cylinder 6 - flywheel", "element: throw 4 - drive gear", 1);
        g_string_replace(m, "element: gear train - cylinder 1", "element: alternator - throw 1", 1);
        char name[32];
        snprintf(name, sizeof name, "m%d.yaml", k);
        char *mp = tvt_write_file(sub, name, m->str), *er = NULL, *out = NULL;
        g_string_free(m, TRUE);
        if (k >= 2) { /* two pitches, none */
            assert_int_equal(tvt_run_tvcert(NULL, &er, "check", mp, NULL), 2);
            assert_contains(er, k == 2 ? "axes.pitches_in: one pitch per line survey"
                                       : "axes.pitches_in: missing required key");
            free(er), free(mp);
            continue;
        }
        char *st = g_build_filename(sub, k ? "st60" : "st66", NULL);
        int rc = tvt_run_tvcert(&out, &er, "run", mp, "--out", st, "-q", NULL);
        if (rc > 1) print_error("%s%s", out, er);
        assert_true(rc == 0 || rc == 1);
        char *rp = g_build_filename(st, "cases", "n5000", "result.json", NULL);
        json_t *j = json_load_file(rp, 0, NULL);
        assert_non_null(j);
        assert_string_equal(json_string_value(json_object_get(j, "status")), "ok");
        assert_close(json_number_value(json_object_get(j, "pitch_in")), k ? 60 : 66, 0, 0);
        snprintf(hash[k], 65, "%s", json_string_value(json_object_get(j, "hash")));
        json_decref(j);
        g_free(rp), g_free(st), free(out), free(er), free(mp);
    }
    assert_string_not_equal(hash[0], hash[1]);
    /* the parametric pressure law at a load fraction (its throttle): the same survey runs, the
     * load fraction recorded; no pressure file is copied (the law is in the engine file) */
    char *pe = tvt_read_file("cases/engines/boxer4-gearbox-parametric.yaml");
    GString *e2 = g_string_new(pe);
    g_string_append(e2, "  - {name: dynamometer, node: alternator, law: balance}\n");
    free(tvt_write_file(sub, "ep.yaml", e2->str));
    g_string_free(e2, TRUE), free(pe);
    GString *m = g_string_new(mt);
    g_string_replace(m, "engine: ../engines/inline6-diesel.yaml", "engine: ep.yaml", 1);
    g_string_replace(m, "speeds_rpm: {from: 1000, to: 2550, step: 25}",
                     "speeds_rpm: [4500]\n  pitches_in: [66]\n  load_fraction: 1", 1);
    g_string_replace(m, "element: cylinder 4 - cylinder 5", "element: throw 2 - throw 3", 1);
    g_string_replace(m, "element: cylinder 6 - flywheel", "element: throw 4 - drive gear", 1);
    g_string_replace(m, "element: gear train - cylinder 1", "element: alternator - throw 1", 1);
    char *mp = tvt_write_file(sub, "mlaw.yaml", m->str), *st = g_build_filename(sub, "stlaw", NULL);
    g_string_free(m, TRUE);
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "run", mp, "--out", st, "-q", NULL);
    if (rc > 1) print_error("%s%s", out, er);
    assert_true(rc == 0 || rc == 1);
    char *rp = g_build_filename(st, "cases", "n4500", "result.json", NULL);
    json_t *j = json_load_file(rp, 0, NULL);
    assert_non_null(j);
    assert_string_equal(json_string_value(json_object_get(j, "status")), "ok");
    assert_close(json_number_value(json_object_get(j, "load_fraction")), 1, 0, 0);
    json_decref(j);
    g_free(rp), g_free(st), free(out), free(er), free(mp);
    free(mt), g_free(sub);
}

static void test_refuses(void **state)
{
    (void)state;
    char *out = NULL;
    assert_int_equal(tvt_run_tvcert(&out, NULL, "check", MX, NULL), 0); /* the shipped matrix */
    assert_contains(out, "matrix file OK (time-domain survey of the engine/2 line");
    assert_contains(out, "63 speeds, 1000 .. 2550 rev/min");
    free(out);
    refused("pitch.yaml", "speeds_rpm: [1500]\n  pitches_in: [6]", NULL, NULL,
            "axes.pitches_in: not for an engine/2 line survey");
    refused("trans.yaml", "speeds_rpm: [1500]\ntransients: [{from: 0.3, to: 0.6}]", NULL, NULL,
            "transients: not for an engine/2 line survey");
    refused("flex.yaml", "speeds_rpm: [1500]", "kind: full", "kind: flexible", "model.kind: must be full or rigid");
    refused("slow.yaml", "speeds_rpm: [900, 1500]", NULL, NULL,
            "axes.speeds_rpm: every speed must have the engine's pressure at the survey's load");
    refused("nodiam.yaml", "speeds_rpm: [1500]",
            "      element: gear train - cylinder 1\n      diameter_mm:\n        outer: 60\n        inner: 0\n"
            "        source: \"[assumption: no drawing] front nose 60 mm under the timing gear, solid\"\n",
            "      element: gear train - cylinder 1\n",
            "is given by stiffness only, so the section's stress needs its diameters");
    refused("noelem.yaml", "speeds_rpm: [1500]", "element: cylinder 6 - flywheel",
            "element: cylinder 6 - crankcase", "must name a shaft element");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stress_and_verdict),
        cmocka_unit_test(test_equals_simulate),
        cmocka_unit_test(test_report),
        cmocka_unit_test(test_propeller_pitch),
        cmocka_unit_test(test_result_section),
        cmocka_unit_test(test_killed),
        cmocka_unit_test(test_interrupted),
        cmocka_unit_test(test_diff),
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_bands),
        cmocka_unit_test(test_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
