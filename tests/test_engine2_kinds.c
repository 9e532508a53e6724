/* engine/2 cranktrains beyond the in-line throw (issue 14): the two illustrative example engines
 * (a five-cylinder radial, a flat four with a reduction gearbox) load, their natural frequencies
 * agree with an eigensolution the test builds itself from the files' numbers, the radial's
 * kinematics and mean inertia with the N-cylinder row the test builds, the flat four's firing and
 * major orders follow from its firing order; a two-stroke V-twin's response with a misfire agrees
 * with the closed-form two-inertia solution built from slider.h's single-cylinder series; and bad
 * firing orders and layouts are refused at file:line:column. */
#include "tv_test.h"

#include "crank.h"
#include "engine2_cfg.h"
#include "engine2_out.h"
#include "harm2.h"
#include "line.h"
#include "radial.h"
#include "slider.h"

#include <complex.h>
#include <glib.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RADIAL "cases/engines/radial5-example.yaml"
#define BOXER "cases/engines/boxer4-gearbox-example.yaml"
#define D2R (M_PI / 180)

static char *tmp;

static void copy_csv(const char *dir, const char *name)
{
    char *d = g_build_filename(tmp, dir, NULL);
    g_mkdir_with_parents(d, 0755);
    char *src = g_build_filename("cases/engines", dir, name, NULL);
    char *text = tvt_read_file(src);
    free(tvt_write_file(d, name, text));
    free(text);
    g_free(src);
    g_free(d);
}

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    tmp = tvt_tmpdir("eng2k");
    if (!tmp) return -1;
    copy_csv("inline6-diesel", "pressure-curve.csv");
    copy_csv("radial5-example", "peak-pressure.csv");
    copy_csv("boxer4-gearbox-example", "peak-pressure.csv");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

static engine2_doc *load(const char *path)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    int rc = engine2_doc_load(&e, path, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    return e;
}

/* the elastic natural frequencies of K φ = ω² M φ (n DOF, one rigid-body mode dropped), Hz */
static int eigen_hz(int n, const double *M, const double *K, double *f)
{
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n), *B = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *ev = gsl_vector_alloc((size_t)n);
    gsl_eigen_gensymm_workspace *w = gsl_eigen_gensymm_alloc((size_t)n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            gsl_matrix_set(A, (size_t)i, (size_t)j, K[i * n + j]);
            gsl_matrix_set(B, (size_t)i, (size_t)j, M[i * n + j]);
        }
    assert_int_equal(gsl_eigen_gensymm(A, B, ev, w), 0);
    double lam[64];
    for (int i = 0; i < n; i++) lam[i] = gsl_vector_get(ev, (size_t)i);
    for (int a = 1; a < n; a++)
        for (int b = a; b > 0 && lam[b] < lam[b - 1]; b--) {
            double t = lam[b];
            lam[b] = lam[b - 1], lam[b - 1] = t;
        }
    for (int i = 1; i < n; i++) f[i - 1] = sqrt(lam[i]) / (2 * M_PI);
    gsl_eigen_gensymm_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    gsl_matrix_free(B);
    return n - 1;
}

static void spring(double *K, int n, int a, int b, double k)
{
    K[a * n + a] += k, K[b * n + b] += k, K[a * n + b] -= k, K[b * n + a] -= k;
}

static double jnum(json_t *o, const char *key) { return json_number_value(json_object_get(o, key)); }

/* `tvcert modes --json`'s frequencies at mean inertia against want[] */
static void modes_cli(const char *path, int nf, const double *want)
{
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "modes", path, "--json", "--positions", "12", NULL), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    json_t *modes = json_object_get(j, "modes");
    assert_true((int)json_array_size(modes) >= 1);
    for (int q = 0; q < (int)json_array_size(modes) && q < nf; q++)
        assert_close(jnum(json_array_get(modes, (size_t)q), "f_at_mean_inertia_hz"), want[q], 1e-9, 0);
    json_decref(j);
    free(out);
    free(er);
}

/* The radial: the row the test builds from the file's numbers gives the loader's strokes, TDCs and
 * mean inertia to 1e-12; the master's stroke is 2 r0; the node's mean over a revolution is the
 * file's 0.42 kg m²; the firing angles follow from 1-3-5-2-4 (each the first TDC after the
 * previous firing); the four natural frequencies of the chain with the tuned absorber on the crank
 * row (propeller shaft k = G π (D⁴ − d⁴) / 32 L from the file's geometry) agree with `tvcert modes`
 * and harm2 to 1e-9 */
