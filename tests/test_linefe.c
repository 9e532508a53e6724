/* The stepped finite-element shaft inside the general shaft line (models/line.h LINE_FESHAFT,
 * models/linefe.c, issue 14): Craig–Bampton with every mode against the full FE line, the Saito
 * shaft in a general line against engine/1's free vibration, a uniform shaft against the lumped
 * closed form (its inertia → 0) and the exact continuous shaft (the tan-form frequency equation,
 * solved here), the segment-end torques against G J θ′. */
#include "tv_test.h"

#include "engine.h"
#include "engine2_cfg.h"
#include "engine2_out.h"
#include "engine_cfg.h"
#include "linesim.h"
#include "harm2.h"
#include "harmonic.h"
#include "line.h"
#include "modes.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_roots.h>
#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static line_node node(const char *name, double inertia)
{
    line_node n = {.inertia = inertia};
    snprintf(n.name, sizeof n.name, "%s", name);
    return n;
}

static line_elem fe_elem(const char *name, int a, int b, int nseg, const fe_segment *seg,
                         const double *radius, double G, int retained)
{
    line_elem e = {.kind = LINE_FESHAFT, .a = a, .b = b, .ratio = 1, .nseg = nseg, .G = G,
                   .retained = retained};
    snprintf(e.name, sizeof e.name, "%s", name);
    for (int s = 0; s < nseg; s++) e.seg[s] = seg[s], e.radius[s] = radius[s];
    return e;
}

static line_model *build(int nn, const line_node *n, int ne, const line_elem *e, int full)
{
    line_spec s = {.nnode = nn, .nelem = ne, .node = n, .elem = e, .ref = 0, .fe_full = full};
    line_model *m = NULL;
    tv_err err = {0};
    int rc = line_new(&m, &s, &err);
    if (rc) fprintf(stderr, "line_new: %s\n", err.msg);
    assert_int_equal(rc, 0);
    return m;
}

/* a two-step steel shaft with the paper's radii */
static const double G_STEEL = 80e9;
static void two_step(fe_segment *seg, double *R)
{
    R[0] = 10e-3, R[1] = 6e-3;
    const double L[2] = {0.030, 0.045};
    for (int s = 0; s < 2; s++) {
        const double J = M_PI * pow(R[s], 4) / 2;
        seg[s] = (fe_segment){.length = L[s], .gj = G_STEEL * J, .rhoj = 7850 * J, .nelem = 3};
    }
}

/* (a) Craig–Bampton keeping every fixed-interface mode is a change of basis: the natural
 * frequencies and a damped harmonic response at the nodes and the torque sections equal the full
 * FE line's to 1e-9 (relative; measured 1.8e-11 on the frequencies) */
