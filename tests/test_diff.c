/* tvcert diff (issue 6): two result stores compared case by case, through the binary.
 *
 * The smoke matrix is run once for revision A (smoke.yaml) and once for revision B
 * (smoke-revB.yaml: step 2 spline root 6.0 -> 6.5 mm).  Every other store is a copy of A's edited
 * by a known amount (fixtures copied fresh per test), or a run of a matrix variant.  Checked: a
 * store against itself (exit 0, nothing flagged); A against B (the changed parameters by exact JSON
 * path, the flagged cases and the exit status recomputed here from the two manifests' own
 * assessments, the natural frequencies and critical speeds, the PDF); a missing, an extra and a
 * renamed case; a change just under and just over the relative and absolute tolerances; PASS ->
 * FAIL (exit 3) and restricted ranges that appear, vanish and move; incomparable stores (limits of
 * a real variant run, axes, model) with exit 2 naming the difference; bad input (no store, no
 * manifest, incomplete, corrupt). */
#include "tv_test.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *tmp, *store_a, *store_b;

/* ---- helpers ------------------------------------------------------------------------------- */

/* tvcert diff A B --json [extra args]: the parsed JSON (caller decrefs) and the exit status */
static json_t *diff_json(const char *a, const char *b, int *rc, const char *x1, const char *x2)
{
    char *out = NULL, *err = NULL;
    *rc = tvt_run_tvcert(&out, &err, "diff", a, b, "--json", x1, x2, NULL);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    if (!j)
        print_error("diff --json output is not JSON (%s): exit %d\n%s\nstderr:\n%s\n", je.text, *rc,
                    out, err);
    assert_non_null(j);
    assert_int_equal(json_integer_value(json_object_get(j, "exit_status")), *rc);
    free(out), free(err);
    return j;
}

static void copy_tree(const char *from, const char *to)
{
    char *argv[] = {"/bin/cp", "-a", (char *)from, (char *)to, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
}

/* a fresh copy of store A (caller frees the path) */
static char *copy_of_a(const char *name)
{
    char *d = g_build_filename(tmp, name, NULL);
    tvt_rmtree(d);
    copy_tree(store_a, d);
    return d;
}

static json_t *load(const char *dir, const char *rel)
{
    char *p = g_build_filename(dir, rel, NULL);
    json_t *j = json_load_file(p, 0, NULL);
    if (!j) print_error("cannot read %s\n", p);
    assert_non_null(j);
    g_free(p);
    return j;
}

static void save(const char *dir, const char *rel, json_t *j)
{
    char *p = g_build_filename(dir, rel, NULL);
    assert_int_equal(
        json_dump_file(j, p, JSON_INDENT(1) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17)), 0);
    g_free(p);
}

/* the manifest entry of case id */
static json_t *manifest_case(json_t *m, const char *id)
{
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(m, "cases"), i,
                       e) if (!strcmp(json_string_value(json_object_get(e, "id")), id)) return e;
    return NULL;
}

/* multiply a case's alternating shear (result.json) by f */
static void scale_alternating(const char *dir, const char *id, double f)
{
    char *rel = g_strdup_printf("cases/%s/result.json", id);
    json_t *r = load(dir, rel);
    json_t *sh = json_object_get(r, "shear_mpa");
    double alt = json_number_value(json_object_get(sh, "alternating"));
    json_object_set_new(sh, "alternating", json_real(alt * f));
    save(dir, rel, r);
    json_decref(r);
    g_free(rel);
}

/* The manifest of an edited store written again by the store's own writer (a merge run finds
 * every case cached: the edited results are assessed again and the restricted bands, which the
 * manifest holds, computed from them). */
static void rewrite_manifest(const char *dir)
{
    char *err = NULL;
    int rc = tvt_run_tvcert(NULL, &err, "run", "cases/matrices/smoke.yaml", "--out", dir, "--merge",
                            "-q", NULL);
    if (rc) print_error("merge %s: %s\n", dir, err ? err : "");
    free(err);
    assert_int_equal(rc, 0);
}

/* the entry of cases[] of a diff JSON whose id_a is id */
static json_t *diff_case(json_t *d, const char *id)
{
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(d, "cases"), i,
                       e) if (!strcmp(json_string_value(json_object_get(e, "id_a")), id)) return e;
    print_error("case %s not in the diff\n", id);
    fail();
    return NULL;
}

static int is_flagged(json_t *d, const char *id)
{
    return json_is_true(json_object_get(diff_case(d, id), "flagged"));
}

static long long summary_int(json_t *d, const char *k)
{
    json_t *v = json_object_get(json_object_get(d, "summary"), k);
    assert_true(json_is_integer(v));
    return json_integer_value(v);
}