static void test_radial_example(void **state)
{
    (void)state;
    engine2_doc *e = load(RADIAL);
    assert_int_equal(e->ncyl, 5);
    assert_int_equal(e->nthrow, 1);
    const crank_throw *t = &e->thr[0].ct;
    assert_int_equal(t->kind, CRANK_RADIAL);
    radial_row r;
    memset(&r, 0, sizeof r);
    r.n = 5;
    r.r0 = 0.057;
    for (int j = 0; j < 5; j++) {
        r.alpha[j] = 72.0 * j * D2R;
        r.rod[j] = j ? 0.194 : 0.254;
        r.b[j] = j ? 0.060 : 0;
        r.gamma[j] = j ? 72.0 * j * D2R - M_PI : 0; /* knuckle pin at the cylinder's angle */
        r.r_g[j] = j ? 0.082 : 0.175;
        r.m_piston[j] = 1.35;
        r.m_rod[j] = j ? 0.75 : 2.90;
        r.i_rod[j] = j ? 0.0026 : 0.0120;
    }
    tv_err err = {0};
    double stroke[5], tdc[5], mean;
    assert_int_equal(radial_strokes(&r, stroke, tdc, &err), 0);
    assert_int_equal(radial_mean_var(&r, &mean, &err), 0);
    assert_close(t->mean_var, mean, 1e-12, 0);
    assert_close(stroke[0], 2 * 0.057, 1e-12, 0);
    for (int j = 0; j < 5; j++) {
        assert_close(t->stroke[j], stroke[j], 1e-12, 0);
        assert_close(fmod(t->tdc[j] + 1e-9, 2 * M_PI), fmod(tdc[j] + 1e-9, 2 * M_PI), 0, 1e-12);
        assert_close(t->area[j], M_PI * 0.13 * 0.13 / 4, 1e-15, 0);
        /* the articulated strokes within 2 % of the master's (the file's claim) */
        assert_true(fabs(stroke[j] / stroke[0] - 1) < 0.02);
    }
    assert_close(t->i_rot + t->mean_var, 0.42, 1e-14, 0);
    /* every node's inertia (five since the tuned absorber: sized by the file, not by the test) */
    assert_int_equal(e->nnode, 5);
    double m_in[LINE_MAX_NODES] = {0}, in[LINE_MAX_NODES];
    for (int p = 0; p < 720; p++) {
        engine2_frozen_inertia(e, 2 * M_PI * p / 720, in);
        for (int i = 0; i < e->nnode; i++) m_in[i] += in[i] / 720;
    }
    assert_close(m_in[1], 0.42, 1e-12, 0);
    /* I(θ) of the loader's throw = the test's row (with the constant part) at odd angles */
    for (int p = 0; p < 29; p++) {
        double th = 0.2171 * p - 2.9, I1, dI1, I2, dI2;
        radial_state st;
        assert_int_equal(radial_eval(&r, th, &st, &err), 0);
        radial_inertia(&r, &st, &I2, &dI2);
        crank_inertia(t, th, &I1, &dI1);
        assert_close(I1, I2 + t->i_rot, 1e-12, 0);
        assert_close(dI1, dI2, 1e-10, 1e-14);
    }
    /* the firing: 1 at its TDC (0), 3 and 5 at theirs, 2 and 4 a revolution after theirs */
    static const int turn[5] = {0, 1, 0, 1, 0};
    for (int c = 0; c < 5; c++) {
        double want = fmod(tdc[c] + 1e-9, 2 * M_PI) - 1e-9 + 2 * M_PI * turn[c];
        assert_close(t->fire[c], fmax(want, 0), 0, 1e-9);
    }
    /* the chain accessory – crank row – hub – propeller, and the tuned absorber on the crank row */
    const double G = 80e9, D = 0.070, d = 0.038, L = 0.210;
    const double k_shaft = G * M_PI * (pow(D, 4) - pow(d, 4)) / (32 * L);
    double M[25] = {0}, K[25] = {0}, f[4];
    M[0] = 0.021, M[6] = 0.42, M[12] = 0.060, M[18] = 3.40, M[24] = 0.021;
    spring(K, 5, 0, 1, 6.5e4);
    spring(K, 5, 1, 2, k_shaft);
    spring(K, 5, 2, 3, 2.2e6);
    spring(K, 5, 1, 4, 3.085e4);
    assert_int_equal(eigen_hz(5, M, K, f), 4);
    print_message("radial5 example: %.4f %.4f %.4f %.4f Hz\n", f[0], f[1], f[2], f[3]);
    modes_cli(RADIAL, 4, f);
    harm2_spec hs = {.rpm_from = 2000, .rpm_to = 2000, .rpm_step = 1, .max_order = 0};
    harm2_out o;
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_int_equal(o.nmodes, 4);
    for (int q = 0; q < 4; q++) assert_close(o.f_hz[q], f[q], 1e-9, 0);
    harm2_out_clear(&o);
    engine2_doc_free(e);
}

