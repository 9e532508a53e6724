/* engine/2 in the paper's form (engine2_cfg.h, pipeline/engine_paper.c) and `tvcert migrate`
 * (engine_migrate.h), issue 14: the Saito-450 through engine/2 gives the engine/1 model bit for bit.
 *  - migrate's output of saito450.yaml, -revB and -bem loads to a tv_engine equal to the engine/1
 *    file's field by field (memcmp of the SI numbers), its engine/1 view equals the engine/1
 *    document, and the shipped cases/engines/saito450*-e2.yaml are that output byte for byte;
 *  - the knuckle-angle conversion against the hand value (β1 = 180° − 120.5° = 59.5°), and a
 *    changed value is seen (the comparison can fail);
 *  - the paper's form's own errors at file:line:column;
 *  - the smoke matrix run with the engine/1 file and with the engine/2 file: every number of every
 *    result (the one store reader, results.h's writer for the walk) equal within 1e-9 relative,
 *    and `tvcert diff` of the two stores reports no change (exit 0). */
#include "tv_test.h"

#include "engine2_cfg.h"
#include "engine_cfg.h"
#include "engine_migrate.h"
#include "results.h"
#include "store.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static char *tmp;

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("epaper");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

static engine_doc *load_ok(const char *path)
{
    engine_doc *ed = NULL;
    tv_err err = {0};
    int rc = engine_doc_load(&ed, path, &err);
    if (rc) print_error("%s: %s\n", path, err.msg);
    assert_int_equal(rc, 0);
    return ed;
}

static void same_model(const char *e1, const char *shipped)
{
    char *text = NULL;
    tv_err err = {0};
    int rc = engine_migrate(e1, ENGINE_MIGRATE_REFERENCE, tmp, &text, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    char *out = tvt_write_file(tmp, "migrated.yaml", text);
    engine_doc *a = load_ok(e1), *b = load_ok(out);
    assert_int_equal(a->schema, 1);
    assert_int_equal(b->schema, 2);
    /* the SI numbers, field by field (structs of doubles and ints: no padding inside these) */
    assert_memory_equal(&a->eng.geom, &b->eng.geom, sizeof a->eng.geom);
    assert_memory_equal(&a->eng.mass, &b->eng.mass, sizeof a->eng.mass);
    assert_memory_equal(&a->eng.prop, &b->eng.prop, sizeof a->eng.prop);
    assert_memory_equal(a->eng.seg_radius, b->eng.seg_radius, sizeof a->eng.seg_radius);
    assert_memory_equal(&a->eng.prop_inertia, &b->eng.prop_inertia, sizeof(double));
    assert_memory_equal(&a->eng.gas.bore, &b->eng.gas.bore, sizeof(double));
    assert_memory_equal(&a->eng.gas.firing_interval, &b->eng.gas.firing_interval, sizeof(double));
    assert_memory_equal(a->eng.gas.firing_order, b->eng.gas.firing_order, sizeof a->eng.gas.firing_order);
    assert_int_equal(a->eng.nseg, b->eng.nseg);
    for (int i = 0; i < a->eng.nseg; i++) {
        assert_memory_equal(&a->eng.seg[i].gj, &b->eng.seg[i].gj, sizeof(double));
        assert_memory_equal(&a->eng.seg[i].rhoj, &b->eng.seg[i].rhoj, sizeof(double));
        assert_memory_equal(&a->eng.seg[i].length, &b->eng.seg[i].length, sizeof(double));
        assert_int_equal(a->eng.seg[i].nelem, b->eng.seg[i].nelem);
        assert_string_equal(a->seg_name[i], b->seg_name[i]);
    }
    /* everything else models/ takes, member by member */
    assert_true(engine_same_numbers(&a->eng, &b->eng));
    assert_string_equal(a->pitch_source, b->pitch_source);
    /* engine/1's knuckle angles of the Saito files: 60 deg each, exactly */
    assert_true(b->eng.geom.beta[0] == 60.0 * (M_PI / 180.0));
    assert_true(b->eng.geom.beta[1] == 60.0 * (M_PI / 180.0));
    /* the view: the engine/1 document but for tvcert and reference */
    json_t *va = json_deep_copy(a->data), *vb = json_deep_copy(b->data);
    assert_string_equal(json_string_value(json_object_get(vb, "tvcert")), "engine/2");
    json_object_del(va, "tvcert"), json_object_del(vb, "tvcert"), json_object_del(vb, "reference");
    assert_true(json_equal(va, vb));
    json_decref(va), json_decref(vb);
    const char *k;
    json_t *v;
    int nsrc = 0;
    json_object_foreach(a->sources, k, v) {
        assert_true(json_equal(v, json_object_get(b->sources, k)));
        nsrc++;
    }
    assert_true(nsrc > 30);
    /* the shipped file is migrate's output */
    char *ship = tvt_read_file(shipped);
    assert_non_null(ship);
    assert_string_equal(ship, text);
    free(ship);
    engine_doc_free(a);
    engine_doc_free(b);
    free(out);
    g_free(text);
}

static void test_migrate_saito(void **state)
{
    (void)state;
    same_model("cases/engines/saito450.yaml", "cases/engines/saito450-e2.yaml");
}

static void test_migrate_revB(void **state)
{
    (void)state;
    same_model("cases/engines/saito450-revB.yaml", "cases/engines/saito450-revB-e2.yaml");
}

static void test_migrate_bem(void **state)
{
    (void)state;
    same_model("cases/engines/saito450-bem.yaml", "cases/engines/saito450-bem-e2.yaml");
}

/* β1 = 180° − knuckle angle of cylinder 2: 120.5 → 59.5 deg (by hand), and the comparison sees it */
static void test_knuckle_convention(void **state)
{
    (void)state;
    char *p = tvt_variant("cases/engines/saito450-e2.yaml", tmp, "k.yaml",
                          "knuckle_angle_deg: !assumption 120.0", "knuckle_angle_deg: !assumption 120.5");
    engine_doc *a = load_ok("cases/engines/saito450.yaml"), *b = load_ok(p);
    assert_close(b->eng.geom.beta[0] * 180.0 / M_PI, 59.5, 1e-14, 0);
    assert_true(b->eng.geom.beta[1] == a->eng.geom.beta[1]);
    assert_false(engine_same_numbers(&a->eng, &b->eng));
    engine_doc_free(a);
    engine_doc_free(b);
    free(p);
}

/* a variant of the engine/2 file must fail with `where: key: what` */
static void bad(const char *from, const char *to, const char *needle, const char *key, const char *what)
{
    char *p = tvt_variant("cases/engines/saito450-e2.yaml", tmp, "bad.yaml", from, to);
    int line = tvt_line_of(p, needle);
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, p, &err), TV_EINPUT);
    char want[512];
    snprintf(want, sizeof want, "%s:%d:", p, line);
    assert_contains(err.msg, want);
    assert_contains(err.msg, key);
    assert_contains(err.msg, what);
    assert_null(ed);
    /* and the CLI: exit 2 */
    char *out = NULL, *e = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &e, "check", p, NULL), 2);
    free(out), free(e), free(p);
}

