/* Damping models, compliant gear meshes, tuned absorbers and massless nodes of the lumped shaft line
 * (models/line.h, harmonic.h, linesys.h; issue 14) against closed forms:
 *   - modal damping: a two-inertia line's resonance amplification 1/(2ζ), and Φᵀ C Φ = diag(2ζω)
 *     for per-mode ratios on a three-inertia line;
 *   - Rayleigh: α, β give back the two target ratios, and the harmonic solve's half-power bandwidth
 *     is 2ζf;
 *   - a compliant gear: two inertias through a mesh spring, and a very stiff mesh against the
 *     ideal gear;
 *   - a tuned absorber (Den Hartog): the host held still at the tuning frequency and the resonance
 *     split into the two roots of the chain's characteristic polynomial;
 *   - the time domain with a massless junction between two springs against the line with the
 *     series spring;
 *   - an engine/2 file with a damping model, a compliant gear and a massless junction through
 *     `tvcert modes`, `harmonic` and `simulate` (each states the model), and its bad inputs at
 *     file:line:column, exit 2. */
#include "tv_test.h"

#include "harmonic.h"
#include "integ.h"
#include "line.h"
#include "linesys.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static line_node node(const char *name, double inertia)
{
    line_node n = {.inertia = inertia};
    snprintf(n.name, sizeof n.name, "%s", name);
    return n;
}

static line_elem elem(const char *name, line_kind kind, int a, int b, double k)
{
    line_elem e = {.kind = kind, .a = a, .b = b, .k = k, .ratio = 1};
    snprintf(e.name, sizeof e.name, "%s", name);
    return e;
}

static line_model *build(int nn, const line_node *n, int ne, const line_elem *e, const line_damping *d)
{
    line_spec s = {.nnode = nn, .nelem = ne, .node = n, .elem = e, .ref = 0, .damping = d};
    line_model *m = NULL;
    tv_err err = {0};
    int rc = line_new(&m, &s, &err);
    if (rc) fprintf(stderr, "line_new: %s\n", err.msg);
    assert_int_equal(rc, 0);
    return m;
}

/* |T| of element e at omega for a unit torque at DOF 0 */
static double elem_amp(line_model *m, harm_work *w, int e, double omega)
{
    const int n = m->n;
    harm_system sys = {.n = n, .M = m->M, .K = m->K, .C = m->C, .D = m->D};
    double F[2 * LINE_MAX_NODES] = {0}, x[2 * LINE_MAX_NODES], T[2];
    F[0] = 1.0;
    tv_err err = {0};
    assert_int_equal(harm_solve(w, &sys, omega, F, x, &err), 0);
    assert_int_equal(line_elem_torque(m, e, omega, x, T, &err), 0);
    return harm_abs(T);
}

