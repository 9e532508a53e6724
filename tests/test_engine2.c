/* engine/2 (issue 14): the in-line six's file loads with the published values and the inertia
 * split, its errors say file:line:column, `tvcert modes` agrees with an eigensolution the test
 * builds itself from the README table, the other verbs refuse the file, and `tvcert harmonic`
 * agrees with the closed-form two-inertia response and refuses what it cannot do. */
#include "tv_test.h"

#include "engine2_cfg.h"
#include "harm2.h"
#include "slider.h"

#include <glib.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <jansson.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/inline6-diesel.yaml"

static char *tmp;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    tmp = tvt_tmpdir("eng2");
    if (!tmp) return -1;
    /* the CSVs beside the variants, as beside the shipped file */
    char *dir = g_build_filename(tmp, "inline6-diesel", NULL);
    g_mkdir_with_parents(dir, 0755);
    const char *csv[2] = {"pressure-curve.csv", "peak-pressure.csv"};
    for (int i = 0; i < 2; i++) {
        char *src = g_build_filename("cases/engines/inline6-diesel", csv[i], NULL);
        char *text = tvt_read_file(src);
        free(tvt_write_file(dir, csv[i], text));
        free(text);
        g_free(src);
    }
    g_free(dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

/* the README's table */
static const double I_tab[9] = {0.0170, 0.0090, 0.0467, 0.0327, 0.0467, 0.0467, 0.0327, 0.0487, 2.0750};
static const double k_tab[8] = {1.106e6, 1.631e6, 1.253e6, 1.253e6, 1.678e6, 1.253e6, 1.253e6, 1.976e6};

static void test_loads(void **state)
{
    (void)state;
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, REF, &err), 0);
    assert_int_equal(e->nnode, 9);
    assert_int_equal(e->nelem, 8);
    assert_int_equal(e->nthrow, 6);
    assert_int_equal(e->nsec, 8);
    assert_int_equal(e->four_stroke, 1);
    for (int i = 0; i < 9; i++) assert_close(e->node[i].inertia, I_tab[i], 0, 0);
    for (int i = 0; i < 8; i++) {
        assert_close(e->elem[i].k, k_tab[i], 0, 0);
        assert_close(e->elem[i].eta, 0.035, 0, 0);
    }
    for (int i = 0; i < 9; i++) assert_close(e->node[i].c_ground, i >= 2 && i <= 7 ? 2.0 : 0.0, 0, 0);
    static const double fire_deg[6] = {0, 480, 240, 600, 120, 360};
    for (int j = 0; j < 6; j++) {
        assert_int_equal(e->thr[j].node, j + 2);
        assert_close(e->thr[j].ct.fire[0], fire_deg[j] * M_PI / 180, 1e-15, 0);
        assert_close(e->thr[j].ct.sl[0].r, 0.0685, 1e-15, 0);
        assert_close(e->thr[j].ct.sl[0].area, M_PI * 0.105 * 0.105 / 4, 1e-15, 0);
        /* the split: the constant part plus the mean reciprocating share is the published value */
        assert_close(e->thr[j].ct.i_rot + 2.521 * slider_mean_ds2(&e->thr[j].ct.sl[0]), I_tab[j + 2],
                     1e-14, 0);
    }
    /* ... and the frozen inertia's mean over a revolution is the published node inertia */
    double mean[9] = {0}, in[9];
    for (int p = 0; p < 360; p++) {
        engine2_frozen_inertia(e, 2 * M_PI * p / 360, in);
        for (int i = 0; i < 9; i++) mean[i] += in[i] / 360;
    }
    for (int i = 0; i < 9; i++) assert_close(mean[i], I_tab[i], 1e-12, 0);
    assert_int_equal(e->ncurve, 72);
    assert_close(e->curve_angle[e->ncurve - 1], 4 * M_PI, 1e-15, 0);
    double P;
    assert_int_equal(engine2_peak_at(e, 1000, &P, &err), 0);
    /* by hand between the first two rows (997.85, 14.2783) and (1097.22, 14.2783): equal */
    assert_close(P, 14.278330019880716e6, 1e-14, 0);
    assert_int_equal(engine2_peak_at(e, 2300, &P, &err), 0);
    double t = (2300 - 2298.6433599659904) / (2398.3645298023184 - 2298.6433599659904);
    assert_close(P, 1e6 * (13.479125248508947 + t * (11.809145129224653 - 13.479125248508947)), 1e-13, 0);
    assert_int_equal(engine2_peak_at(e, 2560, &P, &err), TV_EINPUT);
    assert_contains(err.msg, "peak-pressure.csv: speed 2560 rev/min is outside the table");
    engine2_doc_free(e);
}

