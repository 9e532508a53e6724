/* The lumped shaft line (models/line.h, issue 14): natural frequencies against closed forms and
 * characteristic polynomials, the referred (geared) matrices against hand-built ones, the element
 * torques, and every validation error naming its node or element. */
#include "tv_test.h"

#include "line.h"

#include <math.h>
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

static line_model *build(int nn, const line_node *n, int ne, const line_elem *e)
{
    line_spec s = {.nnode = nn, .nelem = ne, .node = n, .elem = e, .ref = 0};
    line_model *m = NULL;
    tv_err err = {0};
    int rc = line_new(&m, &s, &err);
    if (rc) fprintf(stderr, "line_new: %s\n", err.msg);
    assert_int_equal(rc, 0);
    return m;
}

/* k = G π (D⁴ − d⁴)/(32 L) by hand: 80 GPa, 300 mm, 60/20 mm: π·1.28e-5/32·80e9/0.3 */
static void test_hollow_shaft(void **state)
{
    (void)state;
    assert_close(line_shaft_k(80e9, 0.3, 0.06, 0.02), 335103.2163829112, 1e-13, 0);
    assert_close(line_shaft_k(80e9, 0.3, 0.06, 0.0), 80e9 * M_PI * 1.296e-5 / 32 / 0.3, 1e-13, 0);
}

/* two inertias on a shaft: f = √(k (I₁ + I₂)/(I₁ I₂))/2π; the mode shape's node ratio −I₁/I₂ */
static void test_two_inertias(void **state)
{
    (void)state;
    const double i1 = 0.02385, i2 = 1.7331, k = 1.2537e6;
    line_node n[2] = {node("pulley", i1), node("flywheel", i2)};
    line_elem e[1] = {elem("shaft", LINE_SHAFT, 0, 1, k)};
    line_model *m = build(2, n, 1, e);
    assert_int_equal(m->n, 2);
    assert_int_equal(line_elastic_modes(m), 1);
    double f, sh[2];
    tv_err err = {0};
    assert_int_equal(line_modes(m, 1, &f, sh, &err), 0);
    assert_close(f, sqrt(k * (i1 + i2) / (i1 * i2)) / (2 * M_PI), 1e-12, 0);
    assert_close(sh[0], 1.0, 1e-12, 0);
    assert_close(sh[1], -i1 / i2, 1e-10, 0);
    line_free(m);
}

/* the same with a gear stage: the driven gear (and the driven side's inertia and stiffness) referred
 * by ratio²; the driven shaft's torque at its own speed is k (θ_b − θ_c) = k n (φ_b − φ_c) */
static void test_geared_two_inertias(void **state)
{
    (void)state;
    const double i1 = 0.0417, i2 = 0.00913, i3 = 0.3879, k = 4.417e4, nr = 0.4137;
    /* (a) shaft on the driving side: pulley — shaft — gear A ⇒ gear B (i3 at nr × the speed) */
    {
        line_node n[3] = {node("crank", i1), node("gear A", i2), node("gear B", i3)};
        line_elem e[2] = {elem("shaft", LINE_SHAFT, 0, 1, k), elem("mesh", LINE_GEAR, 1, 2, 0)};
        e[1].ratio = nr;
        line_model *m = build(3, n, 2, e);
        assert_int_equal(m->n, 2);
        double f, j2 = i2 + nr * nr * i3;
        tv_err err = {0};
        assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
        assert_close(f, sqrt(k * (i1 + j2) / (i1 * j2)) / (2 * M_PI), 1e-12, 0);
        assert_close(m->speed[2], nr, 1e-15, 0);
        line_free(m);
    }
    /* (b) shaft on the driven side: crank ⇒ gear (i2 at nr) — shaft k — load i3: referred J₁ = i1 +
     * nr² i2, J₂ = nr² i3, k' = nr² k */
    {
        line_node n[3] = {node("crank", i1), node("gear", i2), node("load", i3)};
        line_elem e[2] = {elem("mesh", LINE_GEAR, 0, 1, 0), elem("output shaft", LINE_SHAFT, 1, 2, k)};
        e[0].ratio = nr;
        line_model *m = build(3, n, 2, e);
        double j1 = i1 + nr * nr * i2, j2 = nr * nr * i3, kr = nr * nr * k, f;
        tv_err err = {0};
        assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
        assert_close(f, sqrt(kr * (j1 + j2) / (j1 * j2)) / (2 * M_PI), 1e-12, 0);
        double row[2];
        assert_int_equal(line_torque_rows(m, 1, row, NULL, NULL, &err), 0);
        assert_close(row[0], k * nr, 1e-15, 0);
        assert_close(row[1], -k * nr, 1e-15, 0);
        /* a gear has no torque row */
        assert_int_equal(line_torque_rows(m, 0, row, NULL, NULL, &err), TV_EINPUT);
        assert_contains(err.msg, "gear 'mesh'");
        line_free(m);
    }
}