/* the maximum of |T(ω)| in [lo, hi] by golden section (unimodal near a resonance) */
static double peak(line_model *m, harm_work *w, int e, double lo, double hi, double *at)
{
    const double g = 0.5 * (sqrt(5.0) - 1);
    double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
    double fc = elem_amp(m, w, e, c), fd = elem_amp(m, w, e, d);
    for (int it = 0; it < 200 && b - a > 1e-13 * b; it++) {
        if (fc > fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = elem_amp(m, w, e, c);
        else a = c, c = d, fc = fd, d = a + g * (b - a), fd = elem_amp(m, w, e, d);
    }
    *at = 0.5 * (a + b);
    return elem_amp(m, w, e, *at);
}

/* where |T| = level between lo and hi (|T| − level changes sign there), by bisection */
static double cross(line_model *m, harm_work *w, int e, double lo, double hi, double level)
{
    double flo = elem_amp(m, w, e, lo) - level;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), fm = elem_amp(m, w, e, mid) - level;
        if ((fm > 0) == (flo > 0)) lo = mid, flo = fm;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* Two inertias I₁, I₂ on a shaft k with modal ζ, a torque F at I₁.  The elastic mode is the
 * relative angle u = φ₁ − φ₂: μ ü + c u̇ + k u = μ F/I₁, μ = I₁I₂/(I₁+I₂), and the modal C =
 * M Φ 2ζω Φᵀ M of a two-inertia line is the relative damper c = 2ζωₙμ.  The quasi-static shaft
 * torque (ω → 0) is F I₂/(I₁+I₂) (the torque that accelerates I₂ with the line); at ωₙ the shaft
 * torque k|u| = k μ F/(I₁ ωₙ c) = F I₂/(I₁+I₂) / (2ζ): the amplification is 1/(2ζ) exactly at ωₙ,
 * and the peak of |T| (at ωₙ√(1 − 2ζ²)) is 1/(2ζ√(1 − ζ²)), 1/(2ζ) within ζ²/2 = 2e-4. */
static void test_modal_two_inertias(void **state)
{
    (void)state;
    const double i1 = 0.3817, i2 = 1.2385, k = 2.3716e5, zeta = 0.0213;
    line_node n[2] = {node("engine", i1), node("propeller", i2)};
    line_elem e[1] = {elem("shaft", LINE_SHAFT, 0, 1, k)};
    line_damping d = {.model = LINE_DAMP_MODAL, .nzeta = 1, .zeta = {zeta}};
    line_model *m = build(2, n, 1, e, &d);
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, m->n, 1, 0, &err), 0);
    const double wn = sqrt(k * (i1 + i2) / (i1 * i2)), stat = i2 / (i1 + i2);
    assert_close(m->damp_f1_hz, wn / (2 * M_PI), 1e-12, 0);
    /* the modal C is the relative damper 2ζωₙμ: C 1 = 0 and C₀₁ = −c */
    const double c = 2 * zeta * wn * i1 * i2 / (i1 + i2);
    assert_close(m->C[0], c, 1e-10, 0);
    assert_close(m->C[1], -c, 1e-10, 0);
    assert_close(m->C[0] + m->C[1], 0, 0, 1e-12 * c);
    assert_close(elem_amp(m, w, 0, wn) / stat, 1 / (2 * zeta), 1e-9, 0);
    double at, pk = peak(m, w, 0, 0.9 * wn, 1.1 * wn, &at) / stat;
    printf("  modal zeta %.4f: peak amplification %.6f at %.6f wn (1/(2 zeta) = %.6f)\n", zeta, pk,
           at / wn, 1 / (2 * zeta));
    assert_close(pk, 1 / (2 * zeta), 1e-3, 0);
    assert_close(pk, 1 / (2 * zeta * sqrt(1 - zeta * zeta)), 1e-9, 0);
    assert_close(at, wn * sqrt(1 - 2 * zeta * zeta), 1e-6, 0);
    /* the stiffness-proportional model at the same ζ₁ is the same damper here: β k = 2ζ/ωₙ·k */
    line_damping ds = {.model = LINE_DAMP_STIFFNESS, .nzeta = 1, .zeta = {zeta}};
    line_model *ms = build(2, n, 1, e, &ds);
    assert_close(ms->beta, 2 * zeta / wn, 1e-12, 0);
    assert_close(line_elem_c(ms, 0), 2 * zeta / wn * k, 1e-12, 0);
    assert_close(ms->C[0], 2 * zeta / wn * k, 1e-12, 0);
    harm_work_free(w);
    line_free(m);
    line_free(ms);
}

/* The time domain takes the same modal C: the free decay of the two-inertia line's shaft torque from
 * a twist u₀ at rest is the damped oscillator's  T = k u₀ e^{−ζωₙt} (cos ω_d t + ζ/√(1−ζ²) sin ω_d t),
 * ω_d = ωₙ√(1−ζ²) (the rigid rotation stays at rest: C 1 = 0, momentum zero) */
static void test_modal_time_domain(void **state)
{
    (void)state;
    const double i1 = 0.3817, i2 = 1.2385, k = 2.3716e5, zeta = 0.0213, u0 = 1.37e-3;
    line_node n[2] = {node("engine", i1), node("propeller", i2)};
    line_elem e[1] = {elem("shaft", LINE_SHAFT, 0, 1, k)};
    line_damping d = {.model = LINE_DAMP_MODAL, .nzeta = 1, .zeta = {zeta}};
    line_model *m = build(2, n, 1, e, &d);
    linesys_spec sp = {.kind = LINESYS_FULL, .line = m, .viscous = 1};
    linesys *s = NULL;
    tv_err err = {0};
    assert_int_equal(linesys_new(&s, &sp, &err), 0);
    /* twist: φ₂ − φ₁ = −u₀, the centre of inertia at rest at 0 (i1 φ₁ + i2 φ₂ = 0) */
    const double tw[2] = {0, -u0};
    double y[4], sc[4];
    linesys_pack(s, i2 * u0 / (i1 + i2), 0, tw, NULL, y);
    linesys_state_scales(s, 1.0, sc);
    integ *g = NULL;
    const integ_ode ode = {.ny = 4, .rhs = linesys_rhs, .params = s};
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_AUTO, 0, y, 1e-12, sc, 0, &err), 0);
    const double wn = sqrt(k * (i1 + i2) / (i1 * i2)), wd = wn * sqrt(1 - zeta * zeta);
    double worst = 0;
    for (int q = 1; q <= 200; q++) {
        const double t = q * (8 * 2 * M_PI / wn) / 200;
        assert_int_equal(integ_advance(g, t, y, &err), 0);
        const double want = k * u0 * exp(-zeta * wn * t) * (cos(wd * t) + zeta / sqrt(1 - zeta * zeta) * sin(wd * t));
        worst = fmax(worst, fabs(linesys_elem_torque(s, 0, y) - want));
    }
    printf("  modal zeta in the time domain: worst torque error %.3g of k u0 over 8 periods\n", worst / (k * u0));
    assert_true(worst <= 1e-7 * k * u0);
    integ_free(g);
    linesys_free(s);
    line_free(m);
}

