/* Engine file validation: every error class reports file:line:column: key.path: what (got X)
 * (issue 2), and `tvcert check` exits 2 on bad input. Malformed files are made from the reference
 * file by one textual change each, in a fresh temporary directory. */
#include "tv_test.h"

#include "engine_cfg.h"
#include "input_limits.h"

#include <glib.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/saito450.yaml"

static char *tmp;

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("ecfg");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

static char *variant(const char *name, const char *from, const char *to)
{
    return tvt_variant(REF, tmp, name, from, to);
}

static int line_of(const char *path, const char *needle)
{
    return tvt_line_of(path, needle);
}

/* load must fail with a message containing all of the given fragments */
static void expect_error(const char *path, const char *const *frags)
{
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, path, &err), TV_EINPUT);
    assert_null(ed);
    for (int i = 0; frags[i]; i++) assert_contains(err.msg, frags[i]);
}

static void test_reference_loads(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    assert_string_equal(ed->revision, "A");
    assert_int_equal(ed->eng.nseg, 4);
    assert_close(ed->eng.geom.r0, 0.01575, 1e-15, 0);
    assert_close(ed->eng.seg[1].gj, 80e9 * 3.14159265358979 * 1.296e-9 / 2, 1e-9, 0);
    assert_int_equal((int)strlen(ed->sha256), 64);
    engine_doc_free(ed);
}

static void test_unknown_key(void **state)
{
    (void)state;
    char *p = variant("unknown.yaml", "    crank_radius_mm: !derived 15.75", "    crank_radius_mm: !derived 15.75\n    crank_raduis_mm: 15.75");
    char where[64];
    snprintf(where, sizeof where, "unknown.yaml:%d:5: engine.geometry.crank_raduis_mm: unknown key",
             line_of(p, "crank_raduis_mm"));
    expect_error(p, (const char *[]){where, "did you mean 'crank_radius_mm'", NULL});
    free(p);
}

static void test_missing_key(void **state)
{
    (void)state;
    char *p = variant("missing.yaml", "  bore_mm: !derived 30.5\n", "");
    expect_error(p, (const char *[]){"missing.yaml:", "gas.bore_mm: missing required key", NULL});
    free(p);
}

static void test_wrong_type(void **state)
{
    (void)state;
    char *p = variant("type.yaml", "compression_ratio: !assumption 9.0", "compression_ratio: nine");
    char where[96];
    snprintf(where, sizeof where, "type.yaml:%d:22: gas.compression_ratio: must be a number (got 'nine')",
             line_of(p, "compression_ratio: nine"));
    expect_error(p, (const char *[]){where, NULL});
    free(p);
    /* physically impossible values: massless pistons and rods, a major radius inside the root */
    p = variant("nomass.yaml", "piston_mass_kg: !paper [0.02436, 0.02436, 0.02436]", "piston_mass_kg: [0, 0, 0]");
    expect_error(p, (const char *[]){"engine.masses.piston_mass_kg[0]: must be > 0: every piston has mass (got 0 kg)",
                                     "engine.masses.piston_mass_kg[2]: must be > 0", NULL});
    free(p);
    p = variant("norod.yaml", "rod_mass_kg: !paper [0.03109, 0.001639, 0.001639]", "rod_mass_kg: [0.03109, 0, 0.001639]");
    expect_error(p, (const char *[]){"engine.masses.rod_mass_kg[1]: must be > 0: every connecting rod has mass", NULL});
    free(p);
    p = variant("major.yaml", "radius_stiffness_mm: 6.0, radius_major_mm: 7.5", "radius_stiffness_mm: 6.0, radius_major_mm: 0.5");
    expect_error(p, (const char *[]){"radius_major_mm 0.5 mm is below radius_stiffness_mm 6 mm", NULL});
    free(p);
    p = variant("type2.yaml", "piston_mass_kg: !paper [0.02436, 0.02436, 0.02436]", "piston_mass_kg: 0.02436");
    expect_error(p, (const char *[]){"engine.masses.piston_mass_kg: must be a list (got a scalar)", NULL});
    free(p);
    p = variant("type3.yaml", "constant: !paper false", "constant: \"no\"");
    expect_error(p, (const char *[]){"engine.inertia.constant: must be true or false", NULL});
    free(p);
}

