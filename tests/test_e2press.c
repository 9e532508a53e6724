/* engine/2 pressure per operating point (issue 14): the pressure grid's bilinear rule against its
 * definition (a grid point is its curve, a midpoint the neighbours' mean, the shipped illustrative
 * grid is the formula of its README), a constant grid equal to the single-curve form through
 * `simulate` and `harmonic`, the grid's and the pressure CSVs' errors at file:line:column through
 * the CLI, `simulate --out` of an engine/2 case read back, and the time-domain misfire of a set of
 * cylinders against the harmonic model's. */
#include "tv_test.h"

#include "crank.h"
#include "engine2_cfg.h"
#include "linesys.h"
#include "slider.h"
#include "trace.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <jansson.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/inline6-diesel.yaml"
#define GRID "cases/engines/inline6-diesel-loadgrid.yaml"
#define RPM (30.0 / M_PI)

static char *tmp;

static void copy_dir(const char *from, const char *to)
{
    g_mkdir_with_parents(to, 0755);
    GDir *d = g_dir_open(from, 0, NULL);
    assert_non_null(d);
    const char *n;
    while ((n = g_dir_read_name(d))) {
        char *src = g_build_filename(from, n, NULL);
        char *text = tvt_read_file(src);
        free(tvt_write_file(to, n, text));
        free(text);
        g_free(src);
    }
    g_dir_close(d);
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    tmp = tvt_tmpdir("e2press");
    if (!tmp) return -1;
    /* the CSVs beside the variants, as beside the shipped files */
    char *a = g_build_filename(tmp, "inline6-diesel", NULL), *b = g_build_filename(tmp, "inline6-diesel-loadgrid", NULL);
    copy_dir("cases/engines/inline6-diesel", a);
    copy_dir("cases/engines/inline6-diesel-loadgrid", b);
    g_free(a);
    g_free(b);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

static double jnum(json_t *o, const char *key) { return json_number_value(json_object_get(o, key)); }

static engine2_doc *load_ok(const char *path)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    if (engine2_doc_load(&e, path, &err)) print_error("%s\n", err.msg);
    assert_non_null(e);
    return e;
}

/* the grid's curve at (rpm, load) */
static const e2_curve *grid_at(const engine2_doc *e, double rpm, double load)
{
    for (int i = 0; i < e->ngs * e->ngl; i++)
        if (e->grid[i].rpm == rpm && e->grid[i].load == load) return &e->grid[i];
    fail_msg("no grid point %g rev/min, load %g", rpm, load);
    return NULL;
}

/* p of a grid curve at psi after firing TDC, by slider.h's own interpolation */
static double curve_p(const engine2_doc *e, const e2_curve *c, double psi)
{
    slider_pcurve pc = {.n = c->n, .angle = c->angle, .p = c->p, .cycle = e->cycle, .fire = e->fire_curve};
    return slider_pcurve_at(&pc, psi);
}