static void test_cb_all_modes_equals_full(void **state)
{
    (void)state;
    fe_segment seg[2];
    double R[2];
    two_step(seg, R);
    line_node n[3] = {node("crank", 6.0e-5), node("prop", 3.4e-3), node("accessory", 2e-5)};
    const int nint = 4 * (seg[0].nelem + seg[1].nelem); /* internal DOFs */
    line_elem e[2] = {fe_elem("shaft", 0, 1, 2, seg, R, G_STEEL, nint),
                      fe_elem("quill", 0, 2, 1, seg, R, G_STEEL, 2 * 4)};
    e[1].seg[0].nelem = 2, e[1].eta = 0.02;
    line_model *full = build(3, n, 2, e, 1), *red = build(3, n, 2, e, 0);
    assert_int_equal(full->n, 3 + nint + 4 * 2);
    assert_int_equal(red->n, full->n); /* every mode kept: the same size */
    const int nm = 6;
    double ff[6], fr[6];
    tv_err err = {0};
    assert_int_equal(line_modes(full, nm, ff, NULL, &err), 0);
    assert_int_equal(line_modes(red, nm, fr, NULL, &err), 0);
    double worst = 0;
    for (int q = 0; q < nm; q++) {
        assert_close(fr[q], ff[q], 1e-9, 0);
        worst = fmax(worst, fabs(fr[q] / ff[q] - 1));
    }
    print_message("    CB with every mode vs full: largest relative frequency difference %.2g\n", worst);
    /* a harmonic response: a unit torque at the crank at 0.7 × the fundamental */
    const double om = 0.7 * 2 * M_PI * ff[0];
    double F[2 * 64] = {0}, xf[2 * 64], xr[2 * 64];
    assert_true(full->n <= 64);
    F[2 * full->dof[0]] = 1.0;
    harm_work *w = NULL;
    assert_int_equal(harm_work_new(&w, full->n, 1, 0, &err), 0);
    harm_system sf = {.n = full->n, .M = full->M, .K = full->K, .C = full->C, .D = full->D};
    harm_system sr = {.n = red->n, .M = red->M, .K = red->K, .C = red->C, .D = red->D};
    assert_int_equal(harm_solve(w, &sf, om, F, xf, &err), 0);
    assert_int_equal(harm_solve(w, &sr, om, F, xr, &err), 0);
    for (int i = 0; i < 3; i++) {
        const int d = full->dof[i];
        assert_close(harm_abs(&xr[2 * d]), harm_abs(&xf[2 * d]), 1e-9, 0);
        assert_close(xr[2 * d], xf[2 * d], 1e-9, 1e-9 * harm_abs(&xf[2 * d]));
    }
    assert_int_equal(full->nsec, red->nsec);
    assert_int_equal(full->nsec, 2 * 2 + 2 * 1);
    for (int s = 0; s < full->nsec; s++) {
        double Tf[2], Tr[2];
        assert_int_equal(line_section_torque(full, s, om, xf, Tf, &err), 0);
        assert_int_equal(line_section_torque(red, s, om, xr, Tr, &err), 0);
        assert_close(harm_abs(Tr), harm_abs(Tf), 1e-9, 0);
    }
    harm_work_free(w);
    line_free(full);
    line_free(red);
}

/* (b) the Saito shaft (engine/1's saito450.yaml, its segments, radii and shear modulus) in a
 * general line — the crank node at the engine's mean inertia, the propeller's inertia, and a
 * damper between them that no undamped mode sees — has engine/1's natural frequencies at mean
 * inertia (modes_frozen, the f_at_mean_inertia of `tvcert modes --json`) to 1e-9 relative, in
 * the full model and in the reduced one with every fixed-interface mode; with the paper's one
 * retained mode the fundamental is within 1e-4 */
static void test_saito_shaft_in_general_line(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, "cases/engines/saito450.yaml", &err), 0);
    eng_model *em = NULL;
    assert_int_equal(eng_new(&em, &ed->eng, &err), 0);
    const tv_engine *p = &em->par;
    const int nm = 3;
    double f1[3];
    modes_ws *w = NULL;
    assert_int_equal(modes_ws_new(&w, em->shaft->ndof, &err), 0);
    assert_int_equal(modes_frozen(w, em->shaft, em->i_mean, p->prop_inertia, nm, f1, NULL, &err), 0);
    modes_ws_free(w);
    line_node n[2] = {node("crank", em->i_mean), node("propeller", p->prop_inertia)};
    line_elem e[2];
    e[0] = fe_elem("crankshaft", 0, 1, p->nseg, p->seg, p->seg_radius, p->shear_modulus, 1);
    e[1] = (line_elem){.kind = LINE_DAMPER, .a = 0, .b = 1, .c = 1e-3, .ratio = 1};
    snprintf(e[1].name, sizeof e[1].name, "damper");
    line_model *full = build(2, n, 2, e, 1);
    e[0].retained = 4 * em->shaft->nelem;
    line_model *all = build(2, n, 2, e, 0);
    e[0].retained = 1;
    line_model *one = build(2, n, 2, e, 0);
    double ff[3], fa[3], fo[1];
    assert_int_equal(line_modes(full, nm, ff, NULL, &err), 0);
    assert_int_equal(line_modes(all, nm, fa, NULL, &err), 0);
    assert_int_equal(line_modes(one, 1, fo, NULL, &err), 0);
    for (int q = 0; q < nm; q++) {
        assert_close(ff[q], f1[q], 1e-9, 0);
        assert_close(fa[q], f1[q], 1e-9, 0);
    }
    assert_close(fo[0], f1[0], 1e-4, 0);
    line_free(full);
    line_free(all);
    line_free(one);
    eng_free(em);
    engine_doc_free(ed);
}