/* a variant of the shipped file with one textual change; the load fails with every fragment */
static void expect_error(const char *name, const char *from, const char *to, const char *const *frags)
{
    char *p = tvt_variant(REF, tmp, name, from, to);
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, p, &err), TV_EINPUT);
    assert_null(e);
    for (int i = 0; frags[i]; i++) assert_contains(err.msg, frags[i]);
    free(p);
}

static char *at_line(const char *name, const char *needle, const char *rest)
{
    char *path = g_build_filename(tmp, name, NULL);
    char *s = g_strdup_printf("%s:%d:%s", path, tvt_line_of(REF, needle), rest);
    g_free(path);
    return s;
}

static void test_errors(void **state)
{
    (void)state;
    /* firing order against the firing angles */
    char *w = at_line("fo.yaml", "firing_order:", "");
    expect_error("fo.yaml", "[1, 5, 3, 6, 2, 4]", "[1, 5, 3, 2, 6, 4]",
                 (const char *[]){w, "firing_order: does not match the cylinders' firing angles (by angle: "
                                     "1 at 0 deg, 5 at 120 deg, 3 at 240 deg, 6 at 360 deg",
                                  NULL});
    g_free(w);
    /* a node name that does not exist */
    expect_error("nn.yaml", "from: cylinder 5, to: cylinder 6", "from: cylinder 5, to: cylinder 7",
                 (const char *[]){"shaft_line.elements[6].to: no node named 'cylinder 7'", NULL});
    /* a loop: the flywheel joined back to the pulley */
    expect_error("loop.yaml", "kind: shaft, from: cylinder 6, to: flywheel,",
                 "kind: shaft, from: cylinder 6, to: flywheel, stiffness_nm_per_rad: 1.976e6}\n    - "
                 "!paper {name: back, kind: coupling, from: flywheel, to: pulley,",
                 (const char *[]){"shaft_line: coupling 'back' closes a loop: nodes 'flywheel' and "
                                  "'pulley' are already joined",
                                  NULL});
    /* a gear ratio <= 0 */
    expect_error("gear.yaml", "kind: shaft, from: pulley, to: gear train, stiffness_nm_per_rad: 1.106e6",
                 "kind: gear, from: pulley, to: gear train, speed_ratio: 0",
                 (const char *[]){"shaft_line.elements[0].speed_ratio: must be > 0", NULL});
    /* the reciprocating share larger than the node */
    expect_error("light.yaml", "{name: cylinder 2, inertia_kg_m2: 0.0327}",
                 "{name: cylinder 2, inertia_kg_m2: 0.006}",
                 (const char *[]){"throws[1]: node 'cylinder 2' has 0.006 kg m^2, not more than its "
                                  "throws' mean reciprocating inertia",
                                  NULL});
    /* the CSVs: angles that go back, a curve short of 720 deg, a header without units */
    char *dir = g_build_filename(tmp, "inline6-diesel", NULL);
    char *curve = tvt_read_file("cases/engines/inline6-diesel/pressure-curve.csv");
    char *bad = tvt_variant("cases/engines/inline6-diesel/pressure-curve.csv", dir, "back.csv",
                            "94.51219512195124,", "44.51219512195124,");
    char *want = g_strdup_printf("%s:%d:1: the first column must increase strictly (got 44.5122 after "
                                 "71.3415)",
                                 bad, tvt_line_of(bad, "44.51219512195124,"));
    expect_error("back.yaml", "inline6-diesel/pressure-curve.csv", "inline6-diesel/back.csv",
                 (const char *[]){"pressure.curve: ", want, NULL});
    g_free(want);
    free(bad);
    bad = tvt_variant("cases/engines/inline6-diesel/pressure-curve.csv", dir, "short.csv",
                      "720,0.2514506769825928\n", "");
    expect_error("short.yaml", "inline6-diesel/pressure-curve.csv", "inline6-diesel/short.csv",
                 (const char *[]){"must cover the four-stroke cycle from 0 to 720 deg (got 0 .. 698.171 deg)",
                                  NULL});
    free(bad);
    bad = tvt_variant("cases/engines/inline6-diesel/pressure-curve.csv", dir, "hdr.csv",
                      "crank_angle_deg,pressure_mpa", "angle,pressure");
    char *hw = g_strdup_printf("%s:1:1: the header crank_angle_deg,pressure_mpa (got 'angle,pressure')", bad);
    expect_error("hdr.yaml", "inline6-diesel/pressure-curve.csv", "inline6-diesel/hdr.csv",
                 (const char *[]){hw, NULL});
    g_free(hw);
    free(bad);
    free(curve);
    g_free(dir);
    /* an unknown source tag and an unknown key are errors like any other */
    expect_error("tag.yaml", "bore_mm: !paper 105.0", "bore_mm: !guess 105.0",
                 (const char *[]){"!guess", NULL});
    expect_error("key.yaml", "pin_offset_mm: !paper 0.0", "pin_ofset_mm: !paper 0.0",
                 (const char *[]){"cranktrain.pin_ofset_mm", NULL});
}