/* three disks J1 — k1 — J2 — k2 — J3, free-free: the elastic λ = ω² are the roots of
 * J1J2J3 λ² − (k1 J3 (J1 + J2) + k2 J1 (J2 + J3)) λ + k1 k2 (J1 + J2 + J3) = 0 */
static void test_three_disks(void **state)
{
    (void)state;
    const double J[3] = {0.0467, 0.0327, 2.075}, k1 = 1.253e6, k2 = 1.976e6;
    line_node n[3] = {node("a", J[0]), node("b", J[1]), node("c", J[2])};
    line_elem e[2] = {elem("ab", LINE_SHAFT, 0, 1, k1), elem("bc", LINE_SHAFT, 1, 2, k2)};
    line_model *m = build(3, n, 2, e);
    double a = J[0] * J[1] * J[2], b = -(k1 * J[2] * (J[0] + J[1]) + k2 * J[0] * (J[1] + J[2])),
           c = k1 * k2 * (J[0] + J[1] + J[2]);
    double disc = sqrt(b * b - 4 * a * c);
    double l2 = (-b + disc) / (2 * a), l1 = c / (a * l2); /* the small root without cancellation */
    double f[2];
    tv_err err = {0};
    assert_int_equal(line_modes(m, 2, f, NULL, &err), 0);
    assert_close(f[0], sqrt(l1) / (2 * M_PI), 1e-11, 0);
    assert_close(f[1], sqrt(l2) / (2 * M_PI), 1e-11, 0);
    /* more modes than the line has */
    assert_int_equal(line_modes(m, 3, f, NULL, &err), TV_EINPUT);
    line_free(m);
}

/* a massless node between two shafts is condensed out: the two inertias on the series stiffness
 * k1 k2/(k1 + k2); the massless node's shape is the static interpolation (k1 φ1 + k2 φ3)/(k1 + k2) */
static void test_massless_node(void **state)
{
    (void)state;
    const double i1 = 0.173, i3 = 0.0291, k1 = 3.17e5, k2 = 8.41e5, ks = k1 * k2 / (k1 + k2);
    line_node n[3] = {node("hub", i1), node("coupling centre", 0), node("rotor", i3)};
    line_elem e[2] = {elem("k1", LINE_COUPLING, 0, 1, k1), elem("k2", LINE_SHAFT, 1, 2, k2)};
    line_model *m = build(3, n, 2, e);
    assert_int_equal(line_elastic_modes(m), 1);
    double f, sh[3];
    tv_err err = {0};
    assert_int_equal(line_modes(m, 1, &f, sh, &err), 0);
    assert_close(f, sqrt(ks * (i1 + i3) / (i1 * i3)) / (2 * M_PI), 1e-12, 0);
    assert_close(sh[1], (k1 * sh[0] + k2 * sh[2]) / (k1 + k2), 1e-12, 1e-14);
    assert_close(sh[0] / sh[2], -i3 / i1, 1e-10, 0);
    line_free(m);
}

/* A branched geared line against matrices built by hand:
 *   A (ref) —shaft kA, ηA— B ⇒(n1) C —shaft kC— D (damper to ground cg)
 *                           B ⇒(n2) E —coupling kE, cE, ηE— F,  damper cd between E and F
 * DOFs: A, {B, C, E}, D, F. */