/* (b) through a file: saito450-e2.yaml's crankshaft element copied into a general-line engine/2
 * file (written here: the crank node's inertia the engine's mean at 17 digits, the propeller's,
 * one tiny in-line throw whose mean reciprocating inertia is inside the node's, a damper so that
 * it is not the paper's form) gives engine/1's natural frequencies at mean inertia to 1e-9 relative */
static void test_saito_general_file(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, "cases/engines/saito450.yaml", &err), 0);
    eng_model *em = NULL;
    assert_int_equal(eng_new(&em, &ed->eng, &err), 0);
    double f1[3];
    modes_ws *w = NULL;
    assert_int_equal(modes_ws_new(&w, em->shaft->ndof, &err), 0);
    assert_int_equal(modes_frozen(w, em->shaft, em->i_mean, em->par.prop_inertia, 3, f1, NULL, &err), 0);
    modes_ws_free(w);
    /* the crankshaft element of the paper's-form file, as it stands there */
    char *paper = tvt_read_file("cases/engines/saito450-e2.yaml");
    const char *a = strstr(paper, "    - name: crankshaft\n"), *b = strstr(paper, "\nthrows:");
    assert_non_null(a);
    assert_non_null(b);
    char *cwd = g_get_current_dir();
    GString *g = g_string_new("tvcert: engine/2\nname: Saito shaft in a general line (test)\n"
                              "revision: t\nreference: none\ncycle: four-stroke\nshaft_line:\n"
                              "  reference_node: crank\n  nodes:\n");
    g_string_append_printf(g, "    - {name: crank, inertia_kg_m2: %.17g}\n", em->i_mean);
    g_string_append_printf(g, "    - {name: propeller, inertia_kg_m2: %.17g}\n", em->par.prop_inertia);
    g_string_append(g, "  elements:\n");
    g_string_append_len(g, a, b - a);
    g_string_append(g, "\n    - {name: rig damper, kind: damper, from: crank, to: propeller, "
                       "damping_nm_s_per_rad: 1.0e-6}\n"
                       "cranktrain: {bore_mm: 30.5, crank_radius_mm: 2.0, rod_length_mm: 57.0, "
                       "pin_offset_mm: 0.0, reciprocating_mass_kg: 1.0e-3}\n"
                       "throws:\n  - {node: crank, firing_angle_deg: 0}\nfiring_order: [1]\n"
                       "excitation: {max_order: 6}\n");
    g_string_append_printf(g, "pressure:\n  curve: %s/cases/engines/inline6-diesel/pressure-curve.csv\n"
                              "  firing_tdc_deg: 360.0\n"
                              "  peak_pressure: %s/cases/engines/inline6-diesel/peak-pressure.csv\n"
                              "  crankcase_pressure_pa: 101325.0\n",
                           cwd, cwd);
    char *dir = tvt_tmpdir("saitofe");
    char *p = tvt_write_file(dir, "saito-general.yaml", g->str);
    assert_int_equal(engine_file_is_paper_e2(p), 0);
    engine2_doc *e = NULL;
    int rc = engine2_doc_load(&e, p, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(e->elem[0].kind, LINE_FESHAFT);
    e2_modes m;
    assert_int_equal(e2_modes_compute(e, 8, 3, &m, &err), 0);
    for (int q = 0; q < 3; q++) assert_close(m.f_at_mean[q], f1[q], 1e-9, 0);
    print_message("    Saito shaft via a general-line file: f1 %.9g Hz (engine/1 %.9g Hz)\n",
                  m.f_at_mean[0], f1[0]);
    e2_modes_clear(&m);
    engine2_doc_free(e);
    free(p), free(dir);
    g_free(cwd);
    g_string_free(g, TRUE);
    free(paper);
    eng_free(em);
    engine_doc_free(ed);
}

