/* Stress at every named critical section (issue 12, item 1): the shear at a section from the state
 * (sys.h sys_section) against the closed form of a statically twisted shaft, full against reduced
 * with every mode kept, the governing section of a case, and the matrix's limits.sections errors
 * at file:line:column. */
#include "tv_test.h"

#include "engine_cfg.h"
#include "matrix.h"
#include "results.h"
#include "sys.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/saito450.yaml"
#define SURVEY "cases/matrices/saito450-survey.yaml"

static engine_doc *ed;

static int setup(void **state)
{
    (void)state;
    return tvt_engine_load(&ed, REF);
}

static int teardown(void **state)
{
    (void)state;
    engine_doc_free(ed);
    return 0;
}

static eng_model *model(int constant_inertia)
{
    tv_engine p = ed->eng;
    p.constant_inertia = constant_inertia;
    eng_model *e = NULL;
    tv_err err = {0};
    assert_int_equal(eng_new(&e, &p, &err), 0);
    return e;
}

/* every end of every segment (8 for the reference shaft's 4), the propeller end of segment 3 at a
 * given radius 5.385 mm instead of its stiffness radius */
static int all_ends(const eng_model *e, sys_section *sec)
{
    int n = 0;
    for (int s = 0; s < e->par.nseg; s++)
        for (int end = 0; end < 2 && n < SYS_MAX_SECTIONS; end++)
            sec[n++] = (sys_section){s, end, (s == 2 && end == 1) ? 5.385e-3 : e->par.seg_radius[s]};
    return n;
}

/* The shaft twisted statically by a constant torque T: the engine's gas torque T, the propeller's
 * T at the speed (a1 = T/ω, a2 = 0), constant inertia: no acceleration, so every section carries T
 * and its shear is T·R/J with J = GJ/G of its segment.  Full model and the reduced one with a
 * single mode (the constraint modes hold the static shape exactly) — within 1e-9. */
static void test_static_twist_closed_form(void **state)
{
    (void)state;
    eng_model *e = model(1);
    const double T = 2.385, w = 431.7, G = e->par.shear_modulus;
    for (int kind = SYS_FLEXIBLE; kind <= SYS_FULL; kind++) {
        sys_case cs = {.kind = (enum sys_kind)kind, .modes = 1, .pitch_in = 6, .throttle = 0.5,
                       .throttle_end = 0.5, .zeta1 = 0.02, .zeta_internal = -1};
        cs.nsec = all_ends(e, cs.sec);
        sys_model *s = NULL;
        tv_err err = {0};
        assert_int_equal(sys_new(&s, e, &cs, &err), 0);
        assert_int_equal(s->nsec, 8);
        fourier qm = {0}, qc = {0};
        qm.n = qc.n = 1;
        qm.a0 = T;
        assert_int_equal(sys_set_loads(s, &qm, &qc, T / w, 0), 0);
        double *qt = calloc((size_t)s->n, sizeof *qt), *y = calloc((size_t)s->ny, sizeof *y);
        sys_quasi_static(s, 0.731, w, 0.0, qt);
        sys_pack_state(s, 0.731, w, qt, NULL, y);
        sys_out o;
        sys_outputs(s, y, NULL, &o);
        for (int k = 0; k < s->nsec; k++) {
            const sys_section *x = &cs.sec[k];
            double J = e->par.seg[x->seg].gj / G, want = T * x->radius / J;
            print_message("# %s seg %d end %d R %.3f mm: %.9g MPa (T R / J %.9g)\n",
                          kind == SYS_FULL ? "full" : "reduced k=1", x->seg + 1, x->end,
                          x->radius * 1e3, o.sec_shear[k] / 1e6, want / 1e6);
            assert_close(o.sec_shear[k], want, 1e-9, 0);
        }
        /* the torque plate's section is the single section's shear, to the last bit */
        assert_close(o.sec_shear[7], o.shear, 1e-15, 0);
        free(qt);
        free(y);
        sys_free(s);
    }
    eng_free(e);
}

/* A dynamic load (the engine's own gas torque and varying inertia at a crank angle, the whole
 * system accelerating: the shaft's inertia makes the torque differ along it): the reduced model
 * with every internal mode kept is a change of basis of the full one, so each section's shear is
 * the same within 1e-9 (of the largest). */