static void test_paper_form_errors(void **state)
{
    (void)state;
    bad("    throw_angle_deg: 0\n", "    throw_angle_deg: 10\n", "throw_angle_deg: 10",
        "throws[0].throw_angle_deg", "0 (got 10)");
    bad("cycle: four-stroke", "cycle: two-stroke", "cycle: two-stroke", "cycle",
        "four-stroke cycle (got two-stroke)");
    bad("    - name: propeller\n", "    - {name: propeller, inertia_kg_m2: 0.1}\n", "inertia_kg_m2: 0.1",
        "shaft_line.nodes[1]", "a node has only a name");
    bad("  node: propeller\n", "  node: crank\n", "  node: crank", "propeller.node",
        "last node 'propeller' (got 'crank')");
    bad("          knuckle_angle_deg: !assumption 120.0", "          knuckle_angle_deg: !assumption 200.0",
        "knuckle_angle_deg: !assumption 200.0", "throws[0].radial.cylinders[1].knuckle_angle_deg",
        "(got 200 deg for cylinder 2)");
    bad("  law: parametric", "  law: measured", "law: measured", "pressure.law", "parametric");
    bad("      to: propeller\n", "      to: crank\n", "      to: crank", "shaft_line.elements[0].to",
        "join the two nodes");
    bad("      density_kg_m3: !assumption 7850.0\n", "      density_kg_m3: !assumption 7850.0\n      elements_per_segment: 0\n",
        "elements_per_segment: 0", "shaft_line.elements[0].elements_per_segment", "got 0");
}

/* a second element makes it the general line (engine2_doc_load's, with the crankshaft as a
 * finite-element element), no longer the paper's form; engine2_doc_load sends the paper's form
 * to the paper's model; migrate's CLI */