/* the continuous shaft's frequency equation with end inertias μ₁ = I₁/J_s, μ₂ = I₂/J_s:
 * tan λ = λ(μ₁ + μ₂)/(λ² μ₁ μ₂ − 1),  λ = ωL/c, written without the poles */
typedef struct cont { double m1, m2; } cont;
static double cont_f(double lam, void *p)
{
    const cont *c = p;
    return (lam * lam * c->m1 * c->m2 - 1) * sin(lam) - lam * (c->m1 + c->m2) * cos(lam);
}

static double cont_lambda(double m1, double m2)
{
    cont c = {m1, m2};
    gsl_function F = {cont_f, &c};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &F, 1e-9, M_PI); /* f < 0 at 0+, > 0 at π: the first root between */
    double lo = 0, hi = 0;
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0, 1e-15) == GSL_SUCCESS) break;
    }
    double r = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    return r;
}

/* (c) a uniform shaft between two inertias: (i) as its own inertia J_s → 0 the fundamental tends
 * to the lumped f = √(k(I₁+I₂)/(I₁I₂))/2π, k = GJ/L, at first order: the relative change is
 * −(J_s/6)(I₁² − I₁I₂ + I₂²)/(I₁ I₂ (I₁ + I₂)) + O(J_s²) (Rayleigh's quotient with the lumped
 * mode's linear shape θ₁ = I₂, θ₂ = −I₁: its kinetic energy gains J_s(θ₁² + θ₁θ₂ + θ₂²)/3), checked to 2 % at J_s/I₁ = 1e-3 and
 * 1e-4, its ratio 10 between them to 1 % (measured −1.083e-4, −1.083e-5, ratio 9.998); (ii) with J_s comparable to the ends (μ = 0.5, 2)
 * the FE fundamental with 4 quintic elements equals the exact continuous frequency to 1e-9
 * relative and 1 element to 1e-6 (measured: 1e-13 with 4, 1.1e-10 with 1 at μ₁ = 0.5: the
 * quintic element's frequency error falls as a high power of h) */
static void test_uniform_shaft_limits(void **state)
{
    (void)state;
    const double L = 0.4, R = 0.02, J = M_PI * pow(R, 4) / 2, GJ = G_STEEL * J;
    const double I1 = 0.05, I2 = 0.2, k = GJ / L;
    const double f_lumped = sqrt(k * (I1 + I2) / (I1 * I2)) / (2 * M_PI);
    double rel[2];
    tv_err err = {0};
    for (int t = 0; t < 2; t++) {
        const double Js = I1 * (t ? 1e-4 : 1e-3);
        fe_segment seg = {.length = L, .gj = GJ, .rhoj = Js / L, .nelem = 2};
        line_node n[2] = {node("a", I1), node("b", I2)};
        line_elem e[1] = {fe_elem("shaft", 0, 1, 1, &seg, &R, G_STEEL, -1)};
        line_model *m = build(2, n, 1, e, 1);
        double f;
        assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
        rel[t] = f / f_lumped - 1;
        const double first = -(Js / 6) * (I1 * I1 - I1 * I2 + I2 * I2) / (I1 * I2 * (I1 + I2));
        assert_close(rel[t], first, 0.02, 0);
        line_free(m);
    }
    assert_close(rel[0] / rel[1], 10.0, 0.01, 0);
    print_message("    J_s/I1 = 1e-3: f/f_lumped - 1 = %.4g; 1e-4: %.4g (ratio %.4f: first order)\n",
                  rel[0], rel[1], rel[0] / rel[1]);
    for (int t = 0; t < 2; t++) {
        const double Js = t ? 2 * I1 : 0.5 * I1; /* μ₁ = 2, 0.5 */
        const double c = sqrt(GJ / (Js / L));
        const double f_exact = cont_lambda(I1 / Js, I2 / Js) * c / L / (2 * M_PI);
        for (int ne = 1; ne <= 4; ne += 3) {
            fe_segment seg = {.length = L, .gj = GJ, .rhoj = Js / L, .nelem = ne};
            line_node n[2] = {node("a", I1), node("b", I2)};
            line_elem e[1] = {fe_elem("shaft", 0, 1, 1, &seg, &R, G_STEEL, -1)};
            line_model *m = build(2, n, 1, e, 1);
            double f;
            assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
            assert_close(f, f_exact, ne == 4 ? 1e-9 : 1e-6, 0);
            print_message("    mu1 = %g, %d element(s): f %.12g Hz, continuous %.12g Hz (rel %.2g)\n",
                          I1 / Js, ne, f, f_exact, f / f_exact - 1);
            line_free(m);
        }
    }
}