/* ids of a JSON array of {id: ...} joined with "," */
static char *ids_of(json_t *a)
{
    GString *s = g_string_new(NULL);
    size_t i;
    json_t *e;
    json_array_foreach(a, i, e) g_string_append_printf(s, "%s%s", i ? "," : "",
                                                       json_string_value(json_object_get(e, "id")));
    return g_string_free(s, FALSE);
}

/* the incomparable[] entry with this path */
static json_t *incomp_entry(json_t *d, const char *path)
{
    size_t i;
    json_t *e;
    json_array_foreach(
        json_object_get(d, "incomparable"), i,
        e) if (!strcmp(json_string_value(json_object_get(e, "path")), path)) return e;
    return NULL;
}

/* ---- fixtures ------------------------------------------------------------------------------- */

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("diff");
    if (!tmp) return -1;
    store_a = g_build_filename(tmp, "smoke-A", NULL);
    store_b = g_build_filename(tmp, "smoke-B", NULL);
    char *e = NULL;
    int rc = tvt_run_tvcert(NULL, &e, "run", "cases/matrices/smoke.yaml", "--out", store_a, "-q", NULL);
    if (rc == 0) {
        free(e);
        rc =
            tvt_run_tvcert(NULL, &e, "run", "cases/matrices/smoke-revB.yaml", "--out", store_b, "-q", NULL);
    }
    if (rc) fprintf(stderr, "# setup: tvcert run failed (%d): %s\n", rc, e);
    free(e);
    return rc ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    g_free(store_a);
    g_free(store_b);
    return 0;
}

/* ---- tests ---------------------------------------------------------------------------------- */

static void test_self(void **state)
{
    (void)state;
    int rc;
    json_t *d = diff_json(store_a, store_a, &rc, NULL, NULL);
    assert_int_equal(rc, 0);
    assert_true(json_is_true(json_object_get(d, "comparable")));
    assert_int_equal(json_array_size(json_object_get(d, "changed_parameters")), 0);
    assert_int_equal(json_array_size(json_object_get(d, "only_in_a")), 0);
    assert_int_equal(json_array_size(json_object_get(d, "only_in_b")), 0);
    assert_int_equal(json_array_size(json_object_get(d, "cases")), 6);
    assert_int_equal(summary_int(d, "matched"), 6);
    /* the smoke survey's one UNREACHABLE case has no stress on either side: matched, but neither
     * compared nor within; the survey's tally adds up to its cases */
    long long unreach = json_integer_value(json_object_get(
        json_object_get(json_object_get(d, "a"), "verdicts"), "UNREACHABLE"));
    assert_int_equal(unreach, 1);
    assert_int_equal(summary_int(d, "no_numbers"), unreach);
    assert_int_equal(summary_int(d, "compared"), 6 - unreach);
    assert_int_equal(summary_int(d, "within_tolerance"), 6 - unreach);
    assert_int_equal(summary_int(d, "matched_sensitivity"), 0);
    for (int k = 0; k < 2; k++) {
        json_t *sd = json_object_get(d, k ? "b" : "a");
        long long sum = 0;
        const char *key;
        json_t *v;
        json_object_foreach(json_object_get(sd, "verdicts"), key, v) sum += json_integer_value(v);
        assert_int_equal(sum, json_integer_value(json_object_get(sd, "survey_cases")));
        assert_int_equal(json_integer_value(json_object_get(sd, "survey_cases")) +
                             json_integer_value(json_object_get(sd, "sensitivity_cases")),
                         json_integer_value(json_object_get(sd, "cases")));
    }
    assert_int_equal(summary_int(d, "flagged"), 0);
    assert_int_equal(summary_int(d, "verdict_changes"), 0);
    assert_int_equal(summary_int(d, "critical_speeds_moved"), 0);
    assert_int_equal(summary_int(d, "natural_frequencies_changed"), 0);
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(d, "cases"), i, e)
    {
        assert_false(json_is_true(json_object_get(e, "flagged")));
        json_t *alt = json_object_get(e, "shear_alternating_mpa");
        if (!json_is_null(json_object_get(alt, "delta")))
            assert_true(json_number_value(json_object_get(alt, "delta")) == 0);
    }
    json_decref(d);
    char *out = NULL;
    rc = tvt_run_tvcert(&out, NULL, "diff", store_a, store_a, NULL);
    assert_int_equal(rc, 0);
    assert_contains(out, "Changed input parameters: 0");
    assert_contains(out, "Result: exit 0");
    free(out);
}

/* the exit status from the two manifests' own assessments (the store's, not the diff's numbers):
 * 3 if a case PASS in A is FAIL in B, else 1 if a verdict or an alternating stress changed beyond
 * tolerance, else 0 */