static void test_non_finite(void **state)
{
    (void)state;
    char *p = variant("nan.yaml", "peak_rise_full_pa: !assumption 2.5e6", "peak_rise_full_pa: .nan");
    expect_error(p, (const char *[]){"gas.peak_rise_full_pa: must be a finite number (got .nan)", NULL});
    free(p);
    p = variant("inf.yaml", "inertia_kg_m2: !paper 3.40e-3", "inertia_kg_m2: .inf");
    expect_error(p, (const char *[]){"propeller.inertia_kg_m2: must be a finite number (got .inf)", NULL});
    free(p);
}

static void test_out_of_range(void **state)
{
    (void)state;
    char *p = variant("range.yaml", "shear_modulus_gpa: !assumption 80.0", "shear_modulus_gpa: -80");
    expect_error(p, (const char *[]){"crankshaft.shear_modulus_gpa: must be > 0 GPa and <= 1000 GPa (got -80)", NULL});
    free(p);
    p = variant("range2.yaml", "compression_ratio: !assumption 9.0", "compression_ratio: 0.8");
    expect_error(p, (const char *[]){"gas.compression_ratio: must be > 1", "(got 0.8)", NULL});
    free(p);
}

static void test_zero_length_segment(void **state)
{
    (void)state;
    char *p = variant("seg.yaml", "length_mm: 8.5,", "length_mm: 0,");
    char where[128];
    snprintf(where, sizeof where, "seg.yaml:%d:", line_of(p, "length_mm: 0,"));
    expect_error(p, (const char *[]){where, "crankshaft.segments[2].length_mm: must be > 0 mm", "(got 0)", NULL});
    free(p);
}

static void test_impossible_geometry(void **state)
{
    (void)state;
    /* a slave rod of 4 mm cannot reach its cylinder axis from a knuckle pin 16.5 mm off the crank pin */
    char *p = variant("geo.yaml", "slave_rod_length_mm: !calibrated [41.0086, 41.0086]", "slave_rod_length_mm: [4.0, 41.0086]");
    char where[128];
    snprintf(where, sizeof where, "geo.yaml:%d:", line_of(p, "slave_rod_length_mm: [4.0"));
    expect_error(p, (const char *[]){where, "engine.geometry: impossible linkage geometry: slave rod 2 (4.000 mm)", "(got slave_rod_length_mm = 4 mm)", NULL});
    free(p);
    /* a master rod shorter than the crank radius */
    p = variant("geo2.yaml", "master_rod_length_mm: !derived 57.0", "master_rod_length_mm: 12.0");
    expect_error(p, (const char *[]){"master rod (12.000 mm) must be longer than the crank radius", NULL});
    free(p);
    /* rod mass centre beyond the rod */
    p = variant("geo3.yaml", "rod_cg_from_wrist_pin_mm: !paper [43.0, 10.9, 10.9]", "rod_cg_from_wrist_pin_mm: [63.0, 10.9, 10.9]");
    expect_error(p, (const char *[]){"rod 1's mass centre lies beyond the rod", NULL});
    free(p);
}

static void test_firing_order_mismatch(void **state)
{
    (void)state;
    char *p = variant("fire.yaml", "firing_order: !assumption [1, 3, 2]", "firing_order: [1, 2, 3]");
    expect_error(p, (const char *[]){"gas: firing order: cylinder 2 would fire at 240.0 deg but its TDC is at 120.0 deg", NULL});
    free(p);
}

