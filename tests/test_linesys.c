/* The time-domain shaft line (models/linesys.h, linerun.h, pipeline/linesim.h; issue 14) against
 * things that cannot lie: the Woodbury M(θ)⁻¹ against a direct LU solve, the conservation of energy
 * of the undamped, unloaded line with varying throw inertia, the rigid model of a geared line against
 * the closed-form spin-up of one inertia under a constant torque and a quadratic load, and the
 * in-line six's steady vibratory torque against the frequency-domain solution (harm2.h) of the same
 * linear model away from the major criticals. */
#include "tv_test.h"

#include "engine2_cfg.h"
#include "harm2.h"
#include "integ.h"
#include "linerun.h"
#include "linesim.h"
#include "linesys.h"

#include <glib.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/inline6-diesel.yaml"
#define RPM (30.0 / M_PI)

static engine2_doc *load_ref(void)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    int rc = engine2_doc_load(&e, REF, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    return e;
}

/* M(φ)⁻¹ b by Woodbury equals GSL's LU solve of the assembled M(φ) to 1e-12, at high-entropy
 * angles (every throw at a different phase) and right-hand sides */
static void test_woodbury(void **state)
{
    (void)state;
    engine2_doc *e = load_ref();
    linesim_spec sp;
    linesim_spec_default(&sp, e);
    sp.rpm = 1873.5;
    linesim_model m;
    tv_err err = {0};
    assert_int_equal(linesim_build(e, &sp, &m, &err), 0);
    linesys *s = m.sys;
    const int n = s->n;
    assert_int_equal(s->nu, 6); /* rank: the six throw nodes */
    double phi[LINE_MAX_NODES], b[LINE_MAX_NODES], x[LINE_MAX_NODES], M[81];
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_permutation *p = gsl_permutation_alloc((size_t)n);
    gsl_vector *bv = gsl_vector_alloc((size_t)n), *xv = gsl_vector_alloc((size_t)n);
    for (int trial = 0; trial < 7; trial++) {
        for (int j = 0; j < n; j++) {
            phi[j] = 0.731 * trial + 1.3717 * j * j + 0.0421 * trial * j;
            b[j] = sin(2.385 * j + trial) * 1000 + 17.3 * trial;
        }
        linesys_minv_apply(s, phi, b, x);
        linesys_mass(s, phi, M);
        double dmax = 0;
        for (int i = 0; i < n; i++) {
            gsl_vector_set(bv, (size_t)i, b[i]);
            for (int j = 0; j < n; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, M[i * n + j]);
            dmax = fmax(dmax, fabs(M[i * n + i] - m.lm->M[i * n + i]));
        }
        assert_true(dmax > 1e-3); /* the inertia did vary at these angles */
        int sg;
        gsl_linalg_LU_decomp(A, p, &sg);
        gsl_linalg_LU_solve(A, p, bv, xv);
        double xn = 0;
        for (int i = 0; i < n; i++) xn = fmax(xn, fabs(gsl_vector_get(xv, (size_t)i)));
        for (int i = 0; i < n; i++) assert_close(x[i], gsl_vector_get(xv, (size_t)i), 0, 1e-12 * xn);
    }
    gsl_matrix_free(A);
    gsl_permutation_free(p);
    gsl_vector_free(bv);
    gsl_vector_free(xv);
    linesim_model_free(&m);
    engine2_doc_free(e);
}

/* No damping, no gas, no load: E = ½ φ̇ᵀM(φ)φ̇ + ½ w̃ᵀK w̃ is constant although every throw's inertia
 * varies (the ½ I′ φ̇² term is what makes it so); relative drift < 1e-8 over 20 revolutions */