static int expected_exit(const char *a, const char *b, double rel, double abs_mpa, GPtrArray *moved)
{
    json_t *ma = load(a, "manifest.json"), *mb = load(b, "manifest.json");
    int p2f = 0, changed = 0;
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(ma, "cases"), i, e)
    {
        const char *id = json_string_value(json_object_get(e, "id"));
        json_t *f = manifest_case(mb, id);
        assert_non_null(f); /* same matrix: same ids */
        json_t *aa = json_object_get(e, "assessment"), *ab = json_object_get(f, "assessment");
        const char *va = json_string_value(json_object_get(aa, "verdict"));
        const char *vb = json_string_value(json_object_get(ab, "verdict"));
        p2f += !strcmp(va, "PASS") && !strcmp(vb, "FAIL");
        int c = strcmp(va, vb) != 0;
        json_t *xa = json_object_get(aa, "alternating_mpa"),
               *xb = json_object_get(ab, "alternating_mpa");
        if (json_is_number(xa) && json_is_number(xb)) {
            double x = json_number_value(xa), y = json_number_value(xb);
            if (fabs(y - x) > rel * fabs(x) && fabs(y - x) > abs_mpa) c = 1;
        }
        if (c) g_ptr_array_add(moved, g_strdup(id));
        changed += c;
    }
    json_decref(ma), json_decref(mb);
    return p2f ? 3 : changed ? 1 : 0;
}

static void test_rev_a_rev_b(void **state)
{
    (void)state;
    int rc;
    json_t *d = diff_json(store_a, store_b, &rc, NULL, NULL);
    /* the changed parameters, by exact JSON path, physical first */
    json_t *p = json_object_get(d, "changed_parameters");
    int found_r = 0, found_i = 0, physical = 0;
    size_t i;
    json_t *e;
    json_array_foreach(p, i, e)
    {
        const char *path = json_string_value(json_object_get(e, "path"));
        const char *src = json_string_value(json_object_get(e, "source"));
        physical += !json_is_true(json_object_get(e, "documentary"));
        if (!strcmp(path, "crankshaft.segments[1].radius_stiffness_mm")) {
            found_r = 1;
            assert_string_equal(src, "engine");
            assert_string_equal(json_string_value(json_object_get(e, "a")), "6");
            assert_string_equal(json_string_value(json_object_get(e, "b")), "6.5");
            assert_false(json_is_true(json_object_get(e, "documentary")));
        }
        if (!strcmp(path, "crankshaft.segments[1].inertia_kg_m2")) {
            found_i = 1;
            assert_string_equal(json_string_value(json_object_get(e, "a")), "7.6e-07");
            assert_string_equal(json_string_value(json_object_get(e, "b")), "8.27e-07");
        }
        if (!strcmp(path, "revision")) assert_true(json_is_true(json_object_get(e, "documentary")));
    }
    assert_true(found_r && found_i);
    assert_int_equal(physical, 2); /* nothing else of the physics changed */
    assert_int_equal(summary_int(d, "changed_parameters_physical"), 2);
    /* the exit status and the changed cases, recomputed from the manifests */
    GPtrArray *moved = g_ptr_array_new_with_free_func(g_free);
    int want = expected_exit(store_a, store_b, 0.01, 0.1, moved);
    print_message("# rev A vs rev B: %u case(s) moved by the manifests' assessments, exit %d "
                  "expected, %d given\n",
                  moved->len, want, rc);
    assert_true(want == 1 || want == 3); /* a stiffer shaft moves the stresses */
    assert_int_equal(rc, want);
    for (guint k = 0; k < moved->len; k++)
        assert_true(is_flagged(d, moved->pdata[k]));
    assert_int_equal(summary_int(d, "pass_to_fail") > 0, want == 3);
    /* a flagged case is flagged for a reason the JSON states; tiers never go back up */
    long long prev_tier = 0, nflag = 0;
    json_array_foreach(json_object_get(d, "cases"), i, e)
    {
        long long tier = json_integer_value(json_object_get(e, "tier"));
        assert_true(tier >= prev_tier);
        prev_tier = tier;
        assert_int_equal(json_integer_value(json_object_get(e, "rank")), (long long)i + 1);
        if (json_is_true(json_object_get(e, "flagged"))) {
            nflag++;
            assert_true(json_array_size(json_object_get(e, "changes")) > 0);
        }
    }
    assert_int_equal(nflag, summary_int(d, "flagged"));
    assert_true(nflag >= (long long)moved->len);
    /* the fundamental: stiffer step 2 raises it by ~8 %; every critical speed in range moves */
    json_t *m1 = json_array_get(json_object_get(d, "natural_frequencies"), 0);
    assert_true(json_is_true(json_object_get(m1, "flagged")));
    assert_between(json_number_value(json_object_get(json_object_get(m1, "f_min_hz"), "rel")), 0.06,
                   0.10);
    assert_true(summary_int(d, "critical_speeds_moved") > 10);
    json_t *cm = json_array_get(json_object_get(json_object_get(d, "critical_speeds"), "moved"), 0);
    assert_true(json_number_value(json_object_get(json_object_get(cm, "rpm"), "delta")) > 0);
    /* inputs with their hashes */
    assert_int_equal(strlen(json_string_value(json_object_get(
                         json_object_get(json_object_get(d, "b"), "engine"), "sha256"))),
                     64);
    assert_string_equal(json_string_value(json_object_get(
                            json_object_get(json_object_get(d, "b"), "engine"), "revision")),
                        "B");
    g_ptr_array_free(moved, TRUE);
    json_decref(d);
    /* the text report and the PDF */
    char *pdf = g_build_filename(tmp, "AB", "diff.pdf", NULL), *out = NULL, *err = NULL;
    rc = tvt_run_tvcert(&out, &err, "diff", store_a, store_b, "-o", pdf, NULL);
    assert_int_equal(rc, want);
    assert_contains(out, "engine  crankshaft.segments[1].radius_stiffness_mm: 6 → 6.5");
    assert_contains(out, "revision: \"A\" → \"B\"   (documentary)");
    assert_contains(out, "Result: exit ");
    assert_true(g_file_test(pdf, G_FILE_TEST_EXISTS));
    char *exe = g_find_program_in_path("pdftotext");
    if (exe) {
        char *argv[] = {exe, "-layout", pdf, "-", NULL};
        char *txt = NULL;
        assert_int_equal(tvt_run_argv(&txt, NULL, argv), 0);
        assert_contains(txt, "Changed input parameters");
        assert_contains(txt, "crankshaft.segments[1].radius_stiffness_mm");
        assert_contains(txt, "Natural frequencies and critical speeds");
        assert_contains(txt, "Page 1 of");
        free(txt);
        g_free(exe);
    }
    free(out), free(err), g_free(pdf);
}