static void test_other_forms_and_cli(void **state)
{
    (void)state;
    {
        char *text = tvt_read_file("cases/engines/saito450-e2.yaml");
        char *at = strstr(text, "  elements:\n");
        assert_non_null(at);
        GString *g = g_string_new_len(text, at - text);
        g_string_append(g, "  elements:\n    - {name: extra, kind: damper, from: crank, to: propeller, "
                           "damping_nm_s_per_rad: 0.001}\n");
        g_string_append(g, at + strlen("  elements:\n"));
        char *dir = tvt_tmpdir("paper2");
        char *p = tvt_write_file(dir, "two.yaml", g->str);
        assert_int_equal(engine_file_is_paper_e2(p), 0);
        assert_int_equal(engine_file_is_paper_e2("cases/engines/saito450-e2.yaml"), 1);
        free(p), free(dir);
        g_string_free(g, TRUE);
        free(text);
    }
    engine2_doc *e2 = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e2, "cases/engines/saito450-e2.yaml", &err), TV_EINPUT);
    assert_contains(err.msg, "is the paper's form, read into the paper's model");
    assert_null(e2);
    char *out = NULL, *e = NULL;
    /* to stdout: the shipped file */
    assert_int_equal(tvt_run_tvcert(&out, &e, "migrate", "cases/engines/saito450-revB.yaml", NULL), 0);
    char *ship = tvt_read_file("cases/engines/saito450-revB-e2.yaml");
    assert_string_equal(out, ship);
    free(ship), free(out), free(e);
    assert_int_equal(tvt_run_tvcert(&out, &e, "migrate", "cases/engines/saito450-e2.yaml", NULL), 2);
    assert_contains(e, "already an engine/2 file");
    free(out), free(e);
    assert_int_equal(tvt_run_tvcert(&out, &e, "migrate", "cases/engines/inline6-diesel.yaml", NULL), 2);
    free(out), free(e);
}

/* ---- the smoke matrix through both files ---- */

static int nnum, nstr;
static double worst;

/* every number of b equal to a's within 1e-9 relative; strings equal; keys that differ by
 * nature (the engine file's hash, the CPU time, the case hash that includes the document) left out */
static void same_json(const json_t *a, const json_t *b, const char *path)
{
    if (json_is_number(a)) {
        assert_true(json_is_number(b));
        double x = json_number_value(a), y = json_number_value(b);
        double rel = x == y ? 0 : fabs(y - x) / fmax(fabs(x), 1e-300);
        if (rel > worst) worst = rel;
        if (rel > 1e-9) print_error("%s: %.17g vs %.17g\n", path, x, y);
        assert_true(rel <= 1e-9);
        nnum++;
    } else if (json_is_object(a)) {
        assert_true(json_is_object(b));
        assert_int_equal(json_object_size(a), json_object_size(b));
        const char *k;
        json_t *v;
        json_object_foreach((json_t *)a, k, v) {
            if (!strcmp(k, "cpu_s") || !strcmp(k, "hash") || !strcmp(k, "sha256")) continue;
            char kp[256];
            snprintf(kp, sizeof kp, "%s.%s", path, k);
            json_t *w = json_object_get(b, k);
            if (!w) print_error("%s missing\n", kp);
            assert_non_null(w);
            same_json(v, w, kp);
        }
    } else if (json_is_array(a)) {
        assert_true(json_is_array(b));
        assert_int_equal(json_array_size(a), json_array_size(b));
        for (size_t i = 0; i < json_array_size(a); i++) {
            char kp[256];
            snprintf(kp, sizeof kp, "%s[%zu]", path, i);
            same_json(json_array_get(a, i), json_array_get(b, i), kp);
        }
    } else {
        assert_true(json_equal(a, b));
        nstr++;
    }
}

static char *smoke_variant(const char *mdir, const char *name, const char *engine)
{
    char *abs = g_canonicalize_filename(engine, NULL), to[1024];
    snprintf(to, sizeof to, "engine: %s", abs);
    char *p = tvt_variant("cases/matrices/smoke.yaml", mdir, name, "engine: ../engines/saito450.yaml", to);
    g_free(abs);
    return p;
}