/* The flat four: firing 1-4-2-3 derived as 0, 360, 540, 180 deg (cylinders 1..4); the eight nodes
 * referred through the 0.41152263 gear (inertia and stiffness by r²; the two gears one DOF) give
 * the frequencies of `tvcert modes` and harm2 to 1e-9; the summed gas and inertia series have only
 * the major orders 2, 4, 6, … (each 4 × the single cylinder's from slider.h, to 1e-9) and nothing
 * (below 1e-9 of the largest) at the others */
static void test_boxer_example(void **state)
{
    (void)state;
    engine2_doc *e = load(BOXER);
    assert_int_equal(e->ncyl, 4);
    static const double fire[4] = {0, 360, 540, 180};
    for (int c = 0; c < 4; c++) {
        assert_int_equal(e->cyl[c].thr, c);
        assert_close(e->thr[c].ct.fire[0], fire[c] * D2R, 0, 1e-12);
    }
    const double r = 0.41152263, r2 = r * r;
    const double G = 80e9, D = 0.040, d = 0.024, L = 0.180;
    const double k_ps = G * M_PI * (pow(D, 4) - pow(d, 4)) / (32 * L);
    /* DOFs: alternator, throws 1-4, gears (drive + driven), propeller */
    const int n = 7;
    double M[49] = {0}, K[49] = {0}, f[6];
    static const double Id[6] = {0.0032, 0.0021, 0.0021, 0.0021, 0.0021, 0.0016};
    for (int i = 0; i < 6; i++) M[i * n + i] = Id[i];
    M[5 * n + 5] += 0.0085 * r2;
    M[6 * n + 6] = 0.62 * r2;
    static const double ks[5] = {4.1e4, 3.3e5, 3.6e5, 3.3e5, 2.4e5};
    for (int i = 0; i < 5; i++) spring(K, n, i, i + 1, ks[i]);
    spring(K, n, 5, 6, k_ps * r2);
    assert_int_equal(eigen_hz(n, M, K, f), 6);
    print_message("boxer4 example: %.4f %.4f %.4f ... Hz\n", f[0], f[1], f[2]);
    modes_cli(BOXER, 6, f);
    tv_err err = {0};
    harm2_spec hs = {.rpm_from = 3000, .rpm_to = 3000, .rpm_step = 1, .max_order = 0,
                     .pitch_given = 1, .pitch_in = 66}; /* the propeller load's damping */
    harm2_out o;
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_int_equal(o.dof, 7);
    for (int q = 0; q < 6; q++) assert_close(o.f_hz[q], f[q], 1e-9, 0);
    harm2_out_clear(&o);
    /* the orders */
    slider_pcurve pc = engine2_pcurve(e);
    const int nh = 24;
    double gsum[48] = {0}, isum[48] = {0};
    crank_series *S = malloc(sizeof *S);
    for (int j = 0; j < 4; j++) {
        assert_int_equal(crank_throw_series(&e->thr[j].ct, &pc, nh, 4096, S, &err), 0);
        for (int q = 0; q < 2 * nh; q++) gsum[q] += S->gas[0][q], isum[q] += S->in[q];
    }
    free(S);
    slider_geom g = {.r = 0.0305, .l = 0.102, .e = 0, .m_recip = 0.48, .area = M_PI * 0.0795 * 0.0795 / 4};
    slider_series one;
    assert_int_equal(slider_throw_series(&g, &pc, 0, nh, 4096, &one, &err), 0);
    double gbig = 0, ibig = 0;
    for (int q = 0; q < 2 * nh; q++) gbig = fmax(gbig, fabs(gsum[q])), ibig = fmax(ibig, fabs(isum[q]));
    for (int m = 1; m <= nh; m++) {
        int major = m % 4 == 0; /* order m/2 a multiple of 2 */
        for (int p = 0; p < 2; p++) {
            int q = 2 * (m - 1) + p;
            assert_close(gsum[q], major ? 4 * one.gas[q] : 0, 0, 1e-9 * gbig);
            assert_close(isum[q], major ? 4 * one.in[q] : 0, 0, 1e-9 * ibig);
        }
    }
    engine2_doc_free(e);
}