static void test_grid_rule(void **state)
{
    (void)state;
    engine2_doc *e = load_ok(GRID), *s = load_ok(REF);
    tv_err err = {0};
    assert_int_equal(e->pgrid, 1);
    assert_int_equal(e->ngs, 3);
    assert_int_equal(e->ngl, 2);
    assert_int_equal(engine2_ncurves(e), 6);
    /* the shipped curves are the formula of their README: the paper's curve x peak(n)/its peak x
     * (0.55 + 0.45 L), peak(n) the single-curve file's table (engine2_peak_at) */
    slider_pcurve ps = engine2_pcurve(s);
    const double cpk = slider_pcurve_peak(&ps);
    for (int i = 0; i < 6; i++) {
        const e2_curve *c = &e->grid[i];
        double P;
        assert_int_equal(engine2_peak_at(s, c->rpm, &P, &err), 0);
        assert_int_equal(c->n, s->ncurve);
        for (int k = 0; k < c->n; k++) {
            assert_close(c->angle[k], s->curve_angle[k], 0, 0);
            assert_close(c->p[k], s->curve_p[k] * P / cpk * (0.55 + 0.45 * c->load), 1e-14, 0);
        }
    }
    /* at a grid point the case's curve is that curve: at its samples and between them */
    e2_case_pressure cp;
    const e2_curve *g = grid_at(e, 1800, 0.5);
    assert_int_equal(engine2_case_pressure(e, 1800, 0.5, &cp, &err), 0);
    assert_int_equal(cp.mix.n, 1);
    assert_close(cp.scale, 1, 0, 0);
    for (int k = 0; k < 2000; k++) {
        double psi = -2.1 + 4 * M_PI * k / 2000.0;
        assert_close(slider_pcurve_at(&cp.pc, psi), curve_p(e, g, psi), 1e-12, 0);
    }
    assert_close(cp.p_peak, slider_pcurve_peak(&(slider_pcurve){.n = g->n, .p = g->p}), 1e-12, 0);
    engine2_case_pressure_clear(&cp);
    /* the last grid speed and load are inside (no extrapolation, but the edge is data) */
    g = grid_at(e, 2500, 1.0);
    assert_int_equal(engine2_case_pressure(e, 2500, 1.0, &cp, &err), 0);
    for (int k = 0; k < 500; k++) {
        double psi = 4 * M_PI * k / 500.0 + 0.0123;
        assert_close(slider_pcurve_at(&cp.pc, psi), curve_p(e, g, psi), 1e-12, 0);
    }
    engine2_case_pressure_clear(&cp);
    /* midway in speed and load: the mean of the four neighbours, at every angle */
    const e2_curve *q[4] = {grid_at(e, 1000, 0.5), grid_at(e, 1800, 0.5), grid_at(e, 1000, 1.0),
                            grid_at(e, 1800, 1.0)};
    assert_int_equal(engine2_case_pressure(e, 1400, 0.75, &cp, &err), 0);
    assert_int_equal(cp.mix.n, 4);
    for (int k = 0; k < 2000; k++) {
        double psi = 0.377 + 4 * M_PI * k / 2000.0, m = 0;
        for (int j = 0; j < 4; j++) m += 0.25 * curve_p(e, q[j], psi);
        assert_close(slider_pcurve_at(&cp.pc, psi), m, 1e-12, 0);
    }
    engine2_case_pressure_clear(&cp);
    /* midway in speed only: the mean of the two; a quarter of the way: 3/4 and 1/4 */
    assert_int_equal(engine2_case_pressure(e, 2150, 1.0, &cp, &err), 0);
    assert_int_equal(cp.mix.n, 2);
    for (int k = 0; k < 1000; k++) {
        double psi = 4 * M_PI * k / 1000.0;
        assert_close(slider_pcurve_at(&cp.pc, psi),
                     0.5 * (curve_p(e, grid_at(e, 1800, 1.0), psi) + curve_p(e, grid_at(e, 2500, 1.0), psi)),
                     1e-12, 0);
    }
    engine2_case_pressure_clear(&cp);
    assert_int_equal(engine2_case_pressure(e, 1000, 0.625, &cp, &err), 0);
    for (int k = 0; k < 1000; k++) {
        double psi = 4 * M_PI * k / 1000.0;
        assert_close(slider_pcurve_at(&cp.pc, psi),
                     0.75 * curve_p(e, q[0], psi) + 0.25 * curve_p(e, q[2], psi), 1e-12, 0);
    }
    engine2_case_pressure_clear(&cp);
    /* outside the grid, and a grid without a load: errors naming the file and the grid */
    assert_int_equal(engine2_case_pressure(e, 999, 0.75, &cp, &err), TV_EINPUT);
    assert_contains(err.msg, "inline6-diesel-loadgrid.yaml: the operating point 999 rev/min at load "
                             "fraction 0.75 is outside the pressure grid (speeds 1000 .. 2500 rev/min, "
                             "load fractions 0.5 .. 1)");
    err = (tv_err){0};
    assert_int_equal(engine2_case_pressure(e, 1500, 1.01, &cp, &err), TV_EINPUT);
    assert_contains(err.msg, "outside the pressure grid");
    err = (tv_err){0};
    assert_int_equal(engine2_case_pressure(e, 1500, NAN, &cp, &err), TV_EINPUT);
    assert_contains(err.msg, "give the load fraction (--load-fraction, 0.5 .. 1)");
    /* the single form: load 1 or none, the same; another load refused */
    e2_case_pressure a, b;
    assert_int_equal(engine2_case_pressure(s, 1500, NAN, &a, &err), 0);
    assert_int_equal(engine2_case_pressure(s, 1500, 1.0, &b, &err), 0);
    assert_close(a.scale, b.scale, 0, 0);
    double P;
    assert_int_equal(engine2_peak_at(s, 1500, &P, &err), 0);
    assert_close(a.p_peak, P, 1e-15, 0);
    err = (tv_err){0};
    assert_int_equal(engine2_case_pressure(s, 1500, 0.75, &cp, &err), TV_EINPUT);
    assert_contains(err.msg, "a load fraction other than 1 needs a pressure.grid (got 0.75)");
    engine2_doc_free(e);
    engine2_doc_free(s);
}

/* the in-line six with its curve in a constant 2 x 2 grid (grid.yaml) and the single-curve form
 * with a constant peak table equal to the curve's peak (flat.yaml): the same pressure everywhere */
static void constant_grid_files(char **grid, char **flat)
{
    engine2_doc *s = load_ok(REF);
    slider_pcurve ps = engine2_pcurve(s);
    char *pk = g_strdup_printf("speed_rpm,peak_pressure_mpa\n1000,%.17g\n2500,%.17g\n",
                               slider_pcurve_peak(&ps) / 1e6, slider_pcurve_peak(&ps) / 1e6);
    char *d = g_build_filename(tmp, "inline6-diesel", NULL);
    free(tvt_write_file(d, "flat-peak.csv", pk));
    g_free(d);
    g_free(pk);
    *flat = tvt_variant(REF, tmp, "flat.yaml", "inline6-diesel/peak-pressure.csv", "inline6-diesel/flat-peak.csv");
    char *v = tvt_variant(REF, tmp, "g0.yaml", "  peak_pressure: !paper inline6-diesel/peak-pressure.csv\n", "");
    GString *gt = g_string_new("  grid:\n");
    const double sp[2] = {1000, 2500}, ld[2] = {0.5, 1.0};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            g_string_append_printf(gt, "    - {speed_rpm: %g, load_fraction: %g, curve: inline6-diesel/pressure-curve.csv}\n",
                                   sp[i], ld[j]);
    *grid = tvt_variant(v, tmp, "grid.yaml", "  curve: !paper inline6-diesel/pressure-curve.csv\n", gt->str);
    g_string_free(gt, TRUE);
    free(v);
    engine2_doc_free(s);
}