static void test_branched_geared(void **state)
{
    (void)state;
    const double IA = 0.0713, IB = 0.00411, IC = 0.00927, ID = 0.5137, IE = 0.0061, IF = 0.2213;
    const double kA = 7.71e5, kC = 1.133e5, kE = 4.09e4, cE = 13.7, cg = 2.38, cd = 0.917;
    const double etaA = 0.035, etaE = 0.12, n1 = 0.3711, n2 = 2.237;
    line_node n[6] = {node("A", IA), node("B", IB), node("C", IC), node("D", ID), node("E", IE),
                      node("F", IF)};
    n[3].c_ground = cg;
    line_elem e[6] = {elem("sA", LINE_SHAFT, 0, 1, kA),    elem("g1", LINE_GEAR, 1, 2, 0),
                      elem("sC", LINE_SHAFT, 2, 3, kC),    elem("g2", LINE_GEAR, 1, 4, 0),
                      elem("cpl", LINE_COUPLING, 4, 5, kE), elem("dmp", LINE_DAMPER, 5, 4, 0)};
    e[0].eta = etaA;
    e[1].ratio = n1;
    e[3].ratio = n2;
    e[4].c = cE;
    e[4].eta = etaE;
    e[5].c = cd;
    line_model *m = build(6, n, 6, e);
    assert_int_equal(m->n, 4);
    /* the hand-built referred matrices */
    double M[16] = {0}, K[16] = {0}, C[16] = {0}, D[16] = {0};
    M[0] = IA, M[5] = IB + n1 * n1 * IC + n2 * n2 * IE, M[10] = n1 * n1 * ID, M[15] = n2 * n2 * IF;
    double kc = n1 * n1 * kC, ke = n2 * n2 * kE;
    K[0] = kA, K[1] = -kA, K[4] = -kA, K[5] = kA + kc + ke, K[6] = -kc, K[7] = -ke;
    K[9] = -kc, K[10] = kc, K[13] = -ke, K[15] = ke;
    double ce = n2 * n2 * (cE + cd);
    C[5] = ce, C[7] = -ce, C[13] = -ce, C[15] = ce, C[10] = n1 * n1 * cg;
    D[0] = etaA * kA, D[1] = -etaA * kA, D[4] = -etaA * kA, D[5] = etaA * kA + etaE * ke;
    D[7] = -etaE * ke, D[13] = -etaE * ke, D[15] = etaE * ke;
    int dof[6] = {0, 1, 1, 2, 1, 3};
    for (int i = 0; i < 6; i++) assert_int_equal(m->dof[i], dof[i]);
    for (int i = 0; i < 16; i++) {
        assert_close(m->M[i], M[i], 1e-14, 1e-18);
        assert_close(m->K[i], K[i], 1e-14, 1e-9);
        assert_close(m->C[i], C[i], 1e-14, 1e-12);
        assert_close(m->D[i], D[i], 1e-14, 1e-9);
    }
    assert_close(m->speed[5], n2, 1e-15, 0);
    /* torque of the coupling at its own speed: (kE(1 + iηE) + iω cE) n2 (φE − φF) */
    double x[8] = {0.3, -0.1, 1.7, 0.4, -0.25, 0.9, 0.61, -2.2}, T[2], om = 317.3;
    tv_err err = {0};
    assert_int_equal(line_elem_torque(m, 4, om, x, T, &err), 0);
    double dre = x[2] - x[6], dim = x[3] - x[7], ire = etaE * kE + om * cE;
    assert_close(T[0], n2 * (kE * dre - ire * dim), 1e-13, 0);
    assert_close(T[1], n2 * (kE * dim + ire * dre), 1e-13, 0);
    /* its rows give the same */
    double rk[4], rd[4], rc[4];
    assert_int_equal(line_torque_rows(m, 4, rk, rd, rc, &err), 0);
    double tr = 0, ti = 0;
    for (int i = 0; i < 4; i++) {
        tr += rk[i] * x[2 * i] - (rd[i] + om * rc[i]) * x[2 * i + 1];
        ti += rk[i] * x[2 * i + 1] + (rd[i] + om * rc[i]) * x[2 * i];
    }
    assert_close(tr, T[0], 1e-13, 0);
    assert_close(ti, T[1], 1e-13, 0);
    /* frequencies: the elastic modes of the hand matrices by the λ that make det(K − λM) vanish:
     * each of line_modes' λ is checked by the sign change of det across λ(1 ± 1e-9) */
    double f[3];
    assert_int_equal(line_modes(m, 3, f, NULL, &err), 0);
    for (int q = 0; q < 3; q++) {
        double lam = pow(2 * M_PI * f[q], 2), det[2];
        for (int s = 0; s < 2; s++) {
            double l = lam * (s ? 1 + 1e-9 : 1 - 1e-9), a[16];
            for (int i = 0; i < 16; i++) a[i] = K[i] - l * M[i];
            /* 4×4 determinant by Gaussian elimination with partial pivoting */
            double d = 1;
            for (int c = 0; c < 4; c++) {
                int p = c;
                for (int r = c + 1; r < 4; r++)
                    if (fabs(a[r * 4 + c]) > fabs(a[p * 4 + c])) p = r;
                if (p != c) {
                    for (int j = 0; j < 4; j++) {
                        double t = a[c * 4 + j];
                        a[c * 4 + j] = a[p * 4 + j], a[p * 4 + j] = t;
                    }
                    d = -d;
                }
                d *= a[c * 4 + c];
                for (int r = c + 1; r < 4; r++) {
                    double g = a[r * 4 + c] / a[c * 4 + c];
                    for (int j = c; j < 4; j++) a[r * 4 + j] -= g * a[c * 4 + j];
                }
            }
            det[s] = d;
        }
        assert_true(det[0] * det[1] < 0);
    }
    line_free(m);
}

