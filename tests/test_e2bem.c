/* A blade-element propeller as a load of an engine/2 line (issue 14): the boxer-four example with
 * the Saito-450's blade_element block (cases/engines/saito450-bem.yaml, copied verbatim) at its
 * propeller node, and a balance load at the alternator holding the speed.
 *   (a) the load's α1, α2 and fit residuals per pitch equal engine/1's for the same block (1e-12:
 *       the same reader and fit);
 *   (b) a rigid run at --pitch 6, 5000 rev/min: the propeller's reported mean torque at its own
 *       speed equals the trapezoid time mean of α1 ω + α2 ω² over the record's propeller-node
 *       speed (the mean linesim_load_out defines), to 1e-9; `tvcert simulate --pitch 6` runs;
 *   (d) a polar file's bytes, and a torque table's, are in the line survey's case hash (the polar's
 *       SHA-256 in the doc);
 *   (c) a missing polar file and a fit residual over max_residual_pct: exit 2 at file:line. */
#include "tv_test.h"

#include "base.h"
#include "engine2_cfg.h"
#include "engine_cfg.h"
#include "linesim.h"
#include "linesurvey.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RPM (30.0 / M_PI)

static char *tmp;

static char *replace(char *s, const char *from, const char *to)
{
    gchar **v = g_strsplit(s, from, -1);
    assert_true(g_strv_length(v) == 2); /* exactly once */
    char *r = g_strjoinv(to, v);
    g_strfreev(v);
    g_free(s);
    return r;
}

/* the boxer four up to its loads, the CSVs by absolute path, then the propeller with Saito's
 * blade_element block (with the change from → to applied, when from) and the balance load */
static char *variant(const char *name, const char *from, const char *to)
{
    char *box = tvt_read_file("cases/engines/boxer4-gearbox-example.yaml");
    char *bem = tvt_read_file("cases/engines/saito450-bem.yaml");
    assert_non_null(box);
    assert_non_null(bem);
    char *cut = strstr(box, "\nloads:");
    assert_non_null(cut);
    cut[1] = 0;
    char *cwd = g_get_current_dir(), *dir = g_build_filename(cwd, "cases", "engines", NULL);
    char *head = g_strdup(box), *a = g_strdup_printf("curve: !assumption %s/inline6-diesel", dir),
         *b = g_strdup_printf("peak_pressure: !assumption %s/boxer4", dir);
    head = replace(head, "curve: !assumption inline6-diesel", a);
    head = replace(head, "peak_pressure: !assumption boxer4", b);
    /* the block: "  blade_element:" to the end of the reference_speed_rpm line, two deeper */
    char *s = strstr(bem, "  blade_element:"), *e = strstr(s, "reference_speed_rpm");
    e = strchr(e, '\n');
    e[1] = 0;
    gchar **lines = g_strsplit(s, "\n", -1);
    GString *t = g_string_new(head);
    g_string_append(t, "loads:\n  - name: propeller\n    node: propeller\n    law: propeller\n"
                       "    torque: blade-element\n");
    for (int i = 0; lines[i] && lines[i][0]; i++) g_string_append_printf(t, "  %s\n", lines[i]);
    g_string_append(t, "  - {name: brake, node: alternator, law: balance}\n");
    char *text = g_string_free(t, FALSE);
    if (from) text = replace(text, from, to);
    char *p = tvt_write_file(tmp, name, text);
    g_strfreev(lines);
    g_free(text), g_free(head), g_free(a), g_free(b), g_free(cwd), g_free(dir);
    free(box), free(bem);
    return p;
}

static engine2_doc *load2(const char *path)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    int rc = engine2_doc_load(&e, path, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    return e;
}

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("e2bem");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    g_free(tmp);
    return 0;
}

