/* test_sensitivity: the matrix's sensitivity study (pipeline/sensitivity.h) — the `sensitivity:`
 * section parsed and refused at file:line:column, the natural-frequency shift through the shear
 * modulus checked against the free-vibration solver, and a small survey (the smoke matrix with a
 * certification propeller and two variations) through the batch: each variation its own cached
 * case set with its findings in the manifest, none of it in the baseline's tally, restricted
 * ranges or rated points; with two numerics cases (numerics.h), likewise apart, whose evidence
 * the dossier's model settings show. */
#include "tv_test.h"

#include "freevib.h"
#include "matrix.h"
#include "numerics.h"
#include "results.h"
#include "sensitivity.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SENS2                                                                                      \
    "sensitivity:\n"                                                                               \
    "  variations:\n"                                                                              \
    "    - {name: zeta-0.01, zeta_fundamental: 0.01, source: half the assumed damping}\n"          \
    "    - {name: prop-x1.2, propeller_load_factor: 1.2, source: the assumed table +20 %}\n"

static char *tmp, *base_matrix; /* the smoke matrix with absolute paths and a certification
                                   propeller (6 in), without a study */

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("sens");
    char *cwd = g_get_current_dir();
    char *eng = g_strdup_printf("engine: %s/cases/engines/", cwd),
         *cap = g_strdup_printf("capture: %s/cases/measurements/", cwd);
    char *m0 = tvt_variant("cases/matrices/smoke.yaml", tmp, "m0.yaml", "engine: ../engines/", eng);
    char *m1 = tvt_variant(m0, tmp, "m1.yaml", "capture: ../measurements/", cap);
    base_matrix = tvt_variant(m1, tmp, "base.yaml", "  rated_rpm: {",
                              "  certification_propeller: {pitch_in: 6, source: the test's}\n"
                              "  rated_rpm: {");
    g_free(cwd), g_free(eng), g_free(cap), free(m0), free(m1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(base_matrix);
    g_free(tmp);
    return 0;
}

/* the base matrix with a sensitivity section (text) before `measurements:`, as dir/name */
static char *with_sens(const char *name, const char *text)
{
    char *to = g_strdup_printf("%smeasurements:", text);
    char *p = tvt_variant(base_matrix, tmp, name, "measurements:", to);
    g_free(to);
    return p;
}

static void test_parse(void **state)
{
    (void)state;
    char *path = with_sens("good.yaml", SENS2);
    mx_matrix *m = NULL, *b = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, path, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(mx_load(&b, base_matrix, &err), 0);
    assert_int_equal(m->sens.n, 2);
    const sens_variation *z = &m->sens.v[0], *p = &m->sens.v[1];
    assert_string_equal(z->name, "zeta-0.01");
    assert_close(z->zeta1, 0.01, 0, 0);
    assert_true(z->prop_load_factor == 0 && z->shear_modulus_factor == 0);
    assert_close(p->prop_load_factor, 1.2, 0, 0);
    assert_true(p->zeta1 < 0);
    assert_string_equal(p->source, "the assumed table +20 %");
    assert_contains(z->change, "0.02 → 0.01");
    /* the copies: the certification propeller's steady target-speed cases — the sweep's 3000 and
     * 5000, the three rated points and the survey top — for each variation, nothing else changed */
    assert_int_equal(m->count[MX_SENS], 2 * 6);
    assert_int_equal(m->ncase, b->ncase + 12);
    for (int i = 0; i < b->ncase; i++) {
        assert_string_equal(m->cases[i].id, b->cases[i].id);
        assert_string_equal(m->cases[i].hash, b->cases[i].hash); /* baseline hashes kept */
    }
    int at = mx_find(m, "p6-n3000--zeta-0.01"), base = mx_find(m, "p6-n3000");
    assert_true(at >= 0 && base >= 0);
    assert_int_equal(m->cases[at].group, MX_SENS);
    assert_string_equal(m->cases[at].spec.variation, "zeta-0.01");
    assert_close(m->cases[at].spec.zeta1, 0.01, 0, 0);
    assert_string_not_equal(m->cases[at].hash, m->cases[base].hash);
    int q = mx_find(m, "p6-n5800--prop-x1.2");
    assert_true(q >= 0);
    assert_close(m->cases[q].spec.prop_load_factor, 1.2, 0, 0);
    assert_true(mx_find(m, "p8-n3000--zeta-0.01") < 0);        /* not the load brackets */
    assert_true(mx_find(m, "p6-n3000-misfire2--zeta-0.01") < 0); /* nor misfire */
    /* the rated cases the findings judge stay the baseline's */
    assert_int_equal(mx_rated_case(m, 6, 5800), mx_find(m, "p6-n5800"));
    /* the settings round-trip through the store's codec */
    json_t *j = res_spec_json(&m->cases[q].spec);
    case_spec back;
    assert_int_equal(res_spec_from_json(j, &back, "test", &err), 0);
    assert_string_equal(back.variation, "prop-x1.2");
    assert_close(back.prop_load_factor, 1.2, 0, 0);
    assert_true(back.shear_modulus_factor == 0 && back.gas_peak_factor == 0);
    json_decref(j);
    /* a baseline case's settings have no variation key (so its hash is unchanged) */
    j = res_spec_json(&m->cases[base].spec);
    assert_null(json_object_get(j, "variation"));
    json_decref(j);
    mx_free(m);
    mx_free(b);
    free(path);
}