/* `tvcert VERB PATH a1 a2 [a3 a4] --json` (simulate: with --rtol 1e-6 --cycles 2, a quarter of the
 * default's cost: the identities tested hold at any tolerance, the comparisons are looser than it) */
static json_t *run_json(const char *verb, const char *path, const char *a1, const char *a2, const char *a3,
                        const char *a4)
{
    const char *argv[16] = {tvt_tvcert(), verb, path, a1, a2};
    int n = 5;
    if (a3) argv[n++] = a3, argv[n++] = a4;
    argv[n++] = "--json";
    if (!strcmp(verb, "simulate")) argv[n++] = "--rtol", argv[n++] = "1e-6", argv[n++] = "--cycles", argv[n++] = "2";
    argv[n] = NULL;
    char *out = NULL, *er = NULL;
    int rc = tvt_run_argv(&out, &er, (char *const *)argv);
    if (rc) print_error("%s %s: %s\n", verb, path, er);
    assert_int_equal(rc, 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    free(out);
    free(er);
    return j;
}

static void test_constant_grid(void **state)
{
    (void)state;
    char *grid = NULL, *flat = NULL;
    constant_grid_files(&grid, &flat);
    /* simulate: at a speed and load inside the grid's cells (weights 1/3, 0.4: not a grid point) */
    json_t *a = run_json("simulate", grid, "--rpm", "1500", "--load-fraction", "0.7");
    json_t *b = run_json("simulate", flat, "--rpm", "1500", NULL, NULL);
    assert_string_equal(json_string_value(json_object_get(a, "pressure")), "grid");
    assert_close(jnum(a, "load_fraction"), 0.7, 0, 0);
    assert_close(jnum(a, "peak_pressure_mpa"), jnum(b, "peak_pressure_mpa"), 1e-12, 0);
    assert_close(jnum(a, "rpm_mean"), jnum(b, "rpm_mean"), 1e-12, 0);
    json_t *sa = json_object_get(a, "sections"), *sb = json_object_get(b, "sections");
    assert_int_equal(json_array_size(sa), 8);
    for (size_t i = 0; i < json_array_size(sa); i++) {
        json_t *x = json_array_get(sa, i), *y = json_array_get(sb, i);
        assert_close(jnum(x, "vibratory_torque_nm"), jnum(y, "vibratory_torque_nm"), 1e-12, 1e-9);
        assert_close(jnum(x, "mean_torque_nm"), jnum(y, "mean_torque_nm"), 1e-12, 1e-9);
        json_t *ox = json_object_get(x, "orders"), *oy = json_object_get(y, "orders");
        for (size_t k = 0; k < json_array_size(ox); k++)
            assert_close(jnum(json_array_get(ox, k), "torque_nm"), jnum(json_array_get(oy, k), "torque_nm"),
                         1e-12, 1e-9);
    }
    json_decref(a);
    json_decref(b);
    /* harmonic: a sweep across the grid's cell, every section and order */
    a = run_json("harmonic", grid, "--rpm", "1100:2400:100", "--load-fraction", "0.55");
    b = run_json("harmonic", flat, "--rpm", "1100:2400:100", NULL, NULL);
    assert_string_equal(json_string_value(json_object_get(a, "throttle_mode")), "load-fraction");
    sa = json_object_get(a, "sections"), sb = json_object_get(b, "sections");
    assert_int_equal(json_array_size(sa), 8);
    for (size_t i = 0; i < json_array_size(sa); i++) {
        json_t *x = json_array_get(sa, i), *y = json_array_get(sb, i);
        json_t *vx = json_object_get(x, "vibratory_torque_nm"), *vy = json_object_get(y, "vibratory_torque_nm");
        assert_int_equal(json_array_size(vx), 14);
        for (size_t k = 0; k < json_array_size(vx); k++)
            assert_close(json_number_value(json_array_get(vx, k)), json_number_value(json_array_get(vy, k)),
                         1e-12, 0);
        assert_close(jnum(x, "max_vibratory_torque_nm"), jnum(y, "max_vibratory_torque_nm"), 1e-12, 0);
    }
    json_t *px = json_object_get(a, "peak_pressure_mpa"), *py = json_object_get(b, "peak_pressure_mpa");
    for (size_t k = 0; k < json_array_size(px); k++)
        assert_close(json_number_value(json_array_get(px, k)), json_number_value(json_array_get(py, k)), 1e-12, 0);
    /* its analysis document is not drawn yet (it describes the single full-load curve): refused */
    char *hj = g_build_filename(tmp, "grid.harmonic.json", NULL), *pdf = g_build_filename(tmp, "grid.pdf", NULL);
    assert_int_equal(json_dump_file(a, hj, JSON_INDENT(1)), 0);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "report", hj, "--engine", grid, "-o", pdf, NULL), 2);
    assert_contains(er, "the harmonic analysis document shows only the single-curve form yet");
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    free(out), free(er);
    g_free(hj), g_free(pdf);
    json_decref(a);
    json_decref(b);
    /* the grid refuses a case without a load; the single curve one with a load other than 1 */
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", grid, "--rpm", "1500", NULL), 2);
    assert_contains(er, "give the load fraction (--load-fraction, 0.5 .. 1)");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", grid, "--rpm", "1500:1600:50", NULL), 2);
    assert_contains(er, "give the load fraction");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", grid, "--rpm", "900:1600:50", "--load-fraction",
                                    "0.7", NULL), 2);
    assert_contains(er, "is outside the pressure grid (speeds 1000 .. 2500 rev/min, load fractions 0.5 .. 1)");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", flat, "--rpm", "1500", "--load-fraction", "0.5", NULL), 2);
    assert_contains(er, "a load fraction other than 1 needs a pressure.grid (got 0.5)");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", flat, "--rpm", "1500", "--load-fraction", "x", NULL), 2);
    assert_contains(er, "--load-fraction: a fraction of full load, 0 .. 2 (1: full load) (got 'x')");
    free(out), free(er);
    free(grid);
    free(flat);
}