static void test_duplicate_and_syntax(void **state)
{
    (void)state;
    char *p = variant("dup.yaml", "  bore_mm: !derived 30.5\n", "  bore_mm: !derived 30.5\n  bore_mm: 31.0\n");
    expect_error(p, (const char *[]){"gas.bore_mm: duplicate key (first at line", NULL});
    free(p);
    p = variant("syntax.yaml", "  bore_mm: !derived 30.5\n", "  bore_mm: [30.5\n");
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, p, &err), TV_EINPUT);
    assert_contains(err.msg, "syntax.yaml:");
    assert_contains(err.msg, "YAML syntax error");
    free(p);
    /* nesting: 20,000 brackets stop at the 33rd level (libyaml's scan of them was quadratic);
     * 32 levels are still read (and then fail the schema, not the depth) */
    {
        GString *t = g_string_new("tvcert: engine/1\nx: ");
        for (int i = 0; i < 20000; i++) g_string_append_c(t, '[');
        for (int i = 0; i < 20000; i++) g_string_append_c(t, ']');
        g_string_append_c(t, '\n');
        char *dp = tvt_write_file(tmp, "deep.yaml", t->str);
        tv_err de = {0};
        assert_int_equal(engine_doc_load(&ed, dp, &de), TV_EINPUT);
        assert_contains(de.msg, "deep.yaml:2:35: nested more than 32 levels deep");
        free(dp);
        g_string_assign(t, "tvcert: engine/1\nx: ");
        for (int i = 0; i < 31; i++) g_string_append_c(t, '[');
        for (int i = 0; i < 31; i++) g_string_append_c(t, ']');
        g_string_append_c(t, '\n');
        dp = tvt_write_file(tmp, "deep32.yaml", t->str);
        tv_err d32 = {0};
        assert_int_equal(engine_doc_load(&ed, dp, &d32), TV_EINPUT);
        assert_null(strstr(d32.msg, "levels deep"));
        free(dp);
        g_string_free(t, TRUE);
    }
    p = tvt_write_file(tmp, "empty.yaml", "");
    tv_err e2 = {0};
    assert_int_equal(engine_doc_load(&ed, p, &e2), TV_EINPUT);
    assert_contains(e2.msg, "empty.yaml:1:1: the file is empty");
    free(p);
}

/* Several errors are reported at once, each on its own line. */
static void test_several_errors(void **state)
{
    (void)state;
    char *ref = tvt_read_file(REF);
    GString *s = g_string_new(ref);
    g_string_replace(s, "bore_mm: !derived 30.5", "bore_mm: -1", 1);
    g_string_replace(s, "polytropic_exponent: !assumption 1.3", "polytropic_exponnt: 1.3", 1);
    g_string_replace(s, "inertia_kg_m2: !paper 3.40e-3", "inertia_kg_m2: heavy", 1);
    char *p = tvt_write_file(tmp, "many.yaml", s->str);
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, p, &err), TV_EINPUT);
    assert_contains(err.msg, "gas.bore_mm: must be > 0 mm");
    assert_contains(err.msg, "gas.polytropic_exponnt: unknown key");
    assert_contains(err.msg, "gas.polytropic_exponent: missing required key");
    assert_contains(err.msg, "propeller.inertia_kg_m2: must be a number (got 'heavy')");
    int lines = 1;
    for (const char *c = err.msg; *c; c++) lines += *c == '\n';
    assert_int_equal(lines, 4);
    g_string_free(s, TRUE);
    free(ref);
    free(p);
}

/* the reference engine keeps its α table; blade-element keys do not belong to a table propeller */
static void test_torque_source(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    assert_string_equal(ed->pitch_source, "table");
    assert_null(ed->bem);
    assert_int_equal(ed->eng.prop.n, 3);
    assert_close(ed->eng.prop.a2[2], 1.11e-5, 0, 0);
    engine_doc_free(ed);
    char *p = variant("tq.yaml", "  torque: !paper table\n", "  torque: !paper table\n  blade_element: {blades: 2}\n");
    char where[128];
    snprintf(where, sizeof where, "tq.yaml:%d:18: propeller.blade_element: only with torque: blade-element",
             line_of(p, "blade_element:"));
    expect_error(p, (const char *[]){where, NULL});
    free(p);
    p = variant("tq2.yaml", "  torque: !paper table\n", "  torque: bem\n");
    expect_error(p, (const char *[]){"propeller.torque: must be one of table, blade-element (got 'bem')", NULL});
    free(p);
    /* blade-element without its section */
    p = variant("tq3.yaml", "  torque: !paper table\n", "  torque: blade-element\n");
    expect_error(p, (const char *[]){"propeller.blade_element: missing required section",
                                     "propeller.pitch_table: not used with torque: blade-element", NULL});
    free(p);
}