static void test_full_equals_reduced_all_modes(void **state)
{
    (void)state;
    eng_model *e = model(0);
    double tau[2][SYS_MAX_SECTIONS];
    int nsec = 0;
    for (int m = 0; m < 2; m++) {
        sys_case cs = {.kind = m ? SYS_FULL : SYS_FLEXIBLE, .modes = e->shaft->ndof - 2,
                       .pitch_in = 6, .throttle = 0.63, .throttle_end = 0.63, .zeta1 = 0.02,
                       .zeta_internal = 0.01};
        cs.nsec = nsec = all_ends(e, cs.sec);
        sys_model *s = NULL;
        tv_err err = {0};
        assert_int_equal(sys_new(&s, e, &cs, &err), 0);
        double *qt = calloc((size_t)s->n, sizeof *qt), *y = calloc((size_t)s->ny, sizeof *y);
        sys_quasi_static(s, 2.385, 455.0, 0.0, qt);
        sys_pack_state(s, 2.385, 455.0, qt, NULL, y);
        sys_out o;
        sys_outputs(s, y, NULL, &o);
        memcpy(tau[m], o.sec_shear, sizeof tau[m]);
        free(qt);
        free(y);
        sys_free(s);
    }
    double big = 0, spread = 0;
    for (int k = 0; k < nsec; k++) big = fmax(big, fabs(tau[1][k]));
    for (int k = 0; k < nsec; k++) {
        print_message("# section %d: full %.12g, reduced %.12g MPa\n", k, tau[1][k] / 1e6,
                      tau[0][k] / 1e6);
        assert_close(tau[0][k], tau[1][k], 0, 1e-9 * big);
        spread = fmax(spread, fabs(tau[1][k] - tau[1][nsec - 1]));
    }
    /* the load is not uniform: the sections' shears do differ (else the test could not fail on a
     * wrong row) */
    assert_true(spread > 1e-4 * big);
    eng_free(e);
}

/* Two sections of hand-computed limits (tvt_hand_limits): A with the limits' own notch, B a
 * sharper notch (K_t 3.15) and a smaller size factor; B carries a little less alternating shear
 * but its allowable is lower, so B governs; each allowable and margin by hand. */
static void test_lower_allowable_governs(void **state)
{
    (void)state;
    crit_limits l = tvt_hand_limits();
    l.nsec = 2;
    crit_section *a = &l.sec[0], *b = &l.sec[1];
    memset(a, 0, 2 * sizeof *a);
    snprintf(a->name, sizeof a->name, "A");
    a->segment = 3, a->end = 1, a->radius_mm = 6, a->k_size = 0.883, a->kt = 2.385, a->q = 0.78;
    snprintf(b->name, sizeof b->name, "B");
    b->segment = 1, b->end = 0, b->radius_mm = 6, b->k_size = 0.861, b->kt = 3.15, b->q = 0.81;
    crit_limits_derive(&l);
    double te = 1086.5 * 0.47 * 0.577, ke = 1 - 0.08 * crit_reliability_z(99.9);
    double allow_a = te * 0.712 * 0.883 * ke / ((1 + 0.78 * 1.385) * 1.65);
    double allow_b = te * 0.712 * 0.861 * ke / ((1 + 0.81 * 2.15) * 1.65);
    assert_close(a->allowable_mpa, allow_a, 1e-12, 0);
    assert_close(b->allowable_mpa, allow_b, 1e-12, 0);
    assert_close(l.allowable_mpa, allow_a, 1e-12, 0); /* the single section's fields: sec[0]'s */
    assert_true(allow_b < allow_a);

    res_case r;
    res_case_init(&r);
    r.status = RES_OK;
    r.has_post = 1;
    r.spec.nsec = r.post.nsec = 2;
    snprintf(r.spec.sec[0].name, sizeof r.spec.sec[0].name, "A");
    snprintf(r.spec.sec[1].name, sizeof r.spec.sec[1].name, "B");
    r.post.shear_alt = r.post.sec[0].alt = 31.7;
    r.post.shear_mean = r.post.sec[0].mean = r.post.sec[1].mean = 4.2;
    r.post.sec[1].alt = 30.9;
    crit_assessment sa[CRIT_MAX_SECTIONS], ca;
    int g = res_case_assess_sections(&l, &r, sa);
    res_case_assess(&l, &r, &ca);
    assert_int_equal(g, 1);
    assert_close(sa[0].margin, allow_a / 31.7 - 1, 1e-12, 0);
    assert_close(sa[1].margin, allow_b / 30.9 - 1, 1e-12, 0);
    assert_close(ca.margin, sa[1].margin, 0, 0);
    assert_close(ca.allowable_mpa, allow_b, 1e-12, 0);
    assert_string_equal(ca.verdict, sa[1].verdict);
    /* equal margins: the first listed governs; a result without the sections (the rigid model,
     * a store from before them): judged at the single section, sec[0]'s */
    r.post.sec[1].alt = 31.7 * allow_b / allow_a;
    assert_int_equal(res_case_assess_sections(&l, &r, sa), crit_governing(sa, 2));
    r.post.nsec = 0;
    assert_int_equal(res_case_assess_sections(&l, &r, sa), -1);
    res_case_assess(&l, &r, &ca);
    assert_close(ca.margin, allow_a / 31.7 - 1, 1e-12, 0);
    r.post.nsec = 2;
    res_case_clear(&r);
}