static void test_energy(void **state)
{
    (void)state;
    engine2_doc *e = load_ref();
    line_spec ls = engine2_line_spec(e);
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    linesys_throw thr[6];
    for (int k = 0; k < e->nthrow; k++)
        thr[k] = (linesys_throw){.node = e->thr[k].node, .ct = e->thr[k].ct,
                                 .i_ref = e->thr[k].ct.i_rot + e->thr[k].ct.mean_var};
    linesys_spec sp = {.kind = LINESYS_FULL, .line = lm, .nthrow = e->nthrow, .thr = thr,
                       .inertia_torque = 1};
    linesys *s = NULL;
    assert_int_equal(linesys_new(&s, &sp, &err), 0);
    double y[18], sc[18], tw[9], sp0[9];
    const double w = 157.3;
    /* a gentle start (a small twist in a smooth shape): the line's own 3 kHz mode is not rung hard,
     * so that the steps are set by the tolerance on the motion the throws drive */
    for (int j = 0; j < 9; j++) tw[j] = 2.1e-6 * j, sp0[j] = w + 0.013 * j;
    linesys_pack(s, 0.3, w, tw, sp0, y);
    const double E0 = linesys_energy(s, y);
    /* the throws' inertia changes the kinetic energy's share in a revolution: the check has teeth */
    linesys_state_scales(s, w, sc);
    integ *g = NULL;
    const integ_ode ode = {.ny = s->ny, .rhs = linesys_rhs, .params = s};
    const double rt = 1e-8;
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_ERK, 0, y, rt, sc, 0, &err), 0);
    const double T = 2 * M_PI / w;
    double emax = 0;
    for (int k = 1; k <= 20; k++) {
        assert_int_equal(integ_advance(g, k * T, y, &err), 0);
        emax = fmax(emax, fabs(linesys_energy(s, y) - E0) / E0);
    }
    assert_between(y[0], 20 * 2 * M_PI * 0.98, 20 * 2 * M_PI * 1.02);
    integ_stats st;
    integ_get_stats(g, &st);
    printf("energy drift %.3g over 20 revolutions, %ld steps, %ld rhs\n", emax, st.steps, s->nrhs);
    assert_between(emax, 0, 1e-8);
    /* the same without the inertia torque is not conservative: the check can fail */
    s->inertia_torque = 0;
    linesys_pack(s, 0.3, w, tw, sp0, y);
    integ_free(g);
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_ERK, 0, y, 1e-12, sc, 0, &err), 0);
    double emax2 = 0;
    for (int k = 1; k <= 3; k++) {
        assert_int_equal(integ_advance(g, k * T * 0.37, y, &err), 0);
        emax2 = fmax(emax2, fabs(linesys_energy(s, y) - E0) / E0);
    }
    assert_true(emax2 > 1e-4);
    integ_free(g);
    linesys_free(s);
    line_free(lm);
    engine2_doc_free(e);
}

/* Rigid model of a geared line: engine 0.0873 — shaft — gearbox 0.0214 —(gear 0.4)— propeller
 * 1.9317 at 0.4× speed.  Referred inertia I = 0.0873 + 0.0214 + 0.4²·1.9317; a constant torque T at
 * the engine and Q = a ω_p² at the propeller (ω_p = 0.4 ω):  I ω̇ = T − 0.4 a (0.4 ω)², from rest
 *   ω(t) = ω∞ tanh(t √(T a r³) / I),  ω∞ = √(T / (a r³)). */