/* one bad variation: mx_load fails with this message at the line holding needle (unique in the
 * file), at the column where `at` starts in that line */
static void expect_error(const char *name, const char *text, const char *needle, const char *at,
                         const char *what)
{
    char *path = with_sens(name, text);
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_not_equal(mx_load(&m, path, &err), 0);
    char *body = tvt_read_file(path);
    const char *ln = strstr(body, needle);
    assert_non_null(ln);
    assert_null(strstr(ln + 1, needle));
    while (ln > body && ln[-1] != '\n')
        ln--;
    const char *c = strstr(ln, at);
    assert_non_null(c);
    char want[1024];
    snprintf(want, sizeof want, "%s:%d:%d: %s", path, tvt_line_of(path, needle),
             (int)(c - ln) + 1, what);
    free(body);
    assert_contains(err.msg, want);
    free(path);
}

static void test_errors(void **state)
{
    (void)state;
    expect_error("range.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: f1, natural_frequency_pct: 40, source: x}\n",
                 "natural_frequency_pct: 40", "40",
                 "sensitivity.variations[0].natural_frequency_pct: must be -30 .. 30 % (got 40)");
    expect_error("zeta.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: z, zeta_fundamental: 0.02, source: x}\n",
                 "{name: z,", "0.02",
                 "sensitivity.variations[0].zeta_fundamental: equals the baseline's 0.02: not a "
                 "variation");
    expect_error("prop.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: p, propeller_load_factor: 0.1, source: x}\n",
                 "propeller_load_factor: 0.1", "0.1",
                 "sensitivity.variations[0].propeller_load_factor: must be 0.2 .. 5 (got 0.1)");
    expect_error("gas.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: g, gas_peak_rise_factor: 1, source: x}\n",
                 "gas_peak_rise_factor: 1", "1,",
                 "sensitivity.variations[0].gas_peak_rise_factor: a factor of 1 changes nothing");
    expect_error("nothing.yaml",
                 "sensitivity:\n  variations:\n    - {name: n, source: x}\n", "{name: n", "{",
                 "sensitivity.variations[0]: give what the variation changes");
    expect_error("nosource.yaml",
                 "sensitivity:\n  variations:\n    - {name: n, zeta_fundamental: 0.03}\n",
                 "{name: n", "{", "sensitivity.variations[0].source: missing required key");
    expect_error("unknown.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: n, zeta_fundamental: 0.03, source: x, damping: 2}\n",
                 "damping: 2", "damping", "sensitivity.variations[0].damping: unknown key");
    expect_error("dup.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: a, zeta_fundamental: 0.03, source: x}\n"
                 "    - {name: a, zeta_fundamental: 0.01, source: x}\n",
                 "{name: a, zeta_fundamental: 0.01", "a,",
                 "sensitivity.variations[1].name: variation 'a' is named twice (first at line");
    expect_error("name.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: a/b, zeta_fundamental: 0.03, source: x}\n",
                 "{name: a/b", "a/b", "sensitivity.variations[0].name: a variation name is 1 to 23");
    expect_error("notmap.yaml", "sensitivity: [1]\n", "sensitivity: [1]", "[1]",
                 "sensitivity: must be a mapping");
    /* without a certification propeller there is no survey sweep to vary */
    char *to = g_strdup_printf("%smeasurements:", SENS2);
    char *m0 = tvt_variant(base_matrix, tmp, "nocert0.yaml",
                           "  certification_propeller: {pitch_in: 6, source: the test's}\n", "");
    char *path = tvt_variant(m0, tmp, "nocert.yaml", "measurements:", to);
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_not_equal(mx_load(&m, path, &err), 0);
    char want[512];
    snprintf(want, sizeof want, "%s:%d:3: sensitivity: a sensitivity study runs over the "
             "certification propeller's survey sweep", path, tvt_line_of(path, "  variations:"));
    assert_contains(err.msg, want);
    g_free(to), free(m0), free(path);
}