/* Three inertias with one ratio per mode: Φᵀ C Φ = diag(2ζ_q ω_q) with Φ mass-normalised */
static void test_modal_per_mode(void **state)
{
    (void)state;
    line_node n[3] = {node("a", 0.0731), node("b", 0.2385), node("c", 1.1377)};
    line_elem e[2] = {elem("ab", LINE_SHAFT, 0, 1, 1.7e5), elem("bc", LINE_COUPLING, 1, 2, 4.31e4)};
    line_damping d = {.model = LINE_DAMP_MODAL, .nzeta = 2, .zeta = {0.0173, 0.0461}};
    line_model *m = build(3, n, 2, e, &d);
    double f[2], sh[6];
    tv_err err = {0};
    assert_int_equal(line_modes(m, 2, f, sh, &err), 0);
    for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++) {
            double c = 0, mp = 0, mq = 0;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    c += sh[p * 3 + i] * m->C[i * 3 + j] * sh[q * 3 + j];
                    mp += sh[p * 3 + i] * m->M[i * 3 + j] * sh[p * 3 + j];
                    mq += sh[q * 3 + i] * m->M[i * 3 + j] * sh[q * 3 + j];
                }
            c /= sqrt(mp * mq);
            double want = p == q ? 2 * d.zeta[p] * 2 * M_PI * f[p] : 0;
            assert_close(c, want, 1e-9, 1e-9 * 2 * d.zeta[1] * 2 * M_PI * f[1]);
        }
    /* a list that is neither one ratio nor one per elastic mode is refused */
    line_damping bad = {.model = LINE_DAMP_MODAL, .nzeta = 3, .zeta = {0.01, 0.02, 0.03}};
    line_spec s = {.nnode = 3, .nelem = 2, .node = n, .elem = e, .ref = 0, .damping = &bad};
    line_model *x = NULL;
    assert_int_equal(line_new(&x, &s, &err), TV_EINPUT);
    assert_contains(err.msg, "the line has 2");
    line_free(m);
}

/* Rayleigh α M + β K from ζ_a at f_a and ζ_b at f_b: ζ(ω) = α/(2ω) + βω/2 gives both back; on a
 * two-inertia line (classical damping: the elastic mode decouples) the harmonic solve's
 * half-power bandwidth of the shaft torque is 2 ζ(fₙ) fₙ (exact to O(ζ²)) */