/* `tvcert check` on variant `name` of src: exit 2 and every fragment in stderr */
static void check_fails(const char *src, const char *name, const char *from, const char *to,
                        const char *const *frags)
{
    char *p = tvt_variant(src, tmp, name, from, to);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", p, NULL), 2);
    for (int i = 0; frags[i]; i++) assert_contains(er, frags[i]);
    free(out), free(er);
    free(p);
}

/* "PATH:LINE:COL: key" of needle's line in file path (the variant's text) */
static char *where(const char *path, const char *needle, int col, const char *rest)
{
    return g_strdup_printf("%s:%d:%d: %s", path, tvt_line_of(path, needle), col, rest);
}

static void test_grid_errors(void **state)
{
    (void)state;
    const char *e0 = "    - !assumption {speed_rpm: 1000, load_fraction: 0.5, curve: inline6-diesel-loadgrid/p-1000rpm-load50.csv}\n";
    const char *e3 = "{speed_rpm: 1800, load_fraction: 1.0, curve: inline6-diesel-loadgrid/p-1800rpm-load100.csv}";
    /* the shipped grid checks, and check shows every point with its file and SHA-256 */
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", GRID, NULL), 0);
    assert_contains(out, "pressure grid: 3 speeds x 2 load fractions");
    assert_contains(out, "2500.0 rev/min  load 0.5    cases/engines/inline6-diesel-loadgrid/p-2500rpm-load50.csv, 72 points");
    assert_contains(out, "motoring curve: none");
    free(out), free(er);
    /* a point missing: not rectangular, naming the hole */
    char *p = g_build_filename(tmp, "hole.yaml", NULL);
    char *w = g_strdup_printf("%s:%d:5: pressure.grid: not a rectangular grid: 3 speeds x 2 loads need 6 curves, "
                              "the point 1000 rev/min at load fraction 0.5 is missing (got 5 curves)",
                              p, tvt_line_of(GRID, "  grid:") + 1);
    check_fails(GRID, "hole.yaml", e0, "", (const char *[]){w, NULL});
    g_free(w);
    g_free(p);
    /* a duplicate point, at the second of the two */
    p = g_build_filename(tmp, "dup.yaml", NULL);
    char *v = tvt_variant(GRID, tmp, "dup.yaml", e3,
                          "{speed_rpm: 1800, load_fraction: 0.5, curve: inline6-diesel-loadgrid/p-1800rpm-load100.csv}");
    w = g_strdup_printf("%s:%d:7: pressure.grid[3]: the operating point 1800 rev/min, load fraction 0.5 is "
                        "given twice (pressure.grid[2] and [3])", p, tvt_line_of(v, "p-1800rpm-load100.csv"));
    check_fails(GRID, "dup.yaml", e3,
                "{speed_rpm: 1800, load_fraction: 0.5, curve: inline6-diesel-loadgrid/p-1800rpm-load100.csv}",
                (const char *[]){w, NULL});
    g_free(w);
    free(v);
    g_free(p);
    /* curves with different firing TDCs */
    p = g_build_filename(tmp, "tdc.yaml", NULL);
    v = tvt_variant(GRID, tmp, "tdc.yaml", e3,
                    "{speed_rpm: 1800, load_fraction: 1.0, firing_tdc_deg: 362, curve: inline6-diesel-loadgrid/p-1800rpm-load100.csv}");
    w = g_strdup_printf("%s:%d:", p, tvt_line_of(v, "firing_tdc_deg: 362"));
    check_fails(GRID, "tdc.yaml", e3,
                "{speed_rpm: 1800, load_fraction: 1.0, firing_tdc_deg: 362, curve: inline6-diesel-loadgrid/p-1800rpm-load100.csv}",
                (const char *[]){w, "pressure.grid[3]: every curve of the grid must have the same firing TDC: "
                                    "this one's is 362 deg, pressure.grid[0]'s 360 deg", NULL});
    g_free(w);
    free(v);
    g_free(p);
    /* both forms at once; a grid point's curve that is not there */
    check_fails(GRID, "both.yaml", "  firing_tdc_deg: !paper 360.0\n",
                "  firing_tdc_deg: !paper 360.0\n  curve: inline6-diesel/pressure-curve.csv\n",
                (const char *[]){"pressure: give either curve with peak_pressure (one curve scaled by speed) or "
                                 "grid (a measured curve per operating point), not both", NULL});
    check_fails(GRID, "nofile.yaml", "p-2500rpm-load50.csv", "p-2500rpm-load25.csv",
                (const char *[]){"pressure.grid[4].curve: ", "p-2500rpm-load25.csv: cannot read", NULL});
    /* a load fraction out of range */
    check_fails(GRID, "lf.yaml", "{speed_rpm: 2500, load_fraction: 0.5,", "{speed_rpm: 2500, load_fraction: -0.5,",
                (const char *[]){"pressure.grid[4].load_fraction", NULL});
}