/* the 9×9 lumped model built here from the table, solved by the symmetric eigensolver on
 * M^{-1/2} K M^{-1/2} (not the generalised solver models/line.c uses); the elastic frequencies */
static void independent_f(const double *In, double *f)
{
    gsl_matrix *A = gsl_matrix_calloc(9, 9), *V = gsl_matrix_alloc(9, 9);
    gsl_vector *ev = gsl_vector_alloc(9);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(9);
    for (int i = 0; i < 8; i++) {
        double s = 1 / sqrt(In[i] * In[i + 1]);
        *gsl_matrix_ptr(A, (size_t)i, (size_t)i) += k_tab[i] / In[i];
        *gsl_matrix_ptr(A, (size_t)i + 1, (size_t)i + 1) += k_tab[i] / In[i + 1];
        *gsl_matrix_ptr(A, (size_t)i, (size_t)i + 1) -= k_tab[i] * s;
        *gsl_matrix_ptr(A, (size_t)i + 1, (size_t)i) -= k_tab[i] * s;
    }
    assert_int_equal(gsl_eigen_symmv(A, ev, V, ws), 0);
    gsl_eigen_symmv_sort(ev, V, GSL_EIGEN_SORT_VAL_ASC);
    for (int q = 0; q < 8; q++) f[q] = sqrt(gsl_vector_get(ev, (size_t)q + 1)) / (2 * M_PI);
    gsl_eigen_symmv_free(ws);
    gsl_vector_free(ev);
    gsl_matrix_free(V);
    gsl_matrix_free(A);
}

static double jnum(json_t *o, const char *key) { return json_number_value(json_object_get(o, key)); }

static void test_modes_cli(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "modes", REF, "--json", "--positions", "24", NULL), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    json_t *modes = json_object_get(j, "modes");
    assert_int_equal(json_array_size(modes), 8);
    double f[8];
    independent_f(I_tab, f);
    for (int q = 0; q < 8; q++) {
        json_t *m = json_array_get(modes, (size_t)q);
        assert_close(jnum(m, "f_at_mean_inertia_hz"), f[q], 1e-9, 0);
        assert_true(jnum(m, "f_min_hz") <= jnum(m, "f_mean_hz") && jnum(m, "f_mean_hz") <= jnum(m, "f_max_hz"));
    }
    /* at crank angle 0 and 40 deg, each throw frozen at I_rot + m s'(theta - fire)^2 with the
     * zero-offset closed form s' = r sin b (1 + lambda cos b / sqrt(1 - lambda^2 sin^2 b)) and
     * <s'^2> = r^2 (1/2 + lambda^2/8 + lambda^4/16 + 5 lambda^6/128 + 7 lambda^8/256 + 21 lambda^10/1024
     * + 33 lambda^12/2048), the rest below 1e-9 */
    const double r = 0.0685, lam = 0.0685 / 0.207, m = 2.521, l2 = lam * lam;
    const double ms = r * r * (0.5 + l2 / 8 + l2 * l2 / 16 + 5 * pow(l2, 3) / 128 + 7 * pow(l2, 4) / 256 +
                               21 * pow(l2, 5) / 1024 + 33 * pow(l2, 6) / 2048);
    static const double fire_deg[6] = {0, 480, 240, 600, 120, 360};
    json_t *sweep = json_object_get(json_object_get(j, "sweep"), "f_hz");
    for (int p = 0; p < 24; p += 5) {
        double th = 2 * M_PI * p / 24, Ifz[9];
        memcpy(Ifz, I_tab, sizeof Ifz);
        for (int c = 0; c < 6; c++) {
            double b = th - fire_deg[c] * M_PI / 180, sb = sin(b);
            double ds = r * sb * (1 + lam * cos(b) / sqrt(1 - l2 * sb * sb));
            Ifz[c + 2] += m * (ds * ds - ms);
        }
        independent_f(Ifz, f);
        json_t *row = json_array_get(sweep, (size_t)p);
        for (int q = 0; q < 8; q++)
            assert_close(json_number_value(json_array_get(row, (size_t)q)), f[q], 1e-9, 0);
    }
    json_decref(j);
    free(out);
    free(er);
    /* the text, and --elements-per-segment has no meaning here */
    assert_int_equal(tvt_run_tvcert(&out, &er, "modes", REF, NULL), 0);
    assert_contains(out, "natural frequencies (shaft line, 9 DOF");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "modes", REF, "-e", "3", NULL), 2);
    assert_contains(er, "an engine/2 shaft line is lumped");
    free(out);
    free(er);
}