static void test_rayleigh(void **state)
{
    (void)state;
    const double i1 = 0.3817, i2 = 1.2385, k = 2.3716e5;
    const double wn = sqrt(k * (i1 + i2) / (i1 * i2)), fn = wn / (2 * M_PI);
    line_node n[2] = {node("engine", i1), node("propeller", i2)};
    line_elem e[1] = {elem("shaft", LINE_SHAFT, 0, 1, k)};
    line_damping d = {.model = LINE_DAMP_RAYLEIGH, .nzeta = 2, .zeta = {0.0291, 0.0187},
                      .f_hz = {0.43 * fn, 2.71 * fn}};
    line_model *m = build(2, n, 1, e, &d);
    for (int i = 0; i < 2; i++) {
        double om = 2 * M_PI * d.f_hz[i];
        assert_close(m->alpha / (2 * om) + m->beta * om / 2, d.zeta[i], 1e-9, 0);
    }
    assert_true(m->alpha > 0 && m->beta > 0);
    /* α M is a damper α I to ground at each node */
    assert_close(m->C[0], m->alpha * i1 + m->beta * k, 1e-12, 0);
    assert_close(m->C[3], m->alpha * i2 + m->beta * k, 1e-12, 0);
    const double zn = m->alpha / (2 * wn) + m->beta * wn / 2;
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, m->n, 1, 0, &err), 0);
    double at, pk = peak(m, w, 0, 0.9 * wn, 1.1 * wn, &at);
    double lo = cross(m, w, 0, 0.8 * wn, at, pk / sqrt(2.0));
    double hi = cross(m, w, 0, at, 1.2 * wn, pk / sqrt(2.0));
    const double bw = (hi - lo) / (2 * M_PI);
    printf("  Rayleigh: alpha %.5g 1/s, beta %.5g s, zeta(fn) %.5f: bandwidth %.5f Hz, 2 zeta fn %.5f Hz\n",
           m->alpha, m->beta, zn, bw, 2 * zn * fn);
    assert_close(bw, 2 * zn * fn, 1e-2, 0);
    /* targets that need a negative coefficient are refused */
    line_damping neg = {.model = LINE_DAMP_RAYLEIGH, .nzeta = 2, .zeta = {0.001, 0.2}, .f_hz = {10, 20}};
    line_spec s = {.nnode = 2, .nelem = 1, .node = n, .elem = e, .ref = 0, .damping = &neg};
    line_model *x = NULL;
    assert_int_equal(line_new(&x, &s, &err), TV_EINPUT);
    assert_contains(err.msg, "negative coefficient");
    harm_work_free(w);
    line_free(m);
}

/* Two inertias through a compliant gear of ratio r (ω₂ = r ω₁) and mesh stiffness k at the
 * driven side.  Referred to node 1's speed (φ = θ/r): the driven gear's angle behind the ideal is
 * θ₂ − r θ₁ = r (φ₂ − φ₁), so the mesh's strain energy ½ k r² (φ₁ − φ₂)² — the referred spring
 * k_ref = k r² — and the kinetic energy ½ I₁ φ̇₁² + ½ I₂ r² φ̇₂²: two inertias I₁, I₂ r² on k_ref,
 *   ω² = k_ref (I₁ + I₂ r²)/(I₁ I₂ r²),  f = ω/2π.
 * The mesh torque at the driven side is k r (φ₁ − φ₂).  A mesh 1e8 times stiffer than the shafts
 * gives the ideal gear's frequencies within 1e-6. */
static void test_gear_mesh(void **state)
{
    (void)state;
    const double i1 = 0.0537, i2 = 0.8913, r = 0.4167, k = 3.87e5, kr = k * r * r;
    line_node n[2] = {node("pinion", i1), node("wheel", i2)};
    line_elem g = elem("mesh", LINE_GEAR, 0, 1, k);
    g.ratio = r;
    line_model *m = build(2, n, 1, &g, NULL);
    assert_int_equal(m->n, 2);
    double f;
    tv_err err = {0};
    assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
    assert_close(f, sqrt(kr * (i1 + i2 * r * r) / (i1 * i2 * r * r)) / (2 * M_PI), 1e-12, 0);
    /* the torque at the driven side for a static twist: φ₁ − φ₂ = 1e-3 rad referred */
    double x[4] = {1e-3, 0, 0, 0}, T[2];
    assert_int_equal(line_elem_torque(m, 0, 0, x, T, &err), 0);
    assert_close(T[0], k * r * 1e-3, 1e-14, 0);
    line_free(m);
    /* engine —shaft— gearbox —gear— output —shaft— propeller, ideal vs a very stiff mesh */
    line_node n4[4] = {node("engine", 0.0873), node("gearbox", 0.0214), node("output", 0.0391),
                       node("propeller", 1.9317)};
    line_elem e4[3] = {elem("crankshaft", LINE_SHAFT, 0, 1, 2.385e5), elem("reduction", LINE_GEAR, 1, 2, 0),
                       elem("prop shaft", LINE_SHAFT, 2, 3, 4.73e4)};
    e4[1].ratio = 0.4;
    line_model *mi = build(4, n4, 3, e4, NULL);
    e4[1].k = 1e13;
    line_model *mc = build(4, n4, 3, e4, NULL);
    assert_int_equal(mi->n, 3);
    assert_int_equal(mc->n, 4);
    double fi[2], fc[3];
    assert_int_equal(line_modes(mi, 2, fi, NULL, &err), 0);
    assert_int_equal(line_modes(mc, 3, fc, NULL, &err), 0);
    printf("  stiff mesh: %.9f, %.9f Hz (ideal %.9f, %.9f Hz); mesh mode %.1f Hz\n", fc[0], fc[1], fi[0],
           fi[1], fc[2]);
    assert_close(fc[0], fi[0], 1e-6, 0);
    assert_close(fc[1], fi[1], 1e-6, 0);
    line_free(mi);
    line_free(mc);
    /* damping on an ideal gear (no mesh to act on) and a negative mesh stiffness are refused */
    e4[1].k = 0, e4[1].eta = 0.02;
    line_spec s = {.nnode = 4, .nelem = 3, .node = n4, .elem = e4, .ref = 0};
    line_model *bad = NULL;
    assert_int_equal(line_new(&bad, &s, &err), TV_EINPUT);
    assert_contains(err.msg, "only on a compliant mesh");
    e4[1].k = -1, e4[1].eta = 0;
    tv_err err2 = {0}; /* a set error is not overwritten */
    assert_int_equal(line_new(&bad, &s, &err2), TV_EINPUT);
    assert_contains(err2.msg, "mesh stiffness must be finite and >= 0");
}