/* the segment-end torques: a static twist (unit torque through the shaft) gives T = 1 N·m at
 * every section (to 1e-9), in the full and the reduced (1 mode) model — the constraint modes are
 * the exact static shapes; the twist is Σ L/(GJ); stress_per_nm = 2/(π R³) */
static void test_section_torques_static(void **state)
{
    (void)state;
    fe_segment seg[2];
    double R[2];
    two_step(seg, R);
    line_node n[2] = {node("a", 1e-4), node("b", 1e-3)};
    for (int full = 0; full < 2; full++) {
        line_elem e[1] = {fe_elem("shaft", 0, 1, 2, seg, R, G_STEEL, 1)};
        line_model *m = build(2, n, 1, e, full);
        /* static: K x = F, F = +1 N·m at a, node b held (its DOF removed): Cholesky on the rest */
        const int N = m->n, held = m->dof[1];
        double x[2 * 64] = {0};
        assert_true(N <= 64);
        gsl_matrix *A = gsl_matrix_alloc((size_t)N - 1, (size_t)N - 1);
        gsl_vector *b = gsl_vector_calloc((size_t)N - 1);
        for (int i = 0, ii = 0; i < N; i++) {
            if (i == held) continue;
            for (int j = 0, jj = 0; j < N; j++) {
                if (j == held) continue;
                gsl_matrix_set(A, (size_t)ii, (size_t)jj++, m->K[i * N + j]);
            }
            if (i == m->dof[0]) gsl_vector_set(b, (size_t)ii, 1.0);
            ii++;
        }
        assert_int_equal(gsl_linalg_cholesky_decomp1(A), 0);
        assert_int_equal(gsl_linalg_cholesky_svx(A, b), 0);
        for (int i = 0, ii = 0; i < N; i++)
            if (i != held) x[2 * i] = gsl_vector_get(b, (size_t)ii++);
        gsl_matrix_free(A);
        gsl_vector_free(b);
        tv_err err = {0};
        /* the twist is the series flexibility Σ L/GJ (exact for the FE: it is exact in statics) */
        assert_close(x[2 * m->dof[0]], 1.0 / m->elem[0].k, 1e-10, 0);
        assert_int_equal(m->nsec, 4);
        for (int c = 0; c < m->nsec; c++) {
            double T[2];
            assert_int_equal(line_section_torque(m, c, 0.0, x, T, &err), 0);
            assert_close(T[0], 1.0, 1e-9, 0);
            assert_close(m->sec[c].stress_per_nm, 2 / (M_PI * pow(R[m->sec[c].seg], 3)), 1e-14, 0);
        }
        /* the element's own torque is its first section's */
        double T0[2];
        assert_int_equal(line_elem_torque(m, 0, 0.0, x, T0, &err), 0);
        assert_close(T0[0], 1.0, 1e-9, 0);
        line_free(m);
    }
}

/* validation: too many retained modes, a zero-length segment, both naming the element */
static void test_validation(void **state)
{
    (void)state;
    fe_segment seg[2];
    double R[2];
    two_step(seg, R);
    line_node n[2] = {node("a", 1e-4), node("b", 1e-3)};
    line_elem e[1] = {fe_elem("crank", 0, 1, 2, seg, R, G_STEEL, 4 * 6 + 1)};
    line_spec s = {.nnode = 2, .nelem = 1, .node = n, .elem = e, .ref = 0};
    line_model *m = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&m, &s, &err), TV_EINPUT);
    assert_contains(err.msg, "crankshaft 'crank': 25 retained modes requested, the shaft has 24");
    err = (tv_err){0};
    e[0].retained = 1, e[0].seg[1].length = 0;
    assert_int_equal(line_new(&m, &s, &err), TV_EINPUT);
    assert_contains(err.msg, "crankshaft 'crank': crankshaft segment 2: length must be > 0");
    assert_null(m);
}

