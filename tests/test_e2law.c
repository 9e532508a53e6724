/* engine/2's parametric pressure law (issue 14, pressure: {law: parametric}): the sampled
 * per-cylinder curve against gas.h's law evaluated directly on the same slider-crank kinematics
 * (the shipped boxer-four example), load fraction 0 = the motored curve exactly, the Saito-450 row
 * on a lumped line against engine/1's gas model (the master cylinder's pressure, the mean gas
 * torque and the 1.5-order harmonic), the time domain and harmonic CLI on the example, and bad
 * input at file:line:column with exit 2. */
#include "tv_test.h"

#include "crank.h"
#include "engine.h"
#include "engine2_cfg.h"
#include "engine_cfg.h"
#include "gas.h"
#include "line.h"
#include "linesim.h"
#include "slider.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BOXER "cases/engines/boxer4-gearbox-parametric.yaml"
#define SAITO1 "cases/engines/saito450.yaml"

static const char *SAITO_LINE =
    "tvcert: engine/2\n"
    "name: Saito-450 row on a lumped line (parametric law test)\n"
    "revision: test\n"
    "reference: saito450-e2.yaml's values, a lumped shaft\n"
    "cycle: four-stroke\n"
    "shaft_line:\n"
    "  nodes:\n"
    "    - {name: crank, inertia_kg_m2: 7.9e-5}\n"
    "    - {name: propeller, inertia_kg_m2: 3.40e-3}\n"
    "  elements:\n"
    "    - {name: shaft, kind: shaft, from: crank, to: propeller, stiffness_nm_per_rad: 1100.0}\n"
    "throws:\n"
    "  - node: crank\n"
    "    throw_angle_deg: 0\n"
    "    radial:\n"
    "      crank_radius_mm: 15.75\n"
    "      bore_mm: 30.5\n"
    "      cylinders:\n"
    "        - {rod_length_mm: 57.0, rod_cg_from_wrist_pin_mm: 43.0, piston_mass_kg: 0.02436, rod_mass_kg: 0.03109, rod_inertia_kg_m2: 1.5347e-5}\n"
    "        - {cylinder_angle_deg: 120.0, rod_length_mm: 41.0086, knuckle_radius_mm: 16.5476, knuckle_angle_deg: 120.0, rod_cg_from_wrist_pin_mm: 10.9, piston_mass_kg: 0.02436, rod_mass_kg: 0.001639, rod_inertia_kg_m2: 7.5120e-6}\n"
    "        - {cylinder_angle_deg: 240.0, rod_length_mm: 41.0086, knuckle_radius_mm: 16.5476, knuckle_angle_deg: 240.0, rod_cg_from_wrist_pin_mm: 10.9, piston_mass_kg: 0.02436, rod_mass_kg: 0.001639, rod_inertia_kg_m2: 7.5124e-6}\n"
    "firing_order: [1, 3, 2]\n"
    "pressure:\n"
    "  law: parametric\n"
    "  compression_ratio: 9.0\n"
    "  polytropic_exponent: 1.3\n"
    "  intake_pressure_pa: 101325.0\n"
    "  exhaust_pressure_pa: 101325.0\n"
    "  crankcase_pressure_pa: 101325.0\n"
    "  combustion_start_btdc_deg: 35.0\n"
    "  combustion_end_atdc_deg: 40.0\n"
    "  peak_rise_full_pa: 2.5e6\n"
    "  expansion_pressure_ratio_full: 2.842\n"
    "  exhaust_valve_open_atdc_deg: 130.0\n"
    "  blowdown_end_atdc_deg: 200.0\n"
    "excitation:\n"
    "  max_order: 10\n"
    "  samples_per_cycle: 4096\n"
;

static char *tmp;

static int setup(void **state)
{
    (void)state;
    gsl_set_error_handler_off();
    tmp = tvt_tmpdir("e2law");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

static engine2_doc *load_ok(const char *path)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    if (engine2_doc_load(&e, path, &err)) print_error("%s\n", err.msg);
    assert_non_null(e);
    return e;
}