static void test_missing_extra_renamed(void **state)
{
    (void)state;
    char *x = copy_of_a("missing-extra");
    json_t *m = load(x, "manifest.json");
    json_t *cases = json_object_get(m, "cases");
    /* p8-n3000 missing */
    size_t i;
    json_t *e;
    json_array_foreach(cases, i,
                       e) if (!strcmp(json_string_value(json_object_get(e, "id")), "p8-n3000"))
    {
        json_array_remove(cases, i);
        break;
    }
    char *gone = g_build_filename(x, "cases", "p8-n3000", NULL);
    tvt_rmtree(gone);
    g_free(gone);
    /* p6-n5000 renamed: the same settings under another id still match */
    json_object_set_new(manifest_case(m, "p6-n5000"), "id", json_string("p6-n5000-renamed"));
    char *from = g_build_filename(x, "cases", "p6-n5000", NULL);
    char *to = g_build_filename(x, "cases", "p6-n5000-renamed", NULL);
    assert_int_equal(g_rename(from, to), 0);
    json_t *r = load(x, "cases/p6-n5000-renamed/result.json");
    json_object_set_new(r, "id", json_string("p6-n5000-renamed"));
    save(x, "cases/p6-n5000-renamed/result.json", r);
    json_decref(r);
    /* p6-n4000 extra: p6-n3000's result at another target speed */
    json_t *extra = json_deep_copy(manifest_case(m, "p6-n3000"));
    json_object_set_new(extra, "id", json_string("p6-n4000"));
    json_object_set_new(
        extra, "hash",
        json_string("4000400040004000400040004000400040004000400040004000400040004000"));
    json_object_set_new(json_object_get(extra, "settings"), "target_rpm", json_real(4000));
    json_array_append_new(cases, extra);
    save(x, "manifest.json", m);
    json_decref(m);
    char *src = g_build_filename(x, "cases", "p6-n3000", NULL);
    char *dst = g_build_filename(x, "cases", "p6-n4000", NULL);
    copy_tree(src, dst);
    r = load(x, "cases/p6-n4000/result.json");
    json_object_set_new(r, "id", json_string("p6-n4000"));
    json_object_set_new(
        r, "hash", json_string("4000400040004000400040004000400040004000400040004000400040004000"));
    json_object_set_new(json_object_get(r, "case"), "target_rpm", json_real(4000));
    save(x, "cases/p6-n4000/result.json", r);
    json_decref(r);

    int rc;
    json_t *d = diff_json(store_a, x, &rc, NULL, NULL);
    assert_int_equal(rc, 1);
    char *oa = ids_of(json_object_get(d, "only_in_a")),
         *ob = ids_of(json_object_get(d, "only_in_b"));
    assert_string_equal(oa, "p8-n3000");
    assert_string_equal(ob, "p6-n4000");
    assert_int_equal(summary_int(d, "only_in_a"), 1);
    assert_int_equal(summary_int(d, "only_in_b"), 1);
    json_t *ren = diff_case(d, "p6-n5000");
    assert_string_equal(json_string_value(json_object_get(ren, "id_b")), "p6-n5000-renamed");
    assert_false(json_is_true(json_object_get(ren, "flagged")));
    assert_int_equal(summary_int(d, "flagged"), 0);
    json_decref(d);
    char *out = NULL;
    rc = tvt_run_tvcert(&out, NULL, "diff", store_a, x, NULL);
    assert_int_equal(rc, 1);
    assert_contains(out, "only in A  p8-n3000");
    assert_contains(out, "only in B  p6-n4000");
    free(out), free(oa), free(ob), g_free(src), g_free(dst), g_free(from), g_free(to), g_free(x);
}