static void test_rigid_geared(void **state)
{
    (void)state;
    line_node nd[3] = {{.name = "engine", .inertia = 0.0873},
                       {.name = "gearbox", .inertia = 0.0214},
                       {.name = "propeller", .inertia = 1.9317}};
    line_elem el[2] = {{.name = "shaft", .kind = LINE_SHAFT, .a = 0, .b = 1, .k = 2.385e5},
                       {.name = "gear", .kind = LINE_GEAR, .a = 1, .b = 2, .ratio = 0.4}};
    line_spec ls = {.nnode = 3, .nelem = 2, .node = nd, .elem = el, .ref = 0};
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    const double T = 731.5, a = 0.1377, r = 0.4, I = 0.0873 + 0.0214 + r * r * 1.9317;
    linesys_spec sp = {.kind = LINESYS_RIGID, .line = lm, .law = LINESYS_LOAD_QUADRATIC,
                       .load_node = 2, .load_coef = a, .viscous = 1};
    linesys *s = NULL;
    assert_int_equal(linesys_new(&s, &sp, &err), 0);
    assert_int_equal(linesys_set_torque(s, 0, T, &err), 0);
    assert_close(s->m_total, I, 1e-14, 0);
    double y[2] = {0, 0}, sc[2] = {1, 100};
    integ *g = NULL;
    const integ_ode ode = {.ny = 2, .rhs = linesys_rhs, .params = s};
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_AUTO, 0, y, 1e-11, sc, 0, &err), 0);
    const double winf = sqrt(T / (a * r * r * r)), rate = sqrt(T * a * r * r * r) / I;
    for (int k = 1; k <= 6; k++) {
        double t = 0.0371 * k * k;
        assert_int_equal(integ_advance(g, t, y, &err), 0);
        assert_close(y[1], winf * tanh(rate * t), 1e-8, 0);
        assert_close(y[0], winf / rate * log(cosh(rate * t)), 1e-8, 0);
        /* the shaft transmits what the engine's torque does not spend on the engine's inertia */
        const double wdot = (T - a * r * r * r * y[1] * y[1]) / I;
        assert_close(linesys_rigid_elem_torque(s, 0, y), T - 0.0873 * wdot, 1e-12, 0);
        assert_true(isnan(linesys_rigid_elem_torque(s, 1, y))); /* a gear has no torque of its own */
    }
    integ_free(g);
    linesys_free(s);
    line_free(lm);
}

/* The in-line six at speeds at least 5 % from the major criticals of the fundamental (orders 6 and
 * 9: 2165.8 and 1443.9 rev/min): with constant inertia the time-domain vibratory torque of every
 * shaft element agrees with harm2 within 3 %.  Like for like: in both the loss factor is replaced by
 * its viscous equivalent c = η k/ω₁ (harm2 given c and η = 0), the load's linearisation dQ/dω =
 * 2aω̄ is a damper to ground at the flywheel in harm2, and harm2 takes the orders up to 48 (the
 * time domain has them all). */
/* half peak-to-peak of Σ_m amp_m cos(m θ' + phase_m) over a cycle (θ' = ν θ), 16384 points */
static double band_limited(const linerun_elem *x, int nh)
{
    double hi = -INFINITY, lo = INFINITY;
    for (int q = 0; q < 16384; q++) {
        const double a = 2 * M_PI * q / 16384;
        double v = 0;
        for (int m = 0; m < nh; m++) v += x->amp[m] * cos((m + 1) * a + x->phase[m] * M_PI / 180);
        hi = fmax(hi, v), lo = fmin(lo, v);
    }
    return 0.5 * (hi - lo);
}

static const double cmp_rpm[4] = {1700, 1850, 2300, 2450};