/* natural_frequency_pct p gives G x (1 + p/100)^2: the free-vibration solver (frozen inertia at
 * 36 positions, the first two modes) moves every frequency by exactly 1 + p/100, to the solver's
 * rounding (1e-9 relative); the naive G x (1 + p/100) would move it by only half as much */
static void test_frequency_shift(void **state)
{
    (void)state;
    char *path = with_sens("f1.yaml",
                           "sensitivity:\n  variations:\n"
                           "    - {name: up, natural_frequency_pct: 5, source: x}\n"
                           "    - {name: down, natural_frequency_pct: -5, source: x}\n");
    mx_matrix *m = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, path, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_close(m->sens.v[0].shear_modulus_factor, 1.1025, 1e-15, 0);
    assert_close(m->sens.v[1].shear_modulus_factor, 0.9025, 1e-15, 0);
    /* the bands the matrix records for the dossier */
    assert_close(m->sens.v[0].f1_lo_hz / m->sens.f1_lo_hz, 1.05, 1e-9, 0);
    assert_close(m->sens.v[0].f1_hi_hz / m->sens.f1_hi_hz, 1.05, 1e-9, 0);
    assert_close(m->sens.v[1].f1_hi_hz / m->sens.f1_hi_hz, 0.95, 1e-9, 0);
    /* position by position, both modes, against the solver directly */
    eng_model *e0 = NULL;
    fv_result *f0 = NULL;
    assert_int_equal(eng_new(&e0, &m->engine->eng, &err), 0);
    assert_int_equal(fv_new(&f0, e0, 36, 2, &err), 0);
    for (int k = 0; k < 2; k++) {
        case_spec c = m->base;
        sens_apply(&m->sens.v[k], &c);
        tv_engine par;
        assert_int_equal(sens_engine(&m->engine->eng, &c, &par), 1);
        eng_model *e = NULL;
        fv_result *f = NULL;
        assert_int_equal(eng_new(&e, &par, &err), 0);
        assert_int_equal(fv_new(&f, e, 36, 2, &err), 0);
        double want = k == 0 ? 1.05 : 0.95;
        for (int i = 0; i < 36 * 2; i++)
            assert_close(f->f[i] / f0->f[i], want, 1e-9, 0);
        fv_free(f);
        eng_free(e);
    }
    /* the naive factor: +2.47 %, not +5 % (what the square is for) */
    case_spec c = m->base;
    c.shear_modulus_factor = 1.05;
    tv_engine par;
    sens_engine(&m->engine->eng, &c, &par);
    eng_model *e = NULL;
    fv_result *f = NULL;
    assert_int_equal(eng_new(&e, &par, &err), 0);
    assert_int_equal(fv_new(&f, e, 36, 1, &err), 0);
    assert_close(f->f_max[0] / f0->f_max[0], sqrt(1.05), 1e-9, 0);
    assert_true(fabs(f->f_max[0] / f0->f_max[0] - 1.05) > 0.02);
    fv_free(f);
    eng_free(e);
    fv_free(f0);
    eng_free(e0);
    mx_free(m);
    free(path);
}