/* A two-stroke V-twin: two cylinders on one throw at banks −45° and +45° (TDCs at 315° and 45°),
 * on a node joined by one shaft to a flywheel, a 0–360° pressure curve.  With cylinder 2 misfiring
 * the response of each order m (ω = m ω̄) is the two-inertia closed form with
 *   F = scale·gas₁ − p_cc·cc₁ + ω̄² (in₁ + in₂)
 * from slider_throw_series of each cylinder alone (firing at its TDC); the section's order torque
 * (k(1 + iη)) (x₁ − x₂) to 1e-9.  Two-stroke: orders 1, 2, 3, … */
static void test_two_stroke_v_twin_misfire(void **state)
{
    (void)state;
    const char *curve = "crank_angle_deg,pressure_mpa\n0,0.1\n90,0.25\n150,1.1\n175,3.9\n185,4.6\n"
                        "200,3.2\n240,1.2\n300,0.3\n360,0.1\n";
    free(tvt_write_file(tmp, "v2-curve.csv", curve));
    free(tvt_write_file(tmp, "v2-peak.csv", "speed_rpm,peak_pressure_mpa\n2000,4.1\n6000,5.3\n"));
    const double J1 = 0.0213, J2 = 0.391, k = 2.71e4, eta = 0.037;
    char *text = g_strdup_printf(
        "tvcert: engine/2\nname: v2\nrevision: t\nreference: test\ncycle: two-stroke\n"
        "shaft_line:\n  nodes:\n    - {name: crank, inertia_kg_m2: %.17g}\n"
        "    - {name: flywheel, inertia_kg_m2: %.17g}\n"
        "  elements:\n    - {name: s, kind: shaft, from: crank, to: flywheel, stiffness_nm_per_rad: %.17g}\n"
        "cranktrain: {bore_mm: 66, crank_radius_mm: 29, rod_length_mm: 110, pin_offset_mm: 0, "
        "reciprocating_mass_kg: 0.37}\n"
        "throws:\n  - node: crank\n    throw_angle_deg: 0\n    cylinders:\n"
        "      - {bank_angle_deg: -45}\n      - {bank_angle_deg: 45, reciprocating_mass_kg: 0.41}\n"
        "firing_order: [2, 1]\n"
        "pressure: {curve: v2-curve.csv, peak_pressure: v2-peak.csv, firing_tdc_deg: 180, "
        "crankcase_pressure_pa: 101325}\n"
        "excitation: {max_order: 8, samples_per_cycle: 2048}\n"
        "damping:\n  relative: [{element: s, loss_factor: %.17g}]\n",
        J1, J2, k, eta);
    char *path = tvt_write_file(tmp, "v2.yaml", text);
    g_free(text);
    engine2_doc *e = load(path);
    const crank_throw *t = &e->thr[0].ct;
    assert_int_equal(e->ncyl, 2);
    assert_false(e->four_stroke);
    assert_close(t->fire[0], 315 * D2R, 1e-14, 0);
    assert_close(t->fire[1], 45 * D2R, 1e-14, 0);
    slider_pcurve pc = engine2_pcurve(e);
    slider_series S1, S2;
    tv_err err = {0};
    slider_geom g1 = t->sl[0], g2 = t->sl[1];
    g1.i_rot = g2.i_rot = 0;
    assert_int_equal(slider_throw_series(&g1, &pc, 315 * D2R, 8, 2048, &S1, &err), 0);
    assert_int_equal(slider_throw_series(&g2, &pc, 45 * D2R, 8, 2048, &S2, &err), 0);
    harm2_spec hs = {.rpm_from = 2500, .rpm_to = 5500, .rpm_step = 1500, .max_order = 8,
                     .nmisfire = 1, .misfire = {2}};
    harm2_out o;
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_int_equal(o.norders, 8);
    assert_close(o.order[0], 1, 0, 0);
    assert_close(o.order[7], 8, 0, 0);
    assert_int_equal(o.nmisfire, 1);
    for (int i = 0; i < o.nrpm; i++) {
        double rpm = o.rpm[i], wb = rpm * M_PI / 30, P;
        assert_int_equal(engine2_peak_at(e, rpm, &P, &err), 0);
        double scale = P / slider_pcurve_peak(&pc);
        for (int m = 1; m <= 8; m++) {
            int a = 2 * m - 2;
            double complex F = (scale * S1.gas[a] - 101325 * S1.cc[a] + wb * wb * (S1.in[a] + S2.in[a])) +
                               I * (scale * S1.gas[a + 1] - 101325 * S1.cc[a + 1] +
                                    wb * wb * (S1.in[a + 1] + S2.in[a + 1]));
            double w = m * wb;
            double complex ks = k * (1 + I * eta);
            double complex det = (ks - w * w * J1) * (ks - w * w * J2) - ks * ks;
            double complex x1 = (ks - w * w * J2) * F / det, x2 = ks * F / det;
            double want = cabs(ks * (x1 - x2));
            assert_close(o.sec[0].amp[(size_t)(m - 1) * (size_t)o.nrpm + (size_t)i], want, 1e-9, 0);
        }
    }
    harm2_out_clear(&o);
    /* a misfire of a cylinder the engine lacks */
    hs.misfire[0] = 3;
    assert_int_equal(harm2_run(e, &hs, &o, &err), TV_EINPUT);
    assert_contains(err.msg, "cylinders 1 .. 2 (got 3)");
    engine2_doc_free(e);
    free(path);
}