static void test_csv_errors(void **state)
{
    (void)state;
    /* each a variant of the in-line six's curve, referred to by a variant of its engine file; the
     * message names the engine file's key and the CSV's line and column */
    const char *src = "cases/engines/inline6-diesel/pressure-curve.csv";
    static const struct {
        const char *name, *from, *to, *needle, *what;
        int col;
    } c[] = {
        {"first.csv", "0,0.26692456479690563\n28.0", "5,0.26692456479690563\n28.0", "5,0.2669",
         "the curve must cover the four-stroke cycle from 0 to 720 deg: its first angle is not 0 (got 5 .. 720 deg)", 1},
        {"last.csv", "720,0.2514506769825928", "700,0.2514506769825928", "700,0.25",
         "the curve must cover the four-stroke cycle from 0 to 720 deg (got 0 .. 700 deg)", 1},
        {"back.csv", "94.51219512195124,", "44.51219512195124,", "44.51219512195124,",
         "the first column must increase strictly (got 44.5122 after 71.3415)", 1},
        {"nan.csv", "94.51219512195124,0.26692456479690563", "94.51219512195124,nan", "94.51219512195124,nan",
         "a finite number (got 'nan')", 19},
        {"inf.csv", "94.51219512195124,0.26692456479690563", "94.51219512195124,inf", "94.51219512195124,inf",
         "a finite number (got 'inf')", 19},
        {"neg.csv", "94.51219512195124,0.26692456479690563", "94.51219512195124,-0.2", "94.51219512195124,-0.2",
         "pressure must be >= 0 MPa (absolute) (got -0.2)", 19},
    };
    char *dir = g_build_filename(tmp, "inline6-diesel", NULL);
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char *bad = tvt_variant(src, dir, c[i].name, c[i].from, c[i].to);
        char *yname = g_strdup_printf("csv-%s.yaml", c[i].name);
        char *to = g_strdup_printf("inline6-diesel/%s", c[i].name);
        char *yp = g_build_filename(tmp, yname, NULL);
        char *w0 = g_strdup_printf("%s:%d:10: pressure.curve: ", yp, tvt_line_of(REF, "  curve: !paper"));
        char *w1 = g_strdup_printf("%s:%d:%d: %s", bad, tvt_line_of(bad, c[i].needle), c[i].col, c[i].what);
        check_fails(REF, yname, "inline6-diesel/pressure-curve.csv", to, (const char *[]){w0, w1, NULL});
        g_free(w0), g_free(w1), g_free(yp), g_free(to), g_free(yname);
        free(bad);
    }
    /* no positive peak: at the first row's pressure */
    char *zp = tvt_write_file(dir, "zero.csv", "crank_angle_deg,pressure_mpa\n# all zero\n0,0\n360,0\n720,0\n");
    char *wz = g_strdup_printf("%s:3:3: the curve's peak must be > 0 MPa", zp);
    check_fails(REF, "zero.yaml", "inline6-diesel/pressure-curve.csv", "inline6-diesel/zero.csv",
                (const char *[]){"pressure.curve: ", wz, NULL});
    g_free(wz);
    free(zp);
    /* the grid's curves are read by the same reader */
    char *gd = g_build_filename(tmp, "inline6-diesel-loadgrid", NULL);
    char *bad = tvt_variant("cases/engines/inline6-diesel-loadgrid/p-1800rpm-load50.csv", gd, "neg.csv",
                            "94.51219512195124,", "94.51219512195124,-");
    char *w1 = where(bad, "94.51219512195124,-", 19, "pressure must be >= 0 MPa (absolute)");
    check_fails(GRID, "gneg.yaml", "p-1800rpm-load50.csv", "neg.csv",
                (const char *[]){"pressure.grid[2].curve: ", w1, NULL});
    g_free(w1);
    free(bad);
    g_free(gd);
    g_free(dir);
}

static const trace_column *tcol(const trace_series *s, const char *name)
{
    for (int i = 0; i < s->ncol; i++)
        if (!strcmp(s->col[i].name, name)) return &s->col[i];
    fail_msg("no trace column %s", name);
    return NULL;
}