/* input changes that leave the results alone: listed, key by key, but exit 0 */
static void test_parameters_only(void **state)
{
    (void)state;
    char *x = copy_of_a("params");
    json_t *m = load(x, "manifest.json");
    json_t *ed = json_object_get(json_object_get(m, "engine"), "data");
    json_object_set_new(json_object_get(ed, "crankshaft"), "shear_modulus_gpa", json_real(81.25));
    json_t *pt = json_object_get(json_object_get(ed, "propeller"), "pitch_table");
    json_array_append_new(
        pt, json_pack("{s:f, s:f, s:f}", "pitch_in", 10.0, "a1_nm_s", 1.05e-3, "a2_nm_s2", 1.5e-5));
    json_object_del(json_object_get(ed, "damping"), "zeta_internal_modes");
    json_array_append_new(json_object_get(m, "inputs"),
                          json_pack("{s:s, s:s, s:s, s:s}", "role", "polar", "path", "p.csv",
                                    "sha256", "ab12", "copy", "inputs/p.csv"));
    save(x, "manifest.json", m);
    json_decref(m);
    int rc;
    json_t *d = diff_json(store_a, x, &rc, NULL, NULL);
    assert_int_equal(rc, 0);
    assert_int_equal(summary_int(d, "changed_parameters"), 4);
    const char *want[4][4] = {{"engine", "crankshaft.shear_modulus_gpa", "80", "81.25"},
                              {"engine", "damping.zeta_internal_modes", "0", NULL},
                              {"engine", "propeller.pitch_table[3]", NULL,
                               "{\"a1_nm_s\":0.00105,\"a2_nm_s2\":1.5e-5,\"pitch_in\":10.0}"},
                              {"inputs", "inputs/p.csv.sha256", NULL, "\"ab12\""}};
    for (int k = 0; k < 4; k++) {
        json_t *e = json_array_get(json_object_get(d, "changed_parameters"), (size_t)k);
        assert_string_equal(json_string_value(json_object_get(e, "source")), want[k][0]);
        assert_string_equal(json_string_value(json_object_get(e, "path")), want[k][1]);
        for (int s = 0; s < 2; s++) {
            json_t *v = json_object_get(e, s ? "b" : "a");
            if (want[k][2 + s])
                assert_string_equal(json_string_value(v), want[k][2 + s]);
            else
                assert_true(json_is_null(v));
        }
    }
    json_decref(d);
    tvt_rmtree(x);
    g_free(x);
}

static void test_tolerances(void **state)
{
    (void)state;
    /* p6-n3000: alternating ~26 MPa, so 1 % is ~0.26 MPa, above the 0.1 MPa absolute tolerance */
    char *under = copy_of_a("tol-under"), *over = copy_of_a("tol-over");
    scale_alternating(under, "p6-n3000", 1.0095);
    scale_alternating(over, "p6-n3000", 1.0105);
    int rc;
    json_t *d = diff_json(store_a, under, &rc, NULL, NULL);
    assert_int_equal(rc, 0);
    assert_false(is_flagged(d, "p6-n3000"));
    json_t *alt = json_object_get(diff_case(d, "p6-n3000"), "shear_alternating_mpa");
    assert_close(json_number_value(json_object_get(alt, "rel")), 0.0095, 1e-9, 0);
    json_decref(d);

    d = diff_json(store_a, over, &rc, NULL, NULL);
    assert_int_equal(rc, 1);
    assert_true(is_flagged(d, "p6-n3000"));
    assert_int_equal(summary_int(d, "flagged"), 1);
    json_t *c = diff_case(d, "p6-n3000");
    assert_int_equal(json_integer_value(json_object_get(c, "rank")), 1);
    alt = json_object_get(c, "shear_alternating_mpa");
    assert_close(json_number_value(json_object_get(alt, "rel")), 0.0105, 1e-9, 0);
    assert_true(json_is_true(json_object_get(alt, "flagged")));
    assert_true(json_is_true(json_object_get(json_object_get(c, "margin"), "flagged")));
    assert_contains(json_string_value(json_array_get(json_object_get(c, "changes"), 0)),
                    "alternating shear");
    double delta = json_number_value(json_object_get(alt, "delta"));
    json_decref(d);

    /* the same change against a 1.1 % relative tolerance: within */
    d = diff_json(store_a, over, &rc, "--rel-tol", "0.011");
    assert_int_equal(rc, 0);
    json_decref(d);
    /* and against an absolute tolerance just above / below its Δ (MPa) */
    char above[32], below[32];
    snprintf(above, sizeof above, "%.6f", delta * 1.02);
    snprintf(below, sizeof below, "%.6f", delta * 0.98);
    d = diff_json(store_a, over, &rc, "--abs-tol-mpa", above);
    assert_int_equal(rc, 0);
    assert_false(is_flagged(d, "p6-n3000"));
    json_decref(d);
    d = diff_json(store_a, over, &rc, "--abs-tol-mpa", below);
    assert_int_equal(rc, 1);
    assert_true(is_flagged(d, "p6-n3000"));
    json_decref(d);
    tvt_rmtree(under), tvt_rmtree(over);
    g_free(under), g_free(over);
}