/* The sampled curve of each boxer cylinder against the law evaluated directly: V = V_c + A s(ψ)
 * from slider_kin, V_c = A·stroke/(CR − 1), gas_cyl_init/gas_cyl_parts.  Linear interpolation
 * between samples 0.1° apart, the law's breakpoints among them: error <= h²/8·max|p''| on each
 * smooth piece; measured at 20011 angles between the samples, at load fraction 0.7, the largest is
 * 19.7 Pa on a 4.0 MPa peak (5e-6 of it), asserted < 100 Pa (2.5e-5); at the samples themselves
 * it is exact (the same arithmetic). */
static void test_slider_curve(void **state)
{
    (void)state;
    engine2_doc *e = load_ok(BOXER);
    assert_int_equal(e->plaw, 1);
    e2_case_pressure cp, c0;
    tv_err err = {0};
    assert_int_equal(engine2_case_pressure(e, 3000, 0.7, &cp, &err), 0);
    assert_int_equal(engine2_case_pressure(e, 3000, 0.0, &c0, &err), 0);
    const double cr = 8.5;
    double worst = 0, peak = 0;
    for (int j = 0; j < e->nthrow; j++) {
        const crank_throw *t = &e->thr[j].ct;
        assert_int_equal(t->kind, CRANK_SLIDERS);
        const slider_geom *g = &t->sl[0];
        const double A = t->area[0], vc = A * slider_stroke(g) / (cr - 1);
        double sb, dsb, sr;
        slider_kin(g, e->law.comb_end_atdc, &sb, &dsb, NULL);
        slider_kin(g, -M_PI, &sr, NULL, NULL);
        gas_cyl gc;
        assert_int_equal(gas_cyl_init(&gc, &e->law, vc + A * sr, vc + A * sb, A * dsb, 1, &err), 0);
        const slider_pcurve *pc = &cp.cyl[cp.off[j]], *pm = &c0.cyl[cp.off[j]], *mot = &cp.mot[cp.off[j]];
        for (int i = 0; i <= 20010; i++) {
            const double psi = -M_PI + 4 * M_PI * (i + 0.37) / 20011.0;
            double s, b, x;
            slider_kin(g, psi, &s, NULL, NULL);
            gas_cyl_parts(&gc, psi, vc + A * s, 0, &b, &x);
            const double want = b + 0.7 * x, got = slider_pcurve_at(pc, psi);
            worst = fmax(worst, fabs(got - want));
            peak = fmax(peak, want);
        }
        /* load fraction 0 is the motored curve, to the bit */
        assert_int_equal(pm->n, mot->n);
        assert_memory_equal(pm->p, mot->p, (size_t)pm->n * sizeof pm->p[0]);
        /* the exhaust-to-intake step at 360° after firing TDC is kept: p_exh just before, p_in after */
        assert_close(slider_pcurve_at(pc, 2 * M_PI - 1e-6), 110000.0, 0, 1e-3);
        assert_close(slider_pcurve_at(pc, 2 * M_PI + 1e-6), 101325.0, 0, 1e-3);
    }
    print_message("boxer: largest |sampled - direct| %.1f Pa, peak %.4g MPa\n", worst, peak / 1e6);
    assert_true(worst < 100.0);
    assert_true(peak > 3e6);
    engine2_case_pressure_clear(&cp);
    engine2_case_pressure_clear(&c0);
    engine2_doc_free(e);
}