/* a variant of a shipped file with one change; the load fails with every fragment */
static void expect_error(const char *src, const char *name, const char *from, const char *to,
                         const char *const *frags)
{
    char *p = tvt_variant(src, tmp, name, from, to);
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, p, &err), TV_EINPUT);
    assert_null(e);
    for (int i = 0; frags[i]; i++) assert_contains(err.msg, frags[i]);
    free(p);
}

/* "DIR/name:LINE:" of the line holding needle in src */
static char *where(const char *src, const char *name, const char *needle)
{
    char *path = g_build_filename(tmp, name, NULL);
    char *s = g_strdup_printf("%s:%d:", path, tvt_line_of(src, needle));
    g_free(path);
    return s;
}

static void test_layout_errors(void **state)
{
    (void)state;
    const char *FO = "firing_order: !assumption [1, 4, 2, 3]";
    /* a cylinder the engine lacks */
    char *w = where(BOXER, "b1.yaml", FO);
    expect_error(BOXER, "b1.yaml", FO, "firing_order: !assumption [1, 4, 2, 5]",
                 (const char *[]){w, "firing_order", "(got 5)", NULL});
    g_free(w);
    /* an order that does not fit the layout in one cycle */
    w = where(BOXER, "b2.yaml", FO);
    expect_error(BOXER, "b2.yaml", FO, "firing_order: !assumption [1, 2, 3, 4]",
                 (const char *[]){w, "firing_order: 1-2-3-4 does not fit in one 720 deg cycle",
                                  "cylinder 4's next TDC is at 180 deg", NULL});
    g_free(w);
    /* given firing angles: one that is no TDC of its cylinder, and an order they do not follow */
    const char *T1 = "{node: throw 1, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 0}]}";
    const char *T4 = "{node: throw 4, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 180}]}";
    char *p = tvt_variant(BOXER, tmp, "b3a.yaml", T1,
                          "{node: throw 1, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 0, firing_angle_deg: 90}]}");
    char *p2 = tvt_variant(p, tmp, "b3b.yaml", "cylinders: [{bank_angle_deg: 180}]}\n  - !assumption {node: throw 3",
                           "cylinders: [{bank_angle_deg: 180, firing_angle_deg: 360}]}\n  - !assumption {node: throw 3");
    char *p3 = tvt_variant(p2, tmp, "b3c.yaml", "[{bank_angle_deg: 0}]}\n  - !assumption {node: throw 4",
                           "[{bank_angle_deg: 0, firing_angle_deg: 540}]}\n  - !assumption {node: throw 4");
    w = where(p3, "b3.yaml", "firing_angle_deg: 90");
    expect_error(p3, "b3.yaml", T4, "{node: throw 4, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 180, firing_angle_deg: 180}]}",
                 (const char *[]){w, "throws[0].cylinders[0].firing_angle_deg: cylinder 1: not one of its TDCs: its piston is at TDC at 0 deg",
                                  "(got 90 deg)", NULL});
    g_free(w);
    char *p4 = tvt_variant(p3, tmp, "b4a.yaml", "bank_angle_deg: 0, firing_angle_deg: 90", "bank_angle_deg: 0, firing_angle_deg: 0");
    char *p5 = tvt_variant(p4, tmp, "b5a.yaml", T4, "{node: throw 4, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 180, firing_angle_deg: 180}]}");
    w = where(p5, "b4.yaml", FO);
    expect_error(p5, "b4.yaml", FO, "firing_order: !assumption [1, 3, 2, 4]",
                 (const char *[]){w, "does not match the cylinders' firing angles (by angle: 1 at 0 deg, 4 at 180 deg, 2 at 360 deg, 3 at 540 deg)", NULL});
    g_free(w);
    /* ... but with the order they follow the file loads, as when they are derived */
    engine2_doc *e = load(p5);
    static const double fire_b[4] = {0, 360, 540, 180};
    for (int c = 0; c < 4; c++) assert_close(e->thr[c].ct.fire[0], fire_b[c] * D2R, 0, 1e-12);
    engine2_doc_free(e);
    /* some given and some not */
    expect_error(p3, "b6.yaml", FO, "firing_order: !assumption [1, 4, 2, 3]\n",
                 (const char *[]){"give firing_angle_deg for every cylinder or for none (none for cylinder 4)", NULL});
    free(p), free(p2), free(p3), free(p4), free(p5);
    /* the radial: a knuckle pin on the master rod, an articulated rod that cannot reach */
    const char *M0 = "- {rod_length_mm: 254.0,";
    w = where(RADIAL, "r1.yaml", M0);
    expect_error(RADIAL, "r1.yaml", M0, "- {knuckle_radius_mm: 50, rod_length_mm: 254.0,",
                 (const char *[]){w, "throws[0].radial.cylinders[0]: the first cylinder is the master rod's", NULL});
    g_free(w);
    const char *A3 = "- {cylinder_angle_deg: 216, knuckle_radius_mm: 60.0, knuckle_angle_deg: 216, rod_length_mm: 194.0,";
    expect_error(RADIAL, "r2.yaml", A3, "- {cylinder_angle_deg: 216, knuckle_radius_mm: 60.0, knuckle_angle_deg: 216, rod_length_mm: 40.0,",
                 (const char *[]){"throws[0]: impossible radial geometry", "cylinder 4", NULL});
    /* the master cylinder's axis is the reference */
    expect_error(RADIAL, "r3.yaml", M0, "- {cylinder_angle_deg: 10, rod_length_mm: 254.0,",
                 (const char *[]){"the master cylinder's axis is the row's reference", "(got 10 deg)", NULL});
}