static void test_simulate_out(void **state)
{
    (void)state;
    char *dir = g_build_filename(tmp, "out", "case", NULL);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1500", "--json", "--rtol", "1e-6",
                                    "--cycles", "2", "--out", dir, NULL), 0);
    json_error_t je;
    json_t *so = json_loads(out, 0, &je);
    char *rp = g_build_filename(dir, "result.json", NULL), *tp = g_build_filename(dir, "trace.bin", NULL);
    json_t *j = json_load_file(rp, 0, &je);
    assert_non_null(so);
    assert_non_null(j);
    assert_true(json_equal(so, j)); /* the file is the stdout JSON */
    assert_string_equal(json_string_value(json_object_get(j, "status")), "ok");
    trace_file *t = NULL;
    tv_err err = {0};
    assert_int_equal(trace_read(&t, tp, &err), 0);
    assert_int_equal(t->nseries, 1);
    const trace_series *s = &t->series[0];
    assert_string_equal(s->name, "samples");
    assert_int_equal(s->ncol, 2 + 9 + 8); /* t, φ, nine nodes, eight shafts (no gear) */
    assert_true(s->n > 2 * 100);
    const trace_column *tt = tcol(s, "t_s"), *ph = tcol(s, "phi_ref_rad");
    assert_string_equal(tt->unit, "s");
    /* whole cycles: the record spans its 2 cycles of 4π from its first sample to its last */
    assert_between(ph->v[s->n - 1] - ph->v[0], 2 * 4 * M_PI, 2 * 4 * M_PI * 1.01);
    json_t *nodes = json_object_get(j, "nodes"), *secs = json_object_get(j, "sections");
    for (size_t i = 0; i < json_array_size(nodes); i++) {
        json_t *nd = json_array_get(nodes, i);
        char *cn = g_strdup_printf("speed_rad_s:%s", json_string_value(json_object_get(nd, "name")));
        const trace_column *c = tcol(s, cn);
        assert_string_equal(c->unit, "rad/s");
        /* the samples lie within the extremes the result reports (refined between samples: never
         * below them), and reach them to the grid's resolution */
        double lo = INFINITY, hi = -INFINITY, m = 0;
        for (int k = 1; k < s->n - 1; k++) lo = fmin(lo, c->v[k]), hi = fmax(hi, c->v[k]), m += c->v[k];
        m /= s->n - 2;
        assert_true(hi <= jnum(nd, "max_rpm") / RPM * (1 + 1e-6));
        assert_true(lo >= jnum(nd, "min_rpm") / RPM * (1 - 1e-6));
        assert_close(hi, jnum(nd, "max_rpm") / RPM, 1e-3, 0);
        assert_close(m, jnum(nd, "mean_rpm") / RPM, 1e-3, 0);
        g_free(cn);
    }
    for (size_t i = 0; i < json_array_size(secs); i++) {
        json_t *x = json_array_get(secs, i);
        char *cn = g_strdup_printf("torque_nm:%s", json_string_value(json_object_get(x, "name")));
        const trace_column *c = tcol(s, cn);
        assert_string_equal(c->unit, "N m");
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 1; k < s->n - 1; k++) lo = fmin(lo, c->v[k]), hi = fmax(hi, c->v[k]);
        const double vib = jnum(x, "vibratory_torque_nm");
        assert_true(hi <= jnum(x, "max_torque_nm") + 1e-6 * vib + 1e-6);
        assert_true(lo >= jnum(x, "min_torque_nm") - 1e-6 * vib - 1e-6);
        assert_close(0.5 * (hi - lo), vib, 2e-3, 0);
        g_free(cn);
    }
    trace_free(t);
    json_decref(j);
    json_decref(so);
    free(out), free(er);
    /* nothing else in the directory (no temporary left behind) */
    GDir *d = g_dir_open(dir, 0, NULL);
    int nf = 0;
    while (g_dir_read_name(d)) nf++;
    g_dir_close(d);
    assert_int_equal(nf, 2);
    /* bad input is not a case: nothing written, exit 2 */
    char *d2 = g_build_filename(tmp, "out", "bad", NULL);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "900", "--out", d2, NULL), 2);
    assert_contains(er, "speed 900 rev/min is outside the table");
    assert_false(g_file_test(d2, G_FILE_TEST_EXISTS));
    free(out), free(er);
    /* a case that cannot run is recorded as failed, with its reason (every cylinder misfiring:
     * no gas torque, no load can hold the speed) */
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1500", "--misfire", "1,2,3,4,5,6",
                                    "--out", d2, NULL), 1);
    assert_contains(er, "the mean gas torque 0.00 N m does not exceed");
    char *fp = g_build_filename(d2, "result.json", NULL);
    j = json_load_file(fp, 0, &je);
    assert_non_null(j);
    assert_string_equal(json_string_value(json_object_get(j, "status")), "failed");
    assert_contains(json_string_value(json_object_get(j, "reason")), "no load can hold the speed");
    json_decref(j);
    char *tp2 = g_build_filename(d2, "trace.bin", NULL);
    assert_false(g_file_test(tp2, G_FILE_TEST_EXISTS));
    g_free(tp2), g_free(fp), g_free(d2);
    free(out), free(er);
    g_free(rp), g_free(tp), g_free(dir);
}