/* The Saito-450 row on a lumped line against engine/1's gas model (saito450.yaml, the same
 * values).  The master cylinder fires at the same angle in both and both measure its volume from
 * its TDC with V_c from its stroke: its pressure agrees to the sampling error (measured 13.6 Pa
 * of 4.17 MPa, 3.3e-6; asserted 1e-5) — engine/1 differentiates by Eq. 4 with a 0.0351° step
 * (fd4), engine/2 analytically, which enters E′ only.  The articulated cylinders differ by the
 * firing rule: engine/1 fires them at their nominal TDC (k·240°, the crank pin on the cylinder
 * axis), engine/2 at their kinematic TDC, 5.73° later (cylinder 2) and earlier (cylinder 3): the
 * mean gas torque differs by 1.0 % (3.0781 against 3.1099 N m) and the 1.5-order amplitude by
 * 0.6 % (8.7488 against 8.8036 N m), measured; asserted 1.5 % and 1 %.  That difference is the
 * firing rule's, not the law's or the sampling's. */
static void test_saito_row(void **state)
{
    (void)state;
    char *p = tvt_write_file(tmp, "saito-line.yaml", SAITO_LINE);
    engine2_doc *e = load_ok(p);
    engine_doc *d1 = NULL;
    tv_err err = {0};
    if (engine_doc_load(&d1, SAITO1, &err)) print_error("%s\n", err.msg);
    assert_non_null(d1);
    eng_model *m = NULL;
    if (eng_new(&m, &d1->eng, &err)) print_error("%s\n", err.msg);
    assert_non_null(m);
    /* engine/1: pressures of the three cylinders and the torque series at throttle 1 */
    enum { N = 4096 };
    double *p1 = malloc(N * sizeof *p1);
    assert_int_equal(gas_sample(&m->gas, 0, 1.0, N, NULL, NULL, p1, NULL, NULL, &err), 0);
    fourier *qm = malloc(sizeof *qm), *qc = malloc(sizeof *qc);
    assert_int_equal(gas_torque_series(&m->gas, 0, qm, qc, &err), 0);
    /* engine/2 */
    e2_case_pressure cp;
    assert_int_equal(engine2_case_pressure(e, 6000, NAN, &cp, &err), 0);
    assert_close(cp.load, 1.0, 0, 0);
    const crank_throw *t = &e->thr[0].ct;
    assert_close(t->fire[0], 0.0, 0, 1e-12);
    double worst = 0, pk = 0;
    for (int i = 0; i < N; i++) {
        const double th = 4 * M_PI * i / N;
        worst = fmax(worst, fabs(slider_pcurve_at(&cp.cyl[0], th - t->fire[0]) - p1[i]));
        pk = fmax(pk, p1[i]);
    }
    print_message("saito master cylinder: largest |e2 - e1| %.1f Pa of %.4g MPa\n", worst, pk / 1e6);
    assert_true(worst < 1e-5 * pk);
    crank_series *S = malloc(sizeof *S);
    assert_int_equal(crank_throw_series_cyl(t, cp.cyl, 20, 4096, S, &err), 0);
    double T0 = 0;
    double complex X3 = 0;
    for (int c = 0; c < 3; c++) {
        T0 += S->gas0[c] - 101325.0 * S->cc0[c];
        X3 += (S->gas[c][4] - 101325.0 * S->cc[c][4]) + I * (S->gas[c][5] - 101325.0 * S->cc[c][5]);
    }
    const double T1 = qm->a0 + qc->a0, A1 = hypot(qm->a[3] + qc->a[3], qm->b[3] + qc->b[3]);
    print_message("saito mean gas torque: engine/2 %.5f N m, engine/1 %.5f N m; 1.5 order %.5f / %.5f N m\n",
                  T0, T1, cabs(X3), A1);
    assert_true(T1 > 0.5);
    assert_close(T0, T1, 0.015, 0);
    assert_close(cabs(X3), A1, 0.01, 0);
    free(S);
    free(p1);
    free(qm);
    free(qc);
    engine2_case_pressure_clear(&cp);
    eng_free(m);
    engine_doc_free(d1);
    engine2_doc_free(e);
    free(p);
}