/* The keys a command-line option overrides are checked against the same table (input_limits.h)
 * and refused with the same range as the option: an engine file with 257 elements per segment
 * fails as `simulate --elements-per-segment 257` does (issue 16). */
static void test_limits_shared_with_cli(void **state)
{
    (void)state;
    char rng[96], want[160];
    snprintf(want, sizeof want, "crankshaft.elements_per_segment: must be %s (got 257)",
             lim_range(LIM_ELEMENTS, rng, sizeof rng));
    assert_string_equal(rng, "1 .. 64");
    char *p = variant("el.yaml", "elements_per_segment: !assumption 2", "elements_per_segment: 257");
    char where[64];
    snprintf(where, sizeof where, "el.yaml:%d:25: ", line_of(p, "elements_per_segment: 257"));
    expect_error(p, (const char *[]){where, want, NULL});
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, want);
    free(out), free(err);
    snprintf(want, sizeof want, "--elements-per-segment: must be %s (got 257)", rng);
    assert_int_equal(tvt_run_tvcert(&out, &err, "simulate", REF, "--pitch", "6", "--throttle",
                                    "0.5", "--elements-per-segment", "257", NULL),
                     2);
    assert_contains(err, want);
    free(out), free(err);
    free(p);
    /* the other shared keys, each with its table range */
    static const struct {
        const char *from, *to, *msg;
    } v[] = {
        {"record_cycles: !assumption 16", "record_cycles: 100000",
         "simulation.record_cycles: must be 1 .. 1000 (got 100000)"},
        {"record_cycles: !assumption 16", "record_cycles: 2.5",
         "simulation.record_cycles: must be an integer (got '2.5')"},
        {"rtol: !assumption 1.0e-8", "rtol: 1", "simulation.rtol: must be 1e-14 .. 0.001 (got 1)"},
        {"retained_modes: !paper 1", "retained_modes: 65",
         "simulation.retained_modes: must be 0 .. 64 (got 65)"},
        {"samples_per_rev: !assumption 1024", "samples_per_rev: 32",
         "simulation.samples_per_rev: must be 64 .. 65536 (got 32)"},
        {"zeta_fundamental: !paper 0.0", "zeta_fundamental: 0.7",
         "damping.zeta_fundamental: must be 0 .. 0.5 (got 0.7)"},
        {"zeta_fundamental: !paper 0.0", "zeta_fundamental: .nan",
         "damping.zeta_fundamental: must be a finite number (got .nan)"},
        {"zeta_internal_modes: !paper 0.0", "zeta_internal_modes: -0.1",
         "damping.zeta_internal_modes: must be 0 .. 0.99 (got -0.1)"},
        {"{pitch_in: 6,", "{pitch_in: 0,",
         "propeller.pitch_table[1].pitch_in: must be > 0 and <= 1000 in (got 0)"},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        p = variant("lim.yaml", v[i].from, v[i].to);
        expect_error(p, (const char *[]){v[i].msg, NULL});
        free(p);
    }
    /* a segment's own element count: the same limit under another key */
    p = variant("segel.yaml", "length_mm: 8.5,", "length_mm: 8.5, elements: 0,");
    expect_error(
        p, (const char *[]){"crankshaft.segments[2].elements: must be 1 .. 64 (got 0)", NULL});
    free(p);
}

/* tvcert check: summary and exit 0 on the reference, every error and exit 2 on a bad file */
static void test_cli_check(void **state)
{
    (void)state;
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", REF, NULL), 0);
    assert_contains(out, "engine file OK");
    assert_contains(out, "31.50 / 31.90 / 31.90 mm");
    free(out);
    free(err);
    char *p = variant("cli.yaml", "compression_ratio: !assumption 9.0", "compression_ratio: nine");
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, "gas.compression_ratio: must be a number (got 'nine')");
    free(out);
    free(err);
    free(p);
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", "/nonexistent/engine.yaml", NULL), 2);
    assert_contains(err, "cannot read");
    free(out);
    free(err);
}