/* (d) a time-domain case (`simulate`) of a general line with a finite-element propeller shaft
 * (tests/data/radial5-fe.yaml: the five-cylinder radial example with its propeller shaft as a
 * two-step FE shaft of 2 elements, 8 internal DOF) at 2000 rev/min, near the 5th order × 163.7 Hz
 * resonance: the reduced model (Craig–Bampton, 2 fixed-interface modes: 7 DOF) and the full one
 * (every internal DOF: 13, integrated by BDF: linerun's choice for an unreduced FE shaft) give the same mean speed to 1e-6 and the same mean and vibratory torques
 * at every section to 1e-3 of the largest vibratory torque (measured: 5.7e-4, 2.6 of 4654 N·m —
 * the 2 retained modes' truncation in the recovered θ′ and the two integrators, ERK and BDF, at
 * rtol 1e-8; mean speed to 5e-9); the FE sections' mean torque equals the next
 * coupling's (nothing on the hub but its inertia) to 1e-3 */
static void run_case(engine2_doc *e, linesim_out *out)
{
    linesim_spec sp;
    linesim_spec_default(&sp, e);
    sp.rpm = 2000;
    sp.run.record_cycles = 2;
    tv_err err = {0};
    int rc = linesim_run(e, &sp, out, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_true(out->res.converged);
}

static void test_simulate_reduced_vs_full(void **state)
{
    (void)state;
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, "tests/data/radial5-fe.yaml", &err), 0);
    const int ie = engine2_elem_index(e, "propeller shaft");
    assert_true(ie >= 0);
    assert_int_equal(e->elem[ie].kind, LINE_FESHAFT);
    assert_int_equal(e->elem[ie].retained, 2);
    linesim_out *red = calloc(1, sizeof *red), *full = calloc(1, sizeof *full);
    run_case(e, red);
    e->elem[ie].retained = -1;
    run_case(e, full);
    assert_int_equal(red->dof, 5 + 2);
    assert_int_equal(full->dof, 5 + 8);
    assert_close(red->res.omega_mean, full->res.omega_mean, 1e-6, 0);
    assert_int_equal(red->nsec, full->nsec);
    assert_int_equal(red->nsec, 3 + 4); /* 3 lumped elements and the shaft's 4 segment ends */
    double vmax = 0;
    for (int s = 0; s < full->nsec; s++) vmax = fmax(vmax, full->res.elem[full->sec[s]].vib);
    int nfe = 0;
    for (int s = 0; s < full->nsec; s++) {
        const linerun_elem *a = &red->res.elem[red->sec[s]], *b = &full->res.elem[full->sec[s]];
        assert_close(a->vib, b->vib, 0, 1e-3 * vmax);
        assert_close(a->mean, b->mean, 0, 1e-3 * vmax);
        if (full->elem_kind[full->sec[s]] == LINE_FESHAFT) {
            nfe++;
            const int hub = engine2_elem_index(e, "hub - propeller");
            assert_close(b->mean, full->res.elem[hub].mean, 1e-3, 0);
            assert_true(b->vib > 1000); /* the resonance: kN·m, not a zero channel */
        }
    }
    assert_int_equal(nfe, 4);
    double dmax = 0;
    for (int s = 0; s < full->nsec; s++)
        dmax = fmax(dmax, fabs(red->res.elem[red->sec[s]].vib - full->res.elem[full->sec[s]].vib));
    print_message("    simulate reduced vs full: largest vibratory torque difference %.3g N m of %.1f N m "
                  "(%.2g); mean speed %.9g vs %.9g rad/s\n",
                  dmax, vmax, dmax / vmax, red->res.omega_mean, full->res.omega_mean);
    linesim_out_clear(red);
    linesim_out_clear(full);
    free(red), free(full);
    engine2_doc_free(e);
}