static void expect_error(int nn, const line_node *n, int ne, const line_elem *e, const char *what)
{
    line_spec s = {.nnode = nn, .nelem = ne, .node = n, .elem = e, .ref = 0};
    line_model *m = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&m, &s, &err), TV_EINPUT);
    assert_null(m);
    assert_contains(err.msg, what);
}

static void test_validation(void **state)
{
    (void)state;
    line_node n[4] = {node("pulley", 0.017), node("gear train", 0.009), node("throw 1", 0.0467),
                      node("flywheel", 2.075)};
    /* a loop: a second shaft between nodes already joined */
    line_elem loop[4] = {elem("s1", LINE_SHAFT, 0, 1, 1e6), elem("s2", LINE_SHAFT, 1, 2, 1e6),
                         elem("s3", LINE_SHAFT, 2, 3, 1e6), elem("back", LINE_COUPLING, 3, 1, 1e5)};
    expect_error(4, n, 4, loop, "coupling 'back' closes a loop: nodes 'flywheel' and 'gear train'");
    /* ... but a damper in parallel is no loop */
    line_elem par[4] = {elem("s1", LINE_SHAFT, 0, 1, 1e6), elem("s2", LINE_SHAFT, 1, 2, 1e6),
                        elem("s3", LINE_SHAFT, 2, 3, 1e6), elem("d", LINE_DAMPER, 3, 1, 0)};
    par[3].c = 3.1;
    line_model *m = build(4, n, 4, par);
    line_free(m);
    /* a disconnected node */
    expect_error(4, n, 2, loop, "node 'flywheel' is not connected to the reference node 'pulley'");
    /* gear ratios <= 0 */
    line_elem g[3] = {elem("s1", LINE_SHAFT, 0, 1, 1e6), elem("mesh", LINE_GEAR, 1, 2, 0),
                      elem("s3", LINE_SHAFT, 2, 3, 1e6)};
    g[1].ratio = 0;
    expect_error(4, n, 3, g, "gear 'mesh': the speed ratio must be finite and > 0 (got 0)");
    g[1].ratio = -2.5;
    expect_error(4, n, 3, g, "gear 'mesh': the speed ratio must be finite and > 0 (got -2.5)");
    /* a damper between nodes of different speeds */
    g[1].ratio = 2.5;
    line_elem gd[4] = {g[0], g[1], g[2], elem("rel", LINE_DAMPER, 1, 3, 0)};
    gd[3].c = 1;
    expect_error(4, n, 4, gd, "damper 'rel' joins nodes of different speeds");
    /* zero inertia that leaves the system singular: no inertia anywhere */
    line_node z[4] = {node("p", 0), node("q", 0), node("r", 0), node("s", 0)};
    expect_error(4, z, 3, loop, "node 'p': zero inertia makes the system singular");
    /* zero inertia that does not: one massless node inside the line */
    line_node z1[4] = {n[0], node("hub", 0), n[2], n[3]};
    m = build(4, z1, 3, loop);
    assert_int_equal(line_elastic_modes(m), 2);
    /* ... and line_set_inertia checks again */
    double zero[4] = {0, 0, 0, 0}, neg[4] = {1, -1, 1, 1};
    tv_err err = {0};
    assert_int_equal(line_set_inertia(m, zero, &err), TV_EINPUT);
    assert_contains(err.msg, "zero inertia makes the system singular");
    tv_err err2 = {0};
    assert_int_equal(line_set_inertia(m, neg, &err2), TV_EINPUT);
    assert_contains(err2.msg, "node 'hub': inertia must be finite and >= 0 (got -1");
    line_free(m);
    /* a stiffness <= 0, an element on one node, a negative inertia */
    line_elem bad[1] = {elem("soft", LINE_SHAFT, 0, 1, 0)};
    expect_error(2, n, 1, bad, "shaft 'soft': stiffness must be finite and > 0 (got 0 N m/rad)");
    line_elem self[1] = {elem("self", LINE_SHAFT, 1, 1, 1e5)};
    expect_error(2, n, 1, self, "shaft 'self': joins node 'gear train' to itself");
    line_node ng[2] = {node("p", 1), node("q", -0.5)};
    expect_error(2, ng, 1, loop, "node 'q': inertia must be finite and >= 0 (got -0.5");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hollow_shaft),     cmocka_unit_test(test_two_inertias),
        cmocka_unit_test(test_geared_two_inertias), cmocka_unit_test(test_three_disks),
        cmocka_unit_test(test_massless_node),    cmocka_unit_test(test_branched_geared),
        cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