/* (a) the same fit as engine/1's */
static void test_fit_equals_engine1(void **state)
{
    (void)state;
    engine_doc *e1 = NULL;
    assert_int_equal(tvt_engine_load(&e1, "cases/engines/saito450-bem.yaml"), 0);
    char *p = variant("a.yaml", NULL, NULL);
    engine2_doc *e2 = load2(p);
    assert_int_equal(e2->nload, 2);
    const e2_load *l = &e2->load[0];
    assert_int_equal(l->law, E2_LAW_PROPELLER);
    assert_non_null(l->bem);
    assert_int_equal(l->prop.n, 3);
    assert_int_equal(e1->eng.prop.n, 3);
    for (int i = 0; i < 3; i++) {
        printf("  pitch %g in: a1 %.12e / %.12e, a2 %.12e / %.12e (engine/2 / engine/1), max %.4f %%\n",
               l->prop.pitch_in[i], l->prop.a1[i], e1->eng.prop.a1[i], l->prop.a2[i],
               e1->eng.prop.a2[i], 100 * l->bem->pitch[i].fit.max_rel);
        assert_close(l->prop.pitch_in[i], e1->eng.prop.pitch_in[i], 1e-12, 0);
        assert_close(l->prop.a1[i], e1->eng.prop.a1[i], 1e-12, 0);
        assert_close(l->prop.a2[i], e1->eng.prop.a2[i], 1e-12, 0);
        assert_close(l->bem->pitch[i].fit.rms_rel, e1->bem->pitch[i].fit.rms_rel, 1e-12, 0);
        assert_close(l->bem->pitch[i].fit.max_rel, e1->bem->pitch[i].fit.max_rel, 1e-12, 0);
    }
    /* check prints the fit per pitch as engine/1's check does */
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", p, NULL), 0);
    assert_contains(out, "load 'propeller' at 'propeller': propeller, torque from blade-element");
    assert_contains(out, "load 'brake' at 'alternator': balance (quadratic");
    assert_contains(out, "pitch in  beta75 deg  a1 N m s    a2 N m s^2   fit rms %  max %");
    char row[128];
    snprintf(row, sizeof row, "%.4e  %.4e  %9.3f  %6.3f", e1->eng.prop.a1[1], e1->eng.prop.a2[1],
             100 * e1->bem->pitch[1].fit.rms_rel, 100 * e1->bem->pitch[1].fit.max_rel);
    assert_contains(out, row);
    free(out), free(er);
    engine2_doc_free(e2);
    engine_doc_free(e1);
    free(p);
}