/* check, modes and harmonic (with --misfire) work for both examples from the command line */
static void test_cli(void **state)
{
    (void)state;
    const char *files[2] = {RADIAL, BOXER};
    const char *rpm[2] = {"1200:2800:200", "1800:5800:500"};
    for (int i = 0; i < 2; i++) {
        char *out = NULL, *er = NULL;
        /* the boxer's propeller load needs a pitch (its damping); NULL ends the radial's list */
        const char *pa = i ? "--pitch" : NULL;
        assert_int_equal(tvt_run_tvcert(&out, &er, "check", files[i], NULL), 0);
        assert_contains(out, "engine file OK");
        assert_contains(out, "firing intervals (deg):");
        free(out), free(er);
        assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", files[i], "--rpm", rpm[i], "--misfire", "2,3", "--json", pa, "66", NULL), 0);
        assert_contains(out, "\"misfire\": [\n  2,\n  3\n ]");
        free(out), free(er);
        assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", files[i], "--rpm", rpm[i], "--misfire", "9", pa, "66", NULL), 2);
        assert_contains(er, "--misfire: a cylinder number 1 ..");
        free(out), free(er);
    }
    char *out = NULL, *er = NULL;
    assert_contains(RADIAL, "radial");
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", RADIAL, "--rpm", "1200:2800:200", "--misfire", "2,2", NULL), 2);
    assert_contains(er, "cylinder 2 named twice");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", "cases/engines/saito450.yaml", "--rpm", "8000:9000:500", "--pitch", "6", "--throttle", "1", "--misfire", "2", NULL), 2);
    assert_contains(er, "--misfire is for engine/2 files");
    free(out), free(er);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_radial_example),
        cmocka_unit_test(test_boxer_example),
        cmocka_unit_test(test_two_stroke_v_twin_misfire),
        cmocka_unit_test(test_layout_errors),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