/* the 0.5-order torque of each section as a complex number (amplitude, phase) */
static void half_order(json_t *j, int is_harmonic, double complex *T, size_t *n)
{
    json_t *secs = json_object_get(j, "sections");
    *n = json_array_size(secs);
    for (size_t i = 0; i < *n; i++) {
        json_t *o = json_array_get(json_object_get(json_array_get(secs, i), "orders"), 0);
        assert_close(jnum(o, "order"), 0.5, 0, 0);
        json_t *a = json_object_get(o, "torque_nm"), *p = json_object_get(o, "phase_deg");
        double amp = is_harmonic ? json_number_value(json_array_get(a, 0)) : json_number_value(a);
        double ph = is_harmonic ? json_number_value(json_array_get(p, 0)) : json_number_value(p);
        T[i] = amp * cexp(I * ph * M_PI / 180);
    }
}

static void test_misfire_time(void **state)
{
    (void)state;
    engine2_doc *e = load_ok(REF);
    tv_err err = {0};
    /* a throw of misfiring cylinders has no gas torque; one whose cylinders all fire is the
     * same whether flagged or not */
    e2_case_pressure cp;
    assert_int_equal(engine2_case_pressure(e, 1500, NAN, &cp, &err), 0);
    for (int k = 0; k < e->nthrow; k++) {
        linesys_throw a = {.node = e->thr[k].node, .ct = e->thr[k].ct}, b = a, m = a;
        b.misfire = 1;
        memset(b.fires, 1, sizeof b.fires);
        m.misfire = 1; /* fires all 0 */
        for (int q = 0; q < 97; q++) {
            double th = 4 * M_PI * q / 97.0 + 0.01;
            double ga = linesys_throw_gas(&a, &cp.pc, cp.scale, e->p_crankcase, th);
            assert_close(linesys_throw_gas(&b, &cp.pc, cp.scale, e->p_crankcase, th), ga, 0, 0);
            assert_close(linesys_throw_gas(&m, &cp.pc, cp.scale, e->p_crankcase, th), 0, 0, 0);
        }
    }
    engine2_case_pressure_clear(&cp);
    /* a set of cylinders: the load balances the gas torque of the four that fire, 4/6 of the
     * six's (identical cylinders; the FFT samples of the six firing phases differ by < 1e-4) */
    json_t *all = run_json("simulate", REF, "--rpm", "1500", NULL, NULL);
    json_t *two = run_json("simulate", REF, "--rpm", "1500", "--misfire", "1,3");
    json_t *m = json_object_get(two, "misfire");
    assert_int_equal(json_array_size(m), 2);
    assert_int_equal(json_integer_value(json_array_get(m, 0)), 1);
    assert_int_equal(json_integer_value(json_array_get(m, 1)), 3);
    assert_close(jnum(json_object_get(two, "load"), "mean_gas_torque_nm"),
                 4.0 / 6.0 * jnum(json_object_get(all, "load"), "mean_gas_torque_nm"), 1e-4, 0);
    json_decref(two);
    /* cylinder 3 misfiring: the time domain's change of each section's 0.5-order torque is the
     * harmonic model's, within 3 % of it where it is large (> 50 N m) */
    json_t *one = run_json("simulate", REF, "--rpm", "1500", "--misfire", "3");
    json_t *h0 = run_json("harmonic", REF, "--rpm", "1500:1500:25", NULL, NULL);
    json_t *h1 = run_json("harmonic", REF, "--rpm", "1500:1500:25", "--misfire", "3");
    double complex t0[16], t1[16], g0[16], g1[16];
    size_t n, n2;
    half_order(all, 0, t0, &n);
    half_order(one, 0, t1, &n2);
    half_order(h0, 1, g0, &n2);
    half_order(h1, 1, g1, &n2);
    assert_int_equal(n, 8);
    int large = 0;
    for (size_t i = 0; i < n; i++) {
        double complex dt = t1[i] - t0[i], dh = g1[i] - g0[i];
        if (cabs(dh) > 50) {
            large++;
            printf("0.5-order change, section %zu: time domain %.2f N m, harmonic %.2f N m, difference "
                   "%.2f %%\n", i + 1, cabs(dt), cabs(dh), 100 * cabs(dt - dh) / cabs(dh));
            assert_close(cabs(dt - dh), 0, 0, 0.03 * cabs(dh));
        }
    }
    assert_int_equal(large, 4); /* the four sections from cylinder 3 to the flywheel */
    json_decref(one);
    json_decref(all);
    json_decref(h0);
    json_decref(h1);
    /* a bad set */
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1500", "--misfire", "2,7", NULL), 2);
    assert_contains(er, "--misfire: a cylinder number 1 .. 6 of");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1500", "--misfire", "2,2", NULL), 2);
    assert_contains(er, "--misfire: cylinder 2 named twice");
    free(out), free(er);
    engine2_doc_free(e);
}

/* A misfiring cylinder's pressure is the file's motoring curve: with every cylinder misfiring the
 * engine is that of the motoring curve firing unscaled.  The test uses the paper's curve as the
 * "motoring" curve (any curve shows the identity) against the single-curve form whose constant peak
 * table is that curve's peak (scale 1). */