static void test_vs_harmonic(void **state)
{
    (void)state;
    engine2_doc *e = load_ref();
    tv_err err = {0};
    double worst = 0;
    for (int i = 0; i < 4; i++) {
        linesim_spec sp;
        linesim_spec_default(&sp, e);
        sp.rpm = cmp_rpm[i];
        sp.const_inertia = 1;
        sp.run.rtol = 1e-6;
        sp.run.samples_per_cycle = 2048;
        sp.run.record_cycles = 2;
        sp.run.torque_tol = 3e-4;
        sp.run.max_harm = 128; /* orders ½ … 64: what harm2 can take (SLIDER_MAX_HARM) */
        linesim_out o;
        int rc = linesim_run(e, &sp, &o, &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        assert_int_equal(rc, 0);
        /* the frequency domain on the same model */
        engine2_doc h = *e;
        for (int k = 0; k < h.nelem; k++) {
            h.elem[k].c += h.elem[k].eta * h.elem[k].k / o.omega_ref;
            h.elem[k].eta = 0;
        }
        h.node[h.load_node].c_ground += 2 * o.load_coef * sp.rpm / RPM;
        h.max_order = 64;
        harm2_spec hs = {.rpm_from = sp.rpm, .rpm_to = sp.rpm, .rpm_step = 1, .max_order = 64};
        harm2_out ho;
        assert_int_equal(harm2_run(&h, &hs, &ho, &err), 0);
        for (int s = 0; s < e->nsec; s++) {
            const linerun_elem *x = &o.res.elem[e->sec[s]];
            double td = band_limited(x, o.res.nharm), fd = ho.sec[s].torque_alt[0];
            printf("  %6.0f rev/min  %-24s time %9.2f (all orders %9.2f)  harmonic %9.2f N m  "
                   "(%+.2f %%)\n", sp.rpm, e->elem[e->sec[s]].name, td, x->vib, fd,
                   100 * (td / fd - 1));
            worst = fmax(worst, fabs(td / fd - 1));
        }
        harm2_out_clear(&ho);
        printf("  %6.0f rev/min: %d settle cycles, %ld steps, %.2f s CPU\n", sp.rpm,
               o.res.settle_cycles, o.res.stats.steps, o.cpu_s);
        linesim_out_clear(&o);
    }
    assert_between(worst, 0, 0.03);
    engine2_doc_free(e);
}

/* The order-6 resonance of the fundamental (crossing at 2165.8 rev/min): the speed of the peak of
 * the order-6 torque between cylinder 6 and the flywheel, from a parabola through the time-domain
 * amplitudes at 2140, 2165 and 2190 rev/min (constant inertia, the same like-for-like model as
 * above), agrees with harm2's refined critical within 1 % */
static void test_resonance(void **state)
{
    (void)state;
    engine2_doc *e = load_ref();
    tv_err err = {0};
    const int el = engine2_elem_index(e, "cylinder 6 - flywheel");
    int sec = -1;
    for (int s = 0; s < e->nsec; s++)
        if (e->sec[s] == el) sec = s;
    assert_true(sec >= 0);
    const double x[3] = {2140, 2165, 2190};
    double amp[3], coef = 0, omega_ref = 0;
    for (int i = 0; i < 3; i++) {
        linesim_spec sp;
        linesim_spec_default(&sp, e);
        sp.rpm = x[i];
        sp.const_inertia = 1;
        sp.run.rtol = 1e-6;
        sp.run.samples_per_cycle = 2048;
        sp.run.record_cycles = 2;
        sp.run.torque_tol = 3e-4;
        linesim_out o;
        assert_int_equal(linesim_run(e, &sp, &o, &err), 0);
        amp[i] = o.res.elem[el].amp[11]; /* harmonic 12 of ν = ½: order 6 */
        if (i == 1) coef = o.load_coef, omega_ref = o.omega_ref;
        linesim_out_clear(&o);
    }
    /* the vertex of the parabola through the three points */
    const double h = x[1] - x[0];
    const double peak_td = x[1] + 0.5 * h * (amp[0] - amp[2]) / (amp[0] - 2 * amp[1] + amp[2]);
    engine2_doc hd = *e;
    for (int k = 0; k < hd.nelem; k++) {
        hd.elem[k].c += hd.elem[k].eta * hd.elem[k].k / omega_ref;
        hd.elem[k].eta = 0;
    }
    hd.node[hd.load_node].c_ground += 2 * coef * 2165 / RPM;
    harm2_spec hs = {.rpm_from = 2100, .rpm_to = 2230, .rpm_step = 10, .max_order = 12};
    harm2_out ho;
    assert_int_equal(harm2_run(&hd, &hs, &ho, &err), 0);
    double peak_fd = NAN;
    for (int c = 0; c < ho.sec[sec].ncrit; c++)
        if (ho.sec[sec].crit[c].order == 6 && fabs(ho.sec[sec].crit[c].mode_hz - ho.f_hz[0]) < 1e-9)
            peak_fd = ho.sec[sec].crit[c].rpm_peak;
    printf("  order-6 peak: time domain %.1f rev/min (amplitudes %.1f %.1f %.1f N m), harmonic "
           "%.1f rev/min\n", peak_td, amp[0], amp[1], amp[2], peak_fd);
    assert_true(amp[1] > amp[0] && amp[1] > amp[2]); /* the three points bracket the peak */
    assert_close(peak_td, peak_fd, 0.01, 0);
    harm2_out_clear(&ho);
    engine2_doc_free(e);
}

/* simulate on the engine/2 file: text names the damping model and the load; --json carries them;
 * run still refuses; a file without load: is refused with the key to add */
static void test_cli(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1700", "--model", "rigid", NULL), 0);
    assert_contains(out, "eta k / w_ref");
    assert_contains(out, "quadratic balance at flywheel");
    assert_contains(out, "rigid model: what each element transmits");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1700", "--model", "rigid", "--json", NULL), 0);
    assert_contains(out, "\"loss_factor_model\": \"viscous c = eta k / omega_ref\"");
    assert_contains(out, "\"set_by\": \"mean load balances the mean gas torque at rpm_requested\"");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "1700", "--model", "flexible", NULL), 2);
    assert_contains(er, "rigid or full");
    free(out);
    free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", REF, "--rpm", "900", NULL), 2);
    assert_contains(er, "peak");
    free(out);
    free(er);
}