static json_t *load_json(const char *dir, const char *rel)
{
    char *p = g_build_filename(dir, rel, NULL);
    json_t *j = json_load_file(p, 0, NULL);
    if (!j) print_error("cannot read %s\n", p);
    assert_non_null(j);
    g_free(p);
    return j;
}

static double case_number(const char *dir, const char *id, const char *key)
{
    char *rel = g_strdup_printf("cases/%s/result.json", id);
    json_t *j = load_json(dir, rel);
    double v = json_number_value(json_object_get(j, key));
    json_decref(j);
    g_free(rel);
    return v;
}

/* the small survey with two variations through the batch (tvcert run), against the same matrix
 * without the study */
static void test_batch(void **state)
{
    (void)state;
    /* with the numerical settings' evidence too: two cases counted apart like the study's */
    char *path = with_sens("run.yaml", SENS2 "numerics:\n  rpm: [3000]\n  settings:\n"
                                             "    - {samples_per_rev: 512}\n"
                                             "    - {record_cycles: 4}\n");
    char *dir = g_build_filename(tmp, "store", NULL), *dir0 = g_build_filename(tmp, "store0", NULL);
    char *out = NULL, *err = NULL;
    /* the baseline does not show compliance (the smoke sweep fails at 5000 rev/min), exit 1 */
    int rc = tvt_run_tvcert(&out, &err, "run", base_matrix, "--out", dir0, "-q", "-j", "2", NULL);
    assert_int_equal(rc, 1);
    free(out), free(err);
    rc = tvt_run_tvcert(&out, &err, "run", path, "--out", dir, "-j", "2", NULL);
    if (rc != 1) print_error("exit %d\n%s\n%s\n", rc, out ? out : "", err ? err : "");
    assert_int_equal(rc, 1);
    assert_contains(out, "  sensitivity zeta-0.01 ");
    assert_contains(out, "  sensitivity prop-x1.2 ");
    assert_contains(out, "  baseline   does not show compliance (without the sensitivity study)");
    free(out), free(err);
    /* a rerun is free: every case (the variations' too) is found by its hash */
    rc = tvt_run_tvcert(&out, &err, "run", path, "--out", dir, "-j", "2", NULL);
    assert_int_equal(rc, 1);
    assert_contains(err, " cached, 0 to run with 2 workers");
    free(out), free(err);

    json_t *m = load_json(dir, "manifest.json"), *m0 = load_json(dir0, "manifest.json");
    /* the baseline's tally, restricted ranges and rated points are the study-free run's */
    json_t *s = json_object_get(m, "summary"), *s0 = json_object_get(m0, "summary");
    assert_int_equal(json_integer_value(json_object_get(s, "pass")),
                     json_integer_value(json_object_get(s0, "pass")));
    assert_int_equal(json_integer_value(json_object_get(s, "fail")),
                     json_integer_value(json_object_get(s0, "fail")));
    assert_int_equal(json_integer_value(json_object_get(s, "total")),
                     json_integer_value(json_object_get(s0, "total")) + 12 + 2);
    assert_true(json_equal(json_object_get(m, "restricted"), json_object_get(m0, "restricted")));
    json_t *f = json_object_get(m, "findings"), *f0 = json_object_get(m0, "findings");
    assert_true(json_equal(json_object_get(f, "rated_points"), json_object_get(f0, "rated_points")));
    assert_string_equal(json_string_value(json_object_get(f, "compliance_baseline")),
                        json_string_value(json_object_get(f0, "compliance")));
    assert_string_equal(json_string_value(json_object_get(f, "compliance")),
                        "does not show compliance");
    /* per variation: its own cases, lowest margin, ranges, rated points and finding */
    json_t *sv = json_object_get(f, "sensitivity");
    assert_int_equal(json_array_size(sv), 2);
    for (size_t k = 0; k < 2; k++) {
        json_t *v = json_array_get(sv, k);
        const char *name = json_string_value(json_object_get(v, "name"));
        assert_string_equal(name, k ? "prop-x1.2" : "zeta-0.01");
        json_t *c = json_object_get(v, "cases");
        int total = (int)json_integer_value(json_object_get(c, "total"));
        assert_int_equal(total, 6);
        assert_int_equal(json_integer_value(json_object_get(c, "pass")) +
                             json_integer_value(json_object_get(c, "fail")) +
                             json_integer_value(json_object_get(c, "unreachable")) +
                             json_integer_value(json_object_get(c, "not_run")),
                         total);
        json_t *rp = json_object_get(v, "rated_points");
        assert_int_equal(json_array_size(rp), 3); /* idle, MCS, take-off: the survey top is none */
        for (size_t r = 0; r < 3; r++) {
            const char *cid = json_string_value(json_object_get(json_array_get(rp, r), "case"));
            assert_non_null(cid);
            assert_non_null(strstr(cid, name)); /* judged on the variation's own case */
        }
        json_t *lm = json_object_get(v, "lowest_margin");
        const char *lc = json_string_value(json_object_get(lm, "case"));
        assert_non_null(lc);
        /* the lowest margin is that case's own, from its result */
        json_t *cs = json_object_get(m, "cases");
        double mg = NAN;
        for (size_t i = 0; i < json_array_size(cs); i++) {
            json_t *e = json_array_get(cs, i);
            if (!strcmp(json_string_value(json_object_get(e, "id")), lc))
                mg = json_number_value(json_object_get(json_object_get(e, "assessment"), "margin"));
        }
        assert_close(json_number_value(json_object_get(lm, "margin")), mg, 0, 0);
        assert_non_null(json_object_get(v, "restricted"));
        assert_non_null(json_string_value(json_object_get(v, "compliance")));
    }
    /* the variations took effect: zeta 0.01 in the case's damping; 20 % more propeller load
     * needs more throttle for the same 3000 rev/min */
    json_t *r = load_json(dir, "cases/p6-n3000--zeta-0.01/result.json");
    assert_close(json_number_value(json_object_get(json_object_get(r, "damping"),
                                                   "zeta_fundamental")),
                 0.01, 0, 0);
    assert_string_equal(json_string_value(json_object_get(
                            json_object_get(json_object_get(r, "case"), "variation"), "name")),
                        "zeta-0.01");
    json_decref(r);
    double t0 = case_number(dir, "p6-n3000", "throttle"),
           t1 = case_number(dir, "p6-n3000--prop-x1.2", "throttle");
    assert_true(t1 > t0 * 1.05);
    /* the dossier's own tally is the baseline's, the study on its page */
    char *pdf = g_build_filename(tmp, "d.pdf", NULL);
    rc = tvt_run_tvcert(&out, &err, "report", dir, "-o", pdf, NULL);
    assert_int_equal(rc, 0);
    char *out0 = NULL, *err0 = NULL;
    char *pdf0 = g_build_filename(tmp, "d0.pdf", NULL);
    assert_int_equal(tvt_run_tvcert(&out0, &err0, "report", dir0, "-o", pdf0, NULL), 0);
    assert_contains(out, "pages, ");
    const char *tally = strstr(out, " cases ("), *tally0 = strstr(out0, " cases (");
    assert_non_null(tally);
    assert_non_null(tally0);
    assert_int_equal(strncmp(tally, tally0, strcspn(tally0, ")")), 0);
    char *text = tvt_pdf_text(pdf);
    assert_contains(text, "Rule: the worst case governs.");
    assert_contains(text, "Variation prop-x1.2");
    /* the model settings' evidence, from the two numerics cases against the sweep's own */
    assert_contains(text, "Numerical settings: the rule and the evidence.");
    assert_contains(text, "samples per revolution 256 → 512");
    assert_contains(text, "recorded 4π cycles 2 → 4");
    assert_contains(text, "none: the survey's case p6-n3000");
    free(text);
    free(out), free(err), free(out0), free(err0);
    g_free(pdf), g_free(pdf0);
    json_decref(m);
    json_decref(m0);
    g_free(dir), g_free(dir0);
    free(path);
}