/* A tuned absorber I_a on a coupling k_a at node 2 of a host two-inertia line I₁ —k₁— I₂, tuned to
 * the host's frequency ω_h² = k₁(I₁ + I₂)/(I₁I₂) = k_a/I_a, undamped.  At ω_h the absorber's row
 * (k_a − ω_h² I_a) x_a = k_a x₂ is 0 = k_a x₂: the host node stands still (Den Hartog) whatever
 * drives the line.  The chain's characteristic polynomial (free: one root λ = 0)
 *   det(K − λM) = −λ [I₁I₂I_a λ² − λ(k₁I_a(I₁ + I₂) + k_a I₁(I₂ + I_a)) + k₁k_a(I₁ + I₂ + I_a)]
 * gives the two elastic frequencies the absorber splits the host's resonance into. */
static void test_tuned_absorber(void **state)
{
    (void)state;
    const double i1 = 0.3817, i2 = 0.2385, k1 = 1.913e5, ia = 0.0417;
    const double wh2 = k1 * (i1 + i2) / (i1 * i2), ka = wh2 * ia;
    line_node n[3] = {node("flywheel", i1), node("host", i2), node("absorber", ia)};
    line_elem e[2] = {elem("shaft", LINE_SHAFT, 0, 1, k1), elem("absorber spring", LINE_COUPLING, 1, 2, ka)};
    line_model *m = build(3, n, 2, e, NULL);
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, m->n, 1, 0, &err), 0);
    harm_system sys = {.n = 3, .M = m->M, .K = m->K, .C = m->C, .D = m->D};
    for (int drive = 0; drive < 2; drive++) {
        double F[6] = {0}, x[6];
        F[2 * drive] = 137.3;
        assert_int_equal(harm_solve(w, &sys, sqrt(wh2), F, x, &err), 0);
        double host = harm_abs(&x[2]), big = fmax(harm_abs(&x[0]), harm_abs(&x[4]));
        printf("  absorber: drive at node %d: |x_host| / max |x| = %.3g\n", drive + 1, host / big);
        assert_true(host <= 1e-9 * big);
    }
    const double a = i1 * i2 * ia, b = -(k1 * ia * (i1 + i2) + ka * i1 * (i2 + ia)),
                 c = k1 * ka * (i1 + i2 + ia), disc = sqrt(b * b - 4 * a * c);
    const double l1 = 2 * c / (-b + disc), l2 = (-b + disc) / (2 * a); /* both without cancellation */
    double f[2];
    assert_int_equal(line_modes(m, 2, f, NULL, &err), 0);
    printf("  absorber: %.6f and %.6f Hz around the host's %.6f Hz\n", f[0], f[1], sqrt(wh2) / (2 * M_PI));
    assert_close(f[0], sqrt(l1) / (2 * M_PI), 1e-9, 0);
    assert_close(f[1], sqrt(l2) / (2 * M_PI), 1e-9, 0);
    assert_true(f[0] < sqrt(wh2) / (2 * M_PI) && f[1] > sqrt(wh2) / (2 * M_PI));
    harm_work_free(w);
    line_free(m);
}