/* PASS -> FAIL (exit 3) with a restricted range appearing; back (exit 1, vanished); a worse FAIL
 * (the range moves) */
static void test_verdicts_and_bands(void **state)
{
    (void)state;
    json_t *m = load(store_a, "manifest.json");
    double allow = json_number_value(
        json_object_get(json_object_get(m, "limits"), "allowable_alternating_mpa"));
    double alt = json_number_value(json_object_get(
        json_object_get(manifest_case(m, "p6-n5000"), "assessment"), "alternating_mpa"));
    json_decref(m);
    char *f1 = copy_of_a("fail1"), *f2 = copy_of_a("fail2");
    scale_alternating(f1, "p6-n5000", 1.10 * allow / alt); /* margin -0.091 */
    scale_alternating(f2, "p6-n5000", 1.30 * allow / alt); /* margin -0.231 */
    rewrite_manifest(f1); /* the bands are the manifest's (computed once, by the run) */
    rewrite_manifest(f2);
    int rc;
    json_t *d = diff_json(store_a, f1, &rc, NULL, NULL);
    assert_int_equal(rc, 3);
    json_t *c = json_array_get(json_object_get(d, "cases"), 0);
    assert_string_equal(json_string_value(json_object_get(c, "id_a")), "p6-n5000");
    assert_int_equal(json_integer_value(json_object_get(c, "tier")), 0);
    assert_string_equal(
        json_string_value(json_object_get(json_object_get(c, "verdict"), "transition")),
        "PASS → FAIL");
    assert_int_equal(summary_int(d, "pass_to_fail"), 1);
    json_t *ap = json_object_get(json_object_get(d, "bands"), "appeared");
    assert_int_equal(json_array_size(ap), 1);
    json_t *b = json_array_get(ap, 0);
    assert_close(json_number_value(json_object_get(b, "pitch_in")), 6, 0, 0);
    assert_true(json_is_true(json_object_get(b, "hi_open")));
    /* lower end: where the interpolated stress between 3000 and 5000 rev/min reaches the allowable
     */
    assert_between(json_number_value(json_object_get(b, "rpm_lo")), 3000, 5000);
    json_decref(d);

    d = diff_json(f1, store_a, &rc, NULL, NULL);
    assert_int_equal(rc, 1);
    assert_int_equal(summary_int(d, "fail_to_pass"), 1);
    assert_int_equal(json_array_size(json_object_get(json_object_get(d, "bands"), "vanished")), 1);
    json_decref(d);

    d = diff_json(f1, f2, &rc, NULL, NULL);
    assert_int_equal(rc, 1); /* FAIL in both: no margin turned negative */
    c = json_array_get(json_object_get(d, "cases"), 0);
    assert_int_equal(json_integer_value(json_object_get(c, "tier")), 2);
    assert_int_equal(summary_int(d, "worse_fail"), 1);
    json_t *mv = json_object_get(json_object_get(d, "bands"), "moved");
    assert_int_equal(json_array_size(mv), 1);
    assert_true(json_number_value(json_object_get(json_object_get(json_array_get(mv, 0), "rpm_lo"),
                                                  "delta")) < 0);
    json_decref(d);
    /* a failure that deepens within the stress tolerance (+0.5 % < 1 %) still got worse: counted
     * (worse_fail), not flagged; margins 1/1.10 − 1 = −0.090909 → 1/1.1055 − 1 = −0.095432 */
    char *f3 = copy_of_a("fail3");
    scale_alternating(f3, "p6-n5000", 1.10 * 1.005 * allow / alt);
    rewrite_manifest(f3);
    d = diff_json(f1, f3, &rc, NULL, NULL);
    c = diff_case(d, "p6-n5000");
    assert_false(json_is_true(json_object_get(c, "flagged")));
    assert_int_equal(json_integer_value(json_object_get(c, "tier")), 2);
    json_t *mg = json_object_get(c, "margin");
    assert_close(json_number_value(json_object_get(mg, "a")), 1 / 1.10 - 1, 0, 1e-5);
    assert_close(json_number_value(json_object_get(mg, "b")), 1 / 1.1055 - 1, 0, 1e-5);
    assert_int_equal(summary_int(d, "worse_fail"), 1);
    assert_int_equal(summary_int(d, "worse_fail_stress"), 0);
    assert_int_equal(summary_int(d, "within_tolerance"),
                     summary_int(d, "compared") - summary_int(d, "flagged"));
    json_decref(d);
    /* the same margin the other way (better): not worse */
    d = diff_json(f3, f1, &rc, NULL, NULL);
    assert_int_equal(summary_int(d, "worse_fail"), 0);
    json_decref(d);
    tvt_rmtree(f3);
    g_free(f3);
    char *out = NULL;
    rc = tvt_run_tvcert(&out, NULL, "diff", store_a, f1, NULL);
    assert_int_equal(rc, 3);
    assert_contains(out, "appeared  6 in");
    assert_contains(out, "PASS → FAIL");
    free(out);
    tvt_rmtree(f1), tvt_rmtree(f2);
    g_free(f1), g_free(f2);
}