/* The load: entry's errors at file:line:column with the key path, exit 2; a file without load:
 * is refused by simulate with the key to add; the linear law's closed form (rigid, from rest):
 * I ω̇ = T − r·c·(r ω)  →  ω(t) = T/(c r²) (1 − exp(−c r² t / I)) */
static void test_load_entry(void **state)
{
    (void)state;
    char *tmp = tvt_tmpdir("linesys");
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
    const int line = tvt_line_of(REF, "load: !assumption");
    char *bad = tvt_variant(REF, tmp, "bad.yaml", "law: quadratic}", "law: cubic}");
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", bad, "--rpm", "2000", NULL), 2);
    char *want = g_strdup_printf("bad.yaml:%d:41: load.law: must be one of quadratic, linear (got 'cubic')", line);
    assert_contains(er, want);
    g_free(want);
    free(out), free(er);
    char *none = tvt_variant(REF, tmp, "none.yaml", "load: !assumption {node: flywheel, law: quadratic}", "");
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", none, "--rpm", "2000", NULL), 2);
    assert_contains(er, "no load: or loads: entry");
    free(out), free(er);
    /* harmonic does not need it */
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", none, "--rpm", "2000:2000:25", NULL), 0);
    free(out), free(er);
    free(bad), free(none);
    g_free(dir);
    tvt_rmtree(tmp);
    free(tmp);

    line_node nd[2] = {{.name = "engine", .inertia = 0.1873}, {.name = "brake", .inertia = 0.6214}};
    line_elem el[1] = {{.name = "gear", .kind = LINE_GEAR, .a = 0, .b = 1, .ratio = 2.35}};
    line_spec ls = {.nnode = 2, .nelem = 1, .node = nd, .elem = el, .ref = 0};
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    const double T = 93.7, c = 0.0421, r = 2.35, I = 0.1873 + r * r * 0.6214;
    linesys_spec sp = {.kind = LINESYS_RIGID, .line = lm, .law = LINESYS_LOAD_LINEAR,
                       .load_node = 1, .load_coef = c, .viscous = 1};
    linesys *s = NULL;
    assert_int_equal(linesys_new(&s, &sp, &err), 0);
    assert_int_equal(linesys_set_torque(s, 0, T, &err), 0);
    double y[2] = {0, 0}, sc[2] = {1, 100};
    integ *g = NULL;
    const integ_ode ode = {.ny = 2, .rhs = linesys_rhs, .params = s};
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_AUTO, 0, y, 1e-11, sc, 0, &err), 0);
    for (int k = 1; k <= 5; k++) {
        double t = 1.37 * k;
        assert_int_equal(integ_advance(g, t, y, &err), 0);
        assert_close(y[1], T / (c * r * r) * (1 - exp(-c * r * r * t / I)), 1e-8, 0);
    }
    integ_free(g);
    linesys_free(s);
    line_free(lm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_woodbury),     cmocka_unit_test(test_energy),
        cmocka_unit_test(test_rigid_geared), cmocka_unit_test(test_vs_harmonic),
        cmocka_unit_test(test_resonance),
        cmocka_unit_test(test_cli),          cmocka_unit_test(test_load_entry),
    };
    const char *only = getenv("TEST_FILTER");
    if (only) cmocka_set_test_filter(only);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
