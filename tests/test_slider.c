/* The in-line slider-crank throw (models/slider.h, issue 14): kinematics against finite
 * differences and the stroke, the mean inertia against its series in λ = r/l, the gas and inertia
 * torque series against closed forms, the firing phase, the pressure curve and peak table, and the
 * in-line six's major orders. */
#include "tv_test.h"

#include "slider.h"

#include <math.h>
#include <string.h>

/* the in-line six of Mendes et al. (2008): r 68.5 mm, l 207 mm, 2.521 kg, bore 105 mm */
static slider_geom inline6(void)
{
    slider_geom g = {.r = 0.0685, .l = 0.207, .e = 0, .m_recip = 2.521, .i_rot = 0.0371,
                     .area = M_PI * 0.105 * 0.105 / 4};
    return g;
}

/* a 0–720° curve of constant pressure p (firing TDC at 360°) */
static const double flat_angle[2] = {0, 4 * M_PI};
static double flat_p[2];

static slider_pcurve flat(double p)
{
    flat_p[0] = flat_p[1] = p;
    slider_pcurve c = {.n = 2, .angle = flat_angle, .p = flat_p, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    return c;
}

/* s(0) = 0 at TDC, s′(0) = 0 (also with a pin offset), s′ and s″ against central differences,
 * the stroke 2r without offset and √((l+r)² − e²) − √((l−r)² − e²) with it (the pin travel
 * between the two in-line positions) */
static void test_kinematics(void **state)
{
    (void)state;
    slider_geom g = inline6();
    tv_err err = {0};
    for (int off = 0; off < 2; off++) {
        g.e = off ? 0.01385 : 0;
        assert_int_equal(slider_check(&g, &err), 0);
        double s, d, d2;
        slider_kin(&g, 0, &s, &d, &d2);
        assert_close(s, 0, 0, 1e-15);
        assert_close(d, 0, 0, 1e-15);
        const double h = 1e-4;
        for (int i = 0; i < 37; i++) {
            double psi = -3.1 + 0.1723 * i, sp, sm, dp, dm;
            slider_kin(&g, psi, &s, &d, &d2);
            slider_kin(&g, psi + h, &sp, &dp, NULL);
            slider_kin(&g, psi - h, &sm, &dm, NULL);
            /* central differences err by h²/6 · the next derivative: ~1e-9 r */
            assert_close(d, (sp - sm) / (2 * h), 0, 1e-8 * g.r);
            assert_close(d2, (dp - dm) / (2 * h), 0, 1e-8 * g.r);
            assert_true(s >= -1e-15); /* TDC is the top */
        }
        double lr = g.l + g.r, ll = g.l - g.r;
        assert_close(slider_stroke(&g), sqrt(lr * lr - g.e * g.e) - sqrt(ll * ll - g.e * g.e), 1e-14, 0);
    }
    g.e = 0;
    assert_close(slider_stroke(&g), 0.137, 1e-14, 0);
    double s;
    slider_kin(&g, M_PI, &s, NULL, NULL);
    assert_close(s, 0.137, 1e-14, 0); /* BDC at 180° without offset */
    g.l = 0.06; /* shorter than the crank radius 68.5 mm */
    assert_int_equal(slider_check(&g, &err), TV_EINPUT);
    assert_contains(err.msg, "must be longer than crank radius");
}

/* mean I = I_rot + m⟨s′²⟩ with ⟨s′²⟩ = r² (½ + λ² Σ_{a>=1} λ^{2(a−1)} ⟨sin^{2a}β cos²β⟩),
 * ⟨sin^{2a} cos²⟩ = (2a−1)!!/(2a+2)!!: the series ½ + λ²/8 + λ⁴/16 + 5λ⁶/128 + … summed to
 * convergence, against the trapezoidal mean to 1e-12; and I′ integrates to zero */
static void test_mean_inertia(void **state)
{
    (void)state;
    slider_geom g = inline6();
    double lam = g.r / g.l, sum = 0.5, lp = lam * lam;
    for (int a = 1; a < 40; a++) {
        double num = 1, den = 2 * a + 2; /* (2a−1)!! / (2a+2)!! */
        for (int k = 2 * a - 1; k > 0; k -= 2) num *= k;
        for (int k = 2 * a; k > 0; k -= 2) den *= k;
        sum += lp * num / den;
        lp *= lam * lam;
    }
    assert_close(slider_mean_ds2(&g), g.r * g.r * sum, 1e-12, 0);
    /* the first terms as the textbooks print them */
    assert_close(slider_mean_ds2(&g), g.r * g.r * (0.5 + lam * lam / 8), 0,
                 g.r * g.r * 2 * pow(lam, 4) / 16);
    double mean_i = 0, mean_di = 0;
    for (int i = 0; i < 1000; i++) {
        mean_i += slider_inertia(&g, 2 * M_PI * i / 1000) / 1000;
        mean_di += slider_dinertia(&g, 2 * M_PI * i / 1000) / 1000;
    }
    assert_close(mean_i, g.i_rot + g.m_recip * g.r * g.r * sum, 1e-12, 0);
    assert_close(mean_di, 0, 0, 1e-12 * g.m_recip * g.r * g.r);
}

/* constant pressure p: the gas torque p A s′ has zero mean over a cycle (∮ p A ds = 0), with and
 * without offset; with a rod so long that s′ = r sin ψ (λ = 1e-7) it is the pure order-1 sinusoid
 * p A r sin θ, X₂ = −i p A r, and the inertia torque −m s′ s″ = −½ m r² sin 2θ, X₄ = i ½ m r² */
static void test_constant_pressure_and_sinusoid(void **state)
{
    (void)state;
    slider_geom g = inline6();
    const double p = 2.385e6, par = p * g.area * g.r;
    slider_pcurve c = flat(p);
    slider_series S;
    tv_err err = {0};
    for (int off = 0; off < 2; off++) {
        g.e = off ? 0.02 : 0;
        assert_int_equal(slider_throw_series(&g, &c, 1.234, 24, 4096, &S, &err), 0);
        assert_close(S.gas0, 0, 0, 1e-12 * par);
        assert_close(S.cc0, 0, 0, 1e-12 * g.area * g.r);
        assert_close(S.in0, 0, 0, 1e-12 * g.m_recip * g.r * g.r);
    }
    g.e = 0;
    g.l = 1e7 * g.r;
    assert_int_equal(slider_throw_series(&g, &c, 0, 24, 4096, &S, &err), 0);
    assert_close(S.nu, 0.5, 1e-15, 0);
    const double mr2 = g.m_recip * g.r * g.r;
    for (int m = 1; m <= 24; m++) {
        double gre = S.gas[2 * m - 2], gim = S.gas[2 * m - 1];
        double ire = S.in[2 * m - 2], iim = S.in[2 * m - 1];
        assert_close(gre, 0, 0, 1e-6 * par);
        assert_close(gim, m == 2 ? -par : 0, 0, 1e-6 * par);
        assert_close(ire, 0, 0, 1e-6 * mr2);
        assert_close(iim, m == 4 ? 0.5 * mr2 : 0, 0, 1e-6 * mr2);
    }
    /* λ = 1e-3: T_i = m r² ω² ((λ/4) sin θ − ½ sin 2θ − (3λ/4) sin 3θ) + O(λ²) */
    g.l = 1e3 * g.r;
    double lam = 1e-3;
    assert_int_equal(slider_throw_series(&g, &c, 0, 24, 4096, &S, &err), 0);
    assert_close(S.in[2 * 2 - 1], -lam / 4 * mr2, 0, 2 * lam * lam * mr2);
    assert_close(S.in[2 * 4 - 1], 0.5 * mr2, 0, 2 * lam * lam * mr2);
    assert_close(S.in[2 * 6 - 1], 3 * lam / 4 * mr2, 0, 2 * lam * lam * mr2);
}

/* a throw firing at φ has X_m(φ) = X_m(0) e^{−i m ν φ}: the measured curve, an offset pin */
static void test_firing_phase(void **state)
{
    (void)state;
    static const double ang[6] = {0, 1.9, 2 * M_PI - 0.2, 2 * M_PI + 0.35, 9.1, 4 * M_PI};
    static const double pr[6] = {1e5, 1.4e5, 6.1e6, 1.21e7, 4.3e5, 1.1e5};
    slider_pcurve c = {.n = 6, .angle = ang, .p = pr, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    slider_geom g = inline6();
    g.e = 0.004;
    slider_series S0, S1;
    tv_err err = {0};
    /* the shift is a whole number of samples (4096 per 4π) so that both sample the same points */
    const double phi = 4 * M_PI * 1111 / 4096;
    assert_int_equal(slider_throw_series(&g, &c, 0, 24, 4096, &S0, &err), 0);
    assert_int_equal(slider_throw_series(&g, &c, phi, 24, 4096, &S1, &err), 0);
    assert_close(S1.gas0, S0.gas0, 1e-10, 0);
    for (int m = 1; m <= 24; m++) {
        double a = -m * 0.5 * phi, c0 = cos(a), s0 = sin(a);
        double re = S0.gas[2 * m - 2] * c0 - S0.gas[2 * m - 1] * s0;
        double im = S0.gas[2 * m - 2] * s0 + S0.gas[2 * m - 1] * c0;
        double big = hypot(S0.gas[2 * m - 2], S0.gas[2 * m - 1]);
        assert_close(S1.gas[2 * m - 2], re, 0, 1e-10 * big);
        assert_close(S1.gas[2 * m - 1], im, 0, 1e-10 * big);
    }
}

/* linear interpolation of the curve (and its wrap), the peak, the peak-pressure table */
static void test_pressure_curve_and_table(void **state)
{
    (void)state;
    static const double ang[4] = {0, 2 * M_PI - 0.5, 2 * M_PI + 0.25, 4 * M_PI};
    static const double pr[4] = {2e5, 3e6, 1.5e7, 2.5e5};
    slider_pcurve c = {.n = 4, .angle = ang, .p = pr, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    tv_err err = {0};
    assert_int_equal(slider_pcurve_check(&c, &err), 0);
    assert_close(slider_pcurve_peak(&c), 1.5e7, 0, 0);
    assert_close(slider_pcurve_at(&c, 0.25), 1.5e7, 1e-14, 0);           /* a sample */
    assert_close(slider_pcurve_at(&c, -0.125), 0.5 * (3e6 + 1.5e7), 1e-14, 0); /* between two */
    assert_close(slider_pcurve_at(&c, 0.25 + 4 * M_PI), 1.5e7, 1e-12, 0); /* periodic */
    double mid = 0.5 * (2 * M_PI + 0.25 + 4 * M_PI) - 2 * M_PI;
    assert_close(slider_pcurve_at(&c, mid), 0.5 * (1.5e7 + 2.5e5), 1e-12, 0);
    static const double bad_ang[4] = {0, 3, 2.9, 4 * M_PI};
    slider_pcurve b = c;
    b.angle = bad_ang;
    assert_int_equal(slider_pcurve_check(&b, &err), TV_EINPUT);
    assert_contains(err.msg, "angles must increase (point 3");
    static const double short_ang[4] = {0, 3, 4, 12};
    b.angle = short_ang;
    tv_err e2 = {0};
    assert_int_equal(slider_pcurve_check(&b, &e2), TV_EINPUT);
    assert_contains(e2.msg, "must cover the cycle from 0 to 720 deg");
    static const double rpm[3] = {1000, 1500, 2550}, pk[3] = {14.3, 14.8, 5.9};
    double v;
    assert_int_equal(slider_table_at(3, rpm, pk, 1200, "speed", "rev/min", &v, &err), 0);
    assert_close(v, 14.3 + 0.4 * 0.5, 1e-14, 0);
    assert_int_equal(slider_table_at(3, rpm, pk, 2550, "speed", "rev/min", &v, &err), 0);
    assert_close(v, 5.9, 0, 0);
    tv_err e3 = {0};
    assert_int_equal(slider_table_at(3, rpm, pk, 2560, "speed", "rev/min", &v, &e3), TV_EINPUT);
    assert_contains(e3.msg, "speed 2560 rev/min is outside the table (1000 .. 2550 rev/min)");
}

/* The in-line six firing 1-5-3-6-2-4 every 120°: at the major orders 3, 6, 9, 12 every throw's
 * torque coefficient is the same (in phase: the sum is six times one), at every other order the
 * six cancel (a balanced six) */
static void test_inline6_major_orders(void **state)
{
    (void)state;
    static const double ang[5] = {0, 2 * M_PI - 0.6, 2 * M_PI + 0.12, 2 * M_PI + 1.1, 4 * M_PI};
    static const double pr[5] = {2.6e5, 2.3e6, 1.52e7, 3.1e6, 2.5e5};
    slider_pcurve c = {.n = 5, .angle = ang, .p = pr, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    slider_geom g = inline6();
    static const int order[6] = {1, 5, 3, 6, 2, 4};
    double fire[6];
    for (int k = 0; k < 6; k++) fire[order[k] - 1] = k * 120.0 * M_PI / 180;
    slider_series S[6];
    tv_err err = {0};
    /* 120° is 4096/6 samples: not whole; 6144 per cycle makes every firing a sample */
    for (int j = 0; j < 6; j++)
        assert_int_equal(slider_throw_series(&g, &c, fire[j], 24, 6144, &S[j], &err), 0);
    for (int m = 1; m <= 24; m++) {
        double sre = 0, sim = 0, mag = 0, big = 0;
        for (int j = 0; j < 6; j++) {
            sre += S[j].gas[2 * m - 2] + S[j].in[2 * m - 2];
            sim += S[j].gas[2 * m - 1] + S[j].in[2 * m - 1];
            mag += hypot(S[j].gas[2 * m - 2] + S[j].in[2 * m - 2], S[j].gas[2 * m - 1] + S[j].in[2 * m - 1]);
            big = fmax(big, hypot(S[j].gas[2 * m - 2], S[j].gas[2 * m - 1]));
        }
        int major = m % 6 == 0; /* order m/2 in {3, 6, 9, 12} */
        if (major) {
            for (int j = 1; j < 6; j++) {
                assert_close(S[j].gas[2 * m - 2], S[0].gas[2 * m - 2], 0, 1e-9 * big);
                assert_close(S[j].gas[2 * m - 1], S[0].gas[2 * m - 1], 0, 1e-9 * big);
            }
            assert_close(hypot(sre, sim), mag, 1e-9, 0);
            assert_true(mag > 0);
        } else {
            assert_close(hypot(sre, sim), 0, 0, 1e-9 * mag);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kinematics),
        cmocka_unit_test(test_mean_inertia),
        cmocka_unit_test(test_constant_pressure_and_sinusoid),
        cmocka_unit_test(test_firing_phase),
        cmocka_unit_test(test_pressure_curve_and_table),
        cmocka_unit_test(test_inline6_major_orders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