/* The rigid model records no section (no twist); a section off the shaft is refused */
static void test_rigid_and_bad_section(void **state)
{
    (void)state;
    eng_model *e = model(0);
    sys_case cs = {.kind = SYS_RIGID, .pitch_in = 6, .throttle = 0.5, .throttle_end = 0.5,
                   .zeta1 = -1, .zeta_internal = -1};
    cs.nsec = all_ends(e, cs.sec);
    sys_model *s = NULL;
    tv_err err = {0};
    assert_int_equal(sys_new(&s, e, &cs, &err), 0);
    assert_int_equal(s->nsec, 0);
    sys_free(s);
    cs.kind = SYS_FULL;
    cs.sec[3].seg = 4; /* the reference shaft has segments 0 .. 3 */
    assert_int_equal(sys_new(&s, e, &cs, &err), TV_EINPUT);
    tvt_assert_contains(err.msg, "stress section 4: segment 5 of 4", __FILE__, __LINE__);
    assert_null(s);
    eng_free(e);
}

/* result.json's sections and the manifest's limits.sections read back as written */
static void test_json_roundtrip(void **state)
{
    (void)state;
    res_case r, b;
    res_case_init(&r);
    r.status = RES_OK;
    r.has_post = 1;
    r.spec.kind = CASE_TRANSIENT;
    r.post.transient = 1;
    r.post.mean_rpm = 4321.5;
    r.post.shear_mean = 4.2, r.post.shear_max = r.post.tr_peak_max = 38.85;
    r.post.shear_min = r.post.tr_peak_min = -31.3;
    r.post.shear_alt = r.post.tr_alt_max = 35.075;
    r.post.tr_rpm_start = r.post.tr_rpm_end = r.post.tr_rpm_max = r.post.tr_rpm_min = 4321.5;
    r.post.tr_ramp_start_s = r.post.tr_ramp_end_s = r.post.tr_hold_s = 0.5;
    r.post.cyc_worst = -1;
    r.recorded_s = 2.5;
    r.spec.nsec = r.post.nsec = 2;
    for (int k = 0; k < 2; k++) {
        snprintf(r.spec.sec[k].name, sizeof r.spec.sec[k].name, "section %c", 'A' + k);
        r.spec.sec[k].segment = 3 - 2 * k;
        r.spec.sec[k].end = 1 - k;
        r.spec.sec[k].radius_m = k ? 5.385e-3 : 0;
        post_section *x = &r.post.sec[k];
        x->radius_mm = k ? 5.385 : 6.0;
        x->mean = 4.2 + k, x->max = 38.85 + k, x->min = -31.3 - k, x->alt = 35.075 + k;
        x->nrf = 2;
        x->rf_range = malloc(2 * sizeof(double));
        x->rf_mean = malloc(2 * sizeof(double));
        x->rf_count = malloc(2 * sizeof(double));
        x->rf_range[0] = 70.14, x->rf_range[1] = 3.02;
        x->rf_mean[0] = 4.1, x->rf_mean[1] = -0.3;
        x->rf_count[0] = 0.5, x->rf_count[1] = 17;
        x->rf_counted = 17.5;
    }
    json_t *j = res_case_to_json(&r, 0);
    tv_err err = {0};
    int rc = res_case_from_json(j, &b, "result.json", &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(b.post.nsec, 2);
    assert_int_equal(b.spec.nsec, 2);
    for (int k = 0; k < 2; k++) {
        assert_string_equal(b.spec.sec[k].name, r.spec.sec[k].name);
        assert_int_equal(b.spec.sec[k].segment, r.spec.sec[k].segment);
        assert_int_equal(b.spec.sec[k].end, r.spec.sec[k].end);
        assert_close(b.spec.sec[k].radius_m, r.spec.sec[k].radius_m, 1e-15, 0);
        const post_section *x = &r.post.sec[k], *y = &b.post.sec[k];
        assert_close(y->radius_mm, x->radius_mm, 0, 0);
        assert_close(y->alt, x->alt, 0, 0);
        assert_close(y->mean, x->mean, 0, 0);
        assert_int_equal(y->nrf, 2);
        assert_close(y->rf_range[0], 70.14, 0, 0);
        assert_close(y->rf_count[1], 17, 0, 0);
        assert_close(y->rf_counted, 17.5, 0, 0);
    }
    json_decref(j);
    res_case_clear(&b);
    res_case_clear(&r);

    mx_matrix *m = NULL;
    assert_int_equal(mx_load(&m, SURVEY, &err), 0);
    json_t *lj = res_limits_json(&m->limits);
    crit_limits l;
    assert_int_equal(res_limits_from_json(lj, &l, "manifest.json", &err), 0);
    assert_int_equal(l.nsec, 2);
    for (int k = 0; k < 2; k++) {
        assert_string_equal(l.sec[k].name, m->limits.sec[k].name);
        assert_close(l.sec[k].allowable_mpa, m->limits.sec[k].allowable_mpa, 0, 0);
        assert_close(l.sec[k].kf_notch, m->limits.sec[k].kf_notch, 0, 0);
        assert_close(l.sec[k].k_size, m->limits.sec[k].k_size, 0, 0);
        assert_int_equal(l.sec[k].segment, m->limits.sec[k].segment);
        assert_int_equal(l.sec[k].end, m->limits.sec[k].end);
        assert_string_equal(l.sec[k].kt_source, m->limits.sec[k].kt_source);
    }
    json_decref(lj);
    mx_free(m);
}

/* the survey matrix with one text replaced, in a fresh folder, loaded: its error text (caller
 * frees), the path in *path (caller frees) */
static char *load_variant(const char *from, const char *to, char **path)
{
    char *dir = tvt_tmpdir("sections");
    char *abs = g_canonicalize_filename("cases/engines/saito450.yaml", NULL);
    char *eng_line = g_strdup_printf("engine: %s", abs);
    /* the engine by its absolute path; the captures (relative to the matrix) left out */
    char *ref = tvt_read_file(SURVEY);
    char *cut = strstr(ref, "\nmeasurements:\n");
    assert_non_null(cut);
    cut[1] = '\0';
    char *p0 = tvt_write_file(dir, "m0.yaml", ref);
    char *p1 = tvt_variant(p0, dir, "m1.yaml", "engine: ../engines/saito450.yaml", eng_line);
    *path = tvt_variant(p1, dir, "m.yaml", from, to);
    free(ref);
    g_free(p0);
    mx_matrix *m = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, *path, &err);
    mx_free(m);
    g_free(abs);
    g_free(eng_line);
    g_free(p1);
    g_free(dir);
    return rc ? g_strdup(err.msg) : NULL;
}