/* source tags: read into the key path → tag map, refused when unknown, and without effect on
 * the document's data (so on no content hash) */
static void test_source_tags(void **state)
{
    (void)state;
    engine_doc *ed = NULL, *plain = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    assert_non_null(ed->sources);
    assert_string_equal(json_string_value(json_object_get(ed->sources, "crankshaft.shear_modulus_gpa")),
                        "assumption");
    assert_string_equal(json_string_value(json_object_get(ed->sources, "crankshaft.segments[0]")),
                        "paper");
    assert_string_equal(
        json_string_value(json_object_get(ed->sources, "engine.masses.extra_inertia_kg_m2")),
        "calibrated");
    assert_string_equal(
        json_string_value(json_object_get(ed->sources, "engine.geometry.cylinder_angles_deg")),
        "paper");
    /* the same file without a tag on the shear modulus: the same data */
    char *p = variant("untagged.yaml", "shear_modulus_gpa: !assumption 80.0", "shear_modulus_gpa: 80.0");
    assert_int_equal(engine_doc_load(&plain, p, &err), 0);
    assert_true(json_equal(ed->data, plain->data));
    assert_null(json_object_get(plain->sources, "crankshaft.shear_modulus_gpa"));
    engine_doc_free(plain);
    engine_doc_free(ed);
    g_free(p);
    /* an unknown tag: an error at its place */
    p = variant("badtag.yaml", "shear_modulus_gpa: !assumption 80.0", "shear_modulus_gpa: !guess 80.0");
    assert_int_equal(engine_doc_load(&ed, p, &err), TV_EINPUT);
    char want[160];
    snprintf(want, sizeof want, "%s:%d:22: crankshaft.shear_modulus_gpa: the source tag !guess is not one of",
             p, line_of(p, "!guess"));
    assert_contains(err.msg, want);
    g_free(p);
}

/* notes on single values (engine_cfg.c load_notes): each names a value of the file and says
 * something; the shipped notes load and are kept in the document for the dossier */
static void test_notes(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    json_t *ns = json_object_get(ed->data, "notes");
    assert_true(json_array_size(ns) >= 4);
    assert_string_equal(json_string_value(json_object_get(json_array_get(ns, 0), "key")),
                        "engine.masses.rod_inertia_cg_kg_m2");
    engine_doc_free(ed);
    const char *K = "  - key: engine.masses.rod_inertia_cg_kg_m2\n";
    char *p = variant("nokey.yaml", K, "  - key: engine.masses.rod_inertia_kg_m2\n");
    char where[96];
    snprintf(where, sizeof where, "nokey.yaml:%d:10: notes[0].key: names no value of this file",
             line_of(p, "rod_inertia_kg_m2\n"));
    expect_error(p, (const char *[]){where, "(got 'engine.masses.rod_inertia_kg_m2')", NULL});
    free(p);
    p = variant("badidx.yaml", K, "  - key: crankshaft.segments[9]\n");
    expect_error(p, (const char *[]){"notes[0].key: names no value of this file", NULL});
    free(p);
    p = variant("okidx.yaml", K, "  - key: crankshaft.segments[3]\n");
    assert_int_equal(engine_doc_load(&ed, p, &err), 0);
    engine_doc_free(ed);
    free(p);
    p = variant("extra.yaml", K, "  - key: engine.masses.rod_mass_kg\n    by: me\n");
    expect_error(p, (const char *[]){"notes[0].by: unknown key", NULL});
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_loads),
        cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_missing_key),
        cmocka_unit_test(test_wrong_type),
        cmocka_unit_test(test_non_finite),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_zero_length_segment),
        cmocka_unit_test(test_impossible_geometry),
        cmocka_unit_test(test_firing_order_mismatch),
        cmocka_unit_test(test_duplicate_and_syntax),
        cmocka_unit_test(test_several_errors),
        cmocka_unit_test(test_torque_source),
        cmocka_unit_test(test_cli_check),
        cmocka_unit_test(test_limits_shared_with_cli),
        cmocka_unit_test(test_source_tags),
        cmocka_unit_test(test_notes),
    };
    return cmocka_run_group_tests_name("engine_cfg", tests, setup, teardown);
}