static void test_other_verbs(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", REF, NULL), 0);
    assert_contains(out, "engine file OK (engine/2");
    assert_contains(out, "I_rot");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--pitch", "6", "--rpm", "2000", NULL), 2);
    assert_contains(er, "--pitch is for a file with a propeller load");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "run", REF, NULL), 2);
    assert_contains(er, "an engine/2 line is surveyed by a matrix whose engine: names it");
    free(out);
    free(er);
    /* a matrix naming an engine/2 file is a line survey (tests/test_linesurvey.c): checked as one */
    char *cwd = g_get_current_dir();
    char *mx2 = g_strdup_printf("tvcert: matrix/1\nname: m\nengine: %s/%s\n", cwd, REF);
    char *mx = tvt_write_file(tmp, "m.yaml", mx2);
    g_free(cwd);
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", mx, NULL), 2);
    assert_contains(er, "m.yaml:1:1: axes: missing required section");
    assert_contains(er, "m.yaml:1:1: limits: missing required section");
    free(out);
    free(er);
    g_free(mx2);
    free(mx);
}

/* Two inertias J1 (the throw, damper c to ground) — shaft k, loss factor η — J2: for F on J1 the
 * shaft's whole torque k*(x1 − x2), k* = k(1 + iη), is  −k* F ω² J2 / det,
 * det = (k* − ω²J1 + iωc)(k* − ω²J2) − k*²;  F the throw's order coefficient (slider.h). */
static void test_harmonic_two_inertias(void **state)
{
    (void)state;
    const double J1 = 0.0467, J2 = 0.731, k = 4.37e5, eta = 0.041, c = 2.7;
    char *cwd = g_get_current_dir();
    char *text = g_strdup_printf(
        "tvcert: engine/2\nname: two\nrevision: t\nreference: test\ncycle: four-stroke\n"
        "shaft_line:\n  nodes:\n    - {name: throw, inertia_kg_m2: %.17g}\n"
        "    - {name: flywheel, inertia_kg_m2: %.17g}\n"
        "  elements:\n    - {name: s, kind: shaft, from: throw, to: flywheel, stiffness_nm_per_rad: %.17g}\n"
        "cranktrain: {bore_mm: 105, crank_radius_mm: 68.5, rod_length_mm: 207, pin_offset_mm: 3.1, "
        "reciprocating_mass_kg: 2.521}\n"
        "throws:\n  - {node: throw, firing_angle_deg: 37.5}\nfiring_order: [1]\n"
        "pressure:\n  curve: %s/cases/engines/inline6-diesel/pressure-curve.csv\n"
        "  peak_pressure: %s/cases/engines/inline6-diesel/peak-pressure.csv\n"
        "  firing_tdc_deg: 360\n  crankcase_pressure_pa: 101325\n"
        "excitation: {max_order: 12, samples_per_cycle: 4096}\n"
        "damping:\n  absolute: [{node: throw, c_nm_s_per_rad: %.17g}]\n"
        "  relative: [{element: s, loss_factor: %.17g}]\n",
        J1, J2, k, cwd, cwd, c, eta);
    char *path = tvt_write_file(tmp, "two.yaml", text);
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, path, &err), 0);
    harm2_spec hs = {.rpm_from = 1100, .rpm_to = 2400, .rpm_step = 325, .max_order = 12};
    harm2_out o;
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_int_equal(o.nrpm, 5);
    assert_int_equal(o.norders, 24);
    assert_int_equal(o.nsec, 1);
    assert_close(o.f_hz[0], sqrt(k * (J1 + J2) / (J1 * J2)) / (2 * M_PI), 1e-12, 0);
    slider_pcurve pc = engine2_pcurve(e);
    slider_series S;
    assert_int_equal(slider_throw_series(&e->thr[0].ct.sl[0], &pc, e->thr[0].ct.fire[0], 24, 4096, &S, &err), 0);
    double big = 0;
    for (int i = 0; i < o.nrpm; i++) {
        double rpm = o.rpm[i], wb = rpm * M_PI / 30, P;
        assert_int_equal(engine2_peak_at(e, rpm, &P, &err), 0);
        double scale = P / slider_pcurve_peak(&pc);
        for (int m = 1; m <= 24; m++) {
            double complex F = (scale * S.gas[2 * m - 2] - 101325 * S.cc[2 * m - 2] + wb * wb * S.in[2 * m - 2]) +
                               I * (scale * S.gas[2 * m - 1] - 101325 * S.cc[2 * m - 1] + wb * wb * S.in[2 * m - 1]);
            double w = 0.5 * m * wb;
            double complex ks = k * (1 + I * eta);
            double complex det = (ks - w * w * J1 + I * w * c) * (ks - w * w * J2) - ks * ks;
            double complex T = -ks * F * w * w * J2 / det;
            size_t idx = (size_t)(m - 1) * (size_t)o.nrpm + (size_t)i;
            assert_close(o.sec[0].amp[idx], cabs(T), 1e-9, 1e-9);
            if (cabs(T) > 1e-6)
                assert_close(cos((o.sec[0].phase[idx] * M_PI / 180) - carg(T)), 1, 0, 1e-12);
            big = fmax(big, cabs(T));
        }
        /* the synthesis lies between the largest order and the sum of them */
        assert_true(o.sec[0].torque_alt[i] <= o.sec[0].torque_sum[i] * (1 + 1e-12));
    }
    assert_true(big > 1);
    harm2_out_clear(&o);
    /* an order beyond the series, a speed outside the peak-pressure table */
    hs.max_order = 12.5;
    assert_int_equal(harm2_run(e, &hs, &o, &err), TV_EINPUT);
    assert_contains(err.msg, "order 12.5 is beyond the excitation series");
    harm2_out_clear(&o);
    tv_err e2 = {0};
    hs.max_order = 0;
    hs.rpm_from = 900;
    assert_int_equal(harm2_run(e, &hs, &o, &e2), TV_EINPUT);
    assert_contains(e2.msg, "peak-pressure.csv: speed 900 rev/min is outside the table (997.847 .. 2550.55 rev/min)");
    harm2_out_clear(&o);
    engine2_doc_free(e);
    free(path);
    g_free(text);
    g_free(cwd);
}