/* Misfire = that cylinder's excess zero: the boxer's four cylinders are alike (the same geometry,
 * all at crank speed), so with cylinder 2 misfiring the mean gas torque is the all-firing one less
 * a quarter of the combustion part (all firing at L = 1 minus all at L = 0, the motored curve);
 * at L = 0 a misfire changes nothing.  To 1e-9 relative (the same sums in another order). */
static void test_misfire(void **state)
{
    (void)state;
    engine2_doc *e = load_ok(BOXER);
    line_spec ls = engine2_line_spec(e);
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    unsigned char all[E2_MAX_CYL], mis[E2_MAX_CYL];
    memset(all, 1, sizeof all);
    memset(mis, 1, sizeof mis);
    mis[1] = 0;
    double q1, q0, qm1, qm0;
    assert_int_equal(linesim_mean_gas(e, lm, 3000, 1.0, all, &q1, &err), 0);
    assert_int_equal(linesim_mean_gas(e, lm, 3000, 0.0, all, &q0, &err), 0);
    assert_int_equal(linesim_mean_gas(e, lm, 3000, 1.0, mis, &qm1, &err), 0);
    assert_int_equal(linesim_mean_gas(e, lm, 3000, 0.0, mis, &qm0, &err), 0);
    print_message("boxer mean gas torque: %.6f N m firing, %.6f motored, %.6f with cylinder 2 misfiring\n", q1, q0, qm1);
    assert_true(q1 > 10 * fabs(q0));
    assert_close(qm1, q1 - (q1 - q0) / 4, 1e-9, 0);
    assert_close(qm0, q0, 1e-9, 1e-12);
    line_free(lm);
    engine2_doc_free(e);
}

/* the example through the CLI: harmonic at part load and with a misfire, simulate at full load */
static void test_cli(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", BOXER, NULL), 0);
    assert_contains(out, "pressure: the parametric law");
    assert_contains(out, "cylinder 4: peak 5.051 MPa at full load");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", BOXER, "--rpm", "3000:3200:100", "--pitch", "66",
                                    "--load-fraction", "0.5", "--misfire", "2", NULL), 0);
    assert_contains(out, "the parametric pressure law on each cylinder's volume");
    assert_contains(out, "the law's motored curve");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", BOXER, "--rpm", "3000:3100:100", "--pitch",
                                    "66", "--load-fraction", "1.5", NULL), 2);
    assert_contains(er, "from 0 (motored) to 1 (full) (got 1.5)");
    free(out), free(er);
}

static void fails(const char *name, const char *from, const char *to, const char *want_fmt, const char *needle)
{
    char *v = tvt_variant(BOXER, tmp, name, from, to);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", v, NULL), 2);
    char *w = g_strdup_printf(want_fmt, v, tvt_line_of(v, needle));
    assert_contains(er, w);
    g_free(w);
    free(out), free(er), free(v);
}

static void test_errors(void **state)
{
    (void)state;
    fails("two.yaml", "cycle: !assumption four-stroke", "cycle: !assumption two-stroke",
          "%s:%d:8: pressure.law: the parametric law is a four-stroke cycle", "law: parametric");
    fails("nocr.yaml", "  compression_ratio: !assumption 8.5\n", "",
          "%s:%d:3: pressure.compression_ratio: missing required key", "law: parametric");
    fails("mixed.yaml", "  law: parametric\n", "  law: parametric\n  curve: x.csv\n",
          "%s:%d:10: pressure: law: parametric is the pressure of every cylinder", "curve: x.csv");
    fails("peak.yaml", "peak_rise_full_pa: !assumption 3.5e6", "peak_rise_full_pa: !assumption 1.0e5",
          "%s:%d:3: pressure: gas law: peak_rise_full (1e+05 Pa) is below the expansion excess", "law: parametric");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slider_curve),
        cmocka_unit_test(test_saito_row),
        cmocka_unit_test(test_misfire),
        cmocka_unit_test(test_cli),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