static void test_motoring(void **state)
{
    (void)state;
    char *grid = NULL, *flat = NULL;
    constant_grid_files(&grid, &flat);
    char *mot = tvt_variant(REF, tmp, "mot.yaml", "  firing_tdc_deg: !paper 360.0\n",
                            "  firing_tdc_deg: !paper 360.0\n  motoring: !assumption inline6-diesel/pressure-curve.csv\n");
    engine2_doc *e = load_ok(mot), *f = load_ok(flat);
    slider_pcurve mc, pc = engine2_pcurve(f);
    assert_int_equal(engine2_motoring(e, &mc), 1);
    assert_int_equal(engine2_motoring(f, &pc), 0);
    pc = engine2_pcurve(f);
    /* the throw's gas torque, every cylinder misfiring, is the motoring curve's own */
    for (int k = 0; k < e->nthrow; k++) {
        linesys_throw m = {.node = e->thr[k].node, .ct = e->thr[k].ct, .misfire = 1, .motoring = &mc};
        for (int q = 0; q < 97; q++) {
            double th = 4 * M_PI * q / 97.0 + 0.02;
            assert_close(linesys_throw_gas(&m, &pc, 0.813, e->p_crankcase, th),
                         crank_gas_torque(&e->thr[k].ct, &mc, 1.0, e->p_crankcase, NULL, th), 1e-14, 1e-12);
        }
    }
    /* through simulate and harmonic */
    json_t *a = run_json("simulate", mot, "--rpm", "1500", "--misfire", "1,2,3,4,5,6");
    json_t *b = run_json("simulate", flat, "--rpm", "1500", NULL, NULL);
    assert_string_equal(json_string_value(json_object_get(a, "misfire_pressure")), "motoring curve");
    assert_close(jnum(json_object_get(a, "load"), "mean_gas_torque_nm"),
                 jnum(json_object_get(b, "load"), "mean_gas_torque_nm"), 1e-12, 0);
    assert_close(jnum(a, "rpm_mean"), jnum(b, "rpm_mean"), 1e-12, 0);
    json_t *sa = json_object_get(a, "sections"), *sb = json_object_get(b, "sections");
    for (size_t i = 0; i < json_array_size(sa); i++)
        assert_close(jnum(json_array_get(sa, i), "vibratory_torque_nm"),
                     jnum(json_array_get(sb, i), "vibratory_torque_nm"), 1e-12, 1e-9);
    json_decref(a);
    json_decref(b);
    a = run_json("harmonic", mot, "--rpm", "1100:2400:100", "--misfire", "1,2,3,4,5,6");
    b = run_json("harmonic", flat, "--rpm", "1100:2400:100", NULL, NULL);
    sa = json_object_get(a, "sections"), sb = json_object_get(b, "sections");
    for (size_t i = 0; i < json_array_size(sa); i++) {
        json_t *vx = json_object_get(json_array_get(sa, i), "vibratory_torque_nm"),
               *vy = json_object_get(json_array_get(sb, i), "vibratory_torque_nm");
        for (size_t k = 0; k < json_array_size(vx); k++)
            assert_close(json_number_value(json_array_get(vx, k)), json_number_value(json_array_get(vy, k)),
                         1e-12, 0);
    }
    json_decref(a);
    json_decref(b);
    /* without a motoring curve the misfire is the bounding case, and says so */
    a = run_json("harmonic", REF, "--rpm", "1500:1600:25", "--misfire", "2");
    assert_string_equal(json_string_value(json_object_get(a, "misfire_pressure")), "none");
    /* the analysis document shows the engine with every cylinder firing: a misfire result refused */
    char *hj = g_build_filename(tmp, "inline6-diesel.harmonic.json", NULL), *pdf = g_build_filename(tmp, "mis.pdf", NULL);
    assert_int_equal(json_dump_file(a, hj, JSON_INDENT(1)), 0);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "report", hj, "--engine", REF, "-o", pdf, NULL), 2);
    assert_contains(er, "misfire: a result with misfiring cylinders: the analysis document shows only the "
                        "engine with every cylinder firing yet");
    assert_false(g_file_test(pdf, G_FILE_TEST_EXISTS));
    free(out), free(er);
    g_free(hj), g_free(pdf);
    json_decref(a);
    /* a bad motoring curve is a CSV error like the others */
    char *dir = g_build_filename(tmp, "inline6-diesel", NULL);
    char *bad = tvt_variant("cases/engines/inline6-diesel/pressure-curve.csv", dir, "mneg.csv",
                            "94.51219512195124,", "94.51219512195124,-");
    char *w1 = where(bad, "94.51219512195124,-", 19, "pressure must be >= 0 MPa (absolute)");
    check_fails(mot, "mneg.yaml", "motoring: !assumption inline6-diesel/pressure-curve.csv",
                "motoring: !assumption inline6-diesel/mneg.csv", (const char *[]){"pressure.motoring: ", w1, NULL});
    g_free(w1);
    free(bad);
    g_free(dir);
    engine2_doc_free(e);
    engine2_doc_free(f);
    free(mot), free(grid), free(flat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_rule),    cmocka_unit_test(test_constant_grid),
        cmocka_unit_test(test_grid_errors),  cmocka_unit_test(test_csv_errors),
        cmocka_unit_test(test_simulate_out), cmocka_unit_test(test_misfire_time),
        cmocka_unit_test(test_motoring),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