static void expect_error(const char *from, const char *to, const char *needle, const char *keypath,
                         const char *what)
{
    char *path = NULL, *msg = load_variant(from, to, &path);
    assert_non_null(msg);
    char *text = tvt_read_file(path);
    const char *at = strstr(text, needle);
    assert_non_null(at);
    int line = 1, col = 1;
    for (const char *c = text; c < at; c++) {
        if (*c == '\n') line++, col = 1;
        else col++;
    }
    char *want = g_strdup_printf("%s:%d:%d: %s: %s", path, line, col, keypath, what);
    gchar **lines = g_strsplit(msg, "\n", -1); /* every line a comment of the test output */
    for (gchar **l = lines; *l; l++) print_message("# %s\n", *l);
    g_strfreev(lines);
    tvt_assert_contains(msg, want, __FILE__, __LINE__);
    g_free(want);
    free(text);
    g_free(msg);
    char *dir = g_path_get_dirname(path);
    tvt_rmtree(dir);
    g_free(dir);
    g_free(path);
}

/* limits.sections errors name the file, line and column of the offending value */
static void test_matrix_errors(void **state)
{
    (void)state;
    /* the reference survey loads as shipped, with its two sections */
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, SURVEY, &err), 0);
    assert_int_equal(m->limits.nsec, 2);
    assert_close(m->limits.sec[0].allowable_mpa, 49.56271753897754, 1e-12, 0);
    assert_close(m->limits.allowable_mpa, m->limits.sec[0].allowable_mpa, 0, 0);
    assert_close(m->limits.sec[1].radius_mm, 6.0, 0, 0);
    assert_int_equal(m->cases[0].spec.nsec, 2);
    mx_free(m);
    /* a segment beyond the engine file's crankshaft */
    expect_error("      segment: 2\n", "      segment: 7\n", "7\n      end: engine",
                 "limits.sections[1].segment",
                 "must be 1 .. 4: the engine file's crankshaft has 4 segments (got 7)");
    /* a notch without the source of its K_t */
    expect_error("        kt: 1.65\n        kt_source: >-\n", "        kt: 1.65\n        kt_from: >-\n",
                 "kt: 1.65", "limits.sections[1].notch.kt_source", "missing required key");
    expect_error("        kt: 1.65\n        kt_source: >-\n", "        kt: 1.65\n        kt_source: \"\"\n        kq: >-\n",
                 "\"\"\n        kq", "limits.sections[1].notch.kt_source",
                 "must say where the value comes from (got an empty text)");
    /* the first section is the torque plate */
    expect_error("      segment: 4\n", "      segment: 3\n", "name: torque-plate spline root",
                 "limits.sections[0]", "the first section must be the torque plate");
    /* the single section's notch besides sections */
    expect_error("  reliability: 99 %\n", "  reliability: 99 %\n  notch: {kf: 2, source: x}\n",
                 "{kf: 2", "limits.notch", "with limits.sections each section gives its own");
}