static void test_incomparable(void **state)
{
    (void)state;
    /* a real run of a matrix variant: smoke.yaml with a harsher spline-root notch factor */
    char *yaml = tvt_read_file("cases/matrices/smoke.yaml");
    assert_non_null(yaml);
    char *cwd = g_get_current_dir();
    char *eng = g_strdup_printf("engine: %s/cases/engines/saito450.yaml", cwd);
    GString *v = g_string_new(yaml);
    g_string_replace(v, "kt: 2.8,", "kt: 3.0,", 1);
    g_string_replace(v, "engine: ../engines/saito450.yaml", eng, 1);
    g_string_replace(v, "name: smoke", "name: smoke-kf28", 1);
    char *cap = g_strdup_printf("capture: %s/cases/measurements/", cwd);
    g_string_replace(v, "capture: ../measurements/", cap, 0);
    g_free(cap);
    char *mpath = tvt_write_file(tmp, "smoke-kf28.yaml", v->str);
    char *kf = g_build_filename(tmp, "smoke-kf28", NULL);
    char *err = NULL;
    assert_int_equal(tvt_run_tvcert(NULL, &err, "run", mpath, "--out", kf, "-q", NULL), 0);
    free(err);
    int rc;
    json_t *d = diff_json(store_a, kf, &rc, NULL, NULL);
    assert_int_equal(rc, 2);
    assert_false(json_is_true(json_object_get(d, "comparable")));
    /* K_t 2.8 -> 3.0 gives K_f = 1 + 0.85 (K_t - 1): 2.53 -> 2.7 */
    json_t *e = incomp_entry(d, "limits.factors.notch_kf");
    assert_non_null(e);
    assert_string_equal(json_string_value(json_object_get(e, "a")), "2.53");
    assert_string_equal(json_string_value(json_object_get(e, "b")), "2.7");
    assert_non_null(incomp_entry(d, "limits.notch.kt"));
    assert_non_null(incomp_entry(d, "limits.allowable_alternating_mpa"));
    assert_null(incomp_entry(d, "engine")); /* the engine path is documentary */
    assert_int_equal(json_array_size(json_object_get(d, "cases")), 0);
    json_decref(d);
    rc = tvt_run_tvcert(NULL, &err, "diff", store_a, kf, NULL);
    assert_int_equal(rc, 2);
    assert_contains(err, "incomparable");
    assert_contains(err, "limits.factors.notch_kf: 2.53 → 2.7");
    free(err);

    /* different axes (edited), different model (edited) */
    char *ax = copy_of_a("axes");
    json_t *m = load(ax, "manifest.json");
    json_t *sp = json_object_get(
        json_object_get(json_object_get(json_object_get(m, "matrix"), "data"), "axes"),
        "speeds_rpm");
    json_array_set_new(sp, 1, json_integer(5500));
    save(ax, "manifest.json", m);
    json_decref(m);
    rc = tvt_run_tvcert(NULL, &err, "diff", store_a, ax, NULL);
    assert_int_equal(rc, 2);
    assert_contains(err, "axes.speeds_rpm[1]: 5000 → 5500");
    free(err);
    char *mo = copy_of_a("model");
    m = load(mo, "manifest.json");
    json_object_set_new(json_object_get(m, "model"), "zeta_fundamental", json_real(0.03));
    save(mo, "manifest.json", m);
    json_decref(m);
    rc = tvt_run_tvcert(NULL, &err, "diff", store_a, mo, NULL);
    assert_int_equal(rc, 2);
    assert_contains(err, "model.zeta_fundamental: 0.02 → 0.03");
    free(err);
    /* the same matrix and limits that differ: derived anew from a changed engine file (a named
     * section's radius, size factor and allowable follow its segment) — comparable, the limits'
     * differences reported as changed parameters (source "limits"), and the margins that the new
     * allowable moves by more than 0.001 flagged although the stresses are the same */
    char *dv = copy_of_a("derived");
    m = load(dv, "manifest.json");
    json_t *lim = json_object_get(m, "limits");
    const double al = json_number_value(json_object_get(lim, "allowable_alternating_mpa"));
    json_object_set_new(lim, "allowable_alternating_mpa", json_real(0.9 * al));
    save(dv, "manifest.json", m);
    json_decref(m);
    d = diff_json(store_a, dv, &rc, NULL, NULL);
    if (rc != 1 && rc != 3) print_error("exit %d: %s\n", rc, json_dumps(d, JSON_COMPACT));
    assert_true(rc == 1 || rc == 3);
    assert_true(json_is_true(json_object_get(d, "comparable")));
    int found = 0;
    json_t *pe;
    size_t ip;
    json_array_foreach(json_object_get(d, "changed_parameters"), ip, pe)
        found += !strcmp(json_string_value(json_object_get(pe, "source")), "limits") &&
                 !strcmp(json_string_value(json_object_get(pe, "path")),
                         "allowable_alternating_mpa");
    assert_int_equal(found, 1);
    assert_true(summary_int(d, "flagged") > 0);
    json_decref(d);
    tvt_rmtree(dv);
    g_free(dv);
    tvt_rmtree(ax), tvt_rmtree(mo), tvt_rmtree(kf);
    g_free(ax), g_free(mo), g_free(kf), free(mpath), g_free(eng), g_free(cwd), free(yaml);
    g_string_free(v, TRUE);
}