static void test_harmonic_cli(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", REF, "--rpm", "1000:2550:25", "--orders", "12",
                                    "--json", NULL), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    json_t *secs = json_object_get(j, "sections");
    assert_int_equal(json_array_size(secs), 8);
    assert_int_equal(json_array_size(json_object_get(j, "rpm")), 63);
    json_t *s7 = json_array_get(secs, 7);
    assert_string_equal(json_string_value(json_object_get(s7, "name")), "cylinder 6 - flywheel");
    /* the largest vibratory torque: never below the grid's, and what a solve at its speed gives */
    double mx = jnum(s7, "max_vibratory_torque_nm"), at_rpm = jnum(s7, "rpm_at_max");
    json_t *grid = json_object_get(s7, "vibratory_torque_nm");
    for (size_t i = 0; i < json_array_size(grid); i++)
        assert_true(mx >= json_number_value(json_array_get(grid, i)));
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, REF, &err), 0);
    harm2_spec hs = {.rpm_from = at_rpm, .rpm_to = at_rpm, .rpm_step = 1, .max_order = 12};
    harm2_out o;
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_close(o.sec[7].torque_alt[0], mx, 1e-10, 0);
    harm2_out_clear(&o);
    engine2_doc_free(e);
    json_decref(j);
    /* the committed result (make inline6-harmonic) is what this tvcert computes */
    char *pinned = tvt_read_file("cases/engines/inline6-diesel.harmonic.json");
    assert_non_null(pinned);
    assert_string_equal(pinned, out);
    free(pinned);
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", REF, "--rpm", "1000:2550:25", "--orders", "12.5", NULL), 2);
    assert_contains(er, "beyond the excitation series");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", REF, "--rpm", "900:2550:25", NULL), 2);
    assert_contains(er, "speed 900 rev/min is outside the table");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", REF, "--rpm", "1000:2000:25", "--pitch", "6", NULL), 2);
    assert_contains(er, "--pitch is for a file with a propeller load (it has none)");
    free(out);
    free(er);    /* a load table means a throttle: the in-line six runs at full load only */
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", REF, "--rpm", "1000:2000:25", "--load",
                                    "cases/engines/inline6-diesel/peak-pressure.csv", NULL),
                     2);
    assert_contains(er, "an engine/2 file takes only --rpm, --orders, --json, --csv, --misfire, --load-fraction and --pitch");
    free(out);
    free(er);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loads),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_modes_cli),
        cmocka_unit_test(test_other_verbs),
        cmocka_unit_test(test_harmonic_two_inertias),
        cmocka_unit_test(test_harmonic_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