/* The numerical settings' evidence (numerics.h): its cases, one setting changed at a time at the
 * certification propeller, named apart from the sensitivity study (the prefix is reserved), and
 * its errors at file:line:column. */
static void test_numerics(void **state)
{
    (void)state;
    char *path = with_sens("num.yaml", "numerics:\n  rpm: [3000, 5000]\n  settings:\n"
                                       "    - {samples_per_rev: 512}\n    - {model: full}\n"
                                       "    - {rtol: 1.0e-9}\n");
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, path, &err), 0);
    assert_int_equal(m->num.n, 3);
    int a = mx_find(m, "p6-n3000--num-spr512"), b = mx_find(m, "p6-n5000-full--num-full"),
        c = mx_find(m, "p6-n5000--num-rtol1e-09"), s0 = mx_find(m, "p6-n3000");
    assert_true(a >= 0 && b >= 0 && c >= 0 && s0 >= 0);
    assert_int_equal(m->cases[a].spec.samples_per_rev, 512);
    assert_int_equal(m->cases[a].spec.record_cycles, m->cases[s0].spec.record_cycles);
    assert_int_equal(m->cases[b].spec.model, SYS_FULL);
    assert_close(m->cases[c].spec.rtol, 1e-9, 1e-12, 0);
    assert_true(num_is_case(&m->cases[a].spec) && !num_is_case(&m->cases[s0].spec));
    assert_string_not_equal(m->cases[a].hash, m->cases[s0].hash);
    assert_string_equal(m->num.s[0].what, "samples per revolution 256 → 512");
    mx_free(m);
    free(path);
    expect_error("num1.yaml", "numerics:\n  rpm: [3000]\n  settings:\n"
                              "    - {samples_per_rev: 512, record_cycles: 4}\n",
                 "{samples_per_rev: 512, record", "{",
                 "numerics.settings[0]: give exactly one setting");
    expect_error("num2.yaml", "numerics:\n  rpm: [3000]\n  settings:\n    - {record_cycles: 2}\n",
                 "{record_cycles: 2}", "{",
                 "numerics.settings[0]: equals the survey's own setting");
    expect_error("num3.yaml", "numerics:\n  rpm: [3000]\n  settings:\n    - {rtol: 1.0e-9}\n"
                              "    - {rtol: 1.0e-09}\n",
                 "{rtol: 1.0e-09}", "{", "numerics.settings[1]: the same setting as the entry at");
    expect_error("num4.yaml",
                 "sensitivity:\n  variations:\n"
                 "    - {name: num-z, zeta_fundamental: 0.01, source: x}\n",
                 "num-z", "num-z", "sensitivity.variations[0].name: the prefix 'num-' is");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_numerics),
        cmocka_unit_test(test_frequency_shift),
        cmocka_unit_test(test_batch),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