static void test_smoke_identical(void **state)
{
    (void)state;
    /* the capture is named relative to the matrix: the same layout in tmp */
    char *mdir = g_build_filename(tmp, "matrices", NULL), *meas = g_build_filename(tmp, "measurements", NULL);
    g_mkdir(mdir, 0755);
    g_mkdir(meas, 0755);
    const char *cap = "saito450-p6-2760rpm-synthetic";
    char *csv = g_strdup_printf("cases/measurements/%s.csv", cap), *ctext = tvt_read_file(csv);
    assert_non_null(ctext);
    char *cn = g_strdup_printf("%s.csv", cap), *cp = tvt_write_file(meas, cn, ctext);
    char *side = g_strdup_printf("cases/measurements/%s.yaml", cap), *stext = tvt_read_file(side);
    if (stext) {
        char *sn = g_strdup_printf("%s.yaml", cap);
        free(tvt_write_file(meas, sn, stext));
        g_free(sn);
    }
    char *m1 = smoke_variant(mdir, "smoke-e1.yaml", "cases/engines/saito450.yaml");
    char *m2 = smoke_variant(mdir, "smoke-e2.yaml", "cases/engines/saito450-e2.yaml");
    char *s1 = g_build_filename(tmp, "s1", NULL), *s2 = g_build_filename(tmp, "s2", NULL);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", m1, "--out", s1, "-j", "2", "-q", NULL);
    if (rc) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    free(out), free(err);
    rc = tvt_run_tvcert(&out, &err, "run", m2, "--out", s2, "-j", "2", "-q", NULL);
    if (rc) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    free(out), free(err);
    store_rd *a = NULL, *b = NULL;
    tv_err e = {0};
    assert_int_equal(store_rd_open(&a, s1, STORE_RD_COMPLETE, &e), 0);
    assert_int_equal(store_rd_open(&b, s2, STORE_RD_COMPLETE, &e), 0);
    const res_manifest *ma = store_rd_manifest(a), *mb = store_rd_manifest(b);
    assert_int_equal(ma->ncase, mb->ncase);
    assert_true(ma->ncase >= 6);
    nnum = nstr = 0;
    worst = 0;
    int ok = 0;
    for (int i = 0; i < ma->ncase; i++) {
        assert_string_equal(ma->cases[i].id, mb->cases[i].id);
        const res_case *ra = store_rd_result(a, i), *rb = store_rd_result(b, i);
        assert_non_null(ra);
        assert_non_null(rb);
        ok += ra->status == RES_OK;
        json_t *ja = res_case_to_json(ra, 0), *jb = res_case_to_json(rb, 0);
        same_json(ja, jb, ma->cases[i].id);
        json_decref(ja), json_decref(jb);
        const crit_assessment *xa = &ma->cases[i].a, *xb = &mb->cases[i].a;
        assert_int_equal(ma->cases[i].has_assessment, mb->cases[i].has_assessment);
        assert_int_equal(xa->v, xb->v);
        double n3a[] = {xa->allowable_mpa, xa->alternating_mpa, xa->margin, ma->cases[i].mean_rpm},
               n3b[] = {xb->allowable_mpa, xb->alternating_mpa, xb->margin, mb->cases[i].mean_rpm};
        for (int q = 0; q < 4; q++)
            if (isfinite(n3a[q]) || isfinite(n3b[q])) assert_close(n3b[q], n3a[q], 1e-9, 0);
    }
    json_t *fa = res_freevib_to_json(store_rd_freevib(a), 1), *fb = res_freevib_to_json(store_rd_freevib(b), 1);
    same_json(fa, fb, "freevib");
    json_decref(fa), json_decref(fb);
    print_message("smoke: %d cases (%d ok), %d numbers and %d other values compared, largest relative "
                  "difference %.3g\n", ma->ncase, ok, nnum, nstr, worst);
    assert_true(ok >= 4);
    assert_true(nnum > 1000);
    /* the engine file's name and hash differ; the diff sees no result change */
    assert_string_not_equal(ma->engine_sha256, mb->engine_sha256);
    store_rd_free(a);
    store_rd_free(b);
    rc = tvt_run_tvcert(&out, &err, "diff", s1, s2, NULL);
    if (rc) print_error("%s\n%s\n", out, err);
    assert_int_equal(rc, 0);
    assert_contains(out, "tvcert");
    free(out), free(err);
    g_free(mdir), g_free(meas), g_free(csv), free(ctext), g_free(cn), free(cp), g_free(side), free(stext);
    free(m1), free(m2), g_free(s1), g_free(s2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_migrate_saito),     cmocka_unit_test(test_migrate_revB),
        cmocka_unit_test(test_migrate_bem),       cmocka_unit_test(test_knuckle_convention),
        cmocka_unit_test(test_paper_form_errors), cmocka_unit_test(test_other_forms_and_cli),
        cmocka_unit_test(test_smoke_identical),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