/* End to end: a small survey with the reference limits and a fillet notch sharp enough (K_t 3.5)
 * that the fillet governs: the store names the governing section per case, and the dossier tables
 * the sections, names the governing section on the case pages and notes it in the results table. */
static void test_store_and_dossier(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("sections-run");
    char *abs = g_canonicalize_filename(REF, NULL);
    char *ref = tvt_read_file(SURVEY);
    char *cut = strstr(ref, "\naxes:\n");
    assert_non_null(cut);
    cut[1] = '\0';
    GString *t = g_string_new(ref);
    g_string_append(t, "axes:\n  pitches_in: [6]\n  speeds_rpm: [4000]\n");
    char *m0 = tvt_write_file(dir, "m0.yaml", t->str);
    char *eng_line = g_strdup_printf("engine: %s", abs);
    char *m1 = tvt_variant(m0, dir, "m1.yaml", "engine: ../engines/saito450.yaml", eng_line);
    char *m2 = tvt_variant(m1, dir, "m2.yaml", "  refine_step_rpm: 10\n", "");
    char *m = tvt_variant(m2, dir, "m.yaml", "        kt: 1.65\n", "        kt: 3.5\n");
    char *st = g_build_filename(dir, "store", NULL), *pdf = g_build_filename(dir, "d.pdf", NULL);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", m, "--out", st, "-q", "-j", "2", NULL);
    if (rc > 1) print_error("run: %s\n", err ? err : "");
    assert_true(rc == 0 || rc == 1); /* 1: the survey does not show compliance */
    free(out), free(err);
    out = err = NULL;
    char *mf = g_build_filename(st, "manifest.json", NULL);
    char *mt = tvt_read_file(mf);
    tvt_assert_contains(mt, "\"governing_section\": \"crank-journal shoulder fillet\"", __FILE__,
                        __LINE__);
    rc = tvt_run_tvcert(&out, &err, "report", st, "-o", pdf, NULL);
    if (rc) print_error("report: %s\n", err ? err : "");
    assert_int_equal(rc, 0);
    char *text = tvt_pdf_text(pdf);
    tvt_assert_contains(text, "The named critical sections", __FILE__, __LINE__);
    tvt_assert_contains(text, "governing section: the crank-journal shoulder fillet", __FILE__,
                        __LINE__);
    tvt_assert_contains(text, "at the governing section, the crank-journal shoulder fillet",
                        __FILE__, __LINE__);
    free(text);
    free(mt);
    free(out), free(err);
    g_free(mf), g_free(st), g_free(pdf), g_free(m), g_free(m2), g_free(m1), g_free(m0);
    g_free(eng_line);
    g_string_free(t, TRUE);
    free(ref);
    g_free(abs);
    tvt_rmtree(dir);
    g_free(dir);
}

/* Without sections nothing changes: a case's settings carry no "sections" key (its content hash
 * is the one it had), the smoke matrix's cases record none */
static void test_no_sections_no_change(void **state)
{
    (void)state;
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, "cases/matrices/smoke.yaml", &err), 0);
    assert_int_equal(m->limits.nsec, 0);
    for (int i = 0; i < m->ncase; i++) {
        assert_int_equal(m->cases[i].spec.nsec, 0);
        json_t *j = res_spec_json(&m->cases[i].spec);
        assert_null(json_object_get(j, "sections"));
        json_decref(j);
    }
    mx_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_twist_closed_form),
        cmocka_unit_test(test_full_equals_reduced_all_modes),
        cmocka_unit_test(test_lower_allowable_governs),
        cmocka_unit_test(test_rigid_and_bad_section),
        cmocka_unit_test(test_json_roundtrip),
        cmocka_unit_test(test_matrix_errors),
        cmocka_unit_test(test_no_sections_no_change),
        cmocka_unit_test(test_store_and_dossier),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