/* The time domain with a massless junction: I₁ —k₁— (0) —k₂— I₂ against I₁ —k₁k₂/(k₁+k₂)— I₂,
 * both from rest under a constant torque T₀ at I₁ (full model).  Undamped the shaft torque is
 *   T(t) = T₀ I₂/(I₁ + I₂) (1 − cos ωt),  ω² = k_s (I₁ + I₂)/(I₁I₂),
 * the same through both springs of the condensed line; the two models' torques agree to 1e-9 of
 * the amplitude at every sample, and their amplitudes and frequencies (from the closed form fitted
 * to the samples) to 1e-9.  With one loss factor η on both springs (c = η k/ω_ref: proportional,
 * the condensation stays exact) the damped histories agree likewise; a damper to ground at the
 * junction is refused. */
static void run_td(line_model *lm, double eta_w, double T0, double dt, int ns, double *tq, int elem_id)
{
    linesys_spec sp = {.kind = LINESYS_FULL, .line = lm, .viscous = 1, .omega_ref = eta_w};
    linesys *s = NULL;
    tv_err err = {0};
    int rc = linesys_new(&s, &sp, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(s->n, 2);
    assert_int_equal(linesys_set_torque(s, 0, T0, &err), 0);
    double y[4], sc[4];
    linesys_pack(s, 0, 0, NULL, NULL, y);
    linesys_state_scales(s, 1.0, sc);
    integ *g = NULL;
    const integ_ode ode = {.ny = 4, .rhs = linesys_rhs, .params = s};
    assert_int_equal(integ_new_ode(&g, &ode, INTEG_AUTO, 0, y, 1e-12, sc, 0, &err), 0);
    for (int k = 1; k <= ns; k++) {
        assert_int_equal(integ_advance(g, k * dt, y, &err), 0);
        tq[k - 1] = linesys_elem_torque(s, elem_id, y);
    }
    integ_free(g);
    linesys_free(s);
}

static void test_massless_time_domain(void **state)
{
    (void)state;
    const double i1 = 0.3817, i2 = 1.2385, k1 = 2.1e5, k2 = 3.7e5, ks = k1 * k2 / (k1 + k2), T0 = 153.7;
    const double w = sqrt(ks * (i1 + i2) / (i1 * i2)), amp = T0 * i2 / (i1 + i2);
    line_node n3[3] = {node("engine", i1), node("junction", 0), node("propeller", i2)};
    line_elem e3[2] = {elem("k1", LINE_SHAFT, 0, 1, k1), elem("k2", LINE_SHAFT, 1, 2, k2)};
    line_node n2[2] = {n3[0], n3[2]};
    line_elem e2[1] = {elem("series", LINE_SHAFT, 0, 1, ks)};
    enum { NS = 240 };
    const double dt = 3 * (2 * M_PI / w) / NS;
    for (int damped = 0; damped < 2; damped++) {
        const double eta = damped ? 0.0537 : 0, wref = damped ? w : 0;
        e3[0].eta = e3[1].eta = e2[0].eta = eta;
        line_model *m3 = build(3, n3, 2, e3, NULL), *m2 = build(2, n2, 1, e2, NULL);
        double ta[NS], tb[NS], tc[NS];
        run_td(m3, wref, T0, dt, NS, ta, 0);
        run_td(m3, wref, T0, dt, NS, tb, 1);
        run_td(m2, wref, T0, dt, NS, tc, 0);
        double worst = 0, hi3 = -INFINITY, lo3 = INFINITY, hi2 = -INFINITY, lo2 = INFINITY;
        for (int k = 0; k < NS; k++) {
            worst = fmax(worst, fmax(fabs(ta[k] - tc[k]), fabs(tb[k] - tc[k])));
            hi3 = fmax(hi3, ta[k]), lo3 = fmin(lo3, ta[k]);
            hi2 = fmax(hi2, tc[k]), lo2 = fmin(lo2, tc[k]);
        }
        printf("  massless junction (%s): worst torque difference %.3g of the amplitude\n",
               damped ? "eta 0.0537" : "undamped", worst / amp);
        assert_true(worst <= 1e-9 * amp);
        assert_close(0.5 * (hi3 - lo3), 0.5 * (hi2 - lo2), 1e-9, 0);
        if (!damped) {
            /* against the closed form: amplitude and frequency of the undamped history */
            for (int k = 0; k < NS; k++) assert_close(tc[k], amp * (1 - cos(w * (k + 1) * dt)), 0, 1e-7 * amp);
            /* the frequency of each history: the first maximum (at π/ω) by the parabola through
             * the samples around it, the same for both models */
            int kb = 0;
            for (int k = 0; k < NS / 3; k++)
                if (ta[k] > ta[kb]) kb = k;
            double tmax3 = 0, tmax2 = 0;
            for (int v = 0; v < 2; v++) {
                const double *t = v ? tc : ta, a = t[kb - 1], b = t[kb], c = t[kb + 1];
                const double tk = (kb + 1) * dt + 0.5 * dt * (a - c) / (a - 2 * b + c);
                if (v) tmax2 = tk;
                else tmax3 = tk;
            }
            assert_close(M_PI / tmax3, M_PI / tmax2, 1e-9, 0);
            assert_close(M_PI / tmax2, w, 1e-4, 0); /* the parabola's own error: O(dt²) */
        }
        line_free(m3);
        line_free(m2);
    }
    /* a damper to ground at the massless junction is refused */
    n3[1].c_ground = 3.1;
    line_model *m = build(3, n3, 2, e3, NULL);
    linesys_spec sp = {.kind = LINESYS_FULL, .line = m, .viscous = 1};
    linesys *s = NULL;
    tv_err err = {0};
    assert_int_equal(linesys_new(&s, &sp, &err), TV_EINPUT);
    assert_contains(err.msg, "'junction' has no inertia");
    line_free(m);
}

/* ---- the engine/2 file ---- */

/* a single-cylinder two-stroke: crank —shaft— junction (massless) —shaft— pinion —mesh— wheel
 * (ratio 0.5, compliant) —coupling— propeller; loss factor 0.02 on both junction shafts */
static const char *const YAML =
    "tvcert: engine/2\nname: damp\nrevision: t\nreference: test\ncycle: two-stroke\n"
    "shaft_line:\n  nodes:\n    - {name: crank, inertia_kg_m2: 0.0213}\n"
    "    - {name: junction, inertia_kg_m2: 0}\n    - {name: pinion, inertia_kg_m2: 0.0041}\n"
    "    - {name: wheel, inertia_kg_m2: 0.0173}\n    - {name: propeller, inertia_kg_m2: 0.391}\n"
    "  elements:\n"
    "    - {name: s1, kind: shaft, from: crank, to: junction, stiffness_nm_per_rad: 3.71e4}\n"
    "    - {name: s2, kind: shaft, from: junction, to: pinion, stiffness_nm_per_rad: 5.13e4}\n"
    "    - {name: mesh, kind: gear, from: pinion, to: wheel, speed_ratio: 0.5, mesh_stiffness_nm_per_rad: 2.9e5}\n"
    "    - {name: hub, kind: coupling, from: wheel, to: propeller, stiffness_nm_per_rad: 1.9e4}\n"
    "cranktrain: {bore_mm: 66, crank_radius_mm: 29, rod_length_mm: 110, pin_offset_mm: 0, "
    "reciprocating_mass_kg: 0.37}\n"
    "throws:\n  - {node: crank, firing_angle_deg: 0}\n"
    "firing_order: [1]\n"
    "pressure: {curve: c.csv, peak_pressure: p.csv, firing_tdc_deg: 180, crankcase_pressure_pa: 101325}\n"
    "excitation: {max_order: 8, samples_per_cycle: 2048}\n"
    "load: {node: propeller, law: quadratic}\n"
    "damping:\n"
    "  stiffness_proportional: {zeta_fundamental: 0.031}\n"
    "  relative: [{elements: [s1, s2], loss_factor: 0.02}]\n";

static json_t *run_json(const char *verb, const char *path, const char *a1, const char *a2)
{
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, verb, path, "--json", a1, a2, NULL);
    if (rc) fprintf(stderr, "%s\n", er ? er : "");
    assert_int_equal(rc, 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    free(out);
    free(er);
    return j;
}

static double jnum(json_t *o, const char *key) { return json_number_value(json_object_get(o, key)); }

static void test_engine2_file(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("e2damp");
    free(tvt_write_file(dir, "c.csv", "crank_angle_deg,pressure_mpa\n0,0.1\n90,0.25\n150,1.1\n175,3.9\n"
                                      "185,4.6\n200,3.2\n240,1.2\n300,0.3\n360,0.1\n"));
    free(tvt_write_file(dir, "p.csv", "speed_rpm,peak_pressure_mpa\n2000,4.1\n6000,5.3\n"));
    char *path = tvt_write_file(dir, "d.yaml", YAML);
    /* modes: β = 2ζ₁/ω₁ at the fundamental it reports (mean inertia) */
    json_t *m = run_json("modes", path, "--positions", "8");
    json_t *d = json_object_get(m, "damping");
    assert_string_equal(json_string_value(json_object_get(d, "model")), "stiffness-proportional");
    const double f1 = jnum(json_array_get(json_object_get(m, "modes"), 0), "f_at_mean_inertia_hz");
    assert_close(jnum(d, "beta_s"), 2 * 0.031 / (2 * M_PI * f1), 1e-10, 0); /* JSON: 12 digits */
    assert_close(json_number_value(json_array_get(json_object_get(d, "frequencies_hz"), 0)), f1, 1e-10, 0);
    assert_int_equal(json_integer_value(json_object_get(d, "relative_elements")), 2);
    assert_contains(json_string_value(json_object_get(d, "statement")), "C = beta K");
    assert_int_equal(json_integer_value(json_object_get(m, "dof")), 5); /* the compliant mesh: 2 DOFs */
    json_decref(m);
    /* harmonic: the same model in its keys and its damping object */
    json_t *h = run_json("harmonic", path, "--rpm", "3000:3000:1");
    assert_close(jnum(h, "zeta_fundamental"), 0.031, 0, 0);
    assert_close(jnum(h, "beta_s"), 2 * 0.031 / (2 * M_PI * f1), 1e-10, 0);
    assert_string_equal(json_string_value(json_object_get(json_object_get(h, "damping"), "model")),
                        "stiffness-proportional");
    json_t *secs = json_object_get(h, "sections");
    assert_int_equal(json_array_size(secs), 4); /* s1, s2, the compliant mesh, hub */
    assert_string_equal(json_string_value(json_object_get(json_array_get(secs, 2), "name")), "mesh");
    json_decref(h);
    /* simulate: the time domain takes the massless junction (condensed: 4 DOFs with inertia) */
    json_t *sj = run_json("simulate", path, "--rpm", "3000");
    assert_int_equal(json_integer_value(json_object_get(sj, "dof")), 4);
    assert_true(json_is_true(json_object_get(sj, "converged")));
    assert_string_equal(json_string_value(json_object_get(json_object_get(sj, "damping"), "model")),
                        "stiffness-proportional");
    json_decref(sj);
    /* bad input: file:line:column: key path: what, exit 2 */
    static const struct {
        const char *from, *to, *key, *msg;
    } bad[] = {
        {"  stiffness_proportional: {zeta_fundamental: 0.031}\n",
         "  stiffness_proportional: {zeta_fundamental: 0.031}\n  modal: {zeta: 0.02}\n", "stiffness_proportional:",
         "one damping model of the line"},
        {"  stiffness_proportional: {zeta_fundamental: 0.031}\n",
         "  modal: {zeta_per_mode: [0.02, 0.03]}\n", "modal:", "the line has 3"},
        {"  stiffness_proportional: {zeta_fundamental: 0.031}\n",
         "  rayleigh: {zeta: [0.001, 0.3], frequencies_hz: [10, 20]}\n", "rayleigh:", "negative coefficient"},
        {"  stiffness_proportional: {zeta_fundamental: 0.031}\n",
         "  rayleigh: {zeta: [0.02, 0.03], frequencies_hz: [300, 200]}\n", "rayleigh:", "must be increasing"},
        {"speed_ratio: 0.5, mesh_stiffness_nm_per_rad: 2.9e5", "speed_ratio: 0.5, mesh_stiffness_nm_per_rad: -3",
         "mesh_stiffness", "mesh_stiffness_nm_per_rad"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *src = tvt_write_file(dir, "src.yaml", YAML);
        char nm[32];
        snprintf(nm, sizeof nm, "bad%zu.yaml", i);
        char *v = tvt_variant(src, dir, nm, bad[i].from, bad[i].to);
        char *out = NULL, *er = NULL;
        assert_int_equal(tvt_run_tvcert(&out, &er, "check", v, NULL), 2);
        char where[600];
        snprintf(where, sizeof where, "%s:%d:", v, tvt_line_of(v, bad[i].key));
        assert_contains(er, where);
        assert_contains(er, bad[i].msg);
        free(out), free(er), free(v), free(src);
    }
    free(path);
    tvt_rmtree(dir);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_modal_two_inertias), cmocka_unit_test(test_modal_time_domain),
        cmocka_unit_test(test_modal_per_mode),
        cmocka_unit_test(test_rayleigh),           cmocka_unit_test(test_gear_mesh),
        cmocka_unit_test(test_tuned_absorber),     cmocka_unit_test(test_massless_time_domain),
        cmocka_unit_test(test_engine2_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