/* harmonic (harm2) of the same line: the shaft's four segment ends are sections with the stress
 * per torque 2/(π R³) of their segment's stiffness radius (35 and 30 mm, to 1e-12); in this
 * undamped-shaft line the torque along the shaft differs from the hub coupling's only by the
 * hub's and the shaft's own inertia (60 + ~3 g·m² against the 3.4 kg·m² propeller beyond), so
 * the peak torques agree to 3 %; the reduced and full models give them to 1e-3 */
static void test_harmonic_sections(void **state)
{
    (void)state;
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, "tests/data/radial5-fe.yaml", &err), 0);
    harm2_spec hs = {.rpm_from = 1800, .rpm_to = 2200, .rpm_step = 100};
    harm2_out *o[2] = {calloc(1, sizeof **o), calloc(1, sizeof **o)};
    const int ie = engine2_elem_index(e, "propeller shaft");
    for (int k = 0; k < 2; k++) {
        if (k) e->elem[ie].retained = -1;
        int rc = harm2_run(e, &hs, o[k], &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        assert_int_equal(rc, 0);
    }
    assert_int_equal(o[0]->nsec, 7);
    const double R[2] = {35e-3, 30e-3};
    double hub = 0;
    for (int s = 0; s < o[0]->nsec; s++)
        if (!strcmp(o[0]->sec[s].name, "hub - propeller")) hub = o[0]->sec[s].max_torque_nm;
    assert_true(hub > 1000);
    for (int s = 1; s <= 4; s++) {
        const harm2_section *a = &o[0]->sec[s], *b = &o[1]->sec[s];
        char want[64];
        snprintf(want, sizeof want, "propeller shaft seg %d %s", (s - 1) / 2 + 1, (s - 1) % 2 ? "end" : "start");
        assert_string_equal(a->name, want);
        assert_close(a->stress_per_nm, 2 / (M_PI * pow(R[(s - 1) / 2], 3)), 1e-12, 0);
        assert_close(a->max_torque_nm, hub, 0.03, 0);
        assert_close(a->max_torque_nm, b->max_torque_nm, 1e-3, 0);
    }
    for (int k = 0; k < 2; k++) {
        harm2_out_clear(o[k]);
        free(o[k]);
    }
    engine2_doc_free(e);
}

/* (e) bad input at file:line:column, exit 2: a zero-length segment, more retained modes than the
 * shaft's internal DOFs (2 elements: 8) */
static void bad(const char *from, const char *to, const char *key, const char *what)
{
    char *text = tvt_read_file("tests/data/radial5-fe.yaml");
    char *at = strstr(text, from);
    assert_non_null(at);
    int line = 1;
    for (const char *c = text; c < at; c++) line += *c == '\n';
    GString *g = g_string_new_len(text, at - text);
    g_string_append(g, to);
    g_string_append(g, at + strlen(from));
    /* beside the original: the pressure CSVs are found relative to the file */
    const char *p = "tests/data/radial5-fe-bad.yaml";
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(g->str, f);
    fclose(f);
    engine2_doc *e = NULL;
    tv_err err = {0};
    assert_int_equal(engine2_doc_load(&e, p, &err), TV_EINPUT);
    char want[256];
    snprintf(want, sizeof want, "%s:%d:", p, line);
    assert_contains(err.msg, want);
    assert_contains(err.msg, key);
    assert_contains(err.msg, what);
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "check", p, NULL), 2);
    free(out), free(er);
    remove(p);
    g_string_free(g, TRUE);
    free(text);
}

static void test_bad_input(void **state)
{
    (void)state;
    bad("{name: rear, length_mm: 110.0", "{name: rear, length_mm: 0", "shaft_line.elements[1].segments[1]",
        "length_mm");
    bad("retained_modes: !assumption 2", "retained_modes: 9", "shaft_line.elements[1].retained_modes",
        "at most the crankshaft's 8 internal DOF (2 elements: 2 per node, less the two end angles) (got 9)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cb_all_modes_equals_full),
        cmocka_unit_test(test_saito_shaft_in_general_line),
        cmocka_unit_test(test_saito_general_file),
        cmocka_unit_test(test_uniform_shaft_limits),
        cmocka_unit_test(test_section_torques_static),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_simulate_reduced_vs_full),
        cmocka_unit_test(test_harmonic_sections),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