static void test_bad_input(void **state)
{
    (void)state;
    char *err = NULL, *out = NULL;
    char *none = g_build_filename(tmp, "does-not-exist", NULL);
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, none, NULL), 2);
    assert_contains(err, "no such result store");
    free(err);
    /* an empty directory: no manifest; --json still gives JSON */
    char *empty = g_build_filename(tmp, "empty", NULL);
    g_mkdir_with_parents(empty, 0755);
    assert_int_equal(tvt_run_tvcert(&out, &err, "diff", empty, store_a, "--json", NULL), 2);
    assert_contains(err, "manifest.json");
    json_t *j = json_loads(out, 0, NULL);
    assert_non_null(j);
    assert_int_equal(json_integer_value(json_object_get(j, "exit_status")), 2);
    assert_contains(json_string_value(json_object_get(j, "error")), "not a result store");
    json_decref(j);
    free(out), free(err);
    /* incomplete: an interrupted run's manifest; a missing result.json; a corrupt one */
    char *inc = copy_of_a("incomplete");
    json_t *m = load(inc, "manifest.json");
    json_object_set_new(m, "complete", json_false());
    json_object_set_new(manifest_case(m, "p6-n3000"), "status", json_string("pending"));
    save(inc, "manifest.json", m);
    json_decref(m);
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, inc, NULL), 2);
    assert_contains(err, "is incomplete: 1 of 6 cases pending");
    free(err);
    char *miss = copy_of_a("missing-result");
    char *rp = g_build_filename(miss, "cases", "p8-n3000", "result.json", NULL);
    assert_int_equal(g_unlink(rp), 0);
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", miss, store_a, NULL), 2);
    assert_contains(err, "is incomplete: case p8-n3000");
    free(err);
    char *bad = copy_of_a("corrupt");
    char *junk = tvt_write_file(bad, "cases/p6-n3000/result.json", "{\"id\": \"p6-n3000\",");
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, bad, NULL), 2);
    assert_contains(err, "not valid JSON");
    free(err);
    /* a result.json of another case under this id */
    char *other = copy_of_a("other-hash");
    json_t *r = load(other, "cases/p6-n3000/result.json");
    json_object_set_new(r, "hash", json_string("0000"));
    save(other, "cases/p6-n3000/result.json", r);
    json_decref(r);
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, other, NULL), 2);
    assert_contains(err, "belongs to another case");
    free(err);
    /* options */
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, store_a, "--rel-tol", "-1", NULL), 2);
    assert_contains(err, "tvcert diff: --rel-tol: must be 0 .. 1 (got -1)");
    free(err);
    assert_int_equal(tvt_run_tvcert(NULL, &err, "diff", store_a, NULL), 2);
    free(err);
    assert_int_equal(tvt_run_tvcert(&out, NULL, "diff", "--help", NULL), 0);
    assert_contains(out, "Exit status");
    free(out);
    g_free(none), g_free(empty), g_free(inc), g_free(miss), g_free(rp), g_free(bad), free(junk);
    g_free(other);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_self),
        cmocka_unit_test(test_rev_a_rev_b),
        cmocka_unit_test(test_missing_extra_renamed),
        cmocka_unit_test(test_parameters_only),
        cmocka_unit_test(test_tolerances),
        cmocka_unit_test(test_verdicts_and_bands),
        cmocka_unit_test(test_incomparable),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("diff", tests, setup, teardown);
}