/* (b) the run's mean propeller torque is the fit's, at the propeller's own speed */
static void test_simulate_mean_torque(void **state)
{
    (void)state;
    char *p = variant("b.yaml", NULL, NULL);
    engine2_doc *e = load2(p);
    linesim_spec sp;
    linesim_spec_default(&sp, e);
    sp.kind = LINESYS_RIGID;
    sp.rpm = 5000;
    sp.pitch_in = 6;
    linesim_out o;
    tv_err err = {0};
    int rc = linesim_run(e, &sp, &o, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    const double a1 = e->load[0].prop.a1[1], a2 = e->load[0].prop.a2[1];
    assert_close(o.load[0].a1, a1, 0, 0);
    assert_close(o.load[0].a2, a2, 0, 0);
    const linerun_result *r = &o.res;
    const int col = 2 + r->nelem + e->load[0].node;
    double T = 0, Q = 0, W = 0;
    for (long i = 0; i + 1 < r->nrec; i++) {
        const double *x = &r->rec[i * r->rec_width], *y = x + r->rec_width;
        const double dt = y[0] - x[0], wa = x[col], wb = y[col];
        T += dt;
        W += 0.5 * dt * (wa + wb);
        Q += 0.5 * dt * (a1 * wa + a2 * wa * wa + a1 * wb + a2 * wb * wb);
    }
    const double wbar = W / T;
    printf("  propeller at %.4f rev/min (own): mean torque %.9f N m reported, %.9f from the fit over "
           "the record, %.9f at the mean speed\n",
           o.load[0].speed_rpm, o.load[0].torque_nm, Q / T, a1 * wbar + a2 * wbar * wbar);
    assert_close(o.load[0].torque_nm, Q / T, 1e-9, 0);
    assert_close(o.load[0].speed_rpm, wbar * RPM, 1e-12, 0);
    /* the propeller turns at the gear's speed ratio (1/2.43, as the file writes it) of the crank's */
    assert_close(o.load[0].r, 1 / 2.43, 1e-4, 0);
    /* (omega_mean is the record's angle over its time, the load's speed the trapezoid of the sampled
     * speed: 1.1e-8 apart here, the trapezoid's quadrature error) */
    assert_close(o.load[0].speed_rpm, o.res.omega_mean * RPM * o.load[0].r, 1e-7, 0);
    /* the speed fluctuation (0.1 %) moves the mean of a2 ω² by its square only */
    assert_close(o.load[0].torque_nm, a1 * wbar + a2 * wbar * wbar, 1e-5, 0);
    linesim_out_clear(&o);
    char *out = NULL, *er = NULL;
    rc = tvt_run_tvcert(&out, &er, "simulate", p, "--pitch", "6", "--rpm", "5000", "--model",
                        "rigid", NULL);
    if (rc) fprintf(stderr, "%s\n", er);
    assert_int_equal(rc, 0);
    assert_contains(out, "propeller");
    free(out), free(er);
    engine2_doc_free(e);
    free(p);
}

/* the survey matrix of the in-line six, its engine and sections replaced, one speed */
static char *matrix(const char *name, const char *engine)
{
    char *m = tvt_read_file("cases/matrices/inline6-survey.yaml");
    char *e = g_strdup_printf("engine: %s", engine);
    m = replace(m, "engine: ../engines/inline6-diesel.yaml", e);
    m = replace(m, "speeds_rpm: {from: 1000, to: 2550, step: 25}",
                "speeds_rpm: [5000]\n  pitches_in: [6]"); /* the propeller load needs its pitch */
    m = replace(m, "element: cylinder 4 - cylinder 5", "element: propeller shaft");
    m = replace(m, "element: cylinder 6 - flywheel", "element: propeller shaft");
    m = replace(m, "element: gear train - cylinder 1", "element: propeller shaft");
    char *p = tvt_write_file(tmp, name, m);
    g_free(m), g_free(e);
    return p;
}

static void case_hash(const char *mx, char out[65])
{
    ls_matrix *m = NULL;
    tv_err err = {0};
    int rc = ls_load(&m, mx, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(m->ncase, 1);
    snprintf(out, 65, "%s", m->cases[0].hash);
    ls_free(m);
}

/* (d) the polar file's bytes in the case hash */
static void test_polar_in_case_hash(void **state)
{
    (void)state;
    static const char polar[] = "# test polar\nalpha CL CD\n-8.0 -0.42 0.0300\n-4.0 0.00 0.0160\n"
                                "0.0 0.42 0.0110\n4.0 0.84 0.0130\n8.0 1.18 0.0210\n12.0 1.30 0.0420\n";
    free(tvt_write_file(tmp, "n4412.dat", polar));
    char *p = variant("d.yaml", "      naca: !assumption", "      polar_file: n4412.dat\n        naca: !assumption");
    engine2_doc *e = load2(p);
    assert_int_equal(e->load[0].bem->npolar, 1);
    char want[65];
    char *pp = g_build_filename(tmp, "n4412.dat", NULL);
    assert_int_equal(base_file_sha256(pp, want), 0);
    assert_string_equal(e->load[0].bem->polar_sha256[0], want);
    engine2_doc_free(e);
    char *mx = matrix("m.yaml", p), h1[65], h2[65], h3[65];
    case_hash(mx, h1);
    /* one drag value changed in the polar file only: a different case */
    free(tvt_write_file(tmp, "n4412.dat", "# test polar\nalpha CL CD\n"
                        "-8.0 -0.42 0.0300\n-4.0 0.00 0.0160\n0.0 0.42 0.0111\n4.0 0.84 0.0130\n"
                        "8.0 1.18 0.0210\n12.0 1.30 0.0420\n"));
    case_hash(mx, h2);
    free(tvt_write_file(tmp, "n4412.dat", polar));
    case_hash(mx, h3);
    printf("  case hash %.12s, polar edited %.12s, restored %.12s\n", h1, h2, h3);
    assert_string_not_equal(h1, h2);
    assert_string_equal(h1, h3);
    g_free(pp);
    free(mx), free(p);
    /* a torque table's CSV likewise (the other file a load reads) */
    free(tvt_write_file(tmp, "alt.csv", "speed_rpm,torque_nm\n0,2\n3000,6\n9000,10\n"));
    p = variant("d2.yaml", "law: balance}\n", "law: balance}\n  - {name: alt, node: driven gear, law: table, csv: alt.csv}\n");
    mx = matrix("m2.yaml", p);
    case_hash(mx, h1);
    free(tvt_write_file(tmp, "alt.csv", "speed_rpm,torque_nm\n0,2\n3000,6\n9000,11\n"));
    case_hash(mx, h2);
    printf("  with a torque table: case hash %.12s, table edited %.12s\n", h1, h2);
    assert_string_not_equal(h1, h2);
    free(mx), free(p);
}

static void expect_bad(const char *name, const char *from, const char *to, const char *needle,
                       const char *at)
{
    char *p = variant(name, from, to);
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "check", p, NULL);
    if (rc != 2) fprintf(stderr, "%s: rc %d: %s\n", name, rc, er);
    assert_int_equal(rc, 2);
    assert_contains(er, needle);
    char want[512];
    snprintf(want, sizeof want, "%s:%d:", p, tvt_line_of(p, at));
    assert_contains(er, want);
    free(out), free(er), free(p);
}

/* (c) bad input at file:line:column, exit 2 */
static void test_bad_inputs(void **state)
{
    (void)state;
    expect_bad("c1.yaml", "      naca: !assumption", "      polar_file: nothere.dat\n        naca: !assumption",
               "loads[0].blade_element.sections.polar_file: ", "polar_file: nothere.dat");
    expect_bad("c2.yaml", "reference_speed_rpm: !assumption 4000",
               "reference_speed_rpm: !assumption 4000\n        max_residual_pct: 0.1",
               "loads[0].blade_element.fit: pitch 4 in: Eq. 10 misses the blade-element torque by",
               "max_residual_pct: 0.1");
    expect_bad("c3.yaml", "    torque: blade-element\n", "    torque: table\n",
               "loads[0].blade_element: only with torque: blade-element", "diameter_mm: !paper 609.6");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_equals_engine1),
        cmocka_unit_test(test_simulate_mean_torque),
        cmocka_unit_test(test_polar_in_case_hash),
        cmocka_unit_test(test_bad_inputs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
