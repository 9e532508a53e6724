/* A geared shaft line in the frequency domain against its closed form (issue 15): a crank inertia
 * and a driven gear across an ideal gear stage of ratio n (models/line.h LINE_GEAR), then a driven
 * shaft (stiffness k, loss factor η, viscous c across it) to a load inertia with a viscous damper
 * to ground, under one harmonic torque T₀ at the crank, solved by models/harmonic.h.
 *
 * By hand, referred to the crank's speed (the driven side's inertia, stiffness and damping by n²):
 *   J₁ = I_crank + n² I_gear,  J₂ = n² I_load,  Z = n² (k (1 + iη) + iωc),  c₂ = n² c_load
 *   [Z − ω²J₁     −Z          ] [φ₁]   [T₀]
 *   [−Z       Z − ω²J₂ + iωc₂] [φ₂] = [0 ]
 *   φ₁ − φ₂ = T₀ (B − Z) / (A B − Z²),  A = Z − ω²J₁,  B = Z − ω²J₂ + iωc₂
 * and the driven shaft's torque at its own speed (the load side turns n times as fast, so its twist
 * is n (φ₁ − φ₂)): T = (k (1 + iη) + iωc) n (φ₁ − φ₂).  The resonance of the undamped pair is
 * ω₀² = n² k (J₁ + J₂) / (J₁ J₂) (line_modes gives it).  Checked below, near, at and above it. */
#include "tv_test.h"

#include "harmonic.h"
#include "line.h"

#include <complex.h>
#include <math.h>
#include <string.h>

static const double I_CRANK = 0.04173, I_GEAR = 0.00913, I_LOAD = 0.3879, K = 4.417e4, ETA = 0.0317,
                    C_SHAFT = 1.385, C_LOAD = 2.385, NR = 0.4137, T0 = 123.7;

static double complex closed_form(double w)
{
    double j1 = I_CRANK + NR * NR * I_GEAR, j2 = NR * NR * I_LOAD;
    double complex zs = K * (1 + ETA * _Complex_I) + _Complex_I * w * C_SHAFT; /* at its own speed */
    double complex z = NR * NR * zs;
    double complex a = z - w * w * j1, b = z - w * w * j2 + _Complex_I * w * NR * NR * C_LOAD;
    double complex twist = T0 * (b - z) / (a * b - z * z);
    return zs * NR * twist;
}

static void test_geared_response(void **state)
{
    (void)state;
    line_node n[3] = {{.inertia = I_CRANK}, {.inertia = I_GEAR}, {.inertia = I_LOAD, .c_ground = C_LOAD}};
    snprintf(n[0].name, LINE_NAME, "crank");
    snprintf(n[1].name, LINE_NAME, "driven gear");
    snprintf(n[2].name, LINE_NAME, "load");
    line_elem e[2] = {{.kind = LINE_GEAR, .a = 0, .b = 1, .ratio = NR},
                      {.kind = LINE_SHAFT, .a = 1, .b = 2, .k = K, .c = C_SHAFT, .eta = ETA, .ratio = 1}};
    snprintf(e[0].name, LINE_NAME, "mesh");
    snprintf(e[1].name, LINE_NAME, "output shaft");
    line_spec s = {.nnode = 3, .nelem = 2, .node = n, .elem = e, .ref = 0};
    line_model *m = NULL;
    tv_err err = {0};
    int rc = line_new(&m, &s, &err);
    if (rc) fail_msg("%s", err.msg);
    assert_int_equal(m->n, 2); /* the gear joins crank and driven gear into one DOF */
    harm_work *w = NULL;
    assert_int_equal(harm_work_new(&w, m->n, 1, 0, &err), 0);
    harm_system hs = {.n = m->n, .M = m->M, .K = m->K, .C = m->C, .D = m->D};
    double j1 = I_CRANK + NR * NR * I_GEAR, j2 = NR * NR * I_LOAD;
    double w0 = sqrt(NR * NR * K * (j1 + j2) / (j1 * j2));
    /* the line's own natural frequency is the closed form's */
    double f;
    assert_int_equal(line_modes(m, 1, &f, NULL, &err), 0);
    assert_close(2 * M_PI * f, w0, 1e-12, 0);
    const double ratio[] = {0.2385, 0.9137, 1.0, 1.0719, 2.385};
    double peak = 0;
    for (size_t q = 0; q < sizeof ratio / sizeof *ratio; q++) {
        double om = ratio[q] * w0, F[4] = {0}, x[4], T[2];
        F[2 * m->dof[0]] = T0;
        rc = harm_solve(w, &hs, om, F, x, &err);
        if (rc) fail_msg("%s", err.msg);
        assert_int_equal(line_elem_torque(m, 1, om, x, T, &err), 0);
        double complex want = closed_form(om);
        /* the complex torque, real and imaginary parts, to rounding */
        assert_close(T[0], creal(want), 1e-9, 1e-9 * cabs(want));
        assert_close(T[1], cimag(want), 1e-9, 1e-9 * cabs(want));
        if (ratio[q] == 1.0) peak = hypot(T[0], T[1]);
    }
    /* the driven shaft resonates there: damped, but far above its torque a decade below it */
    assert_true(peak > 10 * cabs(closed_form(0.1 * w0)));
    harm_work_free(w);
    line_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_geared_response)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
